//! `snell`: light meeting one interface. The incident ray, the reflected ray (`θr = θi`) and the
//! refracted ray at `θt` from [`optics::snell`], each with its angle from the normal, and the
//! share of light each carries from [`optics::fresnel_exact`] (`R`, `T`). Past the critical angle
//! ([`optics::critical_angle`]) there is no refracted ray: the reflection is drawn as total
//! internal reflection and labelled so.

use prism_shaders::materials::Material;
use prism_shaders::optics;

use crate::Figure;
use crate::canvas::{Anchor, Canvas, Pen, Pt, Rgb};
use crate::plot::legend;

/// The image size.
const SIZE: (u32, u32) = (800, 600);
/// Where the rays meet the interface.
const HIT: Pt = (400.0, 300.0);
/// The drawn length of each ray.
const RAY: f32 = 230.0;

/// The point `RAY` pixels from the hit point at screen angle `a` (degrees, counter-clockwise from +x).
fn along(a_deg: f32, len: f32) -> Pt {
    let a = a_deg.to_radians();
    (HIT.0 + len * a.cos(), HIT.1 - len * a.sin())
}

/// An angle arc between the normal at screen angle `normal` and the ray at `ray` (degrees),
/// with its label just past the ray, on the side away from the normal.
fn angle_arc(c: &mut Canvas, normal: f32, ray: f32, radius: f32, label: &str, color: Rgb) {
    c.arc(
        HIT,
        radius,
        normal.min(ray).to_radians(),
        normal.max(ray).to_radians(),
        Pen::solid(color, 1.5),
    );
    let beyond = ray + 8.0f32.copysign(ray - normal);
    let at = along(beyond, radius + 20.0);
    let anchor = if beyond.to_radians().cos() < 0.0 {
        Anchor::RIGHT
    } else {
        Anchor::LEFT
    };
    c.text(at, label, 2, color, anchor);
}

/// The figure: light from `from` into `to` at `angle_deg` (clamped to 0..=90).
pub fn draw(from: Material, to: Material, angle_deg: f32) -> Figure {
    let theta_i = if angle_deg.is_finite() {
        angle_deg.clamp(0.0, 90.0)
    } else {
        0.0
    };
    let (n1, n2) = (from.index, to.index);
    let refracted = optics::snell(n1, n2, theta_i.to_radians()).map(f32::to_degrees);
    let critical = optics::critical_angle(n1, n2).map(f32::to_degrees);
    let terms = optics::fresnel_exact(n1, n2, theta_i.to_radians());

    let mut fig = Figure::new(Canvas::new(SIZE.0, SIZE.1));
    media(&mut fig.canvas, from, to);
    if let Some(tc) = critical {
        critical_ray(&mut fig.canvas, tc);
    }
    rays(&mut fig.canvas, (n1, n2), theta_i, refracted, critical, &terms);

    let numbers = &mut fig.numbers;
    numbers.record("theta_i", f64::from(theta_i));
    numbers.record("theta_r", f64::from(theta_i));
    if let Some(theta_t) = refracted {
        numbers.record("theta_t", f64::from(theta_t));
    }
    if let Some(tc) = critical {
        numbers.record("critical angle", f64::from(tc));
    }
    numbers.record("R", f64::from(terms.r));
    numbers.record("T", f64::from(terms.t));
    fig
}

/// The two media (the denser one shaded), the interface, the normal and the title.
fn media(c: &mut Canvas, from: Material, to: Material) {
    if to.index > from.index {
        c.fill_rect(0.0, HIT.1, SIZE.0 as f32, SIZE.1 as f32 - HIT.1, Rgb::PALE_BLUE);
    } else if from.index > to.index {
        c.fill_rect(0.0, 0.0, SIZE.0 as f32, HIT.1, Rgb::PALE_BLUE);
    }
    c.line((0.0, HIT.1), (SIZE.0 as f32, HIT.1), Pen::solid(Rgb::BLACK, 2.0));
    c.line(
        along(90.0, 240.0),
        along(270.0, 240.0),
        Pen::dashed(Rgb::GREY, 1.5, 8.0, 6.0),
    );
    c.text((HIT.0 + 8.0, HIT.1 - 232.0), "normal", 2, Rgb::GREY, Anchor::TOP_LEFT);
    c.text(
        (20.0, 20.0),
        "Snell's law: n1 sin θi = n2 sin θt",
        3,
        Rgb::BLACK,
        Anchor::TOP_LEFT,
    );
    let top = format!("{}  n1 = {}", from.name, from.index);
    let bottom = format!("{}  n2 = {}", to.name, to.index);
    c.text((20.0, HIT.1 - 14.0), &top, 2, Rgb::BLACK, Anchor(0.0, 1.0));
    c.text((20.0, HIT.1 + 14.0), &bottom, 2, Rgb::BLACK, Anchor::TOP_LEFT);
}

/// The critical angle `tc` (degrees): the incidence beyond which all light reflects.
fn critical_ray(c: &mut Canvas, tc: f32) {
    c.line(
        along(90.0 + tc, 0.0),
        along(90.0 + tc, RAY),
        Pen::dashed(Rgb::RED, 1.0, 4.0, 4.0),
    );
    c.text(
        along(90.0 + tc, RAY + 8.0),
        &format!("θc = {tc:.1}°"),
        2,
        Rgb::RED,
        Anchor::RIGHT,
    );
}

/// Incident, reflected and (unless TIR) refracted rays, with their angles from the normal, the
/// equation or the TIR line at the bottom, and the legend with `R` and `T`.
fn rays(
    c: &mut Canvas,
    (n1, n2): (f32, f32),
    theta_i: f32,
    refracted: Option<f32>,
    critical: Option<f32>,
    terms: &optics::FresnelTerms,
) {
    let (incident, reflected) = (Rgb::BLUE, if refracted.is_some() { Rgb::ORANGE } else { Rgb::RED });
    c.arrow(along(90.0 + theta_i, RAY), HIT, Pen::solid(incident, 3.0));
    c.arrow(HIT, along(90.0 - theta_i, RAY), Pen::solid(reflected, 3.0));
    angle_arc(c, 90.0, 90.0 + theta_i, 70.0, &format!("θi = {theta_i:.1}°"), incident);
    angle_arc(c, 90.0, 90.0 - theta_i, 90.0, &format!("θr = {theta_i:.1}°"), reflected);
    let bottom_line = match refracted {
        Some(theta_t) => {
            c.arrow(HIT, along(270.0 + theta_t, RAY), Pen::solid(Rgb::GREEN, 3.0));
            angle_arc(
                c,
                270.0,
                270.0 + theta_t,
                70.0,
                &format!("θt = {theta_t:.1}°"),
                Rgb::GREEN,
            );
            format!("{n1} · sin {theta_i:.1}° = {n2} · sin {theta_t:.1}°")
        }
        None => {
            let tc = critical.unwrap_or(90.0);
            format!("total internal reflection: θi = {theta_i:.1}° > θc = {tc:.1}°")
        }
    };
    c.text(
        (20.0, SIZE.1 as f32 - 20.0),
        &bottom_line,
        2,
        Rgb::BLACK,
        Anchor(0.0, 1.0),
    );
    let r_label = format!("reflected  R = {:.4}", terms.r);
    let t_label = format!("refracted  T = {:.4}", terms.t);
    let mut entries = vec![
        ("incident", Pen::solid(incident, 3.0)),
        (r_label.as_str(), Pen::solid(reflected, 3.0)),
    ];
    if refracted.is_some() {
        entries.push((t_label.as_str(), Pen::solid(Rgb::GREEN, 3.0)));
    }
    legend(c, (20.0, 360.0), 2, &entries);
}
