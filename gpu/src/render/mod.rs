//! One frame, prepared once and drawn any number of times:
//!
//! 1. [`validate`]: the frame's sizes, indices and faces, checked before wgpu sees them.
//! 2. [`pipeline`]: each draw's colour pipeline (and coverage pipeline when asked for), from the
//!    cache or built, each in its own error scope so that a bad shader names its draw;
//!    [`state`] turns the draw's GL fixed-function state into wgpu's.
//! 3. [`environment`] and [`resources`]: the cube map and its sampler, then per draw the vertex
//!    and index buffers, the uniforms and the bind groups; [`passes`]' targets and
//!    [`readback`]'s buffers. Steps 1 to 3 are [`GpuRenderer::prepare`]: a
//!    [`PreparedGpuFrame`] ([`prepared`]) keeps all of it.
//! 4. [`passes`]: the colour pass (and the coverage pass) over the targets.
//! 5. [`readback`]: the targets copied out, mapped and unpadded into a [`GpuImage`].
//!    Steps 4 and 5 are [`GpuRenderer::render_prepared`], once per image.
//!
//! [`GpuRenderer::render`] is the two together, with the coverage pass. Step 3 and steps 4–5
//! each run inside one set of error scopes ([`scopes`]); anything wgpu reports there, or outside
//! every scope, fails the call with [`GpuError::Validation`].

mod environment;
mod passes;
mod pipeline;
mod prepared;
mod readback;
mod resources;
mod scopes;
mod state;
mod validate;
mod vertices;

pub(crate) use environment::upload_cube;
pub(crate) use pipeline::PipelineKey;
pub use prepared::PreparedGpuFrame;
pub(crate) use scopes::error_text;
pub use vertices::AdapterVertices;

use super::device::GpuRenderer;
use super::{CoverageSource, GpuError, GpuFrame, GpuImage};
use scopes::Scopes;

pub(crate) const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
pub(crate) const COVERAGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

impl GpuRenderer {
    /// Renders `frame` once, with coverage from each draw's own vertex stage.
    pub fn render(&self, frame: &GpuFrame) -> Result<GpuImage, GpuError> {
        self.render_with(frame, CoverageSource::DrawShader)
    }

    /// Renders `frame` once, taking the coverage pass's positions from `coverage`: prepares it
    /// with the coverage pass and draws it.
    pub fn render_with(&self, frame: &GpuFrame, coverage: CoverageSource) -> Result<GpuImage, GpuError> {
        let mut prepared = self.prepare_with(frame, Some(coverage))?;
        self.render_prepared(&mut prepared)
    }

    /// Runs `work` inside one set of error scopes: what wgpu reports there (or outside every
    /// scope) fails it, before `work`'s own error.
    fn scoped<T>(&self, work: impl FnOnce() -> Result<T, GpuError>) -> Result<T, GpuError> {
        let scopes = Scopes::push(&self.device);
        let result = work();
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
}
