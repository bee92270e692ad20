use super::*;
use crate::render;
use std::fmt::Write as _;

fn parse(text: &str) -> Result<Scene, SceneError> {
    Scene::from_toml(text, "t.toml", Path::new("."))
}

/// A scene whose files are in `dir`.
fn parse_in(text: &str, dir: &Path) -> Result<Scene, SceneError> {
    Scene::from_toml(text, "t.toml", dir)
}

const CUBE: &str = "[[objects]]\nmesh = { kind = \"cube\" }\n";

/// A folder of this test's own.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("prism-limits-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The limit error of preparing `scene`, as one line.
fn refusal(scene: &Scene) -> String {
    match render::prepare(scene) {
        Err(RenderError::Limit(e)) => e.to_string(),
        Err(e) => panic!("not a limit: {e}"),
        Ok(_) => panic!("accepted"),
    }
}

#[test]
fn objects_past_the_limit_are_refused_at_the_first_too_many() {
    let objects = |n: usize| CUBE.repeat(n);
    assert_eq!(parse(&objects(MAX_OBJECTS)).unwrap().objects.len(), MAX_OBJECTS);
    let e = parse(&objects(MAX_OBJECTS + 1)).unwrap_err().to_string();
    let line = 2 * MAX_OBJECTS + 2;
    assert!(
        e.starts_with(&format!(
            "t.toml:{line}:8: objects: 1025 objects; a scene has at most 1024"
        )),
        "{e}"
    );
}

#[test]
fn lights_past_the_limit_are_refused() {
    let lights = |n: usize| "[[lights]]\nkind = \"point\"\nposition = [0.0, 1.0, 0.0]\n".repeat(n) + CUBE;
    assert_eq!(parse(&lights(MAX_LIGHTS)).unwrap().lights.len(), MAX_LIGHTS);
    let e = parse(&lights(MAX_LIGHTS + 1)).unwrap_err().to_string();
    let line = 3 * MAX_LIGHTS + 2;
    assert!(
        e.starts_with(&format!("t.toml:{line}:8: lights: 65 lights; a scene has at most 64")),
        "{e}"
    );
}

#[test]
fn threads_past_the_limit_are_refused() {
    assert_eq!(
        parse(&format!("[pipeline]\nthreads = 1024\n{CUBE}"))
            .unwrap()
            .settings
            .threads,
        Some(1024)
    );
    let e = parse(&format!("[pipeline]\nthreads = 1025\n{CUBE}"))
        .unwrap_err()
        .to_string();
    assert_eq!(e, "t.toml:2:11: pipeline.threads: 1025 threads; at most 1024");
}

#[test]
fn sizes_past_the_limit_are_refused() {
    let s = parse(&format!("size = [16384, 16384]\n{CUBE}")).unwrap();
    assert_eq!((s.width, s.height), (MAX_SIDE, MAX_SIDE));
    let e = parse(&format!("size = [16385, 1]\n{CUBE}")).unwrap_err().to_string();
    assert!(
        e.starts_with("t.toml:1:8: size: size 16385x1 is not allowed: each side must be 1 to 16384"),
        "{e}"
    );
}

#[test]
fn scene_files_past_the_limit_are_refused_before_they_are_read() {
    let padding = |n: usize| format!("{CUBE}#{}\n", "x".repeat(n));
    let at = padding(MAX_SCENE_BYTES as usize - CUBE.len() - 2);
    assert_eq!(at.len() as u64, MAX_SCENE_BYTES);
    assert!(parse(&at).is_ok());
    let e = parse(&padding(MAX_SCENE_BYTES as usize)).unwrap_err().to_string();
    assert_eq!(e, "t.toml: 1048615 bytes; a scene file has at most 1048576 (1 MiB)");
    // A huge file on disk (sparse: nothing is written) is refused from its size alone.
    let path = scratch("scene-bytes").join("huge.toml");
    std::fs::File::create(&path).unwrap().set_len(1 << 40).unwrap();
    let e = Scene::load(&path).unwrap_err().to_string();
    assert!(
        e.ends_with("1099511627776 bytes; a scene file has at most 1048576 (1 MiB)"),
        "{e}"
    );
}

#[test]
fn obj_files_past_the_limits_are_refused_before_they_are_parsed() {
    let dir = scratch("obj");
    let scene = |file: &str| {
        let text = format!("size = [16, 16]\n\n[[objects]]\nmesh = {{ kind = \"obj\", path = \"{file}\" }}\n");
        parse_in(&text, &dir).unwrap()
    };
    // Bytes: a sparse file one byte past the limit.
    std::fs::File::create(dir.join("long.obj"))
        .unwrap()
        .set_len(MAX_OBJ_BYTES + 1)
        .unwrap();
    let e = refusal(&scene("long.obj"));
    assert!(e.starts_with("t.toml:4:8: objects[0].mesh: "), "{e}");
    assert!(
        e.ends_with("long.obj: 268435457 bytes; an OBJ file has at most 268435456 (256 MiB)"),
        "{e}"
    );
    // Triangles: one polygon of 2^22 + 3 corners is 2^22 + 1 triangles.
    let mut text = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\nf");
    for _ in 0..MAX_MESH_TRIANGLES + 3 {
        text += " 1";
    }
    std::fs::write(dir.join("many.obj"), text + "\n").unwrap();
    let e = refusal(&scene("many.obj"));
    assert!(
        e.ends_with("many.obj: 4194305 triangles; a mesh has at most 4194304"),
        "{e}"
    );
    // The same limits through the loader itself.
    let e = Mesh::load_obj(&dir.join("many.obj")).unwrap_err().to_string();
    assert!(
        e.ends_with("many.obj: 4194305 triangles; a mesh has at most 4194304"),
        "{e}"
    );
}

#[test]
fn obj_counts_at_the_limits_pass() {
    let at = prism::mesh::ObjCounts {
        bytes: MAX_OBJ_BYTES,
        positions: MAX_MESH_VERTICES,
        texcoords: MAX_MESH_VERTICES,
        normals: MAX_MESH_VERTICES,
        triangles: MAX_MESH_TRIANGLES,
    };
    assert_eq!(at.check(), Ok(()));
    let past = [
        prism::mesh::ObjCounts {
            positions: MAX_MESH_VERTICES + 1,
            ..at
        },
        prism::mesh::ObjCounts {
            texcoords: MAX_MESH_VERTICES + 1,
            ..at
        },
        prism::mesh::ObjCounts {
            normals: MAX_MESH_VERTICES + 1,
            ..at
        },
        prism::mesh::ObjCounts {
            triangles: MAX_MESH_TRIANGLES + 1,
            ..at
        },
        prism::mesh::ObjCounts {
            bytes: MAX_OBJ_BYTES + 1,
            ..at
        },
    ];
    for (counts, words) in past.iter().zip([
        "positions (v)",
        "texture coordinates (vt)",
        "normals (vn)",
        "triangles",
        "bytes",
    ]) {
        let e = counts.check().unwrap_err();
        assert!(e.contains(words), "{e}");
    }
}

/// A PNG's signature and header only: the size of a face without its texels.
fn png_header(width: u32, height: u32) -> Vec<u8> {
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(width.to_be_bytes());
    ihdr.extend(height.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]);
    png.extend(13u32.to_be_bytes());
    png.extend(&ihdr);
    png.extend(crc32(&ihdr).to_be_bytes());
    // An empty IDAT: decoders read the header up to the first one.
    png.extend(0u32.to_be_bytes());
    png.extend(b"IDAT");
    png.extend(crc32(b"IDAT").to_be_bytes());
    png
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

#[test]
fn cube_faces_past_the_memory_limit_are_refused_before_they_are_decoded() {
    assert_eq!(MAX_FACE_SIZE, 4230);
    assert!(
        cube_map_bytes(MAX_FACE_SIZE) <= MAX_CUBE_MAP_BYTES && cube_map_bytes(MAX_FACE_SIZE + 1) > MAX_CUBE_MAP_BYTES
    );
    let dir = scratch("faces");
    for (name, side) in [("big", MAX_FACE_SIZE + 1), ("edge", MAX_FACE_SIZE)] {
        let sub = dir.join(name);
        std::fs::create_dir_all(&sub).unwrap();
        for face in Face::ALL {
            std::fs::write(sub.join(format!("{}.png", face.name())), png_header(side, side)).unwrap();
        }
    }
    let text = |name: &str| format!("size = [16, 16]\n\n[environment]\ndir = \"{name}\"\n{CUBE}");
    let e = refusal(&parse_in(&text("big"), &dir).unwrap());
    assert!(e.starts_with("t.toml:4:7: environment.dir: cube map face "), "{e}");
    assert!(e.ends_with("is 4231x4231: six faces of 4231 texels take 2148163320 bytes; a cube map takes at most 2147483648 (2 GiB, faces up to 4230)"), "{e}");
    // At the limit the size passes; these files have no texels, so decoding them fails.
    match render::prepare(&parse_in(&text("edge"), &dir).unwrap()) {
        Err(RenderError::Environment(e)) => assert!(e.to_string().contains("cannot decode"), "{e}"),
        other => panic!("{:?}", other.map(|_| ())),
    }
    // The loader itself refuses the face from its header.
    let e = prism::texture::CubeMap::from_dir(dir.join("big"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("faces up to 4230"), "{e}");
}

#[test]
fn the_memory_estimate_is_checked_before_anything_is_loaded() {
    // 16384² (3 GiB as RGBA8), 4096² faces (1.9 GiB), and spheres of 4.2 million triangles
    // (2.3 GiB of pipeline buffers, 0.1 GiB each): fits with 4, not with 12.
    let spheres = |n: usize| {
        let mut text = String::from("size = [16384, 16384]\n[environment]\nsize = 4096\n");
        for _ in 0..n {
            text += "[[objects]]\nmesh = { kind = \"uv-sphere\", stacks = 1024, slices = 2048 }\n";
        }
        parse(&text).unwrap()
    };
    let fits = spheres(4);
    let e = estimate(&fits).unwrap();
    let framebuffer = framebuffer_bytes(16384, 16384, ColorFormat::Rgba8Unorm, false, 1);
    assert_eq!(e.check(&fits, framebuffer), Ok(()));
    let total = e.assets() + framebuffer;
    assert!(total > 7 << 30 && total <= MEMORY_BUDGET, "{total}");
    let e = refusal(&spheres(12));
    assert!(
        e.starts_with("t.toml:5:8: objects[0].mesh: the scene needs about 8."),
        "{e}"
    );
    assert!(e.ends_with("the memory budget is 8.0 GiB"), "{e}");
}

#[test]
fn estimates_saturate_instead_of_overflowing() {
    assert_eq!(
        framebuffer_bytes(u32::MAX, u32::MAX, ColorFormat::Rgba32Float, true, 8),
        u64::MAX
    );
    let path = scratch("huge-image").join("huge.png");
    std::fs::write(&path, png_header(100_000, 100_000)).unwrap();
    let scene = parse_in(
        &format!("size = [16, 16]\n[environment]\nimage = \"huge.png\"\n{CUBE}"),
        path.parent().unwrap(),
    )
    .unwrap();
    let e = refusal(&scene);
    assert!(
        e.starts_with("t.toml:3:9: environment.image: the scene needs about"),
        "{e}"
    );
}

#[test]
fn every_refusal_is_one_line() {
    let mut text = String::new();
    for _ in 0..2000 {
        let _ = writeln!(text, "[[objects]]\nname = \"a\\nb\"\nmesh = {{ kind = \"cube\" }}");
    }
    let e = parse(&text).unwrap_err().to_string();
    assert!(!e.contains('\n'), "{e}");
}
