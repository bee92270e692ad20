//! `prism diagram`: the lecture's figures as PNG files, and their errors.

use super::*;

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
