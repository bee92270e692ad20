//! The oracle on whole scenes: every scene in `assets/scenes` rendered on the CPU and on wgpu,
//! on Vulkan (lavapipe here) and on wgpu's GL backend (llvmpipe), compared under the scene's
//! own tolerance. These tests **fail** when no adapter is found (`scripts/install-gpu-deps.sh`
//! installs one); `PRISM_SKIP_GPU=1` opts out loudly, for machines that cannot install drivers,
//! and CI never sets it.

use std::path::PathBuf;
use std::sync::OnceLock;

use prism::state::{BlendArithmetic, Interpolation};
use prism::texture::FilterModel;
use prism_gpu::compare::{CompareOptions, compare_scene, frame, gpu_objects};
use prism_gpu::{Backend, GpuError, GpuRenderer};
use prism_scene::Scene;
use prism_scene::render::prepare;

mod clipping;
mod conditioning;
mod fill_rule;
mod sampling;
mod vertices;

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
        // In the driver's own arithmetic (vertex stage, interpolation, texture filtering,
        // blending), the lecture's scenes agree within 2 steps in every pixel, and to 0.05/255
        // on average. Were a pixel over 2 steps, it would have to be explained: the two sides
        // kept different triangles, or it is ill-conditioned (one ulp of the vertex stage's
        // outputs moves it at least half as far).
        let over_two = r.histogram.iter().filter(|b| b.min > 2).map(|b| b.count).sum::<u64>();
        let means = [
            r.channels.r.mean,
            r.channels.g.mean,
            r.channels.b.mean,
            r.channels.a.mean,
        ];
        for e in &c.explanations {
            let apart = e.cpu.iter().zip(e.gpu).map(|(&a, b)| a.abs_diff(b)).max().unwrap_or(0);
            let other_triangle = matches!(e.triangles, Some([a, b]) if a != b);
            let moved = e.conditioning.into_iter().max().unwrap_or(0);
            if apart > 2 && !other_triangle && 2 * u32::from(moved) < u32::from(apart) {
                failures.push(format!("{}: a pixel {apart} steps apart not explained:\n{e}", c.scene));
            }
        }
        if c.interpolation != "llvmpipe" && c.interpolation != "llvmpipe-last-vertex" {
            failures.push(format!(
                "{}: interpolation {}, not llvmpipe's",
                c.scene, c.interpolation
            ));
        } else if over_two > 0 || means.iter().any(|&m| m > 0.05) || cov.mismatches != 0 {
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
/// driver's arithmetic: no coverage mismatch, mean ≤ 0.05/255, and within 2 steps everywhere.
/// (On GL the near-plane torus needs the vertex stage's clip depth as llvmpipe rounds it,
/// `z·2 − w` from wgpu's: in GL's own a cut vertex moves, and a `Ratio` of 4 to 23 turns one
/// step of a lookup there into up to 17 of colour.)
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
            let cov = r.coverage.as_ref().map_or(u64::MAX, |c| c.mismatches);
            if cov != 0 || r.channels.max_mean() > 0.05 || over_two > 0 {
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
