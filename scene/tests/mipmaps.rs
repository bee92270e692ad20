//! Scenes with mipmapped environment lookups (`[pipeline] mipmaps = true`): the same bits on
//! both per-pixel paths at every SIMD level, unchanged where no lookup is minified, changed
//! where it is, traced as drawn, and multisampled too.

use prism::texture::SimdLevel;
use prism::{ColorFormat, Pipeline, ShadingPath};
use prism_scene::Scene;
use prism_scene::render::{self, RenderOptions};

mod common;
use common::scene_files;

fn mipmapped(mut scene: Scene) -> Scene {
    scene.settings.mipmaps = true;
    scene
}

#[test]
fn every_scene_mipmapped_draws_the_same_bits_on_both_paths_at_every_simd_level() {
    for file in scene_files() {
        let scene = mipmapped(Scene::load(&file).unwrap_or_else(|e| panic!("{e}")));
        let mut prepared = render::prepare(&scene).unwrap();
        prepared.set_size(96, 80).unwrap();
        for format in [ColorFormat::Rgba8Unorm, ColorFormat::Rgba32Float] {
            let options = RenderOptions {
                format,
                coverage: true,
                ..Default::default()
            };
            let draw = |path: ShadingPath, simd: SimdLevel| {
                let pipeline = Pipeline::new().with_path(path).with_simd(simd);
                let r = render::render_with(&pipeline, &prepared, &options).unwrap();
                let f = &r.framebuffer;
                let colors: Vec<u32> = (0..96 * 80)
                    .flat_map(|i| f.color_at(i % 96, i / 96).to_array())
                    .map(f32::to_bits)
                    .collect();
                (colors, f.coverage_top_down(), r.total.stats)
            };
            let reference = draw(ShadingPath::Reference, SimdLevel::Scalar);
            assert!(reference.2.fragments_written > 0, "{}: nothing drawn", file.display());
            for simd in SimdLevel::available() {
                assert!(
                    draw(ShadingPath::Fast, simd) == reference,
                    "{} ({format:?}, {simd:?}): the paths differ",
                    file.display()
                );
            }
        }
    }
}

/// The chromatic scene's image and the one with mipmaps, at `size`².
fn both(size: u32) -> (Vec<u8>, Vec<u8>) {
    let draw = |scene: Scene| {
        let mut p = render::prepare(&scene).unwrap();
        p.set_size(size, size).unwrap();
        render::render_prepared(&p, &RenderOptions::default())
            .unwrap()
            .framebuffer
            .to_rgba8()
    };
    (draw(Scene::builtin()), draw(mipmapped(Scene::builtin())))
}

#[test]
fn mipmaps_change_minified_lookups_only() {
    // At 512² the sky is magnified (about 0.2 texels a pixel on the 256² environment): its
    // corners are the same bytes with and without mipmaps. The sphere minifies what it
    // refracts, so there the images differ.
    let (plain, mip) = both(512);
    let at = |img: &[u8], x: usize, y: usize| img[(y * 512 + x) * 4..][..4].to_vec();
    for (x, y) in [(5, 5), (506, 5), (5, 506), (506, 506), (40, 256)] {
        assert_eq!(at(&plain, x, y), at(&mip, x, y), "sky pixel {x},{y}");
    }
    let differ = plain.chunks(4).zip(mip.chunks(4)).filter(|(a, b)| a != b).count();
    assert!(differ > 1000, "only {differ} pixels changed");
    // At 48² the sky is minified as well (about 1.8 texels a pixel): it changes too.
    let (plain, mip) = both(48);
    assert_ne!(plain[..4 * 48], mip[..4 * 48], "the top row");
}

#[test]
fn a_mipmapped_pixel_is_traced_as_drawn() {
    let mut p = render::prepare(&mipmapped(Scene::builtin())).unwrap();
    p.set_size(64, 64).unwrap();
    let options = RenderOptions::default();
    let image = render::render_prepared(&p, &options).unwrap().framebuffer;
    for (x, y) in [(32, 32), (30, 37), (1, 62)] {
        let (_, fragments) = prism_scene::trace::trace_pixel(&p, &options, (x, y)).unwrap();
        let last = fragments.iter().rev().find_map(|f| f.written_unorm8).expect("a write");
        assert_eq!(
            last,
            prism::framebuffer::pack_unorm8(image.color_at(x, y)),
            "pixel ({x}, {y})"
        );
        // Every shaded fragment looks up (the sky, drawn behind the sphere, is not shaded
        // where the sphere covers the pixel).
        for f in fragments.iter().filter(|f| f.shader_output.is_some()) {
            assert!(!f.lookups.is_empty(), "{f:?}");
            for l in &f.lookups {
                let mip = l.mip.expect("a mipmapped lookup has its level of detail");
                assert!(
                    mip.levels[0] <= mip.levels[1] && (0.0..1.0).contains(&mip.weight),
                    "{l:?}"
                );
            }
        }
    }
    let (_, centre) = prism_scene::trace::trace_pixel(&p, &options, (32, 32)).unwrap();
    let glass = centre.iter().find(|f| f.draw == "glass sphere").expect("the sphere");
    assert_eq!(glass.lookups.len(), 4, "{glass:?}");
    // Through the sphere, the refracted lookups are minified at 64².
    assert!(glass.lookups.iter().any(|l| l.mip.unwrap().lambda > 0.0), "{glass:?}");
}

#[test]
fn mipmaps_with_multisampling_are_read_and_drawn() {
    let dir = std::env::temp_dir().join(format!("prism-mip-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("m.toml");
    std::fs::write(
        &file,
        "size = [16, 16]\n[pipeline]\nsamples = 4\nmipmaps = true\n[[objects]]\nmesh = { kind = \"cube\" }\n",
    )
    .unwrap();
    let scene = Scene::load(&file).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        scene.settings.mipmaps && scene.settings.samples == 4,
        "{:?}",
        scene.settings
    );
    let r = render::render_prepared(&render::prepare(&scene).unwrap(), &RenderOptions::default()).unwrap();
    assert!(r.total.stats.fragments_written > 0, "{:?}", r.total.stats);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The built-in scene at `size`², at `samples` samples, mipmapped or not, drawn on `path` at
/// `simd`: its resolved bytes.
fn drawn(size: u32, samples: usize, mipmaps: bool, (path, simd): (ShadingPath, SimdLevel)) -> Vec<u8> {
    let mut scene = Scene::builtin();
    (scene.settings.samples, scene.settings.mipmaps) = (samples, mipmaps);
    let mut p = render::prepare(&scene).unwrap();
    p.set_size(size, size).unwrap();
    let pipeline = Pipeline::new().with_path(path).with_simd(simd);
    render::render_with(&pipeline, &p, &RenderOptions::default())
        .unwrap()
        .framebuffer
        .to_rgba8()
}

/// Multisampled, the quads are still of pixels, each shaded once: the same bits on both paths
/// at every SIMD level; mipmaps change the minified lookups as they do single-sampled; and the
/// image differs from the single-sampled one only by the antialiasing of edges (a small mean).
#[test]
fn multisampled_mipmapped_draws_agree_with_the_single_sampled_ones() {
    let fast = (ShadingPath::Fast, SimdLevel::best());
    for samples in [4, 8] {
        let reference = drawn(48, samples, true, (ShadingPath::Reference, SimdLevel::Scalar));
        for simd in SimdLevel::available() {
            assert!(
                drawn(48, samples, true, (ShadingPath::Fast, simd)) == reference,
                "{samples} samples, {simd:?}: the paths differ"
            );
        }
        // At 48² the sky is minified (about 1.8 texels a pixel): its top row changes with mipmaps.
        let plain = drawn(48, samples, false, fast);
        assert_ne!(plain[..4 * 48], reference[..4 * 48], "{samples} samples: the top row");
        let single = drawn(48, 1, true, fast);
        let mean = single
            .iter()
            .zip(&reference)
            .map(|(a, b)| a.abs_diff(*b) as f64)
            .sum::<f64>()
            / single.len() as f64;
        let differ = single
            .chunks(4)
            .zip(reference.chunks(4))
            .filter(|(a, b)| a != b)
            .count();
        assert!(
            mean > 0.0 && mean < 2.0,
            "{samples} samples: mean {mean} against single-sampled"
        );
        assert!(
            differ < 48 * 48 / 2,
            "{samples} samples: {differ} pixels differ from single-sampled"
        );
    }
}
