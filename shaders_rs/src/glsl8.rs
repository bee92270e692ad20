//! The vertex stages' built-ins eight vertices at a time, component-major ([`Vec3x8`],
//! [`Vec4x8`]).
//!
//! Each function computes, lane by lane, what its one-vertex form computes: [`crate::glsl`]'s
//! built-ins and glam's products, the same operations in the same order, their special cases
//! (a zero vector, total internal reflection, an overflow) as selects instead of branches. So
//! eight vertices shaded here have the bits of the same eight shaded one by one. The lanes are
//! worked as two halves of four glam `Vec4`s, so that each operation is one SIMD instruction
//! (`pow` stays glibc's `powf`, lane by lane).

use glam::{BVec4A, Mat3, Mat4, Vec4};

use crate::glsl;
use crate::lanes::{Vec3x8, WIDE, Wide, from_fn8};

/// A `vec4` of eight vertices, component-major.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vec4x8 {
    /// The eight `x` components.
    pub x: Wide,
    /// The eight `y` components.
    pub y: Wide,
    /// The eight `z` components.
    pub z: Wide,
    /// The eight `w` components.
    pub w: Wide,
}

impl Vec4x8 {
    /// `vec4(v, w)` in every lane.
    #[inline(always)]
    pub fn extend(v: &Vec3x8, w: f32) -> Vec4x8 {
        Vec4x8 {
            x: v.x,
            y: v.y,
            z: v.z,
            w: [w; WIDE],
        }
    }

    /// Its `xyz`.
    #[inline(always)]
    pub fn truncate(&self) -> Vec3x8 {
        Vec3x8 {
            x: self.x,
            y: self.y,
            z: self.z,
        }
    }

    /// Lane `l`'s vector.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> Vec4 {
        Vec4::new(self.x[l], self.y[l], self.z[l], self.w[l])
    }
}

// Each function works on the eight lanes as two halves of four, each half a glam `Vec4` (one SSE
// register on x86-64), so that every operation is one vector instruction and the special
// cases are compares and bit selects; as `[f32; 8]` loops the compiler spilled most of the
// lanes to the stack and selected lane by lane (docs/performance.md, "Vertex shading").

/// Lanes `4h..4h + 4` of `w` (`h` is 0 or 1).
#[inline(always)]
fn half(w: &Wide, h: usize) -> Vec4 {
    Vec4::from_slice(&w[4 * h..4 * h + 4])
}

/// Half `h` of each component of `v`.
#[inline(always)]
fn half3(v: &Vec3x8, h: usize) -> [Vec4; 3] {
    [half(&v.x, h), half(&v.y, h), half(&v.z, h)]
}

/// The eight lanes whose halves are `f(0)` and `f(1)`.
#[inline(always)]
fn join(mut f: impl FnMut(usize) -> Vec4) -> Wide {
    let mut w = [0.0; WIDE];
    for h in 0..2 {
        f(h).write_to_slice(&mut w[4 * h..4 * h + 4]);
    }
    w
}

/// The eight vectors whose halves (`x`, `y`, `z`) are `f(0)` and `f(1)`.
#[inline(always)]
fn join3(mut f: impl FnMut(usize) -> [Vec4; 3]) -> Vec3x8 {
    let mut v = Vec3x8::default();
    for h in 0..2 {
        let [x, y, z] = f(h);
        x.write_to_slice(&mut v.x[4 * h..4 * h + 4]);
        y.write_to_slice(&mut v.y[4 * h..4 * h + 4]);
        z.write_to_slice(&mut v.z[4 * h..4 * h + 4]);
    }
    v
}

/// `dot` of four vectors each: glam's `(x·x' + y·y') + z·z'`.
#[inline(always)]
fn dot4([x, y, z]: [Vec4; 3], [a, b, c]: [Vec4; 3]) -> Vec4 {
    (x * a + y * b) + z * c
}

/// `sqrt` of each lane (glam has none; the four calls become one `SQRTPS`).
#[inline(always)]
fn sqrt4(v: Vec4) -> Vec4 {
    Vec4::from_array(v.to_array().map(f32::sqrt))
}

/// Lane by lane, `v` where `keep` is set, else `vec3(0)` (`+0.0`, as the scalar select gives).
#[inline(always)]
fn zero_unless(keep: BVec4A, v: [Vec4; 3]) -> [Vec4; 3] {
    v.map(|c| Vec4::select(keep, c, Vec4::ZERO))
}

/// Set in the lanes whose three components are all finite.
#[inline(always)]
fn finite3([x, y, z]: [Vec4; 3]) -> BVec4A {
    x.is_finite_mask() & y.is_finite_mask() & z.is_finite_mask()
}

/// `-v`.
#[inline(always)]
pub fn neg8(v: &Vec3x8) -> Vec3x8 {
    join3(|h| half3(v, h).map(|c| -c))
}

/// `v / s`, each lane's vector by its own scalar.
#[inline(always)]
pub fn div8(v: &Vec3x8, s: &Wide) -> Vec3x8 {
    join3(|h| {
        let s = half(s, h);
        half3(v, h).map(|c| c / s)
    })
}

/// `dot(x, y)`: glam's `(x·x' + y·y') + z·z'`.
#[inline(always)]
pub fn dot8(x: &Vec3x8, y: &Vec3x8) -> Wide {
    join(|h| dot4(half3(x, h), half3(y, h)))
}

/// [`glsl::normalize`]: scaled by the largest component (glam's `max_element`, `a > b ? a : b`),
/// then divided by the length; `vec3(0)` for a zero or non-finite `v`.
#[inline(always)]
pub fn normalize8(v: &Vec3x8) -> Vec3x8 {
    let max = |a: Vec4, b: Vec4| Vec4::select(a.cmpgt(b), a, b);
    join3(|h| {
        let [x, y, z] = half3(v, h);
        let largest = max(x.abs(), max(y.abs(), z.abs()));
        let keep = largest.cmpgt(Vec4::ZERO) & largest.is_finite_mask();
        let scaled = [x / largest, y / largest, z / largest];
        let length = sqrt4(dot4(scaled, scaled));
        zero_unless(keep, scaled.map(|c| c / length))
    })
}

/// [`glsl::reflect`]: `i − (2·dot(n, i))·n`, `vec3(0)` where it overflows.
#[inline(always)]
pub fn reflect8(i: &Vec3x8, n: &Vec3x8) -> Vec3x8 {
    join3(|h| {
        let (i, n) = (half3(i, h), half3(n, h));
        let twice = Vec4::splat(2.0) * dot4(n, i);
        let r = [0, 1, 2].map(|c| i[c] - twice * n[c]);
        zero_unless(finite3(r), r)
    })
}

/// [`glsl::refract`]: `k = 1 − (η·η)·(1 − d²)`; `vec3(0)` where `k` is negative or NaN, else
/// `η·i − (η·d + sqrt(k))·n`, `vec3(0)` where that overflows.
#[inline(always)]
pub fn refract8(i: &Vec3x8, n: &Vec3x8, eta: f32) -> Vec3x8 {
    let (eta, one) = (Vec4::splat(eta), Vec4::ONE);
    join3(|h| {
        let (i, n) = (half3(i, h), half3(n, h));
        let d = dot4(n, i);
        let k = one - eta * eta * (one - d * d);
        let along = eta * d + sqrt4(k);
        let t = [0, 1, 2].map(|c| eta * i[c] - along * n[c]);
        // `!(k < 0 || k is NaN)` is the ordered `k >= 0`.
        zero_unless(k.cmpge(Vec4::ZERO) & finite3(t), t)
    })
}

/// [`glsl::pow`] lane by lane (glibc's `powf`; 0 for a negative base).
#[inline(always)]
pub fn pow8(x: &Wide, y: f32) -> Wide {
    from_fn8(|l| glsl::pow(x[l], y))
}

/// `m * v` for a `mat4`: glam's `((c0·x + c1·y) + c2·z) + c3·w`.
#[inline(always)]
pub fn mat4_mul8(m: &Mat4, v: &Vec4x8) -> Vec4x8 {
    let row = |r: usize| {
        let c = |axis: Vec4| Vec4::splat(axis[r]);
        let (c0, c1, c2, c3) = (c(m.x_axis), c(m.y_axis), c(m.z_axis), c(m.w_axis));
        join(|h| ((c0 * half(&v.x, h) + c1 * half(&v.y, h)) + c2 * half(&v.z, h)) + c3 * half(&v.w, h))
    };
    Vec4x8 {
        x: row(0),
        y: row(1),
        z: row(2),
        w: row(3),
    }
}

/// `m * v` for a `mat3`: glam's `(c0·x + c1·y) + c2·z`.
#[inline(always)]
pub fn mat3_mul8(m: &Mat3, v: &Vec3x8) -> Vec3x8 {
    let row = |r: usize| {
        let (c0, c1, c2) = (
            Vec4::splat(m.x_axis[r]),
            Vec4::splat(m.y_axis[r]),
            Vec4::splat(m.z_axis[r]),
        );
        join(|h| (c0 * half(&v.x, h) + c1 * half(&v.y, h)) + c2 * half(&v.z, h))
    };
    Vec3x8 {
        x: row(0),
        y: row(1),
        z: row(2),
    }
}

#[cfg(test)]
mod tests {
    use glam::{Mat4, Vec3};

    use crate::lanes::{WIDE, from_fn8};
    use crate::transforms::{SurfaceVaryings, Transforms, VertexIn};
    use crate::{Chromatic, Fresnel};

    /// Adversarial components: zeros of both signs, subnormals, the largest finite values,
    /// infinities, NaN, and ordinary values of either sign.
    const SPECIAL: [f32; 12] = [
        0.0,
        -0.0,
        1e-40,
        -1e-40,
        f32::MAX,
        -f32::MAX,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
        1.0,
        -0.5,
        3e-20,
    ];

    /// A xorshift stream of floats in `[-1, 1)`.
    fn stream(mut seed: u64) -> impl FnMut() -> f32 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 40) as f32 / (1u64 << 23) as f32 - 1.0
        }
    }

    /// The bits of a vertex's outputs, every NaN as one (Rust leaves a NaN's sign and payload
    /// unspecified, and the compiler may swap the operands of an addition that makes one).
    fn bits<T: Copy>(v: &[T], components: impl Fn(&T) -> Vec<f32>) -> Vec<Vec<u32>> {
        v.iter()
            .map(|o| components(o).iter().map(|&c| canonical(c)).collect())
            .collect()
    }

    /// `c`'s bits, a NaN's as `f32::NAN`'s.
    fn canonical(c: f32) -> u32 {
        if c.is_nan() { f32::NAN.to_bits() } else { c.to_bits() }
    }

    /// Eight vertices shaded in lanes give, lane by lane, the bits of the eight shaded one by
    /// one: for the surface stage and both slide shaders, on ordinary vertices (in front of a
    /// perspective camera, with a texture matrix) and on adversarial ones (zero, subnormal,
    /// huge, infinite and NaN positions and normals), with indices at, below and above 1.
    #[test]
    fn eight_vertices_in_lanes_are_eight_vertex_calls() {
        let mut next = stream(0x2545_f491_4f6c_dd1d);
        let projection = Mat4::perspective_rh_gl(0.8, 1.4, 0.1, 50.0);
        let view = Mat4::look_at_rh(Vec3::new(0.4, 0.3, 3.5), Vec3::ZERO, Vec3::Y);
        let mut t = Transforms::new(
            Mat4::from_rotation_x(0.3) * Mat4::from_scale(Vec3::new(1.0, 2.0, 0.5)),
            view,
            projection,
        );
        t.texture_matrix = Mat4::from_rotation_y(0.9) * Mat4::from_translation(Vec3::new(0.1, 0.0, -0.2));
        let mut groups = 0;
        for round in 0..6_000 {
            let v: [VertexIn; WIDE] = from_fn8(|l| {
                let mut c = || {
                    if round % 3 == 0 && (round + l) % 4 == 0 {
                        SPECIAL[(next().to_bits() as usize) % SPECIAL.len()]
                    } else {
                        next() * 2.0
                    }
                };
                VertexIn {
                    position: Vec3::new(c(), c(), c()),
                    normal: Vec3::new(c(), c(), c()),
                }
            });
            let (position, surface) = SurfaceVaryings::vertex8(&t, &v);
            for (l, v) in v.iter().enumerate() {
                let (p, s) = SurfaceVaryings::vertex(&t, v);
                assert_eq!(
                    bits(&[position.lane(l)], |p| p.to_array().to_vec()),
                    bits(&[p], |p| p.to_array().to_vec())
                );
                let surface_bits = |s: &SurfaceVaryings| [s.ec_position.to_array(), s.normal.to_array()].concat();
                assert_eq!(
                    bits(&[surface.lane(l)], surface_bits),
                    bits(&[s], surface_bits),
                    "{v:?}"
                );
            }
            let eta = [0.0, 1e-6, 0.66, 1.0 - 1e-7, 1.0, 1.5, 1e30][round % 7];
            let chromatic = Chromatic {
                eta_r: eta,
                eta_g: 0.67,
                eta_b: eta * 1.01,
                fresnel_power: [5.0, 0.5, 1.0][round % 3],
            };
            let lanes = chromatic.vertex8(&t, &v);
            for (l, v) in v.iter().enumerate() {
                let (p, c) = chromatic.vertex(&t, v);
                let (lp, lc) = lanes[l];
                assert_eq!(lp.to_array().map(canonical), p.to_array().map(canonical), "{v:?}");
                let all = |c: &crate::ChromaticVaryings| {
                    let [a, b, d, e] = [c.reflect, c.refract_r, c.refract_g, c.refract_b].map(|v| v.to_array());
                    [a, b, d, e, [c.ratio; 3]].concat()
                };
                assert_eq!(bits(&[lc], all), bits(&[c], all), "{v:?} at eta {eta}");
            }
            let fresnel = Fresnel {
                eta,
                fresnel_power: 5.0,
            };
            let lanes = fresnel.vertex8(&t, &v);
            for (l, v) in v.iter().enumerate() {
                let (p, f) = fresnel.vertex(&t, v);
                let (lp, lf) = lanes[l];
                assert_eq!(lp.to_array().map(canonical), p.to_array().map(canonical), "{v:?}");
                let all =
                    |f: &crate::FresnelVaryings| [f.reflect.to_array(), f.refract.to_array(), [f.ratio; 3]].concat();
                assert_eq!(bits(&[lf], all), bits(&[f], all), "{v:?} at eta {eta}");
            }
            groups += 1;
        }
        assert_eq!(groups, 6_000);
    }
}
