//! False-colour images framed with their key: a title, the image, and beside it a colour bar
//! (a ramp between two labelled values) and swatches (a colour and what it means). The debug
//! views of `prism render --view` are drawn with these.

use crate::canvas::{Anchor, Canvas, Pen, Rgb};

/// A colour ramp: a value in `0..=1` to a colour.
pub type Ramp = fn(f64) -> Rgb;

/// Stops of a perceptually ordered ramp (dark blue, teal, green, yellow), as viridis runs.
const STOPS: [(f64, [f64; 3]); 5] = [
    (0.00, [68.0, 1.0, 84.0]),
    (0.25, [59.0, 82.0, 139.0]),
    (0.50, [33.0, 145.0, 140.0]),
    (0.75, [94.0, 201.0, 98.0]),
    (1.00, [253.0, 231.0, 37.0]),
];

/// The dark-to-bright ramp: `t` in `0..=1` (clamped; NaN as 0) through the key's colour stops,
/// linearly.
pub fn ramp(t: f64) -> Rgb {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let k = STOPS
        .iter()
        .rposition(|(at, _)| *at <= t)
        .unwrap_or(0)
        .min(STOPS.len() - 2);
    let ((a, ca), (b, cb)) = (STOPS[k], STOPS[k + 1]);
    let u = (t - a) / (b - a);
    let c = |i: usize| (ca[i] + (cb[i] - ca[i]) * u).round() as u8;
    Rgb(c(0), c(1), c(2))
}

/// Refraction (blue) to reflection (orange): the weights of the Fresnel mix.
pub fn refraction_to_reflection(t: f64) -> Rgb {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let (a, b) = (Rgb::BLUE, Rgb::ORANGE);
    let c = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * t).round() as u8;
    Rgb(c(a.0, b.0), c(a.1, b.1), c(a.2, b.2))
}

/// A colour bar: `ramp` from `min` (bottom) to `max` (top), its title and end labels.
pub struct Bar<'a> {
    /// What the values are.
    pub title: &'a str,
    /// The value at the bottom of the bar (ramp 0).
    pub min: f64,
    /// The value at the top (ramp 1).
    pub max: f64,
    /// Decimal places of the labels.
    pub decimals: usize,
    /// The colours.
    pub ramp: Ramp,
}

/// What the colours of an image mean.
pub struct Key<'a> {
    /// A colour bar for a quantity, if the image shows one.
    pub bar: Option<Bar<'a>>,
    /// Single colours and what they mean.
    pub swatches: Vec<(String, Rgb)>,
}

/// The key panel's width.
const KEY_WIDTH: u32 = 230;

/// `title` above the `w`×`h` RGB image, and the key to its right.
pub fn framed(title: &str, rgb: &[u8], w: u32, h: u32, key: &Key<'_>) -> Canvas {
    let bar_height = 200.0;
    let key_height = 40.0 + if key.bar.is_some() { bar_height + 60.0 } else { 0.0 } + 18.0 * key.swatches.len() as f32;
    let height = (h + 46).max(key_height as u32 + 46);
    let mut c = Canvas::new(w + 20 + KEY_WIDTH, height);
    c.text((10.0, 10.0), title, 2, Rgb::BLACK, Anchor::TOP_LEFT);
    c.blit(10, 36, w, h, rgb);
    c.stroke_rect(9.5, 35.5, w as f32 + 1.0, h as f32 + 1.0, Pen::solid(Rgb::GREY, 1.0));
    let (x, mut y) = (w as f32 + 30.0, 40.0);
    if let Some(bar) = &key.bar {
        c.text((x, y), bar.title, 1, Rgb::BLACK, Anchor::TOP_LEFT);
        y += 16.0;
        let steps = bar_height as u32;
        for k in 0..steps {
            let t = 1.0 - f64::from(k) / f64::from(steps - 1);
            c.fill_rect(x, y + k as f32, 24.0, 1.0, (bar.ramp)(t));
        }
        c.stroke_rect(x - 0.5, y - 0.5, 25.0, bar_height + 1.0, Pen::solid(Rgb::BLACK, 1.0));
        for (t, v) in [(1.0, bar.max), (0.5, 0.5 * (bar.min + bar.max)), (0.0, bar.min)] {
            let ty = y + (1.0 - t) * (bar_height - 1.0);
            c.line((x + 24.0, ty), (x + 30.0, ty), Pen::solid(Rgb::BLACK, 1.0));
            let label = format!("{v:.prec$}", prec = bar.decimals);
            c.text((x + 34.0, ty), &label, 1, Rgb::BLACK, Anchor::LEFT);
        }
        y += bar_height + 24.0;
    }
    for (name, color) in &key.swatches {
        c.fill_rect(x, y, 14.0, 12.0, *color);
        c.stroke_rect(x - 0.5, y - 0.5, 15.0, 13.0, Pen::solid(Rgb::GREY, 1.0));
        c.text((x + 22.0, y + 6.0), name, 1, Rgb::BLACK, Anchor::LEFT);
        y += 18.0;
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramps_run_between_their_ends() {
        assert_eq!(ramp(0.0), Rgb(68, 1, 84));
        assert_eq!(ramp(1.0), Rgb(253, 231, 37));
        assert_eq!(ramp(0.5), Rgb(33, 145, 140));
        assert_eq!(ramp(f64::NAN), ramp(0.0));
        assert_eq!(ramp(7.0), ramp(1.0));
        assert_eq!(refraction_to_reflection(0.0), Rgb::BLUE);
        assert_eq!(refraction_to_reflection(1.0), Rgb::ORANGE);
    }

    #[test]
    fn framed_holds_the_image_and_the_key() {
        let rgb = vec![10u8; 8 * 6 * 3];
        let key = Key {
            bar: None,
            swatches: vec![("one".into(), Rgb::RED)],
        };
        let c = framed("t", &rgb, 8, 6, &key);
        assert_eq!(c.width(), 8 + 20 + KEY_WIDTH);
        let pixels = c.rgb();
        let at = |x: u32, y: u32| pixels[3 * (y * c.width() + x) as usize];
        assert_eq!(at(10, 36), 10);
        assert_eq!(at(17, 41), 10);
    }
}
