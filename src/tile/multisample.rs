//! The per-pixel stage of a multisampled draw (GL 4.6 §14.3.1, [`crate::multisample`]): the
//! reference path's steps in the same order, with coverage, depth, blending and the store per
//! sample, and the fragment shaded once per pixel ([`Tile::shade_samples`], the path to read
//! and to trace).
//!
//! A lane-wide program that cannot discard or write depth, with the depth test early or off,
//! takes the same steps eight pixels at a time ([`super::multisample_lanes`]).

use glam::Vec4;

use super::reference::record;
use super::{SetUp, ShadingPath, Tile, at_level, counts_of, gather};
use crate::depth::{clamp_to_range, test_and_write};
use crate::fragment::{FragmentIn, FragmentOutput, FragmentStage};
use crate::framebuffer::ColorStore;
use crate::interpolate::Varyings;
use crate::interpolate::driver::DriverFrame;
use crate::multisample::{covered, interpolation_offset, offset_from_centre, samples_of};
use crate::raster::{TILE, binned, binned_in};
use crate::setup::{SetupTriangle, TrianglePixel};
use crate::trace::{DepthOutcome, FragmentRecord, SampleMasks};

/// The window depth of pixel `pixel` at offset `(dx, dy)` from its centre (a sample's
/// position), clamped to the depth range `[lo, hi]`. At `(0, 0)` exactly the single-sample
/// depth.
#[inline(always)]
fn depth_at<V: Varyings>(
    tri: &SetupTriangle<V>,
    pixel: TrianglePixel,
    at: (f32, f32),
    (lo, hi): (f32, f32),
    driver: Option<&DriverFrame>,
) -> f32 {
    clamp_to_range(tri.depth_at(pixel, at, driver), lo, hi)
}

impl<V: Varyings> Tile<'_, '_, V> {
    /// A multisampled draw's triangles: eight pixels at a time where the program allows
    /// (module docs), else one at a time on the reference steps (and always when `REFERENCE`).
    pub(super) fn multisampled<C, FS, const REFERENCE: bool>(
        &mut self,
        color: &mut C,
        list: &[u32],
        set_up: SetUp<'_, V>,
        positions: &[[u8; 2]],
        fragment: &FS,
    ) where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        if FS::QUADS {
            self.multisampled_quads::<C, FS>(color, list, set_up, positions, fragment);
            return;
        }
        let st = self.ctx.state;
        let early = st.early_z || !st.depth.test;
        // The lanes test samples four at a time: four or eight of them.
        let lanes = const { gather::queues::<V, FS>() } && positions.len().is_multiple_of(4);
        if !REFERENCE && lanes && self.ctx.path == ShadingPath::Fast && early {
            // The loop compiled for the SIMD level too (the shading enters it on its own).
            let simd = self.ctx.simd;
            at_level::<C, _>(
                simd,
                #[inline(always)]
                || self.multisampled_lanes::<C, FS>(color, list, set_up, positions, fragment),
            );
        } else {
            self.multisampled_reference::<C, FS>(color, list, set_up, positions, fragment);
        }
    }

    /// Every pixel of the list's triangles with a covered sample, triangle after triangle in
    /// API order, each triangle's pixels row by row from the bottom.
    fn multisampled_reference<C, FS>(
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
            let (xs, ys) = self.box_in_tile(tri);
            for y in ys {
                for x in xs.clone() {
                    let mask = covered(e, x, y, positions);
                    if mask == 0 {
                        continue;
                    }
                    self.stats.fragments_covered += 1;
                    let at = interpolation_offset(self.ctx.state.centroid, (mask, positions));
                    let record = self.shade_samples(color, tri, (x, y, at), (mask, positions), fragment);
                    self.stats += counts_of(&record);
                    if self.traced == Some((x, y)) {
                        self.records.push(record);
                    }
                }
            }
        }
    }

    /// Shades window pixel `(x, y)`, whose samples `mask` (bit `s` for `positions[s]`) `tri`
    /// covers, with its varyings interpolated at offset `at` from its centre, and returns what
    /// each step did (the stored colour of its first sample written).
    fn shade_samples<C, FS>(
        &mut self,
        color: &mut C,
        tri: &SetupTriangle<V>,
        (x, y, at): (i32, i32, (f32, f32)),
        (mask, positions): (u32, &[[u8; 2]]),
        fragment: &FS,
    ) -> FragmentRecord<V>
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let st = self.ctx.state;
        let (px, k, input, varyings) = self.pixel_inputs(tri, (x, y, at));
        let mut r = self.sample_record(tri, (px, k, &input, varyings), (mask, positions));
        let driver = self.ctx.driver;
        // 3. The early depth test, per covered sample; no sample left, no shading.
        let early = st.early_z && !FS::Output::WRITES_DEPTH;
        let mut live = mask;
        if st.depth.test && early {
            live = self.samples_passing(tri, (px, driver.as_ref()), k, (mask, positions), false);
            r.samples = r.samples.map(|m| SampleMasks { passed: live, ..m });
            if live == 0 {
                r.depth_test = DepthOutcome::Failed;
                return r;
            }
        }
        // 4. Fragment shading, once for the pixel (§15).
        let Some((src, frag_depth)) = fragment.shade(&input, &varyings).resolve() else {
            return r;
        };
        r.shader_output = Some(src);
        r.depth = frag_depth.unwrap_or(input.frag_coord.z);
        self.finish_samples(
            color,
            tri,
            (px, k),
            (live, positions),
            (src, frag_depth, early),
            Some(&mut r),
        );
        r
    }

    /// Steps 1.–2. of window pixel `(x, y)` of `tri`: its place in the triangle and its tile
    /// index; the fragment's built-ins, with the window depth (`gl_FragCoord.z`; each sample's
    /// own comes in step 5) and 1/w (`gl_FragCoord.w`) at the centre; and its varyings,
    /// interpolated at offset `at` from the centre (the centre whether or not it is covered, or
    /// with `centroid` the first covered sample).
    pub(super) fn pixel_inputs(
        &self,
        tri: &SetupTriangle<V>,
        (x, y, at): (i32, i32, (f32, f32)),
    ) -> (TrianglePixel, usize, FragmentIn, V) {
        let k = self.index((x, y));
        let px = tri.pixel((x, y));
        let driver = self.ctx.driver;
        let driver = driver.as_ref();
        let z = depth_at(tri, px, (0.0, 0.0), self.ctx.depth_bounds, driver);
        let inv_w = tri.inv_w_at(px, (0.0, 0.0), driver);
        let input = FragmentIn {
            frag_coord: Vec4::new(x as f32 + 0.5, y as f32 + 0.5, z, inv_w),
            front_facing: tri.front_facing,
            primitive_id: tri.primitive,
            helper: false,
        };
        (px, k, input, tri.varyings_at(px, at, driver))
    }

    /// The record of pixel `px` (tile index `k`), with its built-ins `input` and `varyings` from
    /// [`pixel_inputs`](Self::pixel_inputs), before its tests: the depth stored at its first
    /// covered sample, and its samples `mask` covered, none failed or written yet.
    pub(super) fn sample_record(
        &self,
        tri: &SetupTriangle<V>,
        (px, k, input, varyings): (TrianglePixel, usize, &FragmentIn, V),
        (mask, positions): (u32, &[[u8; 2]]),
    ) -> FragmentRecord<V> {
        let first = mask.trailing_zeros() as usize;
        let stored = self.ctx.state.depth.test.then(|| self.depth[first * TILE * TILE + k]);
        let mut r = record(tri, varyings, px.offset, input.frag_coord.z, stored);
        r.samples = Some(SampleMasks {
            count: positions.len() as u32,
            covered: mask,
            passed: mask,
            written: 0,
        });
        r
    }

    /// Steps 5.–7. of a shaded pixel `px` (tile index `k`) for each sample of `live` (bit `s`
    /// for `positions[s]`): the depth write after an `early` test or the late test (at the
    /// shader's depth, or the sample's own), blending, the store and the coverage id; recorded
    /// in `r` if given, whose test is failed when no sample was written. Returns the samples
    /// written.
    pub(super) fn finish_samples<C: ColorStore + ?Sized>(
        &mut self,
        color: &mut C,
        tri: &SetupTriangle<V>,
        (px, k): (TrianglePixel, usize),
        (live, positions): (u32, &[[u8; 2]]),
        (src, frag_depth, early): (Vec4, Option<f32>, bool),
        mut r: Option<&mut FragmentRecord<V>>,
    ) -> u32 {
        let st = self.ctx.state;
        let driver = self.ctx.driver;
        let mut written = 0;
        for s in samples_of(live) {
            let p = s * TILE * TILE + k;
            if st.depth.test {
                let zs = frag_depth.unwrap_or_else(|| {
                    depth_at(
                        tri,
                        px,
                        offset_from_centre(positions[s]),
                        self.ctx.depth_bounds,
                        driver.as_ref(),
                    )
                });
                if early {
                    if st.depth.write {
                        self.depth[p] = zs;
                    }
                } else if !test_and_write(&st.depth, zs, &mut self.depth[p]) {
                    if let Some(m) = r.as_mut().and_then(|r| r.samples.as_mut()) {
                        m.passed &= !(1 << s);
                    }
                    continue;
                }
            }
            self.blend_and_store(color, p, src, tri.primitive);
            written |= 1 << s;
            if let Some(r) = r.as_mut() {
                r.written.get_or_insert(color.load(p));
                if let Some(m) = r.samples.as_mut() {
                    m.written |= 1 << s;
                }
            }
        }
        if let Some(r) = r
            && written == 0
        {
            r.depth_test = DepthOutcome::Failed;
        }
        written
    }

    /// [`Tile::blend_and_store`] of `src` at each sample of `samples` (bit `s` for sample `s`)
    /// of the pixel at tile index `k`, in order: the colour converted once where nothing is
    /// blended or given a coverage id.
    #[inline(always)]
    pub(super) fn store_samples<C: ColorStore + ?Sized>(
        &mut self,
        color: &mut C,
        (k, samples): (usize, u32),
        src: Vec4,
        primitive: u32,
    ) {
        if self.ctx.state.blend.is_none() && self.coverage.is_none() {
            color.store_samples(k, TILE * TILE, samples, src);
            return;
        }
        for s in samples_of(samples) {
            self.blend_and_store(color, s * TILE * TILE + k, src, primitive);
        }
    }

    /// The samples of `mask` (bit `s` for `positions[s]`) of the pixel at tile index `k` that
    /// pass the depth test at their own depth, writing each passing sample's depth where
    /// `write`.
    #[inline(always)]
    pub(super) fn samples_passing(
        &mut self,
        tri: &SetupTriangle<V>,
        (pixel, driver): (TrianglePixel, Option<&DriverFrame>),
        k: usize,
        (mask, positions): (u32, &[[u8; 2]]),
        write: bool,
    ) -> u32 {
        let func = self.ctx.state.depth.func;
        let mut live = mask;
        for s in samples_of(mask) {
            let zs = depth_at(
                tri,
                pixel,
                offset_from_centre(positions[s]),
                self.ctx.depth_bounds,
                driver,
            );
            let p = s * TILE * TILE + k;
            if !func.passes(zs, self.depth[p]) {
                live &= !(1 << s);
            } else if write {
                self.depth[p] = zs;
            }
        }
        live
    }
}
