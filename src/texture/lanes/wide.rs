//! The AVX2 kernel: eight lookups in 256-bit lanes, their directions component-major, with the
//! SSE2 kernel's arithmetic operation for operation (`sse2.rs`): the same compares, bit selects,
//! one exact division, `MINPS`/`MAXPS` in the operand order that reproduces `f32::clamp`, the
//! truncation-and-compare `floor`, and the lerps in the scalar order; nothing fused.
//!
//! A channel lookup reads each lane's footprint from the channel's plane as two pairs of
//! neighbouring floats and shuffles the pairs into lanes (`VGATHERDPS` is slower here: see
//! docs/performance.md); a whole-texel lookup reads each lane's four `vec4`s and lerps two
//! lanes' RGBA in one register. Where the sampler reads bytes (`TexelStore`: whole texels of
//! scattered lookups, and everything on large faces), they read the footprints' RGBA8 texels
//! instead and turn each byte into its float exactly (`unorm8x8`) before the same lerps; a lane
//! whose footprint covers a seamless corner, which has no bytes, goes to the scalar sampler.
//!
//! These functions are `#[target_feature(enable = "avx2")]`: they may be called only on a CPU
//! with AVX2, which a sampler's level guarantees (`CubeSampler::with_level`).

use std::arch::x86_64::*;

use glam::Vec4;
use prism_shaders::lanes::{Vec3x8, WIDE, Wide, from_fn4, from_fn8};

use super::super::padded::{UNORM8_HI, UNORM8_LO};
use super::super::sampler::{CubeSampler, Filter};
use super::super::select::FaceTie;
use super::{pairs, quad, scalar_lanes};

// Every padded texel index has a 32-bit lane: 6·stride² texels with stride ≤ MAX_SIZE + 2.
const _: () = {
    let stride = crate::texture::MAX_SIZE as u64 + 2;
    assert!(6 * stride * stride <= i32::MAX as u64);
};

/// Where eight lookups read (see `sse2::Footprint`, whose range proof this shares).
struct Footprint {
    /// Per lane, the padded index of the nearest texel or of the bilinear footprint's first.
    k: __m256i,
    a: __m256,
    b: __m256,
    /// Bit `l` set: lane `l` goes to the scalar sampler.
    special: i32,
    /// Where the lookups read bytes, bit `l` set: lane `l`'s bilinear footprint covers a corner
    /// of a seamless copy, whose packed texel is not its float one (`PaddedFaces::packed`).
    corner: i32,
}

/// The eight lanes of an `__m256` as floats.
#[inline]
#[target_feature(enable = "avx2")]
fn floats(v: __m256) -> Wide {
    let mut out = [0.0; WIDE];
    // SAFETY: `out` holds eight floats, the unaligned store's width.
    unsafe { _mm256_storeu_ps(out.as_mut_ptr(), v) };
    out
}

/// Face selection and coordinates of eight directions: the SSE2 kernel's
/// `face_and_coords` and `texels` eight lanes wide.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn footprint(sampler: &CubeSampler<'_>, d: &Vec3x8, bytes: bool) -> Footprint {
    let (x, y, z) = (
        _mm256_loadu_ps(d.x.as_ptr()),
        _mm256_loadu_ps(d.y.as_ptr()),
        _mm256_loadu_ps(d.z.as_ptr()),
    );
    let all_ones = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
    let sign = _mm256_set1_ps(-0.0);
    let (ax, ay, az) = (
        _mm256_andnot_ps(sign, x),
        _mm256_andnot_ps(sign, y),
        _mm256_andnot_ps(sign, z),
    );
    let finite = |abs: __m256| {
        _mm256_castsi256_ps(_mm256_cmpgt_epi32(
            _mm256_set1_epi32(0x7f80_0000),
            _mm256_castps_si256(abs),
        ))
    };
    let all_finite = _mm256_and_ps(_mm256_and_ps(finite(ax), finite(ay)), finite(az));
    let gt = |a, b| _mm256_cmp_ps::<_CMP_GT_OQ>(a, b);
    let ge = |a, b| _mm256_cmp_ps::<_CMP_GE_OQ>(a, b);
    let not = |m: __m256| _mm256_andnot_ps(m, all_ones);
    let (is_x, is_y) = match sampler.tie {
        FaceTie::PreferZ => {
            let is_z = ge(az, _mm256_max_ps(ax, ay));
            let is_x = _mm256_andnot_ps(is_z, gt(ax, ay));
            (is_x, not(_mm256_or_ps(is_z, is_x)))
        }
        FaceTie::PreferX => {
            let is_x = _mm256_and_ps(ge(ax, ay), ge(ax, az));
            (is_x, _mm256_andnot_ps(is_x, ge(ay, az)))
        }
    };
    let zero = _mm256_setzero_ps();
    let (pos_x, pos_y, pos_z) = (gt(x, zero), gt(y, zero), gt(z, zero));
    // The face table: +X (−z, −y), −X (z, −y), +Y (x, z), −Y (x, −z), +Z (x, −y), −Z (−x, −y).
    let flip = |v: __m256, when: __m256| _mm256_xor_ps(v, _mm256_and_ps(when, sign));
    let select = |m: __m256, a: __m256, b: __m256| _mm256_or_ps(_mm256_and_ps(m, a), _mm256_andnot_ps(m, b));
    let sc = select(is_x, flip(z, pos_x), flip(x, not(_mm256_or_ps(is_y, pos_z))));
    let tc = flip(select(is_y, z, y), not(_mm256_and_ps(is_y, pos_y)));
    let ma = _mm256_max_ps(_mm256_max_ps(ax, ay), az);
    // Face index: 2·axis + (negative ? 1 : 0); a compare's all-ones is −1.
    let is_z = not(_mm256_or_ps(is_x, is_y));
    let axis2 = _mm256_sub_epi32(
        _mm256_and_si256(_mm256_castps_si256(is_y), _mm256_set1_epi32(2)),
        _mm256_and_si256(_mm256_castps_si256(is_z), _mm256_set1_epi32(-4)),
    );
    let positive = _mm256_or_ps(
        _mm256_and_ps(is_x, pos_x),
        _mm256_or_ps(_mm256_and_ps(is_y, pos_y), _mm256_and_ps(is_z, pos_z)),
    );
    let face = _mm256_add_epi32(
        _mm256_add_epi32(axis2, _mm256_set1_epi32(1)),
        _mm256_castps_si256(positive),
    );
    let half_inv = _mm256_div_ps(_mm256_set1_ps(0.5), ma);
    let special = not(_mm256_and_ps(all_finite, finite(half_inv)));
    let (one, half) = (_mm256_set1_ps(1.0), _mm256_set1_ps(0.5));
    let clamp = |v: __m256| _mm256_max_ps(zero, _mm256_min_ps(one, v));
    let s = _mm256_andnot_ps(special, clamp(_mm256_add_ps(_mm256_mul_ps(sc, half_inv), half)));
    let t = _mm256_andnot_ps(special, clamp(_mm256_add_ps(_mm256_mul_ps(tc, half_inv), half)));

    // Texel coordinates.
    let size = sampler.map.size() as i32;
    let n = _mm256_set1_ps(size as f32);
    let (i, j, a, b) = if sampler.filter == Filter::Nearest {
        // min(trunc(s·W), W − 1).
        let last = _mm256_set1_epi32(size - 1);
        let coord = |s: __m256| _mm256_min_epi32(_mm256_cvttps_epi32(_mm256_mul_ps(s, n)), last);
        (coord(s), coord(t), zero, zero)
    } else {
        // u = s·W − ½, floor(u) by truncation and one compare (exact on [−½, 2²²)).
        let bilinear = |s: __m256| {
            let u = _mm256_sub_ps(_mm256_mul_ps(s, n), half);
            let i = _mm256_cvttps_epi32(u);
            let above = _mm256_castps_si256(gt(_mm256_cvtepi32_ps(i), u));
            let i0 = _mm256_add_epi32(i, above);
            (i0, _mm256_sub_ps(u, _mm256_cvtepi32_ps(i0)))
        };
        let ((i0, a), (j0, b)) = (bilinear(s), bilinear(t));
        (i0, j0, a, b)
    };
    let corner = if bytes && sampler.seamless && sampler.filter != Filter::Nearest {
        // i0 and j0 both at −1 or size − 1.
        let last = _mm256_set1_epi32(size - 1);
        let edge = |i| {
            _mm256_or_si256(
                _mm256_cmpeq_epi32(i, _mm256_set1_epi32(-1)),
                _mm256_cmpeq_epi32(i, last),
            )
        };
        _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_and_si256(edge(i), edge(j))))
    } else {
        0
    };
    // face·stride² + (j + 1)·stride + i + 1, below 6·stride² < 2³¹ (the assertion above and
    // `sse2::Footprint::k`).
    let stride = size + 2;
    let ones = _mm256_set1_epi32(1);
    let k = _mm256_add_epi32(
        _mm256_mullo_epi32(face, _mm256_set1_epi32(stride * stride)),
        _mm256_add_epi32(
            _mm256_mullo_epi32(_mm256_add_epi32(j, ones), _mm256_set1_epi32(stride)),
            _mm256_add_epi32(i, ones),
        ),
    );
    Footprint {
        k,
        a,
        b,
        special: _mm256_movemask_ps(special),
        corner,
    }
}

/// The unorm floats of eight bytes, one in the low byte of each 32-bit lane (`unorm8`, eight
/// lanes wide: an exact product, a rounded one and their rounded sum).
#[inline]
#[target_feature(enable = "avx2")]
fn unorm8x8(bytes: __m256i) -> __m256 {
    let b = _mm256_cvtepi32_ps(bytes);
    _mm256_add_ps(
        _mm256_mul_ps(b, _mm256_set1_ps(UNORM8_HI)),
        _mm256_mul_ps(b, _mm256_set1_ps(UNORM8_LO)),
    )
}

/// The eight indices of `k`.
#[inline]
#[target_feature(enable = "avx2")]
fn indices(k: __m256i) -> [usize; WIDE] {
    let f = floats(_mm256_castsi256_ps(k));
    from_fn8(|l| f[l].to_bits() as usize)
}

/// Eight lookups of whole texels: the bilinear lerps on RGBA two lanes at a time, in the
/// scalar order.
///
/// # Safety
/// The CPU has AVX2.
#[target_feature(enable = "avx2")]
pub(super) unsafe fn sample8(sampler: &CubeSampler<'_>, d: &Vec3x8) -> [Vec4; WIDE] {
    let bytes = sampler.texels.whole_bytes(sampler.map.size());
    let f = footprint(sampler, d, bytes);
    let padded = sampler.map.padded(sampler.seamless);
    let row = padded.stride;
    let k = indices(f.k);
    let mut out = [Vec4::ZERO; WIDE];
    let mut special = f.special;
    if sampler.filter == Filter::Nearest {
        let texels = padded.texels(sampler.map);
        for (o, &k) in out.iter_mut().zip(&k) {
            *o = texels.get(k).copied().unwrap_or(Vec4::ZERO);
        }
    } else if bytes {
        let packed = padded.packed(sampler.map);
        // From the RGBA8 copy: each lane's rows of two texels widened to eight 32-bit lanes,
        // the halves regrouped into lanes l and l + 4, then the floats of the bytes.
        let rows = |k: usize| {
            // SAFETY: as below; the packed copy has one `u32` for each padded texel.
            let widen = |pair: i64| _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(pair));
            pairs(packed, k, row).map(widen)
        };
        lerp_pairs(&f, &mut out, |l| {
            let ([p0, p1], [q0, q1]) = (rows(k[l]), rows(k[l + 4]));
            let left = |p, q| unorm8x8(_mm256_permute2x128_si256::<0x20>(p, q));
            let right = |p, q| unorm8x8(_mm256_permute2x128_si256::<0x31>(p, q));
            [left(p0, q0), right(p0, q0), left(p1, q1), right(p1, q1)]
        });
        special |= f.corner;
    } else {
        let texels = padded.texels(sampler.map);
        let load = |t: &Vec4| _mm_loadu_ps(t.as_ref().as_ptr());
        lerp_pairs(&f, &mut out, |l| {
            // SAFETY: a bilinear footprint lies in the padded faces (`sse2::Footprint::k`).
            let (p, q) = (quad(texels, k[l], row), quad(texels, k[l + 4], row));
            from_fn4(|c| _mm256_set_m128(load(q[c]), load(p[c])))
        });
    }
    scalar_lanes(&mut out, special, |l| sampler.scalar_texture(d.lane(l)));
    out
}

/// Eight lookups of channel `c` (0..4) from its plane: each lane's footprint as two pairs of
/// neighbouring floats (as the SSE2 kernel reads them), then the lerps for the eight at once,
/// in the scalar order.
///
/// # Safety
/// The CPU has AVX2.
#[target_feature(enable = "avx2")]
pub(super) unsafe fn sample_channel8(sampler: &CubeSampler<'_>, d: &Vec3x8, c: usize) -> Wide {
    let bytes = sampler.texels.channel_bytes(sampler.map.size());
    let f = footprint(sampler, d, bytes);
    let padded = sampler.map.padded(sampler.seamless);
    let row = padded.stride;
    let k = indices(f.k);
    let mut out = [0.0; WIDE];
    let mut special = f.special;
    if sampler.filter == Filter::Nearest {
        let plane = padded.plane(sampler.map, c & 3);
        for (o, &k) in out.iter_mut().zip(&k) {
            *o = plane.get(k).copied().unwrap_or(0.0);
        }
    } else if bytes {
        // From the RGBA8 copy: each lane's pairs of texels, then byte `c` of each texel moved
        // to the low byte of its 32-bit lane and the floats of the bytes.
        let packed = padded.packed(sampler.map);
        // SAFETY: as below; the packed copy has one `u32` for each padded texel.
        let t = pair_lanes(&from_fn8(|l| pairs(packed, k[l], row)));
        // 32-bit lane d of each half takes byte 4d + c of its half, its other three bytes
        // zero (a shuffle index with the top bit set).
        let c = (c & 3) as i32;
        let lane = |d: i32| (4 * d + c) | 0x8080_8000_u32 as i32;
        let pick = _mm256_setr_epi32(lane(0), lane(1), lane(2), lane(3), lane(0), lane(1), lane(2), lane(3));
        out = lerp8(
            &f,
            t.map(|v| unorm8x8(_mm256_shuffle_epi8(_mm256_castps_si256(v), pick))),
        );
        special |= f.corner;
    } else {
        let plane = padded.plane(sampler.map, c & 3);
        // SAFETY: a bilinear footprint lies in the padded faces (`sse2::Footprint::k`).
        out = lerp8(&f, pair_lanes(&from_fn8(|l| pairs(plane, k[l], row))));
    }
    scalar_lanes(&mut out, special, |l| sampler.scalar_texture(d.lane(l)).as_ref()[c & 3]);
    out
}

/// Eight footprints' texels `[t00, t10, t01, t11]` in lanes, from each lane's pair of row 0
/// (`[t00, t10]`) and of row 1 as 64-bit integers (`pairs`): row r's pairs of lanes 0, 1, 4, 5
/// in one register and of 2, 3, 6, 7 in the other (each half of a 256-bit shuffle is its own),
/// then the footprints' left and right texels.
#[inline]
#[target_feature(enable = "avx2")]
fn pair_lanes(p: &[[i64; 2]; WIDE]) -> [__m256; 4] {
    let split = |r: usize| {
        let a = _mm256_castsi256_ps(_mm256_set_epi64x(p[5][r], p[4][r], p[1][r], p[0][r]));
        let b = _mm256_castsi256_ps(_mm256_set_epi64x(p[7][r], p[6][r], p[3][r], p[2][r]));
        (
            _mm256_shuffle_ps::<0b10_00_10_00>(a, b),
            _mm256_shuffle_ps::<0b11_01_11_01>(a, b),
        )
    };
    let ((t00, t10), (t01, t11)) = (split(0), split(1));
    [t00, t10, t01, t11]
}

/// The bilinear lerps of lanes `l` and `l + 4` side by side in one register, for each `l < 4`,
/// their texels `[t00, t10, t01, t11]` from `texels(l)` (lane `l`'s RGBA in the low half,
/// `l + 4`'s in the high), each lerped as (t00·(1 − α) + t10·α)·(1 − β) + (t01·(1 − α) +
/// t11·α)·β, the scalar order; into `out`.
#[inline]
#[target_feature(enable = "avx2")]
fn lerp_pairs(f: &Footprint, out: &mut [Vec4; WIDE], texels: impl Fn(usize) -> [__m256; 4]) {
    let one = _mm256_set1_ps(1.0);
    let (ca, cb) = (_mm256_sub_ps(one, f.a), _mm256_sub_ps(one, f.b));
    for l in 0..WIDE / 2 {
        let [t00, t10, t01, t11] = texels(l);
        // Lane l's weights in the low half, l + 4's in the high half.
        let w = |v: __m256| _mm256_permutevar_ps(v, _mm256_set1_epi32(l as i32));
        let (a, ca) = (w(f.a), w(ca));
        let top = _mm256_add_ps(_mm256_mul_ps(t00, ca), _mm256_mul_ps(t10, a));
        let bottom = _mm256_add_ps(_mm256_mul_ps(t01, ca), _mm256_mul_ps(t11, a));
        let v = _mm256_add_ps(_mm256_mul_ps(top, w(cb)), _mm256_mul_ps(bottom, w(f.b)));
        // SAFETY: each store writes the four floats of one `Vec4`.
        unsafe {
            _mm_storeu_ps(out[l].as_mut().as_mut_ptr(), _mm256_castps256_ps128(v));
            _mm_storeu_ps(out[l + 4].as_mut().as_mut_ptr(), _mm256_extractf128_ps::<1>(v));
        }
    }
}

/// The bilinear lerps of eight footprints, texels `[t00, t10, t01, t11]`, in the scalar order:
/// (t00·(1 − α) + t10·α)·(1 − β) + (t01·(1 − α) + t11·α)·β.
#[inline]
#[target_feature(enable = "avx2")]
fn lerp8(f: &Footprint, [t00, t10, t01, t11]: [__m256; 4]) -> Wide {
    let one = _mm256_set1_ps(1.0);
    let (ca, cb) = (_mm256_sub_ps(one, f.a), _mm256_sub_ps(one, f.b));
    let top = _mm256_add_ps(_mm256_mul_ps(t00, ca), _mm256_mul_ps(t10, f.a));
    let bottom = _mm256_add_ps(_mm256_mul_ps(t01, ca), _mm256_mul_ps(t11, f.a));
    floats(_mm256_add_ps(_mm256_mul_ps(top, cb), _mm256_mul_ps(bottom, f.b)))
}
