//! The Orange Book's Fresnel shader (OpenGL Shading Language, 3rd ed., §14.3): one reflection and
//! one refraction lookup in a cube map, mixed by Schlick's approximation of the Fresnel term.
//!
//! Per-vertex ([`Fresnel::vertex`], [`Fresnel::fragment`]) as on the slide, and per-fragment
//! ([`Fresnel::vertex_per_fragment`], [`Fresnel::fragment_per_fragment`]) with the same
//! constants. Its WGSL twin is [`WGSL`] (`fresnel.wgsl`), line for line; the slide's own GLSL is
//! [`GLSL_VERTEX`] and [`GLSL_FRAGMENT`] (`fresnel.vert`, `fresnel.frag`), which the `prism-glsl`
//! backend runs on desktop OpenGL.

use crate::lanes::{Vec3x8, WIDE, Wide, from_fn4, from_fn8, map4};
use glam::{Vec3, Vec3A, Vec4};

use crate::arithmetic::{Arithmetic, Exact};
use crate::glsl::{SamplerCube, mix};
use crate::glsl8::{dot8, neg8, normalize8, pow8, reflect8, refract8};
use crate::transforms::{
    PACKED_TRANSFORMS_LEN, SurfaceVaryings, Transforms, VertexIn, through_texture_matrix_in, through_texture_matrix8,
};

/// The WGSL twin of this shader, [`PREAMBLE_WGSL`](crate::PREAMBLE_WGSL) then `fresnel.wgsl`
/// (entry points `vs_main`, `fs_main`, `vs_per_fragment`, `fs_per_fragment`; uniforms as
/// [`Fresnel::uniforms`] packs them).
pub const WGSL: &str = concat!(include_str!("preamble.wgsl"), include_str!("fresnel.wgsl"));

/// The slide's vertex shader as written (`fresnel.vert`, GLSL 1.40): attributes `MCVertex`,
/// `MCNormal`; uniforms `MVMatrix`, `MVPMatrix`, `NormalMatrix`, `TextureMatrix` and the
/// shader's parameters by the slide's names, initialised to the slide's values (the
/// [`Default`] here).
pub const GLSL_VERTEX: &str = include_str!("fresnel.vert");

/// The slide's fragment shader as written (`fresnel.frag`, GLSL 1.40): the environment is the
/// `samplerCube Cubemap`, the colour `gl_FragColor`.
pub const GLSL_FRAGMENT: &str = include_str!("fresnel.frag");

/// The shader's uniforms, slide values by default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fresnel {
    /// `Eta`: ratio of indices of refraction, `n_outside / n_inside` (0.66 on the slide).
    pub eta: f32,
    /// `FresnelPower`: Schlick's exponent (5 on the slide).
    pub fresnel_power: f32,
}

impl Default for Fresnel {
    /// `Eta = 0.66`, `FresnelPower = 5.0`.
    fn default() -> Self {
        Self {
            eta: 0.66,
            fresnel_power: 5.0,
        }
    }
}

/// The varyings the vertex shader hands the fragment shader.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct FresnelVaryings {
    /// `Reflect`: the reflected direction, through `TextureMatrix`.
    pub reflect: Vec3,
    /// `Refract`: the refracted direction, through `TextureMatrix` (`vec3(0)` on TIR).
    pub refract: Vec3,
    /// `Ratio`: the fraction of reflected light (above 1 on back faces, as on a GPU).
    pub ratio: f32,
}

/// [`FresnelVaryings`] of eight fragments, component-major.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FresnelLanes {
    /// `Reflect`.
    pub reflect: Vec3x8,
    /// `Refract`.
    pub refract: Vec3x8,
    /// `Ratio`.
    pub ratio: Wide,
}

impl FresnelLanes {
    /// The varyings whose components, in [`FresnelVaryings`]' field order, are `c[..7]`.
    #[inline(always)]
    pub fn from_components(c: &[Wide]) -> FresnelLanes {
        FresnelLanes {
            reflect: Vec3x8::from_components(&c[0..3]),
            refract: Vec3x8::from_components(&c[3..6]),
            ratio: c[6],
        }
    }
}

/// The number of floats of [`Fresnel::uniforms`]: 4 matrices of 16, then `eta`,
/// `fresnel_power` and 2 floats of padding (a struct size is a multiple of 16 bytes).
pub const UNIFORMS_LEN: usize = PACKED_TRANSFORMS_LEN + 4;

impl Fresnel {
    /// The vertex shader, per vertex as on the slide.
    #[inline]
    pub fn vertex(&self, t: &Transforms, v: &VertexIn) -> (Vec4, FresnelVaryings) {
        self.vertex_in::<Exact>(t, v)
    }

    /// [`vertex`](Self::vertex) in arithmetic `A` ([`crate::arithmetic`]).
    #[inline]
    pub fn vertex_in<A: Arithmetic>(&self, t: &Transforms, v: &VertexIn) -> (Vec4, FresnelVaryings) {
        let (gl_position, s) = SurfaceVaryings::vertex_in::<A>(t, v); // vec4 ecPosition = MVMatrix * MCVertex; gl_Position = MVPMatrix * MCVertex;
        let i = A::normalize(s.ec_position); // vec3 i = normalize(ecPosition.xyz / ecPosition.w);
        let n = s.normal; // vec3 n = normalize(NormalMatrix * MCNormal);
        (gl_position, self.varyings_in::<A>(t, i, n))
    }

    /// [`vertex`](Self::vertex) for eight vertices at once, component-major
    /// ([`crate::glsl8`]): line for line the same shader, the same bits in each lane.
    #[inline(always)]
    pub fn vertex8(&self, t: &Transforms, v: &[VertexIn; WIDE]) -> [(Vec4, FresnelVaryings); WIDE] {
        let (gl_position, s) = SurfaceVaryings::vertex8(t, v); // vec4 ecPosition = MVMatrix * MCVertex; gl_Position = MVPMatrix * MCVertex;
        let i = normalize8(&s.ec_position); // vec3 i = normalize(ecPosition.xyz / ecPosition.w);
        let n = s.normal; // vec3 n = normalize(NormalMatrix * MCNormal);
        let eta = self.eta;
        let f = ((1.0 - eta) * (1.0 - eta)) / ((1.0 + eta) * (1.0 + eta)); // const float F = ((1.0-Eta) * (1.0-Eta)) / ((1.0+Eta) * (1.0+Eta));
        let cosine = dot8(&neg8(&i), &n);
        let power = pow8(&from_fn8(|l| 1.0 - cosine[l]), self.fresnel_power);
        let ratio: Wide = from_fn8(|l| f + (1.0 - f) * power[l]); // Ratio = F + (1.0 - F) * pow((1.0 - dot(-i, n)), FresnelPower);
        let refract = refract8(&i, &n, eta); // Refract = refract(i, n, Eta);
        let refract = through_texture_matrix8(t, &refract); // Refract = vec3(TextureMatrix * vec4(Refract, 1.0));
        let reflect = reflect8(&i, &n); // Reflect = reflect(i, n);
        let reflect = through_texture_matrix8(t, &reflect); // Reflect = vec3(TextureMatrix * vec4(Reflect, 1.0));
        from_fn8(|l| {
            let varyings = FresnelVaryings {
                reflect: reflect.lane(l),
                refract: refract.lane(l),
                ratio: ratio[l],
            };
            (gl_position.lane(l), varyings)
        })
    }

    /// `Ratio`, `Refract` and `Reflect` from the unit view direction `i` and normal `n`.
    #[inline]
    pub fn varyings(&self, t: &Transforms, i: Vec3, n: Vec3) -> FresnelVaryings {
        self.varyings_in::<Exact>(t, i, n)
    }

    /// [`varyings`](Self::varyings) in arithmetic `A`.
    #[inline]
    pub fn varyings_in<A: Arithmetic>(&self, t: &Transforms, i: Vec3, n: Vec3) -> FresnelVaryings {
        let eta = self.eta;
        let f = ((1.0 - eta) * (1.0 - eta)) / ((1.0 + eta) * (1.0 + eta)); // const float F = ((1.0-Eta) * (1.0-Eta)) / ((1.0+Eta) * (1.0+Eta));
        let ratio = f + (1.0 - f) * A::pow(1.0 - A::dot(-i, n), self.fresnel_power); // Ratio = F + (1.0 - F) * pow((1.0 - dot(-i, n)), FresnelPower);
        let refract = A::refract(i, n, eta); // Refract = refract(i, n, Eta);
        let refract = through_texture_matrix_in::<A>(t, refract); // Refract = vec3(TextureMatrix * vec4(Refract, 1.0));
        let reflect = A::reflect(i, n); // Reflect = reflect(i, n);
        let reflect = through_texture_matrix_in::<A>(t, reflect); // Reflect = vec3(TextureMatrix * vec4(Reflect, 1.0));
        FresnelVaryings {
            reflect,
            refract,
            ratio,
        }
    }

    /// The fragment shader: `mix(refractColor, reflectColor, Ratio)`, alpha 1.
    pub fn fragment(&self, env: &impl SamplerCube, v: &FresnelVaryings) -> Vec4 {
        let refract_color = env.texture(v.refract).truncate(); // vec3 refractColor = vec3(texture(Cubemap, Refract));
        let reflect_color = env.texture(v.reflect).truncate(); // vec3 reflectColor = vec3(texture(Cubemap, Reflect));
        let color = mix(refract_color, reflect_color, v.ratio); // color = mix(refractColor, reflectColor, Ratio);
        color.extend(1.0) // gl_FragColor = vec4(color, 1.0);
    }

    /// [`fragment`](Self::fragment) for four fragments at once, each lookup four directions
    /// wide ([`SamplerCube::texture4`]): line for line the same shader, the same four results.
    #[inline(always)]
    pub fn fragment4(&self, env: &impl SamplerCube, v: [&FresnelVaryings; 4]) -> [Vec4; 4] {
        let refract_color = env.texture4(map4(v, |v| &v.refract)); // vec3 refractColor = vec3(texture(Cubemap, Refract));
        let reflect_color = env.texture4(map4(v, |v| &v.reflect)); // vec3 reflectColor = vec3(texture(Cubemap, Reflect));
        from_fn4(|l| {
            let color = mix(refract_color[l].truncate(), reflect_color[l].truncate(), v[l].ratio); // color = mix(refractColor, reflectColor, Ratio);
            color.extend(1.0) // gl_FragColor = vec4(color, 1.0);
        })
    }

    /// [`fragment`](Self::fragment) for eight fragments at once, their varyings component-major
    /// ([`FresnelLanes`]) and each lookup eight directions wide ([`SamplerCube::texture8`]):
    /// line for line the same shader, the same eight results.
    #[inline(always)]
    pub fn fragment8(&self, env: &impl SamplerCube, v: &FresnelLanes) -> [Vec4; WIDE] {
        let refract_color = env.texture8(&v.refract); // vec3 refractColor = vec3(texture(Cubemap, Refract));
        let reflect_color = env.texture8(&v.reflect); // vec3 reflectColor = vec3(texture(Cubemap, Reflect));
        // `Vec3A`: the `vec3`s in SIMD registers, each lane's mix three products in one.
        from_fn8(|l| {
            let (refract, reflect) = (Vec3A::from_vec4(refract_color[l]), Vec3A::from_vec4(reflect_color[l]));
            let color = mix(refract, reflect, v.ratio[l]); // color = mix(refractColor, reflectColor, Ratio);
            color.extend(1.0) // gl_FragColor = vec4(color, 1.0);
        })
    }

    /// The per-fragment variant's vertex shader: eye-space position and normal only.
    pub fn vertex_per_fragment(&self, t: &Transforms, v: &VertexIn) -> (Vec4, SurfaceVaryings) {
        SurfaceVaryings::vertex(t, v)
    }

    /// The per-fragment variant's fragment shader: the vertex shader's `Ratio`, `Refract` and
    /// `Reflect`, computed here from the interpolated (renormalized) position and normal.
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
    /// `texture_matrix`, then `eta`, `fresnel_power`, padding ([`UNIFORMS_LEN`] floats).
    pub fn uniforms(&self, t: &Transforms) -> Vec<f32> {
        t.pack_with([self.eta, self.fresnel_power, 0.0, 0.0])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::glsl::normalize;
    use glam::Mat4;

    /// A sampler whose colour is the direction itself, mapped to `[0, 1]`.
    struct DirectionColour;
    impl SamplerCube for DirectionColour {
        fn texture(&self, dir: Vec3) -> Vec4 {
            (normalize(dir) * 0.5 + Vec3::splat(0.5)).extend(0.5)
        }
    }

    fn facing_vertex() -> VertexIn {
        VertexIn {
            position: Vec3::new(0.0, 0.0, -5.0),
            normal: Vec3::Z,
        }
    }

    #[test]
    fn ratio_is_f_at_normal_incidence() {
        let shader = Fresnel::default();
        let (_, v) = shader.vertex(&Transforms::default(), &facing_vertex());
        let f = (0.34f32 * 0.34) / (1.66 * 1.66);
        assert!((v.ratio - f).abs() < 1e-7, "{} vs {f}", v.ratio);
        assert!((v.refract - -Vec3::Z).length() < 1e-6);
        assert!((v.reflect - Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn eta_one_refracts_along_the_view_direction() {
        let shader = Fresnel {
            eta: 1.0,
            ..Fresnel::default()
        };
        let vertex = VertexIn {
            position: Vec3::new(1.0, 2.0, -5.0),
            normal: Vec3::new(0.1, 0.2, 1.0),
        };
        let (_, v) = shader.vertex(&Transforms::default(), &vertex);
        let i = normalize(vertex.position);
        assert!((v.refract - i).length() < 1e-6, "{} vs {i}", v.refract);
    }

    #[test]
    fn fragment_mixes_with_alpha_one() {
        let shader = Fresnel::default();
        let v = FresnelVaryings {
            reflect: Vec3::X,
            refract: -Vec3::X,
            ratio: 0.25,
        };
        let c = shader.fragment(&DirectionColour, &v);
        assert!((c - Vec4::new(0.25, 0.5, 0.5, 1.0)).length() < 1e-6, "{c}");
    }

    #[test]
    fn per_fragment_agrees_with_per_vertex_at_a_vertex() {
        let shader = Fresnel::default();
        let t = Transforms::new(
            Mat4::from_rotation_y(0.4),
            Mat4::from_translation(Vec3::new(0.3, -0.2, -4.0)),
            Mat4::perspective_rh_gl(1.0, 1.3, 0.1, 50.0),
        );
        let vertex = VertexIn {
            position: Vec3::new(0.5, 0.2, 0.7),
            normal: Vec3::new(0.3, 0.1, 2.0),
        };
        let (p, v) = shader.vertex(&t, &vertex);
        let (q, s) = shader.vertex_per_fragment(&t, &vertex);
        assert_eq!(p, q);
        let a = shader.fragment(&DirectionColour, &v);
        let b = shader.fragment_per_fragment(&t, &DirectionColour, &s);
        assert!((a - b).abs().max_element() < 1e-6, "{a} vs {b}");
    }

    #[test]
    fn uniforms_have_the_hand_counted_length() {
        // 4 mat4x4 (16 floats each) + eta + fresnel_power + vec2 padding = 68.
        let u = Fresnel::default().uniforms(&Transforms::default());
        assert_eq!(u.len(), 68);
        assert_eq!(u.len(), UNIFORMS_LEN);
        assert_eq!(&u[64..66], &[0.66, 5.0]);
    }
}
