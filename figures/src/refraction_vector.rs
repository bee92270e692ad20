//! `refraction-vector`: the slide's construction of the refraction vector
//! `T = [K(N·L) - sqrt(1 - K²(1 - (N·L)²))]·N - K·L`, with `K = n1/n2`, `N` the unit normal and
//! `L` the unit vector toward the light.
//!
//! Drawn in the plane of incidence: `N`, `L`, the projection `(N·L)·N` (that is `cos θi`), the
//! vector `-K·L`, and from its tip the multiple of `N` that brings it onto the unit circle: the
//! sum is `T`. `T` itself is [`optics::lecture_refraction`], the shader's function; the
//! construction's two parts ([`Construction`]) are drawn from the same formula, term by term.

use glam::Vec3;
use prism_shaders::materials::Material;
use prism_shaders::optics;

use crate::canvas::{Anchor, Canvas, Pen, Pt, Rgb};
use crate::{Figure, Numbers};

/// The image size.
const SIZE: (u32, u32) = (800, 680);
/// The origin, where the light meets the surface.
const ORIGIN: Pt = (400.0, 300.0);
/// Pixels per unit length.
const UNIT: f32 = 210.0;

/// The construction's parts, in the plane of incidence (`x` along the surface, `y` along `N`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Construction {
    /// The unit normal, `+y`.
    pub n: Vec3,
    /// The unit vector toward the light, `(-sin θi, cos θi, 0)`.
    pub l: Vec3,
    /// `K = n1/n2`.
    pub k: f32,
    /// `N·L = cos θi`.
    pub n_dot_l: f32,
    /// `1 - K²(1 - (N·L)²)`, negative on total internal reflection.
    pub radicand: f32,
    /// `T` as the shader computes it ([`optics::lecture_refraction`]); `None` on TIR.
    pub t: Option<Vec3>,
}

impl Construction {
    /// The construction for light from `n1` into `n2` at `theta_i` degrees.
    pub fn new(n1: f32, n2: f32, theta_i_deg: f32) -> Construction {
        let a = theta_i_deg.to_radians();
        let (n, l) = (Vec3::Y, Vec3::new(-a.sin(), a.cos(), 0.0));
        let k = n1 / n2;
        let n_dot_l = n.dot(l);
        Construction {
            n,
            l,
            k,
            n_dot_l,
            radicand: 1.0 - k * k * (1.0 - n_dot_l * n_dot_l),
            t: optics::lecture_refraction(n, l, k),
        }
    }

    /// The coefficient of `N`: `K(N·L) - sqrt(radicand)` (NaN on TIR).
    pub fn n_coefficient(&self) -> f32 {
        self.k * self.n_dot_l - self.radicand.sqrt()
    }
}

/// The pixel of plane point `v`.
fn px(v: Vec3) -> Pt {
    (ORIGIN.0 + UNIT * v.x, ORIGIN.1 - UNIT * v.y)
}

/// The figure: light from `from` into `to` at `angle_deg` (clamped to 0..=90).
pub fn draw(from: Material, to: Material, angle_deg: f32) -> Figure {
    let theta_i = if angle_deg.is_finite() {
        angle_deg.clamp(0.0, 90.0)
    } else {
        0.0
    };
    let k = Construction::new(from.index, to.index, theta_i);
    let mut fig = Figure::new(Canvas::new(SIZE.0, SIZE.1));
    let (c, numbers) = (&mut fig.canvas, &mut fig.numbers);
    ground(c, to.index > from.index);
    let minus_kl = n_and_l(c, &k);
    let mut lines = vec![
        format!(
            "{}  n1 = {}  into  {}  n2 = {}",
            from.name, from.index, to.name, to.index
        ),
        format!("θi = {theta_i:.1}°   K = n1/n2 = {:.4}   N·L = {:.4}", k.k, k.n_dot_l),
        format!("1 - K²(1 - (N·L)²) = {:.4}", k.radicand),
    ];
    lines.extend(t_or_tir(c, numbers, &k, minus_kl));
    for (i, line) in lines.iter().enumerate() {
        let color = if k.t.is_none() && i + 1 == lines.len() {
            Rgb::RED
        } else {
            Rgb::BLACK
        };
        c.text(
            (20.0, SIZE.1 as f32 - 124.0 + 22.0 * i as f32),
            line,
            2,
            color,
            Anchor::TOP_LEFT,
        );
    }
    numbers.record("K", f64::from(k.k));
    numbers.record("N.L", f64::from(k.n_dot_l));
    numbers.record("radicand", f64::from(k.radicand));
    fig
}

/// The interface (the lower medium shaded when `denser_below`), the unit circle and the slide's
/// formula.
fn ground(c: &mut Canvas, denser_below: bool) {
    if denser_below {
        c.fill_rect(0.0, ORIGIN.1, SIZE.0 as f32, SIZE.1 as f32 - ORIGIN.1, Rgb::PALE_BLUE);
    }
    c.line((0.0, ORIGIN.1), (SIZE.0 as f32, ORIGIN.1), Pen::solid(Rgb::BLACK, 2.0));
    c.arc(
        ORIGIN,
        UNIT,
        0.0,
        core::f32::consts::TAU,
        Pen::dashed(Rgb::LIGHT, 1.0, 4.0, 4.0),
    );
    c.text(
        (20.0, 20.0),
        "T = [K(N·L) - √(1 - K²(1 - (N·L)²))] N - K L",
        2,
        Rgb::BLACK,
        Anchor::TOP_LEFT,
    );
}

/// N and L, L's projection on N (`N·L = cos θi`), and `-K·L`, which it returns.
fn n_and_l(c: &mut Canvas, k: &Construction) -> Vec3 {
    let (n, l) = (k.n, k.l);
    c.arrow(ORIGIN, px(n), Pen::solid(Rgb::BLACK, 2.5));
    c.text(px(n * 1.06), "N", 2, Rgb::BLACK, Anchor::BOTTOM);
    c.arrow(ORIGIN, px(l), Pen::solid(Rgb::BLUE, 2.5));
    c.text(px(l * 1.08), "L", 2, Rgb::BLUE, Anchor::RIGHT);
    let foot = n * k.n_dot_l;
    c.line(px(l), px(foot), Pen::dashed(Rgb::GREY, 1.0, 5.0, 4.0));
    c.dot(px(foot), 3.5, Rgb::GREY);
    let cos_label = format!("N·L = cos θi = {:.4}", k.n_dot_l);
    c.text((px(foot).0 + 10.0, px(foot).1), &cos_label, 2, Rgb::GREY, Anchor::LEFT);
    let minus_kl = -k.k * l;
    c.arrow(ORIGIN, px(minus_kl), Pen::solid(Rgb::ORANGE, 2.5));
    c.text(px(minus_kl * 1.1), "-K L", 2, Rgb::ORANGE, Anchor::LEFT);
    minus_kl
}

/// From the tip of `-K·L`, the multiple of N that completes T, and T; or, past the critical
/// angle, "no T". Returns the lines of numbers this adds below the figure.
fn t_or_tir(c: &mut Canvas, numbers: &mut Numbers, k: &Construction, minus_kl: Vec3) -> Vec<String> {
    let Some(t) = k.t else {
        c.text(
            (px(minus_kl).0 + 10.0, px(minus_kl).1 + 20.0),
            "no T",
            2,
            Rgb::RED,
            Anchor::LEFT,
        );
        return vec!["the square root's argument is negative: total internal reflection, no T".into()];
    };
    let a = k.n_coefficient();
    c.arrow(
        px(minus_kl),
        px(minus_kl + a * k.n),
        Pen::dashed(Rgb::GREEN, 2.5, 7.0, 4.0),
    );
    let mid = px(minus_kl + 0.5 * a * k.n);
    c.text(
        (mid.0 + 10.0, mid.1),
        "[K(N·L) - √(...)] N",
        2,
        Rgb::GREEN,
        Anchor::LEFT,
    );
    c.arrow(ORIGIN, px(t), Pen::solid(Rgb::PURPLE, 3.5));
    c.text(px(t * 1.08), "T", 2, Rgb::PURPLE, Anchor::TOP);
    // T = (sin θt, -cos θt) in the plane of incidence.
    let theta_t = t.x.atan2(-t.y).to_degrees();
    numbers.record("N coefficient", f64::from(a));
    numbers.record("T.x", f64::from(t.x));
    numbers.record("T.y", f64::from(t.y));
    numbers.record("theta_t", f64::from(theta_t));
    vec![
        format!("K(N·L) - √(...) = {a:.4}"),
        format!(
            "T = ({:.4}, {:.4})   |T| = {:.4}   θt = {theta_t:.2}°",
            t.x,
            t.y,
            t.length()
        ),
    ]
}
