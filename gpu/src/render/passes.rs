//! The frame's targets and its two passes. Both passes clear depth to 1.0 and draw every draw
//! in order: the colour pass into `Rgba8Unorm` cleared to the frame's colour, the coverage
//! pass into `R32Uint` cleared to 0 (no draw) with group 1 bound as well.

use super::pipeline::DrawPipelines;
use super::resources::DrawResources;
use super::{COLOR_FORMAT, COVERAGE_FORMAT, DEPTH_FORMAT};

/// The render targets of one frame, all `width × height`.
pub(super) struct Targets {
    pub(super) width: u32,
    pub(super) height: u32,
    /// Colour, `Rgba8Unorm`.
    pub(super) color: wgpu::Texture,
    /// Coverage ids, `R32Uint`.
    pub(super) coverage: wgpu::Texture,
    /// Depth, `Depth32Float`, shared by both passes (each clears it).
    _depth: wgpu::Texture,
    depth_view: wgpu::TextureView,
}

impl Targets {
    /// Creates the colour, coverage and depth targets.
    pub(super) fn new(device: &wgpu::Device, width: u32, height: u32) -> Targets {
        let target = |label, format| target(device, label, format, width, height);
        let color = target("prism colour", COLOR_FORMAT);
        let coverage = target("prism coverage", COVERAGE_FORMAT);
        let depth = target("prism depth", DEPTH_FORMAT);
        let depth_view = depth.create_view(&Default::default());
        Targets {
            width,
            height,
            color,
            coverage,
            _depth: depth,
            depth_view,
        }
    }
}

/// A 2D render target that can also be copied from.
fn target(device: &wgpu::Device, label: &str, format: wgpu::TextureFormat, width: u32, height: u32) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

/// The two passes, in the order they run.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Which {
    Color,
    Coverage,
}

/// Records the colour pass, then the coverage pass; `draws[i]` (skipped when `None`) is drawn
/// with `pipelines[i]`.
pub(super) fn record(
    encoder: &mut wgpu::CommandEncoder,
    targets: &Targets,
    clear: [f32; 4],
    draws: &[Option<DrawResources>],
    pipelines: &[DrawPipelines],
) {
    let [r, g, b, a] = clear.map(f64::from);
    let passes = [
        (Which::Color, &targets.color, wgpu::Color { r, g, b, a }),
        (Which::Coverage, &targets.coverage, wgpu::Color::TRANSPARENT), // R32Uint clears to 0: no draw
    ];
    for (which, texture, clear) in passes {
        let view = texture.create_view(&Default::default());
        let mut pass = begin(encoder, which, &view, clear, &targets.depth_view);
        for (res, pipelines) in draws.iter().zip(pipelines) {
            let Some(res) = res else { continue };
            draw(&mut pass, which, res, pipelines);
        }
    }
}

/// Begins pass `which` on `view`, clearing it to `clear` and `depth` to 1.0.
fn begin<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    which: Which,
    view: &wgpu::TextureView,
    clear: wgpu::Color,
    depth: &wgpu::TextureView,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(match which {
            Which::Color => "prism colour pass",
            Which::Coverage => "prism coverage pass",
        }),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(clear),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: depth,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// One indexed draw in pass `which`: its pipeline, bind groups and buffers.
fn draw(pass: &mut wgpu::RenderPass, which: Which, res: &DrawResources, pipelines: &DrawPipelines) {
    pass.set_pipeline(match which {
        Which::Color => &pipelines.color,
        Which::Coverage => &pipelines.coverage,
    });
    pass.set_bind_group(0, &res.scene, &[]);
    if which == Which::Coverage {
        pass.set_bind_group(1, &res.coverage, &[]);
    }
    pass.set_vertex_buffer(0, res.positions.slice(..));
    pass.set_vertex_buffer(1, res.normals.slice(..));
    pass.set_index_buffer(res.indices.slice(..), wgpu::IndexFormat::Uint32);
    pass.draw_indexed(0..res.index_count, 0, 0..1);
}
