//! The four-lane sampler against the scalar one, bit for bit, at every SIMD level this CPU has:
//! more than a million adversarial directions (axis ties, face edges and corners, `s, t` at 0
//! and 1, ±0, denormals, NaN, infinities, zero, huge) for every filter, seam mode, tie rule and
//! zero-direction rule, on maps of 1, 2, 3 and 256 texels a side, the eight-lane kernel reading
//! either copy of the texels (floats or RGBA8 bytes).

use glam::{Vec3, Vec4};
use prism::texture::{CubeMap, CubeSampler, FaceTie, Filter, SimdLevel, TexelStore, ZeroDirection, face_direction};
use prism_shaders::SamplerCube;
use prism_shaders::lanes::Vec3x8;

use crate::common::{Rng, random_map};

/// Components chosen to hit every special case of the scalar sampler.
const SPECIAL: [f32; 22] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    1e-45,
    -1e-45,
    1.4e-39,
    -1.5e-39,
    1e-38,
    f32::MIN_POSITIVE,
    3.0e-39,
    1e30,
    -1e38,
    f32::MAX,
    f32::MIN,
    f32::NAN,
    f32::INFINITY,
    f32::NEG_INFINITY,
    0.999_999_94,
    1.000_000_1,
    -2.5,
];

/// Direction number `k` of a deterministic adversarial stream for faces of `size` texels.
fn adversarial(rng: &mut Rng, size: u32) -> Vec3 {
    let pick = |rng: &mut Rng| SPECIAL[(rng.next_u64() % SPECIAL.len() as u64) as usize];
    let uniform = |rng: &mut Rng| rng.range(-1.0, 1.0) as f32;
    let n = size as f32;
    match rng.next_u64() % 8 {
        // Specials in every component.
        0 => Vec3::new(pick(rng), pick(rng), pick(rng)),
        // One special among ordinary values.
        1 => {
            let mut v = Vec3::new(uniform(rng), uniform(rng), uniform(rng));
            v[(rng.next_u64() % 3) as usize] = pick(rng);
            v
        }
        // Ties: two or three equal magnitudes, with any signs.
        2 => {
            let m = uniform(rng);
            let sign = |rng: &mut Rng| if rng.next_u64() & 1 == 0 { 1.0 } else { -1.0 };
            let mut v = Vec3::new(m * sign(rng), m * sign(rng), uniform(rng));
            if rng.next_u64() & 1 == 0 {
                v.z = m * sign(rng);
            }
            let r = (rng.next_u64() % 3) as usize;
            v = Vec3::new(v[r], v[(r + 1) % 3], v[(r + 2) % 3]);
            v
        }
        // Texel edges and centres on a face, and the face's own edges (s, t at 0 and 1).
        3 => {
            let face = prism::texture::Face::ALL[(rng.next_u64() % 6) as usize];
            let at = |rng: &mut Rng| {
                let k = (rng.next_u64() % (size as u64 + 1)) as f32;
                let offset = [0.0, 0.5, 1e-7, -1e-7, 0.25][(rng.next_u64() % 5) as usize];
                ((k + offset) / n).clamp(0.0, 1.0)
            };
            face_direction(face, at(rng), at(rng)) * rng.range(1e-3, 1e3) as f32
        }
        // Just past a face edge or corner, on the extended plane.
        4 => {
            let face = prism::texture::Face::ALL[(rng.next_u64() % 6) as usize];
            let near =
                |rng: &mut Rng| [0.0, 1.0, -1e-6, 1.0 + 1e-6, 0.5 / n, 1.0 - 0.5 / n][(rng.next_u64() % 6) as usize];
            face_direction(face, near(rng), near(rng))
        }
        // Tiny and huge scales of ordinary directions.
        5 => {
            let scale = [1e-40, 1e-38, 1e-20, 1e20, 1e37, 3e38][(rng.next_u64() % 6) as usize];
            Vec3::new(uniform(rng), uniform(rng), uniform(rng)) * scale
        }
        // Random bit patterns.
        6 => Vec3::new(
            f32::from_bits(rng.next_u64() as u32),
            f32::from_bits(rng.next_u64() as u32),
            f32::from_bits(rng.next_u64() as u32),
        ),
        _ => Vec3::new(uniform(rng), uniform(rng), uniform(rng)),
    }
}

fn samplers(map: &CubeMap) -> Vec<CubeSampler<'_>> {
    let mut out = Vec::new();
    for filter in [Filter::Nearest, Filter::Linear] {
        for seamless in [false, true] {
            for tie in [FaceTie::PreferZ, FaceTie::PreferX] {
                for zero in [
                    ZeroDirection::FaceCentre,
                    ZeroDirection::FaceCorner,
                    ZeroDirection::Zero,
                ] {
                    out.push(
                        CubeSampler::new(map, filter, seamless)
                            .with_tie(tie)
                            .with_zero_direction(zero),
                    );
                }
            }
        }
    }
    out
}

fn bits(v: Vec4) -> [u32; 4] {
    v.to_array().map(f32::to_bits)
}

/// `texture4`, `texture_channel4`, `texture8` and `texture_channel8` at `level` against the
/// scalar `texture` and `texture_channel` for `count` directions; returns the number of
/// directions compared.
fn compare(sampler: CubeSampler<'_>, level: SimdLevel, count: usize, seed: u64) -> usize {
    let lanes = sampler.with_level(level);
    let mut rng = Rng(seed);
    let size = sampler.map.size();
    for _ in 0..count / 8 {
        let dirs: [Vec3; 8] = std::array::from_fn(|_| adversarial(&mut rng, size));
        let wide = Vec3x8::from_lanes(&dirs);
        let [a, b, c, d, e, f, g, h] = &dirs;
        let mut got = [Vec4::ZERO; 8];
        (got[..4]).copy_from_slice(&lanes.texture4([a, b, c, d]));
        (got[4..]).copy_from_slice(&lanes.texture4([e, f, g, h]));
        let got8 = lanes.texture8(&wide);
        // The eight-lane kernel on either copy of the texels.
        let floats8 = lanes.with_texel_store(TexelStore::Floats).texture8(&wide);
        let bytes8 = lanes.with_texel_store(TexelStore::Bytes).texture8(&wide);
        for l in 0..8 {
            let want = sampler.texture(dirs[l]);
            for (got, what) in [
                (got[l], "four lanes"),
                (got8[l], "eight lanes"),
                (floats8[l], "eight lanes from floats"),
                (bytes8[l], "eight lanes from bytes"),
            ] {
                assert_eq!(
                    bits(got),
                    bits(want),
                    "{level:?} {what} {sampler:?} lane {l} of {dirs:?}: {got} vs scalar {want}",
                );
            }
        }
        let channel = (rng.next_u64() % 5) as usize;
        let mut got = [0.0; 8];
        (got[..4]).copy_from_slice(&lanes.texture_channel4([a, b, c, d], channel));
        (got[4..]).copy_from_slice(&lanes.texture_channel4([e, f, g, h], channel));
        let got8 = lanes.texture_channel8(&wide, channel);
        let floats8 = lanes
            .with_texel_store(TexelStore::Floats)
            .texture_channel8(&wide, channel);
        let bytes8 = lanes
            .with_texel_store(TexelStore::Bytes)
            .texture_channel8(&wide, channel);
        // The same channel from whole-texel lookups (`--ablate channel-lookups`).
        let whole = lanes.with_channel_lookups(false);
        let whole4 = whole.texture_channel4([a, b, c, d], channel);
        let whole8 = whole.texture_channel8(&wide, channel);
        for l in 0..8 {
            let want = sampler.texture_channel(dirs[l], channel);
            let whole_scalar = sampler.with_channel_lookups(false).texture_channel(dirs[l], channel);
            let whole4 = if l < 4 { whole4[l] } else { want };
            for (value, what) in [
                (got[l], "four lanes"),
                (got8[l], "eight lanes"),
                (floats8[l], "eight lanes from floats"),
                (bytes8[l], "eight lanes from bytes"),
                (whole4, "whole-texel four lanes"),
                (whole8[l], "whole-texel eight lanes"),
                (whole_scalar, "whole texel"),
            ] {
                assert_eq!(
                    value.to_bits(),
                    want.to_bits(),
                    "{level:?} {what} channel {channel} of {:?}",
                    dirs[l]
                );
            }
        }
    }
    count / 8 * 8
}

#[test]
fn lanes_equal_the_scalar_sampler_on_a_million_adversarial_directions() {
    let maps = [1, 2, 3, 256].map(|size| random_map(size, size as u64));
    let mut compared = 0;
    for level in SimdLevel::available() {
        for (m, map) in maps.iter().enumerate() {
            for (k, sampler) in samplers(map).into_iter().enumerate() {
                // The 256² map, which scenes use, gets the most directions.
                let count = if map.size() == 256 { 65_536 } else { 8_192 };
                // Inside `run`, so that at AVX2 the lookups are compiled as the tiles' are.
                compared += level.run(|| compare(sampler, level, count, (m * 100 + k) as u64));
            }
        }
    }
    assert!(compared >= 1_000_000 * SimdLevel::available().len(), "{compared}");
}

#[test]
fn every_level_is_listed_and_named() {
    let levels = SimdLevel::available();
    assert_eq!(levels[0], SimdLevel::Scalar);
    assert!(levels.contains(&SimdLevel::best()));
    if cfg!(target_arch = "x86_64") {
        assert!(levels.contains(&SimdLevel::Sse2), "SSE2 is part of x86-64");
        assert_eq!(
            levels.contains(&SimdLevel::Avx2),
            std::is_x86_feature_detected!("avx2"),
            "AVX2 is listed where the CPU has it"
        );
    }
    for l in levels {
        assert!(!l.name().is_empty());
    }
}

/// A sampler's level is never one the CPU lacks (its eight-lane lookups take the AVX2 kernel
/// without testing the CPU again): asked for a level it lacks, it takes the best it has.
#[test]
fn a_sampler_takes_only_a_level_its_cpu_has() {
    let map = random_map(4, 1);
    let available = SimdLevel::available();
    assert!(available.contains(&CubeSampler::new(&map, Filter::Linear, true).level()));
    for level in [SimdLevel::Scalar, SimdLevel::Sse2, SimdLevel::Avx2] {
        let got = CubeSampler::new(&map, Filter::Linear, true).with_level(level).level();
        let want = if available.contains(&level) {
            level
        } else {
            SimdLevel::best()
        };
        assert_eq!(got, want, "{level:?}");
    }
}
