//! The plain shader: a constant colour under a headlight, both faces lit,
//! `rgb·(0.25 + 0.75·|dot(n, -i)|)`, alpha from the colour. Not a slide shader: it draws the
//! objects of a scene that are not glass, opaque or translucent.
//!
//! Per-vertex ([`Plain::vertex`], [`Plain::fragment`]) and per-fragment
//! ([`Plain::vertex_per_fragment`], [`Plain::fragment_per_fragment`]), both shading with
//! [`Plain::shade`]. Its WGSL twin is [`WGSL`] (`plain.wgsl`), line for line.

use glam::{Vec3, Vec4};

use crate::arithmetic::{Arithmetic, Exact};
use crate::glsl::SamplerCube;
use crate::transforms::{PACKED_TRANSFORMS_LEN, SurfaceVaryings, Transforms, VertexIn};

/// The WGSL twin of this shader, [`PREAMBLE_WGSL`](crate::PREAMBLE_WGSL) then `plain.wgsl`
/// (entry points `vs_main`, `fs_main`, `vs_per_fragment`, `fs_per_fragment`; uniforms as
/// [`Plain::uniforms`] packs them).
pub const WGSL: &str = concat!(include_str!("preamble.wgsl"), include_str!("plain.wgsl"));

/// The shader's one uniform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plain {
    /// The colour, RGBA.
    pub color: Vec4,
}

/// The number of floats of [`Plain::uniforms`]: 4 matrices of 16, the colour, the opacity and
/// 3 of padding (a struct size is a multiple of 16 bytes).
pub const UNIFORMS_LEN: usize = PACKED_TRANSFORMS_LEN + 8;

impl Plain {
    /// The colour at a point with unit view direction `i` and unit normal `n`.
    pub fn shade(&self, i: Vec3, n: Vec3) -> Vec4 {
        self.shade_in::<Exact>(i, n)
    }

    /// [`shade`](Self::shade) in arithmetic `A` ([`crate::arithmetic`]).
    pub fn shade_in<A: Arithmetic>(&self, i: Vec3, n: Vec3) -> Vec4 {
        let lit = 0.25 + 0.75 * A::dot(n, -i).abs(); // a headlight, both faces lit
        (self.color.truncate() * lit).extend(self.color.w)
    }

    /// Per vertex: the shaded colour is the varying.
    #[inline]
    pub fn vertex(&self, t: &Transforms, v: &VertexIn) -> (Vec4, Vec4) {
        self.vertex_in::<Exact>(t, v)
    }

    /// [`vertex`](Self::vertex) in arithmetic `A`.
    #[inline]
    pub fn vertex_in<A: Arithmetic>(&self, t: &Transforms, v: &VertexIn) -> (Vec4, Vec4) {
        let (gl_position, s) = SurfaceVaryings::vertex_in::<A>(t, v);
        let (i, n) = (A::normalize(s.ec_position), A::normalize(s.normal)); // s.view_and_normal()
        (gl_position, self.shade_in::<A>(i, n))
    }

    /// The per-vertex fragment shader: the interpolated colour. `env` is unused; the signature is
    /// that of the other shaders.
    pub fn fragment(&self, _env: &impl SamplerCube, color: &Vec4) -> Vec4 {
        *color
    }

    /// The per-fragment variant's vertex shader: eye-space position and normal only.
    pub fn vertex_per_fragment(&self, t: &Transforms, v: &VertexIn) -> (Vec4, SurfaceVaryings) {
        SurfaceVaryings::vertex(t, v)
    }

    /// Per fragment: shaded from the interpolated surface.
    pub fn fragment_per_fragment(&self, s: &SurfaceVaryings) -> Vec4 {
        let (i, n) = s.view_and_normal();
        self.shade(i, n)
    }

    /// The WGSL `Uniforms` struct, packed: `mvp`, `model_view`, `normal_matrix` (as a mat4x4),
    /// `texture_matrix`, `color`, then `opacity` 1 and 3 floats of padding ([`UNIFORMS_LEN`]).
    pub fn uniforms(&self, t: &Transforms) -> Vec<f32> {
        self.uniforms_with_opacity(t, 1.0)
    }

    /// [`uniforms`](Self::uniforms) for an object of `opacity`, which the WGSL's fragment stage
    /// multiplies into the alpha it returns, as prism's scenes do after this shader.
    pub fn uniforms_with_opacity(&self, t: &Transforms, opacity: f32) -> Vec<f32> {
        let mut u = t.pack_with(self.color.to_array());
        u.extend([opacity, 0.0, 0.0, 0.0]);
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Mat4;

    /// A sampler the plain shader never reads.
    struct Black;
    impl SamplerCube for Black {
        fn texture(&self, _dir: Vec3) -> Vec4 {
            Vec4::ZERO
        }
    }

    const RED: Plain = Plain {
        color: Vec4::new(0.8, 0.2, 0.1, 0.5),
    };

    #[test]
    fn facing_the_headlight_is_the_colour() {
        let c = RED.shade(-Vec3::Z, Vec3::Z);
        assert!((c - RED.color).abs().max_element() < 1e-7, "{c}");
    }

    #[test]
    fn both_faces_lit_alike_and_grazing_is_a_quarter() {
        let i = Vec3::new(0.6, 0.0, -0.8);
        assert_eq!(RED.shade(i, Vec3::Z), RED.shade(i, -Vec3::Z));
        let grazing = RED.shade(Vec3::X, Vec3::Z);
        assert_eq!(grazing, (RED.color.truncate() * 0.25).extend(0.5));
    }

    #[test]
    fn per_fragment_agrees_with_per_vertex_at_a_vertex() {
        let t = Transforms::new(
            Mat4::from_rotation_x(0.3),
            Mat4::from_translation(Vec3::new(0.1, 0.2, -3.0)),
            Mat4::perspective_rh_gl(1.0, 1.0, 0.1, 20.0),
        );
        let vertex = VertexIn {
            position: Vec3::new(0.4, -0.3, 0.2),
            normal: Vec3::new(0.2, 0.5, 1.0),
        };
        let (p, color) = RED.vertex(&t, &vertex);
        let (q, s) = RED.vertex_per_fragment(&t, &vertex);
        assert_eq!(p, q);
        assert_eq!(RED.fragment(&Black, &color), color);
        assert_eq!(RED.fragment_per_fragment(&s), color);
    }

    #[test]
    fn uniforms_have_the_hand_counted_length() {
        // 4 mat4x4 (16 floats each) + the colour + the opacity and 3 of padding = 72.
        let u = RED.uniforms_with_opacity(&Transforms::default(), 0.25);
        assert_eq!(u.len(), 72);
        assert_eq!(u.len(), UNIFORMS_LEN);
        assert_eq!(&u[64..], &[0.8, 0.2, 0.1, 0.5, 0.25, 0.0, 0.0, 0.0]);
        assert_eq!(RED.uniforms(&Transforms::default())[68], 1.0);
    }
}
