//! Drawing one tile: the per-pixel end of the pipeline, connected.
//!
//! For each triangle binned to the tile, in API order: the rasterizer's covered spans
//! ([`crate::raster::spans`]), then per pixel the window depth, the early depth test
//! ([`crate::depth`]), interpolation ([`crate::interpolate`]), the fragment closure
//! ([`crate::fragment`]), the late depth test, blending ([`crate::blend`]) and the store in the
//! framebuffer's format ([`crate::framebuffer::ColorStore`]).
//!
//! Two paths do this and give the same bits:
//! - [`reference`]: `shade_pixel`, one fragment at a time with every GL step named in order,
//!   the fixed-function state read as it goes. It is the path a student reads, the one the
//!   trace records ([`crate::trace`]), and the one [`ShadingPath::Reference`] selects for a
//!   whole draw.
//! - [`fast`]: the same steps compiled once per combination of what a draw can skip, and four
//!   pixels at a time where they can be (see that module for what it does and what it saves).
//! - [`gather`]: for programs with a four-lane fragment stage, every fragment of the tile
//!   queued after its depth test and shaded four at a time, then stored in order.
//!
//! - [`quads`]: for programs that take derivatives, 2×2 quads of pixels shaded at once on
//!   either path, helper lanes included.
//!
//! A multisampled framebuffer takes [`multisample`], the reference path's steps per pixel with
//! coverage, depth and the store per sample ([`crate::multisample`]), on either path, and
//! for programs that take derivatives [`multisample_quads`], quads of pixels with their samples.
//!
//! Tests draw the same scenes both ways and compare colour, depth and coverage bit for bit,
//! and every count.

mod fast;
mod gather;
mod multisample;
mod multisample_lanes;
mod multisample_quads;
mod quad_pairs;
mod quads;
mod reference;

use glam::Vec4;

use crate::fragment::{FragmentOutput, FragmentStage};
use crate::framebuffer::{ColorStore, ColorTile, Coverage, TileMut};
use crate::interpolate::driver::DriverFrame;
use crate::interpolate::{LanePlanes, Varyings};
use crate::raster::{RowWalk, TileGrid, binned, chunk_of, spans};
use crate::setup::{Edge, SetupTriangle};
use crate::state::{CompareFunc, State};
use crate::stats::DrawStats;
use crate::texture::SimdLevel;
use crate::trace::{FragmentRecord, PixelTrace};

/// Which per-pixel path a pipeline's draws take. Both give the same image bit for bit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ShadingPath {
    /// Specialized per draw, four pixels at a time where it can (the default).
    #[default]
    Fast,
    /// One fragment at a time, every GL step in order: the path to read and to trace.
    Reference,
}

/// What every tile of a draw shares.
pub(crate) struct TileContext<'a> {
    /// The draw's fixed-function state.
    pub state: &'a State,
    /// The framebuffer's tiles.
    pub grid: TileGrid,
    /// The pixel to trace, if any.
    pub trace: Option<(u32, u32)>,
    /// The window depth range `[min(n, f), max(n, f)]`.
    pub depth_bounds: (f32, f32),
    /// Which per-pixel path to take.
    pub path: ShadingPath,
    /// The instruction set the lane loops run at.
    pub simd: SimdLevel,
    /// Where a pixel is in the frame of the driver whose interpolation the draw models, if any.
    pub driver: Option<DriverFrame>,
}

/// A draw's set-up triangles per setup chunk, and beside them (multisampled draws only) their
/// edges and the edge walks of those that are walked.
pub(crate) type SetUp<'a, V> = (&'a [Vec<SetupTriangle<V>>], &'a [Vec<[Edge; 3]>], &'a [Vec<RowWalk>]);

/// Draws the triangles `list` (indices into `setup`) into one tile; on the reference path
/// where `REFERENCE` (only that path is then compiled), else on the context's. Where `FLOAT`,
/// the framebuffer is single-sampled RGBA32F, and only its loops are compiled.
pub(crate) fn draw_tile<V, FS, const REFERENCE: bool, const FLOAT: bool>(
    ctx: &TileContext<'_>,
    mut tile: TileMut<'_>,
    list: &[u32],
    (setup, edges, walks): SetUp<'_, V>,
    fragment: &FS,
) -> (DrawStats, Option<PixelTrace<V>>)
where
    V: Varyings,
    FS: FragmentStage<V>,
{
    tile.apply_clears();
    let TileMut {
        index,
        color,
        depth,
        coverage,
        samples,
        ..
    } = tile;
    let rect = ctx.grid.rect(index);
    let traced = ctx
        .trace
        .map(|(x, y)| (x as i32, y as i32))
        .filter(|&(x, y)| x >= rect[0] && x < rect[2] && y >= rect[1] && y < rect[3]);
    let mut t = Tile {
        ctx,
        rect,
        traced,
        depth,
        coverage,
        walks,
        stats: DrawStats::default(),
        records: Vec::new(),
    };
    match (color, crate::multisample::positions(samples)) {
        (ColorTile::Rgba32F(c), _) if FLOAT => t.triangles::<[Vec4], FS, REFERENCE>(c, list, setup, fragment),
        _ if FLOAT => {
            unreachable!("a float-only draw's framebuffer is single-sampled RGBA32F (checked before the draw)")
        }
        (ColorTile::Rgba8(c), Some(p)) if samples > 1 => {
            t.multisampled::<[[u8; 4]], FS, REFERENCE>(c, list, (setup, edges, walks), p, fragment)
        }
        (ColorTile::Rgba32F(c), Some(p)) if samples > 1 => {
            t.multisampled::<[Vec4], FS, REFERENCE>(c, list, (setup, edges, walks), p, fragment)
        }
        (ColorTile::Rgba8(c), _) => t.triangles::<[[u8; 4]], FS, REFERENCE>(c, list, setup, fragment),
        (ColorTile::Rgba32F(c), _) => t.triangles::<[Vec4], FS, REFERENCE>(c, list, setup, fragment),
    }
    let trace = traced.map(|(x, y)| PixelTrace {
        x: x as u32,
        y: y as u32,
        fragments: t.records,
    });
    (t.stats, trace)
}

/// One tile's buffers (other than colour) and what drawing it has counted.
struct Tile<'a, 'c, V> {
    ctx: &'a TileContext<'c>,
    /// The tile's pixels `[x0, y0, x1, y1)` in window coordinates.
    rect: [i32; 4],
    /// The traced pixel, when it lies in this tile.
    traced: Option<(i32, i32)>,
    depth: &'a mut [f32],
    coverage: Option<&'a mut [Coverage]>,
    /// The draw's edge walks, per setup chunk.
    walks: &'a [Vec<RowWalk>],
    stats: DrawStats,
    records: Vec<FragmentRecord<V>>,
}

impl<V: Varyings> Tile<'_, '_, V> {
    /// Every triangle of the list, in order, on the draw's path.
    fn triangles<C, FS, const REFERENCE: bool>(
        &mut self,
        color: &mut C,
        list: &[u32],
        setup: &[Vec<SetupTriangle<V>>],
        fragment: &FS,
    ) where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        if FS::QUADS {
            self.quad_triangles::<C, FS>(color, list, setup, fragment);
        } else if REFERENCE {
            self.reference_triangles::<C, FS>(color, list, setup, fragment);
        } else {
            match self.ctx.path {
                ShadingPath::Reference => self.reference_triangles::<C, FS>(color, list, setup, fragment),
                ShadingPath::Fast if const { gather::queues::<V, FS>() } => {
                    self.lane_triangles::<C, FS>(color, list, setup, fragment)
                }
                ShadingPath::Fast => self.fast_triangles::<C, FS>(color, list, setup, fragment),
            }
        }
    }

    /// The reference path: every covered pixel of every triangle, one at a time.
    fn reference_triangles<C, FS>(
        &mut self,
        color: &mut C,
        list: &[u32],
        setup: &[Vec<SetupTriangle<V>>],
        fragment: &FS,
    ) where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        for &t in list {
            let tri = binned(setup, t);
            spans(tri, chunk_of(self.walks, t), self.rect, |y, x0, x1| {
                self.stats.fragments_covered += (x1 - x0) as u64;
                for x in x0..x1 {
                    self.reference_pixel(color, tri, x, y, fragment);
                }
            });
        }
    }

    /// One pixel on the reference path: shaded, counted, and recorded when it is the traced one.
    fn reference_pixel<C, FS>(&mut self, color: &mut C, tri: &SetupTriangle<V>, x: i32, y: i32, fragment: &FS)
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let record = self.shade_pixel(color, tri, x, y, fragment);
        self.stats += counts_of(&record);
        if self.traced == Some((x, y)) {
            self.records.push(record);
        }
    }

    /// The lane path of a lane-wide program that cannot discard or write depth: its fragments
    /// go through the queue, and only its rare late-tested draws (`early_z` off) through the
    /// reference path, so the quad loops are not compiled for it at all.
    fn lane_triangles<C, FS>(&mut self, color: &mut C, list: &[u32], setup: &[Vec<SetupTriangle<V>>], fragment: &FS)
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let st = self.ctx.state;
        let early = st.early_z && !FS::Output::WRITES_DEPTH;
        let (test, less) = (st.depth.test, st.depth.func == CompareFunc::Less);
        debug_assert!(self.traced.is_none(), "a traced draw takes the reference path");
        // The lane loop, shader and lookups inlined into one function compiled for the level;
        // that second copy only in the depth modes of opaque and translucent draws (`LESS`) and
        // of the sky drawn first (no test): each copy compiles the loop and the shader again.
        let simd = self.ctx.simd;
        match (test, less && test, early || !test) {
            (_, _, false) => self.reference_triangles::<C, FS>(color, list, setup, fragment),
            (true, true, true) => at_level::<C, _>(
                simd,
                #[inline(always)]
                || self.gathered_spans::<C, FS, true, true>(color, list, setup, fragment),
            ),
            (true, false, true) => self.gathered_spans::<C, FS, true, false>(color, list, setup, fragment),
            (false, _, true) => at_level::<C, _>(
                simd,
                #[inline(always)]
                || self.gathered_spans::<C, FS, false, false>(color, list, setup, fragment),
            ),
        }
    }

    /// Picks the fast span loop compiled for this draw's depth mode, then draws.
    fn fast_triangles<C, FS>(&mut self, color: &mut C, list: &[u32], setup: &[Vec<SetupTriangle<V>>], fragment: &FS)
    where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        let st = self.ctx.state;
        let early = st.early_z && !FS::Output::WRITES_DEPTH;
        let less = st.depth.func == CompareFunc::Less;
        // The common opaque draw: no blending, no coverage ids, depth writes on (when tested).
        let plain = st.blend.is_none() && self.coverage.is_none() && (st.depth.write || !st.depth.test);
        macro_rules! go {
            ($key:expr; $($depth:literal $early:literal $less:literal $plain:literal)*) => {
                match $key {
                    $(($depth, $early, $less, $plain) => {
                        self.fast_spans::<C, FS, $depth, $early, $less, $plain>(color, list, setup, fragment)
                    })*
                    _ => unreachable!("the depth flags are false whenever the test is off"),
                }
            };
        }
        let test = st.depth.test;
        debug_assert!(self.traced.is_none(), "a traced draw takes the reference path");
        if C::FIXED_POINT {
            go!((test, early && test, less && test, plain);
                false false false true
                false false false false
                true true true true
                true true true false
                true true false true
                true true false false
                true false true true
                true false true false
                true false false true
                true false false false
            );
        } else {
            // Float colour (EXR output) is specialized by depth mode only: a third fewer loops
            // to compile, for a format that is rarely drawn in bulk.
            go!((test, early && test, false, false);
                false false false false
                true true false false
                true false false false
            );
        }
    }

    /// The fast path over the list's spans. (A traced draw never comes here: it takes the
    /// reference path, the only one compiled for it.)
    fn fast_spans<C, FS, const DEPTH: bool, const EARLY_Z: bool, const LESS: bool, const PLAIN: bool>(
        &mut self,
        color: &mut C,
        list: &[u32],
        setup: &[Vec<SetupTriangle<V>>],
        fragment: &FS,
    ) where
        C: ColorStore + ?Sized,
        FS: FragmentStage<V>,
    {
        self.each_span(list, setup, |tile, tri, lanes, span| {
            tile.span::<C, FS, DEPTH, EARLY_Z, LESS, PLAIN>(color, tri, lanes, span, fragment)
        });
    }

    /// Every span of the list's triangles in order, through `span`: the covered fragments and
    /// what `span` counts are added to the tile's counts, in locals (registers) until the end.
    #[inline(always)]
    fn each_span(
        &mut self,
        list: &[u32],
        setup: &[Vec<SetupTriangle<V>>],
        mut span: impl FnMut(&mut Self, &SetupTriangle<V>, &LanePlanes, (i32, i32, i32)) -> DrawStats,
    ) {
        let mut n = DrawStats::default();
        let (rect, walks) = (self.rect, self.walks);
        for &t in list {
            let tri = binned(setup, t);
            let lanes = tri.planes.to_lanes();
            spans(tri, chunk_of(walks, t), rect, |y, x0, x1| {
                n.fragments_covered += (x1 - x0) as u64;
                n += span(self, tri, &lanes, (y, x0, x1));
            });
        }
        self.stats += n;
    }
}

/// `f`, with the shader and the lookups it inlines, compiled for `simd` where the colour format
/// is RGBA8 (each such copy compiles the shader again; float colour keeps the baseline copy).
/// `f` must be an `#[inline(always)]` closure, so that it is compiled into the level's entry.
#[inline(always)]
fn at_level<C: ColorStore + ?Sized, R>(simd: SimdLevel, f: impl FnOnce() -> R) -> R {
    if C::FIXED_POINT { simd.run(f) } else { f() }
}

/// What one fragment's record adds to the counts (the covered count aside).
fn counts_of<V>(r: &FragmentRecord<V>) -> DrawStats {
    use crate::trace::DepthOutcome::Failed;
    let failed = r.depth_test == Failed;
    // The shader ran unless an early test failed the fragment before it.
    let shaded = !(failed && r.shader_output.is_none());
    DrawStats {
        fragments_shaded: shaded as u64,
        fragments_discarded: (shaded && r.shader_output.is_none()) as u64,
        fragments_depth_failed: failed as u64,
        fragments_written: r.written.is_some() as u64,
        ..DrawStats::default()
    }
}

impl ShadingPath {
    /// The path `PRISM_SHADING` names (`reference` or `fast`); fast when it is unset or names
    /// neither. The test script renders every golden on both.
    pub fn from_env() -> ShadingPath {
        match std::env::var("PRISM_SHADING").as_deref() {
            Ok("reference") => ShadingPath::Reference,
            _ => ShadingPath::Fast,
        }
    }
}
