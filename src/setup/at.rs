//! A set-up triangle's planes at a pixel: window depth, `1/w` and the varyings, on prism's
//! planes or, for a draw that models a driver, on the driver's ([`crate::interpolate::driver`]).

use super::{Plane, SetupTriangle};
use crate::interpolate::driver::{DriverFrame, evaluate};
use crate::interpolate::{LanePlanes, Varyings, fits_lanes};

/// A pixel of a triangle where its planes are evaluated: the pixel in the window, and its offset
/// from the triangle's origin pixel, where prism's planes are anchored (computed once a pixel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrianglePixel {
    /// Window pixel `(x, y)`.
    pub pixel: (i32, i32),
    /// Its offset `(i, j)` from the triangle's origin pixel.
    pub offset: (f32, f32),
}

impl<V: Varyings> SetupTriangle<V> {
    /// Window pixel `(x, y)` of this triangle.
    #[inline(always)]
    pub fn pixel(&self, (x, y): (i32, i32)) -> TrianglePixel {
        TrianglePixel {
            pixel: (x, y),
            offset: ((x - self.bbox[0]) as f32, (y - self.bbox[1]) as f32),
        }
    }

    /// Window depth at pixel `p`, at offset `(dx, dy)` from its centre (a sample's position;
    /// `(0, 0)` is the centre), before the depth-range clamp: on prism's planes, or on the
    /// driver's in its `frame`.
    #[inline(always)]
    pub fn depth_at(&self, p: TrianglePixel, at: (f32, f32), frame: Option<&DriverFrame>) -> f32 {
        plane_at(&self.z, p, at, frame)
    }

    /// [`depth_at`](Self::depth_at) the pixel's centre.
    #[inline(always)]
    pub fn depth_at_centre(&self, p: TrianglePixel, frame: Option<&DriverFrame>) -> f32 {
        match frame {
            None => {
                let (i, j) = p.offset;
                self.z.along_row(self.z.row_start(j), i)
            }
            Some(_) => self.depth_at(p, (0.0, 0.0), frame),
        }
    }

    /// `1/w` and the varyings at the pixel's centre: [`inv_w_at`](Self::inv_w_at) and
    /// [`varyings_at`](Self::varyings_at) there, sharing the division.
    #[inline(always)]
    pub fn interpolate_at_centre(&self, p: TrianglePixel, frame: Option<&DriverFrame>) -> (f32, V) {
        match frame {
            None => {
                let (i, j) = p.offset;
                let inv_w = self.inv_w.along_row(self.inv_w.row_start(j), i);
                (inv_w, self.planes.pixel(&self.planes.row_start(j), i, 1.0 / inv_w))
            }
            Some(_) => (
                self.inv_w_at(p, (0.0, 0.0), frame),
                self.varyings_at(p, (0.0, 0.0), frame),
            ),
        }
    }

    /// `1/w` (`gl_FragCoord.w`) there.
    #[inline(always)]
    pub fn inv_w_at(&self, p: TrianglePixel, at: (f32, f32), frame: Option<&DriverFrame>) -> f32 {
        plane_at(&self.inv_w, p, at, frame)
    }

    /// The varyings there, divided by their own `1/w` (the driver's: by the centre's).
    #[inline(always)]
    pub fn varyings_at(&self, p: TrianglePixel, (dx, dy): (f32, f32), frame: Option<&DriverFrame>) -> V {
        match frame {
            None => {
                let (i, j) = (p.offset.0 + dx, p.offset.1 + dy);
                let inv_w = self.inv_w.along_row(self.inv_w.row_start(j), i);
                self.planes.pixel(&self.planes.row_start(j), i, 1.0 / inv_w)
            }
            Some(f) => {
                // gallivm divides by the `1/w` of the pixel's centre (the position's, which
                // is interpolated there), also where the varyings are taken at a sample.
                let at = f.point(p.pixel, (dx, dy));
                let oow = 1.0 / evaluate(&self.inv_w, f.point(p.pixel, (0.0, 0.0)));
                let n = V::COMPONENTS;
                let mut planes = [[0.0; crate::interpolate::MAX_COMPONENTS]; 3];
                self.planes.c.write_components(&mut planes[0][..n]);
                self.planes.dx.write_components(&mut planes[1][..n]);
                self.planes.dy.write_components(&mut planes[2][..n]);
                let values: [f32; crate::interpolate::MAX_COMPONENTS] = std::array::from_fn(|k| {
                    let p = Plane {
                        c: planes[0][k],
                        dx: planes[1][k],
                        dy: planes[2][k],
                    };
                    evaluate(&p, at) * oow
                });
                V::from_components(&values[..n])
            }
        }
    }
}

impl<V: Varyings> SetupTriangle<V> {
    /// [`varyings_at`](Self::varyings_at) on prism's planes, with the components' arithmetic in
    /// the triangle's `lanes` ([`VaryingPlanes::to_lanes`](crate::interpolate::VaryingPlanes::to_lanes),
    /// bit-identical) where the type fits them.
    #[inline(always)]
    pub fn varyings_in_lanes_at(&self, lanes: &LanePlanes, p: TrianglePixel, (dx, dy): (f32, f32)) -> V {
        if !fits_lanes::<V>() {
            return self.varyings_at(p, (dx, dy), None);
        }
        let (i, j) = (p.offset.0 + dx, p.offset.1 + dy);
        let inv_w = self.inv_w.along_row(self.inv_w.row_start(j), i);
        lanes.row::<V>(j).pixel(i, 1.0 / inv_w)
    }
}

/// Plane `plane` of a triangle at pixel `p`, offset `(dx, dy)` from its centre: prism's form,
/// row first, or the driver's in its `frame`.
#[inline(always)]
fn plane_at(plane: &Plane, p: TrianglePixel, (dx, dy): (f32, f32), frame: Option<&DriverFrame>) -> f32 {
    match frame {
        None => {
            let (i, j) = p.offset;
            plane.along_row(plane.row_start(j + dy), i + dx)
        }
        Some(f) => evaluate(plane, f.point(p.pixel, (dx, dy))),
    }
}
