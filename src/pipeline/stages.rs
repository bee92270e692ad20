//! The draw's stages between vertex shading and the tiles, each over the whole draw: window
//! positions per vertex, clipping and setup with binning per chunk of triangles, and the tiles
//! in parallel.

use glam::DVec4;

use super::{SETUP_CHUNK, Traced};
use crate::clip::mesa::{self, MesaVertex};
use crate::clip::{ClipResult, ClipVertex, ClipVolume, clip_triangle};
use crate::fragment::FragmentStage;
use crate::framebuffer::Framebuffer;
use crate::interpolate::Varyings;
use crate::parallel::map_items;
use crate::raster::{ChunkBins, RowWalk, TileBins, TileGrid, bin_chunk};
use crate::setup::{
    Edge, Rejected, SetupParams, SetupTriangle, WindowVertex, setup_multisampled, setup_triangle, to_window,
};
use crate::stats::DrawStats;
use crate::tile::{SetUp, TileContext, draw_tile};
use crate::trace::PixelTrace;
use crate::vertex::ShadedVertex;

/// Per vertex, once: which clip planes it is outside, and its window position when inside all.
pub(super) fn window_positions<V: Varyings>(
    shaded: &[ShadedVertex<V>],
    volume: &ClipVolume,
    params: &SetupParams,
    out: &mut Vec<(u8, WindowVertex)>,
) {
    let outside = WindowVertex {
        x: 0,
        y: 0,
        z: 0.0,
        w: 1.0,
    };
    // Every entry is overwritten: only what `out` lacks is filled first.
    out.truncate(shaded.len());
    out.resize(shaded.len(), (0, outside));
    let chunks: Vec<_> = out.chunks_mut(SETUP_CHUNK).zip(shaded.chunks(SETUP_CHUNK)).collect();
    let driver = params.driver.is_some();
    map_items(chunks, |(out, shaded)| {
        // The driver model's test hoisted out of the loop: prism's own draws do not pay it.
        if driver {
            window_chunk::<V, true>(out, shaded, volume, params, outside);
        } else {
            window_chunk::<V, false>(out, shaded, volume, params, outside);
        }
    });
}

/// One chunk of [`window_positions`]; `DRIVER`: snapped as the draw's driver snaps.
#[inline(always)]
fn window_chunk<V: Varyings, const DRIVER: bool>(
    out: &mut [(u8, WindowVertex)],
    shaded: &[ShadedVertex<V>],
    volume: &ClipVolume,
    params: &SetupParams,
    outside: WindowVertex,
) {
    for (o, v) in out.iter_mut().zip(shaded) {
        let p = v.clip.as_dvec4();
        // A driver's draw is cut by the driver's planes ([`crate::clip::mesa`]).
        let code = match (p.is_finite(), DRIVER) {
            (false, _) => NONFINITE,
            (true, true) => mesa::clipmask(v.clip, volume.depth),
            (true, false) => volume.outcode(p),
        };
        *o = (
            code,
            if code == 0 {
                window_vertex::<DRIVER>(p, params)
            } else {
                outside
            },
        );
    }
}

/// A clip-space position's window vertex; `DRIVER`: snapped where the draw's driver snaps it
/// ([`DriverSetup::snapped`](crate::interpolate::driver::DriverSetup::snapped)).
#[inline(always)]
fn window_vertex<const DRIVER: bool>(p: DVec4, params: &SetupParams) -> WindowVertex {
    let v = to_window(p, &params.window);
    if DRIVER && let Some(d) = &params.driver {
        let (x, y) = d.snapped(p.as_vec4());
        return WindowVertex { x, y, ..v };
    }
    v
}

/// Clipping and setup in parallel chunks of triangles, each job binning its own chunk (a
/// sequential pass over all triangles was ~4 % of the two-thread frame). Returns the counts.
pub(super) fn setup_and_bin<V: Varyings>(
    shaded: &[ShadedVertex<V>],
    window: &[(u8, WindowVertex)],
    triangles: &[[u32; 3]],
    (volume, params, grid): (&ClipVolume, &SetupParams, &TileGrid),
    (setup, walks): (&mut Vec<Vec<SetupTriangle<V>>>, &mut Vec<Vec<RowWalk>>),
    (edges, multisampled): (&mut Vec<Vec<[Edge; 3]>>, bool),
    chunk_bins: &mut Vec<ChunkBins>,
) -> DrawStats {
    let chunks = triangles.len().div_ceil(SETUP_CHUNK);
    setup.resize_with(chunks, Vec::new);
    walks.resize_with(chunks, Vec::new);
    chunk_bins.resize_with(chunks, ChunkBins::default);
    // Empty vectors (no allocation) where the draw is single-sampled.
    edges.resize_with(chunks, Vec::new);
    let jobs: Vec<_> = (setup.iter_mut().zip(walks.iter_mut()).zip(chunk_bins.iter_mut()))
        .zip(edges.iter_mut().zip(triangles.chunks(SETUP_CHUNK)))
        .enumerate()
        .collect();
    let stats = map_items(jobs, |(c, (((out, walks), bins), (edges, chunk)))| {
        let first = (c * SETUP_CHUNK) as u32;
        let edges = multisampled.then_some(edges);
        let stats = if params.driver.is_some() {
            setup_chunk::<V, true>(shaded, window, chunk, first, volume, params, (out, walks), edges)
        } else {
            setup_chunk::<V, false>(shaded, window, chunk, first, volume, params, (out, walks), edges)
        };
        bin_chunk(grid, c, out, &mut vec![0; grid.len()], bins);
        stats
    });
    stats.into_iter().fold(DrawStats::default(), |mut a, b| {
        a += b;
        a
    })
}

/// The tiles with triangles, in parallel, each its list in API order. Returns the counts and
/// the traced pixel's fragments.
pub(super) fn draw_tiles<V: Varyings, FS: FragmentStage<V>, const REFERENCE: bool, const FLOAT: bool>(
    fb: &mut Framebuffer,
    ctx: &TileContext<'_>,
    (bins, chunk_bins): (&TileBins, &[ChunkBins]),
    set_up: SetUp<'_, V>,
    fragment: &FS,
) -> (DrawStats, Traced<V>) {
    let mut tiles = fb.tiles_mut();
    tiles.retain(|tile| !bins.is_empty(tile.index));
    let results = map_items(tiles, |tile| {
        // The tile's runs in one array: a nested loop over runs in the tile's triangle loop
        // cost ~9 instructions a span in the 13-varying draw (registers).
        let mut list = Vec::new();
        bins.list(tile.index, chunk_bins)
            .for_each(|run| list.extend_from_slice(run));
        draw_tile::<V, FS, REFERENCE, FLOAT>(ctx, tile, &list, set_up, fragment)
    });
    let mut stats = DrawStats::default();
    let mut traced = ctx.trace.map(|(x, y)| PixelTrace {
        x,
        y,
        fragments: Vec::new(),
    });
    for (s, t) in results {
        stats += s;
        if t.is_some() {
            traced = t;
        }
    }
    (stats, traced)
}

/// Where setup puts a chunk's triangles, and the edge walks of those that are walked.
type Out<'a, V> = (&'a mut Vec<SetupTriangle<V>>, &'a mut Vec<RowWalk>);

/// The outcode of a vertex with a NaN or infinite coordinate.
const NONFINITE: u8 = 0x80;

/// Sets up one triangle into `out` (multisampled, with its edges into `edges`), or counts why
/// it draws nothing. Inlined at each call (a closure called from three places was not, and
/// paid a call per triangle).
#[inline(always)]
fn emit_triangle<V: Varyings>(
    (w, driver): ([&WindowVertex; 3], Option<[[f32; 4]; 3]>),
    v: [&V; 3],
    primitive: u32,
    params: &SetupParams,
    stats: &mut DrawStats,
    ((out, walks), edges): (Out<'_, V>, &mut Option<&mut Vec<[Edge; 3]>>),
) {
    let set_up = match edges {
        None => setup_triangle(w, v, (primitive, walks), params, driver),
        Some(edges) => setup_multisampled(w, v, primitive, params, driver).map(|(t, e)| {
            edges.push(e);
            t
        }),
    };
    match set_up {
        Ok(t) => {
            stats.triangles_rasterized += 1;
            out.push(t);
        }
        Err(Rejected::ZeroArea) => stats.triangles_zero_area += 1,
        Err(Rejected::Culled) => stats.triangles_culled += 1,
        Err(Rejected::NoPixels) => stats.triangles_no_pixels += 1,
    }
}

/// Clips and sets up one chunk of triangles, in order, into `out` (multisampled: their edges
/// into `edges`, in the same order).
#[allow(clippy::too_many_arguments)]
fn setup_chunk<V: Varyings, const DRIVER: bool>(
    shaded: &[ShadedVertex<V>],
    window: &[(u8, WindowVertex)],
    chunk: &[[u32; 3]],
    first_primitive: u32,
    volume: &ClipVolume,
    params: &SetupParams,
    (out, walks): Out<'_, V>,
    mut edges: Option<&mut Vec<[Edge; 3]>>,
) -> DrawStats {
    out.clear();
    walks.clear();
    if let Some(e) = edges.as_deref_mut() {
        e.clear();
    }
    // One window position per shaded vertex: with the lengths known equal, the compiler drops
    // the bounds checks of a triangle's varyings once its outcodes have been read.
    assert_eq!(window.len(), shaded.len(), "a window position per shaded vertex");
    let mut stats = DrawStats::default();
    let (mut poly, mut scratch, mut win) = (Vec::new(), Vec::new(), Vec::new());
    let (mut mesa_poly, mut mesa_scratch) = (Vec::new(), Vec::new());
    // A driver's window positions (a draw that models one), from clip positions.
    // `None` at compile time for prism's own draws: they build no driver positions.
    let driver = if DRIVER { params.driver } else { None };
    let driver_of = |v: [usize; 3]| driver.map(|d| v.map(|i| d.window(shaded[i].clip)));
    for (k, idx) in chunk.iter().enumerate() {
        let primitive = first_primitive + k as u32;
        let [a, b, c] = [idx[0] as usize, idx[1] as usize, idx[2] as usize];
        let codes = [window[a].0, window[b].0, window[c].0];
        // NaN and infinite positions have no defined place on screen: the triangle is dropped.
        if (codes[0] | codes[1] | codes[2]) & NONFINITE != 0 {
            stats.triangles_nonfinite += 1;
            continue;
        }
        // The common case: inside every plane, window positions already computed per vertex.
        if codes == [0, 0, 0] {
            emit_triangle(
                ([&window[a].1, &window[b].1, &window[c].1], driver_of([a, b, c])),
                [&shaded[a].varyings, &shaded[b].varyings, &shaded[c].varyings],
                primitive,
                params,
                &mut stats,
                ((&mut *out, &mut *walks), &mut edges),
            );
            continue;
        }
        // A draw that models a driver is cut by the driver's clipper ([`mesa`]).
        if let Some(d) = &driver {
            let tri = [a, b, c].map(|i| MesaVertex {
                clip: shaded[i].clip,
                window: d.window(shaded[i].clip),
                varyings: shaded[i].varyings,
            });
            match mesa::clip_triangle(tri, codes, (volume.depth, d), &mut mesa_poly, &mut mesa_scratch) {
                ClipResult::Outside => {
                    stats.triangles_outside += 1;
                    continue;
                }
                // Not reached (some outcode is set), but harmless: the triangle as it is.
                ClipResult::Inside => {
                    mesa_poly.clear();
                    mesa_poly.extend(tri);
                }
                ClipResult::Clipped => stats.triangles_clipped += 1,
            }
            let out = ((&mut *out, &mut *walks), &mut edges);
            emit_driver_fan(&mesa_poly, d, primitive, params, &mut stats, out);
            continue;
        }
        let v = [a, b, c].map(|i| ClipVertex::new(&shaded[i]));
        match clip_triangle(volume, [&v[0], &v[1], &v[2]], codes, &mut poly, &mut scratch) {
            // Not reached (some outcode is set), but harmless: draw the triangle as it is.
            ClipResult::Inside => {
                let w = v.map(|v| to_window(v.clip, &params.window));
                emit_triangle(
                    ([&w[0], &w[1], &w[2]], None),
                    [&v[0].varyings, &v[1].varyings, &v[2].varyings],
                    primitive,
                    params,
                    &mut stats,
                    ((&mut *out, &mut *walks), &mut edges),
                );
            }
            ClipResult::Outside => stats.triangles_outside += 1,
            ClipResult::Clipped => {
                stats.triangles_clipped += 1;
                win.clear();
                win.extend(poly.iter().map(|v| to_window(v.clip, &params.window)));
                emit_fan(
                    (&poly, &win),
                    primitive,
                    params,
                    &mut stats,
                    ((&mut *out, &mut *walks), &mut edges),
                );
            }
        }
    }
    stats
}

/// A polygon from the driver's clipper as the driver's triangles: the fan from its first
/// vertex, each triangle in the order `emit_poly` gives it, which decides the vertex its planes
/// start from. With the first-vertex convention `(p0, pi, pi+1)`, else `(pi, pi+1, p0)`.
fn emit_driver_fan<V: Varyings>(
    poly: &[MesaVertex<V>],
    d: &crate::interpolate::driver::DriverSetup,
    primitive: u32,
    params: &SetupParams,
    stats: &mut DrawStats,
    (out, edges): (Out<'_, V>, &mut Option<&mut Vec<[Edge; 3]>>),
) {
    // Beyond this a window coordinate is no pixel of any framebuffer: the clipper's output
    // for a degenerate `w`, which the driver would rasterize as garbage. prism drops it.
    const LIMIT: f32 = (1 << 21) as f32;
    let window = |v: &MesaVertex<V>| {
        let [x, y, z, _] = v.window;
        let (x, y) = d.snap(x, y);
        WindowVertex {
            x,
            y,
            z: f64::from(z),
            w: f64::from(v.clip.w),
        }
    };
    for i in 1..poly.len().saturating_sub(1) {
        stats.clip_pieces += 1;
        let order = if d.first_vertex_convention {
            [0, i, i + 1]
        } else {
            [i, i + 1, 0]
        };
        let v = order.map(|k| &poly[k]);
        if v.iter()
            .any(|v| !(v.window[0].abs() < LIMIT && v.window[1].abs() < LIMIT && v.window[3] > 0.0))
        {
            stats.triangles_nonfinite += 1;
            continue;
        }
        let w = v.map(window);
        emit_triangle(
            ([&w[0], &w[1], &w[2]], Some(v.map(|v| v.window))),
            v.map(|v| &v.varyings),
            primitive,
            params,
            stats,
            ((&mut *out.0, &mut *out.1), edges),
        );
    }
}

/// The clipped polygon `poly` (its window positions `win`) as triangles: it is convex, so a
/// fan from its first vertex.
fn emit_fan<V: Varyings>(
    (poly, win): (&[ClipVertex<V>], &[WindowVertex]),
    primitive: u32,
    params: &SetupParams,
    stats: &mut DrawStats,
    (out, edges): (Out<'_, V>, &mut Option<&mut Vec<[Edge; 3]>>),
) {
    for i in 1..poly.len().saturating_sub(1) {
        stats.clip_pieces += 1;
        emit_triangle(
            ([&win[0], &win[i], &win[i + 1]], None),
            [&poly[0].varyings, &poly[i].varyings, &poly[i + 1].varyings],
            primitive,
            params,
            stats,
            ((&mut *out.0, &mut *out.1), edges),
        );
    }
}
