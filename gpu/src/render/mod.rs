//! One frame, in the order it runs:
//!
//! 1. [`validate`]: the frame's sizes, indices and faces, checked before wgpu sees them.
//! 2. [`pipeline`]: each draw's colour and coverage pipelines, from the cache or built, each in
//!    its own error scope so that a bad shader names its draw; [`state`] turns the draw's GL
//!    fixed-function state into wgpu's.
//! 3. [`environment`] and [`resources`]: the cube map and its sampler, then per draw the vertex
//!    and index buffers, the uniforms and the two bind groups.
//! 4. [`passes`]: the colour, coverage and depth targets, and the two passes over them.
//! 5. [`readback`]: both targets copied out, mapped and unpadded into a [`GpuImage`].
//!
//! Steps 3 to 5 run inside one set of error scopes ([`scopes`]); anything wgpu reports there,
//! or outside every scope, fails the frame with [`GpuError::Validation`].

mod environment;
mod passes;
mod pipeline;
mod readback;
mod resources;
mod scopes;
mod state;
mod validate;

pub(crate) use environment::upload_cube;
pub(crate) use pipeline::PipelineKey;
pub(crate) use scopes::error_text;

use super::device::GpuRenderer;
use super::{CoverageSource, GpuError, GpuFrame, GpuImage};
use passes::Targets;
use pipeline::DrawPipelines;
use readback::Readback;
use scopes::Scopes;

const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const COVERAGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

impl GpuRenderer {
    /// Renders `frame` with coverage from each draw's own vertex stage.
    pub fn render(&self, frame: &GpuFrame) -> Result<GpuImage, GpuError> {
        self.render_with(frame, CoverageSource::DrawShader)
    }

    /// Renders `frame`, taking the coverage pass's positions from `coverage`.
    pub fn render_with(&self, frame: &GpuFrame, coverage: CoverageSource) -> Result<GpuImage, GpuError> {
        validate::validate(frame, self.max_texture_size)?;
        let pipelines = self.draw_pipelines(frame, coverage)?;
        self.take_uncaptured()?;

        let scopes = Scopes::push(&self.device);
        let result = self.record_and_read(frame, &pipelines);
        let scoped = scopes.pop();
        self.take_uncaptured()?;
        if let Some(e) = scoped {
            return Err(GpuError::Validation(e));
        }
        result
    }

    /// Fails with anything wgpu reported outside an error scope since the last call.
    fn take_uncaptured(&self) -> Result<(), GpuError> {
        let mut v = self
            .uncaptured
            .lock()
            .map_err(|_| GpuError::Validation("error log poisoned".into()))?;
        if v.is_empty() {
            Ok(())
        } else {
            let all = v.join("; ");
            v.clear();
            Err(GpuError::Validation(all))
        }
    }

    /// Uploads, records both passes, submits and reads both images back.
    fn record_and_read(&self, frame: &GpuFrame, pipelines: &[DrawPipelines]) -> Result<GpuImage, GpuError> {
        let environment = self.environment(frame.environment.as_ref());
        let draws: Vec<_> = frame
            .draws
            .iter()
            .map(|d| self.draw_resources(d, &environment))
            .collect();
        let targets = Targets::new(&self.device, frame.width, frame.height);

        let mut encoder = self.device.create_command_encoder(&Default::default());
        passes::record(&mut encoder, &targets, frame.clear, &draws, pipelines);
        let readback = Readback::record(&self.device, &mut encoder, &targets);
        self.queue.submit([encoder.finish()]);

        let (rgba8, coverage) = readback.read(&self.device)?;
        Ok(GpuImage {
            width: frame.width,
            height: frame.height,
            rgba8,
            coverage,
            adapter: self.adapter_info.clone(),
        })
    }
}
