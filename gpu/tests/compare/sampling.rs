//! Multisampled and mipmapped scenes on Vulkan (lavapipe): coverage sample for sample, and the
//! level of detail in the driver's arithmetic.

use prism_gpu::Backend;
use prism_gpu::compare::{CompareOptions, compare_scene};
use prism_scene::Scene;
use prism_scene::render::prepare;

use super::{opted_out, renderer, scenes};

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
            // The resolve: in the driver's interpolation nearly every pixel is identical; mipmapped,
            // it is within the scene's tolerances, as single-sampled.
            if mipmaps {
                assert!(c.report.passed(), "{at}: {}", c.report);
            } else {
                assert!(c.report.identical_fraction > 0.95, "{at}: {}", c.report);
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
/// own levels of detail. Every scene with no coverage mismatch, and within its tolerance: `tir`
/// too, whose total internal reflection looks up the zero direction (`refract`'s `vec3(0)`),
/// which gallivm's lookups with derivatives read at +Z's corner, not its centre
/// (`ZeroDirection::FaceCorner`, which the `mesa-float` model takes mipmapped). At a size
/// where the environment is minified the GPU's mipmapped image is not its plain one, and is
/// nearer the CPU's mipmapped image than the CPU's plain one is.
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
        assert!(c.report.passed(), "{}: {c}", path.display());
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
