//! Seamless cube map filtering (GL 4.6 §8.13.1): which texel of which face lies one texel past
//! a face's edge.
//!
//! The 24 face edges (12 cube edges, seen from both sides) are not written down by hand: each is
//! derived from the face table itself. Two points just past an edge, on the face's plane extended,
//! are sent back through [`face_table`]; the face they land on is the neighbour, the coordinate
//! that changes between them runs along the shared edge (same or opposite direction), and the other
//! sits at the neighbour's first or last row/column.

use glam::Vec3;

use super::Face;
use super::select::{FaceTie, face_direction, face_table};

/// The four edges of a face, as the texel index that falls off it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Edge {
    /// `i < 0` (left, `s = 0`).
    Left = 0,
    /// `i >= size` (right, `s = 1`).
    Right = 1,
    /// `j < 0` (top, `t = 0`).
    Top = 2,
    /// `j >= size` (bottom, `t = 1`).
    Bottom = 3,
}

/// Where the texels past one edge of a face come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct EdgeLink {
    /// The neighbouring face.
    pub face: Face,
    /// The along-edge index becomes the neighbour's column `i` (else its row `j`).
    pub along_is_i: bool,
    /// The along-edge index runs the other way on the neighbour (`a → size-1-a`).
    pub flip: bool,
    /// The shared edge is the neighbour's last column/row (else its first).
    pub at_max: bool,
}

impl EdgeLink {
    /// The neighbour's texel `(i, j)` for along-edge index `along` and `depth` texels past the
    /// edge (0 = the first texel past it), on faces of `size` texels.
    #[inline]
    pub fn texel(&self, along: i32, depth: i32, size: i32) -> (i32, i32) {
        let a = if self.flip { size - 1 - along } else { along };
        let p = if self.at_max { size - 1 - depth } else { depth };
        if self.along_is_i { (a, p) } else { (p, a) }
    }
}

/// Sends the point at `(s, t)` of `face`'s extended plane through the face table:
/// `(face, s, t)` of the face it lands on.
fn reselect(face: Face, s: f32, t: f32) -> (Face, f32, f32) {
    let dir: Vec3 = face_direction(face, s, t);
    // Points strictly past an edge have a strict major axis: the tie rule plays no part.
    let (g, sc, tc, ma) = face_table(dir, FaceTie::PreferZ);
    (g, (sc / ma + 1.0) * 0.5, (tc / ma + 1.0) * 0.5)
}

/// Derives the link of one edge of `face` from the face table (see the module docs).
fn derive_link(face: Face, edge: Edge) -> EdgeLink {
    const PAST: f32 = 1.0 / 16.0;
    let point = |along: f32| match edge {
        Edge::Left => reselect(face, -PAST, along),
        Edge::Right => reselect(face, 1.0 + PAST, along),
        Edge::Top => reselect(face, along, -PAST),
        Edge::Bottom => reselect(face, along, 1.0 + PAST),
    };
    let (g, s0, t0) = point(0.25);
    let (_, s1, t1) = point(0.75);
    let along_is_i = (s1 - s0).abs() > (t1 - t0).abs();
    let (a0, a1, perp) = if along_is_i { (s0, s1, t0) } else { (t0, t1, s0) };
    EdgeLink {
        face: g,
        along_is_i,
        flip: a1 < a0,
        at_max: perp > 0.5,
    }
}

/// The links of all 24 face edges, `[face][edge]`.
pub(crate) fn derive_links() -> [[EdgeLink; 4]; 6] {
    Face::ALL.map(|f| [Edge::Left, Edge::Right, Edge::Top, Edge::Bottom].map(|e| derive_link(f, e)))
}

#[cfg(test)]
mod tests {
    use super::*;

    const EDGES: [Edge; 4] = [Edge::Left, Edge::Right, Edge::Top, Edge::Bottom];

    /// The texel `(i, j)` of a face of `size` on `edge`, `along` texels along it.
    fn on_edge(edge: Edge, along: i32, size: i32) -> (i32, i32) {
        match edge {
            Edge::Left => (0, along),
            Edge::Right => (size - 1, along),
            Edge::Top => (along, 0),
            Edge::Bottom => (along, size - 1),
        }
    }

    /// Each link leads to a side face, and the neighbour's link back returns every texel.
    #[test]
    fn links_are_mutual() {
        let links = derive_links();
        let size = 5;
        for f in Face::ALL {
            for edge in EDGES {
                let link = links[f.index()][edge as usize];
                assert!(link.face != f && link.face != f.opposite(), "{f:?} {edge:?}");
                for along in 0..size {
                    let (i, j) = link.texel(along, 0, size);
                    let (back_edge, back_along) = match (link.along_is_i, link.at_max) {
                        (true, false) => (Edge::Top, i),
                        (true, true) => (Edge::Bottom, i),
                        (false, false) => (Edge::Left, j),
                        (false, true) => (Edge::Right, j),
                    };
                    let back = links[link.face.index()][back_edge as usize];
                    assert_eq!(back.face, f, "{f:?} {edge:?}");
                    let returned = back.texel(back_along, 0, size);
                    assert_eq!(returned, on_edge(edge, along, size), "{f:?} {edge:?} {along}");
                }
            }
        }
    }

    /// The centre of the texel just past an edge, projected onto the neighbour, falls within half
    /// a texel of the centre of the texel the link names.
    #[test]
    fn links_match_projection() {
        let links = derive_links();
        let size = 8;
        let n = size as f32;
        for f in Face::ALL {
            for edge in EDGES {
                let link = links[f.index()][edge as usize];
                for along in 0..size {
                    let a = (along as f32 + 0.5) / n;
                    let (past_lo, past_hi) = (-0.5 / n, 1.0 + 0.5 / n);
                    let (s, t) = match edge {
                        Edge::Left => (past_lo, a),
                        Edge::Right => (past_hi, a),
                        Edge::Top => (a, past_lo),
                        Edge::Bottom => (a, past_hi),
                    };
                    let (g, gs, gt) = reselect(f, s, t);
                    let (i, j) = link.texel(along, 0, size);
                    let (cs, ct) = ((i as f32 + 0.5) / n, (j as f32 + 0.5) / n);
                    assert_eq!(g, link.face, "{f:?} {edge:?}");
                    assert!(
                        (gs - cs).abs() <= 0.51 / n && (gt - ct).abs() <= 0.51 / n,
                        "{f:?} {edge:?} {along}: projected ({gs}, {gt}), linked ({cs}, {ct})"
                    );
                }
            }
        }
    }
}
