//! GLSL's built-ins (GLSL 4.60 §8.5) in f64, with the definitions prism gives the cases GLSL
//! leaves undefined: `normalize(0) = 0`, `pow(x < 0, y) = 0`, and `refract` returning `vec3(0)`
//! on total internal reflection. Each is the formula of the specification written once more, in
//! f64; the tests hold them to prism-shaders' f32 forms within a few f32 ulps.

use glam::DVec3;

/// `dot(x, y)`.
#[inline]
pub fn dot(x: DVec3, y: DVec3) -> f64 {
    x.dot(y)
}

/// `normalize(v) = v / length(v)`; `vec3(0)` for a zero or non-finite `v`.
#[inline]
pub fn normalize(v: DVec3) -> DVec3 {
    let length = v.length();
    if length > 0.0 && length.is_finite() {
        v / length
    } else {
        DVec3::ZERO
    }
}

/// `reflect(I, N) = I - 2·dot(N, I)·N`.
#[inline]
pub fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * dot(n, i) * n
}

/// `refract(I, N, eta)`: `k = 1 - eta²·(1 - dot(N, I)²)`; `vec3(0)` when `k < 0`, else
/// `eta·I - (eta·dot(N, I) + sqrt(k))·N`.
#[inline]
pub fn refract(i: DVec3, n: DVec3, eta: f64) -> DVec3 {
    let n_dot_i = dot(n, i);
    let k = 1.0 - eta * eta * (1.0 - n_dot_i * n_dot_i);
    if k < 0.0 {
        return DVec3::ZERO; // total internal reflection
    }
    eta * i - (eta * n_dot_i + k.sqrt()) * n
}

/// `pow(x, y)`; 0 for `x < 0` (prism's definition of GLSL's undefined case).
#[inline]
pub fn pow(x: f64, y: f64) -> f64 {
    if x < 0.0 { 0.0 } else { x.powf(y) }
}

/// `mix(x, y, a) = x·(1 - a) + y·a`.
#[inline]
pub fn mix(x: DVec3, y: DVec3, a: f64) -> DVec3 {
    x * (1.0 - a) + y * a
}

/// `clamp(x, lo, hi) = min(max(x, lo), hi)`.
#[inline]
pub fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    x.max(lo).min(hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use prism_shaders::glsl;
    use proptest::prelude::*;

    fn d(v: Vec3) -> DVec3 {
        v.as_dvec3()
    }

    /// `a` (f32, from prism-shaders) within `ulps` f32 ulps of `b` (f64), per component, with an
    /// absolute floor of `floor` for components near zero (where cancellation makes ulps
    /// meaningless).
    fn close(a: Vec3, b: DVec3, ulps: f64, floor: f64) -> bool {
        (0..3).all(|k| {
            let (x, y) = (a[k] as f64, b[k]);
            let ulp = (y.abs() as f32).max(f32::MIN_POSITIVE);
            let ulp = (f32::from_bits(ulp.to_bits() + 1) - ulp) as f64;
            (x - y).abs() <= (ulps * ulp).max(floor)
        })
    }

    fn unit() -> impl Strategy<Value = Vec3> {
        (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0)
            .prop_filter("not tiny", |(x, y, z)| x * x + y * y + z * z > 0.01)
            .prop_map(|(x, y, z)| Vec3::new(x, y, z).normalize())
    }

    proptest! {
        /// reflect and refract agree with the f32 forms on the same (f32) inputs.
        #[test]
        fn agree_with_the_f32_built_ins(i in unit(), n in unit(), eta in 0.5f32..1.5) {
            prop_assert!(close(glsl::reflect(i, n), reflect(d(i), d(n)), 4.0, 3e-7));
            let k = 1.0 - (eta as f64).powi(2) * (1.0 - dot(d(n), d(i)).powi(2));
            let t64 = refract(d(i), d(n), eta as f64);
            let t32 = glsl::refract(i, n, eta);
            if k > 1e-3 {
                // Away from the critical angle. f32 rounding puts k off by up to a few ulps of
                // 1 + η², which sqrt(k) amplifies by 1 / (2√k): the floor follows that bound.
                let dk = 4.0 * f32::EPSILON as f64 * (1.0 + (eta as f64).powi(2));
                let floor = 2e-6 + dk / (2.0 * k.sqrt());
                prop_assert!(close(t32, t64, 8.0, floor), "{t32} vs {t64}");
            } else if k < -1e-3 {
                prop_assert_eq!(t32, Vec3::ZERO);
                prop_assert_eq!(t64, DVec3::ZERO);
            }
            prop_assert!(close(glsl::normalize(i * 3.0), normalize(d(i) * 3.0), 4.0, 1e-7));
        }

        #[test]
        fn pow_agrees(x in 0.0f32..2.0, y in 0.0f32..8.0) {
            let a = glsl::pow(x, y) as f64;
            let b = pow(x as f64, y as f64);
            prop_assert!((a - b).abs() <= 4.0 * f32::EPSILON as f64 * b.max(1e-30), "{a} vs {b}");
        }
    }

    #[test]
    fn undefined_cases_are_defined_as_in_prism() {
        assert_eq!(normalize(DVec3::ZERO), DVec3::ZERO);
        assert_eq!(pow(-1e-12, 5.0), 0.0);
        // Glass to air at 60°: past the critical angle.
        let i = DVec3::new(60f64.to_radians().sin(), -60f64.to_radians().cos(), 0.0);
        assert_eq!(refract(i, DVec3::Y, 1.5), DVec3::ZERO);
        assert_eq!(glsl::refract(i.as_vec3(), Vec3::Y, 1.5), Vec3::ZERO);
    }

    #[test]
    fn refract_obeys_snell() {
        let theta: f64 = 0.7;
        let i = DVec3::new(theta.sin(), -theta.cos(), 0.0);
        let t = refract(i, DVec3::Y, 1.0 / 1.5);
        assert!((t.length() - 1.0).abs() < 1e-15);
        assert!((t.x - theta.sin() / 1.5).abs() < 1e-15, "{t}");
    }
}
