//! The texture arithmetic models (`texture/model.rs`): each checked against values worked out
//! by hand from its rule, against the exact model within the model's own error, and on
//! constant maps, edges and corners.

use glam::{Vec3, Vec4};
use prism::texture::{CubeMap, CubeSampler, Face, Filter, FilterModel, face_direction};
use prism_shaders::SamplerCube;

/// A map of `size` whose every texel of every face is `f(face, i, j)`.
fn map_of(size: u32, f: impl Fn(Face, u32, u32) -> [u8; 4]) -> CubeMap {
    let faces: Vec<Vec<u8>> = Face::ALL
        .iter()
        .map(|&face| {
            (0..size)
                .flat_map(|j| (0..size).map(move |i| (i, j)))
                .flat_map(|(i, j)| f(face, i, j))
                .collect()
        })
        .collect();
    CubeMap::from_rgba8(size, std::array::from_fn(|k| faces[k].as_slice())).unwrap()
}

/// Pseudo-random bytes, so that a wrong texel or weight shows.
fn random_map(size: u32) -> CubeMap {
    map_of(size, |face, i, j| {
        let mut h = (face as u32 * 7919 + i * 104_729 + j * 1_299_709) ^ 0x9e37_79b9;
        h ^= h >> 15;
        h = h.wrapping_mul(0x2c1b_3c6d);
        h ^= h >> 12;
        h.to_le_bytes()
    })
}

/// Directions over every face: a grid of `s, t` including 0, 1, the texel centres and edges.
fn directions(size: u32) -> Vec<Vec3> {
    let n = 4 * size + 1;
    let mut out = Vec::new();
    for face in Face::ALL {
        for a in 0..=n {
            for b in 0..=n {
                let (s, t) = (a as f32 / n as f32, b as f32 / n as f32);
                out.push(face_direction(face, s, t));
            }
        }
    }
    out
}

fn sampler(map: &CubeMap, filter: Filter, seamless: bool, model: FilterModel) -> CubeSampler<'_> {
    CubeSampler::new(map, filter, seamless).with_model(model)
}

/// `b · (1/255)` as the shader reads a byte under the non-exact models.
fn byte(b: u8) -> f32 {
    f32::from(b) * ((1.0f64 / 255.0) as f32)
}

/// A direction at `s, t` of +Z on a map of `size`, with `s` placed so that `s·W − ½` is
/// `i + frac` exactly.
fn at(size: u32, i: f32, frac_s: f32, j: f32, frac_t: f32) -> Vec3 {
    let s = (i + frac_s + 0.5) / size as f32;
    let t = (j + frac_t + 0.5) / size as f32;
    face_direction(Face::PosZ, s, t)
}

#[test]
fn a_constant_map_reads_back_its_value_in_every_model() {
    let map = map_of(5, |_, _, _| [17, 200, 255, 0]);
    for model in FilterModel::ALL {
        for seamless in [false, true] {
            for filter in [Filter::Nearest, Filter::Linear] {
                let s = sampler(&map, filter, seamless, model);
                let want = match model {
                    FilterModel::Exact => Vec4::new(17.0, 200.0, 255.0, 0.0) / 255.0,
                    _ => Vec4::new(byte(17), byte(200), byte(255), 0.0),
                };
                for d in directions(5) {
                    let got = s.texture(d);
                    // Integer lerps are exact; `c(1−α) + cα` (exact) and `Σ wᵢ·c` (a mesa-float
                    // corner) are within a few roundings.
                    let tol = if model == FilterModel::Fixed8 {
                        0.0
                    } else {
                        4.0 * f32::EPSILON
                    };
                    assert!(
                        (got - want).abs().max_element() <= tol,
                        "{model:?} {filter:?} seamless {seamless} {d}: {got} vs {want}"
                    );
                }
            }
        }
    }
}

/// Interior lookups worked out from each rule by hand on a 4×4 face.
#[test]
fn interior_lookups_follow_each_rule() {
    // +Z: texel (1, 1) = 0, (2, 1) = 255, (1, 2) = 100, (2, 2) = 50 in red; the rest 0.
    let map = map_of(4, |face, i, j| {
        let r = match (face, i, j) {
            (Face::PosZ, 2, 1) => 255,
            (Face::PosZ, 1, 2) => 100,
            (Face::PosZ, 2, 2) => 50,
            _ => 0,
        };
        [r, 0, 0, 255]
    });
    // α = 0.25, β = 0.5 between columns 1, 2 and rows 1, 2.
    let d = at(4, 1.0, 0.25, 1.0, 0.5);

    // fixed8: wx = 64, wy = 128. top = 0 + ((255·64 + 128) >> 8) = 64;
    // bottom = 100 + ((−50·64 + 128) >> 8) = 100 + (−3072 >> 8) = 88;
    // out = 64 + ((24·128 + 128) >> 8) = 64 + 12 = 76.
    let fixed = sampler(&map, Filter::Linear, false, FilterModel::Fixed8).texture(d);
    assert_eq!(fixed, Vec4::new(byte(76), 0.0, 0.0, byte(255)));

    // mesa-float: top = fma(0.25, b255 − 0, 0), bottom = fma(0.25, b50 − b100, b100),
    // out = fma(0.5, bottom − top, top), each fused.
    let top = 0.25f32.mul_add(byte(255), 0.0);
    let bottom = 0.25f32.mul_add(byte(50) - byte(100), byte(100));
    let want = 0.5f32.mul_add(bottom - top, top);
    let mesa = sampler(&map, Filter::Linear, false, FilterModel::MesaFloat).texture(d);
    assert_eq!(mesa.x, want);
    assert_eq!(mesa.w, byte(255));

    // exact, in f64: ((0·0.75 + 255·0.25)·0.5 + (100·0.75 + 50·0.25)·0.5) / 255.
    let exact = sampler(&map, Filter::Linear, false, FilterModel::Exact).texture(d);
    let want = (255.0 * 0.25 * 0.5 + (100.0 * 0.75 + 50.0 * 0.25) * 0.5) / 255.0f64;
    assert!((f64::from(exact.x) - want).abs() < 1e-7, "{} vs {want}", exact.x);
}

/// Each model stays within its own error of the exact one, on every face, edge and corner of
/// random maps, and fixed8 returns whole bytes.
#[test]
fn models_stay_within_their_error_of_exact() {
    for size in [1, 2, 3, 16] {
        let map = random_map(size);
        for seamless in [false, true] {
            let exact = sampler(&map, Filter::Linear, seamless, FilterModel::Exact);
            let mesa = sampler(&map, Filter::Linear, seamless, FilterModel::MesaFloat);
            let fixed = sampler(&map, Filter::Linear, seamless, FilterModel::Fixed8);
            let (mut worst_mesa, mut worst_fixed) = (0.0f32, 0.0f32);
            for d in directions(size) {
                let e = exact.texture(d);
                worst_mesa = worst_mesa.max((mesa.texture(d) - e).abs().max_element());
                let f = fixed.texture(d);
                worst_fixed = worst_fixed.max((f - e).abs().max_element());
                for c in f.to_array() {
                    let steps = c * 255.0;
                    assert!((steps - steps.round()).abs() < 1e-3, "fixed8 gave {c}, not a byte");
                }
            }
            // Float rounding only: a few ulps of 1.
            assert!(worst_mesa <= 4.0 * f32::EPSILON, "size {size}: mesa-float {worst_mesa}");
            // 8-bit weights (half a 256th of a texel step) and three rounded lerps: 1.5 steps
            // at most, plus a rounded corner mean.
            assert!(
                worst_fixed <= 2.0 / 255.0,
                "size {size}: fixed8 {}",
                worst_fixed * 255.0
            );
        }
    }
}

/// At a seamless corner, moving the missing texel's weight onto the other three (mesa-float)
/// equals, to rounding, averaging them into the missing texel (exact).
#[test]
fn corner_weights_match_the_corner_average() {
    let map = random_map(4);
    let mesa = sampler(&map, Filter::Linear, true, FilterModel::MesaFloat);
    let exact = sampler(&map, Filter::Linear, true, FilterModel::Exact);
    // Near +Z's corner with +X and +Y (s·W − ½ past W − 1, t·W − ½ below 0, W = 4).
    for (s, t) in [(0.9375, 0.094), (0.975, 0.075), (0.8875, 0.019)] {
        let d = face_direction(Face::PosZ, s, t);
        let (m, e) = (mesa.texture(d), exact.texture(d));
        assert!((m - e).abs().max_element() <= 4.0 * f32::EPSILON, "{d}: {m} vs {e}");
        assert_ne!(m, Vec4::ZERO);
    }
}

/// The four-lane entry points run the model lane by lane: the same values as single calls.
#[test]
fn lanes_follow_the_model() {
    let map = random_map(8);
    let dirs = directions(8);
    for model in [FilterModel::MesaFloat, FilterModel::Fixed8] {
        for seamless in [false, true] {
            let s = sampler(&map, Filter::Linear, seamless, model);
            for quad in dirs.chunks_exact(4) {
                let lanes = s.texture4([&quad[0], &quad[1], &quad[2], &quad[3]]);
                let one = [
                    s.texture(quad[0]),
                    s.texture(quad[1]),
                    s.texture(quad[2]),
                    s.texture(quad[3]),
                ];
                assert_eq!(lanes, one, "{model:?}");
                for c in 0..4 {
                    let lanes = s.texture_channel4([&quad[0], &quad[1], &quad[2], &quad[3]], c);
                    assert_eq!(lanes, one.map(|v| v[c]), "{model:?} channel {c}");
                }
            }
        }
    }
}

/// Under fixed8 the located weights are the 8.8 ones, in 256ths.
#[test]
fn fixed8_locates_its_own_weights() {
    let map = random_map(4);
    let d = at(4, 1.0, 0.25, 2.0, 0.75);
    let loc = sampler(&map, Filter::Linear, false, FilterModel::Fixed8)
        .locate(d)
        .unwrap();
    assert_eq!((loc.i0, loc.j0), (1, 2));
    assert_eq!((loc.alpha, loc.beta), (64.0 / 256.0, 192.0 / 256.0));
}
