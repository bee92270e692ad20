//! The `prism` binary, run as a user runs it: defaults, every override, bad files and bad values
//! (each with its message, exit status non-zero, no panic), atomic output. One module a
//! subcommand; `help`, `info` and `materials` here.

mod bench;
#[path = "../common/mod.rs"]
mod common;
mod compare;
mod diagram;
mod errors;
mod render;
mod trace;

use std::path::Path;
use std::process::Command;

use common::{
    BIN, ROOT, assert_fails, assert_no_temporaries, assert_ok, png_size, run_in, scene, stderr, stdout, temp_dir,
};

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
