//! Cube map filtering (GL 4.6 §8.14.2, §8.13.1): `NEAREST` or bilinear `LINEAR` on the selected
//! face, non-seamless (clamped to the face's edge) or seamless (past the edge, the neighbouring
//! face; at a corner, the average of the three texels that exist).
//!
//! The hot path allocates nothing: face selection is a few compares, the 2×2 quad of an interior
//! lookup is four reads at fixed offsets, and only quads that cross an edge take the slower
//! per-texel route through the precomputed edge links. One generic routine filters either a whole
//! `Vec4` ([`SamplerCube::texture`]) or a single channel ([`SamplerCube::texture_channel`]), so
//! a shader that reads `.r` of one lookup pays for one channel.
//!
//! Measured (release, 1 M coherent directions over the +X/+Y/+Z corner of the 256² default
//! environment, on a shared 2-core machine, so ±30 %): bilinear seamless ≈ 16 ns per `texture`,
//! nearest ≈ 8 ns. `texture_channel` is no faster than `texture`: the `Vec4` lerps are one SIMD
//! operation each, and the time goes to face selection and addressing.

use std::ops::{Add, Mul};

use glam::{Vec3, Vec4};
use prism_shaders::SamplerCube;
use prism_shaders::lanes::{Vec3x8, WIDE, Wide};

use super::Face;
use super::cubemap::CubeMap;
use super::lanes::SimdLevel;
use super::model::{FilterModel, fixed8_coord};
use super::padded::TexelStore;
use super::seam::Edge;
use super::select::{FaceCoords, FaceTie, select_face};

/// The texture filter (GL's `TEXTURE_MAG_FILTER`/`MIN_FILTER` without mipmaps).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Filter {
    /// `NEAREST`: the texel containing `(s·W, t·W)`.
    Nearest,
    /// `LINEAR`: bilinear over the four texels around `(s·W − ½, t·W − ½)`.
    #[default]
    Linear,
}

/// Where a lookup lands: face and texel coordinates, for explaining differences between peers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TexelLocation {
    /// The selected face.
    pub face: Face,
    /// Face coordinate `s` in `[0, 1]` (0 = column 0's left edge).
    pub s: f32,
    /// Face coordinate `t` in `[0, 1]` (0 = row 0's top edge).
    pub t: f32,
    /// Bilinear: `floor(s·W − ½)`, the left column of the 2×2 quad (−1 past the left edge).
    pub i0: i32,
    /// Bilinear: `floor(t·W − ½)`, the top row of the 2×2 quad (−1 past the top edge).
    pub j0: i32,
    /// Bilinear weight of column `i0 + 1`: `frac(s·W − ½)`.
    pub alpha: f32,
    /// Bilinear weight of row `j0 + 1`: `frac(t·W − ½)`.
    pub beta: f32,
    /// Nearest: the column `min(floor(s·W), W−1)`.
    pub i: u32,
    /// Nearest: the row `min(floor(t·W), W−1)`.
    pub j: u32,
}

/// `floor(x)` as an integer, exactly, without the `floorf` call that plain x86-64 makes of
/// `floor(x)` for `-½ ≤ x < 2^22` (bilinear coordinates are in `[-½, size - ½]`), exactly.
///
/// Adding `2^23` rounds `x` to an integer (ties to even) held in the low mantissa bits; one
/// compare turns the rounding into a floor. A saturating `x as i32` cost 11 instructions per
/// call here (callgrind, two calls per lookup, ~15 % of a bilinear lookup); this is about 6.
#[inline]
fn floor_i32(x: f32) -> i32 {
    const MAGIC: f32 = 8_388_608.0;
    let f = x + MAGIC;
    let rounded = f.to_bits() as i32 - MAGIC.to_bits() as i32;
    rounded - i32::from(f - MAGIC > x)
}

/// Bilinear coordinate of `s` on a face of `size` texels: `(i0, α)` with `u = s·W − ½`.
#[inline]
pub(super) fn bilinear_coord(s: f32, size: f32) -> (i32, f32) {
    let u = s * size - 0.5;
    let i0 = floor_i32(u);
    (i0, u - i0 as f32)
}

/// Nearest coordinate of `s` on a face of `size` texels: `min(floor(s·W), W−1)`.
#[inline]
pub(super) fn nearest_coord(s: f32, size: u32) -> u32 {
    ((s * size as f32) as u32).min(size - 1)
}

impl CubeMap {
    /// Where `texture(dir)` reads: face, `s, t` and the texel coordinates of both filters.
    /// `None` for a zero, NaN or infinite direction. Uses the default [`FaceTie`].
    pub fn locate(&self, dir: Vec3) -> Option<TexelLocation> {
        self.locate_with(dir, FaceTie::default())
    }

    /// [`CubeMap::locate`] under the tie rule `tie`.
    pub fn locate_with(&self, dir: Vec3, tie: FaceTie) -> Option<TexelLocation> {
        Some(self.locate_coords(select_face(dir, tie)?))
    }

    /// Where a lookup at face coordinates `c` reads.
    pub fn locate_coords(&self, c: FaceCoords) -> TexelLocation {
        let FaceCoords { face, s, t } = c;
        let n = self.size() as f32;
        let ((i0, alpha), (j0, beta)) = (bilinear_coord(s, n), bilinear_coord(t, n));
        let (i, j) = (nearest_coord(s, self.size()), nearest_coord(t, self.size()));
        TexelLocation {
            face,
            s,
            t,
            i0,
            j0,
            alpha,
            beta,
            i,
            j,
        }
    }

    /// The flat index of texel `(i, j)` of `face` where `i` or `j` may lie one texel past an
    /// edge, fetched seamlessly: from the neighbouring face, or `None` past a corner.
    #[inline]
    pub(crate) fn seamless_index(&self, face: Face, i: i32, j: i32) -> Option<usize> {
        let n = self.size() as i32;
        let (i_in, j_in) = ((0..n).contains(&i), (0..n).contains(&j));
        let (edge, along, depth) = match (i_in, j_in) {
            (true, true) => return Some(self.index(face, i, j)),
            (false, false) => return None,
            (false, true) if i < 0 => (Edge::Left, j, -1 - i),
            (false, true) => (Edge::Right, j, i - n),
            (true, false) if j < 0 => (Edge::Top, i, -1 - j),
            (true, false) => (Edge::Bottom, i, j - n),
        };
        let link = self.link(face, edge as usize);
        let (ni, nj) = link.texel(along, depth.min(n - 1), n);
        Some(self.index(link.face, ni, nj))
    }
}

/// A `samplerCube` as a shader sees it: a cube map with its filter, seam mode and tie rule.
#[derive(Clone, Copy, Debug)]
pub struct CubeSampler<'a> {
    /// The texture.
    pub map: &'a CubeMap,
    /// `NEAREST` or `LINEAR`.
    pub filter: Filter,
    /// `TEXTURE_CUBE_MAP_SEAMLESS`: off is GL's default; Vulkan/WebGPU are always on.
    pub seamless: bool,
    /// How ties between equal major components pick a face.
    pub tie: FaceTie,
    /// What the zero direction samples.
    pub zero: ZeroDirection,
    /// How four or eight lookups at once are done (the results are the same at every level):
    /// never a level this CPU lacks (`new` and `with_level` see to it), so that a lookup need
    /// not test the CPU again.
    pub(super) level: SimdLevel,
    /// The arithmetic of the weights, texels and lerps.
    pub model: FilterModel,
    /// Whether a single-channel lookup filters that channel only (on by default). Off, it
    /// filters the whole texel and takes the channel: the same value, at the cost of a full
    /// lookup (what the skip saves, measured by `prism bench --ablate channel-lookups`).
    pub channel_lookups: bool,
    /// Which copy of the texels the AVX2 kernel's bilinear lookups read (the same bits from
    /// either): by default ([`TexelStore::Scattered`]) the RGBA8 bytes for whole texels, and
    /// for single channels of large faces (the channel planes of small ones).
    pub texels: TexelStore,
}

/// What `texture(samplerCube, vec3(0))` returns. GL leaves it undefined; it happens in the
/// slide shaders whenever `refract` reports total internal reflection with `vec3(0)`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ZeroDirection {
    /// The centre of +Z (of −Z when `z` is −0.0), filtered as usual: what Mesa's llvmpipe and
    /// lavapipe return (measured: the `tir` scene's total-internal-reflection pixels matched
    /// the +Z centre texel on lavapipe, and were 13/255 darker with `Zero`).
    #[default]
    FaceCentre,
    /// The corner `s = t = 0` of +Z (of −Z when `z` is −0.0), filtered as usual: what gallivm's
    /// lookups with derivatives return (`lp_build_cube_lookup`: that path divides by `ma`
    /// unguarded, so the zero direction's `s, t` are NaN, which the seamless filter clamps to
    /// 0; measured on lavapipe's mipmapped `tir`). [`MipSampler`](super::MipSampler) takes it
    /// under [`FilterModel::MesaFloat`](super::FilterModel::MesaFloat).
    FaceCorner,
    /// Transparent black.
    Zero,
}

impl<'a> CubeSampler<'a> {
    /// A sampler of `map` with `filter` and seam mode, and the default tie rule.
    pub fn new(map: &'a CubeMap, filter: Filter, seamless: bool) -> Self {
        CubeSampler {
            map,
            filter,
            seamless,
            tie: FaceTie::default(),
            zero: ZeroDirection::default(),
            level: SimdLevel::from_env(),
            model: FilterModel::default(),
            channel_lookups: true,
            texels: TexelStore::from_env(),
        }
    }

    /// This sampler with its AVX2 lookups reading the texels from `texels`.
    pub fn with_texel_store(self, texels: TexelStore) -> Self {
        CubeSampler { texels, ..self }
    }

    /// This sampler with single-channel lookups filtering one channel (`true`, the default) or
    /// the whole texel.
    pub fn with_channel_lookups(self, channel_lookups: bool) -> Self {
        CubeSampler {
            channel_lookups,
            ..self
        }
    }

    /// This sampler with the zero-direction rule `zero`.
    pub fn with_zero_direction(self, zero: ZeroDirection) -> Self {
        CubeSampler { zero, ..self }
    }

    /// This sampler with the texture arithmetic `model`.
    pub fn with_model(self, model: FilterModel) -> Self {
        CubeSampler { model, ..self }
    }

    /// Face selection with this sampler's tie and zero-direction rules.
    #[inline]
    pub(super) fn select(&self, dir: Vec3) -> Option<FaceCoords> {
        match select_face(dir, self.tie) {
            Some(c) => Some(c),
            None if self.zero != ZeroDirection::Zero && dir == Vec3::ZERO => {
                let face = if dir.z.is_sign_negative() {
                    Face::NegZ
                } else {
                    Face::PosZ
                };
                let st = if self.zero == ZeroDirection::FaceCorner {
                    0.0
                } else {
                    0.5
                };
                Some(FaceCoords { face, s: st, t: st })
            }
            None => None,
        }
    }

    /// What the wgpu peer samples: bilinear and seamless.
    pub fn wgpu(map: &'a CubeMap) -> Self {
        CubeSampler::new(map, Filter::Linear, true)
    }

    /// This sampler with four- and eight-lane lookups done at `level`, or at the best level
    /// this CPU has where it lacks `level`.
    pub fn with_level(self, level: SimdLevel) -> Self {
        let level = if SimdLevel::available().contains(&level) {
            level
        } else {
            SimdLevel::best()
        };
        CubeSampler { level, ..self }
    }

    /// The level its lookups in lanes are done at.
    pub fn level(&self) -> SimdLevel {
        self.level
    }

    /// This sampler with the tie rule `tie`.
    pub fn with_tie(self, tie: FaceTie) -> Self {
        CubeSampler { tie, ..self }
    }

    /// [`CubeMap::locate`] with this sampler's tie and zero-direction rules; under
    /// [`FilterModel::Fixed8`] the quad and weights are the 8.8 fixed-point ones.
    pub fn locate(&self, dir: Vec3) -> Option<TexelLocation> {
        let mut loc = match self.map.locate_with(dir, self.tie) {
            Some(l) => l,
            None => self.map.locate_coords(self.select(dir)?),
        };
        if self.model == FilterModel::Fixed8 {
            let size = self.map.size();
            let ((i0, wx), (j0, wy)) = (fixed8_coord(loc.s, size), fixed8_coord(loc.t, size));
            (loc.i0, loc.j0) = (i0, j0);
            (loc.alpha, loc.beta) = (wx as f32 / 256.0, wy as f32 / 256.0);
        }
        Some(loc)
    }

    /// One lookup on the scalar path: the readable reference the lanes are tested against.
    #[inline]
    pub(crate) fn scalar_texture(&self, dir: Vec3) -> Vec4 {
        match self.model {
            FilterModel::Exact => self.sample(dir, |texel| *texel),
            _ => self.sample_modelled(dir),
        }
    }

    /// Filters `dir` with `get` reading the wanted part of each texel (all of it, or a channel).
    /// The zero direction follows [`ZeroDirection`]; NaN and infinite ones give `T::default()`.
    #[inline]
    fn sample<T>(&self, dir: Vec3, get: impl Fn(&Vec4) -> T) -> T
    where
        T: Copy + Default + Add<Output = T> + Mul<f32, Output = T>,
    {
        let Some(FaceCoords { face, s, t }) = self.select(dir) else {
            return T::default();
        };
        let map = self.map;
        if self.filter == Filter::Nearest {
            let (i, j) = (nearest_coord(s, map.size()), nearest_coord(t, map.size()));
            return get(map.texel_at(map.index(face, i as i32, j as i32)));
        }
        let n = map.size() as f32;
        let ((i0, a), (j0, b)) = (bilinear_coord(s, n), bilinear_coord(t, n));
        let [t00, t10, t01, t11] = self.quad(face, i0, j0, &get);
        (t00 * (1.0 - a) + t10 * a) * (1.0 - b) + (t01 * (1.0 - a) + t11 * a) * b
    }

    /// The 2×2 texels `(i0, j0), (i0+1, j0), (i0, j0+1), (i0+1, j0+1)` of `face`, read by `get`.
    #[inline]
    fn quad<T>(&self, face: Face, i0: i32, j0: i32, get: &impl Fn(&Vec4) -> T) -> [T; 4]
    where
        T: Copy + Default + Add<Output = T> + Mul<f32, Output = T>,
    {
        let map = self.map;
        let n = map.size() as i32;
        if i0 >= 0 && j0 >= 0 && i0 < n - 1 && j0 < n - 1 {
            // Interior: the common case, four reads at fixed offsets from one checked slice
            // (one bounds check instead of four: callgrind put a lookup at ~177 instructions).
            let row = n as usize;
            if let [t00, t10, .., t01, t11] = map.texel_run(map.index(face, i0, j0), row + 2) {
                return [get(t00), get(t10), get(t01), get(t11)];
            }
        }
        let (i1, j1) = (i0 + 1, j0 + 1);
        if !self.seamless {
            // GL's default: each face clamped to its own edge (CLAMP_TO_EDGE).
            let (c0, c1) = (i0.clamp(0, n - 1), i1.clamp(0, n - 1));
            let (r0, r1) = (j0.clamp(0, n - 1), j1.clamp(0, n - 1));
            return [(c0, r0), (c1, r0), (c0, r1), (c1, r1)].map(|(i, j)| get(map.texel_at(map.index(face, i, j))));
        }
        let texels = [(i0, j0), (i1, j0), (i0, j1), (i1, j1)]
            .map(|(i, j)| map.seamless_index(face, i, j).map(|k| get(map.texel_at(k))));
        texels.map(|v| v.unwrap_or_else(|| corner_average(&texels)))
    }
}

/// Past a corner one texel of a seamless 2×2 quad does not exist: it is the average of the
/// three that do, summed in quad order.
#[inline]
pub(crate) fn corner_average<T>(texels: &[Option<T>; 4]) -> T
where
    T: Copy + Default + Add<Output = T> + Mul<f32, Output = T>,
{
    let (sum, count) = texels
        .iter()
        .flatten()
        .fold((T::default(), 0u32), |(sum, count), &v| (sum + v, count + 1));
    if count > 0 {
        sum * (1.0 / count as f32)
    } else {
        T::default()
    }
}

impl SamplerCube for CubeSampler<'_> {
    /// Filtered RGBA along `dir`; the zero `dir` follows [`ZeroDirection`]; `Vec4::ZERO` for a
    /// NaN or infinite `dir`.
    #[inline]
    fn texture(&self, dir: Vec3) -> Vec4 {
        self.scalar_texture(dir)
    }

    /// Four lookups at once, at this sampler's [`SimdLevel`]: the same values as [`texture`](Self::texture).
    #[inline(always)]
    fn texture4(&self, dirs: [&Vec3; 4]) -> [Vec4; 4] {
        self.texture_lanes(dirs)
    }

    /// Channel `channel` of [`texture`](Self::texture), filtering that channel only;
    /// 0 for a channel past 3 and for a NaN or infinite `dir`.
    #[inline]
    fn texture_channel(&self, dir: Vec3, channel: usize) -> f32 {
        if channel > 3 {
            return 0.0;
        }
        let c = channel & 3;
        match self.model {
            FilterModel::Exact if self.channel_lookups => self.sample(dir, |texel| texel.as_ref()[c]),
            FilterModel::Exact => self.scalar_texture(dir).as_ref()[c],
            _ => self.sample_modelled(dir).as_ref()[c],
        }
    }

    /// Channel `channel` of [`texture4`](Self::texture4), filtering that channel only (the four
    /// lanes' lerps in one SIMD operation each); 0 for a channel past 3.
    #[inline(always)]
    fn texture_channel4(&self, dirs: [&Vec3; 4], channel: usize) -> [f32; 4] {
        if channel > 3 {
            return [0.0; 4];
        }
        if !self.channel_lookups {
            return self.texture_lanes(dirs).map(|t| t.as_ref()[channel]);
        }
        self.texture_channel_lanes(dirs, channel)
    }

    /// Eight lookups at once, component-major, at this sampler's [`SimdLevel`]: the same values
    /// as [`texture`](Self::texture).
    #[inline(always)]
    fn texture8(&self, dirs: &Vec3x8) -> [Vec4; WIDE] {
        self.texture_lanes8(dirs)
    }

    /// Channel `channel` of [`texture8`](Self::texture8), filtering that channel only; 0 for a
    /// channel past 3.
    #[inline(always)]
    fn texture_channel8(&self, dirs: &Vec3x8, channel: usize) -> Wide {
        if channel > 3 {
            return [0.0; WIDE];
        }
        if !self.channel_lookups {
            return self.texture_lanes8(dirs).map(|t| t.as_ref()[channel]);
        }
        self.texture_channel_lanes8(dirs, channel)
    }
}

#[cfg(test)]
mod floor_tests {
    use super::floor_i32;

    #[test]
    fn floor_is_exact_on_the_bilinear_range() {
        let mut x = -0.5f32;
        while x < 20_000.0 {
            assert_eq!(floor_i32(x), x.floor() as i32, "{x}");
            x = if x < 4.0 { x + 0.0625 } else { x * 1.0001 };
        }
        for x in [
            -0.5f32, -0.0, 0.0, 0.49999997, 0.5, 1.5, 2.5, 255.5, 16383.5, 16383.999, 1e-30, -1e-30, 0.99999994,
            255.99998,
        ] {
            assert_eq!(floor_i32(x), x.floor() as i32, "{x}");
        }
    }
}
