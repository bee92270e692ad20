//! Cube maps from files (GL 4.6 §8.13: six faces, GL's order): loading, the errors that name the
//! file and the fault, and the committed default environment.

use std::path::{Path, PathBuf};

use prism::texture::environment::{DEFAULT_SIZE, default_environment, write_default_environment};
use prism::texture::{CubeMap, CubeMapError, Face};

/// A fresh, empty directory under the system temp dir.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("prism-cubemap-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes a `w×h` RGBA PNG filled with `value`.
fn write_png(path: &Path, w: u32, h: u32, value: u8) {
    image::RgbaImage::from_pixel(w, h, image::Rgba([value, 0, 255 - value, 255]))
        .save(path)
        .unwrap();
}

/// Six valid face files in `dir`, `px.png` ... `nz.png`, face `f` filled with `f·40`.
fn write_faces(dir: &Path, size: u32) -> [PathBuf; 6] {
    Face::ALL.map(|f| {
        let path = dir.join(format!("{}.png", f.name()));
        write_png(&path, size, size, f.index() as u8 * 40);
        path
    })
}

#[test]
fn loads_faces_in_gl_order() {
    let dir = temp_dir("ok");
    let paths = write_faces(&dir, 4);
    // Any image extension is accepted, in any case; other files are ignored.
    std::fs::rename(&paths[3], dir.join("ny.PNG")).unwrap();
    std::fs::write(dir.join("notes.txt"), "not a face").unwrap();
    let map = CubeMap::from_dir(&dir).unwrap();
    assert_eq!(map.size(), 4);
    for f in Face::ALL {
        let bytes = map.face_rgba8(f);
        assert_eq!(bytes.len(), 64);
        assert_eq!(&bytes[..4], &[f.index() as u8 * 40, 0, 255 - f.index() as u8 * 40, 255]);
        let v = map.texel(f, 3, 3).unwrap();
        assert_eq!(v.x, (f.index() * 40) as f32 / 255.0, "exact unorm: byte / 255");
    }
    assert_eq!(map.rgba8().len(), 6 * 64);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn loading_errors_name_the_file_and_the_fault() {
    let dir = temp_dir("errors");
    let paths = write_faces(&dir, 4);
    let expect = |result: Result<CubeMap, CubeMapError>, file: &str, words: &str| {
        let err = result.expect_err(words);
        let text = err.to_string();
        assert!(
            text.contains(file) && text.contains(words),
            "{text:?} lacks {file:?}/{words:?}"
        );
    };
    let mut files = paths.clone();

    files[2] = dir.join("absent.png");
    expect(CubeMap::from_files(files.clone()), "absent.png", "does not exist");

    std::fs::write(dir.join("garbage.png"), b"this is not a png").unwrap();
    files[2] = dir.join("garbage.png");
    expect(CubeMap::from_files(files.clone()), "garbage.png", "cannot decode");

    write_png(&dir.join("wide.png"), 4, 3, 0);
    files[2] = dir.join("wide.png");
    expect(CubeMap::from_files(files.clone()), "wide.png", "4x3");

    write_png(&dir.join("big.png"), 8, 8, 0);
    files[2] = dir.join("big.png");
    let err = CubeMap::from_files(files.clone()).unwrap_err();
    assert!(
        matches!(
            err,
            CubeMapError::SizeMismatch {
                size: 8,
                first_size: 4,
                ..
            }
        ),
        "{err}"
    );
    expect(Err(err), "big.png", "px.png");

    // Directories: a missing face, and a face claimed twice.
    std::fs::remove_file(&paths[5]).unwrap();
    expect(CubeMap::from_dir(&dir), "nz", "no image");
    write_png(&dir.join("nz.png"), 4, 4, 0);
    image::RgbImage::new(4, 4).save(dir.join("nz.jpg")).unwrap();
    expect(CubeMap::from_dir(&dir), "nz.jpg", "several images");
    expect(CubeMap::from_dir(dir.join("nowhere")), "nowhere", "cannot list");

    // Raw data.
    let face = vec![0u8; 16];
    let short = vec![0u8; 15];
    let ok = CubeMap::from_rgba8(2, [&face, &face, &face, &face, &face, &face]);
    assert!(ok.is_ok());
    let err = CubeMap::from_rgba8(2, [&face, &face, &face, &short, &face, &face]).unwrap_err();
    assert!(
        err.to_string().contains("ny") && err.to_string().contains("15"),
        "{err}"
    );
    let err = CubeMap::from_rgba8(0, [&[] as &[u8]; 6]).unwrap_err();
    assert!(matches!(err, CubeMapError::InvalidSize { size: 0, .. }), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

// ---------------------------------------------------------------------------------------------
// The default environment.

/// The committed `assets/env/*.png` are the generated faces, byte for byte. Set
/// `PRISM_BLESS_ENV=1` to rewrite them from the generator first (then commit them).
#[test]
fn committed_environment_matches_the_generator() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/env");
    if std::env::var_os("PRISM_BLESS_ENV").is_some() {
        std::fs::create_dir_all(&dir).unwrap();
        write_default_environment(&dir, DEFAULT_SIZE).unwrap();
    }
    let committed = CubeMap::from_dir(&dir).unwrap_or_else(|e| {
        panic!("{e} (run `PRISM_BLESS_ENV=1 cargo test -p prism --test cubemap_files committed` to write them)")
    });
    let generated = default_environment(DEFAULT_SIZE);
    assert_eq!(committed.size(), DEFAULT_SIZE);
    for face in Face::ALL {
        assert!(
            committed.face_rgba8(face) == generated.face_rgba8(face),
            "assets/env/{}.png differs from the generator",
            face.name()
        );
    }
}

/// The default environment's faces differ from each other and from their mirror images and
/// rotations, so a wrong face, flip or turn shows.
#[test]
fn default_faces_are_distinct_and_asymmetric() {
    let map = default_environment(64);
    let n = map.size() as usize;
    let face = |f: Face| {
        map.face_rgba8(f)
            .chunks_exact(4)
            .map(|p| [p[0], p[1], p[2]])
            .collect::<Vec<_>>()
    };
    let mirror = |img: &[[u8; 3]]| (0..n * n).map(|k| img[(k / n) * n + n - 1 - k % n]).collect::<Vec<_>>();
    let flip = |img: &[[u8; 3]]| (0..n * n).map(|k| img[(n - 1 - k / n) * n + k % n]).collect::<Vec<_>>();
    let turn = |img: &[[u8; 3]]| (0..n * n).map(|k| img[(k % n) * n + n - 1 - k / n]).collect::<Vec<_>>();
    let differs = |a: &[[u8; 3]], b: &[[u8; 3]]| a.iter().zip(b).filter(|(x, y)| x != y).count() > n;
    for a in Face::ALL {
        let img = face(a);
        assert!(differs(&img, &mirror(&img)) && differs(&img, &flip(&img)) && differs(&img, &turn(&img)));
        for b in Face::ALL.into_iter().filter(|&b| b != a) {
            assert!(differs(&img, &face(b)), "{a:?} vs {b:?}");
        }
    }
    // Smooth somewhere: some neighbouring texels differ by a little, not only by a lot.
    let img = face(Face::PosZ);
    let small = img
        .windows(2)
        .filter(|w| w[0] != w[1] && w[0].iter().zip(w[1]).all(|(a, b)| a.abs_diff(b) <= 3))
        .count();
    assert!(small > n, "no smooth gradient");
    // Out-of-range sizes are clamped, not refused.
    assert_eq!(default_environment(0).size(), 16);
}

/// Found by fuzzing: a decoder's message that ends in a newline (a truncated JPEG) made the
/// error two lines. Every loading error is one line.
#[test]
fn fuzz_decoder_errors_are_one_line() {
    let dir = std::env::temp_dir().join(format!("prism-one-line-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("face.png");
    std::fs::write(&path, [0xFF, 0xD8, 0xFF]).unwrap(); // the start of a JPEG, then nothing
    let e = prism::texture::CubeMap::from_files([&path, &path, &path, &path, &path, &path]).unwrap_err();
    let text = e.to_string();
    assert!(text.starts_with("cannot decode cube map face"), "{text}");
    assert!(!text.contains('\n'), "{text:?}");
    let e = prism::texture::CubeMap::from_image(&path, None, None)
        .unwrap_err()
        .to_string();
    assert!(!e.contains('\n'), "{e:?}");
}

/// Found by fuzzing: the bytes of a face a header claims to be 2^31 - 1 texels wide overflowed
/// u64 while the error was worded. They saturate.
#[test]
fn fuzz_huge_face_headers_are_refused_without_overflow() {
    use prism::texture::layout::{MAX_CUBE_MAP_BYTES, cube_map_bytes};
    assert_eq!(cube_map_bytes(u32::MAX), u64::MAX);
    assert!(cube_map_bytes(i32::MAX as u32) > MAX_CUBE_MAP_BYTES);
    let e = prism::texture::CubeMapError::FaceTooLarge {
        path: "huge.png".into(),
        width: i32::MAX as u32,
        height: 1,
    };
    assert!(e.to_string().contains("faces up to 4230"), "{e}");
}
