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

use prism_shaders::lanes::from_fn4;

use super::{SetUp, Tile};
use crate::draw::QUAD_ORDER;
use crate::fragment::{FragmentOutput, FragmentStage};
use crate::framebuffer::ColorStore;
use crate::interpolate::Varyings;
use crate::multisample::{covered, interpolation_offset};
use crate::raster::{binned, binned_in};
use crate::setup::SetupTriangle;
use crate::trace::{DepthOutcome, SampleMasks};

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
        for &t in list {
            let (tri, e) = (binned(setup, t), binned_in(edges, t));
            let (b, r) = (tri.bbox, self.rect);
            let (xs, ys) = (b[0].max(r[0])..b[2].min(r[2]), b[1].max(r[1])..b[3].min(r[3]));
            // Tiles start at even pixels, so a quad never straddles two.
            for qy in (ys.start & !1..ys.end).step_by(2) {
                for qx in (xs.start & !1..xs.end).step_by(2) {
                    let masks = from_fn4(|l| {
                        let (x, y) = (qx + QUAD_ORDER[l].0, qy + QUAD_ORDER[l].1);
                        if xs.contains(&x) && ys.contains(&y) {
                            covered(e, x, y, positions)
                        } else {
                            0
                        }
                    });
                    if masks != [0; 4] {
                        self.shade_quad_samples(color, tri, (qx, qy), (masks, positions), fragment);
                    }
                }
            }
        }
    }

    /// Shades the quad whose lower-left pixel is `(qx, qy)`, `masks` being each lane's covered
    /// samples, and finishes the lanes that are not helpers.
    fn shade_quad_samples<C, FS>(
        &mut self,
        color: &mut C,
        tri: &SetupTriangle<V>,
        (qx, qy): (i32, i32),
        (masks, positions): ([u32; 4], &[[u8; 2]]),
        fragment: &FS,
    ) where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let st = self.ctx.state;
        let early = st.early_z && !FS::Output::WRITES_DEPTH;
        let pixel = |l: usize| (qx + QUAD_ORDER[l].0, qy + QUAD_ORDER[l].1);
        // 1.–2. Every lane's built-ins and varyings, helpers' at their centres.
        let mut lanes = from_fn4(|l| {
            let (x, y) = pixel(l);
            let at = match masks[l] {
                0 => (0.0, 0.0),
                mask => interpolation_offset(st.centroid, (mask, positions)),
            };
            self.pixel_inputs(tri, (x, y, at))
        });
        // The traced lane's record before its tests (the only record a quad keeps), and 3. the
        // early depth test per covered sample: a lane left with none is a helper.
        let traced = (0..4).find(|&l| masks[l] != 0 && self.traced == Some(pixel(l)));
        let mut record = traced.map(|l| {
            let (px, k, input, varyings) = &lanes[l];
            self.sample_record(tri, (*px, *k, input, *varyings), (masks[l], positions))
        });
        let mut live = masks;
        for l in 0..4 {
            let (px, k, ..) = lanes[l];
            if masks[l] != 0 && st.depth.test && early {
                let driver = self.ctx.driver;
                live[l] = self.samples_passing(tri, (px, driver.as_ref()), k, (masks[l], positions), false);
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
        // 4. The quad's shading, its four lanes at once, unless all are helpers.
        if live != [0; 4] {
            let [a, b, c, d] = &lanes;
            let outputs = fragment.shade4(&[a.2, b.2, c.2, d.2], [&a.3, &b.3, &c.3, &d.3]);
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
        }
        self.records.extend(record);
    }
}
