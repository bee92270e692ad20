//! Varyings of every layout (an array, a tuple of vectors, a struct of mixed fields, a
//! hand-written type with the trait's default arithmetic) draw the same bits on both paths.

use glam::{Mat4, Vec2, Vec3, Vec3A, Vec4};
use prism::framebuffer::ColorFormat;
use prism::mesh::{Mesh, Vertex};
use prism::state::{CullMode, State};
use prism::{Draw, Pipeline, ShadingPath, Varyings};

use super::{H, W, fb, leaves, random_triangles, show, vary};

/// The 13 floats as a struct of mixed fields.
#[derive(Clone, Copy)]
struct Split {
    a: Vec3,
    b: Vec2,
    c: Vec4,
    d: f32,
    e: Vec3A,
}
prism::varyings!(Split { a, b, c, d, e });

/// The same 13 varyings as a hand-written type: only its components, the arithmetic from the
/// trait's defaults.
#[derive(Clone, Copy)]
struct HandWritten([f32; 13]);
impl Varyings for HandWritten {
    const COMPONENTS: usize = 13;
    fn write_components(&self, out: &mut [f32]) {
        out[..13].copy_from_slice(&self.0);
    }
    fn from_components(c: &[f32]) -> Self {
        let mut a = [0.0; 13];
        a.copy_from_slice(&c[..13]);
        HandWritten(a)
    }
}

/// The 13 floats through a varyings type `T` and back (`to`, `from`), drawn on `path`.
fn draw_layout<T: Varyings>(
    geo: &(Vec<Vec4>, Vec<u32>),
    path: ShadingPath,
    to: impl Fn([f32; 13]) -> T + Sync,
    from: impl Fn(&T) -> [f32; 13] + Sync,
) -> Vec<u32> {
    let state = State::default();
    let mut f = fb(ColorFormat::Rgba32Float);
    let mut out = Vec::new();
    for part in 0..5 {
        f.clear_depth(1.0);
        let draw = Draw::new(
            &geo.0,
            &geo.1,
            |p: &Vec4| (*p, to(vary(p))),
            |frag, v: &T| show(frag, &from(v), part),
        );
        Pipeline::new().with_path(path).draw(&mut f, &state, &draw).unwrap();
        out.extend(
            (0..W * H)
                .flat_map(|i| f.color_at(i % W, i / W).to_array())
                .map(f32::to_bits),
        );
    }
    out
}

/// An array, a tuple of vectors, a struct of mixed fields and a hand-written type holding the
/// same 13 floats draw the same bits, on both paths.
#[test]
fn every_varyings_layout_draws_the_same_bits() {
    let geo = random_triangles();
    let reference = draw_layout(&geo, ShadingPath::Reference, |v| v, |v| *v);
    for path in [ShadingPath::Fast, ShadingPath::Reference] {
        let tuple = draw_layout(
            &geo,
            path,
            |v| {
                (
                    Vec3::from_slice(&v[0..3]),
                    Vec4::from_slice(&v[3..7]),
                    Vec4::from_slice(&v[7..11]),
                    Vec2::from_slice(&v[11..13]),
                )
            },
            |v| {
                let mut a = [0.0; 13];
                a[0..3].copy_from_slice(&v.0.to_array());
                a[3..7].copy_from_slice(&v.1.to_array());
                a[7..11].copy_from_slice(&v.2.to_array());
                a[11..13].copy_from_slice(&v.3.to_array());
                a
            },
        );
        assert!(tuple == reference, "tuple, {path:?}");
        let split = draw_layout(
            &geo,
            path,
            |v| Split {
                a: Vec3::from_slice(&v[0..3]),
                b: Vec2::from_slice(&v[3..5]),
                c: Vec4::from_slice(&v[5..9]),
                d: v[9],
                e: Vec3A::from_slice(&v[10..13]),
            },
            |v| {
                let mut a = [0.0; 13];
                a[0..3].copy_from_slice(&v.a.to_array());
                a[3..5].copy_from_slice(&v.b.to_array());
                a[5..9].copy_from_slice(&v.c.to_array());
                a[9] = v.d;
                a[10..13].copy_from_slice(&v.e.to_array());
                a
            },
        );
        assert!(split == reference, "struct, {path:?}");
        let hand = draw_layout(&geo, path, HandWritten, |v| v.0);
        assert!(hand == reference, "hand-written, {path:?}");
        let array = draw_layout(&geo, path, |v| v, |v| *v);
        assert!(array == reference, "array, {path:?}");
    }
}

/// A hand-written type on a lit sphere (real interpolation across shared vertices): the same
/// bits as the built-in `[f32; 13]`, on both paths.
#[test]
fn hand_written_varyings_draw_the_same_bits_on_a_sphere() {
    let sphere = Mesh::uv_sphere_with_triangles(1.0, 2000);
    let mvp = Mat4::perspective_rh_gl(50f32.to_radians(), W as f32 / H as f32, 0.1, 10.0)
        * Mat4::look_at_rh(Vec3::new(0.3, 0.4, 2.6), Vec3::ZERO, Vec3::Y);
    let vs = |v: &Vertex| {
        let (p, n) = (v.position, v.normal);
        let a = [
            p.x,
            p.y,
            p.z,
            n.x,
            n.y,
            n.z,
            p.x * n.y,
            p.y * n.z,
            p.z * n.x,
            1.0,
            0.5,
            p.x + n.x,
            p.y - n.y,
        ];
        (mvp * p.extend(1.0), a)
    };
    let fs = |v: &[f32; 13]| {
        Vec4::new(
            v[0] + v[5] * v[12],
            v[1] - v[4] * v[11],
            v[2] + v[3] + v[6] + v[7],
            v[8] * v[9] + v[10],
        )
    };
    let state = State {
        cull: CullMode::Back,
        ..State::default()
    };
    let mut a = fb(ColorFormat::Rgba32Float);
    let built_in = Draw::new(&sphere.vertices, &sphere.indices, vs, |_, v: &[f32; 13]| fs(v));
    Pipeline::new().draw(&mut a, &state, &built_in).unwrap();
    for path in [ShadingPath::Fast, ShadingPath::Reference] {
        let mut b = fb(ColorFormat::Rgba32Float);
        let hand = Draw::new(
            &sphere.vertices,
            &sphere.indices,
            |v: &Vertex| {
                let (p, x) = vs(v);
                (p, HandWritten(x))
            },
            |_, v: &HandWritten| fs(&v.0),
        );
        let r = Pipeline::new().with_path(path).draw(&mut b, &state, &hand).unwrap();
        assert!(r.stats.fragments_written > 3000);
        assert!(leaves(&a, r.stats) == leaves(&b, r.stats), "{path:?}");
    }
}
