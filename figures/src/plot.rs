//! Plot furniture shared by the charts: axes with a grid, tick labels and titles, curves mapped
//! through the axes, and a legend box.

use crate::canvas::{Anchor, Canvas, Pen, Pt, Rgb};

/// A plot's data ranges and the pixel rectangle they fill.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axes {
    /// The plot area: left, top, right, bottom, in pixels.
    pub area: (f32, f32, f32, f32),
    /// The data range along x: `(min, max)`.
    pub x: (f64, f64),
    /// The data range along y: `(min, max)`, drawn upwards.
    pub y: (f64, f64),
}

/// The ticks along one axis: values and how each is labelled.
pub struct Ticks<'a> {
    /// The tick values.
    pub values: &'a [f64],
    /// Decimal places of the labels.
    pub decimals: usize,
    /// Appended to each label (`°`, `%`, …).
    pub suffix: &'a str,
}

impl Axes {
    /// The pixel of data point `(x, y)`.
    pub fn point(&self, x: f64, y: f64) -> Pt {
        let (l, t, r, b) = self.area;
        let u = (x - self.x.0) / (self.x.1 - self.x.0);
        let v = (y - self.y.0) / (self.y.1 - self.y.0);
        (l + (r - l) * u as f32, b - (b - t) * v as f32)
    }

    /// The grid, the frame, the tick labels and the two axis titles.
    pub fn draw(&self, c: &mut Canvas, x: &Ticks<'_>, y: &Ticks<'_>, x_title: &str, y_title: &str) {
        let (l, t, r, b) = self.area;
        let grid = Pen::solid(Rgb::LIGHT, 1.0);
        for &v in x.values {
            let (px, _) = self.point(v, self.y.0);
            c.line((px, t), (px, b), grid);
            let label = format!("{v:.prec$}{}", x.suffix, prec = x.decimals);
            c.text((px, b + 6.0), &label, 1, Rgb::BLACK, Anchor::TOP);
        }
        for &v in y.values {
            let (_, py) = self.point(self.x.0, v);
            c.line((l, py), (r, py), grid);
            let label = format!("{v:.prec$}{}", y.suffix, prec = y.decimals);
            c.text((l - 6.0, py), &label, 1, Rgb::BLACK, Anchor::RIGHT);
        }
        c.stroke_rect(l, t, r - l, b - t, Pen::solid(Rgb::BLACK, 1.0));
        c.text(((l + r) / 2.0, b + 22.0), x_title, 1, Rgb::BLACK, Anchor::TOP);
        c.text((l, t - 8.0), y_title, 1, Rgb::BLACK, Anchor(0.0, 1.0));
    }

    /// The curve through `(x, y)` data points, clipped to the plot's y range.
    pub fn curve(&self, c: &mut Canvas, points: impl IntoIterator<Item = (f64, f64)>, pen: Pen) {
        let (lo, hi) = self.y;
        let pts: Vec<Pt> = points
            .into_iter()
            .map(|(x, y)| self.point(x, y.clamp(lo, hi)))
            .collect();
        c.polyline(&pts, pen);
    }
}

/// A legend box with its top left corner at `at`, text at `scale`: one line per entry, a short
/// stroke of its pen and its name.
pub fn legend(c: &mut Canvas, at: Pt, scale: u32, entries: &[(&str, Pen)]) {
    let s = scale.max(1) as f32;
    let width = entries
        .iter()
        .map(|(name, _)| crate::font::text_size(name, scale.max(1)).0 as f32)
        .fold(0.0, f32::max)
        + 44.0;
    let line = 7.0 * s + 7.0;
    let height = line * entries.len() as f32 + 8.0;
    c.fill_rect(at.0, at.1, width, height, Rgb(255, 255, 255));
    c.stroke_rect(at.0, at.1, width, height, Pen::solid(Rgb::GREY, 1.0));
    for (k, (name, pen)) in entries.iter().enumerate() {
        let y = at.1 + 4.0 + line * (k as f32 + 0.5);
        c.line((at.0 + 8.0, y), (at.0 + 30.0, y), *pen);
        c.text((at.0 + 36.0, y), name, scale, Rgb::BLACK, Anchor::LEFT);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_map_corners_to_the_area() {
        let a = Axes {
            area: (10.0, 20.0, 110.0, 220.0),
            x: (0.0, 90.0),
            y: (0.0, 1.0),
        };
        assert_eq!(a.point(0.0, 0.0), (10.0, 220.0));
        assert_eq!(a.point(90.0, 1.0), (110.0, 20.0));
        assert_eq!(a.point(45.0, 0.5), (60.0, 120.0));
    }
}
