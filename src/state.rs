//! Fixed-function state: everything about a draw that is not a shader.
//!
//! GL keeps this state in the context (`glViewport`, `glDepthFunc`, `glCullFace`, …); prism keeps
//! it in one plain value, [`State`], handed to every draw. Each field names the GL call it mirrors.
//! Where GL leaves a choice to the implementation (the fill rule, the clip-space depth range of
//! the API prism is compared with), the choice is a field here, never a hidden constant.

/// The viewport rectangle in window pixels, origin at the lower left (`glViewport`, GL 4.6 §13.8.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Viewport {
    /// Left edge, in pixels.
    pub x: i32,
    /// Bottom edge, in pixels (GL's window origin is the lower left).
    pub y: i32,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl Viewport {
    /// A viewport covering a `width`×`height` framebuffer.
    pub const fn full(width: u32, height: u32) -> Self {
        Viewport {
            x: 0,
            y: 0,
            width,
            height,
        }
    }
}

/// Which clip-space depth range the projection produces (`glClipControl`'s depth mode).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ClipDepth {
    /// GL's default: `-w ≤ z ≤ w`, mapped to the depth range by `zw = (f-n)/2·zd + (n+f)/2`.
    #[default]
    NegativeOneToOne,
    /// Vulkan/WebGPU (and `GL_ZERO_TO_ONE`): `0 ≤ z ≤ w`, mapped by `zw = n + (f-n)·zd`.
    ZeroToOne,
}

/// Which pixel centres exactly on a triangle edge belong to the triangle.
///
/// GL only requires that a centre on an edge shared by two triangles is drawn exactly once
/// (GL 4.6 §14.6.1); how is up to the implementation. Both rules below do that.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FillRule {
    /// The Vulkan/D3D top-left rule in a y-down framebuffer: a centre on an edge is inside when
    /// the edge is a left edge, or a horizontal edge at the top of the triangle *as displayed*.
    /// What wgpu does, on lavapipe and on real GPUs.
    #[default]
    Vulkan,
    /// The same rule applied in GL's y-up window coordinates: left edges and horizontal edges at
    /// the *bottom* of the triangle as displayed. Mesa's GL drivers choose this mirror for the
    /// usual y-up framebuffer (`bottom_edge_rule` in `lp_setup_tri.c`).
    Gl,
}

/// Which triangles face culling removes (`glCullFace`, `glEnable(GL_CULL_FACE)`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CullMode {
    /// Culling disabled (GL's default).
    #[default]
    None,
    /// Cull front faces.
    Front,
    /// Cull back faces.
    Back,
}

/// Which winding is the front face (`glFrontFace`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FrontFace {
    /// Counter-clockwise in window coordinates is front (GL's default).
    #[default]
    Ccw,
    /// Clockwise is front.
    Cw,
}

/// A depth comparison (`glDepthFunc`, GL 4.6 §17.3.4): the fragment passes when
/// `fragment_depth OP stored_depth`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CompareFunc {
    /// Never passes.
    Never,
    /// `<` (GL's default).
    #[default]
    Less,
    /// `==`.
    Equal,
    /// `<=`.
    LessEqual,
    /// `>`.
    Greater,
    /// `!=`.
    NotEqual,
    /// `>=`.
    GreaterEqual,
    /// Always passes.
    Always,
}

impl CompareFunc {
    /// Applies the comparison to a fragment depth and the stored depth.
    #[inline(always)]
    pub fn passes(self, fragment: f32, stored: f32) -> bool {
        match self {
            CompareFunc::Never => false,
            CompareFunc::Less => fragment < stored,
            CompareFunc::Equal => fragment == stored,
            CompareFunc::LessEqual => fragment <= stored,
            CompareFunc::Greater => fragment > stored,
            CompareFunc::NotEqual => fragment != stored,
            CompareFunc::GreaterEqual => fragment >= stored,
            CompareFunc::Always => true,
        }
    }
}

/// The depth test (`glEnable(GL_DEPTH_TEST)`, `glDepthFunc`, `glDepthMask`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DepthState {
    /// Whether the test runs at all. With it off, depth is neither read nor written (GL 4.6
    /// §17.3.4: "the depth buffer is not updated" when the test is disabled).
    pub test: bool,
    /// The comparison.
    pub func: CompareFunc,
    /// `glDepthMask`: whether passing fragments write their depth.
    pub write: bool,
}

impl DepthState {
    /// No depth test (GL's default state).
    pub const DISABLED: DepthState = DepthState {
        test: false,
        func: CompareFunc::Less,
        write: true,
    };
    /// `GL_LESS` with depth writes: the usual opaque-geometry setting.
    pub const LESS_WRITE: DepthState = DepthState {
        test: true,
        func: CompareFunc::Less,
        write: true,
    };
    /// `GL_LESS` without depth writes: translucent geometry drawn after the opaque.
    pub const LESS_READ_ONLY: DepthState = DepthState {
        test: true,
        func: CompareFunc::Less,
        write: false,
    };
}

impl Default for DepthState {
    fn default() -> Self {
        DepthState::LESS_WRITE
    }
}

/// A blend factor (`glBlendFunc`, GL 4.6 §17.3.6.2, table 17.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum BlendFactor {
    Zero,
    One,
    SrcColor,
    OneMinusSrcColor,
    DstColor,
    OneMinusDstColor,
    SrcAlpha,
    OneMinusSrcAlpha,
    DstAlpha,
    OneMinusDstAlpha,
}

/// A blend equation (`glBlendEquation`, GL 4.6 §17.3.6.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BlendEquation {
    /// `src·sfactor + dst·dfactor`.
    #[default]
    Add,
    /// `src·sfactor - dst·dfactor`.
    Subtract,
    /// `dst·dfactor - src·sfactor`.
    ReverseSubtract,
    /// Component-wise minimum (factors ignored).
    Min,
    /// Component-wise maximum (factors ignored).
    Max,
}

/// Blending (`glEnable(GL_BLEND)`, `glBlendFuncSeparate`, `glBlendEquation`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BlendState {
    /// Source factor for RGB.
    pub src_rgb: BlendFactor,
    /// Destination factor for RGB.
    pub dst_rgb: BlendFactor,
    /// Source factor for alpha.
    pub src_alpha: BlendFactor,
    /// Destination factor for alpha.
    pub dst_alpha: BlendFactor,
    /// The equation, for all four channels.
    pub equation: BlendEquation,
    /// How the blend is computed on a fixed-point (RGBA8) colour buffer.
    pub arithmetic: BlendArithmetic,
}

/// How a blend is computed on a fixed-point (RGBA8) colour buffer; a float buffer always
/// blends in f32. GL leaves the precision to the implementation (§17.3.6).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BlendArithmetic {
    /// In f32 on the unorm values, rounded once when stored: prism's reference.
    #[default]
    Float,
    /// In 8-bit integers, as Mesa's llvmpipe and lavapipe blend an RGBA8 target: the source
    /// rounded to a byte first, each product `a·b/255` rounded to nearest, sums saturated.
    Unorm8,
}

impl BlendArithmetic {
    /// Both, the default first.
    pub const ALL: [BlendArithmetic; 2] = [BlendArithmetic::Float, BlendArithmetic::Unorm8];

    /// The name scene files and `--blend-arithmetic` use.
    pub const fn name(self) -> &'static str {
        match self {
            BlendArithmetic::Float => "float",
            BlendArithmetic::Unorm8 => "unorm8",
        }
    }

    /// The arithmetic named `name`, if any.
    pub fn parse(name: &str) -> Option<BlendArithmetic> {
        BlendArithmetic::ALL.into_iter().find(|a| a.name() == name)
    }
}

impl BlendState {
    /// `glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA)`: classic transparency.
    pub const ALPHA: BlendState = BlendState {
        src_rgb: BlendFactor::SrcAlpha,
        dst_rgb: BlendFactor::OneMinusSrcAlpha,
        src_alpha: BlendFactor::SrcAlpha,
        dst_alpha: BlendFactor::OneMinusSrcAlpha,
        equation: BlendEquation::Add,
        arithmetic: BlendArithmetic::Float,
    };
    /// `glBlendFunc(GL_ONE, GL_ZERO)`: the source as it is, through the blending unit (the
    /// image of no blending, at blending's cost).
    pub const REPLACE: BlendState = BlendState {
        src_rgb: BlendFactor::One,
        dst_rgb: BlendFactor::Zero,
        src_alpha: BlendFactor::One,
        dst_alpha: BlendFactor::Zero,
        equation: BlendEquation::Add,
        arithmetic: BlendArithmetic::Float,
    };
    /// `glBlendFunc(GL_ONE, GL_ONE)`: additive.
    pub const ADDITIVE: BlendState = BlendState {
        src_rgb: BlendFactor::One,
        dst_rgb: BlendFactor::One,
        src_alpha: BlendFactor::One,
        dst_alpha: BlendFactor::One,
        equation: BlendEquation::Add,
        arithmetic: BlendArithmetic::Float,
    };
}

/// The arithmetic that interpolates window depth, `1/w` and the varyings across a triangle.
/// GL defines the values (§14.6.1, equations 14.9 and 14.10), not their rounding; in a shader
/// that amplifies a lookup direction, an ulp of a varying can move a texel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Interpolation {
    /// prism's: planes of `λk/wk` from the snapped vertices, computed in f64 and anchored at the
    /// triangle's first pixel, evaluated in f32 without fused operations.
    #[default]
    Exact,
    /// Mesa's llvmpipe and lavapipe (gallivm), in a y-down framebuffer: plane coefficients in
    /// f32 from the unsnapped window positions, anchored at the framebuffer's origin, evaluated
    /// with fused multiply-adds ([`crate::interpolate::driver`]); the triangles cut by Mesa's
    /// clipper ([`crate::clip::mesa`]). Such draws take the reference path.
    Llvmpipe {
        /// Which vertex of a clockwise triangle the driver puts first: with the first-vertex
        /// provoking convention (Vulkan's, `true`) the triangle `a, b, c` is set up as
        /// `a, c, b`; with the last-vertex one (GL's default) as `b, a, c`.
        first_vertex_convention: bool,
    },
}

impl Interpolation {
    /// Every model, the default first.
    pub const ALL: [Interpolation; 3] = [
        Interpolation::Exact,
        Interpolation::Llvmpipe {
            first_vertex_convention: true,
        },
        Interpolation::Llvmpipe {
            first_vertex_convention: false,
        },
    ];

    /// The name scene files and `--interpolation` use.
    pub const fn name(self) -> &'static str {
        match self {
            Interpolation::Exact => "exact",
            Interpolation::Llvmpipe {
                first_vertex_convention: true,
            } => "llvmpipe",
            Interpolation::Llvmpipe {
                first_vertex_convention: false,
            } => "llvmpipe-last-vertex",
        }
    }

    /// The model named `name`, if any.
    pub fn parse(name: &str) -> Option<Interpolation> {
        Interpolation::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// A scissor rectangle in window pixels, origin lower left (`glScissor`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Scissor {
    /// Left edge.
    pub x: i32,
    /// Bottom edge.
    pub y: i32,
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
}

/// All fixed-function state of a draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// `glViewport`. `None` covers the whole framebuffer.
    pub viewport: Option<Viewport>,
    /// `glDepthRange(n, f)`, default `(0, 1)`.
    pub depth_range: (f32, f32),
    /// The clip-space depth convention of the projection.
    pub clip_depth: ClipDepth,
    /// The rule for pixel centres exactly on an edge.
    pub fill_rule: FillRule,
    /// Face culling.
    pub cull: CullMode,
    /// Which winding is front.
    pub front_face: FrontFace,
    /// The depth test.
    pub depth: DepthState,
    /// Blending; `None` writes the fragment colour as it is.
    pub blend: Option<BlendState>,
    /// `glScissor`; `None` disables the scissor test.
    pub scissor: Option<Scissor>,
    /// Whether the depth test may run before the fragment shader when the shader does not write
    /// depth. On by default; turning it off never changes the image, only the cost.
    pub early_z: bool,
    /// The value written to the framebuffer's coverage buffer (when it has one) by this draw's
    /// fragments: `object_id + 1`, so 0 means "no geometry".
    pub object_id: u32,
    /// Every varying interpolated as GLSL's `centroid` qualifier asks: in a multisampled draw,
    /// in a pixel the triangle does not fully cover, at its first covered sample (in sample
    /// order) instead of the centre. Off by default (GLSL's default); `gl_FragCoord` stays the
    /// centre's either way, and single-sampled draws are not affected.
    pub centroid: bool,
    /// The arithmetic of interpolation: prism's own (the default), or a driver's, to compare
    /// with that driver.
    pub interpolation: Interpolation,
    /// Not a GL state: every component of every vertex's varyings moved this many ulps (units
    /// in the last place, towards +∞ for positive counts) after the vertex stage. 0, the
    /// default, is GL's pipeline. A probe of a pixel's conditioning: how far the vertex
    /// stage's last bit, which drivers round differently, moves it (`prism compare`).
    pub varyings_ulps: i32,
}

impl Default for State {
    fn default() -> Self {
        State {
            viewport: None,
            depth_range: (0.0, 1.0),
            clip_depth: ClipDepth::NegativeOneToOne,
            fill_rule: FillRule::Vulkan,
            cull: CullMode::None,
            front_face: FrontFace::Ccw,
            depth: DepthState::LESS_WRITE,
            blend: None,
            scissor: None,
            early_z: true,
            interpolation: Interpolation::Exact,
            object_id: 0,
            centroid: false,
            varyings_ulps: 0,
        }
    }
}
