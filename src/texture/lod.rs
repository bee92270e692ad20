//! The level of detail of a quad's cube-map lookups (GL 4.6 §8.14.1): the spec's exact scale
//! factor ([`quad_lod`]), the same for two quads at once in SIMD lanes ([`quad_lod_pair`]), and
//! Mesa gallivm's ([`quad_lod_gallivm`], with its [`fast_log2`]). The rules are those of the
//! mipmapped sampler (`mip.rs`, items 2 and 4).

use glam::{Vec3, Vec4};
use prism_shaders::lanes::{Vec3x8, Wide};

use super::Face;
use super::select::{FaceTie, face_table};
/// The components of `v` in the frame of `face`: `(sc, tc, m)` with `m` along the face's
/// outward axis (GL 4.6 Table 8.19; for the direction that selected the face, `m = |ma|`).
#[inline]
fn face_frame(face: Face, v: Vec3) -> (f32, f32, f32) {
    match face {
        Face::PosX => (-v.z, -v.y, v.x),
        Face::NegX => (v.z, -v.y, -v.x),
        Face::PosY => (v.x, v.z, v.y),
        Face::NegY => (v.x, -v.z, -v.y),
        Face::PosZ => (v.x, -v.y, v.z),
        Face::NegZ => (-v.x, -v.y, -v.z),
    }
}

/// The level of detail `λ` of one quad's lookups `dirs` (lanes in [`crate::QUAD_ORDER`]) on a
/// cube map of `size` texels a side, under the tie rule `tie`: see the module's rule. The
/// zero, NaN or infinite direction, and NaN derivatives, give 0 (the base level); no change
/// across the quad gives `-∞` (magnification).
pub fn quad_lod(dirs: [&Vec3; 4], size: u32, tie: FaceTie) -> f32 {
    let p = *dirs[0];
    if !p.is_finite() {
        return 0.0;
    }
    let (face, sc, tc, m) = face_table(p, tie);
    if m == 0.0 {
        return 0.0;
    }
    let (s_over, t_over, half_inv) = (sc / m, tc / m, 0.5 / m);
    // The face coordinates' change along one screen axis, from the direction's change `d`.
    let along = |d: Vec3| {
        let (dsc, dtc, dm) = face_frame(face, d);
        let (ds, dt) = ((dsc - s_over * dm) * half_inv, (dtc - t_over * dm) * half_inv);
        (ds * ds + dt * dt).sqrt()
    };
    let (x, y) = (along(*dirs[1] - p), along(*dirs[2] - p));
    if x.is_nan() || y.is_nan() {
        return 0.0;
    }
    (size as f32 * x.max(y)).log2()
}

/// [`quad_lod`] of two quads at once (lanes 0–3 and 4–7 of `dirs`, each in
/// [`crate::QUAD_ORDER`]): the same two values. The two screen axes of both quads are the four
/// lanes of one vector, and each lane takes `quad_lod`'s operations in its order: the face of
/// its quad's first lookup (the major axis by compares under the tie rule, the face table by
/// bit selects and sign flips, which are exact), the quotient rule, the length; then each quad's
/// larger length and its `log2`, with `quad_lod`'s special cases.
#[inline(always)]
pub fn quad_lod_pair(dirs: &Vec3x8, size: u32, tie: FaceTie) -> [f32; 2] {
    // Lane k is quad k / 2 along screen axis k % 2: its first lookup and the one a pixel along.
    let lanes = |c: &Wide, l: [usize; 4]| Vec4::new(c[l[0]], c[l[1]], c[l[2]], c[l[3]]);
    let [px, py, pz] = [&dirs.x, &dirs.y, &dirs.z].map(|c| lanes(c, [0, 0, 4, 4]));
    let [dx, dy, dz] = [&dirs.x, &dirs.y, &dirs.z].map(|c| lanes(c, [1, 2, 5, 6]));
    let (dx, dy, dz) = (dx - px, dy - py, dz - pz);
    let (ax, ay, az) = (px.abs(), py.abs(), pz.abs());
    let finite = px.is_finite_mask() & py.is_finite_mask() & pz.is_finite_mask();
    let (is_x, is_y) = match tie {
        FaceTie::PreferZ => {
            let is_z = az.cmpge(ax.max(ay));
            let is_x = !is_z & ax.cmpgt(ay);
            (is_x, !(is_z | is_x))
        }
        FaceTie::PreferX => {
            let is_x = ax.cmpge(ay) & ax.cmpge(az);
            (is_x, !is_x & ay.cmpge(az))
        }
    };
    let is_z = !(is_x | is_y);
    let zero = Vec4::ZERO;
    let positive = (is_x & px.cmpgt(zero)) | (is_y & py.cmpgt(zero)) | (is_z & pz.cmpgt(zero));
    // `face_frame` in lanes: +X (−z, −y, x), −X (z, −y, −x), +Y (x, z, y), −Y (x, −z, −y),
    // +Z (x, −y, z), −Z (−x, −y, −z).
    let signed = |v: Vec4| Vec4::select(positive, v, -v);
    let frame = |x: Vec4, y: Vec4, z: Vec4| {
        let sc = Vec4::select(is_x, -signed(z), Vec4::select(is_y, x, signed(x)));
        let tc = Vec4::select(is_y, signed(z), -y);
        let m = signed(Vec4::select(is_x, x, Vec4::select(is_y, y, z)));
        (sc, tc, m)
    };
    let ((sc, tc, m), (dsc, dtc, dm)) = (frame(px, py, pz), frame(dx, dy, dz));
    let (s_over, t_over, half_inv) = (sc / m, tc / m, Vec4::splat(0.5) / m);
    let (ds, dt) = ((dsc - s_over * dm) * half_inv, (dtc - t_over * dm) * half_inv);
    let length = (ds * ds + dt * dt).to_array().map(f32::sqrt);
    let framed = (finite & m.cmpne(zero)).bitmask();
    let lod = |q: usize| {
        let (x, y) = (length[2 * q], length[2 * q + 1]);
        if framed & (1 << (2 * q)) == 0 || x.is_nan() || y.is_nan() {
            return 0.0;
        }
        (size as f32 * x.max(y)).log2()
    };
    [lod(0), lod(1)]
}

/// The level of detail of one quad's lookups `dirs` (lanes in [`crate::QUAD_ORDER`]) on a
/// cube map of `size` texels a side as Mesa's gallivm computes it by default: rule 4 of the
/// module's documentation, step by step in gallivm's order of operations. The face tie rule
/// is gallivm's own (`z` on a tie with the largest, then `y` over `x`).
pub fn quad_lod_gallivm(dirs: [&Vec3; 4], size: u32) -> f32 {
    // The GPU's first pixel is the quad's top-left; lane 0 here is its bottom-left.
    let (p, right, below) = (*dirs[2], *dirs[3], *dirs[0]);
    let a = p.abs();
    let (z_major, x_major) = (a.z >= a.x.max(a.y), a.x > a.y);
    let major = |v: Vec3| {
        if z_major {
            v.z
        } else if x_major {
            v.x
        } else {
            v.y
        }
    };
    let ma = major(p);
    // The minor coordinates mirrored by the face (GL's table), by the sign bit of `ma`.
    let signed = |v: f32| if ma.is_sign_negative() { -v } else { v };
    let minor = |v: Vec3| {
        if z_major {
            (signed(v.x), -v.y)
        } else if x_major {
            (signed(-v.z), -v.y)
        } else {
            (v.x, signed(v.z))
        }
    };
    let ima = 1.0 / ma;
    let imahalf = 0.5 * ima;
    let (sc, tc) = minor(p);
    let w = size as f32;
    // The squared length of `(ds, dt)·W` along one screen axis, from the direction's change.
    let squared = |d: Vec3| {
        let (dsc, dtc) = minor(d);
        let madivma = major(d) * ima;
        let ds = (dsc - madivma * sc) * imahalf * w;
        let dt = (dtc - madivma * tc) * imahalf * w;
        ds * ds + dt * dt
    };
    let (x, y) = (squared(right - p), squared(below - p));
    let rho2 = if x > y { x } else { y };
    let rho2 = if rho2.is_finite() { rho2 } else { 0.0 };
    0.5 * fast_log2(rho2)
}

/// gallivm's `lp_build_fast_log2`: `x = m·2ᵉ` (`m` in `[1, 2)`, read from the bits) gives
/// `e − 1 + m`, piecewise linear between the powers of two, where it is exact.
pub fn fast_log2(x: f32) -> f32 {
    let bits = x.to_bits();
    let e = ((bits >> 23) & 0xff) as i32 - 127 - 1;
    let m = f32::from_bits(bits & 0x007f_ffff | 0x3f80_0000);
    e as f32 + m
}
