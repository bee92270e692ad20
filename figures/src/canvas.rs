//! The drawing surface every figure uses: a white tiny-skia pixmap, pens, lines, arrows, arcs,
//! rectangles and bitmap text, and PNG encoding.
//!
//! Coordinates are pixels, `x` to the right and `y` down, as in the image. Lines and shapes are
//! anti-aliased by tiny-skia; text is the [`crate::font`] module's bitmap glyphs, scaled
//! by whole pixels and never anti-aliased. Every pixel is opaque (the background is white), so
//! the premultiplied pixmap is its own straight-alpha image.

use tiny_skia::{
    Color, FillRule, LineCap, Paint, PathBuilder, Pixmap, PremultipliedColorU8, Rect, Stroke, StrokeDash, Transform,
};

use crate::font;

/// The largest side of a canvas: a 16384-pixel image (the largest `--size`) with its key.
pub const MAX_SIDE: u32 = 20_000;

/// A point in pixels.
pub type Pt = (f32, f32);

/// An opaque colour, 8 bits per channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// Black: axes, text.
    pub const BLACK: Rgb = Rgb(0, 0, 0);
    /// Mid grey: grid lines, construction lines.
    pub const GREY: Rgb = Rgb(150, 150, 150);
    /// Light grey: the grid.
    pub const LIGHT: Rgb = Rgb(225, 225, 225);
    /// Blue: s polarisation, incident light.
    pub const BLUE: Rgb = Rgb(31, 119, 180);
    /// Orange: reflected light.
    pub const ORANGE: Rgb = Rgb(255, 127, 14);
    /// Green: p polarisation, refracted light.
    pub const GREEN: Rgb = Rgb(44, 160, 44);
    /// Red: Schlick, errors, total internal reflection.
    pub const RED: Rgb = Rgb(214, 39, 40);
    /// Purple: the refraction vector.
    pub const PURPLE: Rgb = Rgb(148, 103, 189);
    /// Pale blue: the denser medium's fill.
    pub const PALE_BLUE: Rgb = Rgb(226, 238, 250);

    fn color(self) -> Color {
        Color::from_rgba8(self.0, self.1, self.2, 255)
    }
}

/// How a line is drawn: colour, width in pixels, and an optional dash (on, off lengths).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pen {
    /// The colour.
    pub color: Rgb,
    /// The width in pixels.
    pub width: f32,
    /// `Some((on, off))` for a dashed line.
    pub dash: Option<(f32, f32)>,
}

impl Pen {
    /// A solid pen.
    pub const fn solid(color: Rgb, width: f32) -> Pen {
        Pen {
            color,
            width,
            dash: None,
        }
    }

    /// A dashed pen.
    pub const fn dashed(color: Rgb, width: f32, on: f32, off: f32) -> Pen {
        Pen {
            color,
            width,
            dash: Some((on, off)),
        }
    }
}

/// Where a text's anchor point lies in its box: fractions of its width and height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Anchor(pub f32, pub f32);

impl Anchor {
    /// The anchor is the text's top left corner.
    pub const TOP_LEFT: Anchor = Anchor(0.0, 0.0);
    /// The anchor is the middle of the text's top edge.
    pub const TOP: Anchor = Anchor(0.5, 0.0);
    /// The anchor is the text's centre.
    pub const CENTER: Anchor = Anchor(0.5, 0.5);
    /// The anchor is the middle of the text's left edge.
    pub const LEFT: Anchor = Anchor(0.0, 0.5);
    /// The anchor is the middle of the text's right edge.
    pub const RIGHT: Anchor = Anchor(1.0, 0.5);
    /// The anchor is the middle of the text's bottom edge.
    pub const BOTTOM: Anchor = Anchor(0.5, 1.0);
}

/// A white image to draw on.
pub struct Canvas {
    pixmap: Pixmap,
}

impl Canvas {
    /// A white canvas of `width`×`height` pixels (each side clamped to 1..=[`MAX_SIDE`]).
    pub fn new(width: u32, height: u32) -> Canvas {
        let (w, h) = (width.clamp(1, MAX_SIDE), height.clamp(1, MAX_SIDE));
        // tiny-skia refuses only a zero side or a row of more than i32::MAX bytes.
        let mut pixmap = Pixmap::new(w, h).expect("a canvas of at most MAX_SIDE pixels a side");
        pixmap.fill(Color::WHITE);
        Canvas { pixmap }
    }

    /// The width in pixels.
    pub fn width(&self) -> u32 {
        self.pixmap.width()
    }

    /// The height in pixels.
    pub fn height(&self) -> u32 {
        self.pixmap.height()
    }

    /// The pixels as RGB, 8 bits per channel, top row first.
    pub fn rgb(&self) -> Vec<u8> {
        self.pixmap
            .pixels()
            .iter()
            .flat_map(|p| {
                let c = p.demultiply();
                [c.red(), c.green(), c.blue()]
            })
            .collect()
    }

    /// The image as an 8-bit RGB PNG.
    pub fn png(&self) -> Result<Vec<u8>, png::EncodingError> {
        let mut out = Vec::new();
        let mut encoder = png::Encoder::new(&mut out, self.width(), self.height());
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(&self.rgb())?;
        writer.finish()?;
        Ok(out)
    }

    /// Copies an RGB image of `w`×`h` pixels (top row first) with its top left corner at
    /// pixel `(x, y)`; what falls outside the canvas is left out.
    pub fn blit(&mut self, x: u32, y: u32, w: u32, h: u32, rgb: &[u8]) {
        let width = self.width();
        let height = self.height();
        let pixels = self.pixmap.pixels_mut();
        for row in 0..h.min(height.saturating_sub(y)) {
            for col in 0..w.min(width.saturating_sub(x)) {
                let i = 3 * (row * w + col) as usize;
                let Some(p) = rgb.get(i..i + 3) else { return };
                let opaque = PremultipliedColorU8::from_rgba(p[0], p[1], p[2], 255);
                if let Some(c) = opaque {
                    pixels[((y + row) * width + x + col) as usize] = c;
                }
            }
        }
    }

    /// A straight line from `a` to `b`.
    pub fn line(&mut self, a: Pt, b: Pt, pen: Pen) {
        self.polyline(&[a, b], pen);
    }

    /// A line through `points`, in order.
    pub fn polyline(&mut self, points: &[Pt], pen: Pen) {
        let mut pb = PathBuilder::new();
        for (k, &(x, y)) in points.iter().enumerate() {
            if k == 0 { pb.move_to(x, y) } else { pb.line_to(x, y) }
        }
        let Some(path) = pb.finish() else { return };
        let stroke = Stroke {
            width: pen.width,
            line_cap: if pen.dash.is_some() {
                LineCap::Butt
            } else {
                LineCap::Round
            },
            dash: pen.dash.and_then(|(on, off)| StrokeDash::new(vec![on, off], 0.0)),
            ..Stroke::default()
        };
        self.pixmap
            .stroke_path(&path, &paint(pen.color), &stroke, Transform::identity(), None);
    }

    /// An arrow from `a` to `b`: the shaft and a filled head at `b`, sized to the pen.
    pub fn arrow(&mut self, a: Pt, b: Pt, pen: Pen) {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = (dx * dx + dy * dy).sqrt();
        if len < 1e-3 {
            return;
        }
        let (ux, uy) = (dx / len, dy / len);
        let head = (4.0 * pen.width + 6.0).min(len);
        let base = (b.0 - ux * head, b.1 - uy * head);
        self.line(a, base, pen);
        let half = 0.45 * head;
        let left = (base.0 - uy * half, base.1 + ux * half);
        let right = (base.0 + uy * half, base.1 - ux * half);
        self.fill_polygon(&[b, left, right], pen.color);
    }

    /// A circular arc about `c` of radius `r` from angle `a0` to `a1` (radians, counter-clockwise
    /// on screen, 0 along +x), as a polyline of one segment per two degrees at most.
    pub fn arc(&mut self, c: Pt, r: f32, a0: f32, a1: f32, pen: Pen) {
        let steps = ((a1 - a0).abs().to_degrees() / 2.0).ceil().max(1.0) as usize;
        let points: Vec<Pt> = (0..=steps)
            .map(|k| {
                let a = a0 + (a1 - a0) * k as f32 / steps as f32;
                (c.0 + r * a.cos(), c.1 - r * a.sin())
            })
            .collect();
        self.polyline(&points, pen);
    }

    /// A filled polygon.
    pub fn fill_polygon(&mut self, points: &[Pt], color: Rgb) {
        let mut pb = PathBuilder::new();
        for (k, &(x, y)) in points.iter().enumerate() {
            if k == 0 { pb.move_to(x, y) } else { pb.line_to(x, y) }
        }
        pb.close();
        if let Some(path) = pb.finish() {
            self.pixmap
                .fill_path(&path, &paint(color), FillRule::Winding, Transform::identity(), None);
        }
    }

    /// A filled circle.
    pub fn dot(&mut self, c: Pt, r: f32, color: Rgb) {
        if let Some(path) = PathBuilder::from_circle(c.0, c.1, r) {
            self.pixmap
                .fill_path(&path, &paint(color), FillRule::Winding, Transform::identity(), None);
        }
    }

    /// A filled axis-aligned rectangle (not anti-aliased: its edges are whole pixels).
    pub fn fill_rect(&mut self, x: f32, y: f32, w: f32, h: f32, color: Rgb) {
        if let Some(rect) = Rect::from_xywh(x.round(), y.round(), w.round(), h.round()) {
            let mut p = paint(color);
            p.anti_alias = false;
            self.pixmap.fill_rect(rect, &p, Transform::identity(), None);
        }
    }

    /// The outline of an axis-aligned rectangle.
    pub fn stroke_rect(&mut self, x: f32, y: f32, w: f32, h: f32, pen: Pen) {
        self.polyline(&[(x, y), (x + w, y), (x + w, y + h), (x, y + h), (x, y)], pen);
    }

    /// One line of `text` at `scale` (whole pixels per glyph pixel), placed so that its anchor
    /// lies at `at`; returns the text's box `(x, y, w, h)`.
    pub fn text(&mut self, at: Pt, text: &str, scale: u32, color: Rgb, anchor: Anchor) -> (f32, f32, f32, f32) {
        let scale = scale.max(1);
        let (w, h) = font::text_size(text, scale);
        let x0 = (at.0 - anchor.0 * w as f32).round();
        let y0 = (at.1 - anchor.1 * h as f32).round();
        for (dx, dy) in font::lit_pixels(text, scale) {
            self.fill_rect(x0 + dx as f32, y0 + dy as f32, scale as f32, scale as f32, color);
        }
        (x0, y0, w as f32, h as f32)
    }
}

/// A solid, anti-aliased paint.
fn paint(color: Rgb) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(color.color());
    p.anti_alias = true;
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pixel(c: &Canvas, x: u32, y: u32) -> [u8; 3] {
        let i = 3 * (y * c.width() + x) as usize;
        let rgb = c.rgb();
        [rgb[i], rgb[i + 1], rgb[i + 2]]
    }

    #[test]
    fn canvas_starts_white_and_draws_where_asked() {
        let mut c = Canvas::new(40, 20);
        assert!(c.rgb().iter().all(|&v| v == 255));
        c.fill_rect(2.0, 3.0, 4.0, 5.0, Rgb::RED);
        assert_eq!(pixel(&c, 2, 3), [214, 39, 40]);
        assert_eq!(pixel(&c, 5, 7), [214, 39, 40]);
        assert_eq!(pixel(&c, 6, 7), [255, 255, 255]);
        c.line((10.0, 10.5), (30.0, 10.5), Pen::solid(Rgb::BLACK, 1.0));
        assert_eq!(pixel(&c, 20, 10), [0, 0, 0]);
    }

    #[test]
    fn text_is_anchored() {
        let mut c = Canvas::new(100, 50);
        let (x, y, w, h) = c.text((50.0, 25.0), "ab", 2, Rgb::BLACK, Anchor::CENTER);
        assert_eq!((w, h), (22.0, 14.0));
        assert_eq!((x, y), (39.0, 18.0));
        // 'a' row 2 is 0x0E: pixels 1..=3 lit.
        assert_eq!(pixel(&c, 39 + 2, 18 + 4), [0, 0, 0]);
        assert_eq!(pixel(&c, 39, 18 + 4), [255, 255, 255]);
    }

    #[test]
    fn blit_copies_pixels_and_clips() {
        let mut c = Canvas::new(4, 3);
        let rgb: Vec<u8> = (0..2 * 2 * 3).map(|v| v as u8).collect();
        c.blit(3, 1, 2, 2, &rgb);
        assert_eq!(pixel(&c, 3, 1), [0, 1, 2]);
        assert_eq!(pixel(&c, 3, 2), [6, 7, 8]);
        assert_eq!(pixel(&c, 2, 1), [255, 255, 255]);
    }

    #[test]
    fn png_decodes_to_the_pixels() {
        let mut c = Canvas::new(7, 3);
        c.fill_rect(1.0, 1.0, 2.0, 1.0, Rgb::BLUE);
        let bytes = c.png().unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (7, 3));
        assert_eq!(&buf[..info.buffer_size()], &c.rgb()[..]);
    }
}
