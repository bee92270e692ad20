//! `prism truth` run as a user runs it: PNG and EXR written, the convergence printed, prism's
//! render compared with it, and the refusals (an OBJ object, an absurd `--spp`) each one line,
//! exit status non-zero, no file written.

mod common;

use common::{run_in, scene, temp_dir};

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn truth_writes_png_and_exr_and_prints_its_convergence() {
    let dir = temp_dir("writes");
    let o = run_in(
        &dir,
        &[
            "truth",
            &scene("chromatic"),
            "--size",
            "48x32",
            "--converge",
            "-o",
            "t.png",
            "--float",
            "t.exr",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(
        out.contains("8x8 against 16x16") && out.contains("away from silhouettes"),
        "{out}"
    );
    assert!(out.contains("PSNR") && out.contains("1536 pixels"), "{out}");
    let png = image::open(dir.join("t.png")).unwrap();
    assert_eq!((png.width(), png.height()), (48, 32));
    let exr = image::open(dir.join("t.exr")).unwrap().into_rgba32f();
    assert_eq!(exr.dimensions(), (48, 32));
    // The PNG is the EXR's values in GL's unorm rounding.
    let (p, e) = (png.to_rgba8().get_pixel(20, 10).0, exr.get_pixel(20, 10).0);
    for k in 0..4 {
        assert_eq!(p[k], (e[k].clamp(0.0, 1.0) * 255.0).round() as u8, "{p:?} {e:?}");
    }
    // No temporary file is left beside them.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn against_compares_prisms_render_with_the_reference() {
    let dir = temp_dir("against");
    let r = run_in(&dir, &["render", &scene("tir"), "--size", "40x40", "-o", "prism.png"]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    let o = run_in(
        &dir,
        &[
            "truth",
            &scene("tir"),
            "--size",
            "40x40",
            "--spp",
            "1",
            "--against",
            "prism.png",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(
        out.contains("prism.png against the reference") && out.contains("FLIP mean"),
        "{out}"
    );
    assert!(dir.join("truth.png").is_file());
}

#[test]
fn an_obj_scene_is_refused_in_one_line_and_nothing_is_written() {
    let dir = temp_dir("obj");
    let o = run_in(&dir, &["truth", &scene("fresnel"), "-o", "t.png", "--float", "t.exr"]);
    assert!(!o.status.success());
    let err = text(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("fresnel.toml:")
            && err.contains("truth needs analytic objects: object 'glass torus' is an OBJ mesh"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
}

#[test]
fn absurd_samples_and_sizes_are_refused_before_rendering() {
    let dir = temp_dir("limits");
    for (args, needle) in [
        (&["truth", "--spp", "65"][..], "65"),
        (&["truth", "--spp", "0"][..], "--spp"),
        (&["truth", "--size", "8192x8192"][..], "at most 16777216 pixels"),
        (&["truth", "--size", "4096x4096", "--spp", "64"][..], "samples; at most"),
        (&["truth", "--converge", "--spp", "4"][..], "--spp"),
    ] {
        let o = run_in(&dir, args);
        let err = text(&o.stderr);
        assert!(!o.status.success() && err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
}

#[test]
fn help_lists_the_options() {
    let dir = temp_dir("help");
    let o = run_in(&dir, &["truth", "--help"]);
    assert!(o.status.success());
    let out = text(&o.stdout);
    for flag in [
        "--spp",
        "--converge",
        "--against",
        "--float",
        "--output",
        "--size",
        "--eye",
    ] {
        assert!(out.contains(flag), "truth --help lacks {flag}");
    }
}
