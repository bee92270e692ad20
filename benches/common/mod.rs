//! The benchmark draw, shared by the benches: a 20k-triangle UV sphere at 1024², back faces
//! culled, with a constant-colour program or one of 13 perspective-correct varyings.

use glam::{Mat4, Vec3, Vec4};
use prism::framebuffer::{ColorFormat, Framebuffer};
use prism::mesh::{Mesh, Vertex};
use prism::state::{CullMode, State};
use prism::{Draw, DrawError, DrawReport, FragmentIn, Pipeline};

/// The framebuffer's side.
pub const SIZE: u32 = 1024;

/// The sphere, its model-view-projection matrix, the state, and an RGBA8 framebuffer.
pub struct Bench {
    pub mesh: Mesh,
    pub mvp: Mat4,
    pub state: State,
    pub fb: Framebuffer,
}

impl Bench {
    pub fn new() -> Bench {
        let mvp = Mat4::perspective_rh_gl(45f32.to_radians(), 1.0, 0.1, 100.0)
            * Mat4::look_at_rh(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, Vec3::Y);
        Bench {
            mesh: Mesh::uv_sphere_with_triangles(1.0, 20_000),
            mvp,
            state: State {
                cull: CullMode::Back,
                ..State::default()
            },
            fb: Framebuffer::new(SIZE, SIZE, ColorFormat::Rgba8Unorm).unwrap(),
        }
    }

    /// Draws the sphere in a constant colour (raster + depth only), or with 13 varyings summed
    /// by the shader. Callers clear depth first (the clear is deferred to the draw's tiles).
    pub fn draw(&mut self, p: &Pipeline, varyings: bool) -> Result<DrawReport, DrawError> {
        let (mesh, mvp) = (&self.mesh, self.mvp);
        if varyings {
            let vs = |v: &Vertex| (mvp * v.position.extend(1.0), varyings13(v));
            let fs = |_: &FragmentIn, v: &[f32; 13]| {
                let s: f32 = v.iter().sum();
                Vec4::new(v[0] * 0.5 + 0.5, v[4] * 0.5 + 0.5, s * 0.05, 1.0)
            };
            p.draw(
                &mut self.fb,
                &self.state,
                &Draw::new(&mesh.vertices, &mesh.indices, vs, fs),
            )
        } else {
            let vs = |v: &Vertex| (mvp * v.position.extend(1.0), ());
            let fs = |_: &FragmentIn, _: &()| Vec4::new(1.0, 0.5, 0.25, 1.0);
            p.draw(
                &mut self.fb,
                &self.state,
                &Draw::new(&mesh.vertices, &mesh.indices, vs, fs),
            )
        }
    }
}

/// The 13 varyings: position, normal, their products, constants and sums.
fn varyings13(v: &Vertex) -> [f32; 13] {
    let (p, n) = (v.position, v.normal);
    [
        p.x,
        p.y,
        p.z,
        n.x,
        n.y,
        n.z,
        p.x * n.y,
        p.y * n.z,
        p.z * n.x,
        1.0,
        0.5,
        p.x + n.x,
        p.y - n.y,
    ]
}
