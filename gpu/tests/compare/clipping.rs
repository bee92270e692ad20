//! Triangles that cross the view volume, on Vulkan (lavapipe): in the driver's model the CPU
//! cuts them with Mesa's clipper (`prism::clip::mesa`: no guard band, f32), so it rasterizes
//! the driver's pieces. Each case below was apart with prism's own clipper.

use prism_gpu::Backend;
use prism_gpu::compare::{CompareOptions, SceneComparison, compare_scene};
use prism_scene::Scene;
use prism_scene::render::prepare;

use super::{opted_out, renderer};

fn compare(name: &str, (width, height, samples, centroid): (u32, u32, usize, bool)) -> SceneComparison {
    let path = format!("{}/../assets/scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let mut scene = Scene::load(path.as_ref()).unwrap_or_else(|e| panic!("{e}"));
    (scene.width, scene.height, scene.settings.samples) = (width, height, samples);
    scene.settings.centroid = centroid;
    let options = CompareOptions {
        explain: 0,
        ..CompareOptions::default()
    };
    let prepared = prepare(&scene).unwrap_or_else(|e| panic!("{name}: {e}"));
    compare_scene(&prepared, renderer(Backend::Vulkan), &scene.tolerance, &options).unwrap_or_else(|e| panic!("{e}"))
}

/// - the near-plane scene at 512², 4 samples: every sample covered alike (one sample at
///   (499, 131), on a triangle cut at the viewport's right edge, was the sky's on lavapipe);
/// - the water plane of `tir`, cut on every side: no pixel keeps another triangle (2 did);
/// - fresnel and materials at 256², 4 samples, centroid: the pixels where the torus leaves the
///   frame within a few steps (119 and 109 steps apart).
#[test]
fn the_drivers_clipper_draws_the_drivers_pieces() {
    if opted_out() {
        return;
    }
    let c = compare("near-plane", (512, 512, 4, false));
    let coverage = c.report.coverage.as_ref().expect("both sides give coverage");
    assert_eq!(
        (coverage.samples, coverage.mismatches),
        (4, 0),
        "near-plane: {coverage}"
    );
    let c = compare("tir", (512, 512, 1, false));
    let coverage = c.report.coverage.as_ref().expect("both sides give coverage");
    let triangles = coverage.triangles.as_ref().expect("lavapipe reports triangles");
    assert_eq!((coverage.mismatches, triangles.different), (0, 0), "tir: {coverage}");
    for name in ["fresnel", "materials"] {
        let c = compare(name, (256, 256, 4, true));
        assert_eq!(c.report.coverage.as_ref().unwrap().mismatches, 0, "{name}");
        assert!(c.report.channels.max() <= 8, "{name}: {}", c.report);
    }
}
