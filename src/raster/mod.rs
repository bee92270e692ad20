//! Rasterization (GL 4.6 §14.6): which pixel centres a set-up triangle covers, tile by tile.
//!
//! Input: [`SetupTriangle`]s in API order. Output: for every screen tile, the list of triangles
//! that may touch it ([`bin_chunk`], [`TileBins`]), and for a triangle inside a tile, its
//! covered pixels row by row as spans ([`spans`]).
//!
//! A pixel is covered when its centre `(x+½, y+½)` satisfies all three edge functions, evaluated
//! exactly in integers, so coverage is decided by the same rule everywhere and two triangles
//! sharing an edge cover each centre on it exactly once. Per row the three inequalities are
//! linear in `x`, so each bounds `x` from one side: the span is their intersection, found with
//! one exact integer division per edge and row instead of a test per pixel. A small triangle's
//! centres are tested one by one instead, at setup, into a bit mask ([`Coverage::Mask`]).
//!
//! Tiles are the unit of parallel work: each tile is drawn by one thread, triangles in API order,
//! so the image is the one a sequential renderer makes, for any number of threads.

mod bins;
mod mask;
#[cfg(test)]
pub(crate) mod tests;

pub use bins::{CHUNK_BITS, ChunkBins, TILE, TileBins, TileGrid, bin_chunk, bin_id, binned, binned_in, chunk_of};
pub use mask::MASK_SIZE;

use crate::setup::{Edge, HALF, ONE, SUBPIXEL_BITS, SetupTriangle};

/// Calls `span(y, x0, x1)` for every row of `rect` the triangle covers, with `[x0, x1)` its
/// covered pixels in that row, bottom row first: the rows of [`Spans`].
#[inline]
pub fn spans<V>(tri: &SetupTriangle<V>, walks: &[RowWalk], rect: [i32; 4], mut span: impl FnMut(i32, i32, i32)) {
    for (y, x0, x1) in Spans::new(tri, walks, rect) {
        span(y, x0, x1);
    }
}

/// The rows of `rect` a triangle covers, as `(y, x0, x1)` with `[x0, x1)` the covered pixels
/// of row `y`, bottom row first (rows with none are skipped).
///
/// Below the middle vertex the two-edge side is bounded by its lower edge, above it by its upper
/// one (see [`RowWalk`]), so each row steps two edge walks, not one per edge.
pub struct Spans<'a> {
    rows: Rows<'a>,
    /// The next row, and the end of the rows.
    y: i32,
    y_hi: i32,
    /// The columns of `rect` within the triangle's box.
    x_lo: i64,
    x_hi: i64,
}

/// Where [`Spans`] takes its rows from: the edge walks, or a small triangle's mask.
enum Rows<'a> {
    Walk {
        walk: &'a RowWalk,
        sides: [EdgeWalk; 2],
        upper: EdgeWalk,
    },
    /// The mask's rows within the rectangle, row `y` of the spans first; the first column's
    /// pixel `x`.
    Mask { bits: u64, x: i32 },
}

impl<'a> Spans<'a> {
    /// The spans of `tri` within `rect`; `walks` are those of its setup chunk, which its
    /// coverage may name.
    #[inline(always)]
    pub fn new<V>(tri: &SetupTriangle<V>, walks: &'a [RowWalk], rect: [i32; 4]) -> Spans<'a> {
        let x_lo = tri.bbox[0].max(rect[0]) as i64;
        let x_hi = tri.bbox[2].min(rect[2]) as i64;
        let y_lo = tri.bbox[1].max(rect[1]);
        let mut y_hi = tri.bbox[3].min(rect[3]);
        if x_lo >= x_hi {
            y_hi = y_lo; // no column: no row either
        }
        let w = match tri.coverage {
            Coverage::Walk(k) => &walks[k as usize],
            Coverage::Mask(m) => {
                let cut = [x_lo as i32, y_lo, x_hi as i32, y_hi];
                return Spans {
                    rows: Rows::Mask {
                        bits: mask::clipped(m, (tri.bbox[0], tri.bbox[1]), cut),
                        x: tri.bbox[0],
                    },
                    y: y_lo,
                    y_hi,
                    x_lo,
                    x_hi,
                };
            }
        };
        let mut sides = w.sides;
        let mut upper = w.upper;
        if y_lo < y_hi {
            // The walks start at the triangle's first row; a tile above it starts further up. The
            // lower edge is needed up to the split row (inclusive: that row is bounded by both);
            // above it, the upper edge starts at the split row.
            if y_lo > tri.bbox[1] {
                let rows = (y_lo - tri.bbox[1]) as i64;
                sides[1 - w.two].advance(rows);
                if y_lo <= w.split {
                    sides[w.two].advance(rows);
                }
            }
            if y_lo > w.split {
                upper.advance((y_lo - w.split) as i64);
                sides[w.two] = upper;
            }
        }
        Spans {
            rows: Rows::Walk { walk: w, sides, upper },
            y: y_lo,
            y_hi,
            x_lo,
            x_hi,
        }
    }
}

impl Iterator for Spans<'_> {
    type Item = (i32, i32, i32);

    #[inline(always)]
    fn next(&mut self) -> Option<(i32, i32, i32)> {
        let (w, sides, upper) = match &mut self.rows {
            Rows::Walk { walk, sides, upper } => (*walk, sides, upper),
            Rows::Mask { bits, x } => {
                let (j, i0, i1) = mask::next_row(bits)?;
                return Some((self.y + j as i32, *x + i0 as i32, *x + i1 as i32));
            }
        };
        while self.y < self.y_hi {
            let y = self.y;
            self.y += 1;
            let (mut lo, mut hi) = (self.x_lo, self.x_hi);
            if y == w.split {
                // The upper edge takes over; this row is bounded by both (a centre exactly on the
                // middle vertex needs both fill-rule biases). Taken once per triangle.
                let lower = sides[w.two].q;
                (lo, hi) = if w.two == 0 {
                    (lo.max(-lower), hi)
                } else {
                    (lo, hi.min(lower + 1))
                };
                sides[w.two] = *upper;
            }
            // Branch-free: one edge bounds each side.
            let [l, r] = sides;
            let lo = lo.max(-l.q);
            let hi = hi.min(r.q + 1);
            l.step();
            r.step();
            if lo < hi {
                return Some((y, lo as i32, hi as i32));
            }
        }
        None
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
        EdgeWalk::from_value(e, e.a * HALF + e.b * cy + e.c)
    }

    /// The walk of a sloped edge `e` (`a ≠ 0`) whose function at pixel 0's point of the first
    /// row is `r`: its centre, or for the multisampled rows a sample's position.
    #[inline(always)]
    pub(crate) fn from_value(e: &Edge, r: i64) -> Self {
        let d = (e.a * ONE).abs();
        // One division for both quotients.
        let inv_d = 1.0 / d as f64;
        let (q, rem) = floor_div_by(r, d, inv_d);
        let (dq, dr) = floor_div_by(e.b * ONE, d, inv_d);
        EdgeWalk { q, rem, d, dq, dr }
    }

    /// `floor(r / d)` on the current row.
    #[inline(always)]
    pub(crate) fn quotient(&self) -> i64 {
        self.q
    }

    /// Moves to the next row up: `r += b·ONE`.
    #[inline(always)]
    pub(crate) fn step(&mut self) {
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
    /// Prepares the walk of a triangle's `edges` over the pixel rows `rows` (already cut to
    /// the ones its horizontal edges allow, [`cut_rows`]). Edge `k` runs between vertices `k+1`
    /// and `k+2` (mod 3), whose snapped `y` are `ys`. Returns `None` when the edges enclose
    /// nothing. Done once per triangle, at setup (inlined there, so the walk is built in place
    /// rather than returned and copied).
    #[inline(always)]
    pub fn new(edges: &[Edge; 3], ys: [i64; 3], rows: [i32; 2]) -> Option<RowWalk> {
        let [y0, y1] = rows.map(i64::from);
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
        Some(walk)
    }
}

/// The rows `rows[0] .. rows[1]` cut to the ones a triangle's horizontal edges allow
/// (`b·cy + c ≥ 0`), or `None` when none is left.
#[inline(always)]
pub fn cut_rows(edges: &[Edge; 3], rows: [i32; 2]) -> Option<[i32; 2]> {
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
    (y0 < y1).then_some([y0 as i32, y1 as i32])
}

/// How the rasterizer finds a set-up triangle's covered centres.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coverage {
    /// The edges walked row by row, from row `bbox[1]`: any triangle. The walk is kept beside
    /// the triangles of its setup chunk, this its index there (inline, it would make every
    /// set-up triangle 128 bytes larger, which the tiles read back).
    Walk(u32),
    /// A small triangle's covered centres, bit `8·j + i` for pixel `(bbox[0] + i, bbox[1] + j)`
    /// (`raster/mask.rs`).
    Mask(u64),
}

impl Coverage {
    /// No centre at all: a multisampled triangle's, whose samples are tested against its edges
    /// instead ([`crate::multisample::covered`]).
    pub const NONE: Coverage = Coverage::Mask(0);

    /// The coverage of a triangle with fill-rule biased `edges`, snapped vertices `(xs, ys)`
    /// (edge `k` between vertices `k+1` and `k+2`) and pixel box `bbox` of the centres inside
    /// them: a mask where the vertices lie within [`mask::MASK_SIZE`] pixels of each other,
    /// else the edge walks, pushed to `walks`. Returns it and the box cut to the rows its
    /// horizontal edges allow, or `None` when it covers no centre (for a mask, exactly; for a
    /// walk, when no row is left).
    #[inline(always)]
    pub fn new(
        edges: &[Edge; 3],
        (xs, ys): ([i64; 3], [i64; 3]),
        bbox: [i32; 4],
        walks: &mut Vec<RowWalk>,
    ) -> Option<(Coverage, [i32; 4])> {
        let [y0, y1] = cut_rows(edges, [bbox[1], bbox[3]])?;
        let bbox = [bbox[0], y0, bbox[2], y1];
        if mask::fits_mask(xs, ys) {
            let m = mask::covered(edges, bbox);
            return (m != 0).then_some((Coverage::Mask(m), bbox));
        }
        walks.push(RowWalk::new(edges, ys, [y0, y1])?);
        Some((Coverage::Walk((walks.len() - 1) as u32), bbox))
    }
}
