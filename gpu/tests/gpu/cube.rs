//! The cube map: faces in GL order and orientation, and the black cube bound when there is none.

use super::*;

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
            levels: Vec::new(),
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
            levels: Vec::new(),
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
