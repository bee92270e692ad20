//! Mipmapped cube maps (GL 4.6 §8.14): the levels, the level of detail of a quad's lookups, and
//! `LINEAR_MIPMAP_LINEAR` filtering.
//!
//! 1. **Levels** ([`MipLevels`]): level `k + 1` is level `k` halved, each texel the rounded
//!    mean of the 2×2 texels it covers (`(a + b + c + d + 2) / 4` per 8-bit channel), each face
//!    on its own, down to 1×1: a box filter, the usual `glGenerateMipmap` (GL leaves its filter
//!    to the implementation; an odd size drops its last row and column). The same bytes are uploaded to the GPU peer, so both sides filter the same
//!    texels.
//! 2. **Level of detail** ([`quad_lod`], §8.14.1): the derivatives of a lookup are the
//!    differences across its 2×2 quad, taken coarsely as GPUs do (`dFdx = lane 1 − lane 0`,
//!    `dFdy = lane 2 − lane 0`, [`crate::QUAD_ORDER`]), one level of detail for the whole quad.
//!    For a cube map they are the derivatives of the face coordinates after projection onto
//!    the face that the quad's first lookup selects, by the quotient rule:
//!    `ds = (dsc − (sc/|ma|)·d|ma|) / (2|ma|)`, the same for `t`; then
//!    `ρ = size · max(‖(ds/dx, dt/dx)‖, ‖(ds/dy, dt/dy)‖)` and `λ = log2 ρ` (the spec's
//!    exact scale factor, not its cheaper bounds).
//! 3. **Filtering** ([`MipSampler`], §8.14.2–3): `λ ≤ 0` magnifies: the base level. Else levels
//!    `d1 = ⌊λ⌋` and `d1 + 1`, each filtered as the base sampler filters (bilinear, seamless or
//!    not, in its arithmetic model), blended `(1 − f)·τ1 + f·τ2` with `f = λ − ⌊λ⌋`; past the
//!    last level `q`, level `q` alone.
//! 4. **Mesa's level of detail** ([`quad_lod_gallivm`]): under [`FilterModel::MesaFloat`] the
//!    sampler computes `λ` as lavapipe does by default (gallivm's `lp_build_cube_lookup` with
//!    derivatives, `lp_build_rho` without its approximation, `lp_build_lod_selector` without
//!    brilinear filtering): the same quotient rule, but at the quad's first pixel in the GPU's
//!    order (its top-left, with its right and lower neighbours: lanes 2, 3 and 0 here, whose y
//!    points up) on that pixel's own face, `ρ² = W²·max(ds_x² + dt_x², ds_y² + dt_y²)` (an
//!    infinite or NaN `ρ²` is 0), then `λ = ½·log2ᶠ(ρ²)` with gallivm's piecewise-linear
//!    `log2ᶠ(m·2ᵉ) = e − 1 + m` (exact at powers of two, at most 0.086 low); and the levels
//!    blended `fma(f, τ2 − τ1, τ1)`, as its float lerps are.
//!
//! A lookup outside a quad ([`SamplerCube::texture`]: one fragment alone, a vertex shader)
//! has no derivatives and reads the base level. The four-lane forms
//! ([`SamplerCube::texture4`]) are the quad forms: they must be given one quad's lanes, which
//! is what a program shaded by quads ([`crate::Draw::with_quads`]) gets. The eight-lane forms
//! ([`SamplerCube::texture8`]) take two quads, lanes 0–3 and 4–7, each with its own level of
//! detail: the values of two four-lane lookups. Where the two quads read the same levels, each
//! level is one eight-lane lookup.

use glam::{Vec3, Vec4};
use prism_shaders::SamplerCube;
use prism_shaders::lanes::{Vec3x8, WIDE, Wide, from_fn4, from_fn8, map4};

use super::Face;
use super::cubemap::CubeMap;
use super::model::{FilterModel, fused_lerp};
use super::sampler::{CubeSampler, ZeroDirection};
use super::select::{FaceTie, face_table};

/// The levels of a cube map below its base: level 1 (half the size) down to 1×1.
#[derive(Clone, Debug)]
pub struct MipLevels {
    /// Levels 1..=q, each half the one before.
    levels: Vec<CubeMap>,
}

impl MipLevels {
    /// The levels of `base`, each the box filter of the one before.
    pub fn new(base: &CubeMap) -> MipLevels {
        let mut levels: Vec<CubeMap> = Vec::new();
        let mut size = base.size();
        while size > 1 {
            let above = levels.last().unwrap_or(base);
            let half = size / 2;
            let mut rgba8 = Vec::with_capacity(6 * (half * half * 4) as usize);
            for face in Face::ALL {
                rgba8.extend(halved(above.face_rgba8(face), size));
            }
            levels.push(CubeMap::build(half, rgba8));
            size = half;
        }
        MipLevels { levels }
    }

    /// The number of levels below the base (`q`, the last level's number).
    pub fn count(&self) -> usize {
        self.levels.len()
    }

    /// Level `k` (1..=[`count`](Self::count)); `None` past the last.
    pub fn level(&self, k: usize) -> Option<&CubeMap> {
        k.checked_sub(1).and_then(|i| self.levels.get(i))
    }
}

/// One face of `size`² RGBA8 texels halved: each texel of the result the rounded mean of the
/// 2×2 texels it covers.
fn halved(face: &[u8], size: u32) -> impl Iterator<Item = u8> + '_ {
    let (n, half) = (size as usize, (size / 2) as usize);
    (0..half * half * 4).map(move |k| {
        let (c, texel) = (k % 4, k / 4);
        let (i, j) = (2 * (texel % half), 2 * (texel / half));
        let at = |i: usize, j: usize| u32::from(face[(j * n + i) * 4 + c]);
        ((at(i, j) + at(i + 1, j) + at(i, j + 1) + at(i + 1, j + 1) + 2) / 4) as u8
    })
}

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

/// The levels `(d1, d2)` and the weight `f` of `d2` that `LINEAR_MIPMAP_LINEAR` blends at `λ`
/// with `q` levels below the base (§8.14.3); `λ ≤ 0` is the base level alone.
#[inline]
pub fn levels_at(lambda: f32, q: usize) -> (usize, usize, f32) {
    if lambda.is_nan() || lambda <= 0.0 {
        return (0, 0, 0.0);
    }
    if lambda >= q as f32 {
        return (q, q, 0.0);
    }
    let d1 = lambda.floor();
    (d1 as usize, d1 as usize + 1, lambda - d1)
}

/// A mipmapped `samplerCube` (`LINEAR_MIPMAP_LINEAR` with a linear base filter): the base
/// sampler's filtering on each level, the levels blended by the quad's level of detail.
#[derive(Clone, Copy, Debug)]
pub struct MipSampler<'a> {
    /// The base level's sampler; each level is filtered as it filters.
    pub base: CubeSampler<'a>,
    /// The levels below the base.
    pub levels: &'a MipLevels,
}

impl<'a> MipSampler<'a> {
    /// `base` with the levels `levels` below it (built from `base.map`).
    pub fn new(base: CubeSampler<'a>, levels: &'a MipLevels) -> Self {
        MipSampler { base, levels }
    }

    /// The sampler of level `k`: the base sampler's settings on that level's texels. Under
    /// [`FilterModel::MesaFloat`] the zero direction (with [`ZeroDirection::FaceCentre`]) reads
    /// gallivm's corner, as its lookups with derivatives do.
    #[inline]
    pub fn level_sampler(&self, k: usize) -> CubeSampler<'a> {
        let mut s = match self.levels.level(k) {
            Some(map) => CubeSampler { map, ..self.base },
            None => self.base,
        };
        if s.model == FilterModel::MesaFloat && s.zero == ZeroDirection::FaceCentre {
            s.zero = ZeroDirection::FaceCorner;
        }
        s
    }

    /// The level of detail of one quad's lookups `dirs`: gallivm's under
    /// [`FilterModel::MesaFloat`], else the spec's ([`quad_lod`]).
    #[inline]
    pub fn quad_lambda(&self, dirs: [&Vec3; 4]) -> f32 {
        let size = self.base.map.size();
        match self.base.model {
            FilterModel::MesaFloat => quad_lod_gallivm(dirs, size),
            _ => quad_lod(dirs, size, self.base.tie),
        }
    }

    /// The levels and weight of one quad's lookups `dirs`.
    #[inline]
    pub fn quad_levels(&self, dirs: [&Vec3; 4]) -> (usize, usize, f32) {
        levels_at(self.quad_lambda(dirs), self.levels.count())
    }

    /// The two levels' values blended with weight `f` on the second: `(1 − f)·a + f·b`, or
    /// gallivm's fused `fma(f, b − a, a)` under [`FilterModel::MesaFloat`].
    #[inline(always)]
    fn blend(&self, f: f32, a: Vec4, b: Vec4) -> Vec4 {
        match self.base.model {
            FilterModel::MesaFloat => fused_lerp(f, a, b),
            _ => a * (1.0 - f) + b * f,
        }
    }

    /// [`blend`](Self::blend) of one channel.
    #[inline(always)]
    fn blend_channel(&self, f: f32, a: f32, b: f32) -> f32 {
        match self.base.model {
            FilterModel::MesaFloat => f.mul_add(b - a, a),
            _ => a * (1.0 - f) + b * f,
        }
    }

    /// One quad's lookups on the scalar path, each level's lookups one at a time: the
    /// readable reference the four-lane form ([`SamplerCube::texture4`]) is tested against.
    pub fn texture_quad(&self, dirs: [&Vec3; 4]) -> [Vec4; 4] {
        let (d1, d2, f) = self.quad_levels(dirs);
        let first = map4(dirs, |d| self.level_sampler(d1).scalar_texture(*d));
        if f == 0.0 {
            return first;
        }
        let second = map4(dirs, |d| self.level_sampler(d2).scalar_texture(*d));
        from_fn4(|l| self.blend(f, first[l], second[l]))
    }
}

impl SamplerCube for MipSampler<'_> {
    /// One lookup outside a quad: no derivatives, the base level.
    #[inline]
    fn texture(&self, dir: Vec3) -> Vec4 {
        self.base.texture(dir)
    }

    /// One channel of a lookup outside a quad: the base level.
    #[inline]
    fn texture_channel(&self, dir: Vec3, channel: usize) -> f32 {
        self.base.texture_channel(dir, channel)
    }

    /// One quad's lookups (lanes in [`crate::QUAD_ORDER`]), each level four lanes at once:
    /// the same values as [`MipSampler::texture_quad`].
    #[inline(always)]
    fn texture4(&self, dirs: [&Vec3; 4]) -> [Vec4; 4] {
        let (d1, d2, f) = self.quad_levels(dirs);
        let first = self.level_sampler(d1).texture4(dirs);
        if f == 0.0 {
            return first;
        }
        let second = self.level_sampler(d2).texture4(dirs);
        from_fn4(|l| self.blend(f, first[l], second[l]))
    }

    /// Channel `channel` of [`texture4`](Self::texture4), each level filtering that channel.
    #[inline(always)]
    fn texture_channel4(&self, dirs: [&Vec3; 4], channel: usize) -> [f32; 4] {
        let (d1, d2, f) = self.quad_levels(dirs);
        let first = self.level_sampler(d1).texture_channel4(dirs, channel);
        if f == 0.0 {
            return first;
        }
        let second = self.level_sampler(d2).texture_channel4(dirs, channel);
        from_fn4(|l| self.blend_channel(f, first[l], second[l]))
    }

    /// Two quads' lookups, lanes 0–3 and 4–7 (each in [`crate::QUAD_ORDER`]): the values of
    /// [`texture4`](Self::texture4) on each.
    #[inline(always)]
    fn texture8(&self, dirs: &Vec3x8) -> [Vec4; WIDE] {
        self.pair(
            dirs,
            |s| s.texture8(dirs),
            |s, q| s.texture4(q),
            |q| self.texture4(q),
            |f, a, b| self.blend(f, a, b),
        )
    }

    /// Channel `channel` of [`texture8`](Self::texture8), component-major.
    #[inline(always)]
    fn texture_channel8(&self, dirs: &Vec3x8, channel: usize) -> Wide {
        self.pair(
            dirs,
            |s| s.texture_channel8(dirs, channel),
            |s, q| s.texture_channel4(q, channel),
            |q| self.texture_channel4(q, channel),
            |f, a, b| self.blend_channel(f, a, b),
        )
    }
}

impl MipSampler<'_> {
    /// Two quads' lookups (lanes 0–3 and 4–7 of `dirs`). Where the quads' first levels are
    /// the same: `eight` on it, then the second level (`eight` where both quads blend it,
    /// `four` where one does), each lane blended by its quad's weight as
    /// [`texture4`](SamplerCube::texture4) blends. Otherwise `quad` (the whole four-lane
    /// lookup) on each quad.
    #[inline(always)]
    fn pair<T: Copy>(
        &self,
        dirs: &Vec3x8,
        eight: impl Fn(CubeSampler<'_>) -> [T; WIDE],
        four: impl Fn(CubeSampler<'_>, [&Vec3; 4]) -> [T; 4],
        quad: impl Fn([&Vec3; 4]) -> [T; 4],
        blend: impl Fn(f32, T, T) -> T,
    ) -> [T; WIDE] {
        // Each quad's lanes as vectors, built only where a four-lane form needs them (written
        // out: through `array::map` they were calls, outside the SIMD level's copy).
        let quad_at = |h: usize| [dirs.lane(h), dirs.lane(h + 1), dirs.lane(h + 2), dirs.lane(h + 3)];
        let [(a1, a2, fa), (b1, b2, fb)] = match self.base.model {
            FilterModel::MesaFloat => [
                self.quad_levels(quad_at(0).each_ref()),
                self.quad_levels(quad_at(4).each_ref()),
            ],
            _ => quad_lod_pair(dirs, self.base.map.size(), self.base.tie).map(|l| levels_at(l, self.levels.count())),
        };
        let joined = |[a, b]: [[T; 4]; 2]| [a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]];
        if a1 != b1 {
            return joined([quad(quad_at(0).each_ref()), quad(quad_at(4).each_ref())]);
        }
        let first = eight(self.level_sampler(a1));
        let second = match (fa != 0.0, fb != 0.0) {
            (false, false) => return first,
            // Both blend level `a1 + 1` (`levels_at`).
            (true, true) => eight(self.level_sampler(a2)),
            (true, false) => joined([four(self.level_sampler(a2), quad_at(0).each_ref()), [first[4]; 4]]),
            (false, true) => joined([[first[0]; 4], four(self.level_sampler(b2), quad_at(4).each_ref())]),
        };
        debug_assert!(fa == 0.0 || fb == 0.0 || a2 == b2, "a weight blends the next level");
        from_fn8(|l| {
            let f = if l < 4 { fa } else { fb };
            if f == 0.0 {
                first[l]
            } else {
                blend(f, first[l], second[l])
            }
        })
    }
}
