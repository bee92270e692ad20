//! The vertex stage alone: every draw's vertex outputs, without drawing, to compare them with
//! a driver's (`prism compare --vertices`).

use std::cell::Cell;
use std::fmt;

use glam::Vec4;
use prism::draw::{Draw, Program};
use prism::pipeline::{DrawReport, Pipeline};
use prism::state::ClipDepth;
use prism::vertex::ShadedVertex;
use prism::{DrawError, Framebuffer, State, Varyings};

use super::frame::{DrawCall, RenderOptions, Rendered, render_frame, render_through};
use super::{PreparedScene, RenderError};

/// One draw's vertex outputs: per vertex `gl_Position` (`x, y, z, w`) then its varyings'
/// components in [`Varyings::write_components`]'s order.
pub type VertexOutputs = Vec<Vec<f32>>;

/// A [`DrawCall`] that runs each draw's vertex stage on every vertex and draws nothing.
struct Capture;

impl DrawCall for Capture {
    type Out = VertexOutputs;
    fn issue<A: Sync, P: Program<A>>(
        &self,
        _: &mut Framebuffer,
        _: &State,
        draw: &Draw<'_, A, P>,
    ) -> Result<VertexOutputs, DrawError>
    where
        P::Varyings: fmt::Debug,
    {
        let n = P::Varyings::COMPONENTS;
        Ok(draw
            .vertices
            .iter()
            .map(|a| {
                let (position, varyings) = draw.program.vertex(a);
                let mut out = position.to_array().to_vec();
                out.resize(4 + n, 0.0);
                varyings.write_components(&mut out[4..]);
                out
            })
            .collect())
    }
}

/// Every draw's vertex outputs, in the frame's draw order, with the draw's name.
pub fn vertex_outputs(p: &PreparedScene) -> Result<Vec<(String, VertexOutputs)>, RenderError> {
    let env = p.sampler();
    let (_, draws) = render_frame(&Capture, p, &RenderOptions::default(), &env)?;
    Ok(draws)
}

/// [`render_with`](super::render_with), each draw's vertex stage replaced by `outputs` (one
/// [`VertexOutputs`] a draw, in draw order, as [`vertex_outputs`] gives them, their clip `z`
/// in Vulkan's and wgpu's `0 ≤ z ≤ w`): the later stages alone, fed by another vertex stage
/// (a driver's, `prism compare --peer-vertices`). A draw whose outputs do not fit its vertices
/// and varyings is an error.
pub fn render_with_vertices(
    pipeline: &Pipeline,
    p: &PreparedScene,
    options: &RenderOptions,
    outputs: &[VertexOutputs],
) -> Result<Rendered, RenderError> {
    let calls = Injected {
        pipeline,
        outputs,
        next: Cell::new(0),
    };
    render_through(&calls, pipeline, p, options, None)
}

/// The [`DrawCall`] of [`render_with_vertices`]: the `k`-th draw from `outputs[k]`.
struct Injected<'a> {
    pipeline: &'a Pipeline,
    outputs: &'a [VertexOutputs],
    next: Cell<usize>,
}

impl DrawCall for Injected<'_> {
    type Out = DrawReport;
    fn issue<A: Sync, P: Program<A>>(
        &self,
        fb: &mut Framebuffer,
        state: &State,
        draw: &Draw<'_, A, P>,
    ) -> Result<DrawReport, DrawError>
    where
        P::Varyings: fmt::Debug,
    {
        let k = self.next.get();
        self.next.set(k + 1);
        let width = 4 + P::Varyings::COMPONENTS;
        let outputs = self
            .outputs
            .get(k)
            .filter(|o| o.len() == draw.vertices.len() && o.iter().all(|v| v.len() == width))
            .ok_or_else(|| {
                DrawError::State(format!(
                    "draw {k}: the vertex outputs given are not {} vertices of {width} components",
                    draw.vertices.len()
                ))
            })?;
        let shaded: Vec<ShadedVertex<P::Varyings>> = outputs
            .iter()
            .map(|v| ShadedVertex {
                clip: Vec4::from_slice(&v[..4]),
                varyings: P::Varyings::from_components(&v[4..]),
            })
            .collect();
        let state = State {
            clip_depth: ClipDepth::ZeroToOne,
            ..*state
        };
        // The draw's own program (its fragment stage), so that no other program type
        // compiles the pipeline once more.
        self.pipeline.draw_from_vertices(fb, &state, draw, &shaded)
    }
}
