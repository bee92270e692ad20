//! The fast per-pixel path: the reference path's steps ([`super::reference`]), specialized and
//! four pixels at a time where they can be, with the same arithmetic in the same order.
//!
//! **Specialized per draw.** The span loop is compiled once per combination of what a draw can
//! skip, chosen once per tile: colour format (`C`), depth test on or off (`DEPTH`), early or
//! late test (`EARLY_Z`), the common `LESS` compare inlined, and `PLAIN` (no blending, no
//! coverage ids, depth writes on: the opaque draw, whose loop has none of those checks).
//! Measured on the benchmark sphere (callgrind, one thread): with these choices made inside
//! the loop a constant-colour fragment costs about 100 instructions; specialized, a few tens,
//! and `PLAIN` alone takes the frame's tiles from 2.27 to 1.79 ms. Counts are kept in locals,
//! and only the fragments that leave early are counted; the rest follow.
//!
//! **Quads.** Where the depth test comes before shading (or there is none) and the varyings fit
//! the SIMD lanes, a span is walked four pixels at a time while four remain: the early test of
//! the four in lanes, and when all four pass, `1/w` and every varyings component of the four
//! computed component-major (four pixels to a SIMD operation), then the closure called on each
//! pixel in straight-line code. Because the four calls see their inputs component-major, LLVM
//! vectorizes what they do alike (the benchmark closure's 13-float sum becomes 12 vector
//! additions for the four). The quad's results are stored together ([`ColorStore::store4`]:
//! for RGBA8 one 16-byte store from three SSE2 packs, and one of depth) where no lane
//! discarded. A quad that does not pass whole, and a span's last one to three pixels, go one
//! pixel at a time; quads are tried again from the next pixel. The closure is still called
//! exactly once per fragment that passes, in pixel order. Measured on the 13-varying benchmark
//! (two threads, alternated): quads take tiles from 2.65 to 2.11 ms and a fragment from 82 to
//! 56 instructions (callgrind); stored together, 2.12 to 1.94 ms.

use glam::Vec4;
use prism_shaders::lanes::from_fn4;

use super::Tile;
use crate::blend::blend;
use crate::depth::{clamp_to_range, clamp_to_range4, passes4, test_and_write};
use crate::fragment::{FragmentIn, FragmentOutput, FragmentStage};
use crate::framebuffer::{ColorStore, Coverage, store_kept};
use crate::interpolate::{LanePlanes, MAX_COMPONENTS, SpanRow, Varyings, fits_lanes, quad_pixel};
use crate::raster::TILE;
use crate::setup::SetupTriangle;
use crate::state::{BlendState, CompareFunc, DepthState};
use crate::stats::DrawStats;

impl<V: Varyings> Tile<'_, '_, V> {
    /// Pixels `[x0, x1)` of row `y` of one triangle: depth, interpolation, shading, blending,
    /// in quads where it can. With `PLAIN` (no blending, no coverage ids, depth writes on)
    /// those checks leave the loop.
    #[inline(always)]
    pub(super) fn span<C, FS, const DEPTH: bool, const EARLY_Z: bool, const LESS: bool, const PLAIN: bool>(
        &mut self,
        color: &mut C,
        tri: &SetupTriangle<V>,
        lanes: &LanePlanes,
        (y, x0, x1): (i32, i32, i32),
        fragment: &FS,
    ) -> DrawStats
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let st = self.ctx.state;
        // Planes are relative to the triangle's origin pixel; evaluate the row part once.
        let j = (y - tri.bbox[1]) as f32;
        // This span's pixels as slices of their own, so the loop indexes without checks.
        let first = (y - self.rect[1]) as usize * TILE + (x0 - self.rect[0]) as usize;
        let n = (x1 - x0) as usize;
        let mut s = Span {
            tri,
            func: if LESS { CompareFunc::Less } else { st.depth.func },
            depth_state: &st.depth,
            depth_bounds: self.ctx.depth_bounds,
            write_depth: PLAIN || st.depth.write,
            blend: if PLAIN { None } else { st.blend },
            object: st.object_id.wrapping_add(1),
            z_row: tri.z.row_start(j),
            inv_w_row: tri.inv_w.row_start(j),
            // Varyings that fit the lanes are interpolated four components per SIMD operation.
            varyings_row: tri.planes.span_row(lanes, j),
            fy: y as f32 + 0.5,
            depth: &mut self.depth[first..first + n],
            color: color.run_mut(first, n),
            coverage: if PLAIN {
                None
            } else {
                self.coverage.as_deref_mut().map(|c| &mut c[first..first + n])
            },
            quad: [Vec4::ZERO; MAX_COMPONENTS],
            discarded: 0,
            failed: 0,
        };
        // Quads where the depth test, if any, comes before shading and the varyings fit the lanes.
        let quads = (!DEPTH || EARLY_Z) && fits_lanes::<V>();
        // The next pixel's offset from the triangle's origin and its window x, as floats,
        // stepped exactly (integers and half-integers below 2^23).
        let (mut next_i, mut next_fx) = ((x0 - tri.bbox[0]) as f32, x0 as f32 + 0.5);
        let mut next = 0;
        loop {
            // Quads in a loop of their own, so that what they share (the row's values in all
            // four lanes) is set up only for spans with quads.
            while quads && next + 4 <= n && s.quad::<FS, DEPTH, EARLY_Z>(next, next_i, next_fx, fragment) {
                next += 4;
                next_i += 4.0;
                next_fx += 4.0;
            }
            if next >= n {
                break;
            }
            // One pixel; a quad that did not pass whole goes one pixel at a time until the next.
            s.pixel::<FS, DEPTH, EARLY_Z, LESS>(next, next_i, next_fx, fragment);
            next += 1;
            next_i += 1.0;
            next_fx += 1.0;
        }
        s.stats::<DEPTH, EARLY_Z>(n)
    }
}

/// One span of one triangle on the fast path: what its pixels share, its slices of the tile,
/// and what it has counted.
struct Span<'a, C: ?Sized, V> {
    tri: &'a SetupTriangle<V>,
    func: CompareFunc,
    depth_state: &'a DepthState,
    /// The window depth range `[lo, hi]`.
    depth_bounds: (f32, f32),
    write_depth: bool,
    blend: Option<BlendState>,
    /// The coverage id written (`object_id + 1`).
    object: u32,
    /// The depth and `1/w` planes at the row's start.
    z_row: f32,
    inv_w_row: f32,
    varyings_row: SpanRow<V>,
    /// Window y of the row's pixel centres.
    fy: f32,
    depth: &'a mut [f32],
    color: &'a mut C,
    coverage: Option<&'a mut [Coverage]>,
    /// A quad's varyings, component-major (see the module's documentation).
    quad: [Vec4; MAX_COMPONENTS],
    /// Fragments discarded by the shader, and failed by the depth test.
    discarded: u64,
    failed: u64,
}

impl<C: ColorStore + ?Sized, V: Varyings> Span<'_, C, V> {
    /// The counts of a span of `n` pixels. Only the fragments that leave early are counted; the
    /// rest follow. An early test fails fragments before shading, a late one after.
    fn stats<const DEPTH: bool, const EARLY_Z: bool>(&self, n: usize) -> DrawStats {
        let (discarded, failed) = (self.discarded, self.failed);
        let shaded = if DEPTH && EARLY_Z { n as u64 - failed } else { n as u64 };
        let written = if DEPTH && EARLY_Z {
            shaded - discarded
        } else {
            shaded - discarded - failed
        };
        DrawStats {
            fragments_shaded: shaded,
            fragments_discarded: discarded,
            fragments_depth_failed: failed,
            fragments_written: written,
            ..DrawStats::default()
        }
    }

    /// Pixels `k..k + 4` (offsets `i..i + 4` from the triangle's origin, window x from `fx`) if
    /// all four pass the (early) depth test: their varyings interpolated component-major, four
    /// pixels to a SIMD operation, the closure called on each in straight-line code, and the
    /// four results stored together; if all four fail it, only counted. Returns `false`, having
    /// done nothing, otherwise.
    #[inline(always)]
    fn quad<FS, const DEPTH: bool, const EARLY_Z: bool>(&mut self, k: usize, i: f32, fx: f32, fragment: &FS) -> bool
    where
        FS: FragmentStage<V>,
    {
        let tri = self.tri;
        let (lo, hi) = self.depth_bounds;
        let i4 = Vec4::splat(i) + Vec4::new(0.0, 1.0, 2.0, 3.0);
        let z4 = clamp_to_range4(Vec4::splat(tri.z.dx) * i4 + Vec4::splat(self.z_row), lo, hi);
        if DEPTH {
            match passes4(self.func, z4, Vec4::from_slice(&self.depth[k..k + 4])) {
                0xF => {}
                // All four behind what is drawn, tested before shading: nothing to do.
                0 if EARLY_Z => {
                    self.failed += 4;
                    return true;
                }
                _ => return false,
            }
        }
        let inv_w4 = Vec4::splat(tri.inv_w.dx) * i4 + Vec4::splat(self.inv_w_row);
        self.varyings_row
            .lanes()
            .quad::<V>(i4, Vec4::ONE / inv_w4, &mut self.quad);
        let (z4, inv_w4) = (z4.to_array(), inv_w4.to_array());
        let input = |l: usize| FragmentIn {
            frag_coord: Vec4::new(fx + l as f32, self.fy, z4[l], inv_w4[l]),
            front_facing: tri.front_facing,
            primitive_id: tri.primitive,
            helper: false,
        };
        let (mut src, mut keep) = ([Vec4::ZERO; 4], [false; 4]);
        if FS::LANES {
            // A lane-wide fragment stage: the four at once.
            let varyings: [V; 4] = from_fn4(|l| quad_pixel(&self.quad, l));
            let [v0, v1, v2, v3] = &varyings;
            let out = fragment.shade4(&[input(0), input(1), input(2), input(3)], [v0, v1, v2, v3]);
            for (l, o) in out.into_iter().enumerate() {
                if let Some((s, _)) = o.resolve() {
                    (src[l], keep[l]) = (s, true);
                }
            }
        } else {
            // One call a pixel in straight-line code, each reading its lane's components (an
            // array of the four varyings first costs 13 varyings 12 % more instructions).
            for l in 0..4 {
                if let Some((s, _)) = fragment.shade(&input(l), &quad_pixel(&self.quad, l)).resolve() {
                    (src[l], keep[l]) = (s, true);
                }
            }
        }
        // The four results stored together (a shader that cannot discard keeps all).
        self.discarded += keep.iter().filter(|&&k| !k).count() as u64;
        if DEPTH && self.write_depth {
            store_kept(&mut self.depth[k..k + 4], z4, keep);
        }
        if let Some(b) = &self.blend {
            for (l, s) in src.iter_mut().enumerate() {
                *s = blend(b, *s, self.color.load(k + l), C::FIXED_POINT);
            }
        }
        self.color.store4(k, src, keep);
        if let Some(cov) = &mut self.coverage {
            let written = Coverage {
                object: self.object,
                primitive: tri.primitive,
            };
            for l in 0..4 {
                if keep[l] {
                    cov[k + l] = written;
                }
            }
        }
        true
    }

    /// Pixel `k` (offset `i` from the triangle's origin, window x `fx`): the reference path's
    /// steps, specialized.
    #[inline(always)]
    fn pixel<FS, const DEPTH: bool, const EARLY_Z: bool, const LESS: bool>(
        &mut self,
        k: usize,
        i: f32,
        fx: f32,
        fragment: &FS,
    ) where
        FS: FragmentStage<V>,
    {
        let tri = self.tri;
        let (lo, hi) = self.depth_bounds;
        // Window depth: linear in window space, clamped to the depth range.
        let z = clamp_to_range(tri.z.dx * i + self.z_row, lo, hi);
        let stored = if DEPTH { self.depth[k] } else { 1.0 };
        // 1/w at the pixel: the denominator of GL's perspective-correct interpolation.
        let inv_w = tri.inv_w.dx * i + self.inv_w_row;
        let passes = if LESS { z < stored } else { self.func.passes(z, stored) };
        if DEPTH && EARLY_Z && !passes {
            self.failed += 1;
            return;
        }
        let varyings = tri.planes.span_pixel(&self.varyings_row, i, 1.0 / inv_w);
        let input = FragmentIn {
            frag_coord: Vec4::new(fx, self.fy, z, inv_w),
            front_facing: tri.front_facing,
            primitive_id: tri.primitive,
            helper: false,
        };
        let Some((src, frag_depth)) = fragment.shade(&input, &varyings).resolve() else {
            self.discarded += 1;
            return;
        };
        if DEPTH {
            if EARLY_Z {
                if self.write_depth {
                    self.depth[k] = z;
                }
            } else if !test_and_write(self.depth_state, frag_depth.unwrap_or(z), &mut self.depth[k]) {
                self.failed += 1;
                return;
            }
        }
        match &self.blend {
            Some(b) => self.color.store(k, blend(b, src, self.color.load(k), C::FIXED_POINT)),
            None => self.color.store(k, src),
        }
        if let Some(cov) = &mut self.coverage {
            cov[k] = Coverage {
                object: self.object,
                primitive: tri.primitive,
            };
        }
    }
}
