//! Clipping (GL 4.6 §13.7): triangles against the clip volume, in homogeneous space.
//!
//! Input: a triangle of shaded vertices (clip-space positions and varyings).
//! Output: nothing (outside), the same triangle (inside), or a convex polygon of up to 10
//! vertices, fanned into triangles by the caller. New vertices get their position and varyings by
//! linear interpolation in clip space, as GL requires.
//!
//! The planes, each written `d(v) ≥ 0`:
//! - near and far: `z + w ≥ 0`, `w - z ≥ 0` (GL), or `z ≥ 0`, `w - z ≥ 0` (Vulkan/WebGPU);
//! - `w ≥ W_MIN`: no vertex reaches the perspective divide with `w ≤ 0`, so a triangle
//!   crossing the camera plane is cut there instead of wrapping through infinity;
//! - the guard band `|x|, |y| ≤ g·w`, far outside the viewport: x/y are not clipped to the
//!   viewport at all (the scissor does that, pixel-exactly) but only to a band wide enough that
//!   snapped window coordinates stay within the setup stage's exact integer range.
//!
//! Clipping computes in f64: near `w = 0` a new vertex's `w` is a small difference of large
//! values, and in f32 its rounding error, divided by that small `w`, would bend the projected
//! edge by a visible fraction of a pixel (the f64 reference test caught exactly this).
//!
//! A vertex is interpolated from the inside end of an edge toward the outside end, whichever
//! triangle the edge belongs to, so two triangles that share a clipped edge get bit-identical new
//! vertices and stay watertight.
//!
//! A draw that models Mesa's drivers is clipped by [`mesa`] instead, their clipper: at the
//! viewport's edges, in f32, in their order.

use glam::DVec4;

use crate::interpolate::Varyings;
use crate::state::ClipDepth;
use crate::vertex::ShadedVertex;

pub mod mesa;

/// The smallest `w` that reaches the perspective divide.
pub const W_MIN: f64 = 1e-6;

/// The clip planes of one draw.
#[derive(Clone, Copy, Debug)]
pub struct ClipVolume {
    /// GL's or Vulkan's clip-space depth range.
    pub depth: ClipDepth,
    /// Half-width of the guard band in clip units of `w`, along x.
    pub guard_x: f64,
    /// Half-height of the guard band in clip units of `w`, along y.
    pub guard_y: f64,
}

/// How many planes [`ClipVolume`] has.
const PLANES: usize = 7;

impl ClipVolume {
    /// Signed distance of `p` to plane `i`; inside where `≥ 0`.
    #[inline(always)]
    fn distance(&self, i: usize, p: DVec4) -> f64 {
        match i {
            0 => match self.depth {
                ClipDepth::NegativeOneToOne => p.z + p.w,
                ClipDepth::ZeroToOne => p.z,
            },
            1 => p.w - p.z,
            2 => p.w - W_MIN,
            3 => self.guard_x * p.w - p.x,
            4 => self.guard_x * p.w + p.x,
            5 => self.guard_y * p.w - p.y,
            _ => self.guard_y * p.w + p.y,
        }
    }

    /// Moves `p` exactly onto plane `i` by setting the coordinate that plane constrains.
    ///
    /// The interpolated value of that coordinate is a difference of the edge's end values and can
    /// lose every digit (an edge from x = -1e30 to x = 1e30 crossing x = 8192·w gives x = 0);
    /// the other coordinates do not cancel, so fixing this one keeps the new vertex accurate.
    #[inline]
    fn put_on_plane(&self, i: usize, p: &mut DVec4) {
        match i {
            0 => {
                p.z = match self.depth {
                    ClipDepth::NegativeOneToOne => -p.w,
                    ClipDepth::ZeroToOne => 0.0,
                }
            }
            1 => p.z = p.w,
            2 => p.w = p.w.max(W_MIN),
            3 => p.x = self.guard_x * p.w,
            4 => p.x = -self.guard_x * p.w,
            5 => p.y = self.guard_y * p.w,
            _ => p.y = -self.guard_y * p.w,
        }
    }

    /// Bit `i` set when `p` is outside plane `i`.
    #[inline(always)]
    pub fn outcode(&self, p: DVec4) -> u8 {
        let mut code = 0;
        for i in 0..PLANES {
            // A NaN distance counts as outside.
            let d = self.distance(i, p);
            code |= u8::from(d.is_nan() || d < 0.0) << i;
        }
        code
    }
}

/// A vertex during clipping: position in f64, varyings as the shader made them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipVertex<V> {
    /// Clip-space position.
    pub clip: DVec4,
    /// The varyings.
    pub varyings: V,
}

impl<V: Copy> ClipVertex<V> {
    /// From a shaded vertex.
    #[inline]
    pub fn new(v: &ShadedVertex<V>) -> Self {
        ClipVertex {
            clip: v.clip.as_dvec4(),
            varyings: v.varyings,
        }
    }
}

/// What clipping did to one triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClipResult {
    /// Entirely inside: draw it as it is.
    Inside,
    /// Entirely outside one plane: nothing to draw.
    Outside,
    /// Cut: the polygon left in the output buffer (possibly empty) replaces it.
    Clipped,
}

/// Clips a triangle whose outcodes are not all zero. On [`ClipResult::Clipped`] the polygon is in
/// `out` (in order, convex, fewer than 3 vertices meaning nothing is left); `scratch` is working
/// space. Neither buffer is allocated again once it has grown to 10 vertices.
pub fn clip_triangle<V: Varyings>(
    volume: &ClipVolume,
    tri: [&ClipVertex<V>; 3],
    codes: [u8; 3],
    out: &mut Vec<ClipVertex<V>>,
    scratch: &mut Vec<ClipVertex<V>>,
) -> ClipResult {
    let mut any = codes[0] | codes[1] | codes[2];
    if any == 0 {
        return ClipResult::Inside;
    }
    if codes[0] & codes[1] & codes[2] != 0 {
        return ClipResult::Outside;
    }
    out.clear();
    out.extend(tri.iter().map(|v| **v));
    for plane in 0..PLANES {
        if any & (1 << plane) == 0 {
            continue;
        }
        std::mem::swap(out, scratch);
        out.clear();
        clip_polygon_to_plane(volume, plane, scratch, out);
        if out.len() < 3 {
            out.clear();
            break;
        }
        // A new vertex may lie outside a later plane that no corner was outside (rounding, or
        // an edge from w = 1e30): those planes are clipped too.
        any |= out.iter().fold(0, |code, v| code | volume.outcode(v.clip));
    }
    ClipResult::Clipped
}

/// One Sutherland–Hodgman pass: keeps the part of `poly` inside plane `plane`.
fn clip_polygon_to_plane<V: Varyings>(
    volume: &ClipVolume,
    plane: usize,
    poly: &[ClipVertex<V>],
    out: &mut Vec<ClipVertex<V>>,
) {
    let n = poly.len();
    for i in 0..n {
        let a = &poly[i];
        let b = &poly[(i + 1) % n];
        let da = volume.distance(plane, a.clip);
        let db = volume.distance(plane, b.clip);
        let a_in = da >= 0.0;
        let b_in = db >= 0.0;
        if a_in {
            out.push(*a);
        }
        if a_in != b_in {
            // Always from the inside end toward the outside end (see the module docs).
            let (inside, outside, di, dout) = if a_in { (a, b, da, db) } else { (b, a, db, da) };
            let mut v = intersect(inside, outside, di, dout);
            volume.put_on_plane(plane, &mut v.clip);
            out.push(v);
        }
    }
}

/// The point where the edge from `inside` (distance `di ≥ 0`) to `outside` (`dout < 0`) meets
/// the plane, with its varyings.
#[inline]
fn intersect<V: Varyings>(inside: &ClipVertex<V>, outside: &ClipVertex<V>, di: f64, dout: f64) -> ClipVertex<V> {
    // Both ends weighted by quotients of distances: `inside + (outside - inside)·t` loses every
    // digit of the near end when the far one is huge (from w = 1e30 to a point just behind the
    // near plane it gave w = 0).
    let t = (di / (di - dout)).clamp(0.0, 1.0);
    let s = (-dout / (di - dout)).clamp(0.0, 1.0);
    ClipVertex {
        clip: inside.clip * s + outside.clip * t,
        varyings: V::lerp(&inside.varyings, &outside.varyings, t as f32),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vol() -> ClipVolume {
        ClipVolume {
            depth: ClipDepth::NegativeOneToOne,
            guard_x: 100.0,
            guard_y: 100.0,
        }
    }

    fn sv(x: f64, y: f64, z: f64, w: f64) -> ClipVertex<f32> {
        ClipVertex {
            clip: DVec4::new(x, y, z, w),
            varyings: z as f32,
        }
    }

    fn run(t: [ClipVertex<f32>; 3]) -> (ClipResult, Vec<ClipVertex<f32>>) {
        let v = vol();
        let codes = [v.outcode(t[0].clip), v.outcode(t[1].clip), v.outcode(t[2].clip)];
        let (mut out, mut scratch) = (Vec::new(), Vec::new());
        let r = clip_triangle(&v, [&t[0], &t[1], &t[2]], codes, &mut out, &mut scratch);
        (r, out)
    }

    #[test]
    fn inside_and_outside_are_trivial() {
        assert_eq!(
            run([sv(0., 0., 0., 1.), sv(1., 0., 0., 1.), sv(0., 1., 0., 1.)]).0,
            ClipResult::Inside
        );
        assert_eq!(
            run([sv(0., 0., 2., 1.), sv(1., 0., 3., 1.), sv(0., 1., 2., 1.)]).0,
            ClipResult::Outside
        );
    }

    #[test]
    fn near_plane_cut_interpolates_varyings_on_the_plane() {
        // One vertex behind the near plane (z < -w): the triangle becomes a quad.
        let (r, poly) = run([sv(0., 0., -3., 1.), sv(1., 0., 0., 1.), sv(0., 1., 0., 1.)]);
        assert_eq!(r, ClipResult::Clipped);
        assert_eq!(poly.len(), 4);
        for v in &poly {
            assert!(v.clip.z + v.clip.w >= -1e-6, "{v:?}");
            assert!(
                (v.varyings as f64 - v.clip.z).abs() < 1e-6,
                "varyings follow the position"
            );
        }
    }

    #[test]
    fn vertex_behind_the_camera_is_cut_at_w_min() {
        let (r, poly) = run([sv(0., 0., 0., -1.), sv(0.5, 0., 0., 1.), sv(0., 0.5, 0., 1.)]);
        assert_eq!(r, ClipResult::Clipped);
        assert!(poly.len() >= 3);
        assert!(poly.iter().all(|v| v.clip.w >= W_MIN * 0.999));
    }

    #[test]
    fn nan_vertex_counts_as_outside_every_plane() {
        assert_eq!(vol().outcode(DVec4::new(f64::NAN, 0., 0., 1.)), 0b0011000);
        assert_eq!(vol().outcode(DVec4::splat(f64::NAN)), 0b1111111);
    }

    #[test]
    fn shared_edge_gets_identical_new_vertices() {
        // Two triangles sharing the edge a-b, which crosses the near plane, in opposite orders.
        let a = sv(0.3, 0.1, -5.0, 1.0);
        let b = sv(0.7, 0.9, 0.5, 1.0);
        let (_, p1) = run([a, b, sv(0.9, 0.1, 0.0, 1.0)]);
        let (_, p2) = run([b, a, sv(0.1, 0.8, 0.0, 1.0)]);
        let on_plane = |p: &[ClipVertex<f32>]| -> Vec<DVec4> {
            p.iter().map(|v| v.clip).filter(|c| (c.z + c.w).abs() < 1e-5).collect()
        };
        let (s1, s2) = (on_plane(&p1), on_plane(&p2));
        assert!(s1.iter().any(|c| s2.contains(c)), "{s1:?} vs {s2:?}");
    }
}
