//! Programs shaded by quads ([`crate::Program::QUADS`]) on a multisampled framebuffer: GL's
//! derivatives are taken between the pixels of a 2×2 quad, never between samples
//! (GL 4.6 §15.2.2), and each pixel is still shaded once, so a quad here is four pixels with
//! their covered samples.
//!
//! Every quad `x = 2k, 2k + 1`, `y = 2m, 2m + 1` of the triangle's bounding box in the tile with
//! a covered sample is shaded with one [`FragmentStage::shade4`], its lanes in
//! [`crate::draw::QUAD_ORDER`]. A lane's built-ins and varyings are those the single-pixel
//! steps give it ([`Tile::pixel_inputs`]): depth and 1/w at the centre, the varyings at the
//! centre or, with `centroid`, at its first covered sample when not all are covered. A lane
//! with no covered sample, or (with the early test) none that passes, is a **helper**: it is
//! interpolated at its centre and shaded, and nothing of it is tested, written or counted.
//! The other lanes finish as the reference steps do, sample by sample
//! ([`Tile::finish_samples`]), so a program whose lanes ignore each other draws the reference
//! path's bits, which tests check; a traced pixel is recorded with what its quad gave it.
//!
//! On the fast path, for a program whose eight-lane form shades two quads
//! ([`crate::Program::QUAD_PAIRS`]), a quad with a lane to shade waits for the next, and the
//! two are shaded in one [`FragmentStage::shade8`], as single-sampled quads are
//! (`quad_pairs.rs`, whose argument for the image carries over: a quad that comes to the
//! waiting one's pixels has it finished first).

use glam::Vec4;
use prism_shaders::lanes::{WIDE, from_fn4, from_fn8};

use super::multisample_lanes::Offsets;
use super::{SetUp, ShadingPath, Tile, at_level};
use crate::depth::clamp_to_range4;
use crate::draw::{QUAD_ORDER, set_lane};
use crate::fragment::{FragmentIn, FragmentOutput, FragmentStage};
use crate::framebuffer::ColorStore;
use crate::interpolate::{LanePlanes, MAX_COMPONENTS, Varyings, fits_lanes};
use crate::multisample::{RowCover, SampleRows, interpolation_offset};
use crate::raster::{binned, binned_in};
use crate::setup::{SetupTriangle, TrianglePixel};
use crate::trace::{DepthOutcome, FragmentRecord, SampleMasks};

/// One lane of a quad: its pixel in the triangle, its tile index, its built-ins and varyings.
type Lane<V> = (TrianglePixel, usize, FragmentIn, V);

/// A quad after its early tests, with a lane to shade.
pub(super) struct TestedQuad<'s, V> {
    tri: &'s SetupTriangle<V>,
    /// Its lower-left pixel.
    at: (i32, i32),
    lanes: [Lane<V>; 4],
    /// Each lane's samples left to finish (0: a helper).
    live: [u32; 4],
    /// The traced lane and its record (boxed: a quad is moved while it waits, and few are
    /// traced).
    traced: Option<Box<(usize, FragmentRecord<V>)>>,
    /// Whether what is left of its live samples is the store: a program that cannot discard,
    /// tested early, with nothing to record, and their depths written at the test or none to
    /// write.
    stores_only: bool,
}

impl<V: Varyings> Tile<'_, '_, V> {
    /// Every quad of the list's triangles with a covered sample, triangle after triangle.
    pub(super) fn multisampled_quads<C, FS>(
        &mut self,
        color: &mut C,
        list: &[u32],
        (setup, edges, _): SetUp<'_, V>,
        positions: &[[u8; 2]],
        fragment: &FS,
    ) where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let fast = self.ctx.path == ShadingPath::Fast;
        let pairs = FS::QUAD_PAIRS && fast && V::COMPONENTS <= MAX_COMPONENTS;
        // On the fast path with prism's own interpolation, the varyings in lanes and the
        // samples' depths four at a time, with the same bits.
        let offsets =
            (fast && self.ctx.driver.is_none() && positions.len().is_multiple_of(4)).then(|| Offsets::of(positions));
        let mut waiting: Option<TestedQuad<'_, V>> = None;
        for &t in list {
            let (tri, e) = (binned(setup, t), binned_in(edges, t));
            let lanes = offsets.as_ref().map(|_| tri.planes.to_lanes());
            let fast = (lanes.as_ref(), offsets.as_ref());
            let (xs, ys) = self.box_in_tile(tri);
            let mut walk = SampleRows::new(e, ys.start, (xs.start, xs.end), positions);
            // Tiles start at even pixels, so a quad never straddles two.
            for qy in (ys.start & !1..ys.end).step_by(2) {
                // Each sample's covered pixels in the quad's two rows (none outside the box),
                // as the multisampled lane path finds them, and the pixels any sample covers.
                let rows = [qy, qy + 1].map(|y| match ys.contains(&y) {
                    true => RowCover::new(walk.next_row(), positions.len()),
                    false => RowCover::new([(0, 0); 8], positions.len()),
                });
                let (from, to) = (rows[0].from.min(rows[1].from), rows[0].to.max(rows[1].to));
                for qx in (from & !1..to).step_by(2) {
                    let masks = from_fn4(|l| rows[QUAD_ORDER[l].1 as usize].mask(qx + QUAD_ORDER[l].0));
                    if masks == [0; 4] {
                        continue;
                    }
                    at_level::<C, _>(
                        self.ctx.simd,
                        #[inline(always)]
                        || {
                            // A waiting quad at these pixels is finished first: this quad's
                            // depth test reads what it writes.
                            if let Some(w) = waiting.take_if(|w| w.at == (qx, qy)) {
                                self.shade_one(color, w, positions, fragment);
                            }
                            let Some(quad) = self.test_quad_samples::<FS>((tri, fast), (qx, qy), (masks, positions))
                            else {
                                return;
                            };
                            match (pairs, waiting.take()) {
                                (false, _) => self.shade_one(color, quad, positions, fragment),
                                (true, None) => waiting = Some(quad),
                                (true, Some(first)) => self.shade_two(color, [first, quad], positions, fragment),
                            }
                        },
                    );
                }
            }
        }
        if let Some(w) = waiting {
            at_level::<C, _>(
                self.ctx.simd,
                #[inline(always)]
                || self.shade_one(color, w, positions, fragment),
            );
        }
    }

    /// Steps 1–3 of the quad whose lower-left pixel is `(qx, qy)`, `masks` being each lane's
    /// covered samples, and what its lanes add to the counts; `None` (its record kept) when
    /// every lane is a helper. With `fast` (the triangle's planes in lanes and the samples'
    /// offsets), the inputs are interpolated in lanes and the samples tested four at a time; a
    /// program that cannot discard then has its samples' depths written at the test (its
    /// shading cannot change them), as on the lane path.
    #[inline(always)]
    fn test_quad_samples<'s, FS: FragmentStage<V>>(
        &mut self,
        (tri, fast): (&'s SetupTriangle<V>, (Option<&LanePlanes>, Option<&Offsets>)),
        (qx, qy): (i32, i32),
        (masks, positions): ([u32; 4], &[[u8; 2]]),
    ) -> Option<TestedQuad<'s, V>> {
        let st = self.ctx.state;
        let early = st.early_z && !FS::Output::WRITES_DEPTH;
        let pixel = |l: usize| (qx + QUAD_ORDER[l].0, qy + QUAD_ORDER[l].1);
        // 1.–2. Every lane's built-ins and varyings, helpers' at their centres.
        let ats = masks.map(|mask| match mask {
            0 => (0.0, 0.0),
            mask => interpolation_offset(st.centroid, (mask, positions)),
        });
        let mut lanes = match fast.0 {
            Some(planes) if fits_lanes::<V>() => self.sample_quad_inputs(tri, planes, (qx, qy), ats),
            _ => from_fn4(|l| {
                let (x, y) = pixel(l);
                self.pixel_inputs(tri, (x, y, ats[l]))
            }),
        };
        // The traced lane's record before its tests (the only record a quad keeps), and 3. the
        // early depth test per covered sample: a lane left with none is a helper.
        let traced = (0..4).find(|&l| masks[l] != 0 && self.traced == Some(pixel(l)));
        let mut record = traced.map(|l| {
            let (px, k, input, varyings) = &lanes[l];
            self.sample_record(tri, (*px, *k, input, *varyings), (masks[l], positions))
        });
        let mut live = masks;
        let untraced = traced.is_none();
        let write = st.depth.test && early && st.depth.write && !FS::Output::CAN_DISCARD && untraced;
        for l in 0..4 {
            let (px, k, ..) = lanes[l];
            if masks[l] != 0 && st.depth.test && early {
                live[l] = match fast.1 {
                    Some(offsets) => self.lane_samples_passing(tri, px, k, (masks[l], offsets), write),
                    None => {
                        let driver = self.ctx.driver;
                        self.samples_passing(tri, (px, driver.as_ref()), k, (masks[l], positions), write)
                    }
                };
            }
            lanes[l].2.helper = live[l] == 0;
        }
        if let (Some(l), Some(r)) = (traced, record.as_mut()) {
            r.samples = r.samples.map(|m| SampleMasks { passed: live[l], ..m });
            if live[l] == 0 {
                r.depth_test = DepthOutcome::Failed;
            }
        }
        // What the covered lanes add to the counts: a lane that no sample passed early fails.
        let covered = masks.iter().filter(|&&m| m != 0).count() as u64;
        let shaded = live.iter().filter(|&&m| m != 0).count() as u64;
        self.stats.fragments_covered += covered;
        self.stats.fragments_shaded += shaded;
        self.stats.fragments_depth_failed += covered - shaded;
        if live == [0; 4] {
            self.records.extend(record);
            return None;
        }
        let traced = traced.zip(record).map(Box::new);
        Some(TestedQuad {
            tri,
            at: (qx, qy),
            lanes,
            live,
            traced,
            stores_only: untraced && early && !FS::Output::CAN_DISCARD && (write || !st.depth.test || !st.depth.write),
        })
    }

    /// [`Tile::pixel_inputs`] of the four lanes of the quad at `(qx, qy)` at once, on prism's
    /// planes (`planes` in lanes): depth and `1/w` at the centres, the varyings at each lane's
    /// offset `ats[l]`, each lane with the scalar arithmetic (`dx·i + (c + dy·j)`, the depth
    /// clamped; the varyings as [`SetupTriangle::varyings_in_lanes_at`] takes them).
    #[inline(always)]
    fn sample_quad_inputs(
        &self,
        tri: &SetupTriangle<V>,
        planes: &LanePlanes,
        (qx, qy): (i32, i32),
        ats: [(f32, f32); 4],
    ) -> [Lane<V>; 4] {
        let pixel = |l: usize| (qx + QUAD_ORDER[l].0, qy + QUAD_ORDER[l].1);
        let px = from_fn4(|l| tri.pixel(pixel(l)));
        let (i, j) = (
            Vec4::from_array(px.map(|p| p.offset.0)),
            Vec4::from_array(px.map(|p| p.offset.1)),
        );
        let (lo, hi) = self.ctx.depth_bounds;
        let (z, inv_w) = (
            clamp_to_range4(tri.z.along_rows4(i, j), lo, hi).to_array(),
            tri.inv_w.along_rows4(i, j).to_array(),
        );
        // The varyings at the offsets, divided by their own `1/w` there.
        let (vi, vj) = (
            i + Vec4::from_array(ats.map(|a| a.0)),
            j + Vec4::from_array(ats.map(|a| a.1)),
        );
        let w = Vec4::ONE / tri.inv_w.along_rows4(vi, vj);
        let mut values = [[0.0; WIDE]; MAX_COMPONENTS];
        planes.quad_at::<V>((vi, vj, w), &mut values, 0);
        from_fn4(|l| {
            let (x, y) = pixel(l);
            let mut c = [0.0; MAX_COMPONENTS];
            for (c, v) in c.iter_mut().zip(&values).take(V::COMPONENTS) {
                *c = v[l];
            }
            let input = FragmentIn {
                frag_coord: Vec4::new(x as f32 + 0.5, y as f32 + 0.5, z[l], inv_w[l]),
                front_facing: tri.front_facing,
                primitive_id: tri.primitive,
                helper: false,
            };
            let k = self.index((x, y));
            (px[l], k, input, V::from_components(&c[..V::COMPONENTS]))
        })
    }

    /// Step 4 of one tested quad, its four lanes at once, and the finish of its live lanes.
    #[inline(always)]
    fn shade_one<C, FS>(&mut self, color: &mut C, quad: TestedQuad<'_, V>, positions: &[[u8; 2]], fragment: &FS)
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let [a, b, c, d] = &quad.lanes;
        let outputs = fragment.shade4(&[a.2, b.2, c.2, d.2], [&a.3, &b.3, &c.3, &d.3]);
        self.finish_quad(color, quad, positions, outputs);
    }

    /// Step 4 of two tested quads at different pixels in one call of the eight-lane form
    /// (lanes 0–3 the first), and the finish of their live lanes, the first quad's first.
    #[inline(always)]
    fn shade_two<C, FS>(&mut self, color: &mut C, quads: [TestedQuad<'_, V>; 2], positions: &[[u8; 2]], fragment: &FS)
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let lane = |l: usize| &quads[l / 4].lanes[l % 4];
        let inputs: [FragmentIn; WIDE] = from_fn8(|l| lane(l).2);
        let mut varyings = [[0.0; WIDE]; MAX_COMPONENTS];
        for l in 0..WIDE {
            set_lane(&mut varyings, l, &lane(l).3);
        }
        let [a, b, c, d, e, f, g, h] = fragment.shade8(&inputs, &varyings[..V::COMPONENTS]);
        let [first, second] = quads;
        self.finish_quad(color, first, positions, [a, b, c, d]);
        self.finish_quad(color, second, positions, [e, f, g, h]);
    }

    /// The finish of a quad's live lanes from their `outputs`, sample by sample, counted and
    /// recorded.
    #[inline(always)]
    fn finish_quad<C, O>(&mut self, color: &mut C, quad: TestedQuad<'_, V>, positions: &[[u8; 2]], outputs: [O; 4])
    where
        C: ColorStore + ?Sized,
        O: FragmentOutput,
    {
        let early = self.ctx.state.early_z && !O::WRITES_DEPTH;
        let TestedQuad {
            tri,
            lanes,
            live,
            traced,
            stores_only,
            ..
        } = quad;
        if stores_only {
            // `finish_samples` with nothing left but the store (the depth written, or none).
            for (l, output) in outputs.into_iter().enumerate().filter(|&(l, _)| live[l] != 0) {
                let Some((src, _)) = output.resolve() else {
                    unreachable!("a program that cannot discard");
                };
                self.store_samples(color, (lanes[l].1, live[l]), src, tri.primitive);
            }
            self.stats.fragments_written += live.iter().filter(|&&m| m != 0).count() as u64;
            return;
        }
        let (traced, mut record) = traced.map(|t| *t).unzip();
        for (l, output) in outputs.into_iter().enumerate().filter(|&(l, _)| live[l] != 0) {
            let (px, k, input, _) = lanes[l];
            let mut r = if traced == Some(l) { record.as_mut() } else { None };
            // A discarded lane is counted so (a traced one keeps no shader output).
            let Some((src, frag_depth)) = output.resolve() else {
                self.stats.fragments_discarded += 1;
                continue;
            };
            if let Some(r) = r.as_mut() {
                r.shader_output = Some(src);
                r.depth = frag_depth.unwrap_or(input.frag_coord.z);
            }
            let finish = (src, frag_depth, early);
            match self.finish_samples(color, tri, (px, k), (live[l], positions), finish, r) {
                0 => self.stats.fragments_depth_failed += 1,
                _ => self.stats.fragments_written += 1,
            }
        }
        self.records.extend(record);
    }
}
