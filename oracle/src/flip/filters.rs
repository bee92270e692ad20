//! FLIP's convolution kernels, one-dimensional (every filter is separable), in pixels for a
//! given number of pixels per degree of visual angle; and the clamp-to-edge convolution.

/// π (the reference's `3.14159265358979f` is this `f32`) and its square, in `f32`.
const PI: f32 = std::f32::consts::PI;
const PI_SQ: f32 = PI * PI;

/// The contrast sensitivity functions, as Gaussians `a·sqrt(π/b)·exp(-π²x²/b)` of the distance
/// `x` in degrees: per channel (Y, Cx, Cz) the first Gaussian's `a` and `b`, and the second's,
/// which only Cz has.
const A1: [f32; 3] = [1.0, 1.0, 34.1];
const B1: [f32; 3] = [0.0047, 0.0053, 0.04];
const A2: [f32; 3] = [0.0, 0.0, 13.5];
const B2: [f32; 3] = [1.0e-5, 1.0e-5, 0.025];

/// `w`, the width in degrees of the feature detectors' Gaussian (its deviation is `w / 2`).
const GW: f32 = 0.082;

/// A Gaussian without its normalisation factor.
fn gaussian(x: f32, sigma: f32) -> f32 {
    (-(x * x) / (2.0 * sigma * sigma)).exp()
}

/// The CSF Gaussian `a·sqrt(π/b)·exp(-π²x²/b)` at `x2` = x².
fn csf_gaussian(x2: f32, a: f32, b: f32) -> f32 {
    a * (PI / b).sqrt() * (-PI_SQ * x2 / b).exp()
}

/// The square root of a CSF Gaussian's amplitude with its exponential: Cz's filter is a sum of
/// two Gaussians, which separates into two pairs of 1D filters whose outputs are summed.
fn csf_gaussian_sqrt(x2: f32, a: f32, b: f32) -> f32 {
    (a * (PI / b).sqrt()).sqrt() * (-PI_SQ * x2 / b).exp()
}

/// The CSF kernels' radius in pixels: three deviations of the widest Gaussian.
fn spatial_filter_radius(ppd: f32) -> i32 {
    let max_scale = B1.iter().chain(&B2).fold(0.0f32, |m, &b| m.max(b));
    (3.0 * (max_scale / (2.0 * PI_SQ)).sqrt() * ppd).ceil() as i32
}

/// The CSF kernels, each `2r + 1` taps: one Gaussian each for Y and Cx, summing to 1, and
/// Cz's two halves (`cz.0 + cz.1` is its filter), normalised together.
pub(super) struct SpatialFilters {
    pub y: Vec<f32>,
    pub cx: Vec<f32>,
    pub cz: (Vec<f32>, Vec<f32>),
}

pub(super) fn spatial_filters(ppd: f32) -> SpatialFilters {
    let radius = spatial_filter_radius(ppd);
    let delta_x = 1.0 / ppd;
    let x2: Vec<f32> = (-radius..=radius)
        .map(|i| i as f32 * delta_x)
        .map(|ix| ix * ix)
        .collect();
    let y: Vec<f32> = x2.iter().map(|&x2| csf_gaussian(x2, A1[0], B1[0])).collect();
    let cx: Vec<f32> = x2.iter().map(|&x2| csf_gaussian(x2, A1[1], B1[1])).collect();
    let cz1: Vec<f32> = x2.iter().map(|&x2| csf_gaussian_sqrt(x2, A1[2], B1[2])).collect();
    let cz2: Vec<f32> = x2.iter().map(|&x2| csf_gaussian_sqrt(x2, A2[2], B2[2])).collect();
    let (sum_cz1, sum_cz2) = (sum(&cz1), sum(&cz2));
    let norm_cz = 1.0 / (sum_cz1 * sum_cz1 + sum_cz2 * sum_cz2).sqrt();
    let scale = |kernel: &[f32], factor: f32| kernel.iter().map(|&w| w * factor).collect();
    SpatialFilters {
        y: scale(&y, 1.0 / sum(&y)),
        cx: scale(&cx, 1.0 / sum(&cx)),
        cz: (scale(&cz1, norm_cz), scale(&cz2, norm_cz)),
    }
}

/// The feature detectors' kernels, radius three deviations: the Gaussian `g` sums to 1, and
/// the positive and the negative weights of its first and second derivatives, `dg` and `ddg`,
/// to 1 and -1.
pub(super) struct FeatureFilter {
    pub g: Vec<f32>,
    pub dg: Vec<f32>,
    pub ddg: Vec<f32>,
}

pub(super) fn feature_filter(ppd: f32) -> FeatureFilter {
    let std_dev = 0.5 * GW * ppd;
    let radius = (3.0 * std_dev).ceil() as i32;
    let x: Vec<f32> = (-radius..=radius).map(|i| i as f32).collect();
    let g: Vec<f32> = x.iter().map(|&x| gaussian(x, std_dev)).collect();
    let dg: Vec<f32> = x.iter().zip(&g).map(|(&x, &g)| -x * g).collect();
    let ddg: Vec<f32> = x
        .iter()
        .zip(&g)
        .map(|(&x, &g)| (x * x / (std_dev * std_dev) - 1.0) * g)
        .collect();
    let g_sum = sum(&g);
    FeatureFilter {
        g: g.iter().map(|&w| w / g_sum).collect(),
        dg: normalise_signed(&dg),
        ddg: normalise_signed(&ddg),
    }
}

/// `kernel`'s positive weights divided by their sum, the others by the magnitude of theirs.
fn normalise_signed(kernel: &[f32]) -> Vec<f32> {
    let (positive, negative) = kernel.iter().fold((0.0, 0.0), |(p, n), &w| match w > 0.0 {
        true => (p + w, n),
        false => (p, n - w),
    });
    kernel
        .iter()
        .map(|&w| w / if w > 0.0 { positive } else { negative })
        .collect()
}

/// The sum of `values` from 0, in order.
fn sum(values: &[f32]) -> f32 {
    values.iter().fold(0.0, |s, &v| s + v)
}

/// `plane` (`width` values a row) convolved with `kernel` in x then in y: [`convolve_rows`],
/// then [`convolve_columns`].
pub(super) fn convolve_separable(plane: &[f32], width: usize, kernel: &[f32]) -> Vec<f32> {
    convolve_columns(&convolve_rows(plane, width, kernel), width, kernel)
}

/// Each row of `plane` (`width` values a row) convolved with `kernel`, the image extended by
/// its edge pixels: `out[x] = Σₖ kernel[k] · plane[clamp(x + k - r)]` with `r` the kernel's
/// radius, summed from 0 in `k` order.
pub(super) fn convolve_rows(plane: &[f32], width: usize, kernel: &[f32]) -> Vec<f32> {
    let radius = kernel.len() / 2;
    let mut out = vec![0.0; plane.len()];
    let mut padded = Vec::with_capacity(width + 2 * radius);
    for (row, out_row) in plane.chunks_exact(width).zip(out.chunks_exact_mut(width)) {
        padded.clear();
        padded.extend((0..width + 2 * radius).map(|i| row[i.saturating_sub(radius).min(width - 1)]));
        for (k, &w) in kernel.iter().enumerate() {
            add_scaled(out_row, w, &padded[k..k + width]);
        }
    }
    out
}

/// Each column of `plane` convolved with `kernel`, as [`convolve_rows`] does rows.
pub(super) fn convolve_columns(plane: &[f32], width: usize, kernel: &[f32]) -> Vec<f32> {
    let radius = kernel.len() / 2;
    let height = plane.len() / width;
    let mut out = vec![0.0; plane.len()];
    for (y, out_row) in out.chunks_exact_mut(width).enumerate() {
        for (k, &w) in kernel.iter().enumerate() {
            let yy = (y + k).saturating_sub(radius).min(height - 1);
            add_scaled(out_row, w, &plane[yy * width..(yy + 1) * width]);
        }
    }
    out
}

/// `sum += w · values`, element by element: one tap of a convolution, for a whole row.
fn add_scaled(sum: &mut [f32], w: f32, values: &[f32]) {
    for (s, &v) in sum.iter_mut().zip(values) {
        *s += w * v;
    }
}
