//! # prism: the OpenGL pipeline on the CPU
//!
//! (The stage diagram and module map are filled in as the stages land.)

#![warn(missing_docs)]
pub mod gpu;
