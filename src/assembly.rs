//! Primitive assembly (GL 4.6 §10.1.8, `GL_TRIANGLES`): indices to triangles.
//!
//! Input: an index list and the number of shaded vertices.
//! Output: triangles as triples of vertex indices, in API order. Every index is checked before
//! anything is drawn; an index past the end of the vertex array is an error naming it (GL leaves
//! such reads undefined, prism refuses them). As in GL, a trailing incomplete triangle (one or two
//! leftover indices) is ignored, and counted.

use std::fmt;

/// An index that names no vertex.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IndexOutOfRange {
    /// Position of the bad index in the index list.
    pub position: usize,
    /// The bad index.
    pub index: u32,
    /// How many vertices the draw has.
    pub vertex_count: usize,
}

impl fmt::Display for IndexOutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "index {} at position {} names no vertex (the draw has {} vertices)",
            self.index, self.position, self.vertex_count
        )
    }
}

impl std::error::Error for IndexOutOfRange {}

/// The triangles of an indexed `GL_TRIANGLES` draw, and how many indices were left over.
pub fn assemble_triangles(indices: &[u32], vertex_count: usize) -> Result<(&[[u32; 3]], usize), IndexOutOfRange> {
    // The largest index first (a loop without early exit, which vectorizes), then, only when
    // it is out of range, the first bad one.
    let max = indices.iter().fold(0u32, |m, &i| m.max(i));
    if !indices.is_empty() && max as usize >= vertex_count {
        let position = indices
            .iter()
            .position(|&i| i as usize >= vertex_count)
            .unwrap_or_default();
        return Err(IndexOutOfRange {
            position,
            index: indices[position],
            vertex_count,
        });
    }
    let (triangles, rest) = indices.as_chunks::<3>();
    Ok((triangles, rest.len()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_by_three_and_ignores_leftovers() {
        let (tris, left) = assemble_triangles(&[0, 1, 2, 2, 1, 3, 0, 1], 4).unwrap();
        assert_eq!(tris, &[[0, 1, 2], [2, 1, 3]]);
        assert_eq!(left, 2);
    }

    #[test]
    fn out_of_range_index_is_named() {
        let e = assemble_triangles(&[0, 1, 7], 3).unwrap_err();
        assert_eq!(
            e,
            IndexOutOfRange {
                position: 2,
                index: 7,
                vertex_count: 3
            }
        );
        assert!(e.to_string().contains("index 7 at position 2"));
    }
}
