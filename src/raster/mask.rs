//! Small triangles' coverage as a bit mask: every pixel centre of the triangle's box tested
//! against the three edge functions at setup, eight centres of a row at a time.
//!
//! A triangle whose snapped vertices span less than [`MASK_SIZE`] pixels each way has at most
//! `MASK_SIZE × MASK_SIZE` centres in its box. Testing each of them costs less than preparing
//! the edge walks of [`RowWalk`](super::RowWalk) (six exact divisions), and a triangle that
//! covers none of them is known to draw nothing before its planes are set up. It is the same
//! rule: a centre is covered when all three edge functions, with their fill-rule bias, are
//! `≥ 0` there, in exact integers.
//!
//! The integer range: every vertex lies within `MASK_SIZE` pixels of the others, so an edge's
//! `a` and `b` are below `MASK_SIZE·ONE = 2^11`. Every centre tested, the eight columns of a row
//! past the box's width included, lies less than `MASK_SIZE·ONE` from each vertex in x and in y,
//! so an edge's value there is below `2·2^11·2^11 = 2^23` in magnitude (one row's step more
//! after the last row): exact in `i32`, and in the `f32` lanes that test them.

use glam::Vec4;

use crate::setup::{Edge, HALF, ONE};

/// The most pixels a triangle may span each way to be set up as a mask.
pub const MASK_SIZE: i64 = 8;

/// Whether the snapped vertices `(xs, ys)` span less than [`MASK_SIZE`] pixels each way.
#[inline(always)]
pub fn fits_mask(xs: [i64; 3], ys: [i64; 3]) -> bool {
    let extent = |v: [i64; 3]| v[0].max(v[1]).max(v[2]) - v[0].min(v[1]).min(v[2]);
    extent(xs) < MASK_SIZE * ONE && extent(ys) < MASK_SIZE * ONE
}

/// The covered centres of `bbox` (at most `MASK_SIZE` wide and tall, within the extent
/// [`fits_mask`] allows): bit `8·j + i` is the centre of pixel `(bbox[0] + i, bbox[1] + j)`.
#[inline(always)]
pub fn covered(edges: &[Edge; 3], bbox: [i32; 4]) -> u64 {
    let (ox, oy) = (i64::from(bbox[0]) * ONE + HALF, i64::from(bbox[1]) * ONE + HALF);
    let (w, h) = (bbox[2] - bbox[0], bbox[3] - bbox[1]);
    debug_assert!((1..=MASK_SIZE as i32).contains(&w) && (1..=MASK_SIZE as i32).contains(&h));
    // Each edge at the box's first centre, and its steps per column and per row. Written out:
    // as `edges.map(…)` they were compiled out of line.
    let [e0, e1, e2] = edges;
    let steps = EdgeSteps {
        start: [e0.at(ox, oy) as i32, e1.at(ox, oy) as i32, e2.at(ox, oy) as i32],
        right: [(e0.a * ONE) as i32, (e1.a * ONE) as i32, (e2.a * ONE) as i32],
        up: [(e0.b * ONE) as i32, (e1.b * ONE) as i32, (e2.b * ONE) as i32],
    };
    rows(&steps, h as u32) & (((1u64 << w) - 1) * 0x0101_0101_0101_0101)
}

/// Three edge functions over a box of centres: their values at its first centre, and their
/// steps per column and per row.
#[derive(Clone, Copy, Debug)]
struct EdgeSteps {
    start: [i32; 3],
    right: [i32; 3],
    up: [i32; 3],
}

/// The covered centres of the first `h` rows of eight, as [`covered`] returns them: where the
/// least of the three edge values is not negative. In SIMD lanes, a row's eight centres in
/// two registers per edge, as `f32`: every value is an integer below `2^24` in magnitude (see
/// the module's range), so each is exact and no sum is `-0`.
#[inline(always)]
fn rows(e: &EdgeSteps, h: u32) -> u64 {
    // `start + right·i` for columns `i` 0 to 3, and four columns on: exact, as every value.
    let lanes = |k: usize| {
        let (s, r) = (Vec4::splat(e.start[k] as f32), Vec4::splat(e.right[k] as f32));
        let lo = s + r * Vec4::new(0.0, 1.0, 2.0, 3.0);
        (lo, lo + r * 4.0)
    };
    let [(l0, h0), (l1, h1), (l2, h2)] = [lanes(0), lanes(1), lanes(2)];
    let (mut lo, mut hi) = ([l0, l1, l2], [h0, h1, h2]);
    let splat = |k: usize| Vec4::splat(e.up[k] as f32);
    let up = [splat(0), splat(1), splat(2)];
    let mut mask = 0;
    for j in 0..h {
        let outside = |v: [Vec4; 3]| v[0].min(v[1]).min(v[2]).is_negative_bitmask();
        mask |= u64::from(!(outside(lo) | (outside(hi) << 4)) as u8) << (8 * j);
        for k in 0..3 {
            lo[k] += up[k];
            hi[k] += up[k];
        }
    }
    mask
}

/// [`rows`] one centre at a time: the reference the SIMD form is tested against.
#[cfg(test)]
fn rows_scalar(e: &EdgeSteps, h: u32) -> u64 {
    let mut mask = 0;
    for j in 0..h as i32 {
        for i in 0..8 {
            let value = |k: usize| e.start[k] + e.right[k] * i + e.up[k] * j;
            if (value(0) | value(1) | value(2)) >= 0 {
                mask |= 1u64 << (8 * j + i);
            }
        }
    }
    mask
}

/// The rows of a mask within `[x_lo, x_hi) × [y_lo, y_hi)` (pixels; the mask's first centre
/// is pixel `(x0, y0)`): its bits there, row `y_lo` first.
#[inline(always)]
pub fn clipped(mask: u64, (x0, y0): (i32, i32), [x_lo, y_lo, x_hi, y_hi]: [i32; 4]) -> u64 {
    if x_lo >= x_hi || y_lo >= y_hi {
        return 0;
    }
    let (i0, i1) = ((x_lo - x0) as u32, (x_hi - x0) as u32);
    let columns = ((1u64 << i1) - 1) & !((1u64 << i0) - 1);
    let rows = (y_hi - y_lo) as u32;
    let below = if rows >= 8 { u64::MAX } else { (1u64 << (8 * rows)) - 1 };
    (mask >> (8 * (y_lo - y0))) & below & (columns * 0x0101_0101_0101_0101)
}

/// The next row of a clipped mask: `(row offset, first column, end column)` of the lowest
/// row with covered centres, which is taken out of `bits`.
#[inline(always)]
pub fn next_row(bits: &mut u64) -> Option<(u32, u32, u32)> {
    if *bits == 0 {
        return None;
    }
    let j = bits.trailing_zeros() / 8;
    let row = (*bits >> (8 * j)) as u8;
    *bits &= !(0xff << (8 * j));
    // Covered centres of a row are contiguous: the triangle is convex.
    Some((j, row.trailing_zeros(), 8 - row.leading_zeros()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The SIMD rows against one centre at a time, on random edge values and steps within
    /// the range small triangles give (and at its ends).
    #[test]
    fn rows_in_lanes_are_rows_one_centre_at_a_time() {
        let mut bits = crate::xorshift(0x853c_49e6_748f_ea9b);
        let mut next = move |n: i32| (bits() % (2 * n as u64 + 1)) as i32 - n;
        let (steps, values) = ((MASK_SIZE * ONE) as i32, 1 << 23);
        for k in 0..100_000 {
            let pick = |n: i32, r: i32| match k % 4 {
                0 => [-n, 0, n][(r.unsigned_abs() % 3) as usize],
                1 => r % 3,
                _ => r,
            };
            let e = EdgeSteps {
                start: std::array::from_fn(|_| pick(values, next(values))),
                right: std::array::from_fn(|_| pick(steps, next(steps))),
                up: std::array::from_fn(|_| pick(steps, next(steps))),
            };
            let h = 1 + (k % 8) as u32;
            assert_eq!(rows(&e, h), rows_scalar(&e, h), "{e:?}, {h} rows");
        }
    }
}
