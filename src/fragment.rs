//! Fragment shading (GL 4.6 §15): the fragment closure runs once per covered pixel that survives
//! the early depth test.
//!
//! Input: the fragment's built-ins ([`FragmentIn`]: `gl_FragCoord`, `gl_FrontFacing`) and its
//! interpolated varyings. Output: a colour, a colour and a depth (`gl_FragDepth`), or a discard,
//! through [`FragmentOutput`]. What a closure returns also tells the pipeline, at compile time,
//! whether the early depth test is allowed: it is unless the shader writes depth.

use glam::{Vec2, Vec4};
use prism_shaders::lanes::{WIDE, Wide};

/// The fragment stage as the per-pixel paths call it: one fragment, or four at once.
///
/// A draw's [`Program`](crate::Program) is one; see [`Program::fragment4`](crate::Program::fragment4).
pub(crate) trait FragmentStage<V>: Sync {
    /// What a fragment's shading returns.
    type Output: FragmentOutput;
    /// Whether [`shade4`](Self::shade4) is a lane-wide form, worth gathering fragments for.
    const LANES: bool;
    /// Whether [`shade4`](Self::shade4) must be given whole 2×2 quads
    /// ([`crate::Program::QUADS`]).
    const QUADS: bool;
    /// Whether [`shade8`](Self::shade8) of a quad stage is a lane-wide form of two quads
    /// ([`crate::Program::QUAD_PAIRS`]).
    const QUAD_PAIRS: bool;
    /// Whether the stage reads its [`FragmentIn`]s ([`crate::Program::BUILT_INS`]).
    const BUILT_INS: bool;
    /// Shades one fragment.
    fn shade(&self, fragment: &FragmentIn, varyings: &V) -> Self::Output;
    /// Shades four fragments: the same four results as four calls of [`shade`](Self::shade).
    fn shade4(&self, fragments: &[FragmentIn; 4], varyings: [&V; 4]) -> [Self::Output; 4];
    /// Shades eight fragments, their varyings component-major (`varyings[c][l]`): the same
    /// eight results as eight calls of [`shade`](Self::shade).
    fn shade8(&self, fragments: &[FragmentIn; WIDE], varyings: &[Wide]) -> [Self::Output; WIDE];
}

/// The built-in inputs of a fragment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FragmentIn {
    /// `gl_FragCoord`: window `x, y` of the pixel centre, window depth `z`, and `1/w`.
    pub frag_coord: Vec4,
    /// `gl_FrontFacing`.
    pub front_facing: bool,
    /// `gl_PrimitiveID`: the triangle's index in the draw, in API order (a clipped triangle's
    /// pieces keep it).
    pub primitive_id: u32,
    /// `gl_HelperInvocation`: a lane of a quad shaded only so that its neighbours have
    /// derivatives (a pixel the triangle does not cover, or that failed the early depth test);
    /// its output is dropped. Only a program shaded by quads ([`crate::Draw::with_quads`]) sees
    /// one.
    pub helper: bool,
}

impl FragmentIn {
    /// The pixel centre in window coordinates.
    pub fn xy(&self) -> Vec2 {
        self.frag_coord.truncate().truncate()
    }
}

/// A colour with a shader-written depth (`gl_FragDepth`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WithDepth {
    /// `gl_FragColor`.
    pub color: Vec4,
    /// `gl_FragDepth`, clamped to the depth range's [0, 1] as GL does.
    pub depth: f32,
}

/// What a fragment closure may return.
///
/// - `Vec4`: a colour.
/// - `Option<Vec4>`: `None` is `discard`.
/// - `WithDepth`, `Option<WithDepth>`: a colour and `gl_FragDepth` (disables early depth tests).
pub trait FragmentOutput {
    /// Whether the shader writes depth; if it does, the depth test must wait for it.
    const WRITES_DEPTH: bool;
    /// Whether the shader may discard.
    const CAN_DISCARD: bool;
    /// The colour and, when written, the depth; `None` for a discarded fragment.
    fn resolve(self) -> Option<(Vec4, Option<f32>)>;
}

impl FragmentOutput for Vec4 {
    const WRITES_DEPTH: bool = false;
    const CAN_DISCARD: bool = false;
    #[inline(always)]
    fn resolve(self) -> Option<(Vec4, Option<f32>)> {
        Some((self, None))
    }
}

impl FragmentOutput for Option<Vec4> {
    const WRITES_DEPTH: bool = false;
    const CAN_DISCARD: bool = true;
    #[inline(always)]
    fn resolve(self) -> Option<(Vec4, Option<f32>)> {
        self.map(|c| (c, None))
    }
}

impl FragmentOutput for WithDepth {
    const WRITES_DEPTH: bool = true;
    const CAN_DISCARD: bool = false;
    #[inline(always)]
    fn resolve(self) -> Option<(Vec4, Option<f32>)> {
        let d = if self.depth.is_nan() {
            0.0
        } else {
            self.depth.clamp(0.0, 1.0)
        };
        Some((self.color, Some(d)))
    }
}

impl FragmentOutput for Option<WithDepth> {
    const WRITES_DEPTH: bool = true;
    const CAN_DISCARD: bool = true;
    #[inline(always)]
    fn resolve(self) -> Option<(Vec4, Option<f32>)> {
        self.and_then(WithDepth::resolve)
    }
}
