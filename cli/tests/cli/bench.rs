//! `prism bench`: the stage times, and `--against` a wgpu adapter with its JSON.

use super::*;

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
    for needle in [
        "32x32 · 1 frames · 2 threads · ",
        " lanes",
        "stages",
        "run time against error",
    ] {
        assert!(out.contains(needle), "lacks {needle:?}:\n{out}");
    }
    assert!(!out.contains("wgpu"), "{out}");
}

#[test]
fn bench_ablations_are_named_and_refused_when_unknown() {
    let dir = temp_dir("bench-ablate");
    let args = [
        "bench",
        "--frames",
        "1",
        "--size",
        "32x32",
        "--ablate",
        "early-z,coverage-ids",
    ];
    let o = run_in(&dir, &args);
    assert_ok(&o);
    let out = stdout(&o);
    assert!(out.contains("ablated     early-z, coverage-ids"), "{out}");
    let o = run_in(&dir, &["bench", "--frames", "1", "--size", "32x32", "--ablate", "sky"]);
    assert_fails(
        &o,
        "unknown skip \"sky\" (known: channel-lookups, early-z, blending, coverage-ids, sky-last)",
    );
    let o = run_in(&dir, &["bench", "--sweep", "--ablate", "early-z"]);
    assert_fails(&o, "cannot be used with");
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
    assert_eq!(json["ablated"], serde_json::json!([]));
    let simd = json["simd"].as_str().unwrap_or_default();
    assert!(["scalar", "sse2", "avx2"].contains(&simd), "simd {simd:?}");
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
    assert_no_temporaries(&dir);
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

/// `bench --sweep`: every point timed and measured against the truth, the front marked, the
/// JSON and the plot written; supersampling and multisampling bring a fine sphere closer to
/// the truth, and mipmaps the coarse one (whose minified refractions alias most).
#[test]
fn bench_sweep_measures_every_point_against_the_truth() {
    let dir = temp_dir("bench-sweep");
    let sphere = format!("{ROOT}/benches/fresnel-sphere.toml");
    let args = [
        "bench",
        &sphere,
        "--sweep",
        "--size",
        "32x32",
        "--threads",
        "2",
        "--json",
        "s.json",
        "--plot",
        "s.png",
    ];
    let o = run_in(&dir, &args);
    assert_ok(&o);
    let out = stdout(&o);
    // 6 tessellations, 2 shading rates, 5 anti-aliasings, each mipmapped or not, each timed on
    // 2 threads and on 1.
    assert_eq!(out.lines().filter(|l| l.contains(" per ")).count(), 240, "{out}");
    let text = std::fs::read_to_string(dir.join("s.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(json["peer"], serde_json::Value::Null);
    let points = json["points"].as_array().unwrap();
    assert_eq!(points.len(), 240);
    // The same image, so the same error, on either thread count.
    for pair in points.chunks(2) {
        assert_eq!((&pair[0]["threads"], &pair[1]["threads"]), (&2.into(), &1.into()));
        assert_eq!(pair[0]["psnr"], pair[1]["psnr"]);
    }
    assert!(points.iter().any(|p| p["mipmaps"] == true && p["samples"] == 4));
    assert!(points.iter().any(|p| p["pareto"] == true));
    for p in points {
        positive(p, "ms");
        positive(p, "psnr");
    }
    let point = |slices: u64, ss: u64, samples: u64, mipmaps: bool| {
        points
            .iter()
            .find(|p| {
                p["tessellation"][0] == slices
                    && p["threads"] == 2
                    && p["per_fragment"] == true
                    && p["supersampling"] == ss
                    && p["samples"] == samples
                    && p["mipmaps"] == mipmaps
            })
            .and_then(|p| p["psnr"].as_f64())
            .unwrap()
    };
    let psnr = |ss: u64, samples: u64| point(256, ss, samples, false);
    assert!(
        psnr(4, 1) > psnr(1, 1) + 5.0,
        "supersampling: {} against {} dB",
        psnr(4, 1),
        psnr(1, 1)
    );
    // Multisampling smooths the silhouette only (at 32x32 most of the error is the inside's
    // aliasing, which one shading a pixel keeps): closer, and closer with more samples.
    assert!(
        psnr(1, 4) > psnr(1, 1) + 0.3 && psnr(1, 8) > psnr(1, 4),
        "multisampling: 1, 4, 8 samples {} {} {} dB",
        psnr(1, 1),
        psnr(1, 4),
        psnr(1, 8)
    );
    let (plain, mip) = (point(64, 1, 1, false), point(64, 1, 1, true));
    assert!(mip > plain, "mipmaps: {mip} against {plain} dB");
    assert_eq!(png_size(&dir.join("s.png")), (800, 500));
}

/// `bench --budget`: each source of error taken away alone, then all at once, which brings the
/// image closest to the truth.
#[test]
fn bench_budget_takes_each_source_away() {
    let dir = temp_dir("bench-budget");
    let sphere = format!("{ROOT}/benches/fresnel-sphere.toml");
    let o = run_in(&dir, &["bench", &sphere, "--budget", "--size", "48x48"]);
    assert_ok(&o);
    let out = stdout(&o);
    let rows: Vec<(String, f64, f64)> = out
        .lines()
        .skip(2)
        .map(|l| {
            let (name, rest) = l.split_at(26);
            let v: Vec<f64> = rest.split_whitespace().filter_map(|w| w.parse().ok()).collect();
            (name.trim().to_string(), v[0], v[1])
        })
        .collect();
    let names: Vec<&str> = rows.iter().map(|r| r.0.as_str()).collect();
    assert_eq!(
        names,
        [
            "none",
            "tessellation",
            "shading rate",
            "coverage and aliasing",
            "texture filtering",
            "8-bit output",
            "all"
        ],
        "{out}"
    );
    let all = &rows[6];
    assert!(rows.iter().all(|r| r.1 <= all.1 && r.2 <= 100.0), "{out}");
    assert!(all.1 > rows[0].1 + 10.0 && all.2 > 90.0, "{out}");
}

/// `bench --sweep --against vulkan`: lavapipe's point against the same truth, and prism's fastest
/// point at least as close timed in turn with it.
#[test]
fn bench_sweep_against_vulkan_places_the_peer() {
    if gpu_opted_out() {
        return;
    }
    let dir = temp_dir("bench-sweep-against");
    let sphere = format!("{ROOT}/benches/fresnel-sphere.toml");
    let args = [
        "bench",
        &sphere,
        "--sweep",
        "--against",
        "vulkan",
        "--size",
        "32x32",
        "--json",
        "s.json",
    ];
    let o = run_in(&dir, &args);
    assert_ok(&o);
    assert!(stdout(&o).contains("timed in turn; vulkan / prism"), "{}", stdout(&o));
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("s.json")).unwrap()).unwrap();
    let peer = &json["peer"];
    assert_eq!(peer["backend"], "vulkan");
    let (psnr, ratio) = (positive(peer, "psnr"), positive(peer, "ratio"));
    positive(peer, "ms");
    let ours = &peer["prism"];
    assert!(
        positive(ours, "psnr") >= psnr
            || ours["psnr"]
                == json["points"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|p| p["psnr"].as_f64().unwrap())
                    .fold(0.0, f64::max)
    );
    assert!(ratio.is_finite());
}
