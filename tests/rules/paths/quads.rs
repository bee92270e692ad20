//! Programs shaded by quads (`Draw::with_quads`): with a fragment stage that ignores its
//! neighbours they draw exactly what the reference path draws, and the quads are GL's: aligned
//! to even pixels, lanes in `QUAD_ORDER`, helper lanes interpolated at their own centres.

use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::{Vec2, Vec4};
use prism::framebuffer::{ColorFormat, Framebuffer};
use prism::state::{Interpolation, State};
use prism::{Draw, FragmentIn, Pipeline, QUAD_ORDER, ShadingPath};

use super::{Leaves, Path, cases, draw_case, leaves, random_triangles, show, target, vary};

/// The case's draw with a quad program whose lanes do not look at each other.
fn draw_case_by_quads(geo: &(Vec<Vec4>, Vec<u32>), case: super::Case, part: usize, path: ShadingPath) -> Leaves {
    let (state, mut f) = target(case);
    let (quads, lanes) = (AtomicU64::new(0), AtomicU64::new(0));
    let fs = |frag: &FragmentIn, v: &[f32; 13]| (!(case.discard && v[3] > 0.8)).then(|| show(frag, v, part));
    let quad = |frag: &[FragmentIn; 4], v: [&[f32; 13]; 4]| {
        quads.fetch_add(1, Ordering::Relaxed);
        lanes.fetch_add(frag.iter().filter(|f| !f.helper).count() as u64, Ordering::Relaxed);
        [0, 1, 2, 3].map(|l| fs(&frag[l], v[l]))
    };
    let draw = Draw::with_quads(&geo.0, &geo.1, |p: &Vec4| (*p, vary(p)), quad);
    let r = Pipeline::new().with_path(path).draw(&mut f, &state, &draw).unwrap();
    let quads = quads.load(Ordering::Relaxed);
    // Every shaded fragment is a lane of a shaded quad, and a quad has one at least.
    assert!(
        quads * 4 >= r.stats.fragments_shaded && quads <= r.stats.fragments_shaded,
        "{case:?}"
    );
    leaves(&f, r.stats)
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
            let by_quads = draw_case_by_quads(&geo, case, 0, path);
            let at = format!("{case:?} {path:?}");
            by_quads.assert_same_as(&reference, &at);
        }
    }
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
                let by_quads = draw_case_by_quads(&geo, case, 0, path);
                by_quads.assert_same_as(&reference, &format!("{case:?} {path:?}"));
            }
        }
    }
}
