//! The f64 shaders against prism-shaders' f32 forms on the same inputs, and closed-form values.

use super::*;
use glam::{Vec3, Vec4};
use prism_shaders::{Chromatic, Fresnel, Light, PhongMaterial, PhongRefract, SamplerCube, SurfaceVaryings, Transforms};
use proptest::prelude::*;

/// The colour is the direction, mapped to `[0, 1]` (smooth, so f32 and f64 lookups compare).
struct Direction32;
impl SamplerCube for Direction32 {
    fn texture(&self, dir: Vec3) -> Vec4 {
        (prism_shaders::glsl::normalize(dir) * 0.5 + Vec3::splat(0.5)).extend(1.0)
    }
}
struct Direction64;
impl Environment for Direction64 {
    fn texture(&self, dir: DVec3) -> DVec4 {
        (normalize(dir) * 0.5 + DVec3::splat(0.5)).extend(1.0)
    }
}

/// Relative to f32's epsilon: `ulps` f32 ulps of a value of size about 1.
fn within(a: f32, b: f64, ulps: f64) -> bool {
    (a as f64 - b).abs() <= ulps * f32::EPSILON as f64 * b.abs().max(1.0)
}

fn surface() -> impl Strategy<Value = (Vec3, Vec3)> {
    // A point in front of the eye and a normal facing it (the common case), in f32.
    (
        (-1.0f32..1.0, -1.0f32..1.0, -6.0f32..-1.0),
        (-1.0f32..1.0, -1.0f32..1.0, 0.2f32..1.0),
    )
        .prop_map(|((x, y, z), (a, b, c))| (Vec3::new(x, y, z), Vec3::new(a, b, c).normalize()))
        .prop_filter("front facing", |(p, n)| p.normalize().dot(*n) < -0.05)
}

proptest! {
    #[test]
    fn fresnel_ratio_and_colour_agree_with_the_f32_shader((p, n) in surface(), eta in 0.5f32..0.95, power in 1.0f32..6.0) {
        let f32_shader = Fresnel { eta, fresnel_power: power };
        let t = Transforms::default();
        let i32 = prism_shaders::glsl::normalize(p);
        let v = f32_shader.varyings(&t, i32, n);
        let i = normalize(p.as_dvec3());
        let r64 = ratio(i, n.as_dvec3(), eta as f64, power as f64);
        prop_assert!(within(v.ratio, r64, 16.0), "{} vs {r64}", v.ratio);
        let s = SurfaceVaryings { ec_position: p, normal: n };
        let c32 = f32_shader.fragment_per_fragment(&t, &Direction32, &s);
        let c64 = Shader64::Fresnel { eta: eta as f64, power: power as f64 }.shade(&Direction64, p.as_dvec3(), n.as_dvec3());
        for k in 0..4 {
            prop_assert!(within(c32[k], c64[k], 32.0), "{c32} vs {c64}");
        }
    }

    #[test]
    fn chromatic_colour_agrees_with_the_f32_shader((p, n) in surface()) {
        let f32_shader = Chromatic::default();
        let s = SurfaceVaryings { ec_position: p, normal: n };
        let c32 = f32_shader.fragment_per_fragment(&Transforms::default(), &Direction32, &s);
        let shader = Shader64::Chromatic { eta: [0.65f32 as f64, 0.67f32 as f64, 0.69f32 as f64], power: 5.0 };
        let c64 = shader.shade(&Direction64, p.as_dvec3(), n.as_dvec3());
        for k in 0..4 {
            prop_assert!(within(c32[k], c64[k], 32.0), "{c32} vs {c64}");
        }
    }

    #[test]
    fn light_model_agrees_with_the_f32_shader((p, n) in surface(), lx in -3.0f32..3.0, ly in 0.5f32..3.0) {
        let lights = [
            Light { linear_attenuation: 0.05, ..Light::point(Vec3::new(lx, ly, 0.0)) },
            Light::directional(Vec3::new(0.0, 0.0, -1.0)),
            Light::spot(Vec3::new(lx, 2.0, 1.0), Vec3::new(0.1, -1.0, -0.8), 40.0, 8.0),
        ];
        let f32_shader = PhongRefract { lights: lights.to_vec(), ..PhongRefract::default() };
        let c32 = f32_shader.light_model(p, n);
        let l64: Vec<Light64> = lights.iter().map(|l| Light64 {
            position: l.position.as_dvec4(),
            ambient: l.ambient.as_dvec3(),
            diffuse: l.diffuse.as_dvec3(),
            specular: l.specular.as_dvec3(),
            spot_direction: l.spot_direction.as_dvec3(),
            spot_exponent: l.spot_exponent as f64,
            spot_cutoff: l.spot_cutoff as f64,
            attenuation: [l.constant_attenuation as f64, l.linear_attenuation as f64, l.quadratic_attenuation as f64],
        }).collect();
        let prepared = PreparedShader::PhongRefract(f32_shader.clone());
        let shader = Shader64::from_prepared(&prepared, &l64, DVec3::splat(0.2f32 as f64));
        let c64 = shader.shade(&Direction64, p.as_dvec3(), n.as_dvec3());
        // The exponents (ns = 64, nt = 16) amplify the f32 rounding of R·V and T·V.
        for k in 0..4 {
            prop_assert!((c32[k] as f64 - c64[k]).abs() < 2e-5, "{c32} vs {c64}");
        }
    }
}

#[test]
fn normal_incidence_gives_f_and_straight_refraction() {
    let eta = 1.0 / 1.5;
    let f = ((1.0 - eta) / (1.0 + eta)) * ((1.0f64 - eta) / (1.0 + eta));
    let (i, n) = (-DVec3::Z, DVec3::Z);
    assert!((ratio(i, n, eta, 5.0) - f).abs() < 1e-16);
    assert!((refract(i, n, eta) - -DVec3::Z).length() < 1e-16);
    // The mix: refract sees (0.5, 0.5, 0), reflect (0.5, 0.5, 1).
    let c = Shader64::Fresnel { eta, power: 5.0 }.shade(&Direction64, DVec3::new(0.0, 0.0, -3.0), n);
    assert!((c - DVec4::new(0.5, 0.5, f, 1.0)).abs().max_element() < 1e-15, "{c}");
}

#[test]
fn lecture_refraction_is_glsl_refract_of_minus_l() {
    let n = DVec3::new(0.2, 1.0, -0.1).normalize();
    let l = DVec3::new(0.5, 0.7, 0.3).normalize();
    let t = lecture_refraction(n, l, 0.66).unwrap();
    assert!((t - refract(-l, n, 0.66)).length() < 1e-15);
    assert!(lecture_refraction(n, DVec3::new(1.0, 0.01, 0.0).normalize(), 1.5).is_none());
}

#[test]
fn plain_is_lit_by_the_headlight_on_both_faces() {
    let shader = Shader64::Plain {
        color: DVec4::new(0.8, 0.4, 0.2, 0.5),
    };
    let p = DVec3::new(0.0, 0.0, -2.0);
    assert_eq!(shader.shade(&Direction64, p, DVec3::Z), DVec4::new(0.8, 0.4, 0.2, 0.5));
    assert_eq!(shader.shade(&Direction64, p, -DVec3::Z), DVec4::new(0.8, 0.4, 0.2, 0.5));
    let grazing = shader.shade(&Direction64, p, DVec3::X);
    assert!((grazing.x - 0.2).abs() < 1e-15);
}

#[test]
fn phong_material_default_is_taken_from_the_prepared_shader() {
    let prepared = PreparedShader::PhongRefract(PhongRefract::default());
    let Shader64::Phong(m) = Shader64::from_prepared(&prepared, &[], DVec3::ZERO) else {
        panic!("not the light model");
    };
    assert_eq!(m.shininess, PhongMaterial::default().shininess as f64);
    assert!((m.k - 1.0003f32 as f64 / 1.52f32 as f64).abs() < 1e-15);
}
