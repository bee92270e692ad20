//! NVIDIA FLIP for 8-bit sRGB images (LDR-FLIP): a per-pixel perceptual error map of a test
//! image against a reference, in 0..=1, and its pooling and heatmap.
//!
//! FLIP (Andersson et al., "FLIP: A Difference Evaluator for Alternating Images", HPG 2020)
//! estimates how visible the differences are to someone flipping between the two images at a
//! given viewing distance, expressed as pixels per degree of visual angle
//! ([`DEFAULT_PIXELS_PER_DEGREE`]). This is a port of NVIDIA's reference C++ implementation
//! (`FLIP::image<float>::FLIP`, with its pooling and magma map) that gives its numbers: the
//! same `f32` operations in the same order, through the same C library `exp` and `powf`.
//!
//! 1. **Colour spaces** ([`color`]): sRGB 8-bit → linear RGB → CIE XYZ → YCxCz, the
//!    linearised CIELab (D65) in which an achromatic (Y) and two opponent channels, red-green
//!    (Cx) and blue-yellow (Cz), can be filtered independently.
//! 2. **Colour pipeline** ([`difference::color_difference`]): each channel is convolved with
//!    its contrast sensitivity function (CSF): a Gaussian for Y and Cx, a sum of two for Cz,
//!    each separated into a row and a column pass ([`filters::spatial_filters`]; radius
//!    three deviations of the widest Gaussian, 10 pixels at 67 ppd), the image extended by
//!    its edge pixels. The filtered colour goes back to linear RGB, is clamped to 0..=1, then
//!    to CIELab with the Hunt adjustment (a\*, b\* scaled by 0.01 L\*). The HyAB distance of
//!    reference and test (|ΔL\*| + ‖Δ(a\*, b\*)‖) is raised to `qc` = 0.7 and remapped: up to
//!    `pc · cmax` (`pc` = 0.4; `cmax` the distance of green and blue) linearly onto
//!    0..=`pt` (0.95), beyond it onto `pt`..=1.
//! 3. **Feature pipeline** ([`difference::flip_error`]): the luminance Y, normalised to 0..=1,
//!    is convolved with the first and second derivatives of a Gaussian of deviation
//!    `0.5 · 0.082` degrees ([`filters::feature_filter`]; radius three deviations, 9 pixels at
//!    67 ppd), separably, each derivative's positive and negative weights summing to ±1:
//!    the gradient's magnitude is the edge strength, that of (∂²x, ∂²y) the point strength.
//!    The feature difference is `(max(|Δedge|, |Δpoint|) / √2) ^ qf`, `qf` = 0.5.
//! 4. **Combination**: the error is `colour difference ^ (1 - feature difference)`, so
//!    differences on edges and points weigh more.
//!
//! Pooling ([`WeightedPercentiles`]) reads weighted percentiles from the sorted errors; the
//! heatmap ([`magma_rgb8`]) maps errors through the magma colour map.

mod color;
mod difference;
mod filters;
mod magma;
mod pool;
#[cfg(test)]
mod tests;

pub(crate) use magma::magma_rgb8;
pub(crate) use pool::WeightedPercentiles;

/// FLIP's default viewing condition, 67 pixels per degree: about a 0.7 m wide 3840-pixel
/// monitor seen from 0.7 m.
pub(crate) const DEFAULT_PIXELS_PER_DEGREE: f32 = 67.0;

/// The FLIP error map of `test` against `reference`, both `width` × `height` sRGB 8-bit RGB
/// (3 bytes a pixel, rows top first): one error in 0..=1 per pixel, in the same order.
///
/// # Panics
///
/// If either image is not `width * height * 3` bytes.
pub(crate) fn error_map(
    reference: &[u8],
    test: &[u8],
    width: usize,
    height: usize,
    pixels_per_degree: f32,
) -> Vec<f32> {
    let bytes = width * height * 3;
    assert!(
        reference.len() == bytes && test.len() == bytes,
        "FLIP: images of {} and {} bytes, not {width}x{height} RGB",
        reference.len(),
        test.len()
    );
    if bytes == 0 {
        return Vec::new();
    }
    // A run-time value, so the kernels' `exp` is the C library's, not the compiler's folding.
    let ppd = std::hint::black_box(pixels_per_degree);
    let reference = color::srgb8_to_ycxcz(reference);
    let test = color::srgb8_to_ycxcz(test);
    let colour = difference::color_difference(&reference, &test, width, &filters::spatial_filters(ppd));
    difference::flip_error((&reference, &test), width, &filters::feature_filter(ppd), colour)
}
