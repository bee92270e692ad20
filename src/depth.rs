//! The depth test (GL 4.6 §17.3.4): keep a fragment only if it is nearer than what is stored.
//!
//! Input: the fragment's window depth, the stored depth, the depth state. Output: pass or fail,
//! and the stored depth updated when the fragment passes and depth writes are on. Window depth is
//! clamped to the depth range before the test, as GL does for every depth buffer (§15.2.3).

use crate::state::DepthState;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::CompareFunc;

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
                let st = DepthState { test: true, func, write: true };
                assert_eq!(test_and_write(&st, z, &mut stored), e, "{func:?} {z}");
                assert_eq!(stored, if e { z } else { 0.5 });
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
    fn clamp_handles_nan() {
        assert_eq!(clamp_to_range(f32::NAN, 0.0, 1.0), 0.0);
        assert_eq!(clamp_to_range(1.5, 0.0, 1.0), 1.0);
        assert_eq!(clamp_to_range(-0.5, 0.0, 1.0), 0.0);
    }
}
