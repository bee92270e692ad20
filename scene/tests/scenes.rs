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
use prism::texture::SimdLevel;
use prism::{ColorFormat, Pipeline, ShadingPath};
use prism_oracle::{Rgba8Image, Tolerance, compare, write_diff_images};
use prism_scene::Scene;
use prism_scene::render::{self, Ablation, RenderOptions};
use serde::Deserialize;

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
            let draw = |path: ShadingPath, simd: SimdLevel| {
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
            let reference = draw(ShadingPath::Reference, SimdLevel::Scalar);
            assert!(reference.3.fragments_written > 0, "{}: nothing drawn", file.display());
            for simd in SimdLevel::available() {
                let fast = draw(ShadingPath::Fast, simd);
                assert!(
                    fast == reference,
                    "{} ({format:?}, coverage {coverage}, {simd:?}): the paths differ",
                    file.display()
                );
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

/// Same image for any number of threads, and the sky is what the shaders see: a Fresnel object
/// with Eta = 1 and FresnelPower large enough refracts straight through, matching the sky.
#[test]
fn threads_do_not_change_the_image() {
    let scene = Scene::load(&Path::new(ROOT).join("assets/scenes/transparency.toml")).unwrap();
    let opts = |t| RenderOptions {
        size: Some((96, 96)),
        threads: Some(t),
        ..Default::default()
    };
    let a = render::render_scene(&scene, &opts(1)).unwrap().framebuffer.to_rgba8();
    let b = render::render_scene(&scene, &opts(3)).unwrap().framebuffer.to_rgba8();
    assert!(a == b);
}

#[test]
fn invisible_glass_shows_the_sky_behind_it() {
    let text = "size = [64, 64]\n[background]\nsky = true\n[pipeline]\nseamless = true\n\
                [[objects]]\nmesh = { kind = \"icosphere\", level = 3 }\nshader = \"fresnel\"\nper_fragment = true\n\
                eta = 1.0\nfresnel_power = 1000.0\n";
    let scene = Scene::from_toml(text, "glass.toml", Path::new(".")).unwrap();
    let with = render::render_scene(&scene, &RenderOptions::default())
        .unwrap()
        .framebuffer
        .to_rgba8();
    let mut empty = scene.clone();
    empty.objects[0].opacity = 0.0; // drawn, fully transparent: the sky alone
    let sky = render::render_scene(&empty, &RenderOptions::default())
        .unwrap()
        .framebuffer
        .to_rgba8();
    let worst = with.iter().zip(&sky).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
    assert!(worst <= 2, "Eta = 1 glass differs from the sky by {worst}/255");
}

/// Translucent objects are drawn after the opaque ones, farthest first.
#[test]
fn translucent_objects_are_sorted_back_to_front() {
    let scene = Scene::load(&Path::new(ROOT).join("assets/scenes/transparency.toml")).unwrap();
    let p = render::prepare(&scene).unwrap();
    let first_translucent = p.objects.iter().position(|o| o.translucent).unwrap();
    assert!(p.objects[..first_translucent].iter().all(|o| !o.translucent));
    let depths: Vec<f32> = p.objects[first_translucent..].iter().map(|o| o.eye_depth).collect();
    assert!(depths.windows(2).all(|w| w[0] <= w[1]), "{depths:?}");
    for o in &p.objects[first_translucent..] {
        assert!(!o.state.depth.write && o.state.depth.test);
        assert_eq!(o.state.blend, Some(prism::state::BlendState::ALPHA));
    }
}

/// The near-plane scene really cuts triangles at the near plane.
#[test]
fn near_plane_scene_clips() {
    let scene = Scene::load(&Path::new(ROOT).join("assets/scenes/near-plane.toml")).unwrap();
    let r = render::render_scene(
        &scene,
        &RenderOptions {
            size: Some((64, 64)),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(r.total.stats.triangles_clipped > 0);
}

/// An OBJ without normals gets smooth normals and a warning.
#[test]
fn obj_without_normals_warns() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    std::fs::write(dir.join("tri.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let text = "[[objects]]\nmesh = { kind = \"obj\", path = \"tri.obj\" }\n";
    let scene = Scene::from_toml(text, "x.toml", &dir).unwrap();
    let p = render::prepare(&scene).unwrap();
    assert_eq!(p.warnings.len(), 1, "{:?}", p.warnings);
    assert!(p.warnings[0].contains("no normals"));
}

/// A missing mesh file is an error naming the file, not a panic.
#[test]
fn missing_mesh_names_the_file() {
    let text = "[[objects]]\nmesh = { kind = \"obj\", path = \"nope.obj\" }\n";
    let scene = Scene::from_toml(text, "x.toml", Path::new("/nonexistent")).unwrap();
    let e = render::prepare(&scene).unwrap_err().to_string();
    assert!(e.contains("nope.obj"), "{e}");
}

/// The last written fragment's stored value is the rendered image's pixel, at a pixel on the
/// glass sphere (its centre) and one of the sky (a corner).
#[test]
fn traced_stored_value_is_the_rendered_pixel() {
    let mut p = render::prepare(&Scene::builtin()).expect("prepare");
    p.set_size(64, 64).expect("size");
    let options = RenderOptions::default();
    let image = render::render_prepared(&p, &options).expect("render").framebuffer;
    for (x, y) in [(32, 32), (1, 62)] {
        let (_, fragments) = prism_scene::trace::trace_pixel(&p, &options, (x, y)).expect("trace");
        let last = fragments.iter().rev().find_map(|f| f.written_unorm8).expect("a write");
        assert_eq!(
            last,
            prism::framebuffer::pack_unorm8(image.color_at(x, y)),
            "pixel ({x}, {y})"
        );
        // Every object is opaque, so the sky is drawn last, behind the sphere: shaded (one
        // lookup) where the background shows, failed by the depth test unshaded where not.
        let sky = fragments.last().expect("fragments");
        assert_eq!(sky.draw, "sky");
        let behind_the_glass = (x, y) == (32, 32);
        assert_eq!(sky.depth_test == "failed", behind_the_glass, "{sky:?}");
        assert_eq!(sky.lookups.len(), usize::from(!behind_the_glass), "{sky:?}");
    }
    let (_, centre) = prism_scene::trace::trace_pixel(&p, &options, (32, 32)).expect("trace");
    let glass = centre.iter().find(|f| f.draw == "glass sphere").expect("the sphere");
    // The chromatic shader: three one-channel refraction lookups and one reflection.
    assert_eq!(glass.lookups.len(), 4, "{glass:?}");
    let hit = glass.lookups[0].texel.as_ref().expect("a face");
    assert!(hit.weights.iter().all(|w| (0.0..1.0).contains(w)));
    assert!(glass.written.is_some());
}

#[test]
fn the_framebuffer_is_checked_with_its_format_before_it_is_allocated() {
    // RGBA8 at 16384² fits; RGBA32F with coverage (10 GiB) does not.
    let text = "size = [16384, 16384]\n[environment]\nsize = 16\n[[objects]]\nmesh = { kind = \"cube\" }\n";
    let scene = Scene::from_toml(text, "t.toml", Path::new(".")).unwrap();
    let prepared = render::prepare(&scene).unwrap();
    let options = RenderOptions {
        format: ColorFormat::Rgba32Float,
        coverage: true,
        ..RenderOptions::default()
    };
    match render::render_prepared(&prepared, &options) {
        Err(render::RenderError::Limit(e)) => {
            let e = e.to_string();
            assert!(
                e.starts_with("t.toml:1:8: size: the scene needs about 10.0 GiB (framebuffer 10.0 GiB"),
                "{e}"
            );
        }
        other => panic!("{:?}", other.map(|_| ())),
    }
}

#[test]
fn every_ablation_leaves_every_scene_the_same() {
    // `prism bench --ablate` times work the skips leave out; it must not change the image.
    for file in scene_files() {
        let scene = Scene::load(&file).unwrap_or_else(|e| panic!("{e}"));
        let mut prepared = render::prepare(&scene).unwrap();
        let (w, h) = golden_size(scene.width, scene.height);
        prepared.set_size(w / 2, h / 2).unwrap();
        let draw = |p: &render::PreparedScene, options: &RenderOptions| {
            let r = render::render_prepared(p, options).unwrap();
            let f = &r.framebuffer;
            (f.to_rgba8(), r.total.stats.fragments_written)
        };
        let plain = draw(&prepared, &RenderOptions::default());
        for ablation in Ablation::ALL {
            let (mut p, mut options) = (prepared.clone(), RenderOptions::default());
            ablation.apply(&mut p, &mut options);
            assert_ne!(
                (&p.objects.iter().map(|o| o.state).collect::<Vec<_>>(), options),
                (
                    &prepared.objects.iter().map(|o| o.state).collect::<Vec<_>>(),
                    RenderOptions::default()
                ),
                "{ablation:?} changed nothing"
            );
            let ablated = draw(&p, &options);
            assert!(
                ablated.0 == plain.0,
                "{}: {ablation:?} changed the image",
                file.display()
            );
            // The sky drawn first also writes the samples the objects then cover.
            if ablation == Ablation::SkyLast && prepared.sky_behind() {
                assert!(ablated.1 > plain.1, "{}: {ablation:?}", file.display());
            } else {
                assert_eq!(ablated.1, plain.1, "{}: {ablation:?}", file.display());
            }
            assert_eq!(Ablation::parse(ablation.name()), Ok(ablation));
        }
    }
    assert!(Ablation::parse("sky").unwrap_err().contains("channel-lookups"));
}

/// The sky box drawn behind opaque objects (last, `LEQUAL` on the far plane) draws the image and
/// the coverage that it draws first, single-sampled, multisampled and mipmapped, and it is
/// shaded only where the objects left the background.
#[test]
fn the_sky_behind_the_objects_draws_what_the_sky_first_draws() {
    let mut behind = 0;
    for file in scene_files() {
        let scene = Scene::load(&file).unwrap_or_else(|e| panic!("{e}"));
        let (w, h) = golden_size(scene.width, scene.height);
        for (samples, mipmaps) in [(1, false), (4, false), (1, true)] {
            let mut s = scene.clone();
            (s.settings.samples, s.settings.mipmaps) = (samples, mipmaps);
            let mut p = render::prepare(&s).unwrap();
            p.set_size(w / 2, h / 2).unwrap();
            let draw = |sky_first| {
                let options = RenderOptions {
                    coverage: true,
                    sky_first,
                    ..Default::default()
                };
                let r = render::render_prepared(&p, &options).unwrap();
                let sky = r.draws.iter().position(|d| d.name == "sky");
                let shaded = sky.map(|k| r.draws[k].report.stats.fragments_shaded);
                (r.oracle_images(), sky, shaded, r.draws.len())
            };
            let (first, last) = (draw(true), draw(false));
            let case = format!("{} ({samples} samples, mipmaps {mipmaps})", file.display());
            assert!(first.0 == last.0, "{case}: the image or coverage differs");
            if p.sky_behind() {
                behind += 1;
                assert_eq!((first.1, last.1), (Some(0), Some(last.3 - 1)), "{case}: draw order");
                assert!(last.2 < first.2, "{case}: the sky shaded under the objects");
            } else {
                assert_eq!(first.1, last.1, "{case}");
            }
        }
    }
    assert!(behind >= 3, "the sky went behind in only {behind} cases");
}

/// A scene prepared with another's environment (`prepare_like`, as the sweep prepares its
/// variants) draws exactly what it draws prepared alone, mipmapped or not, and one whose
/// environment comes from elsewhere loads its own.
#[test]
fn prepare_like_draws_what_prepare_draws() {
    let scene = Scene::load(&Path::new(ROOT).join("assets/scenes/chromatic.toml")).unwrap();
    let small = |mut s: Scene, mipmaps: bool| {
        (s.width, s.height) = (64, 48);
        s.settings.mipmaps = mipmaps;
        s
    };
    let pipeline = Pipeline::new();
    let draw = |p: &render::PreparedScene| {
        render::render_with(&pipeline, p, &RenderOptions::default())
            .unwrap()
            .framebuffer
            .to_rgba8()
    };
    let loaded = render::prepare(&small(scene.clone(), true)).unwrap();
    for mipmaps in [false, true] {
        let variant = small(scene.clone(), mipmaps);
        let like = render::prepare_like(&variant, &loaded).unwrap();
        assert_eq!(like.mip_levels.is_some(), mipmaps);
        assert!(
            draw(&like) == draw(&render::prepare(&variant).unwrap()),
            "mipmaps {mipmaps}"
        );
    }
    let mut elsewhere = small(scene.clone(), false);
    elsewhere.environment = prism_scene::EnvironmentSource::Procedural { size: 32 };
    let like = render::prepare_like(&elsewhere, &loaded).unwrap();
    assert_eq!(like.environment.size(), 32, "the other scene's environment was taken");
    assert!(draw(&like) == draw(&render::prepare(&elsewhere).unwrap()));
}
