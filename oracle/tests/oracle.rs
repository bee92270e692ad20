//! The oracle's image comparison: known inputs give exactly known reports.

use std::path::PathBuf;

use prism_oracle::{
    Check, CompareError, CoverageImage, HISTOGRAM_BINS, Options, Report, Rgba8Image, Tolerance, WriteError, compare,
    compare_with, compare_with_coverage, write_diff_images,
};

const BG: [u8; 4] = [0, 0, 0, 255];
const RED: [u8; 4] = [220, 30, 30, 255];
const BLUE: [u8; 4] = [30, 30, 220, 255];

/// A 16x12 scene: a red box (object 0) at x 2..6 and a blue box (object 1) at x 6..10, rows
/// 3..7, both shifted right by `dx`. Sharp edges, so a shift changes whole columns.
fn boxes(dx: u32) -> (Rgba8Image, CoverageImage) {
    let mut img = Rgba8Image::filled(16, 12, BG);
    let mut cov = CoverageImage::empty(16, 12);
    for y in 3..7 {
        for x in 2..10 {
            let (colour, id) = if x < 6 { (RED, 1) } else { (BLUE, 2) };
            img.set_pixel(x + dx, y, colour);
            cov.set(x + dx, y, id);
        }
    }
    (img, cov)
}

/// A smooth gradient, so FLIP sees something image-like.
fn gradient(w: u32, h: u32) -> Rgba8Image {
    let mut img = Rgba8Image::filled(w, h, [0; 4]);
    for y in 0..h {
        for x in 0..w {
            img.set_pixel(x, y, [(x * 255 / w) as u8, (y * 255 / h) as u8, 128, 255]);
        }
    }
    img
}

fn none() -> Tolerance {
    Tolerance::default()
}

fn counts(r: &Report) -> Vec<u64> {
    r.histogram.iter().map(|b| b.count).collect()
}

/// A fresh empty directory under the target dir's tmp.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("oracle").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn identical_images_report_zero_everywhere() {
    let a = gradient(32, 24);
    let r = compare(&a, &a.clone(), &Tolerance::exact()).unwrap();
    assert_eq!((r.width, r.height, r.pixel_count), (32, 24, 768));
    assert_eq!(r.identical_pixels, 768);
    assert_eq!(r.identical_fraction, 1.0);
    assert!(r.is_identical());
    for c in r.channels.all() {
        assert_eq!((c.max, c.mean), (0, 0.0));
    }
    assert_eq!(r.rmse, 0.0);
    assert_eq!(
        r.psnr_db, None,
        "PSNR of identical images is reported as infinite (None)"
    );
    assert_eq!(r.flip.mean, 0.0);
    assert_eq!(r.flip.max, 0.0);
    assert_eq!(r.flip.p99, 0.0);
    assert!(r.worst.is_empty());
    assert_eq!(counts(&r), [768, 0, 0, 0, 0, 0, 0, 0, 0, 0]);
    assert!(r.coverage.is_none());
    assert!(r.passed());
    let json: serde_json::Value = serde_json::from_str(&r.to_json()).unwrap();
    assert!(json["psnr_db"].is_null());
}

#[test]
fn one_changed_pixel_is_reported_exactly() {
    let a = Rgba8Image::filled(8, 4, [100, 100, 100, 255]);
    let mut b = a.clone();
    b.set_pixel(5, 2, [110, 80, 100, 250]); // diffs r 10, g 20, b 0, a 5
    let r = compare(&a, &b, &none()).unwrap();

    assert_eq!(r.identical_pixels, 31);
    assert_eq!(r.identical_fraction, 31.0 / 32.0);
    let [cr, cg, cb, ca] = r.channels.all();
    assert_eq!([cr.max, cg.max, cb.max, ca.max], [10, 20, 0, 5]);
    assert_eq!(
        [cr.mean, cg.mean, cb.mean, ca.mean],
        [10.0 / 32.0, 20.0 / 32.0, 0.0, 5.0 / 32.0]
    );
    // RMSE over RGB: sqrt((10² + 20²) / (3 * 32)).
    assert_eq!(r.rmse, (500.0f64 / 96.0).sqrt());
    assert_eq!(r.psnr_db, Some(20.0 * (255.0 / r.rmse).log10()));

    assert_eq!(r.worst.len(), 1);
    let w = r.worst[0];
    assert_eq!(
        (w.x, w.y, w.a, w.b, w.diff),
        (5, 2, [100, 100, 100, 255], [110, 80, 100, 250], 20)
    );
    // Max-channel difference 20 falls in the 16..=31 bin.
    assert_eq!(counts(&r), [31, 0, 0, 0, 0, 0, 1, 0, 0, 0]);
    assert_eq!(HISTOGRAM_BINS[6], (16, 31));
    assert!(r.flip.mean > 0.0 && r.flip.max > 0.0);
}

#[test]
fn worst_is_deterministic_and_bounded() {
    let a = Rgba8Image::filled(10, 10, [0, 0, 0, 255]);
    let mut b = a.clone();
    for y in 0..10 {
        for x in 0..10 {
            b.set_pixel(x, y, [((x + y) % 4) as u8, 0, 0, 255]);
        }
    }
    let opts = Options {
        worst: 5,
        ..Options::default()
    };
    let r = compare_with(&a, &b, None, &none(), &opts).unwrap();
    let got: Vec<_> = r.worst.iter().map(|w| (w.diff, w.x, w.y)).collect();
    // diff 3 where x + y ≡ 3 (mod 4), in row-major order.
    assert_eq!(got, [(3, 3, 0), (3, 7, 0), (3, 2, 1), (3, 6, 1), (3, 1, 2)]);
    assert_eq!(counts(&r)[..4], [25, 26, 25, 24]); // x + y mod 4 over 10x10
}

#[test]
fn one_pixel_shift_of_sharp_edges() {
    let (a, ca) = boxes(0);
    let (b, cb) = boxes(1);
    let r = compare_with_coverage(&a, &b, &ca, &cb, &none()).unwrap();
    // Columns 2 (red -> bg), 6 (blue -> red) and 10 (bg -> blue) differ, 4 rows each.
    assert_eq!(r.pixel_count - r.identical_pixels, 12);
    let c = r.coverage.as_ref().unwrap();
    assert_eq!((c.mismatches, c.only_a, c.only_b, c.different_ids), (12, 4, 4, 4));
    let first: Vec<_> = c.examples.iter().take(4).map(|e| (e.x, e.y, e.a, e.b)).collect();
    assert_eq!(first, [(2, 3, 1, 0), (6, 3, 2, 1), (10, 3, 0, 2), (2, 4, 1, 0)]);
    assert_eq!(c.examples.len(), 8);
    // Worst: the 220-step box/background edges (columns 2 and 10), ties in row-major order.
    assert_eq!((r.worst[0].x, r.worst[0].y, r.worst[0].diff), (2, 3, 220));
}

#[test]
fn different_sizes_are_an_error() {
    let a = Rgba8Image::filled(4, 3, BG);
    let b = Rgba8Image::filled(3, 4, BG);
    let err = compare(&a, &b, &none()).unwrap_err();
    assert!(matches!(err, CompareError::SizeMismatch { .. }));
    let text = err.to_string();
    assert!(text.contains("4x3") && text.contains("3x4"), "{text}");

    let bad_cov = CoverageImage::empty(4, 2);
    let err = compare_with_coverage(&a, &a, &CoverageImage::empty(4, 3), &bad_cov, &none());
    assert!(err.unwrap_err().to_string().contains("4x2"));

    let short = Rgba8Image {
        width: 4,
        height: 3,
        data: vec![0; 47],
    };
    assert!(matches!(
        compare(&a, &short, &none()),
        Err(CompareError::DataLength { .. })
    ));
}

#[test]
fn empty_images_compare_without_panic() {
    let a = Rgba8Image::filled(0, 7, BG);
    let r = compare(&a, &a, &Tolerance::exact()).unwrap();
    assert_eq!((r.pixel_count, r.identical_fraction, r.flip.mean), (0, 1.0, 0.0));
}

/// The smallest f32 that is >= `m`.
fn f32_at_or_above(m: f64) -> f32 {
    let t = m as f32;
    if (t as f64) < m { t.next_up() } else { t }
}

/// `pass` (a bound at the measured value) passes and `fail` (one step past it) fails.
fn flips_at(a: &Rgba8Image, b: &Rgba8Image, cov: Option<(&CoverageImage, &CoverageImage)>, pass: Check, fail: Check) {
    let opts = Options::default();
    let p = compare_with(a, b, cov, &Tolerance::new(vec![pass]), &opts).unwrap();
    assert!(p.passed(), "{pass:?} should pass:\n{p}");
    let f = compare_with(a, b, cov, &Tolerance::new(vec![fail]), &opts).unwrap();
    assert!(!f.passed(), "{fail:?} should fail:\n{f}");
    assert_eq!(f.verdict.checks.len(), 1);
    assert!(!f.verdict.checks[0].passed);
}

#[test]
fn tolerance_verdicts_flip_at_the_threshold() {
    let (a, ca) = boxes(0);
    let (b, cb) = boxes(1);
    let cov = Some((&ca, &cb));
    let r = compare_with_coverage(&a, &b, &ca, &cb, &none()).unwrap();

    flips_at(&a, &b, cov, Check::MaxDiff(220), Check::MaxDiff(219));
    // Mean r (and b): (220 + 190 + 30) * 4 / 192, not exact in f32: the bound is the
    // nearest f32 at or above it, and the next one down fails.
    let m = r.channels.max_mean();
    assert_eq!(m, 1760.0 / 192.0);
    let mean = f32_at_or_above(m);
    flips_at(&a, &b, cov, Check::MeanDiff(mean), Check::MeanDiff(mean.next_down()));
    flips_at(
        &a,
        &b,
        cov,
        Check::CoverageMismatches(12),
        Check::CoverageMismatches(11),
    );
    let frac = r.identical_fraction as f32; // 180/192 = 0.9375, exact
    assert_eq!(frac as f64, 180.0 / 192.0);
    flips_at(
        &a,
        &b,
        cov,
        Check::IdenticalFraction(frac),
        Check::IdenticalFraction(frac.next_up()),
    );
    let fm = r.flip.mean;
    assert!(fm > 0.0);
    flips_at(&a, &b, cov, Check::FlipMean(fm), Check::FlipMean(fm.next_down()));
    let p99 = r.flip.p99;
    assert!(p99 > 0.0);
    let pct = |threshold| Check::FlipPercentile {
        percentile: 0.99,
        threshold,
    };
    flips_at(&a, &b, cov, pct(p99), pct(p99.next_down()));

    // Without coverage images a coverage check cannot be measured, and fails.
    let r = compare(&a, &b, &Tolerance::new(vec![Check::CoverageMismatches(1000)])).unwrap();
    assert!(!r.passed());
    assert_eq!(r.verdict.checks[0].measured, None);
}

#[test]
fn tolerance_reads_from_toml() {
    #[derive(serde::Deserialize)]
    struct Scene {
        tolerance: Tolerance,
    }
    let scene: Scene = toml::from_str(
        r#"
        [[tolerance]]
        kind = "flip-mean"
        value = 0.015
        [[tolerance]]
        kind = "flip-percentile"
        percentile = 0.99
        value = 0.25
        [[tolerance]]
        kind = "max-diff"
        value = 2
        [[tolerance]]
        kind = "mean-diff"
        value = 0.5
        [[tolerance]]
        kind = "coverage-mismatches"
        value = 0
        [[tolerance]]
        kind = "identical-fraction"
        value = 0.999
        "#,
    )
    .unwrap();
    assert_eq!(
        scene.tolerance.checks,
        [
            Check::FlipMean(0.015),
            Check::FlipPercentile {
                percentile: 0.99,
                threshold: 0.25
            },
            Check::MaxDiff(2),
            Check::MeanDiff(0.5),
            Check::CoverageMismatches(0),
            Check::IdenticalFraction(0.999),
        ]
    );
    let bad = "[[tolerance]]\nkind = \"flip-percentile\"\npercentile = 99.0\nvalue = 0.1\n";
    assert!(toml::from_str::<Scene>(bad).is_err());
}

#[test]
fn json_round_trip_has_the_documented_fields() {
    let (a, ca) = boxes(0);
    let (b, cb) = boxes(1);
    let tol = Tolerance::new(vec![Check::FlipMean(0.5), Check::CoverageMismatches(0)]);
    let r = compare_with_coverage(&a, &b, &ca, &cb, &tol).unwrap();
    let json = r.to_json();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();

    let keys = |v: &serde_json::Value| {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(
        keys(&v),
        [
            "channels",
            "coverage",
            "flip",
            "height",
            "histogram",
            "identical_fraction",
            "identical_pixels",
            "pixel_count",
            "psnr_db",
            "rmse",
            "verdict",
            "version",
            "width",
            "worst"
        ]
    );
    assert_eq!(v["version"], 1);
    assert_eq!(keys(&v["channels"]), ["a", "b", "g", "r"]);
    assert_eq!(keys(&v["channels"]["r"]), ["max", "mean"]);
    assert_eq!(keys(&v["flip"]), ["max", "mean", "p50", "p90", "p95", "p99"]);
    assert_eq!(
        keys(&v["coverage"]),
        [
            "different_ids",
            "examples",
            "mismatches",
            "only_a",
            "only_b",
            "samples",
            "triangles"
        ]
    );
    assert_eq!(v["coverage"]["samples"], 1, "single-sampled images count pixels");
    // These coverage images report no triangles.
    assert!(v["coverage"]["triangles"].is_null());
    assert_eq!(keys(&v["coverage"]["examples"][0]), ["a", "b", "x", "y"]);
    assert_eq!(v["histogram"].as_array().unwrap().len(), 10);
    assert_eq!(keys(&v["histogram"][4]), ["count", "max", "min"]);
    assert_eq!(
        (v["histogram"][4]["min"].as_u64(), v["histogram"][4]["max"].as_u64()),
        (Some(4), Some(7))
    );
    assert_eq!(keys(&v["worst"][0]), ["a", "b", "diff", "x", "y"]);
    assert_eq!(keys(&v["verdict"]), ["checks", "passed"]);
    let check = &v["verdict"]["checks"][1];
    assert_eq!(keys(check), ["allowed", "check", "measured", "passed"]);
    assert_eq!(check["check"]["kind"], "coverage-mismatches");
    assert_eq!(check["measured"], 12.0);
    assert_eq!(v["verdict"]["passed"], false);

    let back: Report = serde_json::from_str(&json).unwrap();
    assert_eq!(back, r);
}

#[test]
fn report_displays_as_a_table() {
    let (a, ca) = boxes(0);
    let (b, cb) = boxes(1);
    let r = compare_with_coverage(&a, &b, &ca, &cb, &Tolerance::exact()).unwrap();
    let text = r.to_string();
    println!("{text}"); // shown with --nocapture
    for needle in [
        "FAIL",
        "16x12",
        "max diff",
        "flip mean",
        "coverage",
        "worst",
        "max-diff",
    ] {
        assert!(text.contains(needle), "{needle:?} missing from:\n{text}");
    }
}

#[test]
fn diff_images_are_written_and_decodable() {
    let dir = scratch("written");
    let (a, ca) = boxes(0);
    let (b, cb) = boxes(1);
    let out = write_diff_images(&dir, "boxes", &a, &b, Some((&ca, &cb))).unwrap();

    let diff = image::open(&out.difference).unwrap().into_rgb8();
    assert_eq!(diff.dimensions(), (16, 12));
    assert_eq!(diff.get_pixel(0, 0).0, [0, 0, 0]);
    assert_eq!(diff.get_pixel(2, 3).0, [255, 255, 255]); // |red - bg| * 16, saturated
    let flip = image::open(&out.flip).unwrap().into_rgb8();
    assert_eq!(flip.dimensions(), (16, 12));
    let cov = image::open(out.coverage.as_ref().unwrap()).unwrap().into_rgb8();
    assert_eq!(cov.get_pixel(2, 3).0, [0, 255, 0]); // only A
    assert_eq!(cov.get_pixel(6, 3).0, [255, 255, 0]); // different ids
    assert_eq!(cov.get_pixel(10, 3).0, [255, 0, 255]); // only B
    assert_eq!(cov.get_pixel(4, 3).0, [128, 128, 128]); // same

    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["boxes-coverage.png", "boxes-difference.png", "boxes-flip.png"]);
}

#[test]
fn writing_into_a_missing_directory_fails_cleanly() {
    let parent = scratch("missing");
    let dir = parent.join("does-not-exist");
    let a = gradient(8, 8);
    let err = write_diff_images(&dir, "x", &a, &a, None).unwrap_err();
    assert!(matches!(err, WriteError::NotADirectory(_)), "{err}");
    assert!(!dir.exists());
    assert_eq!(std::fs::read_dir(&parent).unwrap().count(), 0, "stray files left");

    assert!(matches!(
        write_diff_images(&parent, "../x", &a, &a, None),
        Err(WriteError::BadName(_))
    ));
    let other = gradient(8, 9);
    assert!(matches!(
        write_diff_images(&parent, "x", &a, &other, None),
        Err(WriteError::Inputs(_))
    ));
    assert_eq!(std::fs::read_dir(&parent).unwrap().count(), 0, "stray files left");
}
