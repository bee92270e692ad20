//! The reference on the lecture's scenes at small sizes: converged to 55 dB between 8×8 and
//! 16×16 samples a pixel; at one sample a pixel its sky is prism's sky; the pixel-centre
//! conventions agree with prism's rasterizer.

use std::path::Path;

use prism_scene::Scene;
use prism_scene::render::{RenderOptions, render_scene};
use prism_truth::TruthScene;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn load(path: &str, width: u32, height: u32) -> Scene {
    let mut scene = Scene::load(&Path::new(ROOT).join(path)).unwrap();
    scene.width = width;
    scene.height = height;
    scene
}

/// The largest difference, in 1/255 steps, of any R, G, B channel, and the number of pixels
/// whose difference exceeds `over`.
fn differences(a: &[u8], b: &[u8], over: u8) -> (u8, usize) {
    let mut max = 0;
    let mut count = 0;
    for (p, q) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        let d = (0..3).map(|k| p[k].abs_diff(q[k])).max().unwrap_or(0);
        max = max.max(d);
        count += usize::from(d > over);
    }
    (max, count)
}

#[test]
fn the_lecture_spheres_and_the_water_surface_converge_to_55_db() {
    for (path, w, h) in [
        ("assets/scenes/chromatic.toml", 64, 64),
        ("benches/fresnel-sphere.toml", 64, 64),
        ("assets/scenes/materials.toml", 256, 64),
        ("assets/scenes/tir.toml", 64, 64),
    ] {
        let truth = TruthScene::new(&load(path, w, h)).unwrap();
        let c = prism_truth::converge(&truth).unwrap();
        eprintln!("{path} {w}x{h}: all {:?}, interior {:?}", c.all, c.interior);
        assert!(c.all.psnr_db >= 55.0, "{path}: {:?}", c.all);
        assert!(c.interior.psnr_db >= c.all.psnr_db, "{path}: {:?}", c.interior);
    }
}

#[test]
fn one_sample_of_the_sky_is_prisms_sky() {
    // Only the sky: the one object is behind the camera.
    let text = "size = [96, 64]\n[camera]\neye = [0.3, 0.2, 4]\ntarget = [0, 0, 0]\nfovy = 70\n\
        [environment]\ndir = \"../assets/env\"\n[background]\nsky = true\n\
        [[objects]]\nmesh = { kind = \"cube\", half_size = 0.1 }\ntransform = { translate = [0, 0, 9] }\n";
    let scene = Scene::from_toml(text, "sky.toml", &Path::new(ROOT).join("benches")).unwrap();
    let prism = render_scene(&scene, &RenderOptions::default()).unwrap();
    let truth = TruthScene::new(&scene).unwrap().render(1).unwrap();
    let (max, count) = differences(&prism.framebuffer.to_rgba8(), &truth.to_rgba8(), 0);
    eprintln!("sky: max {max}/255, {count} of {} pixels differ", 96 * 64);
    // f32 rays and an f32 sampler against f64: at most one step of rounding.
    assert!(max <= 1, "max {max}");
}

#[test]
fn one_sample_a_pixel_matches_prisms_pixel_centres_on_the_water_surface() {
    // A flat plane, shaded per fragment: prism's mesh is the exact surface, so at the pixel
    // centres the two differ only by f32 rounding, amplified where the lookups cross texels.
    let scene = load("assets/scenes/tir.toml", 96, 96);
    let prism = render_scene(&scene, &RenderOptions::default()).unwrap();
    let truth = TruthScene::new(&scene).unwrap().render(1).unwrap();
    let (max, count) = differences(&prism.framebuffer.to_rgba8(), &truth.to_rgba8(), 2);
    eprintln!("tir: max {max}/255, {count} pixels over 2/255");
    assert!(count * 100 <= 96 * 96, "{count} pixels over 2/255 (max {max})");
}
