//! FLIP's two pipelines, the colour difference and the feature difference, and their
//! combination into the error.

use super::color::{Color3, clamp01, hunt, hyab, linear_rgb_to_xyz, max_distance, xyz_to_cielab};
use super::color::{xyz_to_linear_rgb, ycxcz_to_xyz};
use super::filters::{FeatureFilter, SpatialFilters, convolve_columns, convolve_rows, convolve_separable};

/// `qc`: the exponent compressing the HyAB distance.
const GQC: f32 = 0.7;
/// `pc` and `pt`: distances up to `pc · cmax` map linearly onto `0..=pt`, larger ones onto
/// `pt..=1`.
const GPC: f32 = 0.4;
const GPT: f32 = 0.95;
/// `qf`: the exponent of the feature difference.
const GQF: f32 = 0.5;

/// The colour difference of two YCxCz images, per pixel in 0..=1: each image filtered by the
/// CSFs, back to linear RGB and clamped to the gamut, to CIELab with the Hunt adjustment; their
/// HyAB distance, raised to `qc` and remapped.
pub(super) fn color_difference(reference: &[Color3], test: &[Color3], width: usize, csf: &SpatialFilters) -> Vec<f32> {
    let cmax = max_distance(GQC);
    let pccmax = GPC * cmax;
    let reference = csf_filter(reference, width, csf);
    let test = csf_filter(test, width, csf);
    let remap = |d: f32| match d < pccmax {
        true => d * (GPT / pccmax),
        false => GPT + ((d - pccmax) / (cmax - pccmax)) * (1.0 - GPT),
    };
    reference
        .iter()
        .zip(&test)
        .map(|(&r, &t)| remap(hyab(perceived(r), perceived(t)).powf(GQC)))
        .collect()
}

/// A filtered YCxCz colour as FLIP compares it: back to linear RGB, clamped to the gamut, then
/// CIELab with the Hunt adjustment.
fn perceived(ycxcz: Color3) -> Color3 {
    let rgb = clamp01(xyz_to_linear_rgb(ycxcz_to_xyz(ycxcz)));
    hunt(xyz_to_cielab(linear_rgb_to_xyz(rgb)))
}

/// A YCxCz image filtered by the CSFs, each channel separably (rows, then columns): Y and Cx
/// each by its Gaussian, Cz by the sum of its two.
fn csf_filter(image: &[Color3], width: usize, csf: &SpatialFilters) -> Vec<Color3> {
    let plane = |channel: fn(&Color3) -> f32| image.iter().map(channel).collect::<Vec<f32>>();
    let (y, cx, cz) = (plane(|c| c.x), plane(|c| c.y), plane(|c| c.z));
    let y = convolve_separable(&y, width, &csf.y);
    let cx = convolve_separable(&cx, width, &csf.cx);
    let cz1 = convolve_separable(&cz, width, &csf.cz.0);
    let cz2 = convolve_separable(&cz, width, &csf.cz.1);
    (0..image.len())
        .map(|i| Color3::new(y[i], cx[i], cz1[i] + cz2[i]))
        .collect()
}

/// An image's edge and point strengths at one pixel: the magnitudes of the gradient and of
/// the second derivatives (x and y) of its Gaussian-smoothed luminance.
struct Features {
    edge: f32,
    point: f32,
}

/// The FLIP error: per pixel `ΔE_c ^ (1 - ΔE_f)`, where `ΔE_c` is `color` (from
/// [`color_difference`]) and the feature difference `ΔE_f` is
/// `(max(|Δedge|, |Δpoint|) / √2) ^ qf`.
pub(super) fn flip_error(
    (reference, test): (&[Color3], &[Color3]),
    width: usize,
    feature: &FeatureFilter,
    color: Vec<f32>,
) -> Vec<f32> {
    let normalization = 1.0 / 2.0f32.sqrt();
    // Not the literal: the compiler would turn `powf(x, 0.5)` into `sqrt(x)`, which differs from
    // the C library's `powf` in the last bit of some results.
    let gqf = std::hint::black_box(GQF);
    let reference = features(reference, width, feature);
    let test = features(test, width, feature);
    let mut error = color;
    for ((e, r), t) in error.iter_mut().zip(&reference).zip(&test) {
        let edge = (r.edge - t.edge).abs();
        let point = (r.point - t.point).abs();
        let feature_difference = (normalization * if edge > point { edge } else { point }).powf(gqf);
        *e = e.powf(1.0 - feature_difference);
    }
    error
}

/// The edge and point strengths of a YCxCz image's luminance, normalised to 0..=1: its
/// derivatives ∂x and ∂²x (the derivative kernels in rows, the Gaussian in columns), and ∂y and
/// ∂²y (the Gaussian in rows, the derivatives in columns).
fn features(image: &[Color3], width: usize, kernel: &FeatureFilter) -> Vec<Features> {
    const ONE_OVER_116: f32 = 1.0 / 116.0;
    const SIXTEEN_OVER_116: f32 = 16.0 / 116.0;
    let luminance: Vec<f32> = image.iter().map(|c| c.x * ONE_OVER_116 + SIXTEEN_OVER_116).collect();
    let dx = convolve_columns(&convolve_rows(&luminance, width, &kernel.dg), width, &kernel.g);
    let ddx = convolve_columns(&convolve_rows(&luminance, width, &kernel.ddg), width, &kernel.g);
    let smoothed = convolve_rows(&luminance, width, &kernel.g);
    let dy = convolve_columns(&smoothed, width, &kernel.dg);
    let ddy = convolve_columns(&smoothed, width, &kernel.ddg);
    let features = (0..image.len()).map(|i| Features {
        edge: (dx[i] * dx[i] + dy[i] * dy[i]).sqrt(),
        point: (ddx[i] * ddx[i] + ddy[i] * ddy[i]).sqrt(),
    });
    features.collect()
}
