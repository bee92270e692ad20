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

use crate::setup::{Edge, HALF, ONE, SUBPIXEL_BITS, SetupTriangle};

/// Tile side in pixels. A 128×128 tile keeps its colour (64 KiB as RGBA8, 256 KiB as f32) and
/// depth (64 KiB) in L2. Larger tiles split fewer triangles (and spans) at tile edges: on the
/// benchmark sphere at 1024² (constant colour, two threads, alternated), 64×64 tiles drew in
/// 1.07–1.10 ms a frame, 128×64 in 1.03, 128×128 in 0.98–0.99; 256×256 was no faster and leaves
/// too few tiles to share out.
pub const TILE: usize = 128;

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
        TileGrid {
            cols: (width as usize).div_ceil(TILE),
            rows: (height as usize).div_ceil(TILE),
        }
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

/// One setup chunk's triangles sorted into the tiles their bounding boxes touch: per tile it
/// touches, a run of ids (for [`binned`]) in API order. Built by [`bin_chunk`].
#[derive(Debug, Default)]
pub struct ChunkBins {
    /// Per touched tile, in the order first touched: the tile and where its run ends in `ids`
    /// (it starts where the previous one ends).
    runs: Vec<(u32, u32)>,
    ids: Vec<u32>,
}

/// Bins the triangles of setup chunk `c` (fewer than `2^CHUNK_BITS`) into `out`: a counting
/// sort by tile, stable, so each tile's run keeps API order. Done per chunk, in parallel,
/// where setup leaves the chunk. `counts` is scratch, one zero per tile, left all zeros.
pub fn bin_chunk<V>(grid: &TileGrid, c: usize, chunk: &[SetupTriangle<V>], counts: &mut [u32], out: &mut ChunkBins) {
    debug_assert!(chunk.len() < 1 << CHUNK_BITS);
    debug_assert!(counts.len() == grid.len() && counts.iter().all(|&n| n == 0));
    // Count per tile, noting each tile when first touched. Neighbouring triangles mostly
    // share a tile, so the count of the current tile is kept in a register until the tile
    // changes (an add to memory per pair would chain each on the last).
    let runs = &mut out.runs;
    runs.clear();
    let (mut last, mut n) = (usize::MAX, 0);
    each_pair(grid, c, chunk, |tile, _| {
        if tile == last {
            n += 1;
        } else {
            if last != usize::MAX {
                counts[last] += n;
            }
            if counts[tile] == 0 {
                runs.push((tile as u32, 0));
            }
            (last, n) = (tile, 1);
        }
    });
    if last != usize::MAX {
        counts[last] += n;
    }
    // Where each run ends; `counts` becomes each run's next free slot.
    let mut end = 0;
    for (tile, run_end) in runs.iter_mut() {
        let n = counts[*tile as usize];
        counts[*tile as usize] = end;
        end += n;
        *run_end = end;
    }
    // Place the ids, the current tile's slot in a register likewise.
    let ids = &mut out.ids;
    ids.clear();
    ids.resize(end as usize, 0);
    let (mut last, mut at) = (usize::MAX, 0);
    each_pair(grid, c, chunk, |tile, id| {
        if tile != last {
            if last != usize::MAX {
                counts[last] = at;
            }
            (last, at) = (tile, counts[tile]);
        }
        ids[at as usize] = id;
        at += 1;
    });
    for &(tile, _) in runs.iter() {
        counts[tile as usize] = 0;
    }
}

/// Calls `f(tile, id)` for each tile each triangle's bounding box touches, in API order.
#[inline(always)]
fn each_pair<V>(grid: &TileGrid, c: usize, chunk: &[SetupTriangle<V>], mut f: impl FnMut(usize, u32)) {
    const SHIFT: u32 = TILE.trailing_zeros();
    for (i, t) in chunk.iter().enumerate() {
        let id = bin_id(c, i);
        // Setup leaves a non-empty box inside the framebuffer: non-negative, x0 < x1, y0 < y1.
        debug_assert!(t.bbox[0] >= 0 && t.bbox[1] >= 0 && t.bbox[0] < t.bbox[2] && t.bbox[1] < t.bbox[3]);
        let [x0, y0, x1, y1] = t.bbox.map(|v| v as u32);
        let (tx0, tx1) = ((x0 >> SHIFT) as usize, ((x1 - 1) >> SHIFT) as usize + 1);
        let (ty0, ty1) = ((y0 >> SHIFT) as usize, ((y1 - 1) >> SHIFT) as usize + 1);
        if tx1 - tx0 == 1 && ty1 - ty0 == 1 {
            // Most triangles: one tile (without this path bin_chunk ran 12 % more instructions
            // on the benchmark sphere, callgrind).
            f(ty0 * grid.cols + tx0, id);
            continue;
        }
        for ty in ty0..ty1 {
            for tx in tx0..tx1 {
                f(ty * grid.cols + tx, id);
            }
        }
    }
}

/// Each tile's triangles in API order, as the runs the chunks' [`ChunkBins`] hold for it, in
/// chunk order. Memory and time are linear in the number of runs (at most the number of
/// `(tile, triangle)` pairs), whatever the number of chunks and tiles: per-chunk lists for
/// every tile cost chunks × tiles (2^22 copies of one triangle binned in 105 ms at 4096², in
/// 1958 ms with a 4.3 GB peak at 16384²; now under 1 ms: `examples/binning.rs`).
#[derive(Debug, Default)]
pub struct TileBins {
    /// Tile `t`'s runs are `runs[starts[t]..starts[t + 1]]`.
    starts: Vec<usize>,
    next: Vec<usize>,
    /// A run: its chunk and its `[start, end)` in that chunk's ids.
    runs: Vec<(u32, u32, u32)>,
}

impl TileBins {
    /// Gathers the chunks' runs by tile (a counting sort over the runs, stable: chunk order).
    pub fn gather(&mut self, tiles: usize, chunks: &[ChunkBins]) {
        self.starts.clear();
        self.starts.resize(tiles + 1, 0);
        for &(tile, _) in chunks.iter().flat_map(|c| &c.runs) {
            self.starts[tile as usize + 1] += 1;
        }
        for t in 0..tiles {
            self.starts[t + 1] += self.starts[t];
        }
        self.next.clear();
        self.next.extend_from_slice(&self.starts[..tiles]);
        self.runs.clear();
        self.runs.resize(self.starts[tiles], (0, 0, 0));
        for (c, chunk) in chunks.iter().enumerate() {
            let mut start = 0;
            for &(tile, end) in &chunk.runs {
                let at = &mut self.next[tile as usize];
                self.runs[*at] = (c as u32, start, end);
                *at += 1;
                start = end;
            }
        }
    }

    /// True when no triangle touches tile `t`.
    #[inline]
    pub fn is_empty(&self, t: usize) -> bool {
        self.starts[t] == self.starts[t + 1]
    }

    /// Tile `t`'s triangles, as runs of ids for [`binned`], in API order.
    #[inline]
    pub fn list<'a>(&'a self, t: usize, chunks: &'a [ChunkBins]) -> impl Iterator<Item = &'a [u32]> + 'a {
        self.runs[self.starts[t]..self.starts[t + 1]]
            .iter()
            .map(move |&(c, start, end)| &chunks[c as usize].ids[start as usize..end as usize])
    }
}

/// The id of triangle `i` of setup chunk `c`, as bins hold it ([`binned`] reads it back).
#[inline(always)]
pub fn bin_id(c: usize, i: usize) -> u32 {
    ((c as u32) << CHUNK_BITS) | i as u32
}

/// The triangle a bin's id names.
#[inline(always)]
pub fn binned<V>(chunks: &[Vec<SetupTriangle<V>>], id: u32) -> &SetupTriangle<V> {
    &chunks[(id >> CHUNK_BITS) as usize][(id & ((1 << CHUNK_BITS) - 1)) as usize]
}

/// Calls `span(y, x0, x1)` for every row of `rect` the triangle covers, with `[x0, x1)` its
/// covered pixels in that row, bottom row first.
///
/// Below the middle vertex the two-edge side is bounded by its lower edge, above it by its upper
/// one (see [`RowWalk`]), so each row steps two edge walks, not one per edge.
#[inline]
pub fn spans<V>(tri: &SetupTriangle<V>, rect: [i32; 4], mut span: impl FnMut(i32, i32, i32)) {
    let x_lo = tri.bbox[0].max(rect[0]) as i64;
    let x_hi = tri.bbox[2].min(rect[2]) as i64;
    let y_lo = tri.bbox[1].max(rect[1]);
    let y_hi = tri.bbox[3].min(rect[3]);
    if x_lo >= x_hi || y_lo >= y_hi {
        return;
    }
    let w = &tri.walk;
    let mut sides = w.sides;
    // The walks start at the triangle's first row; a tile above it starts further up. The lower
    // edge is needed up to the split row (inclusive: that row is bounded by both); above it,
    // the upper edge starts at the split row.
    if y_lo > tri.bbox[1] {
        let rows = (y_lo - tri.bbox[1]) as i64;
        sides[1 - w.two].advance(rows);
        if y_lo <= w.split {
            sides[w.two].advance(rows);
        }
    }
    let mut upper = w.upper;
    if y_lo > w.split {
        upper.advance((y_lo - w.split) as i64);
        sides[w.two] = upper;
    }
    for y in y_lo..y_hi {
        let (mut lo, mut hi) = (x_lo, x_hi);
        if y == w.split {
            // The upper edge takes over; this row is bounded by both (a centre exactly on the
            // middle vertex needs both fill-rule biases). Taken once per triangle.
            let lower = sides[w.two].q;
            (lo, hi) = if w.two == 0 {
                (lo.max(-lower), hi)
            } else {
                (lo, hi.min(lower + 1))
            };
            sides[w.two] = upper;
        }
        // Branch-free: one edge bounds each side.
        let [l, r] = &mut sides;
        let lo = lo.max(-l.q);
        let hi = hi.min(r.q + 1);
        l.step();
        r.step();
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
    const NONE: EdgeWalk = EdgeWalk {
        q: 1 << 40,
        rem: 0,
        d: 1,
        dq: 0,
        dr: 0,
    };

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

/// A triangle's edges as the rasterizer walks them: per row, the edge bounding the span on the
/// left (`∂E/∂X > 0`) and the one on the right (`∂E/∂X < 0`). Horizontal edges bound rows, not
/// columns: setup folds them into the bounding box.
///
/// A triangle has three edges, so one side has two: they meet at the middle vertex `M`, and
/// below `M` only the lower one can bind, above it only the upper one. (Proof: with both edges'
/// functions zero at `M`, the points inside the lower edge but outside the upper one form the
/// wedge between the upper edge's ray from `M` and the lower edge's extension beyond `M`; both
/// rays point up, so the wedge lies above `M`, touching its row only at `M`; the mirror argument
/// holds above `M`. Pixel centres give integer edge values, so the fill-rule bias of one unit
/// changes nothing away from `M`.)
/// The row of `M`, when a centre row passes through it, is bounded by both.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RowWalk {
    /// Left and right bounds from row `bbox[1]`.
    sides: [EdgeWalk; 2],
    /// Which side (0 left, 1 right) has two edges.
    two: usize,
    /// That side's upper edge, from row `split`.
    upper: EdgeWalk,
    /// The first row whose centres are at or above the middle vertex, within the row range
    /// (its end when no side has two edges, or the upper edge binds no row).
    split: i32,
}

impl RowWalk {
    /// Prepares the walk of a triangle's `edges` over the pixel rows `bbox[1] .. bbox[3]`, first
    /// cutting those rows to the ones a horizontal edge allows (`b·cy + c ≥ 0`). Edge `k` runs
    /// between vertices `k+1` and `k+2` (mod 3), whose snapped `y` are `ys`. Returns the walk
    /// and the cut row range, or `None` when no row is left. Done once per triangle, at setup
    /// (inlined there, so the walk is built in place rather than returned and copied).
    #[inline(always)]
    pub fn new(edges: &[Edge; 3], ys: [i64; 3], rows: [i32; 2]) -> Option<(RowWalk, [i32; 2])> {
        let [mut y0, mut y1] = rows.map(i64::from);
        for e in edges {
            if e.a != 0 {
                continue;
            }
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
        // The sloped edges of each side; a side without one (no triangle has that) never binds.
        let mut side: [[usize; 2]; 2] = [[3; 2]; 2];
        let mut count = [0; 2];
        for (k, e) in edges.iter().enumerate() {
            if e.a == 0 {
                continue;
            }
            let s = usize::from(e.a < 0);
            if count[s] == 2 {
                // Three edges facing one way enclose nothing.
                return None;
            }
            side[s][count[s]] = k;
            count[s] += 1;
        }
        let walk_of = |k: usize, cy: i64| {
            if k < 3 {
                EdgeWalk::new(&edges[k], cy)
            } else {
                EdgeWalk::NONE
            }
        };
        let two = usize::from(count[1] == 2);
        let (mut lower, mut upper) = (side[two][0], side[two][1]);
        let mut split = y1;
        if count[two] == 2 {
            // The two edges share the vertex neither leaves out; edge `i` joins it to vertex `j`.
            let (i, j) = (lower, upper);
            let my = ys[3 - i - j];
            if ys[j] > my {
                (lower, upper) = (j, i);
            }
            // ceil((my - HALF) / ONE): the first row with centres at or above M.
            split = ((my - HALF + ONE - 1) >> SUBPIXEL_BITS).clamp(y0, y1);
        }
        let (left, right) = if two == 0 {
            (lower, side[1][0])
        } else {
            (side[0][0], lower)
        };
        let walk = RowWalk {
            sides: [walk_of(left, cy), walk_of(right, cy)],
            two,
            upper: if split < y1 {
                walk_of(upper, split * ONE + HALF)
            } else {
                EdgeWalk::NONE
            },
            split: split as i32,
        };
        Some((walk, [y0 as i32, y1 as i32]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::{Plane, SetupTriangle};

    fn tri(edges: [Edge; 3], ys: [i64; 3], bbox: [i32; 4]) -> SetupTriangle<()> {
        let none = RowWalk {
            sides: [EdgeWalk::NONE; 2],
            two: 0,
            upper: EdgeWalk::NONE,
            split: bbox[1],
        };
        let (walk, rows) = RowWalk::new(&edges, ys, [bbox[1], bbox[3]]).unwrap_or((none, [bbox[1], bbox[1]]));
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

    /// The edges of the counter-clockwise triangle `v` (snapped units) as setup builds them,
    /// with fill-rule biases `bias` (edge `k` runs from vertex `k+1` to `k+2`).
    fn edges_of(v: [(i64, i64); 3], bias: [i64; 3]) -> [Edge; 3] {
        std::array::from_fn(|k| {
            let (p, q) = (v[(k + 1) % 3], v[(k + 2) % 3]);
            let (a, b) = (p.1 - q.1, q.0 - p.0);
            Edge {
                a,
                b,
                c: -(a * p.0 + b * p.1) - bias[k],
            }
        })
    }

    /// Spans against testing every centre, on random triangles (thin slivers, vertices on pixel
    /// centres, horizontal edges, every bias combination) and on tiles that start above the
    /// first row, at the middle vertex's row or between (where walks are advanced, not stepped).
    #[test]
    fn span_bounds_match_per_pixel_tests() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move |n: i64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % (2 * n as u64 + 1)) as i64 - n
        };
        let mut checked = 0;
        for k in 0..3000 {
            // Vertices around the 64×64 block: anywhere, or on pixel centres (where the middle
            // vertex's row is a centre row), some pairs sharing a y (horizontal edges), some
            // nearly collinear.
            let mut v: [(i64, i64); 3] =
                std::array::from_fn(|_| (next(40 * ONE) + 32 * ONE, next(40 * ONE) + 32 * ONE));
            if k % 3 == 0 {
                v = v.map(|(x, y)| ((x & !(ONE - 1)) + HALF, (y & !(ONE - 1)) + HALF));
            }
            if k % 7 == 0 {
                v[1].1 = v[0].1;
            }
            if k % 5 == 0 {
                // A sliver: the third vertex just off the line through the other two.
                let t = next(ONE) as f64 / ONE as f64;
                v[2] = (
                    v[0].0 + ((v[1].0 - v[0].0) as f64 * t) as i64 + next(2),
                    v[0].1 + ((v[1].1 - v[0].1) as f64 * t) as i64 + next(2),
                );
            }
            let area = (v[1].0 - v[0].0) * (v[2].1 - v[0].1) - (v[2].0 - v[0].0) * (v[1].1 - v[0].1);
            if area == 0 {
                continue;
            }
            if area < 0 {
                v.swap(1, 2);
            }
            let bias = [k & 1, (k >> 1) & 1, (k >> 2) & 1].map(|b| b as i64);
            let edges = edges_of(v, bias);
            let t = tri(edges, v.map(|v| v.1), [0, 0, 64, 64]);
            // Rows from the middle vertex's row (and one either side) up, and fixed cuts.
            let mut ys: Vec<i32> = v
                .iter()
                .flat_map(|&(_, y)| (-1..=1).map(move |d| ((y - HALF + ONE - 1) >> SUBPIXEL_BITS) as i32 + d))
                .filter(|y| (0..64).contains(y))
                .collect();
            ys.extend([0, 17, 40, 63]);
            for y0 in ys {
                let rect = [(y0 % 7) * (k % 2), y0, 64 - (y0 % 5), 64];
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
                        let in_rect = x >= rect[0] as usize
                            && x < rect[2] as usize
                            && y >= rect[1] as usize
                            && y < rect[3] as usize;
                        let inside = in_rect && edges.iter().all(|e| e.at(cx, cy) >= 0);
                        assert_eq!(
                            covered[y * 64 + x],
                            inside,
                            "pixel {x},{y} of {v:?} (bias {bias:?}) in {rect:?}"
                        );
                        checked += usize::from(inside);
                    }
                }
            }
        }
        assert!(checked > 1_000_000, "{checked} covered pixels checked");
    }

    /// The case the split row exists for: a centre exactly on the middle vertex, which only
    /// the lower edge's bias excludes.
    #[test]
    fn centre_on_the_middle_vertex_is_bounded_by_both_edges() {
        let c = |x: i64, y: i64| (x * ONE + HALF, y * ONE + HALF);
        // M = (0, 5) is the left vertex between (3, 10) above and (6, 0) below (pixel units).
        let v = [c(6, 0), c(3, 10), c(0, 5)];
        for bias in [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]] {
            let edges = edges_of(v, bias);
            let t = tri(edges, v.map(|v| v.1), [0, 0, 16, 16]);
            let mut hit = false;
            spans(&t, [0, 0, 16, 16], |y, x0, x1| hit |= y == 5 && (x0..x1).contains(&0));
            let inside = edges.iter().all(|e| e.at(HALF, 5 * ONE + HALF) >= 0);
            assert_eq!(hit, inside, "bias {bias:?}");
        }
    }

    #[test]
    fn floor_div_is_exact() {
        for (n, d) in [
            (7, 2),
            (-7, 2),
            (0, 5),
            (-1, 5),
            (5, 5),
            (-5, 5),
            (1 << 60, 3),
            (-(1 << 60) - 7, 256 * 1000),
            (123_456_789_012, 256),
        ] {
            let (q, r) = floor_div(n, d);
            assert_eq!((q, r), (n.div_euclid(d), n.rem_euclid(d)), "{n} / {d}");
        }
    }

    #[test]
    fn bins_keep_api_order_and_cover_the_bbox() {
        // Four tiles across, two up; a wide triangle over the first three of the bottom row and
        // a tall one over the edge between the first two columns, in both rows.
        let t = TILE as i32;
        let grid = TileGrid::new(3 * t as u32 + 8, t as u32 + 36);
        assert_eq!((grid.cols, grid.rows), (4, 2));
        let e = [Edge { a: 0, b: 0, c: 0 }; 3];
        let tris = vec![
            vec![tri(e, [0; 3], [10, 10, 2 * t + 22, 20])],
            vec![tri(e, [0; 3], [t - 4, 0, t + 6, t + 36])],
        ];
        let mut chunk_bins = [ChunkBins::default(), ChunkBins::default()];
        let mut counts = vec![0; grid.len()];
        for (c, b) in chunk_bins.iter_mut().enumerate() {
            bin_chunk(&grid, c, &tris[c], &mut counts, b);
        }
        let one = 1 << CHUNK_BITS;
        assert_eq!(binned(&tris, one).bbox, [t - 4, 0, t + 6, t + 36]);
        // Each tile's list: the chunks' lists in order, as ids of chunk 0 or 1.
        let mut gathered = TileBins::default();
        gathered.gather(grid.len(), &chunk_bins);
        let bins: Vec<Vec<u32>> = (0..grid.len())
            .map(|k| {
                gathered
                    .list(k, &chunk_bins)
                    .flatten()
                    .map(|&id| u32::from(id >= one))
                    .collect()
            })
            .collect();
        assert_eq!(bins[0], vec![0, 1]);
        assert_eq!(bins[1], vec![0, 1]);
        assert_eq!(bins[2], vec![0]);
        assert_eq!(bins[grid.cols + 1], vec![1]);
        assert!(bins[3].is_empty());
        assert!(gathered.is_empty(3) && !gathered.is_empty(0));
    }

    #[test]
    fn bins_equal_a_filter_of_every_triangle_by_tile() {
        // Many chunks of random boxes, small and large, over a 9 × 7 grid with ragged edges:
        // each tile's list is exactly the triangles whose box touches it, in API order.
        let t = TILE as i32;
        let (w, h) = (8 * t + 5, 6 * t + 77);
        let grid = TileGrid::new(w as u32, h as u32);
        let e = [Edge { a: 0, b: 0, c: 0 }; 3];
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move |n: i32| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % n as u64) as i32
        };
        let chunks: Vec<Vec<SetupTriangle<()>>> = (0..37)
            .map(|_| {
                (0..next(60))
                    .map(|_| {
                        let size = if next(8) == 0 { 4 * t } else { 40 };
                        let (x0, y0) = (next(w), next(h));
                        let (x1, y1) = ((x0 + 1 + next(size)).min(w), (y0 + 1 + next(size)).min(h));
                        tri(e, [0; 3], [x0, y0, x1, y1])
                    })
                    .collect()
            })
            .collect();
        let mut bins: Vec<ChunkBins> = (0..chunks.len()).map(|_| ChunkBins::default()).collect();
        let mut counts = vec![0; grid.len()];
        let mut gathered = TileBins::default();
        // Twice, so reused buffers are checked too.
        for _ in 0..2 {
            for (c, b) in bins.iter_mut().enumerate() {
                bin_chunk(&grid, c, &chunks[c], &mut counts, b);
            }
            assert!(counts.iter().all(|&n| n == 0));
            gathered.gather(grid.len(), &bins);
            for k in 0..grid.len() {
                let [rx0, ry0, rx1, ry1] = grid.rect(k);
                let want: Vec<u32> = (0..chunks.len())
                    .flat_map(|c| (0..chunks[c].len()).map(move |i| bin_id(c, i)))
                    .filter(|&id| {
                        let [x0, y0, x1, y1] = binned(&chunks, id).bbox;
                        x0 < rx1 && rx0 < x1 && y0 < ry1 && ry0 < y1
                    })
                    .collect();
                assert_eq!(
                    gathered.list(k, &bins).flatten().copied().collect::<Vec<_>>(),
                    want,
                    "tile {k}"
                );
                assert_eq!(gathered.is_empty(k), want.is_empty());
            }
        }
    }
}
