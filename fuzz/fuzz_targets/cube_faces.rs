//! Cube-map images: any bytes as a face file (six times the same face) or as one environment
//! image (a cross or a panorama), through the loaders in `prism::texture`.
//!
//! The first byte picks the loader, the file's extension and the layout; the rest is the file.
//! Oracles: no panic, errors of one line, and a loaded cube map whose faces have the size it
//! reports and whose every sampled value is finite and in [0, 1].

#![no_main]

use std::path::PathBuf;

use glam::Vec3;
use libfuzzer_sys::fuzz_target;
use prism::texture::{CubeMap, CubeSampler, Face, Filter, Layout};
use prism_fuzz::Bytes;
use prism_shaders::glsl::SamplerCube;

/// A file of this process's own, rewritten for each input.
fn scratch_file(extension: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("prism-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir.join(format!("face.{extension}"))
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes::new(data);
    let (choice, size) = (b.u8(), b.u8());
    let extension = ["png", "jpg", "hdr", "exr"][usize::from(choice & 3)];
    let path = scratch_file(extension);
    std::fs::write(&path, b.rest()).expect("writing the scratch file");
    let result = match (choice >> 2) % 4 {
        0 => CubeMap::from_files([&path, &path, &path, &path, &path, &path]),
        1 => CubeMap::from_image(&path, None, None),
        2 => {
            let layout = Layout::ALL[usize::from(size % 3)];
            CubeMap::from_image(&path, Some(layout), None)
        }
        _ => CubeMap::from_image(&path, Some(Layout::Equirect), Some(u32::from(size % 64))),
    };
    let cube = match result {
        Ok(cube) => cube,
        Err(e) => {
            let text = e.to_string();
            assert!(!text.contains('\n'), "an error of more than one line: {text:?}");
            return;
        }
    };
    let n = cube.size() as usize;
    assert!(n >= 1);
    for face in Face::ALL {
        assert_eq!(cube.face_rgba8(face).len(), n * n * 4);
    }
    let env = CubeSampler::new(&cube, Filter::Linear, true);
    for dir in [
        Vec3::X,
        Vec3::NEG_Y,
        Vec3::new(1.0, 1.0, 1.0),
        Vec3::new(-0.3, 0.9, -0.2),
    ] {
        let v = env.texture(dir);
        assert!(
            v.is_finite() && v.min_element() >= 0.0 && v.max_element() <= 1.0,
            "{dir}: {v}"
        );
    }
});
