//! The quad path two quads at a time: a tile's quads shaded in eight lanes, for a program whose
//! eight-lane form shades two quads ([`crate::Program::QUAD_PAIRS`]), on the fast path.
//!
//! A quad that passes its early depth test (some lane does) **waits** in the tile's [`Pair`],
//! its inputs interpolated straight into the lanes the eight-lane form reads (lanes 0–3 the
//! first quad, 4–7 the second, varyings component-major). The next such quad, from the same
//! triangle or a later one, joins it, and the two are shaded in one call of
//! [`FragmentStage::shade8`]; their lanes then finish as on the quad path (`quads.rs`), first
//! quad first. A quad alone at the tile's end is shaded by itself.
//!
//! **Why the image is the same.** Each lane's inputs are the quad path's, operation for
//! operation: `c + dy·j` then `dx·i` added, for the window depth, `1/w` and each varying
//! (scaled by `1/(1/w)`), in four lanes at once. The two quads of a pair lie on different
//! pixels: a quad that comes to the waiting quad's pixels (from a later triangle) has it shaded
//! and finished first, since its depth test reads what the waiting one writes. So each pixel's
//! fragments are still tested, blended and stored in API order. Tests compare the pairs with
//! the reference path's quads one at a time (`tests/rules/paths/quads.rs`, in every
//! fixed-function case and with quads stacked on the same pixels; `scene/tests/mipmaps.rs`).

use glam::Vec4;
use prism_shaders::lanes::{WIDE, Wide, from_fn4};

use super::Tile;
use crate::depth::{clamp_to_range4, passes4};
use crate::draw::{QUAD_ORDER, lane_of};
use crate::fragment::{FragmentIn, FragmentOutput, FragmentStage};
use crate::framebuffer::ColorStore;
use crate::interpolate::{LanePlanes, MAX_COMPONENTS, Varyings};
use crate::raster::TILE;
use crate::setup::SetupTriangle;

/// The tile's quads waiting to be shaded in eight lanes: none or one between quads.
pub(super) struct Pair<'s, V> {
    /// The waiting quad in slot 0; slot 1 only while a pair is shaded.
    quads: [Option<Tested<'s, V>>; 2],
    /// Lanes 0–3 the first quad's, 4–7 the second's.
    inputs: [FragmentIn; WIDE],
    /// Component-major: `varyings[c][l]` is component `c` of lane `l`.
    varyings: [Wide; MAX_COMPONENTS],
}

/// A quad that has passed its early depth test.
#[derive(Clone, Copy)]
struct Tested<'s, V> {
    tri: &'s SetupTriangle<V>,
    /// Its lower-left pixel.
    at: (i32, i32),
    /// The lanes that are not helpers.
    live: [bool; 4],
}

impl<V> Pair<'_, V> {
    /// No quad waiting.
    pub fn new() -> Self {
        let none = FragmentIn {
            frag_coord: Vec4::ZERO,
            front_facing: true,
            primitive_id: 0,
            helper: true,
        };
        Pair {
            quads: [None, None],
            inputs: [none; WIDE],
            varyings: [[0.0; WIDE]; MAX_COMPONENTS],
        }
    }

    /// Whether a quad waits.
    pub fn waiting(&self) -> bool {
        self.quads[0].is_some()
    }
}

impl<V: Varyings> Tile<'_, '_, V> {
    /// Steps 1–3 of the quad of `tri` whose lower-left pixel is `at` (`covered`: the lanes the
    /// triangle covers), into the pair; shaded with the waiting quad if there is one.
    #[inline(always)]
    pub(super) fn pair_quad<'s, C, FS>(
        &mut self,
        color: &mut C,
        (tri, planes): (&'s SetupTriangle<V>, &LanePlanes),
        at: (i32, i32),
        covered: [bool; 4],
        fragment: &FS,
        pair: &mut Pair<'s, V>,
    ) where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        debug_assert!(self.traced.is_none(), "a traced draw takes the reference path");
        if pair.quads[0].is_some_and(|q| q.at == at) {
            self.shade_alone(color, pair, fragment);
        }
        let st = self.ctx.state;
        let early = st.early_z && !FS::Output::WRITES_DEPTH;
        let pixel = |l: usize| (at.0 + QUAD_ORDER[l].0, at.1 + QUAD_ORDER[l].1);
        let offsets = from_fn4(pixel);
        let i = Vec4::from_array(offsets.map(|(x, _)| (x - tri.bbox[0]) as f32));
        let j = Vec4::from_array(offsets.map(|(_, y)| (y - tri.bbox[1]) as f32));
        // 1. Every lane's window depth, helpers included; 3. the early depth test.
        let (lo, hi) = self.ctx.depth_bounds;
        let z = clamp_to_range4(tri.z.along_rows4(i, j), lo, hi).to_array();
        let tested = st.depth.test && early;
        let live: [bool; 4] = if tested {
            // The quad's stored depths, two neighbours in each of two rows (`QUAD_ORDER`).
            let k = self.index(at);
            let d = &self.depth[k..=k + TILE + 1];
            let passing = passes4(
                st.depth.func,
                Vec4::from_array(z),
                Vec4::new(d[0], d[1], d[TILE], d[TILE + 1]),
            );
            from_fn4(|l| covered[l] && passing & (1 << l) != 0)
        } else {
            covered
        };
        let failed = (0..4).filter(|&l| covered[l] && !live[l]).count();
        self.stats.fragments_depth_failed += failed as u64;
        if !live.contains(&true) {
            return;
        }
        // 2. `1/w` and the varyings, into the pair's lanes.
        let inv_w = tri.inv_w.along_rows4(i, j);
        let slot = usize::from(pair.waiting());
        let h = 4 * slot;
        planes.quad_at::<V>((i, j, Vec4::ONE / inv_w), &mut pair.varyings, h);
        let inv_w = inv_w.to_array();
        for l in 0..4 {
            let (x, y) = offsets[l];
            pair.inputs[h + l] = FragmentIn {
                frag_coord: Vec4::new(x as f32 + 0.5, y as f32 + 0.5, z[l], inv_w[l]),
                front_facing: tri.front_facing,
                primitive_id: tri.primitive,
                helper: !live[l],
            };
        }
        pair.quads[slot] = Some(Tested { tri, at, live });
        if slot == 1 {
            self.shade_pair(color, pair, fragment);
        }
    }

    /// Step 4 of the two waiting quads in one call, and steps 5–7 of their live lanes.
    #[inline(always)]
    fn shade_pair<C, FS>(&mut self, color: &mut C, pair: &mut Pair<'_, V>, fragment: &FS)
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let outputs = fragment.shade8(&pair.inputs, &pair.varyings[..V::COMPONENTS]);
        self.finish_pair(color, pair, outputs);
    }

    /// Step 4 of the one waiting quad alone, and steps 5–7 of its live lanes.
    #[inline(always)]
    pub(super) fn shade_alone<C, FS>(&mut self, color: &mut C, pair: &mut Pair<'_, V>, fragment: &FS)
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        debug_assert!(pair.waiting() && pair.quads[1].is_none(), "one quad waits");
        let varyings: [V; 4] = from_fn4(|l| lane_of(&pair.varyings, l));
        let inputs = from_fn4(|l| pair.inputs[l]);
        let outputs = fragment.shade4(&inputs, varyings.each_ref());
        self.finish_pair(color, pair, outputs);
    }

    /// Steps 5–7 of the waiting quads' live lanes from their `outputs`, in order; the pair is
    /// then empty.
    #[inline(always)]
    fn finish_pair<C, O, const N: usize>(&mut self, color: &mut C, pair: &mut Pair<'_, V>, outputs: [O; N])
    where
        C: ColorStore + ?Sized,
        O: FragmentOutput,
    {
        let st = self.ctx.state;
        let early = st.early_z && !O::WRITES_DEPTH;
        if early && !O::CAN_DISCARD && self.traced.is_none() {
            // What `finish_lane` does when nothing is recorded, discarded or tested late: the
            // depth write, blending and the store.
            let mut n = 0;
            for (l, output) in outputs.into_iter().enumerate() {
                let Some(q) = pair.quads[l / 4].filter(|q| q.live[l % 4]) else {
                    continue;
                };
                let Some((src, _)) = output.resolve() else { continue };
                let (dx, dy) = QUAD_ORDER[l % 4];
                let k = self.index((q.at.0 + dx, q.at.1 + dy));
                if st.depth.test && st.depth.write {
                    self.depth[k] = pair.inputs[l].frag_coord.z;
                }
                self.blend_and_store(color, k, src, q.tri.primitive);
                n += 1;
            }
            self.stats.fragments_shaded += n;
            self.stats.fragments_written += n;
            pair.quads = [None, None];
            return;
        }
        for (l, output) in outputs.into_iter().enumerate() {
            let Some(q) = pair.quads[l / 4] else { continue };
            if q.live[l % 4] {
                let (dx, dy) = QUAD_ORDER[l % 4];
                let varyings = || lane_of(&pair.varyings, l);
                self.finish_lane(
                    color,
                    q.tri,
                    (q.at.0 + dx, q.at.1 + dy),
                    (&pair.inputs[l], varyings),
                    output,
                    early,
                );
            }
        }
        pair.quads = [None, None];
    }
}
