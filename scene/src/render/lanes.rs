//! The programs of the shaders that have a four-lane fragment stage (Fresnel and chromatic, per
//! vertex and per fragment, and the sky box) as types rather than closures.
//!
//! The pipeline's lane path (`prism`'s `tile/gather.rs`) calls a program's `fragment4` from one
//! place in its span loop. As a [`Program`] implementation whose methods are
//! `#[inline(always)]`, the shader's lane form and the sampler's SSE2 kernel are inlined there,
//! into the loop; a closure's body cannot be so marked, and one that holds a whole inlined
//! shader is too large for LLVM to inline on its own, so it stayed a call of its own (with the
//! four fragments' varyings passed through memory).

use glam::{Vec2, Vec4};
use prism::draw::{Program, by_fours};
use prism::fragment::FragmentIn;
use prism::mesh::Vertex;
use prism_shaders::arithmetic::{Arithmetic, Exact, Lavapipe, LlvmpipeGl, VertexArithmetic};
use prism_shaders::glsl::SamplerCube;
use prism_shaders::lanes::{WIDE, Wide, from_fn8, map4};
use prism_shaders::{
    Chromatic, ChromaticLanes, ChromaticVaryings, Fresnel, FresnelLanes, FresnelVaryings, SurfaceVaryings, Transforms,
    VertexIn,
};

use super::PreparedSky;
use super::frame::{attributes, with_opacity};

/// The environment as the frame's programs sample it, and whether its four-lane lookups take
/// a level of detail from their lanes: then the lanes must be one 2×2 quad, and its eight-lane
/// lookups two quads (lanes 0–3 and 4–7), and the programs that use them are shaded by quads
/// ([`Program::QUADS`]), two at a time where they can be ([`Program::QUAD_PAIRS`]).
pub trait Environment: SamplerCube + Sync {
    /// Whether the four-lane lookups are quad lookups (a mipmapped sampler).
    const QUADS: bool = false;
    /// What a program shaded one fragment at a time samples: the same values as `self` outside
    /// a quad (a mipmapped sampler's base level).
    type Single: SamplerCube + Sync;
    /// The sampler of single lookups. Such programs are compiled once per `Single` type, not
    /// once per environment.
    fn single(&self) -> &Self::Single;
    /// The sampler for coherent lookups, whose neighbouring pixels read neighbouring texels
    /// (the sky's): the same values, read from the texels as
    /// [`TexelStore::coherent`](prism::texture::TexelStore::coherent) says.
    /// `None` where it is `self` (a trace's recording, which reads the scalar sampler).
    fn coherent(&self) -> Option<Self>
    where
        Self: Sized,
    {
        None
    }
}

impl<'a> Environment for prism::texture::CubeSampler<'a> {
    type Single = Self;
    fn single(&self) -> &Self {
        self
    }
    fn coherent(&self) -> Option<Self> {
        Some(self.with_texel_store(self.texels.coherent()))
    }
}

impl<'a> Environment for prism::texture::MipSampler<'a> {
    const QUADS: bool = true;
    type Single = prism::texture::CubeSampler<'a>;
    fn single(&self) -> &Self::Single {
        &self.base
    }
    fn coherent(&self) -> Option<Self> {
        Some(prism::texture::MipSampler::new(
            self.base.with_texel_store(self.base.texels.coherent()),
            self.levels,
        ))
    }
}

/// A shader with a four-lane fragment stage, in one of its two forms: its varyings, its
/// vertex stage, and its fragment stage one and four fragments at a time.
pub(super) trait LaneShader: Sync {
    /// What its vertex stage hands its fragment stage.
    type Varyings: prism::Varyings + std::fmt::Debug;
    /// The vertex stage.
    fn vertex<A: Arithmetic>(&self, t: &Transforms, v: &VertexIn) -> (Vec4, Self::Varyings);
    /// The vertex stage of eight vertices in prism's arithmetic: the same results as eight
    /// calls of `vertex::<Exact>`.
    fn vertex8(&self, t: &Transforms, v: &[VertexIn; WIDE]) -> [(Vec4, Self::Varyings); WIDE];
    /// The fragment stage.
    fn fragment(&self, t: &Transforms, env: &impl SamplerCube, v: &Self::Varyings) -> Vec4;
    /// The fragment stage of four fragments: the same four results as four calls.
    fn fragment4(&self, t: &Transforms, env: &impl SamplerCube, v: [&Self::Varyings; 4]) -> [Vec4; 4];
    /// The fragment stage of eight fragments, their varyings component-major
    /// ([`Program::fragment8`]): the same eight results as eight calls.
    fn fragment8(&self, t: &Transforms, env: &impl SamplerCube, v: &[Wide]) -> [Vec4; WIDE];
}

/// A shader's per-fragment form (the vertex shader's quantities computed per fragment).
pub(super) struct PerFragment<'a, S>(pub &'a S);

/// The per-vertex form of a shader: the slide's vertex and fragment shaders as they are.
macro_rules! per_vertex {
    ($shader:ident, $varyings:ident, $lanes:ident) => {
        impl LaneShader for $shader {
            type Varyings = $varyings;
            #[inline(always)]
            fn vertex<A: Arithmetic>(&self, t: &Transforms, v: &VertexIn) -> (Vec4, $varyings) {
                $shader::vertex_in::<A>(self, t, v)
            }
            #[inline(always)]
            fn vertex8(&self, t: &Transforms, v: &[VertexIn; WIDE]) -> [(Vec4, $varyings); WIDE] {
                $shader::vertex8(self, t, v)
            }
            #[inline(always)]
            fn fragment(&self, _: &Transforms, env: &impl SamplerCube, v: &$varyings) -> Vec4 {
                $shader::fragment(self, env, v)
            }
            #[inline(always)]
            fn fragment4(&self, _: &Transforms, env: &impl SamplerCube, v: [&$varyings; 4]) -> [Vec4; 4] {
                $shader::fragment4(self, env, v)
            }
            #[inline(always)]
            fn fragment8(&self, _: &Transforms, env: &impl SamplerCube, v: &[Wide]) -> [Vec4; WIDE] {
                $shader::fragment8(self, env, &$lanes::from_components(v))
            }
        }
    };
}

/// The per-fragment form of a shader: position and normal interpolated, the rest per fragment.
macro_rules! per_fragment {
    ($shader:ident) => {
        impl LaneShader for PerFragment<'_, $shader> {
            type Varyings = SurfaceVaryings;
            #[inline(always)]
            fn vertex<A: Arithmetic>(&self, t: &Transforms, v: &VertexIn) -> (Vec4, SurfaceVaryings) {
                SurfaceVaryings::vertex_in::<A>(t, v) // the shader's vertex_per_fragment
            }
            #[inline(always)]
            fn vertex8(&self, t: &Transforms, v: &[VertexIn; WIDE]) -> [(Vec4, SurfaceVaryings); WIDE] {
                let (position, surface) = SurfaceVaryings::vertex8(t, v);
                from_fn8(|l| (position.lane(l), surface.lane(l)))
            }
            #[inline(always)]
            fn fragment(&self, t: &Transforms, env: &impl SamplerCube, v: &SurfaceVaryings) -> Vec4 {
                self.0.fragment_per_fragment(t, env, v)
            }
            #[inline(always)]
            fn fragment4(&self, t: &Transforms, env: &impl SamplerCube, v: [&SurfaceVaryings; 4]) -> [Vec4; 4] {
                self.0.fragment_per_fragment4(t, env, v)
            }
            #[inline(always)]
            fn fragment8(&self, t: &Transforms, env: &impl SamplerCube, v: &[Wide]) -> [Vec4; WIDE] {
                by_fours(v, |_, s| self.0.fragment_per_fragment4(t, env, s))
            }
        }
    };
}

per_vertex!(Fresnel, FresnelVaryings, FresnelLanes);
per_vertex!(Chromatic, ChromaticVaryings, ChromaticLanes);
per_fragment!(Fresnel);
per_fragment!(Chromatic);

/// An object drawn with a [`LaneShader`]: its transforms, the environment, and its opacity
/// (the shader's alpha times it).
pub(super) struct LaneProgram<'a, Sh, S> {
    pub shader: Sh,
    pub transforms: &'a Transforms,
    pub env: &'a S,
    pub opacity: f32,
    /// The vertex stage's arithmetic.
    pub arithmetic: VertexArithmetic,
}

impl<Sh: LaneShader, S: Environment> Program<Vertex> for LaneProgram<'_, Sh, S> {
    type Varyings = Sh::Varyings;
    type Output = Vec4;
    const LANES: bool = true;
    const QUADS: bool = S::QUADS;
    // A quad environment's eight-lane lookups are two quads' (`Environment`).
    const QUAD_PAIRS: bool = S::QUADS;
    // The slide shaders and the sky read no gl_FragCoord, gl_FrontFacing or gl_PrimitiveID.
    const BUILT_INS: bool = false;

    #[inline(always)]
    fn vertex(&self, v: &Vertex) -> (Vec4, Sh::Varyings) {
        match self.arithmetic {
            VertexArithmetic::Exact => self.shader.vertex::<Exact>(self.transforms, &attributes(v)),
            VertexArithmetic::Lavapipe => self.shader.vertex::<Lavapipe>(self.transforms, &attributes(v)),
            VertexArithmetic::LlvmpipeGl => self.shader.vertex::<LlvmpipeGl>(self.transforms, &attributes(v)),
        }
    }

    /// Eight vertices in lanes in prism's arithmetic; the drivers' models one by one.
    #[inline(always)]
    fn vertex8(&self, v: &[Vertex; WIDE]) -> [(Vec4, Sh::Varyings); WIDE] {
        match self.arithmetic {
            VertexArithmetic::Exact => self.shader.vertex8(self.transforms, &from_fn8(|l| attributes(&v[l]))),
            _ => from_fn8(|l| self.vertex(&v[l])),
        }
    }

    #[inline(always)]
    fn fragment(&self, _: &FragmentIn, v: &Sh::Varyings) -> Vec4 {
        with_opacity(self.shader.fragment(self.transforms, self.env, v), self.opacity)
    }

    #[inline(always)]
    fn fragment4(&self, _: &[FragmentIn; 4], v: [&Sh::Varyings; 4]) -> [Vec4; 4] {
        map4(self.shader.fragment4(self.transforms, self.env, v), |c| {
            with_opacity(c, self.opacity)
        })
    }

    #[inline(always)]
    fn fragment8(&self, _: &[FragmentIn; WIDE], v: &[Wide]) -> [Vec4; WIDE] {
        self.shader
            .fragment8(self.transforms, self.env, v)
            .map(|c| with_opacity(c, self.opacity))
    }
}

/// The sky box's program: the full-screen triangle's NDC as its varying, the environment
/// along the eye ray through it.
pub(super) struct SkyProgram<'a, S> {
    pub sky: &'a PreparedSky,
    pub env: &'a S,
}

impl<S: Environment> Program<Vec2> for SkyProgram<'_, S> {
    type Varyings = Vec2;
    type Output = Vec4;
    const LANES: bool = true;
    const QUADS: bool = S::QUADS;
    // A quad environment's eight-lane lookups are two quads' (`Environment`).
    const QUAD_PAIRS: bool = S::QUADS;
    // The slide shaders and the sky read no gl_FragCoord, gl_FrontFacing or gl_PrimitiveID.
    const BUILT_INS: bool = false;

    #[inline(always)]
    fn vertex(&self, &ndc: &Vec2) -> (Vec4, Vec2) {
        // On the far plane (window depth 1), where it is drawn behind the objects.
        (ndc.extend(1.0).extend(1.0), ndc)
    }

    #[inline(always)]
    fn fragment(&self, _: &FragmentIn, ndc: &Vec2) -> Vec4 {
        self.env.texture(self.sky.ray(*ndc))
    }

    #[inline(always)]
    fn fragment4(&self, _: &[FragmentIn; 4], ndc: [&Vec2; 4]) -> [Vec4; 4] {
        let [a, b, c, d] = map4(ndc, |ndc| self.sky.ray(*ndc));
        self.env.texture4([&a, &b, &c, &d])
    }

    #[inline(always)]
    fn fragment8(&self, _: &[FragmentIn; WIDE], ndc: &[Wide]) -> [Vec4; WIDE] {
        self.env.texture8(&self.sky.ray8(ndc[0], ndc[1]))
    }
}
