//! The slide shaders' per-fragment forms in f64, line by line as the slides write them, at the
//! exact eye-space point `p` and unit normal `n` of a hit (`i = normalize(p)`). The parameters
//! (`Eta`, `FresnelPower`, the material, the colour) are the scene's, as prism-scene resolves
//! them; `TextureMatrix` is the identity, as in every prism scene.

use glam::{DVec3, DVec4};
use prism_scene::render::PreparedShader;
use prism_shaders::phong_refract::MAX_LIGHTS;

use crate::glsl64::{clamp, dot, mix, normalize, pow, reflect, refract};

/// `texture(samplerCube, dir)` in f64.
pub trait Environment {
    /// The filtered RGBA value along `dir` (any length; the zero direction is defined).
    fn texture(&self, dir: DVec3) -> DVec4;
}

/// A light of the local light model in eye coordinates (GL's `glLight` values), in f64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light64 {
    /// `GL_POSITION`: `w = 0` directional (xyz toward the light), else positional.
    pub position: DVec4,
    /// `Ia`.
    pub ambient: DVec3,
    /// `Id`.
    pub diffuse: DVec3,
    /// `Is`.
    pub specular: DVec3,
    /// `GL_SPOT_DIRECTION` (any length).
    pub spot_direction: DVec3,
    /// `GL_SPOT_EXPONENT`.
    pub spot_exponent: f64,
    /// `GL_SPOT_CUTOFF`, degrees; 180 for no cone.
    pub spot_cutoff: f64,
    /// `kc, kl, kq`.
    pub attenuation: [f64; 3],
}

/// The local light model's surface and media, in f64.
#[derive(Clone, Debug, PartialEq)]
pub struct Phong64 {
    /// `E, Ka, Kd, Ks, Kt`.
    pub emission: DVec3,
    /// `Ka`.
    pub ambient: DVec3,
    /// `Kd`.
    pub diffuse: DVec3,
    /// `Ks`.
    pub specular: DVec3,
    /// `Kt`.
    pub transmission: DVec3,
    /// `ns`.
    pub shininess: f64,
    /// `nt`.
    pub transmission_exponent: f64,
    /// `K = n_i / n_t`.
    pub k: f64,
    /// `Ga`.
    pub global_ambient: DVec3,
    /// The lights (at most [`MAX_LIGHTS`]).
    pub lights: Vec<Light64>,
}

/// An object's shader in f64.
#[derive(Clone, Debug, PartialEq)]
pub enum Shader64 {
    /// The Fresnel shader: `Eta`, `FresnelPower`.
    Fresnel { eta: f64, power: f64 },
    /// The chromatic aberration shader: `EtaR, EtaG, EtaB`, `FresnelPower`.
    Chromatic { eta: [f64; 3], power: f64 },
    /// The local light model with a transmitted term.
    Phong(Box<Phong64>),
    /// A constant colour under a headlight.
    Plain { color: DVec4 },
}

/// `Ratio = F + (1 - F)·pow(1 - dot(-i, n), FresnelPower)` with `F` from `eta`.
fn ratio(i: DVec3, n: DVec3, eta: f64, power: f64) -> f64 {
    let f = ((1.0 - eta) * (1.0 - eta)) / ((1.0 + eta) * (1.0 + eta)); // const float F = ((1.0-Eta) * (1.0-Eta)) / ((1.0+Eta) * (1.0+Eta));
    f + (1.0 - f) * pow(1.0 - dot(-i, n), power) // Ratio = F + (1.0 - F) * pow((1.0 - dot(-i, n)), FresnelPower);
}

impl Shader64 {
    /// The f64 twin of a prepared shader; `lights` and `global_ambient` for the light model.
    pub fn from_prepared(shader: &PreparedShader, lights: &[Light64], global_ambient: DVec3) -> Shader64 {
        match shader {
            PreparedShader::Fresnel(s) => Shader64::Fresnel {
                eta: s.eta as f64,
                power: s.fresnel_power as f64,
            },
            PreparedShader::Chromatic(s) => Shader64::Chromatic {
                eta: [s.eta_r as f64, s.eta_g as f64, s.eta_b as f64],
                power: s.fresnel_power as f64,
            },
            PreparedShader::PhongRefract(s) => {
                let m = &s.material;
                let v = |c: glam::Vec3| c.as_dvec3();
                Shader64::Phong(Box::new(Phong64 {
                    emission: v(m.emission),
                    ambient: v(m.ambient),
                    diffuse: v(m.diffuse),
                    specular: v(m.specular),
                    transmission: v(m.transmission),
                    shininess: m.shininess as f64,
                    transmission_exponent: m.transmission_exponent as f64,
                    k: s.outside_index as f64 / m.index as f64,
                    global_ambient,
                    lights: lights.iter().take(MAX_LIGHTS).copied().collect(),
                }))
            }
            PreparedShader::Plain(p) => Shader64::Plain {
                color: p.color.as_dvec4(),
            },
        }
    }

    /// The fragment's colour at eye-space point `p` with unit normal `n`.
    pub fn shade(&self, env: &impl Environment, p: DVec3, n: DVec3) -> DVec4 {
        let i = normalize(p); // vec3 i = normalize(ecPosition.xyz / ecPosition.w);
        match self {
            Shader64::Fresnel { eta, power } => {
                let ratio = ratio(i, n, *eta, *power);
                let refract_color = env.texture(refract(i, n, *eta)).truncate(); // vec3 refractColor = vec3(texture(Cubemap, Refract));
                let reflect_color = env.texture(reflect(i, n)).truncate(); // vec3 reflectColor = vec3(texture(Cubemap, Reflect));
                mix(refract_color, reflect_color, ratio).extend(1.0) // gl_FragColor = vec4(mix(refractColor, reflectColor, Ratio), 1.0);
            }
            Shader64::Chromatic { eta, power } => {
                let ratio = ratio(i, n, eta[1], *power); // F from EtaG
                let refract_color = DVec3::new(
                    env.texture(refract(i, n, eta[0])).x, // refractColor.r = vec3(texture(Cubemap, RefractR)).r;
                    env.texture(refract(i, n, eta[1])).y, // refractColor.g = vec3(texture(Cubemap, RefractG)).g;
                    env.texture(refract(i, n, eta[2])).z, // refractColor.b = vec3(texture(Cubemap, RefractB)).b;
                );
                let reflect_color = env.texture(reflect(i, n)).truncate(); // reflectColor = vec3(texture(Cubemap, Reflect));
                mix(refract_color, reflect_color, ratio).extend(1.0) // gl_FragColor = vec4(mix(refractColor, reflectColor, Ratio), 1.0);
            }
            Shader64::Phong(m) => m.light_model(p, n),
            Shader64::Plain { color } => {
                let lit = 0.25 + 0.75 * dot(n, -i).abs(); // a headlight, both faces lit
                (color.truncate() * lit).extend(color.w)
            }
        }
    }
}

impl Light64 {
    /// `L` (unit, toward the light) and the distance to it (0 for a directional light).
    fn direction_from(&self, p: DVec3) -> (DVec3, f64) {
        if self.position.w == 0.0 {
            return (normalize(self.position.truncate()), 0.0);
        }
        let to_light = self.position.truncate() / self.position.w - p;
        (normalize(to_light), to_light.length())
    }

    /// `Att·Spot`: `1/(kc + kl·d + kq·d²)` (1 for directional) times the spot factor.
    fn att_spot(&self, l: DVec3, d: f64) -> f64 {
        let [kc, kl, kq] = self.attenuation;
        let att = if self.position.w == 0.0 {
            1.0
        } else {
            1.0 / (kc + kl * d + kq * d * d).max(f32::MIN_POSITIVE as f64)
        };
        if self.spot_cutoff >= 180.0 {
            return att;
        }
        let s = dot(-l, normalize(self.spot_direction));
        if s < self.spot_cutoff.to_radians().cos() {
            return 0.0;
        }
        att * pow(s.max(0.0), self.spot_exponent)
    }
}

/// The lecture's `T = [K(N·L) - sqrt(1 - K²(1-(N·L)²))]N - K·L`; `None` on total internal reflection.
pub fn lecture_refraction(n: DVec3, l: DVec3, k: f64) -> Option<DVec3> {
    let n_dot_l = dot(n, l);
    let radicand = 1.0 - k * k * (1.0 - n_dot_l * n_dot_l);
    (radicand >= 0.0).then(|| (k * n_dot_l - radicand.sqrt()) * n - k * l)
}

impl Phong64 {
    /// `I = E + Ga·Ka + Σ Att·Spot·(Ia·Ka + Id·Kd·(N·L) + Is·Ks·(R·V)^ns + Is·Kt·(T·V)^nt)`,
    /// clamped to `[0, 1]`, alpha 1; GL's choices as prism-shaders' `PhongRefract` states them.
    pub fn light_model(&self, p: DVec3, n: DVec3) -> DVec4 {
        let v = normalize(-p); // V: toward the eye
        let mut color = self.emission + self.global_ambient * self.ambient; // E + Ga*Ka
        for light in &self.lights {
            let (l, d) = light.direction_from(p);
            let n_dot_l = dot(n, l).max(0.0); // N·L, clamped
            let r = reflect(-l, n); // R: L mirrored about N
            let specular = if n_dot_l > 0.0 {
                pow(dot(r, v).max(0.0), self.shininess)
            } else {
                0.0
            }; // (R·V)^ns
            let n_toward_light = if dot(n, l) < 0.0 { -n } else { n };
            let transmitted = match lecture_refraction(n_toward_light, l, self.k) {
                Some(t) => pow(dot(t, v).max(0.0), self.transmission_exponent), // (T·V)^nt
                None => 0.0,
            };
            color += light.att_spot(l, d)
                * (light.ambient * self.ambient // Ia*Ka
                    + light.diffuse * self.diffuse * n_dot_l // Id*Kd*(N·L)
                    + light.specular * self.specular * specular // Is*Ks*(R·V)^ns
                    + light.specular * self.transmission * transmitted); // Is*Kt*(T·V)^nt
        }
        DVec3::new(
            clamp(color.x, 0.0, 1.0),
            clamp(color.y, 0.0, 1.0),
            clamp(color.z, 0.0, 1.0),
        )
        .extend(1.0)
    }
}

#[cfg(test)]
mod tests;
