//! The `prism` binary, run as a user runs it: defaults, every override, bad files and bad values
//! (each with its message, exit status non-zero, no panic), atomic output.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_prism");
/// The workspace root, where `assets/` is.
const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

/// A fresh, empty folder for one test.
fn temp_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs the binary in `dir` with `args`, without a backtrace in its environment.
fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .env_remove("RUST_BACKTRACE")
        .output()
        .unwrap()
}

/// The command's stderr, as text.
fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The command's stdout, as text.
fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The command failed cleanly: non-zero status, `needle` in stderr, no panic.
fn assert_fails(o: &Output, needle: &str) {
    let err = stderr(o);
    assert!(
        !o.status.success(),
        "expected failure ({needle:?}), got success; stderr: {err}"
    );
    assert!(!err.contains("panicked") && !err.contains("backtrace"), "panic: {err}");
    assert!(err.contains(needle), "stderr lacks {needle:?}:\n{err}");
}

/// The command succeeded; otherwise its stderr and stdout are shown.
fn assert_ok(o: &Output) {
    assert!(o.status.success(), "failed: {}\n{}", stderr(o), stdout(o));
}

/// An image file's width and height.
fn png_size(path: &Path) -> (u32, u32) {
    let img = image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (img.width(), img.height())
}

/// The path of a scene in `assets/scenes/`.
fn scene(name: &str) -> String {
    format!("{ROOT}/assets/scenes/{name}.toml")
}

#[test]
fn render_with_no_arguments_draws_the_builtin_scene_anywhere() {
    let dir = temp_dir("default");
    let o = run_in(&dir, &["render"]);
    assert_ok(&o);
    assert_eq!(png_size(&dir.join("prism.png")), (512, 512));
    // The same image as rendering the asset file itself.
    let o = run_in(&dir, &["render", &scene("chromatic"), "-o", "file.png"]);
    assert_ok(&o);
    assert!(std::fs::read(dir.join("prism.png")).unwrap() == std::fs::read(dir.join("file.png")).unwrap());
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n.to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn help_exists_for_every_subcommand() {
    let dir = temp_dir("help");
    for sub in ["render", "info", "materials"] {
        let o = run_in(&dir, &[sub, "--help"]);
        assert_ok(&o);
        assert!(stdout(&o).contains("Usage: prism"), "{sub}");
    }
    let o = run_in(&dir, &["render", "--help"]);
    for flag in [
        "--mesh",
        "--env",
        "--shader",
        "--size",
        "--eye",
        "--target",
        "--up",
        "--fovy",
        "--near",
        "--far",
        "--eta",
        "--eta-rgb",
        "--fresnel-power",
        "--seamless",
        "--fill-rule",
        "--cull",
        "--clear",
        "--per-fragment",
        "--threads",
        "--float",
        "--turntable",
    ] {
        assert!(stdout(&o).contains(flag), "render --help lacks {flag}");
    }
}

#[test]
fn every_override_is_accepted_and_changes_the_image() {
    let dir = temp_dir("overrides");
    // A tiny OBJ with normals, and one without.
    std::fs::write(
        dir.join("tri.obj"),
        "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n",
    )
    .unwrap();
    let env = format!("{ROOT}/assets/env");
    let base = ["render", "--size", "48x32"];
    let o = run_in(&dir, &[&base[..], &["-o", "base.png"]].concat());
    assert_ok(&o);
    assert_eq!(png_size(&dir.join("base.png")), (48, 32));
    let reference = std::fs::read(dir.join("base.png")).unwrap();
    let cases: &[&[&str]] = &[
        &["--mesh", "tri.obj"],
        &["--shader", "fresnel"],
        &["--shader", "phong-refract"],
        &["--shader", "plain"],
        &["--eye", "0,2,3"],
        &["--target", "0.3,0,0"],
        &["--up", "1,1,0"],
        &["--fovy", "60"],
        &["--near", "2.8"],
        &["--far", "3.0"],
        &["--eta", "0.9"],
        &["--eta-rgb", "0.5,0.67,0.8"],
        &["--fresnel-power", "0.5"],
        &["--seamless", "false"],
        &["--cull", "front"],
        &["--clear", "1,0,0,1"],
        &["--per-fragment"],
    ];
    for (i, extra) in cases.iter().enumerate() {
        let out = format!("case{i}.png");
        let o = run_in(&dir, &[&base[..], extra, &["-o", &out]].concat());
        assert_ok(&o);
        let image = std::fs::read(dir.join(&out)).unwrap();
        assert!(image != reference, "{extra:?} did not change the image");
    }
    // Overrides that must not change this image: the environment read from the committed files
    // (identical to the procedural one), the thread count, and the fill rule here is exercised
    // for acceptance.
    for extra in [
        &["--env", env.as_str()][..],
        &["--threads", "2"],
        &["--fill-rule", "gl"],
        &["--fill-rule", "vulkan"],
        &["--seamless", "true"],
    ] {
        let o = run_in(&dir, &[&base[..], extra, &["-o", "same.png"]].concat());
        assert_ok(&o);
    }
    let o = run_in(
        &dir,
        &[&base[..], &["--env", &env, "--threads", "2", "-o", "same.png"]].concat(),
    );
    assert_ok(&o);
    assert!(
        std::fs::read(dir.join("same.png")).unwrap() == reference,
        "--env assets/env or --threads changed the image"
    );
}

#[test]
fn mesh_without_normals_warns() {
    let dir = temp_dir("warn");
    std::fs::write(dir.join("bare.obj"), "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let o = run_in(&dir, &["render", "--size", "16x16", "--mesh", "bare.obj"]);
    assert_ok(&o);
    assert!(
        stderr(&o).contains("warning") && stderr(&o).contains("no normals"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn float_output_writes_exr() {
    let dir = temp_dir("exr");
    let o = run_in(&dir, &["render", "--size", "24x16", "-o", "a.png", "--float", "a.exr"]);
    assert_ok(&o);
    let img = image::open(dir.join("a.exr")).unwrap();
    assert_eq!((img.width(), img.height()), (24, 16));
    assert!(matches!(img, image::DynamicImage::ImageRgba32F(_)), "{:?}", img.color());
}

#[test]
fn turntable_writes_numbered_frames() {
    let dir = temp_dir("turntable");
    let o = run_in(
        &dir,
        &["render", "--size", "16x16", "--turntable", "3", "-o", "spin.png"],
    );
    assert_ok(&o);
    for i in 0..3 {
        assert_eq!(png_size(&dir.join(format!("spin_{i:03}.png"))), (16, 16));
    }
    assert!(std::fs::read(dir.join("spin_000.png")).unwrap() != std::fs::read(dir.join("spin_001.png")).unwrap());
    assert!(!dir.join("spin.png").exists());
}

#[test]
fn info_prints_the_scene_and_the_stage_counts() {
    let dir = temp_dir("info");
    let o = run_in(&dir, &["info", &scene("phong-refract"), "--size", "64x64"]);
    assert_ok(&o);
    let out = stdout(&o);
    for needle in [
        "phong-refract",
        "lights      3",
        "spot",
        "vertices shaded",
        "triangles clipped",
        "triangles culled",
        "triangles rasterized",
        "fragments shaded",
        "fragments killed by depth",
        "time per stage",
        "raster",
        "flip-mean",
    ] {
        assert!(out.contains(needle), "info lacks {needle:?}:\n{out}");
    }
    let o = run_in(&dir, &["info"]);
    assert_ok(&o);
    assert!(stdout(&o).contains("chromatic"));
}

#[test]
fn materials_prints_the_index_table() {
    let dir = temp_dir("materials");
    let o = run_in(&dir, &["materials"]);
    assert_ok(&o);
    let out = stdout(&o);
    for needle in [
        "vacuum",
        "air",
        "water",
        "fused quartz",
        "crown glass",
        "dense flint glass",
        "48.77°",
        "41.15°",
        "none",
        "4.2521%",
    ] {
        assert!(out.contains(needle), "materials lacks {needle:?}:\n{out}");
    }
}

#[test]
fn bad_values_each_get_their_message() {
    let dir = temp_dir("bad-values");
    let cases: &[(&[&str], &str)] = &[
        (&["--size", "0x5"], "1 to 16384"),
        (&["--size", "20000x20000"], "1 to 16384"),
        (&["--size", "big"], "WxH"),
        (&["--eye", "1,2"], "3 comma-separated"),
        (&["--eye", "1,x,2"], "not a number"),
        (&["--target", "0,0,inf"], "not finite"),
        (&["--eye", "0,0,0"], "same point"),
        (&["--up", "0,0.6,3.6"], "parallel"),
        (&["--fovy", "200"], "between 0 and 180"),
        (&["--near", "-1"], "above 0"),
        (&["--near", "5", "--far", "4"], "beyond near"),
        (&["--eta", "0"], "above 0"),
        (&["--eta-rgb", "1,2"], "3 comma-separated"),
        (&["--fresnel-power", "-2"], "negative"),
        (&["--seamless", "maybe"], "true or false"),
        (&["--fill-rule", "d3d"], "gl, vulkan"),
        (&["--cull", "sideways"], "back, front, none"),
        (&["--clear", "2,0,0,1"], "0 to 1"),
        (&["--shader", "toon"], "unknown shader"),
        (&["--threads", "0"], "threads"),
        (&["--turntable", "0"], "turntable"),
        (&["--bogus"], "--bogus"),
    ];
    for (args, needle) in cases {
        let size: &[&str] = if args[0] == "--size" { &[] } else { &["--size", "8x8"] };
        let o = run_in(&dir, &[&["render"][..], size, args].concat());
        assert_fails(&o, needle);
    }
    assert!(!dir.join("prism.png").exists());
}

#[test]
fn bad_files_each_get_their_message() {
    let dir = temp_dir("bad-files");
    std::fs::write(dir.join("broken.toml"), "size = [64, 64\n").unwrap();
    std::fs::write(
        dir.join("unknown.toml"),
        "[camera]\nfovyy = 30\n\n[[objects]]\nmesh = { kind = \"cube\" }\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("material.toml"),
        "[[objects]]\nmesh = { kind = \"cube\" }\nmaterial = \"unobtainium\"\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("nomesh.toml"),
        "[[objects]]\nmesh = { kind = \"obj\", path = \"missing.obj\" }\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("noenv.toml"),
        "[environment]\ndir = \"no-such-env\"\n[[objects]]\nmesh = { kind = \"cube\" }\n",
    )
    .unwrap();
    std::fs::write(dir.join("bad.obj"), "v 1 2\nf 1 2 3 garbage\n").unwrap();
    std::fs::create_dir_all(dir.join("halfenv")).unwrap();
    std::fs::copy(format!("{ROOT}/assets/env/px.png"), dir.join("halfenv/px.png")).unwrap();
    std::fs::write(dir.join("notimage.png"), "not a png").unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["render", "missing.toml"], "missing.toml: cannot read"),
        (&["render", "broken.toml"], "broken.toml:1:"),
        (&["render", "unknown.toml"], "unknown.toml:2:1: unknown field `fovyy`"),
        (
            &["render", "material.toml"],
            "material.toml:3:12: objects[0].material: unknown material \"unobtainium\"",
        ),
        (&["render", "nomesh.toml"], "missing.obj"),
        (&["render", "noenv.toml"], "no-such-env"),
        (&["render", "--mesh", "bad.obj"], "bad.obj"),
        (&["render", "--mesh", "nothere.obj"], "nothere.obj"),
        (&["render", "--env", "halfenv"], "halfenv"),
        (&["render", "--env", "nothere"], "nothere"),
        (&["info", "broken.toml"], "broken.toml:1:"),
    ];
    for (args, needle) in cases {
        let o = run_in(&dir, &[&args[..], &["--size", "8x8"]].concat());
        assert_fails(&o, needle);
        let lines = stderr(&o).lines().count();
        assert_eq!(lines, 1, "{args:?}: more than one line:\n{}", stderr(&o));
    }
}

#[test]
fn output_is_atomic() {
    let dir = temp_dir("atomic");
    // A failed render leaves an existing output untouched.
    std::fs::write(dir.join("keep.png"), b"old").unwrap();
    let o = run_in(&dir, &["render", "--mesh", "nothere.obj", "-o", "keep.png"]);
    assert_fails(&o, "nothere.obj");
    assert_eq!(std::fs::read(dir.join("keep.png")).unwrap(), b"old");
    // A write that cannot happen fails with the file named, and leaves no temporary file.
    let o = run_in(&dir, &["render", "--size", "8x8", "-o", "no-such-dir/out.png"]);
    assert_fails(&o, "no-such-dir/out.png");
    // A successful render replaces the file whole, with no temporary left beside it.
    let o = run_in(&dir, &["render", "--size", "8x8", "-o", "keep.png"]);
    assert_ok(&o);
    assert_eq!(png_size(&dir.join("keep.png")), (8, 8));
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["keep.png".to_string()]);
}

#[test]
fn oversized_scene_is_refused_before_allocating() {
    let dir = temp_dir("huge");
    std::fs::write(
        dir.join("huge.toml"),
        "size = [16385, 16385]\n[[objects]]\nmesh = { kind = \"cube\" }\n",
    )
    .unwrap();
    let o = run_in(&dir, &["render", "huge.toml"]);
    assert_fails(&o, "huge.toml:1:8: size: size 16385x16385 is not allowed");
}

#[test]
fn limits_are_refused_in_one_line() {
    let dir = temp_dir("limits");
    let cases: &[(&[&str], &str)] = &[
        (&["render", "--turntable", "3601"], "3600"),
        (&["render", "--threads", "1025"], "1024"),
        (&["bench", "--frames", "10001"], "10000"),
        (&["compare", "--explain", "65"], "64"),
        (
            &["render", "--size", "2048x2048", "--turntable", "3600"],
            "command line: --turntable: 3600 frames of 2048x2048 are 15099494400 pixels; at most 4294967296 (2^32) in all",
        ),
        (
            &["render", "--size", "16384x16384", "--float", "x.exr"],
            "command line: --size: the scene needs about 9.0 GiB",
        ),
    ];
    for (args, needle) in cases {
        let o = run_in(&dir, args);
        assert_fails(&o, needle);
        assert_eq!(
            stderr(&o).trim_end().lines().filter(|l| l.contains(needle)).count(),
            1,
            "{args:?}"
        );
    }
    // A scene file asking for too much names its line and key.
    std::fs::write(
        dir.join("many.toml"),
        "[[objects]]\nmesh = { kind = \"cube\" }\n".repeat(1025),
    )
    .unwrap();
    let o = run_in(&dir, &["render", "many.toml"]);
    assert_fails(
        &o,
        "prism: error: many.toml:2050:8: objects: 1025 objects; a scene has at most 1024",
    );
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    assert!(!dir.join("prism.png").exists());
}
