//! The frame's targets and its passes. Each pass clears depth to 1.0 and draws every draw in
//! order: the colour pass into `Rgba8Unorm` cleared to the frame's colour, then, when the frame
//! has one, the coverage pass into `R32Uint` cleared to 0 (no draw) with group 1 bound as well,
//! and into a second `R32Uint` target of triangle ids where the adapter has primitive indices.
//! A multisampled frame draws colour into a multisampled target resolved into the one read
//! back, and keeps its coverage targets multisampled (read back per sample by `readback`).

use super::pipeline::DrawPipelines;
use super::resources::DrawResources;
use super::{COLOR_FORMAT, COVERAGE_FORMAT, DEPTH_FORMAT};

/// The render targets of one frame, all `width × height`, with their views.
pub(super) struct Targets {
    pub(super) width: u32,
    pub(super) height: u32,
    /// Samples per pixel.
    pub(super) samples: u32,
    /// Colour, `Rgba8Unorm`, one sample: what is read back.
    pub(super) color: wgpu::Texture,
    color_view: wgpu::TextureView,
    /// Multisampled: the colour drawn, resolved into `color` at the end of the pass.
    multisampled_color: Option<(wgpu::Texture, wgpu::TextureView)>,
    /// Coverage ids, `R32Uint`, with its view; `None` for a colour-only frame.
    pub(super) coverage: Option<(wgpu::Texture, wgpu::TextureView)>,
    /// The triangle ids (`primitive_index`), `R32Uint`, where the coverage pass writes them.
    pub(super) primitives: Option<(wgpu::Texture, wgpu::TextureView)>,
    /// Depth, `Depth32Float`, shared by both passes (each clears it).
    _depth: wgpu::Texture,
    depth_view: wgpu::TextureView,
}

impl Targets {
    /// Creates the colour and depth targets, the coverage target when `with_coverage`, and
    /// the triangle-id target too when `with_primitives`, at `samples` samples a pixel.
    pub(super) fn new(
        device: &wgpu::Device,
        (width, height, samples): (u32, u32, u32),
        with_coverage: bool,
        with_primitives: bool,
    ) -> Targets {
        // A multisampled target is read by the resolve or the per-sample compute pass, not
        // copied.
        let read = match samples {
            1 => wgpu::TextureUsages::COPY_SRC,
            _ => wgpu::TextureUsages::TEXTURE_BINDING,
        };
        let target = |label, format, n| target(device, label, format, (width, height, n), read);
        let color = target("prism colour", COLOR_FORMAT, 1);
        let with_view = |texture: wgpu::Texture| {
            let view = texture.create_view(&Default::default());
            (texture, view)
        };
        let multisampled_color =
            (samples > 1).then(|| with_view(target("prism multisampled colour", COLOR_FORMAT, samples)));
        let coverage = with_coverage.then(|| with_view(target("prism coverage", COVERAGE_FORMAT, samples)));
        let primitives =
            (with_coverage && with_primitives).then(|| with_view(target("prism primitives", COVERAGE_FORMAT, samples)));
        let depth = target("prism depth", DEPTH_FORMAT, samples);
        Targets {
            width,
            height,
            samples,
            color_view: color.create_view(&Default::default()),
            color,
            multisampled_color,
            coverage,
            primitives,
            depth_view: depth.create_view(&Default::default()),
            _depth: depth,
        }
    }
}

/// A 2D render target of `samples` samples a pixel that can also be read as `read` says
/// (copied, or bound; a single-sampled one is always copyable).
fn target(
    device: &wgpu::Device,
    label: &str,
    format: wgpu::TextureFormat,
    (width, height, samples): (u32, u32, u32),
    read: wgpu::TextureUsages,
) -> wgpu::Texture {
    let read = if samples == 1 {
        wgpu::TextureUsages::COPY_SRC
    } else {
        read
    };
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: samples,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | read,
        view_formats: &[],
    })
}

/// Records the colour pass, then the coverage pass if the targets have one; `draws[i]`
/// (skipped when `None`) is drawn with `pipelines[i]`.
pub(super) fn record(
    encoder: &mut wgpu::CommandEncoder,
    targets: &Targets,
    clear: [f32; 4],
    draws: &[Option<DrawResources>],
    pipelines: &[DrawPipelines],
) {
    let [r, g, b, a] = clear.map(f64::from);
    let clear = wgpu::Color { r, g, b, a };
    // Multisampled, the colour is drawn into its own target and resolved into the one read.
    let color = match &targets.multisampled_color {
        Some((_, view)) => (view, Some(&targets.color_view)),
        None => (&targets.color_view, None),
    };
    let mut pass = begin(encoder, "prism colour pass", &[color], clear, &targets.depth_view);
    for (res, pipelines) in draws.iter().zip(pipelines) {
        if let Some(res) = res {
            draw(&mut pass, &pipelines.color, &[&res.scene], res);
        }
    }
    drop(pass);

    let Some((_, view)) = &targets.coverage else { return };
    // R32Uint clears to 0: no draw.
    let views: Vec<_> = std::iter::once(view)
        .chain(targets.primitives.as_ref().map(|(_, v)| v))
        .map(|v| (v, None))
        .collect();
    let mut pass = begin(
        encoder,
        "prism coverage pass",
        &views,
        wgpu::Color::TRANSPARENT,
        &targets.depth_view,
    );
    for (res, pipelines) in draws.iter().zip(pipelines) {
        if let (Some(res), Some(pipeline)) = (res, &pipelines.coverage)
            && let Some(group) = &res.coverage
        {
            draw(&mut pass, pipeline, &[&res.scene, group], res);
        }
    }
}

/// Begins a pass named `label` on `views` (each with the target it resolves into, if any),
/// clearing them to `clear` and `depth` to 1.0.
fn begin<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    views: &[(&wgpu::TextureView, Option<&wgpu::TextureView>)],
    clear: wgpu::Color,
    depth: &wgpu::TextureView,
) -> wgpu::RenderPass<'e> {
    let attachments: Vec<_> = views
        .iter()
        .map(|&(view, resolve_target)| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: wgpu::StoreOp::Store,
                },
            })
        })
        .collect();
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &attachments,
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

/// One indexed draw: `pipeline`, `groups` bound as groups 0, 1, …, the draw's buffers.
fn draw(
    pass: &mut wgpu::RenderPass,
    pipeline: &wgpu::RenderPipeline,
    groups: &[&wgpu::BindGroup],
    res: &DrawResources,
) {
    pass.set_pipeline(pipeline);
    for (index, group) in groups.iter().enumerate() {
        pass.set_bind_group(index as u32, *group, &[]);
    }
    pass.set_vertex_buffer(0, res.positions.slice(..));
    pass.set_vertex_buffer(1, res.normals.slice(..));
    pass.set_index_buffer(res.indices.slice(..), wgpu::IndexFormat::Uint32);
    pass.draw_indexed(0..res.index_count, 0, 0..1);
}
