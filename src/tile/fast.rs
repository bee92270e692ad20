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

use super::Tile;
use crate::blend::blend;
use crate::depth::{clamp_to_range, clamp_to_range4, passes4, test_and_write};
use crate::fragment::{FragmentIn, FragmentOutput};
use crate::framebuffer::{ColorStore, store_kept};
use crate::interpolate::{LanePlanes, MAX_COMPONENTS, Varyings, fits_lanes, quad_pixel};
use crate::raster::TILE;
use crate::setup::SetupTriangle;
use crate::state::CompareFunc;
use crate::stats::DrawStats;
impl<V: Varyings> Tile<'_, '_, V> {
    /// Pixels `[x0, x1)` of row `y` of one triangle: depth, interpolation, shading, blending,
    /// in quads where it can. With `PLAIN` (no blending, no coverage ids, depth writes on)
    /// those checks leave the loop.
    #[inline(always)]
    pub(super) fn span<C, O, FS, const DEPTH: bool, const EARLY_Z: bool, const LESS: bool, const PLAIN: bool>(
        &mut self,
        color: &mut C,
        tri: &SetupTriangle<V>,
        lanes: &LanePlanes,
        (y, x0, x1): (i32, i32, i32),
        fragment: &FS,
    ) -> DrawStats
    where
        C: ColorStore + ?Sized,
        O: FragmentOutput,
        FS: Fn(&FragmentIn, &V) -> O + Sync,
    {
        let st = self.ctx.state;
        let func = if LESS { CompareFunc::Less } else { st.depth.func };
        let passes = |z: f32, stored: f32| if LESS { z < stored } else { func.passes(z, stored) };
        // Quads where the depth test, if any, comes before shading and the varyings fit the lanes.
        let quads = (!DEPTH || EARLY_Z) && fits_lanes::<V>();
        let (lo, hi) = self.ctx.depth_bounds;
        let (write_depth, blend_state) = if PLAIN {
            (true, None)
        } else {
            (st.depth.write, st.blend)
        };
        let object = st.object_id.wrapping_add(1);
        // Planes are relative to the triangle's origin pixel; evaluate the row part once.
        let j = (y - tri.bbox[1]) as f32;
        let z_row = tri.z.row_start(j);
        let inv_w_row = tri.inv_w.row_start(j);
        // Varyings that fit the lanes are interpolated four components per SIMD operation.
        let varyings_row = tri.planes.span_row(lanes, j);
        // This span's pixels as slices of their own, so the loop indexes without checks.
        let first = (y - self.rect[1]) as usize * TILE + (x0 - self.rect[0]) as usize;
        let n = (x1 - x0) as usize;
        let depth = &mut self.depth[first..first + n];
        let color = color.run_mut(first, n);
        let mut coverage = if PLAIN {
            None
        } else {
            self.coverage.as_deref_mut().map(|c| &mut c[first..first + n])
        };
        let fy = y as f32 + 0.5;
        // The next pixel's offset from the triangle's origin and its window x, as floats,
        // stepped exactly (integers and half-integers below 2^23).
        let mut next_i = (x0 - tri.bbox[0]) as f32;
        let mut next_fx = x0 as f32 + 0.5;
        // Only the fragments that leave early are counted; the rest follow (one add per pixel
        // less in the loop).
        let (mut discarded, mut failed) = (0u64, 0u64);
        // A quad's varyings, component-major (see the module's documentation).
        let mut quad = [Vec4::ZERO; MAX_COMPONENTS];
        let mut next = 0;
        loop {
            // Four pixels at once where all four pass the (early) depth test: their varyings
            // interpolated component-major, four pixels to a SIMD operation, and the closure
            // called on each in straight-line code. A loop of its own, so that what the quads
            // share (the row's values in all four lanes) is set up only for spans with quads.
            while quads && next + 4 <= n {
                let k = next;
                let i4 = Vec4::splat(next_i) + Vec4::new(0.0, 1.0, 2.0, 3.0);
                let z4 = clamp_to_range4(Vec4::splat(tri.z.dx) * i4 + Vec4::splat(z_row), lo, hi);
                if DEPTH && passes4(func, z4, Vec4::from_slice(&depth[k..k + 4])) != 0xF {
                    // One pixel at a time until a quad passes whole.
                    break;
                }
                {
                    next += 4;
                    next_i += 4.0;
                    let fx = next_fx;
                    next_fx += 4.0;
                    let inv_w4 = Vec4::splat(tri.inv_w.dx) * i4 + Vec4::splat(inv_w_row);
                    varyings_row.lanes().quad::<V>(i4, Vec4::ONE / inv_w4, &mut quad);
                    let (z4, inv_w4) = (z4.to_array(), inv_w4.to_array());
                    let (mut src, mut keep) = ([Vec4::ZERO; 4], [false; 4]);
                    for l in 0..4 {
                        let varyings = quad_pixel(&quad, l);
                        let input = FragmentIn {
                            frag_coord: Vec4::new(fx + l as f32, fy, z4[l], inv_w4[l]),
                            front_facing: tri.front_facing,
                        };
                        if let Some((s, _)) = fragment(&input, &varyings).resolve() {
                            (src[l], keep[l]) = (s, true);
                        }
                    }
                    // The four results stored together (a shader that cannot discard keeps all).
                    discarded += keep.iter().filter(|&&k| !k).count() as u64;
                    if DEPTH && write_depth {
                        store_kept(&mut depth[k..k + 4], z4, keep);
                    }
                    if let Some(b) = &blend_state {
                        for (l, s) in src.iter_mut().enumerate() {
                            *s = blend(b, *s, color.load(k + l), C::FIXED_POINT);
                        }
                    }
                    color.store4(k, src, keep);
                    if let Some(cov) = &mut coverage {
                        for l in 0..4 {
                            if keep[l] {
                                cov[k + l] = object;
                            }
                        }
                    }
                }
            }
            if next >= n {
                break;
            }
            // One pixel.
            let k = next;
            let (i, fx) = (next_i, next_fx);
            next += 1;
            next_i += 1.0;
            next_fx += 1.0;
            // Window depth: linear in window space, clamped to the depth range.
            let z = clamp_to_range(tri.z.dx * i + z_row, lo, hi);
            let stored = if DEPTH { depth[k] } else { 1.0 };
            // 1/w at the pixel: the denominator of GL's perspective-correct interpolation.
            let inv_w = tri.inv_w.dx * i + inv_w_row;
            if DEPTH && EARLY_Z && !passes(z, stored) {
                failed += 1;
                continue;
            }
            let varyings = tri.planes.span_pixel(&varyings_row, i, 1.0 / inv_w);
            let input = FragmentIn {
                frag_coord: Vec4::new(fx, fy, z, inv_w),
                front_facing: tri.front_facing,
            };
            let Some((src, frag_depth)) = fragment(&input, &varyings).resolve() else {
                discarded += 1;
                continue;
            };
            if DEPTH {
                if EARLY_Z {
                    if write_depth {
                        depth[k] = z;
                    }
                } else {
                    if !test_and_write(&st.depth, frag_depth.unwrap_or(z), &mut depth[k]) {
                        failed += 1;
                        continue;
                    }
                }
            }
            match &blend_state {
                Some(b) => color.store(k, blend(b, src, color.load(k), C::FIXED_POINT)),
                None => color.store(k, src),
            }
            if let Some(cov) = &mut coverage {
                cov[k] = object;
            }
        }
        // An early test fails fragments before shading, a late one after.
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
}
