//! The optics of refraction as the lecture teaches it: Snell's law, the refraction vector, total
//! internal reflection, the exact Fresnel equations and Schlick's approximation.
//!
//! Angles are in radians, measured from the normal; `n_i` is the index of the medium the light
//! comes from, `n_t` that of the medium it enters. Every function is total and never returns NaN:
//! an incidence angle is clamped to `[0, π/2]` (NaN counts as 0), and an index below
//! `f32::MIN_POSITIVE` (zero, negative, NaN) is taken as `f32::MIN_POSITIVE`, one above
//! `f32::MAX` (∞) as `f32::MAX`.
//!
//! ## Exact in f32
//!
//! [`snell`], [`critical_angle`], the Fresnel terms ([`fresnel_exact`] and its index forms) and
//! [`schlick`] take f32 and return f32, but compute in f64 in forms without cancellation and
//! round once: on the sweep of `tests/exact_reference.rs` (critical angle ± 1e-4 .. 1e-7 rad and
//! ± 8 ulps, grazing, Brewster's angle, indices 1, 1.0003 and the table's, against 192-bit
//! references) every result is within 0.5 ulp of the exact value at its f32 inputs, that is
//! correctly rounded. Evaluated in f32, the same formulas are far off exactly where the lecture
//! looks:
//!
//! - `cos θt = sqrt(1 - sin²θt)` one microradian from the critical angle keeps a digit or two of
//!   `1 - sin²θt ≈ 2e-6` (`R` was 0.02 off). Here `1 - sin²θt = (1 - sin θt)(1 + sin θt)` with
//!   `1 - sin θt = (n_t - n_i·sin θi)/n_t`, the numerator formed in double-double (`sin_dd`),
//!   since it cancels to the last digits of `sin θi` even in f64.
//! - `asin(n_t/n_i)` near 1 multiplies the rounding of `n_t/n_i` by `1/cos θc` (40 for air
//!   against 1.0003: 1.1e-6 rad in f32). Here `θc = atan2(n_t, sqrt((n_i - n_t)(n_i + n_t)))`.
//! - `n_i cos θi - n_t cos θt` cancels for close indices, to rounding noise for equal ones, where
//!   `Rs` is exactly 0: by Snell's law it is `(n_i² - n_t²)/(n_i cos θi + n_t cos θt)`. `Rp`'s
//!   difference likewise, with a factor that vanishes at Brewster's angle (formed in
//!   double-double); `T = 1 - R` from the transmittance formulas, which do not cancel near `R = 1`.
//!
//! The refraction vectors ([`lecture_refraction`], [`glsl_refraction`]) stay in f32 on purpose:
//! they are the shader's arithmetic, as a GPU does it (`tests/f64_reference.rs` measures them):
//!
//! | quantity | worst error |
//! |---|---|
//! | `refract` / lecture `T`, `k = 1 - sin²θt ≥ 0.1` | `6.4e-7` |
//! | `refract` / lecture `T`, any `k` (worst at `k = 6.5e-5`, near the critical angle) | `1.4e-5` |
//!
//! Near the critical angle `sqrt(k)` is ill-conditioned: the refraction error grows as about
//! `2e-7/sqrt(k)`.

use glam::Vec3;

use crate::glsl::{dot, refract};

/// π/2 in f64, the largest incidence angle.
const FRAC_PI_2: f64 = core::f64::consts::FRAC_PI_2;

/// An index of refraction made safe to divide by (see the module docs), in f64.
#[inline]
fn index(n: f32) -> f64 {
    if n >= f32::MIN_POSITIVE {
        f64::from(n.min(f32::MAX))
    } else {
        f64::from(f32::MIN_POSITIVE)
    }
}

/// An incidence angle clamped to `[0, π/2]` (NaN as 0), in f64.
#[inline]
fn incidence(theta: f32) -> f64 {
    let theta = f64::from(theta);
    if theta > 0.0 { theta.min(FRAC_PI_2) } else { 0.0 }
}

/// Light crossing one interface, in f64: the indices, `sin θi` and the cosines of both angles.
#[derive(Clone, Copy, Debug)]
struct Crossing {
    n_i: f64,
    n_t: f64,
    /// `sin θi` in double-double, for the differences that cancel.
    sin_i_dd: Dd,
    cos_i: f64,
    sin_t: f64,
    cos_t: f64,
}

/// The crossing of light from `n_i` into `n_t` at `theta_i`, or `None` on total internal
/// reflection (beyond the critical angle as [`critical_angle`] rounds it).
fn crossing(n_i: f32, n_t: f32, theta_i: f32) -> Option<Crossing> {
    if is_total_internal_reflection(n_i, n_t, theta_i) {
        return None;
    }
    let (n_i, n_t, theta_i) = (index(n_i), index(n_t), incidence(theta_i));
    // At 90° exactly (f64's π/2 is 6e-17 short of it) cos θi is 0, so grazing light is all reflected.
    let (sin_i, cos_i) = if theta_i < FRAC_PI_2 {
        theta_i.sin_cos()
    } else {
        (1.0, 0.0)
    };
    // Snell: sin θt = (n_i / n_t)·sin θi, at most 1 (at and just below the rounded critical angle
    // the exact value may be a hair above 1: the light leaves at 90°).
    let sin_t = (n_i * sin_i / n_t).min(1.0);
    // cos²θt = (1 - sin θt)(1 + sin θt) with 1 - sin θt = (n_t - n_i·sin θi)/n_t: near the critical
    // angle the numerator cancels to the last digits of sin θi, so it is formed in double-double.
    let sin_i_dd = if theta_i < FRAC_PI_2 {
        sin_dd(theta_i)
    } else {
        (1.0, 0.0)
    };
    let gap = dd_sub((n_t, 0.0), dd_mul((n_i, 0.0), sin_i_dd)).0.max(0.0) / n_t;
    let cos_t = if sin_t < 1.0 { (gap * (1.0 + sin_t)).sqrt() } else { 0.0 };
    Some(Crossing {
        n_i,
        n_t,
        sin_i_dd,
        cos_i: cos_i.max(0.0),
        sin_t,
        cos_t,
    })
}

impl Crossing {
    /// `Rs = ((n_i cos θi - n_t cos θt) / (n_i cos θi + n_t cos θt))²`, with the difference
    /// written as `(n_i² - n_t²) / (n_i cos θi + n_t cos θt)` (Snell's law: the squares of the two
    /// terms differ by `n_i² - n_t²`), so close indices do not cancel and equal ones give 0.
    fn rs(&self) -> f64 {
        if self.n_i == self.n_t {
            return 0.0; // no interface: nothing is reflected, even at grazing incidence (0/0 there)
        }
        let sum = self.n_i * self.cos_i + self.n_t * self.cos_t;
        if self.sin_t >= 1.0 || sum <= 0.0 {
            return 1.0; // grazing, or leaving at 90°: everything is reflected
        }
        let difference = (self.n_i - self.n_t) * (self.n_i + self.n_t) / sum;
        (difference / sum).powi(2).min(1.0)
    }

    /// `Rp = ((n_i cos θt - n_t cos θi) / (n_i cos θt + n_t cos θi))²`, with the difference
    /// written as `(n_i² - n_t²)·g / (n_t²·(n_i cos θt + n_t cos θi))` (Snell's law again), where
    /// `g = n_t² - (n_i² + n_t²)·sin²θi` vanishes at Brewster's angle. Near that zero `g` cancels
    /// to the last digit of `sin θi` in f64, so `g` is summed in double-double ([`sin_dd`]).
    fn rp(&self) -> f64 {
        if self.n_i == self.n_t {
            return 0.0;
        }
        let sum = self.n_i * self.cos_t + self.n_t * self.cos_i;
        if self.sin_t >= 1.0 || sum <= 0.0 {
            return 1.0;
        }
        let (n_i2, n_t2) = (two_product(self.n_i, self.n_i), two_product(self.n_t, self.n_t));
        let sin_i = self.sin_i_dd;
        let g = dd_sub(n_t2, dd_mul(dd_add(n_i2, n_t2), dd_mul(sin_i, sin_i))).0;
        let difference = (self.n_i - self.n_t) * (self.n_i + self.n_t) * g / (self.n_t * self.n_t * sum);
        (difference / sum).powi(2).min(1.0)
    }

    /// `T = 1 - R`, as the transmittances `Ts = 4ab/(a + b)²` (`a = n_i cos θi`,
    /// `b = n_t cos θt`) and `Tp` (the same with `a = n_i cos θt`, `b = n_t cos θi`) average: no
    /// cancellation where `R` is close to 1.
    fn t(&self) -> f64 {
        if self.n_i == self.n_t {
            return 1.0;
        }
        let transmittance = |a: f64, b: f64| {
            let sum = a + b;
            if sum > 0.0 {
                (4.0 * a * b / (sum * sum)).min(1.0)
            } else {
                0.0
            }
        };
        let ts = transmittance(self.n_i * self.cos_i, self.n_t * self.cos_t);
        let tp = transmittance(self.n_i * self.cos_t, self.n_t * self.cos_i);
        0.5 * (ts + tp)
    }
}

/// Snell's law `n_i·sin θi = n_t·sin θt`: the refracted angle θt, or `None` on total internal
/// reflection (`θi` beyond [`critical_angle`]). At the critical angle itself (as rounded to f32)
/// θt is 90°, not TIR. Computed as `atan2(sin θt, cos θt)` in f64 (see the module docs).
pub fn snell(n_i: f32, n_t: f32, theta_i: f32) -> Option<f32> {
    crossing(n_i, n_t, theta_i).map(|c| c.sin_t.atan2(c.cos_t) as f32)
}

/// Snell's law backwards: the incidence angle θi that refracts into θt (light travelling from
/// `n_i` into `n_t`), or `None` when no incidence angle does (`sin θi > 1`).
pub fn snell_incident(n_i: f32, n_t: f32, theta_t: f32) -> Option<f32> {
    snell(n_t, n_i, theta_t)
}

/// The critical angle `asin(n_t / n_i)` beyond which light from `n_i` is totally reflected, or
/// `None` when `n_t ≥ n_i` (light entering a denser medium always refracts). Computed as
/// `atan2(n_t, sqrt((n_i - n_t)(n_i + n_t)))` in f64: `asin` of the rounded ratio is
/// ill-conditioned for close indices (see the module docs).
pub fn critical_angle(n_i: f32, n_t: f32) -> Option<f32> {
    let (n_i, n_t) = (index(n_i), index(n_t));
    (n_t < n_i).then(|| n_t.atan2(((n_i - n_t) * (n_i + n_t)).sqrt()) as f32)
}

/// Whether light from `n_i` meeting `n_t` at `theta_i` is totally internally reflected: `theta_i`
/// (clamped) beyond [`critical_angle`]. At the critical angle itself it is not: θt is 90°.
pub fn is_total_internal_reflection(n_i: f32, n_t: f32, theta_i: f32) -> bool {
    critical_angle(n_i, n_t).is_some_and(|c| incidence(theta_i) > f64::from(c))
}

/// The lecture's refraction vector, written as on the slide:
/// `T = [K(N·L) - sqrt(1 - K²(1 - (N·L)²))]·N - K·L`, with `K = n_i / n_t`, `N` the unit normal
/// on the side of the light, `L` the unit vector from the surface toward the light.
///
/// `None` when the square root's argument is negative (total internal reflection). It equals
/// GLSL's `refract(-L, N, K)` (tested). In f32, as the shader computes it.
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
const NORMAL_INCIDENCE: f64 = 1e-6;

/// The normal-incidence reflectance `((n_i - n_t)/(n_i + n_t))²`, where `Rs = Rp`: the limit of
/// the angle forms as `θi → 0` (their ratio `θt/θi → n_i/n_t`).
pub fn normal_incidence_reflectance(n_i: f32, n_t: f32) -> f32 {
    let (n_i, n_t) = (index(n_i), index(n_t));
    ((n_i - n_t) / (n_i + n_t)).powi(2) as f32
}

/// `Rs = sin²(θi - θt) / sin²(θi + θt)`, the angle form; 1 on total internal reflection and the
/// limit [`normal_incidence_reflectance`] at normal incidence.
pub fn rs_angle_form(n_i: f32, n_t: f32, theta_i: f32) -> f32 {
    angle_form(n_i, n_t, theta_i, f64::sin)
}

/// `Rp = tan²(θi - θt) / tan²(θi + θt)`, the angle form; 1 on total internal reflection and the
/// limit [`normal_incidence_reflectance`] at normal incidence. At Brewster's angle
/// (`θi + θt = 90°`) the denominator is huge and `Rp ≈ 0`.
pub fn rp_angle_form(n_i: f32, n_t: f32, theta_i: f32) -> f32 {
    angle_form(n_i, n_t, theta_i, f64::tan)
}

/// `(f(θi - θt) / f(θi + θt))²` (in f64), 1 on TIR, the normal-incidence limit near 0.
fn angle_form(n_i: f32, n_t: f32, theta_i: f32, f: fn(f64) -> f64) -> f32 {
    let Some(c) = crossing(n_i, n_t, theta_i) else {
        return 1.0;
    };
    let (theta_i, theta_t) = (incidence(theta_i), c.sin_t.atan2(c.cos_t));
    if theta_i < NORMAL_INCIDENCE {
        return normal_incidence_reflectance(n_i, n_t);
    }
    let ratio = f(theta_i - theta_t) / f(theta_i + theta_t);
    if ratio.is_finite() {
        ratio.powi(2).min(1.0) as f32
    } else {
        1.0
    }
}

/// `Rs = ((n_i cos θi - n_t cos θt) / (n_i cos θi + n_t cos θt))²`, the index form; 1 on total
/// internal reflection. Exact in f32 (see the module docs).
pub fn rs_index_form(n_i: f32, n_t: f32, theta_i: f32) -> f32 {
    crossing(n_i, n_t, theta_i).map_or(1.0, |c| c.rs() as f32)
}

/// `Rp = ((n_i cos θt - n_t cos θi) / (n_i cos θt + n_t cos θi))²`, the index form; 1 on total
/// internal reflection. Exact in f32 (see the module docs).
pub fn rp_index_form(n_i: f32, n_t: f32, theta_i: f32) -> f32 {
    crossing(n_i, n_t, theta_i).map_or(1.0, |c| c.rp() as f32)
}

/// The exact Fresnel terms (index forms) for light from `n_i` into `n_t` at `theta_i`;
/// [`FresnelTerms::TOTAL`] beyond the critical angle. Each term is computed in f64 and rounded
/// once: `R = (Rs + Rp)/2`, and `T = 1 - R` from the transmittance formulas (see the module docs).
pub fn fresnel_exact(n_i: f32, n_t: f32, theta_i: f32) -> FresnelTerms {
    let Some(c) = crossing(n_i, n_t, theta_i) else {
        return FresnelTerms::TOTAL;
    };
    let (rs, rp) = (c.rs(), c.rp());
    let r = 0.5 * (rs + rp);
    FresnelTerms {
        rs: rs as f32,
        rp: rp as f32,
        r: r as f32,
        t: c.t() as f32,
    }
}

/// Schlick's `f = (1 - n1/n2)² / (1 + n1/n2)²` in f64, written `((n2 - n1)/(n2 + n1))²`.
fn schlick_f0_64(n1: f32, n2: f32) -> f64 {
    let (n1, n2) = (index(n1), index(n2));
    ((n2 - n1) / (n2 + n1)).powi(2).min(1.0)
}

/// Schlick's reflectance at normal incidence, `f = (1 - n1/n2)² / (1 + n1/n2)²`.
pub fn schlick_f0(n1: f32, n2: f32) -> f32 {
    schlick_f0_64(n1, n2) as f32
}

/// Schlick's approximation `F = f + (1 - f)(1 - V·N)^5` of the unpolarized reflectance, light
/// from `n1` into `n2`, `V·N` the cosine of the incidence angle (clamped to `[0, 1]`, NaN as 0);
/// in f64, rounded once.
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
    let f = schlick_f0_64(n1, n2);
    let c = f64::from(v_dot_n);
    let c = if c > 0.0 { c.min(1.0) } else { 0.0 };
    (f + (1.0 - f) * (1.0 - c).powi(5)) as f32
}

/// A double-double number `hi + lo` (`|lo| ≤ ulp(hi)/2`): about 32 significant digits.
type Dd = (f64, f64);

/// `a + b` exactly, as a double-double (Knuth's two-sum).
#[inline]
fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `a·b` exactly, as a double-double (Dekker's product: each factor split in two 26-bit halves).
#[inline]
fn two_product(a: f64, b: f64) -> Dd {
    let split = |x: f64| {
        let c = 134_217_729.0 * x; // 2^27 + 1
        let hi = c - (c - x);
        (hi, x - hi)
    };
    let p = a * b;
    let ((ah, al), (bh, bl)) = (split(a), split(b));
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

/// `hi + lo` with `lo` folded into range.
#[inline]
fn renormalize(hi: f64, lo: f64) -> Dd {
    let s = hi + lo;
    (s, lo - (s - hi))
}

fn dd_add(a: Dd, b: Dd) -> Dd {
    let (s, e) = two_sum(a.0, b.0);
    renormalize(s, e + a.1 + b.1)
}

fn dd_sub(a: Dd, b: Dd) -> Dd {
    dd_add(a, (-b.0, -b.1))
}

fn dd_mul(a: Dd, b: Dd) -> Dd {
    let (p, e) = two_product(a.0, b.0);
    renormalize(p, e + a.0 * b.1 + a.1 * b.0)
}

/// `sin x` for `0 ≤ x ≤ π/2` in double-double (error below 1e-31): the Taylor series
/// `x - x³/3! + x⁵/5! - …`, summed until its terms fall below 1e-34 (at most 18 terms).
fn sin_dd(x: f64) -> Dd {
    let x2 = two_product(x, x);
    let (mut term, mut sum) = ((x, 0.0), (x, 0.0));
    for k in 1..=20 {
        // term·x² / ((2k)(2k + 1)), negated: the divisor is exact, the quotient refined once.
        let t = dd_mul(term, x2);
        let d = f64::from(2 * k * (2 * k + 1));
        let q = t.0 / d;
        let (p, e) = two_product(q, d);
        let r = ((t.0 - p) - e + t.1) / d;
        term = renormalize(-q, -r);
        sum = dd_add(sum, term);
        if term.0.abs() < 1e-34 {
            break;
        }
    }
    sum
}

#[cfg(test)]
mod tests;
