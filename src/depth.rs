//! The depth test (GL 4.6 §17.3.4): keep a fragment only if it is nearer than what is stored.
//!
//! Input: the fragment's window depth, the stored depth, the depth state. Output: pass or fail,
//! and the stored depth updated when the fragment passes and depth writes are on. Window depth is
//! clamped to the depth range before the test, as GL does for every depth buffer (§15.2.3).

use crate::state::{CompareFunc, DepthState};
use glam::Vec4;

/// Tests `z` against `*stored`; on a pass with writes enabled, stores `z`.
#[inline(always)]
pub fn test_and_write(state: &DepthState, z: f32, stored: &mut f32) -> bool {
    let pass = state.func.passes(z, *stored);
    if pass && state.write {
        *stored = z;
    }
    pass
}

/// Clamps window depth to the depth range `[lo, hi]` (`lo ≤ hi`). NaN becomes `lo`.
#[inline(always)]
pub fn clamp_to_range(z: f32, lo: f32, hi: f32) -> f32 {
    // Comparisons rather than f32::max/min, whose NaN rules cost several instructions each in
    // the per-pixel loop (callgrind: 14% of a constant-colour draw); NaN fails `z > lo`.
    let z = if z > lo { z } else { lo };
    if z < hi { z } else { hi }
}

/// [`clamp_to_range`] on four depths at once, lane for lane the same results (NaN becomes
/// `lo`; `-0.0` against `lo = 0.0` gives `lo`).
#[inline(always)]
pub fn clamp_to_range4(z: Vec4, lo: f32, hi: f32) -> Vec4 {
    let (lo, hi) = (Vec4::splat(lo), Vec4::splat(hi));
    // SSE's `max`/`min` return their second operand unless the first is greater/smaller: the
    // comparisons of `clamp_to_range`, in one instruction each. Elsewhere glam's `max`/`min`
    // may pass NaN through (NEON) or order zeros differently (wasm), so compare and select.
    #[cfg(target_feature = "sse2")]
    {
        z.max(lo).min(hi)
    }
    #[cfg(not(target_feature = "sse2"))]
    {
        let z = Vec4::select(z.cmpgt(lo), z, lo);
        Vec4::select(z.cmplt(hi), z, hi)
    }
}

/// [`CompareFunc::passes`] for four fragments at once: bit `l` of the result is set where
/// lane `l` of `z` passes against lane `l` of `stored` (the same IEEE comparisons, NaN included).
#[inline(always)]
pub fn passes4(func: CompareFunc, z: Vec4, stored: Vec4) -> u32 {
    match func {
        CompareFunc::Never => 0,
        CompareFunc::Less => z.cmplt(stored).bitmask(),
        CompareFunc::Equal => z.cmpeq(stored).bitmask(),
        CompareFunc::LessEqual => z.cmple(stored).bitmask(),
        CompareFunc::Greater => z.cmpgt(stored).bitmask(),
        CompareFunc::NotEqual => z.cmpne(stored).bitmask(),
        CompareFunc::GreaterEqual => z.cmpge(stored).bitmask(),
        CompareFunc::Always => 0xF,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_compare_func() {
        let cases = [
            (CompareFunc::Never, [false, false, false]),
            (CompareFunc::Less, [true, false, false]),
            (CompareFunc::Equal, [false, true, false]),
            (CompareFunc::LessEqual, [true, true, false]),
            (CompareFunc::Greater, [false, false, true]),
            (CompareFunc::NotEqual, [true, false, true]),
            (CompareFunc::GreaterEqual, [false, true, true]),
            (CompareFunc::Always, [true, true, true]),
        ];
        for (func, expect) in cases {
            for (z, e) in [0.25f32, 0.5, 0.75].into_iter().zip(expect) {
                let mut stored = 0.5;
                let st = DepthState {
                    test: true,
                    func,
                    write: true,
                };
                assert_eq!(test_and_write(&st, z, &mut stored), e, "{func:?} {z}");
                assert_eq!(stored, if e { z } else { 0.5 });
            }
        }
    }

    /// The four-lane test against the scalar one, on values where IEEE comparisons differ
    /// from naive ones: NaN, signed zeros, infinities, neighbours.
    #[test]
    fn four_lane_test_matches_the_scalar_one() {
        let funcs = [
            CompareFunc::Never,
            CompareFunc::Less,
            CompareFunc::Equal,
            CompareFunc::LessEqual,
            CompareFunc::Greater,
            CompareFunc::NotEqual,
            CompareFunc::GreaterEqual,
            CompareFunc::Always,
        ];
        let values = [
            f32::NAN,
            -0.0,
            0.0,
            0.5,
            0.5f32.next_up(),
            1.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::MIN_POSITIVE,
            -1.0,
        ];
        for func in funcs {
            for (n, &a) in values.iter().enumerate() {
                // Each lane a different pair, so that a lane mix-up shows.
                let z: [f32; 4] = std::array::from_fn(|l| values[(n + l) % values.len()]);
                let stored: [f32; 4] = std::array::from_fn(|l| values[(n + 3 * l + 1) % values.len()]);
                let expect = (0..4)
                    .map(|l| u32::from(func.passes(z[l], stored[l])) << l)
                    .sum::<u32>();
                assert_eq!(
                    passes4(func, Vec4::from_array(z), Vec4::from_array(stored)),
                    expect,
                    "{func:?} {z:?} {stored:?}"
                );
                assert_eq!(
                    passes4(func, Vec4::splat(a), Vec4::splat(a)),
                    if func.passes(a, a) { 0xF } else { 0 },
                    "{func:?} {a}"
                );
            }
        }
    }

    #[test]
    fn write_mask_keeps_the_buffer() {
        let mut stored = 0.5;
        assert!(test_and_write(&DepthState::LESS_READ_ONLY, 0.1, &mut stored));
        assert_eq!(stored, 0.5);
    }

    #[test]
    fn four_lane_clamp_matches_the_scalar_one() {
        let values = [
            f32::NAN,
            -f32::NAN,
            -0.0,
            0.0,
            0.25,
            0.3,
            0.6,
            0.6f32.next_up(),
            1.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
            -1e30,
            1e-45,
        ];
        for (lo, hi) in [(0.0, 1.0), (0.3, 0.6), (-0.0, 0.0), (0.25, 0.25)] {
            for w in values.windows(4) {
                let got = clamp_to_range4(Vec4::from_slice(w), lo, hi).to_array();
                for l in 0..4 {
                    assert_eq!(
                        got[l].to_bits(),
                        clamp_to_range(w[l], lo, hi).to_bits(),
                        "{w:?} [{lo}, {hi}] lane {l}"
                    );
                }
            }
        }
    }

    #[test]
    fn clamp_handles_nan() {
        assert_eq!(clamp_to_range(f32::NAN, 0.0, 1.0), 0.0);
        assert_eq!(clamp_to_range(1.5, 0.0, 1.0), 1.0);
        assert_eq!(clamp_to_range(-0.5, 0.0, 1.0), 0.0);
    }
}
