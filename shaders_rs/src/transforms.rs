//! What every shader reads: the vertex attributes, the uniform matrices (GL conventions), the
//! eye-space varyings of the per-fragment variants, and the packing of the matrices into the WGSL
//! twins' uniform buffers.
//!
//! Its WGSL twin is [`PREAMBLE_WGSL`] (`preamble.wgsl`), line for line: the bindings, `VertexIn`,
//! `SurfaceVaryings` and its vertex stage `surface()`, which every shader's WGSL opens with.

use glam::{Mat3, Mat4, Vec3, Vec4};

use crate::arithmetic::{Arithmetic, Exact};
use crate::glsl::normalize;
use crate::glsl8::{Vec4x8, div8, mat3_mul8, mat4_mul8, normalize8};
use crate::lanes::{Vec3x8, WIDE, from_fn8};

/// The WGSL every twin opens with: the group-0 bindings (`u`, `env`, `env_sampler`), `VertexIn`,
/// `SurfaceVaryings`, `glsl_pow`, `through_texture_matrix`, `normal_matrix()` and `surface()`
/// ([`SurfaceVaryings::vertex`]). It reads `var<uniform> u: Uniforms`, a struct each shader
/// defines, opening with the matrices of [`Transforms::pack`]; alone it is not a valid module.
pub const PREAMBLE_WGSL: &str = include_str!("preamble.wgsl");

/// Vertex attributes as the slides name them.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct VertexIn {
    /// `MCVertex`: the position in model coordinates.
    pub position: Vec3,
    /// `MCNormal`: the normal in model coordinates (any length).
    pub normal: Vec3,
}

/// The uniform matrices (GL conventions: column vectors, eye looks down `-z`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transforms {
    /// `MVMatrix`: model to eye coordinates.
    pub model_view: Mat4,
    /// `ProjectionMatrix`: eye to clip coordinates (GL's depth range `-w ≤ z ≤ w`).
    pub projection: Mat4,
    /// `NormalMatrix`: the inverse-transpose of `MVMatrix`'s upper 3×3.
    pub normal_matrix: Mat3,
    /// `TextureMatrix`: applied to the reflection and refraction directions.
    pub texture_matrix: Mat4,
}

impl Default for Transforms {
    /// Every matrix the identity.
    fn default() -> Self {
        Self::new(Mat4::IDENTITY, Mat4::IDENTITY, Mat4::IDENTITY)
    }
}

impl Transforms {
    /// `MVMatrix = view·model`, `NormalMatrix` its inverse-transpose (3×3), `TextureMatrix` the
    /// identity.
    pub fn new(model: Mat4, view: Mat4, projection: Mat4) -> Self {
        let model_view = view * model;
        Self {
            model_view,
            projection,
            normal_matrix: normal_matrix(model_view),
            texture_matrix: Mat4::IDENTITY,
        }
    }

    /// `MVPMatrix = ProjectionMatrix·MVMatrix`.
    #[inline]
    pub fn mvp(&self) -> Mat4 {
        self.projection * self.model_view
    }

    /// Appends the uniform block every WGSL twin opens with, in this order:
    /// `mvp`, `model_view`, `normal_matrix` (as a `mat4x4`: the 3×3 in its upper left, a 1 in
    /// its corner), `texture_matrix`; 4 × 16 floats, column by column.
    pub fn pack(&self, out: &mut Vec<f32>) {
        out.extend_from_slice(&self.mvp().to_cols_array());
        out.extend_from_slice(&self.model_view.to_cols_array());
        out.extend_from_slice(&Mat4::from_mat3(self.normal_matrix).to_cols_array());
        out.extend_from_slice(&self.texture_matrix.to_cols_array());
    }

    /// The packed `Uniforms` of a twin whose struct is the four matrices of [`Transforms::pack`]
    /// and one `vec4` of the shader's own parameters ([`PACKED_TRANSFORMS_LEN`] + 4 floats).
    pub fn pack_with(&self, parameters: [f32; 4]) -> Vec<f32> {
        let mut out = Vec::with_capacity(PACKED_TRANSFORMS_LEN + 4);
        self.pack(&mut out);
        out.extend_from_slice(&parameters);
        out
    }
}

/// The number of floats [`Transforms::pack`] appends.
pub const PACKED_TRANSFORMS_LEN: usize = 4 * 16;

/// The inverse-transpose of `mv`'s upper 3×3, `[b×c | c×a | a×b] / det` for columns `a, b, c`.
///
/// A singular matrix has no inverse (GL leaves it undefined): prism then keeps the cofactor
/// matrix `[b×c | c×a | a×b]`, which gives the same directions once normals are normalized.
pub fn normal_matrix(mv: Mat4) -> Mat3 {
    let m = Mat3::from_mat4(mv);
    let (a, b, c) = (m.x_axis, m.y_axis, m.z_axis);
    let cofactor = Mat3::from_cols(b.cross(c), c.cross(a), a.cross(b));
    let inverse_transpose = cofactor * (1.0 / a.dot(b.cross(c)));
    if inverse_transpose.is_finite() {
        inverse_transpose
    } else {
        cofactor
    }
}

/// The eye-space surface point and normal that the per-fragment variants interpolate (the same
/// struct for every shader).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SurfaceVaryings {
    /// `ecPosition.xyz / ecPosition.w`: the point in eye coordinates.
    pub ec_position: Vec3,
    /// `NormalMatrix·MCNormal`, normalized at the vertex (renormalized per fragment).
    pub normal: Vec3,
}

impl SurfaceVaryings {
    /// The lines every vertex shader opens and ends with, and the per-fragment variants' whole
    /// vertex stage: `ecPosition = MVMatrix·MCVertex`, `normal = normalize(NormalMatrix·MCNormal)`,
    /// `gl_Position = MVPMatrix·MCVertex`.
    #[inline]
    pub fn vertex(t: &Transforms, v: &VertexIn) -> (Vec4, SurfaceVaryings) {
        Self::vertex_in::<Exact>(t, v)
    }

    /// [`vertex`](Self::vertex) in arithmetic `A` ([`crate::arithmetic`]).
    #[inline]
    pub fn vertex_in<A: Arithmetic>(t: &Transforms, v: &VertexIn) -> (Vec4, SurfaceVaryings) {
        let mc_vertex = v.position.extend(1.0);
        let ec_position = A::mat4(&t.model_view, mc_vertex); // vec4 ecPosition = MVMatrix * MCVertex;
        let surface = SurfaceVaryings {
            ec_position: ec_position.truncate() / ec_position.w, // ecPosition.xyz / ecPosition.w
            normal: A::normalize(A::mat3(&t.normal_matrix, v.normal)), // normalize(NormalMatrix * MCNormal)
        };
        (A::clip_position(t, mc_vertex), surface) // gl_Position = MVPMatrix * MCVertex;
    }

    /// [`vertex`](Self::vertex) for eight vertices at once, component-major
    /// ([`crate::glsl8`]): line for line the same shader, the same bits in each lane.
    #[inline(always)]
    pub fn vertex8(t: &Transforms, v: &[VertexIn; WIDE]) -> (Vec4x8, SurfaceLanes) {
        let position = Vec3x8::from_lanes(&from_fn8(|l| v[l].position));
        let normal = Vec3x8::from_lanes(&from_fn8(|l| v[l].normal));
        let mc_vertex = Vec4x8::extend(&position, 1.0);
        let ec_position = mat4_mul8(&t.model_view, &mc_vertex); // vec4 ecPosition = MVMatrix * MCVertex;
        let surface = SurfaceLanes {
            ec_position: div8(&ec_position.truncate(), &ec_position.w), // ecPosition.xyz / ecPosition.w
            normal: normalize8(&mat3_mul8(&t.normal_matrix, &normal)),  // normalize(NormalMatrix * MCNormal)
        };
        (mat4_mul8(&t.mvp(), &mc_vertex), surface) // gl_Position = MVPMatrix * MCVertex;
    }

    /// The fragment's view direction and normal, `i = normalize(ecPosition)`,
    /// `n = normalize(normal)` (the interpolated normal is no longer unit length).
    pub fn view_and_normal(&self) -> (Vec3, Vec3) {
        (normalize(self.ec_position), normalize(self.normal))
    }
}

/// [`SurfaceVaryings`] of eight vertices, component-major.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SurfaceLanes {
    /// `ecPosition.xyz / ecPosition.w` of each.
    pub ec_position: Vec3x8,
    /// `normalize(NormalMatrix·MCNormal)` of each.
    pub normal: Vec3x8,
}

impl SurfaceLanes {
    /// Lane `l` as the one-vertex struct.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> SurfaceVaryings {
        SurfaceVaryings {
            ec_position: self.ec_position.lane(l),
            normal: self.normal.lane(l),
        }
    }
}

/// [`through_texture_matrix`] for eight directions.
#[inline(always)]
pub fn through_texture_matrix8(t: &Transforms, v: &Vec3x8) -> Vec3x8 {
    mat4_mul8(&t.texture_matrix, &Vec4x8::extend(v, 1.0)).truncate()
}

/// `vec3(TextureMatrix * vec4(v, 1.0))`: a direction through the texture matrix, as the slides
/// write it (with `w = 1`, so a translation in the matrix does move the direction).
#[inline]
pub fn through_texture_matrix(t: &Transforms, v: Vec3) -> Vec3 {
    through_texture_matrix_in::<Exact>(t, v)
}

/// [`through_texture_matrix`] in arithmetic `A`.
#[inline]
pub fn through_texture_matrix_in<A: Arithmetic>(t: &Transforms, v: Vec3) -> Vec3 {
    A::mat4(&t.texture_matrix, v.extend(1.0)).truncate()
}

/// Remaps a GL projection's clip depth `-w..w` to wgpu's `0..w`: `z' = (z + w)/2`.
///
/// Apply it to the projection (or the whole MVP): `gl_to_wgpu_depth(p) * view * model`.
/// After the divide this is `zd' = (zd + 1)/2`, GL's window depth with the default
/// `glDepthRange(0, 1)`, so depth tests order fragments the same way.
pub fn gl_to_wgpu_depth(projection: Mat4) -> Mat4 {
    // Row z of the result is (row z + row w) / 2.
    let remap = Mat4::from_cols_array(&[
        1.0, 0.0, 0.0, 0.0, //
        0.0, 1.0, 0.0, 0.0, //
        0.0, 0.0, 0.5, 0.0, //
        0.0, 0.0, 0.5, 1.0, //
    ]);
    remap * projection
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_matrix_is_the_inverse_transpose() {
        let mv = Mat4::from_scale_rotation_translation(
            Vec3::new(1.0, 2.0, 3.0),
            glam::Quat::from_rotation_y(0.7),
            Vec3::new(1.0, -2.0, 5.0),
        );
        let expected = Mat3::from_mat4(mv).inverse().transpose();
        assert!(normal_matrix(mv).abs_diff_eq(expected, 1e-6));
    }

    #[test]
    fn singular_model_view_gives_finite_normals() {
        let flat = Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0));
        let n = normal_matrix(flat) * Vec3::Y;
        assert!(n.is_finite());
        assert_eq!(normalize(n), Vec3::Y);
    }

    #[test]
    fn mvp_is_projection_times_model_view() {
        let t = Transforms::new(
            Mat4::from_translation(Vec3::X),
            Mat4::from_translation(-5.0 * Vec3::Z),
            Mat4::perspective_rh_gl(1.0, 1.0, 0.1, 100.0),
        );
        assert_eq!(t.mvp(), t.projection * t.model_view);
        let mut packed = Vec::new();
        t.pack(&mut packed);
        assert_eq!(packed.len(), PACKED_TRANSFORMS_LEN);
        assert_eq!(packed[16 + 12], 1.0); // model_view's translation x, column 3
    }
}
