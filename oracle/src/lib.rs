//! # The oracle's image comparison: two images in, a report out
//!
//! The oracle renders a scene twice — prism's CPU pipeline (image `a`, the reference) and the
//! GPU (image `b`, the test) — and this module says how far apart the two results are, where,
//! and whether that is within the scene's [`Tolerance`]. It knows nothing of the renderers.
//!
//! - [`images`]: the inputs ([`Rgba8Image`], [`CoverageImage`]) and the diff PNGs
//!   ([`write_diff_images`]).
//! - [`metrics`]: per-pixel differences, NVIDIA FLIP (the oracle's own port of NVIDIA's reference
//!   implementation, checked to give its numbers), coverage mismatches.
//! - [`tolerance`]: the checks a comparison must pass, and their TOML format.
//! - [`report`]: the [`Report`], its JSON and its table.
//!
//! ## The JSON report (version 1)
//!
//! All differences are absolute, in 1/255 steps. A pixel's *difference* is the largest of its
//! four channel differences; *identical* means all four channels equal.
//!
//! ```text
//! {
//!   "version": 1,
//!   "width": 64, "height": 48, "pixel_count": 3072,
//!   "identical_pixels": 3071, "identical_fraction": 0.99967,
//!   "channels": { "r": { "max": 10, "mean": 0.0033 }, "g": {..}, "b": {..}, "a": {..} },
//!   "rmse": 0.36,                  // over R, G, B
//!   "psnr_db": 57.0,               // null when R, G, B are identical (PSNR is infinite)
//!   "flip": { "mean": 0.0001, "p50": 0, "p90": 0, "p95": 0, "p99": 0, "max": 0.2 },
//!   "coverage": null | { "mismatches": 12, "only_a": 4, "only_b": 4, "different_ids": 4,
//!                        "samples": 1,     // what was counted: 1 pixels, 4 or 8 samples
//!                        "examples": [ { "x": 2, "y": 3, "a": 1, "b": 0 }, .. ],
//!                        "triangles": null | { "different": 3,    // same object, other triangle
//!                                              "examples": [ { "x", "y", "a", "b" }, .. ],
//!                                              "same_triangle": { "r": {..}, .. } } },
//!   "histogram": [ { "min": 0, "max": 0, "count": 3071 }, { "min": 1, "max": 1, .. }, ..
//!                  { "min": 128, "max": 255, "count": 0 } ],      // always 10 bins
//!   "worst": [ { "x": 3, "y": 4, "a": [r,g,b,a], "b": [r,g,b,a], "diff": 10 }, .. ],
//!   "verdict": { "passed": true,
//!                "checks": [ { "check": { "kind": "flip-mean", "value": 0.015 },
//!                              "measured": 0.0001, "allowed": 0.015, "passed": true } ] }
//! }
//! ```
//!
//! `worst` is sorted by difference (largest first), then row-major position, and holds only
//! differing pixels. `measured` is `null` for a check that could not be measured (a
//! `coverage-mismatches` check without coverage images), and such a check fails.

mod flip;
pub mod images;
pub mod metrics;
pub mod report;
pub mod tolerance;

use std::fmt;

pub use images::{CoverageImage, DIFF_AMPLIFY, DiffImages, Rgba8Image, WriteError, write_diff_images};
pub use report::{
    ChannelStats, Channels, CoverageExample, CoverageStats, FlipStats, HISTOGRAM_BINS, HistogramBin, REPORT_VERSION,
    Report, TriangleStats, WorstPixel,
};
pub use tolerance::{Check, CheckResult, Tolerance, Verdict};

/// Why two images could not be compared.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CompareError {
    /// Two of the images have different sizes.
    SizeMismatch {
        /// Which image is the first (`"a"`, `"coverage a"`, ...).
        first: &'static str,
        /// Its width and height.
        first_size: (u32, u32),
        /// Which image is the second.
        second: &'static str,
        /// Its width and height.
        second_size: (u32, u32),
    },
    /// An image's buffer does not hold `width * height` pixels.
    DataLength {
        /// Which image.
        image: &'static str,
        /// Its width and height.
        size: (u32, u32),
        /// The buffer length it should have (bytes for colour, entries for coverage).
        expected: usize,
        /// The buffer length it has.
        actual: usize,
    },
}

impl fmt::Display for CompareError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::SizeMismatch {
                first,
                first_size: (w1, h1),
                second,
                second_size: (w2, h2),
            } => {
                write!(f, "image sizes differ: {first} is {w1}x{h1}, {second} is {w2}x{h2}")
            }
            Self::DataLength {
                image,
                size: (w, h),
                expected,
                actual,
            } => {
                write!(f, "image {image} is {w}x{h} and needs {expected} values, has {actual}")
            }
        }
    }
}

impl std::error::Error for CompareError {}

/// How much detail a report carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// How many pixels `worst` lists (default 16).
    pub worst: usize,
    /// How many coverage mismatches `coverage.examples` lists (default 8).
    pub coverage_examples: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            worst: 16,
            coverage_examples: 8,
        }
    }
}

/// Compares `b` (test, e.g. the GPU's output) against `a` (reference, prism's output) and
/// judges the result by `tolerance`.
///
/// Fails, without panicking, when the sizes differ or a buffer is the wrong length.
///
/// # Example: a GPU test asserting that its output matches prism
///
/// ```rust
/// use prism_oracle::{compare, Check, Rgba8Image, Tolerance};
///
/// // prism's reference render, and the GPU's render of the same scene (here: one pixel off).
/// let reference = Rgba8Image::filled(32, 32, [200, 40, 40, 255]);
/// let mut gpu = reference.clone();
/// gpu.set_pixel(5, 7, [201, 40, 40, 255]);
///
/// let tolerance = Tolerance::new(vec![Check::FlipMean(0.015), Check::MaxDiff(2)]);
/// let report = compare(&reference, &gpu, &tolerance)?;
/// assert!(report.passed(), "GPU output differs from prism's reference:\n{report}");
/// assert_eq!((report.worst[0].x, report.worst[0].y), (5, 7));
/// # Ok::<(), prism_oracle::CompareError>(())
/// ```
pub fn compare(a: &Rgba8Image, b: &Rgba8Image, tolerance: &Tolerance) -> Result<Report, CompareError> {
    compare_with(a, b, None, tolerance, &Options::default())
}

/// [`compare`], plus the coverage images of `a` and `b`, which fill `Report::coverage`.
pub fn compare_with_coverage(
    a: &Rgba8Image,
    b: &Rgba8Image,
    coverage_a: &CoverageImage,
    coverage_b: &CoverageImage,
    tolerance: &Tolerance,
) -> Result<Report, CompareError> {
    compare_with(a, b, Some((coverage_a, coverage_b)), tolerance, &Options::default())
}

/// The general form of [`compare`]: optional coverage images and [`Options`].
pub fn compare_with(
    a: &Rgba8Image,
    b: &Rgba8Image,
    coverage: Option<(&CoverageImage, &CoverageImage)>,
    tolerance: &Tolerance,
    options: &Options,
) -> Result<Report, CompareError> {
    check_inputs(a, b, coverage)?;
    let pixels = metrics::pixel_stats(a, b, options.worst);
    let flip_map = metrics::Flip::new(a, b);
    let flip = flip_map.as_ref().map(|f| f.stats()).unwrap_or_default();
    let coverage = coverage.map(|(ca, cb)| {
        let mut stats = metrics::coverage_stats(ca, cb, options.coverage_examples);
        stats.triangles = metrics::triangle_stats((a, ca), (b, cb), options.coverage_examples);
        stats
    });

    let pixel_count = a.width as u64 * a.height as u64;
    let identical_fraction = match pixel_count {
        0 => 1.0,
        n => pixels.identical_pixels as f64 / n as f64,
    };
    let verdict = Verdict::evaluate(tolerance, |check| match *check {
        Check::FlipMean(_) => Some(flip.mean as f64),
        Check::FlipPercentile { percentile, .. } => {
            Some(flip_map.as_ref().map_or(0.0, |f| f.percentile(percentile)) as f64)
        }
        Check::MaxDiff(_) => Some(pixels.channels.max() as f64),
        Check::MeanDiff(_) => Some(pixels.channels.max_mean()),
        Check::CoverageMismatches(_) => coverage.as_ref().map(|c| c.mismatches as f64),
        Check::IdenticalFraction(_) => Some(identical_fraction),
    });

    Ok(Report {
        version: REPORT_VERSION,
        width: a.width,
        height: a.height,
        pixel_count,
        identical_pixels: pixels.identical_pixels,
        identical_fraction,
        channels: pixels.channels,
        rmse: pixels.rmse,
        psnr_db: (pixels.rmse > 0.0).then(|| 20.0 * (255.0 / pixels.rmse).log10()),
        flip,
        coverage,
        histogram: pixels.histogram,
        worst: pixels.worst,
        verdict,
    })
}

/// Checks that all images have one size and full buffers.
pub(crate) fn check_inputs(
    a: &Rgba8Image,
    b: &Rgba8Image,
    coverage: Option<(&CoverageImage, &CoverageImage)>,
) -> Result<(), CompareError> {
    let size_a = (a.width, a.height);
    let same = |second: &'static str, second_size: (u32, u32)| {
        if second_size == size_a {
            Ok(())
        } else {
            Err(CompareError::SizeMismatch {
                first: "a",
                first_size: size_a,
                second,
                second_size,
            })
        }
    };
    let length = |image: &'static str, size: (u32, u32), per_pixel: usize, actual: usize| {
        let expected = size.0 as usize * size.1 as usize * per_pixel;
        match expected == actual {
            true => Ok(()),
            false => Err(CompareError::DataLength {
                image,
                size,
                expected,
                actual,
            }),
        }
    };
    same("b", (b.width, b.height))?;
    length("a", size_a, 4, a.data.len())?;
    length("b", size_a, 4, b.data.len())?;
    if let Some((ca, cb)) = coverage {
        same("coverage a", (ca.width, ca.height))?;
        same("coverage b", (cb.width, cb.height))?;
        length("coverage a", size_a, 1, ca.ids.len())?;
        length("coverage b", size_a, 1, cb.ids.len())?;
    }
    Ok(())
}
