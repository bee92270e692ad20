//! Per-stage times of the benchmark scene (20k-triangle sphere, 1024², constant colour), the
//! minimum over 50 frames (`FRAMES=n` for more): `THREADS=1 cargo bench -p prism --bench profile`;
//! `VARYINGS=1` for the 13-varying draw.
use glam::{Mat4, Vec3, Vec4};
use prism::framebuffer::{ColorFormat, Framebuffer};
use prism::mesh::{Mesh, Vertex};
use prism::state::{CullMode, State};
use prism::{Draw, Pipeline};

fn main() {
    let mesh = Mesh::uv_sphere_with_triangles(1.0, 20_000);
    let mvp = Mat4::perspective_rh_gl(45f32.to_radians(), 1.0, 0.1, 100.0)
        * Mat4::look_at_rh(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, Vec3::Y);
    let state = State {
        cull: CullMode::Back,
        ..State::default()
    };
    let mut fb = Framebuffer::new(1024, 1024, ColorFormat::Rgba8Unorm).unwrap();
    let p = match std::env::var("THREADS") {
        Ok(t) => Pipeline::with_threads(t.parse().expect("THREADS is a number")).expect("thread pool"),
        Err(_) => Pipeline::new(),
    };
    let mut best = [f64::INFINITY; 5];
    let frames: usize = std::env::var("FRAMES").ok().and_then(|f| f.parse().ok()).unwrap_or(50);
    for _ in 0..frames {
        fb.clear_depth(1.0);
        let t = std::time::Instant::now();
        let r = if std::env::var("VARYINGS").is_ok() {
            p.draw(
                &mut fb,
                &state,
                &Draw::new(
                    &mesh.vertices,
                    &mesh.indices,
                    |v: &Vertex| {
                        let (p, n) = (v.position, v.normal);
                        (
                            mvp * p.extend(1.0),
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
                            ],
                        )
                    },
                    |_, v: &[f32; 13]| Vec4::new(v[0] * 0.5 + 0.5, v[4] * 0.5 + 0.5, v.iter().sum::<f32>() * 0.05, 1.0),
                ),
            )
        } else {
            p.draw(
                &mut fb,
                &state,
                &Draw::new(
                    &mesh.vertices,
                    &mesh.indices,
                    |v: &Vertex| (mvp * v.position.extend(1.0), ()),
                    |_, _: &()| Vec4::new(1.0, 0.5, 0.25, 1.0),
                ),
            )
        }
        .expect("draw");
        let total = t.elapsed();
        let ms = [r.times.vertex, r.times.setup, r.times.binning, r.times.raster, total].map(|d| d.as_secs_f64() * 1e3);
        for (b, m) in best.iter_mut().zip(ms) {
            *b = b.min(m);
        }
    }
    println!(
        "min ms: vertex {:.3} setup {:.3} binning {:.3} raster {:.3} total {:.3}",
        best[0], best[1], best[2], best[3], best[4]
    );
}
