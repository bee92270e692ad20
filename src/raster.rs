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
    // The walk starts at the triangle's first row; a tile above it starts further up.
    let mut w = tri.walk;
    if y_lo > tri.bbox[1] {
        w.advance((y_lo - tri.bbox[1]) as i64);
    }
    let RowWalk { left: [l0, l1], right: [r0, r1] } = &mut w;
    for y in y_lo..y_hi {
        // Branch-free: a triangle has at most two edges on each side; a missing one is a
        // sentinel that never binds.
        let lo = x_lo.max(-l0.q).max(-l1.q);
        let hi = x_hi.min(r0.q + 1).min(r1.q + 1);
        l0.step();
        l1.step();
        r0.step();
        r1.step();
        if lo < hi {
            span(y, lo as i32, hi as i32);
        }
    }
}

/// `(floor(n / d), n mod d)` for `d > 0`, exactly.
///
/// The quotient is estimated in f64 and corrected in integers: a 64-bit `idiv` costs tens of
/// cycles. For quotients below 2^22 (pixel positions, row counts) the rounded f64 quotient is
/// within 2^-20 of the true one and its truncation within one of the floor: one correction each
/// way, as selects (the remainder's sign is random; a branch on it mispredicts). Larger
/// quotients (the far intercepts of nearly horizontal edges) can be further off; the loops
/// finish those, and are not entered otherwise.
#[inline(always)]
fn floor_div(n: i64, d: i64) -> (i64, i64) {
    floor_div_by(n, d, 1.0 / d as f64)
}

/// [`floor_div`] given `inv_d = 1 / d` (rounded): the estimate `n · inv_d` has two roundings
/// instead of one, still far inside the one-step correction for quotients below 2^22.
#[inline(always)]
fn floor_div_by(n: i64, d: i64, inv_d: f64) -> (i64, i64) {
    let q = (n as f64 * inv_d) as i64;
    let r = n - q * d;
    let (mut q, mut r) = if r < 0 { (q - 1, r + d) } else { (q, r) };
    (q, r) = if r >= d { (q + 1, r - d) } else { (q, r) };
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

/// One sloped edge's bound on the covered pixels of successive rows, exactly, without a division
/// per row: `q = floor(r / d)` with remainder `rem`, where `r` is the edge function at the row's
/// first pixel centre less one pixel, stepped by a precomputed quotient and remainder per row
/// (a Bresenham walk in exact integers).
///
/// Per row the edge condition is `a·(ONE·x + HALF) + b·cy + c ≥ 0`. With `r = a·HALF + b·cy + c`
/// and `s = a·ONE`: for `s > 0` (a left edge) it is `x ≥ ceil(-r/s) = -floor(r/s)`; for `s < 0`
/// (a right edge) it is `x ≤ floor(r/|s|)`. Both are `floor(r/d)` with `d = |s|`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdgeWalk {
    q: i64,
    rem: i64,
    d: i64,
    dq: i64,
    dr: i64,
}

impl EdgeWalk {
    /// A bound that never binds: `-q` is below every left limit, `q + 1` above every right one.
    const NONE: EdgeWalk = EdgeWalk { q: 1 << 40, rem: 0, d: 1, dq: 0, dr: 0 };

    /// The walk of a sloped edge (`a ≠ 0`) from the row whose centres are at `cy`.
    #[inline(always)]
    fn new(e: &Edge, cy: i64) -> Self {
        let d = (e.a * ONE).abs();
        // One division for both quotients.
        let inv_d = 1.0 / d as f64;
        let (q, rem) = floor_div_by(e.a * HALF + e.b * cy + e.c, d, inv_d);
        let (dq, dr) = floor_div_by(e.b * ONE, d, inv_d);
        EdgeWalk { q, rem, d, dq, dr }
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

    /// Moves `rows` rows up at once.
    #[inline(always)]
    fn advance(&mut self, rows: i64) {
        let (q, rem) = floor_div(self.rem + self.dr * rows, self.d);
        self.q += self.dq * rows + q;
        self.rem = rem;
    }
}

/// A triangle's edges as the rasterizer walks them, from the first row of its bounding box:
/// the edges bounding each row's span on the left (`∂E/∂X > 0`) and on the right (`∂E/∂X < 0`).
/// Horizontal edges bound rows, not columns: setup folds them into the bounding box.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RowWalk {
    left: [EdgeWalk; 2],
    right: [EdgeWalk; 2],
}

impl RowWalk {
    /// Prepares the walk of `edges` over the pixel rows `bbox[1] .. bbox[3]`, first cutting those
    /// rows to the ones a horizontal edge allows (`b·cy + c ≥ 0`). Returns the walk and the cut
    /// row range, or `None` when no row is left. Done once per triangle, at setup (inlined
    /// there, so the walk is built in place rather than returned and copied).
    #[inline(always)]
    pub fn new(edges: &[Edge; 3], rows: [i32; 2]) -> Option<(RowWalk, [i32; 2])> {
        let [mut y0, mut y1] = rows.map(i64::from);
        for e in edges.iter().filter(|e| e.a == 0) {
            // `b·ONE·y + (b·HALF + c) ≥ 0`: a bound on y from below (b > 0) or above (b < 0).
            let (s, r) = (e.b * ONE, e.b * HALF + e.c);
            match s.signum() {
                1 => y0 = y0.max(-floor_div(r, s).0),
                -1 => y1 = y1.min(floor_div(r, -s).0 + 1),
                // a = b = 0: the edge of a zero-area triangle, which setup has already dropped;
                // its sign alone says whether anything is inside.
                _ => {
                    if e.c < 0 {
                        y1 = y0;
                    }
                }
            }
        }
        if y0 >= y1 {
            return None;
        }
        let cy = y0 * ONE + HALF;
        let mut walk = RowWalk { left: [EdgeWalk::NONE; 2], right: [EdgeWalk::NONE; 2] };
        let (mut nl, mut nr) = (0, 0);
        for e in edges.iter().filter(|e| e.a != 0) {
            // At most two of a triangle's edges face one way: three would enclose nothing.
            let (side, n) = if e.a > 0 { (&mut walk.left, &mut nl) } else { (&mut walk.right, &mut nr) };
            if *n == 2 {
                return None;
            }
            side[*n] = EdgeWalk::new(e, cy);
            *n += 1;
        }
        Some((walk, [y0 as i32, y1 as i32]))
    }

    /// Moves the walk `rows` rows up.
    #[inline]
    fn advance(&mut self, rows: i64) {
        for w in self.left.iter_mut().chain(&mut self.right) {
            w.advance(rows);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::{Plane, SetupTriangle};

    fn tri(edges: [Edge; 3], bbox: [i32; 4]) -> SetupTriangle<()> {
        let (walk, rows) = RowWalk::new(&edges, [bbox[1], bbox[3]]).unwrap_or((RowWalk { left: [EdgeWalk::NONE; 2], right: [EdgeWalk::NONE; 2] }, [bbox[1], bbox[1]]));
        SetupTriangle {
            bbox: [bbox[0], rows[0], bbox[2], rows[1]],
            walk,
            z: Plane::default(),
            q: [Plane::default(); 3],
            w: [1.0; 3],
            inv_w: Plane::default(),
            planes: crate::interpolate::VaryingPlanes { c: (), dx: (), dy: () },
            front_facing: true,
            primitive: 0,
        }
    }

    /// Spans against testing every centre, for edge sets with horizontal edges and for tiles
    /// that start above the first row (where the walk is advanced, not stepped).
    #[test]
    fn span_bounds_match_per_pixel_tests() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move |n: i64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % (2 * n as u64 + 1)) as i64 - n
        };
        let mut sets = vec![[
            Edge { a: 37, b: -11, c: 1234 },
            Edge { a: -53, b: 7, c: 90_000 },
            Edge { a: 0, b: 29, c: -2000 },
        ]];
        for k in 0..300 {
            // Random half-planes through the 64×64 block; some horizontal, some steep.
            sets.push(std::array::from_fn(|m| {
                let a = if (k + m) % 5 == 0 { 0 } else { next(300) };
                let b = if a == 0 { next(300).max(1) * if next(1) < 0 { -1 } else { 1 } } else { next(300) };
                let (px, py) = (next(32 * ONE) + 32 * ONE, next(32 * ONE) + 32 * ONE);
                Edge { a, b, c: -(a * px + b * py) + next(2) }
            }));
        }
        for edges in sets {
            // Three half-planes facing the same way are skipped by the walk (they enclose nothing
            // in a triangle); keep to sets a triangle can have.
            if edges.iter().filter(|e| e.a > 0).count() > 2 || edges.iter().filter(|e| e.a < 0).count() > 2 {
                continue;
            }
            let t = tri(edges, [0, 0, 64, 64]);
            for rect in [[0, 0, 64, 64], [0, 17, 64, 64], [5, 40, 30, 63], [0, 63, 64, 64]] {
                let mut covered = vec![false; 64 * 64];
                spans(&t, rect, |y, x0, x1| {
                    for x in x0..x1 {
                        assert!(!covered[y as usize * 64 + x as usize], "pixel {x},{y} twice");
                        covered[y as usize * 64 + x as usize] = true;
                    }
                });
                for y in 0..64 {
                    for x in 0..64 {
                        let (cx, cy) = (x as i64 * ONE + HALF, y as i64 * ONE + HALF);
                        let in_rect = x >= rect[0] as usize && x < rect[2] as usize && y >= rect[1] as usize && y < rect[3] as usize;
                        let inside = in_rect && edges.iter().all(|e| e.at(cx, cy) >= 0);
                        assert_eq!(covered[y * 64 + x], inside, "pixel {x},{y} of {edges:?} in {rect:?}");
                    }
                }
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
