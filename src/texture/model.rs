//! Texture arithmetic models: how the last steps of a lookup are computed, after the face and
//! `s, t` are chosen (which every model does the same way, `select.rs`).
//!
//! GL fixes what a bilinear lookup means, not the arithmetic: the weights' precision, how a
//! byte becomes a float and the order of the lerps are the implementation's. Three models:
//!
//! | model | texel | weights | lerps | seamless corner |
//! |---|---|---|---|---|
//! | [`Exact`](FilterModel::Exact) | `b / 255` | f32 `frac(s·W − ½)` | `(t00(1−α) + t10·α)(1−β) + (…)β` | the missing texel is the mean of the other three |
//! | [`MesaFloat`](FilterModel::MesaFloat) | `b · (1/255)` | f32, as `Exact` | `fma(α, t10 − t00, t00)`, x then y | the missing weight, a third each, moves to the other three: `Σ wᵢ·tᵢ` |
//! | [`Fixed8`](FilterModel::Fixed8) | the byte | 8 bits: `x = round(s·W·256) − 128` | `v0 + (((v1 − v0)·w + 128) >> 8)` in integers, x then y | the missing texel is the rounded integer mean |
//!
//! - `Exact` is prism's reference: each step as the spec writes it, in f32.
//! - `MesaFloat` is Mesa gallivm's float (SoA) path, which lavapipe and llvmpipe take for every
//!   seamless cube lookup (`lp_bld_sample_soa.c`: `lp_build_sample_image_linear`; texels by
//!   `lp_build_unsigned_norm_to_float`, lerps by `lp_build_lerp` as `fmuladd`, fused on a CPU
//!   with FMA). Mesa takes its corner form for all lanes of a vector when one lane is at a
//!   corner; this model takes it for the corner lookups alone.
//! - `Fixed8` is gallivm's AoS path in 8.8 fixed point (llvmpipe's non-seamless 8-bit lookups,
//!   `lp_bld_sample_aos.c`), and the 8-bit weights of most GPUs. Its result is a byte, read by
//!   the shader as `b · (1/255)`.
//!
//! Nearest filtering differs only in the texel's conversion. Only `Exact` has the four-lane
//! kernel (`lanes.rs`); the other models run lane by lane on the scalar path, which is this file.

use glam::Vec4;

use super::Face;
use super::sampler::{CubeSampler, Filter, bilinear_coord, nearest_coord};
use super::select::FaceCoords;

/// How a lookup's weights, texels and lerps are computed (see the module's table).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum FilterModel {
    /// The spec's arithmetic in f32: prism's reference.
    #[default]
    Exact,
    /// Mesa gallivm's float path (lavapipe, and llvmpipe with seamless cube maps).
    MesaFloat,
    /// 8.8 fixed-point weights and integer lerps (llvmpipe's non-seamless path, most GPUs).
    Fixed8,
}

impl FilterModel {
    /// Every model, the default first.
    pub const ALL: [FilterModel; 3] = [FilterModel::Exact, FilterModel::MesaFloat, FilterModel::Fixed8];

    /// The name scene files and `--filter-model` use.
    pub const fn name(self) -> &'static str {
        match self {
            FilterModel::Exact => "exact",
            FilterModel::MesaFloat => "mesa-float",
            FilterModel::Fixed8 => "fixed8",
        }
    }

    /// The model named `name`, if any.
    pub fn parse(name: &str) -> Option<FilterModel> {
        FilterModel::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// Mesa's unorm8 conversion: `b · (1/255)`, the constant rounded to f32 once (126 of the 256
/// bytes come out an ulp away from `b / 255`).
#[inline]
pub fn unorm8_times_reciprocal(b: u8) -> f32 {
    const INV_255: f32 = (1.0f64 / 255.0) as f32;
    f32::from(b) * INV_255
}

/// gallivm's float lerp, `v0 + w·(v1 − v0)` with one rounding for the multiply-add.
#[inline]
pub(super) fn fused_lerp(w: f32, v0: Vec4, v1: Vec4) -> Vec4 {
    let d = v1 - v0;
    Vec4::new(
        w.mul_add(d.x, v0.x),
        w.mul_add(d.y, v0.y),
        w.mul_add(d.z, v0.z),
        w.mul_add(d.w, v0.w),
    )
}

/// The 8.8 fixed-point coordinate of `s` on a face of `size` texels: the left texel `i0` and
/// the weight `w` (0..=255, in 256ths) of `i0 + 1`.
#[inline]
pub fn fixed8_coord(s: f32, size: u32) -> (i32, i32) {
    let x = (s * size as f32 * 256.0).round_ties_even() as i32 - 128;
    (x >> 8, x & 255)
}

/// The integer lerp of the 8.8 path: `v0 + (((v1 − v0)·w + 128) >> 8)`, an arithmetic shift.
#[inline]
pub fn fixed8_lerp(v0: i32, v1: i32, w: i32) -> i32 {
    v0 + (((v1 - v0) * w + 128) >> 8)
}

/// The bytes of a texel as integers.
#[inline]
fn widen(b: [u8; 4]) -> [i32; 4] {
    b.map(i32::from)
}

impl CubeSampler<'_> {
    /// One lookup under [`FilterModel::MesaFloat`] or [`FilterModel::Fixed8`] (`Exact` is
    /// `sampler.rs`'s own). NaN and infinite directions give zero, as there.
    pub(crate) fn sample_modelled(&self, dir: glam::Vec3) -> Vec4 {
        let Some(FaceCoords { face, s, t }) = self.select(dir) else {
            return Vec4::ZERO;
        };
        let map = self.map;
        if self.filter == Filter::Nearest {
            let (i, j) = (nearest_coord(s, map.size()), nearest_coord(t, map.size()));
            return to_float(map.rgba8_at(map.index(face, i as i32, j as i32)));
        }
        match self.model {
            FilterModel::Fixed8 => self.fixed8(face, s, t),
            _ => self.mesa_float(face, s, t),
        }
    }

    /// gallivm's float path on `face` at `s, t`.
    fn mesa_float(&self, face: Face, s: f32, t: f32) -> Vec4 {
        let n = self.map.size() as f32;
        let ((i0, a), (j0, b)) = (bilinear_coord(s, n), bilinear_coord(t, n));
        let quad = self.quad_bytes(face, i0, j0).map(|texel| texel.map(to_float));
        let [Some(t00), Some(t10), Some(t01), Some(t11)] = quad else {
            // A seamless corner: one texel is missing. Its weight goes, a third each, to the
            // other three, and the four weighted texels are summed in quad order.
            let mut w = [(1.0 - a) * (1.0 - b), a * (1.0 - b), (1.0 - a) * b, a * b];
            let missing = quad.iter().position(Option::is_none).unwrap_or(3);
            let third = w[missing] * (1.0 / 3.0);
            for (k, wk) in w.iter_mut().enumerate() {
                *wk = if k == missing { 0.0 } else { *wk + third };
            }
            return quad.iter().zip(w).fold(Vec4::ZERO, |sum, (texel, wk)| {
                sum + texel.map_or(Vec4::ZERO, |v| v * wk)
            });
        };
        fused_lerp(b, fused_lerp(a, t00, t10), fused_lerp(a, t01, t11))
    }

    /// The 8.8 fixed-point path on `face` at `s, t`.
    fn fixed8(&self, face: Face, s: f32, t: f32) -> Vec4 {
        let size = self.map.size();
        let ((i0, wx), (j0, wy)) = (fixed8_coord(s, size), fixed8_coord(t, size));
        let quad = self.quad_bytes(face, i0, j0).map(|texel| texel.map(widen));
        let [t00, t10, t01, t11] = quad.map(|texel| texel.unwrap_or_else(|| integer_corner(&quad)));
        let mut out = [0u8; 4];
        for c in 0..4 {
            let top = fixed8_lerp(t00[c], t10[c], wx);
            let bottom = fixed8_lerp(t01[c], t11[c], wx);
            out[c] = fixed8_lerp(top, bottom, wy) as u8;
        }
        to_float(out)
    }

    /// The bytes of the 2×2 texels at `(i0, j0)`..`(i0+1, j0+1)` of `face` in quad order,
    /// clamped to the face's edge, or seamless (`None` for the one past a corner).
    fn quad_bytes(&self, face: Face, i0: i32, j0: i32) -> [Option<[u8; 4]>; 4] {
        let map = self.map;
        let n = map.size() as i32;
        let offsets = [(0, 0), (1, 0), (0, 1), (1, 1)];
        offsets.map(|(di, dj)| {
            let (i, j) = (i0 + di, j0 + dj);
            if self.seamless {
                map.seamless_index(face, i, j).map(|k| map.rgba8_at(k))
            } else {
                Some(map.rgba8_at(map.index(face, i.clamp(0, n - 1), j.clamp(0, n - 1))))
            }
        })
    }
}

/// The texel past a seamless corner in integers: the mean of the three that exist, rounded to
/// nearest (`(Σ + 1) / 3`).
fn integer_corner(quad: &[Option<[i32; 4]>; 4]) -> [i32; 4] {
    let mut sum = [0i32; 4];
    for texel in quad.iter().flatten() {
        for c in 0..4 {
            sum[c] += texel[c];
        }
    }
    sum.map(|v| (v + 1) / 3)
}

/// A texel's bytes as the shader reads them under the non-exact models.
#[inline]
fn to_float(b: [u8; 4]) -> Vec4 {
    Vec4::from_array(b.map(unorm8_times_reciprocal))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for m in FilterModel::ALL {
            assert_eq!(FilterModel::parse(m.name()), Some(m));
        }
        assert_eq!(FilterModel::parse("float"), None);
    }

    /// 126 of the 256 bytes differ by one ulp between `b·(1/255)` and `b/255` (the count the
    /// driver notes give; computed here independently in f64 as the two roundings).
    #[test]
    fn reciprocal_conversion_differs_on_126_bytes() {
        let differ = (0..=255u8)
            .filter(|&b| unorm8_times_reciprocal(b) != f32::from(b) / 255.0)
            .inspect(|&b| {
                let (x, y) = (unorm8_times_reciprocal(b), f32::from(b) / 255.0);
                assert_eq!((x.to_bits() as i64 - y.to_bits() as i64).abs(), 1, "byte {b}");
            })
            .count();
        assert_eq!(differ, 126);
        assert_eq!(unorm8_times_reciprocal(255), 1.0);
        assert_eq!(unorm8_times_reciprocal(0), 0.0);
    }

    #[test]
    fn fixed8_coordinates() {
        // s·W·256 − 128 on a 4-texel face: s = 0 is half a texel left of texel 0's centre.
        assert_eq!(fixed8_coord(0.0, 4), (-1, 128));
        assert_eq!(fixed8_coord(0.125, 4), (0, 0)); // texel 0's centre
        assert_eq!(fixed8_coord(0.25, 4), (0, 128));
        assert_eq!(fixed8_coord(1.0, 4), (3, 128));
        // Rounding to nearest, ties to even: 0.5/256 of a texel rounds down, 1.5/256 up.
        let s = |x: f64| ((x + 128.0) / 256.0 / 4.0) as f32;
        assert_eq!(fixed8_coord(s(0.5), 4), (0, 0));
        assert_eq!(fixed8_coord(s(1.5), 4), (0, 2));
        assert_eq!(fixed8_coord(s(255.4), 4), (0, 255));
        assert_eq!(fixed8_coord(s(255.6), 4), (1, 0));
    }

    #[test]
    fn fixed8_lerp_rounds_and_stays_between() {
        assert_eq!(fixed8_lerp(0, 255, 0), 0);
        assert_eq!(fixed8_lerp(0, 255, 128), 128); // (255·128 + 128) >> 8 = 128
        assert_eq!(fixed8_lerp(255, 0, 128), 128); // 255 + ((−32640 + 128) >> 8) = 255 − 127
        assert_eq!(fixed8_lerp(10, 20, 255), 20); // (2550 + 128) >> 8 = 10
        for v0 in (0..256).step_by(5) {
            for v1 in (0..256).step_by(7) {
                for w in 0..256 {
                    let r = fixed8_lerp(v0, v1, w);
                    assert!(r >= v0.min(v1) && r <= v0.max(v1), "{v0} {v1} {w} → {r}");
                    // Within half a step of the exact value, plus the weight's own rounding.
                    let exact = f64::from(v0) + f64::from(v1 - v0) * f64::from(w) / 256.0;
                    assert!((f64::from(r) - exact).abs() <= 0.5 + 1e-9, "{v0} {v1} {w} → {r}");
                }
            }
        }
    }

    #[test]
    fn integer_corner_rounds_to_nearest() {
        let q = [Some([1, 2, 0, 255]), None, Some([1, 2, 1, 255]), Some([1, 1, 0, 255])];
        assert_eq!(integer_corner(&q), [1, 2, 0, 255]); // 3/3, 5/3 → 2, 1/3 → 0
    }
}
