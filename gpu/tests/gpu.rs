//! The wgpu backend (`prism_gpu`) on known frames, on Vulkan (lavapipe) and GL (llvmpipe).
//!
//! These tests **fail** when no adapter is found: install the drivers with
//! `scripts/install-gpu-deps.sh`. `PRISM_SKIP_GPU=1` skips them with a loud message, for a
//! developer machine that cannot install drivers; CI never sets it.

use glam::{Mat4, Vec3};
use prism_gpu::{
    Backend, CoverageSource, GpuBlend, GpuCubeMap, GpuCull, GpuDraw, GpuError, GpuFrame, GpuImage, GpuMesh,
    GpuRenderer, gl_to_wgpu_depth,
};
use std::sync::OnceLock;

/// A shader that follows the binding contract: constant colour, or the cube map along the normal.
const WGSL: &str = r#"
struct Uniforms {
    mvp: mat4x4<f32>,
    color: vec4<f32>,
}
@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var env: texture_cube<f32>;
@group(0) @binding(2) var env_sampler: sampler;

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> VsOut {
    var out: VsOut;
    out.clip = u.mvp * vec4<f32>(position, 1.0);
    out.normal = normal;
    return out;
}

@fragment
fn fs_color() -> @location(0) vec4<f32> {
    return u.color;
}

@fragment
fn fs_env(v: VsOut) -> @location(0) vec4<f32> {
    return textureSample(env, env_sampler, v.normal);
}
"#;

const BACKENDS: [Backend; 2] = [Backend::Vulkan, Backend::Gl];

fn skip() -> bool {
    if std::env::var("PRISM_SKIP_GPU").is_ok_and(|v| v == "1") {
        eprintln!("\n!!!!!!!! PRISM_SKIP_GPU=1: the GPU tests are SKIPPED, nothing was checked !!!!!!!!\n");
        return true;
    }
    false
}

/// One renderer per backend, shared by the tests; panics (fails the test) with the
/// backend's install hint when there is no adapter.
fn renderer(backend: Backend) -> &'static GpuRenderer {
    static VK: OnceLock<Result<GpuRenderer, GpuError>> = OnceLock::new();
    static GL: OnceLock<Result<GpuRenderer, GpuError>> = OnceLock::new();
    let cell = match backend {
        Backend::Vulkan => &VK,
        Backend::Gl => &GL,
    };
    match cell.get_or_init(|| GpuRenderer::new(backend)) {
        Ok(r) => r,
        Err(e) => panic!("{backend}: {e}"),
    }
}

/// Runs `check` on every backend (unless skipped).
fn on_every_backend(check: impl Fn(Backend, &GpuRenderer)) {
    if skip() {
        return;
    }
    for backend in BACKENDS {
        let r = renderer(backend);
        eprintln!("{backend}: {}", r.adapter_info());
        check(backend, r);
    }
}

/// `Uniforms { mvp, color }` as the shader crate would pack it.
fn uniforms(mvp: Mat4, color: [f32; 4]) -> Vec<f32> {
    let mut u = mvp.to_cols_array().to_vec();
    u.extend(color);
    u
}

/// A quad from `(x0, y0)` to `(x1, y1)` in NDC at depth `z`, counter-clockwise.
fn quad(x0: f32, y0: f32, x1: f32, y1: f32, z: f32) -> GpuMesh {
    GpuMesh {
        positions: vec![[x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z]],
        normals: vec![],
        indices: vec![0, 1, 2, 0, 2, 3],
    }
}

fn draw<'a>(mesh: &'a GpuMesh, u: &'a [f32], object_id: u32) -> GpuDraw<'a> {
    GpuDraw {
        mesh,
        wgsl: WGSL,
        vs_entry: "vs_main",
        fs_entry: "fs_color",
        uniforms: u,
        clip_from_object: Mat4::IDENTITY,
        cull: GpuCull::None,
        depth_test: true,
        depth_write: true,
        blend: None,
        object_id,
    }
}

fn frame<'a>(width: u32, height: u32, draws: Vec<GpuDraw<'a>>) -> GpuFrame<'a> {
    GpuFrame {
        width,
        height,
        clear: [0.0, 0.0, 0.0, 1.0],
        environment: None,
        draws,
    }
}

fn render(backend: Backend, r: &GpuRenderer, f: &GpuFrame) -> GpuImage {
    match r.render(f) {
        Ok(img) => img,
        Err(e) => panic!("{backend}: {e}"),
    }
}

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

/// Face `f`'s texel (col `i`, row `j`) of a 2×2 face encodes all three.
fn texel_colour(f: usize, i: usize, j: usize) -> [u8; 4] {
    [(f * 40 + 10) as u8, ((j * 2 + i) * 60 + 10) as u8, 200, 255]
}

/// The direction that GL's cube-map table (GL 4.6 §8.13) sends to face `f` at `(sc, tc)`.
fn direction(f: usize, sc: f32, tc: f32) -> Vec3 {
    match f {
        0 => Vec3::new(1.0, -tc, -sc),  // +X: sc = -rz, tc = -ry
        1 => Vec3::new(-1.0, -tc, sc),  // -X: sc = +rz, tc = -ry
        2 => Vec3::new(sc, 1.0, tc),    // +Y: sc = +rx, tc = +rz
        3 => Vec3::new(sc, -1.0, -tc),  // -Y: sc = +rx, tc = -rz
        4 => Vec3::new(sc, -tc, 1.0),   // +Z: sc = +rx, tc = -ry
        _ => Vec3::new(-sc, -tc, -1.0), // -Z: sc = -rx, tc = -ry
    }
}

#[test]
fn cube_map_faces_land_in_gl_order_and_orientation() {
    on_every_backend(|backend, r| {
        // Six 2×2 faces, each texel distinct; nearest filtering at texel centres.
        let faces: Vec<Vec<u8>> = (0..6)
            .map(|f| {
                (0..2)
                    .flat_map(|j| (0..2).flat_map(move |i| texel_colour(f, i, j)))
                    .collect()
            })
            .collect();
        // One pixel-wide quad per (face, texel), its normal the direction to sample.
        let mut mesh = GpuMesh::default();
        let mut expected = Vec::new();
        for f in 0..6 {
            for j in 0..2 {
                for i in 0..2 {
                    // Texel centre: s = (i + ½)/2, sc = 2s - 1.
                    let (sc, tc) = (i as f32 - 0.5, j as f32 - 0.5);
                    let dir = direction(f, sc, tc).to_array();
                    let k = expected.len() as f32;
                    let (x0, x1) = (-1.0 + 2.0 * k / 24.0, -1.0 + 2.0 * (k + 1.0) / 24.0);
                    let base = mesh.positions.len() as u32;
                    mesh.positions
                        .extend([[x0, -1.0, 0.5], [x1, -1.0, 0.5], [x1, 1.0, 0.5], [x0, 1.0, 0.5]]);
                    mesh.normals.extend([dir; 4]);
                    mesh.indices.extend([0, 1, 2, 0, 2, 3].map(|v| v + base));
                    expected.push(((f, i, j), texel_colour(f, i, j)));
                }
            }
        }
        let u = uniforms(Mat4::IDENTITY, [0.0; 4]);
        let mut d = draw(&mesh, &u, 0);
        d.fs_entry = "fs_env";
        let mut f = frame(24, 1, vec![d]);
        f.environment = Some(GpuCubeMap {
            size: 2,
            faces: std::array::from_fn(|i| faces[i].as_slice()),
            linear: false,
        });
        let img = render(backend, r, &f);
        for (k, ((face, i, j), want)) in expected.iter().enumerate() {
            assert_eq!(img.pixel(k as u32, 0), *want, "{backend}: face {face} texel ({i}, {j})");
        }

        // Bilinear along the six axes of uniform faces gives each face's colour.
        let flat: Vec<Vec<u8>> = (0..6).map(|f| texel_colour(f, 0, 0).repeat(16)).collect();
        let mut mesh = GpuMesh::default();
        let axes = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        for (k, axis) in axes.iter().enumerate() {
            let (x0, x1) = (-1.0 + k as f32 / 3.0, -1.0 + (k + 1) as f32 / 3.0);
            let base = mesh.positions.len() as u32;
            mesh.positions
                .extend([[x0, -1.0, 0.5], [x1, -1.0, 0.5], [x1, 1.0, 0.5], [x0, 1.0, 0.5]]);
            mesh.normals.extend([axis.to_array(); 4]);
            mesh.indices.extend([0, 1, 2, 0, 2, 3].map(|v| v + base));
        }
        let mut d = draw(&mesh, &u, 0);
        d.fs_entry = "fs_env";
        let mut f = frame(6, 1, vec![d]);
        f.environment = Some(GpuCubeMap {
            size: 4,
            faces: std::array::from_fn(|i| flat[i].as_slice()),
            linear: true,
        });
        let img = render(backend, r, &f);
        for k in 0..6 {
            assert_eq!(img.pixel(k, 0), texel_colour(k as usize, 0, 0), "{backend}: axis {k}");
        }
    });
}

#[test]
fn no_environment_binds_a_black_cube() {
    on_every_backend(|backend, r| {
        let mut mesh = quad(-1.0, -1.0, 1.0, 1.0, 0.5);
        mesh.normals = vec![[0.0, 0.0, 1.0]; 4];
        let u = uniforms(Mat4::IDENTITY, [0.0; 4]);
        let mut d = draw(&mesh, &u, 0);
        d.fs_entry = "fs_env";
        let mut f = frame(4, 4, vec![d]);
        f.clear = [1.0, 1.0, 1.0, 1.0];
        assert_eq!(render(backend, r, &f).pixel(2, 2), [0, 0, 0, 255], "{backend}");
    });
}

/// A frame with a bit of everything a prepared frame keeps: an odd width (padded readback
/// rows), the cube map, depth order, blending and a draw with no triangles.
fn busy_frame<'a>(meshes: &'a [GpuMesh; 3], u: &'a [Vec<f32>; 3], faces: &'a [Vec<u8>]) -> GpuFrame<'a> {
    let mut env = draw(&meshes[0], &u[0], 1);
    env.fs_entry = "fs_env";
    let mut blended = draw(&meshes[1], &u[1], 2);
    blended.blend = Some(GpuBlend::ALPHA);
    let mut f = frame(37, 19, vec![env, blended, draw(&meshes[2], &u[2], 3)]);
    f.clear = [0.1, 0.2, 0.3, 1.0];
    f.environment = Some(GpuCubeMap {
        size: 2,
        faces: std::array::from_fn(|i| faces[i].as_slice()),
        linear: true,
    });
    f
}

#[test]
fn a_prepared_frame_draws_the_one_shot_image_every_time() {
    on_every_backend(|backend, r| {
        let mut env_quad = quad(-1.0, -1.0, 0.6, 0.8, 0.5);
        env_quad.normals = vec![[0.3, 0.5, 0.8], [-0.7, 0.2, 0.4], [0.1, -0.9, 0.2], [0.5, 0.5, -0.5]];
        let meshes = [env_quad, quad(-0.4, -0.6, 1.0, 1.0, 0.3), GpuMesh::default()];
        let u = [
            uniforms(Mat4::IDENTITY, [0.0; 4]),
            uniforms(Mat4::IDENTITY, [1.0, 0.5, 0.0, 0.5]),
            uniforms(Mat4::IDENTITY, [1.0; 4]),
        ];
        let faces: Vec<Vec<u8>> = (0..6)
            .map(|f| (0..4).flat_map(|k| texel_colour(f, k % 2, k / 2)).collect())
            .collect();
        let f = busy_frame(&meshes, &u, &faces);
        let once = render(backend, r, &f);

        let mut colour_only = r.prepare(&f).unwrap_or_else(|e| panic!("{backend}: {e}"));
        assert!(!colour_only.has_coverage());
        assert_eq!((colour_only.width(), colour_only.height()), (37, 19));
        for i in 0..3 {
            let img = r
                .render_prepared(&mut colour_only)
                .unwrap_or_else(|e| panic!("{backend}: {e}"));
            assert!(
                img.rgba8 == once.rgba8,
                "{backend}: image {i} differs from the one-shot colour"
            );
            assert!(img.coverage.is_empty(), "{backend}: no coverage pass, no coverage");
        }

        let mut with_coverage = r
            .prepare_with(&f, Some(CoverageSource::DrawShader))
            .unwrap_or_else(|e| panic!("{backend}: {e}"));
        assert!(with_coverage.has_coverage());
        for _ in 0..2 {
            let img = r
                .render_prepared(&mut with_coverage)
                .unwrap_or_else(|e| panic!("{backend}: {e}"));
            assert!(
                img == once,
                "{backend}: colour or coverage differs from the one-shot render"
            );
        }
        // The frame it was prepared from is not needed any more.
        drop(f);
        assert!(r.render_prepared(&mut colour_only).is_ok(), "{backend}");
    });
}

#[test]
fn a_prepared_frame_is_drawn_only_by_its_renderer() {
    if skip() {
        return;
    }
    let mesh = quad(-1.0, -1.0, 1.0, 1.0, 0.5);
    let u = uniforms(Mat4::IDENTITY, [1.0; 4]);
    let f = frame(4, 4, vec![draw(&mesh, &u, 0)]);
    let (vulkan, gl) = (renderer(Backend::Vulkan), renderer(Backend::Gl));
    let mut prepared = vulkan.prepare(&f).unwrap_or_else(|e| panic!("{e}"));
    let e = gl.render_prepared(&mut prepared).unwrap_err();
    assert!(matches!(e, GpuError::InvalidFrame(_)), "{e}");
    let img = vulkan.render_prepared(&mut prepared).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(img.pixel(0, 0), [255; 4]);
}

#[test]
fn faults_are_errors_not_panics() {
    on_every_backend(|backend, r| {
        let mesh = quad(-1.0, -1.0, 1.0, 1.0, 0.5);
        let u = uniforms(Mat4::IDENTITY, [1.0; 4]);

        let mut d = draw(&mesh, &u, 0);
        d.wgsl = "this is not wgsl";
        let e = r.render(&frame(4, 4, vec![d])).unwrap_err();
        assert!(matches!(e, GpuError::Shader { draw: 0, .. }), "{backend}: {e}");
        eprintln!("{backend}: bad WGSL -> {e}");

        let mut d = draw(&mesh, &u, 0);
        d.fs_entry = "no_such_entry";
        let e = r.render(&frame(4, 4, vec![d])).unwrap_err();
        assert!(matches!(e, GpuError::Shader { .. }), "{backend}: {e}");

        // Uniforms shorter than the WGSL struct.
        let short = [0.0f32; 4];
        let e = r.render(&frame(4, 4, vec![draw(&mesh, &short, 0)])).unwrap_err();
        assert!(
            matches!(e, GpuError::Validation(_) | GpuError::Shader { .. }),
            "{backend}: {e}"
        );
        eprintln!("{backend}: short uniforms -> {e}");

        let bad = GpuMesh {
            positions: vec![[0.0; 3]; 3],
            normals: vec![],
            indices: vec![0, 1, 3],
        };
        let e = r.render(&frame(4, 4, vec![draw(&bad, &u, 0)])).unwrap_err();
        assert!(matches!(e, GpuError::InvalidFrame(_)), "{backend}: {e}");
        let e = r.render(&frame(0, 4, vec![])).unwrap_err();
        assert!(matches!(e, GpuError::InvalidFrame(_)), "{backend}: {e}");

        // The renderer still works after all that.
        let img = render(backend, r, &frame(4, 4, vec![draw(&mesh, &u, 0)]));
        assert_eq!(img.pixel(0, 0), [255; 4]);
    });
}

#[test]
fn missing_adapter_message_says_what_to_install() {
    let e = GpuError::NoAdapter {
        backend: Backend::Vulkan,
        detail: "none".into(),
    };
    let m = e.to_string();
    assert!(m.contains("apt-get install -y mesa-vulkan-drivers libvulkan1"), "{m}");
    assert!(m.contains("PRISM_GPU_BACKEND"), "{m}");
    let m = GpuError::NoAdapter {
        backend: Backend::Gl,
        detail: "none".into(),
    }
    .to_string();
    assert!(m.contains("libegl-mesa0") && m.contains("libgl1-mesa-dri"), "{m}");
    assert_eq!(Backend::parse("GL"), Some(Backend::Gl));
    assert_eq!(Backend::parse("vulkan"), Some(Backend::Vulkan));
    assert_eq!(Backend::parse("dx12"), None);
}
