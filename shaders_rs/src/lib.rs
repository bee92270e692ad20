//! # prism-shaders: the refraction lecture in code
//!
//! GLSL's vocabulary in Rust ([`glsl`]), the optics the lecture teaches ([`optics`]), and the
//! slide shaders as plain functions that read like the slides, each beside its WGSL twin.
//! Nothing here knows about rasterization: shaders see vertices, varyings and a [`SamplerCube`].

pub mod glsl;

pub use glsl::SamplerCube;
