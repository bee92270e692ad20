//! The draw call: runs the stages in order and connects them.
//!
//! ```text
//! vertices ─ vertex ─ assembly ─ clip ─ setup ─ raster (bin, spans) ─┐
//!                                                                    │ per tile, in parallel
//!            framebuffer ◄─ blend ◄─ depth ◄─ fragment ◄─ interpolate ┘
//! ```
//!
//! Vertex shading and setup run in parallel over chunks of vertices and triangles, keeping API
//! order; each setup job sorts its own chunk by tile, and the chunks' runs are gathered by
//! tile; tiles are then drawn in parallel, each tile's triangles in API order, so the image is
//! bit-identical for any number of threads and equal to drawing the triangles one at a time.
//!
//! What a draw does not need it does not pay for, decided at compile time: the span loop is
//! instantiated per depth mode (`DEPTH`, `EARLY_Z`); `()` varyings interpolate nothing; a
//! shader that does not read `gl_FragCoord.w` lets the compiler drop its division.

use std::any::{Any, TypeId};
use std::collections::HashMap;
use std::fmt;
use std::sync::Mutex;
use std::time::Instant;

use crate::assembly::{IndexOutOfRange, assemble_triangles};
use crate::draw::{Draw, FragmentsOf, Program};
use crate::framebuffer::{ColorFormat, Framebuffer};
use crate::interpolate::MAX_COMPONENTS;
use crate::interpolate::Varyings;
use crate::raster::RowWalk;
use crate::raster::{ChunkBins, TileBins, TileGrid};
use crate::setup::{Edge, SetupParams, SetupTriangle, WindowVertex};
use crate::state::State;
use crate::stats::{DrawStats, StageTimes};
use crate::texture::SimdLevel;
use crate::tile::{ShadingPath, TileContext};
use crate::trace::PixelTrace;
use crate::vertex::{ShadedVertex, nudge_varyings, shade_vertices_into};
use prism_shaders::lanes::from_fn8;

mod prepare;
mod stages;

use prepare::prepare;

use stages::{draw_tiles, setup_and_bin, window_positions};

/// Why a draw was refused. Nothing is drawn when a draw returns an error.
#[derive(Clone, Debug, PartialEq)]
pub enum DrawError {
    /// An index names no vertex.
    Index(IndexOutOfRange),
    /// A state value is out of its allowed range.
    State(String),
    /// More triangles than one draw can take ([`MAX_TRIANGLES`]); the count is given.
    TooManyTriangles(usize),
}

impl fmt::Display for DrawError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DrawError::Index(e) => e.fmt(f),
            DrawError::State(s) => write!(f, "invalid draw state: {s}"),
            DrawError::TooManyTriangles(n) => write!(
                f,
                "a draw of {n} triangles: one draw takes at most {MAX_TRIANGLES}; split it into several"
            ),
        }
    }
}

impl std::error::Error for DrawError {}

/// What a draw reports.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DrawReport {
    /// Counts per stage.
    pub stats: DrawStats,
    /// Time per stage.
    pub times: StageTimes,
}

/// The CPU pipeline: where draws run (a thread pool of its own, or rayon's global one).
#[derive(Debug)]
pub struct Pipeline {
    pool: Option<rayon::ThreadPool>,
    /// Buffers kept from one draw to the next, so a steady stream of draws allocates (and
    /// page-faults) less. A draw that finds them in use by another gets fresh ones.
    scratch: Mutex<Scratch>,
    /// The per-pixel path its draws take.
    path: ShadingPath,
    /// The instruction set of its lane loops.
    simd: SimdLevel,
}

/// The per-draw buffers. Measured on the benchmark sphere: allocating them afresh for each
/// draw page-faulted about 250 KiB a frame back in (the allocator returns freed worker-thread
/// memory to the system), and the copies into new pages were most of setup's time.
#[derive(Debug, Default)]
struct Scratch {
    /// Per vertex: outcode and window position.
    window: Vec<(u8, WindowVertex)>,
    /// Per setup chunk: its triangles by tile.
    chunk_bins: Vec<ChunkBins>,
    /// Per tile: its triangles, gathered from `chunk_bins`.
    bins: TileBins,
    /// Per setup chunk, a multisampled draw's edges of its triangles (empty otherwise).
    edges: Vec<Vec<[Edge; 3]>>,
    /// Per setup chunk, the edge walks of its triangles that are walked.
    walks: Vec<Vec<RowWalk>>,
    /// The buffers whose type depends on the varyings: a [`Typed<V>`] per varyings type drawn.
    typed: HashMap<TypeId, Box<dyn Any + Send>>,
}

/// The per-draw buffers of one varyings type.
struct Typed<V> {
    shaded: Vec<ShadedVertex<V>>,
    /// Setup's output, one vector per parallel chunk of triangles.
    setup: Vec<Vec<SetupTriangle<V>>>,
}

impl<V> Default for Typed<V> {
    fn default() -> Self {
        Typed {
            shaded: Vec::new(),
            setup: Vec::new(),
        }
    }
}

/// Triangles per parallel setup job.
const SETUP_CHUNK: usize = 512;
// Clipping cuts a triangle into at most 8: a chunk's output must fit the bin ids' chunk index.
const _: () = assert!(SETUP_CHUNK * 8 < 1 << crate::raster::CHUNK_BITS);

/// The most triangles one draw takes: 2^28. A binned triangle's id holds its setup chunk in
/// the `32 - CHUNK_BITS` bits above the index within the chunk, so a draw has at most
/// `2^(32 - CHUNK_BITS)` chunks of `SETUP_CHUNK` triangles; a larger one is refused
/// ([`DrawError::TooManyTriangles`]) rather than drawn with ids that wrap.
pub const MAX_TRIANGLES: usize = (1 << (32 - crate::raster::CHUNK_BITS)) * SETUP_CHUNK;
// The last chunk's last id fits in 32 bits.
const _: () = assert!(
    (MAX_TRIANGLES / SETUP_CHUNK - 1) << crate::raster::CHUNK_BITS | ((1 << crate::raster::CHUNK_BITS) - 1)
        <= u32::MAX as usize
);

impl Default for Pipeline {
    /// [`Pipeline::new`].
    fn default() -> Self {
        Pipeline::new()
    }
}

impl Pipeline {
    /// A pipeline on rayon's global thread pool, on the path [`ShadingPath::from_env`] names
    /// and at the SIMD level [`SimdLevel::from_env`] names.
    pub fn new() -> Self {
        Pipeline {
            pool: None,
            scratch: Mutex::default(),
            path: ShadingPath::from_env(),
            simd: SimdLevel::from_env(),
        }
    }

    /// A pipeline on its own pool of `threads` threads (the image is the same for any count).
    pub fn with_threads(threads: usize) -> Result<Self, rayon::ThreadPoolBuildError> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads.max(1)).build()?;
        Ok(Pipeline {
            pool: Some(pool),
            ..Pipeline::new()
        })
    }

    /// This pipeline with its draws on `path` (the image is the same on either).
    pub fn with_path(self, path: ShadingPath) -> Self {
        Pipeline { path, ..self }
    }

    /// The per-pixel path this pipeline's draws take.
    pub fn path(&self) -> ShadingPath {
        self.path
    }

    /// This pipeline with the lane loops of its draws compiled for `level` (the image is the
    /// same at every level; a level this CPU lacks runs the baseline code).
    pub fn with_simd(self, simd: SimdLevel) -> Self {
        Pipeline { simd, ..self }
    }

    /// The SIMD level of this pipeline's lane loops.
    pub fn simd(&self) -> SimdLevel {
        self.simd
    }

    fn run<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        match &self.pool {
            Some(pool) => pool.install(f),
            None => f(),
        }
    }

    /// Draws an indexed triangle list (`glDrawElements(GL_TRIANGLES, …)`) with its program.
    pub fn draw<A: Sync, P: Program<A>>(
        &self,
        fb: &mut Framebuffer,
        state: &State,
        draw: &Draw<'_, A, P>,
    ) -> Result<DrawReport, DrawError> {
        self.run(|| draw_impl::<A, P, false, false>(self, Target::Draw(fb), state, draw, (None, None)))
            .map(|(r, _)| r)
    }

    /// [`Pipeline::draw`] with the vertex stage's outputs given, one per vertex of `draw`,
    /// instead of running the program's vertex stage: the later stages alone, fed by another
    /// vertex stage (a driver's, to compare with it). The same compiled draw as `draw`'s.
    pub fn draw_from_vertices<A: Sync, P: Program<A>>(
        &self,
        fb: &mut Framebuffer,
        state: &State,
        draw: &Draw<'_, A, P>,
        shaded: &[ShadedVertex<P::Varyings>],
    ) -> Result<DrawReport, DrawError> {
        if shaded.len() != draw.vertices.len() {
            return Err(DrawError::State(format!(
                "{} vertex outputs given for {} vertices",
                shaded.len(),
                draw.vertices.len()
            )));
        }
        self.run(|| draw_impl::<A, P, false, false>(self, Target::Draw(fb), state, draw, (None, Some(shaded))))
            .map(|(r, _)| r)
    }

    /// [`Pipeline::draw`] on [`ShadingPath::Reference`] whatever the pipeline's path, compiling
    /// only that path for the program (the same image): for draws whose speed does not matter,
    /// such as the debug views, which would otherwise instantiate every fast loop once more.
    pub fn draw_reference<A: Sync, P: Program<A>>(
        &self,
        fb: &mut Framebuffer,
        state: &State,
        draw: &Draw<'_, A, P>,
    ) -> Result<DrawReport, DrawError> {
        self.run(|| draw_impl::<A, P, true, false>(self, Target::Draw(fb), state, draw, (None, None)))
            .map(|(r, _)| r)
    }

    /// [`Pipeline::draw_reference`] into a single-sampled RGBA32F framebuffer (another is a
    /// [`DrawError::State`]), compiling the tile loops for that one only: for draws that always
    /// target one, such as the debug views.
    pub fn draw_reference_float<A: Sync, P: Program<A>>(
        &self,
        fb: &mut Framebuffer,
        state: &State,
        draw: &Draw<'_, A, P>,
    ) -> Result<DrawReport, DrawError> {
        if fb.format() != ColorFormat::Rgba32Float || fb.samples() > 1 {
            return Err(DrawError::State(format!(
                "draw_reference_float draws into a single-sampled RGBA32F framebuffer, not {:?} at {} samples",
                fb.format(),
                fb.samples()
            )));
        }
        self.run(|| draw_impl::<A, P, true, true>(self, Target::Draw(fb), state, draw, (None, None)))
            .map(|(r, _)| r)
    }

    /// The binning of [`Pipeline::draw`] without the drawing: how many triangles the draw bins
    /// to each tile of `fb`'s grid ([`Framebuffer::grid`]; a triangle cut by clipping counts once
    /// per piece). Vertex shading, clipping, setup and binning run as in the draw, with the same
    /// counts in the report; nothing is rasterized and `fb` is not written.
    pub fn bin_counts<A: Sync, P: Program<A>>(
        &self,
        fb: &Framebuffer,
        state: &State,
        draw: &Draw<'_, A, P>,
    ) -> Result<(DrawReport, Vec<u32>), DrawError> {
        let mut counts = Vec::new();
        // No tile is drawn, so the fewest tile loops are compiled: the reference path's, for
        // one framebuffer kind (`FLOAT`, whatever `fb` is).
        let (report, _) =
            self.run(|| draw_impl::<A, P, true, true>(self, Target::Bins(fb, &mut counts), state, draw, (None, None)))?;
        counts.resize(fb.grid().len(), 0);
        Ok((report, counts))
    }

    /// [`Pipeline::draw`], also recording every fragment at window pixel `(x, y)` (origin lower
    /// left): covering triangle, barycentrics, depth test, varyings, colours. A traced draw
    /// takes [`ShadingPath::Reference`], the path the records describe (same image).
    pub fn draw_traced<A: Sync, P: Program<A>>(
        &self,
        fb: &mut Framebuffer,
        state: &State,
        draw: &Draw<'_, A, P>,
        pixel: (u32, u32),
    ) -> Result<(DrawReport, PixelTrace<P::Varyings>), DrawError> {
        let (report, trace) =
            self.run(|| draw_impl::<A, P, true, false>(self, Target::Draw(fb), state, draw, (Some(pixel), None)))?;
        Ok((
            report,
            trace.unwrap_or(PixelTrace {
                x: pixel.0,
                y: pixel.1,
                fragments: Vec::new(),
            }),
        ))
    }
}

type Traced<V> = Option<PixelTrace<V>>;

/// The vertex stage's outputs a draw is given instead of shading ([`Pipeline::draw_from_vertices`]).
type Given<'a, V> = Option<&'a [ShadedVertex<V>]>;

/// What a draw ends in: the tiles drawn into the framebuffer, or only each tile's count of
/// binned triangles ([`Pipeline::bin_counts`]).
enum Target<'a> {
    Draw(&'a mut Framebuffer),
    Bins(&'a Framebuffer, &'a mut Vec<u32>),
}

/// A draw, stage by stage: assembly, vertex shading, clipping and setup (each setup job
/// binning its own triangles), each tile's list, then the tiles in parallel. A `REFERENCE` draw
/// takes the reference path whatever the pipeline's, so that only that path is compiled for
/// traced and reference draws (and for the binning alone, which draws no tile). A `FLOAT` draw's
/// framebuffer is single-sampled RGBA32F (its caller checks), and only that one's loops are
/// compiled.
fn draw_impl<A: Sync, P: Program<A>, const REFERENCE: bool, const FLOAT: bool>(
    pipeline: &Pipeline,
    target: Target<'_>,
    state: &State,
    draw: &Draw<'_, A, P>,
    (trace, given): (Option<(u32, u32)>, Given<'_, P::Varyings>),
) -> Result<(DrawReport, Traced<P::Varyings>), DrawError> {
    let fb: &Framebuffer = match &target {
        Target::Draw(fb) => fb,
        Target::Bins(fb, _) => fb,
    };
    let (volume, params, depth_bounds) = prepare(fb, state)?;
    check_driver_components(&params, state, P::Varyings::COMPONENTS)?;
    let (triangles, mut report) = assemble(draw)?;
    if triangles.is_empty() {
        return Ok((report, None));
    }
    let mut kept = pipeline.scratch.try_lock().ok();
    let mut fresh = Scratch::default();
    let scratch = kept.as_deref_mut().unwrap_or(&mut fresh);
    let mut typed = scratch.typed::<P::Varyings>();

    let t0 = Instant::now();
    match given {
        // The reference path shades one vertex at a time, as a student reads the stage.
        None if REFERENCE => shade_vertices_into(
            draw.vertices,
            |a: &A| draw.program.vertex(a),
            |a: &[A; 8]| from_fn8(|l| draw.program.vertex(&a[l])),
            &mut typed.shaded,
        ),
        None => shade_vertices_into(
            draw.vertices,
            |a: &A| draw.program.vertex(a),
            |a: &[A; 8]| draw.program.vertex8(a),
            &mut typed.shaded,
        ),
        Some(given) => {
            typed.shaded.clear();
            typed.shaded.extend_from_slice(given);
        }
    }
    if state.varyings_ulps != 0 {
        nudge_varyings(&mut typed.shaded, state.varyings_ulps);
    }
    report.stats.vertices_shaded = typed.shaded.len() as u64;
    let t1 = Instant::now();
    window_positions(&typed.shaded, &volume, &params, &mut scratch.window);
    let grid = fb.grid();
    let chunks = triangles.len().div_ceil(SETUP_CHUNK);
    let (shaded, window) = (&typed.shaded[..], &scratch.window[..]);
    report.stats += setup_and_bin(
        shaded,
        window,
        triangles,
        (&volume, &params, &grid),
        (&mut typed.setup, &mut scratch.walks),
        (&mut scratch.edges, fb.samples() > 1),
        &mut scratch.chunk_bins,
    );
    let t2 = Instant::now();
    // Each tile's triangles: the chunks' runs for it (sequential, linear in the runs).
    let chunk_bins = &scratch.chunk_bins[..chunks];
    scratch.bins.gather(grid.len(), chunk_bins);
    let t3 = Instant::now();
    let fb = match target {
        Target::Draw(fb) => fb,
        Target::Bins(_, counts) => {
            counts.clear();
            counts.extend((0..grid.len()).map(|t| scratch.bins.count(t, chunk_bins) as u32));
            scratch.typed.insert(TypeId::of::<P::Varyings>(), typed);
            report.times = stage_times([t0, t1, t2, t3, t3]);
            return Ok((report, None));
        }
    };
    let ctx = tile_context(pipeline, state, &params, (grid, trace, depth_bounds));
    let fragment = FragmentsOf::new(&draw.program);
    let (stats, mut traced) = draw_tiles::<_, _, REFERENCE, FLOAT>(
        fb,
        &ctx,
        (&scratch.bins, chunk_bins),
        (&typed.setup, &scratch.edges, &scratch.walks),
        &fragment,
    );
    report.stats += stats;
    if let Some(t) = &mut traced {
        attach_vertex_varyings(t, triangles, shaded);
    }
    let t4 = Instant::now();
    scratch.typed.insert(TypeId::of::<P::Varyings>(), typed);
    report.times = stage_times([t0, t1, t2, t3, t4]);
    Ok((report, traced))
}

/// A driver's interpolation model takes at most `MAX_COMPONENTS` varyings components.
fn check_driver_components(params: &SetupParams, state: &State, components: usize) -> Result<(), DrawError> {
    if params.driver.is_some() && components > MAX_COMPONENTS {
        return Err(DrawError::State(format!(
            "the {} interpolation model takes varyings of at most {MAX_COMPONENTS} components, not {components}",
            state.interpolation.name(),
        )));
    }
    Ok(())
}

/// What every tile of a draw shares; a driver's interpolation is modelled on the reference
/// path only.
fn tile_context<'a>(
    pipeline: &Pipeline,
    state: &'a State,
    params: &SetupParams,
    (grid, trace, depth_bounds): (TileGrid, Option<(u32, u32)>, (f32, f32)),
) -> TileContext<'a> {
    TileContext {
        state,
        grid,
        trace,
        depth_bounds,
        path: match params.driver {
            None => pipeline.path,
            Some(_) => ShadingPath::Reference,
        },
        simd: pipeline.simd,
        driver: params.driver.map(|d| d.frame()),
    }
}

/// Primitive assembly with its checks (the triangle limit, every index in range): the API
/// triangles, and the report with the input's counts.
fn assemble<'a, A, P>(draw: &Draw<'a, A, P>) -> Result<(&'a [[u32; 3]], DrawReport), DrawError> {
    if draw.indices.len() / 3 > MAX_TRIANGLES {
        return Err(DrawError::TooManyTriangles(draw.indices.len() / 3));
    }
    let (triangles, leftover) = assemble_triangles(draw.indices, draw.vertices.len()).map_err(DrawError::Index)?;
    let mut report = DrawReport::default();
    report.stats.triangles_in = triangles.len() as u64;
    report.stats.indices_ignored = leftover as u64;
    Ok((triangles, report))
}

/// A trace names API triangles: each traced fragment gets its triangle's vertices' varyings.
fn attach_vertex_varyings<V: Varyings>(trace: &mut PixelTrace<V>, triangles: &[[u32; 3]], shaded: &[ShadedVertex<V>]) {
    for r in &mut trace.fragments {
        let v = |k: usize| shaded[triangles[r.primitive as usize][k] as usize].varyings;
        r.vertex_varyings = [v(0), v(1), v(2)];
    }
}

/// The stages' times from the instants between them: vertex, setup, binning, raster.
fn stage_times([t0, t1, t2, t3, t4]: [Instant; 5]) -> StageTimes {
    StageTimes {
        vertex: t1 - t0,
        setup: t2 - t1,
        binning: t3 - t2,
        raster: t4 - t3,
    }
}

impl Scratch {
    /// The buffers of varyings type `V`, taken out (put back with `typed.insert` after the draw).
    fn typed<V: Varyings>(&mut self) -> Box<Typed<V>> {
        self.typed
            .remove(&TypeId::of::<V>())
            .and_then(|b| b.downcast().ok())
            .unwrap_or_default()
    }
}
