//! A draw as a whole: degenerate input, errors that draw nothing, the counts, the trace, and
//! the conditioning probe (`State::varyings_ulps`).

use crate::common::{H, W, coverage_counts, fb, quad};
use glam::{Mat4, Vec3, Vec4};
use prism::framebuffer::ColorFormat;
use prism::mesh::{Mesh, Vertex};
use prism::state::{CullMode, State};
use prism::trace::DepthOutcome;
use prism::{Draw, DrawError, Pipeline};

/// Zero-area, collinear, NaN, infinite, w = 0, far outside the guard band (1e30), sub-pixel:
/// defined results, counted, no panic, no NaN in the framebuffer.
#[test]
fn degenerate_triangles_are_handled_and_counted() {
    let n = f32::NAN;
    let inf = f32::INFINITY;
    let big = 1e30;
    let p = |x: f32, y: f32, z: f32, w: f32| Vec4::new(x, y, z, w);
    let tris: Vec<[Vec4; 3]> = vec![
        [p(0., 0., 0., 1.), p(0., 0., 0., 1.), p(0., 0., 0., 1.)], // 0 coincident
        [p(-0.5, -0.5, 0., 1.), p(0., 0., 0., 1.), p(0.5, 0.5, 0., 1.)], // 1 collinear
        [p(n, 0., 0., 1.), p(0.5, 0., 0., 1.), p(0., 0.5, 0., 1.)], // 2 NaN
        [p(inf, 0., 0., 1.), p(0.5, 0., 0., 1.), p(0., 0.5, 0., 1.)], // 3 infinite
        [p(0., 0., 0., 0.), p(0.5, 0., 0., 1.), p(0., 0.5, 0., 1.)], // 4 w = 0 vertex
        [p(0., 0., 0., 0.), p(0., 0., 0., 0.), p(0., 0., 0., 0.)], // 5 all w = 0
        [p(-big, -big, 0., 1.), p(big, -big, 0., 1.), p(0., big, 0., 1.)], // 6 huge: covers the screen
        [
            p(0.001, 0.001, 0., 1.),
            p(0.002, 0.001, 0., 1.),
            p(0.001, 0.002, 0., 1.),
        ], // 7 sub-pixel
        [p(-0.5, -0.5, 0., -1.), p(0.5, -0.5, 0., -1.), p(0., 0.5, 0., -1.)], // 8 behind the camera
        [p(big, big, big, big), p(-big, big, 0., big), p(0., -big, 0., big)], // 9 huge w
    ];
    for (i, t) in tris.iter().enumerate() {
        let mut f = fb(ColorFormat::Rgba32Float);
        let r = Pipeline::new()
            .draw(
                &mut f,
                &State::default(),
                &Draw::dynamic(&t[..], &[0, 1, 2], &|&p: &Vec4| (p, p), &|frag, v: &Vec4| {
                    Vec4::new(frag.frag_coord.z, v.x, v.y, 1.0)
                }),
            )
            .unwrap();
        let s = r.stats;
        let dropped = s.triangles_nonfinite
            + s.triangles_outside
            + s.triangles_zero_area
            + s.triangles_culled
            + s.triangles_no_pixels;
        assert!(
            dropped + s.triangles_rasterized + s.triangles_clipped >= 1,
            "case {i}: not accounted for: {s:?}"
        );
        for y in 0..H {
            for x in 0..W {
                assert!(f.color_at(x, y).is_finite(), "case {i}: NaN at {x},{y}");
                assert!(f.depth_at(x, y).is_finite());
            }
        }
        match i {
            0 | 1 => assert_eq!(s.triangles_zero_area, 1, "case {i}"),
            2 | 3 => assert_eq!(s.triangles_nonfinite, 1, "case {i}"),
            5 | 8 => assert_eq!(s.triangles_outside, 1, "case {i}"),
            6 => assert_eq!(s.fragments_written, (W * H) as u64, "case 6 covers the screen"),
            7 => assert!(s.fragments_written <= 1),
            _ => {}
        }
    }
}

#[test]
fn out_of_range_index_is_an_error_and_draws_nothing() {
    let mut f = fb(ColorFormat::Rgba8Unorm);
    let q = quad(0.0, 0.0, 160.0, 120.0, 0.0);
    let err = Pipeline::new()
        .draw(
            &mut f,
            &State::default(),
            &Draw::dynamic(&q.0, &[0, 1, 9], &|&p: &Vec4| (p, ()), &|_, _: &()| Vec4::ONE),
        )
        .unwrap_err();
    assert!(err.to_string().contains("index 9"), "{err}");
    assert_eq!(f.color_at(10, 10), Vec4::ZERO);
}

#[test]
fn a_draw_past_the_triangle_limit_is_an_error_and_draws_nothing() {
    // 2^28 + 1 triangles, all of index 0: zeroed memory the allocator maps lazily (3.2 GB of
    // address space, no page touched), as the limit is checked before any index is read.
    // Without the check the draw would read them all and return `Ok` (every triangle zero-area).
    let n = prism::pipeline::MAX_TRIANGLES + 1;
    let indices = vec![0u32; 3 * n];
    let mut f = fb(ColorFormat::Rgba8Unorm);
    let q = quad(0.0, 0.0, 160.0, 120.0, 0.0);
    let err = Pipeline::new()
        .draw(
            &mut f,
            &State::default(),
            &Draw::dynamic(&q.0, &indices, &|&p: &Vec4| (p, ()), &|_, _: &()| Vec4::ONE),
        )
        .unwrap_err();
    assert_eq!(err, DrawError::TooManyTriangles(n));
    assert!(err.to_string().contains(&n.to_string()), "{err}");
    assert_eq!(f.color_at(10, 10), Vec4::ZERO);
}

#[test]
fn stats_add_up() {
    let mesh = Mesh::uv_sphere(1.0, 16, 32);
    let mvp = Mat4::perspective_rh_gl(1.0, W as f32 / H as f32, 0.1, 10.0)
        * Mat4::from_translation(Vec3::new(0.0, 0.0, -3.0));
    let mut f = fb(ColorFormat::Rgba8Unorm);
    let state = State {
        cull: CullMode::Back,
        ..State::default()
    };
    let r = Pipeline::new()
        .draw(
            &mut f,
            &state,
            &Draw::dynamic(
                &mesh.vertices,
                &mesh.indices,
                &|v: &Vertex| (mvp * v.position.extend(1.0), ()),
                &|_, _: &()| Vec4::ONE,
            ),
        )
        .unwrap();
    let s = r.stats;
    assert_eq!(s.vertices_shaded, mesh.vertices.len() as u64);
    assert_eq!(s.triangles_in, mesh.triangle_count() as u64);
    // From three radii away a third of the sphere's area faces the eye: more than half is culled.
    assert!(
        s.triangles_culled > s.triangles_in / 2 && s.triangles_culled < 4 * s.triangles_in / 5,
        "{s:?}"
    );
    assert_eq!(
        s.triangles_in,
        s.triangles_culled + s.triangles_rasterized + s.triangles_zero_area + s.triangles_no_pixels
    );
    assert_eq!(s.fragments_covered, s.fragments_depth_failed + s.fragments_shaded);
    assert_eq!(s.fragments_shaded, s.fragments_written + s.fragments_discarded);
    // A convex object with back faces culled: no fragment is hidden by another.
    assert_eq!(s.fragments_depth_failed, 0);
    let (counts, _) = coverage_counts(
        W,
        H,
        &mesh
            .vertices
            .iter()
            .map(|v| mvp * v.position.extend(1.0))
            .collect::<Vec<_>>(),
        &mesh.indices,
        state,
    );
    assert_eq!(counts.iter().filter(|&&c| c > 0).count() as u64, s.fragments_written);
}

#[test]
fn trace_records_every_fragment_at_the_pixel() {
    let near = quad(20.0, 20.0, 100.0, 100.0, -0.5);
    let far = quad(10.0, 10.0, 140.0, 110.0, 0.5);
    let mut f = fb(ColorFormat::Rgba8Unorm);
    let p = Pipeline::new();
    let vs = |&p: &Vec4| (p, p.z);
    let fs = |_: &prism::FragmentIn, z: &f32| Vec4::new(*z * 0.5 + 0.5, 0.0, 0.0, 1.0);
    p.draw(&mut f, &State::default(), &Draw::dynamic(&near.0, &near.1, &vs, &fs))
        .unwrap();
    let (_, trace) = p
        .draw_traced(
            &mut f,
            &State::default(),
            &Draw::dynamic(&far.0, &far.1, &vs, &fs),
            (50, 50),
        )
        .unwrap();
    assert_eq!((trace.x, trace.y), (50, 50));
    assert_eq!(
        trace.fragments.len(),
        1,
        "one of the far quad's two triangles covers the pixel"
    );
    let r = &trace.fragments[0];
    assert_eq!(r.depth_test, DepthOutcome::Failed);
    assert!((r.depth - 0.75).abs() < 1e-6 && (r.stored_depth - 0.25).abs() < 1e-6);
    assert!((r.varyings - 0.5).abs() < 1e-6);
    assert!((r.barycentrics.window.iter().sum::<f32>() - 1.0).abs() < 1e-5);
    assert_eq!(r.written, None);
    // Where the far quad is visible, the record shows the shader output and the stored colour.
    let mut f = fb(ColorFormat::Rgba8Unorm);
    p.draw(&mut f, &State::default(), &Draw::dynamic(&near.0, &near.1, &vs, &fs))
        .unwrap();
    let (_, trace) = p
        .draw_traced(
            &mut f,
            &State::default(),
            &Draw::dynamic(&far.0, &far.1, &vs, &fs),
            (120, 105),
        )
        .unwrap();
    let r = &trace.fragments[0];
    assert_eq!(r.depth_test, DepthOutcome::Passed);
    assert_eq!(r.written, Some(f.color_at(120, 105)));
}

/// Found by fuzzing (`fuzz/fuzz_targets/pipeline.rs`): a clipped triangle with one vertex at
/// `w = 1e30`, one far behind the near plane and one index repeated.
#[test]
fn fuzz_clipped_far_and_near_vertices() {
    let p = Vec4::new;
    let vertices = [
        p(-7796.7764, -14391.959, -1601.9775, 1e30),
        p(-2.5625, -1.0, 8705.423, 700.3679),
        p(1.1754944e-38, -17229.418, -89121176.0, 31658.488),
    ];
    let state = State {
        cull: CullMode::Front,
        fill_rule: prism::state::FillRule::Gl,
        ..State::default()
    };
    let mut f = prism::Framebuffer::new(55, 39, ColorFormat::Rgba8Unorm).unwrap();
    let draw = Draw::dynamic(&vertices, &[2, 0, 0], &|&p: &Vec4| (p, ()), &|_, _: &()| Vec4::ONE);
    Pipeline::new().draw(&mut f, &state, &draw).unwrap();
}

/// Found by fuzzing: a viewport origin of `i32::MIN` (its absolute value overflowed) is refused.
#[test]
fn fuzz_viewport_at_i32_min_is_refused() {
    let state = State {
        viewport: Some(prism::state::Viewport {
            x: i32::MIN,
            y: 0,
            width: 16,
            height: 16,
        }),
        ..State::default()
    };
    let mut f = prism::Framebuffer::new(16, 16, ColorFormat::Rgba8Unorm).unwrap();
    let tri = [
        Vec4::new(-1.0, -1.0, 0.0, 1.0),
        Vec4::new(1.0, -1.0, 0.0, 1.0),
        Vec4::new(0.0, 1.0, 0.0, 1.0),
    ];
    let draw = Draw::dynamic(&tri, &[0, 1, 2], &|&p: &Vec4| (p, ()), &|_, _: &()| Vec4::ONE);
    let e = Pipeline::new().draw(&mut f, &state, &draw).unwrap_err();
    assert!(e.to_string().contains("viewport origin"), "{e}");
}

/// Found by fuzzing: a triangle whose every `w` is near `f32::MAX` (after clipping) had `1/w`
/// underflow to 0 in its planes, and its varyings became 0/0. They stay finite and in range.
#[test]
fn fuzz_huge_w_keeps_varyings_finite() {
    let p = Vec4::new;
    let big = f32::MAX;
    let vertices = [p(-big, -big, 0.0, big), p(big, -big, 0.0, big), p(-big, big, 0.0, big)];
    let colours = [p(1.0, 0.0, 0.0, 1.0), p(0.0, 1.0, 0.0, 1.0), p(0.0, 0.0, 1.0, 1.0)];
    let mut f = prism::Framebuffer::new(16, 16, ColorFormat::Rgba32Float).unwrap();
    let vertex = |&i: &usize| (vertices[i], colours[i]);
    let draw = Draw::dynamic(&[0usize, 1, 2], &[0, 1, 2], &vertex, &|frag, c: &Vec4| {
        assert!(frag.frag_coord.is_finite() && frag.frag_coord.w > 0.0, "{frag:?}");
        *c
    });
    let r = Pipeline::new().draw(&mut f, &State::default(), &draw).unwrap();
    assert_eq!(r.stats.fragments_shaded, 120, "{:?}", r.stats);
    for (x, y) in [(0, 0), (7, 7), (0, 14), (14, 0)] {
        let c = f.color_at(x, y);
        assert!(
            c.is_finite() && (c.x + c.y + c.z - 1.0).abs() < 1e-5,
            "{c} at ({x}, {y})"
        );
    }
}

/// Found by fuzzing: after clipping, one triangle's `w` ran from 3 to 1e30, so `1/w` at the far
/// end was below the planes' rounding and evaluated to 0: infinite varyings. They stay finite,
/// and near the vertices' values (this sliver's f32 planes still round by a few per cent there).
#[test]
fn fuzz_extreme_w_ratio_keeps_varyings_in_range() {
    let p = Vec4::new;
    let vertices = [
        (
            p(-3.4028235e38, -6598365000.0, -1.0435324e19, 1e30),
            p(-1.28125, -1.3125, -0.234375, 0.859375),
        ),
        (
            p(1e30, 4.0385287e-38, 20344.86, 3.6875),
            p(0.90625, -0.96875, 0.734375, 1.765625),
        ),
        (
            p(1.0000001, -14934.434, 26786.057, -0.114046566),
            p(-1.109375, -0.15625, 1.578125, 1.390625),
        ),
    ];
    let state = State {
        cull: CullMode::Front,
        ..State::default()
    };
    let mut f = prism::Framebuffer::new(64, 25, ColorFormat::Rgba32Float).unwrap();
    let draw = Draw::dynamic(&vertices, &[0, 1, 2], &|v: &(Vec4, Vec4)| *v, &|frag, c: &Vec4| {
        assert!(frag.frag_coord.is_finite() && frag.frag_coord.w > 0.0, "{frag:?}");
        assert!(c.abs().max_element() <= 2.0 * 1.766, "{c} at {frag:?}");
        *c
    });
    let r = Pipeline::new().draw(&mut f, &state, &draw).unwrap();
    assert!(r.stats.fragments_shaded > 0, "{:?}", r.stats);
}

/// Found by fuzzing: a sliver from a vertex at `w = f32::MAX` to near ones, whose λ at its
/// bounding box's corner are huge: `1/w` evaluated to 0 at the far vertex (infinite varyings).
/// Such triangles are interpolated affinely; every fragment stays finite.
#[test]
fn fuzz_ill_conditioned_sliver_keeps_varyings_finite() {
    let p = Vec4::new;
    let inf = f32::INFINITY;
    let positions = [
        p(1.0000001, -29051.87, 6.5625, -341651900.0),
        p(160.70415, 7.0625, 7505.474, -7.625),
        p(-6.125, -inf, 0.5, 10734.874),
        p(-6.441573e-35, 0.0, 0.0, 0.0),
        p(1835.4359, 62134964000.0, 31400.78, -3.4028235e38),
        p(6.75, 1e-40, 14605.063, 3.4028235e38),
        p(4.5784886e-19, -2.8943748e22, 21593.05, -0.5),
        p(-21492.121, -6.6492934e37, 1.5307188e-37, -2.75),
        p(-2.7206598e31, 7.0625, -1.5625, 1.335049e-8),
        p(-0.0, -6.625, 2.0, 26916.418),
        p(-1.0803801e16, 1.0000001, 0.5, -3.4028235e38),
        p(-3.4028235e38, -6598365000.0, 2.125, 3.5),
        p(1.6875, -0.0058082067, 1e-40, -7.875),
        p(32639.498, 19792.326, inf, 2.8235355e-24),
        p(-5.6875, 1.1920929e-7, -7.875, 6.625),
    ];
    let indices = [
        3, 0, 13, 12, 8, 6, 2, 5, 10, 8, 9, 10, 6, 6, 1, 1, 5, 12, 9, 9, 2, 5, 10, 6, 9, 3, 14, 2, 5, 13, 14, 2, 14, 7,
        0, 6, 7, 10, 8, 8, 10, 14, 9, 2, 13,
    ];
    let state = State {
        fill_rule: prism::state::FillRule::Gl,
        depth: prism::state::DepthState {
            test: true,
            func: prism::state::CompareFunc::Equal,
            write: false,
        },
        early_z: false,
        ..State::default()
    };
    let mut f = prism::Framebuffer::new(41, 25, ColorFormat::Rgba32Float).unwrap();
    f.clear_depth(0.5);
    let vertex = |&i: &usize| (positions[i], Vec4::splat(i as f32 / 8.0 - 1.0));
    let draw = Draw::dynamic(
        &[0usize, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14],
        &indices,
        &vertex,
        &|frag, c: &Vec4| {
            assert!(frag.frag_coord.is_finite() && frag.frag_coord.w > 0.0, "{frag:?}");
            assert!(c.is_finite() && c.abs().max_element() <= 2.0, "{c} at {frag:?}");
            *c
        },
    );
    Pipeline::new().draw(&mut f, &state, &draw).unwrap();
}

/// `State::varyings_ulps` moves every varyings component of every vertex that many ulps after
/// the vertex stage, on both per-pixel paths: a constant varying (which
/// interpolates exactly at `w = 1`) reaches every fragment moved, and 0 leaves it as it is.
#[test]
fn varyings_ulps_move_every_vertex_output() {
    use prism::ShadingPath;
    use prism::vertex::ulps_away;
    let constant = Vec4::new(1.0, -2.0, 0.0, f32::from_bits(3));
    let geo = quad(4.0, 4.0, f64::from(W) - 4.0, f64::from(H) - 4.0, 0.0);
    for ulps in [0, 1, -1, 3, -40] {
        for path in [ShadingPath::Reference, ShadingPath::Fast] {
            let mut f = fb(ColorFormat::Rgba32Float);
            let state = State {
                varyings_ulps: ulps,
                ..State::default()
            };
            Pipeline::new()
                .with_path(path)
                .draw(
                    &mut f,
                    &state,
                    &Draw::dynamic(&geo.0, &geo.1, &|&p: &Vec4| (p, constant), &|_, &c: &Vec4| c),
                )
                .unwrap();
            let expected = constant.to_array().map(|c| ulps_away(c, ulps).to_bits());
            let mut covered = 0;
            for y in 0..H {
                for x in 0..W {
                    let c = f.color_at(x, y);
                    if c.x == 0.0 {
                        continue; // not covered: the clear colour
                    }
                    covered += 1;
                    assert_eq!(
                        c.to_array().map(f32::to_bits),
                        expected,
                        "({x}, {y}) by {ulps} on {path:?}"
                    );
                }
            }
            assert!(covered > (W * H / 4) as usize, "{covered} pixels by {ulps}");
        }
    }
}

/// `draw_from_vertices` runs the later stages on the vertex outputs it is given: given the
/// draw's own (`shade_vertices`), the image is the draw's bit for bit; given them moved, the
/// image moves with them; given the wrong number, nothing is drawn and the error says so.
#[test]
fn a_draw_from_given_vertices_is_the_draw_of_them() {
    use prism::vertex::{ShadedVertex, shade_vertices};
    let geo = quad(4.0, 4.0, f64::from(W) - 4.0, f64::from(H) - 4.0, 0.0);
    let shader = |&p: &Vec4| (p, p * 0.5 + Vec4::splat(0.5));
    let draw = Draw::dynamic(&geo.0, &geo.1, &shader, &|_, &c: &Vec4| c);
    let state = State::default();
    let pipeline = Pipeline::new();
    let mut own = fb(ColorFormat::Rgba32Float);
    pipeline.draw(&mut own, &state, &draw).unwrap();
    let shaded = shade_vertices(&geo.0, &shader);
    let mut given = fb(ColorFormat::Rgba32Float);
    pipeline.draw_from_vertices(&mut given, &state, &draw, &shaded).unwrap();
    let bits = |f: &prism::Framebuffer| {
        (0..H)
            .flat_map(|y| (0..W).map(move |x| (x, y)))
            .map(|(x, y)| f.color_at(x, y).to_array().map(f32::to_bits))
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&own), bits(&given));
    let moved: Vec<_> = shaded
        .iter()
        .map(|v| ShadedVertex {
            clip: v.clip,
            varyings: Vec4::ONE,
        })
        .collect();
    let mut other = fb(ColorFormat::Rgba32Float);
    pipeline.draw_from_vertices(&mut other, &state, &draw, &moved).unwrap();
    assert_ne!(bits(&own), bits(&other));
    assert!(bits(&other).iter().any(|c| *c == [1.0f32.to_bits(); 4]));
    let mut none = fb(ColorFormat::Rgba32Float);
    let e = pipeline
        .draw_from_vertices(&mut none, &state, &draw, &shaded[1..])
        .unwrap_err();
    assert!(e.to_string().contains("vertex outputs given"), "{e}");
}
