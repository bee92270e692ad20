//! The `prism` binary, run as a user runs it: defaults, every override, bad files and bad values
//! (each with its message, exit status non-zero, no panic), atomic output.

mod common;

use std::path::Path;
use std::process::Command;

use common::{BIN, ROOT, assert_fails, assert_ok, png_size, run_in, scene, stderr, stdout, temp_dir};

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
    for sub in ["render", "info", "materials", "compare", "bench", "trace"] {
        let o = run_in(&dir, &[sub, "--help"]);
        assert_ok(&o);
        assert!(stdout(&o).contains("Usage: prism"), "{sub}");
    }
    let o = run_in(&dir, &["bench", "--help"]);
    for flag in ["--frames", "--against", "--json", "--size", "--threads"] {
        assert!(stdout(&o).contains(flag), "bench --help lacks {flag}");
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
        (&["--filter-model", "float"], "known: exact, mesa-float, fixed8"),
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

/// The GPU tests' loud opt-out (docs/testing.md), which the test script never sets.
fn gpu_opted_out() -> bool {
    let out = std::env::var("PRISM_SKIP_GPU").is_ok_and(|v| v == "1");
    if out {
        eprintln!("\n!!!!!!!! PRISM_SKIP_GPU=1: `prism bench --against vulkan` did NOT run !!!!!!!!\n");
    }
    out
}

/// `key` of `json`, a finite number above 0.
fn positive(json: &serde_json::Value, key: &str) -> f64 {
    let v = json[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number: {json}"));
    assert!(v.is_finite() && v > 0.0, "{key} = {v}");
    v
}

#[test]
fn bench_times_stages_and_shading_without_against() {
    let dir = temp_dir("bench");
    let o = run_in(&dir, &["bench", "--frames", "1", "--size", "32x32", "--threads", "2"]);
    assert_ok(&o);
    let out = stdout(&o);
    for needle in ["32x32 · 1 frames · 2 threads", "stages", "run time against error"] {
        assert!(out.contains(needle), "lacks {needle:?}:\n{out}");
    }
    assert!(!out.contains("wgpu"), "{out}");
}

#[test]
fn bench_against_vulkan_times_both_sides_and_writes_json() {
    if gpu_opted_out() {
        return;
    }
    let dir = temp_dir("bench-against");
    let args = [
        "bench",
        "--against",
        "vulkan",
        "--frames",
        "2",
        "--size",
        "64x48",
        "--threads",
        "2",
        "--json",
        "out.json",
    ];
    let o = run_in(&dir, &args);
    assert_ok(&o);
    let out = stdout(&o);
    for needle in [
        "64x48",
        "2 threads",
        "min ms",
        "median ms",
        "wgpu/CPU",
        "FLIP mean",
        "wrote out.json",
    ] {
        assert!(out.contains(needle), "lacks {needle:?}:\n{out}");
    }
    let text = std::fs::read_to_string(dir.join("out.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"));
    assert_eq!(json["scene"], "chromatic");
    assert_eq!((json["width"].as_u64(), json["height"].as_u64()), (Some(64), Some(48)));
    assert_eq!(json["threads"], 2);
    assert_eq!(json["backend"], "vulkan");
    assert_eq!(json["frames"], 2);
    let adapter = json["adapter"].as_str().unwrap_or_default();
    assert!(adapter.contains("Vulkan"), "adapter {adapter:?}");
    for side in ["cpu", "wgpu"] {
        let (min, median) = (positive(&json[side], "min_ms"), positive(&json[side], "median_ms"));
        assert!(min <= median, "{side}: min {min} > median {median}");
    }
    let ratio = positive(&json, "ratio");
    let want = json["wgpu"]["median_ms"].as_f64().unwrap() / json["cpu"]["median_ms"].as_f64().unwrap();
    assert!(
        (ratio - want).abs() <= 1e-9 * want,
        "ratio {ratio}, medians give {want}"
    );
    positive(&json, "ratio_min");
    // Both sides drew the same image.
    let images = &json["images"];
    assert_eq!(images["within_tolerance"], true, "{text}");
    assert!(images["flip_mean"].as_f64().unwrap() < 0.015, "{text}");
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n.to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn bench_against_refuses_unknown_backends_and_missing_adapters() {
    let dir = temp_dir("bench-against-errors");
    let base = ["bench", "--frames", "1", "--size", "8x8"];
    let o = run_in(&dir, &[&base[..], &["--against", "dx12"]].concat());
    assert_fails(&o, "unknown backend \"dx12\" (expected vulkan or gl)");
    assert_eq!(o.status.code(), Some(2), "a usage error");
    let o = run_in(&dir, &[&base[..], &["--json", "out.json"]].concat());
    assert_fails(&o, "--against");
    assert_eq!(o.status.code(), Some(2), "--json needs --against");
    // No adapter of that name: one line saying so, status 1, nothing written. (Mesa's
    // device-select layer has its own complaints on a headless machine: kept out.)
    let o = Command::new(BIN)
        .args([&base[..], &["--against", "vulkan", "--json", "out.json"]].concat())
        .current_dir(&dir)
        .env_remove("RUST_BACKTRACE")
        .env("NODEVICE_SELECT", "1")
        .env("PRISM_GPU_ADAPTER", "no-such-adapter")
        .output()
        .unwrap();
    assert_fails(&o, "no wgpu Vulkan adapter found");
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(stderr(&o).trim().lines().count(), 1, "{}", stderr(&o));
    assert!(!dir.join("out.json").exists());
}

/// `prism trace` on the built-in scene at 128x128, `args` after the size; its stdout.
fn trace(dir: &Path, args: &[&str]) -> String {
    let mut all = vec!["trace", "--size", "128x128"];
    all.extend_from_slice(args);
    let o = run_in(dir, &all);
    assert_ok(&o);
    stdout(&o)
}

/// The keys of a JSON object, sorted.
fn keys(v: &serde_json::Value) -> Vec<String> {
    let mut k: Vec<String> = v.as_object().expect("an object").keys().cloned().collect();
    k.sort();
    k
}

/// The centre of the image is on the glass sphere: the text names it, a lookup and the colour.
#[test]
fn trace_prints_the_fragments_at_a_pixel_of_the_glass() {
    let dir = temp_dir("trace-text");
    let out = trace(&dir, &["64", "64"]);
    for needle in [
        "fragment 1 of",
        "draw 'sky'",
        "draw 'glass sphere', triangle",
        "barycentrics window",
        "vertices     v0",
        "texture      .r dir",
        "→ face",
        "i0,j0",
        "α,β",
        "depth",
        "fragment     (",
        "framebuffer  stored [",
    ] {
        assert!(out.contains(needle), "trace lacks {needle:?}:\n{out}");
    }
}

/// `--json` has the documented top-level, fragment, lookup and texel fields, and nothing else.
#[test]
fn trace_json_has_the_documented_fields() {
    let dir = temp_dir("trace-json");
    let v: serde_json::Value = serde_json::from_str(&trace(&dir, &["--json", "64", "64"])).expect("JSON");
    assert_eq!(
        keys(&v),
        [
            "file",
            "fragments",
            "image_pixel",
            "sampler",
            "scene",
            "size",
            "stored",
            "window_pixel"
        ]
    );
    assert_eq!(v["image_pixel"], serde_json::json!([64, 64]));
    assert_eq!(v["window_pixel"], serde_json::json!([64, 63]));
    let fragments = v["fragments"].as_array().expect("fragments");
    assert_eq!(fragments[0]["draw"], "sky");
    let glass = fragments
        .iter()
        .find(|f| f["draw"] == "glass sphere")
        .expect("the glass");
    assert_eq!(
        keys(glass),
        [
            "depth",
            "depth_test",
            "draw",
            "front_facing",
            "lookups",
            "perspective_barycentrics",
            "primitive",
            "shader_output",
            "shader_output_unorm8",
            "stored_depth",
            "varyings",
            "vertex_varyings",
            "window_barycentrics",
            "written",
            "written_unorm8",
        ]
    );
    let lookup = &glass["lookups"][0];
    assert_eq!(keys(lookup), ["channel", "direction", "texel", "value"]);
    assert_eq!(
        keys(&lookup["texel"]),
        ["face", "i0_j0", "nearest", "st", "texels", "weights"]
    );
    // The last write is what the image holds.
    let last = fragments
        .iter()
        .rev()
        .find(|f| !f["written_unorm8"].is_null())
        .expect("a write");
    assert_eq!(last["written_unorm8"], v["stored"]);
}

/// `--gl` counts rows from the bottom: the same fragments as the flipped image row.
#[test]
fn trace_gl_coordinates_are_the_flipped_row() {
    let dir = temp_dir("trace-gl");
    let image: serde_json::Value = serde_json::from_str(&trace(&dir, &["--json", "60", "40"])).unwrap();
    let gl: serde_json::Value = serde_json::from_str(&trace(&dir, &["--json", "--gl", "60", "87"])).unwrap();
    assert_eq!(gl["image_pixel"], serde_json::json!([60, 40]));
    assert_eq!(gl, image);
}

/// A pixel outside the image, or not a number, is one line of error.
#[test]
fn trace_refuses_a_pixel_outside_the_image() {
    let dir = temp_dir("trace-outside");
    for args in [
        &["trace", "--size", "128x128", "128", "5"][..],
        &["trace", "--size", "128x128", "--gl", "3", "-1"],
    ] {
        let o = run_in(&dir, args);
        assert_fails(&o, "outside the 128x128 image");
        assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    }
    assert_fails(&run_in(&dir, &["trace", "x", "5"]), "is not a whole number");
    assert_fails(&run_in(&dir, &["trace", "missing.toml", "1", "5"]), "missing.toml");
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

#[test]
fn compare_runs_the_slides_glsl_in_the_scenes_cube_map_mode() {
    let dir = temp_dir("compare-glsl");
    for (seamless, mode) in [("true", "seamless"), ("false", "clamped per face")] {
        let args = [
            "compare",
            &scene("fresnel"),
            "--backend",
            "glsl",
            "--size",
            "48x48",
            "--seamless",
            seamless,
            "--json",
            "report.json",
        ];
        let o = run_in(&dir, &args);
        assert_ok(&o);
        let out = stdout(&o);
        assert!(out.contains("backend glsl"), "{out}");
        assert!(out.contains(&format!("cube maps: CPU {mode}, GPU {mode}")), "{out}");
        let text = std::fs::read_to_string(dir.join("report.json")).unwrap();
        let json: serde_json::Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"));
        assert_eq!(json["backend"], "glsl");
        assert_eq!(json["fill_rule"], "gl");
        assert_eq!(json["report"]["coverage"]["mismatches"], 0, "{text}");
    }
    let o = run_in(&dir, &["compare", "--backend", "metal"]);
    assert_fails(&o, "expected vulkan, gl or glsl");
}

#[test]
fn turntable_writes_an_animated_png_of_every_frame() {
    let dir = temp_dir("turntable-apng");
    let o = run_in(
        &dir,
        &["render", "--size", "16x12", "--turntable", "4", "-o", "spin.png"],
    );
    assert_ok(&o);
    assert!(stderr(&o).contains("spin.apng"), "{}", stderr(&o));
    let file = std::fs::File::open(dir.join("spin.apng")).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(file)).read_info().unwrap();
    let control = reader.info().animation_control.expect("an animated PNG");
    assert_eq!((control.num_frames, control.num_plays), (4, 0));
    let (w, h) = (reader.info().width, reader.info().height);
    assert_eq!((w, h), (16, 12));
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    for i in 0..4 {
        let info = reader.next_frame(&mut buf).unwrap_or_else(|e| panic!("frame {i}: {e}"));
        // Each animation frame is the numbered PNG of the same frame.
        let still = image::open(dir.join(format!("spin_{i:03}.png"))).unwrap().to_rgba8();
        assert_eq!(&buf[..info.buffer_size()], still.as_raw().as_slice(), "frame {i}");
    }
    assert!(reader.next_frame(&mut buf).is_err(), "more than 4 frames");
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn diagram_writes_a_png() {
    let dir = temp_dir("diagram");
    let o = run_in(&dir, &["diagram", "snell", "-o", "x.png"]);
    assert_ok(&o);
    assert_eq!(png_size(&dir.join("x.png")), (800, 600));
    let o = run_in(
        &dir,
        &[
            "diagram",
            "snell",
            "--from",
            "crown glass",
            "--to",
            "air",
            "--angle",
            "60",
            "-o",
            "tir.png",
        ],
    );
    assert_ok(&o);
    assert!(std::fs::read(dir.join("x.png")).unwrap() != std::fs::read(dir.join("tir.png")).unwrap());
    // The default name is the figure's.
    let o = run_in(&dir, &["diagram", "critical"]);
    assert_ok(&o);
    assert_eq!(png_size(&dir.join("critical.png")), (900, 560));
}

#[test]
fn diagram_pipeline_counts_a_scene() {
    let dir = temp_dir("diagram-pipeline");
    let o = run_in(&dir, &["diagram", "pipeline", "--scene", &scene("tir"), "-o", "p.png"]);
    assert_ok(&o);
    let (w, _) = png_size(&dir.join("p.png"));
    assert_eq!(w, 900);
}

#[test]
fn diagram_errors_are_one_line_and_write_nothing() {
    let dir = temp_dir("diagram-errors");
    let o = run_in(&dir, &["diagram", "prism", "-o", "x.png"]);
    assert_fails(
        &o,
        "unknown diagram \"prism\" (known: snell, refraction-vector, fresnel, critical, cube-faces, pipeline)",
    );
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    assert!(!dir.join("x.png").exists());
    for (args, needle) in [
        (
            &["diagram", "critical", "--angle", "30", "-o", "x.png"][..],
            "--angle does not apply to critical",
        ),
        (
            &["diagram", "fresnel", "--material", "diamond", "-o", "x.png"][..],
            "unknown material \"diamond\"",
        ),
        (
            &["diagram", "snell", "--angle", "91", "-o", "x.png"][..],
            "91 must be 0 to 90 degrees",
        ),
        (
            &["diagram", "snell", "--angle", "-1", "-o", "x.png"][..],
            "must be 0 to 90 degrees",
        ),
        (
            &["diagram", "pipeline", "--scene", "missing.toml", "-o", "x.png"][..],
            "missing.toml",
        ),
    ] {
        let o = run_in(&dir, args);
        assert_fails(&o, needle);
        assert!(!dir.join("x.png").exists(), "{args:?} wrote a file");
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
}

/// `compare --all`: one Markdown table, a row per scene, peer and texture model, exactly one
/// model starred (the peer's own) wherever a peer draws a scene, and 0 coverage mismatches on
/// the wgpu peers; refusals are one line.
#[test]
fn compare_all_prints_every_scene_peer_and_model() {
    let dir = temp_dir("compare-all");
    let scenes = format!("{ROOT}/assets/scenes");
    let o = run_in(&dir, &["compare", "--all", &scenes, "--size", "16x16"]);
    assert_ok(&o);
    let out = stdout(&o);
    let rows: Vec<Vec<&str>> = out
        .lines()
        .skip(2)
        .map(|l| l.trim_matches('|').split('|').map(str::trim).collect())
        .collect();
    let scene_count = std::fs::read_dir(&scenes)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "toml"))
        .count();
    for peer in ["vulkan", "gl"] {
        let drawn: Vec<&Vec<&str>> = rows.iter().filter(|r| r[1] == peer).collect();
        assert_eq!(drawn.len(), 3 * scene_count, "{peer}: {out}");
        assert!(drawn.iter().all(|r| r[6] == "0"), "{peer}: coverage mismatches\n{out}");
        assert_eq!(
            drawn.iter().filter(|r| r[2].ends_with('*')).count(),
            scene_count,
            "{out}"
        );
    }
    assert!(rows.iter().any(|r| r[1] == "glsl" && r[2] == "mesa-float *"), "{out}");
    let empty = temp_dir("compare-all-empty");
    let o = run_in(&dir, &["compare", "--all", empty.to_str().unwrap()]);
    assert_fails(&o, "no scene files (*.toml) to compare");
    let o = run_in(&dir, &["compare", "--all", &scenes, "--json", "x.json"]);
    assert_fails(&o, "--all prints one table");
    assert!(!dir.join("x.json").exists());
}
