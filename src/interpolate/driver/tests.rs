//! The driver model's arithmetic against closed forms and f64.

use super::*;
use glam::DVec4;

/// A triangle's window positions (x, y, z, 1/w).
const P: [[f32; 4]; 3] = [
    [10.25, 20.5, 0.25, 0.5],
    [40.75, 22.0, 0.5, 0.25],
    [18.0, 50.125, 0.75, 1.0],
];

#[test]
fn an_affine_attribute_comes_back_as_its_own_plane() {
    // a(x, y) = 3x − 2y + 7 at the vertices (anchor 0): the plane is (7, 3, −2) to rounding.
    for anchor in [0.0, 0.5] {
        let c = Coefficients::new(&P, anchor);
        let a = P.map(|p| 3.0 * p[0] - 2.0 * p[1] + 7.0);
        let plane = c.plane(a);
        assert!((plane.dx - 3.0).abs() < 1e-5, "{plane:?}");
        assert!((plane.dy + 2.0).abs() < 1e-5, "{plane:?}");
        // a0 is the value at (anchor, anchor): evaluating at (x − anchor, y − anchor) gives a(x, y).
        let expect = 7.0 + 3.0 * anchor - 2.0 * anchor;
        assert!((plane.c - expect).abs() < 1e-3, "{plane:?}, anchor {anchor}");
        for p in P {
            let at = evaluate(&plane, (p[0] - anchor, p[1] - anchor));
            let exact = 3.0 * p[0] as f64 - 2.0 * p[1] as f64 + 7.0;
            assert!((at as f64 - exact).abs() < 1e-4, "{at} vs {exact}");
        }
    }
}

#[test]
fn evaluation_rounds_once_per_fused_step() {
    // fma(dy, y, fma(dx, x, c)): each step is the exact f64 value rounded once.
    let plane = Plane {
        dx: 1.0 + f32::EPSILON,
        dy: -(1.0 - f32::EPSILON / 2.0),
        c: -1.0,
    };
    let (x, y) = (1.0 - f32::EPSILON / 2.0, 1.0);
    let inner = (plane.dx as f64 * x as f64 + plane.c as f64) as f32;
    let outer = (plane.dy as f64 * y as f64 + inner as f64) as f32;
    assert_eq!(evaluate(&plane, (x, y)).to_bits(), outer.to_bits());
    // Unfused, the inner step loses the product's low bits: the two differ here.
    let unfused = plane.dy * y + (plane.dx * x + plane.c);
    assert_ne!(unfused.to_bits(), outer.to_bits());
}

#[test]
fn the_window_position_is_the_viewport_transform_with_one_rounding_per_step() {
    let t = WindowTransform {
        half_size: (256.0, 128.0),
        centre: (256.0, 128.0),
        depth_scale: 1.0,
        depth_offset: 0.0,
    };
    let d = DriverSetup::new(&t, 256, 1, true);
    let clip = Vec4::new(0.3, -0.7, 0.4, 1.7);
    let [x, y, z, oow] = d.window(clip);
    assert_eq!(oow, 1.0 / 1.7f32);
    let ndc = |v: f32| (v * oow) as f64;
    assert_eq!(x, (ndc(0.3) * 256.0 + 256.0) as f32);
    // y down: the top row is y = 0.
    assert_eq!(y, (ndc(-0.7) * -128.0 + 128.0) as f32);
    assert_eq!(z, (ndc(0.4)) as f32);
    assert!((y as f64 - (128.0 + 0.7 / 1.7 * 128.0)).abs() < 1e-4);
}

#[test]
fn a_pixel_is_at_its_driver_row_less_the_anchor() {
    let single = DriverFrame { height: 8, anchor: 0.5 };
    // Row 0 of prism's window (the bottom) is the driver's row 7; single-sampled, the centre
    // is the integer pixel itself (the planes are anchored at the centre).
    assert_eq!(single.point((2, 0), (0.0, 0.0)), (2.0, 7.0));
    let multi = DriverFrame { anchor: 0.0, ..single };
    assert_eq!(multi.point((2, 0), (0.0, 0.0)), (2.5, 7.5));
    // A sample above and right of the centre (y up) is above it in the driver's frame too.
    assert_eq!(multi.point((2, 0), (0.125, 0.25)), (2.625, 7.25));
}

#[test]
fn the_triangle_planes_agree_with_perspective_correct_interpolation() {
    // The driver's form and GL's equation 14.9 in f64 agree to f32 rounding at every pixel of
    // the triangle, whichever order a clockwise triangle is set up in.
    let t = WindowTransform {
        half_size: (32.0, 32.0),
        centre: (32.0, 32.0),
        depth_scale: 1.0,
        depth_offset: 0.0,
    };
    let clip = [
        Vec4::new(-0.8, -0.6, 0.2, 1.0),
        Vec4::new(1.2, -0.4, 0.9, 2.5),
        Vec4::new(0.1, 1.5, 2.0, 3.0),
    ];
    let v = [1.0f32, -4.0, 9.5];
    for (first, order) in [(true, [0, 1, 2]), (true, [0, 2, 1]), (false, [0, 2, 1])] {
        let d = DriverSetup::new(&t, 64, 1, first);
        let clip = order.map(|k| clip[k]);
        let vs = order.map(|k| v[k]);
        let p = clip.map(|c| d.window(c));
        let ccw = order == [0, 1, 2];
        let (_, inv_w, planes) = d.planes(p, [&vs[0], &vs[1], &vs[2]], ccw).unwrap();
        let frame = DriverFrame {
            height: 64,
            anchor: 0.5,
        };
        // Barycentrics in the driver's window (y down) at a few pixels inside.
        for (x, row) in [(20, 40), (30, 30), (25, 35)] {
            let (px, py) = (x as f64 + 0.5, row as f64 + 0.5);
            let q = |k: usize| p[k].map(f64::from);
            let area =
                |a: [f64; 2], b: [f64; 2], c: [f64; 2]| (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
            let xy = |k: usize| [q(k)[0], q(k)[1]];
            let total = area(xy(0), xy(1), xy(2));
            let l = [
                area([px, py], xy(1), xy(2)) / total,
                area(xy(0), [px, py], xy(2)) / total,
                area(xy(0), xy(1), [px, py]) / total,
            ];
            let oow: f64 = (0..3).map(|k| l[k] * q(k)[3]).sum();
            let exact: f64 = (0..3).map(|k| l[k] * q(k)[3] * vs[k] as f64).sum::<f64>() / oow;
            let at = frame.point((x, 63 - row), (0.0, 0.0));
            let got = evaluate(&planes_plane(&planes), at) / evaluate(&inv_w, at);
            assert!(
                (got as f64 - exact).abs() < 1e-4 * exact.abs().max(1.0),
                "{got} vs {exact}"
            );
        }
    }
}

/// The single component's plane of `f32` varyings.
fn planes_plane(p: &VaryingPlanes<f32>) -> Plane {
    Plane {
        c: p.c,
        dx: p.dx,
        dy: p.dy,
    }
}

#[test]
fn the_driver_snaps_its_f32_position_to_nearest_even() {
    let t = WindowTransform {
        half_size: (32.0, 16.0),
        centre: (32.0, 16.0),
        depth_scale: 1.0,
        depth_offset: 0.0,
    };
    let d = DriverSetup::new(&t, 32, 1, true);
    // Window x = 10.5 + 1/512: (x − ½)·256 = 2560.5 goes to the even 2560, where prism's own
    // snapping (half away from zero) takes 2689 − 128.
    let x_ndc = (10.5 + 1.0 / 512.0 - 32.0) / 32.0;
    let (x, _) = d.snapped(Vec4::new(x_ndc, 0.0, 0.0, 1.0));
    assert_eq!(x, 2560 + HALF);
    let own = crate::setup::to_window(DVec4::new(x_ndc as f64, 0.0, 0.0, 1.0), &t);
    assert_eq!(own.x, 2689);
    // Elsewhere the two agree, and y comes back up: the driver's row 0 is prism's top row.
    for (xn, yn) in [(0.1f32, 0.7f32), (-0.93, -0.25), (0.5, 0.0)] {
        let (x, y) = d.snapped(Vec4::new(xn, yn, 0.0, 1.0));
        let own = crate::setup::to_window(DVec4::new(xn as f64, yn as f64, 0.0, 1.0), &t);
        assert!(
            (x - own.x).abs() <= 1 && (y - own.y).abs() <= 1,
            "{xn}, {yn}: {x}, {y} against {own:?}"
        );
    }
}
