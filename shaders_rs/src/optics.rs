//! The optics of refraction as the lecture teaches it: Snell's law, the refraction vector, total
//! internal reflection, the exact Fresnel equations and Schlick's approximation.
//!
//! Angles are in radians, measured from the normal; `n_i` is the index of the medium the light
//! comes from, `n_t` that of the medium it enters. Every function is total on finite input and
//! never returns NaN: an incidence angle is clamped to `[0, π/2]`, and an index below
//! `f32::MIN_POSITIVE` (zero, negative) is taken as `f32::MIN_POSITIVE`.
//!
//! Accuracy, measured against an f64 evaluation of the same formulas on the same f32 inputs, a
//! million pseudo-random samples each (`tests/f64_reference.rs` prints the figures):
//!
//! | quantity | worst absolute error |
//! |---|---|
//! | `reflect` (per component) | `2.4e-7` |
//! | `refract` / lecture `T`, `k = 1 - sin²θt ≥ 0.1` | `6.4e-7` |
//! | `refract` / lecture `T`, any `k` (worst at `k = 6.5e-5`, near the critical angle) | `1.4e-5` |
//! | exact `R`, `k > 0.01` | `3.3e-6` |
//! | exact `R`, `|k| > 1e-5` (worst at `k = 4.3e-5`, where `R` climbs steeply to 1) | `4.1e-4` |
//! | Schlick `F` | `2.5e-7` |
//!
//! Near the critical angle `sqrt(k)` is ill-conditioned: the refraction error grows as about
//! `2e-7/sqrt(k)`. The worst error found is `4.1e-4`, in `R`; within `|k| ≤ 1e-5` of the
//! critical angle f32 and f64 may disagree on whether the light is totally reflected at all.

use glam::Vec3;

use crate::glsl::{clamp, dot, refract};

/// An index of refraction made safe to divide by (see the module docs).
#[inline]
fn index(n: f32) -> f32 {
    if n >= f32::MIN_POSITIVE { n } else { f32::MIN_POSITIVE }
}

/// An incidence angle clamped to `[0, π/2]`.
#[inline]
fn incidence(theta: f32) -> f32 {
    clamp(theta, 0.0, core::f32::consts::FRAC_PI_2)
}

/// How far above 1 a computed `sin θt` may be and still count as refraction at 90°: the
/// rounding of `sin(asin(n_t/n_i))·n_i/n_t` at the critical angle itself (4 ulps of 1).
const GRAZING_SLACK: f32 = 4.0 * f32::EPSILON;

/// `sin θt = (n_i / n_t)·sin θi`: the sine of the refracted angle, written so that it never
/// computes `0·∞`; `None` on total internal reflection (`sin θt > 1`, beyond rounding slack),
/// else at most 1.
#[inline]
fn snell_sine(n_i: f32, n_t: f32, theta_i: f32) -> Option<f32> {
    let sin_t = (index(n_i) * incidence(theta_i).sin()) / index(n_t);
    (sin_t <= 1.0 + GRAZING_SLACK).then_some(sin_t.min(1.0))
}

/// Snell's law `n_i·sin θi = n_t·sin θt`: the refracted angle θt, or `None` on total internal
/// reflection (`sin θt > 1`). At the critical angle itself θt is 90° (not TIR), even where
/// rounding puts the computed `sin θt` a few ulps above 1.
pub fn snell(n_i: f32, n_t: f32, theta_i: f32) -> Option<f32> {
    snell_sine(n_i, n_t, theta_i).map(f32::asin)
}

/// Snell's law backwards: the incidence angle θi that refracts into θt (light travelling from
/// `n_i` into `n_t`), or `None` when no incidence angle does (`sin θi > 1`).
pub fn snell_incident(n_i: f32, n_t: f32, theta_t: f32) -> Option<f32> {
    snell(n_t, n_i, theta_t)
}

/// The critical angle `asin(n_t / n_i)` beyond which light from `n_i` is totally reflected, or
/// `None` when `n_t ≥ n_i` (light entering a denser medium always refracts).
pub fn critical_angle(n_i: f32, n_t: f32) -> Option<f32> {
    let (n_i, n_t) = (index(n_i), index(n_t));
    (n_t < n_i).then(|| (n_t / n_i).asin())
}

/// Whether light from `n_i` meeting `n_t` at `theta_i` is totally internally reflected
/// (`(n_i / n_t)·sin θi > 1`). At the critical angle itself it is not: θt is exactly 90°.
pub fn is_total_internal_reflection(n_i: f32, n_t: f32, theta_i: f32) -> bool {
    snell(n_i, n_t, theta_i).is_none()
}

/// The lecture's refraction vector, written as on the slide:
/// `T = [K(N·L) - sqrt(1 - K²(1 - (N·L)²))]·N - K·L`, with `K = n_i / n_t`, `N` the unit normal
/// on the side of the light, `L` the unit vector from the surface toward the light.
///
/// `None` when the square root's argument is negative (total internal reflection). It equals
/// GLSL's `refract(-L, N, K)` (tested).
pub fn lecture_refraction(n: Vec3, l: Vec3, k: f32) -> Option<Vec3> {
    let n_dot_l = dot(n, l);
    let radicand = 1.0 - k * k * (1.0 - n_dot_l * n_dot_l);
    if radicand.is_nan() || radicand < 0.0 {
        return None; // total internal reflection, or overflowed input
    }
    let t = (k * n_dot_l - radicand.sqrt()) * n - k * l;
    t.is_finite().then_some(t)
}

/// GLSL's `refract(-L, N, K)`, the built-in form of [`lecture_refraction`] (`vec3(0)` on TIR).
pub fn glsl_refraction(n: Vec3, l: Vec3, k: f32) -> Vec3 {
    refract(-l, n, k)
}

/// The Fresnel reflectances at one interface and incidence angle.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct FresnelTerms {
    /// `Rs`: reflectance of light polarized perpendicular to the plane of incidence (s).
    pub rs: f32,
    /// `Rp`: reflectance of light polarized parallel to the plane of incidence (p).
    pub rp: f32,
    /// `R = (Rs + Rp) / 2`: reflectance of unpolarized light.
    pub r: f32,
    /// `T = 1 - R`: transmittance of unpolarized light.
    pub t: f32,
}

impl FresnelTerms {
    /// The terms from `Rs` and `Rp`: `R = (Rs + Rp)/2`, `T = 1 - R`.
    pub fn from_rs_rp(rs: f32, rp: f32) -> Self {
        let r = 0.5 * (rs + rp);
        Self { rs, rp, r, t: 1.0 - r }
    }

    /// Total internal reflection: everything is reflected (`R = 1`, `T = 0`).
    pub const TOTAL: Self = Self {
        rs: 1.0,
        rp: 1.0,
        r: 1.0,
        t: 0.0,
    };
}

/// Below this incidence angle the angle forms, `0/0` at normal incidence, take their limit.
/// The limit differs from the true value by `O(θ²)`, below `1e-12` here.
const NORMAL_INCIDENCE: f32 = 1e-6;

/// The normal-incidence reflectance `((n_i - n_t)/(n_i + n_t))²`, where `Rs = Rp`: the limit of
/// the angle forms as `θi → 0` (their ratio `θt/θi → n_i/n_t`).
pub fn normal_incidence_reflectance(n_i: f32, n_t: f32) -> f32 {
    let (n_i, n_t) = (index(n_i), index(n_t));
    let r = (n_i - n_t) / (n_i + n_t);
    r * r
}

/// `Rs = sin²(θi - θt) / sin²(θi + θt)`, the angle form; 1 on total internal reflection and the
/// limit [`normal_incidence_reflectance`] at normal incidence.
pub fn rs_angle_form(n_i: f32, n_t: f32, theta_i: f32) -> f32 {
    let theta_i = incidence(theta_i);
    let Some(theta_t) = snell(n_i, n_t, theta_i) else {
        return 1.0;
    };
    if theta_i < NORMAL_INCIDENCE {
        return normal_incidence_reflectance(n_i, n_t);
    }
    let ratio = (theta_i - theta_t).sin() / (theta_i + theta_t).sin();
    (ratio * ratio).min(1.0)
}

/// `Rp = tan²(θi - θt) / tan²(θi + θt)`, the angle form; 1 on total internal reflection and the
/// limit [`normal_incidence_reflectance`] at normal incidence. At Brewster's angle
/// (`θi + θt = 90°`) the denominator is huge and `Rp ≈ 0`.
pub fn rp_angle_form(n_i: f32, n_t: f32, theta_i: f32) -> f32 {
    let theta_i = incidence(theta_i);
    let Some(theta_t) = snell(n_i, n_t, theta_i) else {
        return 1.0;
    };
    if theta_i < NORMAL_INCIDENCE {
        return normal_incidence_reflectance(n_i, n_t);
    }
    let ratio = (theta_i - theta_t).tan() / (theta_i + theta_t).tan();
    (ratio * ratio).min(1.0)
}

/// `(cos θi, cos θt)` for light from `n_i` into `n_t`, or `None` on total internal reflection.
fn cosines(n_i: f32, n_t: f32, theta_i: f32) -> Option<(f32, f32)> {
    let sin_t = snell_sine(n_i, n_t, theta_i)?;
    // cos(π/2) is -4e-8 in f32: clamp, or a grazing R would exceed 1.
    Some((incidence(theta_i).cos().max(0.0), (1.0 - sin_t * sin_t).sqrt()))
}

/// `((a - b) / (a + b))²` for `a, b ≥ 0`; 1 when both are 0 (the grazing limit).
#[inline]
fn squared_ratio(a: f32, b: f32) -> f32 {
    let sum = a + b;
    if sum > 0.0 {
        let r = (a - b) / sum;
        r * r
    } else {
        1.0
    }
}

/// `Rs = ((n_i cos θi - n_t cos θt) / (n_i cos θi + n_t cos θt))²`, the index form; 1 on total
/// internal reflection.
pub fn rs_index_form(n_i: f32, n_t: f32, theta_i: f32) -> f32 {
    let Some((cos_i, cos_t)) = cosines(n_i, n_t, theta_i) else {
        return 1.0;
    };
    let (n_i, n_t) = (index(n_i), index(n_t));
    squared_ratio(n_i * cos_i, n_t * cos_t)
}

/// `Rp = ((n_i cos θt - n_t cos θi) / (n_i cos θt + n_t cos θi))²`, the index form; 1 on total
/// internal reflection.
pub fn rp_index_form(n_i: f32, n_t: f32, theta_i: f32) -> f32 {
    let Some((cos_i, cos_t)) = cosines(n_i, n_t, theta_i) else {
        return 1.0;
    };
    let (n_i, n_t) = (index(n_i), index(n_t));
    squared_ratio(n_i * cos_t, n_t * cos_i)
}

/// The exact Fresnel terms (index forms) for light from `n_i` into `n_t` at `theta_i`;
/// [`FresnelTerms::TOTAL`] beyond the critical angle.
pub fn fresnel_exact(n_i: f32, n_t: f32, theta_i: f32) -> FresnelTerms {
    if is_total_internal_reflection(n_i, n_t, theta_i) {
        return FresnelTerms::TOTAL;
    }
    FresnelTerms::from_rs_rp(rs_index_form(n_i, n_t, theta_i), rp_index_form(n_i, n_t, theta_i))
}

/// Schlick's reflectance at normal incidence, `f = (1 - n1/n2)² / (1 + n1/n2)²`.
pub fn schlick_f0(n1: f32, n2: f32) -> f32 {
    let ratio = index(n1) / index(n2);
    let r = (1.0 - ratio) / (1.0 + ratio);
    (r * r).min(1.0)
}

/// Schlick's approximation `F = f + (1 - f)(1 - V·N)^5` of the unpolarized reflectance, light
/// from `n1` into `n2`, `V·N` the cosine of the incidence angle (clamped to `[0, 1]`).
///
/// Its worst error against the exact unpolarized reflectance, air (20 °C) into each material of
/// the table, over incidence angles 0°..90° in f64 (`schlick_max_error_per_material` measures
/// them), always near grazing incidence:
///
/// | air into | max error | at |
/// |---|---|---|
/// | water (1.33) | 0.0600 | 83.8° |
/// | fused quartz (1.46) | 0.0389 | 84.8° |
/// | crown glass (1.52) | 0.0345 | 85.1° |
/// | dense flint glass (1.66) | 0.0316 | 85.4° |
/// | vacuum (1.0) | 0.8091 | 88.0° |
/// | air (1.0003) | 0.9999 | → 90° |
///
/// Schlick fails where there is (almost) no interface: into vacuum, a less dense medium, the
/// exact `R` climbs to 1 at the critical angle 88.6°, which Schlick ignores; into the same medium
/// the exact `R` is 0 everywhere while Schlick's `(1 - V·N)^5` still goes to 1 at grazing.
pub fn schlick(n1: f32, n2: f32, v_dot_n: f32) -> f32 {
    let f = schlick_f0(n1, n2);
    let c = clamp(v_dot_n, 0.0, 1.0);
    f + (1.0 - f) * (1.0 - c).powi(5)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::materials::{AIR, MATERIALS};
    use core::f32::consts::FRAC_PI_2;

    #[test]
    fn snell_round_trips() {
        let theta_t = snell(1.0, 1.5, 0.5).unwrap();
        let back = snell_incident(1.0, 1.5, theta_t).unwrap();
        assert!((back - 0.5).abs() < 1e-6);
    }

    #[test]
    fn critical_angle_only_from_the_denser_side() {
        assert_eq!(critical_angle(1.0, 1.5), None);
        let c = critical_angle(1.5, 1.0).unwrap();
        assert!((c - (1.0f32 / 1.5).asin()).abs() < 1e-7);
        assert!(!is_total_internal_reflection(1.5, 1.0, c - 1e-4));
        assert!(is_total_internal_reflection(1.5, 1.0, c + 1e-4));
    }

    #[test]
    fn lecture_vector_is_glsl_refract_of_minus_l() {
        let n = Vec3::Y;
        let l = Vec3::new(0.6, 0.8, 0.0);
        let t = lecture_refraction(n, l, 1.0 / 1.5).unwrap();
        assert!((t - glsl_refraction(n, l, 1.0 / 1.5)).length() < 1e-6);
        assert!(lecture_refraction(n, l, 1.5 / 0.5).is_none());
    }

    #[test]
    fn normal_incidence_glass_reflects_four_percent() {
        let r = fresnel_exact(1.0, 1.5, 0.0);
        assert!((r.r - 0.04).abs() < 1e-6, "{r:?}");
        assert_eq!(rs_angle_form(1.0, 1.5, 0.0), rp_angle_form(1.0, 1.5, 0.0));
        assert!((rs_angle_form(1.0, 1.5, 0.0) - 0.04).abs() < 1e-6);
    }

    #[test]
    fn brewster_angle_has_no_p_reflection() {
        let brewster = 1.5f32.atan();
        assert!(rp_index_form(1.0, 1.5, brewster) < 1e-10);
        assert!(rp_angle_form(1.0, 1.5, brewster) < 1e-10);
    }

    #[test]
    fn grazing_reflects_everything() {
        let r = fresnel_exact(1.0, 1.5, FRAC_PI_2);
        assert!((r.r - 1.0).abs() < 1e-6, "{r:?}");
        assert!((schlick(1.0, 1.5, 0.0) - 1.0).abs() < 1e-6);
    }

    /// The worst `|Schlick - exact|` over `[0°, 90°]`, in f64, light from `n1` into `n2`.
    fn schlick_max_error(n1: f64, n2: f64) -> (f64, f64) {
        let mut worst = (0f64, 0f64);
        for step in 0..=90_000 {
            let theta = step as f64 / 90_000.0 * std::f64::consts::FRAC_PI_2;
            let (ci, st) = (theta.cos(), n1 / n2 * theta.sin());
            let ct = (1.0 - st * st).max(0.0).sqrt();
            let rs = ((n1 * ci - n2 * ct) / (n1 * ci + n2 * ct)).powi(2);
            let rp = ((n1 * ct - n2 * ci) / (n1 * ct + n2 * ci)).powi(2);
            let exact = if st > 1.0 { 1.0 } else { 0.5 * (rs + rp) };
            let f = ((1.0 - n1 / n2) / (1.0 + n1 / n2)).powi(2);
            let error = (f + (1.0 - f) * (1.0 - ci).powi(5) - exact).abs();
            if error > worst.0 {
                worst = (error, theta.to_degrees());
            }
        }
        worst
    }

    #[test]
    fn schlick_max_error_per_material() {
        // The figures documented on `schlick`, air (20 °C) into each material of the table.
        let documented = [0.8091, 0.9999, 0.0600, 0.0389, 0.0345, 0.0316];
        for (m, expected) in MATERIALS.into_iter().zip(documented) {
            let (worst, at) = schlick_max_error(AIR.index as f64, m.index as f64);
            println!("Schlick max error, air -> {}: {worst:.4} at {at:.1}°", m.name);
            assert!(
                (worst - expected).abs() < 1e-4,
                "{}: {worst} (documented {expected})",
                m.name
            );
        }
    }
}
