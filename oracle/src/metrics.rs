//! The measurements: per-pixel differences, FLIP and coverage.
//!
//! Every function here takes inputs already checked by `check_inputs` (same size, full data).
//! Differences are in 1/255 steps of the stored 8-bit values; a pixel's *difference* is the
//! largest of its four channel differences.

use super::flip;
use super::images::{CoverageImage, Rgba8Image};
use super::report::{
    ChannelStats, Channels, CoverageExample, CoverageStats, FlipStats, HISTOGRAM_BINS, HistogramBin, TriangleStats,
    WorstPixel,
};

/// What one pass over the colour pixels measures.
pub(crate) struct PixelStats {
    pub identical_pixels: u64,
    pub channels: Channels,
    pub rmse: f64,
    pub histogram: Vec<HistogramBin>,
    pub worst: Vec<WorstPixel>,
}

/// Which histogram bin a difference falls into: 0, 1, 2, 3, then powers of two up to 128–255.
#[inline]
pub(crate) fn histogram_bin(diff: u8) -> usize {
    if diff < 4 {
        diff as usize
    } else {
        diff.ilog2() as usize + 2
    }
}

/// One pass over both images: identical pixels, per-channel max and mean, RMSE over RGB, the
/// histogram of the max-channel difference, and the `worst_count` worst pixels.
pub(crate) fn pixel_stats(a: &Rgba8Image, b: &Rgba8Image, worst_count: usize) -> PixelStats {
    let n = a.width as u64 * a.height as u64;
    let mut max = [0u8; 4];
    let mut sum = [0u64; 4];
    let mut sum_sq_rgb = 0u64;
    let mut counts = [0u64; HISTOGRAM_BINS.len()];
    // (difference, pixel index) of every differing pixel; sorted below.
    let mut differing: Vec<(u8, usize)> = Vec::new();

    for (i, (pa, pb)) in a.data.chunks_exact(4).zip(b.data.chunks_exact(4)).enumerate() {
        let mut pixel_max = 0u8;
        for c in 0..4 {
            let d = pa[c].abs_diff(pb[c]);
            max[c] = max[c].max(d);
            sum[c] += d as u64;
            if c < 3 {
                sum_sq_rgb += d as u64 * d as u64;
            }
            pixel_max = pixel_max.max(d);
        }
        counts[histogram_bin(pixel_max)] += 1;
        if pixel_max > 0 {
            differing.push((pixel_max, i));
        }
    }

    // Worst first; ties by position (row-major), so the order never depends on the sort.
    let key = |&(d, i): &(u8, usize)| (std::cmp::Reverse(d), i);
    if differing.len() > worst_count && worst_count > 0 {
        differing.select_nth_unstable_by_key(worst_count - 1, key);
    }
    differing.truncate(worst_count);
    differing.sort_unstable_by_key(key);
    let worst = differing
        .into_iter()
        .map(|(diff, i)| WorstPixel {
            x: (i % a.width as usize) as u32,
            y: (i / a.width as usize) as u32,
            a: a.data[i * 4..i * 4 + 4].try_into().expect("4 bytes"),
            b: b.data[i * 4..i * 4 + 4].try_into().expect("4 bytes"),
            diff,
        })
        .collect();

    let mean = |c: usize| {
        if n == 0 { 0.0 } else { sum[c] as f64 / n as f64 }
    };
    let stats = |c: usize| ChannelStats {
        max: max[c],
        mean: mean(c),
    };
    PixelStats {
        identical_pixels: counts[0],
        channels: Channels {
            r: stats(0),
            g: stats(1),
            b: stats(2),
            a: stats(3),
        },
        rmse: if n == 0 {
            0.0
        } else {
            (sum_sq_rgb as f64 / (3 * n) as f64).sqrt()
        },
        histogram: HISTOGRAM_BINS
            .iter()
            .zip(counts)
            .map(|(&(min, max), count)| HistogramBin { min, max, count })
            .collect(),
        worst,
    }
}

/// The FLIP error map of `b` (test) against `a` (reference), RGB only, one error a pixel in
/// row-major order; `None` for an empty image.
pub(crate) fn flip_error_map(a: &Rgba8Image, b: &Rgba8Image) -> Option<Vec<f32>> {
    if a.width == 0 || a.height == 0 {
        return None;
    }
    let (w, h, ppd) = (a.width as usize, a.height as usize, flip::DEFAULT_PIXELS_PER_DEGREE);
    Some(flip::error_map(&a.to_rgb(), &b.to_rgb(), w, h, ppd))
}

/// FLIP's error map of `b` against `a`, and its weighted percentiles.
pub(crate) struct Flip {
    values: Vec<f32>,
    percentiles: flip::WeightedPercentiles,
}

impl Flip {
    /// Runs FLIP; `None` for an empty image.
    pub(crate) fn new(a: &Rgba8Image, b: &Rgba8Image) -> Option<Self> {
        let values = flip_error_map(a, b)?;
        Some(Self {
            percentiles: flip::WeightedPercentiles::new(&values),
            values,
        })
    }

    /// The weighted percentile `p` (0..=1), as wgpu's image tests and the FLIP tool read it:
    /// the error at which the errors, smallest first, sum past the fraction `p` of their total.
    pub(crate) fn percentile(&self, p: f32) -> f32 {
        self.percentiles.get(p)
    }

    /// Mean, percentiles and max, the mean summed in `f64`.
    pub(crate) fn stats(&self) -> FlipStats {
        let sum: f64 = self.values.iter().map(|&v| v as f64).sum();
        FlipStats {
            mean: (sum / self.values.len() as f64) as f32,
            p50: self.percentile(0.50),
            p90: self.percentile(0.90),
            p95: self.percentile(0.95),
            p99: self.percentile(0.99),
            max: self.values.iter().copied().fold(0.0, f32::max),
        }
    }
}

/// Coverage mismatches: pixels (samples, where both images have the same samples a pixel)
/// covered in only one image, or by different objects; the first `example_count` of them in
/// row-major order, at their pixels.
pub(crate) fn coverage_stats(a: &CoverageImage, b: &CoverageImage, example_count: usize) -> CoverageStats {
    let mut s = CoverageStats {
        samples: 1,
        ..CoverageStats::default()
    };
    let pixels = a.ids.len().max(1);
    let per_sample =
        !a.samples.is_empty() && a.samples.len() == b.samples.len() && a.samples.len().is_multiple_of(pixels);
    let (ids_a, ids_b) = match per_sample {
        true => {
            s.samples = (a.samples.len() / pixels) as u32;
            (&a.samples, &b.samples)
        }
        false => (&a.ids, &b.ids),
    };
    let n = s.samples as usize;
    for (k, (&ia, &ib)) in ids_a.iter().zip(ids_b).enumerate() {
        let i = k / n;
        if ia == ib {
            continue;
        }
        match (ia, ib) {
            (_, 0) => s.only_a += 1,
            (0, _) => s.only_b += 1,
            _ => s.different_ids += 1,
        }
        if s.examples.len() < example_count {
            let (x, y) = ((i % a.width as usize) as u32, (i / a.width as usize) as u32);
            s.examples.push(CoverageExample { x, y, a: ia, b: ib });
        }
    }
    s.mismatches = s.only_a + s.only_b + s.different_ids;
    s
}

/// Where both coverage images report triangles: the pixels both cover with the same object but
/// different triangles (the first `example_count` of them), and the per-channel differences of
/// `a` and `b` over all other pixels. `None` when either lacks triangles.
pub(crate) fn triangle_stats(
    (a, ca): (&Rgba8Image, &CoverageImage),
    (b, cb): (&Rgba8Image, &CoverageImage),
    example_count: usize,
) -> Option<TriangleStats> {
    let n = ca.ids.len();
    if ca.primitives.len() != n || cb.primitives.len() != n {
        return None;
    }
    let mut t = TriangleStats::default();
    let (mut max, mut sum, mut count) = ([0u8; 4], [0u64; 4], 0u64);
    for i in 0..n {
        let (pa, pb) = (ca.primitives[i], cb.primitives[i]);
        if ca.ids[i] == cb.ids[i] && ca.ids[i] != 0 && pa != pb {
            t.different += 1;
            if t.examples.len() < example_count {
                let (x, y) = ((i % ca.width as usize) as u32, (i / ca.width as usize) as u32);
                t.examples.push(CoverageExample { x, y, a: pa, b: pb });
            }
            continue;
        }
        count += 1;
        for c in 0..4 {
            let d = a.data[4 * i + c].abs_diff(b.data[4 * i + c]);
            max[c] = max[c].max(d);
            sum[c] += u64::from(d);
        }
    }
    let stats = |c: usize| ChannelStats {
        max: max[c],
        mean: if count == 0 { 0.0 } else { sum[c] as f64 / count as f64 },
    };
    t.same_triangle = Channels {
        r: stats(0),
        g: stats(1),
        b: stats(2),
        a: stats(3),
    };
    Some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn multisampled_coverage_is_counted_per_sample() {
        // Two pixels of 4 samples: pixel 0 agrees at sample 0 (its `ids`) but not at samples 2
        // and 3; pixel 1 differs at sample 1 only.
        let image = |ids: Vec<u32>, samples: Vec<u32>| CoverageImage {
            width: 2,
            height: 1,
            ids,
            primitives: Vec::new(),
            samples,
        };
        let a = image(vec![1, 2], vec![1, 1, 1, 1, 2, 2, 2, 2]);
        let b = image(vec![1, 2], vec![1, 1, 0, 3, 2, 0, 2, 2]);
        let s = coverage_stats(&a, &b, 8);
        assert_eq!((s.samples, s.mismatches, s.only_a, s.different_ids), (4, 3, 2, 1));
        assert_eq!(s.examples.iter().map(|e| e.x).collect::<Vec<_>>(), [0, 0, 1]);
        // Without samples on one side, pixels are counted.
        let s = coverage_stats(&a, &image(vec![1, 2], Vec::new()), 8);
        assert_eq!((s.samples, s.mismatches), (1, 0));
    }

    /// A pixel where the same object kept another triangle is counted apart, and left out of
    /// the colour differences measured over the rest.
    #[test]
    fn triangle_stats_separate_other_triangles() {
        let image = |data: Vec<u8>| Rgba8Image {
            width: 2,
            height: 2,
            data,
        };
        let a = image(vec![10, 10, 10, 255, 20, 20, 20, 255, 0, 0, 0, 255, 5, 5, 5, 255]);
        let b = image(vec![12, 10, 10, 255, 200, 20, 20, 255, 0, 0, 0, 255, 5, 5, 6, 255]);
        let coverage = |primitives: Vec<u32>| CoverageImage {
            width: 2,
            height: 2,
            ids: vec![1, 1, 0, 2],
            primitives,
            samples: Vec::new(),
        };
        let (ca, cb) = (coverage(vec![4, 5, 0, 9]), coverage(vec![4, 6, 7, 9]));
        let t = triangle_stats((&a, &ca), (&b, &cb), 8).expect("both report triangles");
        // Pixel 1: the same object, triangles 5 and 6. Pixel 2 is uncovered on both sides (its
        // triangle entries are meaningless there).
        assert_eq!(t.different, 1);
        assert_eq!(t.examples, vec![CoverageExample { x: 1, y: 0, a: 5, b: 6 }]);
        assert_eq!((t.same_triangle.r.max, t.same_triangle.b.max), (2, 1));
        assert!((t.same_triangle.r.mean - 2.0 / 3.0).abs() < 1e-12);
        let without = CoverageImage {
            primitives: Vec::new(),
            ..ca.clone()
        };
        assert_eq!(triangle_stats((&a, &without), (&b, &cb), 8), None);
    }

    #[test]
    fn histogram_bins_match_their_bounds() {
        for d in 0..=255u8 {
            let (min, max) = HISTOGRAM_BINS[histogram_bin(d)];
            assert!(min <= d && d <= max, "{d} in bin {min}..={max}");
        }
    }

    #[test]
    fn worst_is_sorted_by_difference_then_position() {
        let a = Rgba8Image::filled(4, 1, [0; 4]);
        let mut b = a.clone();
        b.set_pixel(0, 0, [1, 0, 0, 0]);
        b.set_pixel(1, 0, [5, 0, 0, 0]);
        b.set_pixel(2, 0, [0, 0, 5, 0]);
        b.set_pixel(3, 0, [0, 9, 0, 0]);
        let s = pixel_stats(&a, &b, 3);
        let got: Vec<_> = s.worst.iter().map(|w| (w.x, w.diff)).collect();
        assert_eq!(got, [(3, 9), (1, 5), (2, 5)]);
        assert!(pixel_stats(&a, &b, 0).worst.is_empty());
    }
}
