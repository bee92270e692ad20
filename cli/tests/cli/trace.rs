//! `prism trace`: the fragments at one pixel, as text and as JSON.

use super::*;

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
            "interpolation",
            "sampler",
            "scene",
            "size",
            "stored",
            "window_pixel"
        ]
    );
    assert_eq!(v["image_pixel"], serde_json::json!([64, 64]));
    assert_eq!(v["interpolation"], "exact");
    assert_eq!(v["window_pixel"], serde_json::json!([64, 63]));
    let fragments = v["fragments"].as_array().expect("fragments");
    // The glass is opaque: the sky is drawn last, behind it, and fails the depth test here.
    let sky = fragments.last().expect("fragments");
    assert_eq!(
        (&sky["draw"], &sky["depth_test"]),
        (&serde_json::json!("sky"), &serde_json::json!("failed"))
    );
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
            "samples",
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
    assert_eq!(keys(&v["sampler"]), ["filter", "mipmaps", "model", "seamless"]);
    let lookup = &glass["lookups"][0];
    assert_eq!(keys(lookup), ["channel", "direction", "mip", "texel", "value"]);
    assert!(lookup["mip"].is_null(), "{lookup}");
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

/// Multisampled, each fragment says which samples it covered, passed the depth test at and
/// wrote, in the text and in the JSON; at the sphere's silhouette some fragment covers only
/// part of the pixel, and the last write of every sample is the glass or the sky.
#[test]
fn a_multisampled_trace_names_each_fragments_samples() {
    let dir = temp_dir("trace-samples");
    // Row 64 crosses the silhouette: find a pixel there whose glass fragment is partial.
    let partial = (0..128).find_map(|x| {
        let x = x.to_string();
        let v: serde_json::Value =
            serde_json::from_str(&trace(&dir, &["--samples", "4", "--json", &x, "64"])).expect("JSON");
        let fragments = v["fragments"].as_array().expect("fragments").clone();
        let glass = fragments.iter().find(|f| f["draw"] == "glass sphere")?.clone();
        (glass["samples"]["covered"].as_array()?.len() < 4).then_some((x, fragments, glass))
    });
    let (x, fragments, glass) = partial.expect("a partly covered pixel on row 64");
    assert_eq!(keys(&glass["samples"]), ["count", "covered", "depth_passed", "written"]);
    assert_eq!(glass["samples"]["count"], 4);
    // Every sample is written by some fragment: the sky behind, or the glass.
    let mut written: Vec<u64> = fragments
        .iter()
        .flat_map(|f| {
            f["samples"]["written"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| s.as_u64().unwrap())
        })
        .collect();
    written.sort();
    written.dedup();
    assert_eq!(written, [0, 1, 2, 3], "{fragments:?}");
    let text = trace(&dir, &["--samples", "4", &x, "64"]);
    assert!(text.contains("samples      of 4: covered "), "{text}");
    // Single-sampled, no masks.
    let v: serde_json::Value = serde_json::from_str(&trace(&dir, &["--json", &x, "64"])).expect("JSON");
    assert!(
        v["fragments"]
            .as_array()
            .unwrap()
            .iter()
            .all(|f| f["samples"].is_null())
    );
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

/// A mipmapped trace: each lookup with its quad's level of detail, in the text and the JSON.
#[test]
fn a_mipmapped_trace_gives_each_lookup_its_level_of_detail() {
    let dir = temp_dir("trace-mip");
    let text = trace(&dir, &["--mipmaps", "true", "64", "64"]);
    assert!(text.contains("mipmapped (each quad's level of detail)"), "{text}");
    assert!(text.contains("      lod          λ "), "{text}");
    let v: serde_json::Value =
        serde_json::from_str(&trace(&dir, &["--mipmaps", "true", "--json", "64", "64"])).unwrap();
    assert_eq!(v["sampler"]["mipmaps"], true);
    for f in v["fragments"].as_array().unwrap() {
        for l in f["lookups"].as_array().unwrap() {
            assert_eq!(keys(&l["mip"]), ["lambda", "levels", "weight"], "{l}");
        }
    }
}
