//! # prism-glsl: the slides' GLSL, as written, on desktop OpenGL
//!
//! A third peer for the CPU pipeline besides wgpu's two backends: the lecture's own shaders
//! ([`prism_shaders::chromatic::GLSL_VERTEX`], `fresnel.vert`/`.frag`, GLSL 1.40 with the
//! slides' attribute and uniform names) compiled by the OpenGL driver and run on it, so prism
//! is compared with the Orange Book's text and not only with its WGSL twins.
//!
//! | step | module |
//! |---|---|
//! | libEGL at run time, the surfaceless platform, a GL compatibility-profile context | `context` |
//! | the GL calls, as safe operations (all of the crate's GL `unsafe`) | `gl` |
//! | a [`PreparedScene`] as one frame: sky, objects, coverage, read-back | `frame` |
//!
//! Without a GPU the surfaceless platform is Mesa's llvmpipe; with one, its driver. Unlike
//! Vulkan's, GL cube maps filter seamlessly only when asked: the frame enables or disables
//! `TEXTURE_CUBE_MAP_SEAMLESS` as the scene's `seamless` says, so both of GL's modes can be
//! compared with the CPU's.
//!
//! ```no_run
//! let scene = prism_scene::Scene::builtin();
//! let prepared = prism_scene::render::prepare(&scene).unwrap();
//! let glsl = prism_glsl::GlslRenderer::new().unwrap();
//! let frame = glsl.render(&prepared).unwrap();
//! println!("{} · {} pixels", glsl.info(), frame.image.data.len() / 4);
//! ```
#![warn(missing_docs)]

mod context;
mod frame;
mod gl;

use std::marker::PhantomData;

pub use frame::{COVERAGE_FRAGMENT, SKY_FRAGMENT, SKY_VERTEX};
use prism::state::FillRule;
use prism_oracle::{CoverageImage, Rgba8Image};
use prism_scene::render::PreparedScene;

/// The edge rule of Mesa's GL driver drawing into a framebuffer object, as measured by
/// comparing coverage with both rules (docs/oracle.md): llvmpipe flips its rule with the
/// framebuffer's orientation, and an FBO is not y-inverted.
pub const MEASURED_FILL_RULE: FillRule = FillRule::Gl;

/// A frame read back, top row first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GlslImage {
    /// The RGBA8 colour.
    pub image: Rgba8Image,
    /// Object id + 1 per pixel, 0 where no object was drawn (the sky counts as none).
    pub coverage: CoverageImage,
}

/// Why a frame could not be drawn.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GlslError {
    /// Opening EGL or the context (the step that failed, and EGL's error).
    Egl(String),
    /// A shader that did not compile or link, with the driver's log; or a uniform it lacks.
    Shader(String),
    /// A GL call that failed.
    Gl(String),
    /// The scene uses something the slides' GLSL does not.
    Unsupported(String),
}

impl std::fmt::Display for GlslError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GlslError::Egl(e) => write!(f, "EGL: {e}"),
            GlslError::Shader(e) => write!(f, "GLSL: {e}"),
            GlslError::Gl(e) => write!(f, "OpenGL: {e}"),
            GlslError::Unsupported(e) => write!(f, "not drawn by the GLSL backend: {e}"),
        }
    }
}

impl std::error::Error for GlslError {}

/// A desktop OpenGL context on EGL's surfaceless platform. Create it once and render any number
/// of frames on the thread that created it (it is not `Send`: the context is current there).
pub struct GlslRenderer {
    context: context::Context,
    info: String,
    _thread: PhantomData<*const ()>,
}

impl GlslRenderer {
    /// Loads libEGL, opens the surfaceless display and a compatibility-profile context.
    pub fn new() -> Result<Self, GlslError> {
        let context = context::Context::new()?;
        let info = context.current()?.describe();
        Ok(GlslRenderer {
            context,
            info,
            _thread: PhantomData,
        })
    }

    /// The driver in words: `GL_RENDERER`, then `GL_VERSION`.
    pub fn info(&self) -> String {
        self.info.clone()
    }

    /// Draws `p` at its size: the colour image and the coverage, top row first.
    pub fn render(&self, p: &PreparedScene) -> Result<GlslImage, GlslError> {
        let gl = self.context.current()?;
        frame::render(&gl, p)
    }
}
