//! Wavefront OBJ files: counted and checked against the limits before tobj allocates anything,
//! then parsed by tobj (triangulated, one index per vertex) and merged into one [`Mesh`].
//!
//! Limits: [`MAX_OBJ_BYTES`] for the file, [`MAX_MESH_VERTICES`] positions (and as many texture
//! coordinates and normals), [`MAX_MESH_TRIANGLES`] triangles after triangulation. They are
//! checked on the file's text ([`ObjCounts`]), counted line by line as tobj reads it, so a file
//! past them costs one read and no parse. Points and lines (`f` or `l` with one or two corners)
//! are skipped: prism draws triangles. Material libraries (`mtllib`) are not read.

use std::fs::File;
use std::io::Read;
use std::path::Path;

use glam::Vec3;

use super::{Mesh, MeshError, MeshSize, Vertex};

/// The largest OBJ file read: 256 MiB (a 2^22-triangle mesh with normals is about 250 MB).
pub const MAX_OBJ_BYTES: u64 = 256 << 20;

/// The most triangles a mesh may have, from a file or a builder: 2^22 (about 4.2 million).
pub const MAX_MESH_TRIANGLES: u64 = 1 << 22;

/// The most positions (and texture coordinates, and normals) an OBJ file may list: three per
/// triangle of [`MAX_MESH_TRIANGLES`], a mesh whose triangles share no corner.
pub const MAX_MESH_VERTICES: u64 = 3 * MAX_MESH_TRIANGLES;

/// What an OBJ file asks for, counted on its text the way tobj reads it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ObjCounts {
    /// The file's size.
    pub bytes: u64,
    /// `v` lines.
    pub positions: u64,
    /// `vt` lines.
    pub texcoords: u64,
    /// `vn` lines.
    pub normals: u64,
    /// Triangles after triangulation: `n - 2` for each `f` (or `l`) line of `n ≥ 3` corners.
    pub triangles: u64,
}

impl ObjCounts {
    /// The counts of `text`, which is `bytes` long.
    pub fn of(text: &str) -> ObjCounts {
        ObjCounts::scan(text, false).0
    }

    /// The counts of `text` in one pass and, when `corners` is set, the first face corner that
    /// names no listed vertex data ([`check_corners`]), as its message.
    fn scan(text: &str, corners: bool) -> (ObjCounts, Option<String>) {
        let mut c = ObjCounts {
            bytes: text.len() as u64,
            ..ObjCounts::default()
        };
        let mut fault = None;
        for (n, line) in text.lines().enumerate() {
            let mut words = line.split_whitespace();
            match words.next() {
                Some("v") => c.positions += 1,
                Some("vt") => c.texcoords += 1,
                Some("vn") => c.normals += 1,
                Some("f" | "l") => {
                    if corners && fault.is_none() {
                        fault = check_corners(n + 1, words.clone(), [c.positions, c.texcoords, c.normals]).err();
                    }
                    c.triangles += (words.count() as u64).saturating_sub(2);
                }
                _ => {}
            }
        }
        (c, fault)
    }

    /// The mesh these counts make, at most: one vertex per distinct corner, no more than three a
    /// triangle and no more than the combinations of what the file lists.
    pub fn size(&self) -> MeshSize {
        let combinations =
            u128::from(self.positions) * u128::from(self.texcoords.max(1)) * u128::from(self.normals.max(1));
        MeshSize {
            vertices: (3 * u128::from(self.triangles)).min(combinations),
            triangles: u128::from(self.triangles),
        }
    }

    /// The first limit these counts pass, as the message that names it.
    pub fn check(&self) -> Result<(), String> {
        if self.bytes > MAX_OBJ_BYTES {
            return Err(format!(
                "{} bytes; an OBJ file has at most {MAX_OBJ_BYTES} (256 MiB)",
                self.bytes
            ));
        }
        let lists = [
            ("positions (v)", self.positions),
            ("texture coordinates (vt)", self.texcoords),
            ("normals (vn)", self.normals),
        ];
        for (what, n) in lists {
            if n > MAX_MESH_VERTICES {
                return Err(format!("{n} {what}; an OBJ file has at most {MAX_MESH_VERTICES}"));
            }
        }
        if self.triangles > MAX_MESH_TRIANGLES {
            return Err(format!(
                "{} triangles; a mesh has at most {MAX_MESH_TRIANGLES}",
                self.triangles
            ));
        }
        Ok(())
    }
}

/// An OBJ file as read: its text, or only its size when that is past [`MAX_OBJ_BYTES`].
enum ObjText {
    Text(String),
    TooLong(u64),
}

/// Reads an OBJ file as text, never more than one byte past [`MAX_OBJ_BYTES`].
fn read_text(path: &Path) -> Result<ObjText, MeshError> {
    let fault = |message: String| MeshError {
        path: path.to_path_buf(),
        message,
    };
    let file = File::open(path).map_err(|e| fault(e.to_string()))?;
    let meta = file.metadata().map_err(|e| fault(e.to_string()))?;
    if !meta.is_file() {
        return Err(fault("is not a regular file".into()));
    }
    if meta.len() > MAX_OBJ_BYTES {
        return Ok(ObjText::TooLong(meta.len()));
    }
    let mut bytes = Vec::new();
    file.take(MAX_OBJ_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| fault(e.to_string()))?;
    if bytes.len() as u64 > MAX_OBJ_BYTES {
        return Ok(ObjText::TooLong(bytes.len() as u64)); // it grew since its size was read
    }
    text_of(bytes).map(ObjText::Text).map_err(fault)
}

/// Checks the corners of the face (`f` or `l` line) on line `line` the way tobj resolves them:
/// `v`, `v/vt`, `v//vn` or `v/vt/vn`, each index from 1 up to the count of its list before the
/// line (`listed`: positions, texture coordinates, normals), or from −1 down to minus that count
/// (relative to the end). tobj itself turns an index past the lists into an overflow or a wrong
/// vertex; here it is an error naming the line and the corner.
fn check_corners<'a>(line: usize, corners: impl Iterator<Item = &'a str>, listed: [u64; 3]) -> Result<(), String> {
    const LISTS: [&str; 3] = ["position (v)", "texture coordinate (vt)", "normal (vn)"];
    for corner in corners {
        let fault = |why: String| format!("line {line}: face corner '{corner}': {why}");
        let parts: Vec<&str> = corner.split('/').collect();
        if parts.len() > 3 || parts[0].is_empty() {
            return Err(fault("not v, v/vt, v//vn or v/vt/vn".into()));
        }
        for (k, part) in parts.iter().enumerate().filter(|(_, p)| !p.is_empty()) {
            let (what, count) = (LISTS[k], listed[k] as i64);
            let index: i64 = part
                .parse()
                .map_err(|_| fault(format!("{what} index '{part}' is not an integer")))?;
            if index == 0 || index > count || index < -count {
                return Err(fault(format!(
                    "{what} index {index} is out of range: {count} listed before this line"
                )));
            }
        }
    }
    Ok(())
}

/// The byte limit's message for a file of `bytes`.
fn too_long(bytes: u64) -> String {
    let counts = ObjCounts {
        bytes,
        ..ObjCounts::default()
    };
    counts.check().err().unwrap_or_default()
}

/// The bytes as UTF-8 text (tobj reads nothing else).
fn text_of(bytes: Vec<u8>) -> Result<String, String> {
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "is not UTF-8 text (OBJ files are text): invalid byte at offset {}",
            e.utf8_error().valid_up_to()
        )
    })
}

impl Mesh {
    /// The counts of the OBJ file at `path` ([`ObjCounts`]), read but not parsed. An error only
    /// when the file cannot be read as text; the counts may still be past the limits
    /// ([`ObjCounts::check`]).
    pub fn obj_counts(path: &Path) -> Result<ObjCounts, MeshError> {
        Ok(match read_text(path)? {
            ObjText::Text(text) => ObjCounts::of(&text),
            ObjText::TooLong(bytes) => ObjCounts {
                bytes,
                ..ObjCounts::default()
            },
        })
    }

    /// Loads a Wavefront OBJ (all its models, merged), triangulated, after checking its counts
    /// against the limits. Returns the mesh and whether normals had to be computed because the
    /// file has none.
    pub fn load_obj(path: &Path) -> Result<(Mesh, bool), MeshError> {
        match read_text(path)? {
            ObjText::Text(text) => Mesh::from_obj_text(&text, path),
            ObjText::TooLong(bytes) => Err(MeshError {
                path: path.to_path_buf(),
                message: too_long(bytes),
            }),
        }
    }

    /// [`Mesh::load_obj`] of a file's bytes; `path` names it in errors.
    pub fn from_obj_bytes(bytes: &[u8], path: &Path) -> Result<(Mesh, bool), MeshError> {
        let fault = |message: String| MeshError {
            path: path.to_path_buf(),
            message,
        };
        if bytes.len() as u64 > MAX_OBJ_BYTES {
            return Err(fault(too_long(bytes.len() as u64)));
        }
        let text = text_of(bytes.to_vec()).map_err(fault)?;
        Mesh::from_obj_text(&text, path)
    }

    /// Checks the counts of `text`, then parses it.
    fn from_obj_text(text: &str, path: &Path) -> Result<(Mesh, bool), MeshError> {
        let fault = |message: String| MeshError {
            path: path.to_path_buf(),
            message,
        };
        // One pass: the limits are checked first, then the first bad face corner is reported.
        let (counts, corner_fault) = ObjCounts::scan(text, true);
        counts.check().map_err(fault)?;
        if let Some(message) = corner_fault {
            return Err(fault(message));
        }
        let opts = tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ignore_points: true,
            ignore_lines: true,
        };
        let no_materials = |_: &Path| Err(tobj::LoadError::OpenFileFailed);
        let (models, _) =
            tobj::load_obj_buf(&mut text.as_bytes(), &opts, no_materials).map_err(|e| fault(e.to_string()))?;
        let mut mesh = Mesh::default();
        let mut missing_normals = false;
        for m in &models {
            let mm = &m.mesh;
            let base = mesh.vertices.len() as u32;
            let has_normals = mm.normals.len() == mm.positions.len();
            missing_normals |= !has_normals;
            for i in 0..mm.positions.len() / 3 {
                let p = Vec3::new(mm.positions[3 * i], mm.positions[3 * i + 1], mm.positions[3 * i + 2]);
                let n = if has_normals {
                    Vec3::new(mm.normals[3 * i], mm.normals[3 * i + 1], mm.normals[3 * i + 2]).normalize_or_zero()
                } else {
                    Vec3::ZERO
                };
                if !p.is_finite() {
                    return Err(fault(format!("vertex {} of '{}' is not finite: {p}", i + 1, m.name)));
                }
                mesh.vertices.push(Vertex { position: p, normal: n });
            }
            mesh.indices.extend(mm.indices.iter().map(|&i| base + i));
        }
        if mesh.indices.is_empty() {
            return Err(fault("no faces".into()));
        }
        if missing_normals {
            mesh.compute_smooth_normals();
        }
        Ok((mesh, missing_normals))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CUBE_CORNERS: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nvn 0 0 -1\n";

    fn load(faces: &str) -> Result<(Mesh, bool), String> {
        let text = format!("{CUBE_CORNERS}{faces}");
        Mesh::from_obj_bytes(text.as_bytes(), "t.obj".as_ref()).map_err(|e| e.to_string())
    }

    #[test]
    fn absolute_and_relative_corners_load() {
        let (m, computed) = load("f 1/1/1 2/1/1 3/1/2\nf -3/-1/-2 -2/-1/-1 -1/-1/-1\n").unwrap();
        assert_eq!(m.indices.len(), 6);
        assert!(!computed);
    }

    /// Each index past its list, which tobj turns into an overflow or a wrong vertex, is an error of
    /// one line naming the file, the line and the corner.
    #[test]
    fn corners_out_of_range_name_the_line_and_corner() {
        let cases = [
            ("f 1 2 4\n", "'4'", "position (v) index 4"),
            ("f 1 2 -4\n", "'-4'", "position (v) index -4"),
            ("f 0 1 2\n", "'0'", "position (v) index 0"),
            ("f 1/1/-11 2/1/1 3/1/1\n", "'1/1/-11'", "normal (vn) index -11"),
            ("f 1/2 2/1 3/1\n", "'1/2'", "texture coordinate (vt) index 2"),
            ("f 1//9223372036854775807 2 3\n", "9223372036854775807", "normal (vn)"),
            ("f 1//99999999999999999999 2 3\n", "not an integer", "normal (vn)"),
            ("f 1/x 2 3\n", "'x' is not an integer", "texture coordinate"),
            ("f 1/1/1/1 2 3\n", "not v, v/vt, v//vn or v/vt/vn", "'1/1/1/1'"),
            ("f /1 2 3\n", "not v, v/vt", "'/1'"),
        ];
        for (faces, a, b) in cases {
            let e = load(faces).unwrap_err();
            assert!(e.starts_with("t.obj: line 7: face corner"), "{faces:?}: {e}");
            assert!(e.contains(a) && e.contains(b), "{faces:?}: {e}");
            assert!(!e.contains('\n'));
        }
    }

    /// A relative index counts back from what is listed before its line, not from the file's end.
    #[test]
    fn relative_indices_count_from_their_line() {
        let text = "v 0 0 0\nv 1 0 0\nf -2 -1 -3\nv 0 1 0\n";
        let e = Mesh::from_obj_bytes(text.as_bytes(), "t.obj".as_ref())
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3") && e.contains("index -3"), "{e}");
    }
}
