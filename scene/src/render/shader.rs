//! The shaders an object is drawn with, every parameter resolved from its [`Optics`]: the slide
//! shaders of [`prism_shaders`], and its [`Plain`], a constant colour for objects that are not glass.
//!
//! [`Optics`]: crate::Optics

use glam::Vec3;
pub use prism_shaders::Plain;
use prism_shaders::{Chromatic, Fresnel, Light, PhongRefract, Transforms};

use crate::{Object, ShaderName};

/// An object's shader with every parameter resolved.
#[derive(Clone, Debug, PartialEq)]
pub enum PreparedShader {
    /// The slide's Fresnel shader.
    Fresnel(Fresnel),
    /// The slide's chromatic aberration shader.
    Chromatic(Chromatic),
    /// The local light model with refraction (lights already in eye coordinates).
    PhongRefract(PhongRefract),
    /// [`Plain`].
    Plain(Plain),
}

impl PreparedShader {
    /// The shader's name in the scene format.
    pub fn name(&self) -> &'static str {
        match self {
            PreparedShader::Fresnel(_) => "fresnel",
            PreparedShader::Chromatic(_) => "chromatic",
            PreparedShader::PhongRefract(_) => "phong-refract",
            PreparedShader::Plain(_) => "plain",
        }
    }

    /// The WGSL twin.
    pub fn wgsl(&self) -> &'static str {
        match self {
            PreparedShader::Fresnel(_) => prism_shaders::fresnel::WGSL,
            PreparedShader::Chromatic(_) => prism_shaders::chromatic::WGSL,
            PreparedShader::PhongRefract(_) => prism_shaders::phong_refract::WGSL,
            PreparedShader::Plain(_) => prism_shaders::plain::WGSL,
        }
    }

    /// The WGSL twin's packed `Uniforms` for these transforms.
    pub fn uniforms(&self, t: &Transforms) -> Vec<f32> {
        match self {
            PreparedShader::Fresnel(s) => s.uniforms(t),
            PreparedShader::Chromatic(s) => s.uniforms(t),
            PreparedShader::PhongRefract(s) => s.uniforms(t),
            PreparedShader::Plain(s) => s.uniforms(t),
        }
    }

    /// The WGSL entry points `(vertex, fragment)` for per-vertex or per-fragment shading.
    pub fn entry_points(per_fragment: bool) -> (&'static str, &'static str) {
        if per_fragment {
            ("vs_per_fragment", "fs_per_fragment")
        } else {
            ("vs_main", "fs_main")
        }
    }
}

/// Builds an object's concrete shader from its optics: `Eta = n_outside / n_object` when a
/// material or index is given, the slide's values otherwise; chromatic spreads `EtaR, EtaB`
/// 0.02 either side of `EtaG`, as on the slide (0.65, 0.67, 0.69).
pub fn resolve_shader(o: &Object, lights: &[Light], global_ambient: Vec3) -> PreparedShader {
    let p = &o.optics;
    let eta = p.eta.or(p.index.map(|n| p.outside / n));
    match o.shader {
        ShaderName::Fresnel => {
            let d = Fresnel::default();
            PreparedShader::Fresnel(Fresnel {
                eta: eta.unwrap_or(d.eta),
                fresnel_power: p.fresnel_power.unwrap_or(d.fresnel_power),
            })
        }
        ShaderName::Chromatic => {
            let d = Chromatic::default();
            let [eta_r, eta_g, eta_b] = p
                .eta_rgb
                .or(eta.map(|e| [e - 0.02, e, e + 0.02]))
                .unwrap_or([d.eta_r, d.eta_g, d.eta_b]);
            PreparedShader::Chromatic(Chromatic {
                eta_r,
                eta_g,
                eta_b,
                fresnel_power: p.fresnel_power.unwrap_or(d.fresnel_power),
            })
        }
        ShaderName::PhongRefract => {
            let mut material = p.phong;
            if let Some(e) = p.eta.filter(|e| *e > 0.0) {
                material.index = p.outside / e;
            }
            PreparedShader::PhongRefract(PhongRefract {
                material,
                lights: lights.to_vec(),
                global_ambient,
                outside_index: p.outside,
            })
        }
        ShaderName::Plain => PreparedShader::Plain(Plain { color: p.color }),
    }
}
