//! Faults are errors, never panics, and a missing adapter says what to install.

use super::*;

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
