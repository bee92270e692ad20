//! Scene files: any text through the parser, the checks and `prepare`, then one small frame.
//!
//! Paths in the text are relative to `assets/scenes/`, so the seeds' meshes and environments
//! load. What the fuzzer asks for is capped before anything is built (faces of at most 64
//! texels, procedural meshes of at most 64 segments a side, 8 objects, a 32×32 frame), so that
//! every input takes milliseconds; the limits themselves have their own tests. Oracles: no
//! panic, and every error is one line.

#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use prism_fuzz::check_framebuffer;
use prism_scene::render::{self, RenderOptions};
use prism_scene::{EnvironmentSource, MeshSource, Scene};

/// Caps the scene's costs (see the module docs).
fn shrink(scene: &mut Scene) {
    scene.objects.truncate(8);
    if let EnvironmentSource::Procedural { size } = &mut scene.environment {
        *size = (*size).min(64);
    }
    for o in &mut scene.objects {
        match &mut o.mesh {
            MeshSource::UvSphere { stacks, slices, .. } => (*stacks, *slices) = ((*stacks).min(64), (*slices).min(64)),
            MeshSource::Torus { rings, sides, .. } => (*rings, *sides) = ((*rings).min(64), (*sides).min(64)),
            MeshSource::Plane { divisions, .. } => *divisions = (*divisions).min(64),
            MeshSource::Icosphere { level, .. } => *level = (*level).min(3),
            MeshSource::Cube { .. } | MeshSource::Obj(_) => {}
        }
    }
    scene.settings.threads = None;
}

fn one_line(e: &dyn std::fmt::Display) {
    let text = e.to_string();
    assert!(!text.contains('\n'), "an error of more than one line: {text:?}");
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // Devices and the kernel's files are not for reading (a FIFO or /dev/zero never ends).
    if ["/dev", "/proc", "/sys"].iter().any(|d| text.contains(d)) {
        return;
    }
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/scenes");
    let mut scene = match Scene::from_toml(text, "fuzz.toml", &base) {
        Ok(scene) => scene,
        Err(e) => return one_line(&e),
    };
    shrink(&mut scene);
    let (width, height) = (scene.width.min(32), scene.height.min(32));
    scene.width = width;
    scene.height = height;
    let prepared = match render::prepare(&scene) {
        Ok(p) => p,
        Err(e) => return one_line(&e),
    };
    match render::render_prepared(&prepared, &RenderOptions::default()) {
        Ok(frame) => {
            if let Err(e) = check_framebuffer(&frame.framebuffer) {
                panic!("{e}");
            }
        }
        Err(e) => one_line(&e),
    }
});
