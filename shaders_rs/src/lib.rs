//! # prism-shaders: the refraction lecture in code
//!
//! GLSL's vocabulary in Rust ([`glsl`]), the optics the lecture teaches ([`optics`], with the
//! index table in [`materials`]), and the slide shaders as plain functions that read like the
//! slides, each beside its WGSL twin, with one shader for the objects that are not glass:
//!
//! | module | shader | WGSL twin | the slide's GLSL |
//! |---|---|---|---|
//! | [`fresnel`] | reflection + refraction mixed by Schlick's Fresnel term | `fresnel.wgsl` | `fresnel.vert`, `fresnel.frag` |
//! | [`chromatic`] | the same with one refraction per colour channel | `chromatic.wgsl` | `chromatic.vert`, `chromatic.frag` |
//! | [`phong_refract`] | the local light model with a transmitted (refracted) term | `phong_refract.wgsl` | |
//! | [`plain`] | a constant colour under a headlight, both faces lit | `plain.wgsl` | |
//!
//! Each shader has a per-vertex form as on the slides (`vertex`, `fragment`) and a per-fragment
//! form (`vertex_per_fragment`, `fragment_per_fragment`) over the shared [`SurfaceVaryings`].
//! Nothing here knows about rasterization: shaders see vertices ([`VertexIn`]), uniforms
//! ([`Transforms`]), varyings and a [`SamplerCube`].
//!
//! Every WGSL twin (each module's `WGSL`) is [`PREAMBLE_WGSL`] (`preamble.wgsl`, the twin of
//! [`transforms`]: the bindings, `VertexIn`, `SurfaceVaryings` and its vertex stage) followed by
//! the shader's own file, which defines its `Uniforms` and its entry points. The slides' own
//! GLSL (`GLSL_VERTEX`, `GLSL_FRAGMENT` of [`fresnel`] and [`chromatic`]) is the Orange Book's
//! text, run on desktop OpenGL by the `prism-glsl` crate; `tests/glsl_in_step.rs` keeps it in
//! step with the Rust forms.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod arithmetic;
pub mod chromatic;
pub mod fresnel;
pub mod glsl;
pub mod glsl8;
pub mod lanes;
pub mod materials;
pub mod optics;
pub mod phong_refract;
pub mod plain;
pub mod transforms;

pub use chromatic::{Chromatic, ChromaticLanes, ChromaticVaryings};
pub use fresnel::{Fresnel, FresnelLanes, FresnelVaryings};
pub use glsl::SamplerCube;
pub use materials::{Material, UnknownMaterial};
pub use phong_refract::{Light, PhongMaterial, PhongRefract, PhongVaryings};
pub use plain::Plain;
pub use transforms::{PREAMBLE_WGSL, SurfaceVaryings, Transforms, VertexIn};

#[cfg(test)]
mod tests {
    use glam::{Vec3, Vec4};

    use super::*;

    /// A sampler whose colour is the direction itself, mapped to `[0, 1]`.
    struct DirectionColour;
    impl SamplerCube for DirectionColour {
        fn texture(&self, dir: Vec3) -> Vec4 {
            (glsl::normalize(dir) * 0.5 + Vec3::splat(0.5)).extend(1.0)
        }
    }

    /// Four vertices in front of the eye with different normals.
    fn vertices() -> [VertexIn; 4] {
        std::array::from_fn(|k| VertexIn {
            position: Vec3::new(0.3 * k as f32 - 0.5, 0.2 - 0.1 * k as f32, -2.0 - k as f32),
            normal: Vec3::new(0.1 * k as f32, 0.9, 0.4 - 0.3 * k as f32),
        })
    }

    /// The four-lane forms give each lane exactly what the scalar forms give.
    macro_rules! four_lanes_equal_four_calls {
        ($shader:expr) => {{
            let shader = $shader;
            let t = Transforms::default();
            let varyings = vertices().map(|v| shader.vertex(&t, &v).1);
            let [a, b, c, d] = &varyings;
            let lanes = shader.fragment4(&DirectionColour, [a, b, c, d]);
            for (l, v) in varyings.iter().enumerate() {
                assert_eq!(lanes[l], shader.fragment(&DirectionColour, v), "lane {l}");
            }
            let surface = vertices().map(|v| shader.vertex_per_fragment(&t, &v).1);
            let [a, b, c, d] = &surface;
            let lanes = shader.fragment_per_fragment4(&t, &DirectionColour, [a, b, c, d]);
            for (l, s) in surface.iter().enumerate() {
                assert_eq!(
                    lanes[l],
                    shader.fragment_per_fragment(&t, &DirectionColour, s),
                    "lane {l}"
                );
            }
        }};
    }

    #[test]
    fn chromatic_four_lanes_equal_four_calls() {
        four_lanes_equal_four_calls!(Chromatic::default());
    }

    #[test]
    fn fresnel_four_lanes_equal_four_calls() {
        four_lanes_equal_four_calls!(Fresnel::default());
    }
}
