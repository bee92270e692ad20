//! Fragments in lanes.
//!
//! - Four: a `[T; 4]` built or mapped lane by lane, lane 0 first, as `std::array::from_fn` and
//!   `<[T; 4]>::map` do. Written out, so that each use compiles to four calls of its closure: the
//!   standard library's forms instantiate a chain of generic helpers for every closure (about ten
//!   times the code before inlining), and the lane-wide stages use them once per program the
//!   pipeline compiles.
//! - Eight, component-major: [`Wide`] holds one component of eight fragments, [`Vec3x8`] a `vec3`
//!   of eight. The eight-lane shader stages read their varyings in this form, so that each line
//!   of the slide is one operation on eight fragments, and an eight-lane lookup reads its
//!   directions without first gathering them from eight structs.

use glam::Vec3;

/// The lanes of the component-major form.
pub const WIDE: usize = 8;

/// One `float` of eight fragments, lane 0 first.
pub type Wide = [f32; WIDE];

/// A `vec3` of eight fragments, component-major.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vec3x8 {
    /// The eight `x` components.
    pub x: Wide,
    /// The eight `y` components.
    pub y: Wide,
    /// The eight `z` components.
    pub z: Wide,
}

impl Vec3x8 {
    /// The `vec3` whose components are `c[0]`, `c[1]`, `c[2]`.
    #[inline(always)]
    pub fn from_components(c: &[Wide]) -> Vec3x8 {
        Vec3x8 {
            x: c[0],
            y: c[1],
            z: c[2],
        }
    }

    /// Lane `l`'s vector.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> Vec3 {
        Vec3::new(self.x[l], self.y[l], self.z[l])
    }

    /// Lanes `h..h + 4` as four vectors (with `h` 0 or 4: one of two quads in eight lanes).
    #[inline(always)]
    pub fn four(&self, h: usize) -> [Vec3; 4] {
        [self.lane(h), self.lane(h + 1), self.lane(h + 2), self.lane(h + 3)]
    }

    /// Eight vectors, lane 0 first, component-major.
    #[inline(always)]
    pub fn from_lanes(v: &[Vec3; WIDE]) -> Vec3x8 {
        Vec3x8 {
            x: from_fn8(|l| v[l].x),
            y: from_fn8(|l| v[l].y),
            z: from_fn8(|l| v[l].z),
        }
    }
}

/// `[f(0), f(1), f(2), f(3)]`, in that order.
#[inline(always)]
pub fn from_fn4<U>(mut f: impl FnMut(usize) -> U) -> [U; 4] {
    [f(0), f(1), f(2), f(3)]
}

/// `[f(0), …, f(7)]`, in that order.
#[inline(always)]
pub fn from_fn8<U>(mut f: impl FnMut(usize) -> U) -> [U; WIDE] {
    [f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7)]
}

/// Two groups of four lanes as eight, `first` in lanes 0–3.
#[inline(always)]
pub fn join4<T>(first: [T; 4], second: [T; 4]) -> [T; WIDE] {
    let ([a, b, c, d], [e, f, g, h]) = (first, second);
    [a, b, c, d, e, f, g, h]
}

/// `[f(a), f(b), f(c), f(d)]` for `lanes = [a, b, c, d]`, in that order.
#[inline(always)]
pub fn map4<T, U>(lanes: [T; 4], mut f: impl FnMut(T) -> U) -> [U; 4] {
    let [a, b, c, d] = lanes;
    [f(a), f(b), f(c), f(d)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_in_order_as_the_standard_forms() {
        let mut calls = Vec::new();
        let built = from_fn4(|l| {
            calls.push(l);
            l * 10
        });
        assert_eq!(built, std::array::from_fn::<usize, 4, _>(|l| l * 10));
        let mapped = map4(built, |v| {
            calls.push(v);
            v + 1
        });
        assert_eq!(mapped, built.map(|v| v + 1));
        assert_eq!(calls, [0, 1, 2, 3, 0, 10, 20, 30]);
        assert_eq!(from_fn8(|l| l), std::array::from_fn::<usize, 8, _>(|l| l));
    }

    #[test]
    fn component_major_vectors_hold_their_lanes() {
        let v: [Vec3; WIDE] = from_fn8(|l| Vec3::new(l as f32, 10.0 + l as f32, -(l as f32)));
        let wide = Vec3x8::from_lanes(&v);
        assert_eq!(wide, Vec3x8::from_components(&[wide.x, wide.y, wide.z]));
        for (l, v) in v.iter().enumerate() {
            assert_eq!(wide.lane(l), *v);
        }
    }
}
