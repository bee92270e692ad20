//! Unit tests of the light model, term by term.

use super::*;
use glam::Mat4;

struct Black;
impl SamplerCube for Black {
    fn texture(&self, _dir: Vec3) -> Vec4 {
        Vec4::ZERO
    }
}

/// A material with only the coefficients a test sets.
fn bare() -> PhongMaterial {
    PhongMaterial {
        emission: Vec3::ZERO,
        ambient: Vec3::ZERO,
        diffuse: Vec3::ZERO,
        specular: Vec3::ZERO,
        shininess: 1.0,
        transmission: Vec3::ZERO,
        transmission_exponent: 1.0,
        index: CROWN_GLASS.index,
    }
}

fn shader(material: PhongMaterial, light: Light) -> PhongRefract {
    PhongRefract {
        material,
        lights: vec![light],
        global_ambient: Vec3::ZERO,
        ..PhongRefract::default()
    }
}

const P: Vec3 = Vec3::new(0.0, 0.0, -5.0);

#[test]
fn diffuse_is_n_dot_l_and_clamped_behind() {
    let s = shader(
        PhongMaterial {
            diffuse: Vec3::ONE,
            ..bare()
        },
        Light::directional(Vec3::new(0.0, 1.0, 1.0)),
    );
    let c = s.light_model(P, Vec3::Z);
    assert!((c.x - core::f32::consts::FRAC_1_SQRT_2).abs() < 1e-6, "{c}");
    assert_eq!(s.light_model(P, -Vec3::Z), Vec4::new(0.0, 0.0, 0.0, 1.0));
}

#[test]
fn emission_and_global_ambient() {
    let mut s = shader(
        PhongMaterial {
            emission: Vec3::new(0.1, 0.0, 0.0),
            ambient: Vec3::ONE,
            ..bare()
        },
        Light::default(),
    );
    s.global_ambient = Vec3::splat(0.25);
    assert!((s.light_model(P, Vec3::Z) - Vec4::new(0.35, 0.25, 0.25, 1.0)).length() < 1e-6);
}

#[test]
fn point_light_attenuates_quadratically() {
    let light = Light {
        constant_attenuation: 0.0,
        quadratic_attenuation: 1.0,
        ..Light::point(P + 2.0 * Vec3::Z)
    };
    let s = shader(
        PhongMaterial {
            diffuse: Vec3::ONE,
            ..bare()
        },
        light,
    );
    assert!((s.light_model(P, Vec3::Z).x - 0.25).abs() < 1e-6);
}

#[test]
fn spot_cone_and_exponent() {
    let above = P + Vec3::Z;
    let inside = Light::spot(above, -Vec3::Z, 30.0, 2.0);
    let aside = Light::spot(above, Vec3::new(1.0, 0.0, -1.0), 30.0, 2.0); // 45° off axis
    let wide = Light::spot(above, Vec3::new(1.0, 0.0, -1.0), 180.0, 2.0); // GL's "no cone"
    let (l, _) = inside.direction_from(P);
    assert!((inside.spot_factor(l) - 1.0).abs() < 1e-6);
    assert_eq!(aside.spot_factor(l), 0.0);
    assert_eq!(wide.spot_factor(l), 1.0);
    let edge = Light::spot(above, Vec3::new(1.0, 0.0, -1.0), 60.0, 2.0);
    assert!((edge.spot_factor(l) - 0.5).abs() < 1e-6); // cos²45°
}

#[test]
fn no_highlight_on_the_unlit_side() {
    let m = PhongMaterial {
        specular: Vec3::ONE,
        shininess: 0.0,
        ..bare()
    };
    let s = shader(m, Light::directional(-Vec3::Z));
    assert_eq!(s.light_model(P, Vec3::Z).truncate(), Vec3::ZERO);
    let lit = shader(m, Light::directional(Vec3::Z));
    assert!((lit.light_model(P, Vec3::Z).x - 1.0).abs() < 1e-6);
}

#[test]
fn light_from_behind_is_transmitted_toward_the_viewer() {
    let m = PhongMaterial {
        transmission: Vec3::splat(0.5),
        ..bare()
    };
    let behind = shader(m, Light::directional(-Vec3::Z));
    assert!((behind.light_model(P, Vec3::Z).x - 0.5).abs() < 1e-6);
    let in_front = shader(m, Light::directional(Vec3::Z));
    assert_eq!(in_front.light_model(P, Vec3::Z).x, 0.0);
}

#[test]
fn colour_is_clamped() {
    let s = shader(
        PhongMaterial {
            emission: Vec3::splat(3.0),
            ..bare()
        },
        Light::default(),
    );
    assert_eq!(s.light_model(P, Vec3::Z), Vec4::ONE);
}

#[test]
fn per_fragment_agrees_with_per_vertex_at_a_vertex() {
    let s = PhongRefract {
        lights: vec![
            Light::point(Vec3::new(1.0, 2.0, 0.0)),
            Light::directional(Vec3::new(-1.0, 0.5, 1.0)),
        ],
        ..PhongRefract::default()
    };
    let t = Transforms::new(
        Mat4::from_rotation_x(0.3),
        Mat4::from_translation(Vec3::new(0.0, 0.0, -4.0)),
        Mat4::perspective_rh_gl(1.0, 1.0, 0.1, 20.0),
    );
    let v = VertexIn {
        position: Vec3::new(0.2, 0.4, 0.9),
        normal: Vec3::new(0.1, 0.3, 1.0),
    };
    let (p, g) = s.vertex(&t, &v);
    let (q, f) = s.vertex_per_fragment(&t, &v);
    assert_eq!(p, q);
    let a = s.fragment(&Black, &g);
    let b = s.fragment_per_fragment(&t, &Black, &f);
    assert!((a - b).abs().max_element() < 1e-5, "{a} vs {b}");
}

#[test]
fn uniforms_have_the_hand_counted_length() {
    // 4 mat4x4 = 64; global_ambient 4; outside_index, light_count, 2 pad = 4;
    // material 6 vec4 = 24; 8 lights of 6 vec4 = 192: 288 floats.
    let s = PhongRefract::default();
    let u = s.uniforms(&Transforms::default());
    assert_eq!(u.len(), 288);
    assert_eq!(u.len(), UNIFORMS_LEN);
    assert_eq!(u[69].to_bits(), 1); // light_count
    assert_eq!(u[68], AIR.index);
}
