//! `prism render --view NAME`: every debug view, coloured with its key, against its golden image
//! in `tests/golden/views/`, compared exactly on the decoded pixels. A missing golden fails;
//! `PRISM_BLESS=1 cargo test -p prism-cli --test views` writes the missing or differing ones. On
//! a mismatch the actual image is left in the test's temporary folder and its path printed.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{BIN, ROOT};

/// This crate, where `tests/golden/` is.
const CRATE: &str = env!("CARGO_MANIFEST_DIR");

/// Each view, the scene that shows it best, and any overrides.
const CASES: [(&str, &str, &[&str]); 17] = [
    ("depth", "chromatic", &[]),
    ("normals", "chromatic", &[]),
    ("facing", "transparency", &["--cull", "none"]),
    ("triangles", "chromatic", &[]),
    ("overdraw", "transparency", &[]),
    ("tiles", "materials", &["--size", "300x260"]),
    ("faces", "tir", &[]),
    ("faces-refract", "tir", &[]),
    ("faces-refract-r", "chromatic", &[]),
    ("faces-refract-g", "chromatic", &[]),
    ("faces-refract-b", "chromatic", &[]),
    ("faces-reflect", "fresnel", &[]),
    ("ratio", "fresnel", &[]),
    ("weights", "fresnel", &[]),
    ("tir", "tir", &[]),
    ("clipped", "near-plane", &[]),
    ("vertex-error", "phong-refract", &[]),
];

fn bless() -> bool {
    std::env::var_os("PRISM_BLESS").is_some_and(|v| v == "1")
}

/// A PNG's size and its pixels as RGB.
fn load_rgb(path: &Path) -> Option<(u32, u32, Vec<u8>)> {
    let img = image::open(path).ok()?.to_rgb8();
    Some((img.width(), img.height(), img.into_raw()))
}

#[test]
fn every_view_matches_its_golden() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("views");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut failures = Vec::new();
    for (view, scene, extra) in CASES {
        let out = dir.join(format!("{view}-actual.png"));
        let scene_path = format!("{ROOT}/assets/scenes/{scene}.toml");
        let mut args = vec!["render", &scene_path, "--view", view, "-o", out.to_str().unwrap()];
        if !extra.contains(&"--size") {
            args.extend(["--size", "128x128"]);
        }
        args.extend_from_slice(extra);
        let o = Command::new(BIN).args(&args).output().unwrap();
        assert!(o.status.success(), "{view}: {}", String::from_utf8_lossy(&o.stderr));
        let actual = load_rgb(&out).unwrap_or_else(|| panic!("{view}: no PNG written"));
        let golden_path = Path::new(CRATE).join("tests/golden/views").join(format!("{view}.png"));
        let verdict = match load_rgb(&golden_path) {
            None => Err(format!("{view}: no golden image {}", golden_path.display())),
            Some(golden) if golden == actual => Ok(()),
            Some(_) => Err(format!(
                "{view}: differs from its golden; actual image {}",
                out.display()
            )),
        };
        if let Err(message) = verdict {
            if bless() {
                std::fs::copy(&out, &golden_path).unwrap();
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
fn views_refuse_bad_names_and_other_outputs() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("views-errors");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (args, needle) in [
        (
            &["render", "--view", "zbuffer"][..],
            "unknown view \"zbuffer\" (known: depth, normals",
        ),
        (&["render", "--view", "depth", "--turntable", "3"][..], "--turntable"),
        (&["render", "--view", "depth", "--float", "x.exr"][..], "--float"),
        (
            &["render", "--view", "depth", "--size", "16384x16384", "-o", "x.png"][..],
            "the memory budget is 8.0 GiB",
        ),
    ] {
        let o = Command::new(BIN).args(args).current_dir(&dir).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"));
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "an error wrote a file");
}
