//! GLSL built-ins (GLSL 4.60 §8) with GL's definitions, and the sampler a shader reads through.
//!
//! Each function is the GLSL one of the same name. Where GLSL leaves a result undefined (`pow` of
//! a negative base, `normalize` of a zero vector, `reflect`/`refract` of vectors so long that the
//! arithmetic overflows), prism defines it, so that every function is total on finite input and
//! never returns NaN. The WGSL twins use WGSL's own built-ins, which agree on the defined domain.

use core::ops::{Add, Mul};

use glam::{Vec3, Vec4};

use crate::lanes::{Vec3x8, WIDE, Wide, from_fn8};

/// A cube-map sampler as a shader sees it: `texture(samplerCube, dir)`.
///
/// The rasterizer's texture unit implements this, so shaders never depend on it.
pub trait SamplerCube {
    /// `texture(sampler, dir)`: the filtered RGBA value seen along `dir` (any length).
    fn texture(&self, dir: Vec3) -> Vec4;

    /// One channel (0 = r, 1 = g, 2 = b, 3 = a) of `texture(sampler, dir)`, for shaders that read
    /// only `.r` (say) of a lookup. Implementations should override it to filter one channel only.
    #[inline]
    fn texture_channel(&self, dir: Vec3, channel: usize) -> f32 {
        self.texture(dir)[channel]
    }

    /// `texture` along four directions at once, for shaders that run four fragments in lanes.
    /// Implementations must return exactly the four values of four [`texture`](Self::texture)
    /// calls; this is what the default does.
    #[inline]
    fn texture4(&self, dirs: [&Vec3; 4]) -> [Vec4; 4] {
        crate::lanes::map4(dirs, |d| self.texture(*d))
    }

    /// Channel `channel` of [`texture4`](Self::texture4): exactly four
    /// [`texture_channel`](Self::texture_channel) calls.
    #[inline]
    fn texture_channel4(&self, dirs: [&Vec3; 4], channel: usize) -> [f32; 4] {
        crate::lanes::map4(dirs, |d| self.texture_channel(*d, channel))
    }

    /// `texture` along eight directions given component-major, for shaders that run eight
    /// fragments in lanes: exactly the eight values of eight [`texture`](Self::texture) calls,
    /// which is what the default does.
    #[inline]
    fn texture8(&self, dirs: &Vec3x8) -> [Vec4; WIDE] {
        from_fn8(|l| self.texture(dirs.lane(l)))
    }

    /// Channel `channel` of [`texture8`](Self::texture8), component-major: exactly eight
    /// [`texture_channel`](Self::texture_channel) calls.
    #[inline]
    fn texture_channel8(&self, dirs: &Vec3x8, channel: usize) -> Wide {
        from_fn8(|l| self.texture_channel(dirs.lane(l), channel))
    }
}

/// `dot(x, y)`: the scalar product.
#[inline]
pub fn dot(x: Vec3, y: Vec3) -> f32 {
    x.dot(y)
}

/// `normalize(v)`: `v / length(v)`.
///
/// GLSL leaves a zero vector undefined (a GPU returns NaN); prism returns `vec3(0)` for a zero or
/// non-finite `v`. The vector is first scaled by its largest component, so a finite `v` whose
/// squared length over- or underflows `f32` still gives a unit vector.
#[inline]
pub fn normalize(v: Vec3) -> Vec3 {
    let largest = v.abs().max_element();
    if !(largest > 0.0 && largest.is_finite()) {
        return Vec3::ZERO;
    }
    let scaled = v / largest;
    scaled / scaled.length()
}

/// `reflect(I, N) = I - 2·dot(N, I)·N` (`N` should be unit length).
///
/// Where the arithmetic overflows (huge, unnormalized input) the result is `vec3(0)`, not NaN.
/// Against f64 the worst error is `2.4e-7` per component (unit input).
#[inline]
pub fn reflect(i: Vec3, n: Vec3) -> Vec3 {
    finite_or_zero(i - 2.0 * dot(n, i) * n)
}

/// `refract(I, N, eta)`: `k = 1 - eta²·(1 - dot(N, I)²)`; `vec3(0)` when `k < 0` (total internal
/// reflection), else `eta·I - (eta·dot(N, I) + sqrt(k))·N`. `I` and `N` should be unit length.
///
/// Where the arithmetic overflows (huge `eta` or unnormalized input) the result is `vec3(0)`.
/// Against f64 the worst error is `6.4e-7` per component for `k ≥ 0.1`, growing as about
/// `2e-7/sqrt(k)` toward the critical angle (`1.4e-5` at `k = 6.5e-5`; see [`crate::optics`]).
#[inline]
pub fn refract(i: Vec3, n: Vec3, eta: f32) -> Vec3 {
    let n_dot_i = dot(n, i);
    let k = 1.0 - eta * eta * (1.0 - n_dot_i * n_dot_i);
    if k.is_nan() || k < 0.0 {
        return Vec3::ZERO; // total internal reflection, or overflowed input
    }
    finite_or_zero(eta * i - (eta * n_dot_i + k.sqrt()) * n)
}

/// `mix(x, y, a) = x·(1 - a) + y·a`, for scalars and vectors alike (`a` is a scalar).
#[inline]
pub fn mix<T>(x: T, y: T, a: f32) -> T
where
    T: Mul<f32, Output = T> + Add<Output = T>,
{
    x * (1.0 - a) + y * a
}

/// `clamp(x, lo, hi) = min(max(x, lo), hi)` (never panics, unlike `f32::clamp`, when `lo > hi`).
#[inline]
pub fn clamp(x: f32, lo: f32, hi: f32) -> f32 {
    x.max(lo).min(hi)
}

/// `pow(x, y) = x^y`.
///
/// GLSL leaves `x < 0` undefined; prism defines it as 0, because `1 - dot(-i, n)` can fall just
/// below 0 through rounding at normal incidence. `x > 1` keeps its value, unclamped (so `Ratio`
/// exceeds 1 on back faces, as on a GPU). `x = 0` follows IEEE `pow`: 1 for `y = 0`, 0 for
/// `y > 0` (the slide shaders use no negative exponent).
#[inline]
pub fn pow(x: f32, y: f32) -> f32 {
    if x < 0.0 { 0.0 } else { x.powf(y) }
}

/// `v` when every component is finite, else `vec3(0)`: how prism defines overflowing built-ins.
#[inline]
fn finite_or_zero(v: Vec3) -> Vec3 {
    if v.is_finite() { v } else { Vec3::ZERO }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflect_mirrors_about_the_normal() {
        let r = reflect(Vec3::new(1.0, -1.0, 0.0), Vec3::Y);
        assert_eq!(r, Vec3::new(1.0, 1.0, 0.0));
    }

    #[test]
    fn refract_at_normal_incidence_goes_straight_through() {
        let t = refract(-Vec3::Z, Vec3::Z, 0.66);
        assert!((t - -Vec3::Z).length() < 1e-6, "{t}");
    }

    #[test]
    fn refract_beyond_the_critical_angle_is_zero() {
        // Glass to air (eta = 1.5) at 60°: sin 60° · 1.5 > 1.
        let i = Vec3::new(60f32.to_radians().sin(), -60f32.to_radians().cos(), 0.0);
        assert_eq!(refract(i, Vec3::Y, 1.5), Vec3::ZERO);
    }

    #[test]
    fn normalize_defines_the_degenerate_cases() {
        assert_eq!(normalize(Vec3::ZERO), Vec3::ZERO);
        assert_eq!(normalize(Vec3::new(f32::NAN, 0.0, 0.0)), Vec3::ZERO);
        assert_eq!(normalize(Vec3::new(f32::INFINITY, 0.0, 0.0)), Vec3::ZERO);
        assert_eq!(normalize(Vec3::new(3e38, 0.0, 0.0)), Vec3::X);
        assert_eq!(normalize(Vec3::new(0.0, 1e-45, 0.0)), Vec3::Y);
    }

    #[test]
    fn pow_defines_a_negative_base_and_keeps_a_base_above_one() {
        assert_eq!(pow(-1e-7, 5.0), 0.0);
        assert_eq!(pow(0.0, 5.0), 0.0);
        assert_eq!(pow(2.0, 5.0), 32.0);
    }

    #[test]
    fn mix_works_for_scalars_and_vectors() {
        assert_eq!(mix(1.0, 3.0, 0.5), 2.0);
        assert_eq!(mix(Vec3::ZERO, Vec3::ONE, 0.25), Vec3::splat(0.25));
        assert_eq!(clamp(2.0, 0.0, 1.0), 1.0);
    }

    #[test]
    fn overflowing_input_gives_zero_not_nan() {
        let huge = Vec3::splat(3e38);
        assert_eq!(reflect(huge, huge), Vec3::ZERO);
        assert_eq!(refract(Vec3::X, Vec3::Y, 1e30), Vec3::ZERO);
    }
}
