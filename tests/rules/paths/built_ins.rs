//! A lane-wide program that reads no built-ins (`Program::BUILT_INS = false`): the lane path
//! keeps none for its waiting fragments, and it still draws what the reference path draws,
//! coverage ids (the fragments' primitives) and counts included, at every SIMD level.

use std::sync::atomic::{AtomicU64, Ordering};

use glam::Vec4;
use prism::state::Interpolation;
use prism::texture::SimdLevel;
use prism::{Draw, FragmentIn, Pipeline, Program, ShadingPath};

use super::{cases, leaves, random_triangles, target, vary};

/// Shows four of the thirteen varyings (`part` 0 to 2), never the built-ins; counts its
/// lane-wide calls.
struct VaryingsOnly<'a, const B: bool> {
    part: usize,
    groups: &'a AtomicU64,
}

impl<const B: bool> Program<Vec4> for VaryingsOnly<'_, B> {
    type Varyings = [f32; 13];
    type Output = Vec4;
    const LANES: bool = true;
    const BUILT_INS: bool = B;

    fn vertex(&self, p: &Vec4) -> (Vec4, [f32; 13]) {
        (*p, vary(p))
    }

    fn fragment(&self, _: &FragmentIn, v: &[f32; 13]) -> Vec4 {
        Vec4::from_slice(&v[4 * self.part..4 * self.part + 4])
    }

    fn fragment4(&self, f: &[FragmentIn; 4], v: [&[f32; 13]; 4]) -> [Vec4; 4] {
        self.groups.fetch_add(1, Ordering::Relaxed);
        [0, 1, 2, 3].map(|l| self.fragment(&f[l], v[l]))
    }
}

#[test]
fn a_program_without_built_ins_draws_as_the_reference_on_the_lane_path() {
    let geo = random_triangles();
    for case in cases().into_iter().filter(|c| !c.discard) {
        for part in [0, 2] {
            let groups = AtomicU64::new(0);
            let (state, mut f) = target(case);
            let program = VaryingsOnly::<true> { part, groups: &groups };
            let draw = Draw::with_program(&geo.0, &geo.1, program);
            let r = Pipeline::new()
                .with_path(ShadingPath::Reference)
                .draw(&mut f, &state, &draw);
            let reference = leaves(&f, r.unwrap().stats);
            for simd in SimdLevel::available() {
                groups.store(0, Ordering::Relaxed);
                let (state, mut f) = target(case);
                let program = VaryingsOnly::<false> { part, groups: &groups };
                let draw = Draw::with_program(&geo.0, &geo.1, program);
                let r = Pipeline::new().with_simd(simd).draw(&mut f, &state, &draw).unwrap();
                let at = format!("{case:?} part {part} {simd:?}");
                // A driver's interpolation takes the reference steps, one fragment at a time.
                let lanes = case.interpolation == Interpolation::Exact && r.stats.fragments_shaded > 0;
                assert!(
                    groups.load(Ordering::Relaxed) > 0 || !lanes,
                    "{at}: the lane forms never ran"
                );
                leaves(&f, r.stats).assert_same_as(&reference, &at);
            }
        }
    }
}
