//! Drawing one tile: the per-pixel end of the pipeline, connected.
//!
//! For each triangle binned to the tile, in API order: the rasterizer's covered spans
//! ([`crate::raster::spans`]), then per pixel the depth plane, the early depth test
//! ([`crate::depth`]), interpolation ([`crate::interpolate`]), the fragment closure
//! ([`crate::fragment`]), the late depth test, blending ([`crate::blend`]) and the store in the
//! framebuffer's format ([`crate::framebuffer::ColorStore`]).
//!
//! The span loop is compiled once per combination of what a draw can skip, chosen once per tile:
//! colour format (`C`), depth test on/off (`DEPTH`), early or late test (`EARLY_Z`), the
//! common `LESS` compare inlined, and `PLAIN` (no blending, no coverage ids, depth writes on:
//! the opaque draw, whose loop has none of those checks). Measured on the benchmark sphere
//! (callgrind, one thread): with these choices made at run time inside the loop a
//! constant-colour fragment cost about 100 instructions; specialized, it costs a few tens, and
//! `PLAIN` took the frame's tiles from 2.27 to 1.79 ms. Counters are kept in locals.
//!
//! **Quads.** Where the depth test comes before shading (or there is none) and the varyings
//! have a flat form, the span is walked four pixels at a time while four remain: the early
//! test of the four in SIMD lanes, and when all four pass, `1/w` and every varyings component
//! of the four computed component-major (four pixels to a SIMD operation), then the closure
//! called on each pixel in straight-line code. Because the four calls see their inputs
//! component-major, LLVM vectorizes what they do in common across the four pixels (the
//! benchmark closure's 13-float sum becomes 12 vector additions for the four). Otherwise (a
//! quad that does not all pass, the last pixels of a span) one pixel at a time, as before. The
//! closure is still called exactly once per fragment that passes, in pixel order, and the
//! arithmetic is the same lane for lane, so the image is bit-identical either way (tested).
//! Measured on the 13-varying benchmark (alternated, two threads): tiles 2.65 → 2.11 ms,
//! 82 → 56 instructions a fragment in quads (callgrind); constant colour 0.80 → 0.76 ms.
//! The quad's results are then stored together ([`ColorStore::store4`]: one 16-byte store of
//! RGBA8 from three SSE2 packs, one of depth) where no lane discarded: 13 varyings 2.12 →
//! 1.94 ms, constant colour 0.78 → 0.72 ms (callgrind, five frames: 337.0 M → 311.6 M and
//! 140.4 M → 130.3 M instructions). The quads run in a loop of their own inside the span's
//! loop (311.6 M → 298.6 M); after a quad that does not pass whole, one pixel goes alone and
//! quads are tried again from the next.
//!
//! Tried and measured slower, in an earlier round: a two-pass span (early depth test four
//! pixels at a time in SSE2 lanes, then the closure per surviving pixel, one at a time). With
//! spans of 6.6 pixels then, the second variable-length loop per span cost a branch miss more
//! than the lanes saved (raster 2.2 → 2.8 ms on one thread). Quads shade in lanes too, and
//! only whole quads take that path, so they need no second loop over survivors.

use glam::Vec4;

use crate::blend::blend;
use crate::depth::{clamp_to_range, clamp_to_range4, passes4, test_and_write};
use crate::fragment::{FragmentIn, FragmentOutput};
use crate::framebuffer::{ColorStore, ColorTile, TileMut, store_kept};
use crate::interpolate::{Barycentrics, FlatPlanes, FlatRow, MAX_FLAT, Varyings, lane_of, perspective_weights};
use crate::raster::{TILE, TileGrid, binned, spans};
use crate::setup::SetupTriangle;
use crate::state::{CompareFunc, State};
use crate::stats::DrawStats;
use crate::trace::{DepthOutcome, FragmentRecord, PixelTrace};

/// What every tile of a draw shares.
pub(crate) struct TileContext<'a> {
    /// The draw's fixed-function state.
    pub state: &'a State,
    /// The framebuffer's tiles.
    pub grid: TileGrid,
    /// The pixel to trace, if any.
    pub trace: Option<(u32, u32)>,
    /// The window depth range `[min(n, f), max(n, f)]`.
    pub depth_bounds: (f32, f32),
}

/// Draws the triangles `list` (indices into `setup`) into one tile.
pub(crate) fn draw_tile<V, O, FS>(
    ctx: &TileContext<'_>,
    mut tile: TileMut<'_>,
    list: &[u32],
    setup: &[Vec<SetupTriangle<V>>],
    fragment: &FS,
) -> (DrawStats, Option<PixelTrace<V>>)
where
    V: Varyings,
    O: FragmentOutput,
    FS: Fn(&FragmentIn, &V) -> O + Sync,
{
    tile.apply_clears();
    let TileMut {
        index,
        color,
        depth,
        coverage,
        ..
    } = tile;
    let t = Tile {
        ctx,
        index,
        depth,
        coverage,
        stats: DrawStats::default(),
        records: Vec::new(),
    };
    match color {
        ColorTile::Rgba8(c) => t.draw_in::<[[u8; 4]], O, FS>(c, list, setup, fragment),
        ColorTile::Rgba32F(c) => t.draw_in::<[Vec4], O, FS>(c, list, setup, fragment),
    }
}

/// One tile's buffers (other than colour) and what drawing it has counted.
struct Tile<'a, 'c, V> {
    ctx: &'a TileContext<'c>,
    index: usize,
    depth: &'a mut [f32],
    coverage: Option<&'a mut [u32]>,
    stats: DrawStats,
    records: Vec<FragmentRecord<V>>,
}

impl<V: Varyings> Tile<'_, '_, V> {
    /// Picks the span loop compiled for this draw's depth mode, then draws.
    fn draw_in<C, O, FS>(
        mut self,
        color: &mut C,
        list: &[u32],
        setup: &[Vec<SetupTriangle<V>>],
        fragment: &FS,
    ) -> (DrawStats, Option<PixelTrace<V>>)
    where
        C: ColorStore + ?Sized,
        O: FragmentOutput,
        FS: Fn(&FragmentIn, &V) -> O + Sync,
    {
        let st = self.ctx.state;
        let early = st.early_z && !O::WRITES_DEPTH;
        let less = st.depth.func == CompareFunc::Less;
        // The common opaque draw: no blending, no coverage ids, depth writes on (when tested).
        let plain = st.blend.is_none() && self.coverage.is_none() && (st.depth.write || !st.depth.test);
        match (st.depth.test, early, less, plain) {
            (false, _, _, true) => self.triangles::<C, O, FS, false, false, false, true>(color, list, setup, fragment),
            (false, _, _, false) => {
                self.triangles::<C, O, FS, false, false, false, false>(color, list, setup, fragment)
            }
            (true, true, true, true) => {
                self.triangles::<C, O, FS, true, true, true, true>(color, list, setup, fragment)
            }
            (true, true, true, false) => {
                self.triangles::<C, O, FS, true, true, true, false>(color, list, setup, fragment)
            }
            (true, true, false, true) => {
                self.triangles::<C, O, FS, true, true, false, true>(color, list, setup, fragment)
            }
            (true, true, false, false) => {
                self.triangles::<C, O, FS, true, true, false, false>(color, list, setup, fragment)
            }
            (true, false, true, true) => {
                self.triangles::<C, O, FS, true, false, true, true>(color, list, setup, fragment)
            }
            (true, false, true, false) => {
                self.triangles::<C, O, FS, true, false, true, false>(color, list, setup, fragment)
            }
            (true, false, false, true) => {
                self.triangles::<C, O, FS, true, false, false, true>(color, list, setup, fragment)
            }
            (true, false, false, false) => {
                self.triangles::<C, O, FS, true, false, false, false>(color, list, setup, fragment)
            }
        }
        let rect = self.ctx.grid.rect(self.index);
        let trace = self.traced_pixel(rect).map(|(x, y)| PixelTrace {
            x: x as u32,
            y: y as u32,
            fragments: self.records,
        });
        (self.stats, trace)
    }

    /// The traced pixel, when it lies in this tile.
    fn traced_pixel(&self, rect: [i32; 4]) -> Option<(i32, i32)> {
        let (x, y) = self.ctx.trace?;
        let (x, y) = (x as i32, y as i32);
        (x >= rect[0] && x < rect[2] && y >= rect[1] && y < rect[3]).then_some((x, y))
    }

    fn triangles<C, O, FS, const DEPTH: bool, const EARLY_Z: bool, const LESS: bool, const PLAIN: bool>(
        &mut self,
        color: &mut C,
        list: &[u32],
        setup: &[Vec<SetupTriangle<V>>],
        fragment: &FS,
    ) where
        C: ColorStore + ?Sized,
        O: FragmentOutput,
        FS: Fn(&FragmentIn, &V) -> O + Sync,
    {
        let rect = self.ctx.grid.rect(self.index);
        let traced = self.traced_pixel(rect);
        // Counted in locals (registers), not in `self.stats` (memory) once per span.
        let mut n = DrawStats::default();
        for &t in list {
            let tri = binned(setup, t);
            let planes = tri.planes.prepared();
            spans(tri, rect, |y, x0, x1| {
                n.fragments_covered += (x1 - x0) as u64;
                match traced {
                    // Split the traced pixel out so the untraced loop stays the fast one.
                    Some((tx, ty)) if ty == y && (x0..x1).contains(&tx) => {
                        n += self.span::<C, O, FS, DEPTH, EARLY_Z, LESS, PLAIN, false>(
                            color, tri, &planes, rect, y, x0, tx, fragment,
                        );
                        n += self.span::<C, O, FS, DEPTH, EARLY_Z, LESS, false, true>(
                            color,
                            tri,
                            &planes,
                            rect,
                            y,
                            tx,
                            tx + 1,
                            fragment,
                        );
                        n += self.span::<C, O, FS, DEPTH, EARLY_Z, LESS, PLAIN, false>(
                            color,
                            tri,
                            &planes,
                            rect,
                            y,
                            tx + 1,
                            x1,
                            fragment,
                        );
                    }
                    _ => {
                        n += self.span::<C, O, FS, DEPTH, EARLY_Z, LESS, PLAIN, false>(
                            color, tri, &planes, rect, y, x0, x1, fragment,
                        )
                    }
                }
            });
        }
        self.stats += n;
    }

    /// Pixels `[x0, x1)` of row `y` of one triangle: depth, interpolation, shading, blending,
    /// in quads where it can (see the module's documentation). With `PLAIN` (no blending, no
    /// coverage ids, depth writes on) those checks leave the loop; with `TRACE`, also records
    /// each fragment (used for the one traced pixel only, always one pixel at a time).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn span<C, O, FS, const DEPTH: bool, const EARLY_Z: bool, const LESS: bool, const PLAIN: bool, const TRACE: bool>(
        &mut self,
        color: &mut C,
        tri: &SetupTriangle<V>,
        planes: &FlatPlanes,
        rect: [i32; 4],
        y: i32,
        x0: i32,
        x1: i32,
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
        // Quads where the depth test, if any, comes before shading, the varyings have a flat
        // form (or are empty), and no pixel is traced.
        let quads = (!DEPTH || EARLY_Z) && !TRACE && FlatRow::quads::<V>();
        let (lo, hi) = self.ctx.depth_bounds;
        let (write_depth, blend_state) = if PLAIN {
            (true, None)
        } else {
            (st.depth.write, st.blend)
        };
        let object = st.object_id.wrapping_add(1);
        // Planes are relative to the triangle's origin pixel; evaluate the row part once.
        let j = (y - tri.bbox[1]) as f32;
        let z_row = tri.z.c + tri.z.dy * j;
        let inv_w_row = tri.inv_w.c + tri.inv_w.dy * j;
        // Varyings with a flat form are interpolated four components per SIMD operation.
        let varyings_row = tri.planes.row_at(planes, j);
        // This span's pixels as slices of their own, so the loop indexes without checks.
        let first = (y - rect[1]) as usize * TILE + (x0 - rect[0]) as usize;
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
        let mut soa = [Vec4::ZERO; MAX_FLAT];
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
                    tri.planes.at_row4(&varyings_row, i4, Vec4::ONE / inv_w4, &mut soa);
                    let (z4, inv_w4) = (z4.to_array(), inv_w4.to_array());
                    let (mut src, mut keep) = ([Vec4::ZERO; 4], [false; 4]);
                    for l in 0..4 {
                        let varyings = lane_of(&soa, l, &varyings_row);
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
            let mut record = TRACE
                .then(|| {
                    let q = tri.q.map(|q| q.at(i, j));
                    (q, tri.planes.at_row(&varyings_row, i, 1.0 / inv_w))
                })
                .map(|(q, varyings)| FragmentRecord {
                    primitive: tri.primitive,
                    front_facing: tri.front_facing,
                    barycentrics: Barycentrics {
                        window: [q[0] * tri.w[0], q[1] * tri.w[1], q[2] * tri.w[2]],
                        perspective: perspective_weights(q[0], q[1], q[2]),
                    },
                    vertex_varyings: [varyings; 3],
                    varyings,
                    depth: z,
                    stored_depth: stored,
                    depth_test: if DEPTH {
                        DepthOutcome::Passed
                    } else {
                        DepthOutcome::Disabled
                    },
                    shader_output: None,
                    written: None,
                });
            if DEPTH && EARLY_Z && !passes(z, stored) {
                failed += 1;
                if let Some(mut r) = record {
                    r.depth_test = DepthOutcome::Failed;
                    self.records.push(r);
                }
                continue;
            }
            let varyings = tri.planes.at_row(&varyings_row, i, 1.0 / inv_w);
            let input = FragmentIn {
                frag_coord: Vec4::new(fx, fy, z, inv_w),
                front_facing: tri.front_facing,
            };
            let out = fragment(&input, &varyings).resolve();
            if let Some(r) = &mut record {
                r.shader_output = out.map(|o| o.0);
            }
            let Some((src, frag_depth)) = out else {
                discarded += 1;
                self.records.extend(record);
                continue;
            };
            if DEPTH {
                if EARLY_Z {
                    if write_depth {
                        depth[k] = z;
                    }
                } else {
                    let z = frag_depth.unwrap_or(z);
                    if let Some(r) = &mut record {
                        r.depth = z;
                    }
                    if !test_and_write(&st.depth, z, &mut depth[k]) {
                        failed += 1;
                        if let Some(mut r) = record {
                            r.depth_test = DepthOutcome::Failed;
                            self.records.push(r);
                        }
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
            if let Some(mut r) = record {
                r.written = Some(color.load(k));
                self.records.push(r);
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
