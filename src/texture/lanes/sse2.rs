//! The SSE2 kernel, `unsafe` only because the intrinsics are (SSE2 is in the x86-64 baseline).
//! Plain functions, not `#[target_feature]` ones, so that they can be `#[inline(always)]` into
//! the shader (a `#[target_feature]` kernel, which cannot be forced inline, was slower than the
//! scalar sampler although it ran 30 % fewer instructions).

use std::arch::x86_64::*;

use glam::{Vec3, Vec4};
use prism_shaders::lanes::{Vec3x8, map4};

use super::super::sampler::{CubeSampler, Filter};
use super::super::select::FaceTie;
use super::{pairs, quad, scalar_lanes};

/// The four lanes of an `__m128` as floats.
#[inline(always)]
fn floats(v: __m128) -> [f32; 4] {
    Vec4::from(v).to_array()
}

/// The four lanes of an `__m128i` as integers.
#[inline(always)]
unsafe fn ints(v: __m128i) -> [i32; 4] {
    map4(floats(_mm_castsi128_ps(v)), |f| f.to_bits() as i32)
}

/// `mask ? a : b`, lane by lane.
#[inline(always)]
unsafe fn select(mask: __m128, a: __m128, b: __m128) -> __m128 {
    _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b))
}

/// `mask ? a : b` for integer lanes.
#[inline(always)]
unsafe fn select_i(mask: __m128, a: __m128i, b: __m128i) -> __m128i {
    let m = _mm_castps_si128(mask);
    _mm_or_si128(_mm_and_si128(m, a), _mm_andnot_si128(m, b))
}

/// All-ones in the lanes whose value is finite.
#[inline(always)]
unsafe fn finite(abs: __m128) -> __m128 {
    _mm_castsi128_ps(_mm_cmplt_epi32(_mm_castps_si128(abs), _mm_set1_epi32(0x7f80_0000)))
}

/// `floor(u)` for `u` in `[-½, 2^22)`: truncation toward zero, one less where that rounded up.
#[inline(always)]
unsafe fn floor(u: __m128) -> __m128i {
    let i = _mm_cvttps_epi32(u);
    let above = _mm_castps_si128(_mm_cmpgt_ps(_mm_cvtepi32_ps(i), u));
    _mm_add_epi32(i, above)
}

/// The scalar `(x * size - 0.5)` split into `(floor, fraction)`.
#[inline(always)]
unsafe fn bilinear(s: __m128, size: __m128) -> (__m128i, __m128) {
    let u = _mm_sub_ps(_mm_mul_ps(s, size), _mm_set1_ps(0.5));
    let i0 = floor(u);
    (i0, _mm_sub_ps(u, _mm_cvtepi32_ps(i0)))
}

/// Four directions, component-major: their `x`, `y` and `z` lanes.
pub(super) type Dirs = (__m128, __m128, __m128);

/// Four directions into lanes.
#[inline(always)]
pub(super) unsafe fn dirs4([d0, d1, d2, d3]: [&Vec3; 4]) -> Dirs {
    (
        _mm_setr_ps(d0.x, d1.x, d2.x, d3.x),
        _mm_setr_ps(d0.y, d1.y, d2.y, d3.y),
        _mm_setr_ps(d0.z, d1.z, d2.z, d3.z),
    )
}

/// Lanes `h..h + 4` of eight component-major directions.
#[inline(always)]
pub(super) unsafe fn dirs_of(d: &Vec3x8, h: usize) -> Dirs {
    let lanes = |v: &[f32; 8]| _mm_loadu_ps(v[h..h + 4].as_ptr());
    (lanes(&d.x), lanes(&d.y), lanes(&d.z))
}

/// Lane `l`'s direction.
fn dir((x, y, z): Dirs, l: usize) -> Vec3 {
    Vec3::new(floats(x)[l], floats(y)[l], floats(z)[l])
}

/// Where four lookups read: steps 1 and 2 of the module's documentation.
struct Footprint {
    /// Per lane, the padded index of the nearest texel or of the bilinear quad's origin.
    ///
    /// A bilinear footprint lies in the padded faces: `k + stride + 1 < 6·stride²`. The face
    /// is 0..6 (its index is built from the axis masks), and `s, t` are in `[0, 1]` (the
    /// clamp; a special lane's are 0, and a finite `sc·(½/|ma|)` cannot be NaN since
    /// `|sc| ≤ |ma|`), so `u = s·W − ½` is in `[−½, W − ½]` (both ends exact for
    /// `W ≤ MAX_SIZE`) and the quad's origin `i, j` in `[−1, W − 1]`. Then `k + stride + 1`
    /// is at most `5·stride² + W·stride + W + stride + 1 = 6·stride² − 1`, with
    /// `stride = W + 2`.
    k: [usize; 4],
    /// The bilinear weights `α`, `β` (unused for `NEAREST`).
    a: __m128,
    b: __m128,
    /// Bit `l` set: lane `l` goes to the scalar sampler.
    special: i32,
}

/// Face selection and coordinates of four directions.
#[inline(always)]
unsafe fn footprint(sampler: &CubeSampler<'_>, dirs: Dirs) -> Footprint {
    let (face, s, t, special) = face_and_coords(sampler, dirs);
    let (k, a, b) = texels(sampler, face, s, t);
    Footprint {
        k,
        a,
        b,
        special: _mm_movemask_ps(special),
    }
}

/// Step 1, face selection: the face (as 0..6) of each direction, its `s, t` in `[0, 1]` and
/// the lanes the scalar sampler takes instead (all ones).
#[inline(always)]
unsafe fn face_and_coords(sampler: &CubeSampler<'_>, (x, y, z): Dirs) -> (__m128i, __m128, __m128, __m128) {
    let sign = _mm_set1_ps(-0.0);
    let (ax, ay, az) = (_mm_andnot_ps(sign, x), _mm_andnot_ps(sign, y), _mm_andnot_ps(sign, z));
    let all_finite = _mm_and_ps(_mm_and_ps(finite(ax), finite(ay)), finite(az));

    // The major axis under the tie rule (only finite lanes are kept, so no NaN here).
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
    // The face table, its negations as sign flips (what `-v` is):
    //   +X (−z, −y), −X (z, −y), +Y (x, z), −Y (x, −z), +Z (x, −y), −Z (−x, −y).
    let flip = |v: __m128, when: __m128| _mm_xor_ps(v, _mm_and_ps(when, sign));
    let not = |m: __m128| _mm_andnot_ps(m, all_ones());
    let sc_x = flip(z, pos_x);
    let sc_yz = flip(x, not(_mm_or_ps(is_y, pos_z)));
    let sc = select(is_x, sc_x, sc_yz);
    let tc = flip(select(is_y, z, y), not(_mm_and_ps(is_y, pos_y)));
    // |ma| is the largest magnitude whichever axis a tie picks.
    let ma = _mm_max_ps(_mm_max_ps(ax, ay), az);
    // Face index: 2·axis + (negative ? 1 : 0); a compare's all-ones is −1.
    let is_z = not(_mm_or_ps(is_x, is_y));
    let axis2 = _mm_sub_epi32(
        _mm_and_si128(_mm_castps_si128(is_y), _mm_set1_epi32(2)),
        _mm_and_si128(_mm_castps_si128(is_z), _mm_set1_epi32(-4)),
    );
    let positive = _mm_or_ps(
        _mm_and_ps(is_x, pos_x),
        _mm_or_ps(_mm_and_ps(is_y, pos_y), _mm_and_ps(is_z, pos_z)),
    );
    let face = _mm_add_epi32(_mm_add_epi32(axis2, _mm_set1_epi32(1)), _mm_castps_si128(positive));

    // GL's (sc/|ma| + 1)/2 as sc·(½/|ma|) + ½, clamped to [0, 1] as `f32::clamp` does.
    let half_inv = _mm_div_ps(_mm_set1_ps(0.5), ma);
    let special = _mm_andnot_ps(_mm_and_ps(all_finite, finite(half_inv)), all_ones());
    let one = _mm_set1_ps(1.0);
    let clamp = |v: __m128| _mm_max_ps(zero, _mm_min_ps(one, v));
    let half = _mm_set1_ps(0.5);
    // Special lanes are sampled by the scalar sampler; here they read texel (0, 0).
    let s = _mm_andnot_ps(special, clamp(_mm_add_ps(_mm_mul_ps(sc, half_inv), half)));
    let t = _mm_andnot_ps(special, clamp(_mm_add_ps(_mm_mul_ps(tc, half_inv), half)));
    (face, s, t, special)
}

/// Step 2, texel coordinates: each lane's padded index face·stride² + (j + 1)·stride + i + 1
/// of its footprint's first texel, and the bilinear weights (zero for `NEAREST`).
#[inline(always)]
unsafe fn texels(sampler: &CubeSampler<'_>, face: __m128i, s: __m128, t: __m128) -> ([usize; 4], __m128, __m128) {
    let zero = _mm_setzero_ps();
    let size = sampler.map.size() as i32;
    let n = _mm_set1_ps(size as f32);
    let stride = size + 2;
    let (i, j, a, b) = if sampler.filter == Filter::Nearest {
        // min(trunc(s·W), W − 1).
        let last = _mm_set1_epi32(size - 1);
        let coord = |s: __m128| {
            let i = _mm_cvttps_epi32(_mm_mul_ps(s, n));
            let past = _mm_castsi128_ps(_mm_cmpgt_epi32(i, last));
            select_i(past, last, i)
        };
        (coord(s), coord(t), zero, zero)
    } else {
        let ((i0, a), (j0, b)) = (bilinear(s, n), bilinear(t, n));
        (i0, j0, a, b)
    };
    // (j + 1)·stride + i + 1 in 32-bit lanes: `PMADDWD` multiplies the low 16 bits, exact
    // since j + 1 ≤ 16385 and stride ≤ 16386 (MAX_SIZE + 2); the product is below 2^31.
    let ones = _mm_set1_epi32(1);
    let within = _mm_add_epi32(
        _mm_madd_epi16(_mm_add_epi32(j, ones), _mm_set1_epi32(stride)),
        _mm_add_epi32(i, ones),
    );
    // Plus face·stride², in 32-bit lanes too: the sum is below 6·stride² < 2^31. SSE2 has no
    // 32-bit `PMULLD`; `PMULUDQ` multiplies the even lanes and then the odd ones into 64-bit
    // products, whose low halves are the products. (As `usize` arithmetic per lane the compiler
    // vectorized the four 64-bit products, about 27 instructions a call.)
    let face_len = _mm_set1_epi32(stride * stride);
    let even = _mm_mul_epu32(face, face_len);
    let odd = _mm_mul_epu32(_mm_srli_epi64::<32>(face), face_len);
    let base = _mm_unpacklo_epi32(
        _mm_shuffle_epi32::<0b00_00_10_00>(even),
        _mm_shuffle_epi32::<0b00_00_10_00>(odd),
    );
    let k = ints(_mm_add_epi32(base, within));
    (map4(k, |k| k as usize), a, b)
}

/// Four lookups of whole texels: the bilinear lerps per lane on RGBA, in the scalar order.
#[inline(always)]
pub(super) unsafe fn sample4(sampler: &CubeSampler<'_>, dirs: Dirs) -> [Vec4; 4] {
    let f = footprint(sampler, dirs);
    let padded = sampler.map.padded(sampler.seamless);
    let (texels, row) = (padded.texels(sampler.map), padded.stride);
    let mut out = [Vec4::ZERO; 4];
    if sampler.filter == Filter::Nearest {
        for (o, &k) in out.iter_mut().zip(&f.k) {
            *o = texels.get(k).copied().unwrap_or(Vec4::ZERO);
        }
    } else {
        let (a, b) = (floats(f.a), floats(f.b));
        for l in 0..4 {
            // SAFETY: a bilinear footprint lies in the padded faces (`Footprint::k`).
            let [&t00, &t10, &t01, &t11] = quad(texels, f.k[l], row);
            let (a, b) = (a[l], b[l]);
            out[l] = (t00 * (1.0 - a) + t10 * a) * (1.0 - b) + (t01 * (1.0 - a) + t11 * a) * b;
        }
    }
    scalar_lanes(&mut out, f.special, |l| sampler.scalar_texture(dir(dirs, l)));
    out
}

/// Four lookups of channel `c` (0..4) from its plane: each lane's footprint as two pairs of
/// neighbouring floats, the pairs of two lanes in one register and then split into the first
/// and the second of each, then one SIMD lerp for all four lookups, in the scalar order.
#[inline(always)]
pub(super) unsafe fn sample_channel4(sampler: &CubeSampler<'_>, dirs: Dirs, c: usize) -> [f32; 4] {
    let f = footprint(sampler, dirs);
    let padded = sampler.map.padded(sampler.seamless);
    let (plane, row) = (padded.plane(sampler.map, c & 3), padded.stride);
    let mut out = [0.0; 4];
    if sampler.filter == Filter::Nearest {
        for (o, &k) in out.iter_mut().zip(&f.k) {
            *o = plane.get(k).copied().unwrap_or(0.0);
        }
    } else {
        // SAFETY: a bilinear footprint lies in the padded faces (`Footprint::k`).
        let [p0, p1, p2, p3] = map4(f.k, |k| pairs(plane, k, row));
        // Row r's pairs of lanes 0, 1 and of lanes 2, 3, then their first and second floats:
        // the left and the right texels of the four footprints' row.
        let split = |r: usize| {
            let a = _mm_castsi128_ps(_mm_set_epi64x(p1[r], p0[r]));
            let b = _mm_castsi128_ps(_mm_set_epi64x(p3[r], p2[r]));
            (
                _mm_shuffle_ps::<0b10_00_10_00>(a, b),
                _mm_shuffle_ps::<0b11_01_11_01>(a, b),
            )
        };
        let ((t00, t10), (t01, t11)) = (split(0), split(1));
        let one = _mm_set1_ps(1.0);
        let (ca, cb) = (_mm_sub_ps(one, f.a), _mm_sub_ps(one, f.b));
        let top = _mm_add_ps(_mm_mul_ps(t00, ca), _mm_mul_ps(t10, f.a));
        let bottom = _mm_add_ps(_mm_mul_ps(t01, ca), _mm_mul_ps(t11, f.a));
        out = floats(_mm_add_ps(_mm_mul_ps(top, cb), _mm_mul_ps(bottom, f.b)));
    }
    scalar_lanes(&mut out, f.special, |l| {
        sampler.scalar_texture(dir(dirs, l)).as_ref()[c & 3]
    });
    out
}

/// All lanes set.
#[inline(always)]
unsafe fn all_ones() -> __m128 {
    _mm_castsi128_ps(_mm_set1_epi32(-1))
}
