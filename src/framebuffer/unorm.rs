//! Colour in RGBA8 unorm: GL's float-to-unorm conversion, one colour or four at a time, and
//! [`ColorStore`], the per-format store the per-pixel stage writes through.

use glam::Vec4;

use crate::multisample::samples_of;

/// `2^23`: added to a float in `[0, 2^23)`, it leaves the value rounded to an integer (ties to
/// even) in the low mantissa bits.
const ROUND_MAGIC: f32 = 8_388_608.0;

/// GL's float-to-unorm conversion (GL 4.6 §2.3.5.2): `clamp(c, 0, 1) · 255` rounded to the
/// nearest integer, ties to even (as D3D and Vulkan specify it); NaN → 0.
///
/// Done with the `2^23` trick rather than `as u8`, whose saturating semantics cost several
/// instructions per channel: callgrind counted 44 instructions per pixel for the store of a
/// shaded colour before, on the 13-varying benchmark.
#[inline(always)]
pub fn to_unorm8(c: f32) -> u8 {
    // `max` first: f32::max returns the non-NaN operand, so NaN becomes 0 (`clamp` keeps NaN).
    #[allow(clippy::manual_clamp)]
    let c = c.max(0.0).min(1.0);
    (c * 255.0 + ROUND_MAGIC).to_bits() as u8
}

/// GL's float-to-unorm conversion of a whole colour; NaN channels become 0.
///
/// On x86-64 the four bytes are gathered with SSE2 packs, in registers: the portable form
/// goes through memory (a 16-byte store, then byte loads), at the end of every shaded
/// fragment's dependency chain. Measured on the 13-varying benchmark (alternated, minimum of
/// 6×50 frames): tiles 4.55 → 4.46 ms on one thread, 2.26 → 2.22 ms on two.
#[inline(always)]
pub fn pack_unorm8(c: Vec4) -> [u8; 4] {
    // `max(0)` first: SSE's max returns its second operand when the first is NaN, so NaN → 0.
    let q = c.max(Vec4::ZERO).min(Vec4::ONE) * 255.0 + Vec4::splat(ROUND_MAGIC);
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{
            _mm_and_si128, _mm_castps_si128, _mm_cvtsi128_si32, _mm_packs_epi32, _mm_packus_epi16, _mm_set_ps,
            _mm_set1_epi32,
        };
        // SAFETY: these are SSE2 instructions on values (no memory is touched), and SSE2 is part
        // of the x86-64 baseline: every x86-64 CPU has it and the target enables it.
        unsafe {
            // Each lane's low byte is its value (the 2^23 trick); the packs saturate nothing,
            // as every lane is masked to 0..=255 first.
            let low = _mm_and_si128(_mm_castps_si128(_mm_set_ps(q.w, q.z, q.y, q.x)), _mm_set1_epi32(0xff));
            let words = _mm_packs_epi32(low, low);
            _mm_cvtsi128_si32(_mm_packus_epi16(words, words)).to_le_bytes()
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    [
        q.x.to_bits() as u8,
        q.y.to_bits() as u8,
        q.z.to_bits() as u8,
        q.w.to_bits() as u8,
    ]
}

/// [`pack_unorm8`] of four colours at once; on x86-64 the sixteen bytes are gathered by three
/// SSE2 packs instead of two per colour.
#[inline(always)]
pub fn pack_unorm8x4(c: [Vec4; 4]) -> [[u8; 4]; 4] {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{
            __m128i, _mm_and_si128, _mm_castps_si128, _mm_packs_epi32, _mm_packus_epi16, _mm_set_ps, _mm_set1_epi32,
            _mm_storeu_si128,
        };
        // As in `pack_unorm8`: `max(0)` first, so NaN → 0, then the `2^23` trick.
        let q = c.map(|c| c.max(Vec4::ZERO).min(Vec4::ONE) * 255.0 + Vec4::splat(ROUND_MAGIC));
        let mut out = [[0u8; 4]; 4];
        // SAFETY: SSE2 instructions on values, and one unaligned 16-byte store into `out`,
        // which is 16 bytes; SSE2 is part of the x86-64 baseline.
        unsafe {
            let low = q.map(|q| _mm_and_si128(_mm_castps_si128(_mm_set_ps(q.w, q.z, q.y, q.x)), _mm_set1_epi32(0xff)));
            // Every lane is in 0..=255: the packs saturate nothing.
            let words = [_mm_packs_epi32(low[0], low[1]), _mm_packs_epi32(low[2], low[3])];
            _mm_storeu_si128(out.as_mut_ptr().cast::<__m128i>(), _mm_packus_epi16(words[0], words[1]));
        }
        out
    }
    #[cfg(not(target_arch = "x86_64"))]
    c.map(pack_unorm8)
}

/// Writes `values[l]` to `run[l]` where `keep[l]`; all four in one store when all are kept (a
/// shader that cannot discard keeps all, and the branch folds away). `run` is four long.
#[inline(always)]
pub fn store_kept<T: Copy>(run: &mut [T], values: [T; 4], keep: [bool; 4]) {
    let run: &mut [T; 4] = run.try_into().expect("four values");
    if keep == [true; 4] {
        *run = values;
    } else {
        for l in 0..4 {
            if keep[l] {
                run[l] = values[l];
            }
        }
    }
}

/// An 8-bit unorm colour as float, exactly `k / 255`.
#[inline(always)]
pub fn unpack_unorm8(c: [u8; 4]) -> Vec4 {
    Vec4::new(c[0] as f32, c[1] as f32, c[2] as f32, c[3] as f32) * (1.0 / 255.0)
}

/// Quantizes a colour as an RGBA8 unorm framebuffer stores it.
#[inline(always)]
pub fn quantize_unorm8(c: Vec4) -> Vec4 {
    unpack_unorm8(pack_unorm8(c))
}

/// Colour storage for one run of pixels (a tile, a row), in the framebuffer's format.
pub trait ColorStore {
    /// Whether the format is fixed-point (clamped to [0, 1], GL §17.3.6.1).
    const FIXED_POINT: bool;
    /// The stored colour of pixel `i`, as float.
    fn load(&self, i: usize) -> Vec4;
    /// Converts and stores a colour at pixel `i`.
    fn store(&mut self, i: usize, c: Vec4);
    /// Converts and stores four colours at pixels `i .. i + 4`, those where `keep` is set.
    #[inline(always)]
    fn store4(&mut self, i: usize, c: [Vec4; 4], keep: [bool; 4]) {
        for l in 0..4 {
            if keep[l] {
                self.store(i + l, c[l]);
            }
        }
    }
    /// Converts a colour once and stores it at `first + s·stride` for each set bit `s` of
    /// `samples` (a pixel's samples, `stride` apart).
    #[inline(always)]
    fn store_samples(&mut self, first: usize, stride: usize, samples: u32, c: Vec4) {
        for s in samples_of(samples) {
            self.store(first + s * stride, c);
        }
    }
    /// Pixels `start .. start + len`.
    fn run_mut(&mut self, start: usize, len: usize) -> &mut Self;
}

impl ColorStore for [[u8; 4]] {
    const FIXED_POINT: bool = true;
    #[inline(always)]
    fn load(&self, i: usize) -> Vec4 {
        unpack_unorm8(self[i])
    }
    #[inline(always)]
    fn store(&mut self, i: usize, c: Vec4) {
        self[i] = pack_unorm8(c);
    }
    #[inline(always)]
    fn store4(&mut self, i: usize, c: [Vec4; 4], keep: [bool; 4]) {
        store_kept(&mut self[i..i + 4], pack_unorm8x4(c), keep);
    }
    #[inline(always)]
    fn store_samples(&mut self, first: usize, stride: usize, samples: u32, c: Vec4) {
        let b = pack_unorm8(c);
        for s in samples_of(samples) {
            self[first + s * stride] = b;
        }
    }
    #[inline(always)]
    fn run_mut(&mut self, start: usize, len: usize) -> &mut Self {
        &mut self[start..start + len]
    }
}

impl ColorStore for [Vec4] {
    const FIXED_POINT: bool = false;
    #[inline(always)]
    fn load(&self, i: usize) -> Vec4 {
        self[i]
    }
    #[inline(always)]
    fn store(&mut self, i: usize, c: Vec4) {
        self[i] = c;
    }
    #[inline(always)]
    fn store4(&mut self, i: usize, c: [Vec4; 4], keep: [bool; 4]) {
        store_kept(&mut self[i..i + 4], c, keep);
    }
    #[inline(always)]
    fn run_mut(&mut self, start: usize, len: usize) -> &mut Self {
        &mut self[start..start + len]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The whole-colour conversion (SSE2 packing on x86-64) against the per-channel one, lane by
    /// lane, with four different values per colour so that a lane mix-up shows.
    #[test]
    fn packed_conversion_matches_the_channel_conversion() {
        let special = [
            f32::NAN,
            -f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            -0.0,
            0.0,
            f32::MIN_POSITIVE,
            1e-45,
            -1e-45,
            1.0,
            1.0000001,
            0.99999994,
            -1.0,
            255.0,
            1e30,
            -1e30,
        ];
        let mut bits = crate::xorshift(0x2545_f491_4f6c_dd1d);
        let mut values: Vec<f32> = special.to_vec();
        values.extend((0..=2550).map(|k| k as f32 / 2550.0));
        // Any bit pattern: NaNs, infinities, huge and tiny values.
        values.extend((0..20_000).map(|_| f32::from_bits(bits() as u32)));
        for w in values.windows(4) {
            let c = Vec4::new(w[0], w[1], w[2], w[3]);
            assert_eq!(pack_unorm8(c), [w[0], w[1], w[2], w[3]].map(to_unorm8), "{c:?}");
        }
    }

    /// Four colours at once against one at a time, on the same values of any bit pattern.
    #[test]
    fn four_colour_conversion_matches_one_colour() {
        let mut bits = crate::xorshift(0x9e37_79b9_7f4a_7c15);
        let mut values: Vec<f32> = vec![
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            -0.0,
            0.5,
            1.0,
            1.5,
            -1.0,
            0.5 / 255.0,
            1.5 / 255.0,
        ];
        values.extend((0..40_000).map(|_| {
            let seed = bits();
            if seed.is_multiple_of(3) {
                f32::from_bits(seed as u32)
            } else {
                (seed >> 40) as f32 / (1u64 << 24) as f32 * 1.2 - 0.1
            }
        }));
        for w in values.windows(16).step_by(5) {
            let c: [Vec4; 4] = std::array::from_fn(|l| Vec4::from_slice(&w[4 * l..4 * l + 4]));
            assert_eq!(pack_unorm8x4(c), c.map(pack_unorm8), "{c:?}");
        }
    }

    #[test]
    fn unorm_conversion_rounds_and_clamps() {
        assert_eq!(to_unorm8(0.0), 0);
        assert_eq!(to_unorm8(1.0), 255);
        assert_eq!(to_unorm8(0.5), 128); // 127.5: ties to even
        assert_eq!(to_unorm8(2.5 / 255.0), 2); // 2.5: ties to even
        assert_eq!(to_unorm8(3.5 / 255.0), 4);
        assert_eq!(to_unorm8(0.4 / 255.0), 0);
        assert_eq!(to_unorm8(0.6 / 255.0), 1);
        assert_eq!(to_unorm8(-3.0), 0);
        assert_eq!(to_unorm8(7.0), 255);
        assert_eq!(to_unorm8(f32::NAN), 0);
        assert_eq!(to_unorm8(f32::INFINITY), 255);
        let q = quantize_unorm8(Vec4::new(0.5, f32::NAN, 2.0, -1.0));
        assert_eq!(q, Vec4::new(128.0 / 255.0, 0.0, 1.0, 0.0));
        assert_eq!(
            pack_unorm8(Vec4::new(f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 0.998)),
            [0, 255, 0, 254]
        );
        for i in 0..=1000 {
            let c = i as f32 / 1000.0;
            assert_eq!(pack_unorm8(Vec4::splat(c))[0], to_unorm8(c));
        }
        for i in 0..=255u8 {
            assert_eq!(to_unorm8(quantize_unorm8(Vec4::splat(i as f32 / 255.0)).x), i);
        }
    }
}
