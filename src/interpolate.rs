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
//! Per pixel, those types are interpolated in *flat form* ([`FlatRow`]): their components laid
//! out as `f32`s once per span, four to a SIMD operation, then put back into the type for the
//! fragment closure. The arithmetic is the same, operation for operation, so the result is
//! bit-identical; it is the layout that differs (a `[f32; 13]` or four `Vec3`s otherwise went
//! through two-lane and scalar code). Measured on the 13-varying benchmark, one thread,
//! alternated runs: raster 6.30 → 6.00 ms.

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

    /// Whether the value is exactly its [`COMPONENTS`](Self::COMPONENTS) `f32`s, in the order
    /// [`to_flat`](Self::to_flat) writes them. The per-pixel stage then interpolates them four
    /// at a time in SIMD lanes, whatever the type's own layout. A type without a flat form
    /// (the default) is interpolated through its own [`affine`](Self::affine) and
    /// [`scaled`](Self::scaled), with the same arithmetic.
    const FLAT: bool = false;

    /// The number of `f32` components of the flat form.
    const COMPONENTS: usize = 0;

    /// Writes the components to `out[..COMPONENTS]`.
    #[inline(always)]
    fn to_flat(&self, out: &mut [f32]) {
        let _ = out;
    }

    /// The value whose components are `flat[..COMPONENTS]`; `like` supplies whatever the flat
    /// form does not hold (nothing, for a type with `FLAT`).
    #[inline(always)]
    fn from_flat(flat: &[f32], like: &Self) -> Self {
        let _ = flat;
        *like
    }
}

/// `(FLAT, COMPONENTS)` of a struct field's type, named through an accessor (used by
/// [`varyings!`](crate::varyings), which knows field names but not their types).
#[doc(hidden)]
pub const fn field_form<S, F: Varyings>(_: fn(&S) -> &F) -> (bool, usize) {
    (F::FLAT, F::COMPONENTS)
}

/// Interpolation in flat form: four components per SIMD operation (see [`Varyings::FLAT`]).
/// Types with more than `MAX_FLAT` components are interpolated field by field.
pub const MAX_FLAT: usize = 32;

/// A triangle's varyings planes in flat form, four components to a lane group: laid out once
/// per triangle and tile, so that a span only evaluates `c + dy·j` in lanes
/// ([`FlatPlanes::row`]).
#[derive(Clone, Copy)]
pub struct FlatPlanes {
    c: [Vec4; MAX_FLAT / 4],
    dx: [Vec4; MAX_FLAT / 4],
    dy: [Vec4; MAX_FLAT / 4],
}

impl FlatPlanes {
    /// Planes for types that do not take the flat route (never read).
    pub const UNUSED: FlatPlanes = FlatPlanes {
        c: [Vec4::ZERO; MAX_FLAT / 4],
        dx: [Vec4::ZERO; MAX_FLAT / 4],
        dy: [Vec4::ZERO; MAX_FLAT / 4],
    };

    /// `planes` flattened.
    #[inline(always)]
    pub fn new<V: Varyings>(planes: &VaryingPlanes<V>) -> Self {
        let lanes = |v: &V| {
            let mut f = [0.0; MAX_FLAT];
            v.to_flat(&mut f);
            std::array::from_fn(|k| Vec4::from_slice(&f[4 * k..4 * k + 4]))
        };
        FlatPlanes {
            c: lanes(&planes.c),
            dx: lanes(&planes.dx),
            dy: lanes(&planes.dy),
        }
    }

    /// Row `j`: [`VaryingPlanes::row`]'s arithmetic (`c + dy·j`) in lanes, bit-identical.
    #[inline(always)]
    pub fn row<V: Varyings>(&self, j: f32) -> FlatRow {
        let mut row = [Vec4::ZERO; MAX_FLAT / 4];
        for (k, r) in row.iter_mut().enumerate().take(V::COMPONENTS.div_ceil(4)) {
            *r = self.c[k] + self.dy[k] * j;
        }
        FlatRow { row, dx: self.dx }
    }
}

/// A triangle row's numerators and their change per pixel, four components to a lane group,
/// for the flat interpolation of `V` ([`FlatRow::at`]).
#[derive(Clone, Copy)]
pub struct FlatRow {
    row: [Vec4; MAX_FLAT / 4],
    dx: [Vec4; MAX_FLAT / 4],
}

impl FlatRow {
    /// A row for types that do not take the flat route (never read).
    pub const UNUSED: FlatRow = FlatRow {
        row: [Vec4::ZERO; MAX_FLAT / 4],
        dx: [Vec4::ZERO; MAX_FLAT / 4],
    };

    /// Whether `V` takes the flat route.
    #[inline(always)]
    pub const fn applies<V: Varyings>() -> bool {
        V::FLAT && V::COMPONENTS > 0 && V::COMPONENTS <= MAX_FLAT
    }

    /// Whether `V` can be interpolated for a quad of pixels at once
    /// ([`VaryingPlanes::at_row4`]): it has a flat form, or nothing to interpolate.
    #[inline(always)]
    pub const fn quads<V: Varyings>() -> bool {
        V::FLAT && V::COMPONENTS <= MAX_FLAT
    }

    /// `(row + dx·i)·w` for every component: [`VaryingPlanes::at`]'s arithmetic, operation for
    /// operation, so the result is bit-identical.
    #[inline(always)]
    pub fn at<V: Varyings>(&self, i: f32, w: f32, like: &V) -> V {
        let mut out = [0.0; MAX_FLAT];
        for k in 0..V::COMPONENTS.div_ceil(4) {
            ((self.row[k] + self.dx[k] * i) * w).write_to_slice(&mut out[4 * k..4 * k + 4]);
        }
        V::from_flat(&out, like)
    }
}

impl FlatRow {
    /// Four pixels `i` (one per lane) at once, component-major: `out[c]` holds component `c`
    /// of the four pixels, `(row_c + dx_c·i_l)·w_l`: the arithmetic of [`FlatRow::at`], lane for
    /// lane, so bit-identical to it.
    #[inline(always)]
    pub fn at4<V: Varyings>(&self, i: Vec4, w: Vec4, out: &mut [Vec4; MAX_FLAT]) {
        // As arrays: indexing a `Vec4` by a lane number compiled to a jump table.
        let (row, dx): ([[f32; 4]; MAX_FLAT / 4], [[f32; 4]; MAX_FLAT / 4]) =
            (self.row.map(|v| v.to_array()), self.dx.map(|v| v.to_array()));
        for c in 0..V::COMPONENTS {
            out[c] = (Vec4::splat(row[c / 4][c % 4]) + Vec4::splat(dx[c / 4][c % 4]) * i) * w;
        }
    }
}

/// Pixel `l` of a quad's component-major varyings ([`VaryingPlanes::at_row4`]), as the type.
#[inline(always)]
pub fn lane_of<V: Varyings>(soa: &[Vec4; MAX_FLAT], l: usize, row: &PlaneRow<V>) -> V {
    let mut f = [0.0; MAX_FLAT];
    for (c, x) in f.iter_mut().enumerate().take(V::COMPONENTS) {
        *x = soa[c][l];
    }
    V::from_flat(&f, &row.value)
}

impl Varyings for () {
    #[inline(always)]
    fn weighted(_: &(), _: &(), _: &(), _: f32, _: f32, _: f32) {}
    #[inline(always)]
    fn affine(_: &(), _: &(), _: f32) {}
    #[inline(always)]
    fn scaled(_: &(), _: f32) {}
    const FLAT: bool = true;
}

macro_rules! impl_linear {
    ($($t:ty: $n:literal),*) => {$(
        impl Varyings for $t {
            const FLAT: bool = true;
            const COMPONENTS: usize = $n;
            #[inline(always)]
            fn to_flat(&self, out: &mut [f32]) {
                out[..$n].copy_from_slice(Flat::array(self).as_slice());
            }
            #[inline(always)]
            fn from_flat(flat: &[f32], like: &Self) -> Self {
                <[f32; $n]>::try_from(&flat[..$n]).map(Flat::from_array).unwrap_or(*like)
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
    const FLAT: bool = T::FLAT;
    const COMPONENTS: usize = N * T::COMPONENTS;
    #[inline(always)]
    fn to_flat(&self, out: &mut [f32]) {
        for i in 0..N {
            self[i].to_flat(&mut out[i * T::COMPONENTS..]);
        }
    }
    #[inline(always)]
    fn from_flat(flat: &[f32], like: &Self) -> Self {
        let mut out = *like;
        for i in 0..N {
            out[i] = T::from_flat(&flat[i * T::COMPONENTS..], &like[i]);
        }
        out
    }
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
            const FLAT: bool = $($name::FLAT &&)* true;
            const COMPONENTS: usize = 0 $(+ $name::COMPONENTS)*;
            #[inline(always)]
            fn to_flat(&self, out: &mut [f32]) {
                let mut at = 0;
                $(self.$idx.to_flat(&mut out[at..]); at += $name::COMPONENTS;)*
                let _ = at;
            }
            #[inline(always)]
            fn from_flat(flat: &[f32], like: &Self) -> Self {
                let mut at = 0;
                let out = ($({ let v = $name::from_flat(&flat[at..], &like.$idx); at += $name::COMPONENTS; v },)*);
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
            const FLAT: bool = true $(&& $crate::interpolate::field_form(|s: &Self| &s.$field).0)*;
            const COMPONENTS: usize = 0 $(+ $crate::interpolate::field_form(|s: &Self| &s.$field).1)*;
            #[inline(always)]
            fn to_flat(&self, out: &mut [f32]) {
                let mut at = 0;
                $(
                    $crate::interpolate::Varyings::to_flat(&self.$field, &mut out[at..]);
                    at += $crate::interpolate::field_form(|s: &Self| &s.$field).1;
                )*
                let _ = at;
            }
            #[inline(always)]
            fn from_flat(flat: &[f32], like: &Self) -> Self {
                let mut at = 0;
                let out = Self {
                    $($field: {
                        let v = $crate::interpolate::Varyings::from_flat(&flat[at..], &like.$field);
                        at += $crate::interpolate::field_form(|s: &Self| &s.$field).1;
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
        VaryingPlanes {
            c: plane(|q| q.0),
            dx: plane(|q| q.1),
            dy: plane(|q| q.2),
        }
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

    /// These planes as [`at_row`](Self::at_row) takes them: for a type with a flat form, laid
    /// out in SIMD lanes (once per triangle and tile, not per span or pixel).
    #[inline(always)]
    pub fn prepared(&self) -> FlatPlanes {
        if FlatRow::applies::<V>() {
            FlatPlanes::new(self)
        } else {
            FlatPlanes::UNUSED
        }
    }

    /// Row `j` prepared for [`at_row`](Self::at_row) from [`prepared`](Self::prepared) planes:
    /// the row part, by the flat route where the type has one.
    #[inline(always)]
    pub fn row_at(&self, flat: &FlatPlanes, j: f32) -> PlaneRow<V> {
        if FlatRow::applies::<V>() {
            // `c` only stands in for the type (`from_flat`'s `like`); the values are in `flat`.
            PlaneRow {
                value: self.c,
                flat: flat.row::<V>(j),
            }
        } else {
            PlaneRow {
                value: self.row(j),
                flat: FlatRow::UNUSED,
            }
        }
    }

    /// [`at_row`](Self::at_row) for four pixels `i` of the row at once (their `w` in the
    /// lanes of `w`), component-major: `out[c]` holds component `c` of the four pixels. For
    /// types for which [`FlatRow::quads`] holds; read a pixel's value with [`lane_of`].
    /// Bit-identical to `at_row` pixel by pixel.
    #[inline(always)]
    pub fn at_row4(&self, row: &PlaneRow<V>, i: Vec4, w: Vec4, out: &mut [Vec4; MAX_FLAT]) {
        debug_assert!(FlatRow::quads::<V>(), "at_row4 on a type without a flat form");
        if FlatRow::applies::<V>() {
            row.flat.at4::<V>(i, w, out);
        }
    }

    /// [`at`](Self::at) on a prepared row, by the flat route where the type has one
    /// (bit-identical either way).
    #[inline(always)]
    pub fn at_row(&self, row: &PlaneRow<V>, i: f32, w: f32) -> V {
        if FlatRow::applies::<V>() {
            row.flat.at(i, w, &row.value)
        } else {
            self.at(&row.value, i, w)
        }
    }
}

/// A row of a triangle's varyings planes, from [`VaryingPlanes::row_at`].
#[derive(Clone, Copy)]
pub struct PlaneRow<V> {
    value: V,
    flat: FlatRow,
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
        let x = S {
            a: Vec3::X,
            b: 1.0,
            c: [1.0, 0.0],
        };
        let y = S {
            a: Vec3::Y,
            b: 2.0,
            c: [0.0, 1.0],
        };
        let z = S {
            a: Vec3::Z,
            b: 4.0,
            c: [2.0, 2.0],
        };
        let r = S::weighted(&x, &y, &z, 0.5, 0.25, 0.25);
        assert_eq!(r.a, Vec3::new(0.5, 0.25, 0.25));
        assert_eq!(r.b, 0.5 + 0.5 + 1.0);
        assert_eq!(r.c, [1.0, 0.75]);
    }

    #[test]
    fn planes_reproduce_the_weighted_sum() {
        // Arbitrary λ/w planes and varyings: the plane route equals the direct GL formula.
        let v = [
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(-4.0, 0.5, 2.0),
            Vec3::new(0.0, 7.0, -1.0),
        ];
        let q = [(0.3, 0.01, -0.02), (0.2, -0.015, 0.01), (0.1, 0.004, 0.012)];
        let planes = VaryingPlanes::new(&v, q);
        for (i, j) in [(0.0, 0.0), (3.0, 5.0), (10.0, 2.0)] {
            let qk: Vec<f32> = q.iter().map(|p| p.0 + p.1 * i + p.2 * j).collect();
            let direct = interpolate(&v, perspective_weights(qk[0], qk[1], qk[2]));
            let via = planes.at(&planes.row(j), i, 1.0 / (qk[0] + qk[1] + qk[2]));
            assert!((direct - via).length() < 1e-5, "{direct} vs {via}");
        }
    }

    /// A varyings type without a flat form: the default `FLAT = false`.
    #[derive(Clone, Copy, Debug, PartialEq)]
    struct Opaque(f32);
    impl Varyings for Opaque {
        fn weighted(x: &Self, y: &Self, z: &Self, a: f32, b: f32, c: f32) -> Self {
            Opaque(x.0 * a + y.0 * b + z.0 * c)
        }
        fn affine(x: &Self, y: &Self, t: f32) -> Self {
            Opaque(x.0 + y.0 * t)
        }
        fn scaled(x: &Self, s: f32) -> Self {
            Opaque(x.0 * s)
        }
    }

    #[derive(Clone, Copy, Debug, PartialEq)]
    struct WithOpaque {
        a: Vec3,
        o: Opaque,
    }
    crate::varyings!(WithOpaque { a, o });

    #[test]
    fn flat_forms_round_trip_in_field_order() {
        const { assert!(S::FLAT && S::COMPONENTS == 6) };
        let x = S {
            a: Vec3::new(1.0, 2.0, 3.0),
            b: 4.0,
            c: [5.0, 6.0],
        };
        let mut flat = [0.0; MAX_FLAT];
        x.to_flat(&mut flat);
        assert_eq!(flat[..7], [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 0.0]);
        let like = S {
            a: Vec3::ZERO,
            b: 0.0,
            c: [0.0; 2],
        };
        assert_eq!(S::from_flat(&flat, &like), x);
        // Tuples and nested arrays, (), and the route's limits.
        type T = (Vec4, [Vec2; 3], f32, ());
        const { assert!(T::FLAT && T::COMPONENTS == 11) };
        let t: T = (
            Vec4::new(1.0, 2.0, 3.0, 4.0),
            [Vec2::new(5.0, 6.0), Vec2::new(7.0, 8.0), Vec2::new(9.0, 10.0)],
            11.0,
            (),
        );
        t.to_flat(&mut flat);
        assert_eq!(flat[..11], core::array::from_fn::<f32, 11, _>(|k| k as f32 + 1.0));
        assert_eq!(T::from_flat(&flat, &(Vec4::ZERO, [Vec2::ZERO; 3], 0.0, ())), t);
        assert!(FlatRow::applies::<[f32; MAX_FLAT]>() && !FlatRow::applies::<[f32; MAX_FLAT + 1]>());
        assert!(!FlatRow::applies::<()>(), "nothing to interpolate");
        // A field without a flat form keeps the whole struct off the flat route.
        assert!(!WithOpaque::FLAT && !FlatRow::applies::<WithOpaque>() && !FlatRow::applies::<(f32, Opaque)>());
    }

    #[test]
    fn flat_route_is_bit_identical_to_field_by_field() {
        // Random planes and offsets, 13 components (as the chromatic shader's varyings).
        type V = (Vec3, Vec3, Vec3, Vec3, f32);
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut r = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 40) as f32 / (1u64 << 24) as f32 * 200.0 - 100.0
        };
        for _ in 0..2000 {
            let mut v = || {
                (
                    Vec3::new(r(), r(), r()),
                    Vec3::new(r(), r(), r()),
                    Vec3::new(r(), r(), r()),
                    Vec3::new(r(), r(), r()),
                    r(),
                )
            };
            let planes = VaryingPlanes {
                c: v(),
                dx: v(),
                dy: v(),
            };
            let (i, j, w) = (r().abs().floor(), r().abs().floor(), r().abs() * 0.01 + 1e-3);
            let row = planes.row(j);
            let flat = planes.at_row(&planes.row_at(&planes.prepared(), j), i, w);
            let direct = planes.at(&row, i, w);
            let bits = |x: &V| {
                let mut f = [0.0; MAX_FLAT];
                x.to_flat(&mut f);
                f.map(f32::to_bits)
            };
            assert_eq!(bits(&flat), bits(&direct), "at ({i}, {j}), w = {w}");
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
