//! A driver's interpolation arithmetic, to compare with that driver: Mesa's llvmpipe and
//! lavapipe ([`Interpolation::Llvmpipe`](crate::state::Interpolation::Llvmpipe)).
//!
//! prism's own planes ([`crate::setup`]) come from the snapped vertices in f64 and are anchored
//! at the triangle's first pixel. Mesa's gallivm does the same mathematics in f32, in another
//! order, from other inputs:
//!
//! 1. the vertex's window position (`draw_llvm.c`, `generate_viewport`): `oow = 1/w`, then
//!    `x·oow` times the viewport's scale plus its translation in one fused multiply-add, in a
//!    y-down framebuffer (wgpu's viewport flips y); the rasterizer snaps that f32 position less
//!    ½, times 256, to nearest even (`lp_setup_tri.c`), which decides which of two triangles
//!    sharing an edge gets a pixel centre on it;
//! 2. the plane coefficients (`lp_state_setup.c`, `init_args` and `calc_coef4`), from those
//!    unsnapped positions, vertex 0 first:
//!    `ooa = 1/(dx01·dy20 − dy01·dx20)`,
//!    `dadx = da01·(dy20·ooa) − da20·(dy01·ooa)`, `dady = da20·(dx01·ooa) − da01·(dx20·ooa)`,
//!    and the value at the framebuffer's origin `a0 = a_0 − (dadx·(x_0 − c) + dady·(y_0 − c))`,
//!    `c` ½ single-sampled and 0 multisampled; a perspective varying's `a` is its value times
//!    the vertex's `oow`, and `1/w` itself (the position's fourth component) is linear;
//! 3. the value at a pixel (`lp_bld_interp.c`): `fma(dady, y, fma(dadx, x, a0))` at the
//!    pixel's integer coordinates (multisampled: plus ½ or the sample's position), a
//!    perspective varying then times `1/` the interpolated `oow`.
//!
//! The fused operations here are `f32::mul_add`, which rounds once as the hardware does. What
//! is not modelled: how the driver compiles the vertex shader. The triangles are the
//! driver's clipper's ([`crate::clip::mesa`]).

use glam::Vec4;

use super::{MAX_COMPONENTS, VaryingPlanes, Varyings};
use crate::setup::{HALF, ONE, Plane, WindowTransform};

/// A draw's driver interpolation, for setup.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriverSetup {
    /// The viewport in f32, as the driver holds it: window `x = x_ndc·scale[0] + translate[0]`
    /// and so on, `y` down.
    pub scale: [f32; 3],
    /// See `scale`.
    pub translate: [f32; 3],
    /// The point of a pixel its planes are anchored at: ½ single-sampled, 0 multisampled.
    pub anchor: f32,
    /// A clockwise triangle's vertex order ([`Interpolation::Llvmpipe`]).
    ///
    /// [`Interpolation::Llvmpipe`]: crate::state::Interpolation::Llvmpipe
    pub first_vertex_convention: bool,
    /// The framebuffer's height in pixels, which turns the driver's y down into prism's y up.
    pub height: u32,
}

/// A draw's driver interpolation, for the per-pixel stages: where a pixel is in the driver's
/// frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriverFrame {
    /// The framebuffer's height: the driver's row of prism's row `y` is `height − 1 − y`.
    pub height: i32,
    /// See [`DriverSetup::anchor`].
    pub anchor: f32,
}

impl DriverSetup {
    /// The driver's viewport for prism's window transformation `t` (y up) on a framebuffer
    /// `height` pixels high, at `samples` per pixel.
    pub fn new(t: &WindowTransform, height: u32, samples: usize, first_vertex_convention: bool) -> Self {
        let (hx, hy) = t.half_size;
        DriverSetup {
            scale: [hx as f32, -hy as f32, t.depth_scale as f32],
            translate: [
                t.centre.0 as f32,
                (f64::from(height) - t.centre.1) as f32,
                t.depth_offset as f32,
            ],
            anchor: if samples > 1 { 0.0 } else { 0.5 },
            first_vertex_convention,
            height,
        }
    }

    /// Where the per-pixel stages find a pixel in this driver's frame.
    pub fn frame(&self) -> DriverFrame {
        DriverFrame {
            height: self.height as i32,
            anchor: self.anchor,
        }
    }

    /// The driver's snapped position of a vertex (`lp_setup_tri.c`, `calc_fixed_position`), in
    /// prism's snapped units and y-up window: the f32 window position less ½ (pixel centres at
    /// integers), times 256, rounded to nearest even; turned back to prism's frame exactly.
    #[inline]
    pub fn snapped(&self, clip: Vec4) -> (i64, i64) {
        let [x, y, _, _] = self.window(clip);
        self.snap(x, y)
    }

    /// The snapped position of window position `(x, y)` in the driver's frame, as
    /// [`snapped`](Self::snapped).
    #[inline]
    pub fn snap(&self, x: f32, y: f32) -> (i64, i64) {
        // Exact in f32 for |v| < 2^22, beyond the guard band; the cast saturates beyond.
        let snap = |v: f32| ((v - 0.5) * ONE as f32).round_ties_even() as i64 + HALF;
        (snap(x), i64::from(self.height) * ONE - snap(y))
    }

    /// Step 1: the window position `(x, y, z, 1/w)` of clip-space position `clip`.
    #[inline]
    pub fn window(&self, clip: Vec4) -> [f32; 4] {
        let oow = 1.0 / clip.w;
        let at = |k: usize| (clip[k] * oow).mul_add(self.scale[k], self.translate[k]);
        [at(0), at(1), at(2), oow]
    }

    /// Step 2 for a triangle: its window depth, `1/w` and varyings planes in the driver's form,
    /// from its window positions `p` (from [`window`](Self::window)) and varyings, both in API
    /// order, of a triangle counter-clockwise (`ccw`) in GL's window or not. `None` for types of
    /// more than [`MAX_COMPONENTS`] components.
    pub fn planes<V: Varyings>(
        &self,
        p: [[f32; 4]; 3],
        v: [&V; 3],
        ccw: bool,
    ) -> Option<(Plane, Plane, VaryingPlanes<V>)> {
        if V::COMPONENTS > MAX_COMPONENTS {
            return None;
        }
        let order = match (ccw, self.first_vertex_convention) {
            (true, _) => [0, 1, 2],
            (false, true) => [0, 2, 1],
            (false, false) => [1, 0, 2],
        };
        let p = order.map(|k| p[k]);
        let v = order.map(|k| v[k]);
        let setup = Coefficients::new(&p, self.anchor);
        let z = setup.plane([p[0][2], p[1][2], p[2][2]]);
        let inv_w = setup.plane([p[0][3], p[1][3], p[2][3]]);
        let mut a = [[0.0; MAX_COMPONENTS]; 3];
        for (a, v) in a.iter_mut().zip(v) {
            v.write_components(&mut a[..V::COMPONENTS]);
        }
        let (mut c, mut dx, mut dy) = ([0.0; MAX_COMPONENTS], [0.0; MAX_COMPONENTS], [0.0; MAX_COMPONENTS]);
        for k in 0..V::COMPONENTS {
            let plane = setup.plane([a[0][k] * p[0][3], a[1][k] * p[1][3], a[2][k] * p[2][3]]);
            (c[k], dx[k], dy[k]) = (plane.c, plane.dx, plane.dy);
        }
        let n = V::COMPONENTS;
        let planes = VaryingPlanes {
            c: V::from_components(&c[..n]),
            dx: V::from_components(&dx[..n]),
            dy: V::from_components(&dy[..n]),
        };
        Some((z, inv_w, planes))
    }
}

impl DriverFrame {
    /// Step 3's point for pixel `(x, y)` (prism's window, y up) at offset `(dx, dy)` from its
    /// centre (y up): the driver's integer pixel plus the offset in its frame, less the anchor.
    /// Exact in f32 for every framebuffer size and sample position prism has.
    #[inline(always)]
    pub fn point(&self, (x, y): (i32, i32), (dx, dy): (f32, f32)) -> (f32, f32) {
        let row = self.height - 1 - y;
        (
            x as f32 + (0.5 + dx - self.anchor),
            row as f32 + (0.5 - dy - self.anchor),
        )
    }
}

/// Step 3: plane `p` (`a0`, `dadx`, `dady`) at point `(x, y)`.
#[inline(always)]
pub fn evaluate(p: &Plane, (x, y): (f32, f32)) -> f32 {
    p.dy.mul_add(y, p.dx.mul_add(x, p.c))
}

/// What step 2 shares between a triangle's attributes.
struct Coefficients {
    dy20_ooa: f32,
    dy01_ooa: f32,
    dx20_ooa: f32,
    dx01_ooa: f32,
    x0_center: f32,
    y0_center: f32,
}

impl Coefficients {
    fn new(p: &[[f32; 4]; 3], anchor: f32) -> Self {
        let (dx01, dy01) = (p[0][0] - p[1][0], p[0][1] - p[1][1]);
        let (dx20, dy20) = (p[2][0] - p[0][0], p[2][1] - p[0][1]);
        let ooa = 1.0 / (dx01 * dy20 - dy01 * dx20);
        Coefficients {
            dy20_ooa: dy20 * ooa,
            dy01_ooa: dy01 * ooa,
            dx20_ooa: dx20 * ooa,
            dx01_ooa: dx01 * ooa,
            x0_center: p[0][0] - anchor,
            y0_center: p[0][1] - anchor,
        }
    }

    /// The plane of an attribute whose values at the three vertices are `a`.
    fn plane(&self, a: [f32; 3]) -> Plane {
        let da01 = a[0] - a[1];
        let da20 = a[2] - a[0];
        let dx = da01 * self.dy20_ooa - da20 * self.dy01_ooa;
        let dy = da20 * self.dx01_ooa - da01 * self.dx20_ooa;
        let c = a[0] - (dx * self.x0_center + dy * self.y0_center);
        Plane { dx, dy, c }
    }
}

#[cfg(test)]
mod tests;
