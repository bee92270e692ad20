//! The report: what a comparison measured, as JSON for tools and as a table for people.
//!
//! The JSON field names are the Rust field names below and are stable within a
//! [`REPORT_VERSION`]; the layout is written out in the module docs of [`crate`].

use std::fmt;

use serde::{Deserialize, Serialize};

use super::tolerance::Verdict;

/// The version of the JSON layout; bumped when a field is renamed, removed or changes meaning.
pub const REPORT_VERSION: u32 = 1;

/// The histogram bins of the max-channel difference, as inclusive `(min, max)` ranges.
pub const HISTOGRAM_BINS: [(u8, u8); 10] = [
    (0, 0),
    (1, 1),
    (2, 2),
    (3, 3),
    (4, 7),
    (8, 15),
    (16, 31),
    (32, 63),
    (64, 127),
    (128, 255),
];

/// Everything a comparison of image `a` (reference) with image `b` (test) measured.
///
/// All differences are absolute, in 1/255 steps of the 8-bit values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// The JSON layout version, [`REPORT_VERSION`].
    pub version: u32,
    /// Width of both images.
    pub width: u32,
    /// Height of both images.
    pub height: u32,
    /// `width * height`.
    pub pixel_count: u64,
    /// Pixels whose four channels are all equal.
    pub identical_pixels: u64,
    /// `identical_pixels / pixel_count` (1 for an empty image).
    pub identical_fraction: f64,
    /// Per-channel max and mean absolute difference.
    pub channels: Channels,
    /// Root mean square difference over R, G and B.
    pub rmse: f64,
    /// `20 log10(255 / rmse)` in dB; `None` (JSON `null`) when R, G and B are identical, where
    /// PSNR is infinite.
    pub psnr_db: Option<f64>,
    /// FLIP error statistics of `b` against `a` (RGB; alpha is ignored).
    pub flip: FlipStats,
    /// Coverage mismatches; `None` (JSON `null`) when no coverage images were compared.
    pub coverage: Option<CoverageStats>,
    /// Pixel counts by max-channel difference, in the bins of [`HISTOGRAM_BINS`].
    pub histogram: Vec<HistogramBin>,
    /// The most different pixels: by difference (largest first), then row-major position.
    pub worst: Vec<WorstPixel>,
    /// The tolerance checks and their outcome.
    pub verdict: Verdict,
}

/// Max and mean absolute difference of one channel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ChannelStats {
    /// Largest absolute difference.
    pub max: u8,
    /// Mean absolute difference over all pixels.
    pub mean: f64,
}

/// [`ChannelStats`] for each of R, G, B and A.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Channels {
    /// Red.
    pub r: ChannelStats,
    /// Green.
    pub g: ChannelStats,
    /// Blue.
    pub b: ChannelStats,
    /// Alpha.
    pub a: ChannelStats,
}

impl Channels {
    /// The four channels in order R, G, B, A.
    pub fn all(&self) -> [ChannelStats; 4] {
        [self.r, self.g, self.b, self.a]
    }

    /// The largest max difference of any channel.
    pub fn max(&self) -> u8 {
        self.all().iter().map(|c| c.max).max().unwrap_or(0)
    }

    /// The largest mean difference of any channel.
    pub fn max_mean(&self) -> f64 {
        self.all().iter().map(|c| c.mean).fold(0.0, f64::max)
    }
}

/// FLIP error statistics (0 = identical, 1 = as different as can be).
///
/// Computed by the oracle's own port of NVIDIA's reference implementation, checked to give its
/// numbers. Percentiles are FLIP's weighted ones (what wgpu's image tests and the FLIP tool
/// use): the error at which the errors, smallest first, sum past that fraction of their total.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FlipStats {
    /// Mean FLIP error.
    pub mean: f32,
    /// Weighted median.
    pub p50: f32,
    /// 90th weighted percentile.
    pub p90: f32,
    /// 95th weighted percentile.
    pub p95: f32,
    /// 99th weighted percentile.
    pub p99: f32,
    /// Largest FLIP error.
    pub max: f32,
}

/// Coverage mismatches between the two coverage images.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CoverageStats {
    /// `only_a + only_b + different_ids`.
    pub mismatches: u64,
    /// Pixels (samples, see `samples`) covered in `a` and not in `b`.
    pub only_a: u64,
    /// Pixels (samples) covered in `b` and not in `a`.
    pub only_b: u64,
    /// Pixels (samples) covered in both, by different objects.
    pub different_ids: u64,
    /// What was counted: 1, pixels; 4 or 8, the samples of multisampled images (both sides
    /// have them).
    #[serde(default = "one")]
    pub samples: u32,
    /// The first few mismatches in row-major order.
    pub examples: Vec<CoverageExample>,
    /// Where both sides report triangles: which pixels kept another triangle of the same
    /// object, and the colour differences everywhere else. `None` (JSON `null`) otherwise.
    #[serde(default)]
    pub triangles: Option<TriangleStats>,
}

/// Pixels both sides cover with the same object, by triangle.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TriangleStats {
    /// Pixels covered by the same object on both sides, by different triangles of it (a depth
    /// tie where an object overlaps itself, say): a difference of geometry, not of colour.
    pub different: u64,
    /// The first few of them in row-major order (`a`, `b`: the two triangles).
    pub examples: Vec<CoverageExample>,
    /// Per-channel max and mean over the other pixels (the mean over their count).
    pub same_triangle: Channels,
}

/// The serde default of [`CoverageStats::samples`]: reports without it counted pixels.
fn one() -> u32 {
    1
}

/// One coverage mismatch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct CoverageExample {
    /// Column.
    pub x: u32,
    /// Row (0 = top).
    pub y: u32,
    /// Coverage entry in `a` (0 = not covered, else object id + 1).
    pub a: u32,
    /// Coverage entry in `b`.
    pub b: u32,
}

/// One histogram bin: pixels whose max-channel difference is in `min..=max`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct HistogramBin {
    /// Smallest difference in the bin.
    pub min: u8,
    /// Largest difference in the bin.
    pub max: u8,
    /// Pixels in the bin.
    pub count: u64,
}

/// One of the most different pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct WorstPixel {
    /// Column.
    pub x: u32,
    /// Row (0 = top).
    pub y: u32,
    /// RGBA in `a`.
    pub a: [u8; 4],
    /// RGBA in `b`.
    pub b: [u8; 4],
    /// Max-channel absolute difference.
    pub diff: u8,
}

impl Report {
    /// Whether every tolerance check passed.
    #[inline]
    pub fn passed(&self) -> bool {
        self.verdict.passed
    }

    /// Whether the colour images are bit-identical.
    #[inline]
    pub fn is_identical(&self) -> bool {
        self.identical_pixels == self.pixel_count
    }

    /// The report as pretty-printed JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a Report has no non-string keys or NaN")
    }
}

/// The report's coverage lines: mismatches, then the triangles where both sides report them.
impl fmt::Display for CoverageStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let counted = if self.samples > 1 {
            format!(" in samples ({} a pixel)", self.samples)
        } else {
            String::new()
        };
        write!(
            f,
            "  coverage  {} mismatches{counted} (only a {}, only b {}, different ids {})",
            self.mismatches, self.only_a, self.only_b, self.different_ids
        )?;
        for e in &self.examples {
            write!(f, " ({},{}):{}/{}", e.x, e.y, e.a, e.b)?;
        }
        writeln!(f)?;
        if let Some(t) = &self.triangles {
            let s = &t.same_triangle;
            write!(
                f,
                "  triangles {} pixels kept another triangle of the same object",
                t.different
            )?;
            for e in &t.examples {
                write!(f, " ({},{}):{}/{}", e.x, e.y, e.a, e.b)?;
            }
            writeln!(
                f,
                "; elsewhere max {} {} {} {}, mean {:.4} {:.4} {:.4} {:.4}",
                s.r.max, s.g.max, s.b.max, s.a.max, s.r.mean, s.g.mean, s.b.mean, s.a.mean
            )?;
        }
        Ok(())
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let verdict = if self.passed() { "PASS" } else { "FAIL" };
        writeln!(
            f,
            "oracle report v{}: {}x{}, {} px: {verdict}",
            self.version, self.width, self.height, self.pixel_count
        )?;
        writeln!(
            f,
            "  identical   {} / {} ({:.4}%)",
            self.identical_pixels,
            self.pixel_count,
            self.identical_fraction * 100.0
        )?;
        writeln!(f, "  channel          r        g        b        a")?;
        let [r, g, b, a] = self.channels.all();
        writeln!(f, "  max diff  {:>8} {:>8} {:>8} {:>8}", r.max, g.max, b.max, a.max)?;
        writeln!(
            f,
            "  mean diff {:>8.4} {:>8.4} {:>8.4} {:>8.4}",
            r.mean, g.mean, b.mean, a.mean
        )?;
        let psnr = self
            .psnr_db
            .map_or("inf (identical)".to_owned(), |p| format!("{p:.2} dB"));
        writeln!(f, "  rmse {:.4}   psnr {psnr}", self.rmse)?;
        let fl = &self.flip;
        writeln!(
            f,
            "  flip mean {:.5}  p50 {:.4}  p90 {:.4}  p95 {:.4}  p99 {:.4}  max {:.4}",
            fl.mean, fl.p50, fl.p90, fl.p95, fl.p99, fl.max
        )?;
        if let Some(c) = &self.coverage {
            write!(f, "{c}")?;
        }
        write!(f, "  histogram")?;
        for bin in self.histogram.iter().filter(|b| b.count > 0) {
            match bin.min == bin.max {
                true => write!(f, "  {}: {}", bin.min, bin.count)?,
                false => write!(f, "  {}-{}: {}", bin.min, bin.max, bin.count)?,
            }
        }
        writeln!(f)?;
        const SHOWN: usize = 5;
        for w in self.worst.iter().take(SHOWN) {
            writeln!(
                f,
                "  worst ({:>4},{:>4})  a {:?}  b {:?}  diff {}",
                w.x, w.y, w.a, w.b, w.diff
            )?;
        }
        if self.worst.len() > SHOWN {
            writeln!(f, "  ... {} more worst pixels in the JSON", self.worst.len() - SHOWN)?;
        }
        for c in &self.verdict.checks {
            let op = if c.check.is_minimum() { ">=" } else { "<=" };
            let measured = c.measured.map_or("n/a".to_owned(), |m| format!("{m}"));
            let status = if c.passed { "pass" } else { "FAIL" };
            let name = c.check.to_string();
            writeln!(
                f,
                "  {status} {name:<20} measured {measured:<12} allowed {op} {}",
                c.allowed
            )?;
        }
        Ok(())
    }
}
