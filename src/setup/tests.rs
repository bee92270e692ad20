//! Setup's fill rules and planes on hand-placed triangles.

use super::*;

fn params(rule: FillRule) -> SetupParams {
    SetupParams {
        window: WindowTransform {
            half_size: (4.0, 4.0),
            centre: (4.0, 4.0),
            depth_scale: 0.5,
            depth_offset: 0.5,
        },
        fill_rule: rule,
        front_face: FrontFace::Ccw,
        cull_front: false,
        cull_back: true,
        scissor: [0, 0, 8, 8],
        driver: None,
    }
}

/// NDC position for window pixel coordinates on an 8×8 viewport.
fn at(x: f64, y: f64) -> WindowVertex {
    to_window(
        DVec4::new(x / 4.0 - 1.0, y / 4.0 - 1.0, 0.0, 1.0),
        &params(FillRule::Vulkan).window,
    )
}

fn setup(t: [WindowVertex; 3], p: &SetupParams) -> Result<SetupTriangle<()>, Rejected> {
    setup_walked(t, p).map(|(t, _)| t)
}

/// [`setup`], with the edge walks its coverage may index.
fn setup_walked(t: [WindowVertex; 3], p: &SetupParams) -> Result<(SetupTriangle<()>, Vec<RowWalk>), Rejected> {
    let mut walks = Vec::new();
    setup_triangle([&t[0], &t[1], &t[2]], [&(); 3], (0, &mut walks), p, None).map(|t| (t, walks))
}

#[test]
fn back_faces_are_culled_and_zero_area_dropped() {
    let p = params(FillRule::Vulkan);
    assert!(setup([at(0., 0.), at(4., 0.), at(0., 4.)], &p).is_ok());
    assert_eq!(
        setup([at(0., 0.), at(0., 4.), at(4., 0.)], &p).unwrap_err(),
        Rejected::Culled
    );
    assert_eq!(
        setup([at(0., 0.), at(2., 2.), at(4., 4.)], &p).unwrap_err(),
        Rejected::ZeroArea
    );
}

#[test]
fn barycentric_planes_sum_to_one_and_hit_vertices() {
    // The GL rule owns the bottom edge through the centres of row 0 (the Vulkan rule would
    // cut that row from the box).
    let p = params(FillRule::Gl);
    let t = setup([at(0.5, 0.5), at(6.5, 0.5), at(0.5, 6.5)], &p).unwrap();
    assert_eq!(t.bbox, [0, 0, 7, 7]);
    assert_eq!(
        setup([at(0.5, 0.5), at(6.5, 0.5), at(0.5, 6.5)], &params(FillRule::Vulkan))
            .unwrap()
            .bbox,
        [0, 1, 7, 7]
    );
    // At the origin pixel centre (0.5, 0.5) λ0 = 1 (w = 1, so q = λ).
    assert!((t.q[0].at(0., 0.) - 1.0).abs() < 1e-6);
    assert!((t.q[1].at(6., 0.) - 1.0).abs() < 1e-6);
    let sum = t.q[0].at(2., 3.) + t.q[1].at(2., 3.) + t.q[2].at(2., 3.);
    assert!((sum - 1.0).abs() < 1e-6);
}

#[test]
fn fill_rules_disagree_only_on_horizontal_edges() {
    // A bottom horizontal edge through pixel centres y = 0.5: Gl owns it, Vulkan does not.
    let tri = [at(0.5, 0.5), at(6.5, 0.5), at(3.5, 6.5)];
    let inside = |rule| {
        let Ok((t, walks)) = setup_walked(tri, &params(rule)) else {
            return false;
        };
        let mut hit = false;
        crate::raster::spans(&t, &walks, [0, 0, 8, 8], |y, x0, x1| {
            hit |= y == 0 && (x0..x1).contains(&3)
        });
        hit
    };
    assert!(inside(FillRule::Gl));
    assert!(!inside(FillRule::Vulkan));
}
