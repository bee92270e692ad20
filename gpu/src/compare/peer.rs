//! What the CPU is compared with: the [`Peer`] trait, wgpu's renderer as one, and the models
//! of a driver's arithmetic chosen from its names.

use prism::state::{BlendArithmetic, FillRule, Interpolation};
use prism::texture::FilterModel;
use prism_oracle::{CoverageImage, Rgba8Image};
use prism_scene::render::{PreparedScene, VertexOutputs};
use prism_shaders::arithmetic::VertexArithmetic;

use super::{CompareSceneError, render_gpu};
use crate::{Backend, GpuRenderer};

/// The fill rule a wgpu backend rasterizes with, as measured (README, "The oracle"): both
/// lavapipe (Vulkan) and llvmpipe behind wgpu's GL backend match the Vulkan top-left rule.
pub fn measured_fill_rule(_backend: Backend) -> FillRule {
    FillRule::Vulkan
}

/// A renderer the CPU pipeline is compared with: it draws a prepared scene at its size and
/// hands back its RGBA8 image and its coverage (object id + 1, 0 where no object is), both top
/// row first.
pub trait Peer {
    /// Its name in the report (`vulkan`, `gl`, ...).
    fn name(&self) -> &'static str;
    /// The adapter or driver, in words.
    fn adapter_info(&self) -> String;
    /// The fill rule it rasterizes with, as measured.
    fn fill_rule(&self) -> FillRule;
    /// Whether it filters the cube maps of a scene that asks for `scene_seamless` seamlessly
    /// (the CPU side then samples the same way).
    fn seamless(&self, scene_seamless: bool) -> bool;
    /// The texture arithmetic that models its sampler, `seamless` or not.
    fn filter_model(&self, seamless: bool) -> FilterModel;
    /// How it blends into an RGBA8 target.
    fn blend_arithmetic(&self) -> BlendArithmetic;
    /// How it interpolates across a triangle.
    fn interpolation(&self) -> Interpolation;
    /// `p` drawn.
    fn render(&self, p: &PreparedScene) -> Result<(Rgba8Image, CoverageImage), CompareSceneError>;
    /// The arithmetic that models its compiled vertex stages ([`prism_shaders::arithmetic`]).
    fn vertex_arithmetic(&self) -> VertexArithmetic {
        VertexArithmetic::Exact
    }
    /// Its vertex stage's outputs for every draw of `p`, in draw order, as
    /// [`prism_scene::render::vertex_outputs`] gives the CPU's, where it can hand them out.
    fn vertex_outputs(&self, p: &PreparedScene) -> Result<Vec<VertexOutputs>, CompareSceneError> {
        let _ = p;
        Err(CompareSceneError::Peer(
            "vertex capture",
            format!("{} hands out no vertex outputs", self.name()),
        ))
    }
}

impl Peer for GpuRenderer {
    fn name(&self) -> &'static str {
        match self.backend() {
            Backend::Vulkan => "vulkan",
            Backend::Gl => "gl",
        }
    }

    fn adapter_info(&self) -> String {
        GpuRenderer::adapter_info(self)
    }

    fn fill_rule(&self) -> FillRule {
        measured_fill_rule(self.backend())
    }

    /// The adapter's own mode, whatever the scene asks: [`GpuRenderer::seamless_cube_maps`].
    fn seamless(&self, _scene_seamless: bool) -> bool {
        self.seamless_cube_maps()
    }

    fn filter_model(&self, _seamless: bool) -> FilterModel {
        GpuRenderer::filter_model(self)
    }

    fn blend_arithmetic(&self) -> BlendArithmetic {
        GpuRenderer::blend_arithmetic(self)
    }

    fn interpolation(&self) -> Interpolation {
        driver_interpolation(&self.adapter_info(), self.backend() == Backend::Vulkan)
    }

    fn render(&self, p: &PreparedScene) -> Result<(Rgba8Image, CoverageImage), CompareSceneError> {
        render_gpu(p, self)
    }

    /// Mesa's llvmpipe's, measured: [`prism_shaders::arithmetic::Lavapipe`] on Vulkan,
    /// [`prism_shaders::arithmetic::LlvmpipeGl`] on GL; prism's own on any other adapter.
    fn vertex_arithmetic(&self) -> VertexArithmetic {
        if !self.adapter_info().to_lowercase().contains("llvmpipe") {
            return VertexArithmetic::Exact;
        }
        match self.backend() {
            Backend::Vulkan => VertexArithmetic::Lavapipe,
            Backend::Gl => VertexArithmetic::LlvmpipeGl,
        }
    }

    /// Each draw's WGSL vertex function run as a compute shader ([`GpuRenderer::vertex_outputs`]).
    fn vertex_outputs(&self, p: &PreparedScene) -> Result<Vec<VertexOutputs>, CompareSceneError> {
        let draws = super::vertices::capture_draws(p, self)?;
        let values = draws.into_iter().map(|(name, captured)| {
            let captured = captured.ok_or_else(|| {
                CompareSceneError::Peer("vertex capture", format!("{name}: its vertex stage is not captured"))
            })?;
            Ok(captured.values)
        });
        values.collect()
    }
}

/// The arithmetic that models a driver's sampler and blender, from its names (adapter and
/// driver, in any case), for cube maps `seamless` or not: Mesa's llvmpipe and lavapipe filter
/// seamless cube maps on gallivm's float path and the others on its 8.8 fixed-point path, and
/// blend RGBA8 in 8-bit integers; any other driver gets 8-bit weights and a float blend (the
/// common hardware rule, not measured here).
pub fn driver_arithmetic(driver: &str, seamless: bool) -> (FilterModel, BlendArithmetic) {
    match (mesa_cpu(driver), seamless) {
        (true, true) => (FilterModel::MesaFloat, BlendArithmetic::Unorm8),
        (true, false) => (FilterModel::Fixed8, BlendArithmetic::Unorm8),
        (false, _) => (FilterModel::Fixed8, BlendArithmetic::Float),
    }
}

/// The arithmetic that models a driver's interpolation, from its names (adapter and driver, in
/// any case): Mesa's llvmpipe and lavapipe interpolate in gallivm's form, with the vertex
/// order of the API's provoking-vertex convention (`first_vertex_convention`: Vulkan's; GL's
/// default is the last vertex); any other driver gets prism's own.
pub fn driver_interpolation(driver: &str, first_vertex_convention: bool) -> Interpolation {
    if mesa_cpu(driver) {
        Interpolation::Llvmpipe {
            first_vertex_convention,
        }
    } else {
        Interpolation::Exact
    }
}

/// Whether a driver's names (in any case) are Mesa's CPU drivers, llvmpipe or lavapipe.
fn mesa_cpu(driver: &str) -> bool {
    let driver = driver.to_ascii_lowercase();
    ["llvmpipe", "lavapipe"].iter().any(|w| driver.contains(w))
}
