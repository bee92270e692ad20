//! Prints the per-stage times of the benchmark scene: `cargo run --release --example profile`.
use glam::{Mat4, Vec3, Vec4};
use prism::framebuffer::{ColorFormat, Framebuffer};
use prism::mesh::{Mesh, Vertex};
use prism::state::{CullMode, State};
use prism::Pipeline;

fn main() {
    let mesh = Mesh::uv_sphere_with_triangles(1.0, 20_000);
    let mvp = Mat4::perspective_rh_gl(45f32.to_radians(), 1.0, 0.1, 100.0) * Mat4::look_at_rh(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, Vec3::Y);
    let state = State { cull: CullMode::Back, ..State::default() };
    let mut fb = Framebuffer::new(1024, 1024, ColorFormat::Rgba8Unorm).unwrap();
    let p = match std::env::var("THREADS") { Ok(t) => Pipeline::with_threads(t.parse().unwrap()).unwrap(), Err(_) => Pipeline::new() };
    for i in 0..20 {
        fb.clear_depth(1.0);
        let t = std::time::Instant::now();
        let r = p.draw(&mut fb, &state, &mesh.vertices, &mesh.indices, |v: &Vertex| (mvp * v.position.extend(1.0), ()), |_, _: &()| Vec4::new(1.0, 0.5, 0.25, 1.0)).unwrap();
        if i == 19 { println!("{:?} total {:?}\n{:?}", r.times, t.elapsed(), r.stats); }
    }
}
