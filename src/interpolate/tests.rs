use super::*;

#[derive(Clone, Copy, Debug, PartialEq)]
struct S {
    a: Vec3,
    b: f32,
    c: [f32; 2],
}
crate::varyings!(S { a, b, c });

#[test]
fn struct_varyings_are_weighted_field_by_field() {
    let x = S {
        a: Vec3::X,
        b: 1.0,
        c: [1.0, 0.0],
    };
    let y = S {
        a: Vec3::Y,
        b: 2.0,
        c: [0.0, 1.0],
    };
    let z = S {
        a: Vec3::Z,
        b: 4.0,
        c: [2.0, 2.0],
    };
    let r = S::weighted(&x, &y, &z, 0.5, 0.25, 0.25);
    assert_eq!(r.a, Vec3::new(0.5, 0.25, 0.25));
    assert_eq!(r.b, 0.5 + 0.5 + 1.0);
    assert_eq!(r.c, [1.0, 0.75]);
}

#[test]
fn planes_reproduce_the_weighted_sum() {
    // Arbitrary λ/w planes and varyings: the plane route equals the direct GL formula.
    let v = [
        Vec3::new(1.0, 2.0, 3.0),
        Vec3::new(-4.0, 0.5, 2.0),
        Vec3::new(0.0, 7.0, -1.0),
    ];
    let q = [(0.3, 0.01, -0.02), (0.2, -0.015, 0.01), (0.1, 0.004, 0.012)];
    let planes = VaryingPlanes::new([&v[0], &v[1], &v[2]], q);
    for (i, j) in [(0.0, 0.0), (3.0, 5.0), (10.0, 2.0)] {
        let qk: Vec<f32> = q.iter().map(|p| p.0 + p.1 * i + p.2 * j).collect();
        let direct = interpolate(&v, perspective_weights(qk[0], qk[1], qk[2]));
        let via = planes.pixel(&planes.row_start(j), i, 1.0 / (qk[0] + qk[1] + qk[2]));
        assert!((direct - via).length() < 1e-5, "{direct} vs {via}");
    }
}

/// A hand-written varyings type: its components only, the default arithmetic.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Pair(f32, f32);
impl Varyings for Pair {
    const COMPONENTS: usize = 2;
    fn write_components(&self, out: &mut [f32]) {
        out[..2].copy_from_slice(&[self.0, self.1]);
    }
    fn from_components(c: &[f32]) -> Self {
        Pair(c[0], c[1])
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct WithPair {
    a: Vec3,
    p: Pair,
}
crate::varyings!(WithPair { a, p });

#[test]
fn components_round_trip_in_field_order() {
    const { assert!(S::COMPONENTS == 6) };
    let x = S {
        a: Vec3::new(1.0, 2.0, 3.0),
        b: 4.0,
        c: [5.0, 6.0],
    };
    let mut flat = [0.0; MAX_COMPONENTS];
    x.write_components(&mut flat);
    assert_eq!(flat[..7], [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 0.0]);
    assert_eq!(S::from_components(&flat), x);
    // Tuples and nested arrays, (), and the lanes' limit.
    type T = (Vec4, [Vec2; 3], f32, ());
    const { assert!(T::COMPONENTS == 11) };
    let t: T = (
        Vec4::new(1.0, 2.0, 3.0, 4.0),
        [Vec2::new(5.0, 6.0), Vec2::new(7.0, 8.0), Vec2::new(9.0, 10.0)],
        11.0,
        (),
    );
    t.write_components(&mut flat);
    assert_eq!(flat[..11], core::array::from_fn::<f32, 11, _>(|k| k as f32 + 1.0));
    assert_eq!(T::from_components(&flat), t);
    assert!(fits_lanes::<[f32; LANE_COMPONENTS]>() && !fits_lanes::<[f32; LANE_COMPONENTS + 1]>());
    assert!(fits_lanes::<()>(), "nothing to interpolate fits");
    // A hand-written field counts its components like any other.
    const { assert!(WithPair::COMPONENTS == 5 && <(f32, Pair)>::COMPONENTS == 3) };
    let w = WithPair {
        a: Vec3::new(1.0, 2.0, 3.0),
        p: Pair(4.0, 5.0),
    };
    w.write_components(&mut flat);
    assert_eq!(flat[..5], [1.0, 2.0, 3.0, 4.0, 5.0]);
    assert_eq!(WithPair::from_components(&flat), w);
}

#[test]
fn default_arithmetic_is_the_built_in_arithmetic() {
    let (x, y, z) = (Pair(1.5, -2.0), Pair(0.25, 3.0), Pair(-7.0, 0.125));
    let as_vec = |p: Pair| Vec2::new(p.0, p.1);
    let bits = |p: Pair| [p.0.to_bits(), p.1.to_bits()];
    let vbits = |v: Vec2| [v.x.to_bits(), v.y.to_bits()];
    for (a, b, c) in [(0.3, 0.5, 0.2), (1.0, 0.0, 0.0), (-0.1, 1e-7, 1.1)] {
        let w = Vec2::weighted(&as_vec(x), &as_vec(y), &as_vec(z), a, b, c);
        assert_eq!(bits(Pair::weighted(&x, &y, &z, a, b, c)), vbits(w));
        assert_eq!(
            bits(Pair::affine(&x, &y, a)),
            vbits(Vec2::affine(&as_vec(x), &as_vec(y), a))
        );
        assert_eq!(bits(Pair::scaled(&x, b)), vbits(Vec2::scaled(&as_vec(x), b)));
    }
}

#[test]
fn lanes_are_bit_identical_to_the_type_arithmetic() {
    // Random planes and offsets, 13 components (as the chromatic shader's varyings).
    type V = (Vec3, Vec3, Vec3, Vec3, f32);
    let mut bits = crate::xorshift(0x9e37_79b9_7f4a_7c15);
    let mut r = || (bits() >> 40) as f32 / (1u64 << 24) as f32 * 200.0 - 100.0;
    for _ in 0..2000 {
        let mut v = || {
            (
                Vec3::new(r(), r(), r()),
                Vec3::new(r(), r(), r()),
                Vec3::new(r(), r(), r()),
                Vec3::new(r(), r(), r()),
                r(),
            )
        };
        let planes = VaryingPlanes {
            c: v(),
            dx: v(),
            dy: v(),
        };
        let (i, j, w) = (r().abs().floor(), r().abs().floor(), r().abs() * 0.01 + 1e-3);
        let bits = |x: &V| {
            let mut f = [0.0; MAX_COMPONENTS];
            x.write_components(&mut f);
            f.map(f32::to_bits)
        };
        let direct = planes.pixel(&planes.row_start(j), i, w);
        let row = planes.to_lanes().row::<V>(j);
        assert_eq!(bits(&row.pixel::<V>(i, w)), bits(&direct), "at ({i}, {j}), w = {w}");
        assert_eq!(
            bits(&planes.span_pixel(&planes.span_row(&planes.to_lanes(), j), i, w)),
            bits(&direct)
        );
        // The quad: lane l is pixel i + l with its own w.
        let mut quad = [Vec4::ZERO; MAX_COMPONENTS];
        let ws = Vec4::new(w, w * 1.5, w * 0.5, w * 3.0);
        row.quad::<V>(Vec4::splat(i) + Vec4::new(0.0, 1.0, 2.0, 3.0), ws, &mut quad);
        for l in 0..4 {
            let one = planes.pixel(&planes.row_start(j), i + l as f32, ws[l]);
            assert_eq!(bits(&quad_pixel::<V>(&quad, l)), bits(&one), "lane {l}");
        }
    }
}

#[test]
fn lerp_hits_both_ends() {
    assert_eq!(f32::lerp(&2.0, &6.0, 0.0), 2.0);
    assert_eq!(f32::lerp(&2.0, &6.0, 1.0), 6.0);
    assert_eq!(f32::lerp(&2.0, &6.0, 0.25), 3.0);
}

#[test]
fn equal_w_gives_window_weights() {
    // With equal w the perspective weights equal the window-space ones.
    let w = 3.0f32;
    let [a, b, c] = perspective_weights(0.2 / w, 0.3 / w, 0.5 / w);
    assert!((a - 0.2).abs() < 1e-6 && (b - 0.3).abs() < 1e-6 && (c - 0.5).abs() < 1e-6);
}
