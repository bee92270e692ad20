//! Every scene in `assets/scenes` renders and matches its golden image in `tests/golden/`.
//!
//! Goldens are rendered at a modest size (the scene's aspect, about 256×256 pixels in area) and
//! compared exactly, unless `tests/golden/tolerances.toml` states a tolerance for the scene, with
//! its reason. A missing golden fails; `PRISM_BLESS=1 cargo test --test scenes` writes the
//! missing or differing goldens (and regenerates `assets/meshes`). On a mismatch the actual image
//! and the amplified difference are written to the test's temporary folder, and the path printed.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use prism::mesh::Mesh;
use prism::texture::{SimdLevel, TexelStore};
use prism::{ColorFormat, Pipeline, ShadingPath};
use prism_oracle::{Rgba8Image, Tolerance, compare, write_diff_images};
use prism_scene::Scene;
use prism_scene::render::{self, Ablation, RenderOptions};
use serde::Deserialize;

mod behaviour;
#[path = "../common/mod.rs"]
mod common;
use common::{ROOT, scene_files};

/// This crate, where `tests/golden/` is.
const CRATE: &str = env!("CARGO_MANIFEST_DIR");

fn bless() -> bool {
    std::env::var_os("PRISM_BLESS").is_some_and(|v| v == "1")
}

/// The golden size: the scene's aspect, scaled down to about 256×256 pixels of area.
fn golden_size(w: u32, h: u32) -> (u32, u32) {
    let f = (65536.0 / (w as f64 * h as f64)).sqrt().min(1.0);
    (
        ((w as f64 * f).round() as u32).max(1),
        ((h as f64 * f).round() as u32).max(1),
    )
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GoldenTolerance {
    reason: String,
    tolerance: Tolerance,
}

fn tolerances() -> BTreeMap<String, GoldenTolerance> {
    let text = std::fs::read_to_string(Path::new(CRATE).join("tests/golden/tolerances.toml")).unwrap();
    let table: BTreeMap<String, GoldenTolerance> = toml::from_str(&text).unwrap();
    for (name, t) in &table {
        assert!(
            !t.reason.trim().is_empty(),
            "tests/golden/tolerances.toml: {name} needs a reason"
        );
    }
    table
}

fn load_png(path: &Path) -> Option<Rgba8Image> {
    let img = image::open(path).ok()?.to_rgba8();
    Some(Rgba8Image {
        width: img.width(),
        height: img.height(),
        data: img.into_raw(),
    })
}

/// Every scene, and the float framebuffer that `--float` renders, draws the same bytes on the
/// reference per-pixel path (`shade_pixel`) as on the fast path.
#[test]
fn every_scene_draws_the_same_bits_on_both_per_pixel_paths_at_every_simd_level() {
    for file in scene_files() {
        let scene = Scene::load(&file).unwrap_or_else(|e| panic!("{e}"));
        let mut prepared = render::prepare(&scene).unwrap();
        let (w, h) = golden_size(scene.width, scene.height);
        prepared.set_size(w, h).unwrap();
        // With coverage ids, and without (where the lane path stores four neighbours at once).
        let cases = [ColorFormat::Rgba8Unorm, ColorFormat::Rgba32Float].map(|f| [(f, true), (f, false)]);
        for (format, coverage) in cases.into_iter().flatten() {
            let options = RenderOptions {
                format,
                coverage,
                ..Default::default()
            };
            let draw = |path: ShadingPath, simd: SimdLevel, store: TexelStore| {
                let options = RenderOptions {
                    texel_store: Some(store),
                    ..options
                };
                let r =
                    render::render_with(&Pipeline::new().with_path(path).with_simd(simd), &prepared, &options).unwrap();
                let f = &r.framebuffer;
                let colors: Vec<u32> = (0..w * h)
                    .flat_map(|i| f.color_at(i % w, i / w).to_array())
                    .map(f32::to_bits)
                    .collect();
                let depths: Vec<u32> = (0..w * h).map(|i| f.depth_at(i % w, i / w).to_bits()).collect();
                let coverage = f.coverage_top_down().zip(f.primitives_top_down());
                (colors, depths, coverage, r.total.stats)
            };
            let reference = draw(ShadingPath::Reference, SimdLevel::Scalar, TexelStore::Floats);
            assert!(reference.3.fragments_written > 0, "{}: nothing drawn", file.display());
            for simd in SimdLevel::available() {
                // Only the AVX2 kernel reads the bytes.
                let stores: &[TexelStore] = if simd == SimdLevel::Avx2 {
                    &[TexelStore::Floats, TexelStore::Bytes]
                } else {
                    &[TexelStore::Floats]
                };
                for &store in stores {
                    let fast = draw(ShadingPath::Fast, simd, store);
                    assert!(
                        fast == reference,
                        "{} ({format:?}, coverage {coverage}, {simd:?}, {store:?}): the paths differ",
                        file.display()
                    );
                }
            }
        }
    }
}

#[test]
fn every_scene_multisamples_the_same_bits_on_both_per_pixel_paths() {
    // 4 and 8 samples: the lane path's groups against the reference steps, every sample's
    // colour, depth and coverage, and the counts.
    for file in scene_files() {
        let mut scene = Scene::load(&file).unwrap_or_else(|e| panic!("{e}"));
        for samples in [4, 8] {
            scene.settings.samples = samples;
            let mut prepared = render::prepare(&scene).unwrap();
            let (w, h) = golden_size(scene.width, scene.height);
            prepared.set_size(w / 2, h / 2).unwrap();
            let (w, h) = (w / 2, h / 2);
            for format in [ColorFormat::Rgba8Unorm, ColorFormat::Rgba32Float] {
                let options = RenderOptions {
                    format,
                    coverage: true,
                    ..Default::default()
                };
                let draw = |path: ShadingPath, simd: SimdLevel| {
                    let r = render::render_with(&Pipeline::new().with_path(path).with_simd(simd), &prepared, &options)
                        .unwrap();
                    let f = &r.framebuffer;
                    let each = |s: usize| (0..w * h).map(move |i| (i % w, i / w, s));
                    let all = (0..samples).flat_map(each);
                    let samples: Vec<([u32; 4], u32)> = all
                        .map(|(x, y, s)| {
                            let c = f.sample_color_at(x, y, s).to_array().map(f32::to_bits);
                            (c, f.sample_depth_at(x, y, s).to_bits())
                        })
                        .collect();
                    (samples, f.sample_coverage_top_down(), f.to_rgba8(), r.total.stats)
                };
                let reference = draw(ShadingPath::Reference, SimdLevel::Scalar);
                assert!(reference.3.fragments_written > 0, "{}: nothing drawn", file.display());
                for simd in SimdLevel::available() {
                    assert!(
                        draw(ShadingPath::Fast, simd) == reference,
                        "{} ({samples} samples, {format:?}, {simd:?}): the paths differ",
                        file.display()
                    );
                }
            }
        }
    }
}

#[test]
fn every_scene_matches_its_golden() {
    let tolerances = tolerances();
    let mut failures = Vec::new();
    let files = scene_files();
    assert!(files.len() >= 7, "assets/scenes has {} scenes", files.len());
    for file in &files {
        let stem = file.file_stem().unwrap().to_string_lossy().into_owned();
        let scene = Scene::load(file).unwrap_or_else(|e| panic!("{e}"));
        let size = golden_size(scene.width, scene.height);
        let r = render::render_scene(
            &scene,
            &RenderOptions {
                size: Some(size),
                ..Default::default()
            },
        )
        .unwrap_or_else(|e| panic!("{stem}: {e}"));
        let actual = Rgba8Image {
            width: size.0,
            height: size.1,
            data: r.framebuffer.to_rgba8(),
        };
        assert!(r.total.stats.fragments_written > 0, "{stem}: nothing drawn");
        let golden_path = Path::new(CRATE).join("tests/golden").join(format!("{stem}.png"));
        let tolerance = tolerances
            .get(&stem)
            .map_or_else(Tolerance::exact, |t| t.tolerance.clone());
        let verdict = match load_png(&golden_path) {
            None => Err(format!("{stem}: no golden image {}", golden_path.display())),
            Some(golden) => match compare(&golden, &actual, &tolerance) {
                Err(e) => Err(format!("{stem}: {e}")),
                Ok(report) if report.passed() => Ok(()),
                Ok(report) => {
                    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("golden");
                    std::fs::create_dir_all(&dir).unwrap();
                    let _ = write_diff_images(&dir, &stem, &golden, &actual, None);
                    let _ = r.framebuffer.write_png(&dir.join(format!("{stem}-actual.png")));
                    Err(format!(
                        "{stem}: differs from its golden (diff images in {}):\n{report}",
                        dir.display()
                    ))
                }
            },
        };
        if let Err(message) = verdict {
            if bless() {
                r.framebuffer.write_png(&golden_path).unwrap();
                eprintln!("blessed {}", golden_path.display());
            } else {
                failures.push(message);
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{}\n(set PRISM_BLESS=1 to write the goldens)",
        failures.join("\n")
    );
}

/// The benchmarks' scenes (`benches/*.toml`, which `scripts/against.sh` times) load.
#[test]
fn every_bench_scene_loads() {
    let mut count = 0;
    for entry in std::fs::read_dir(Path::new(ROOT).join("benches")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
            count += 1;
        }
    }
    assert!(count >= 4, "{count} bench scenes");
}

#[test]
fn golden_tolerances_name_existing_scenes() {
    let names: Vec<String> = scene_files()
        .iter()
        .map(|f| f.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    for name in tolerances().keys() {
        assert!(
            names.contains(name),
            "tests/golden/tolerances.toml names no scene {name}"
        );
    }
}

/// The committed meshes are exactly what prism's own generators write.
#[test]
fn meshes_are_generated_by_prism() {
    let meshes = [("torus.obj", Mesh::torus(1.0, 0.35, 32, 16))];
    for (name, mesh) in meshes {
        let path = Path::new(ROOT).join("assets/meshes").join(name);
        let text = mesh.to_obj();
        if bless() {
            std::fs::write(&path, &text).unwrap();
        }
        assert_eq!(
            std::fs::read_to_string(&path).ok().as_deref(),
            Some(text.as_str()),
            "{} is stale (PRISM_BLESS=1 rewrites it)",
            path.display()
        );
        let (loaded, computed) = Mesh::load_obj(&path).unwrap();
        assert!(!computed);
        assert_eq!(loaded.triangle_count(), mesh.triangle_count());
    }
}

/// The built-in default scene is `assets/scenes/chromatic.toml`, byte for byte.
#[test]
fn builtin_scene_is_the_chromatic_asset() {
    let file = std::fs::read_to_string(Path::new(ROOT).join("assets/scenes/chromatic.toml")).unwrap();
    assert_eq!(prism_scene::DEFAULT_SCENE, file);
}
