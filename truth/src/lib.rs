//! # The analytic reference: what a scene of analytic objects looks like, to f64 precision
//!
//! Not a GL stage and none of the rasterizer: an independent render of the same scene
//! description, for measuring how far prism's image is from the one the lecture's formulas
//! define. Per sample, in f64:
//!
//! 1. the eye ray through the sample point, by GL's `lookAt` and `perspective`
//!    ([`TruthScene::eye_ray`]);
//! 2. its exact hits with each object's surface — the sphere of a `uv-sphere` or `icosphere`,
//!    the cube, the plane, the torus by a bracketed quartic solve ([`geometry`], [`poly`]) — in
//!    object space by the inverse model-view matrix, normals by the normal matrix; near and far
//!    planes, culling, the depth test and blending as the scene sets them;
//! 3. the slide shader's per-fragment form at the exact eye-space point and normal
//!    ([`shaders`], on the built-ins of [`glsl64`]);
//! 4. its cube-map lookups by GL's selection and filtering rules, in f64 ([`cubemap`]);
//! 5. the sky or the clear colour where nothing is hit.
//!
//! A pixel is the mean of N×N samples on a regular grid of cell centres (`--spp N`; N = 1 is
//! the pixel centre). [`converge`] renders 8×8 and 16×16 and reports how far apart they are.
//!
//! What it shares with prism: the scene description (prism-scene: the checked scene, its shader
//! parameters, the loaded environment's RGBA8 texels) and the definitions of the formulas
//! (prism-shaders' parameter structs; the formulas themselves are written again here in f64 and
//! tested against prism-shaders' f32 forms).
//!
//! ## Files
//! - `setup.rs`: the scene placed for the camera, and what is refused ([`TruthScene`]).
//! - `render.rs`: samples, hits, shading, blending, supersampling.
//! - `geometry.rs`, `poly.rs`: the surfaces and the polynomial roots.
//! - `shaders.rs`, `glsl64.rs`: the slide shaders and GLSL's built-ins in f64.
//! - `cubemap.rs`: the cube-map sampler in f64.
//! - `image.rs`: the image, its PNG and EXR, PSNR.

pub mod cubemap;
pub mod geometry;
pub mod glsl64;
pub mod image;
pub mod poly;
mod render;
pub mod setup;
pub mod shaders;

pub use image::{Difference, TruthImage};
pub use setup::{MAX_PIXELS, MAX_SAMPLES, MAX_SPP, TruthError, TruthScene};

/// How converged the reference is: 8×8 against 16×16 samples a pixel.
#[derive(Clone, Debug)]
pub struct Convergence {
    /// Over every pixel.
    pub all: Difference,
    /// Away from silhouettes: over the pixels more than one pixel from any pixel whose samples
    /// saw different objects ([`TruthImage::near_silhouette`]).
    pub interior: Difference,
    /// The 16×16 image.
    pub image: TruthImage,
}

/// Renders `scene` at 8×8 and at 16×16 samples a pixel and compares them.
pub fn converge(scene: &TruthScene) -> Result<Convergence, TruthError> {
    let coarse = scene.render(8)?;
    let fine = scene.render(16)?;
    let all = coarse.difference(&fine, |_| true);
    let near = fine.near_silhouette();
    let interior = coarse.difference(&fine, |k| !near[k]);
    Ok(Convergence {
        all,
        interior,
        image: fine,
    })
}
