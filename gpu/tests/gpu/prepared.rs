//! Prepared frames: drawn again, they give the one-shot image; another renderer refuses them.

use super::*;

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
        levels: Vec::new(),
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
