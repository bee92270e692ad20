//! The pipeline's benchmarks: a 20k-triangle UV sphere at 1024×1024.
//!
//! - `constant`: raster + depth only (a constant-colour fragment closure, no varyings);
//! - `varyings13`: 13 float varyings interpolated perspective-correctly and summed by the shader;
//! - `clear`: recording a clear of colour and depth. Clears are deferred per tile (see
//!   `Framebuffer`): the tiles a draw touches are cleared inside that draw, so `constant` and
//!   `varyings13`, which clear depth each iteration, include that cost.
//!
//! Each is measured on 1 thread and on all cores, so speed-ups are ratios from one run: each
//! line gives the minimum and the median of 30 timed runs, after 3 untimed ones. The machines
//! drift, so compare minima from one run. Run: `cargo bench --bench raster`.

use std::hint::black_box;
use std::time::Instant;

use glam::{Mat4, Vec3, Vec4};
use prism::framebuffer::{ColorFormat, Framebuffer};
use prism::mesh::{Mesh, Vertex};
use prism::state::{CullMode, State};
use prism::{Draw, FragmentIn, Pipeline};

const SIZE: u32 = 1024;

fn scene() -> (Mesh, Mat4) {
    let mesh = Mesh::uv_sphere_with_triangles(1.0, 20_000);
    let proj = Mat4::perspective_rh_gl(45f32.to_radians(), 1.0, 0.1, 100.0);
    let view = Mat4::look_at_rh(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, Vec3::Y);
    (mesh, proj * view)
}

fn main() {
    let (mesh, mvp) = scene();
    let state = State {
        cull: CullMode::Back,
        ..State::default()
    };
    let threads = [1, std::thread::available_parallelism().map_or(1, |n| n.get())];
    let mut fb = Framebuffer::new(SIZE, SIZE, ColorFormat::Rgba8Unorm).unwrap();

    for &t in &threads {
        let p = Pipeline::with_threads(t).unwrap();
        time(&format!("sphere20k_1024/constant/{t}"), || {
            fb.clear_depth(1.0);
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
            .unwrap()
        });
        time(&format!("sphere20k_1024/varyings13/{t}"), || {
            fb.clear_depth(1.0);
            p.draw(
                &mut fb,
                &state,
                &Draw::new(
                    &mesh.vertices,
                    &mesh.indices,
                    |v: &Vertex| {
                        let (p, n) = (v.position, v.normal);
                        let vary: [f32; 13] = [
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
                        ];
                        (mvp * p.extend(1.0), vary)
                    },
                    |_: &FragmentIn, v: &[f32; 13]| {
                        let s: f32 = v.iter().sum();
                        Vec4::new(v[0] * 0.5 + 0.5, v[4] * 0.5 + 0.5, s * 0.05, 1.0)
                    },
                ),
            )
            .unwrap()
        });
        time(&format!("sphere20k_1024/clear/{t}"), || {
            fb.clear_color(Vec4::ZERO);
            fb.clear_depth(1.0);
        });
    }
}

/// Runs `f` 3 times untimed, then 30 times timed, and prints the minimum and the median.
fn time<R>(name: &str, mut f: impl FnMut() -> R) {
    for _ in 0..3 {
        black_box(f());
    }
    let mut us: Vec<f64> = (0..30)
        .map(|_| {
            let start = Instant::now();
            black_box(f());
            start.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    us.sort_by(f64::total_cmp);
    println!(
        "{name:<32} min {:>10.1} µs  median {:>10.1} µs",
        us[0],
        us[us.len() / 2]
    );
}
