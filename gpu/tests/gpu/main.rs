//! The wgpu backend (`prism_gpu`) on known frames, on Vulkan (lavapipe) and GL (llvmpipe).
//!
//! These tests **fail** when no adapter is found: install the drivers with
//! `scripts/install-gpu-deps.sh`. `PRISM_SKIP_GPU=1` skips them with a loud message, for a
//! developer machine that cannot install drivers; CI never sets it.
//!
//! The shader, the renderers and the frame builders are here; the checks are in `raster`,
//! `cube`, `prepared` and `faults`.

mod cube;
mod faults;
mod prepared;
mod raster;

use glam::{Mat4, Vec3};
use prism_gpu::{
    Backend, CoverageSource, GpuBlend, GpuCubeMap, GpuCull, GpuDepthFunc, GpuDraw, GpuError, GpuFrame, GpuImage,
    GpuMesh, GpuRenderer, gl_to_wgpu_depth,
};
use std::sync::OnceLock;

/// A shader that follows the binding contract: constant colour, or the cube map along the normal.
const WGSL: &str = r#"
struct Uniforms {
    mvp: mat4x4<f32>,
    color: vec4<f32>,
}
@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var env: texture_cube<f32>;
@group(0) @binding(2) var env_sampler: sampler;

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> VsOut {
    var out: VsOut;
    out.clip = u.mvp * vec4<f32>(position, 1.0);
    out.normal = normal;
    return out;
}

@fragment
fn fs_color() -> @location(0) vec4<f32> {
    return u.color;
}

@fragment
fn fs_env(v: VsOut) -> @location(0) vec4<f32> {
    return textureSample(env, env_sampler, v.normal);
}
"#;

const BACKENDS: [Backend; 2] = [Backend::Vulkan, Backend::Gl];

fn skip() -> bool {
    if std::env::var("PRISM_SKIP_GPU").is_ok_and(|v| v == "1") {
        eprintln!("\n!!!!!!!! PRISM_SKIP_GPU=1: the GPU tests are SKIPPED, nothing was checked !!!!!!!!\n");
        return true;
    }
    false
}

/// One renderer per backend, shared by the tests; panics (fails the test) with the
/// backend's install hint when there is no adapter.
fn renderer(backend: Backend) -> &'static GpuRenderer {
    static VK: OnceLock<Result<GpuRenderer, GpuError>> = OnceLock::new();
    static GL: OnceLock<Result<GpuRenderer, GpuError>> = OnceLock::new();
    let cell = match backend {
        Backend::Vulkan => &VK,
        Backend::Gl => &GL,
    };
    match cell.get_or_init(|| GpuRenderer::new(backend)) {
        Ok(r) => r,
        Err(e) => panic!("{backend}: {e}"),
    }
}

/// Runs `check` on every backend (unless skipped).
fn on_every_backend(check: impl Fn(Backend, &GpuRenderer)) {
    if skip() {
        return;
    }
    for backend in BACKENDS {
        let r = renderer(backend);
        eprintln!("{backend}: {}", r.adapter_info());
        check(backend, r);
    }
}

/// `Uniforms { mvp, color }` as the shader crate would pack it.
fn uniforms(mvp: Mat4, color: [f32; 4]) -> Vec<f32> {
    let mut u = mvp.to_cols_array().to_vec();
    u.extend(color);
    u
}

/// A quad from `(x0, y0)` to `(x1, y1)` in NDC at depth `z`, counter-clockwise.
fn quad(x0: f32, y0: f32, x1: f32, y1: f32, z: f32) -> GpuMesh {
    GpuMesh {
        positions: vec![[x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z]],
        normals: vec![],
        indices: vec![0, 1, 2, 0, 2, 3],
    }
}

fn draw<'a>(mesh: &'a GpuMesh, u: &'a [f32], object_id: u32) -> GpuDraw<'a> {
    GpuDraw {
        mesh,
        wgsl: WGSL,
        vs_entry: "vs_main",
        fs_entry: "fs_color",
        uniforms: u,
        clip_from_object: Mat4::IDENTITY,
        cull: GpuCull::None,
        depth_test: true,
        depth_func: GpuDepthFunc::Less,
        depth_write: true,
        blend: None,
        object_id,
    }
}

fn frame<'a>(width: u32, height: u32, draws: Vec<GpuDraw<'a>>) -> GpuFrame<'a> {
    GpuFrame {
        samples: 1,
        width,
        height,
        clear: [0.0, 0.0, 0.0, 1.0],
        environment: None,
        draws,
    }
}

fn render(backend: Backend, r: &GpuRenderer, f: &GpuFrame) -> GpuImage {
    match r.render(f) {
        Ok(img) => img,
        Err(e) => panic!("{backend}: {e}"),
    }
}

/// Face `f`'s texel (col `i`, row `j`) of a 2×2 face encodes all three.
fn texel_colour(f: usize, i: usize, j: usize) -> [u8; 4] {
    [(f * 40 + 10) as u8, ((j * 2 + i) * 60 + 10) as u8, 200, 255]
}
