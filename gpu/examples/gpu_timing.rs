//! Times `GpuRenderer::render` (upload + both passes + readback) of a 20k-triangle sphere at
//! 1024², on each backend that opens, and prints the adapter strings.
//!
//! `cargo run --release --example gpu_timing [frames]`

use glam::{Mat4, Vec3};
use prism_gpu::{Backend, GpuCull, GpuDepthFunc, GpuDraw, GpuFrame, GpuMesh, GpuRenderer, gl_to_wgpu_depth};
use std::time::Instant;

const WGSL: &str = r#"
struct Uniforms { mvp: mat4x4<f32>, color: vec4<f32> }
@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var env: texture_cube<f32>;
@group(0) @binding(2) var env_sampler: sampler;
struct VsOut { @builtin(position) clip: vec4<f32>, @location(0) normal: vec3<f32> }
@vertex fn vs_main(@location(0) p: vec3<f32>, @location(1) n: vec3<f32>) -> VsOut {
    return VsOut(u.mvp * vec4<f32>(p, 1.0), n);
}
@fragment fn fs_main(v: VsOut) -> @location(0) vec4<f32> {
    let l = max(dot(normalize(v.normal), normalize(vec3<f32>(0.3, 0.5, 1.0))), 0.0);
    return vec4<f32>(u.color.rgb * (0.1 + 0.9 * l), 1.0);
}
"#;

/// A UV sphere of `slices × stacks × 2` triangles (counter-clockwise from outside).
fn sphere(slices: u32, stacks: u32) -> GpuMesh {
    let mut m = GpuMesh::default();
    for j in 0..=stacks {
        let theta = std::f32::consts::PI * j as f32 / stacks as f32;
        for i in 0..=slices {
            let phi = std::f32::consts::TAU * i as f32 / slices as f32;
            let n = [theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin()];
            m.positions.push(n);
            m.normals.push(n);
        }
    }
    let row = slices + 1;
    for j in 0..stacks {
        for i in 0..slices {
            let (a, b, c, d) = (j * row + i, (j + 1) * row + i, (j + 1) * row + i + 1, j * row + i + 1);
            m.indices.extend([a, b, c, a, c, d]);
        }
    }
    m
}

fn main() {
    let frames: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(10);
    let mesh = sphere(100, 100);
    let proj = gl_to_wgpu_depth(Mat4::perspective_rh_gl(0.8, 1.0, 0.1, 10.0));
    let view = Mat4::look_at_rh(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, Vec3::Y);
    let mvp = proj * view;
    let mut u = mvp.to_cols_array().to_vec();
    u.extend([0.9, 0.6, 0.3, 1.0]);
    println!(
        "mesh: {} triangles, {} vertices",
        mesh.indices.len() / 3,
        mesh.positions.len()
    );
    for backend in [Backend::Vulkan, Backend::Gl] {
        let t = Instant::now();
        let r = match GpuRenderer::new(backend) {
            Ok(r) => r,
            Err(e) => {
                println!("{backend}: {e}");
                continue;
            }
        };
        println!(
            "{backend}: adapter {}  (device created in {:.1} ms)",
            r.adapter_info(),
            ms(t)
        );
        let f = GpuFrame {
            samples: 1,
            width: 1024,
            height: 1024,
            clear: [0.0, 0.0, 0.0, 1.0],
            environment: None,
            draws: vec![GpuDraw {
                mesh: &mesh,
                wgsl: WGSL,
                vs_entry: "vs_main",
                fs_entry: "fs_main",
                uniforms: &u,
                clip_from_object: mvp,
                cull: GpuCull::Back,
                depth_test: true,
                depth_func: GpuDepthFunc::Less,
                depth_write: true,
                blend: None,
                object_id: 0,
            }],
        };
        let t = Instant::now();
        let img = match r.render(&f) {
            Ok(img) => img,
            Err(e) => {
                println!("{backend}: {e}");
                continue;
            }
        };
        let first = ms(t);
        let covered = img.coverage.iter().filter(|&&c| c == 1).count();
        let mut times: Vec<f64> = (0..frames)
            .map(|_| {
                let t = Instant::now();
                let _ = r.render(&f);
                ms(t)
            })
            .collect();
        times.sort_by(f64::total_cmp);
        println!(
            "{backend}: first frame {first:.1} ms (pipeline compile included); {frames} more: \
             median {:.1} ms, min {:.1} ms, max {:.1} ms; {covered} pixels covered",
            times[times.len() / 2],
            times[0],
            times[times.len() - 1]
        );
    }
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}
