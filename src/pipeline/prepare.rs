//! What a draw's fixed-function state gives clipping and setup, checked first: the viewport,
//! depth range and scissor in range, then the window transform, the guard band, the pixels
//! that can be written and the driver's setup where the state models one.

use super::DrawError;
use crate::clip::ClipVolume;
use crate::framebuffer::Framebuffer;
use crate::interpolate::driver::DriverSetup;
use crate::setup::{GUARD_BAND_PIXELS, SetupParams, WindowTransform};
use crate::state::{ClipDepth, CullMode, Interpolation, State};

/// Checks the state and derives the per-draw constants of clipping and setup.
pub(super) fn prepare(fb: &Framebuffer, state: &State) -> Result<(ClipVolume, SetupParams, (f32, f32)), DrawError> {
    let vp = state
        .viewport
        .unwrap_or(crate::state::Viewport::full(fb.width(), fb.height()));
    check_viewport(&vp)?;
    let (n, f) = state.depth_range;
    if !(n.is_finite() && f.is_finite()) {
        return Err(DrawError::State(format!("depth range ({n}, {f}) is not finite")));
    }
    // glDepthRange clamps both values to [0, 1].
    let (n, f) = (n.clamp(0.0, 1.0) as f64, f.clamp(0.0, 1.0) as f64);
    let (depth_scale, depth_offset) = match state.clip_depth {
        ClipDepth::NegativeOneToOne => ((f - n) / 2.0, (n + f) / 2.0),
        ClipDepth::ZeroToOne => (f - n, n),
    };
    let half = (vp.width as f64 / 2.0, vp.height as f64 / 2.0);
    let window = WindowTransform {
        half_size: half,
        centre: (vp.x as f64 + half.0, vp.y as f64 + half.1),
        depth_scale,
        depth_offset,
    };
    // The guard band: ±GUARD_BAND_PIXELS/2 around the viewport centre, in units of w.
    let volume = ClipVolume {
        depth: state.clip_depth,
        guard_x: GUARD_BAND_PIXELS / 2.0 / half.0,
        guard_y: GUARD_BAND_PIXELS / 2.0 / half.1,
    };
    let params = SetupParams {
        window,
        fill_rule: state.fill_rule,
        front_face: state.front_face,
        cull_front: state.cull == CullMode::Front,
        cull_back: state.cull == CullMode::Back,
        scissor: writable_rect(fb, state, &vp),
        driver: match state.interpolation {
            Interpolation::Exact => None,
            Interpolation::Llvmpipe {
                first_vertex_convention,
            } => Some(DriverSetup::new(
                &window,
                fb.height(),
                fb.samples(),
                first_vertex_convention,
            )),
        },
    };
    Ok((volume, params, (n.min(f) as f32, n.max(f) as f32)))
}

/// The viewport's size (1 to `MAX_SIDE` a side) and origin (within four times that of 0).
fn check_viewport(vp: &crate::state::Viewport) -> Result<(), DrawError> {
    let limit = crate::framebuffer::MAX_SIDE as i32 * 4;
    if vp.width == 0
        || vp.height == 0
        || vp.width > crate::framebuffer::MAX_SIDE
        || vp.height > crate::framebuffer::MAX_SIDE
    {
        return Err(DrawError::State(format!(
            "viewport size {}x{} must be 1 to {} per side",
            vp.width,
            vp.height,
            crate::framebuffer::MAX_SIDE
        )));
    }
    if vp.x.unsigned_abs() > limit.unsigned_abs() || vp.y.unsigned_abs() > limit.unsigned_abs() {
        return Err(DrawError::State(format!(
            "viewport origin ({}, {}) is beyond ±{limit}",
            vp.x, vp.y
        )));
    }
    Ok(())
}

/// The pixels that can be written: viewport ∩ framebuffer ∩ scissor.
fn writable_rect(fb: &Framebuffer, state: &State, vp: &crate::state::Viewport) -> [i32; 4] {
    let mut rect = [
        vp.x.max(0),
        vp.y.max(0),
        (vp.x + vp.width as i32).min(fb.width() as i32),
        (vp.y + vp.height as i32).min(fb.height() as i32),
    ];
    if let Some(s) = state.scissor {
        rect = [
            rect[0].max(s.x),
            rect[1].max(s.y),
            rect[2].min(s.x.saturating_add(s.width as i32)),
            rect[3].min(s.y.saturating_add(s.height as i32)),
        ];
    }
    rect
}
