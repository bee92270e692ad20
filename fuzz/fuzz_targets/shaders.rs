//! The sampler, the shaders and the optics on arbitrary directions and uniforms.
//!
//! A small cube map (faces of 1 to 8 texels, any bytes) is sampled along any direction (zero,
//! NaN, ±∞, denormal, huge) with either filter, seamless or not: every value must be finite and
//! in [0, 1]. The four shaders run their vertex and fragment stages, per vertex and per fragment,
//! on any matrices and parameters: no panic; the slide shaders' eight-vertex stages give each
//! lane the bits of the one-vertex stage (any NaN as one). The optics take any floats: no panic,
//! never NaN, reflectances in [0, 1].

#![no_main]

use glam::{Mat3, Mat4, Vec3, Vec4};
use libfuzzer_sys::fuzz_target;
use prism::texture::{CubeMap, CubeSampler, Filter, ZeroDirection};
use prism_fuzz::Bytes;
use prism_shaders::glsl::SamplerCube;
use prism_shaders::optics;
use prism_shaders::{Chromatic, Fresnel, Light, PhongMaterial, PhongRefract, Plain, Transforms, VertexIn};

/// `first` and seven more vertices from the bytes.
fn eight_vertices(b: &mut Bytes, first: VertexIn) -> [VertexIn; 8] {
    std::array::from_fn(|l| match l {
        0 => first,
        _ => VertexIn {
            position: b.vec3(),
            normal: b.vec3(),
        },
    })
}

fn mat4(b: &mut Bytes) -> Mat4 {
    match b.choose(3) {
        0 => Mat4::IDENTITY,
        1 => Mat4::from_cols(b.vec4(), b.vec4(), b.vec4(), b.vec4()),
        _ => Mat4::perspective_rh_gl(b.f32(), b.f32(), b.f32(), b.f32()) * Mat4::from_translation(b.vec3()),
    }
}

fn transforms(b: &mut Bytes) -> Transforms {
    if b.bool() {
        Transforms::new(mat4(b), mat4(b), mat4(b))
    } else {
        Transforms {
            model_view: mat4(b),
            projection: mat4(b),
            normal_matrix: Mat3::from_cols(b.vec3(), b.vec3(), b.vec3()),
            texture_matrix: mat4(b),
        }
    }
}

/// The sampler's value must be finite and in [0, 1], whatever the direction.
struct Checked<'a>(CubeSampler<'a>);

impl SamplerCube for Checked<'_> {
    fn texture(&self, dir: Vec3) -> Vec4 {
        let v = self.0.texture(dir);
        assert!(
            v.is_finite() && v.cmpge(Vec4::ZERO).all() && v.cmple(Vec4::ONE).all(),
            "texture({dir}) = {v}"
        );
        for c in 0..5 {
            let x = self.0.texture_channel(dir, c);
            assert!((0.0..=1.0).contains(&x), "texture_channel({dir}, {c}) = {x}");
            if c < 4 {
                assert_eq!(x.to_bits(), v[c].to_bits(), "channel {c} of texture({dir})");
            }
        }
        v
    }
}

fn optics_in_range(b: &mut Bytes) {
    let (n_i, n_t, theta, c) = (b.f32(), b.f32(), b.f32(), b.f32());
    let f = optics::fresnel_exact(n_i, n_t, theta);
    for x in [
        f.rs,
        f.rp,
        f.r,
        f.t,
        optics::rs_angle_form(n_i, n_t, theta),
        optics::rp_angle_form(n_i, n_t, theta),
        optics::schlick(n_i, n_t, c),
        optics::schlick_f0(n_i, n_t),
        optics::normal_incidence_reflectance(n_i, n_t),
    ] {
        assert!((0.0..=1.0).contains(&x), "{n_i} {n_t} {theta} {c}: {x}");
    }
    for angle in [optics::snell(n_i, n_t, theta), optics::critical_angle(n_i, n_t)] {
        assert!(
            angle.is_none_or(|a| (0.0..=1.571).contains(&a)),
            "{n_i} {n_t} {theta}: {angle:?}"
        );
    }
    let _ = optics::lecture_refraction(b.vec3(), b.vec3(), b.f32());
}

/// `x`'s bits, any NaN as `f32::NAN`'s (Rust leaves a NaN's sign and payload unspecified).
fn canonical(x: f32) -> u32 {
    if x.is_nan() { f32::NAN.to_bits() } else { x.to_bits() }
}

/// Eight lanes against eight one-vertex calls, output by output as floats.
fn same_lanes<T>(lanes: &[(Vec4, T); 8], one: impl Fn(usize) -> (Vec4, T), floats: impl Fn(&Vec4, &T) -> Vec<f32>) {
    for (l, (p, v)) in lanes.iter().enumerate() {
        let (q, w) = one(l);
        let (a, b) = (floats(p, v), floats(&q, &w));
        assert_eq!(
            a.iter().map(|&x| canonical(x)).collect::<Vec<_>>(),
            b.iter().map(|&x| canonical(x)).collect::<Vec<_>>(),
            "lane {l}: {a:?} against {b:?}"
        );
    }
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes::new(data);
    let size = b.range(1, 8);
    let faces: Vec<Vec<u8>> = (0..6).map(|_| (0..size * size * 4).map(|_| b.u8()).collect()).collect();
    let cube = CubeMap::from_rgba8(size, std::array::from_fn(|i| faces[i].as_slice())).expect("a valid cube map");
    let filter = [Filter::Nearest, Filter::Linear][b.choose(2)];
    let zero = [ZeroDirection::FaceCentre, ZeroDirection::Zero][b.choose(2)];
    let env = Checked(CubeSampler::new(&cube, filter, b.bool()).with_zero_direction(zero));
    for _ in 0..4 {
        env.texture(b.vec3());
    }
    optics_in_range(&mut b);

    let t = transforms(&mut b);
    let v = VertexIn {
        position: b.vec3(),
        normal: b.vec3(),
    };
    match b.choose(4) {
        0 => {
            let s = Fresnel {
                eta: b.f32(),
                fresnel_power: b.f32(),
            };
            let _ = s.fragment(&env, &s.vertex(&t, &v).1);
            let _ = s.fragment_per_fragment(&t, &env, &s.vertex_per_fragment(&t, &v).1);
            let eight = eight_vertices(&mut b, v);
            same_lanes(
                &s.vertex8(&t, &eight),
                |l| s.vertex(&t, &eight[l]),
                |p, v| {
                    [
                        p.to_array().as_slice(),
                        &v.reflect.to_array(),
                        &v.refract.to_array(),
                        &[v.ratio],
                    ]
                    .concat()
                },
            );
        }
        1 => {
            let s = Chromatic {
                eta_r: b.f32(),
                eta_g: b.f32(),
                eta_b: b.f32(),
                fresnel_power: b.f32(),
            };
            let _ = s.fragment(&env, &s.vertex(&t, &v).1);
            let _ = s.fragment_per_fragment(&t, &env, &s.vertex_per_fragment(&t, &v).1);
            let eight = eight_vertices(&mut b, v);
            same_lanes(
                &s.vertex8(&t, &eight),
                |l| s.vertex(&t, &eight[l]),
                |p, v| {
                    let directions = [v.reflect, v.refract_r, v.refract_g, v.refract_b].map(|d| d.to_array());
                    [p.to_array().as_slice(), directions.as_flattened(), &[v.ratio]].concat()
                },
            );
        }
        2 => {
            let light = |b: &mut Bytes| match b.choose(3) {
                0 => Light::point(b.vec3()),
                1 => Light::directional(b.vec3()),
                _ => Light::spot(b.vec3(), b.vec3(), b.f32(), b.f32()),
            };
            let s = PhongRefract {
                material: PhongMaterial {
                    shininess: b.f32(),
                    transmission_exponent: b.f32(),
                    index: b.f32(),
                    ..PhongMaterial::default()
                },
                lights: (0..b.range(0, 10)).map(|_| light(&mut b)).collect(),
                global_ambient: b.vec3(),
                outside_index: b.f32(),
            };
            let _ = s.fragment(&env, &s.vertex(&t, &v).1);
            let _ = s.fragment_per_fragment(&t, &env, &s.vertex_per_fragment(&t, &v).1);
        }
        _ => {
            let s = Plain { color: b.vec4() };
            let _ = s.fragment(&env, &s.vertex(&t, &v).1);
            let _ = s.fragment_per_fragment(&s.vertex_per_fragment(&t, &v).1);
        }
    }
});
