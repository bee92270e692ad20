//! The two per-pixel paths give the same bits. The fast path (specialized loops, four pixels at
//! once where all four pass an early depth test or there is none, varyings in SIMD lanes) is
//! drawn against the reference path (`shade_pixel`, one fragment at a time): colour (as f32,
//! each varying component and `gl_FragCoord` written out), depth, coverage ids and every count,
//! for every compare function, depth writes on and off, blending, coverage ids, discards, both
//! colour formats, shader-written depth, and varyings of every layout; and lane-wide programs
//! (`Draw::with_lanes`), whose fragments are shaded four at a time, against the reference.
//! Varyings of every layout: [`layouts`]; programs shaded by quads: [`quads`]; a program that
//! reads no built-ins: [`built_ins`].

mod built_ins;
mod layouts;
mod quads;

use std::sync::atomic::{AtomicU64, Ordering};

use crate::common::Rng;
use glam::{DVec4, Vec4};
use prism::framebuffer::{ColorFormat, Framebuffer};
use prism::state::{BlendArithmetic, BlendState, CompareFunc, DepthState, Interpolation, State};
use prism::stats::DrawStats;
use prism::texture::SimdLevel;
use prism::{Draw, DrawError, FragmentIn, Pipeline, ShadingPath, WithDepth};

const W: u32 = 160;
const H: u32 = 120;

fn fb(format: ColorFormat) -> Framebuffer {
    Framebuffer::new(W, H, format).unwrap()
}

/// 400 random perspective triangles (a random `w` per vertex), some crossing the near or far
/// plane, both windings; one in three a few pixels across (set up as a coverage mask).
fn random_triangles() -> (Vec<Vec4>, Vec<u32>) {
    let mut rng = Rng(4242);
    let mut clip = Vec::new();
    for k in 0..400 {
        let (cx, cy) = (rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        let z = rng.range(-1.3, 1.3);
        let w = rng.range(0.5, 3.0);
        let size = if k % 3 == 0 { 0.04 } else { 0.4 };
        for _ in 0..3 {
            let p = DVec4::new(
                cx + rng.range(-size, size),
                cy + rng.range(-size, size),
                z + rng.range(-0.2, 0.2),
                1.0,
            ) * w
                * rng.range(0.7, 1.4);
            clip.push(p.as_vec4());
        }
    }
    let indices = (0..clip.len() as u32).collect();
    (clip, indices)
}

/// 13 varyings of a clip position.
fn vary(p: &Vec4) -> [f32; 13] {
    std::array::from_fn(|k| (p.x * (k as f32 + 1.0)).sin() + p.y * k as f32 - p.z)
}

/// Output `part` (0 to 4) shows four of 20 values: 13 varyings, then `gl_FragCoord` and
/// `gl_FrontFacing`.
fn show(f: &FragmentIn, v: &[f32; 13], part: usize) -> Vec4 {
    let frag = [
        f.frag_coord.x,
        f.frag_coord.y,
        f.frag_coord.z,
        f.frag_coord.w,
        f32::from(u8::from(f.front_facing)),
    ];
    let all: [f32; 20] = std::array::from_fn(|k| match k {
        0..13 => v[k],
        13..18 => frag[k - 13],
        _ => 0.0,
    });
    Vec4::from_slice(&all[4 * part..4 * part + 4])
}

/// What a draw leaves, as bits: colour, depth, coverage, counts.
#[derive(Debug, PartialEq)]
struct Leaves {
    colors: Vec<u32>,
    depths: Vec<u32>,
    coverage: Option<Vec<u32>>,
    primitives: Option<Vec<u32>>,
    stats: DrawStats,
}

impl Leaves {
    /// Asserts that this draw left exactly what `want` did, naming the case `at`: colour and
    /// depth bit for bit (without printing either), coverage, primitives and counts.
    fn assert_same_as(&self, want: &Leaves, at: &str) {
        assert!(self.colors == want.colors, "colour differs: {at}");
        assert!(self.depths == want.depths, "depth differs: {at}");
        assert_eq!(self.coverage, want.coverage, "coverage differs: {at}");
        assert_eq!(self.primitives, want.primitives, "primitives differ: {at}");
        assert_eq!(self.stats, want.stats, "counts differ: {at}");
    }
}

fn leaves(f: &Framebuffer, stats: DrawStats) -> Leaves {
    // Both formats through `sample_color_at` (an RGBA8 sample as its exact k/255), every sample.
    let samples = || (0..W * H * f.samples() as u32).map(|i| (i % W, i / W % H, (i / (W * H)) as usize));
    let colors = samples()
        .flat_map(|(x, y, s)| f.sample_color_at(x, y, s).to_array())
        .map(f32::to_bits)
        .collect();
    let depths = samples()
        .map(|(x, y, s)| f.sample_depth_at(x, y, s).to_bits())
        .collect();
    Leaves {
        colors,
        depths,
        coverage: f.sample_coverage_top_down(),
        primitives: f.primitives_top_down(),
        stats,
    }
}

/// One fixed-function case of the comparison.
#[derive(Clone, Copy, Debug)]
struct Case {
    depth: DepthState,
    blend: Option<BlendState>,
    coverage: bool,
    discard: bool,
    format: ColorFormat,
    /// Samples per pixel.
    samples: usize,
    /// `State::centroid`.
    centroid: bool,
    /// `State::interpolation`.
    interpolation: Interpolation,
}

/// Every compare function with writes on and off, blending, coverage ids, discards, no depth
/// test; each in both colour formats.
fn cases() -> Vec<Case> {
    use CompareFunc::*;
    let mut c = Vec::new();
    for func in [Less, LessEqual, Greater, GreaterEqual, Equal, NotEqual, Always, Never] {
        for write in [true, false] {
            c.push((
                DepthState {
                    test: true,
                    func,
                    write,
                },
                None,
                false,
                func == Less,
            ));
        }
    }
    c.push((DepthState::LESS_WRITE, Some(BlendState::ALPHA), false, false));
    c.push((DepthState::LESS_WRITE, Some(BlendState::ALPHA), true, true));
    c.push((DepthState::LESS_WRITE, None, true, true));
    c.push((DepthState::DISABLED, None, false, true));
    c.push((DepthState::DISABLED, Some(BlendState::ADDITIVE), true, false));
    let unorm8 = |b: BlendState| BlendState {
        arithmetic: BlendArithmetic::Unorm8,
        ..b
    };
    c.push((DepthState::LESS_WRITE, Some(unorm8(BlendState::ALPHA)), true, false));
    c.push((DepthState::DISABLED, Some(unorm8(BlendState::ADDITIVE)), false, true));
    c.into_iter()
        .flat_map(|(depth, blend, coverage, discard)| {
            [ColorFormat::Rgba32Float, ColorFormat::Rgba8Unorm].map(|format| Case {
                depth,
                blend,
                coverage,
                discard,
                format,
                samples: 1,
                centroid: false,
                interpolation: Interpolation::Exact,
            })
        })
        .collect()
}

/// The case's state and cleared framebuffer.
fn target(case: Case) -> (State, Framebuffer) {
    // A depth range inside [0, 1]; the clipped triangles reach its ends.
    let state = State {
        depth: case.depth,
        blend: case.blend,
        depth_range: (0.2, 0.7),
        centroid: case.centroid,
        interpolation: case.interpolation,
        ..State::default()
    };
    let mut f = fb(case.format);
    if case.coverage {
        f = f.with_coverage();
    }
    let mut f = f.with_samples(case.samples).unwrap();
    // A mid-range clear so that every compare function passes somewhere.
    f.clear_depth(0.5);
    f.clear_color(Vec4::new(0.1, 0.2, 0.3, 0.4));
    (state, f)
}

/// The case's draw of the triangles on `path`, showing output `part`; also checks that the
/// fragment shader ran exactly `fragments_shaded` times.
fn draw_case(geo: &(Vec<Vec4>, Vec<u32>), case: Case, part: usize, path: Path) -> Leaves {
    let (state, mut f) = target(case);
    let calls = AtomicU64::new(0);
    let vs = |p: &Vec4| (*p, vary(p));
    let fs = |frag: &FragmentIn, v: &[f32; 13]| {
        calls.fetch_add(1, Ordering::Relaxed);
        (!(case.discard && v[3] > 0.8)).then(|| show(frag, v, part))
    };
    let draw = Draw::new(&geo.0, &geo.1, vs, fs);
    let r = match path {
        Path::Pipeline(path) => Pipeline::new().with_path(path).draw(&mut f, &state, &draw),
        // The reference steps on a pipeline whose own path is the fast one.
        Path::DrawReference => Pipeline::new().draw_reference(&mut f, &state, &draw),
        Path::DrawReferenceFloat => Pipeline::new().draw_reference_float(&mut f, &state, &draw),
        Path::Dynamic(path) => {
            Pipeline::new()
                .with_path(path)
                .draw(&mut f, &state, &Draw::dynamic(&geo.0, &geo.1, &vs, &fs))
        }
    }
    .unwrap();
    assert_eq!(
        calls.load(Ordering::Relaxed),
        r.stats.fragments_shaded,
        "{case:?} {path:?}"
    );
    leaves(&f, r.stats)
}

/// How [`draw_case`] draws: `Pipeline::draw` on a pipeline of that path, or
/// `Pipeline::draw_reference` (`draw_reference_float`: single-sampled RGBA32F only), or the
/// same closures as trait objects (`Draw::dynamic`).
#[derive(Clone, Copy, Debug)]
enum Path {
    Pipeline(ShadingPath),
    DrawReference,
    DrawReferenceFloat,
    Dynamic(ShadingPath),
}

/// The case's draw with a lane-wide program (`Draw::with_lanes`): one that cannot discard takes
/// the lane path (a tile's fragments shaded four at a time from a queue, late depth aside); one
/// that can discard uses its four-lane form on whole quads only.
fn draw_case_in_lanes(geo: &(Vec<Vec4>, Vec<u32>), case: Case, part: usize, simd: SimdLevel) -> Leaves {
    let (state, mut f) = target(case);
    let groups = AtomicU64::new(0);
    let vs = |p: &Vec4| (*p, vary(p));
    let r = if case.discard {
        let fs = |frag: &FragmentIn, v: &[f32; 13]| (v[3] <= 0.8).then(|| show(frag, v, part));
        let fs4 = |frag: &[FragmentIn; 4], v: [&[f32; 13]; 4]| {
            groups.fetch_add(1, Ordering::Relaxed);
            [0, 1, 2, 3].map(|l| fs(&frag[l], v[l]))
        };
        let draw = Draw::with_lanes(&geo.0, &geo.1, vs, fs, fs4);
        Pipeline::new().with_simd(simd).draw(&mut f, &state, &draw).unwrap()
    } else {
        let fs = |frag: &FragmentIn, v: &[f32; 13]| show(frag, v, part);
        let fs4 = |frag: &[FragmentIn; 4], v: [&[f32; 13]; 4]| {
            groups.fetch_add(1, Ordering::Relaxed);
            [0, 1, 2, 3].map(|l| fs(&frag[l], v[l]))
        };
        let draw = Draw::with_lanes(&geo.0, &geo.1, vs, fs, fs4);
        Pipeline::new().with_simd(simd).draw(&mut f, &state, &draw).unwrap()
    };
    let groups = groups.load(Ordering::Relaxed);
    // A driver's interpolation takes the reference steps, one fragment at a time.
    let lanes = case.interpolation == Interpolation::Exact;
    assert!(
        groups > 0 || r.stats.fragments_shaded < 4 || !lanes,
        "{case:?}: the four-lane form never ran"
    );
    leaves(&f, r.stats)
}

#[test]
fn lane_wide_programs_shade_exactly_like_the_reference() {
    let geo = random_triangles();
    for case in cases() {
        for part in [0, 3] {
            let reference = draw_case(&geo, case, part, Path::Pipeline(ShadingPath::Reference));
            // At every SIMD level: the lane loop and the shader inlined into it are compiled for it.
            for simd in SimdLevel::available() {
                let lanes = draw_case_in_lanes(&geo, case, part, simd);
                let at = format!("{case:?} part {part} {simd:?}");
                lanes.assert_same_as(&reference, &at);
            }
        }
    }
}

#[test]
fn multisampled_lane_programs_shade_exactly_like_the_reference_at_4_samples() {
    multisampled_lanes_against_the_reference(4, false);
}

#[test]
fn multisampled_lane_programs_shade_exactly_like_the_reference_at_8_samples() {
    multisampled_lanes_against_the_reference(8, false);
}

#[test]
fn multisampled_centroid_lane_programs_shade_exactly_like_the_reference() {
    multisampled_lanes_against_the_reference(4, true);
}

/// At `samples` samples: the lane path's groups of eight pixels (their samples depth tested
/// four at a time, then blended and stored in order) against the reference steps, in every
/// fixed-function case (a program that can discard takes the reference steps when
/// multisampled).
fn multisampled_lanes_against_the_reference(samples: usize, centroid: bool) {
    let geo = random_triangles();
    for case in cases().into_iter().filter(|c| !c.discard) {
        let case = Case {
            samples,
            centroid,
            ..case
        };
        let reference = draw_case(&geo, case, 0, Path::Pipeline(ShadingPath::Reference));
        for simd in SimdLevel::available() {
            let lanes = draw_case_in_lanes(&geo, case, 0, simd);
            let at = format!("{case:?} {simd:?}");
            lanes.assert_same_as(&reference, &at);
        }
    }
}

/// A draw that models a driver's interpolation (llvmpipe's) takes the reference path whatever
/// the pipeline's: the fast pipeline and the lane programs give the reference's bits at every
/// SIMD level, single-sampled and at 4 samples (centroid too); and the image is not prism's own.
#[test]
fn a_driver_interpolation_draws_the_same_on_every_path() {
    let geo = random_triangles();
    let llvmpipe = Interpolation::Llvmpipe {
        first_vertex_convention: true,
    };
    for (samples, centroid) in [(1, false), (4, false), (4, true)] {
        // Multisampled, every fourth case (the sample loops are the exact draws' own).
        let step = if samples == 1 { 1 } else { 4 };
        for case in cases().into_iter().filter(|c| samples == 1 || !c.discard).step_by(step) {
            let case = Case {
                samples,
                centroid,
                interpolation: llvmpipe,
                ..case
            };
            let reference = draw_case(&geo, case, 0, Path::Pipeline(ShadingPath::Reference));
            let fast = draw_case(&geo, case, 0, Path::Pipeline(ShadingPath::Fast));
            fast.assert_same_as(&reference, &format!("{case:?}"));
            for simd in SimdLevel::available() {
                let lanes = draw_case_in_lanes(&geo, case, 0, simd);
                lanes.assert_same_as(&reference, &format!("{case:?} {simd:?}"));
            }
        }
    }
    let case = Case {
        interpolation: llvmpipe,
        ..cases()[0]
    };
    let exact = Case {
        interpolation: Interpolation::Exact,
        ..case
    };
    let (driver, own) = (
        draw_case(&geo, case, 0, Path::Pipeline(ShadingPath::Reference)),
        draw_case(&geo, exact, 0, Path::Pipeline(ShadingPath::Reference)),
    );
    // The same values to f32 rounding, rounded differently: every value within 1 % (the
    // median gap is 2·10⁻⁶: planes anchored at the framebuffer's origin lose bits) but where
    // the driver's clipper, cutting at the viewport's edges in f32, gives a pixel to another
    // triangle (one pixel's four channels here), and not all bits equal.
    let values = |l: &Leaves| l.colors.iter().map(|&b| f32::from_bits(b)).collect::<Vec<_>>();
    let (a, b) = (values(&driver), values(&own));
    let mut gap: Vec<f32> = a
        .iter()
        .zip(&b)
        .map(|(a, b)| (a - b).abs() / a.abs().max(1.0))
        .collect();
    gap.sort_by(f32::total_cmp);
    let far = gap.iter().filter(|&&g| g >= 1e-2).count();
    assert!(far <= 8, "{far} of {} values over 1 % apart", gap.len());
    assert!(gap[gap.len() / 2] < 1e-5, "median relative gap {}", gap[gap.len() / 2]);
    let equal = a.iter().zip(&b).filter(|(a, b)| a.to_bits() == b.to_bits()).count();
    assert!(equal < a.len(), "the driver's interpolation drew prism's own bits");
}

#[test]
fn draw_reference_draws_exactly_like_a_reference_pipeline() {
    let geo = random_triangles();
    for case in cases() {
        let only = draw_case(&geo, case, 0, Path::DrawReference);
        let reference = draw_case(&geo, case, 0, Path::Pipeline(ShadingPath::Reference));
        only.assert_same_as(&reference, &format!("{case:?}"));
    }
    // It takes the reference steps: a lane-wide program's four-lane form never runs.
    let (state, mut f) = target(cases()[0]);
    let groups = AtomicU64::new(0);
    let fs = |frag: &FragmentIn, v: &[f32; 13]| show(frag, v, 0);
    let fs4 = |frag: &[FragmentIn; 4], v: [&[f32; 13]; 4]| {
        groups.fetch_add(1, Ordering::Relaxed);
        [0, 1, 2, 3].map(|l| fs(&frag[l], v[l]))
    };
    let draw = Draw::with_lanes(&geo.0, &geo.1, |p: &Vec4| (*p, vary(p)), fs, fs4);
    let r = Pipeline::new().draw_reference(&mut f, &state, &draw).unwrap();
    assert!(r.stats.fragments_shaded > 1000);
    assert_eq!(groups.load(Ordering::Relaxed), 0, "draw_reference shaded in lanes");
}

#[test]
fn draw_reference_float_draws_exactly_like_draw_reference_and_refuses_other_framebuffers() {
    let geo = random_triangles();
    for case in cases().into_iter().filter(|c| c.format == ColorFormat::Rgba32Float) {
        let float = draw_case(&geo, case, 0, Path::DrawReferenceFloat);
        let reference = draw_case(&geo, case, 0, Path::DrawReference);
        float.assert_same_as(&reference, &format!("{case:?}"));
    }
    let draw = Draw::new(&geo.0, &geo.1, |p: &Vec4| (*p, ()), |_: &FragmentIn, _: &()| Vec4::ONE);
    let rgba8 = Framebuffer::new(W, H, ColorFormat::Rgba8Unorm).unwrap();
    let multisampled = Framebuffer::new(W, H, ColorFormat::Rgba32Float)
        .unwrap()
        .with_samples(4)
        .unwrap();
    for mut fb in [rgba8, multisampled] {
        let before = fb.to_rgba32f();
        let e = Pipeline::new().draw_reference_float(&mut fb, &State::default(), &draw);
        assert!(matches!(e, Err(DrawError::State(_))), "{e:?}");
        assert_eq!(fb.to_rgba32f(), before, "a refused draw drew");
    }
}

#[test]
fn a_draw_of_trait_objects_draws_exactly_like_its_closures() {
    let geo = random_triangles();
    for case in cases() {
        for path in [ShadingPath::Reference, ShadingPath::Fast] {
            let dynamic = draw_case(&geo, case, 1, Path::Dynamic(path));
            let closures = draw_case(&geo, case, 1, Path::Pipeline(path));
            dynamic.assert_same_as(&closures, &format!("{case:?} {path:?}"));
        }
    }
}

#[test]
fn fast_path_shades_exactly_like_the_reference() {
    let geo = random_triangles();
    for case in cases() {
        for part in 0..5 {
            let fast = draw_case(&geo, case, part, Path::Pipeline(ShadingPath::Fast));
            let reference = draw_case(&geo, case, part, Path::Pipeline(ShadingPath::Reference));
            let s = fast.stats;
            assert!(
                s.fragments_written > 1000 || matches!(case.depth.func, CompareFunc::Never | CompareFunc::Equal),
                "{case:?}: only {} fragments written",
                s.fragments_written
            );
            fast.assert_same_as(&reference, &format!("{case:?} part {part}"));
        }
    }
}

/// No varyings, and a shader that writes depth: with the depth test off (quads on the fast
/// path) and on (late, one pixel at a time).
#[test]
fn shader_written_depth_is_the_same_on_both_paths() {
    let (clip, indices) = random_triangles();
    for depth in [DepthState::DISABLED, DepthState::LESS_WRITE] {
        for part in 3..5 {
            let draw = |path: ShadingPath| {
                let state = State {
                    depth,
                    depth_range: (0.2, 0.7),
                    ..State::default()
                };
                let mut f = fb(ColorFormat::Rgba32Float);
                let out = |frag: &FragmentIn| WithDepth {
                    color: show(frag, &[0.0; 13], part),
                    depth: frag.frag_coord.z * 0.5,
                };
                let draw = Draw::new(&clip, &indices, |p: &Vec4| (*p, ()), |frag, _: &()| out(frag));
                let r = Pipeline::new().with_path(path).draw(&mut f, &state, &draw).unwrap();
                leaves(&f, r.stats)
            };
            let (fast, reference) = (draw(ShadingPath::Fast), draw(ShadingPath::Reference));
            assert!(fast.stats.fragments_written > 1000);
            assert!(fast == reference, "no varyings: {depth:?} part {part}");
        }
    }
}
