//! The frame checked before wgpu sees it: what wgpu would otherwise reject (or read out of
//! bounds) with a vaguer message is a [`GpuError::InvalidFrame`] that says what is wrong.

use crate::device::GpuRenderer;
use crate::{GpuCubeMap, GpuDraw, GpuError, GpuFrame};

/// Checks the frame's size and samples, its cube map's faces and each draw's mesh and object
/// id.
pub(super) fn validate(frame: &GpuFrame, r: &GpuRenderer) -> Result<(), GpuError> {
    let max_size = r.max_texture_size;
    check_size(frame, max_size)?;
    check_samples(frame, r)?;
    if let Some(env) = &frame.environment {
        check_cube(env, max_size)?;
    }
    for (i, d) in frame.draws.iter().enumerate() {
        check_draw(i, d)?;
    }
    Ok(())
}

/// One sample, or a count the adapter multisamples at, with the per-sample coverage within
/// one storage binding.
fn check_samples(frame: &GpuFrame, r: &GpuRenderer) -> Result<(), GpuError> {
    let n = frame.samples;
    if n != 1 && !r.sample_counts.contains(&n) {
        return bad(format!(
            "{n} samples per pixel: the adapter multisamples at {:?} (and 1)",
            r.sample_counts
        ));
    }
    let bytes = u64::from(frame.width) * u64::from(frame.height) * u64::from(n) * 4;
    if n > 1 && bytes > r.max_storage_binding {
        return bad(format!(
            "{}×{} at {n} samples: the per-sample coverage ({bytes} bytes) exceeds the adapter's {}-byte storage binding",
            frame.width, frame.height, r.max_storage_binding
        ));
    }
    Ok(())
}

/// An invalid frame, in words.
fn bad(m: String) -> Result<(), GpuError> {
    Err(GpuError::InvalidFrame(m))
}

/// Width and height within `1..=max_size`.
fn check_size(frame: &GpuFrame, max_size: u32) -> Result<(), GpuError> {
    if frame.width == 0 || frame.height == 0 || frame.width > max_size || frame.height > max_size {
        return bad(format!(
            "size {}×{} is outside 1..={max_size} (the adapter's max_texture_dimension_2d)",
            frame.width, frame.height
        ));
    }
    Ok(())
}

/// A face size within `1..=max_size`, and six faces of `size·size` RGBA8 texels each.
fn check_cube(env: &GpuCubeMap, max_size: u32) -> Result<(), GpuError> {
    let want = env.size as usize * env.size as usize * 4;
    if env.size == 0 || env.size > max_size {
        return bad(format!("cube map size {} is outside 1..={max_size}", env.size));
    }
    for (i, face) in env.faces.iter().enumerate() {
        if face.len() != want {
            return bad(format!(
                "cube face {i} has {} bytes, expected {want} ({size}×{size} RGBA8)",
                face.len(),
                size = env.size
            ));
        }
    }
    Ok(())
}

/// Draw `i`: one normal per position (or none), an object id below `u32::MAX`, whole
/// triangles, and every index within the positions.
fn check_draw(i: usize, d: &GpuDraw) -> Result<(), GpuError> {
    let m = d.mesh;
    if !m.normals.is_empty() && m.normals.len() != m.positions.len() {
        return bad(format!(
            "draw {i}: {} normals for {} positions",
            m.normals.len(),
            m.positions.len()
        ));
    }
    if d.object_id == u32::MAX {
        return bad(format!(
            "draw {i}: object_id u32::MAX would write coverage 0 (background)"
        ));
    }
    if !m.indices.len().is_multiple_of(3) {
        return bad(format!("draw {i}: {} indices is not a triangle list", m.indices.len()));
    }
    if let Some(&max) = m.indices.iter().max()
        && max as usize >= m.positions.len()
    {
        return bad(format!(
            "draw {i}: index {max} is past the {} positions",
            m.positions.len()
        ));
    }
    Ok(())
}
