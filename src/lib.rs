//! # prism: the OpenGL pipeline on the CPU
//!
//! A reference rasterizer: it draws triangles the way a conforming GL implementation does, and
//! every stage is a small module named after the GL stage it implements, in pipeline order:
//!
//! ```text
//!  Draw { vertices, indices, program }                                   GL 4.6 core spec
//!        │
//!  vertex.rs        vertex shading: the vertex closure, once per vertex        §11.1
//!  assembly.rs      primitive assembly: indices → triangles                    §10.1
//!  clip/            clipping in homogeneous space: near, far, w > 0, guard band §13.7
//!  setup.rs         divide, viewport, 8-bit sub-pixel snap, exact edges, cull  §13.8, §14.6
//!  raster.rs        binning into 128×128 tiles, covered spans per row            §14.6
//!  ─ per tile, in parallel (tile/ connects the per-pixel stages) ─
//!  tile/reference.rs  shade_pixel: one fragment, every step below in order (the path to read)
//!  tile/fast.rs       the same steps specialized, four pixels at a time (same bits)
//!  interpolate/     perspective-correct varyings                               §14.6.1
//!  fragment.rs      fragment shading: the fragment closure                     §15
//!  texture/         cube-map sampling, for the closures that ask               §8.13, §8.14
//!  depth.rs         depth test (early when the shader does not write depth)    §17.3.4
//!  blend.rs         blending                                                   §17.3.6
//!  framebuffer.rs   colour / depth / coverage storage, unorm conversion, PNG   §9, §17.4
//!        │
//!  image
//! ```
//!
//! [`draw`] is the draw call as one value (attributes, indices and a [`Program`]: a vertex and a
//! fragment closure). [`pipeline`] runs the stages in order (in parallel, deterministically);
//! [`state`] holds the fixed-function state; [`stats`] and [`trace`] report what each stage did,
//! per draw and per pixel. The pipeline knows nothing about optics: shaders live in the
//! `prism-shaders` crate and reach textures through its `SamplerCube` trait.
//!
//! This crate is the CPU reference alone (glam, rayon, image, tobj). Beside it in the
//! workspace: `prism-scene` (scene files and the CPU render of a scene), `prism-oracle` (how
//! far two images are apart, and where), `prism-gpu` (the same scenes on wgpu, and the
//! comparison) and `prism-cli` (the `prism` command).

#![warn(missing_docs)]

pub mod assembly;
pub mod blend;
pub mod clip;
pub mod depth;
pub mod draw;
pub mod fragment;
pub mod framebuffer;
pub mod interpolate;
pub mod mesh;
pub mod multisample;
pub mod output;
mod parallel;
pub mod pipeline;
pub mod raster;
pub mod setup;
pub mod state;
pub mod stats;
pub mod texture;
mod tile;
pub mod trace;
pub mod vertex;

pub use draw::{Draw, Program, QUAD_ORDER, Quads};
pub use fragment::{FragmentIn, FragmentOutput, WithDepth};
pub use framebuffer::{ColorFormat, Framebuffer};
pub use interpolate::Varyings;
pub use pipeline::{DrawError, DrawReport, Pipeline};
pub use state::State;
pub use tile::ShadingPath;

/// The unit tests' random numbers: Marsaglia's 64-bit xorshift (13, 7, 17) from `state`
/// (not zero), each call the next state.
#[cfg(test)]
pub(crate) fn xorshift(mut state: u64) -> impl FnMut() -> u64 {
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    }
}
