//! Wavefront OBJ files: any bytes through the loader. Oracles: no panic, errors of one line, and
//! a loaded mesh whose indices name its vertices, three a triangle, with finite positions.

#![no_main]

use libfuzzer_sys::fuzz_target;
use prism::mesh::Mesh;

fuzz_target!(|data: &[u8]| {
    match Mesh::from_obj_bytes(data, "fuzz.obj".as_ref()) {
        Ok((mesh, _)) => {
            assert_eq!(mesh.indices.len() % 3, 0);
            assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.vertices.len()));
            assert!(
                mesh.vertices
                    .iter()
                    .all(|v| v.position.is_finite() && v.normal.is_finite())
            );
        }
        Err(e) => {
            let text = e.to_string();
            assert!(!text.contains('\n'), "an error of more than one line: {text:?}");
        }
    }
});
