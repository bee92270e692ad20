//! A triangle's varyings as planes over its pixels, and the same planes laid out in SIMD lanes.
//!
//! The reference path evaluates [`VaryingPlanes`] through the varyings type's own arithmetic:
//! [`row_start`](VaryingPlanes::row_start) once per row, [`pixel`](VaryingPlanes::pixel) per
//! pixel. The fast path evaluates the same planes as [`LanePlanes`] (laid out once per triangle
//! and tile): a [`LaneRow`] per span, then one pixel ([`LaneRow::pixel`]) or four pixels at once
//! ([`LaneRow::quad`], component-major), or a 2×2 quad ([`LanePlanes::quad_at`]). Every route computes `(c + dy·j + dx·i)·w` in the
//! same order of operations, so all give the same bits.

use glam::Vec4;

use super::{MAX_COMPONENTS, Varyings};

/// The most components a varyings type may have to be interpolated in lanes (the slide shaders'
/// all fit: the chromatic one has 13). A larger type takes its own arithmetic, with the same
/// bits. The lane layouts are this small because they are laid out often: a triangle's planes
/// in every tile it touches, a row's in every span.
pub const LANE_COMPONENTS: usize = 16;

/// Lane groups of four components.
const GROUPS: usize = LANE_COMPONENTS / 4;

/// Whether `V` is interpolated in SIMD lanes on the fast path: at most [`LANE_COMPONENTS`].
#[inline(always)]
pub const fn fits_lanes<V: Varyings>() -> bool {
    V::COMPONENTS <= LANE_COMPONENTS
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
    /// The planes of `Σ λk·Vk/wk` from the three `λk/wk` planes `(c, dx, dy)`: each
    /// component `x·a + y·b + z·c` ([`Varyings::weighted`]'s arithmetic), in SIMD lanes where
    /// the type fits them.
    #[inline]
    pub fn new(v: [&V; 3], q: [(f32, f32, f32); 3]) -> Self {
        if fits_lanes::<V>() {
            return Self::new_in_lanes(v, q);
        }
        let plane = |f: fn(&(f32, f32, f32)) -> f32| V::weighted(v[0], v[1], v[2], f(&q[0]), f(&q[1]), f(&q[2]));
        VaryingPlanes {
            c: plane(|q| q.0),
            dx: plane(|q| q.1),
            dy: plane(|q| q.2),
        }
    }

    /// [`new`](Self::new) four components to a lane: the arithmetic of the derived and glam
    /// types' `weighted`, operation for operation (~180 instructions a 13-component triangle
    /// one component at a time, callgrind).
    #[inline(always)]
    fn new_in_lanes(v: [&V; 3], q: [(f32, f32, f32); 3]) -> Self {
        let components = |v: &V| {
            let mut f = [0.0; LANE_COMPONENTS];
            v.write_components(&mut f[..V::COMPONENTS]);
            f
        };
        let [x, y, z] = [components(v[0]), components(v[1]), components(v[2])];
        let plane = |[a, b, c]: [f32; 3]| {
            let mut out = [0.0; LANE_COMPONENTS];
            for g in 0..V::COMPONENTS.div_ceil(4) {
                let lanes = |f: &[f32; LANE_COMPONENTS]| Vec4::from_slice(&f[4 * g..4 * g + 4]);
                (lanes(&x) * a + lanes(&y) * b + lanes(&z) * c).write_to_slice(&mut out[4 * g..4 * g + 4]);
            }
            V::from_components(&out)
        };
        VaryingPlanes {
            c: plane([q[0].0, q[1].0, q[2].0]),
            dx: plane([q[0].1, q[1].1, q[2].1]),
            dy: plane([q[0].2, q[1].2, q[2].2]),
        }
    }

    /// The numerators at the start of row offset `j`: `c + dy·j`.
    #[inline(always)]
    pub fn row_start(&self, j: f32) -> V {
        V::affine(&self.c, &self.dy, j)
    }

    /// The varyings at column offset `i` of a row, from the row's start and `w` there (the
    /// reciprocal of the interpolated `1/w`): `(row_start + dx·i)·w`.
    #[inline(always)]
    pub fn pixel(&self, row_start: &V, i: f32, w: f32) -> V {
        V::scaled(&V::affine(row_start, &self.dx, i), w)
    }

    /// These planes in SIMD lanes, for the fast path (once per triangle and tile).
    #[inline(always)]
    pub fn to_lanes(&self) -> LanePlanes {
        if !fits_lanes::<V>() {
            return LanePlanes::UNUSED;
        }
        let lanes = |v: &V| {
            let mut f = [0.0; LANE_COMPONENTS];
            v.write_components(&mut f[..V::COMPONENTS]);
            std::array::from_fn(|k| Vec4::from_slice(&f[4 * k..4 * k + 4]))
        };
        LanePlanes {
            c: lanes(&self.c),
            dx: lanes(&self.dx),
            dy: lanes(&self.dy),
        }
    }

    /// Row `j` for the fast path: in lanes where the type fits them, otherwise the row's start.
    #[inline(always)]
    pub fn span_row(&self, lanes: &LanePlanes, j: f32) -> SpanRow<V> {
        if fits_lanes::<V>() {
            // `c` is never read: the values are in the lanes.
            SpanRow {
                start: self.c,
                lanes: lanes.row::<V>(j),
            }
        } else {
            SpanRow {
                start: self.row_start(j),
                lanes: LaneRow::UNUSED,
            }
        }
    }

    /// [`pixel`](Self::pixel) on the fast path's row (bit-identical to it).
    #[inline(always)]
    pub fn span_pixel(&self, row: &SpanRow<V>, i: f32, w: f32) -> V {
        if fits_lanes::<V>() {
            row.lanes.pixel(i, w)
        } else {
            self.pixel(&row.start, i, w)
        }
    }
}

/// A row of a triangle's varyings on the fast path, from [`VaryingPlanes::span_row`].
#[derive(Clone, Copy)]
pub struct SpanRow<V> {
    start: V,
    lanes: LaneRow,
}

impl<V> SpanRow<V> {
    /// The row in lanes (for [`LaneRow::quad`]; meaningful where [`fits_lanes`] holds).
    #[inline(always)]
    pub fn lanes(&self) -> &LaneRow {
        &self.lanes
    }
}

/// A triangle's varyings planes in SIMD lanes, four components to a lane group: laid out once
/// per triangle and tile, so that a span only evaluates `c + dy·j` in lanes.
#[derive(Clone, Copy)]
pub struct LanePlanes {
    c: [Vec4; GROUPS],
    dx: [Vec4; GROUPS],
    dy: [Vec4; GROUPS],
}

impl LanePlanes {
    /// Planes for types that do not fit the lanes (never read).
    pub const UNUSED: LanePlanes = LanePlanes {
        c: [Vec4::ZERO; GROUPS],
        dx: [Vec4::ZERO; GROUPS],
        dy: [Vec4::ZERO; GROUPS],
    };

    /// Row `j`: [`VaryingPlanes::row_start`]'s arithmetic (`c + dy·j`) in lanes, bit-identical.
    #[inline(always)]
    pub fn row<V: Varyings>(&self, j: f32) -> LaneRow {
        let mut start = [Vec4::ZERO; GROUPS];
        for (k, r) in start.iter_mut().enumerate().take(V::COMPONENTS.div_ceil(4)) {
            *r = self.c[k] + self.dy[k] * j;
        }
        LaneRow { start, dx: self.dx }
    }

    /// A 2×2 quad's varyings, lane `l` at offsets `(i[l], j[l])` with its `w[l]`, written
    /// component-major to lanes `h..h + 4` of `out` (`out[c][h + l]`): `(c + dy·j + dx·i)·w`,
    /// the arithmetic of [`VaryingPlanes::row_start`] then [`VaryingPlanes::pixel`] lane for
    /// lane, so that a quad's two rows need no row of their own.
    #[inline(always)]
    pub fn quad_at<V: Varyings>(&self, (i, j, w): (Vec4, Vec4, Vec4), out: &mut [[f32; 8]], h: usize) {
        debug_assert!(fits_lanes::<V>(), "a quad of a type that does not fit the lanes");
        let arrays = |v: &[Vec4; GROUPS]| v.map(|v| v.to_array());
        let (c, dx, dy) = (arrays(&self.c), arrays(&self.dx), arrays(&self.dy));
        for (k, out) in out.iter_mut().enumerate().take(V::COMPONENTS) {
            let (g, m) = (k / 4, k % 4);
            let start = Vec4::splat(c[g][m]) + Vec4::splat(dy[g][m]) * j;
            ((start + Vec4::splat(dx[g][m]) * i) * w).write_to_slice(&mut out[h..h + 4]);
        }
    }
}

/// A triangle row's numerators and their change per pixel, four components to a lane group.
#[derive(Clone, Copy)]
pub struct LaneRow {
    start: [Vec4; GROUPS],
    dx: [Vec4; GROUPS],
}

impl LaneRow {
    /// A row for types that do not fit the lanes (never read).
    pub const UNUSED: LaneRow = LaneRow {
        start: [Vec4::ZERO; GROUPS],
        dx: [Vec4::ZERO; GROUPS],
    };

    /// The varyings at column offset `i`: `(start + dx·i)·w` for every component, the
    /// arithmetic of [`VaryingPlanes::pixel`] operation for operation.
    #[inline(always)]
    pub fn pixel<V: Varyings>(&self, i: f32, w: f32) -> V {
        let mut out = [0.0; LANE_COMPONENTS];
        for k in 0..V::COMPONENTS.div_ceil(4) {
            ((self.start[k] + self.dx[k] * i) * w).write_to_slice(&mut out[4 * k..4 * k + 4]);
        }
        V::from_components(&out)
    }

    /// Four pixels at once (column offsets `i` and their `w`, one pixel per lane),
    /// component-major: `out[c]` holds component `c` of the four pixels,
    /// `(start_c + dx_c·i_l)·w_l`, the arithmetic of [`pixel`](Self::pixel) lane for lane. Read a
    /// pixel's value with [`quad_pixel`].
    #[inline(always)]
    pub fn quad<V: Varyings>(&self, i: Vec4, w: Vec4, out: &mut [Vec4; MAX_COMPONENTS]) {
        debug_assert!(fits_lanes::<V>(), "a quad of a type that does not fit the lanes");
        // As arrays: indexing a `Vec4` by a lane number compiled to a jump table.
        let (start, dx): ([[f32; 4]; GROUPS], [[f32; 4]; GROUPS]) =
            (self.start.map(|v| v.to_array()), self.dx.map(|v| v.to_array()));
        for c in 0..V::COMPONENTS {
            out[c] = (Vec4::splat(start[c / 4][c % 4]) + Vec4::splat(dx[c / 4][c % 4]) * i) * w;
        }
    }
}

/// Pixel `l` (0 to 3) of a quad's component-major varyings ([`LaneRow::quad`]), as the type.
#[inline(always)]
pub fn quad_pixel<V: Varyings>(quad: &[Vec4; MAX_COMPONENTS], l: usize) -> V {
    let mut f = [0.0; MAX_COMPONENTS];
    for (c, x) in f.iter_mut().enumerate().take(V::COMPONENTS) {
        *x = quad[c][l];
    }
    V::from_components(&f)
}
