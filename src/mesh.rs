//! Triangle meshes: procedural primitives and Wavefront OBJ files (`mesh/obj.rs`).
//!
//! A [`Mesh`] is what a draw consumes: positions, normals and a counter-clockwise (outward
//! facing) indexed triangle list. Not a GL stage; the vertex stage reads it. Every builder's
//! size can be counted before it is built ([`MeshSize`]), and an OBJ file's before it is parsed
//! ([`ObjCounts`]), so that a caller can refuse what is too large first.

mod obj;

pub use obj::{MAX_MESH_TRIANGLES, MAX_MESH_VERTICES, MAX_OBJ_BYTES, ObjCounts};

use std::f32::consts::{PI, TAU};
use std::fmt;
use std::path::PathBuf;

use glam::Vec3;

/// One vertex of a mesh: the slides' `MCVertex` and `MCNormal`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Vertex {
    /// Model-space position.
    pub position: Vec3,
    /// Model-space unit normal.
    pub normal: Vec3,
}

/// How large a mesh is, or will be: counted before it is built, in `u128` so that no sizes
/// overflow.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct MeshSize {
    /// Vertices.
    pub vertices: u128,
    /// Triangles.
    pub triangles: u128,
}

/// An indexed triangle mesh, counter-clockwise seen from outside.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Mesh {
    /// The vertices.
    pub vertices: Vec<Vertex>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The vertices and triangles [`Mesh::uv_sphere`] makes for these sizes, counted without
    /// building it.
    pub fn uv_sphere_size(stacks: u32, slices: u32) -> MeshSize {
        let (stacks, slices) = (u128::from(stacks.max(2)), u128::from(slices.max(3)));
        MeshSize {
            vertices: (stacks + 1) * (slices + 1),
            triangles: 2 * slices * (stacks - 1),
        }
    }

    /// The vertices and triangles [`Mesh::icosphere`] makes for `level`.
    pub fn icosphere_size(level: u32) -> MeshSize {
        let four = 4u128.pow(level.min(7));
        MeshSize {
            vertices: 10 * four + 2,
            triangles: 20 * four,
        }
    }

    /// The vertices and triangles [`Mesh::torus`] makes for these sizes.
    pub fn torus_size(rings: u32, sides: u32) -> MeshSize {
        let (rings, sides) = (u128::from(rings.max(3)), u128::from(sides.max(3)));
        MeshSize {
            vertices: (rings + 1) * (sides + 1),
            triangles: 2 * rings * sides,
        }
    }

    /// The vertices and triangles [`Mesh::cube`] makes.
    pub fn cube_size() -> MeshSize {
        MeshSize {
            vertices: 24,
            triangles: 12,
        }
    }

    /// The vertices and triangles [`Mesh::plane`] makes for `n`.
    pub fn plane_size(n: u32) -> MeshSize {
        let n = u128::from(n.max(1));
        MeshSize {
            vertices: (n + 1) * (n + 1),
            triangles: 2 * n * n,
        }
    }

    /// A UV sphere of radius `r` with `stacks` rings and `slices` segments
    /// (`2·slices·(stacks-1)` triangles).
    pub fn uv_sphere(r: f32, stacks: u32, slices: u32) -> Mesh {
        let (stacks, slices) = (stacks.max(2), slices.max(3));
        let mut vertices = Vec::new();
        for i in 0..=stacks {
            // The poles and the seam reuse exact values, so the mesh closes bit for bit.
            let (sin_phi, cos_phi) = if i == stacks {
                (0.0, -1.0)
            } else {
                (PI * i as f32 / stacks as f32).sin_cos()
            };
            for j in 0..=slices {
                let theta = TAU * (j % slices) as f32 / slices as f32;
                let n = Vec3::new(sin_phi * theta.cos(), cos_phi, -sin_phi * theta.sin());
                vertices.push(Vertex {
                    position: n * r,
                    normal: n,
                });
            }
        }
        let row = slices + 1;
        let mut indices = Vec::new();
        for i in 0..stacks {
            for j in 0..slices {
                let (a, b, c, d) = (i * row + j, (i + 1) * row + j, (i + 1) * row + j + 1, i * row + j + 1);
                if i != 0 {
                    indices.extend([a, b, d]);
                }
                if i != stacks - 1 {
                    indices.extend([b, c, d]);
                }
            }
        }
        Mesh { vertices, indices }
    }

    /// A UV sphere with about `triangles` triangles (slices = 2·stacks).
    pub fn uv_sphere_with_triangles(r: f32, triangles: u32) -> Mesh {
        let stacks = ((triangles as f32 / 4.0).sqrt().round() as u32).max(2);
        Mesh::uv_sphere(r, stacks, 2 * stacks)
    }

    /// An icosphere of radius `r`: an icosahedron subdivided `level` times (20·4^level triangles).
    pub fn icosphere(r: f32, level: u32) -> Mesh {
        let t = (1.0 + 5f32.sqrt()) / 2.0;
        let mut pos: Vec<Vec3> = [
            (-1., t, 0.),
            (1., t, 0.),
            (-1., -t, 0.),
            (1., -t, 0.),
            (0., -1., t),
            (0., 1., t),
            (0., -1., -t),
            (0., 1., -t),
            (t, 0., -1.),
            (t, 0., 1.),
            (-t, 0., -1.),
            (-t, 0., 1.),
        ]
        .iter()
        .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
        .collect();
        let mut tris: Vec<[u32; 3]> = vec![
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ];
        for _ in 0..level.min(7) {
            let mut mid = std::collections::HashMap::new();
            let mut midpoint = |a: u32, b: u32, pos: &mut Vec<Vec3>| {
                *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    pos.push(((pos[a as usize] + pos[b as usize]) * 0.5).normalize());
                    pos.len() as u32 - 1
                })
            };
            tris = tris
                .iter()
                .flat_map(|&[a, b, c]| {
                    let (ab, bc, ca) = (
                        midpoint(a, b, &mut pos),
                        midpoint(b, c, &mut pos),
                        midpoint(c, a, &mut pos),
                    );
                    [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
                })
                .collect();
        }
        Mesh {
            vertices: pos
                .iter()
                .map(|&n| Vertex {
                    position: n * r,
                    normal: n,
                })
                .collect(),
            indices: tris.into_iter().flatten().collect(),
        }
    }

    /// A torus around the y axis: ring radius `major`, tube radius `minor`.
    pub fn torus(major: f32, minor: f32, rings: u32, sides: u32) -> Mesh {
        let (rings, sides) = (rings.max(3), sides.max(3));
        let mut vertices = Vec::new();
        for i in 0..=rings {
            let u = TAU * i as f32 / rings as f32;
            let centre = Vec3::new(u.cos(), 0.0, -u.sin()) * major;
            for j in 0..=sides {
                let v = TAU * j as f32 / sides as f32;
                let n = Vec3::new(u.cos() * v.cos(), v.sin(), -u.sin() * v.cos());
                vertices.push(Vertex {
                    position: centre + n * minor,
                    normal: n,
                });
            }
        }
        let row = sides + 1;
        let mut indices = Vec::new();
        for i in 0..rings {
            for j in 0..sides {
                let (a, b, c, d) = (i * row + j, (i + 1) * row + j, (i + 1) * row + j + 1, i * row + j + 1);
                indices.extend([a, b, d, b, c, d]);
            }
        }
        Mesh { vertices, indices }
    }

    /// An axis-aligned cube of half-size `h`, flat normals (24 vertices).
    pub fn cube(h: f32) -> Mesh {
        let mut m = Mesh::default();
        for axis in 0..3 {
            for sign in [1.0f32, -1.0] {
                let mut n = Vec3::ZERO;
                n[axis] = sign;
                let (u, v) = (Vec3::new(n.y, n.z, n.x), Vec3::new(n.z, n.x, n.y));
                let base = m.vertices.len() as u32;
                for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    m.vertices.push(Vertex {
                        position: (n + u * a + v * b) * h,
                        normal: n,
                    });
                }
                // u × v = n for sign +1 and -n for sign -1: wind to face outward.
                if u.cross(v).dot(n) > 0.0 {
                    m.indices.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
                } else {
                    m.indices.extend([base, base + 2, base + 1, base, base + 3, base + 2]);
                }
            }
        }
        m
    }

    /// A square in the xz plane of half-size `h`, facing +y, split into `n`×`n` quads.
    pub fn plane(h: f32, n: u32) -> Mesh {
        let n = n.max(1);
        let mut m = Mesh::default();
        for i in 0..=n {
            for j in 0..=n {
                let (x, z) = (-h + 2.0 * h * j as f32 / n as f32, h - 2.0 * h * i as f32 / n as f32);
                m.vertices.push(Vertex {
                    position: Vec3::new(x, 0.0, z),
                    normal: Vec3::Y,
                });
            }
        }
        for i in 0..n {
            for j in 0..n {
                let (a, b) = (i * (n + 1) + j, (i + 1) * (n + 1) + j);
                m.indices.extend([a, a + 1, b + 1, a, b + 1, b]);
            }
        }
        m
    }

    /// Recomputes smooth vertex normals as area-weighted sums of face normals.
    pub fn compute_smooth_normals(&mut self) {
        let mut acc = vec![Vec3::ZERO; self.vertices.len()];
        for t in self.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| self.vertices[i as usize].position);
            let n = (b - a).cross(c - a);
            for &i in t {
                acc[i as usize] += n;
            }
        }
        for (v, n) in self.vertices.iter_mut().zip(acc) {
            v.normal = n.normalize_or_zero();
        }
    }

    /// Writes the mesh as a Wavefront OBJ with normals.
    pub fn to_obj(&self) -> String {
        let mut s = String::from("# written by prism\n");
        for v in &self.vertices {
            s += &format!("v {} {} {}\n", v.position.x, v.position.y, v.position.z);
        }
        for v in &self.vertices {
            s += &format!("vn {} {} {}\n", v.normal.x, v.normal.y, v.normal.z);
        }
        for t in self.indices.chunks_exact(3) {
            s += &format!("f {0}//{0} {1}//{1} {2}//{2}\n", t[0] + 1, t[1] + 1, t[2] + 1);
        }
        s
    }
}

/// A mesh file that could not be used.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong with it.
    pub message: String,
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for MeshError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_are_what_the_builders_make() {
        let n = |m: Mesh| MeshSize {
            vertices: m.vertices.len() as u128,
            triangles: m.triangle_count() as u128,
        };
        for a in [0, 1, 2, 3, 7] {
            for b in [0, 1, 2, 3, 5] {
                assert_eq!(
                    Mesh::uv_sphere_size(a, b),
                    n(Mesh::uv_sphere(1.0, a, b)),
                    "uv-sphere {a} {b}"
                );
                assert_eq!(Mesh::torus_size(a, b), n(Mesh::torus(1.0, 0.3, a, b)), "torus {a} {b}");
            }
            assert_eq!(Mesh::plane_size(a), n(Mesh::plane(1.0, a)), "plane {a}");
            assert_eq!(
                Mesh::icosphere_size(a.min(4)),
                n(Mesh::icosphere(1.0, a.min(4))),
                "icosphere {a}"
            );
        }
        assert_eq!(Mesh::cube_size(), n(Mesh::cube(1.0)));
        assert_eq!(
            Mesh::uv_sphere_size(u32::MAX, u32::MAX).triangles,
            2 * (u32::MAX as u128) * (u32::MAX as u128 - 1)
        );
    }

    /// Every triangle's winding agrees with its outward normal, and the mesh is closed
    /// (every edge is shared by exactly two triangles, in opposite directions).
    fn assert_closed_and_outward(m: &Mesh) {
        let mut edges = std::collections::HashMap::new();
        for t in m.indices.chunks_exact(3) {
            let p = [t[0], t[1], t[2]].map(|i| m.vertices[i as usize].position);
            let n = (p[1] - p[0]).cross(p[2] - p[0]);
            let c = (p[0] + p[1] + p[2]) / 3.0;
            assert!(n.dot(c) > 0.0, "inward triangle {t:?}");
            for k in 0..3 {
                *edges.entry((t[k], t[(k + 1) % 3])).or_insert(0) += 1;
            }
        }
        let pos = |i: u32| m.vertices[i as usize].position;
        for (&(a, b), &n) in &edges {
            assert_eq!(n, 1, "edge {a}-{b} used {n} times");
            // The reverse edge exists, possibly through a duplicated seam vertex.
            let twin = edges.keys().any(|&(c, d)| pos(c) == pos(b) && pos(d) == pos(a));
            assert!(twin, "edge {a}-{b} is open");
        }
    }

    #[test]
    fn primitives_are_closed_and_wound_outward() {
        assert_closed_and_outward(&Mesh::uv_sphere(1.0, 8, 16));
        assert_closed_and_outward(&Mesh::icosphere(1.0, 2));
        assert_closed_and_outward(&Mesh::cube(1.0));
    }

    #[test]
    fn sphere_triangle_count() {
        assert_eq!(Mesh::uv_sphere(1.0, 8, 16).triangle_count(), 2 * 16 * 7);
        let m = Mesh::uv_sphere_with_triangles(1.0, 20_000);
        assert!((19_000..21_000).contains(&m.triangle_count()), "{}", m.triangle_count());
        assert_eq!(Mesh::icosphere(1.0, 3).triangle_count(), 20 * 64);
    }

    #[test]
    fn torus_normals_point_away_from_the_ring() {
        let m = Mesh::torus(1.0, 0.25, 16, 8);
        for t in m.indices.chunks_exact(3) {
            let p = [t[0], t[1], t[2]].map(|i| m.vertices[i as usize]);
            let n = (p[1].position - p[0].position).cross(p[2].position - p[0].position);
            assert!(n.dot(p[0].normal + p[1].normal + p[2].normal) > 0.0);
        }
    }
}
