//! The texture unit: one test binary for the cube maps' tests, so that prism is linked once for
//! them.
//! - [`cubemap`]: face selection, filtering, seamless edges and corners;
//! - [`cubemap_files`]: six faces from files, and the loading errors;
//! - [`environment`]: environments from one image (crosses, panoramas);
//! - [`cubemap_lanes`]: the four-lane sampler against the scalar one at every SIMD level;
//! - [`filter_models`]: the texture arithmetic models;
//! - [`mipmaps`]: the levels, the level of detail, and quad lookups;
//! - [`mip_lanes`]: mipmapped lookups in four and eight lanes against the scalar ones.

#[path = "../common/mod.rs"]
mod common;
mod cubemap;
mod cubemap_files;
mod cubemap_lanes;
mod environment;
mod filter_models;
mod mip_lanes;
mod mipmaps;
