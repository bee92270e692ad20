//! Mipmapped lookups in lanes, bit for bit against the scalar ones at every SIMD level: one
//! quad in four lanes, two quads in eight, and two quads' levels of detail at once, over
//! adversarial quads (face edges and corners, zero, NaN, changes from a millionth of a texel to
//! many faces, face ties under both rules).

use glam::{Vec3, Vec4};
use prism::texture::{
    CubeSampler, Face, FaceTie, Filter, FilterModel, MipLevels, MipSampler, SimdLevel, face_direction, quad_lod,
    quad_lod_pair,
};
use prism_shaders::SamplerCube;
use prism_shaders::lanes::Vec3x8;

use crate::common::{Rng, random_map};
use crate::mipmaps::refs;

/// A quad of lookups: a base direction (ordinary, at a face edge or corner, or special) and
/// lanes stepped from it by a change anywhere from a millionth of a texel to many faces.
fn adversarial_quad(rng: &mut Rng) -> [Vec3; 4] {
    let uniform = |rng: &mut Rng| rng.range(-1.0, 1.0) as f32;
    let p = match rng.next_u64() % 5 {
        0 => {
            let face = Face::ALL[(rng.next_u64() % 6) as usize];
            let edge = |rng: &mut Rng| [0.0, 1.0, 0.5, 1e-7, 1.0 - 1e-7][(rng.next_u64() % 5) as usize];
            face_direction(face, edge(rng), edge(rng))
        }
        1 => [
            Vec3::ZERO,
            -Vec3::ZERO,
            Vec3::NAN,
            Vec3::splat(1.0),
            Vec3::new(1e-40, 0.0, -1e-40),
        ][(rng.next_u64() % 5) as usize],
        _ => Vec3::new(uniform(rng), uniform(rng), uniform(rng)),
    };
    let step = 10f32.powf(rng.range(-8.0, 1.5) as f32);
    let mut q = prism::QUAD_ORDER.map(|(dx, dy)| {
        let d = Vec3::new(uniform(rng), uniform(rng), uniform(rng)) * step;
        if (dx, dy) == (0, 0) { p } else { p + d }
    });
    if rng.next_u64().is_multiple_of(16) {
        q[(rng.next_u64() % 4) as usize] = Vec3::NAN;
    }
    q
}

#[test]
fn quad_lanes_equal_the_scalar_quad_lookups_at_every_level() {
    let maps = [1, 3, 64, 256].map(|size| random_map(size, u64::from(size) + 11));
    let mut compared = 0usize;
    for level in SimdLevel::available() {
        for map in &maps {
            let levels = MipLevels::new(map);
            for filter in [Filter::Linear, Filter::Nearest] {
                for seamless in [false, true] {
                    for model in [FilterModel::Exact, FilterModel::MesaFloat, FilterModel::Fixed8] {
                        let sampler = CubeSampler::new(map, filter, seamless).with_model(model);
                        let mip = MipSampler::new(sampler.with_level(level), &levels);
                        let reference = MipSampler::new(sampler.with_level(SimdLevel::Scalar), &levels);
                        let mut rng = Rng(u64::from(map.size()) * 31 + seamless as u64);
                        compared += level.run(|| {
                            for _ in 0..2_000 {
                                let q = adversarial_quad(&mut rng);
                                let want = reference.texture_quad(refs(&q));
                                let got = mip.texture4(refs(&q));
                                let bits = |v: &[Vec4; 4]| v.map(|t| t.to_array().map(f32::to_bits));
                                assert_eq!(bits(&got), bits(&want), "{level:?} {sampler:?} {q:?}");
                                let channel = (rng.next_u64() % 4) as usize;
                                let got = mip.texture_channel4(refs(&q), channel);
                                assert_eq!(
                                    got.map(f32::to_bits),
                                    want.map(|t| t[channel].to_bits()),
                                    "{level:?} {q:?} channel {channel}"
                                );
                            }
                            2_000
                        });
                    }
                }
            }
        }
    }
    assert!(compared >= 96_000, "{compared}");
}

/// A second quad for an eight-lane lookup beside `q`: `q` itself, `q` moved by a fraction of
/// its own steps (most often the same levels, another weight), or another adversarial quad.
fn neighbour_quad(rng: &mut Rng, q: &[Vec3; 4]) -> [Vec3; 4] {
    match rng.next_u64() % 3 {
        0 => *q,
        1 => {
            let shift = (q[1] - q[0]) * rng.range(0.0, 2.0) as f32;
            q.map(|d| d + shift)
        }
        _ => adversarial_quad(rng),
    }
}

#[test]
fn two_quads_in_eight_lanes_are_each_quad_alone_at_every_level() {
    let maps = [1, 3, 64, 256].map(|size| random_map(size, u64::from(size) + 5));
    let (mut compared, mut shared) = (0usize, 0usize);
    for level in SimdLevel::available() {
        for map in &maps {
            let levels = MipLevels::new(map);
            for seamless in [false, true] {
                for model in [FilterModel::Exact, FilterModel::MesaFloat] {
                    let sampler = CubeSampler::new(map, Filter::Linear, seamless).with_model(model);
                    let mip = MipSampler::new(sampler.with_level(level), &levels);
                    let reference = MipSampler::new(sampler.with_level(SimdLevel::Scalar), &levels);
                    let mut rng = Rng(u64::from(map.size()) * 17 + seamless as u64);
                    (compared, shared) = level.run(|| {
                        for _ in 0..2_000 {
                            let a = adversarial_quad(&mut rng);
                            let b = neighbour_quad(&mut rng, &a);
                            let lanes: [Vec3; 8] = std::array::from_fn(|l| if l < 4 { a[l] } else { b[l - 4] });
                            let wide = Vec3x8::from_lanes(&lanes);
                            let want = [a, b].map(|q| reference.texture_quad(refs(&q)));
                            let got = mip.texture8(&wide);
                            let bits = |v: Vec4| v.to_array().map(f32::to_bits);
                            for l in 0..8 {
                                assert_eq!(bits(got[l]), bits(want[l / 4][l % 4]), "{level:?} lane {l} {lanes:?}");
                            }
                            let channel = (rng.next_u64() % 5) as usize;
                            let got = mip.texture_channel8(&wide, channel);
                            for l in 0..8 {
                                let want = want[l / 4][l % 4].to_array().get(channel).copied().unwrap_or(0.0);
                                assert_eq!(got[l].to_bits(), want.to_bits(), "{level:?} lane {l} channel {channel}");
                            }
                            let (a1, _, _) = reference.quad_levels(refs(&a));
                            let (b1, _, _) = reference.quad_levels(refs(&b));
                            shared += usize::from(a1 == b1);
                        }
                        (compared + 2_000, shared)
                    });
                }
            }
        }
    }
    assert!(compared >= 96_000, "{compared}");
    // Both branches are taken often: the quads on one first level (one lookup a level) and not.
    assert!(
        shared > compared / 4 && shared < compared * 9 / 10,
        "{shared} of {compared}"
    );
}

#[test]
fn two_quads_levels_of_detail_at_once_are_each_quads() {
    let mut rng = Rng(41);
    let mut ties = 0;
    for n in 0..200_000 {
        let a = adversarial_quad(&mut rng);
        let mut b = neighbour_quad(&mut rng, &a);
        if n % 8 == 0 {
            // Two or three largest magnitudes equal: the tie rule picks the face.
            let m = rng.range(1e-3, 10.0) as f32;
            let sign = |rng: &mut Rng| if rng.next_u64().is_multiple_of(2) { m } else { -m };
            b[0] = match rng.next_u64() % 4 {
                0 => Vec3::new(sign(&mut rng), sign(&mut rng), 0.3 * m),
                1 => Vec3::new(sign(&mut rng), 0.2 * m, sign(&mut rng)),
                2 => Vec3::new(0.1 * m, sign(&mut rng), sign(&mut rng)),
                _ => Vec3::new(sign(&mut rng), sign(&mut rng), sign(&mut rng)),
            };
            ties += 1;
        }
        let lanes: [Vec3; 8] = std::array::from_fn(|l| if l < 4 { a[l] } else { b[l - 4] });
        let wide = Vec3x8::from_lanes(&lanes);
        for size in [1, 64, 16384] {
            for tie in [FaceTie::PreferZ, FaceTie::PreferX] {
                let want = [quad_lod(refs(&a), size, tie), quad_lod(refs(&b), size, tie)];
                let got = quad_lod_pair(&wide, size, tie);
                assert_eq!(
                    got.map(f32::to_bits),
                    want.map(f32::to_bits),
                    "{size} {tie:?} {lanes:?}"
                );
            }
        }
    }
    assert_eq!(ties, 25_000);
}
