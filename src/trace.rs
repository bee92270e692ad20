//! Following one pixel through the pipeline: what every stage did to it, fragment by fragment.
//!
//! Asked for with [`crate::pipeline::Pipeline::draw_traced`]; a draw that does not ask pays
//! nothing (the traced pixel is split out of its span, so the fast path is the untraced one).

use glam::Vec4;

use crate::interpolate::Barycentrics;

/// What the depth test did to a fragment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DepthOutcome {
    /// The test is disabled.
    Disabled,
    /// It passed.
    Passed,
    /// It failed: the fragment was dropped.
    Failed,
}

/// One fragment at the traced pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FragmentRecord<V> {
    /// Index of the API triangle in the draw.
    pub primitive: u32,
    /// `gl_FrontFacing`.
    pub front_facing: bool,
    /// Window-space and perspective-corrected barycentrics at the pixel centre.
    pub barycentrics: Barycentrics,
    /// The vertex shader's varyings at the API triangle's three vertices, in index order
    /// (before clipping: a clipped triangle's new vertices lie between these).
    pub vertex_varyings: [V; 3],
    /// The interpolated varyings the fragment closure saw.
    pub varyings: V,
    /// Window depth interpolated at the centre (clamped to the depth range).
    pub depth: f32,
    /// The depth stored at the pixel before the test.
    pub stored_depth: f32,
    /// The depth test's result.
    pub depth_test: DepthOutcome,
    /// The closure's colour, `None` if it discarded (or was not run after a failed early test).
    pub shader_output: Option<Vec4>,
    /// The colour stored after blending and the framebuffer's conversion, if written (of its
    /// first sample written, multisampled).
    pub written: Option<Vec4>,
    /// Multisampled, what happened to each of the pixel's samples; `None` single-sampled.
    pub samples: Option<SampleMasks>,
}

/// A multisampled fragment's samples (bit `s` for sample `s` in the sample-position order,
/// [`crate::multisample::positions`]): which the triangle covers, which of those pass the depth
/// test at their own depth (all of them with the test off), and which are written.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SampleMasks {
    /// Samples a pixel.
    pub count: u32,
    /// Covered by the triangle (GL §14.3.1).
    pub covered: u32,
    /// Of those, passing the depth test, early or late.
    pub passed: u32,
    /// Of those, written (none when the shader discarded, or an early test failed them all).
    pub written: u32,
}

/// All fragments one draw produced at one pixel, in the order they were processed.
#[derive(Clone, Debug, PartialEq)]
pub struct PixelTrace<V> {
    /// Window x (origin lower left).
    pub x: u32,
    /// Window y (origin lower left).
    pub y: u32,
    /// The fragments, in API order.
    pub fragments: Vec<FragmentRecord<V>>,
}
