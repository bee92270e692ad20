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
//!
//! Every varyings type is a fixed list of `f32` components ([`Varyings::COMPONENTS`]). The
//! readable reference path interpolates a value through the type's own arithmetic
//! ([`Varyings::affine`], [`Varyings::scaled`]); the fast path lays the components out in SIMD
//! lanes once per triangle and tile ([`LanePlanes`]) and interpolates four components, or four
//! pixels, per operation. The arithmetic is the same operation for operation, so both give the
//! same bits (tested); only the layout differs. Measured on the 13-varying benchmark (one
//! thread, alternated runs): raster 6.30 → 6.00 ms with the lanes.

pub mod driver;
mod planes;

pub use planes::{LANE_COMPONENTS, LanePlanes, LaneRow, SpanRow, VaryingPlanes, fits_lanes, quad_pixel};

use glam::{Vec2, Vec3, Vec3A, Vec4};

/// Values a shader passes from the vertex stage to the fragment stage.
///
/// A varyings type is a fixed list of `f32` components: say how many ([`COMPONENTS`]) and how
/// to write and read them ([`write_components`], [`from_components`]), and the rest follows.
/// Only what a type contains is interpolated: `()` costs nothing per pixel. Varyings are plain
/// values (`'static`: no borrowed data), which also lets a pipeline keep its per-draw buffers
/// for each varyings type from one draw to the next.
///
/// The arithmetic methods have defaults that work component by component; the types prism
/// implements override them with the same operations on their own representation. A type of
/// more than [`MAX_COMPONENTS`] components must override all three.
///
/// [`COMPONENTS`]: Self::COMPONENTS
/// [`write_components`]: Self::write_components
/// [`from_components`]: Self::from_components
pub trait Varyings: Copy + Send + Sync + 'static {
    /// The number of `f32` components.
    const COMPONENTS: usize;

    /// Writes the components to `out[..COMPONENTS]`, always in the same order.
    fn write_components(&self, out: &mut [f32]);

    /// The value whose components are `components[..COMPONENTS]`.
    fn from_components(components: &[f32]) -> Self;

    /// `a·x + b·y + c·z`, component by component.
    #[inline(always)]
    fn weighted(x: &Self, y: &Self, z: &Self, a: f32, b: f32, c: f32) -> Self {
        let [x, y, z] = [x, y, z].map(components_of);
        let mut out = [0.0; MAX_COMPONENTS];
        for k in 0..Self::COMPONENTS {
            out[k] = x[k] * a + y[k] * b + z[k] * c;
        }
        Self::from_components(&out)
    }

    /// `x + y·t`, component by component (a plane evaluated one step along).
    #[inline(always)]
    fn affine(x: &Self, y: &Self, t: f32) -> Self {
        let [x, y] = [x, y].map(components_of);
        let mut out = [0.0; MAX_COMPONENTS];
        for k in 0..Self::COMPONENTS {
            out[k] = x[k] + y[k] * t;
        }
        Self::from_components(&out)
    }

    /// `x·s`, component by component.
    #[inline(always)]
    fn scaled(x: &Self, s: f32) -> Self {
        let x = components_of(x);
        let mut out = [0.0; MAX_COMPONENTS];
        for k in 0..Self::COMPONENTS {
            out[k] = x[k] * s;
        }
        Self::from_components(&out)
    }

    /// `x + t·(y - x)`: a point on the segment from `x` to `y` (used by clipping, GL 4.6 §13.7).
    #[inline]
    fn lerp(x: &Self, y: &Self, t: f32) -> Self {
        Self::weighted(x, y, x, 1.0 - t, t, 0.0)
    }
}

/// The most components a varyings type takes in SIMD lanes, and the most a type that keeps
/// the default arithmetic may have: 32 (eight `vec4`s).
pub const MAX_COMPONENTS: usize = 32;

/// A value's components in an array of [`MAX_COMPONENTS`] (the defaults' arithmetic).
#[inline(always)]
fn components_of<V: Varyings>(v: &V) -> [f32; MAX_COMPONENTS] {
    const {
        assert!(
            V::COMPONENTS <= MAX_COMPONENTS,
            "a varyings type of more than 32 components must implement weighted, affine and scaled"
        )
    };
    let mut out = [0.0; MAX_COMPONENTS];
    v.write_components(&mut out);
    out
}

/// `COMPONENTS` of a struct field's type, named through an accessor (used by
/// [`varyings!`](crate::varyings), which knows field names but not their types).
#[doc(hidden)]
pub const fn field_components<S, F: Varyings>(_: fn(&S) -> &F) -> usize {
    F::COMPONENTS
}

impl Varyings for () {
    const COMPONENTS: usize = 0;
    #[inline(always)]
    fn write_components(&self, _: &mut [f32]) {}
    #[inline(always)]
    fn from_components(_: &[f32]) {}
    #[inline(always)]
    fn weighted(_: &(), _: &(), _: &(), _: f32, _: f32, _: f32) {}
    #[inline(always)]
    fn affine(_: &(), _: &(), _: f32) {}
    #[inline(always)]
    fn scaled(_: &(), _: f32) {}
}

macro_rules! impl_linear {
    ($($t:ty: $n:literal),*) => {$(
        impl Varyings for $t {
            const COMPONENTS: usize = $n;
            #[inline(always)]
            fn write_components(&self, out: &mut [f32]) {
                out[..$n].copy_from_slice(Flat::array(self).as_slice());
            }
            #[inline(always)]
            fn from_components(components: &[f32]) -> Self {
                let mut a = [0.0; $n];
                a.copy_from_slice(&components[..$n]);
                Flat::from_array(a)
            }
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
impl_linear!(f32: 1, Vec2: 2, Vec3: 3, Vec3A: 3, Vec4: 4);

/// The components of the linear types as arrays.
trait Flat<const N: usize> {
    fn array(&self) -> [f32; N];
    fn from_array(a: [f32; N]) -> Self;
}
impl Flat<1> for f32 {
    #[inline(always)]
    fn array(&self) -> [f32; 1] {
        [*self]
    }
    #[inline(always)]
    fn from_array(a: [f32; 1]) -> Self {
        a[0]
    }
}
macro_rules! impl_flat {
    ($($t:ty: $n:literal),*) => {$(
        impl Flat<$n> for $t {
            #[inline(always)]
            fn array(&self) -> [f32; $n] {
                self.to_array()
            }
            #[inline(always)]
            fn from_array(a: [f32; $n]) -> Self {
                Self::from_array(a)
            }
        }
    )*};
}
impl_flat!(Vec2: 2, Vec3: 3, Vec3A: 3, Vec4: 4);

impl<T: Varyings, const N: usize> Varyings for [T; N] {
    const COMPONENTS: usize = N * T::COMPONENTS;
    #[inline(always)]
    fn write_components(&self, out: &mut [f32]) {
        for i in 0..N {
            self[i].write_components(&mut out[i * T::COMPONENTS..]);
        }
    }
    #[inline(always)]
    fn from_components(components: &[f32]) -> Self {
        std::array::from_fn(|i| T::from_components(&components[i * T::COMPONENTS..]))
    }
    #[inline(always)]
    fn weighted(x: &Self, y: &Self, z: &Self, a: f32, b: f32, c: f32) -> Self {
        // A plain loop over a copy: `array::from_fn` here kept the 13-float benchmark's
        // interpolation from vectorizing.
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
            const COMPONENTS: usize = 0 $(+ $name::COMPONENTS)*;
            #[inline(always)]
            fn write_components(&self, out: &mut [f32]) {
                let mut at = 0;
                $(self.$idx.write_components(&mut out[at..]); at += $name::COMPONENTS;)*
                let _ = at;
            }
            #[inline(always)]
            fn from_components(components: &[f32]) -> Self {
                let mut at = 0;
                let out = ($({ let v = $name::from_components(&components[at..]); at += $name::COMPONENTS; v },)*);
                let _ = at;
                out
            }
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
            const COMPONENTS: usize = 0 $(+ $crate::interpolate::field_components(|s: &Self| &s.$field))*;
            #[inline(always)]
            fn write_components(&self, out: &mut [f32]) {
                let mut at = 0;
                $(
                    $crate::interpolate::Varyings::write_components(&self.$field, &mut out[at..]);
                    at += $crate::interpolate::field_components(|s: &Self| &s.$field);
                )*
                let _ = at;
            }
            #[inline(always)]
            fn from_components(components: &[f32]) -> Self {
                let mut at = 0;
                let out = Self {
                    $($field: {
                        let v = $crate::interpolate::Varyings::from_components(&components[at..]);
                        at += $crate::interpolate::field_components(|s: &Self| &s.$field);
                        v
                    },)*
                };
                let _ = at;
                out
            }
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

// The lecture's shaders (crate `prism-shaders`) pass plain `f32` fields from vertex to fragment.
use prism_shaders::{ChromaticVaryings, FresnelVaryings, PhongVaryings, SurfaceVaryings};
crate::varyings!(FresnelVaryings {
    reflect,
    refract,
    ratio
});
crate::varyings!(ChromaticVaryings {
    reflect,
    refract_r,
    refract_g,
    refract_b,
    ratio
});
crate::varyings!(PhongVaryings { color });
crate::varyings!(SurfaceVaryings { ec_position, normal });

#[cfg(test)]
mod tests;
