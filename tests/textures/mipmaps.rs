//! Mipmapped cube maps: the levels (the box filter, exactly), the level of detail of a quad
//! against closed forms and an f64 numerical derivative (the spec's, and Mesa gallivm's), and
//! the level blend. The lane forms are in `mip_lanes.rs`.

use glam::{DVec3, Vec3, Vec4};
use prism::texture::{
    CubeSampler, Face, FaceTie, Filter, FilterModel, MipLevels, MipSampler, face_direction, fast_log2, levels_at,
    quad_lod, quad_lod_gallivm,
};
use prism_shaders::SamplerCube;

use crate::common::{Rng, random_map};

#[test]
fn each_level_is_the_rounded_mean_of_the_four_texels_above_it() {
    for size in [1, 2, 5, 8, 64] {
        let base = random_map(size, u64::from(size));
        let levels = MipLevels::new(&base);
        // Sizes halve (rounding down) to 1×1.
        let mut expected = Vec::new();
        let mut n = size;
        while n > 1 {
            n /= 2;
            expected.push(n);
        }
        let sizes: Vec<u32> = (1..=levels.count()).map(|k| levels.level(k).unwrap().size()).collect();
        assert_eq!(sizes, expected, "base {size}");
        assert!(levels.level(0).is_none() && levels.level(levels.count() + 1).is_none());
        for k in 1..=levels.count() {
            let (above, level) = (
                if k == 1 { &base } else { levels.level(k - 1).unwrap() },
                levels.level(k).unwrap(),
            );
            for face in Face::ALL {
                for j in 0..level.size() {
                    for i in 0..level.size() {
                        let t = |di, dj| above.texel_rgba8(face, 2 * i + di, 2 * j + dj).unwrap().map(u32::from);
                        let [a, b, c, d] = [t(0, 0), t(1, 0), t(0, 1), t(1, 1)];
                        let mean: [u8; 4] = std::array::from_fn(|ch| ((a[ch] + b[ch] + c[ch] + d[ch] + 2) / 4) as u8);
                        assert_eq!(
                            level.texel_rgba8(face, i, j).unwrap(),
                            mean,
                            "level {k} {face:?} {i},{j}"
                        );
                    }
                }
            }
        }
    }
}

/// A quad whose directions step `delta` in `s` along x and in `t` along y on `face`, from
/// `(s, t)`, each lane scaled by `scale`.
fn face_quad(face: Face, (s, t): (f32, f32), delta: f32, scale: f32) -> [Vec3; 4] {
    prism::QUAD_ORDER.map(|(dx, dy)| face_direction(face, s + delta * dx as f32, t + delta * dy as f32) * scale)
}

pub fn refs(q: &[Vec3; 4]) -> [&Vec3; 4] {
    [&q[0], &q[1], &q[2], &q[3]]
}

#[test]
fn the_level_of_detail_is_log2_of_the_texels_a_pixel_steps() {
    // On the face's plane (|ma| = 1 in every lane) s and t change by exactly `delta` a pixel:
    // ρ = size·delta. Scaling every lane by one factor changes nothing.
    for face in Face::ALL {
        for (size, delta) in [
            (256, 1.0 / 256.0),
            (256, 4.0 / 256.0),
            (64, 0.1),
            (1024, 1e-5),
            (16, 0.01),
        ] {
            for scale in [1.0, 3.7, 1e-3, 250.0] {
                let q = face_quad(face, (0.3, 0.6), delta, scale);
                let lambda = quad_lod(refs(&q), size, FaceTie::PreferZ);
                let exact = (f64::from(size) * f64::from(delta)).log2();
                // The f32 lanes hold `delta` to about 1.2e-7 (s near 1/2, |sc| < 1).
                let allowed = 2e-3 + 2.0 * 1.2e-7 / f64::from(delta) / std::f64::consts::LN_2;
                assert!(
                    (f64::from(lambda) - exact).abs() < allowed,
                    "{face:?} size {size} delta {delta} scale {scale}: {lambda} vs {exact}"
                );
            }
        }
    }
    // No change across the quad magnifies; the zero, NaN and infinite first lane read the base.
    let same = [Vec3::new(0.2, 0.3, 1.0); 4];
    assert_eq!(quad_lod(refs(&same), 256, FaceTie::PreferZ), f32::NEG_INFINITY);
    for first in [Vec3::ZERO, Vec3::NAN, Vec3::new(f32::INFINITY, 0.0, 1.0)] {
        let q = [first, Vec3::X, Vec3::Y, Vec3::Z];
        assert_eq!(quad_lod(refs(&q), 256, FaceTie::PreferZ), 0.0, "{first}");
    }
    let q = [Vec3::Z, Vec3::NAN, Vec3::Z, Vec3::Z];
    assert_eq!(quad_lod(refs(&q), 256, FaceTie::PreferZ), 0.0);
}

/// Face coordinates `(s, t)` of `d` on `face` in f64, as GL 4.6 §8.13 writes them.
fn face_st(face: Face, d: DVec3) -> (f64, f64) {
    let (sc, tc, m) = match face {
        Face::PosX => (-d.z, -d.y, d.x),
        Face::NegX => (d.z, -d.y, -d.x),
        Face::PosY => (d.x, d.z, d.y),
        Face::NegY => (d.x, -d.z, -d.y),
        Face::PosZ => (d.x, -d.y, d.z),
        Face::NegZ => (-d.x, -d.y, -d.z),
    };
    ((sc / m + 1.0) / 2.0, (tc / m + 1.0) / 2.0)
}

#[test]
fn the_level_of_detail_is_the_derivative_of_the_face_coordinates() {
    // Random directions and small random changes: λ from the quotient rule in f32 against the
    // face coordinates' derivative taken numerically in f64 (central differences on the first
    // lane's face), so a wrong sign or a missing term shows.
    let mut rng = Rng(99);
    let mut worst = 0.0f64;
    for _ in 0..20_000 {
        let p = Vec3::new(
            rng.range(-1.0, 1.0) as f32,
            rng.range(-1.0, 1.0) as f32,
            rng.range(-1.0, 1.0) as f32,
        );
        if p.abs().max_element() < 0.05 {
            continue;
        }
        let step = 10f64.powf(rng.range(-5.0, -2.0)) as f32;
        let dx = Vec3::new(
            rng.range(-1.0, 1.0) as f32,
            rng.range(-1.0, 1.0) as f32,
            rng.range(-1.0, 1.0) as f32,
        ) * step;
        let dy = Vec3::new(
            rng.range(-1.0, 1.0) as f32,
            rng.range(-1.0, 1.0) as f32,
            rng.range(-1.0, 1.0) as f32,
        ) * step;
        let q = [p, p + dx, p + dy, p + dx + dy];
        let face = prism::texture::select_face(p, FaceTie::PreferZ).unwrap().face;
        let size = 512;
        let got = quad_lod(refs(&q), size, FaceTie::PreferZ);
        // Along the lanes' differences as f32 holds them.
        let derivative = |d: Vec3| {
            let (p, d) = (p.as_dvec3(), d.as_dvec3());
            let h = 1e-6;
            let (a, b) = (face_st(face, p + d * h), face_st(face, p - d * h));
            (((a.0 - b.0) / (2.0 * h)).powi(2) + ((a.1 - b.1) / (2.0 * h)).powi(2)).sqrt()
        };
        let exact = (f64::from(size) * derivative(q[1] - q[0]).max(derivative(q[2] - q[0]))).log2();
        // f32 differences of lanes `step` apart carry ~1e-7/step of relative error.
        let allowed = 1e-3 + 4.0 * 1.2e-7 / f64::from(step) / std::f64::consts::LN_2;
        let err = (f64::from(got) - exact).abs();
        assert!(err < allowed, "{p} {dx} {dy}: {got} vs {exact}");
        worst = worst.max(err);
    }
    assert!(worst > 0.0);
}

#[test]
fn gallivm_log2_is_linear_between_the_powers_of_two() {
    // Exact at powers of two; `m·2ᵉ` gives `e + m − 1`; at most 0.0861 below log2.
    for e in -20..20 {
        let p = 2f32.powi(e);
        assert_eq!(fast_log2(p), e as f32);
        assert_eq!(fast_log2(1.5 * p), e as f32 + 0.5);
        assert_eq!(fast_log2(1.25 * p), e as f32 + 0.25);
    }
    let mut worst = 0.0f64;
    for k in 0..10_000 {
        let x = 1.0 + k as f32 / 10_000.0;
        let err = f64::from(x).log2() - f64::from(fast_log2(x));
        assert!((0.0..0.0861).contains(&err), "{x}: {err}");
        worst = worst.max(err);
    }
    // The largest gap, at m = 1/ln 2: 1 − (1 + ln ln 2)/ln 2 = 0.08607.
    assert!((worst - 0.08607).abs() < 1e-4, "{worst}");
    // Zero is far below any level: magnification.
    assert!(fast_log2(0.0) < -100.0);
}

#[test]
fn gallivm_level_of_detail_is_half_its_log2_of_rho_squared() {
    // On the face's plane s changes by exactly `delta` a pixel along x and t along y:
    // ρ² = (size·delta)², so λ = ½·log2ᶠ((size·delta)²), from the GPU's first pixel.
    for face in Face::ALL {
        for (size, delta) in [(256, 1.0 / 256.0), (256, 4.0 / 256.0), (64, 0.1), (16, 0.01)] {
            for scale in [1.0, 3.7, 250.0] {
                let q = face_quad(face, (0.3, 0.6), delta, scale);
                let got = quad_lod_gallivm(refs(&q), size);
                let rho = f64::from(size) * f64::from(delta);
                let expected = 0.5 * f64::from(fast_log2((rho * rho) as f32));
                assert!(
                    (f64::from(got) - expected).abs() < 1e-3,
                    "{face:?} size {size} delta {delta} scale {scale}: {got} vs {expected}"
                );
                // Within gallivm's log2 error (halved) of the spec's λ, whose ρ is the longer
                // of the two axes' lengths, here equal.
                let spec = f64::from(quad_lod(refs(&q), size, FaceTie::PreferZ));
                assert!(
                    (spec - f64::from(got)).abs() < 0.044,
                    "{face:?}: {got} vs the spec's {spec}"
                );
            }
        }
    }
    // The first pixel is the top-left: lane 2 in QUAD_ORDER (y up), with lanes 3 and 0 as its
    // neighbours. A change in lane 1 alone (the bottom-right) changes nothing.
    let mut q = face_quad(Face::PosZ, (0.4, 0.4), 1.0 / 64.0, 1.0);
    let before = quad_lod_gallivm(refs(&q), 256);
    q[1] = face_direction(Face::PosZ, 0.9, 0.1);
    assert_eq!(quad_lod_gallivm(refs(&q), 256), before);
    // An infinite or NaN ρ² is 0 (magnified); no change across the quad too.
    let same = [Vec3::new(0.2, 0.3, 1.0); 4];
    assert!(quad_lod_gallivm(refs(&same), 256) < -60.0);
    let q = [Vec3::Z, Vec3::Z, Vec3::Z, Vec3::new(f32::NAN, 0.0, 1.0)];
    assert!(quad_lod_gallivm(refs(&q), 256) < -60.0);
}

#[test]
fn under_mesa_float_the_sampler_takes_gallivm_level_and_fused_blend() {
    let map = random_map(64, 5);
    let levels = MipLevels::new(&map);
    let q = face_quad(Face::NegX, (0.35, 0.55), 3.0 / 64.0, 1.0);
    for model in FilterModel::ALL {
        let sampler = MipSampler::new(CubeSampler::wgpu(&map).with_model(model), &levels);
        let expected = match model {
            FilterModel::MesaFloat => quad_lod_gallivm(refs(&q), 64),
            _ => quad_lod(refs(&q), 64, FaceTie::PreferZ),
        };
        assert_eq!(sampler.quad_lambda(refs(&q)), expected, "{model:?}");
        let (d1, d2, f) = sampler.quad_levels(refs(&q));
        assert!(d2 == d1 + 1 && f > 0.0, "{model:?}: between two levels");
        let at = |k: usize| {
            let base = CubeSampler::wgpu(levels.level(k).unwrap_or(&map)).with_model(model);
            base.texture(q[3])
        };
        let (a, b) = (at(d1), at(d2));
        let blended = match model {
            FilterModel::MesaFloat => Vec4::from_array(std::array::from_fn(|c| f.mul_add(b[c] - a[c], a[c]))),
            _ => a * (1.0 - f) + b * f,
        };
        assert_eq!(sampler.texture_quad(refs(&q))[3], blended, "{model:?}");
    }
}

/// The zero direction in a mipmapped quad: under `MesaFloat` the corner `s = t = 0` of +Z, as
/// gallivm's lookups with derivatives give it, at the quad's levels; under the other models the
/// centre of +Z, as without mipmaps. A quad whose first lane is the zero direction has NaN
/// derivatives, so the base level.
#[test]
fn a_mipmapped_zero_direction_reads_gallivm_corner_under_mesa_float() {
    use prism::texture::ZeroDirection;
    let map = random_map(64, 9);
    let levels = MipLevels::new(&map);
    let mut q = face_quad(Face::PosZ, (0.45, 0.5), 9.0 / 64.0, 1.0);
    q[3] = Vec3::ZERO;
    for model in FilterModel::ALL {
        let sampler = MipSampler::new(CubeSampler::wgpu(&map).with_model(model), &levels);
        let (d1, d2, f) = sampler.quad_levels(refs(&q));
        assert!(d2 == d1 + 1 && f > 0.0, "{model:?}: between two levels");
        let rule = match model {
            FilterModel::MesaFloat => ZeroDirection::FaceCorner,
            _ => ZeroDirection::FaceCentre,
        };
        let at = |k: usize| {
            let base = CubeSampler::wgpu(levels.level(k).unwrap_or(&map)).with_model(model);
            base.with_zero_direction(rule).texture(Vec3::ZERO)
        };
        let (a, b) = (at(d1), at(d2));
        let blended = match model {
            FilterModel::MesaFloat => Vec4::from_array(std::array::from_fn(|c| f.mul_add(b[c] - a[c], a[c]))),
            _ => a * (1.0 - f) + b * f,
        };
        assert_eq!(sampler.texture_quad(refs(&q))[3], blended, "{model:?}");
        assert_eq!(sampler.texture4(refs(&q))[3], blended, "{model:?}: the lanes");
    }
    // The first lane (the GPU's top-left) the zero direction: the base level alone.
    let mut q = face_quad(Face::PosZ, (0.45, 0.5), 9.0 / 64.0, 1.0);
    q[2] = Vec3::ZERO;
    let sampler = MipSampler::new(CubeSampler::wgpu(&map).with_model(FilterModel::MesaFloat), &levels);
    assert_eq!(sampler.quad_levels(refs(&q)), (0, 0, 0.0));
}

#[test]
fn the_levels_blended_follow_lambda() {
    assert_eq!(levels_at(f32::NEG_INFINITY, 8), (0, 0, 0.0));
    assert_eq!(levels_at(-0.5, 8), (0, 0, 0.0));
    assert_eq!(levels_at(0.0, 8), (0, 0, 0.0));
    assert_eq!(levels_at(f32::NAN, 8), (0, 0, 0.0));
    assert_eq!(levels_at(0.25, 8), (0, 1, 0.25));
    assert_eq!(levels_at(2.0, 8), (2, 3, 0.0));
    assert_eq!(levels_at(7.75, 8), (7, 8, 0.75));
    assert_eq!(levels_at(8.0, 8), (8, 8, 0.0));
    assert_eq!(levels_at(f32::INFINITY, 8), (8, 8, 0.0));
    assert_eq!(levels_at(3.0, 0), (0, 0, 0.0));
}

#[test]
fn a_quad_between_two_levels_blends_their_lookups() {
    // Independently of MipSampler: the two levels' own samplers, mixed by hand.
    let base = random_map(64, 7);
    let levels = MipLevels::new(&base);
    let sampler = CubeSampler::new(&base, Filter::Linear, true);
    let mip = MipSampler::new(sampler, &levels);
    // λ = log2(64·delta) = 2.5: levels 2 and 3, half each.
    let delta = 2f32.powf(2.5) / 64.0;
    let q = face_quad(Face::NegY, (0.41, 0.27), delta, 1.0);
    let (d1, d2, f) = mip.quad_levels(refs(&q));
    assert_eq!((d1, d2), (2, 3));
    assert!((f - 0.5).abs() < 1e-3, "{f}");
    let at = |k: usize| CubeSampler::new(levels.level(k).unwrap(), Filter::Linear, true);
    let got = mip.texture_quad(refs(&q));
    for l in 0..4 {
        let want = at(2).texture(q[l]) * (1.0 - f) + at(3).texture(q[l]) * f;
        assert_eq!(got[l], want, "lane {l}");
    }
    // Past the last level, the 1×1 level: the mean of each face, rounded at each halving.
    let q = face_quad(Face::PosZ, (0.5, 0.5), 2.0, 1.0);
    let last = levels.level(levels.count()).unwrap().texel(Face::PosZ, 0, 0).unwrap();
    assert_eq!(mip.texture_quad(refs(&q))[0], last);
    // A lookup outside a quad reads the base level.
    assert_eq!(mip.texture(q[0]), sampler.texture(q[0]));
}
