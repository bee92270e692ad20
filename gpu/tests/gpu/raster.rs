//! Colour, coverage, depth and blending on known frames: the rules the CPU pipeline reproduces.

use super::*;

#[test]
fn full_screen_quad_is_one_colour_everywhere() {
    on_every_backend(|backend, r| {
        let mesh = quad(-1.0, -1.0, 1.0, 1.0, 0.5);
        let u = uniforms(Mat4::IDENTITY, [0.2, 0.4, 0.6, 1.0]);
        let img = render(backend, r, &frame(64, 48, vec![draw(&mesh, &u, 3)]));
        assert_eq!(img.rgba8.len(), 64 * 48 * 4);
        for px in img.rgba8.chunks_exact(4) {
            assert_eq!(px, [51, 102, 153, 255], "{backend}");
        }
        assert!(
            img.coverage.iter().all(|&c| c == 4),
            "{backend}: coverage is object_id + 1"
        );
        assert!(!img.adapter.is_empty());
    });
}

#[test]
fn odd_width_reads_back_unsheared_and_top_row_first() {
    // 37·4 = 148 bytes a row, padded to 256 by wgpu: a wrong unpadding shears the rows.
    on_every_backend(|backend, r| {
        let (w, h) = (37u32, 19u32);
        let (cols, rows) = (10u32, 5u32);
        // Pixels x < 10 of the top 5 rows; NDC y is up, so the top rows are y near +1.
        let mesh = quad(
            -1.0,
            1.0 - 2.0 * rows as f32 / h as f32,
            -1.0 + 2.0 * cols as f32 / w as f32,
            1.0,
            0.5,
        );
        let u = uniforms(Mat4::IDENTITY, [1.0, 0.0, 0.0, 1.0]);
        let mut f = frame(w, h, vec![draw(&mesh, &u, 0)]);
        f.clear = [0.0, 0.0, 1.0, 1.0];
        let img = render(backend, r, &f);
        for y in 0..h {
            for x in 0..w {
                let inside = x < cols && y < rows;
                let want = if inside { [255, 0, 0, 255] } else { [0, 0, 255, 255] };
                assert_eq!(img.pixel(x, y), want, "{backend}: pixel ({x}, {y})");
                assert_eq!(img.coverage_at(x, y), inside as u32, "{backend}: coverage ({x}, {y})");
            }
        }
    });
}

#[test]
fn triangle_coverage_matches_pixel_centres_and_area() {
    on_every_backend(|backend, r| {
        let (w, h) = (64u32, 64u32);
        let ndc = [[-0.8f32, -0.8], [0.8, -0.7], [0.1, 0.85]]; // counter-clockwise
        let mesh = GpuMesh {
            positions: ndc.iter().map(|p| [p[0], p[1], 0.5]).collect(),
            normals: vec![[0.0, 0.0, 1.0]; 3],
            indices: vec![0, 1, 2],
        };
        let u = uniforms(Mat4::IDENTITY, [0.0, 1.0, 0.0, 1.0]);
        let mut d = draw(&mesh, &u, 7);
        d.cull = GpuCull::Back; // counter-clockwise is front: must survive
        let f = frame(w, h, vec![d]);
        let img = render(backend, r, &f);

        // Window coordinates, y down (row 0 on top), as the image is stored.
        let win: Vec<[f64; 2]> = ndc
            .iter()
            .map(|p| {
                [
                    (p[0] as f64 + 1.0) * w as f64 / 2.0,
                    (1.0 - p[1] as f64) * h as f64 / 2.0,
                ]
            })
            .collect();
        let edge = |a: [f64; 2], b: [f64; 2], p: [f64; 2]| {
            // Signed distance of p from edge a→b, in pixels.
            ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])) / ((b[0] - a[0]).hypot(b[1] - a[1]))
        };
        let area = 0.5
            * ((win[1][0] - win[0][0]) * (win[2][1] - win[0][1]) - (win[2][0] - win[0][0]) * (win[1][1] - win[0][1]))
                .abs();
        let mut count = 0usize;
        for y in 0..h {
            for x in 0..w {
                let c = [x as f64 + 0.5, y as f64 + 0.5];
                let d = [
                    edge(win[0], win[1], c),
                    edge(win[1], win[2], c),
                    edge(win[2], win[0], c),
                ];
                // y-down flips the winding: inside is all distances negative here.
                let inside = d.iter().all(|&e| e < -0.01);
                let outside = d.iter().any(|&e| e > 0.01);
                let got = img.coverage_at(x, y);
                if got == 8 {
                    count += 1;
                    assert_eq!(img.pixel(x, y), [0, 255, 0, 255], "{backend}: ({x}, {y})");
                } else {
                    assert_eq!(got, 0, "{backend}: ({x}, {y})");
                    assert_eq!(img.pixel(x, y), [0, 0, 0, 255], "{backend}: ({x}, {y})");
                }
                if inside {
                    assert_eq!(got, 8, "{backend}: centre ({x}, {y}) is inside");
                }
                if outside {
                    assert_eq!(got, 0, "{backend}: centre ({x}, {y}) is outside");
                }
            }
        }
        let rel = (count as f64 - area).abs() / area;
        eprintln!("{backend}: {count} pixels covered, analytic area {area:.1}");
        assert!(rel < 0.02, "{backend}: {count} pixels vs area {area:.1}");

        // The same frame with coverage from clip_from_object: identical, since it is the MVP.
        let again = r.render_with(&f, CoverageSource::ClipFromObject).expect("render");
        assert_eq!(again.coverage, img.coverage, "{backend}");

        // Culling front faces removes the triangle.
        let mut d = draw(&mesh, &u, 7);
        d.cull = GpuCull::Front;
        let img = render(backend, r, &frame(w, h, vec![d]));
        assert!(img.coverage.iter().all(|&c| c == 0), "{backend}: culled");
    });
}

#[test]
fn nearer_draw_wins_in_either_order() {
    on_every_backend(|backend, r| {
        let near = quad(-1.0, -1.0, 1.0, 1.0, 0.2);
        let far = quad(-0.5, -0.5, 1.0, 1.0, 0.6);
        let red = uniforms(Mat4::IDENTITY, [1.0, 0.0, 0.0, 1.0]);
        let green = uniforms(Mat4::IDENTITY, [0.0, 1.0, 0.0, 1.0]);
        for order in [[0, 1], [1, 0]] {
            let all = [draw(&near, &red, 10), draw(&far, &green, 20)];
            let f = frame(16, 16, order.iter().map(|&i| all[i].clone()).collect());
            let img = render(backend, r, &f);
            assert!(
                img.rgba8.chunks_exact(4).all(|p| p == [255, 0, 0, 255]),
                "{backend} {order:?}"
            );
            assert!(img.coverage.iter().all(|&c| c == 11), "{backend} {order:?}");
        }
        // With the depth test off the later draw wins, as in GL.
        let mut a = draw(&near, &red, 10);
        let mut b = draw(&far, &green, 20);
        a.depth_test = false;
        b.depth_test = false;
        let img = render(backend, r, &frame(16, 16, vec![a, b]));
        assert_eq!(img.pixel(15, 0), [0, 255, 0, 255], "{backend}");
        assert_eq!(img.coverage_at(15, 0), 21, "{backend}");
        assert_eq!(img.pixel(0, 15), [255, 0, 0, 255], "{backend}");
        assert_eq!(img.coverage_at(0, 15), 11, "{backend}");
    });
}

/// The coverage pass reports each pixel's triangle (`primitive_index`) on both backends: the
/// full-screen quad's triangle 0 below its diagonal, 1 above, as prism's `gl_PrimitiveID`.
#[test]
fn coverage_reports_the_triangle_of_each_pixel() {
    on_every_backend(|backend, r| {
        let q = quad(-1.0, -1.0, 1.0, 1.0, 0.5);
        let u = uniforms(Mat4::IDENTITY, [1.0, 1.0, 1.0, 1.0]);
        let (w, h) = (16u32, 12u32);
        let img = render(backend, r, &frame(w, h, vec![draw(&q, &u, 3)]));
        assert_eq!(img.primitives.len(), (w * h) as usize, "{backend}: no triangle ids");
        for (k, &p) in img.primitives.iter().enumerate() {
            // Image rows run top down; the diagonal runs from (-1, -1) to (1, 1) in NDC.
            let (x, y) = ((k as u32 % w) as f32 + 0.5, (h - k as u32 / w) as f32 - 0.5);
            let above = y * w as f32 > x * h as f32;
            assert_eq!(p, u32::from(above), "{backend}: pixel {k} ({x}, {y})");
            assert_eq!(img.coverage[k], 4, "{backend}: pixel {k}");
        }
    });
}

#[test]
fn gl_projection_through_gl_to_wgpu_depth_orders_like_gl() {
    on_every_backend(|backend, r| {
        // A GL perspective camera at the origin looking down -z; the nearer quad wins.
        let p = gl_to_wgpu_depth(Mat4::perspective_rh_gl(1.0, 1.0, 0.5, 10.0));
        let near = quad(-5.0, -5.0, 5.0, 5.0, -2.0);
        let far = quad(-5.0, -5.0, 5.0, 5.0, -4.0);
        let red = uniforms(p, [1.0, 0.0, 0.0, 1.0]);
        let green = uniforms(p, [0.0, 1.0, 0.0, 1.0]);
        let mut a = draw(&far, &green, 1);
        let mut b = draw(&near, &red, 0);
        a.clip_from_object = p;
        b.clip_from_object = p;
        let img = render(backend, r, &frame(8, 8, vec![b, a]));
        assert!(img.rgba8.chunks_exact(4).all(|p| p == [255, 0, 0, 255]), "{backend}");
        assert!(img.coverage.iter().all(|&c| c == 1), "{backend}");
    });
}

#[test]
fn gl_to_wgpu_depth_maps_minus_w_to_zero_and_w_to_w() {
    let p = Mat4::perspective_rh_gl(0.9, 1.3, 0.1, 50.0);
    let q = gl_to_wgpu_depth(p);
    for z in [-0.1f32, -1.0, -7.0, -50.0] {
        let gl = p * glam::Vec4::new(0.3, -0.2, z, 1.0);
        let wg = q * glam::Vec4::new(0.3, -0.2, z, 1.0);
        assert_eq!((wg.x, wg.y, wg.w), (gl.x, gl.y, gl.w));
        assert!((wg.z - (gl.z + gl.w) / 2.0).abs() < 1e-5);
    }
    // Near plane → 0, far plane → w.
    let n = q * glam::Vec4::new(0.0, 0.0, -0.1, 1.0);
    let f = q * glam::Vec4::new(0.0, 0.0, -50.0, 1.0);
    assert!((n.z / n.w).abs() < 1e-5 && (f.z / f.w - 1.0).abs() < 1e-5);
}

#[test]
fn alpha_blending_is_src_alpha_one_minus_src_alpha() {
    on_every_backend(|backend, r| {
        let mesh = quad(-1.0, -1.0, 1.0, 1.0, 0.5);
        let u = uniforms(Mat4::IDENTITY, [1.0, 0.0, 0.0, 0.5]);
        let mut d = draw(&mesh, &u, 0);
        d.blend = Some(GpuBlend::ALPHA);
        let mut f = frame(4, 4, vec![d]);
        f.clear = [0.0, 0.0, 1.0, 1.0];
        let px = render(backend, r, &f).pixel(1, 1);
        // rgb: 0.5·(1,0,0) + 0.5·(0,0,1); alpha: 0.5·0.5 + 0.5·1 = 0.75.
        let want = [128i32, 0, 128, 191];
        for (g, w) in px.iter().zip(want) {
            assert!((*g as i32 - w).abs() <= 1, "{backend}: {px:?} vs {want:?}");
        }
    });
}
