//! Attribute interpolation (GL 4.6 §14.6.1): varyings across a triangle, perspective-correct.
//!
//! Input: a triangle's three varyings and a pixel's window-space barycentrics `a, b, c`.
//! Output: the varyings at that pixel,
//! `f = (a·fa/wa + b·fb/wb + c·fc/wc) / (a/wa + b/wb + c/wc)` (GL's equation 14.9).
//! The rasterizer hands this stage `a/wa`, `b/wb`, `c/wc` as planes, so the per-pixel work is one
//! division and the weighted sum [`Varyings::weighted`]; window depth is interpolated linearly
//! (no `1/w`), as GL requires, by the setup stage's depth plane.
//!
//! Varyings are any `Copy` type that can form a weighted sum of three values: `()` (nothing to
//! interpolate, nothing paid), `f32`, glam vectors, arrays and tuples of those, and user structs
//! through [`varyings!`](crate::varyings).

use glam::{Vec2, Vec3, Vec3A, Vec4};

/// Values a shader passes from the vertex stage to the fragment stage.
///
/// Only what a type contains is interpolated: `()` costs nothing per pixel.
pub trait Varyings: Copy + Send + Sync {
    /// `a·x + b·y + c·z`, component by component.
    fn weighted(x: &Self, y: &Self, z: &Self, a: f32, b: f32, c: f32) -> Self;

    /// `x + t·(y - x)`: a point on the segment from `x` to `y` (used by clipping, GL 4.6 §13.7).
    #[inline]
    fn lerp(x: &Self, y: &Self, t: f32) -> Self {
        Self::weighted(x, y, x, 1.0 - t, t, 0.0)
    }
}

impl Varyings for () {
    #[inline(always)]
    fn weighted(_: &(), _: &(), _: &(), _: f32, _: f32, _: f32) {}
}

macro_rules! impl_linear {
    ($($t:ty),*) => {$(
        impl Varyings for $t {
            #[inline(always)]
            fn weighted(x: &Self, y: &Self, z: &Self, a: f32, b: f32, c: f32) -> Self {
                *x * a + *y * b + *z * c
            }
        }
    )*};
}
impl_linear!(f32, Vec2, Vec3, Vec3A, Vec4);

impl<T: Varyings, const N: usize> Varyings for [T; N] {
    #[inline(always)]
    fn weighted(x: &Self, y: &Self, z: &Self, a: f32, b: f32, c: f32) -> Self {
        std::array::from_fn(|i| T::weighted(&x[i], &y[i], &z[i], a, b, c))
    }
}

macro_rules! impl_tuple {
    ($($name:ident $idx:tt),*) => {
        impl<$($name: Varyings),*> Varyings for ($($name,)*) {
            #[inline(always)]
            fn weighted(x: &Self, y: &Self, z: &Self, a: f32, b: f32, c: f32) -> Self {
                ($($name::weighted(&x.$idx, &y.$idx, &z.$idx, a, b, c),)*)
            }
        }
    };
}
impl_tuple!(A 0);
impl_tuple!(A 0, B 1);
impl_tuple!(A 0, B 1, C 2);
impl_tuple!(A 0, B 1, C 2, D 3);
impl_tuple!(A 0, B 1, C 2, D 3, E 4);

/// Implements [`Varyings`] for a struct whose fields are all varyings, field by field:
///
/// ```
/// use glam::Vec3;
/// #[derive(Clone, Copy)]
/// struct Fresnel { reflect: Vec3, refract: Vec3, ratio: f32 }
/// prism::varyings!(Fresnel { reflect, refract, ratio });
/// ```
#[macro_export]
macro_rules! varyings {
    ($ty:ty { $($field:ident),* $(,)? }) => {
        impl $crate::interpolate::Varyings for $ty {
            #[inline(always)]
            fn weighted(x: &Self, y: &Self, z: &Self, a: f32, b: f32, c: f32) -> Self {
                Self {
                    $($field: $crate::interpolate::Varyings::weighted(
                        &x.$field, &y.$field, &z.$field, a, b, c
                    ),)*
                }
            }
        }
    };
}

/// A pixel's barycentric weights after perspective correction.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Barycentrics {
    /// Window-space (screen-linear) weights `a, b, c`, summing to 1.
    pub window: [f32; 3],
    /// Perspective-corrected weights `(a/wa) / Σ`, `(b/wb) / Σ`, `(c/wc) / Σ`.
    pub perspective: [f32; 3],
}

/// Perspective correction: from the pixel's `a/wa, b/wb, c/wc` to the weights that interpolate
/// varyings (GL 4.6 eq. 14.9). The three weights sum to 1 up to rounding.
#[inline(always)]
pub fn perspective_weights(q0: f32, q1: f32, q2: f32) -> [f32; 3] {
    let inv = 1.0 / (q0 + q1 + q2);
    let b1 = q1 * inv;
    let b2 = q2 * inv;
    [1.0 - b1 - b2, b1, b2]
}

/// The varyings at a pixel from the triangle's three varyings and the pixel's weights.
#[inline(always)]
pub fn interpolate<V: Varyings>(v: &[V; 3], w: [f32; 3]) -> V {
    V::weighted(&v[0], &v[1], &v[2], w[0], w[1], w[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Clone, Copy, Debug, PartialEq)]
    struct S {
        a: Vec3,
        b: f32,
        c: [f32; 2],
    }
    crate::varyings!(S { a, b, c });

    #[test]
    fn struct_varyings_are_weighted_field_by_field() {
        let x = S { a: Vec3::X, b: 1.0, c: [1.0, 0.0] };
        let y = S { a: Vec3::Y, b: 2.0, c: [0.0, 1.0] };
        let z = S { a: Vec3::Z, b: 4.0, c: [2.0, 2.0] };
        let r = S::weighted(&x, &y, &z, 0.5, 0.25, 0.25);
        assert_eq!(r.a, Vec3::new(0.5, 0.25, 0.25));
        assert_eq!(r.b, 0.5 + 0.5 + 1.0);
        assert_eq!(r.c, [1.0, 0.75]);
    }

    #[test]
    fn lerp_hits_both_ends() {
        assert_eq!(f32::lerp(&2.0, &6.0, 0.0), 2.0);
        assert_eq!(f32::lerp(&2.0, &6.0, 1.0), 6.0);
        assert_eq!(f32::lerp(&2.0, &6.0, 0.25), 3.0);
    }

    #[test]
    fn equal_w_gives_window_weights() {
        // With equal w the perspective weights equal the window-space ones.
        let w = 3.0f32;
        let [a, b, c] = perspective_weights(0.2 / w, 0.3 / w, 0.5 / w);
        assert!((a - 0.2).abs() < 1e-6 && (b - 0.3).abs() < 1e-6 && (c - 0.5).abs() < 1e-6);
    }
}
