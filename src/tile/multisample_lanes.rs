//! A multisampled draw's per-pixel stage eight pixels at a time, for a lane-wide program that
//! cannot discard or write depth, with the depth test early or off: each row's covered pixels
//! found per sample ([`SampleRows`]); each pixel's samples depth tested and written as it comes
//! (its shading cannot change them), four samples to a vector; its shading queued, and eight
//! queued pixels shaded with one `shade8`, then blended and stored sample by sample in the
//! order they came. A pixel already waiting is shaded before the same pixel is queued again, so
//! each pixel still sees its fragments in API order: the same bits as the reference steps
//! ([`super::multisample`]), which tests check.

use glam::Vec4;
use prism_shaders::lanes::{WIDE, Wide};

use super::{SetUp, Tile, at_level};
use crate::depth::{clamp_to_range, clamp_to_range4, passes4};
use crate::draw::set_lane;
use crate::fragment::{FragmentIn, FragmentOutput, FragmentStage};
use crate::framebuffer::ColorStore;
use crate::interpolate::{LanePlanes, MAX_COMPONENTS, Varyings};
use crate::multisample::{RowCover, SampleRows, interpolation_offset, offset_from_centre, samples_of};
use crate::raster::{TILE, binned, binned_in};
use crate::setup::{SetupTriangle, TrianglePixel};
use crate::state::CompareFunc;
use crate::stats::DrawStats;

/// Pixels waiting to be shaded eight at a time: tile pixel, live samples, primitive, built-ins
/// and varyings, the varyings component-major (`varyings[c][l]`), as the shader reads them.
struct Waiting {
    len: usize,
    pixel: [usize; WIDE],
    live: [u32; WIDE],
    primitive: [u32; WIDE],
    inputs: [FragmentIn; WIDE],
    varyings: [Wide; MAX_COMPONENTS],
}

impl Waiting {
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
            pixel: [usize::MAX; WIDE],
            live: [0; WIDE],
            primitive: [0; WIDE],
            inputs: [none; WIDE],
            varyings: [[0.0; WIDE]; MAX_COMPONENTS],
        }
    }
}

/// The sample positions' offsets from the pixel centre, four samples to a vector: lane `l` of
/// `dx[g]` is sample `4g + l`'s ([`offset_from_centre`]; zero past the last sample).
pub(super) struct Offsets {
    dx: [Vec4; 2],
    dy: [Vec4; 2],
    /// The vectors in use: one for four samples, two for eight.
    groups: usize,
}

impl Offsets {
    /// The offsets of `positions` (four or eight).
    pub(super) fn of(positions: &[[u8; 2]]) -> Self {
        let (mut dx, mut dy) = ([0.0; 8], [0.0; 8]);
        for (s, &p) in positions.iter().enumerate() {
            (dx[s], dy[s]) = offset_from_centre(p);
        }
        Offsets {
            dx: [Vec4::from_slice(&dx[..4]), Vec4::from_slice(&dx[4..])],
            dy: [Vec4::from_slice(&dy[..4]), Vec4::from_slice(&dy[4..])],
            groups: positions.len() / 4,
        }
    }
}

impl<V: Varyings> Tile<'_, '_, V> {
    /// [`Tile::multisampled_reference`] eight pixels at a time (module docs).
    #[inline(always)]
    pub(super) fn multisampled_lanes<C, FS>(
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
        let offsets = Offsets::of(positions);
        for &t in list {
            let (tri, e) = (binned(setup, t), binned_in(edges, t));
            let lanes = tri.planes.to_lanes();
            let (xs, ys) = self.box_in_tile(tri);
            let mut rows = SampleRows::new(e, ys.start, (xs.start, xs.end), positions);
            for y in ys {
                let row = RowCover::new(rows.next_row(), positions.len());
                for x in row.from..row.to {
                    let mask = row.mask(x);
                    if mask != 0 {
                        let at = (x, y, mask);
                        self.lane_pixel(
                            color,
                            (tri, &lanes),
                            at,
                            (positions, &offsets),
                            (&mut w, &mut n),
                            fragment,
                        );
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
        (tri, lanes): (&SetupTriangle<V>, &LanePlanes),
        (x, y, mask): (i32, i32, u32),
        (positions, offsets): (&[[u8; 2]], &Offsets),
        (w, n): (&mut Waiting, &mut DrawStats),
        fragment: &FS,
    ) where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let st = self.ctx.state;
        n.fragments_covered += 1;
        let k = self.index((x, y));
        // The lanes draw prism's own interpolation only: a driver's takes the reference steps.
        debug_assert!(self.ctx.driver.is_none(), "a driver's interpolation in the lanes");
        let px = tri.pixel((x, y));
        let (lo, hi) = self.ctx.depth_bounds;
        let z = clamp_to_range(tri.depth_at(px, (0.0, 0.0), None), lo, hi);
        let mut live = mask;
        if st.depth.test {
            live = self.lane_samples_passing(tri, px, k, (mask, offsets), st.depth.write);
            if live == 0 {
                n.fragments_depth_failed += 1;
                return;
            }
        }
        if w.pixel[..w.len].contains(&k) {
            self.shade_waiting(color, w, fragment);
        }
        let inv_w = tri.inv_w_at(px, (0.0, 0.0), None);
        let slot = w.len;
        let at = interpolation_offset(st.centroid, (mask, positions));
        set_lane(&mut w.varyings, slot, &tri.varyings_in_lanes_at(lanes, px, at));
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
        if w.len == WIDE {
            self.shade_waiting(color, w, fragment);
        }
    }

    /// [`Tile::samples_passing`] on prism's planes, four samples to a vector: each sample's
    /// depth `dx·(i + dx_s) + (c + dy·(j + dy_s))`, clamped to the depth range, lane for lane
    /// the scalar arithmetic of `depth_at`, and the test of four in one compare.
    #[inline(always)]
    pub(super) fn lane_samples_passing(
        &mut self,
        tri: &SetupTriangle<V>,
        pixel: TrianglePixel,
        k: usize,
        (mask, offsets): (u32, &Offsets),
        write: bool,
    ) -> u32 {
        let func = self.ctx.state.depth.func;
        let (lo, hi) = self.ctx.depth_bounds;
        let (i, j) = pixel.offset;
        let mut live = 0;
        for g in 0..offsets.groups {
            let covered = (mask >> (4 * g)) & 0xF;
            if covered == 0 {
                continue;
            }
            let z = tri
                .z
                .along_rows4(Vec4::splat(i) + offsets.dx[g], Vec4::splat(j) + offsets.dy[g]);
            let z = clamp_to_range4(z, lo, hi);
            // The four samples' depths, a plane apart: one bounds check for the four.
            const PLANE: usize = TILE * TILE;
            let first = 4 * g * PLANE + k;
            let depth = &mut self.depth[first..=first + 3 * PLANE];
            let stored = Vec4::new(depth[0], depth[PLANE], depth[2 * PLANE], depth[3 * PLANE]);
            let passing = match func {
                CompareFunc::Less => z.cmplt(stored).bitmask(),
                func => passes4(func, z, stored),
            } & covered;
            if write {
                let z = z.to_array();
                for l in samples_of(passing) {
                    depth[l * PLANE] = z[l];
                }
            }
            live |= passing << (4 * g);
        }
        live
    }

    /// Shades the waiting pixels with one `shade8` (a partial group padded with its last
    /// pixel, whose copies are dropped), then blends and stores each one's live samples in
    /// order, with the coverage id.
    #[inline(never)]
    fn shade_waiting<C, FS>(&mut self, color: &mut C, w: &mut Waiting, fragment: &FS)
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
    fn shade_waiting_in<C, FS>(&mut self, color: &mut C, w: &mut Waiting, fragment: &FS)
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let last = w.len - 1;
        for l in w.len..WIDE {
            for lanes in w.varyings.iter_mut().take(V::COMPONENTS) {
                lanes[l] = lanes[last];
            }
            w.inputs[l] = w.inputs[last];
        }
        let out = fragment.shade8(&w.inputs, &w.varyings[..V::COMPONENTS]);
        for (l, out) in out.into_iter().enumerate().take(w.len) {
            let Some((src, _)) = out.resolve() else {
                unreachable!("the lane path takes programs that cannot discard");
            };
            self.store_samples(color, (w.pixel[l], w.live[l]), src, w.primitive[l]);
        }
        w.len = 0;
        w.pixel = [usize::MAX; WIDE];
    }
}
