//! `fresnel`: the reflectances `Rs`, `Rp` and `R = (Rs + Rp)/2` against the angle of incidence,
//! 0° to 90°, from [`optics::fresnel_exact`], with Schlick's approximation [`optics::schlick`]
//! overlaid and its worst error marked: one panel per material of the table (light from one
//! medium, air by default, into each), or one larger panel for a chosen material.
//!
//! The worst error is found by [`worst_schlick_error`]: a scan every 0.001° of
//! `|schlick - fresnel_exact.r|`, both the shader's functions.

use prism_shaders::materials::{MATERIALS, Material};
use prism_shaders::optics;

use crate::Figure;
use crate::canvas::{Anchor, Canvas, Pen, Rgb};
use crate::plot::{Axes, Ticks, legend};

/// Scan steps per degree in [`worst_schlick_error`].
pub const SCAN_STEPS_PER_DEGREE: u32 = 1000;

/// Schlick's worst error against the exact unpolarized reflectance, light from `n1` into `n2`:
/// `(max |schlick - R|, the angle in degrees where it is largest)`, scanned over 0°..=90° in
/// steps of 1/[`SCAN_STEPS_PER_DEGREE`] degree (the first angle wins a tie).
pub fn worst_schlick_error(n1: f32, n2: f32) -> (f64, f64) {
    let steps = 90 * SCAN_STEPS_PER_DEGREE;
    let mut worst = (-1.0f64, 0.0f64);
    for k in 0..=steps {
        let deg = 90.0 * f64::from(k) / f64::from(steps);
        let error = schlick_error(n1, n2, deg);
        if error > worst.0 {
            worst = (error, deg);
        }
    }
    worst
}

/// `|schlick - R|` at `deg` degrees of incidence, both as the shaders compute them.
pub fn schlick_error(n1: f32, n2: f32, deg: f64) -> f64 {
    let theta = deg.to_radians() as f32;
    let exact = optics::fresnel_exact(n1, n2, theta).r;
    let approx = optics::schlick(n1, n2, theta.cos());
    f64::from((approx - exact).abs())
}

/// The four curves at `deg`: `(Rs, Rp, R, Schlick)`.
fn curves(n1: f32, n2: f32, deg: f64) -> [f64; 4] {
    let theta = deg.to_radians() as f32;
    let f = optics::fresnel_exact(n1, n2, theta);
    let s = optics::schlick(n1, n2, theta.cos());
    [f.rs, f.rp, f.r, s].map(f64::from)
}

/// The pens of the four curves, in the order of [`curves`], with their legend names.
const PENS: [(&str, Pen); 4] = [
    ("Rs (s-polarized)", Pen::solid(Rgb::BLUE, 1.5)),
    ("Rp (p-polarized)", Pen::solid(Rgb::GREEN, 1.5)),
    ("R = (Rs + Rp)/2", Pen::solid(Rgb::BLACK, 2.0)),
    ("Schlick", Pen::dashed(Rgb::RED, 2.0, 6.0, 4.0)),
];

/// One panel: light from `from` into `to`, in `area` (left, top, right, bottom).
fn panel(fig: &mut Figure, from: Material, to: Material, area: (f32, f32, f32, f32), big: bool) {
    let (n1, n2) = (from.index, to.index);
    let axes = Axes {
        area,
        x: (0.0, 90.0),
        y: (0.0, 1.0),
    };
    let (c, numbers) = (&mut fig.canvas, &mut fig.numbers);
    let title = format!("{} (n = {}) → {} (n = {})", from.name, n1, to.name, n2);
    c.text(
        (area.0, area.1 - 24.0),
        &title,
        if big { 2 } else { 1 },
        Rgb::BLACK,
        Anchor(0.0, 1.0),
    );
    let x_ticks = Ticks {
        values: &[0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0],
        decimals: 0,
        suffix: "°",
    };
    let y_ticks = Ticks {
        values: &[0.0, 0.2, 0.4, 0.6, 0.8, 1.0],
        decimals: 1,
        suffix: "",
    };
    axes.draw(c, &x_ticks, &y_ticks, "angle of incidence θi", "reflectance");
    let samples: Vec<(f64, [f64; 4])> = (0..=360)
        .map(|k| k as f64 / 4.0)
        .map(|d| (d, curves(n1, n2, d)))
        .collect();
    for (i, (_, pen)) in PENS.iter().enumerate() {
        axes.curve(c, samples.iter().map(|(d, v)| (*d, v[i])), *pen);
    }
    // Schlick's worst error: a bar from R to Schlick at its angle, and its value.
    let (error, at) = worst_schlick_error(n1, n2);
    let [_, _, r, s] = curves(n1, n2, at);
    let (a, b) = (axes.point(at, r), axes.point(at, s));
    c.line(a, b, Pen::solid(Rgb::RED, 2.5));
    c.dot(a, 3.0, Rgb::RED);
    c.dot(b, 3.0, Rgb::RED);
    let label = format!("max |Schlick - R| = {error:.4} at {at:.1}°");
    let middle = ((area.0 + area.2) / 2.0, area.1 + 14.0);
    c.text(middle, &label, if big { 2 } else { 1 }, Rgb::RED, Anchor::TOP);
    if big {
        legend(c, (area.0 + 12.0, area.1 + 50.0), 2, &PENS);
    }
    numbers.record(format!("schlick max error: {}", to.name), error);
    numbers.record(format!("schlick max error angle: {}", to.name), at);
}

/// The figure: light from `from` into `material`, or into each material of the table.
pub fn draw(from: Material, material: Option<Material>) -> Figure {
    match material {
        Some(to) => {
            let mut fig = Figure::new(Canvas::new(800, 600));
            fig.canvas.text(
                (20.0, 16.0),
                "Fresnel reflectance and Schlick's approximation",
                2,
                Rgb::BLACK,
                Anchor::TOP_LEFT,
            );
            panel(&mut fig, from, to, (80.0, 90.0, 770.0, 540.0), true);
            fig
        }
        None => {
            let mut fig = Figure::new(Canvas::new(1200, 780));
            fig.canvas.text(
                (20.0, 16.0),
                "Fresnel reflectance and Schlick's approximation, for each material of the table",
                2,
                Rgb::BLACK,
                Anchor::TOP_LEFT,
            );
            legend(&mut fig.canvas, (20.0, 40.0), 1, &PENS[..2]);
            legend(&mut fig.canvas, (200.0, 40.0), 1, &PENS[2..]);
            for (k, to) in MATERIALS.into_iter().enumerate() {
                let (col, row) = ((k % 3) as f32, (k / 3) as f32);
                let (left, top) = (60.0 + 390.0 * col, 140.0 + 320.0 * row);
                panel(&mut fig, from, to, (left, top, left + 320.0, top + 240.0), false);
            }
            fig
        }
    }
}
