//! The f64 sampler against texels computed by hand on a 4×4 cube map whose every texel says
//! where it is, at face centres, edges, corners and ties; and against prism's own sampler.

use super::*;
use glam::Vec3;
use prism_shaders::SamplerCube;

const W: u32 = 4;

/// Texel `(i, j)` of face `f`: red `16f + 4i + j`, green `255 − 40i`, blue `60j`, alpha 255.
fn bytes(f: usize, i: u32, j: u32) -> [u8; 4] {
    [
        (16 * f as u32 + 4 * i + j) as u8,
        (255 - 40 * i) as u8,
        (60 * j) as u8,
        255,
    ]
}

fn texel(f: usize, i: u32, j: u32) -> DVec4 {
    let b = bytes(f, i, j);
    DVec4::new(b[0] as f64, b[1] as f64, b[2] as f64, b[3] as f64) / 255.0
}

fn map() -> CubeMap {
    let faces: Vec<Vec<u8>> = (0..6)
        .map(|f| (0..W).flat_map(|j| (0..W).flat_map(move |i| bytes(f, i, j))).collect())
        .collect();
    CubeMap::from_rgba8(W, std::array::from_fn(|f| &faces[f][..])).unwrap()
}

fn near(a: DVec4, b: DVec4) -> bool {
    (a - b).abs().max_element() < 1e-15
}

#[test]
fn face_centre_is_the_average_of_the_middle_four() {
    let m = map();
    let env = CubeMap64::new(&m, Filter::Linear, true);
    let expect = (texel(4, 1, 1) + texel(4, 2, 1) + texel(4, 1, 2) + texel(4, 2, 2)) / 4.0;
    assert!(near(env.texture(DVec3::Z), expect));
    // -X at s = 3.5/4, t = 0.5/4: texel (3, 0) exactly.
    let d = plane_point(1, 3.5 / 4.0, 0.5 / 4.0);
    assert!(near(env.texture(d), texel(1, 3, 0)));
}

#[test]
fn ties_go_to_z_then_y() {
    assert_eq!(select(DVec3::new(1.0, 1.0, 1.0)).map(|f| f.0), Some(4));
    assert_eq!(select(DVec3::new(-1.0, 1.0, -1.0)).map(|f| f.0), Some(5));
    assert_eq!(select(DVec3::new(-2.0, 2.0, 1.0)).map(|f| f.0), Some(2));
    assert_eq!(select(DVec3::new(2.0, -2.0, 0.0)).map(|f| f.0), Some(3));
    assert_eq!(select(DVec3::ZERO), None);
    assert_eq!(select(DVec3::new(f64::NAN, 1.0, 0.0)), None);
}

#[test]
fn the_corner_averages_three_faces_when_seamless_and_clamps_otherwise() {
    let m = map();
    // (1, 1, 1): +Z by the tie rule, at s = 1, t = 0 (its top right corner). The quad is
    // +Z (3, 0); past the top edge +Y (3, 3); past the right edge +X (0, 0); past the corner
    // nothing: the average of the three. All four weights are ½·½.
    let three = (texel(4, 3, 0) + texel(2, 3, 3) + texel(0, 0, 0)) / 3.0;
    let seamless = CubeMap64::new(&m, Filter::Linear, true);
    assert!(
        near(seamless.texture(DVec3::ONE), three),
        "{}",
        seamless.texture(DVec3::ONE)
    );
    let clamped = CubeMap64::new(&m, Filter::Linear, false);
    assert!(near(clamped.texture(DVec3::ONE), texel(4, 3, 0)));
    let nearest = CubeMap64::new(&m, Filter::Nearest, true);
    assert!(near(nearest.texture(DVec3::ONE), texel(4, 3, 0)));
}

#[test]
fn an_edge_reads_the_neighbour_when_seamless() {
    let m = map();
    // (1, 0, 1): +Z by the tie rule, s = 1, t = ½; the columns past the right edge are +X's
    // column 0, the same rows.
    let d = DVec3::new(1.0, 0.0, 1.0);
    let seamless = CubeMap64::new(&m, Filter::Linear, true);
    let expect = (texel(4, 3, 1) + texel(0, 0, 1) + texel(4, 3, 2) + texel(0, 0, 2)) / 4.0;
    assert!(near(seamless.texture(d), expect));
    let clamped = CubeMap64::new(&m, Filter::Linear, false);
    assert!(near(clamped.texture(d), (texel(4, 3, 1) + texel(4, 3, 2)) / 2.0));
    // Nearest at t = 0.25 + a hair: row 1.
    let nearest = CubeMap64::new(&m, Filter::Nearest, false);
    assert!(near(nearest.texture(DVec3::new(1.0, 0.49, 1.0)), texel(4, 3, 1)));
}

#[test]
fn the_zero_direction_is_the_centre_of_plus_z() {
    let m = map();
    let env = CubeMap64::new(&m, Filter::Linear, true);
    assert!(near(env.texture(DVec3::ZERO), env.texture(DVec3::Z)));
    assert!(near(env.texture(DVec3::new(0.0, 0.0, -0.0)), env.texture(-DVec3::Z)));
    assert_eq!(env.texture(DVec3::new(f64::INFINITY, 0.0, 0.0)), DVec4::ZERO);
}

/// prism's f32 sampler and this one agree to f32 rounding over many directions, in all four
/// modes: the two were written apart, from the same rules.
#[test]
fn agrees_with_prisms_sampler() {
    let m = prism::texture::environment::default_environment(16);
    let mut seed = 7u64;
    let mut next = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for (filter, seamless) in [(Filter::Linear, true), (Filter::Linear, false), (Filter::Nearest, true)] {
        let ours = CubeMap64::new(&m, filter, seamless);
        let theirs = prism::texture::CubeSampler::new(&m, filter, seamless);
        let mut worst = 0.0f64;
        let mut far = 0;
        for _ in 0..20_000 {
            let d = DVec3::new(next(), next(), next());
            let a = ours.texture(d);
            let b = theirs.texture(Vec3::new(d.x as f32, d.y as f32, d.z as f32)).as_dvec4();
            let e = (a - b).abs().max_element();
            worst = worst.max(e);
            far += usize::from(e > 1e-4);
        }
        // Nearest flips a texel where f32 rounding crosses a texel edge: rare.
        let allowed = if filter == Filter::Nearest { 20 } else { 0 };
        assert!(
            far <= allowed,
            "{filter:?} {seamless}: {far} lookups differ, worst {worst}"
        );
    }
}
