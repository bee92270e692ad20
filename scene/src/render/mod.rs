//! # Rendering a scene: from a [`Scene`] to draw calls on the CPU pipeline
//!
//! Not a GL stage: the application that issues the draws. Two steps, so that another backend
//! (the wgpu oracle) can draw exactly the same thing:
//!
//! 1. [`prepare`] loads the meshes and the environment and places everything for the camera:
//!    per object its mesh, model matrix, [`Transforms`], concrete shader with its parameters,
//!    fixed-function [`State`], in **draw order** (opaque objects in file order, then the
//!    translucent ones back to front), plus the sky and the clear colour ([`PreparedScene`]).
//! 2. [`render_prepared`] issues one [`Pipeline::draw`] per object: clear, the sky box, the
//!    objects. [`render_scene`] does both.
//!
//! ## The sky box
//! The slide shaders look up eye-space directions (`Reflect`, `Refract`) through an identity
//! `TextureMatrix`, so the environment turns with the camera. The sky must agree: each pixel
//! shows `texture(env, d)` with `d` the eye-space ray through the pixel. It is one full-screen
//! triangle in clip space (`(-1,-1) (3,-1) (-1,3)`, `z = w = 1`, the far plane) whose varying
//! is its NDC position; the fragment stage turns NDC into the ray with the inverse projection,
//! `d = (P⁻¹·(x, y, 1, 1)).xyz / w`. Where every object is opaque it is drawn last, behind them:
//! depth test `LEQUAL` against the cleared 1, no depth writes, so it is shaded only where no
//! object is (`PreparedScene::sky_behind`). Otherwise it is drawn first with the depth test
//! off, and every object covers it. Either way it writes no coverage.
//!
//! ## Transparency
//! Objects with `opacity < 1` (or a plain colour with alpha below 1) are translucent: drawn after
//! every opaque object, sorted back to front by the eye-space depth of their model origin, with
//! the depth test on and depth writes off, blended `SRC_ALPHA, ONE_MINUS_SRC_ALPHA`.
//!
//! ## Files
//! - `prepare.rs`: loading the meshes and the environment, and placing them for the camera
//!   ([`PreparedScene`], [`prepare`]).
//! - `shader.rs`: each object's concrete shader ([`PreparedShader`], [`resolve_shader`], [`Plain`]).
//! - `frame.rs`: the frame's draws ([`render_frame`], [`DrawCall`], [`RenderOptions`], [`Rendered`]).
//!
//! [`Scene`]: crate::Scene
//! [`Transforms`]: prism_shaders::Transforms
//! [`State`]: prism::state::State
//! [`Pipeline::draw`]: prism::pipeline::Pipeline::draw

mod ablation;
mod capture;
mod frame;
mod lanes;
mod prepare;
mod shader;
mod sky;

use std::fmt;

use prism::framebuffer::BadSize;
use prism::mesh::MeshError;
use prism::pipeline::DrawError;
use prism::texture::CubeMapError;

use crate::SceneError;

pub use ablation::Ablation;
pub use capture::{VertexOutputs, render_with_vertices, vertex_outputs};
pub(crate) use frame::attributes;
pub use frame::{
    DrawCall, DrawRecord, Frame, RenderOptions, Rendered, pipeline, render_frame, render_prepared, render_reusing,
    render_scene, render_with,
};
pub use lanes::Environment;
pub use prepare::{PreparedObject, PreparedScene, load_environment, load_mesh, prepare, prepare_like};
pub use shader::{Plain, PreparedShader, resolve_shader};
pub use sky::PreparedSky;

/// Why a scene could not be rendered; one line, naming the file or object at fault.
#[derive(Debug)]
pub enum RenderError {
    /// A mesh file.
    Mesh {
        /// The object.
        object: String,
        /// The fault (names the file).
        error: MeshError,
    },
    /// The environment's images.
    Environment(CubeMapError),
    /// The framebuffer size.
    Size(BadSize),
    /// The scene's values (camera, …).
    Scene(String),
    /// A draw the pipeline refused.
    Draw {
        /// The object.
        object: String,
        /// Why.
        error: DrawError,
    },
    /// The thread pool.
    Threads(String),
    /// A limit ([`crate::limits`]): the file, line and key that asked, and the limit.
    Limit(SceneError),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::Mesh { object, error } => write!(f, "mesh of {object}: {error}"),
            RenderError::Environment(e) => write!(f, "environment: {e}"),
            RenderError::Size(e) => e.fmt(f),
            RenderError::Scene(m) => f.write_str(m),
            RenderError::Draw { object, error } => write!(f, "drawing {object}: {error}"),
            RenderError::Threads(m) => write!(f, "thread pool: {m}"),
            RenderError::Limit(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for RenderError {}
