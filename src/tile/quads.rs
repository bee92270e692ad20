//! The quad path: a program that takes derivatives ([`crate::Program::QUADS`]) shaded one 2×2
//! quad of pixels at a time, on every path, the fragment stage seeing the whole quad.
//!
//! GL defines `dFdx`, `dFdy` and a lookup's implicit level of detail over the 2×2 quads of
//! fragments that GPUs shade together (GL 4.6 §8.14.1, §15.2.2). Here a triangle's spans are
//! taken two rows at a time, `y = 2m` and `2m + 1`, and every quad `x = 2k, 2k + 1` of those
//! rows that has a covered pixel is shaded as one call of [`FragmentStage::shade4`], its lanes
//! in [`crate::draw::QUAD_ORDER`]. A lane whose pixel the triangle does not cover, or whose
//! fragment fails the early depth test, is a **helper**: its varyings are interpolated at its
//! own centre (the triangle's planes extended past its edges) and it is shaded, so that its
//! neighbours' differences exist, but nothing of it is tested, written or counted. The other
//! lanes then go through the reference path's steps 5–7 (`reference.rs`) one by one.
//!
//! Both [`super::ShadingPath`]s draw quad programs here, since the quad is the unit the
//! derivatives are defined over, and a traced pixel is recorded here with what its quad gave
//! it. The fast path shades two quads at a time where the program has an eight-lane form for
//! them (`quad_pairs.rs`); the reference path, and every draw that models a driver's
//! interpolation, shades each quad as it comes.

use std::ops::Range;

use glam::Vec4;
use prism_shaders::lanes::{from_fn4, map4};

use super::quad_pairs::Pair;
use super::reference::record;
use super::{ShadingPath, Tile, at_level};
use crate::depth::clamp_to_range;
use crate::draw::QUAD_ORDER;
use crate::fragment::{FragmentIn, FragmentOutput, FragmentStage};
use crate::framebuffer::ColorStore;
use crate::interpolate::driver::DriverFrame;
use crate::interpolate::{LanePlanes, Varyings, fits_lanes};
use crate::raster::{TILE, binned, chunk_of, spans};
use crate::setup::SetupTriangle;
use crate::trace::DepthOutcome;

/// The covered pixels `[x0, x1)` of one row of a quad row (empty where the row has none).
type Span = (i32, i32);

impl<V: Varyings> Tile<'_, '_, V> {
    /// Every triangle of the list, in order, shaded by quads.
    pub(super) fn quad_triangles<C, FS>(
        &mut self,
        color: &mut C,
        list: &[u32],
        setup: &[Vec<SetupTriangle<V>>],
        fragment: &FS,
    ) where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let pairs =
            FS::QUAD_PAIRS && fits_lanes::<V>() && self.ctx.path == ShadingPath::Fast && self.ctx.driver.is_none();
        let mut pair = pairs.then(Pair::new);
        for &t in list {
            let tri = binned(setup, t);
            let planes = if pairs {
                tri.planes.to_lanes()
            } else {
                LanePlanes::UNUSED
            };
            let tri = (tri, &planes);
            // The lower row of a quad row, waiting for the row above it.
            let mut lower: Option<(i32, Span)> = None;
            spans(tri.0, chunk_of(self.walks, t), self.rect, |y, x0, x1| {
                self.stats.fragments_covered += (x1 - x0) as u64;
                let y0 = y & !1;
                if let Some((ly, span)) = lower.take() {
                    if ly == y0 {
                        self.quad_row(color, tri, y0, [span, (x0, x1)], fragment, &mut pair);
                        return;
                    }
                    self.quad_row(color, tri, ly, [span, (0, 0)], fragment, &mut pair);
                }
                if y == y0 {
                    lower = Some((y0, (x0, x1)));
                } else {
                    self.quad_row(color, tri, y0, [(0, 0), (x0, x1)], fragment, &mut pair);
                }
            });
            if let Some((ly, span)) = lower {
                self.quad_row(color, tri, ly, [span, (0, 0)], fragment, &mut pair);
            }
        }
        if let Some(pair) = pair.as_mut().filter(|p| p.waiting()) {
            at_level::<C, _>(
                self.ctx.simd,
                #[inline(always)]
                || self.shade_alone(color, pair, fragment),
            );
        }
    }

    /// The quads of rows `y0` and `y0 + 1` of `tri` whose spans are `rows` (lower, upper),
    /// into `pair` where quads are shaded two at a time.
    fn quad_row<'s, C, FS>(
        &mut self,
        color: &mut C,
        tri: (&'s SetupTriangle<V>, &LanePlanes),
        y0: i32,
        rows: [Span; 2],
        fragment: &FS,
        pair: &mut Option<Pair<'s, V>>,
    ) where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let covered_rows = rows.iter().filter(|(a, b)| a < b);
        let lo = covered_rows.clone().map(|s| s.0).min().unwrap_or(0) & !1;
        let hi = covered_rows.map(|s| s.1).max().unwrap_or(0);
        for qx in (lo..hi).step_by(2) {
            let covered = map4(QUAD_ORDER, |(dx, dy)| {
                let (a, b) = rows[dy as usize];
                (a..b).contains(&(qx + dx))
            });
            if !covered.contains(&true) {
                continue;
            }
            match pair {
                Some(pair) => at_level::<C, _>(
                    self.ctx.simd,
                    #[inline(always)]
                    || self.pair_quad(color, tri, (qx, y0), covered, fragment, pair),
                ),
                None => at_level::<C, _>(
                    self.ctx.simd,
                    #[inline(always)]
                    || self.shade_quad(color, tri.0, (qx, y0), covered, fragment),
                ),
            }
        }
    }

    /// Shades the quad whose lower-left pixel is `(qx, qy)`, `covered` saying which of its
    /// lanes the triangle covers, and writes the lanes that are not helpers.
    #[inline(always)]
    fn shade_quad<C, FS>(
        &mut self,
        color: &mut C,
        tri: &SetupTriangle<V>,
        (qx, qy): (i32, i32),
        covered: [bool; 4],
        fragment: &FS,
    ) where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let st = self.ctx.state;
        let early = st.early_z && !FS::Output::WRITES_DEPTH;
        let pixel = |l: usize| (qx + QUAD_ORDER[l].0, qy + QUAD_ORDER[l].1);
        // 1–2. Every lane's window depth, 1/w and varyings, helpers included.
        let mut inputs = self.quad_inputs(tri, pixel);
        // 3. The early depth test of each covered lane: a lane that fails becomes a helper.
        let live: [bool; 4] = from_fn4(|l| {
            let z = inputs[l].0.frag_coord.z;
            covered[l] && !(st.depth.test && early && !st.depth.func.passes(z, self.depth[self.index(pixel(l))]))
        });
        for l in (0..4).filter(|&l| covered[l] && !live[l]) {
            self.stats.fragments_depth_failed += 1;
            self.trace_failed_early(tri, pixel(l), &inputs[l]);
        }
        if !live.contains(&true) {
            return;
        }
        for (input, live) in inputs.iter_mut().zip(live) {
            input.0.helper = !live;
        }
        // 4. The quad's shading, its four lanes at once.
        let outputs = fragment.shade4(
            &[inputs[0].0, inputs[1].0, inputs[2].0, inputs[3].0],
            [&inputs[0].1, &inputs[1].1, &inputs[2].1, &inputs[3].1],
        );
        for (l, output) in outputs.into_iter().enumerate().filter(|&(l, _)| live[l]) {
            let (input, varyings) = &inputs[l];
            self.finish_lane(color, tri, pixel(l), (input, || *varyings), output, early);
        }
    }

    /// The tile index of window pixel `(x, y)`.
    #[inline(always)]
    pub(super) fn index(&self, (x, y): (i32, i32)) -> usize {
        (y - self.rect[1]) as usize * TILE + (x - self.rect[0]) as usize
    }

    /// The columns and rows of `tri`'s bounding box that lie in this tile.
    #[inline(always)]
    pub(super) fn box_in_tile(&self, tri: &SetupTriangle<V>) -> (Range<i32>, Range<i32>) {
        let (b, r) = (tri.bbox, self.rect);
        (b[0].max(r[0])..b[2].min(r[2]), b[1].max(r[1])..b[3].min(r[3]))
    }

    /// Steps 1–2 for the quad's four pixels `pixel(lane)`: window depth, 1/w and the varyings,
    /// each lane a helper until the early test has passed it.
    fn quad_inputs(&self, tri: &SetupTriangle<V>, pixel: impl Fn(usize) -> (i32, i32)) -> [(FragmentIn, V); 4] {
        // Decided once a quad, so that prism's own interpolation compiles without the driver's.
        match self.ctx.driver.as_ref() {
            None => self.quad_inputs_in::<false>(tri, pixel, None),
            driver => self.quad_inputs_in::<true>(tri, pixel, driver),
        }
    }

    /// [`quad_inputs`](Self::quad_inputs) in the driver's frame (`DRIVER`; otherwise `None` at
    /// compile time).
    #[inline(always)]
    fn quad_inputs_in<const DRIVER: bool>(
        &self,
        tri: &SetupTriangle<V>,
        pixel: impl Fn(usize) -> (i32, i32),
        driver: Option<&DriverFrame>,
    ) -> [(FragmentIn, V); 4] {
        let (lo, hi) = self.ctx.depth_bounds;
        from_fn4(|l| {
            // Inside the lane's closure: out of line, it is then compiled once for each.
            let driver = if DRIVER { driver } else { None };
            let (x, y) = pixel(l);
            let px = tri.pixel((x, y));
            let z = clamp_to_range(tri.depth_at_centre(px, driver), lo, hi);
            let (inv_w, varyings) = tri.interpolate_at_centre(px, driver);
            let input = FragmentIn {
                frag_coord: Vec4::new(x as f32 + 0.5, y as f32 + 0.5, z, inv_w),
                front_facing: tri.front_facing,
                primitive_id: tri.primitive,
                helper: true,
            };
            (input, varyings)
        })
    }

    /// Steps 5–7 of one lane that is not a helper, at window pixel `(x, y)`, from its shading
    /// `output` (its varyings are read only for a trace): the depth write after an early test
    /// or the late test, blending, the store and the coverage id; counted, and recorded when it
    /// is the traced pixel.
    pub(super) fn finish_lane<C, O>(
        &mut self,
        color: &mut C,
        tri: &SetupTriangle<V>,
        (x, y): (i32, i32),
        (input, varyings): (&FragmentIn, impl FnOnce() -> V),
        output: O,
        early: bool,
    ) where
        C: ColorStore + ?Sized,
        O: FragmentOutput,
    {
        let st = self.ctx.state;
        let (k, z) = (self.index((x, y)), input.frag_coord.z);
        let mut r = (self.traced == Some((x, y))).then(|| {
            let (i, j) = ((x - tri.bbox[0]) as f32, (y - tri.bbox[1]) as f32);
            record(tri, varyings(), (i, j), z, st.depth.test.then(|| self.depth[k]))
        });
        self.stats.fragments_shaded += 1;
        let Some((src, frag_depth)) = output.resolve() else {
            self.stats.fragments_discarded += 1;
            self.records.extend(r);
            return;
        };
        if let Some(r) = r.as_mut() {
            r.shader_output = Some(src);
        }
        // 5. The depth write after an early test, or the late test with the shader's depth.
        let (passed, late) = self.depth_step(k, z, frag_depth, early);
        if let (Some(r), Some(depth)) = (r.as_mut(), late) {
            r.depth = depth;
        }
        if !passed {
            self.stats.fragments_depth_failed += 1;
            if let Some(mut r) = r {
                r.depth_test = DepthOutcome::Failed;
                self.records.push(r);
            }
            return;
        }
        // 6–7. Blending, the store and the coverage id.
        self.blend_and_store(color, k, src, tri.primitive);
        self.stats.fragments_written += 1;
        if let Some(mut r) = r {
            r.written = Some(color.load(k));
            self.records.push(r);
        }
    }

    /// The record of a traced fragment that failed the early depth test (a helper of its quad).
    fn trace_failed_early(&mut self, tri: &SetupTriangle<V>, (x, y): (i32, i32), (input, varyings): &(FragmentIn, V)) {
        if self.traced != Some((x, y)) {
            return;
        }
        let k = self.index((x, y));
        let (i, j) = ((x - tri.bbox[0]) as f32, (y - tri.bbox[1]) as f32);
        let mut r = record(tri, *varyings, (i, j), input.frag_coord.z, Some(self.depth[k]));
        r.depth_test = DepthOutcome::Failed;
        self.records.push(r);
    }
}
