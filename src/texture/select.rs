//! Cube map texture selection (GL 4.6 §8.13): which face a direction `r` hits, and where on it.
//!
//! The face is the one of the major axis of `r` (the component of largest magnitude, `ma`); the
//! two other components, signed by the table below, become the face coordinates
//! `s = (sc/|ma| + 1)/2` and `t = (tc/|ma| + 1)/2`, both in `[0, 1]`:
//!
//! | major axis | face | sc | tc |
//! |---|---|---|---|
//! | +rx | +X | -rz | -ry |
//! | -rx | -X | +rz | -ry |
//! | +ry | +Y | +rx | +rz |
//! | -ry | -Y | +rx | -rz |
//! | +rz | +Z | +rx | -ry |
//! | -rz | -Z | -rx | -ry |
//!
//! Ties between equal magnitudes are implementation-defined in GL; [`FaceTie`] names the rule.
//! A zero direction, or one with a NaN or infinite component, selects no face (`None`).

use glam::Vec3;

use super::Face;

/// Which face a direction picks when its two or three largest magnitudes are equal.
///
/// GL leaves this to the implementation. With seamless bilinear filtering the choice hardly
/// matters (both faces give the same value up to rounding); with `NEAREST` or non-seamless
/// filtering it decides which texel is read along the cube's edges and at its corners.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum FaceTie {
    /// Z before Y before X: `|rz| >= max(|rx|, |ry|)` → Z, else `|rx| > |ry|` → X, else Y.
    ///
    /// This is Mesa's gallivm (`lp_build_cube_lookup` in `lp_bld_sample.c`, so llvmpipe and
    /// lavapipe): "if some axis are the same we chose z over y, y over x - the dx10 spec seems to
    /// ask for it". The default, because lavapipe is the GPU peer prism is compared with.
    #[default]
    PreferZ,
    /// X before Y before Z: `|rx| >= |ry| && |rx| >= |rz|` → X, else `|ry| >= |rz|` → Y, else Z.
    PreferX,
}

/// Where a direction meets the cube: its face and the face coordinates `s, t` in `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceCoords {
    /// The selected face.
    pub face: Face,
    /// `(sc/|ma| + 1)/2`: 0 at the face's left edge (column 0), 1 at its right edge.
    pub s: f32,
    /// `(tc/|ma| + 1)/2`: 0 at the face's top edge (row 0 of the image), 1 at its bottom edge.
    pub t: f32,
}

/// The major axis of `dir` (0 = x, 1 = y, 2 = z) under the tie rule `tie`.
#[inline]
fn major_axis(ax: f32, ay: f32, az: f32, tie: FaceTie) -> u8 {
    match tie {
        FaceTie::PreferZ if az >= ax.max(ay) => 2,
        FaceTie::PreferZ if ax > ay => 0,
        FaceTie::PreferZ => 1,
        FaceTie::PreferX if ax >= ay && ax >= az => 0,
        FaceTie::PreferX if ay >= az => 1,
        FaceTie::PreferX => 2,
    }
}

/// The face table of GL 4.6 §8.13: `(face, sc, tc, |ma|)` for a finite direction.
///
/// `|ma|` is 0 only for the zero direction.
#[inline]
pub(crate) fn face_table(dir: Vec3, tie: FaceTie) -> (Face, f32, f32, f32) {
    let (ax, ay, az) = (dir.x.abs(), dir.y.abs(), dir.z.abs());
    match major_axis(ax, ay, az, tie) {
        0 if dir.x > 0.0 => (Face::PosX, -dir.z, -dir.y, ax),
        0 => (Face::NegX, dir.z, -dir.y, ax),
        1 if dir.y > 0.0 => (Face::PosY, dir.x, dir.z, ay),
        1 => (Face::NegY, dir.x, -dir.z, ay),
        _ if dir.z > 0.0 => (Face::PosZ, dir.x, -dir.y, az),
        _ => (Face::NegZ, -dir.x, -dir.y, az),
    }
}

/// Cube map face selection: the face `dir` points at and the coordinates `s, t` on it.
///
/// `None` for the zero direction and for any direction with a NaN or infinite component (GL
/// leaves these undefined). `dir` need not be normalized; `s` and `t` are always in `[0, 1]`
/// (IEEE division keeps `|sc|/|ma| <= 1`).
#[inline]
pub fn select_face(dir: Vec3, tie: FaceTie) -> Option<FaceCoords> {
    if !dir.is_finite() {
        return None;
    }
    let (face, sc, tc, ma) = face_table(dir, tie);
    if ma == 0.0 {
        return None;
    }
    // GL's (sc/|ma| + 1)/2, computed as Mesa's gallivm does, sc·(½/|ma|) + ½: one division
    // instead of two, and the same rounding as lavapipe. Clamped, since the reciprocal's
    // rounding may step a hair past an edge.
    let half_inv = 0.5 / ma;
    if !half_inv.is_finite() {
        // A denormal |ma| overflows the reciprocal: divide as the spec writes it.
        return Some(FaceCoords {
            face,
            s: (sc / ma + 1.0) * 0.5,
            t: (tc / ma + 1.0) * 0.5,
        });
    }
    Some(FaceCoords {
        face,
        s: (sc * half_inv + 0.5).clamp(0.0, 1.0),
        t: (tc * half_inv + 0.5).clamp(0.0, 1.0),
    })
}

/// The inverse of [`select_face`]: the (unnormalized) direction through `(s, t)` of `face`,
/// `N + sc·S + tc·T` with `sc = 2s - 1`, `tc = 2t - 1`.
///
/// For `s, t` outside `[0, 1]` it is the point on the face's plane extended past its edges.
#[inline]
pub fn face_direction(face: Face, s: f32, t: f32) -> Vec3 {
    let (sc, tc) = (2.0 * s - 1.0, 2.0 * t - 1.0);
    match face {
        Face::PosX => Vec3::new(1.0, -tc, -sc),
        Face::NegX => Vec3::new(-1.0, -tc, sc),
        Face::PosY => Vec3::new(sc, 1.0, tc),
        Face::NegY => Vec3::new(sc, -1.0, -tc),
        Face::PosZ => Vec3::new(sc, -tc, 1.0),
        Face::NegZ => Vec3::new(-sc, -tc, -1.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn face_direction_inverts_select_face() {
        for face in Face::ALL {
            for (s, t) in [(0.5, 0.5), (0.1, 0.8), (0.9, 0.3)] {
                let fc = select_face(face_direction(face, s, t), FaceTie::PreferZ).unwrap();
                assert_eq!(fc.face, face);
                assert!((fc.s - s).abs() < 1e-6 && (fc.t - t).abs() < 1e-6, "{face:?} {fc:?}");
            }
        }
    }

    #[test]
    fn tie_rules() {
        let corner = Vec3::new(1.0, -1.0, 1.0);
        assert_eq!(select_face(corner, FaceTie::PreferZ).unwrap().face, Face::PosZ);
        assert_eq!(select_face(corner, FaceTie::PreferX).unwrap().face, Face::PosX);
        let xy = Vec3::new(-2.0, 2.0, 1.0);
        assert_eq!(select_face(xy, FaceTie::PreferZ).unwrap().face, Face::PosY);
        assert_eq!(select_face(xy, FaceTie::PreferX).unwrap().face, Face::NegX);
    }

    #[test]
    fn degenerate_directions_select_nothing() {
        for d in [Vec3::ZERO, -Vec3::ZERO, Vec3::NAN, Vec3::new(f32::INFINITY, 0.0, 0.0)] {
            assert_eq!(select_face(d, FaceTie::PreferZ), None);
            assert_eq!(select_face(d, FaceTie::PreferX), None);
        }
        let tiny = select_face(Vec3::new(1e-45, 1e-45, 0.0), FaceTie::PreferX).unwrap();
        assert_eq!((tiny.face, tiny.s, tiny.t), (Face::PosX, 0.5, 0.0));
    }
}
