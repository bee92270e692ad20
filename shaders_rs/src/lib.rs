//! # prism-shaders: the refraction lecture in code
//!
//! GLSL's vocabulary in Rust ([`glsl`]), the optics the lecture teaches ([`optics`], with the
//! index table in [`materials`]), and the slide shaders as plain functions that read like the
//! slides, each beside its WGSL twin, with one shader for the objects that are not glass:
//!
//! | module | shader | WGSL twin |
//! |---|---|---|
//! | [`fresnel`] | reflection + refraction mixed by Schlick's Fresnel term | `fresnel.wgsl` |
//! | [`chromatic`] | the same with one refraction per colour channel | `chromatic.wgsl` |
//! | [`phong_refract`] | the local light model with a transmitted (refracted) term | `phong_refract.wgsl` |
//! | [`plain`] | a constant colour under a headlight, both faces lit | `plain.wgsl` |
//!
//! Each shader has a per-vertex form as on the slides (`vertex`, `fragment`) and a per-fragment
//! form (`vertex_per_fragment`, `fragment_per_fragment`) over the shared [`SurfaceVaryings`].
//! Nothing here knows about rasterization: shaders see vertices ([`VertexIn`]), uniforms
//! ([`Transforms`]), varyings and a [`SamplerCube`].
//!
//! Every WGSL twin (each module's `WGSL`) is [`PREAMBLE_WGSL`] (`preamble.wgsl`, the twin of
//! [`transforms`]: the bindings, `VertexIn`, `SurfaceVaryings` and its vertex stage) followed by
//! the shader's own file, which defines its `Uniforms` and its entry points.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod chromatic;
pub mod fresnel;
pub mod glsl;
pub mod materials;
pub mod optics;
pub mod phong_refract;
pub mod plain;
pub mod transforms;

pub use chromatic::{Chromatic, ChromaticVaryings};
pub use fresnel::{Fresnel, FresnelVaryings};
pub use glsl::SamplerCube;
pub use materials::{Material, UnknownMaterial};
pub use phong_refract::{Light, PhongMaterial, PhongRefract, PhongVaryings};
pub use plain::Plain;
pub use transforms::{PREAMBLE_WGSL, SurfaceVaryings, Transforms, VertexIn};
