//! The per-fragment stages and the draw as a whole: interpolation, depth, culling, blending,
//! early-z, determinism across thread counts, and degenerate input.

use crate::common::{H, Rng, W, fb, ndc, quad};
use glam::{DVec3, DVec4, Mat4, Vec3, Vec4};
use prism::framebuffer::{ColorFormat, Framebuffer};
use prism::mesh::{Mesh, Vertex};
use prism::state::{BlendState, CompareFunc, CullMode, DepthState, FrontFace, State};
use prism::{Draw, Pipeline, WithDepth};

fn solid(fb: &mut Framebuffer, state: &State, geo: &(Vec<Vec4>, Vec<u32>), color: Vec4) -> prism::DrawReport {
    Pipeline::new()
        .draw(
            fb,
            state,
            &Draw::dynamic(&geo.0, &geo.1, &|&p: &Vec4| (p, ()), &|_, _: &()| color),
        )
        .unwrap()
}

/// A perspective view of a tilted plane; the varying is the object-space position, which is
/// affine in object space. At every covered pixel it must equal the f64 ray–plane intersection.
#[test]
fn varyings_are_perspective_correct() {
    let proj = Mat4::perspective_rh_gl(70f32.to_radians(), W as f32 / H as f32, 0.5, 50.0);
    let view = Mat4::look_at_rh(Vec3::new(0.0, 1.5, 3.0), Vec3::new(0.0, 0.0, -4.0), Vec3::Y);
    let mvp = proj * view;
    let plane = Mesh::plane(6.0, 3);
    let mut f = fb(ColorFormat::Rgba32Float);
    let state = State::default();
    let report = Pipeline::new()
        .draw(
            &mut f,
            &state,
            &Draw::dynamic(
                &plane.vertices,
                &plane.indices,
                &|v: &Vertex| (mvp * v.position.extend(1.0), v.position),
                &|_, &p: &Vec3| p.extend(1.0),
            ),
        )
        .unwrap();
    assert!(report.stats.fragments_written > 5000);
    let inv = (proj * view).as_dmat4().inverse();
    let (mut worst, mut n) = (0.0f64, 0);
    for y in 0..H {
        for x in 0..W {
            let c = f.color_at(x, y);
            if c.w == 0.0 {
                continue;
            }
            // Unproject the pixel centre: a ray from the near to the far plane, hit with y = 0.
            let (xd, yd) = (
                (x as f64 + 0.5) / W as f64 * 2.0 - 1.0,
                (y as f64 + 0.5) / H as f64 * 2.0 - 1.0,
            );
            let a = inv * DVec4::new(xd, yd, -1.0, 1.0);
            let b = inv * DVec4::new(xd, yd, 1.0, 1.0);
            let (a, b) = (a.truncate() / a.w, b.truncate() / b.w);
            let t = a.y / (a.y - b.y);
            let hit: DVec3 = a + (b - a) * t;
            let err = (c.truncate().as_dvec3() - hit).length() / hit.length().max(1.0);
            worst = worst.max(err);
            n += 1;
        }
    }
    println!("perspective interpolation: {n} pixels, worst relative error {worst:.2e}");
    assert!(n > 5000);
    assert!(worst < 2e-4, "worst relative error {worst}");
}

/// Window depth is linear in window space (no perspective correction): gl_FragCoord.z on a
/// tilted plane equals the plane's depth at the pixel centre.
#[test]
fn window_depth_is_linear_in_screen_space() {
    // Depth varies linearly with window x from 0.2 to 0.8 across the quad; w differs per vertex.
    let (x0, x1) = (10.0, 150.0);
    let z = |x: f64| 0.2 + 0.6 * (x - x0) / (x1 - x0);
    let mut v = Vec::new();
    for (x, y, w) in [(x0, 10.0, 1.0), (x1, 10.0, 3.0), (x1, 110.0, 2.0), (x0, 110.0, 0.5)] {
        let (xn, yn) = ndc(x, y, W, H);
        let zn = 2.0 * z(x) - 1.0;
        v.push(Vec4::new(xn * w, yn * w, zn as f32 * w, w));
    }
    let mut f = fb(ColorFormat::Rgba32Float);
    Pipeline::new()
        .draw(
            &mut f,
            &State::default(),
            &Draw::dynamic(&v, &[0, 1, 2, 0, 2, 3], &|&p: &Vec4| (p, ()), &|frag, _: &()| {
                Vec4::new(frag.frag_coord.z, 0.0, 0.0, 1.0)
            }),
        )
        .unwrap();
    for x in 11..149 {
        let got = f.color_at(x, 60).x as f64;
        assert!(
            (got - z(x as f64 + 0.5)).abs() < 1e-5,
            "x {x}: {got} vs {}",
            z(x as f64 + 0.5)
        );
        assert_eq!(f.depth_at(x, 60), f.color_at(x, 60).x);
    }
}

#[test]
fn nearer_fragments_win_in_either_order_and_ties_go_to_the_first() {
    let near = quad(20.0, 20.0, 100.0, 100.0, -0.5);
    let far = quad(60.0, 60.0, 140.0, 110.0, 0.5);
    let (red, blue) = (Vec4::new(1.0, 0.0, 0.0, 1.0), Vec4::new(0.0, 0.0, 1.0, 1.0));
    for near_first in [true, false] {
        let mut f = fb(ColorFormat::Rgba8Unorm);
        let s = State::default();
        if near_first {
            solid(&mut f, &s, &near, red);
            let r = solid(&mut f, &s, &far, blue);
            assert!(r.stats.fragments_depth_failed > 0);
        } else {
            solid(&mut f, &s, &far, blue);
            solid(&mut f, &s, &near, red);
        }
        assert_eq!(f.color_at(80, 80), red, "overlap, near_first {near_first}");
        assert_eq!(f.color_at(120, 105), blue);
        assert_eq!(f.color_at(30, 30), red);
    }
    // Equal depths: LESS keeps the first, LEQUAL takes the second.
    for (func, expect) in [(CompareFunc::Less, red), (CompareFunc::LessEqual, blue)] {
        let mut f = fb(ColorFormat::Rgba8Unorm);
        let s = State {
            depth: DepthState {
                test: true,
                func,
                write: true,
            },
            ..State::default()
        };
        solid(&mut f, &s, &near, red);
        solid(&mut f, &s, &near, blue);
        assert_eq!(f.color_at(50, 50), expect, "{func:?}");
    }
}

#[test]
fn depth_test_off_neither_reads_nor_writes_depth() {
    let mut f = fb(ColorFormat::Rgba8Unorm);
    f.clear_depth(0.25);
    let q = quad(0.0, 0.0, 160.0, 120.0, 0.0);
    let r = solid(
        &mut f,
        &State {
            depth: DepthState::DISABLED,
            ..State::default()
        },
        &q,
        Vec4::ONE,
    );
    assert_eq!(r.stats.fragments_written, (W * H) as u64);
    assert_eq!(f.depth_at(5, 5), 0.25);
}

#[test]
fn culling_follows_winding_and_front_face() {
    let (ccw, idx) = quad(10.0, 10.0, 50.0, 50.0, 0.0);
    let cw_idx = vec![0, 2, 1, 0, 3, 2];
    let cases = [
        (CullMode::None, FrontFace::Ccw, true, true),
        (CullMode::Back, FrontFace::Ccw, true, false),
        (CullMode::Front, FrontFace::Ccw, false, true),
        (CullMode::Back, FrontFace::Cw, false, true),
        (CullMode::Front, FrontFace::Cw, true, false),
    ];
    for (cull, front_face, ccw_drawn, cw_drawn) in cases {
        let state = State {
            cull,
            front_face,
            ..State::default()
        };
        for (indices, expect) in [(&idx, ccw_drawn), (&cw_idx, cw_drawn)] {
            let mut f = fb(ColorFormat::Rgba8Unorm);
            let r = Pipeline::new()
                .draw(
                    &mut f,
                    &state,
                    &Draw::dynamic(&ccw, indices, &|&p: &Vec4| (p, ()), &|frag, _: &()| {
                        if frag.front_facing {
                            Vec4::ONE
                        } else {
                            Vec4::new(0.0, 1.0, 0.0, 1.0)
                        }
                    }),
                )
                .unwrap();
            assert_eq!(r.stats.fragments_written > 0, expect, "{cull:?} {front_face:?}");
            if expect {
                let facing_front = (indices == &idx) == (front_face == FrontFace::Ccw);
                assert_eq!(
                    f.color_at(30, 30) == Vec4::ONE,
                    facing_front,
                    "gl_FrontFacing {cull:?} {front_face:?}"
                );
                assert_eq!(r.stats.triangles_culled, 0);
            } else {
                assert_eq!(r.stats.triangles_culled, 2);
            }
        }
    }
}

#[test]
fn alpha_blending_matches_gl_on_an_rgba8_buffer() {
    let mut f = fb(ColorFormat::Rgba8Unorm);
    f.clear_color(Vec4::new(0.0, 0.0, 1.0, 1.0));
    let state = State {
        blend: Some(BlendState::ALPHA),
        depth: DepthState::DISABLED,
        ..State::default()
    };
    let q = quad(0.0, 0.0, 80.0, 120.0, 0.0);
    solid(&mut f, &state, &q, Vec4::new(1.0, 0.5, 0.0, 0.4));
    solid(&mut f, &state, &q, Vec4::new(0.0, 1.0, 0.0, 0.5));
    // By hand, with the 8-bit store after each draw: first draw r = 0.4 → 102, g = 0.2 → 51,
    // b = 0.6 → 153, a = 0.4·0.4 + 0.6 = 0.76 → 194.
    let img = f.to_rgba8();
    let px = |x: u32, y: u32| {
        let i = (((H - 1 - y) * W + x) * 4) as usize;
        [img[i], img[i + 1], img[i + 2], img[i + 3]]
    };
    let first = [102.0f32, 51.0, 153.0, 194.0].map(|v| v / 255.0);
    // Ties (b = 76.5 here) round to even, as D3D and Vulkan specify the conversion.
    let second = [
        first[0] * 0.5,
        0.5 + first[1] * 0.5,
        first[2] * 0.5,
        0.25 + first[3] * 0.5,
    ]
    .map(|v| (v * 255.0).round_ties_even() as u8);
    assert_eq!(px(40, 60), second);
    assert_eq!(px(120, 60), [0, 0, 255, 255]);
}

/// A scene with many overlapping triangles, a shader that discards some fragments, drawn with
/// early-z on and off: identical images.
#[test]
fn early_depth_test_never_changes_the_image() {
    let mesh = Mesh::icosphere(1.0, 3);
    let mvp = Mat4::perspective_rh_gl(1.0, W as f32 / H as f32, 0.1, 10.0)
        * Mat4::from_translation(Vec3::new(0.0, 0.0, -3.0));
    let render = |early_z: bool, discard: bool| {
        let mut f = fb(ColorFormat::Rgba8Unorm);
        let state = State {
            early_z,
            ..State::default()
        };
        let r = Pipeline::new()
            .draw(
                &mut f,
                &state,
                &Draw::dynamic(
                    &mesh.vertices,
                    &mesh.indices,
                    &|v: &Vertex| (mvp * v.position.extend(1.0), v.normal),
                    &|_, n: &Vec3| {
                        let c = (n.normalize_or_zero() * 0.5 + 0.5).extend(1.0);
                        if discard && (n.x * 8.0).sin() > 0.5 {
                            None
                        } else {
                            Some(c)
                        }
                    },
                ),
            )
            .unwrap();
        (f.to_rgba8(), r.stats)
    };
    for discard in [false, true] {
        let (a, sa) = render(true, discard);
        let (b, sb) = render(false, discard);
        assert!(a == b, "early-z changed the image (discard {discard})");
        // Early-z skips shading for hidden fragments; the late path shades them all.
        assert!(sa.fragments_shaded < sb.fragments_shaded);
        assert_eq!(sa.fragments_written, sb.fragments_written);
    }
}

#[test]
fn shader_written_depth_is_tested_late() {
    // Two overlapping quads at the same interpolated depth; the second writes a smaller depth.
    let q = quad(10.0, 10.0, 100.0, 100.0, 0.0);
    let mut f = fb(ColorFormat::Rgba8Unorm);
    solid(&mut f, &State::default(), &q, Vec4::new(1.0, 0.0, 0.0, 1.0));
    Pipeline::new()
        .draw(
            &mut f,
            &State::default(),
            &Draw::dynamic(&q.0, &q.1, &|&p: &Vec4| (p, ()), &|_, _: &()| WithDepth {
                color: Vec4::ONE,
                depth: 0.1,
            }),
        )
        .unwrap();
    assert_eq!(f.color_at(50, 50), Vec4::ONE);
    assert!((f.depth_at(50, 50) - 0.1).abs() < 1e-7);
}

/// Random overlapping triangles with depth and blending: byte-identical for 1, 2 and 8 threads,
/// and identical to drawing the triangles one draw call at a time.
#[test]
fn output_is_identical_for_any_thread_count_and_equals_sequential_draws() {
    let mut rng = Rng(99);
    let mut clip = Vec::new();
    for _ in 0..3000 {
        let (cx, cy) = (rng.range(-1.2, 1.2), rng.range(-1.2, 1.2));
        let z = rng.range(-0.9, 0.9);
        let w = rng.range(0.5, 2.0);
        for _ in 0..3 {
            let p = DVec4::new(
                cx + rng.range(-0.3, 0.3),
                cy + rng.range(-0.3, 0.3),
                z + rng.range(-0.1, 0.1),
                1.0,
            ) * w;
            clip.push((
                p.as_vec4(),
                Vec4::new(rng.f64() as f32, rng.f64() as f32, rng.f64() as f32, 0.6),
            ));
        }
    }
    let indices: Vec<u32> = (0..clip.len() as u32).collect();
    let state = State {
        blend: Some(BlendState::ALPHA),
        ..State::default()
    };
    let draw = |threads: usize, one_by_one: bool| {
        let pipeline = Pipeline::with_threads(threads).unwrap();
        let mut f = fb(ColorFormat::Rgba8Unorm).with_coverage();
        let chunks: Vec<&[u32]> = if one_by_one {
            indices.chunks(3).collect()
        } else {
            vec![&indices]
        };
        for c in chunks {
            pipeline
                .draw(
                    &mut f,
                    &state,
                    &Draw::dynamic(&clip, c, &|&(p, c): &(Vec4, Vec4)| (p, c), &|_, c: &Vec4| *c),
                )
                .unwrap();
        }
        (f.to_rgba8(), f.coverage_top_down())
    };
    let one = draw(1, false);
    assert!(one.0.iter().any(|&b| b != 0));
    assert!(draw(2, false) == one);
    assert!(draw(8, false) == one);
    assert!(draw(2, true) == one, "one draw per triangle differs from one draw");
}

/// A pipeline keeps its buffers between draws (per varyings type): draws of different varyings
/// types and sizes, interleaved on one pipeline, give what fresh pipelines give.
#[test]
fn kept_buffers_do_not_leak_between_draws() {
    let mesh = Mesh::uv_sphere_with_triangles(0.8, 3000);
    let small = Mesh::uv_sphere_with_triangles(0.5, 200);
    let mvp = Mat4::perspective_rh_gl(1.0, W as f32 / H as f32, 0.1, 10.0)
        * Mat4::look_at_rh(Vec3::new(0.3, 0.2, 2.5), Vec3::ZERO, Vec3::Y);
    let state = State {
        cull: CullMode::Back,
        ..State::default()
    };
    let run = |p: &Pipeline, f: &mut Framebuffer, m: &Mesh, kind: u32| {
        match kind {
            0 => p.draw(
                f,
                &state,
                &Draw::dynamic(
                    &m.vertices,
                    &m.indices,
                    &|v: &Vertex| (mvp * v.position.extend(1.0), v.normal),
                    &|_, n: &Vec3| (*n * 0.5 + 0.5).extend(1.0),
                ),
            ),
            _ => p.draw(
                f,
                &state,
                &Draw::dynamic(
                    &m.vertices,
                    &m.indices,
                    &|v: &Vertex| (mvp * v.position.extend(1.0), v.position.x),
                    &|_, x: &f32| Vec4::new(*x, 0.5, 0.0, 1.0),
                ),
            ),
        }
        .unwrap()
    };
    let plan = [(&mesh, 0), (&small, 1), (&small, 0), (&mesh, 1), (&mesh, 0)];
    let kept = Pipeline::with_threads(2).unwrap();
    for (m, kind) in plan {
        let (mut a, mut b) = (fb(ColorFormat::Rgba8Unorm), fb(ColorFormat::Rgba8Unorm));
        let ra = run(&kept, &mut a, m, kind);
        let rb = run(&Pipeline::with_threads(2).unwrap(), &mut b, m, kind);
        assert_eq!(ra.stats, rb.stats);
        assert!(a.to_rgba8() == b.to_rgba8());
    }
}

/// `gl_PrimitiveID` is the triangle's index in the draw: the fragment stage sees it, and the
/// coverage buffer keeps it beside the draw's id, on every path; the pieces of a triangle cut
/// by the near plane keep their triangle's id.
#[test]
fn primitive_ids_reach_the_fragment_stage_and_the_coverage_buffer() {
    // A full-screen quad (triangles 0 and 1, split along the diagonal from (0, 0) to (W, H)),
    // then triangle 2 crossing the near plane (one vertex in front of it), clipped in pieces.
    let (mut vertices, mut indices) = quad(0.0, 0.0, W as f64, H as f64, 0.5);
    let n = vertices.len() as u32;
    vertices.extend([
        Vec4::new(-0.5, -0.5, 0.0, 1.0),
        Vec4::new(0.5, -0.5, 0.0, 1.0),
        Vec4::new(0.0, 0.5, -2.0, 1.0),
    ]);
    indices.extend([n, n + 1, n + 2]);
    let state = State {
        object_id: 6,
        cull: CullMode::None,
        depth: DepthState {
            test: false,
            ..DepthState::default()
        },
        ..State::default()
    };
    for path in [prism::ShadingPath::Reference, prism::ShadingPath::Fast] {
        let mut f = fb(ColorFormat::Rgba8Unorm).with_coverage();
        let id_colour = |input: &prism::FragmentIn, _: &()| Vec4::new(input.primitive_id as f32 / 255.0, 0.0, 0.0, 1.0);
        Pipeline::new()
            .with_path(path)
            .draw(
                &mut f,
                &state,
                &Draw::dynamic(&vertices, &indices, &|&p: &Vec4| (p, ()), &id_colour),
            )
            .unwrap();
        let primitives = f.primitives_top_down().unwrap();
        let objects = f.coverage_top_down().unwrap();
        let rgba = f.to_rgba8();
        let mut seen = [0usize; 3];
        for (k, (&p, &o)) in primitives.iter().zip(&objects).enumerate() {
            assert_eq!(o, 7, "{path:?}: pixel {k} covered by object {o}");
            assert_eq!(
                u32::from(rgba[4 * k]),
                p,
                "{path:?}: the shader saw another id at pixel {k}"
            );
            seen[p as usize] += 1;
            // Image row r (top first) is window row H-1-r; below the diagonal is triangle 0.
            let (x, y) = ((k as u32 % W) as f64 + 0.5, (H - 1 - k as u32 / W) as f64 + 0.5);
            if p != 2 {
                assert_eq!(p, u32::from(y * W as f64 > x * H as f64), "{path:?}: pixel ({x}, {y})");
            }
        }
        assert!(seen.iter().all(|&c| c > 100), "{path:?}: {seen:?}");
    }
}
