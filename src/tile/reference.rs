//! The reference per-pixel stage: one fragment through every per-fragment step, in GL's order.
//!
//! This is the path to read. The fixed-function state is read as it goes, nothing is
//! specialized, and every value a step produces goes into the fragment's [`FragmentRecord`],
//! which is what `prism trace` shows. The fast path ([`super::fast`]) does the same arithmetic
//! in the same order and is tested to give the same bits.

use glam::Vec4;

use super::Tile;
use crate::blend::blend;
use crate::depth::{clamp_to_range, test_and_write};
use crate::fragment::{FragmentIn, FragmentOutput, FragmentStage};
use crate::framebuffer::{ColorStore, Coverage};
use crate::interpolate::{Barycentrics, Varyings, perspective_weights};
use crate::setup::SetupTriangle;
use crate::trace::{DepthOutcome, FragmentRecord};

impl<V: Varyings> Tile<'_, '_, V> {
    /// Steps 6 and 7 of a fragment that passed, at tile index `p` (a pixel, or one of its
    /// samples): `src` blended with the stored colour (§17.3.6), stored in the framebuffer's
    /// format (§17.4), and the coverage id of triangle `primitive`.
    #[inline(always)]
    pub(super) fn blend_and_store<C: ColorStore + ?Sized>(
        &mut self,
        color: &mut C,
        p: usize,
        src: Vec4,
        primitive: u32,
    ) {
        let st = self.ctx.state;
        let out = match &st.blend {
            Some(b) => blend(b, src, color.load(p), C::FIXED_POINT),
            None => src,
        };
        color.store(p, out);
        if let Some(cov) = self.coverage.as_deref_mut() {
            cov[p] = Coverage {
                object: st.object_id.wrapping_add(1),
                primitive,
            };
        }
    }

    /// Step 5 of a shaded fragment at tile index `k`, window depth `z` (§17.3.4): after an early
    /// test only the write is left; a late test uses the shader's depth `frag_depth` where it
    /// wrote one. Whether the fragment passed, and the depth a late test used.
    #[inline(always)]
    pub(super) fn depth_step(&mut self, k: usize, z: f32, frag_depth: Option<f32>, early: bool) -> (bool, Option<f32>) {
        let st = self.ctx.state;
        if !st.depth.test {
            return (true, None);
        }
        if early {
            if st.depth.write {
                self.depth[k] = z;
            }
            return (true, None);
        }
        let depth = frag_depth.unwrap_or(z);
        (test_and_write(&st.depth, depth, &mut self.depth[k]), Some(depth))
    }

    /// Shades window pixel `(x, y)`, covered by `tri`, and returns what each step did.
    pub(super) fn shade_pixel<C, FS>(
        &mut self,
        color: &mut C,
        tri: &SetupTriangle<V>,
        x: i32,
        y: i32,
        fragment: &FS,
    ) -> FragmentRecord<V>
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let st = self.ctx.state;
        let k = self.index((x, y));
        // The pixel's offset from the triangle's origin pixel, where its planes are anchored.
        let px = tri.pixel((x, y));
        let (i, j) = px.offset;
        let driver = self.ctx.driver.as_ref();
        // 1. Window depth: linear in window space, clamped to the depth range (GL 4.6 §13.8.1).
        let (lo, hi) = self.ctx.depth_bounds;
        let z = clamp_to_range(tri.depth_at_centre(px, driver), lo, hi);
        // 2. 1/w, the denominator of perspective-correct interpolation, and the varyings (§14.6.1).
        let (inv_w, varyings) = tri.interpolate_at_centre(px, driver);
        let mut r = record(tri, varyings, (i, j), z, st.depth.test.then(|| self.depth[k]));
        // 3. The early depth test, before shading, where the shader does not write depth (§14.9).
        let early = st.early_z && !FS::Output::WRITES_DEPTH;
        if st.depth.test && early && !st.depth.func.passes(z, self.depth[k]) {
            r.depth_test = DepthOutcome::Failed;
            return r;
        }
        // 4. Fragment shading (§15): a colour, a discard, or a colour and a depth.
        let input = FragmentIn {
            frag_coord: Vec4::new(x as f32 + 0.5, y as f32 + 0.5, z, inv_w),
            front_facing: tri.front_facing,
            primitive_id: tri.primitive,
            helper: false,
        };
        let Some((src, frag_depth)) = fragment.shade(&input, &varyings).resolve() else {
            return r;
        };
        r.shader_output = Some(src);
        // 5. The depth test and write (§17.3.4).
        let (passed, late) = self.depth_step(k, z, frag_depth, early);
        if let Some(depth) = late {
            r.depth = depth;
        }
        if !passed {
            r.depth_test = DepthOutcome::Failed;
            return r;
        }
        // 6. Blending (§17.3.6), 7. the store in the framebuffer's format (§17.4), and the
        //    coverage id.
        self.blend_and_store(color, k, src, tri.primitive);
        r.written = Some(color.load(k));
        r
    }
}

/// A fragment's record before its tests: where it is, what it interpolated, what was stored.
pub(super) fn record<V: Varyings>(
    tri: &SetupTriangle<V>,
    varyings: V,
    (i, j): (f32, f32),
    z: f32,
    stored: Option<f32>,
) -> FragmentRecord<V> {
    let q = tri.q.map(|q| q.at(i, j));
    FragmentRecord {
        primitive: tri.primitive,
        front_facing: tri.front_facing,
        barycentrics: Barycentrics {
            window: [q[0] * tri.w[0], q[1] * tri.w[1], q[2] * tri.w[2]],
            perspective: perspective_weights(q[0], q[1], q[2]),
        },
        // The pipeline fills in the API triangle's vertices after the draw.
        vertex_varyings: [varyings; 3],
        varyings,
        depth: z,
        stored_depth: stored.unwrap_or(1.0),
        depth_test: if stored.is_some() {
            DepthOutcome::Passed
        } else {
            DepthOutcome::Disabled
        },
        shader_output: None,
        samples: None,
        written: None,
    }
}
