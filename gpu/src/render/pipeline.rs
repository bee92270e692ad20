//! Shader modules and render pipelines, built once and cached on the renderer: modules by WGSL
//! source, pipelines by [`PipelineKey`] (source, entry points, fixed-function state, pass).
//!
//! The colour pass runs the draw's own vertex and fragment stages. The coverage pass runs the
//! draw's vertex stage (or `vs_clip` of `coverage.wgsl`, positions only, for
//! [`CoverageSource::ClipFromObject`]) with `fs_id` writing into the `R32Uint` target, under the
//! same cull and depth state; it never blends.

use super::scopes::Scopes;
use super::state::{blend_state, depth_state, primitive_state};
use super::{COLOR_FORMAT, COVERAGE_FORMAT};
use crate::device::GpuRenderer;
use crate::{CoverageSource, GpuBlend, GpuCull, GpuDepthFunc, GpuDraw, GpuError, GpuFrame};

/// Which pass a pipeline belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum Pass {
    Color,
    Coverage(CoverageSource),
}

/// Everything a pipeline is built from; pipelines are cached under it.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) struct PipelineKey {
    wgsl: String,
    vs_entry: String,
    fs_entry: String,
    cull: GpuCull,
    depth_test: bool,
    depth_func: GpuDepthFunc,
    depth_write: bool,
    blend: Option<GpuBlend>,
    pass: Pass,
    samples: u32,
}

impl PipelineKey {
    /// The key of `draw` in `pass` at `samples` samples a pixel.
    fn new(draw: &GpuDraw, pass: Pass, samples: u32) -> PipelineKey {
        PipelineKey {
            wgsl: draw.wgsl.to_owned(),
            vs_entry: draw.vs_entry.to_owned(),
            fs_entry: draw.fs_entry.to_owned(),
            cull: draw.cull,
            depth_test: draw.depth_test,
            depth_func: draw.depth_func,
            depth_write: draw.depth_write,
            blend: draw.blend,
            pass,
            samples,
        }
    }
}

/// One draw's pipelines.
pub(super) struct DrawPipelines {
    /// The colour pass's.
    pub(super) color: wgpu::RenderPipeline,
    /// The coverage pass's, when the frame has one.
    pub(super) coverage: Option<wgpu::RenderPipeline>,
}

/// Positions at vertex buffer slot 0 (`@location(0)`), normals at slot 1 (`@location(1)`).
const VERTEX_BUFFERS: [Option<wgpu::VertexBufferLayout<'static>>; 2] = [
    Some(wgpu::VertexBufferLayout {
        array_stride: 12,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3],
    }),
    Some(wgpu::VertexBufferLayout {
        array_stride: 12,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![1 => Float32x3],
    }),
];

impl GpuRenderer {
    /// The colour pipeline of every draw of `frame`, in order, and its coverage pipeline when
    /// `coverage` is given; the first failure names its draw.
    pub(super) fn draw_pipelines(
        &self,
        frame: &GpuFrame,
        coverage: Option<CoverageSource>,
    ) -> Result<Vec<DrawPipelines>, GpuError> {
        let mut pipelines = Vec::with_capacity(frame.draws.len());
        for (i, draw) in frame.draws.iter().enumerate() {
            pipelines.push(DrawPipelines {
                color: self.pipeline(i, draw, Pass::Color, frame.samples)?,
                coverage: match coverage {
                    Some(source) => Some(self.pipeline(i, draw, Pass::Coverage(source), frame.samples)?),
                    None => None,
                },
            });
        }
        Ok(pipelines)
    }

    /// The cached (or newly built) pipeline for draw `index` in `pass`; its errors are
    /// [`GpuError::Shader`] of that draw.
    fn pipeline(
        &self,
        index: usize,
        draw: &GpuDraw,
        pass: Pass,
        samples: u32,
    ) -> Result<wgpu::RenderPipeline, GpuError> {
        let key = PipelineKey::new(draw, pass, samples);
        let poisoned = |_| GpuError::Validation("pipeline cache poisoned".into());
        if let Some(p) = self.pipelines.lock().map_err(poisoned)?.get(&key) {
            return Ok(p.clone());
        }
        let shader_error = |message| GpuError::Shader { draw: index, message };
        let module = self.module(draw.wgsl).map_err(|e| match e {
            GpuError::Validation(m) => shader_error(m),
            other => other,
        })?;
        let scopes = Scopes::push(&self.device);
        let pipeline = self.build_pipeline(&module, draw, pass, samples);
        if let Some(e) = scopes.pop() {
            return Err(shader_error(e));
        }
        self.pipelines.lock().map_err(poisoned)?.insert(key, pipeline.clone());
        Ok(pipeline)
    }

    /// The cached (or newly compiled) module of `wgsl`; a compile error is a
    /// [`GpuError::Validation`].
    fn module(&self, wgsl: &str) -> Result<wgpu::ShaderModule, GpuError> {
        let mut modules = self
            .modules
            .lock()
            .map_err(|_| GpuError::Validation("module cache poisoned".into()))?;
        if let Some(m) = modules.get(wgsl) {
            return Ok(m.clone());
        }
        let scopes = Scopes::push(&self.device);
        let m = self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("prism draw wgsl"),
            source: wgpu::ShaderSource::Wgsl(wgsl.into()),
        });
        if let Some(e) = scopes.pop() {
            return Err(GpuError::Validation(e));
        }
        modules.insert(wgsl.to_owned(), m.clone());
        Ok(m)
    }

    /// Creates the pipeline of `draw` in `pass` from the draw's `module`; errors land in the
    /// caller's scope.
    fn build_pipeline(
        &self,
        module: &wgpu::ShaderModule,
        draw: &GpuDraw,
        pass: Pass,
        samples: u32,
    ) -> wgpu::RenderPipeline {
        let target = Some(color_target(draw, pass));
        let with_primitives = matches!(pass, Pass::Coverage(_)) && self.shared.primitive_module.is_some();
        let targets = if with_primitives {
            vec![target.clone(), target]
        } else {
            vec![target]
        };
        self.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("prism draw"),
            layout: Some(self.layout(pass)),
            vertex: self.vertex_stage(module, draw, pass),
            primitive: primitive_state(draw.cull),
            depth_stencil: Some(depth_state(draw)),
            multisample: wgpu::MultisampleState {
                count: samples,
                mask: !0,
                alpha_to_coverage_enabled: false,
            },
            fragment: Some(self.fragment_stage(module, draw, pass, &targets)),
            multiview_mask: None,
            cache: None,
        })
    }

    /// Group 0 alone for the colour pass; groups 0 and 1 for the coverage pass.
    fn layout(&self, pass: Pass) -> &wgpu::PipelineLayout {
        match pass {
            Pass::Color => &self.shared.color_pipeline_layout,
            Pass::Coverage(_) => &self.shared.coverage_pipeline_layout,
        }
    }

    /// The draw's own vertex stage with both vertex buffers, or `vs_clip` with positions only.
    fn vertex_stage<'a>(
        &'a self,
        module: &'a wgpu::ShaderModule,
        draw: &GpuDraw<'a>,
        pass: Pass,
    ) -> wgpu::VertexState<'a> {
        let (module, entry, buffers): (_, _, &[_]) = match pass {
            Pass::Coverage(CoverageSource::ClipFromObject) => {
                (&self.shared.coverage_module, "vs_clip", &VERTEX_BUFFERS[..1])
            }
            _ => (module, draw.vs_entry, &VERTEX_BUFFERS[..]),
        };
        wgpu::VertexState {
            module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            buffers,
        }
    }

    /// The draw's own fragment stage for the colour pass, `fs_id` (or `fs_id_primitive`, with
    /// the triangle ids) for the coverage pass.
    fn fragment_stage<'a>(
        &'a self,
        module: &'a wgpu::ShaderModule,
        draw: &GpuDraw<'a>,
        pass: Pass,
        targets: &'a [Option<wgpu::ColorTargetState>],
    ) -> wgpu::FragmentState<'a> {
        let (module, entry) = match pass {
            Pass::Color => (module, draw.fs_entry),
            Pass::Coverage(_) => match &self.shared.primitive_module {
                Some(m) => (m, "fs_id_primitive"),
                None => (&self.shared.coverage_module, "fs_id"),
            },
        };
        wgpu::FragmentState {
            module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            targets,
        }
    }
}

/// The colour pass writes `Rgba8Unorm` with the draw's blending; the coverage pass writes
/// `R32Uint` and replaces.
fn color_target(draw: &GpuDraw, pass: Pass) -> wgpu::ColorTargetState {
    let (format, blend) = match pass {
        Pass::Color => (COLOR_FORMAT, draw.blend.map(blend_state)),
        Pass::Coverage(_) => (COVERAGE_FORMAT, None),
    };
    wgpu::ColorTargetState {
        format,
        blend,
        write_mask: wgpu::ColorWrites::ALL,
    }
}
