//! Bad values, bad files and inputs past the limits: each refused in one line that names the file, line and key, with a non-zero exit status.

use super::*;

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
