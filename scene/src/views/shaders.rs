//! The views that run the object's own shader: `faces` (its lookups' cube faces) and
//! `vertex-error` (its per-vertex form against its per-fragment form). Both draw through
//! [`Draw::dynamic`], so the pipeline is compiled once per varyings type, not per closure.

use glam::{Vec3, Vec4};
use prism::draw::Draw;
use prism::fragment::FragmentIn;
use prism::framebuffer::Framebuffer;
use prism::pipeline::{DrawError, DrawReport, Pipeline};
use prism::texture::{FaceTie, select_face};
use prism_shaders::glsl::SamplerCube;
use prism_shaders::{ChromaticVaryings, FresnelVaryings, SurfaceVaryings};

use super::{Lookup, NONE, Numbered, ViewDraw};
use crate::render::{PreparedShader, attributes};

/// The lookup directions of a shader's varyings.
trait Lookups {
    /// The direction of `lookup`, `None` if the shader has no such varying; `lookup` `None`
    /// is the refraction, or the reflection where the refraction is `vec3(0)`.
    fn direction(&self, lookup: Option<Lookup>) -> Option<Vec3>;
}

impl Lookups for FresnelVaryings {
    fn direction(&self, lookup: Option<Lookup>) -> Option<Vec3> {
        match lookup {
            None if self.refract == Vec3::ZERO => Some(self.reflect),
            None | Some(Lookup::Refract) => Some(self.refract),
            Some(Lookup::Reflect) => Some(self.reflect),
            Some(Lookup::RefractR | Lookup::RefractG | Lookup::RefractB) => None,
        }
    }
}

impl Lookups for ChromaticVaryings {
    fn direction(&self, lookup: Option<Lookup>) -> Option<Vec3> {
        match lookup {
            None if self.refract_g == Vec3::ZERO => Some(self.reflect),
            None | Some(Lookup::RefractG) => Some(self.refract_g),
            Some(Lookup::RefractR) => Some(self.refract_r),
            Some(Lookup::RefractB) => Some(self.refract_b),
            Some(Lookup::Reflect) => Some(self.reflect),
            Some(Lookup::Refract) => None,
        }
    }
}

/// The `faces` value of a lookup direction: face, `s`, `t`, 1; face 6 for a direction that
/// selects none (zero, NaN or infinite); [`NONE`] for a shader without the lookup.
fn face_value(dir: Option<Vec3>, tie: FaceTie) -> Vec4 {
    match dir.map(|d| select_face(d, tie)) {
        None => NONE,
        Some(Some(c)) => Vec4::new(c.face as u8 as f32, c.s, c.t, 1.0),
        Some(None) => Vec4::new(6.0, 0.0, 0.0, 1.0),
    }
}

/// The `vertex-error` draw of one object: both shader variants in one program (module docs).
pub(super) fn vertex_error<S: SamplerCube + Sync>(
    pipeline: &Pipeline,
    fb: &mut Framebuffer,
    d: &ViewDraw,
    env: &S,
) -> Result<DrawReport, DrawError> {
    let (o, state, vertices, indices) = (d.object, &d.state, &d.vertices[..], &d.indices[..]);
    let t = &o.transforms;
    let input = |a: &Numbered| attributes(&a.vertex);
    let error = |a: Vec4, b: Vec4| {
        let d = (a - b).abs();
        Vec4::new(d.x.max(d.y).max(d.z), 0.0, 0.0, 1.0)
    };
    macro_rules! both {
        ($vs:expr, $fs:expr, $fs_per_fragment:expr) => {
            pipeline.draw_reference_float(
                fb,
                state,
                &Draw::dynamic(
                    vertices,
                    indices,
                    &|a: &Numbered| {
                        let (position, v) = $vs(&input(a));
                        (position, (v, SurfaceVaryings::vertex(t, &input(a)).1))
                    },
                    &|_: &FragmentIn, (v, s): &(_, SurfaceVaryings)| error($fs(v), $fs_per_fragment(s)),
                ),
            )
        };
    }
    match &o.shader {
        PreparedShader::Fresnel(s) => both!(|v| s.vertex(t, v), |v| s.fragment(env, v), |p| s
            .fragment_per_fragment(t, env, p)),
        PreparedShader::Chromatic(s) => both!(|v| s.vertex(t, v), |v| s.fragment(env, v), |p| s
            .fragment_per_fragment(t, env, p)),
        PreparedShader::PhongRefract(s) => both!(|v| s.vertex(t, v), |v| s.fragment(env, v), |p| s
            .fragment_per_fragment(t, env, p)),
        PreparedShader::Plain(s) => both!(|v| s.vertex(t, v), |v: &Vec4| *v, |p| s.fragment_per_fragment(p)),
    }
}

/// A `faces` view's draw of one object: its shader's lookup directions as it is drawn, per
/// vertex or per fragment (module docs).
pub(super) fn faces(
    pipeline: &Pipeline,
    fb: &mut Framebuffer,
    d: &ViewDraw,
    lookup: Option<Lookup>,
    tie: FaceTie,
) -> Result<DrawReport, DrawError> {
    let (o, state, vertices, indices) = (d.object, &d.state, &d.vertices[..], &d.indices[..]);
    let t = &o.transforms;
    let input = |a: &Numbered| attributes(&a.vertex);
    macro_rules! lookups {
        ($vs:expr, $varyings:expr) => {
            if o.per_fragment {
                let vertex = |a: &Numbered| SurfaceVaryings::vertex(t, &input(a));
                let fragment = |_: &FragmentIn, s: &SurfaceVaryings| {
                    let (i, n) = s.view_and_normal();
                    face_value($varyings(i, n).direction(lookup), tie)
                };
                pipeline.draw_reference_float(fb, state, &Draw::dynamic(vertices, indices, &vertex, &fragment))
            } else {
                let fragment = |_: &FragmentIn, v: &_| face_value(Lookups::direction(v, lookup), tie);
                pipeline.draw_reference_float(
                    fb,
                    state,
                    &Draw::dynamic(vertices, indices, &|a: &Numbered| $vs(&input(a)), &fragment),
                )
            }
        };
    }
    match &o.shader {
        PreparedShader::Fresnel(s) => lookups!(|v| s.vertex(t, v), |i, n| s.varyings(t, i, n)),
        PreparedShader::Chromatic(s) => lookups!(|v| s.vertex(t, v), |i, n| s.varyings(t, i, n)),
        PreparedShader::PhongRefract(_) | PreparedShader::Plain(_) => {
            let vertex = |a: &Numbered| SurfaceVaryings::vertex(t, &input(a));
            pipeline.draw_reference_float(
                fb,
                state,
                &Draw::dynamic(vertices, indices, &vertex, &|_: &FragmentIn, _: &SurfaceVaryings| NONE),
            )
        }
    }
}
