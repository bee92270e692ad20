//! A frame whose wgpu objects are made once: pipelines, the cube texture and its sampler, each
//! draw's vertex, index and uniform buffers and bind groups, the targets and the readback
//! buffers. Each [`GpuRenderer::render_prepared`] then only records the passes and the copies,
//! submits, waits and reads the image back: what an application that draws the same scene
//! every frame pays per frame.

use super::passes::{self, Targets};
use super::pipeline::DrawPipelines;
use super::readback::Readback;
use super::resources::DrawResources;
use super::validate;
use crate::device::GpuRenderer;
use crate::{CoverageSource, GpuError, GpuFrame, GpuImage};

/// A [`GpuFrame`] uploaded to one renderer's device, ready to be drawn any number of times with
/// [`GpuRenderer::render_prepared`]. It owns its data: the frame it was made from may go.
pub struct PreparedGpuFrame {
    /// The serial of the renderer that prepared it, the only one that may draw it.
    renderer: u64,
    width: u32,
    height: u32,
    clear: [f32; 4],
    /// Per draw, `None` for a draw with no triangles.
    draws: Vec<Option<DrawResources>>,
    pipelines: Vec<DrawPipelines>,
    targets: Targets,
    readback: Readback,
}

impl PreparedGpuFrame {
    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Whether [`GpuRenderer::render_prepared`] draws the coverage pass too.
    pub fn has_coverage(&self) -> bool {
        self.targets.coverage.is_some()
    }
}

impl GpuRenderer {
    /// Prepares `frame` for the colour pass only: [`GpuRenderer::render_prepared`] then gives
    /// the colour image with an empty [`GpuImage::coverage`].
    pub fn prepare(&self, frame: &GpuFrame) -> Result<PreparedGpuFrame, GpuError> {
        self.prepare_with(frame, None)
    }

    /// Prepares `frame`, with the coverage pass taking its positions from `coverage` (or without
    /// a coverage pass for `None`): checks it, builds its pipelines, uploads its cube map, its
    /// meshes and uniforms, and creates its targets and readback buffers.
    pub fn prepare_with(
        &self,
        frame: &GpuFrame,
        coverage: Option<CoverageSource>,
    ) -> Result<PreparedGpuFrame, GpuError> {
        validate::validate(frame, self)?;
        let pipelines = self.draw_pipelines(frame, coverage)?;
        self.take_uncaptured()?;
        self.scoped(|| {
            let environment = self.environment(frame.environment.as_ref());
            let with_coverage = coverage.is_some();
            let draws = frame
                .draws
                .iter()
                .map(|d| self.draw_resources(d, &environment, with_coverage))
                .collect();
            let with_primitives = self.shared.primitive_module.is_some();
            let targets = Targets::new(
                &self.device,
                (frame.width, frame.height, frame.samples),
                with_coverage,
                with_primitives,
            );
            let readback = Readback::new(self, &targets);
            Ok(PreparedGpuFrame {
                renderer: self.serial,
                width: frame.width,
                height: frame.height,
                clear: frame.clear,
                draws,
                pipelines,
                targets,
                readback,
            })
        })
    }

    /// Draws a prepared frame: records its passes and the copies out, submits, waits for the
    /// device and reads the image back (colour, and coverage when it was prepared with it).
    pub fn render_prepared(&self, frame: &mut PreparedGpuFrame) -> Result<GpuImage, GpuError> {
        if frame.renderer != self.serial {
            return Err(GpuError::InvalidFrame(
                "the frame was prepared by another GpuRenderer".into(),
            ));
        }
        self.scoped(|| {
            let mut encoder = self.device.create_command_encoder(&Default::default());
            passes::record(
                &mut encoder,
                &frame.targets,
                frame.clear,
                &frame.draws,
                &frame.pipelines,
            );
            frame.readback.record(&mut encoder, &frame.targets);
            self.queue.submit([encoder.finish()]);
            let read = frame.readback.read(&self.device)?;
            Ok(GpuImage {
                width: frame.width,
                height: frame.height,
                rgba8: read.rgba8,
                coverage: read.coverage,
                primitives: read.primitives,
                sample_coverage: read.sample_coverage,
                adapter: self.adapter_info.clone(),
            })
        })
    }
}
