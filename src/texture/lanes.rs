//! Four cube-map lookups at once: the sampler of `sampler.rs` in SIMD lanes, bit for bit.
//!
//! A lane-wide shader (four fragments at a time) hands the sampler four directions. On x86-64
//! the SSE2 level (part of every x86-64 CPU, so no run-time test is needed) does what the scalar
//! sampler does, one lane per direction:
//! 1. **face selection** with compares and bit selects instead of branches: the same tie rule,
//!    the same face table, `½/|ma|` by one exact division, `s, t` clamped to `[0, 1]`;
//! 2. **coordinates**: `u = s·W − ½` and `floor(u)` (truncation, then one compare: exact on the
//!    bilinear range), `α = u − floor(u)`; for `NEAREST`, `min(trunc(s·W), W − 1)`;
//! 3. **fetch and filter** per lane from the faces stored with borders (`padded.rs`), so the
//!    2×2 footprint is four reads at fixed offsets even across a seam or a corner, then the
//!    scalar sampler's lerps in its order.
//!
//! A lane whose direction the scalar sampler treats specially (zero, NaN or infinite
//! components, or so small that `½/|ma|` overflows) is sampled by the scalar sampler itself.
//! No fused multiply-add, no approximate reciprocal, and `MINPS`/`MAXPS` with their operands in
//! the order that reproduces `f32::clamp` on `±0`: tests compare the two paths over millions of
//! adversarial directions at each level.
//!
//! This is the one module of the texture unit with `unsafe`: calling the `#[target_feature]`
//! kernel, which the dispatch does only where the feature is present.

use glam::{Vec3, Vec4};

use super::sampler::{CubeSampler, Filter};
use super::select::FaceTie;

/// Which implementation of four-lane lookups a sampler uses. All give the same bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SimdLevel {
    /// Four calls of the scalar sampler.
    Scalar,
    /// SSE2 lanes (x86-64 only).
    Sse2,
}

impl SimdLevel {
    /// The best level this CPU has.
    pub fn best() -> SimdLevel {
        if cfg!(target_arch = "x86_64") {
            SimdLevel::Sse2
        } else {
            SimdLevel::Scalar
        }
    }

    /// The level `PRISM_SIMD` names (`scalar` or `sse2`), if this CPU has it; else the best.
    pub fn from_env() -> SimdLevel {
        match std::env::var("PRISM_SIMD").as_deref() {
            Ok("scalar") => SimdLevel::Scalar,
            _ => SimdLevel::best(),
        }
    }

    /// Every level this CPU has, the scalar one first.
    pub fn available() -> Vec<SimdLevel> {
        let mut levels = vec![SimdLevel::Scalar];
        if SimdLevel::best() == SimdLevel::Sse2 {
            levels.push(SimdLevel::Sse2);
        }
        levels
    }

    /// The name `PRISM_SIMD` takes.
    pub fn name(self) -> &'static str {
        match self {
            SimdLevel::Scalar => "scalar",
            SimdLevel::Sse2 => "sse2",
        }
    }
}

impl CubeSampler<'_> {
    /// `texture` of four directions: the same four values as four calls.
    #[inline]
    pub(crate) fn texture_lanes(&self, dirs: [Vec3; 4]) -> [Vec4; 4] {
        match self.level {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: SSE2 is part of the x86-64 baseline, so the kernel's target feature is
            // present on every CPU this code runs on.
            SimdLevel::Sse2 => unsafe { sse2::sample4(self, dirs) },
            _ => dirs.map(|d| self.scalar_texture(d)),
        }
    }
}

#[cfg(target_arch = "x86_64")]
mod sse2 {
    use std::arch::x86_64::*;

    use glam::{Vec3, Vec4};

    use super::{CubeSampler, FaceTie, Filter};

    /// The four lanes of an `__m128` as floats.
    #[inline(always)]
    fn floats(v: __m128) -> [f32; 4] {
        Vec4::from(v).to_array()
    }

    /// The four lanes of an `__m128i` as integers.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn ints(v: __m128i) -> [i32; 4] {
        floats(_mm_castsi128_ps(v)).map(|f| f.to_bits() as i32)
    }

    /// `mask ? a : b`, lane by lane.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn select(mask: __m128, a: __m128, b: __m128) -> __m128 {
        _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b))
    }

    /// `mask ? a : b` for integer lanes.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn select_i(mask: __m128, a: __m128i, b: __m128i) -> __m128i {
        let m = _mm_castps_si128(mask);
        _mm_or_si128(_mm_and_si128(m, a), _mm_andnot_si128(m, b))
    }

    /// All-ones in the lanes whose value is finite.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn finite(abs: __m128) -> __m128 {
        _mm_castsi128_ps(_mm_cmplt_epi32(_mm_castps_si128(abs), _mm_set1_epi32(0x7f80_0000)))
    }

    /// `floor(u)` for `u` in `[-½, 2^22)`: truncation toward zero, one less where that rounded up.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn floor(u: __m128) -> __m128i {
        let i = _mm_cvttps_epi32(u);
        let above = _mm_castps_si128(_mm_cmpgt_ps(_mm_cvtepi32_ps(i), u));
        _mm_add_epi32(i, above)
    }

    /// The scalar `(x * size - 0.5)` split into `(floor, fraction)`.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn bilinear(s: __m128, size: __m128) -> (__m128i, __m128) {
        let u = _mm_sub_ps(_mm_mul_ps(s, size), _mm_set1_ps(0.5));
        let i0 = floor(u);
        (i0, _mm_sub_ps(u, _mm_cvtepi32_ps(i0)))
    }

    /// Four lookups; see the module's documentation for what each step matches.
    #[target_feature(enable = "sse2")]
    pub(super) fn sample4(sampler: &CubeSampler<'_>, dirs: [Vec3; 4]) -> [Vec4; 4] {
        let lane = |c: usize| _mm_setr_ps(dirs[0][c], dirs[1][c], dirs[2][c], dirs[3][c]);
        let (x, y, z) = (lane(0), lane(1), lane(2));
        let sign = _mm_set1_ps(-0.0);
        let (ax, ay, az) = (_mm_andnot_ps(sign, x), _mm_andnot_ps(sign, y), _mm_andnot_ps(sign, z));
        let neg = |v: __m128| _mm_xor_ps(v, sign);
        let all_finite = _mm_and_ps(_mm_and_ps(finite(ax), finite(ay)), finite(az));

        // 1. The major axis under the tie rule (only finite lanes are kept, so no NaN here).
        let (is_x, is_y) = match sampler.tie {
            FaceTie::PreferZ => {
                let is_z = _mm_cmpge_ps(az, _mm_max_ps(ax, ay));
                let is_x = _mm_andnot_ps(is_z, _mm_cmpgt_ps(ax, ay));
                (is_x, _mm_andnot_ps(_mm_or_ps(is_z, is_x), all_ones()))
            }
            FaceTie::PreferX => {
                let is_x = _mm_and_ps(_mm_cmpge_ps(ax, ay), _mm_cmpge_ps(ax, az));
                (is_x, _mm_andnot_ps(is_x, _mm_cmpge_ps(ay, az)))
            }
        };
        let zero = _mm_setzero_ps();
        let (pos_x, pos_y, pos_z) = (_mm_cmpgt_ps(x, zero), _mm_cmpgt_ps(y, zero), _mm_cmpgt_ps(z, zero));
        // The face table: +X (−z, −y), −X (z, −y), +Y (x, z), −Y (x, −z), +Z (x, −y), −Z (−x, −y).
        let sc_x = select(pos_x, neg(z), z);
        let sc_z = select(pos_z, x, neg(x));
        let sc = select(is_x, sc_x, select(is_y, x, sc_z));
        let tc = select(is_y, select(pos_y, z, neg(z)), neg(y));
        let ma = select(is_x, ax, select(is_y, ay, az));
        // Face index: 2·axis + (negative ? 1 : 0); a compare's all-ones is −1.
        let face_of = |base: i32, pos: __m128| _mm_add_epi32(_mm_set1_epi32(base), _mm_castps_si128(pos));
        let face = select_i(
            is_x,
            face_of(1, pos_x),
            select_i(is_y, face_of(3, pos_y), face_of(5, pos_z)),
        );

        // GL's (sc/|ma| + 1)/2 as sc·(½/|ma|) + ½, clamped to [0, 1] as `f32::clamp` does.
        let half_inv = _mm_div_ps(_mm_set1_ps(0.5), ma);
        let special = _mm_andnot_ps(_mm_and_ps(all_finite, finite(half_inv)), all_ones());
        let one = _mm_set1_ps(1.0);
        let clamp = |v: __m128| _mm_max_ps(zero, _mm_min_ps(one, v));
        let half = _mm_set1_ps(0.5);
        // Special lanes are sampled by the scalar sampler below; here they read texel (0, 0).
        let s = _mm_andnot_ps(special, clamp(_mm_add_ps(_mm_mul_ps(sc, half_inv), half)));
        let t = _mm_andnot_ps(special, clamp(_mm_add_ps(_mm_mul_ps(tc, half_inv), half)));

        let map = sampler.map;
        let size = map.size() as i32;
        let n = _mm_set1_ps(size as f32);
        let padded = map.padded(sampler.seamless);
        let face = ints(face);
        let mut out = [Vec4::ZERO; 4];
        if sampler.filter == Filter::Nearest {
            // 2. min(trunc(s·W), W − 1), then 3. one read.
            let last = _mm_set1_epi32(size - 1);
            let coord = |s: __m128| {
                let i = _mm_cvttps_epi32(_mm_mul_ps(s, n));
                let past = _mm_castsi128_ps(_mm_cmpgt_epi32(i, last));
                ints(select_i(past, last, i))
            };
            let (i, j) = (coord(s), coord(t));
            for l in 0..4 {
                let k = padded.index(face[l] as usize, i[l], j[l]);
                out[l] = padded.texels.get(k).copied().unwrap_or(Vec4::ZERO);
            }
        } else {
            // 2. The bilinear quad's origin and weights, then 3. four reads and the lerps.
            let ((i0, a), (j0, b)) = (bilinear(s, n), bilinear(t, n));
            let (i0, j0) = (ints(i0), ints(j0));
            let (a, b) = (floats(a), floats(b));
            let row = padded.stride;
            for l in 0..4 {
                let k = padded.index(face[l] as usize, i0[l], j0[l]);
                if let Some(q) = padded.texels.get(k..k + row + 2) {
                    let (t00, t10, t01, t11) = (q[0], q[1], q[row], q[row + 1]);
                    let (a, b) = (a[l], b[l]);
                    out[l] = (t00 * (1.0 - a) + t10 * a) * (1.0 - b) + (t01 * (1.0 - a) + t11 * a) * b;
                }
            }
        }
        let special = _mm_movemask_ps(special);
        if special != 0 {
            for l in 0..4 {
                if special & (1 << l) != 0 {
                    out[l] = sampler.scalar_texture(dirs[l]);
                }
            }
        }
        out
    }

    /// All lanes set.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn all_ones() -> __m128 {
        _mm_castsi128_ps(_mm_set1_epi32(-1))
    }
}
