//! Multisampling (GL 4.6 §14.3.1): coverage and depth per sample, the colour shaded once per
//! pixel, and the resolve.
//!
//! A multisampled framebuffer ([`crate::Framebuffer::with_samples`]) has 4 or 8 samples per
//! pixel at the standard positions of Vulkan and Direct3D ([`positions`]), the ones wgpu's
//! drivers use. A triangle covers a sample when the sample's position satisfies its three edge
//! functions, the same exact integer test and fill rule as a pixel centre in single-sample
//! rasterization (the positions are multiples of 1/16 pixel, exact in the 1/256 sub-pixel grid).
//!
//! Per pixel with at least one covered sample, in the tile's order:
//! 1. depth is the triangle's depth plane at each covered sample's position;
//! 2. the early depth test runs per sample; the fragment is shaded only if some sample passed;
//! 3. the fragment shader runs once, with the varyings at the pixel centre (GL's interpolation
//!    without the `centroid` qualifier, which evaluates them there even where the centre itself
//!    is outside the triangle), or with [`crate::State::centroid`] at the first covered sample
//!    of a pixel not fully covered ([`interpolation_offset`]);
//! 4. its colour is blended into and stored at each covered sample that passed, with its depth
//!    and coverage id.
//!
//! The image read back is the resolve: per pixel the mean of its samples ([`resolve_unorm8`],
//! [`resolve_f32`]).

use glam::Vec4;

use crate::raster::EdgeWalk;
use crate::setup::{Edge, ONE, SUBPIXEL_BITS};

/// The standard 4-sample positions in sixteenths of a pixel, `(x, y)` in GL's window
/// orientation (y up): Vulkan's `(0.375, 0.125), (0.875, 0.375), (0.125, 0.625),
/// (0.625, 0.875)` are given from the top of the pixel (its framebuffer rows run down), so
/// `y` here is `16 - 16·y_vulkan`, the same points once the image is read top row first.
pub const POSITIONS_4: [[u8; 2]; 4] = [[6, 14], [14, 10], [2, 6], [10, 2]];

/// The standard 8-sample positions, as [`POSITIONS_4`]: Vulkan's `(9,5), (7,11), (13,9),
/// (5,3), (3,13), (1,7), (11,15), (15,1)` sixteenths with `y` flipped.
pub const POSITIONS_8: [[u8; 2]; 8] = [[9, 11], [7, 5], [13, 7], [5, 13], [3, 3], [1, 9], [11, 1], [15, 15]];

/// The pixel centre, the one "sample" of a single-sampled framebuffer.
pub const POSITIONS_1: [[u8; 2]; 1] = [[8, 8]];

/// The sample positions of `samples` samples per pixel (1, 4 or 8); `None` for another count.
pub fn positions(samples: usize) -> Option<&'static [[u8; 2]]> {
    match samples {
        1 => Some(&POSITIONS_1),
        4 => Some(&POSITIONS_4),
        8 => Some(&POSITIONS_8),
        _ => None,
    }
}

/// A position's offset from the pixel centre in pixels, exactly (`(p - 8) / 16`).
#[inline]
pub fn offset_from_centre([x, y]: [u8; 2]) -> (f32, f32) {
    ((f32::from(x) - 8.0) / 16.0, (f32::from(y) - 8.0) / 16.0)
}

/// Where a pixel's varyings are interpolated, as an offset from its centre in pixels: `(0, 0)`,
/// or with `centroid` (GLSL's qualifier) and the pixel not fully covered (`mask` short of all
/// of `positions`), its first covered sample. GL asks only for a point inside both the pixel
/// and the triangle; this is the rule Mesa's llvmpipe and lavapipe follow (measured against
/// lavapipe: docs/oracle.md). Exact: the positions are sixteenths.
#[inline]
pub fn interpolation_offset(centroid: bool, (mask, positions): (u32, &[[u8; 2]])) -> (f32, f32) {
    if !centroid || mask == (1 << positions.len()) - 1 {
        return (0.0, 0.0);
    }
    offset_from_centre(positions[mask.trailing_zeros() as usize])
}

/// The samples of a sample mask (bit `s` for sample `s`), lowest first.
#[inline(always)]
pub fn samples_of(mut mask: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (mask != 0).then(|| {
            let s = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            s
        })
    })
}

/// The samples of window pixel `(x, y)` inside the triangle with (fill-rule biased) `edges`,
/// as a bit mask (bit `s` for `positions[s]`): `E(p) ≥ 0` for all three edges at each position
/// `p`, in the snapped sub-pixel grid, exactly.
#[inline]
pub fn covered(edges: &[Edge; 3], x: i32, y: i32, positions: &[[u8; 2]]) -> u32 {
    const SIXTEENTH: i64 = ONE / 16;
    let (px, py) = (i64::from(x) << SUBPIXEL_BITS, i64::from(y) << SUBPIXEL_BITS);
    let mut mask = 0;
    for (s, &[sx, sy]) in positions.iter().enumerate() {
        let (qx, qy) = (px + i64::from(sx) * SIXTEENTH, py + i64::from(sy) * SIXTEENTH);
        if edges.iter().all(|e| e.at(qx, qy) >= 0) {
            mask |= 1 << s;
        }
    }
    mask
}

/// Per sample `s`, the pixels `[lo, hi)` of row `y` within `[x0, x1)` whose sample `s` the
/// triangle with `edges` covers: [`covered`]'s test solved for `x`, one exact floor division
/// per edge and sample (a row's samples at one height cut a convex triangle in one interval).
/// Pixel `x` of the row has sample `s` covered exactly when `lo ≤ x < hi`; the entries past
/// `positions` are `(0, 0)`, empty.
#[inline]
pub fn row_spans(edges: &[Edge; 3], y: i32, (x0, x1): (i32, i32), positions: &[[u8; 2]]) -> [(i32, i32); 8] {
    let mut out = [(0, 0); 8];
    for (span, &position) in out.iter_mut().zip(positions) {
        let (mut lo, mut hi) = (i64::from(x0), i64::from(x1));
        for e in edges {
            // E = a·ONE·x + r ≥ 0 at the sample of pixel x.
            let r = at_sample(e, y, position);
            let d = e.a * ONE;
            match d.signum() {
                1 => lo = lo.max(-r.div_euclid(d)),
                -1 => hi = hi.min(r.div_euclid(-d) + 1),
                _ if r < 0 => hi = lo,
                _ => {}
            }
        }
        *span = (lo as i32, hi.max(lo) as i32);
    }
    out
}

/// Edge `e`'s function at sample `[sx, sy]` (sixteenths of a pixel) of pixel 0 of row `y`: at
/// that sample of pixel `x` it is `a·ONE·x` more.
#[inline(always)]
fn at_sample(e: &Edge, y: i32, [sx, sy]: [u8; 2]) -> i64 {
    const SIXTEENTH: i64 = ONE / 16;
    let qy = (i64::from(y) << SUBPIXEL_BITS) + i64::from(sy) * SIXTEENTH;
    e.b * qy + e.c + e.a * i64::from(sx) * SIXTEENTH
}

/// [`row_spans`] of successive rows, from row `y0` up, without a division per row: each sloped
/// edge's bound at each sample walked as the single-sample spans walk theirs ([`EdgeWalk`],
/// `floor(r / |a·ONE|)` stepped by `b·ONE` in exact integers), a horizontal edge's value
/// stepped by `b·ONE`. Row for row the spans of [`row_spans`], which tests check.
pub struct SampleRows {
    edges: [[SampleEdge; 3]; 8],
    samples: usize,
    x: (i64, i64),
}

/// One edge at one sample: which bound it is and its walk, or a horizontal edge's value.
#[derive(Clone, Copy)]
enum SampleEdge {
    /// `a > 0`: pixels from `-floor(r / d)`.
    Left(EdgeWalk),
    /// `a < 0`: pixels below `floor(r / d) + 1`.
    Right(EdgeWalk),
    /// `a = 0` (a horizontal edge): all pixels of the row or none, as `r ≥ 0`.
    Horizontal { r: i64, dr: i64 },
}

impl SampleRows {
    /// The rows from `y0` up of the triangle with `edges`, within `[x0, x1)`.
    pub fn new(edges: &[Edge; 3], y0: i32, (x0, x1): (i32, i32), positions: &[[u8; 2]]) -> Self {
        let unused = SampleEdge::Horizontal { r: 0, dr: 0 };
        let mut out = [[unused; 3]; 8];
        for (walks, &position) in out.iter_mut().zip(positions) {
            for (w, e) in walks.iter_mut().zip(edges) {
                let r = at_sample(e, y0, position);
                *w = match e.a.signum() {
                    1 => SampleEdge::Left(EdgeWalk::from_value(e, r)),
                    -1 => SampleEdge::Right(EdgeWalk::from_value(e, r)),
                    _ => SampleEdge::Horizontal { r, dr: e.b * ONE },
                };
            }
        }
        SampleRows {
            edges: out,
            samples: positions.len(),
            x: (i64::from(x0), i64::from(x1)),
        }
    }

    /// The current row's spans, as [`row_spans`] gives them; then moves a row up.
    #[inline(always)]
    pub fn next_row(&mut self) -> [(i32, i32); 8] {
        let mut out = [(0, 0); 8];
        for (span, walks) in out.iter_mut().zip(&mut self.edges).take(self.samples) {
            let (mut lo, mut hi) = self.x;
            for w in walks.iter_mut() {
                match w {
                    SampleEdge::Left(walk) => {
                        lo = lo.max(-walk.quotient());
                        walk.step();
                    }
                    SampleEdge::Right(walk) => {
                        hi = hi.min(walk.quotient() + 1);
                        walk.step();
                    }
                    SampleEdge::Horizontal { r, dr } => {
                        if *r < 0 {
                            hi = lo;
                        }
                        *r += *dr;
                    }
                }
            }
            *span = (lo as i32, hi.max(lo) as i32);
        }
        out
    }
}

/// One row's samples' spans ([`row_spans`]) as the per-pixel loops read them: the pixels some
/// sample covers, and each pixel's mask, found at once in the row's middle, where every sample
/// is covered.
pub struct RowCover {
    spans: [(i32, i32); 8],
    /// The first pixel with a covered sample (`i32::MAX` when none is).
    pub from: i32,
    /// One past the last pixel with a covered sample (`i32::MIN` when none is).
    pub to: i32,
    /// Pixels `[inner.0, inner.1)` have every sample covered.
    inner: (i32, i32),
    all: u32,
}

impl RowCover {
    /// The cover of a row whose first `samples` spans are `spans` (the rest empty at 0).
    #[inline(always)]
    pub fn new(spans: [(i32, i32); 8], samples: usize) -> Self {
        let (mut from, mut to, mut inner) = (i32::MAX, i32::MIN, (i32::MIN, i32::MAX));
        for &(lo, hi) in &spans[..samples] {
            if lo < hi {
                (from, to) = (from.min(lo), to.max(hi));
            }
            inner = (inner.0.max(lo), inner.1.min(hi));
        }
        RowCover {
            spans,
            from,
            to,
            inner,
            all: (1 << samples) - 1,
        }
    }

    /// The covered samples of pixel `x` (bit `s` for sample `s`).
    #[inline(always)]
    pub fn mask(&self, x: i32) -> u32 {
        if self.inner.0 <= x && x < self.inner.1 {
            return self.all;
        }
        let s = &self.spans;
        (0..8).fold(0, |m, k| m | (u32::from((s[k].0 <= x) & (x < s[k].1)) << k))
    }
}

/// The resolve of one RGBA8 pixel's samples: per channel the mean of the stored bytes,
/// rounded to nearest with halves up, `(Σ b + n/2) / n` in integers (the samples' unorm
/// values averaged and converted back by GL's rule, without the float round trip).
pub fn resolve_unorm8(samples: impl Iterator<Item = [u8; 4]>) -> [u8; 4] {
    let (mut sum, mut n) = ([0u32; 4], 0u32);
    for b in samples {
        for (s, b) in sum.iter_mut().zip(b) {
            *s += u32::from(b);
        }
        n += 1;
    }
    sum.map(|s| ((s + n / 2) / n.max(1)) as u8)
}

/// The resolve of one float pixel's samples: their mean, summed in sample order.
pub fn resolve_f32(samples: impl Iterator<Item = Vec4>) -> Vec4 {
    let (mut sum, mut n) = (Vec4::ZERO, 0u32);
    for v in samples {
        sum += v;
        n += 1;
    }
    sum / n.max(1) as f32
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::tests::edges_of;

    #[test]
    fn samples_of_lists_the_set_bits_lowest_first() {
        let masks = (0..=0xffffu32).chain([0x8000_0000, 0xffff_ffff, 0x8000_0001, 0xdead_beef]);
        for mask in masks {
            let expected: Vec<usize> = (0..32).filter(|s| mask & (1 << s) != 0).collect();
            assert_eq!(samples_of(mask).collect::<Vec<_>>(), expected, "{mask:#x}");
        }
    }

    #[test]
    fn positions_are_distinct_inside_the_pixel_and_centred_on_average() {
        for n in [1, 4, 8] {
            let p = positions(n).unwrap();
            assert_eq!(p.len(), n);
            let mut seen = std::collections::HashSet::new();
            for &[x, y] in p {
                assert!((1..16).contains(&x) && (1..16).contains(&y));
                assert!(seen.insert((x, y)));
            }
            // Each standard pattern has its mean at the centre.
            let mean = p
                .iter()
                .fold((0u32, 0u32), |a, &[x, y]| (a.0 + u32::from(x), a.1 + u32::from(y)));
            assert_eq!((mean.0, mean.1), (8 * n as u32, 8 * n as u32));
            // One sample per row and per column of the pattern's grid (n-rooks).
            let xs: std::collections::HashSet<u8> = p.iter().map(|q| q[0]).collect();
            let ys: std::collections::HashSet<u8> = p.iter().map(|q| q[1]).collect();
            assert_eq!((xs.len(), ys.len()), (n, n));
        }
        assert!(positions(2).is_none() && positions(0).is_none() && positions(16).is_none());
    }

    /// Row spans and their masks ([`RowCover`]) against the per-sample test at every pixel, and
    /// the walked rows against the spans, on random triangles: slivers, horizontal and vertical
    /// edges, vertices on sample positions, far vertices (nearly horizontal edges with huge
    /// intercepts), both windings, every bias, at 4 and 8 samples.
    #[test]
    fn row_spans_and_their_walk_are_the_per_sample_test() {
        let mut bits = crate::xorshift(0x9e37_79b9_7f4a_7c15);
        let mut next = move |n: i64| (bits() % n as u64) as i64;
        let (mut rows, mut covered_samples) = (0, 0u64);
        for t in 0..3000 {
            let samples = if t % 2 == 0 { 4 } else { 8 };
            let pattern = positions(samples).unwrap();
            let mut v = [(0, 0); 3];
            for p in &mut v {
                *p = match next(4) {
                    // On a sample position of a pixel near the box.
                    0 => {
                        let [sx, sy] = pattern[next(samples as i64) as usize];
                        (
                            (8 + next(24)) * ONE + i64::from(sx) * ONE / 16,
                            (8 + next(24)) * ONE + i64::from(sy) * ONE / 16,
                        )
                    }
                    // Far away, at sub-pixel precision.
                    1 if t % 5 == 0 => (next(1 << 30) - (1 << 29), next(1 << 30) - (1 << 29)),
                    _ => (8 * ONE + next(24 * ONE), 8 * ONE + next(24 * ONE)),
                };
            }
            match t % 7 {
                // A horizontal or a vertical edge.
                0 => v[1].1 = v[0].1,
                1 => v[1].0 = v[0].0,
                _ => {}
            }
            let bias = [next(2), next(2), next(2)];
            let edges = edges_of(v, bias);
            let (x0, x1) = (next(8) as i32 + 4, 36 + next(8) as i32);
            let y0 = next(8) as i32 + 4;
            let mut walk = SampleRows::new(&edges, y0, (x0, x1), pattern);
            for y in y0..40 {
                let spans = row_spans(&edges, y, (x0, x1), pattern);
                assert_eq!(walk.next_row(), spans, "triangle {t} {v:?}, row {y}");
                assert!(spans[samples..].iter().all(|&s| s == (0, 0)));
                let cover = RowCover::new(spans, samples);
                for x in x0 - 2..x1 + 2 {
                    let inside = (x0..x1).contains(&x);
                    let expect = if inside { covered(&edges, x, y, pattern) } else { 0 };
                    let got = (0..samples).fold(0, |m, s| m | (u32::from(spans[s].0 <= x && x < spans[s].1) << s));
                    assert_eq!(got, expect, "triangle {t} {v:?}, pixel ({x}, {y})");
                    assert_eq!(cover.mask(x), got, "triangle {t} {v:?}, pixel ({x}, {y})");
                    assert!(got == 0 || (cover.from..cover.to).contains(&x));
                    covered_samples += u64::from(got.count_ones());
                }
                rows += 1;
            }
        }
        assert!(
            rows > 90_000 && covered_samples > 400_000,
            "{rows} rows, {covered_samples} samples"
        );
    }

    #[test]
    fn resolve_is_the_rounded_mean() {
        assert_eq!(resolve_unorm8([[0, 0, 0, 255]; 4].into_iter()), [0, 0, 0, 255]);
        assert_eq!(
            resolve_unorm8([[255, 1, 2, 7], [0, 0, 1, 7], [0, 1, 2, 7], [0, 0, 1, 7]].into_iter()),
            [64, 1, 2, 7]
        );
        // 0.5 rounds up; 0.25 down.
        assert_eq!(
            resolve_unorm8([[1, 1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]].into_iter())[..2],
            [1, 0]
        );
        assert_eq!(
            resolve_f32([Vec4::ONE, Vec4::ZERO, Vec4::ZERO, Vec4::ZERO].into_iter()),
            Vec4::splat(0.25)
        );
    }
}
