//! GL's rules, drawn: one test binary for the pipeline's rule tests, so that the pipeline's
//! generic stages are compiled and linked once for all of them, not once per file.
//! - [`draws`]: a draw as a whole (degenerate input, errors, the counts, the trace);
//! - [`pipeline`]: the per-fragment stages (interpolation, depth, culling, blending, early-z,
//!   determinism across thread counts);
//! - [`multisample`]: per-sample coverage, depth, shading once a pixel, the resolve;
//! - [`raster`]: rasterization and clipping against f64 references;
//! - [`paths`]: the fast and lane paths against the reference path, bit for bit.
#[path = "../common/mod.rs"]
mod common;
mod draws;
mod multisample;
mod paths;
mod pipeline;
mod raster;
