//! The per-pixel stage of a multisampled draw (GL 4.6 §14.3.1, [`crate::multisample`]): the
//! reference path's steps in the same order, with coverage, depth, blending and the store per
//! sample, and the fragment shaded once per pixel.

use glam::Vec4;

use super::reference::record;
use super::{SetUp, Tile, counts_of};
use crate::blend::blend;
use crate::depth::{clamp_to_range, test_and_write};
use crate::fragment::{FragmentIn, FragmentOutput, FragmentStage};
use crate::framebuffer::{ColorStore, Coverage};
use crate::interpolate::Varyings;
use crate::multisample::{covered, offset_from_centre};
use crate::raster::{TILE, binned, binned_in};
use crate::setup::SetupTriangle;
use crate::trace::{DepthOutcome, FragmentRecord};

impl<V: Varyings> Tile<'_, '_, V> {
    /// Every pixel of the list's triangles with a covered sample, triangle after triangle in
    /// API order, each triangle's pixels row by row from the bottom.
    pub(super) fn multisampled<C, FS>(
        &mut self,
        color: &mut C,
        list: &[u32],
        (setup, edges): SetUp<'_, V>,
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
                    let record = self.shade_samples(color, tri, (x, y), (mask, positions), fragment);
                    self.stats += counts_of(&record);
                    if self.traced == Some((x, y)) {
                        self.records.push(record);
                    }
                }
            }
        }
    }

    /// Shades window pixel `(x, y)`, whose samples `mask` (bit `s` for `positions[s]`) `tri`
    /// covers, and returns what each step did (the stored colour of its first sample written).
    fn shade_samples<C, FS>(
        &mut self,
        color: &mut C,
        tri: &SetupTriangle<V>,
        (x, y): (i32, i32),
        (mask, positions): (u32, &[[u8; 2]]),
        fragment: &FS,
    ) -> FragmentRecord<V>
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let st = self.ctx.state;
        let k = (y - self.rect[1]) as usize * TILE + (x - self.rect[0]) as usize;
        // Sample `s` of the pixel, in the tile's planes.
        let at = |s: usize| s * TILE * TILE + k;
        let samples = || (0..positions.len()).filter(move |s| mask & (1 << s) != 0);
        let (i, j) = ((x - tri.bbox[0]) as f32, (y - tri.bbox[1]) as f32);
        // 1. Window depth, at the centre (gl_FragCoord.z) and at each sample's position.
        let (lo, hi) = self.ctx.depth_bounds;
        let z = clamp_to_range(tri.z.along_row(tri.z.row_start(j), i), lo, hi);
        let z_at = |s: usize| {
            let (dx, dy) = offset_from_centre(positions[s]);
            clamp_to_range(tri.z.along_row(tri.z.row_start(j + dy), i + dx), lo, hi)
        };
        // 2. 1/w and the varyings, at the pixel centre whether or not it is covered.
        let inv_w = tri.inv_w.along_row(tri.inv_w.row_start(j), i);
        let varyings = tri.planes.pixel(&tri.planes.row_start(j), i, 1.0 / inv_w);
        let first = mask.trailing_zeros() as usize;
        let mut r = record(tri, varyings, (i, j), z, st.depth.test.then(|| self.depth[at(first)]));
        // 3. The early depth test, per covered sample; no sample left, no shading.
        let early = st.early_z && !FS::Output::WRITES_DEPTH;
        let mut live = mask;
        if st.depth.test && early {
            for s in samples() {
                if !st.depth.func.passes(z_at(s), self.depth[at(s)]) {
                    live &= !(1 << s);
                }
            }
            if live == 0 {
                r.depth_test = DepthOutcome::Failed;
                return r;
            }
        }
        // 4. Fragment shading, once for the pixel (§15).
        let input = FragmentIn {
            frag_coord: Vec4::new(x as f32 + 0.5, y as f32 + 0.5, z, inv_w),
            front_facing: tri.front_facing,
            primitive_id: tri.primitive,
        };
        let Some((src, frag_depth)) = fragment.shade(&input, &varyings).resolve() else {
            return r;
        };
        r.shader_output = Some(src);
        r.depth = frag_depth.unwrap_or(z);
        // 5.–7. Per sample still live: the depth test and write, blending, the store and the
        //    coverage id.
        for s in samples().filter(|s| live & (1 << s) != 0) {
            let p = at(s);
            if st.depth.test {
                let zs = frag_depth.unwrap_or_else(|| z_at(s));
                if early {
                    if st.depth.write {
                        self.depth[p] = zs;
                    }
                } else if !test_and_write(&st.depth, zs, &mut self.depth[p]) {
                    continue;
                }
            }
            let out = match &st.blend {
                Some(b) => blend(b, src, color.load(p), C::FIXED_POINT),
                None => src,
            };
            color.store(p, out);
            if let Some(cov) = self.coverage.as_deref_mut() {
                cov[p] = Coverage {
                    object: st.object_id.wrapping_add(1),
                    primitive: tri.primitive,
                };
            }
            r.written.get_or_insert(color.load(p));
        }
        if r.written.is_none() {
            r.depth_test = DepthOutcome::Failed;
        }
        r
    }
}
