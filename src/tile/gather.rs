//! The lane path: every fragment of a tile shaded eight at a time, their varyings
//! component-major, for programs with a lane-wide fragment stage
//! ([`crate::Program::fragment8`]).
//!
//! The fast path's quads take four pixels of one span at once, but the rest of a span (its
//! last one to three pixels, and quads that do not pass whole) go one at a time: on a sphere
//! whose spans average seven pixels that is about half the fragments. Here instead each
//! fragment that passes the early depth test (or every fragment, without one) joins the
//! tile's **queue**, whatever triangle or span it comes from, and the queue is shaded whenever
//! eight are waiting, then stored in the order the fragments came. The tile's last group is
//! padded by repeating its last fragment (the copies' results are dropped). The queue keeps
//! the varyings component-major, so that the shader reads each lookup's directions as lanes
//! (measured in docs/performance.md, "Every fragment in lanes").
//!
//! **Why the image is the same.** The path is taken only for a program that cannot discard
//! and does not write depth, with the depth test (if any) before shading. Then whether a
//! fragment passes, and the depth it writes, do not depend on its shading, so the test and the
//! write happen in order at once, as on the reference path; the shading of a fragment depends
//! only on its own inputs; and blending, the colour store and the coverage id happen at the
//! flush in the fragments' order, which for any one pixel is API order.

use glam::Vec4;
use prism_shaders::lanes::{WIDE, Wide, from_fn4, from_fn8};

use super::Tile;
use crate::blend::blend;
use crate::depth::{clamp_to_range, clamp_to_range4, passes4};
use crate::draw::set_lane;
use crate::fragment::{FragmentIn, FragmentOutput, FragmentStage};
use crate::framebuffer::{ColorStore, Coverage};
use crate::interpolate::{LanePlanes, MAX_COMPONENTS, Varyings, fits_lanes};
use crate::raster::{Spans, TILE, binned, chunk_of};
use crate::setup::SetupTriangle;
use crate::state::CompareFunc;
use crate::stats::DrawStats;

/// The fragments waiting to be shaded: their tile pixels, primitives, built-ins (for a program
/// that reads them, [`crate::Program::BUILT_INS`]) and varyings, the
/// varyings component-major in two blocks of eight lanes (`blocks[b][c][l]` is component `c` of
/// the `8·b + l`-th waiting fragment), so that the oldest eight are the shader's input as they
/// lie. A span adds one fragment or a quad at a time, and as soon as eight wait they are shaded
/// from one place in the loop (so the shader is inlined once there) and the rest, at most
/// three, move to the front.
pub(super) struct Queue {
    len: usize,
    pixel: [usize; SLOTS],
    primitive: [u32; SLOTS],
    inputs: [FragmentIn; SLOTS],
    blocks: [[Wide; MAX_COMPONENTS]; 2],
}

/// The queue's slots: seven waiting and a quad added.
const SLOTS: usize = 12;

impl Queue {
    /// An empty queue.
    pub fn new() -> Self {
        let none = FragmentIn {
            frag_coord: Vec4::ZERO,
            front_facing: true,
            primitive_id: 0,
            helper: false,
        };
        Queue {
            len: 0,
            pixel: [0; SLOTS],
            primitive: [0; SLOTS],
            inputs: [none; SLOTS],
            blocks: [[[0.0; WIDE]; MAX_COMPONENTS]; 2],
        }
    }

    /// Adds one fragment whose varyings are `v` (fewer than eight wait before a push).
    #[inline(always)]
    fn push<V: Varyings>(&mut self, pixel: usize, input: FragmentIn, v: &V, built_ins: bool) {
        debug_assert!(self.len < WIDE, "a group is shaded as soon as eight wait");
        let k = self.len;
        set_lane(&mut self.blocks[0], k, v);
        (self.pixel[k], self.primitive[k]) = (pixel, input.primitive_id);
        if built_ins {
            self.inputs[k] = input;
        }
        self.len += 1;
    }

    /// Adds the four fragments of a quad whose varyings `quad` holds component-major.
    #[inline(always)]
    fn push4<V: Varyings>(
        &mut self,
        pixel: usize,
        inputs: [FragmentIn; 4],
        quad: &[Vec4; MAX_COMPONENTS],
        built_ins: bool,
    ) {
        debug_assert!(self.len < WIDE, "a group is shaded as soon as eight wait");
        let k = self.len;
        if k <= WIDE - 4 {
            for (lanes, q) in self.blocks[0].iter_mut().zip(quad).take(V::COMPONENTS) {
                q.write_to_slice(&mut lanes[k..k + 4]);
            }
        } else {
            // The quad straddles the two blocks: each lane's block and place found once, then
            // its components stored there.
            for l in 0..4 {
                let slot = k + l;
                let (block, j) = (slot / WIDE, slot % WIDE);
                for (lanes, q) in self.blocks[block].iter_mut().zip(quad).take(V::COMPONENTS) {
                    lanes[j] = q[l];
                }
            }
        }
        for (l, input) in inputs.into_iter().enumerate() {
            (self.pixel[k + l], self.primitive[k + l]) = (pixel + l, input.primitive_id);
            if built_ins {
                self.inputs[k + l] = input;
            }
        }
        self.len += 4;
    }

    /// Drops the oldest eight, moving the rest to the front.
    #[inline(always)]
    fn pop8<V: Varyings>(&mut self, built_ins: bool) {
        let [first, second] = &mut self.blocks;
        for (to, from) in first.iter_mut().zip(second.iter()).take(V::COMPONENTS) {
            to[..4].copy_from_slice(&from[..4]);
        }
        self.pixel.copy_within(WIDE..WIDE + 4, 0);
        self.primitive.copy_within(WIDE..WIDE + 4, 0);
        if built_ins {
            self.inputs.copy_within(WIDE..WIDE + 4, 0);
        }
        self.len -= WIDE;
    }
}

impl<V: Varyings> Tile<'_, '_, V> {
    /// Pixels `[x0, x1)` of row `y` of one triangle on the lane path: depth tested and written
    /// now, shading queued. Four pixels at a time where four remain and all pass, so their
    /// varyings are interpolated in lanes as on the fast path.
    #[inline(always)]
    pub(super) fn gathered_span<C, FS, const DEPTH: bool, const LESS: bool>(
        &mut self,
        color: &mut C,
        queue: &mut Queue,
        (tri, lanes): (&SetupTriangle<V>, &LanePlanes),
        (y, x0, x1): (i32, i32, i32),
        fragment: &FS,
    ) -> DrawStats
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let st = self.ctx.state;
        let func = if LESS { CompareFunc::Less } else { st.depth.func };
        let write_depth = st.depth.write;
        let (lo, hi) = self.ctx.depth_bounds;
        let j = (y - tri.bbox[1]) as f32;
        let (z_row, inv_w_row) = (tri.z.row_start(j), tri.inv_w.row_start(j));
        let row = tri.planes.span_row(lanes, j);
        let fy = y as f32 + 0.5;
        let first = (y - self.rect[1]) as usize * TILE + (x0 - self.rect[0]) as usize;
        let n = (x1 - x0) as usize;
        let (mut i, mut fx) = ((x0 - tri.bbox[0]) as f32, x0 as f32 + 0.5);
        let mut failed = 0u64;
        let mut quad = [Vec4::ZERO; MAX_COMPONENTS];
        let input = |frag_coord| FragmentIn {
            frag_coord,
            front_facing: tri.front_facing,
            primitive_id: tri.primitive,
            helper: false,
        };
        let mut k = 0;
        while k < n {
            let p = first + k;
            let mut step = 1;
            let mut whole_quad = false;
            if fits_lanes::<V>() && k + 4 <= n {
                let i4 = Vec4::splat(i) + Vec4::new(0.0, 1.0, 2.0, 3.0);
                let z4 = clamp_to_range4(Vec4::splat(tri.z.dx) * i4 + Vec4::splat(z_row), lo, hi);
                let passing = if DEPTH {
                    passes4(func, z4, Vec4::from_slice(&self.depth[p..p + 4]))
                } else {
                    0xF
                };
                if passing == 0 {
                    // Four pixels behind what is drawn (the sky behind an object): nothing to
                    // shade or write.
                    failed += 4;
                    (step, whole_quad) = (4, true);
                } else if passing == 0xF {
                    if DEPTH && write_depth {
                        self.depth[p..p + 4].copy_from_slice(&z4.to_array());
                    }
                    let inv_w4 = Vec4::splat(tri.inv_w.dx) * i4 + Vec4::splat(inv_w_row);
                    row.lanes().quad::<V>(i4, Vec4::ONE / inv_w4, &mut quad);
                    let (z4, inv_w4) = (z4.to_array(), inv_w4.to_array());
                    let inputs = from_fn4(|l| input(Vec4::new(fx + l as f32, fy, z4[l], inv_w4[l])));
                    queue.push4::<V>(p, inputs, &quad, FS::BUILT_INS);
                    (step, whole_quad) = (4, true);
                }
            }
            if !whole_quad {
                // One pixel: the fast path's arithmetic for it.
                let z = clamp_to_range(tri.z.dx * i + z_row, lo, hi);
                let passes = !DEPTH
                    || if LESS {
                        z < self.depth[p]
                    } else {
                        func.passes(z, self.depth[p])
                    };
                if passes {
                    if DEPTH && write_depth {
                        self.depth[p] = z;
                    }
                    let inv_w = tri.inv_w.dx * i + inv_w_row;
                    let frag_coord = Vec4::new(fx, fy, z, inv_w);
                    let v = tri.planes.span_pixel(&row, i, 1.0 / inv_w);
                    queue.push(p, input(frag_coord), &v, FS::BUILT_INS);
                } else {
                    failed += 1;
                }
            }
            if queue.len >= WIDE {
                self.flush(color, queue, fragment);
            }
            (k, i, fx) = (k + step, i + step as f32, fx + step as f32);
        }
        early_tested(n as u64, failed)
    }

    /// The lane path over the list's spans; the tile's last group is flushed at the end.
    /// (A traced draw never comes here: it takes the reference path.)
    #[inline(always)]
    pub(super) fn gathered_spans<C, FS, const DEPTH: bool, const LESS: bool>(
        &mut self,
        color: &mut C,
        list: &[u32],
        setup: &[Vec<SetupTriangle<V>>],
        fragment: &FS,
    ) where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let mut queue = Queue::new();
        // The loop of `each_span`, written out so that the span loop is not in a closure: through
        // `each_span` the chromatic sphere's tiles take 35.0–36.1 ms instead of 33.0–34.6 ms
        // (one thread, alternated).
        let mut n = DrawStats::default();
        let (rect, walks) = (self.rect, self.walks);
        for &t in list {
            let tri = binned(setup, t);
            let lanes = tri.planes.to_lanes();
            for (y, x0, x1) in Spans::new(tri, chunk_of(walks, t), rect) {
                n.fragments_covered += (x1 - x0) as u64;
                n += self.gathered_span::<C, FS, DEPTH, LESS>(color, &mut queue, (tri, &lanes), (y, x0, x1), fragment);
            }
        }
        self.stats += n;
        self.flush_last(color, &mut queue, fragment);
    }

    /// Shades the tile's last one to seven fragments, padded with copies of the last (whose
    /// results are dropped). Once a tile, so not inlined: the shader is inlined once, in the loop.
    #[inline(never)]
    fn flush_last<C, FS>(&mut self, color: &mut C, queue: &mut Queue, fragment: &FS)
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let len = queue.len;
        if len == 0 {
            return;
        }
        let last = len - 1;
        for k in len..WIDE {
            for lanes in queue.blocks[0].iter_mut().take(V::COMPONENTS) {
                lanes[k] = lanes[last];
            }
            (queue.pixel[k], queue.primitive[k]) = (queue.pixel[last], queue.primitive[last]);
            if FS::BUILT_INS {
                queue.inputs[k] = queue.inputs[last];
            }
        }
        queue.len = WIDE;
        self.flush_group(color, queue, fragment, len);
    }

    /// Shades the eight oldest waiting fragments and stores them in order.
    #[inline(always)]
    fn flush<C, FS>(&mut self, color: &mut C, queue: &mut Queue, fragment: &FS)
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        self.flush_group(color, queue, fragment, WIDE);
    }

    /// Shades the eight oldest waiting fragments and stores the first `keep` of them in order:
    /// blending, the colour store in the format, the coverage id.
    #[inline(always)]
    fn flush_group<C, FS>(&mut self, color: &mut C, queue: &mut Queue, fragment: &FS, keep: usize)
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let inputs: [FragmentIn; WIDE] = from_fn8(|l| queue.inputs[l]);
        let out = fragment.shade8(&inputs, &queue.blocks[0][..V::COMPONENTS]);
        let primitives: [u32; WIDE] = from_fn8(|l| queue.primitive[l]);
        // The lane path is taken only for shaders that cannot discard: every output has a colour.
        let src = out.map(|o| o.resolve().map_or(Vec4::ZERO, |(s, _)| s));
        let pixels: [usize; WIDE] = from_fn8(|l| queue.pixel[l]);
        queue.pop8::<V>(FS::BUILT_INS);
        let st = self.ctx.state;
        let plain = keep == WIDE && st.blend.is_none() && self.coverage.is_none();
        let run = |h: usize| (1..4).all(|l| pixels[h + l] == pixels[h] + l);
        if plain && run(0) && run(4) {
            // Two runs of four neighbours (quads that passed whole, the common case): stored
            // together, as the fast path stores its quads.
            color.store4(pixels[0], [src[0], src[1], src[2], src[3]], [true; 4]);
            color.store4(pixels[4], [src[4], src[5], src[6], src[7]], [true; 4]);
            return;
        }
        let object = st.object_id.wrapping_add(1);
        for l in 0..keep {
            let p = pixels[l];
            match &st.blend {
                Some(b) => color.store(p, blend(b, src[l], color.load(p), C::FIXED_POINT)),
                None => color.store(p, src[l]),
            }
            if let Some(cov) = self.coverage.as_deref_mut() {
                cov[p] = Coverage {
                    object,
                    primitive: primitives[l],
                };
            }
        }
    }
}

/// Whether a draw's fragments take the lane path: those of a lane-wide program that cannot
/// discard or write depth (known when the program's type is; the depth test, if any, must then
/// come before shading).
pub(super) const fn queues<V, FS: FragmentStage<V>>() -> bool {
    FS::LANES && !FS::Output::CAN_DISCARD && !FS::Output::WRITES_DEPTH
}

/// The counts of `n` fragments depth tested before shading, `failed` of them failing: nothing is
/// discarded on the lane path, and a failed fragment is never shaded.
fn early_tested(n: u64, failed: u64) -> DrawStats {
    DrawStats {
        fragments_shaded: n - failed,
        fragments_depth_failed: failed,
        fragments_written: n - failed,
        ..DrawStats::default()
    }
}
