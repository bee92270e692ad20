//! Mesa's clipper (`draw_pipe_clip.c` as in Mesa 22.3, llvmpipe's and lavapipe's), for draws
//! that model those drivers ([`Interpolation::Llvmpipe`](crate::state::Interpolation)).
//!
//! A driver rasterizes the triangles its clipper makes, so where a triangle crosses the view
//! volume, prism draws the same pieces the driver draws only if it cuts them the same way.
//! Mesa's clipper differs from prism's own ([`super`]) in four ways, each visible in pixels:
//!
//! 1. no guard band (`lp_context.c` turns it off): a triangle crossing the viewport's edge is
//!    cut at `x = ±w` or `y = ±w`, and the new vertices there are snapped like any other, so
//!    the edges towards them move by up to half a snapping step;
//! 2. each vertex's planes are tested in the vertex shader's code ([`clipmask`]), and a
//!    triangle is cut by the planes some corner is outside, lowest bit first: right, left,
//!    top, bottom, near, far; the new vertices are not tested again;
//! 3. everything in f32: the distance `dot4(position, plane)`, and from the end of the edge
//!    nearer the plane (`a`, the inside one on a tie) `t = d_a / (d_a − d_b)` and every
//!    coordinate and attribute `a + t·(b − a)`;
//! 4. a new vertex's window position is `x·(1/w)·scale + translate`, each step rounded, where
//!    the vertex shader's own positions use a fused multiply-add
//!    ([`DriverSetup::window`](crate::interpolate::driver::DriverSetup::window)).
//!
//! The polygon comes out as a fan from its first vertex, as prism's does.

use glam::Vec4;

use super::ClipResult;
use crate::interpolate::driver::DriverSetup;
use crate::interpolate::{MAX_COMPONENTS, Varyings};
use crate::state::ClipDepth;

/// A vertex in Mesa's clipper: its clip position, its window position `(x, y, z, 1/w)` and its
/// varyings, all f32.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MesaVertex<V> {
    /// Clip-space position.
    pub clip: Vec4,
    /// Window position and `1/w`, as the driver computed them.
    pub window: [f32; 4],
    /// The varyings.
    pub varyings: V,
}

/// The planes `(a, b, c, d)`, inside where `a·x + b·y + c·z + d·w ≥ 0`, in bit order
/// (`draw_context.c`); the near plane of Vulkan's depth range is `z ≥ 0` (`draw_pt_post_vs.c`).
fn plane(i: usize, depth: ClipDepth) -> [f32; 4] {
    match i {
        0 => [-1.0, 0.0, 0.0, 1.0],
        1 => [1.0, 0.0, 0.0, 1.0],
        2 => [0.0, -1.0, 0.0, 1.0],
        3 => [0.0, 1.0, 0.0, 1.0],
        4 => match depth {
            ClipDepth::NegativeOneToOne => [0.0, 0.0, 1.0, 1.0],
            ClipDepth::ZeroToOne => [0.0, 0.0, 1.0, 0.0],
        },
        _ => [0.0, 0.0, -1.0, 1.0],
    }
}

/// The vertex shader's clip test (`draw_llvm.c`, `generate_clipmask`): bit `i` set when `p` is
/// outside plane `i` (right, left, top, bottom, near, far). A NaN is inside every plane, as
/// the driver's ordered comparisons have it.
pub fn clipmask(p: Vec4, depth: ClipDepth) -> u8 {
    let near = match depth {
        ClipDepth::NegativeOneToOne => 0.0 > p.z + p.w,
        ClipDepth::ZeroToOne => 0.0 > p.z,
    };
    u8::from(p.x > p.w)
        | u8::from(0.0 > p.x + p.w) << 1
        | u8::from(p.y > p.w) << 2
        | u8::from(0.0 > p.y + p.w) << 3
        | u8::from(near) << 4
        | u8::from(p.z > p.w) << 5
}

/// `dot4(p, plane)`, summed left to right (`getclipdist`).
fn distance(p: Vec4, [a, b, c, d]: [f32; 4]) -> f32 {
    p.x * a + p.y * b + p.z * c + p.w * d
}

/// `interp()`: the point `t` of the way from `out` to `inside`, with its window position.
fn interp<V: Varyings>(t: f32, out: &MesaVertex<V>, inside: &MesaVertex<V>, d: &DriverSetup) -> MesaVertex<V> {
    let lerp = |o: f32, i: f32| o + t * (i - o);
    let clip = Vec4::new(
        lerp(out.clip.x, inside.clip.x),
        lerp(out.clip.y, inside.clip.y),
        lerp(out.clip.z, inside.clip.z),
        lerp(out.clip.w, inside.clip.w),
    );
    let oow = 1.0 / clip.w;
    let at = |k: usize| clip[k] * oow * d.scale[k] + d.translate[k];
    let varyings = if V::COMPONENTS <= MAX_COMPONENTS {
        let (mut o, mut i) = ([0.0; MAX_COMPONENTS], [0.0; MAX_COMPONENTS]);
        out.varyings.write_components(&mut o[..V::COMPONENTS]);
        inside.varyings.write_components(&mut i[..V::COMPONENTS]);
        for (o, i) in o.iter_mut().zip(i).take(V::COMPONENTS) {
            *o = lerp(*o, i);
        }
        V::from_components(&o[..V::COMPONENTS])
    } else {
        V::lerp(&out.varyings, &inside.varyings, t)
    };
    MesaVertex {
        clip,
        window: [at(0), at(1), at(2), oow],
        varyings,
    }
}

/// Clips a triangle whose corners are outside the planes `masks` ([`clipmask`]), as
/// `do_clip_tri` does. On [`ClipResult::Clipped`] the polygon is in `out`, fewer than 3
/// vertices meaning nothing is left (a NaN or infinite distance discards the triangle, as the
/// driver does); `scratch` is working space.
pub fn clip_triangle<V: Varyings>(
    tri: [MesaVertex<V>; 3],
    masks: [u8; 3],
    (depth, d): (ClipDepth, &DriverSetup),
    out: &mut Vec<MesaVertex<V>>,
    scratch: &mut Vec<MesaVertex<V>>,
) -> ClipResult {
    let mut planes = masks[0] | masks[1] | masks[2];
    if planes == 0 {
        return ClipResult::Inside;
    }
    if masks[0] & masks[1] & masks[2] != 0 {
        return ClipResult::Outside;
    }
    out.clear();
    out.extend(tri);
    while planes != 0 && out.len() >= 3 {
        let i = planes.trailing_zeros() as usize;
        planes &= planes - 1;
        std::mem::swap(out, scratch);
        out.clear();
        if !clip_to_plane(plane(i, depth), scratch, d, out) {
            out.clear();
        }
    }
    if out.len() < 3 {
        out.clear();
    }
    ClipResult::Clipped
}

/// One plane of `do_clip_tri`: the part of `poly` inside `plane` into `out`; `false` when a
/// distance is NaN or infinite (the whole triangle is discarded).
fn clip_to_plane<V: Varyings>(
    plane: [f32; 4],
    poly: &[MesaVertex<V>],
    d: &DriverSetup,
    out: &mut Vec<MesaVertex<V>>,
) -> bool {
    let n = poly.len();
    let mut prev = &poly[0];
    let mut dp_prev = distance(prev.clip, plane);
    if !dp_prev.is_finite() {
        return false;
    }
    for k in 1..=n {
        let vert = &poly[k % n];
        let dp = distance(vert.clip, plane);
        if !dp.is_finite() {
            return false;
        }
        let different_sign = if dp_prev >= 0.0 {
            out.push(*prev);
            dp < 0.0
        } else {
            dp >= 0.0
        };
        if different_sign {
            // From the end nearer the plane (on a tie the inside one): the same end for both
            // triangles that share the edge. Going out, `vert` is outside; coming in, `prev`.
            // (Both distances are finite, so `≥` is the driver's `!(<)`.)
            let denom = dp - dp_prev;
            let from_vert = if dp < 0.0 { -dp < dp_prev } else { -dp_prev >= dp };
            out.push(if from_vert {
                interp(dp / denom, vert, prev, d)
            } else {
                interp(-dp_prev / denom, prev, vert, d)
            });
        }
        prev = vert;
        dp_prev = dp;
    }
    true
}

#[cfg(test)]
mod tests;
