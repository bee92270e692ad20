//! The lecture's local light model with a transmitted term, per vertex (Gouraud) and per
//! fragment (Phong shading):
//!
//! `I = E + Ga·Ka + Σ Att·Spot·(Ia·Ka + Id·Kd·(N·L) + Is·Ks·(R·V)^ns + Is·Kt·(T·V)^nt)`
//!
//! `N` the unit normal, `L` the unit vector toward the light, `V` toward the eye, `R` the mirror
//! of `L` about `N`, `T` the lecture's refraction of the light through the surface
//! ([`lecture_refraction`]) with `K = n_i/n_t`, `n_i` the outside medium (air by default) and
//! `n_t` the material (crown glass by default). Lights follow GL's fixed function (`glLight`):
//! positions are in eye coordinates, `w = 0` for a directional light.
//!
//! Choices, each as GL's fixed-function lighting makes it (GL 2.1 §2.14.1) unless said:
//! - `N·L`, `R·V` and `T·V` are clamped to ≥ 0 before use (GL's `⊙` operator);
//! - the specular term is 0 where `N·L ≤ 0` (GL's `f_i`): no highlight on the unlit side;
//! - the transmitted term (not in GL) refracts the light through the side it lights: `N` is
//!   flipped toward `L` for `T`, so light from behind the surface reaches a viewer in front, and
//!   `T·V ≤ 0` (light in front, going away from the viewer) gives no transmitted light; on total
//!   internal reflection (impossible from air into glass) the term is 0;
//! - `Att = 1/(kc + kl·d + kq·d²)` for positional lights, 1 for directional ones; a denominator
//!   at or below 0 is taken as `f32::MIN_POSITIVE` (GL leaves it undefined);
//! - `Spot = max(dot(-L, S), 0)^exponent` inside the cone `dot(-L, S) ≥ cos(cutoff)`, 0 outside,
//!   and 1 for GL's special cut-off of 180°; the spot direction `S` is normalized here;
//! - at most [`MAX_LIGHTS`] lights count (GL's minimum `GL_MAX_LIGHTS`), as in the WGSL twin;
//! - the colour is clamped to `[0, 1]` (GL's vertex-colour clamp), alpha is 1.
//!
//! Its WGSL twin is [`WGSL`] (`phong_refract.wgsl`), line for line.

use glam::{Vec3, Vec4};

use crate::glsl::{SamplerCube, clamp, dot, normalize, pow, reflect};
use crate::materials::{AIR, CROWN_GLASS};
use crate::optics::lecture_refraction;
use crate::transforms::{PACKED_TRANSFORMS_LEN, SurfaceVaryings, Transforms, VertexIn};

/// The WGSL twin of this shader, [`PREAMBLE_WGSL`](crate::PREAMBLE_WGSL) then `phong_refract.wgsl`
/// (entry points `vs_main`, `fs_main`, `vs_per_fragment`, `fs_per_fragment`; uniforms as
/// [`PhongRefract::uniforms`] packs them).
pub const WGSL: &str = concat!(include_str!("preamble.wgsl"), include_str!("phong_refract.wgsl"));

/// The most lights the model sums over (GL's minimum `GL_MAX_LIGHTS`); the rest are ignored.
pub const MAX_LIGHTS: usize = 8;

/// A light as GL's fixed function has it (`glLight`), in eye coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// `GL_POSITION` in eye coordinates: `w ≠ 0` a positional light at `xyz/w`, `w = 0` a
    /// directional light with `xyz` pointing toward it.
    pub position: Vec4,
    /// `Ia`: the ambient intensity.
    pub ambient: Vec3,
    /// `Id`: the diffuse intensity.
    pub diffuse: Vec3,
    /// `Is`: the specular intensity, also that of the transmitted light.
    pub specular: Vec3,
    /// `GL_SPOT_DIRECTION` `S` in eye coordinates (any length).
    pub spot_direction: Vec3,
    /// `GL_SPOT_EXPONENT`.
    pub spot_exponent: f32,
    /// `GL_SPOT_CUTOFF` in degrees: 180 for no spot cone (GL's special value), else in [0, 90].
    pub spot_cutoff: f32,
    /// `kc`, `GL_CONSTANT_ATTENUATION`.
    pub constant_attenuation: f32,
    /// `kl`, `GL_LINEAR_ATTENUATION`.
    pub linear_attenuation: f32,
    /// `kq`, `GL_QUADRATIC_ATTENUATION`.
    pub quadratic_attenuation: f32,
}

impl Default for Light {
    /// GL's `GL_LIGHT0`: a white directional light shining down `-z` (from the viewer), no
    /// ambient, no spot, no attenuation.
    fn default() -> Self {
        Self {
            position: Vec4::new(0.0, 0.0, 1.0, 0.0),
            ambient: Vec3::ZERO,
            diffuse: Vec3::ONE,
            specular: Vec3::ONE,
            spot_direction: Vec3::new(0.0, 0.0, -1.0),
            spot_exponent: 0.0,
            spot_cutoff: 180.0,
            constant_attenuation: 1.0,
            linear_attenuation: 0.0,
            quadratic_attenuation: 0.0,
        }
    }
}

impl Light {
    /// A white point light at `position` (eye coordinates).
    pub fn point(position: Vec3) -> Self {
        Self {
            position: position.extend(1.0),
            ..Self::default()
        }
    }

    /// A white directional light; `toward_light` points from the scene toward it.
    pub fn directional(toward_light: Vec3) -> Self {
        Self {
            position: toward_light.extend(0.0),
            ..Self::default()
        }
    }

    /// A white spot light at `position` shining along `direction`, cone half-angle
    /// `cutoff_degrees`, fall-off `exponent`.
    pub fn spot(position: Vec3, direction: Vec3, cutoff_degrees: f32, exponent: f32) -> Self {
        Self {
            spot_direction: direction,
            spot_cutoff: cutoff_degrees,
            spot_exponent: exponent,
            ..Self::point(position)
        }
    }

    /// `L` (unit, from `p` toward the light) and its distance `d` (0 for a directional light).
    pub fn direction_from(&self, p: Vec3) -> (Vec3, f32) {
        if self.position.w == 0.0 {
            return (normalize(self.position.truncate()), 0.0);
        }
        let to_light = self.position.truncate() / self.position.w - p;
        (normalize(to_light), to_light.length())
    }

    /// `Att = 1/(kc + kl·d + kq·d²)` for a positional light, 1 for a directional one.
    pub fn attenuation(&self, d: f32) -> f32 {
        if self.position.w == 0.0 {
            return 1.0;
        }
        let denominator = self.constant_attenuation + self.linear_attenuation * d + self.quadratic_attenuation * d * d;
        1.0 / denominator.max(f32::MIN_POSITIVE)
    }

    /// `Spot = max(dot(-L, S), 0)^exponent` inside the cone, 0 outside, 1 with no cone (180°).
    pub fn spot_factor(&self, l: Vec3) -> f32 {
        if self.spot_cutoff >= 180.0 {
            return 1.0;
        }
        let s = dot(-l, normalize(self.spot_direction));
        if s < self.spot_cutoff.to_radians().cos() {
            return 0.0;
        }
        pow(s.max(0.0), self.spot_exponent)
    }
}

/// The surface's coefficients in the light model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhongMaterial {
    /// `E`: emission.
    pub emission: Vec3,
    /// `Ka`: ambient reflection coefficient.
    pub ambient: Vec3,
    /// `Kd`: diffuse reflection coefficient.
    pub diffuse: Vec3,
    /// `Ks`: specular reflection coefficient.
    pub specular: Vec3,
    /// `ns`: specular (shininess) exponent.
    pub shininess: f32,
    /// `Kt`: transmission coefficient.
    pub transmission: Vec3,
    /// `nt`: transmission exponent.
    pub transmission_exponent: f32,
    /// `n_t`: the material's index of refraction.
    pub index: f32,
}

impl Default for PhongMaterial {
    /// A clear crown glass: GL's default ambient (0.2) and no emission, little diffuse (0.1),
    /// strong specular (0.8, `ns = 64`) and transmission (0.6, `nt = 16`), `n_t = 1.52`.
    fn default() -> Self {
        Self {
            emission: Vec3::ZERO,
            ambient: Vec3::splat(0.2),
            diffuse: Vec3::splat(0.1),
            specular: Vec3::splat(0.8),
            shininess: 64.0,
            transmission: Vec3::splat(0.6),
            transmission_exponent: 16.0,
            index: CROWN_GLASS.index,
        }
    }
}

/// The shader: a material, its lights, and the media on either side.
#[derive(Clone, Debug, PartialEq)]
pub struct PhongRefract {
    /// The surface's coefficients and index `n_t`.
    pub material: PhongMaterial,
    /// The lights, in eye coordinates (at most [`MAX_LIGHTS`] count).
    pub lights: Vec<Light>,
    /// `Ga`: the global ambient light (GL's `GL_LIGHT_MODEL_AMBIENT`, 0.2 by default).
    pub global_ambient: Vec3,
    /// `n_i`: the index of the outside medium (air, 1.0003, by default).
    pub outside_index: f32,
}

impl Default for PhongRefract {
    /// [`PhongMaterial::default`] in air, lit by GL's default light 0, `Ga = 0.2`.
    fn default() -> Self {
        Self {
            material: PhongMaterial::default(),
            lights: vec![Light::default()],
            global_ambient: Vec3::splat(0.2),
            outside_index: AIR.index,
        }
    }
}

/// The Gouraud varying: the colour the vertex shader lit.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PhongVaryings {
    /// `Color`: the lit colour, clamped to `[0, 1]`, alpha 1.
    pub color: Vec4,
}

/// The number of floats of [`PhongRefract::uniforms`]: the 4 matrices (64), `global_ambient`
/// (4), `outside_index`, `light_count` and 2 of padding (4), the material (6 vec4: 24), and
/// [`MAX_LIGHTS`] lights of 6 vec4 (24) each.
pub const UNIFORMS_LEN: usize = PACKED_TRANSFORMS_LEN + 4 + 4 + 24 + MAX_LIGHTS * 24;

impl PhongRefract {
    /// The light model at the eye-space point `p` with unit normal `n`: `I`, clamped, alpha 1.
    pub fn light_model(&self, p: Vec3, n: Vec3) -> Vec4 {
        let m = &self.material;
        let v = normalize(-p); // V: toward the eye, at the origin of eye space
        let k = self.outside_index / m.index; // K = n_i / n_t
        let mut color = m.emission + self.global_ambient * m.ambient; // E + Ga*Ka
        for light in self.lights.iter().take(MAX_LIGHTS) {
            let (l, d) = light.direction_from(p);
            let n_dot_l = dot(n, l).max(0.0); // N·L, clamped
            let r = reflect(-l, n); // R: L mirrored about N
            let specular = if n_dot_l > 0.0 {
                pow(dot(r, v).max(0.0), m.shininess)
            } else {
                0.0
            }; // (R·V)^ns
            let n_toward_light = if dot(n, l) < 0.0 { -n } else { n };
            let transmitted = match lecture_refraction(n_toward_light, l, k) {
                Some(t) => pow(dot(t, v).max(0.0), m.transmission_exponent), // (T·V)^nt
                None => 0.0, // total internal reflection: nothing gets through
            };
            let att_spot = light.attenuation(d) * light.spot_factor(l); // Att*Spot
            color += att_spot
                * (light.ambient * m.ambient // Ia*Ka
                    + light.diffuse * m.diffuse * n_dot_l // Id*Kd*(N·L)
                    + light.specular * m.specular * specular // Is*Ks*(R·V)^ns
                    + light.specular * m.transmission * transmitted); // Is*Kt*(T·V)^nt
        }
        Vec3::new(
            clamp(color.x, 0.0, 1.0),
            clamp(color.y, 0.0, 1.0),
            clamp(color.z, 0.0, 1.0),
        )
        .extend(1.0)
    }

    /// The vertex shader (Gouraud): the light model at the vertex.
    #[inline]
    pub fn vertex(&self, t: &Transforms, v: &VertexIn) -> (Vec4, PhongVaryings) {
        let (gl_position, s) = SurfaceVaryings::vertex(t, v); // vec4 ecPosition = MVMatrix * MCVertex; gl_Position = MVPMatrix * MCVertex;
        let p = s.ec_position; // vec3 p = ecPosition.xyz / ecPosition.w;
        let n = s.normal; // vec3 n = normalize(NormalMatrix * MCNormal);
        let color = self.light_model(p, n); // Color = lightModel(p, n);
        (gl_position, PhongVaryings { color })
    }

    /// The fragment shader (Gouraud): the interpolated colour. `env` is unused; the signature
    /// is that of the other shaders.
    pub fn fragment(&self, _env: &impl SamplerCube, v: &PhongVaryings) -> Vec4 {
        v.color // gl_FragColor = Color;
    }

    /// The per-fragment variant's vertex shader: eye-space position and normal only.
    pub fn vertex_per_fragment(&self, t: &Transforms, v: &VertexIn) -> (Vec4, SurfaceVaryings) {
        SurfaceVaryings::vertex(t, v)
    }

    /// The per-fragment variant's fragment shader (Phong shading): the light model at the
    /// interpolated position with the renormalized normal. `t` and `env` are unused.
    pub fn fragment_per_fragment(&self, _t: &Transforms, _env: &impl SamplerCube, s: &SurfaceVaryings) -> Vec4 {
        self.light_model(s.ec_position, normalize(s.normal))
    }

    /// The WGSL `Uniforms` struct, packed ([`UNIFORMS_LEN`] floats): the matrices, then
    /// `global_ambient`, `outside_index`, `light_count` (a `u32`, its bits stored in an `f32`),
    /// the material, and [`MAX_LIGHTS`] lights (unused ones zero).
    pub fn uniforms(&self, t: &Transforms) -> Vec<f32> {
        let m = &self.material;
        let count = self.lights.len().min(MAX_LIGHTS);
        let mut out = Vec::with_capacity(UNIFORMS_LEN);
        t.pack(&mut out);
        out.extend_from_slice(&self.global_ambient.extend(0.0).to_array());
        out.extend_from_slice(&[self.outside_index, f32::from_bits(count as u32), 0.0, 0.0]);
        for colour in [m.emission, m.ambient, m.diffuse, m.specular, m.transmission] {
            out.extend_from_slice(&colour.extend(0.0).to_array());
        }
        out.extend_from_slice(&[m.shininess, m.transmission_exponent, m.index, 0.0]);
        for k in 0..MAX_LIGHTS {
            match self.lights.get(k).filter(|_| k < count) {
                Some(light) => pack_light(light, &mut out),
                None => out.extend_from_slice(&[0.0; 24]),
            }
        }
        out
    }
}

/// Appends a WGSL `Light`: position, ambient, diffuse, specular, (spot direction, exponent),
/// (kc, kl, kq, cut-off).
fn pack_light(light: &Light, out: &mut Vec<f32>) {
    out.extend_from_slice(&light.position.to_array());
    for colour in [light.ambient, light.diffuse, light.specular] {
        out.extend_from_slice(&colour.extend(0.0).to_array());
    }
    out.extend_from_slice(&light.spot_direction.extend(light.spot_exponent).to_array());
    out.extend_from_slice(&[
        light.constant_attenuation,
        light.linear_attenuation,
        light.quadratic_attenuation,
        light.spot_cutoff,
    ]);
}

#[cfg(test)]
mod tests;
