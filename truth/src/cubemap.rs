//! `texture(samplerCube, dir)` in f64, by GL 4.6's rules, written from the specification:
//!
//! 1. face selection (§8.13): the major axis of `dir` picks the face; ties go to z, then y, then
//!    x (prism's and Mesa's rule); `s = (sc/|ma| + 1)/2`, `t = (tc/|ma| + 1)/2`;
//! 2. `NEAREST`: texel `min(floor(s·W), W−1)`; `LINEAR` (§8.14.2): `u = s·W − ½`, `i0 = floor(u)`,
//!    `α = frac(u)`, likewise for `t`, then the 2×2 texels weighted bilinearly;
//! 3. past a face's edge, non-seamless: the face's own edge texel (`CLAMP_TO_EDGE`); seamless
//!    (§8.13.1): the texel of the neighbouring face that the texel's centre, on the face's plane
//!    extended, projects into; past a corner, where no face has it, the average of the other three.
//!
//! Texels are the scene's environment as prism-scene loads it, RGBA8, each byte read as
//! `byte / 255` in f64. The zero direction (what `refract` returns on total internal reflection)
//! is defined as prism defines it: the centre of +Z (−Z when `z` is −0.0), filtered as usual.

use glam::{DVec3, DVec4};
use prism::texture::{CubeMap, Face, Filter};

use crate::shaders::Environment;

/// A cube map with its filter and seam mode, sampled in f64.
#[derive(Clone, Copy, Debug)]
pub struct CubeMap64<'a> {
    map: &'a CubeMap,
    size: i64,
    filter: Filter,
    seamless: bool,
}

/// The face table of §8.13: `(face, sc, tc, |ma|)`, ties to z, then y, then x.
fn face_table(r: DVec3) -> (usize, f64, f64, f64) {
    let (ax, ay, az) = (r.x.abs(), r.y.abs(), r.z.abs());
    if az >= ax.max(ay) {
        if r.z > 0.0 {
            (4, r.x, -r.y, az)
        } else {
            (5, -r.x, -r.y, az)
        }
    } else if ax > ay {
        if r.x > 0.0 {
            (0, -r.z, -r.y, ax)
        } else {
            (1, r.z, -r.y, ax)
        }
    } else if r.y > 0.0 {
        (2, r.x, r.z, ay)
    } else {
        (3, r.x, -r.z, ay)
    }
}

/// The face and `s, t` that `r` selects; `None` for the zero or a non-finite direction.
pub fn select(r: DVec3) -> Option<(usize, f64, f64)> {
    if !r.is_finite() {
        return None;
    }
    let (face, sc, tc, ma) = face_table(r);
    (ma > 0.0).then(|| (face, (sc / ma + 1.0) / 2.0, (tc / ma + 1.0) / 2.0))
}

/// The point `(s, t)` of `face`'s plane (extended past its edges), as a direction: the face
/// table read backwards, `sc = 2s − 1`, `tc = 2t − 1`, `|ma| = 1`.
fn plane_point(face: usize, s: f64, t: f64) -> DVec3 {
    let (sc, tc) = (2.0 * s - 1.0, 2.0 * t - 1.0);
    match face {
        0 => DVec3::new(1.0, -tc, -sc),
        1 => DVec3::new(-1.0, -tc, sc),
        2 => DVec3::new(sc, 1.0, tc),
        3 => DVec3::new(sc, -1.0, -tc),
        4 => DVec3::new(sc, -tc, 1.0),
        _ => DVec3::new(-sc, -tc, -1.0),
    }
}

impl<'a> CubeMap64<'a> {
    /// `map` sampled with `filter`, seamless or not.
    pub fn new(map: &'a CubeMap, filter: Filter, seamless: bool) -> Self {
        CubeMap64 {
            map,
            size: i64::from(map.size()),
            filter,
            seamless,
        }
    }

    /// Texel `(i, j)` (column, row from the top) of `face`, `0 ≤ i, j < W`, as `byte / 255`.
    fn texel(&self, face: usize, i: i64, j: i64) -> DVec4 {
        let bytes = self.map.face_rgba8(Face::ALL[face]);
        let k = ((j * self.size + i) * 4) as usize;
        match bytes.get(k..k + 4) {
            Some(p) => DVec4::new(p[0] as f64, p[1] as f64, p[2] as f64, p[3] as f64) / 255.0,
            None => DVec4::ZERO,
        }
    }

    /// The texel at `(i, j)` of `face` where `i` or `j` may be one past an edge: clamped to the
    /// face, or (seamless) the neighbour's texel; `None` past a corner in seamless mode.
    fn texel_past(&self, face: usize, i: i64, j: i64) -> Option<DVec4> {
        let n = self.size;
        let inside = |k: i64| (0..n).contains(&k);
        if !self.seamless {
            return Some(self.texel(face, i.clamp(0, n - 1), j.clamp(0, n - 1)));
        }
        match (inside(i), inside(j)) {
            (true, true) => Some(self.texel(face, i, j)),
            (false, false) => None,
            _ => {
                let w = n as f64;
                let centre = plane_point(face, (i as f64 + 0.5) / w, (j as f64 + 0.5) / w);
                let (g, s, t) = select(centre)?;
                let index = |x: f64| ((x * w).floor() as i64).clamp(0, n - 1);
                Some(self.texel(g, index(s), index(t)))
            }
        }
    }

    /// `LINEAR` on `face` at `(s, t)`.
    fn bilinear(&self, face: usize, s: f64, t: f64) -> DVec4 {
        let w = self.size as f64;
        let (u, v) = (s * w - 0.5, t * w - 0.5);
        let (i0, j0) = (u.floor(), v.floor());
        let (a, b) = (u - i0, v - j0);
        let (i0, j0) = (i0 as i64, j0 as i64);
        let quad = [(i0, j0), (i0 + 1, j0), (i0, j0 + 1), (i0 + 1, j0 + 1)].map(|(i, j)| self.texel_past(face, i, j));
        let (sum, count) = quad
            .iter()
            .flatten()
            .fold((DVec4::ZERO, 0.0), |(s, c), q| (s + *q, c + 1.0));
        let missing = sum / f64::max(count, 1.0);
        let [t00, t10, t01, t11] = quad.map(|q| q.unwrap_or(missing));
        (t00 * (1.0 - a) + t10 * a) * (1.0 - b) + (t01 * (1.0 - a) + t11 * a) * b
    }
}

impl Environment for CubeMap64<'_> {
    fn texture(&self, dir: DVec3) -> DVec4 {
        let selected = match select(dir) {
            Some(f) => f,
            None if dir == DVec3::ZERO => (if dir.z.is_sign_negative() { 5 } else { 4 }, 0.5, 0.5),
            None => return DVec4::ZERO,
        };
        let (face, s, t) = selected;
        match self.filter {
            Filter::Nearest => {
                let w = self.size as f64;
                let index = |x: f64| ((x * w).floor() as i64).min(self.size - 1);
                self.texel(face, index(s), index(t))
            }
            Filter::Linear => self.bilinear(face, s, t),
        }
    }
}

#[cfg(test)]
mod tests;
