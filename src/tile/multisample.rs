//! The per-pixel stage of a multisampled draw (GL 4.6 §14.3.1, [`crate::multisample`]): the
//! reference path's steps in the same order, with coverage, depth, blending and the store per
//! sample, and the fragment shaded once per pixel ([`Tile::shade_samples`], the path to read
//! and to trace).
//!
//! A lane-wide program that cannot discard or write depth, with the depth test early or off,
//! takes the same steps four pixels at a time ([`Tile::multisampled_lanes`]): each pixel's
//! samples are depth tested and written as it comes (its shading cannot change them), its
//! shading is queued, and four queued pixels are shaded with one `shade4`, then blended and
//! stored sample by sample in the order they came. A pixel already waiting is shaded before the
//! same pixel is queued again, so each pixel still sees its fragments in API order: the same
//! bits as the reference steps, which tests check.

use glam::Vec4;
use prism_shaders::lanes::from_fn4;

use super::reference::record;
use super::{SetUp, ShadingPath, Tile, at_level, counts_of, gather};
use crate::depth::{clamp_to_range, test_and_write};
use crate::fragment::{FragmentIn, FragmentOutput, FragmentStage};
use crate::framebuffer::ColorStore;
use crate::interpolate::Varyings;
use crate::interpolate::driver::DriverFrame;
use crate::multisample::{covered, interpolation_offset, offset_from_centre, row_spans, samples_of};
use crate::raster::{TILE, binned, binned_in};
use crate::setup::{SetupTriangle, TrianglePixel};
use crate::stats::DrawStats;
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

/// Pixels waiting to be shaded four at a time: tile pixel, live samples, built-ins, varyings.
struct Waiting<V> {
    len: usize,
    pixel: [usize; 4],
    live: [u32; 4],
    inputs: [FragmentIn; 4],
    varyings: [V; 4],
    primitive: [u32; 4],
}

impl<V: Varyings> Waiting<V> {
    /// No pixel waiting.
    fn empty() -> Self {
        let none = FragmentIn {
            frag_coord: Vec4::ZERO,
            front_facing: true,
            primitive_id: 0,
            helper: false,
        };
        Waiting {
            len: 0,
            pixel: [usize::MAX; 4],
            live: [0; 4],
            inputs: [none; 4],
            varyings: [V::from_components(&[0.0; crate::interpolate::MAX_COMPONENTS]); 4],
            primitive: [0; 4],
        }
    }
}

impl<V: Varyings> Tile<'_, '_, V> {
    /// A multisampled draw's triangles: four pixels at a time where the program allows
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
        if !REFERENCE && const { gather::queues::<V, FS>() } && self.ctx.path == ShadingPath::Fast && early {
            self.multisampled_lanes::<C, FS>(color, list, set_up, positions, fragment);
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
            let (b, r) = (tri.bbox, self.rect);
            for y in b[1].max(r[1])..b[3].min(r[3]) {
                for x in b[0].max(r[0])..b[2].min(r[2]) {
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
        let k = (y - self.rect[1]) as usize * TILE + (x - self.rect[0]) as usize;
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
}

impl<V: Varyings> Tile<'_, '_, V> {
    /// [`Tile::multisampled_reference`] four pixels at a time (module docs).
    fn multisampled_lanes<C, FS>(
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
        let mut w = Waiting::empty();
        let mut n = DrawStats::default();
        for &t in list {
            let (tri, e) = (binned(setup, t), binned_in(edges, t));
            let (b, r) = (tri.bbox, self.rect);
            for y in b[1].max(r[1])..b[3].min(r[3]) {
                // Each sample's covered pixels in this row, and the pixels any sample covers.
                let spans = row_spans(e, y, (b[0].max(r[0]), b[2].min(r[2])), positions);
                let spans = &spans[..positions.len()];
                let from = spans.iter().map(|s| s.0).min().unwrap_or(0);
                let to = spans.iter().map(|s| s.1).max().unwrap_or(0);
                for x in from..to {
                    let mask =
                        (0..spans.len()).fold(0u32, |m, s| m | (u32::from(spans[s].0 <= x && x < spans[s].1) << s));
                    if mask != 0 {
                        self.lane_pixel(color, tri, (x, y), (mask, positions), (&mut w, &mut n), fragment);
                    }
                }
            }
        }
        if w.len > 0 {
            self.shade_waiting(color, &mut w, fragment);
        }
        self.stats += n;
    }

    /// One pixel of [`Tile::multisampled_lanes`], whose samples `mask` `tri` covers: 1.–3. as in
    /// [`Tile::shade_samples`] (depth at the centre and per sample, the early test per sample,
    /// and, since the shading cannot change it, the depth write now), then into the waiting
    /// group, shaded when it is full or when this pixel is already in it.
    #[inline(always)]
    fn lane_pixel<C, FS>(
        &mut self,
        color: &mut C,
        tri: &SetupTriangle<V>,
        (x, y): (i32, i32),
        (mask, positions): (u32, &[[u8; 2]]),
        (w, n): (&mut Waiting<V>, &mut DrawStats),
        fragment: &FS,
    ) where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let st = self.ctx.state;
        n.fragments_covered += 1;
        let k = (y - self.rect[1]) as usize * TILE + (x - self.rect[0]) as usize;
        // The lanes draw prism's own interpolation only: a driver's takes the reference steps.
        debug_assert!(self.ctx.driver.is_none(), "a driver's interpolation in the lanes");
        let driver = None;
        let px = tri.pixel((x, y));
        let z = depth_at(tri, px, (0.0, 0.0), self.ctx.depth_bounds, driver);
        let mut live = mask;
        if st.depth.test {
            live = self.samples_passing(tri, (px, driver), k, (mask, positions), st.depth.write);
            if live == 0 {
                n.fragments_depth_failed += 1;
                return;
            }
        }
        if w.pixel[..w.len].contains(&k) {
            self.shade_waiting(color, w, fragment);
        }
        let inv_w = tri.inv_w_at(px, (0.0, 0.0), driver);
        let slot = w.len;
        let at = interpolation_offset(st.centroid, (mask, positions));
        w.varyings[slot] = tri.varyings_at(px, at, driver);
        w.inputs[slot] = FragmentIn {
            frag_coord: Vec4::new(x as f32 + 0.5, y as f32 + 0.5, z, inv_w),
            front_facing: tri.front_facing,
            primitive_id: tri.primitive,
            helper: false,
        };
        (w.pixel[slot], w.live[slot], w.primitive[slot]) = (k, live, tri.primitive);
        w.len += 1;
        n.fragments_shaded += 1;
        n.fragments_written += 1;
        if w.len == 4 {
            self.shade_waiting(color, w, fragment);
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

    /// Shades the waiting pixels with one `shade4` (a partial group padded with its last
    /// pixel, whose copies are dropped), then blends and stores each one's live samples in
    /// order, with the coverage id.
    #[inline(never)]
    fn shade_waiting<C, FS>(&mut self, color: &mut C, w: &mut Waiting<V>, fragment: &FS)
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        at_level::<C, _>(
            self.ctx.simd,
            #[inline(always)]
            || self.shade_waiting_in(color, w, fragment),
        );
    }

    /// [`Self::shade_waiting`]'s work.
    #[inline(always)]
    fn shade_waiting_in<C, FS>(&mut self, color: &mut C, w: &mut Waiting<V>, fragment: &FS)
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let last = w.len - 1;
        let pick = |l: usize| l.min(last);
        let inputs = from_fn4(|l| w.inputs[pick(l)]);
        let out = fragment.shade4(&inputs, from_fn4(|l| &w.varyings[pick(l)]));
        for (l, out) in out.into_iter().enumerate().take(w.len) {
            let Some((src, _)) = out.resolve() else {
                unreachable!("the lane path takes programs that cannot discard");
            };
            let (k, live) = (w.pixel[l], w.live[l]);
            for s in samples_of(live) {
                self.blend_and_store(color, s * TILE * TILE + k, src, w.primitive[l]);
            }
        }
        w.len = 0;
        w.pixel = [usize::MAX; 4];
    }
}
