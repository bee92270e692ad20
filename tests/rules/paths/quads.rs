//! Programs shaded by quads (`Draw::with_quads`): with a fragment stage that ignores its
//! neighbours they draw exactly what the reference path draws, one quad at a time or two
//! (`Program::QUAD_PAIRS`), and the quads are GL's: aligned to even pixels, lanes in
//! `QUAD_ORDER`, helper lanes interpolated at their own centres.

use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::{Vec2, Vec4};
use prism::draw::by_fours;
use prism::framebuffer::{ColorFormat, Framebuffer};
use prism::interpolate::Varyings;
use prism::state::{Interpolation, State};
use prism::{Draw, FragmentIn, Pipeline, Program, QUAD_ORDER, Quads, ShadingPath};
use prism_shaders::lanes::{WIDE, Wide, from_fn4};

use super::{Leaves, Path, cases, draw_case, leaves, random_triangles, show, target, vary};

/// A quad program whose eight-lane form shades two quads (its quad form on lanes 0–3, then on
/// 4–7), counting the pairs.
struct Paired<'a, P>(P, &'a AtomicU64);

impl<A, P: Program<A>> Program<A> for Paired<'_, P> {
    type Varyings = P::Varyings;
    type Output = P::Output;
    const LANES: bool = true;
    const QUADS: bool = true;
    const QUAD_PAIRS: bool = true;

    fn vertex(&self, attributes: &A) -> (Vec4, P::Varyings) {
        self.0.vertex(attributes)
    }

    fn fragment(&self, fragment: &FragmentIn, varyings: &P::Varyings) -> P::Output {
        self.0.fragment(fragment, varyings)
    }

    fn fragment4(&self, fragments: &[FragmentIn; 4], varyings: [&P::Varyings; 4]) -> [P::Output; 4] {
        self.0.fragment4(fragments, varyings)
    }

    fn fragment8(&self, fragments: &[FragmentIn; WIDE], varyings: &[Wide]) -> [P::Output; WIDE] {
        assert_eq!(varyings.len(), P::Varyings::COMPONENTS);
        self.1.fetch_add(1, Ordering::Relaxed);
        by_fours(varyings, |first, v| {
            self.0.fragment4(&from_fn4(|l| fragments[first + l]), v)
        })
    }
}

/// The case's draw with a quad program whose lanes do not look at each other, shaded two quads
/// at a time where the path does so if `paired`; and the pairs shaded.
fn draw_case_by_quads(
    geo: &(Vec<Vec4>, Vec<u32>),
    case: super::Case,
    part: usize,
    (path, paired): (ShadingPath, bool),
) -> (Leaves, u64) {
    let (state, mut f) = target(case);
    let (quads, lanes, pairs) = (AtomicU64::new(0), AtomicU64::new(0), AtomicU64::new(0));
    let fs = |frag: &FragmentIn, v: &[f32; 13]| (!(case.discard && v[3] > 0.8)).then(|| show(frag, v, part));
    let quad = |frag: &[FragmentIn; 4], v: [&[f32; 13]; 4]| {
        quads.fetch_add(1, Ordering::Relaxed);
        lanes.fetch_add(frag.iter().filter(|f| !f.helper).count() as u64, Ordering::Relaxed);
        [0, 1, 2, 3].map(|l| fs(&frag[l], v[l]))
    };
    let program = Quads(|p: &Vec4| (*p, vary(p)), quad);
    let pipeline = Pipeline::new().with_path(path);
    let r = if paired {
        let draw = Draw::with_program(&geo.0, &geo.1, Paired(program, &pairs));
        pipeline.draw(&mut f, &state, &draw)
    } else {
        pipeline.draw(&mut f, &state, &Draw::with_program(&geo.0, &geo.1, program))
    }
    .unwrap();
    let quads = quads.load(Ordering::Relaxed);

    // Every shaded fragment is a lane of a shaded quad, and a quad has one at least.
    assert!(
        quads * 4 >= r.stats.fragments_shaded && quads <= r.stats.fragments_shaded,
        "{case:?}"
    );
    (leaves(&f, r.stats), pairs.load(Ordering::Relaxed))
}

#[test]
fn quad_programs_draw_exactly_like_the_reference() {
    let geo = random_triangles();
    let llvmpipe = Interpolation::Llvmpipe {
        first_vertex_convention: false,
    };
    let driver = cases().into_iter().map(|c| super::Case {
        interpolation: llvmpipe,
        ..c
    });
    for case in cases().into_iter().chain(driver) {
        let reference = draw_case(&geo, case, 0, Path::Pipeline(ShadingPath::Reference));
        for path in [ShadingPath::Fast, ShadingPath::Reference] {
            for paired in [false, true] {
                let (by_quads, pairs) = draw_case_by_quads(&geo, case, 0, (path, paired));
                let at = format!("{case:?} {path:?} paired {paired}");
                by_quads.assert_same_as(&reference, &at);
                // Pairs on the fast path alone, and not under a driver's interpolation (whose
                // draws take the reference path), where quads pass.
                let pairing = paired
                    && path == ShadingPath::Fast
                    && case.interpolation == Interpolation::Exact
                    && by_quads.stats.fragments_shaded > 8;
                assert_eq!(pairs > 0, pairing, "{at}: {pairs} pairs");
            }
        }
    }
}

/// Tiny triangles, each inside one pixel of three, so each is one quad, at random depths:
/// shaded two quads at a time (single-sampled and at 4 samples), a quad often comes to the
/// pixels of the one waiting (the triangle before it), whose depth and colour it must see.
fn stacked_quads() -> (Vec<Vec4>, Vec<u32>) {
    let mut rng = crate::common::Rng(23);
    let pixels = [(40, 30), (41, 31), (90, 70)];
    let mut clip = Vec::new();
    for _ in 0..90 {
        let (x, y) = pixels[(rng.next_u64() % 3) as usize];
        let z = rng.range(-0.9, 0.9) as f32;
        let at = |dx: f32, dy: f32| {
            let (wx, wy) = (x as f32 + 0.5 + dx, y as f32 + 0.5 + dy);
            Vec4::new(
                wx / super::W as f32 * 2.0 - 1.0,
                wy / super::H as f32 * 2.0 - 1.0,
                z,
                1.0,
            )
        };
        clip.extend([at(-0.45, -0.45), at(0.5, -0.45), at(-0.45, 0.5)]);
    }
    let indices = (0..clip.len() as u32).collect();
    (clip, indices)
}

#[test]
fn quads_two_at_a_time_see_what_the_quad_before_wrote() {
    let geo = stacked_quads();
    let mut shaded_pairs = 0;
    let single = cases().into_iter().filter(|c| c.samples == 1);
    let multi = single.clone().step_by(3).map(|c| super::Case { samples: 4, ..c });
    for case in single.chain(multi) {
        let reference = draw_case(&geo, case, 0, Path::Pipeline(ShadingPath::Reference));
        assert_eq!(reference.stats.fragments_covered, 90, "{case:?}");
        let (paired, pairs) = draw_case_by_quads(&geo, case, 0, (ShadingPath::Fast, true));
        paired.assert_same_as(&reference, &format!("{case:?}"));
        shaded_pairs += pairs;
        if !case.discard {
            // A program that cannot discard: its pairs finish without a lane's own steps.
            let (state, mut f) = target(case);
            let quad = |frag: &[FragmentIn; 4], v: [&[f32; 13]; 4]| [0, 1, 2, 3].map(|l| show(&frag[l], v[l], 0));
            let counted = AtomicU64::new(0);
            let program = Paired(Quads(|p: &Vec4| (*p, vary(p)), quad), &counted);
            let draw = Draw::with_program(&geo.0, &geo.1, program);
            let r = Pipeline::new()
                .with_path(ShadingPath::Fast)
                .draw(&mut f, &state, &draw)
                .unwrap();
            leaves(&f, r.stats).assert_same_as(&reference, &format!("{case:?}, no discard"));
            shaded_pairs += counted.load(Ordering::Relaxed);
        }
    }
    assert!(shaded_pairs > 100, "{shaded_pairs} pairs");
}

/// Small triangles at `w = 1` whose varying is the window position: in every quad the lanes
/// sit at `QUAD_ORDER` from an even pixel, and the differences of the varying between lanes
/// are one pixel, also where a lane is a helper outside the triangle (to within what snapping
/// the vertices to 1/256 pixel moves a 2-pixel triangle's planes: a lane off by a pixel would
/// be 1 off).
#[test]
fn quads_are_aligned_and_helpers_interpolate_at_their_centres() {
    for samples in [1, 4, 8] {
        quads_as_gl_at(samples);
    }
}

/// The quads of [`quads_are_aligned_and_helpers_interpolate_at_their_centres`] at `samples`
/// samples a pixel: multisampled, a quad is still four pixels, each interpolated at its centre.
fn quads_as_gl_at(samples: usize) {
    let (w, h) = (64u32, 48u32);
    let mut clip = Vec::new();
    for k in 0..40 {
        let (cx, cy) = ((k % 8) as f32 * 0.25 - 0.9, (k / 8) as f32 * 0.35 - 0.8);
        let s = 0.02 + 0.01 * (k % 5) as f32;
        clip.extend([
            Vec4::new(cx, cy, 0.0, 1.0),
            Vec4::new(cx + 3.0 * s, cy + 0.7 * s, 0.0, 1.0),
            Vec4::new(cx + 0.4 * s, cy + 2.6 * s, 0.0, 1.0),
        ]);
    }
    let indices: Vec<u32> = (0..clip.len() as u32).collect();
    // The window position of a clip position (viewport (0, 0, w, h)).
    let window = move |p: &Vec4| Vec2::new((p.x + 1.0) * 0.5 * w as f32, (p.y + 1.0) * 0.5 * h as f32);
    let wrong = Mutex::new(Vec::new());
    let quad = |frag: &[FragmentIn; 4], v: [&Vec2; 4]| {
        let origin = frag[0].xy() - Vec2::splat(0.5);
        let aligned = origin.x as i32 % 2 == 0 && origin.y as i32 % 2 == 0;
        let in_order =
            (0..4).all(|l| frag[l].xy() - frag[0].xy() == Vec2::new(QUAD_ORDER[l].0 as f32, QUAD_ORDER[l].1 as f32));
        let (ddx, ddy) = (*v[1] - *v[0], *v[2] - *v[0]);
        let centred = (0..4).all(|l| (*v[l] - frag[l].xy()).abs().max_element() < 1e-2);
        if !(aligned && in_order && centred && (ddx - Vec2::X).length() < 1e-2 && (ddy - Vec2::Y).length() < 1e-2) {
            wrong.lock().unwrap().push((origin, ddx, ddy));
        }
        [Vec4::ONE; 4]
    };
    let draw = Draw::with_quads(&clip, &indices, |p: &Vec4| (*p, window(p)), quad);
    let mut f = Framebuffer::new(w, h, ColorFormat::Rgba8Unorm)
        .unwrap()
        .with_samples(samples)
        .unwrap();
    let state = State::default();
    let r = Pipeline::new().draw(&mut f, &state, &draw).unwrap();
    assert!(r.stats.fragments_written > 200, "{samples} samples: {:?}", r.stats);
    let wrong = wrong.into_inner().unwrap();
    assert!(wrong.is_empty(), "{samples} samples: quads not as GL's at {wrong:?}");
}

/// Multisampled, a quad program's lanes are pixels shaded once each, their covered samples
/// then tested and stored as the reference steps do: with lanes that ignore each other, the
/// reference path's bits at 4 and 8 samples, centroid too, and under a driver's interpolation.
#[test]
fn multisampled_quad_programs_draw_exactly_like_the_reference() {
    let geo = random_triangles();
    let llvmpipe = Interpolation::Llvmpipe {
        first_vertex_convention: false,
    };
    // Every case at 4 samples on both paths; the other settings on every third case (a quad
    // program takes the same quad loop on either path).
    let settings = [
        (4, false, Interpolation::Exact, 1),
        (8, false, Interpolation::Exact, 3),
        (4, true, Interpolation::Exact, 3),
        (4, true, llvmpipe, 3),
    ];
    for (samples, centroid, interpolation, step) in settings {
        for case in cases().into_iter().step_by(step) {
            let case = super::Case {
                samples,
                centroid,
                interpolation,
                ..case
            };
            let reference = draw_case(&geo, case, 0, Path::Pipeline(ShadingPath::Reference));
            let paths: &[ShadingPath] = if step == 1 {
                &[ShadingPath::Fast, ShadingPath::Reference]
            } else {
                &[ShadingPath::Fast]
            };
            for &path in paths {
                let (by_quads, _) = draw_case_by_quads(&geo, case, 0, (path, true));
                by_quads.assert_same_as(&reference, &format!("{case:?} {path:?}"));
            }
        }
    }
}
