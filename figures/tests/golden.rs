//! Every figure matches its golden image in `tests/golden/`, pixel for pixel.
//!
//! The figures are drawn for fixed options (the lecture's defaults, plus the variants listed in
//! [`cases`]) and compared exactly on their decoded RGB pixels. A missing golden fails;
//! `PRISM_BLESS=1 cargo test -p prism-figures --test golden` writes the missing or differing
//! goldens. On a mismatch the actual image is written to the test's temporary folder
//! (`NAME-actual.png`) and its path printed.

use std::path::{Path, PathBuf};

use prism_figures::{Diagram, Options, PipelineCounts, draw};
use prism_shaders::materials::{AIR, CROWN_GLASS, Material};

/// This crate, where `tests/golden/` is.
const CRATE: &str = env!("CARGO_MANIFEST_DIR");

fn bless() -> bool {
    std::env::var_os("PRISM_BLESS").is_some_and(|v| v == "1")
}

/// Fixed counts for the pipeline figure (one frame of the chromatic scene at 256×256).
fn counts() -> PipelineCounts {
    PipelineCounts {
        scene: "chromatic".into(),
        size: (256, 256),
        draws: 2,
        vertices_shaded: 2_885,
        triangles_in: 5_761,
        indices_ignored: 0,
        triangles_nonfinite: 0,
        triangles_outside: 0,
        triangles_clipped: 1,
        clip_pieces: 2,
        triangles_zero_area: 3,
        triangles_culled: 2_880,
        triangles_no_pixels: 11,
        triangles_rasterized: 2_868,
        fragments_covered: 91_234,
        fragments_depth_failed: 0,
        fragments_shaded: 91_234,
        fragments_discarded: 0,
        fragments_written: 91_234,
    }
}

/// The golden cases: file stem, figure, options.
fn cases() -> Vec<(&'static str, Diagram, Options)> {
    let lecture = Options::default();
    let material = |m: &str| Material::by_name(m).unwrap();
    vec![
        ("snell", Diagram::Snell, lecture.clone()),
        (
            "snell-tir",
            Diagram::Snell,
            Options {
                from: CROWN_GLASS,
                to: AIR,
                angle_deg: 60.0,
                ..lecture.clone()
            },
        ),
        ("refraction-vector", Diagram::RefractionVector, lecture.clone()),
        ("fresnel", Diagram::Fresnel, lecture.clone()),
        (
            "fresnel-water",
            Diagram::Fresnel,
            Options {
                material: Some(material("water")),
                ..lecture.clone()
            },
        ),
        ("critical", Diagram::Critical, lecture.clone()),
        ("cube-faces", Diagram::CubeFaces, lecture.clone()),
        (
            "pipeline",
            Diagram::Pipeline,
            Options {
                counts: counts(),
                ..lecture
            },
        ),
    ]
}

/// A PNG's size and RGB pixels.
fn load_rgb(path: &Path) -> Option<(u32, u32, Vec<u8>)> {
    let file = std::fs::File::open(path).ok()?;
    let mut reader = png::Decoder::new(std::io::BufReader::new(file)).read_info().ok()?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).ok()?;
    if info.color_type != png::ColorType::Rgb || info.bit_depth != png::BitDepth::Eight {
        return None;
    }
    buf.truncate(info.buffer_size());
    Some((info.width, info.height, buf))
}

#[test]
fn every_figure_matches_its_golden() {
    let mut failures = Vec::new();
    let cases = cases();
    for d in Diagram::ALL {
        assert!(cases.iter().any(|(_, c, _)| *c == d), "no golden case for {d}");
    }
    for (stem, diagram, options) in cases {
        let figure = draw(diagram, &options);
        let c = &figure.canvas;
        let actual = (c.width(), c.height(), c.rgb());
        let golden_path = Path::new(CRATE).join("tests/golden").join(format!("{stem}.png"));
        let verdict = match load_rgb(&golden_path) {
            None => Err(format!("{stem}: no golden image {}", golden_path.display())),
            Some(golden) if golden == actual => Ok(()),
            Some((w, h, pixels)) => {
                let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("figures");
                std::fs::create_dir_all(&dir).unwrap();
                let out = dir.join(format!("{stem}-actual.png"));
                std::fs::write(&out, c.png().unwrap()).unwrap();
                let differing = if (w, h) == (actual.0, actual.1) {
                    pixels.chunks(3).zip(actual.2.chunks(3)).filter(|(a, b)| a != b).count()
                } else {
                    (w * h) as usize
                };
                Err(format!(
                    "{stem}: differs from its golden ({w}x{h} against {}x{}, {differing} pixels differ); actual image {}",
                    actual.0,
                    actual.1,
                    out.display()
                ))
            }
        };
        if let Err(message) = verdict {
            if bless() {
                std::fs::write(&golden_path, c.png().unwrap()).unwrap();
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
