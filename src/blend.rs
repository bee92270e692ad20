//! Blending (GL 4.6 §17.3.6): combining a fragment's colour with the stored one.
//!
//! Input: the source colour (the fragment's), the destination colour (stored), the blend state.
//! Output: the colour to store. With an 8-bit unorm framebuffer the source is clamped to [0, 1]
//! before blending (§17.3.6.1: "if the color buffer is fixed-point, the components of the source
//! and destination values and blend factors are each clamped to [0, 1]").

use glam::Vec4;

use crate::state::{BlendEquation, BlendFactor, BlendState};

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
