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
use prism_shaders::lanes::{Vec3x8, WIDE, Wide, from_fn4, from_fn8, join4, map4};

use super::Face;
use super::cubemap::CubeMap;
use super::lod::{quad_lod, quad_lod_gallivm, quad_lod_pair};
use super::model::{FilterModel, fused_lerp};
use super::sampler::{CubeSampler, ZeroDirection};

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
        // Each quad's lanes as vectors, built only where a four-lane form needs them (not
        // through `array::map`, whose closures were calls outside the SIMD level's copy).
        let quad_at = |h: usize| dirs.four(h);
        let [(a1, a2, fa), (b1, b2, fb)] = match self.base.model {
            FilterModel::MesaFloat => [
                self.quad_levels(quad_at(0).each_ref()),
                self.quad_levels(quad_at(4).each_ref()),
            ],
            _ => quad_lod_pair(dirs, self.base.map.size(), self.base.tie).map(|l| levels_at(l, self.levels.count())),
        };
        if a1 != b1 {
            return join4(quad(quad_at(0).each_ref()), quad(quad_at(4).each_ref()));
        }
        let first = eight(self.level_sampler(a1));
        let second = match (fa != 0.0, fb != 0.0) {
            (false, false) => return first,
            // Both blend level `a1 + 1` (`levels_at`).
            (true, true) => eight(self.level_sampler(a2)),
            (true, false) => join4(four(self.level_sampler(a2), quad_at(0).each_ref()), [first[4]; 4]),
            (false, true) => join4([first[0]; 4], four(self.level_sampler(b2), quad_at(4).each_ref())),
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
