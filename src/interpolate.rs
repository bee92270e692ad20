//! Attribute interpolation (GL 4.6 §14.6.1): varyings across a triangle, perspective-correct.
//!
//! Input: a triangle's three varyings and a pixel's window-space barycentrics `a, b, c`.
//! Output: the varyings at that pixel,
//! `f = (a·fa/wa + b·fb/wb + c·fc/wc) / (a/wa + b/wb + c/wc)` (GL's equation 14.9).
//!
//! Numerator and denominator are both linear in window coordinates, so setup turns them into
//! planes ([`VaryingPlanes`], one per component, built with [`Varyings::weighted`]): per pixel
//! the work is one plane evaluation per component ([`Varyings::affine`]), one division for the
//! denominator, and one multiply per component ([`Varyings::scaled`]) — three operations per
//! component instead of the five of a weighted sum of three. Window depth is interpolated
//! linearly (no `1/w`), as GL requires, by the setup stage's depth plane.
//!
//! Varyings are any `Copy` type that can form a weighted sum of three values: `()` (nothing to
//! interpolate, nothing paid), `f32`, glam vectors, arrays and tuples of those, and user structs
//! through [`varyings!`](crate::varyings).

use glam::{Vec2, Vec3, Vec3A, Vec4};

/// Values a shader passes from the vertex stage to the fragment stage.
///
/// Only what a type contains is interpolated: `()` costs nothing per pixel. Varyings are plain
/// values (`'static`: no borrowed data), which also lets a pipeline keep its per-draw buffers
/// for each varyings type from one draw to the next.
pub trait Varyings: Copy + Send + Sync + 'static {
    /// `a·x + b·y + c·z`, component by component.
    fn weighted(x: &Self, y: &Self, z: &Self, a: f32, b: f32, c: f32) -> Self;

    /// `x + y·t`, component by component (a plane evaluated one step along).
    fn affine(x: &Self, y: &Self, t: f32) -> Self;

    /// `x·s`, component by component.
    fn scaled(x: &Self, s: f32) -> Self;

    /// `x + t·(y - x)`: a point on the segment from `x` to `y` (used by clipping, GL 4.6 §13.7).
    #[inline]
    fn lerp(x: &Self, y: &Self, t: f32) -> Self {
        Self::weighted(x, y, x, 1.0 - t, t, 0.0)
    }
}

impl Varyings for () {
    #[inline(always)]
    fn weighted(_: &(), _: &(), _: &(), _: f32, _: f32, _: f32) {}
    #[inline(always)]
    fn affine(_: &(), _: &(), _: f32) {}
    #[inline(always)]
    fn scaled(_: &(), _: f32) {}
}

macro_rules! impl_linear {
    ($($t:ty),*) => {$(
        impl Varyings for $t {
            #[inline(always)]
            fn weighted(x: &Self, y: &Self, z: &Self, a: f32, b: f32, c: f32) -> Self {
                *x * a + *y * b + *z * c
            }
            #[inline(always)]
            fn affine(x: &Self, y: &Self, t: f32) -> Self {
                *x + *y * t
            }
            #[inline(always)]
            fn scaled(x: &Self, s: f32) -> Self {
                *x * s
            }
        }
    )*};
}
impl_linear!(f32, Vec2, Vec3, Vec3A, Vec4);

impl<T: Varyings, const N: usize> Varyings for [T; N] {
    #[inline(always)]
    fn weighted(x: &Self, y: &Self, z: &Self, a: f32, b: f32, c: f32) -> Self {
        // A plain loop over a copy: `array::from_fn` here kept the 13-float benchmark's
        // interpolation from vectorizing (13.5 → see README ms per frame on one thread).
        let mut out = *x;
        for i in 0..N {
            out[i] = T::weighted(&x[i], &y[i], &z[i], a, b, c);
        }
        out
    }
    #[inline(always)]
    fn affine(x: &Self, y: &Self, t: f32) -> Self {
        let mut out = *x;
        for i in 0..N {
            out[i] = T::affine(&x[i], &y[i], t);
        }
        out
    }
    #[inline(always)]
    fn scaled(x: &Self, s: f32) -> Self {
        let mut out = *x;
        for i in 0..N {
            out[i] = T::scaled(&x[i], s);
        }
        out
    }
}

macro_rules! impl_tuple {
    ($($name:ident $idx:tt),*) => {
        impl<$($name: Varyings),*> Varyings for ($($name,)*) {
            #[inline(always)]
            fn weighted(x: &Self, y: &Self, z: &Self, a: f32, b: f32, c: f32) -> Self {
                ($($name::weighted(&x.$idx, &y.$idx, &z.$idx, a, b, c),)*)
            }
            #[inline(always)]
            fn affine(x: &Self, y: &Self, t: f32) -> Self {
                ($($name::affine(&x.$idx, &y.$idx, t),)*)
            }
            #[inline(always)]
            fn scaled(x: &Self, s: f32) -> Self {
                ($($name::scaled(&x.$idx, s),)*)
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
            #[inline(always)]
            fn affine(x: &Self, y: &Self, t: f32) -> Self {
                Self { $($field: $crate::interpolate::Varyings::affine(&x.$field, &y.$field, t),)* }
            }
            #[inline(always)]
            fn scaled(x: &Self, s: f32) -> Self {
                Self { $($field: $crate::interpolate::Varyings::scaled(&x.$field, s),)* }
            }
        }
    };
}

/// A triangle's varyings as planes over window pixels: `c + dx·i + dy·j` is `Σ λk·Vk/wk` at
/// pixel offset `(i, j)` from the triangle's origin pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VaryingPlanes<V> {
    /// The value at the origin pixel's centre.
    pub c: V,
    /// Change per pixel in x.
    pub dx: V,
    /// Change per pixel in y.
    pub dy: V,
}

impl<V: Varyings> VaryingPlanes<V> {
    /// The planes of `Σ λk·Vk/wk` from the three `λk/wk` planes `(c, dx, dy)`.
    #[inline]
    pub fn new(v: &[V; 3], q: [(f32, f32, f32); 3]) -> Self {
        let plane = |f: fn(&(f32, f32, f32)) -> f32| V::weighted(&v[0], &v[1], &v[2], f(&q[0]), f(&q[1]), f(&q[2]));
        VaryingPlanes { c: plane(|q| q.0), dx: plane(|q| q.1), dy: plane(|q| q.2) }
    }

    /// The row part at row offset `j`: `c + dy·j`.
    #[inline(always)]
    pub fn row(&self, j: f32) -> V {
        V::affine(&self.c, &self.dy, j)
    }

    /// The varyings at column offset `i` of a row, given `1/Σ(λk/wk)` there (that is, `w`).
    #[inline(always)]
    pub fn at(&self, row: &V, i: f32, w: f32) -> V {
        V::scaled(&V::affine(row, &self.dx, i), w)
    }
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
    fn planes_reproduce_the_weighted_sum() {
        // Arbitrary λ/w planes and varyings: the plane route equals the direct GL formula.
        let v = [Vec3::new(1.0, 2.0, 3.0), Vec3::new(-4.0, 0.5, 2.0), Vec3::new(0.0, 7.0, -1.0)];
        let q = [(0.3, 0.01, -0.02), (0.2, -0.015, 0.01), (0.1, 0.004, 0.012)];
        let planes = VaryingPlanes::new(&v, q);
        for (i, j) in [(0.0, 0.0), (3.0, 5.0), (10.0, 2.0)] {
            let qk: Vec<f32> = q.iter().map(|p| p.0 + p.1 * i + p.2 * j).collect();
            let direct = interpolate(&v, perspective_weights(qk[0], qk[1], qk[2]));
            let via = planes.at(&planes.row(j), i, 1.0 / (qk[0] + qk[1] + qk[2]));
            assert!((direct - via).length() < 1e-5, "{direct} vs {via}");
        }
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
