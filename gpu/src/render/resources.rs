//! One draw's GPU resources: its vertex buffers (positions at slot 0, normals at slot 1, zeros
//! when the mesh has none), its index buffer, and its bind groups: group 0 holds the shader's
//! uniforms with the frame's cube map and sampler, group 1 (made only for a frame with the
//! coverage pass) the coverage pass's `clip_from_object` and `object_id + 1`.

use super::environment::Environment;
use crate::device::GpuRenderer;
use crate::{GpuDraw, GpuMesh};
use std::borrow::Cow;
use wgpu::util::DeviceExt;

/// What one draw binds and draws.
pub(super) struct DrawResources {
    pub(super) positions: wgpu::Buffer,
    pub(super) normals: wgpu::Buffer,
    pub(super) indices: wgpu::Buffer,
    pub(super) index_count: u32,
    /// Group 0: uniforms, cube map, sampler.
    pub(super) scene: wgpu::BindGroup,
    /// Group 1: the coverage uniforms, when the frame has the coverage pass.
    pub(super) coverage: Option<wgpu::BindGroup>,
}

impl GpuRenderer {
    /// The buffers and bind groups of `draw` (group 1 only `with_coverage`); `None` for a draw
    /// with no triangles.
    pub(super) fn draw_resources(
        &self,
        draw: &GpuDraw,
        env: &Environment,
        with_coverage: bool,
    ) -> Option<DrawResources> {
        let mesh: &GpuMesh = draw.mesh;
        if mesh.indices.is_empty() {
            return None;
        }
        let uniform_buf = self.buffer(
            "prism uniforms",
            &padded_uniforms(draw.uniforms),
            wgpu::BufferUsages::UNIFORM,
        );
        let scene = self.scene_group(&uniform_buf, env);
        let coverage = with_coverage.then(|| {
            let coverage_buf = self.buffer(
                "prism coverage uniforms",
                &coverage_uniforms(draw),
                wgpu::BufferUsages::UNIFORM,
            );
            self.coverage_group(&coverage_buf)
        });
        Some(DrawResources {
            positions: self.buffer("prism positions", &mesh.positions, wgpu::BufferUsages::VERTEX),
            normals: self.buffer("prism normals", &normals_or_zeros(mesh), wgpu::BufferUsages::VERTEX),
            indices: self.buffer("prism indices", &mesh.indices, wgpu::BufferUsages::INDEX),
            index_count: mesh.indices.len() as u32,
            scene,
            coverage,
        })
    }

    /// A buffer holding `contents`, for `usage`.
    fn buffer<T: bytemuck::Pod>(&self, label: &str, contents: &[T], usage: wgpu::BufferUsages) -> wgpu::Buffer {
        self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(contents),
            usage,
        })
    }

    /// Group 0 of the binding contract: `uniforms`, the cube view, the sampler.
    fn scene_group(&self, uniforms: &wgpu::Buffer, env: &Environment) -> wgpu::BindGroup {
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("prism scene group"),
            layout: &self.shared.scene_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&env.view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&env.sampler),
                },
            ],
        })
    }

    /// Group 1, the coverage pass's: the coverage uniforms.
    fn coverage_group(&self, coverage: &wgpu::Buffer) -> wgpu::BindGroup {
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("prism coverage group"),
            layout: &self.shared.coverage_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: coverage.as_entire_binding(),
            }],
        })
    }
}

/// The shader crate's uniform words, padded with zeros to whole 16-byte rows (at least one):
/// uniform buffers are 16-byte granular.
fn padded_uniforms(uniforms: &[f32]) -> Vec<f32> {
    let mut padded = uniforms.to_vec();
    padded.resize(uniforms.len().div_ceil(4).max(1) * 4, 0.0);
    padded
}

/// `coverage.wgsl`'s `Coverage`: `clip_from_object`, then `object_id + 1` as `u32` bits and
/// three unused words.
fn coverage_uniforms(draw: &GpuDraw) -> Vec<f32> {
    let mut words = draw.clip_from_object.to_cols_array().to_vec();
    words.extend([f32::from_bits(draw.object_id.wrapping_add(1)), 0.0, 0.0, 0.0]);
    words
}

/// The mesh's normals, or a zero normal per position when it has none.
fn normals_or_zeros(mesh: &GpuMesh) -> Cow<'_, [[f32; 3]]> {
    if mesh.normals.is_empty() {
        Cow::Owned(vec![[0.0; 3]; mesh.positions.len()])
    } else {
        Cow::Borrowed(&mesh.normals)
    }
}
