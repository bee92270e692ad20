//! The exact surfaces of the analytic mesh kinds, in object space, and where a ray meets them.
//!
//! A scene's `uv-sphere` and `icosphere` are the sphere of their radius; `cube` the box
//! `[-h, h]³`; `plane` the square `|x|, |z| ≤ h` at `y = 0` (normal +y); `torus` the ring of
//! radius `major` about the y axis in the xz plane, of tube radius `minor` (what
//! `prism::mesh::Mesh` tessellates). A ray is `o + t·d` with `d` of any length, so `t` is the
//! parameter of the eye-space ray the caller chose; every hit, in front of `o` or behind, is
//! returned with the outward normal there (not normalized).

use glam::DVec3;
use prism_scene::MeshSource;

use crate::poly::roots_in;

/// An analytic surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Surface {
    /// Centred at the origin.
    Sphere { radius: f64 },
    /// `[-h, h]³`.
    Cube { half: f64 },
    /// `|x|, |z| ≤ h`, `y = 0`, facing +y.
    Plane { half: f64 },
    /// About the y axis.
    Torus { major: f64, minor: f64 },
}

/// Where a ray meets a surface: its parameter and the outward normal there.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Hit {
    /// `t` along the ray.
    pub t: f64,
    /// The outward normal (object space, any length).
    pub normal: DVec3,
}

/// At most four hits, ascending in `t`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Hits {
    /// How many.
    pub len: usize,
    /// `hits[..len]`.
    pub hits: [Hit; 4],
}

impl Hits {
    fn push(&mut self, t: f64, normal: DVec3) {
        if self.len < 4 && t.is_finite() {
            self.hits[self.len] = Hit { t, normal };
            self.len += 1;
        }
    }

    /// The hits found.
    pub fn as_slice(&self) -> &[Hit] {
        &self.hits[..self.len]
    }
}

impl Surface {
    /// The exact surface of a mesh kind; `None` for an OBJ file.
    pub fn of(mesh: &MeshSource) -> Option<Surface> {
        Some(match *mesh {
            MeshSource::Obj(_) => return None,
            MeshSource::UvSphere { radius, .. } | MeshSource::Icosphere { radius, .. } => {
                Surface::Sphere { radius: radius as f64 }
            }
            MeshSource::Cube { half_size } => Surface::Cube { half: half_size as f64 },
            MeshSource::Plane { half_size, .. } => Surface::Plane { half: half_size as f64 },
            MeshSource::Torus { major, minor, .. } => Surface::Torus {
                major: major as f64,
                minor: minor as f64,
            },
        })
    }

    /// Every point where `o + t·d` meets the surface, ascending in `t`.
    pub fn hits(&self, o: DVec3, d: DVec3) -> Hits {
        let mut out = Hits::default();
        let length = d.length();
        if !(length > 0.0 && length.is_finite() && o.is_finite()) {
            return out;
        }
        let u = d / length;
        // The closest approach to the object's origin: `o + s·u` with `o0·u = 0`; `t = (t0 + s)/|d|`.
        let t0 = -o.dot(u);
        let o0 = o + t0 * u;
        let to_t = |s: f64| (t0 + s) / length;
        match *self {
            Surface::Sphere { radius } => {
                let disc = radius * radius - o0.length_squared();
                if disc >= 0.0 {
                    let h = disc.sqrt();
                    out.push(to_t(-h), o0 - h * u);
                    out.push(to_t(h), o0 + h * u);
                }
            }
            Surface::Plane { half } => {
                if d.y != 0.0 {
                    let t = -o.y / d.y;
                    let p = o + t * d;
                    if p.x.abs() <= half && p.z.abs() <= half {
                        out.push(t, DVec3::Y);
                    }
                }
            }
            Surface::Cube { half } => cube_hits(o, d, half, &mut out),
            Surface::Torus { major, minor } => {
                for s in torus_roots(o0, u, major, minor) {
                    let p = o0 + s * u;
                    out.push(to_t(s), torus_normal(p, major, minor));
                }
            }
        }
        out
    }
}

/// The slab method: the entry and exit of `[-h, h]³`, each with its face's normal.
fn cube_hits(o: DVec3, d: DVec3, h: f64, out: &mut Hits) {
    let (mut near, mut far) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut near_n, mut far_n) = (DVec3::ZERO, DVec3::ZERO);
    for axis in 0..3 {
        let mut e = DVec3::ZERO;
        e[axis] = 1.0;
        if d[axis] == 0.0 {
            if o[axis].abs() > h {
                return;
            }
            continue;
        }
        let (a, b) = ((-h - o[axis]) / d[axis], (h - o[axis]) / d[axis]);
        // Entering through the face the ray comes toward: -e when d points along +e.
        let (t_in, t_out) = (a.min(b), a.max(b));
        let sign = d[axis].signum();
        if t_in > near {
            near = t_in;
            near_n = -sign * e;
        }
        if t_out < far {
            far = t_out;
            far_n = sign * e;
        }
    }
    if near <= far {
        out.push(near, near_n);
        out.push(far, far_n);
    }
}

/// `f(p) = (|p|² + R² − r²)² − 4R²(x² + z²)`, zero on the torus, positive outside.
fn torus_implicit(p: DVec3, major: f64, minor: f64) -> f64 {
    let a = p.length_squared() + major * major - minor * minor;
    a * a - 4.0 * major * major * (p.x * p.x + p.z * p.z)
}

/// `∇f`, the outward normal.
fn torus_normal(p: DVec3, major: f64, minor: f64) -> DVec3 {
    let a = p.length_squared() + major * major - minor * minor;
    4.0 * a * p - 8.0 * major * major * DVec3::new(p.x, 0.0, p.z)
}

/// The roots `s` of `f(o0 + s·u) = 0` for unit `u` with `o0·u = 0`, within the bounding sphere,
/// each polished by one Newton step on `f` itself.
fn torus_roots(o0: DVec3, u: DVec3, major: f64, minor: f64) -> impl Iterator<Item = f64> {
    let bound = major + minor;
    let reach = bound * bound - o0.length_squared();
    let (r2, m2) = (major * major, minor * minor);
    // |p|² = s² + |o0|²; x² + z² = q2·s² + 2·q1·s + q0.
    let c0 = o0.length_squared() + r2 - m2;
    let (q2, q1, q0) = (
        u.x * u.x + u.z * u.z,
        o0.x * u.x + o0.z * u.z,
        o0.x * o0.x + o0.z * o0.z,
    );
    let c = [
        c0 * c0 - 4.0 * r2 * q0,
        -8.0 * r2 * q1,
        2.0 * c0 - 4.0 * r2 * q2,
        0.0,
        1.0,
    ];
    let roots = if reach > 0.0 {
        let h = reach.sqrt() * (1.0 + 1e-9);
        roots_in(&c, -h, h)
    } else {
        Default::default()
    };
    (0..roots.len).map(move |k| {
        let s = roots.values[k];
        let p = o0 + s * u;
        let slope = torus_normal(p, major, minor).dot(u);
        let step = torus_implicit(p, major, minor) / slope;
        if step.is_finite() && step.abs() < 1e-6 {
            s - step
        } else {
            s
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_hits_are_exact() {
        let s = Surface::Sphere { radius: 2.0 };
        let h = s.hits(DVec3::new(0.0, 0.0, 5.0), DVec3::new(0.0, 0.0, -2.0));
        assert_eq!(h.len, 2);
        assert_eq!((h.hits[0].t, h.hits[1].t), (1.5, 3.5));
        assert!((h.hits[0].normal.normalize() - DVec3::Z).length() < 1e-15);
        // Off centre: x = 1.2 meets the sphere at z = ±1.6.
        let h = s.hits(DVec3::new(1.2, 0.0, 5.0), -DVec3::Z);
        assert!((h.hits[0].t - 3.4).abs() < 1e-14 && (h.hits[1].t - 6.6).abs() < 1e-14);
        let n = h.hits[0].normal.normalize();
        assert!((n - DVec3::new(0.6, 0.0, 0.8)).length() < 1e-15, "{n}");
        assert_eq!(s.hits(DVec3::new(2.01, 0.0, 5.0), -DVec3::Z).len, 0);
    }

    #[test]
    fn plane_and_cube() {
        let p = Surface::Plane { half: 1.0 };
        let h = p.hits(DVec3::new(0.5, 2.0, 0.0), DVec3::new(0.0, -4.0, 0.0));
        assert_eq!((h.len, h.hits[0].t, h.hits[0].normal), (1, 0.5, DVec3::Y));
        assert_eq!(p.hits(DVec3::new(1.5, 2.0, 0.0), -DVec3::Y).len, 0);
        let c = Surface::Cube { half: 0.5 };
        let h = c.hits(DVec3::new(0.2, 0.1, 3.0), -DVec3::Z);
        assert_eq!(h.len, 2);
        assert_eq!((h.hits[0].t, h.hits[0].normal), (2.5, DVec3::Z));
        assert_eq!((h.hits[1].t, h.hits[1].normal), (3.5, -DVec3::Z));
        let h = c.hits(DVec3::new(3.0, 0.0, 0.0), DVec3::new(-1.0, 0.1, 0.0));
        assert_eq!(h.hits[0].normal, DVec3::X);
        assert_eq!(c.hits(DVec3::new(0.6, 0.0, 3.0), -DVec3::Z).len, 0);
    }

    #[test]
    fn torus_along_its_plane_meets_four_times() {
        let t = Surface::Torus {
            major: 1.0,
            minor: 0.25,
        };
        let h = t.hits(DVec3::new(-3.0, 0.0, 0.0), DVec3::X);
        let ts: Vec<f64> = h.as_slice().iter().map(|h| h.t).collect();
        let expect = [1.75, 2.25, 3.75, 4.25];
        assert_eq!(ts.len(), 4, "{ts:?}");
        for (a, b) in ts.iter().zip(expect) {
            assert!((a - b).abs() < 1e-14, "{ts:?}");
        }
        let normals: Vec<DVec3> = h.as_slice().iter().map(|h| h.normal.normalize()).collect();
        assert!((normals[0] + DVec3::X).length() < 1e-12 && (normals[1] - DVec3::X).length() < 1e-12);
        // Down the axis: through the hole.
        assert_eq!(t.hits(DVec3::new(0.0, 3.0, 0.0), -DVec3::Y).len, 0);
        // Down through the tube's centre line: two hits at y = ±0.25.
        let h = t.hits(DVec3::new(0.0, 3.0, 1.0), DVec3::new(0.0, -2.0, 0.0));
        assert_eq!(h.len, 2);
        assert!((h.hits[0].t - 1.375).abs() < 1e-14 && (h.hits[1].t - 1.625).abs() < 1e-14);
    }

    #[test]
    fn torus_hits_lie_on_the_surface_from_any_side() {
        let (major, minor) = (1.0, 0.35);
        let t = Surface::Torus { major, minor };
        let mut seed = 11u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut hits = 0;
        for _ in 0..5000 {
            let o = DVec3::new(next(), next(), next()) * 6.0;
            let target = DVec3::new(next(), next() * 0.4, next()) * 1.2;
            for h in t.hits(o, (target - o) * 0.7).as_slice() {
                let p = o + h.t * (target - o) * 0.7;
                let ring = DVec3::new(p.x, 0.0, p.z).normalize() * major;
                assert!(((p - ring).length() - minor).abs() < 1e-12, "{p}");
                hits += 1;
            }
        }
        assert!(hits > 4000, "{hits}");
    }
}
