//! The fill rule of each backend, measured: a grid whose edges run through pixel centres.

use prism::state::FillRule;
use prism_gpu::Backend;

use super::{opted_out, renderer};

/// The size of the fill-rule grid's image.
const GRID: u32 = 64;

/// 7×7 quads on an 8×8 grid of corners whose columns and rows lie at x, y = 4.5, 12.5, …
/// (pixel centres, exact in f32): positions and a triangle list.
fn centre_grid() -> (Vec<[f32; 3]>, Vec<u32>) {
    let ndc = |px: f64| (2.0 * px / GRID as f64 - 1.0) as f32;
    let lines: Vec<f32> = (0..8).map(|k| ndc(4.5 + 8.0 * k as f64)).collect();
    let mut positions = Vec::new();
    for y in &lines {
        for x in &lines {
            positions.push([*x, *y, 0.0]);
        }
    }
    let mut indices = Vec::new();
    for j in 0..7u32 {
        for i in 0..7u32 {
            let (a, b, c, d) = (j * 8 + i, j * 8 + i + 1, (j + 1) * 8 + i + 1, (j + 1) * 8 + i);
            indices.extend([a, b, c, a, c, d]);
        }
    }
    (positions, indices)
}

/// The grid's coverage on `backend`: the plain shader, identity matrices, no cull, no depth.
fn gpu_grid_coverage(backend: Backend, positions: &[[f32; 3]], indices: &[u32]) -> Vec<u32> {
    use glam::Mat4;
    use prism_gpu::compare::PLAIN_WGSL;
    use prism_gpu::{GpuCull, GpuDepthFunc, GpuDraw, GpuFrame, GpuMesh};
    let mesh = GpuMesh {
        positions: positions.to_vec(),
        normals: vec![[0.0, 0.0, 1.0]; positions.len()],
        indices: indices.to_vec(),
    };
    let white = prism_shaders::Plain { color: glam::Vec4::ONE };
    let uniforms = white.uniforms(&prism_shaders::Transforms::default());
    let frame = GpuFrame {
        samples: 1,
        width: GRID,
        height: GRID,
        clear: [0.0; 4],
        environment: None,
        draws: vec![GpuDraw {
            mesh: &mesh,
            wgsl: PLAIN_WGSL,
            vs_entry: "vs_main",
            fs_entry: "fs_main",
            uniforms: &uniforms,
            clip_from_object: Mat4::IDENTITY,
            cull: GpuCull::None,
            depth_test: false,
            depth_func: GpuDepthFunc::Less,
            depth_write: false,
            blend: None,
            object_id: 0,
        }],
    };
    renderer(backend).render(&frame).expect("GPU render").coverage
}

/// The grid's coverage on the CPU under `rule`, top row first, with the depth test off.
fn cpu_grid_coverage(rule: FillRule, positions: &[[f32; 3]], indices: &[u32]) -> Vec<u32> {
    use glam::Vec4;
    use prism::framebuffer::{ColorFormat, Framebuffer};
    use prism::state::{DepthState, State};
    use prism::{Draw, Pipeline};
    let mut fb = Framebuffer::new(GRID, GRID, ColorFormat::Rgba8Unorm)
        .unwrap()
        .with_coverage();
    let state = State {
        fill_rule: rule,
        depth: DepthState::DISABLED,
        ..State::default()
    };
    Pipeline::new()
        .draw(
            &mut fb,
            &state,
            &Draw::new(
                positions,
                indices,
                |p: &[f32; 3]| (Vec4::new(p[0], p[1], p[2], 1.0), ()),
                |_, _: &()| Vec4::ONE,
            ),
        )
        .unwrap();
    fb.coverage_top_down().unwrap()
}

/// Which fill rule each backend uses is measured, not assumed: a grid of quads whose horizontal
/// and vertical edges run exactly through pixel centres, drawn on the GPU and on the CPU under
/// both rules; the measured rule gives no coverage mismatch, the other one does.
#[test]
fn the_fill_rule_of_each_backend_is_established_by_comparison() {
    if opted_out() {
        return;
    }
    let (positions, indices) = centre_grid();
    for backend in [Backend::Vulkan, Backend::Gl] {
        let gpu = gpu_grid_coverage(backend, &positions, &indices);
        let mismatches = |rule| {
            let cpu = cpu_grid_coverage(rule, &positions, &indices);
            cpu.iter().zip(&gpu).filter(|(a, b)| a != b).count()
        };
        let (vulkan, gl) = (mismatches(FillRule::Vulkan), mismatches(FillRule::Gl));
        println!("{backend:?}: coverage mismatches with the Vulkan rule {vulkan}, with the GL rule {gl}");
        assert_eq!(prism_gpu::compare::measured_fill_rule(backend), FillRule::Vulkan);
        assert_eq!(vulkan, 0, "{backend:?} with the Vulkan rule");
        assert!(
            gl > 0,
            "{backend:?}: the GL rule must differ on edges through pixel centres"
        );
    }
}
