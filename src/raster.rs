//! Rasterization (GL 4.6 §14.6): which pixel centres a set-up triangle covers, tile by tile.
//!
//! Input: [`SetupTriangle`]s in API order. Output: for every screen tile, the list of triangles
//! that may touch it ([`bin`]), and for a triangle inside a tile, its covered pixels row by row
//! as spans ([`spans`]).
//!
//! A pixel is covered when its centre `(x+½, y+½)` satisfies all three edge functions, evaluated
//! exactly in integers, so coverage is decided by the same rule everywhere and two triangles
//! sharing an edge cover each centre on it exactly once. Per row the three inequalities are
//! linear in `x`, so each bounds `x` from one side: the span is their intersection, found with
//! one exact integer division per edge and row instead of a test per pixel.
//!
//! Tiles are the unit of parallel work: each tile is drawn by one thread, triangles in API order,
//! so the image is the one a sequential renderer makes, for any number of threads.

use crate::setup::{Edge, HALF, ONE, SetupTriangle};

/// Tile side in pixels. 64×64 keeps a tile's colour (64 KiB as f32) and depth in L2.
pub const TILE: usize = 64;

/// The tiles of a framebuffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TileGrid {
    /// Tiles across.
    pub cols: usize,
    /// Tiles up.
    pub rows: usize,
}

impl TileGrid {
    /// The grid covering a `width`×`height` framebuffer.
    pub fn new(width: u32, height: u32) -> Self {
        TileGrid { cols: (width as usize).div_ceil(TILE), rows: (height as usize).div_ceil(TILE) }
    }

    /// Number of tiles.
    pub fn len(&self) -> usize {
        self.cols * self.rows
    }

    /// True when the framebuffer has no pixels.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The pixel rectangle `[x0, x1) × [y0, y1)` of tile `t` (not cut to the framebuffer).
    pub fn rect(&self, t: usize) -> [i32; 4] {
        let (tx, ty) = ((t % self.cols) as i32, (t / self.cols) as i32);
        let s = TILE as i32;
        [tx * s, ty * s, tx * s + s, ty * s + s]
    }
}

/// Bits of a binned triangle's id that index into its setup chunk; the rest name the chunk.
/// Setup produces triangles in chunks (one per parallel job); binning refers to them where they
/// are instead of first copying them into one array (that copy was ~2% of a frame).
pub const CHUNK_BITS: u32 = 13;

/// Sorts triangles into the tiles their bounding boxes touch, keeping API order in each tile.
/// `bins[t]` lists ids for [`binned`]; each chunk holds fewer than `2^CHUNK_BITS` triangles.
pub fn bin<V>(grid: &TileGrid, chunks: &[Vec<SetupTriangle<V>>], bins: &mut Vec<Vec<u32>>) {
    bins.resize_with(grid.len(), Vec::new);
    bins.iter_mut().for_each(Vec::clear);
    let s = TILE as i32;
    for (c, chunk) in chunks.iter().enumerate() {
        debug_assert!(chunk.len() < 1 << CHUNK_BITS);
        for (i, t) in chunk.iter().enumerate() {
            let id = ((c as u32) << CHUNK_BITS) | i as u32;
            let [x0, y0, x1, y1] = t.bbox;
            for ty in (y0 / s)..=((y1 - 1) / s) {
                for tx in (x0 / s)..=((x1 - 1) / s) {
                    bins[ty as usize * grid.cols + tx as usize].push(id);
                }
            }
        }
    }
}

/// The triangle a bin's id names.
#[inline(always)]
pub fn binned<V>(chunks: &[Vec<SetupTriangle<V>>], id: u32) -> &SetupTriangle<V> {
    &chunks[(id >> CHUNK_BITS) as usize][(id & ((1 << CHUNK_BITS) - 1)) as usize]
}

/// Calls `span(y, x0, x1)` for every row of `rect` the triangle covers, with `[x0, x1)` its
/// covered pixels in that row, bottom row first.
#[inline]
pub fn spans<V>(tri: &SetupTriangle<V>, rect: [i32; 4], mut span: impl FnMut(i32, i32, i32)) {
    let x_lo = tri.bbox[0].max(rect[0]) as i64;
    let x_hi = tri.bbox[2].min(rect[2]) as i64;
    let y_lo = tri.bbox[1].max(rect[1]);
    let y_hi = tri.bbox[3].min(rect[3]);
    if x_lo >= x_hi || y_lo >= y_hi {
        return;
    }
    let cy = y_lo as i64 * ONE + HALF;
    let mut bounds = tri.edges.map(|e| EdgeWalk::new(&e, cy));
    for y in y_lo..y_hi {
        let (mut lo, mut hi) = (x_lo, x_hi);
        for b in &mut bounds {
            match b.side {
                Side::Left => lo = lo.max(-b.q),
                Side::Right => hi = hi.min(b.q + 1),
                Side::Flat => {
                    if b.q < 0 {
                        hi = lo;
                    }
                }
            }
            b.step();
        }
        if lo < hi {
            span(y, lo as i32, hi as i32);
        }
    }
}

/// `(floor(n / d), n mod d)` for `d > 0`, exactly.
///
/// The quotient is estimated in f64 and corrected in integers: a 64-bit `idiv` costs tens of
/// cycles, and this runs for every edge of every triangle in every tile it touches. Quotients
/// here are pixel positions (below 2^22), so the estimate is off by at most one.
#[inline(always)]
fn floor_div(n: i64, d: i64) -> (i64, i64) {
    let mut q = (n as f64 / d as f64) as i64;
    let mut r = n - q * d;
    while r < 0 {
        q -= 1;
        r += d;
    }
    while r >= d {
        q += 1;
        r -= d;
    }
    (q, r)
}

/// Which side of a row's covered pixels an edge bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    /// `∂E/∂X > 0`: the edge bounds the span on the left, `x ≥ -q`.
    Left,
    /// `∂E/∂X < 0`: the edge bounds the span on the right, `x ≤ q`.
    Right,
    /// `∂E/∂X = 0` (a horizontal edge): the row is all inside (`q ≥ 0`) or all outside.
    Flat,
}

/// One edge's bound on the covered pixels of successive rows, exactly, without a division per
/// row: `q = floor(r / d)` with remainder `rem`, where `r` is the edge function at the row's
/// first pixel centre less one pixel, stepped by a precomputed quotient and remainder per row
/// (a Bresenham walk in exact integers).
///
/// Per row the edge condition is `a·(ONE·x + HALF) + b·cy + c ≥ 0`. With `r = a·HALF + b·cy + c`
/// and `s = a·ONE`: for `s > 0` it is `x ≥ ceil(-r/s) = -floor(r/s)`; for `s < 0` it is
/// `x ≤ floor(r/|s|)`. Both are `floor(r/d)` with `d = |s|`.
#[derive(Clone, Copy, Debug)]
struct EdgeWalk {
    side: Side,
    q: i64,
    rem: i64,
    d: i64,
    dq: i64,
    dr: i64,
}

impl EdgeWalk {
    #[inline]
    fn new(e: &Edge, cy: i64) -> Self {
        let r = e.a * HALF + e.b * cy + e.c;
        let step = e.b * ONE;
        if e.a == 0 {
            // r itself says whether the row is inside; walk it with d = 1.
            return EdgeWalk { side: Side::Flat, q: r, rem: 0, d: 1, dq: step, dr: 0 };
        }
        let d = (e.a * ONE).abs();
        let (q, rem) = floor_div(r, d);
        let (dq, dr) = floor_div(step, d);
        EdgeWalk { side: if e.a > 0 { Side::Left } else { Side::Right }, q, rem, d, dq, dr }
    }

    /// Moves to the next row up: `r += b·ONE`.
    #[inline(always)]
    fn step(&mut self) {
        // Branch-free carry: the carry pattern of a sloped edge is irregular, so a branch here
        // mispredicts often.
        self.rem += self.dr;
        let carry = i64::from(self.rem >= self.d);
        self.rem -= carry * self.d;
        self.q += self.dq + carry;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::{Plane, SetupTriangle};

    fn tri(edges: [Edge; 3], bbox: [i32; 4]) -> SetupTriangle<()> {
        SetupTriangle {
            edges,
            bbox,
            z: Plane::default(),
            q: [Plane::default(); 3],
            w: [1.0; 3],
            inv_w: Plane::default(),
            planes: crate::interpolate::VaryingPlanes { c: (), dx: (), dy: () },
            front_facing: true,
            primitive: 0,
        }
    }

    #[test]
    fn span_bounds_match_per_pixel_tests() {
        // Random-ish edges; compare the span solution with testing every centre.
        let edges = [
            Edge { a: 37, b: -11, c: 1234 },
            Edge { a: -53, b: 7, c: 90_000 },
            Edge { a: 0, b: 29, c: -2000 },
        ];
        let t = tri(edges, [0, 0, 64, 64]);
        let mut covered = vec![false; 64 * 64];
        spans(&t, [0, 0, 64, 64], |y, x0, x1| {
            for x in x0..x1 {
                covered[y as usize * 64 + x as usize] = true;
            }
        });
        for y in 0..64 {
            for x in 0..64 {
                let (cx, cy) = (x as i64 * ONE + HALF, y as i64 * ONE + HALF);
                let inside = edges.iter().all(|e| e.at(cx, cy) >= 0);
                assert_eq!(covered[y * 64 + x], inside, "pixel {x},{y}");
            }
        }
    }

    #[test]
    fn floor_div_is_exact() {
        for (n, d) in [(7, 2), (-7, 2), (0, 5), (-1, 5), (5, 5), (-5, 5), (1 << 60, 3), (-(1 << 60) - 7, 256 * 1000), (123_456_789_012, 256)] {
            let (q, r) = floor_div(n, d);
            assert_eq!((q, r), (n.div_euclid(d), n.rem_euclid(d)), "{n} / {d}");
        }
    }

    #[test]
    fn bins_keep_api_order_and_cover_the_bbox() {
        let grid = TileGrid::new(200, 100);
        let e = [Edge { a: 0, b: 0, c: 0 }; 3];
        let tris = vec![vec![tri(e, [10, 10, 150, 20])], vec![tri(e, [60, 0, 70, 100])]];
        let mut bins = Vec::new();
        bin(&grid, &tris, &mut bins);
        let one = 1 << CHUNK_BITS;
        assert_eq!(binned(&tris, one).bbox, [60, 0, 70, 100]);
        let bins: Vec<Vec<u32>> = bins.into_iter().map(|b| b.into_iter().map(|id| u32::from(id >= one)).collect()).collect();
        assert_eq!(bins[0], vec![0, 1]);
        assert_eq!(bins[1], vec![0, 1]);
        assert_eq!(bins[2], vec![0]);
        assert_eq!(bins[grid.cols + 1], vec![1]);
        assert!(bins[3].is_empty());
    }
}
