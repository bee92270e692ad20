//! The Orange Book's chromatic aberration shader (OpenGL Shading Language, 3rd ed., §14.4): the
//! Fresnel shader with one refraction per colour channel, each with its own `Eta`.
//!
//! Per-vertex ([`Chromatic::vertex`], [`Chromatic::fragment`]) as on the slide, and per-fragment
//! ([`Chromatic::vertex_per_fragment`], [`Chromatic::fragment_per_fragment`]) with the same
//! constants. Its WGSL twin is [`WGSL`] (`chromatic.wgsl`), line for line; the slide's own GLSL is
//! [`GLSL_VERTEX`] and [`GLSL_FRAGMENT`] (`chromatic.vert`, `chromatic.frag`), which the `prism-glsl`
//! backend runs on desktop OpenGL.

use crate::lanes::{Vec3x8, WIDE, Wide, from_fn4, from_fn8, map4};
use glam::{Vec3, Vec3A, Vec4};

use crate::arithmetic::{Arithmetic, Exact};
use crate::glsl::{SamplerCube, mix};
use crate::glsl8::{dot8, neg8, normalize8, pow8, reflect8, refract8};
use crate::transforms::{
    PACKED_TRANSFORMS_LEN, SurfaceVaryings, Transforms, VertexIn, through_texture_matrix_in, through_texture_matrix8,
};

/// The WGSL twin of this shader, [`PREAMBLE_WGSL`](crate::PREAMBLE_WGSL) then `chromatic.wgsl`
/// (entry points `vs_main`, `fs_main`, `vs_per_fragment`, `fs_per_fragment`; uniforms as
/// [`Chromatic::uniforms`] packs them).
pub const WGSL: &str = concat!(include_str!("preamble.wgsl"), include_str!("chromatic.wgsl"));

/// The slide's vertex shader as written (`chromatic.vert`, GLSL 1.40): attributes `MCVertex`,
/// `MCNormal`; uniforms `MVMatrix`, `MVPMatrix`, `NormalMatrix`, `TextureMatrix` and the
/// shader's parameters by the slide's names, initialised to the slide's values (the
/// [`Default`] here).
pub const GLSL_VERTEX: &str = include_str!("chromatic.vert");

/// The slide's fragment shader as written (`chromatic.frag`, GLSL 1.40): the environment is the
/// `samplerCube Cubemap`, the colour `gl_FragColor`.
pub const GLSL_FRAGMENT: &str = include_str!("chromatic.frag");

/// The shader's uniforms, slide values by default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chromatic {
    /// `EtaR`: ratio of indices for red (0.65 on the slide).
    pub eta_r: f32,
    /// `EtaG`: ratio of indices for green (0.67); also gives the Fresnel term `F`.
    pub eta_g: f32,
    /// `EtaB`: ratio of indices for blue (0.69).
    pub eta_b: f32,
    /// `FresnelPower`: Schlick's exponent (5 on the slide).
    pub fresnel_power: f32,
}

impl Default for Chromatic {
    /// `EtaR = 0.65`, `EtaG = 0.67`, `EtaB = 0.69`, `FresnelPower = 5.0`.
    fn default() -> Self {
        Self {
            eta_r: 0.65,
            eta_g: 0.67,
            eta_b: 0.69,
            fresnel_power: 5.0,
        }
    }
}

/// The varyings the vertex shader hands the fragment shader.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ChromaticVaryings {
    /// `Reflect`: the reflected direction, through `TextureMatrix`.
    pub reflect: Vec3,
    /// `RefractR`: the refracted direction for red, through `TextureMatrix`.
    pub refract_r: Vec3,
    /// `RefractG`: the refracted direction for green, through `TextureMatrix`.
    pub refract_g: Vec3,
    /// `RefractB`: the refracted direction for blue, through `TextureMatrix`.
    pub refract_b: Vec3,
    /// `Ratio`: the fraction of reflected light.
    pub ratio: f32,
}

/// [`ChromaticVaryings`] of eight fragments, component-major.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ChromaticLanes {
    /// `Reflect`.
    pub reflect: Vec3x8,
    /// `RefractR`.
    pub refract_r: Vec3x8,
    /// `RefractG`.
    pub refract_g: Vec3x8,
    /// `RefractB`.
    pub refract_b: Vec3x8,
    /// `Ratio`.
    pub ratio: Wide,
}

impl ChromaticLanes {
    /// The varyings whose components, in [`ChromaticVaryings`]' field order, are `c[..13]`.
    #[inline(always)]
    pub fn from_components(c: &[Wide]) -> ChromaticLanes {
        ChromaticLanes {
            reflect: Vec3x8::from_components(&c[0..3]),
            refract_r: Vec3x8::from_components(&c[3..6]),
            refract_g: Vec3x8::from_components(&c[6..9]),
            refract_b: Vec3x8::from_components(&c[9..12]),
            ratio: c[12],
        }
    }
}

/// The number of floats of [`Chromatic::uniforms`]: 4 matrices of 16, then `eta_r`, `eta_g`,
/// `eta_b`, `fresnel_power`.
pub const UNIFORMS_LEN: usize = PACKED_TRANSFORMS_LEN + 4;

impl Chromatic {
    /// The vertex shader, per vertex as on the slide.
    #[inline]
    pub fn vertex(&self, t: &Transforms, v: &VertexIn) -> (Vec4, ChromaticVaryings) {
        self.vertex_in::<Exact>(t, v)
    }

    /// [`vertex`](Self::vertex) in arithmetic `A` ([`crate::arithmetic`]).
    #[inline]
    pub fn vertex_in<A: Arithmetic>(&self, t: &Transforms, v: &VertexIn) -> (Vec4, ChromaticVaryings) {
        let (gl_position, s) = SurfaceVaryings::vertex_in::<A>(t, v); // vec4 ecPosition = MVMatrix * MCVertex; gl_Position = MVPMatrix * MCVertex;
        let i = A::normalize(s.ec_position); // vec3 i = normalize(ecPosition.xyz / ecPosition.w);
        let n = s.normal; // vec3 n = normalize(NormalMatrix * MCNormal);
        (gl_position, self.varyings_in::<A>(t, i, n))
    }

    /// [`vertex`](Self::vertex) for eight vertices at once, component-major
    /// ([`crate::glsl8`]): line for line the same shader, the same bits in each lane.
    #[inline(always)]
    pub fn vertex8(&self, t: &Transforms, v: &[VertexIn; WIDE]) -> [(Vec4, ChromaticVaryings); WIDE] {
        let (gl_position, s) = SurfaceVaryings::vertex8(t, v); // vec4 ecPosition = MVMatrix * MCVertex; gl_Position = MVPMatrix * MCVertex;
        let i = normalize8(&s.ec_position); // vec3 i = normalize(ecPosition.xyz / ecPosition.w);
        let n = s.normal; // vec3 n = normalize(NormalMatrix * MCNormal);
        let eta_g = self.eta_g;
        let f = ((1.0 - eta_g) * (1.0 - eta_g)) / ((1.0 + eta_g) * (1.0 + eta_g)); // const float F = ((1.0-EtaG) * (1.0-EtaG)) / ((1.0+EtaG) * (1.0+EtaG));
        let cosine = dot8(&neg8(&i), &n);
        let power = pow8(&from_fn8(|l| 1.0 - cosine[l]), self.fresnel_power);
        let ratio: Wide = from_fn8(|l| f + (1.0 - f) * power[l]); // Ratio = F + (1.0 - F) * pow((1.0 - dot(-i, n)), FresnelPower);
        let refract_r = refract8(&i, &n, self.eta_r); // RefractR = refract(i, n, EtaR);
        let refract_r = through_texture_matrix8(t, &refract_r); // RefractR = vec3(TextureMatrix * vec4(RefractR, 1.0));
        let refract_g = refract8(&i, &n, self.eta_g); // RefractG = refract(i, n, EtaG);
        let refract_g = through_texture_matrix8(t, &refract_g); // RefractG = vec3(TextureMatrix * vec4(RefractG, 1.0));
        let refract_b = refract8(&i, &n, self.eta_b); // RefractB = refract(i, n, EtaB);
        let refract_b = through_texture_matrix8(t, &refract_b); // RefractB = vec3(TextureMatrix * vec4(RefractB, 1.0));
        let reflect = reflect8(&i, &n); // Reflect = reflect(i, n);
        let reflect = through_texture_matrix8(t, &reflect); // Reflect = vec3(TextureMatrix * vec4(Reflect, 1.0));
        from_fn8(|l| {
            let varyings = ChromaticVaryings {
                reflect: reflect.lane(l),
                refract_r: refract_r.lane(l),
                refract_g: refract_g.lane(l),
                refract_b: refract_b.lane(l),
                ratio: ratio[l],
            };
            (gl_position.lane(l), varyings)
        })
    }

    /// `Ratio`, `RefractR/G/B` and `Reflect` from the unit view direction `i` and normal `n`.
    #[inline]
    pub fn varyings(&self, t: &Transforms, i: Vec3, n: Vec3) -> ChromaticVaryings {
        self.varyings_in::<Exact>(t, i, n)
    }

    /// [`varyings`](Self::varyings) in arithmetic `A`.
    #[inline]
    pub fn varyings_in<A: Arithmetic>(&self, t: &Transforms, i: Vec3, n: Vec3) -> ChromaticVaryings {
        let eta_g = self.eta_g;
        let f = ((1.0 - eta_g) * (1.0 - eta_g)) / ((1.0 + eta_g) * (1.0 + eta_g)); // const float F = ((1.0-EtaG) * (1.0-EtaG)) / ((1.0+EtaG) * (1.0+EtaG));
        let ratio = f + (1.0 - f) * A::pow(1.0 - A::dot(-i, n), self.fresnel_power); // Ratio = F + (1.0 - F) * pow((1.0 - dot(-i, n)), FresnelPower);
        let refract_r = A::refract(i, n, self.eta_r); // RefractR = refract(i, n, EtaR);
        let refract_r = through_texture_matrix_in::<A>(t, refract_r); // RefractR = vec3(TextureMatrix * vec4(RefractR, 1.0));
        let refract_g = A::refract(i, n, self.eta_g); // RefractG = refract(i, n, EtaG);
        let refract_g = through_texture_matrix_in::<A>(t, refract_g); // RefractG = vec3(TextureMatrix * vec4(RefractG, 1.0));
        let refract_b = A::refract(i, n, self.eta_b); // RefractB = refract(i, n, EtaB);
        let refract_b = through_texture_matrix_in::<A>(t, refract_b); // RefractB = vec3(TextureMatrix * vec4(RefractB, 1.0));
        let reflect = A::reflect(i, n); // Reflect = reflect(i, n);
        let reflect = through_texture_matrix_in::<A>(t, reflect); // Reflect = vec3(TextureMatrix * vec4(Reflect, 1.0));
        ChromaticVaryings {
            reflect,
            refract_r,
            refract_g,
            refract_b,
            ratio,
        }
    }

    /// The fragment shader: red, green and blue each refracted on their own, then
    /// `mix(refractColor, reflectColor, Ratio)`, alpha 1.
    pub fn fragment(&self, env: &impl SamplerCube, v: &ChromaticVaryings) -> Vec4 {
        let refract_color = Vec3::new(
            env.texture_channel(v.refract_r, 0), // refractColor.r = vec3(texture(Cubemap, RefractR)).r;
            env.texture_channel(v.refract_g, 1), // refractColor.g = vec3(texture(Cubemap, RefractG)).g;
            env.texture_channel(v.refract_b, 2), // refractColor.b = vec3(texture(Cubemap, RefractB)).b;
        );
        let reflect_color = env.texture(v.reflect).truncate(); // reflectColor = vec3(texture(Cubemap, Reflect));
        let color = mix(refract_color, reflect_color, v.ratio); // color = mix(refractColor, reflectColor, Ratio);
        color.extend(1.0) // gl_FragColor = vec4(color, 1.0);
    }

    /// [`fragment`](Self::fragment) for four fragments at once, each lookup four directions
    /// wide ([`SamplerCube::texture4`]): line for line the same shader, the same four results.
    #[inline(always)]
    pub fn fragment4(&self, env: &impl SamplerCube, v: [&ChromaticVaryings; 4]) -> [Vec4; 4] {
        let refract_r = env.texture_channel4(map4(v, |v| &v.refract_r), 0); // refractColor.r = vec3(texture(Cubemap, RefractR)).r;
        let refract_g = env.texture_channel4(map4(v, |v| &v.refract_g), 1); // refractColor.g = vec3(texture(Cubemap, RefractG)).g;
        let refract_b = env.texture_channel4(map4(v, |v| &v.refract_b), 2); // refractColor.b = vec3(texture(Cubemap, RefractB)).b;
        let reflect_color = env.texture4(map4(v, |v| &v.reflect)); // reflectColor = vec3(texture(Cubemap, Reflect));
        from_fn4(|l| {
            let refract_color = Vec3::new(refract_r[l], refract_g[l], refract_b[l]);
            let color = mix(refract_color, reflect_color[l].truncate(), v[l].ratio); // color = mix(refractColor, reflectColor, Ratio);
            color.extend(1.0) // gl_FragColor = vec4(color, 1.0);
        })
    }

    /// [`fragment`](Self::fragment) for eight fragments at once, their varyings component-major
    /// ([`ChromaticLanes`]) and each lookup eight directions wide ([`SamplerCube::texture8`]):
    /// line for line the same shader, the same eight results.
    #[inline(always)]
    pub fn fragment8(&self, env: &impl SamplerCube, v: &ChromaticLanes) -> [Vec4; WIDE] {
        let refract_r = env.texture_channel8(&v.refract_r, 0); // refractColor.r = vec3(texture(Cubemap, RefractR)).r;
        let refract_g = env.texture_channel8(&v.refract_g, 1); // refractColor.g = vec3(texture(Cubemap, RefractG)).g;
        let refract_b = env.texture_channel8(&v.refract_b, 2); // refractColor.b = vec3(texture(Cubemap, RefractB)).b;
        let reflect_color = env.texture8(&v.reflect); // reflectColor = vec3(texture(Cubemap, Reflect));
        // `Vec3A`: the `vec3`s in SIMD registers, each lane's mix three products in one.
        from_fn8(|l| {
            let refract_color = Vec3A::new(refract_r[l], refract_g[l], refract_b[l]);
            let color = mix(refract_color, Vec3A::from_vec4(reflect_color[l]), v.ratio[l]); // color = mix(refractColor, reflectColor, Ratio);
            color.extend(1.0) // gl_FragColor = vec4(color, 1.0);
        })
    }

    /// The per-fragment variant's vertex shader: eye-space position and normal only.
    pub fn vertex_per_fragment(&self, t: &Transforms, v: &VertexIn) -> (Vec4, SurfaceVaryings) {
        SurfaceVaryings::vertex(t, v)
    }

    /// The per-fragment variant's fragment shader: the vertex shader's quantities computed
    /// here from the interpolated (renormalized) position and normal.
    pub fn fragment_per_fragment(&self, t: &Transforms, env: &impl SamplerCube, s: &SurfaceVaryings) -> Vec4 {
        let (i, n) = s.view_and_normal();
        self.fragment(env, &self.varyings(t, i, n))
    }

    /// [`fragment_per_fragment`](Self::fragment_per_fragment) for four fragments at once.
    #[inline(always)]
    pub fn fragment_per_fragment4(
        &self,
        t: &Transforms,
        env: &impl SamplerCube,
        s: [&SurfaceVaryings; 4],
    ) -> [Vec4; 4] {
        let varyings = map4(s, |s| {
            let (i, n) = s.view_and_normal();
            self.varyings(t, i, n)
        });
        let [a, b, c, d] = &varyings;
        self.fragment4(env, [a, b, c, d])
    }

    /// The WGSL `Uniforms` struct, packed: `mvp`, `model_view`, `normal_matrix` (as a mat4x4),
    /// `texture_matrix`, then `eta_r`, `eta_g`, `eta_b`, `fresnel_power` ([`UNIFORMS_LEN`]).
    pub fn uniforms(&self, t: &Transforms) -> Vec<f32> {
        t.pack_with([self.eta_r, self.eta_g, self.eta_b, self.fresnel_power])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fresnel::{Fresnel, FresnelLanes, FresnelVaryings};
    use crate::glsl::normalize;

    /// A sampler whose colour is the direction itself, mapped to `[0, 1]`.
    struct DirectionColour;
    impl SamplerCube for DirectionColour {
        fn texture(&self, dir: Vec3) -> Vec4 {
            (normalize(dir) * 0.5 + Vec3::splat(0.5)).extend(1.0)
        }
    }

    #[test]
    fn equal_etas_give_the_fresnel_shader() {
        let chromatic = Chromatic {
            eta_r: 0.66,
            eta_g: 0.66,
            eta_b: 0.66,
            fresnel_power: 5.0,
        };
        let fresnel = Fresnel::default();
        let t = Transforms::default();
        let vertex = VertexIn {
            position: Vec3::new(0.7, -0.3, -3.0),
            normal: Vec3::new(0.2, 0.1, 1.0),
        };
        let (p, c) = chromatic.vertex(&t, &vertex);
        let (q, f) = fresnel.vertex(&t, &vertex);
        assert_eq!(p, q);
        assert_eq!(c.ratio, f.ratio);
        assert_eq!(
            chromatic.fragment(&DirectionColour, &c),
            fresnel.fragment(&DirectionColour, &f)
        );
    }

    #[test]
    fn eight_lanes_are_eight_fragments() {
        let t = Transforms::default();
        let (chromatic, fresnel) = (Chromatic::default(), Fresnel::default());
        let vertex = |l: usize| VertexIn {
            position: Vec3::new(0.1 * l as f32 - 0.4, 0.3 - 0.05 * l as f32, -2.5),
            normal: Vec3::new(0.2 - 0.1 * l as f32, 0.1, 1.0),
        };
        let c: [ChromaticVaryings; 8] = from_fn8(|l| chromatic.vertex(&t, &vertex(l)).1);
        let f: [FresnelVaryings; 8] = from_fn8(|l| fresnel.vertex(&t, &vertex(l)).1);
        let v3 = |get: &dyn Fn(usize) -> Vec3| Vec3x8::from_lanes(&from_fn8(get));
        let c8 = ChromaticLanes {
            reflect: v3(&|l| c[l].reflect),
            refract_r: v3(&|l| c[l].refract_r),
            refract_g: v3(&|l| c[l].refract_g),
            refract_b: v3(&|l| c[l].refract_b),
            ratio: from_fn8(|l| c[l].ratio),
        };
        let f8 = FresnelLanes {
            reflect: v3(&|l| f[l].reflect),
            refract: v3(&|l| f[l].refract),
            ratio: from_fn8(|l| f[l].ratio),
        };
        let (got_c, got_f) = (
            chromatic.fragment8(&DirectionColour, &c8),
            fresnel.fragment8(&DirectionColour, &f8),
        );
        for l in 0..8 {
            assert_eq!(
                got_c[l],
                chromatic.fragment(&DirectionColour, &c[l]),
                "chromatic lane {l}"
            );
            assert_eq!(got_f[l], fresnel.fragment(&DirectionColour, &f[l]), "fresnel lane {l}");
        }
        // The component order is the varyings' own (`Reflect`, the refractions, `Ratio`).
        let components: Vec<Wide> = [c8.reflect, c8.refract_r, c8.refract_g, c8.refract_b]
            .iter()
            .flat_map(|v| [v.x, v.y, v.z])
            .chain([c8.ratio])
            .collect();
        assert_eq!(ChromaticLanes::from_components(&components), c8);
    }

    #[test]
    fn channels_refract_differently() {
        let t = Transforms::default();
        let vertex = VertexIn {
            position: Vec3::new(1.0, 0.0, -2.0),
            normal: Vec3::Z,
        };
        let (_, v) = Chromatic::default().vertex(&t, &vertex);
        assert!(v.refract_r != v.refract_g && v.refract_g != v.refract_b);
    }

    #[test]
    fn uniforms_have_the_hand_counted_length() {
        // 4 mat4x4 (16 floats each) + eta_r, eta_g, eta_b, fresnel_power = 68.
        let u = Chromatic::default().uniforms(&Transforms::default());
        assert_eq!(u.len(), 68);
        assert_eq!(u.len(), UNIFORMS_LEN);
        assert_eq!(&u[64..], &[0.65, 0.67, 0.69, 5.0]);
    }
}
