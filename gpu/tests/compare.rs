//! The oracle on whole scenes: every scene in `assets/scenes` rendered on the CPU and on wgpu,
//! on Vulkan (lavapipe here) and on wgpu's GL backend (llvmpipe), compared under the scene's
//! own tolerance. These tests **fail** when no adapter is found (`scripts/install-gpu-deps.sh`
//! installs one); `PRISM_SKIP_GPU=1` opts out loudly, for machines that cannot install drivers,
//! and CI never sets it.

use std::path::PathBuf;
use std::sync::OnceLock;

use prism::state::{BlendArithmetic, FillRule, Interpolation};
use prism::texture::FilterModel;
use prism_gpu::compare::{CompareOptions, compare_scene, frame, gpu_objects};
use prism_gpu::{Backend, GpuError, GpuRenderer};
use prism_scene::Scene;
use prism_scene::render::prepare;

fn opted_out() -> bool {
    let out = std::env::var("PRISM_SKIP_GPU").is_ok_and(|v| v == "1");
    if out {
        eprintln!("\n!!!!!!!! PRISM_SKIP_GPU=1: the CPU-vs-GPU comparisons did NOT run !!!!!!!!\n");
    }
    out
}

fn renderer(backend: Backend) -> &'static GpuRenderer {
    static VK: OnceLock<Result<GpuRenderer, GpuError>> = OnceLock::new();
    static GL: OnceLock<Result<GpuRenderer, GpuError>> = OnceLock::new();
    let cell = if backend == Backend::Vulkan { &VK } else { &GL };
    match cell.get_or_init(|| GpuRenderer::new(backend)) {
        Ok(r) => r,
        Err(e) => panic!("no wgpu adapter for {backend:?}: {e}"),
    }
}

fn scenes() -> Vec<PathBuf> {
    let v = toml_files(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenes"));
    assert!(v.len() >= 7, "expected the lecture's scenes, found {v:?}");
    v
}

/// The scene files of folder `dir`, sorted.
fn toml_files(dir: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

/// Every scene, both backends: within the scene's tolerance, and no coverage mismatch.
fn compare_all(backend: Backend) {
    if opted_out() {
        return;
    }
    let gpu = renderer(backend);
    let mut failures = Vec::new();
    for path in scenes() {
        let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let prepared = prepare(&scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let c = compare_scene(
            &prepared,
            gpu,
            &scene.tolerance,
            &CompareOptions {
                explain: 1,
                ..CompareOptions::default()
            },
        )
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let r = &c.report;
        let cov = r.coverage.as_ref().expect("both sides give coverage");
        println!(
            "{:<14} {:<6} max {:?} mean {:.4}/{:.4}/{:.4} identical {:.4} flip {:.5} coverage mismatches {}",
            c.scene,
            c.backend,
            [r.channels.r.max, r.channels.g.max, r.channels.b.max, r.channels.a.max],
            r.channels.r.mean,
            r.channels.g.mean,
            r.channels.b.mean,
            r.identical_fraction,
            r.flip.mean,
            cov.mismatches
        );
        if !r.passed() {
            failures.push(format!("{}\n{c}", path.display()));
        }
        // In the driver's own arithmetic (interpolation, texture filtering, blending), the
        // lecture's scenes agree to a step but for one pixel at most (the Fresnel torus's
        // silhouette pixel (171, 99), where `Ratio` 1.50 extrapolates a lookup on a black and
        // white texel edge), and to 0.05/255 on average.
        let over_two = r.histogram.iter().filter(|b| b.min > 2).map(|b| b.count).sum::<u64>();
        let means = [
            r.channels.r.mean,
            r.channels.g.mean,
            r.channels.b.mean,
            r.channels.a.mean,
        ];
        if c.interpolation != "llvmpipe" && c.interpolation != "llvmpipe-last-vertex" {
            failures.push(format!(
                "{}: interpolation {}, not llvmpipe's",
                c.scene, c.interpolation
            ));
        } else if over_two > 1 || means.iter().any(|&m| m > 0.05) || cov.mismatches != 0 {
            failures.push(format!(
                "{}: {over_two} pixels over 2 steps, means {means:?}, coverage mismatches {}\n{c}",
                c.scene, cov.mismatches
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} scene(s) exceed their tolerance:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The interpolation `compare` picks for llvmpipe and lavapipe (gallivm's arithmetic) is far
/// closer to them than prism's own: on the Fresnel torus, whose silhouette amplifies an ulp of
/// a varying into texels.
fn the_driver_interpolation_is_the_closer(backend: Backend) {
    if opted_out() {
        return;
    }
    let gpu = renderer(backend);
    let path = scenes()
        .into_iter()
        .find(|p| p.ends_with("fresnel.toml"))
        .expect("fresnel.toml");
    let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let prepared = prepare(&scene).expect("prepare");
    let compare = |interpolation| {
        let options = CompareOptions {
            explain: 0,
            interpolation,
            ..CompareOptions::default()
        };
        compare_scene(&prepared, gpu, &scene.tolerance, &options).expect("compare")
    };
    let (driver, own) = (compare(None), compare(Some(Interpolation::Exact)));
    let max = |c: &prism_gpu::compare::SceneComparison| c.report.worst.first().map_or(0, |w| w.diff);
    println!(
        "{backend}: {} identical {:.5} max {}; exact identical {:.5} max {}",
        driver.interpolation,
        driver.report.identical_fraction,
        max(&driver),
        own.report.identical_fraction,
        max(&own)
    );
    assert!(driver.interpolation.starts_with("llvmpipe"), "{}", driver.interpolation);
    assert!(
        driver.report.identical_fraction > own.report.identical_fraction + 0.01,
        "{backend}: llvmpipe's {} against prism's {}",
        driver.report.identical_fraction,
        own.report.identical_fraction
    );
    assert!(
        max(&driver) < max(&own) / 4,
        "{backend}: max {} against {}",
        max(&driver),
        max(&own)
    );
}

#[test]
fn the_driver_interpolation_is_the_closer_on_vulkan() {
    the_driver_interpolation_is_the_closer(Backend::Vulkan);
}

#[test]
fn the_driver_interpolation_is_the_closer_on_gl() {
    the_driver_interpolation_is_the_closer(Backend::Gl);
}

/// The stress scenes (`assets/scenes/stress`: back faces with `Ratio` ≈ 23 through the near
/// plane, a torus edge on, 1×1, 16×16 clamped and 4096² faces), both backends, in the
/// driver's arithmetic: no coverage mismatch, mean ≤ 0.05/255, and within 2 steps everywhere
/// but the near-plane Fresnel torus on GL, whose 8.8 fixed-point lookups a `Ratio` of 23
/// amplifies (one texel step of a lookup there is 23 steps of colour) in a few pixels.
#[test]
fn the_stress_scenes_match_in_the_drivers_arithmetic() {
    if opted_out() {
        return;
    }
    let paths = toml_files(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenes/stress"));
    assert!(paths.len() >= 5, "the stress scenes: {paths:?}");
    let mut failures = Vec::new();
    for path in &paths {
        // Prepared once for both backends (the 4096² environment is most of the test's time).
        let scene = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
        let prepared = prepare(&scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for backend in [Backend::Vulkan, Backend::Gl] {
            let options = CompareOptions {
                explain: 0,
                ..CompareOptions::default()
            };
            let c = compare_scene(&prepared, renderer(backend), &scene.tolerance, &options)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let r = &c.report;
            let over_two = r.histogram.iter().filter(|b| b.min > 2).map(|b| b.count).sum::<u64>();
            println!(
                "{:<20} {backend}: identical {:.5} max {} mean {:.4} over 2: {over_two}",
                c.scene,
                r.identical_fraction,
                r.channels.max(),
                r.channels.max_mean()
            );
            let allowed = if c.scene == "near-plane-fresnel" && backend == Backend::Gl {
                16
            } else {
                0
            };
            let cov = r.coverage.as_ref().map_or(u64::MAX, |c| c.mismatches);
            if cov != 0 || r.channels.max_mean() > 0.05 || over_two > allowed {
                failures.push(format!("{} on {backend}:\n{c}", path.display()));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_scene_matches_on_vulkan() {
    compare_all(Backend::Vulkan);
}

#[test]
fn every_scene_matches_on_gl() {
    compare_all(Backend::Gl);
}

/// Every scene, prepared once for the colour pass and drawn three times, gives the bytes of the
/// one-shot render's colour each time: what `prism bench --against` times draws what the oracle
/// compares.
fn prepared_scenes_draw_the_one_shot_colour(backend: Backend) {
    if opted_out() {
        return;
    }
    let gpu = renderer(backend);
    for path in scenes() {
        let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let prepared = prepare(&scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let objects = gpu_objects(&prepared).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let frame = frame(&prepared, &objects);
        let once = gpu.render(&frame).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut colour_only = gpu
            .prepare(&frame)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for i in 0..3 {
            let img = gpu
                .render_prepared(&mut colour_only)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(
                img.rgba8 == once.rgba8,
                "{} on {backend}: prepared image {i} differs from the one-shot colour",
                path.display()
            );
        }
    }
}

#[test]
fn prepared_scenes_draw_the_one_shot_colour_on_vulkan() {
    prepared_scenes_draw_the_one_shot_colour(Backend::Vulkan);
}

#[test]
fn prepared_scenes_draw_the_one_shot_colour_on_gl() {
    prepared_scenes_draw_the_one_shot_colour(Backend::Gl);
}

/// The size of the fill-rule grid's image.
const GRID: u32 = 64;

/// 7×7 quads on an 8×8 grid of corners whose columns and rows lie at x, y = 4.5, 12.5, …
/// (pixel centres, exact in f32): positions and a triangle list.
fn centre_grid() -> (Vec<[f32; 3]>, Vec<u32>) {
    let ndc = |px: f64| (2.0 * px / GRID as f64 - 1.0) as f32;
    let lines: Vec<f32> = (0..8).map(|k| ndc(4.5 + 8.0 * k as f64)).collect();
    let mut positions = Vec::new();
    for y in &lines {
        for x in &lines {
            positions.push([*x, *y, 0.0]);
        }
    }
    let mut indices = Vec::new();
    for j in 0..7u32 {
        for i in 0..7u32 {
            let (a, b, c, d) = (j * 8 + i, j * 8 + i + 1, (j + 1) * 8 + i + 1, (j + 1) * 8 + i);
            indices.extend([a, b, c, a, c, d]);
        }
    }
    (positions, indices)
}

/// The grid's coverage on `backend`: the plain shader, identity matrices, no cull, no depth.
fn gpu_grid_coverage(backend: Backend, positions: &[[f32; 3]], indices: &[u32]) -> Vec<u32> {
    use glam::Mat4;
    use prism_gpu::compare::PLAIN_WGSL;
    use prism_gpu::{GpuCull, GpuDepthFunc, GpuDraw, GpuFrame, GpuMesh};
    let mesh = GpuMesh {
        positions: positions.to_vec(),
        normals: vec![[0.0, 0.0, 1.0]; positions.len()],
        indices: indices.to_vec(),
    };
    let mut uniforms: Vec<f32> = [Mat4::IDENTITY; 4].iter().flat_map(|m| m.to_cols_array()).collect();
    uniforms.extend([1.0, 1.0, 1.0, 1.0]);
    let frame = GpuFrame {
        samples: 1,
        width: GRID,
        height: GRID,
        clear: [0.0; 4],
        environment: None,
        draws: vec![GpuDraw {
            mesh: &mesh,
            wgsl: PLAIN_WGSL,
            vs_entry: "vs_main",
            fs_entry: "fs_main",
            uniforms: &uniforms,
            clip_from_object: Mat4::IDENTITY,
            cull: GpuCull::None,
            depth_test: false,
            depth_func: GpuDepthFunc::Less,
            depth_write: false,
            blend: None,
            object_id: 0,
        }],
    };
    renderer(backend).render(&frame).expect("GPU render").coverage
}

/// The grid's coverage on the CPU under `rule`, top row first, with the depth test off.
fn cpu_grid_coverage(rule: FillRule, positions: &[[f32; 3]], indices: &[u32]) -> Vec<u32> {
    use glam::Vec4;
    use prism::framebuffer::{ColorFormat, Framebuffer};
    use prism::state::{DepthState, State};
    use prism::{Draw, Pipeline};
    let mut fb = Framebuffer::new(GRID, GRID, ColorFormat::Rgba8Unorm)
        .unwrap()
        .with_coverage();
    let state = State {
        fill_rule: rule,
        depth: DepthState::DISABLED,
        ..State::default()
    };
    Pipeline::new()
        .draw(
            &mut fb,
            &state,
            &Draw::new(
                positions,
                indices,
                |p: &[f32; 3]| (Vec4::new(p[0], p[1], p[2], 1.0), ()),
                |_, _: &()| Vec4::ONE,
            ),
        )
        .unwrap();
    fb.coverage_top_down().unwrap()
}

/// Which fill rule each backend uses is measured, not assumed: a grid of quads whose horizontal
/// and vertical edges run exactly through pixel centres, drawn on the GPU and on the CPU under
/// both rules; the measured rule gives no coverage mismatch, the other one does.
#[test]
fn the_fill_rule_of_each_backend_is_established_by_comparison() {
    if opted_out() {
        return;
    }
    let (positions, indices) = centre_grid();
    for backend in [Backend::Vulkan, Backend::Gl] {
        let gpu = gpu_grid_coverage(backend, &positions, &indices);
        let mismatches = |rule| {
            let cpu = cpu_grid_coverage(rule, &positions, &indices);
            cpu.iter().zip(&gpu).filter(|(a, b)| a != b).count()
        };
        let (vulkan, gl) = (mismatches(FillRule::Vulkan), mismatches(FillRule::Gl));
        println!("{backend:?}: coverage mismatches with the Vulkan rule {vulkan}, with the GL rule {gl}");
        assert_eq!(prism_gpu::compare::measured_fill_rule(backend), FillRule::Vulkan);
        assert_eq!(vulkan, 0, "{backend:?} with the Vulkan rule");
        assert!(
            gl > 0,
            "{backend:?}: the GL rule must differ on edges through pixel centres"
        );
    }
}

/// The explanation names what the CPU did at a differing pixel, stage by stage.
#[test]
fn worst_pixels_are_explained_stage_by_stage() {
    if opted_out() {
        return;
    }
    let scene = Scene::builtin();
    let prepared = prepare(&scene).expect("prepare");
    let c = compare_scene(
        &prepared,
        renderer(Backend::Vulkan),
        &scene.tolerance,
        &CompareOptions {
            explain: 2,
            ..CompareOptions::default()
        },
    )
    .expect("compare");
    if c.report.is_identical() {
        return;
    }
    let e = &c.explanations[0];
    assert!(!e.fragments.is_empty(), "an explained pixel has fragments: {e:?}");
    let glass = e.fragments.iter().find(|f| f.draw != "sky");
    // The glass is opaque, so the sky is drawn last, behind it: where the glass covers the
    // pixel the sky fails the depth test unshaded, elsewhere it looks up the environment once.
    let sky = e.fragments.last().expect("fragments");
    assert_eq!(sky.draw, "sky", "the sky is drawn last");
    let lookups = if glass.is_some() { 0 } else { 1 };
    assert_eq!(sky.lookups.len(), lookups, "{sky:?}");
    if let Some(g) = glass {
        // The chromatic shader: three one-channel refraction lookups and one reflection.
        assert_eq!(g.lookups.len(), 4, "{g:?}");
        assert_eq!(g.lookups.iter().filter(|l| l.channel.is_some()).count(), 3);
        assert!(g.varyings.contains("ratio"), "{}", g.varyings);
    }
    let text = c.to_string();
    assert!(text.contains("texture") && text.contains("barycentrics"), "{text}");
    let json: serde_json::Value = serde_json::from_str(&c.to_json()).expect("JSON");
    assert!(json["report"]["channels"]["r"]["max"].is_number());
    assert!(json["explanations"][0]["fragments"][0]["lookups"].is_array());
}

/// The texture arithmetic `compare` picks for an adapter is the one that brings the CPU image
/// closest to it, among the three models: on wgpu's GL backend (llvmpipe, cube maps clamped per
/// face, gallivm's 8.8 fixed-point path) by far; on lavapipe (seamless, gallivm's float path)
/// the float models differ in a few pixels only, so the chosen one must be within 0.01 % of
/// the best.
fn the_matched_model_is_the_closest(backend: Backend) {
    if opted_out() {
        return;
    }
    let gpu = renderer(backend);
    let scene = Scene::builtin();
    let prepared = prepare(&scene).expect("prepare");
    let identical = |model| {
        let options = CompareOptions {
            explain: 0,
            filter_model: Some(model),
            ..CompareOptions::default()
        };
        let c = compare_scene(&prepared, gpu, &scene.tolerance, &options).expect("compare");
        c.report.identical_fraction
    };
    let all: Vec<(FilterModel, f64)> = FilterModel::ALL.into_iter().map(|m| (m, identical(m))).collect();
    let best = all.iter().map(|&(_, f)| f).fold(0.0, f64::max);
    let chosen = all.iter().find(|(m, _)| *m == gpu.filter_model()).expect("chosen").1;
    println!(
        "{backend}: chosen {:?}, identical fractions {all:?}",
        gpu.filter_model()
    );
    assert!(
        chosen >= best - 1e-4,
        "{backend}: {:?} gives {chosen}, the best {best}: {all:?}",
        gpu.filter_model()
    );
    if backend == Backend::Gl {
        let exact = all[0].1;
        assert!(
            chosen > exact + 0.05,
            "GL: fixed8 {chosen} should clearly beat exact {exact}"
        );
    }
}

#[test]
fn the_matched_model_is_the_closest_on_vulkan() {
    the_matched_model_is_the_closest(Backend::Vulkan);
}

#[test]
fn the_matched_model_is_the_closest_on_gl() {
    the_matched_model_is_the_closest(Backend::Gl);
}

/// Blending on an RGBA8 target: lavapipe and llvmpipe blend in 8-bit integers, which
/// `compare` models ([`GpuRenderer::blend_arithmetic`]); on the transparency scene the
/// modelled blend leaves a fifth of the float blend's mean difference.
#[test]
fn blending_is_compared_in_the_drivers_arithmetic() {
    if opted_out() {
        return;
    }
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenes/transparency.toml");
    let scene = Scene::load(std::path::Path::new(path)).expect("transparency.toml");
    let prepared = prepare(&scene).expect("prepare");
    for backend in [Backend::Vulkan, Backend::Gl] {
        let gpu = renderer(backend);
        assert_eq!(gpu.blend_arithmetic(), BlendArithmetic::Unorm8, "{backend}");
        let mean = |arithmetic| {
            let options = CompareOptions {
                explain: 0,
                blend_arithmetic: arithmetic,
                ..CompareOptions::default()
            };
            let c = compare_scene(&prepared, gpu, &scene.tolerance, &options).expect("compare");
            c.report.channels.max_mean()
        };
        let (chosen, float) = (mean(None), mean(Some(BlendArithmetic::Float)));
        println!("{backend}: mean {chosen:.4} (unorm8) against {float:.4} (float)");
        assert!(
            chosen < 0.02 && float > 0.05,
            "{backend}: unorm8 {chosen}, float {float}"
        );
    }
}

/// Multisampled at 4 samples on Vulkan (lavapipe): every scene's coverage agrees sample for
/// sample (wgpu's per-sample ids against the CPU's), mipmapped too, and the backend refuses
/// what it cannot draw.
#[test]
fn multisampled_coverage_matches_sample_for_sample() {
    if opted_out() {
        return;
    }
    let gpu = renderer(Backend::Vulkan);
    assert!(gpu.sample_counts().contains(&4), "lavapipe multisamples at 4");
    for path in scenes() {
        for mipmaps in [false, true] {
            let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
            (scene.settings.samples, scene.settings.mipmaps) = (4, mipmaps);
            (scene.width, scene.height) = (160, 120);
            let prepared = prepare(&scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let options = CompareOptions {
                explain: 0,
                ..CompareOptions::default()
            };
            let c = compare_scene(&prepared, gpu, &scene.tolerance, &options).unwrap_or_else(|e| panic!("{e}"));
            let at = format!("{} (mipmaps {mipmaps})", path.display());
            let cov = c.report.coverage.as_ref().expect("both sides give coverage");
            assert_eq!(cov.samples, 4, "{at}: counted per sample");
            assert_eq!(cov.mismatches, 0, "{at}: {cov}");
            // The resolve: in the driver's interpolation nearly every pixel is identical. Mipmapped,
            // it is within the scene's tolerances, as single-sampled (`tir` aside: lavapipe's level
            // of detail where `refract` gives the zero direction is not modelled).
            if !mipmaps {
                assert!(c.report.identical_fraction > 0.95, "{at}: {}", c.report);
            } else if !path.ends_with("tir.toml") {
                assert!(c.report.passed(), "{at}: {}", c.report);
            }
        }
    }
    // GLSL's `centroid` (WGSL's `@interpolate(perspective, centroid)` on the peer): where a
    // pixel is partly covered both sides interpolate at its first covered sample (gallivm
    // divides by the centre's `1/w` even there); on the chromatic sphere, both within a step.
    let path = format!("{}/../assets/scenes/chromatic.toml", env!("CARGO_MANIFEST_DIR"));
    let mut scene = Scene::load(path.as_ref()).unwrap();
    (scene.width, scene.height, scene.settings.samples) = (256, 256, 4);
    let max = |centroid: bool| {
        let mut scene = scene.clone();
        scene.settings.centroid = centroid;
        let c = compare_scene(
            &prepare(&scene).unwrap(),
            gpu,
            &scene.tolerance,
            &CompareOptions::default(),
        )
        .unwrap();
        assert_eq!(c.report.coverage.as_ref().unwrap().mismatches, 0);
        c.report.channels.max()
    };
    let (centre, centroid) = (max(false), max(true));
    assert!(
        centroid <= 1 && centre <= 1,
        "centroid max {centroid}, the centre's {centre}"
    );
    // 8 samples, or multisampling on GL, are refused in words.
    let mut scene = Scene::builtin();
    scene.settings.samples = 8;
    let prepared = prepare(&scene).unwrap();
    if !gpu.sample_counts().contains(&8) {
        let e = compare_scene(&prepared, gpu, &scene.tolerance, &CompareOptions::default()).unwrap_err();
        assert!(e.to_string().contains("8 samples per pixel"), "{e}");
    }
    let e = compare_scene(
        &prepared,
        renderer(Backend::Gl),
        &scene.tolerance,
        &CompareOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("samples per pixel"), "{e}");
}

/// Mipmapped lookups on Vulkan (lavapipe): the CPU's levels uploaded and blended by the GPU's
/// own levels of detail. Every scene with no coverage mismatch, and within its tolerance but
/// for `tir`, whose total internal reflection looks up the zero direction (`refract`'s
/// `vec3(0)`): lavapipe's mipmapped lookup of it is not the +Z centre its plain one is (nor
/// that of any one level), while prism keeps that rule; there it is asserted to stay as far
/// off as it was measured, so a change either way shows. At a size where the environment is
/// minified the GPU's mipmapped image is not its plain one, and is nearer the CPU's mipmapped
/// image than the CPU's plain one is.
#[test]
fn mipmapped_scenes_match_on_vulkan() {
    if opted_out() {
        return;
    }
    let gpu = renderer(Backend::Vulkan);
    let options = CompareOptions {
        explain: 0,
        ..CompareOptions::default()
    };
    for path in scenes() {
        let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        (scene.width, scene.height, scene.settings.mipmaps) = (160, 120, true);
        let prepared = prepare(&scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let c = compare_scene(&prepared, gpu, &scene.tolerance, &options).unwrap_or_else(|e| panic!("{e}"));
        let cov = c.report.coverage.as_ref().expect("both sides give coverage");
        assert_eq!(cov.mismatches, 0, "{}: {cov}", path.display());
        if scene.name == "tir" {
            let mean = c.report.channels.max_mean();
            assert!(
                (3.0..6.0).contains(&mean),
                "tir mipmapped: mean {mean}, measured 4.44: {c}"
            );
        } else {
            assert!(c.report.passed(), "{}: {c}", path.display());
        }
    }
    let mut scene = Scene::builtin();
    (scene.width, scene.height) = (64, 64);
    let run = |mipmaps: bool| {
        let mut scene = scene.clone();
        scene.settings.mipmaps = mipmaps;
        compare_scene(&prepare(&scene).unwrap(), gpu, &scene.tolerance, &options).unwrap()
    };
    let (plain, mip) = (run(false), run(true));
    assert_ne!(plain.gpu.data, mip.gpu.data, "the GPU did not mipmap");
    let mean = |a: &prism_oracle::Rgba8Image, b: &prism_oracle::Rgba8Image| {
        let r = prism_oracle::compare(a, b, &prism_oracle::Tolerance::exact()).unwrap();
        r.channels.r.mean + r.channels.g.mean + r.channels.b.mean
    };
    let (same, crossed) = (mean(&mip.cpu, &mip.gpu), mean(&plain.cpu, &mip.gpu));
    assert!(
        same < crossed,
        "mipmapped CPU {same} against plain CPU {crossed} from the mipmapped GPU"
    );
}
