//! Four or eight cube-map lookups at once: the sampler of `sampler.rs` in SIMD lanes, bit for
//! bit.
//!
//! A lane-wide shader hands the sampler four directions, or eight component-major (at the
//! SSE2 level two groups of four, each loaded as its `x`, `y` and `z` lanes without
//! gathering). On x86-64
//! the SSE2 level (part of every x86-64 CPU, so no run-time test is needed) does what the scalar
//! sampler does, one lane per direction:
//! 1. **face selection** with compares and bit selects instead of branches: the same tie rule,
//!    the same face table, `½/|ma|` by one exact division, `s, t` clamped to `[0, 1]`;
//! 2. **coordinates**: `u = s·W − ½` and `floor(u)` (truncation, then one compare: exact on the
//!    bilinear range), `α = u − floor(u)`; for `NEAREST`, `min(trunc(s·W), W − 1)`;
//! 3. **fetch and filter** per lane from the faces stored with borders (`padded.rs`), so the
//!    2×2 footprint is four reads at fixed offsets even across a seam or a corner (for one
//!    channel, two reads of two floats from its plane; in the AVX2 kernel, where `TexelStore`
//!    says so, two reads of two RGBA8 texels, decoded exactly), then the scalar sampler's
//!    lerps in its order.
//!
//! A lane whose direction the scalar sampler treats specially (zero, NaN or infinite
//! components, or so small that `½/|ma|` overflows) is sampled by the scalar sampler itself.
//! No fused multiply-add, no approximate reciprocal, and `MINPS`/`MAXPS` with their operands in
//! the order that reproduces `f32::clamp` on `±0`: tests compare the two paths over millions of
//! adversarial directions at each level.
//!
//! The AVX2 level has two parts, both chosen at run time where the CPU has AVX2:
//! [`SimdLevel::run`] enters a function with AVX2 enabled, so that what is inlined into it (the
//! tile's lane loop, the shader, four-lane lookups) is compiled with the VEX encoding; and
//! eight-lane lookups go to the `wide` kernel, the SSE2 kernel's operations in 256-bit lanes.
//! Neither fuses (`fma` is not enabled, and Rust never contracts `a * b + c`), so the bits are
//! those of the SSE2 level.
//!
//! This is the one module of the texture unit with `unsafe`: the SSE2 intrinsics, which every
//! x86-64 CPU has (see the `sse2` module for why they are not in `#[target_feature]` functions),
//! the AVX2 entry and kernel, called only after the CPU is seen to have AVX2, and the bilinear
//! footprint's four reads without bounds checks, whose range is proved once (`Footprint::k`)
//! and checked in debug builds.

use glam::{Vec3, Vec4};
use prism_shaders::lanes::{Vec3x8, WIDE, Wide, from_fn8, join4, map4};

use super::model::FilterModel;
use super::sampler::CubeSampler;

/// Which instruction set lane lookups (and the tile loops that call them) use. All give
/// the same bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SimdLevel {
    /// Four calls of the scalar sampler.
    Scalar,
    /// SSE2 lanes (x86-64 only).
    Sse2,
    /// The SSE2 lanes in code compiled for AVX2, and eight-lane lookups in 256-bit lanes
    /// (x86-64 CPUs that have it).
    Avx2,
}

impl SimdLevel {
    /// The best level this CPU has.
    pub fn best() -> SimdLevel {
        if has_avx2() {
            SimdLevel::Avx2
        } else if cfg!(target_arch = "x86_64") {
            SimdLevel::Sse2
        } else {
            SimdLevel::Scalar
        }
    }

    /// The level `PRISM_SIMD` names (`scalar`, `sse2` or `avx2`), if this CPU has it; else the
    /// best.
    pub fn from_env() -> SimdLevel {
        let named = std::env::var("PRISM_SIMD").ok();
        SimdLevel::available()
            .into_iter()
            .find(|l| named.as_deref() == Some(l.name()))
            .unwrap_or_else(SimdLevel::best)
    }

    /// Every level this CPU has, the scalar one first.
    pub fn available() -> Vec<SimdLevel> {
        let mut levels = vec![SimdLevel::Scalar];
        if cfg!(target_arch = "x86_64") {
            levels.push(SimdLevel::Sse2);
        }
        if has_avx2() {
            levels.push(SimdLevel::Avx2);
        }
        levels
    }

    /// The name `PRISM_SIMD` takes.
    pub fn name(self) -> &'static str {
        match self {
            SimdLevel::Scalar => "scalar",
            SimdLevel::Sse2 => "sse2",
            SimdLevel::Avx2 => "avx2",
        }
    }

    /// Calls `f`, compiled for this level where it asks for more than the baseline and the CPU
    /// has it: at `Avx2`, `f` (with what it inlines) is compiled with AVX2 enabled. A CPU
    /// without AVX2 runs the baseline code; the bits are the same either way.
    #[inline(always)]
    pub fn run<R>(self, f: impl FnOnce() -> R) -> R {
        #[cfg(target_arch = "x86_64")]
        if self == SimdLevel::Avx2 && has_avx2() {
            // SAFETY: the CPU has AVX2 (tested just above), the one feature `avx2::run` enables.
            return unsafe { avx2::run(f) };
        }
        f()
    }
}

/// Whether this CPU has AVX2 (always false off x86-64): a load of std's cached answer.
#[inline(always)]
fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    return std::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// The AVX2 entry: calls `f` in a function compiled with AVX2, so that `f`, inlined here, is
/// too. Unsafe to call on a CPU without AVX2.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn run<R>(f: impl FnOnce() -> R) -> R {
        f()
    }
}

impl CubeSampler<'_> {
    /// `texture` of four directions: the same four values as four calls.
    #[inline(always)]
    pub(crate) fn texture_lanes(&self, dirs: [&Vec3; 4]) -> [Vec4; 4] {
        match (self.level, self.model) {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: the kernel uses SSE2 only, which every x86-64 CPU has.
            (SimdLevel::Sse2 | SimdLevel::Avx2, FilterModel::Exact) => unsafe {
                sse2::sample4(self, sse2::dirs4(dirs))
            },
            _ => map4(dirs, |d| self.scalar_texture(*d)),
        }
    }

    /// Channel `c` (0..4) of `texture` along four directions: the same four values as four calls
    /// of the scalar `texture_channel`.
    #[inline(always)]
    pub(crate) fn texture_channel_lanes(&self, dirs: [&Vec3; 4], c: usize) -> [f32; 4] {
        match (self.level, self.model) {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as for `texture_lanes`, SSE2 is part of the x86-64 baseline.
            (SimdLevel::Sse2 | SimdLevel::Avx2, FilterModel::Exact) => unsafe {
                sse2::sample_channel4(self, sse2::dirs4(dirs), c)
            },
            _ => map4(dirs, |d| self.scalar_texture(*d).as_ref()[c & 3]),
        }
    }

    /// `texture` of eight directions, component-major: the same eight values as eight calls.
    #[inline(always)]
    pub(crate) fn texture_lanes8(&self, dirs: &Vec3x8) -> [Vec4; WIDE] {
        #[cfg(target_arch = "x86_64")]
        if self.level == SimdLevel::Avx2 && self.model == FilterModel::Exact {
            debug_assert!(has_avx2(), "a sampler's level is one its CPU has");
            // SAFETY: a sampler's level is never one the CPU lacks (`CubeSampler::with_level`).
            return unsafe { wide::sample8(self, dirs) };
        }
        self.texture_narrow8(dirs)
    }

    /// [`Self::texture_lanes8`] below AVX2. Not inlined: inlined, its lanes were taken apart
    /// for it in every caller, ahead of the AVX2 test (eight instructions a sky pixel).
    #[inline(never)]
    fn texture_narrow8(&self, dirs: &Vec3x8) -> [Vec4; WIDE] {
        match (self.level, self.model) {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as for `texture_lanes`, SSE2 is part of the x86-64 baseline.
            (SimdLevel::Sse2 | SimdLevel::Avx2, FilterModel::Exact) => unsafe {
                join4(
                    sse2::sample4(self, sse2::dirs_of(dirs, 0)),
                    sse2::sample4(self, sse2::dirs_of(dirs, 4)),
                )
            },
            _ => from_fn8(|l| self.scalar_texture(dirs.lane(l))),
        }
    }

    /// Channel `c` (0..4) of `texture` along eight directions, as eight scalar calls.
    #[inline(always)]
    pub(crate) fn texture_channel_lanes8(&self, dirs: &Vec3x8, c: usize) -> Wide {
        #[cfg(target_arch = "x86_64")]
        if self.level == SimdLevel::Avx2 && self.model == FilterModel::Exact {
            debug_assert!(has_avx2(), "a sampler's level is one its CPU has");
            // SAFETY: as for `texture_lanes8`.
            return unsafe { wide::sample_channel8(self, dirs, c) };
        }
        self.texture_channel_narrow8(dirs, c)
    }

    /// [`Self::texture_channel_lanes8`] below AVX2, not inlined (as [`Self::texture_narrow8`]).
    #[inline(never)]
    fn texture_channel_narrow8(&self, dirs: &Vec3x8, c: usize) -> Wide {
        match (self.level, self.model) {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as for `texture_lanes`, SSE2 is part of the x86-64 baseline.
            (SimdLevel::Sse2 | SimdLevel::Avx2, FilterModel::Exact) => unsafe {
                join4(
                    sse2::sample_channel4(self, sse2::dirs_of(dirs, 0), c),
                    sse2::sample_channel4(self, sse2::dirs_of(dirs, 4), c),
                )
            },
            _ => from_fn8(|l| self.scalar_texture(dirs.lane(l)).as_ref()[c & 3]),
        }
    }
}

/// The 2×2 footprint whose first texel is at `k`: texels `k`, `k + 1`, `k + row` and
/// `k + row + 1`, read without bounds checks. The checked reads were a measured cost: the
/// chromatic sphere's tiles ran 251.1 M instructions with them and 219.0 M without
/// (callgrind, one thread, 1024²), and its frame took 20.7–22.5 ms against 18.1–18.2 ms
/// (alternated, two threads, three runs each), the same image.
///
/// # Safety
/// `k + row + 1 < texels.len()`, which holds for every bilinear footprint (see
/// `sse2::Footprint::k`).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn quad(texels: &[Vec4], k: usize, row: usize) -> [&Vec4; 4] {
    debug_assert!(
        k + row + 1 < texels.len(),
        "a bilinear footprint lies in the padded faces"
    );
    // SAFETY: the four indices are at most `k + row + 1`, in range by the caller's contract.
    // (The texels are addressed from the footprint's first, which leaves `row`'s offset to
    // the addressing modes: fewer instructions than indexing `texels` four times.)
    unsafe {
        let q = texels.get_unchecked(k..k + row + 2);
        [
            q.get_unchecked(0),
            q.get_unchecked(1),
            q.get_unchecked(row),
            q.get_unchecked(row + 1),
        ]
    }
}

/// A channel plane's 2×2 footprint whose first texel is at `k` (as in [`quad`]), as two pairs
/// of neighbouring floats, each read as one 64-bit integer: `[t00, t10]` from `k` and
/// `[t01, t11]` from `k + row`, the first float in the low half. The same for the packed
/// RGBA8 texels (`T = u32`).
///
/// # Safety
/// `k + row + 1 < plane.len()`, which holds for every bilinear footprint (see
/// `sse2::Footprint::k`: a plane, and the packed copy, have one value for each padded texel).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn pairs<T: Copy>(plane: &[T], k: usize, row: usize) -> [i64; 2] {
    const { assert!(size_of::<T>() == 4, "a pair is 64 bits") };
    debug_assert!(
        k + row + 1 < plane.len(),
        "a bilinear footprint lies in the padded faces"
    );
    // SAFETY: the reads cover `k..k + 2` and `k + row..k + row + 2`, in range by the caller's
    // contract; `read_unaligned`, since a float pair need not be 8-byte aligned.
    unsafe {
        let p = plane.as_ptr().add(k);
        [
            p.cast::<i64>().read_unaligned(),
            p.add(row).cast::<i64>().read_unaligned(),
        ]
    }
}

/// The lanes whose bit is set in `special` (directions the scalar sampler treats specially)
/// take its value, `scalar(l)`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn scalar_lanes<T>(out: &mut [T], special: i32, scalar: impl Fn(usize) -> T) {
    if special != 0 {
        for (l, o) in out.iter_mut().enumerate() {
            if special & (1 << l) != 0 {
                *o = scalar(l);
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_op_in_unsafe_fn)]
mod sse2;
#[cfg(target_arch = "x86_64")]
#[allow(unsafe_op_in_unsafe_fn)]
mod wide;
