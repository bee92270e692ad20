//! Cube map texture unit (GL 4.6 §8.13–8.14): face selection against an independent f64 table,
//! filtering, seamless edges and corners (loading: `cubemap_files.rs`).

use glam::{DVec3, Vec3, Vec4};
use prism::texture::{CubeMap, CubeSampler, Face, FaceTie, Filter, face_direction, select_face};
use prism_shaders::SamplerCube;
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------------
// Test maps and the independent reference.

/// A map whose texel `(i, j)` of each face holds a pseudo-random value: a wrong texel shows.
fn random_map(size: u32) -> CubeMap {
    let mut state = 0x2545_f491_u32;
    let faces: Vec<Vec<u8>> = (0..6)
        .map(|_| {
            (0..size * size * 4)
                .map(|_| {
                    state ^= state << 13;
                    state ^= state >> 17;
                    state ^= state << 5;
                    (state >> 24) as u8
                })
                .collect()
        })
        .collect();
    CubeMap::from_rgba8(size, std::array::from_fn(|f| faces[f].as_slice())).unwrap()
}

/// A map whose texels are a smooth function of their direction: `rgb = (d + 1)/2`, `a = 1`.
fn smooth_map(size: u32) -> CubeMap {
    let faces: Vec<Vec<u8>> = Face::ALL
        .iter()
        .map(|&face| {
            let mut out = Vec::new();
            for j in 0..size {
                for i in 0..size {
                    let (s, t) = ((i as f32 + 0.5) / size as f32, (j as f32 + 0.5) / size as f32);
                    let d = face_direction(face, s, t).normalize();
                    let c = (d + 1.0) * 0.5 * 255.0 + 0.5;
                    out.extend([c.x as u8, c.y as u8, c.z as u8, 255]);
                }
            }
            out
        })
        .collect();
    CubeMap::from_rgba8(size, std::array::from_fn(|f| faces[f].as_slice())).unwrap()
}

/// GL 4.6 §8.13's table in f64, written out again from the specification: `(face, s, t)`, with
/// ties broken X before Y before Z (the test directions here have no ties).
fn reference_select(r: DVec3) -> (Face, f64, f64) {
    let (ax, ay, az) = (r.x.abs(), r.y.abs(), r.z.abs());
    let (face, sc, tc, ma) = if ax >= ay && ax >= az {
        if r.x > 0.0 {
            (Face::PosX, -r.z, -r.y, r.x)
        } else {
            (Face::NegX, r.z, -r.y, r.x)
        }
    } else if ay >= az {
        if r.y > 0.0 {
            (Face::PosY, r.x, r.z, r.y)
        } else {
            (Face::NegY, r.x, -r.z, r.y)
        }
    } else if r.z > 0.0 {
        (Face::PosZ, r.x, -r.y, r.z)
    } else {
        (Face::NegZ, -r.x, -r.y, r.z)
    };
    (face, (sc / ma.abs() + 1.0) / 2.0, (tc / ma.abs() + 1.0) / 2.0)
}

/// The outward axis of each face, and two unit axes spanning it (in no particular orientation).
fn face_axes(face: Face) -> (DVec3, DVec3, DVec3) {
    let n = [DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z][face.index()];
    let (u, v) = match face.index() / 2 {
        0 => (DVec3::Y, DVec3::Z),
        1 => (DVec3::Z, DVec3::X),
        _ => (DVec3::X, DVec3::Y),
    };
    (n, u, v)
}

/// The texel `(i, j)` of `face` as f64.
fn texel64(map: &CubeMap, face: Face, i: u32, j: u32) -> [f64; 4] {
    map.texel(face, i, j).unwrap().to_array().map(f64::from)
}

/// Independent bilinear of a face interior in f64.
fn reference_bilinear(map: &CubeMap, face: Face, s: f64, t: f64) -> [f64; 4] {
    let n = map.size() as f64;
    let (u, v) = (s * n - 0.5, t * n - 0.5);
    let (i0, j0) = (u.floor(), v.floor());
    let (a, b) = (u - i0, v - j0);
    let (i0, j0) = (i0 as u32, j0 as u32);
    let [t00, t10, t01, t11] = [(0, 0), (1, 0), (0, 1), (1, 1)].map(|(di, dj)| texel64(map, face, i0 + di, j0 + dj));
    std::array::from_fn(|c| (t00[c] * (1.0 - a) + t10[c] * a) * (1.0 - b) + (t01[c] * (1.0 - a) + t11[c] * a) * b)
}

/// Every combination of filter and seam mode, with both tie rules.
fn samplers(map: &CubeMap) -> Vec<CubeSampler<'_>> {
    let mut out = Vec::new();
    for filter in [Filter::Nearest, Filter::Linear] {
        for seamless in [false, true] {
            for tie in [FaceTie::PreferZ, FaceTie::PreferX] {
                out.push(CubeSampler::new(map, filter, seamless).with_tie(tie));
            }
        }
    }
    out
}

fn assert_valid(v: Vec4, what: &str) {
    assert!(
        v.is_finite() && v.cmpge(Vec4::ZERO).all() && v.cmple(Vec4::ONE).all(),
        "{what}: {v}"
    );
}

// ---------------------------------------------------------------------------------------------
// Face selection.

/// Face centres and edge midpoints (pulled a little inside) land on the face and `s, t` the f64
/// table gives, and on its nearest texel.
#[test]
fn centres_and_edge_midpoints_match_the_table() {
    let map = random_map(16);
    for face in Face::ALL {
        let (n, u, v) = face_axes(face);
        let mut dirs = vec![n];
        for (a, b) in [(u, v), (-u, v), (v, u), (-v, u)] {
            dirs.push(n + a * 0.999);
            dirs.push(n + a * 0.999 + b * 0.3);
        }
        for d in dirs {
            let (rface, rs, rt) = reference_select(d);
            assert_eq!(rface, face);
            for tie in [FaceTie::PreferZ, FaceTie::PreferX] {
                let loc = map.locate_with(d.as_vec3(), tie).unwrap();
                assert_eq!(loc.face, face, "{d}");
                assert!((loc.s as f64 - rs).abs() < 1e-6 && (loc.t as f64 - rt).abs() < 1e-6);
                let w = map.size() as f64;
                assert_eq!((loc.i, loc.j), ((rs * w).floor() as u32, (rt * w).floor() as u32));
                let want = texel64(&map, face, loc.i, loc.j);
                let got = CubeSampler::new(&map, Filter::Nearest, false).texture(d.as_vec3());
                assert_eq!(got.to_array().map(f64::from), want, "{d}");
            }
        }
    }
}

/// The table's orientation, stated once by hand: on +Z, +x is to the right (s) and +y up (t = 0).
#[test]
fn orientation_of_pos_z_and_neg_y() {
    let right_top = select_face(Vec3::new(0.5, 0.5, 1.0), FaceTie::PreferZ).unwrap();
    assert_eq!((right_top.face, right_top.s, right_top.t), (Face::PosZ, 0.75, 0.25));
    let down = select_face(Vec3::new(0.5, -1.0, 0.5), FaceTie::PreferZ).unwrap();
    assert_eq!((down.face, down.s, down.t), (Face::NegY, 0.75, 0.25));
}

/// Directions exactly on edges and corners follow the tie rules; no read leaves the map.
#[test]
fn edges_and_corners_exactly() {
    let map = random_map(8);
    let mut dirs = Vec::new();
    for x in [-1.0f32, 0.0, 1.0] {
        for y in [-1.0f32, 0.0, 1.0] {
            for z in [-1.0f32, 0.0, 1.0] {
                dirs.push(Vec3::new(x, y, z));
            }
        }
    }
    for d in dirs {
        let pz = map.locate_with(d, FaceTie::PreferZ);
        let px = map.locate_with(d, FaceTie::PreferX);
        if d == Vec3::ZERO {
            assert!(pz.is_none() && px.is_none());
        } else {
            let (pz, px) = (pz.unwrap(), px.unwrap());
            let axis = |f: Face| f.index() / 2;
            let nonzero = |a: usize| d[a] != 0.0;
            // PreferZ takes the last nonzero axis among the largest, PreferX the first.
            assert_eq!(axis(pz.face), (0..3).rev().find(|&a| nonzero(a)).unwrap(), "{d}");
            assert_eq!(axis(px.face), (0..3).find(|&a| nonzero(a)).unwrap(), "{d}");
            for l in [pz, px] {
                assert!((0.0..=1.0).contains(&l.s) && (0.0..=1.0).contains(&l.t));
                assert!(l.i < 8 && l.j < 8 && (-1..8).contains(&l.i0) && (-1..8).contains(&l.j0));
            }
        }
        for sampler in samplers(&map) {
            let v = sampler.texture(d);
            assert_valid(v, &format!("{d} {sampler:?}"));
        }
    }
}

/// The zero direction samples the centre of +Z (−Z for z = −0.0) by default, as Mesa does, or
/// zero when asked; never NaN or a panic.
#[test]
fn zero_direction_samples_the_z_face_centre_or_zero() {
    use prism::texture::ZeroDirection;
    let map = random_map(4);
    for sampler in samplers(&map) {
        for (d, axis) in [
            (Vec3::ZERO, Vec3::Z),
            (Vec3::new(0.0, 0.0, -0.0), Vec3::NEG_Z),
            (Vec3::new(-0.0, -0.0, 0.0), Vec3::Z),
        ] {
            assert_eq!(sampler.texture(d), sampler.texture(axis), "{d} {sampler:?}");
            for c in 0..4 {
                assert_eq!(sampler.texture_channel(d, c), sampler.texture_channel(axis, c));
            }
            let zero = sampler.with_zero_direction(ZeroDirection::Zero);
            assert_eq!(zero.texture(d), Vec4::ZERO);
            assert_eq!(zero.texture_channel(d, 1), 0.0);
        }
    }
}

/// With `FaceCorner` the zero direction samples the corner `s = t = 0` of +Z (−Z for
/// z = −0.0): under the Z-first tie rule, what the direction of that corner samples; seamless
/// and bilinear, the mean of the three texels that meet there.
#[test]
fn zero_direction_at_the_face_corner_samples_the_corner() {
    use prism::texture::ZeroDirection;
    let map = random_map(4);
    for sampler in samplers(&map).into_iter().filter(|s| s.tie == FaceTie::PreferZ) {
        let corner = sampler.with_zero_direction(ZeroDirection::FaceCorner);
        for (d, face) in [
            (Vec3::ZERO, Face::PosZ),
            (Vec3::new(0.0, 0.0, -0.0), Face::NegZ),
            (Vec3::new(-0.0, -0.0, 0.0), Face::PosZ),
        ] {
            let towards = face_direction(face, 0.0, 0.0);
            assert_eq!(corner.texture(d), corner.texture(towards), "{d} {sampler:?}");
            assert_eq!(corner.texture_channel(d, 2), corner.texture_channel(towards, 2));
        }
        if sampler.seamless && sampler.filter == Filter::Linear {
            // +Z's corner s = t = 0 is where +Z, −X and +Y meet (GL's face table).
            let texel = |face, i, j| DVec3::from_slice(&texel64(&map, face, i, j)[..3]);
            let mean = (texel(Face::PosZ, 0, 0) + texel(Face::NegX, 3, 0) + texel(Face::PosY, 0, 3)) / 3.0;
            let got = corner.texture(Vec3::ZERO).truncate().as_dvec3();
            assert!((got - mean).abs().max_element() < 1e-6, "{got} against {mean}");
        }
    }
}

/// NaN and infinite directions give `Vec4::ZERO` (and channel 0), never NaN or a panic.
#[test]
fn degenerate_directions_give_zero() {
    let map = random_map(4);
    let inf = f32::INFINITY;
    let dirs = [
        Vec3::NAN,
        Vec3::new(f32::NAN, 1.0, 0.0),
        Vec3::new(inf, 0.0, 0.0),
        Vec3::new(-inf, inf, 1.0),
    ];
    for d in dirs {
        assert!(map.locate(d).is_none());
        for sampler in samplers(&map) {
            assert_eq!(sampler.texture(d), Vec4::ZERO, "{d}");
            for c in 0..6 {
                assert_eq!(sampler.texture_channel(d, c), 0.0);
            }
        }
    }
    // Extreme but finite directions still select a face.
    for d in [
        Vec3::splat(f32::MAX),
        Vec3::new(1e-45, -1e-45, 0.0),
        Vec3::splat(f32::MIN),
    ] {
        assert!(map.locate(d).is_some(), "{d}");
        for sampler in samplers(&map) {
            assert_valid(sampler.texture(d), &format!("{d}"));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Filtering on a face.

/// At texel centres bilinear reads exactly the texel nearest reads, seamless or not.
#[test]
fn nearest_and_bilinear_agree_on_texel_centres() {
    let map = random_map(8);
    for face in Face::ALL {
        for j in 0..8 {
            for i in 0..8 {
                let d = face_direction(face, (i as f32 + 0.5) / 8.0, (j as f32 + 0.5) / 8.0);
                let want = map.texel(face, i, j).unwrap();
                for sampler in samplers(&map) {
                    let got = sampler.texture(d);
                    assert!((got - want).abs().max_element() < 1e-6, "{face:?} {i} {j} {sampler:?}");
                }
            }
        }
    }
}

/// Bilinear inside a face equals an independent f64 bilinear of the table's `s, t`.
#[test]
fn bilinear_interior_matches_f64() {
    let map = random_map(16);
    let mut worst = 0.0f64;
    for face in Face::ALL {
        let (n, u, v) = face_axes(face);
        for k in 0..400 {
            let (a, b) = ((k % 20) as f64 / 20.0 * 1.8 - 0.9, (k / 20) as f64 / 20.0 * 1.8 - 0.9);
            let d = n + u * a + v * b;
            let (_, s, t) = reference_select(d);
            let want = reference_bilinear(&map, face, s, t);
            for seamless in [false, true] {
                let got = CubeSampler::new(&map, Filter::Linear, seamless).texture(d.as_vec3());
                for c in 0..4 {
                    worst = worst.max((got[c] as f64 - want[c]).abs());
                }
            }
        }
    }
    assert!(worst < 2e-5, "worst bilinear difference {worst}");
}

// ---------------------------------------------------------------------------------------------
// Seams.

/// The largest step between neighbouring samples of a sweep from `face` across `edge` (0..4:
/// left, right, top, bottom) at along-edge coordinate `along`, `steps` samples per texel.
fn sweep_jump(sampler: &CubeSampler<'_>, face: Face, edge: usize, along: f32, steps: u32) -> f32 {
    let n = sampler.map.size() as f32;
    let total = (4.0 * n) as u32 * steps / 4; // from a quarter face inside to a quarter beyond
    let mut prev: Option<Vec4> = None;
    let mut worst = 0.0f32;
    for k in 0..=total {
        let x = 0.75 + 0.5 * k as f32 / total as f32; // 0.75 ..= 1.25, edge at 1
        let (s, t) = match edge {
            0 => (1.0 - x, along),
            1 => (x, along),
            2 => (along, 1.0 - x),
            _ => (along, x),
        };
        let v = sampler.texture(face_direction(face, s, t));
        if let Some(p) = prev {
            worst = worst.max((v - p).abs().max_element());
        }
        prev = Some(v);
    }
    worst
}

/// Seamless bilinear is continuous across all 12 edges (each crossed from both faces, near its
/// middle and near both corners); non-seamless jumps at every one, by about a texel's change.
#[test]
fn seamless_is_continuous_across_every_edge() {
    let size = 8;
    let map = smooth_map(size);
    let steps = 64;
    // Interior bound: one sample step changes the smooth map by at most ~its gradient per step.
    let seamless = CubeSampler::new(&map, Filter::Linear, true);
    let clamped = CubeSampler::new(&map, Filter::Linear, false);
    let bound = 0.25 / steps as f32 + 2.0 / 255.0 / steps as f32 * 4.0;
    for tie in [FaceTie::PreferZ, FaceTie::PreferX] {
        for face in Face::ALL {
            for edge in 0..4 {
                for along in [0.03, 0.31, 0.5, 0.77, 0.97] {
                    let j = sweep_jump(&seamless.with_tie(tie), face, edge, along, steps);
                    assert!(j < bound, "{face:?} edge {edge} at {along}: jump {j} >= {bound}");
                    let jc = sweep_jump(&clamped.with_tie(tie), face, edge, along, steps);
                    assert!(jc > 0.03, "{face:?} edge {edge} at {along}: clamped jump only {jc}");
                }
            }
        }
    }
}

/// Non-seamless clamps: up to the edge only the face's own texels contribute.
#[test]
fn non_seamless_clamps_to_the_face() {
    let map = random_map(4);
    let clamped = CubeSampler::new(&map, Filter::Linear, false);
    let seamless = CubeSampler::new(&map, Filter::Linear, true);
    for face in Face::ALL {
        // (s, t) = (0.95, 0.625): the quad is columns 3..4 (one past the edge) of row 2 (t = 0.625
        // is row 2's centre), so clamping gives texel (3, 2) of this face.
        let d = face_direction(face, 0.95, 0.625);
        let want = map.texel(face, 3, 2).unwrap();
        assert!((clamped.texture(d) - want).abs().max_element() < 1e-6, "{face:?}");
        assert!((seamless.texture(d) - want).abs().max_element() > 1e-3, "{face:?}");
    }
}

/// At each of the 8 corners, the seamless sample is the mean of the three corner texels (the
/// missing fourth is their average), whichever face the tie rule picks; a direction just inside
/// the corner agrees.
#[test]
fn corners_average_three_texels() {
    let size = 8;
    let map = random_map(size);
    for x in [-1.0f32, 1.0] {
        for y in [-1.0f32, 1.0] {
            for z in [-1.0f32, 1.0] {
                let corner = Vec3::new(x, y, z);
                // The three faces' texels at this corner: nearest lookups just inside each face.
                let near = |d: Vec3| CubeSampler::new(&map, Filter::Nearest, false).texture(d);
                let texels = [
                    near(Vec3::new(x, 0.99 * y, 0.99 * z)),
                    near(Vec3::new(0.99 * x, y, 0.99 * z)),
                    near(Vec3::new(0.99 * x, 0.99 * y, z)),
                ];
                let mean = (texels[0] + texels[1] + texels[2]) / 3.0;
                for tie in [FaceTie::PreferZ, FaceTie::PreferX] {
                    let sampler = CubeSampler::wgpu(&map).with_tie(tie);
                    for d in [corner, corner * Vec3::new(1.0, 0.99999, 0.99999)] {
                        let got = sampler.texture(d);
                        assert!((got - mean).abs().max_element() < 2e-4, "{d} {tie:?}: {got} vs {mean}");
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// One channel.

proptest! {
    /// `texture_channel(c)` is exactly `texture()[c]`, for every filter and seam mode.
    #[test]
    fn texture_channel_equals_texture(x in -2.0f32..2.0, y in -2.0f32..2.0, z in -2.0f32..2.0,
                                      snap in 0u8..4) {
        // Snap some components to ±1 or 0 so edges and corners are hit as well as interiors.
        let snapped = |v: f32, k: u8| match (snap + k) % 4 { 0 => v.signum(), 1 => 0.0, _ => v };
        let d = Vec3::new(snapped(x, 0), snapped(y, 1), snapped(z, 3));
        let map = random_map(5);
        for sampler in samplers(&map) {
            let all = sampler.texture(d);
            for c in 0..4 {
                prop_assert_eq!(sampler.texture_channel(d, c).to_bits(), all[c].to_bits());
            }
            prop_assert_eq!(sampler.texture_channel(d, 4), 0.0);
        }
    }
}
