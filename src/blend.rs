//! Blending (GL 4.6 §17.3.6): combining a fragment's colour with the stored one.
//!
//! Input: the source colour (the fragment's), the destination colour (stored), the blend state.
//! Output: the colour to store. With an 8-bit unorm framebuffer the source is clamped to [0, 1]
//! before blending (§17.3.6.1: "if the color buffer is fixed-point, the components of the source
//! and destination values and blend factors are each clamped to [0, 1]"). There the arithmetic
//! is f32 by default, or 8-bit integers as Mesa's drivers do ([`BlendArithmetic`]).

use glam::Vec4;

use crate::framebuffer::pack_unorm8;
use crate::state::{BlendArithmetic, BlendEquation, BlendFactor, BlendState};

/// The factor's value for the given source and destination colours.
#[inline(always)]
fn factor(f: BlendFactor, src: Vec4, dst: Vec4) -> Vec4 {
    match f {
        BlendFactor::Zero => Vec4::ZERO,
        BlendFactor::One => Vec4::ONE,
        BlendFactor::SrcColor => src,
        BlendFactor::OneMinusSrcColor => Vec4::ONE - src,
        BlendFactor::DstColor => dst,
        BlendFactor::OneMinusDstColor => Vec4::ONE - dst,
        BlendFactor::SrcAlpha => Vec4::splat(src.w),
        BlendFactor::OneMinusSrcAlpha => Vec4::splat(1.0 - src.w),
        BlendFactor::DstAlpha => Vec4::splat(dst.w),
        BlendFactor::OneMinusDstAlpha => Vec4::splat(1.0 - dst.w),
    }
}

/// Blends `src` over `dst`; `clamp` is set for fixed-point (unorm) colour buffers.
#[inline]
pub fn blend(state: &BlendState, src: Vec4, dst: Vec4, clamp: bool) -> Vec4 {
    if clamp && state.arithmetic == BlendArithmetic::Unorm8 {
        return blend_unorm8(state, src, dst);
    }
    let src = if clamp { src.clamp(Vec4::ZERO, Vec4::ONE) } else { src };
    let rgb_s = factor(state.src_rgb, src, dst);
    let rgb_d = factor(state.dst_rgb, src, dst);
    let a_s = factor(state.src_alpha, src, dst).w;
    let a_d = factor(state.dst_alpha, src, dst).w;
    let s = Vec4::new(rgb_s.x, rgb_s.y, rgb_s.z, a_s);
    let d = Vec4::new(rgb_d.x, rgb_d.y, rgb_d.z, a_d);
    match state.equation {
        BlendEquation::Add => src * s + dst * d,
        BlendEquation::Subtract => src * s - dst * d,
        BlendEquation::ReverseSubtract => dst * d - src * s,
        BlendEquation::Min => src.min(dst),
        BlendEquation::Max => src.max(dst),
    }
}

/// `a·b/255` of two bytes, rounded to nearest: `(t + (t >> 8)) >> 8` with `t = a·b + 128`
/// (exact for all byte pairs; the form of gallivm's `lp_build_mul_norm`).
#[inline]
fn mul_unorm8(a: i32, b: i32) -> i32 {
    let t = a * b + 128;
    (t + (t >> 8)) >> 8
}

/// [`blend`] in 8-bit integers ([`BlendArithmetic::Unorm8`]): the source converted to bytes as
/// the framebuffer converts it, the factors as bytes, each product rounded, the sum saturated.
fn blend_unorm8(state: &BlendState, src: Vec4, dst: Vec4) -> Vec4 {
    let (s, d) = (pack_unorm8(src).map(i32::from), pack_unorm8(dst).map(i32::from));
    let byte = |f: BlendFactor, c: usize| match f {
        BlendFactor::Zero => 0,
        BlendFactor::One => 255,
        BlendFactor::SrcColor => s[c],
        BlendFactor::OneMinusSrcColor => 255 - s[c],
        BlendFactor::DstColor => d[c],
        BlendFactor::OneMinusDstColor => 255 - d[c],
        BlendFactor::SrcAlpha => s[3],
        BlendFactor::OneMinusSrcAlpha => 255 - s[3],
        BlendFactor::DstAlpha => d[3],
        BlendFactor::OneMinusDstAlpha => 255 - d[3],
    };
    let out: [f32; 4] = std::array::from_fn(|c| {
        let (fs, fd) = match c {
            3 => (state.src_alpha, state.dst_alpha),
            _ => (state.src_rgb, state.dst_rgb),
        };
        let (sf, df) = (mul_unorm8(s[c], byte(fs, c)), mul_unorm8(d[c], byte(fd, c)));
        let v = match state.equation {
            BlendEquation::Add => (sf + df).min(255),
            BlendEquation::Subtract => (sf - df).max(0),
            BlendEquation::ReverseSubtract => (df - sf).max(0),
            BlendEquation::Min => s[c].min(d[c]),
            BlendEquation::Max => s[c].max(d[c]),
        };
        v as f32 / 255.0
    });
    Vec4::from_array(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alpha_blending_is_the_textbook_over() {
        let src = Vec4::new(1.0, 0.0, 0.0, 0.25);
        let dst = Vec4::new(0.0, 0.0, 1.0, 1.0);
        let out = blend(&BlendState::ALPHA, src, dst, true);
        assert_eq!(out, Vec4::new(0.25, 0.0, 0.75, 0.25 * 0.25 + 0.75));
    }

    /// The products round to nearest for every byte pair, against exact rational arithmetic.
    #[test]
    fn unorm8_products_round_to_nearest() {
        for a in 0..=255 {
            for b in 0..=255 {
                // round(a·b/255), ties up (a tie needs a·b ≡ 127.5 mod 255: never).
                let want = (2 * a * b + 255) / 510;
                assert_eq!(mul_unorm8(a, b), want, "{a}·{b}");
            }
        }
    }

    /// Worked by hand: src (1, 0, 0, 0.5) over dst (0, 0, 1, 1). The source alpha is the byte
    /// 128 (0.5·255 = 127.5, to even), so r = 255·128/255 = 128; b = 255·127/255 = 127;
    /// a = round(128·128/255) + 127 = 64 + 127 = 191.
    #[test]
    fn unorm8_blending_works_in_bytes() {
        let state = BlendState {
            arithmetic: BlendArithmetic::Unorm8,
            ..BlendState::ALPHA
        };
        let out = blend(
            &state,
            Vec4::new(1.0, 0.0, 0.0, 0.5),
            Vec4::new(0.0, 0.0, 1.0, 1.0),
            true,
        );
        assert_eq!(pack_unorm8(out), [128, 0, 127, 191]);
        // Every result is a whole byte; on a float buffer the state blends in f32.
        assert_eq!(out * 255.0, (out * 255.0).round());
        let float = blend(
            &state,
            Vec4::new(1.0, 0.0, 0.0, 0.5),
            Vec4::new(0.0, 0.0, 1.0, 1.0),
            false,
        );
        assert_eq!(
            float,
            blend(
                &BlendState::ALPHA,
                Vec4::new(1.0, 0.0, 0.0, 0.5),
                Vec4::new(0.0, 0.0, 1.0, 1.0),
                false
            )
        );
        // Saturation: additive 200 + 100.
        let add = BlendState {
            arithmetic: BlendArithmetic::Unorm8,
            ..BlendState::ADDITIVE
        };
        let out = blend(&add, Vec4::splat(200.0 / 255.0), Vec4::splat(100.0 / 255.0), true);
        assert_eq!(pack_unorm8(out), [255; 4]);
    }

    #[test]
    fn fixed_point_buffers_clamp_the_source() {
        let out = blend(&BlendState::ADDITIVE, Vec4::splat(2.0), Vec4::splat(0.25), true);
        assert_eq!(out, Vec4::splat(1.25));
        let out = blend(&BlendState::ADDITIVE, Vec4::splat(2.0), Vec4::splat(0.25), false);
        assert_eq!(out, Vec4::splat(2.25));
    }

    #[test]
    fn min_max_ignore_factors() {
        let a = Vec4::new(0.1, 0.9, 0.5, 1.0);
        let b = Vec4::new(0.4, 0.2, 0.5, 0.0);
        let st = |equation| BlendState {
            equation,
            ..BlendState::ALPHA
        };
        assert_eq!(
            blend(&st(BlendEquation::Min), a, b, true),
            Vec4::new(0.1, 0.2, 0.5, 0.0)
        );
        assert_eq!(
            blend(&st(BlendEquation::Max), a, b, true),
            Vec4::new(0.4, 0.9, 0.5, 1.0)
        );
    }
}
