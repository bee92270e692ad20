//! Environments from one image (`prism::texture::layout`): crosses cut into exactly the faces they
//! were composed from, panoramas resampled within a stated bound of an analytic function and
//! against a committed golden, the orientation of every face, and the loading errors.
//!
//! The crosses and panoramas are made here, from this file's own layout tables (written from the
//! picture in the module docs) and its own f64 copy of GL's face table (GL 4.6 §8.13).
//!
//! The golden `tests/data/environment/equirect-16.png` holds the six 16×16 faces resampled from
//! [`golden_panorama`], side by side in GL order (+X −X +Y −Y +Z −Z). A missing or different
//! golden fails; `PRISM_BLESS=1 cargo test -p prism --test environment` rewrites it (then look at
//! it and commit it). The loading errors: [`errors`].

mod errors;

use std::path::{Path, PathBuf};

use glam::{DVec3, Vec3};
use image::{Rgb, Rgba, Rgba32FImage, RgbaImage};
use prism::texture::layout::equirect_face_size;
use prism::texture::{CubeMap, CubeSampler, Face, Filter, Layout};
use prism_shaders::SamplerCube;

// ---------------------------------------------------------------------------------------------
// Test data.

/// A fresh folder for this test's files.
fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("environment").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Texel `(i, j)` of `face` in the synthetic environment: the face in blue and alpha, its column
/// in red, its row in green, so every texel of the map is different and a wrong face, a flip or
/// a turn shows in the first texel compared.
fn synthetic_texel(face: Face, i: u32, j: u32) -> [u8; 4] {
    let f = face.index() as u8;
    [i as u8 * 8, 10 + j as u8 * 7, 30 + f * 40, 255 - f * 10]
}

/// The synthetic faces of `size` (at most 32), RGBA8, rows top first.
fn synthetic_faces(size: u32) -> Vec<Vec<u8>> {
    let face = |f| {
        (0..size * size)
            .flat_map(|k| synthetic_texel(f, k % size, k / size))
            .collect()
    };
    Face::ALL.into_iter().map(face).collect()
}

/// The cells of the crosses as drawn in the module docs: a face name, `*` when turned 180°.
const CROSS_HORIZONTAL: [&str; 3] = [".  py .  .", "nx pz px nz", ".  ny .  ."];
const CROSS_VERTICAL: [&str; 4] = [".  py .", "nx pz px", ".  ny .", ".  nz* ."];

/// `(face, column, row, turned)` for each named cell of a drawing.
fn cells(drawing: &[&str]) -> Vec<(Face, u32, u32, bool)> {
    let mut out = Vec::new();
    for (row, line) in drawing.iter().enumerate() {
        for (column, cell) in line.split_whitespace().enumerate() {
            let name = cell.trim_end_matches('*');
            if let Some(face) = Face::ALL.into_iter().find(|f| f.name() == name) {
                out.push((face, column as u32, row as u32, cell.ends_with('*')));
            }
        }
    }
    out
}

/// The drawing of a cross layout.
fn drawing(layout: Layout) -> &'static [&'static str] {
    match layout {
        Layout::CrossHorizontal => &CROSS_HORIZONTAL,
        _ => &CROSS_VERTICAL,
    }
}

/// Where texel `(i, j)` of `face` lies in the cross image, for faces of `n`.
fn cross_position(layout: Layout, face: Face, i: u32, j: u32, n: u32) -> (u32, u32) {
    let (_, column, row, turned) = cells(drawing(layout)).into_iter().find(|c| c.0 == face).unwrap();
    let (i, j) = if turned { (n - 1 - i, n - 1 - j) } else { (i, j) };
    (column * n + i, row * n + j)
}

/// The synthetic faces composed into a cross; empty cells are magenta.
fn compose_cross(layout: Layout, n: u32) -> RgbaImage {
    let d = drawing(layout);
    let (columns, rows) = (d[0].split_whitespace().count() as u32, d.len() as u32);
    let mut image = RgbaImage::from_pixel(columns * n, rows * n, Rgba([255, 0, 255, 255]));
    for face in Face::ALL {
        for j in 0..n {
            for i in 0..n {
                let (x, y) = cross_position(layout, face, i, j, n);
                image.put_pixel(x, y, Rgba(synthetic_texel(face, i, j)));
            }
        }
    }
    image
}

/// GL 4.6 §8.13's table inverted, in f64: the direction through `(sc, tc)` in `[-1, 1]` of `face`.
fn reference_direction(face: Face, sc: f64, tc: f64) -> DVec3 {
    match face {
        Face::PosX => DVec3::new(1.0, -tc, -sc),
        Face::NegX => DVec3::new(-1.0, -tc, sc),
        Face::PosY => DVec3::new(sc, 1.0, tc),
        Face::NegY => DVec3::new(sc, -1.0, -tc),
        Face::PosZ => DVec3::new(sc, -tc, 1.0),
        Face::NegZ => DVec3::new(-sc, -tc, -1.0),
    }
}

/// The unit direction of panorama coordinates `(u, v)`, as the module docs define them:
/// longitude `φ = 2π(u − ½)` from +Z towards +X, latitude `θ = π(½ − v)` towards +Y.
fn panorama_direction(u: f64, v: f64) -> DVec3 {
    use std::f64::consts::PI;
    let (phi, theta) = (2.0 * PI * (u - 0.5), PI * (0.5 - v));
    DVec3::new(phi.sin() * theta.cos(), theta.sin(), phi.cos() * theta.cos())
}

/// The analytic environment: per channel `½ + ½·sin(K·d_c + phase)`, alpha 1.
const K: f64 = 8.0;
fn analytic(d: DVec3) -> [f64; 4] {
    let d = d.normalize();
    let wave = |x: f64, phase: f64| 0.5 + 0.5 * (K * x + phase).sin();
    [wave(d.x, 1.0), wave(d.y, 2.0), wave(d.z, 3.0), 1.0]
}

/// A `width × width/2` panorama of `f`, sampled at its texel centres, in `f32`.
fn panorama_of(width: u32, f: impl Fn(DVec3) -> [f64; 4]) -> Rgba32FImage {
    let height = width / 2;
    Rgba32FImage::from_fn(width, height, |x, y| {
        let (u, v) = ((x as f64 + 0.5) / width as f64, (y as f64 + 0.5) / height as f64);
        Rgba(f(panorama_direction(u, v)).map(|c| c as f32))
    })
}

/// The golden's source: a 64×32 panorama of integer ramps and an 8×4 checker (no maths
/// library, so it is the same everywhere).
fn golden_panorama() -> RgbaImage {
    RgbaImage::from_fn(64, 32, |x, y| {
        let checker = if (x / 8 + y / 4) % 2 == 0 { 220 } else { 40 };
        Rgba([x as u8 * 4, y as u8 * 8, checker, 255])
    })
}

/// The six faces of `map` side by side in GL order, RGB.
fn faces_side_by_side(map: &CubeMap) -> image::RgbImage {
    let n = map.size();
    image::RgbImage::from_fn(6 * n, n, |x, y| {
        let face = Face::from_index((x / n) as usize).unwrap();
        let p = map.texel(face, x % n, y).unwrap() * 255.0;
        Rgb([p.x, p.y, p.z].map(|c| c.round() as u8))
    })
}

// ---------------------------------------------------------------------------------------------
// Crosses.

/// Both crosses, detected from their aspect and named explicitly, give back every face exactly.
#[test]
fn crosses_give_back_their_faces_exactly() {
    let dir = temp_dir("crosses");
    for n in [1, 8, 13] {
        let faces = synthetic_faces(n);
        for layout in [Layout::CrossHorizontal, Layout::CrossVertical] {
            let path = dir.join(format!("{}-{n}.png", layout.name()));
            compose_cross(layout, n).save(&path).unwrap();
            for given in [None, Some(layout)] {
                let map = CubeMap::from_image(&path, given, None).unwrap();
                assert_eq!(map.size(), n, "{layout:?} {n}");
                for face in Face::ALL {
                    assert!(
                        map.face_rgba8(face) == faces[face.index()].as_slice(),
                        "{layout:?} n={n}: face {} differs",
                        face.name()
                    );
                }
            }
            let in_memory = CubeMap::from_cross(&compose_cross(layout, n), layout).unwrap();
            assert_eq!(
                in_memory.rgba8(),
                CubeMap::from_image(&path, None, None).unwrap().rgba8()
            );
        }
    }
}

/// The cross drawings are the unfolded cube: from each face's centre, a step towards a world axis
/// moves, in the cross image, the way the picture says (towards the neighbouring cell), and the
/// face's own axis lands on its cell's centre.
#[test]
fn cross_orientation_follows_the_unfolded_cube() {
    let n = 16;
    let (right, left, up, down) = ((1, 0), (-1, 0), (0, -1), (0, 1));
    // (face, world axis, image direction): read off the drawings, not off the face table.
    let side = |face, r: Vec3, l: Vec3| {
        [
            (face, r, right),
            (face, l, left),
            (face, Vec3::Y, up),
            (face, -Vec3::Y, down),
        ]
    };
    let mut horizontal: Vec<(Face, Vec3, (i32, i32))> = Vec::new();
    horizontal.extend(side(Face::PosZ, Vec3::X, -Vec3::X));
    horizontal.extend(side(Face::PosX, -Vec3::Z, Vec3::Z));
    horizontal.extend(side(Face::NegZ, -Vec3::X, Vec3::X));
    horizontal.extend(side(Face::NegX, Vec3::Z, -Vec3::Z));
    let top_bottom = [
        (Face::PosY, Vec3::Z, down),
        (Face::PosY, -Vec3::Z, up),
        (Face::PosY, Vec3::X, right),
        (Face::NegY, Vec3::Z, up),
        (Face::NegY, -Vec3::Z, down),
        (Face::NegY, Vec3::X, right),
    ];
    horizontal.extend(top_bottom);
    // The vertical cross: the same, but -Z hangs below -Y (its top edge is y = -1, +X on the right).
    let mut vertical: Vec<_> = horizontal.iter().copied().filter(|c| c.0 != Face::NegZ).collect();
    vertical.extend([
        (Face::NegZ, -Vec3::Y, up),
        (Face::NegZ, Vec3::Y, down),
        (Face::NegZ, Vec3::X, right),
        (Face::NegZ, -Vec3::X, left),
    ]);

    for (layout, cases) in [(Layout::CrossHorizontal, horizontal), (Layout::CrossVertical, vertical)] {
        let cross = compose_cross(layout, n);
        let map = CubeMap::from_cross(&cross, layout).unwrap();
        let sampler = CubeSampler::new(&map, Filter::Nearest, false);
        // Where in the cross image the texel a direction samples came from (texels are unique).
        let locate = |d: Vec3| {
            let v = sampler.texture(d) * 255.0;
            let texel = [v.x, v.y, v.z, v.w].map(|c| c.round() as u8);
            let found = cross.enumerate_pixels().find(|(_, _, p)| p.0 == texel);
            found.map(|(x, y, _)| (x as i32, y as i32)).unwrap()
        };
        for face in Face::ALL {
            let axis = reference_direction(face, 0.0, 0.0).as_vec3();
            let (_, column, row, _) = cells(drawing(layout)).into_iter().find(|c| c.0 == face).unwrap();
            let (x, y) = locate(axis);
            let centre = ((column * n + n / 2) as i32, (row * n + n / 2) as i32);
            assert!(
                (x - centre.0).abs() <= 1 && (y - centre.1).abs() <= 1,
                "{layout:?}: {face:?}'s axis samples ({x}, {y}), not its cell's centre {centre:?}"
            );
        }
        for (face, towards, (dx, dy)) in cases {
            let axis = reference_direction(face, 0.0, 0.0).as_vec3();
            let (x0, y0) = locate(axis);
            let (x1, y1) = locate(axis + 0.5 * towards);
            let moved = ((x1 - x0).signum(), (y1 - y0).signum());
            assert_eq!(moved, (dx, dy), "{layout:?}: from {face:?} towards {towards}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Equirectangular panoramas.

/// Every face texel is the analytic function at its centre's direction (GL's face table), within
/// `0.5/255` (rounding to 8 bits) + `h²(K² + K)/8` (bilinear filtering of the panorama, `h = 2π/W`
/// its texel pitch; each channel's second derivatives in longitude and latitude are at most
/// `(K² + K)/2`) + `1e-5` (f32 storage). No face texel centre is within half a panorama row of a
/// pole, where the rows are clamped. The panorama travels as an OpenEXR file (f32, exact).
#[test]
fn equirect_matches_the_analytic_environment() {
    let (width, size) = (1024, 64);
    let path = temp_dir("analytic").join("analytic.exr");
    panorama_of(width, analytic).save(&path).unwrap();
    let map = CubeMap::from_image(&path, None, Some(size)).unwrap();
    assert_eq!(map.size(), size);

    let h = std::f64::consts::TAU / width as f64;
    let bound = 0.5 / 255.0 + h * h * (K * K + K) / 8.0 + 1e-5;
    let mut worst: f64 = 0.0;
    for face in Face::ALL {
        for j in 0..size {
            for i in 0..size {
                let sc = 2.0 * (i as f64 + 0.5) / size as f64 - 1.0;
                let tc = 2.0 * (j as f64 + 0.5) / size as f64 - 1.0;
                let expect = analytic(reference_direction(face, sc, tc));
                let got = map.face_rgba8(face)[((j * size + i) * 4) as usize..][..4].to_vec();
                for c in 0..4 {
                    let err = (got[c] as f64 / 255.0 - expect[c]).abs();
                    worst = worst.max(err);
                    assert!(
                        err <= bound,
                        "{face:?} ({i}, {j}) channel {c}: {} vs {:.3}, bound {:.3}/255",
                        got[c],
                        expect[c] * 255.0,
                        bound * 255.0
                    );
                }
            }
        }
    }
    assert!(worst > 0.0, "an 8-bit map cannot hold the function exactly");
}

/// Each axis lands where the docs say on the panorama: +Z at the centre column, +X at `u = ¾`, −X
/// at `u = ¼`, −Z at the left and right edges, +Y on the top row, −Y on the bottom row.
#[test]
fn equirect_axes_land_where_the_docs_say() {
    let colour = |u: f64, v: f64| -> [u8; 4] {
        match () {
            _ if v < 0.2 => [255, 255, 255, 255],                    // +Y
            _ if v > 0.8 => [0, 0, 0, 255],                          // -Y
            _ if !(0.125..0.875).contains(&u) => [255, 255, 0, 255], // -Z
            _ if u < 0.375 => [0, 255, 255, 255],                    // -X
            _ if u < 0.625 => [0, 0, 255, 255],                      // +Z
            _ => [255, 0, 0, 255],                                   // +X
        }
    };
    let panorama = RgbaImage::from_fn(64, 32, |x, y| {
        Rgba(colour((x as f64 + 0.5) / 64.0, (y as f64 + 0.5) / 32.0))
    });
    let expect = [
        (Face::PosX, [255, 0, 0, 255]),
        (Face::NegX, [0, 255, 255, 255]),
        (Face::PosY, [255, 255, 255, 255]),
        (Face::NegY, [0, 0, 0, 255]),
        (Face::PosZ, [0, 0, 255, 255]),
        (Face::NegZ, [255, 255, 0, 255]),
    ];
    let map = CubeMap::from_equirect(&image::DynamicImage::ImageRgba8(panorama).into_rgba32f(), 8).unwrap();
    let sampler = CubeSampler::new(&map, Filter::Nearest, true);
    for (face, rgba) in expect {
        let axis = reference_direction(face, 0.0, 0.0).as_vec3();
        let got = (sampler.texture(axis) * 255.0).to_array().map(|c| c.round() as u8);
        assert_eq!(got, rgba, "{face:?}");
    }
}

/// The committed golden: faces resampled from [`golden_panorama`] at the default size (64/4 =
/// 16), compared byte for byte. `PRISM_BLESS=1` rewrites it.
#[test]
fn equirect_golden() {
    let dir = temp_dir("golden");
    let source = dir.join("panorama.png");
    golden_panorama().save(&source).unwrap();
    let map = CubeMap::from_image(&source, None, None).unwrap();
    assert_eq!(map.size(), 16);
    let actual = faces_side_by_side(&map);

    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/environment/equirect-16.png");
    if std::env::var_os("PRISM_BLESS").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(golden.parent().unwrap()).unwrap();
        actual.save(&golden).unwrap();
    }
    let expected = image::open(&golden)
        .unwrap_or_else(|e| panic!("{}: {e} (PRISM_BLESS=1 writes it)", golden.display()))
        .into_rgb8();
    if expected != actual {
        let out = dir.join("equirect-16-actual.png");
        actual.save(&out).unwrap();
        panic!(
            "{} differs from the resampled faces, written to {} (PRISM_BLESS=1 rewrites the golden)",
            golden.display(),
            out.display()
        );
    }
}

/// A Radiance `.hdr` panorama: values above 1 clamp to 255, others round to 8 bits.
#[test]
fn hdr_panorama_is_clamped_to_unorm() {
    let (w, h) = (32u32, 16u32);
    // Left half (u < ½: -X, the left of -Z) 4.0, right half (+X, the right of -Z) 0.25; both exact in RGBE.
    let pixels: Vec<Rgb<f32>> = (0..w * h)
        .map(|k| {
            if k % w < w / 2 {
                Rgb([4.0, 0.25, 0.0])
            } else {
                Rgb([0.25, 4.0, 0.0])
            }
        })
        .collect();
    let path = temp_dir("hdr").join("sky.hdr");
    let file = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    image::codecs::hdr::HdrEncoder::new(file)
        .encode(&pixels, w as usize, h as usize)
        .unwrap();
    let map = CubeMap::from_image(&path, None, Some(4)).unwrap();
    let centre = |face: Face| map.face_rgba8(face)[(4 + 1) * 4 + 4..][..4].to_vec();
    assert_eq!(centre(Face::NegX), [255, 64, 0, 255]);
    assert_eq!(centre(Face::PosX), [64, 255, 0, 255]);
}

#[test]
fn default_face_size_follows_the_width() {
    assert_eq!(equirect_face_size(64), 16);
    assert_eq!(equirect_face_size(4096), 1024);
    assert_eq!(equirect_face_size(16384), 2048);
}
