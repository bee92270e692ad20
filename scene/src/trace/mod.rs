//! Following one pixel through a scene's frame: every fragment that reached it, stage by stage.
//!
//! The frame is drawn again with every draw traced at the pixel ([`Pipeline::draw_traced`], the
//! reference path: one fragment at a time), and the environment sampled through a recording
//! sampler that logs the lookups of the traced fragments only (a thread-local flag armed around
//! the fragment closure at that pixel). Each [`TracedFragment`] names the draw and the API
//! triangle, the barycentrics, the vertex and interpolated varyings, the depths and the test,
//! each cube-map lookup with its face, texels and weights, and the colour before and after the
//! framebuffer. `prism trace` prints them; `prism compare` explains its worst pixels with them.

mod display;

use std::cell::Cell;
use std::fmt;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use glam::{Vec3, Vec4};
use prism_shaders::SamplerCube;
use prism_shaders::lanes::{Vec3x8, WIDE, Wide, join4};
use serde::Serialize;

use prism::draw::{Draw, Program};
use prism::fragment::FragmentIn;
use prism::framebuffer::{Framebuffer, pack_unorm8};
use prism::pipeline::{DrawError, DrawReport, Pipeline};
use prism::state::State;
use prism::texture::{
    CubeMap, CubeSampler, FilterModel, MipLevels, MipSampler, TexelLocation, unorm8_times_reciprocal,
};
use prism::trace::{DepthOutcome, FragmentRecord, SampleMasks};

use crate::render::{DrawCall, PreparedScene, RenderError, RenderOptions, pipeline, render_frame};

/// One cube-map lookup a traced fragment made.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Lookup {
    /// The direction looked up (as the shader passed it).
    pub direction: [f32; 3],
    /// The channel read (`texture_channel`), or `None` for all four.
    pub channel: Option<usize>,
    /// Where the direction lands (mipmapped: on the first level blended), `None` for a zero
    /// or non-finite direction.
    pub texel: Option<TexelHit>,
    /// Mipmapped: the quad's level of detail and the levels it blends.
    pub mip: Option<MipHit>,
    /// The filtered value returned (a one-channel lookup repeats its value four times).
    pub value: [f32; 4],
}

/// The level of detail of a mipmapped lookup's quad and what it blends.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MipHit {
    /// `λ = log2 ρ` of the quad (GL 4.6 §8.14.1).
    pub lambda: f32,
    /// The two levels blended (the same one twice when only one is read).
    pub levels: [usize; 2],
    /// The second level's weight.
    pub weight: f32,
}

/// Where a lookup lands on the cube map, and the texels it filters.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TexelHit {
    /// The face chosen (`px` … `nz`).
    pub face: &'static str,
    /// Face coordinates `s, t` in [0, 1].
    pub st: [f32; 2],
    /// The upper-left texel `i0, j0` of the bilinear 2×2 footprint.
    pub i0_j0: [i32; 2],
    /// The bilinear weights `α, β` of column `i0 + 1` and row `j0 + 1` (in 256ths under the
    /// `fixed8` model).
    pub weights: [f32; 2],
    /// The texel nearest filtering reads.
    pub nearest: [u32; 2],
    /// The four texels of the footprint: `(i0, j0)`, `(i0+1, j0)`, `(i0, j0+1)`, `(i0+1, j0+1)`;
    /// `None` for one past the face's edge (seamless filtering reads it from the neighbour).
    /// Each as the filter model converts its bytes: `b / 255`, or `b · (1/255)`.
    pub texels: [Option<[f32; 4]>; 4],
}

impl TexelHit {
    /// The hit at `loc` on `map`, its texels converted as `model` does.
    fn new(map: &CubeMap, loc: &TexelLocation, model: FilterModel) -> TexelHit {
        let at = |di: i32, dj: i32| {
            let (i, j) = (loc.i0 + di, loc.j0 + dj);
            if i < 0 || j < 0 {
                return None;
            }
            let (i, j) = (i as u32, j as u32);
            match model {
                FilterModel::Exact => map.texel(loc.face, i, j).map(|v| v.to_array()),
                _ => map.texel_rgba8(loc.face, i, j).map(|b| b.map(unorm8_times_reciprocal)),
            }
        };
        TexelHit {
            face: loc.face.name(),
            st: [loc.s, loc.t],
            i0_j0: [loc.i0, loc.j0],
            weights: [loc.alpha, loc.beta],
            nearest: [loc.i, loc.j],
            texels: [at(0, 0), at(1, 0), at(0, 1), at(1, 1)],
        }
    }
}

/// One fragment at the traced pixel, stage by stage.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TracedFragment {
    /// The draw (object name, or `sky`).
    pub draw: String,
    /// The API triangle.
    pub primitive: u32,
    /// `gl_FrontFacing`.
    pub front_facing: bool,
    /// Window-space barycentrics.
    pub window_barycentrics: [f32; 3],
    /// Perspective-corrected barycentrics.
    pub perspective_barycentrics: [f32; 3],
    /// The vertex shader's varyings at the triangle's three vertices, as Rust prints them.
    pub vertex_varyings: [String; 3],
    /// The interpolated varyings, as Rust prints them.
    pub varyings: String,
    /// Window depth (or the shader's).
    pub depth: f32,
    /// The stored depth before the test.
    pub stored_depth: f32,
    /// `passed`, `failed` or `disabled`.
    pub depth_test: &'static str,
    /// The cube-map lookups the fragment closure made, in order.
    pub lookups: Vec<Lookup>,
    /// The fragment closure's colour (float), `None` if discarded or not run.
    pub shader_output: Option<[f32; 4]>,
    /// The shader's colour as 8-bit unorm (GL's conversion), before blending.
    pub shader_output_unorm8: Option<[u8; 4]>,
    /// The colour stored (after blending and the framebuffer's conversion), if written.
    pub written: Option<[f32; 4]>,
    /// The stored colour as 8-bit unorm, as the PNG holds it.
    pub written_unorm8: Option<[u8; 4]>,
    /// Multisampled, the pixel's samples this fragment covered, passed the depth test at and
    /// wrote; `None` single-sampled.
    pub samples: Option<TracedSamples>,
}

/// A multisampled fragment's samples, by index in the sample-position order.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct TracedSamples {
    /// Samples a pixel.
    pub count: u32,
    /// The samples the triangle covers.
    pub covered: Vec<u32>,
    /// Of those, the ones the depth test did not fail (all with the test off).
    pub depth_passed: Vec<u32>,
    /// Of those, the ones written.
    pub written: Vec<u32>,
}

impl TracedSamples {
    fn new(m: SampleMasks) -> TracedSamples {
        let bits = |mask: u32| (0..m.count).filter(|s| mask & (1 << s) != 0).collect();
        TracedSamples {
            count: m.count,
            covered: bits(m.covered),
            depth_passed: bits(m.passed),
            written: bits(m.written),
        }
    }
}

impl TracedFragment {
    /// The record of one fragment of draw `draw`, without its lookups.
    fn new<V: fmt::Debug>(draw: &str, r: FragmentRecord<V>) -> TracedFragment {
        TracedFragment {
            draw: draw.to_string(),
            primitive: r.primitive,
            front_facing: r.front_facing,
            window_barycentrics: r.barycentrics.window,
            perspective_barycentrics: r.barycentrics.perspective,
            vertex_varyings: r.vertex_varyings.map(|v| format!("{v:?}")),
            varyings: format!("{:?}", r.varyings),
            depth: r.depth,
            stored_depth: r.stored_depth,
            depth_test: match r.depth_test {
                DepthOutcome::Disabled => "disabled",
                DepthOutcome::Passed => "passed",
                DepthOutcome::Failed => "failed",
            },
            lookups: Vec::new(),
            shader_output: r.shader_output.map(|c| c.to_array()),
            shader_output_unorm8: r.shader_output.map(pack_unorm8),
            written: r.written.map(|c| c.to_array()),
            written_unorm8: r.written.map(pack_unorm8),
            samples: r.samples.map(TracedSamples::new),
        }
    }
}

thread_local! {
    /// Set while the fragment stage runs for the traced pixel, on this thread: `Some(lane)`,
    /// the pixel's lane in the four-lane lookups of a quad (0 for a single fragment).
    static ARMED: Cell<Option<usize>> = const { Cell::new(None) };
}

/// A sampler that logs the lookups of the traced fragment while [`ARMED`] is set. A single
/// fragment's draws run on the reference path, which calls `texture` and `texture_channel`;
/// a program shaded by quads (`QUADS`, the mipmapped environment) calls the four-lane forms
/// with its quad, and the traced lane's lookups are logged with their level of detail.
struct Recording<'a, const QUADS: bool> {
    inner: CubeSampler<'a>,
    /// The mipmap levels, for `QUADS`.
    levels: Option<&'a MipLevels>,
    log: Mutex<Vec<(usize, Lookup)>>,
    /// Sequence number of the traced fragment being shaded (one per armed closure call).
    fragment: AtomicUsize,
}

impl<const QUADS: bool> Recording<'_, QUADS> {
    fn record(&self, dir: Vec3, channel: Option<usize>, value: Vec4, mip: Option<MipHit>) {
        if ARMED.with(Cell::get).is_none() {
            return;
        }
        // A mipmapped lookup's texels are those of the first level it blends, read as the
        // mipmapped sampler reads that level.
        let sampler = match (mip, self.levels) {
            (Some(m), Some(levels)) => MipSampler::new(self.inner, levels).level_sampler(m.levels[0]),
            _ => self.inner,
        };
        let map = sampler.map;
        let lookup = Lookup {
            direction: dir.to_array(),
            channel,
            texel: sampler.locate(dir).map(|l| TexelHit::new(map, &l, self.inner.model)),
            mip,
            value: value.to_array(),
        };
        let n = self.fragment.load(Ordering::Relaxed);
        self.log.lock().unwrap_or_else(|e| e.into_inner()).push((n, lookup));
    }

    /// A quad's lookups through the mipmapped sampler's scalar reference, the traced lane's
    /// logged.
    fn quad(&self, dirs: [&Vec3; 4], channel: Option<usize>) -> [Vec4; 4] {
        let Some(levels) = self.levels else {
            return dirs.map(|d| self.inner.texture(*d));
        };
        let mip = MipSampler::new(self.inner, levels);
        let values = mip.texture_quad(dirs);
        if let Some(lane) = ARMED.with(Cell::get) {
            let (d1, d2, weight) = mip.quad_levels(dirs);
            let hit = MipHit {
                lambda: mip.quad_lambda(dirs),
                levels: [d1, d2],
                weight,
            };
            let value = match channel {
                Some(c) => Vec4::splat(values[lane][c & 3]),
                None => values[lane],
            };
            self.record(*dirs[lane], channel, value, Some(hit));
        }
        values
    }
}

impl<const QUADS: bool> crate::render::Environment for Recording<'_, QUADS> {
    const QUADS: bool = QUADS;
    // Its single lookups are logged too.
    type Single = Self;
    fn single(&self) -> &Self {
        self
    }
}

impl<const QUADS: bool> SamplerCube for Recording<'_, QUADS> {
    fn texture(&self, dir: Vec3) -> Vec4 {
        let v = self.inner.texture(dir);
        self.record(dir, None, v, None);
        v
    }
    fn texture_channel(&self, dir: Vec3, channel: usize) -> f32 {
        let v = self.inner.texture_channel(dir, channel);
        self.record(dir, Some(channel), Vec4::splat(v), None);
        v
    }
    fn texture4(&self, dirs: [&Vec3; 4]) -> [Vec4; 4] {
        if QUADS {
            return self.quad(dirs, None);
        }
        dirs.map(|d| self.texture(*d))
    }
    fn texture_channel4(&self, dirs: [&Vec3; 4], channel: usize) -> [f32; 4] {
        if QUADS {
            if channel > 3 {
                return [0.0; 4];
            }
            return self.quad(dirs, Some(channel)).map(|v| v[channel]);
        }
        dirs.map(|d| self.texture_channel(*d, channel))
    }
    // Two quads, lanes 0–3 and 4–7, as the environment's eight-lane lookups are.
    fn texture8(&self, dirs: &Vec3x8) -> [Vec4; WIDE] {
        let [a, b] = [0, 4].map(|h| self.texture4(dirs.four(h).each_ref()));
        join4(a, b)
    }
    fn texture_channel8(&self, dirs: &Vec3x8, channel: usize) -> Wide {
        let [a, b] = [0, 4].map(|h| self.texture_channel4(dirs.four(h).each_ref(), channel));
        join4(a, b)
    }
}

/// A quad's fragment stage as a trait object (one traced draw compiled per varyings type).
type QuadStage<'a, V, O> = dyn Fn(&[FragmentIn; 4], [&V; 4]) -> [O; 4] + Sync + 'a;

/// Draws with a trace at one pixel, arming the recording sampler around its fragments.
struct Tracer<'a, 'b, const QUADS: bool> {
    pipeline: &'a Pipeline,
    pixel: (u32, u32),
    sampler: &'a Recording<'b, QUADS>,
}

impl<const QUADS: bool> DrawCall for Tracer<'_, '_, QUADS> {
    /// Each fragment, with the sequence number its lookups carry (`None`: the closure did not run).
    type Out = Vec<(TracedFragment, Option<usize>)>;

    fn issue<A: Sync, P: Program<A>>(
        &self,
        fb: &mut Framebuffer,
        state: &State,
        draw: &Draw<'_, A, P>,
    ) -> Result<Self::Out, DrawError>
    where
        P::Varyings: fmt::Debug,
    {
        let (px, py) = (self.pixel.0 as f32 + 0.5, self.pixel.1 as f32 + 0.5);
        let first = self.sampler.fragment.load(Ordering::Relaxed);
        let here = |input: &FragmentIn| !input.helper && input.frag_coord.x == px && input.frag_coord.y == py;
        // The recording sampler armed while the traced pixel (`Some(its lane)`) is shaded.
        let arm = |lane: Option<usize>| ARMED.with(|a| a.set(lane));
        let disarm = |lane: Option<usize>| {
            if lane.is_some() {
                ARMED.with(|a| a.set(None));
                self.sampler.fragment.fetch_add(1, Ordering::Relaxed);
            }
        };
        let vertex = |a: &A| draw.program.vertex(a);
        let (_, trace): (DrawReport, _) = if P::QUADS {
            // A program shaded by quads: the traced pixel's lane armed, never a helper's.
            let quad = |inputs: &[FragmentIn; 4], v: [&P::Varyings; 4]| {
                let lane = (0..4).find(|&l| here(&inputs[l]));
                arm(lane);
                let out = draw.program.fragment4(inputs, v);
                disarm(lane);
                out
            };
            let quad: &QuadStage<'_, P::Varyings, P::Output> = &quad;
            let vertex: &(dyn Fn(&A) -> (Vec4, P::Varyings) + Sync) = &vertex;
            let draw = Draw::with_quads(draw.vertices, draw.indices, vertex, quad);
            self.pipeline.draw_traced(fb, state, &draw, self.pixel)?
        } else {
            let one = |input: &FragmentIn, v: &P::Varyings| {
                let lane = here(input).then_some(0);
                arm(lane);
                let out = draw.program.fragment(input, v);
                disarm(lane);
                out
            };
            let draw = Draw::dynamic(draw.vertices, draw.indices, &vertex, &one);
            self.pipeline.draw_traced(fb, state, &draw, self.pixel)?
        };
        let mut seq = first;
        Ok(trace
            .fragments
            .into_iter()
            .map(|r| {
                // The closure ran unless the early depth test killed the fragment.
                let ran = !(r.depth_test == DepthOutcome::Failed && r.shader_output.is_none());
                let id = ran.then_some(seq);
                seq += usize::from(ran);
                (TracedFragment::new("", r), id)
            })
            .collect())
    }
}

/// Every fragment the CPU pipeline produced at window pixel `(x, y)` (GL's origin, lower left)
/// while drawing the scene, in draw order, with its lookups; and the frame drawn.
pub fn trace_pixel(
    p: &PreparedScene,
    options: &RenderOptions,
    pixel: (u32, u32),
) -> Result<(Framebuffer, Vec<TracedFragment>), RenderError> {
    let pipeline = pipeline(options.threads.or(p.scene.settings.threads))?;
    match p.mip_levels.as_deref() {
        Some(levels) => traced::<true>(&pipeline, p, options, pixel, Some(levels)),
        None => traced::<false>(&pipeline, p, options, pixel, None),
    }
}

/// [`trace_pixel`] with the environment's lookups single (`QUADS` false) or by quads through
/// the mipmap `levels`.
fn traced<const QUADS: bool>(
    pipeline: &Pipeline,
    p: &PreparedScene,
    options: &RenderOptions,
    pixel: (u32, u32),
    levels: Option<&MipLevels>,
) -> Result<(Framebuffer, Vec<TracedFragment>), RenderError> {
    let sampler = Recording::<QUADS> {
        inner: p.sampler(),
        levels,
        log: Mutex::new(Vec::new()),
        fragment: AtomicUsize::new(0),
    };
    let tracer = Tracer {
        pipeline,
        pixel,
        sampler: &sampler,
    };
    let (fb, draws) = render_frame(&tracer, p, options, &sampler)?;
    let log = sampler.log.into_inner().unwrap_or_else(|e| e.into_inner());
    let mut out = Vec::new();
    for (name, fragments) in draws {
        for (mut e, id) in fragments {
            e.draw = name.clone();
            e.lookups = log
                .iter()
                .filter(|(n, _)| Some(*n) == id)
                .map(|(_, l)| l.clone())
                .collect();
            out.push(e);
        }
    }
    Ok((fb, out))
}
