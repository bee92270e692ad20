//! Property tests: the GLSL built-ins, the optics and the slide shaders over random input.

use core::f32::consts::FRAC_PI_2;

use glam::{Mat4, Quat, Vec3, Vec4};
use prism_shaders::glsl::{dot, normalize, pow, reflect, refract};
use prism_shaders::optics::*;
use prism_shaders::{Chromatic, Fresnel, PhongRefract, SamplerCube, Transforms, VertexIn};
use proptest::prelude::*;

/// Any finite `f32`, zero, subnormal and huge included.
fn finite() -> impl Strategy<Value = f32> {
    prop::num::f32::NORMAL | prop::num::f32::SUBNORMAL | prop::num::f32::ZERO
}

/// Any finite vector, zero included.
fn any_vec() -> impl Strategy<Value = Vec3> {
    (finite(), finite(), finite()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A vector of moderate length, possibly zero.
fn moderate_vec() -> impl Strategy<Value = Vec3> {
    (-10.0f32..10.0, -10.0f32..10.0, -10.0f32..10.0).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A unit vector (rejecting near-zero draws).
fn unit() -> impl Strategy<Value = Vec3> {
    moderate_vec()
        .prop_filter("non-zero", |v| v.length() > 1e-3)
        .prop_map(normalize)
}

/// A unit incident direction and a unit normal facing it (`dot(N, I) ≤ 0`).
fn incident_and_normal() -> impl Strategy<Value = (Vec3, Vec3)> {
    (unit(), unit()).prop_map(|(i, n)| if dot(n, i) > 0.0 { (i, -n) } else { (i, n) })
}

/// `sin` of the angle between unit vectors `a` and `b`.
fn sine(a: Vec3, b: Vec3) -> f32 {
    a.cross(b).length()
}

/// An index of refraction from the table's range and beyond.
fn index() -> impl Strategy<Value = f32> {
    1.0f32..2.5
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn reflect_keeps_unit_length((i, n) in incident_and_normal()) {
        prop_assert!((reflect(i, n).length() - 1.0).abs() < 1e-5);
    }

    #[test]
    fn refract_keeps_unit_length_and_obeys_snell((i, n) in incident_and_normal(), n_i in index(), n_t in index()) {
        let t = refract(i, n, n_i / n_t);
        // Zero exactly at total internal reflection: n_i·sin θi > n_t (within rounding).
        if t == Vec3::ZERO {
            prop_assert!(n_i * sine(i, n) > n_t * (1.0 - 1e-5), "zero T without TIR");
            return Ok(());
        }
        prop_assert!(n_i * sine(i, n) <= n_t * (1.0 + 1e-5), "T past the critical angle");
        prop_assert!((t.length() - 1.0).abs() < 1e-5, "|T| = {}", t.length());
        // n_i·sin θi = n_t·sin θt
        prop_assert!((n_i * sine(i, n) - n_t * sine(t, n)).abs() < 1e-5);
        prop_assert!(dot(t, n) <= 0.0, "T crossed the surface");
    }

    #[test]
    fn snell_angles_obey_snell(n_i in index(), n_t in index(), theta in 0.0f32..FRAC_PI_2) {
        if let Some(theta_t) = snell(n_i, n_t, theta) {
            prop_assert!((n_i * theta.sin() - n_t * theta_t.sin()).abs() < 1e-5);
            let back = snell_incident(n_i, n_t, theta_t).unwrap();
            prop_assert!((back.sin() - theta.sin()).abs() < 1e-5);
        }
    }

    #[test]
    fn tir_exactly_beyond_the_critical_angle(n_t in index(), excess in 1e-4f32..1.5, step in 1e-4f32..1.0) {
        let n_i = n_t + excess;
        let c = critical_angle(n_i, n_t).unwrap();
        prop_assert!(!is_total_internal_reflection(n_i, n_t, c), "TIR at the critical angle");
        prop_assert_eq!(snell(n_i, n_t, c).map(|t| (t - FRAC_PI_2).abs() < 2e-3), Some(true));
        let beyond = (c + step * (FRAC_PI_2 - c)).min(FRAC_PI_2);
        prop_assume!(beyond > c + 1e-4);
        prop_assert!(is_total_internal_reflection(n_i, n_t, beyond));
        prop_assert!(!is_total_internal_reflection(n_i, n_t, c * (1.0 - step.min(0.999))));
        prop_assert_eq!(fresnel_exact(n_i, n_t, beyond).r, 1.0);
        // GLSL refract agrees, away from the rounding at the critical angle itself.
        let i = Vec3::new(beyond.sin(), -beyond.cos(), 0.0);
        prop_assert_eq!(refract(i, Vec3::Y, n_i / n_t), Vec3::ZERO);
    }

    #[test]
    fn fresnel_is_a_split_of_energy(n_i in index(), n_t in index(), theta in 0.0f32..=FRAC_PI_2) {
        let f = fresnel_exact(n_i, n_t, theta);
        prop_assert!((0.0..=1.0).contains(&f.r), "R = {}", f.r);
        prop_assert!((0.0..=1.0).contains(&f.rs) && (0.0..=1.0).contains(&f.rp));
        prop_assert!((f.r + f.t - 1.0).abs() <= f32::EPSILON);
    }

    #[test]
    fn rs_equals_rp_at_normal_incidence(n_i in index(), n_t in index()) {
        let f = fresnel_exact(n_i, n_t, 0.0);
        prop_assert_eq!(f.rs, f.rp);
        prop_assert_eq!(rs_angle_form(n_i, n_t, 0.0), rp_angle_form(n_i, n_t, 0.0));
        prop_assert!((rs_angle_form(n_i, n_t, 0.0) - f.rs).abs() < 1e-7);
    }

    #[test]
    fn reflectance_goes_to_one_at_grazing(n_i in index(), n_t in index()) {
        prop_assert!(fresnel_exact(n_i, n_t, FRAC_PI_2).r > 1.0 - 1e-5);
        // ... and climbs toward it (close indices climb only very near 90°).
        let near = [1e-1f32, 1e-2, 1e-3].map(|d| fresnel_exact(n_i, n_t, FRAC_PI_2 - d).r);
        prop_assert!(near[0] <= near[1] && near[1] <= near[2], "{near:?}");
    }

    #[test]
    fn angle_forms_equal_index_forms(n_i in index(), n_t in index(), theta in 0.0f32..=FRAC_PI_2) {
        prop_assert!((rs_angle_form(n_i, n_t, theta) - rs_index_form(n_i, n_t, theta)).abs() < 2e-5);
        prop_assert!((rp_angle_form(n_i, n_t, theta) - rp_index_form(n_i, n_t, theta)).abs() < 2e-5);
    }

    #[test]
    fn lecture_vector_is_refract_of_minus_l(n in unit(), l in unit(), k in 0.3f32..2.0) {
        let n = if dot(n, l) < 0.0 { -n } else { n };
        match lecture_refraction(n, l, k) {
            Some(t) => prop_assert!((t - refract(-l, n, k)).length() < 1e-5),
            None => prop_assert_eq!(refract(-l, n, k), Vec3::ZERO),
        }
    }

    #[test]
    fn optics_never_nan(n_i in finite(), n_t in finite(), theta in finite(), c in finite()) {
        let f = fresnel_exact(n_i, n_t, theta);
        for x in [f.rs, f.rp, f.r, f.t, rs_angle_form(n_i, n_t, theta), rp_angle_form(n_i, n_t, theta),
                  rs_index_form(n_i, n_t, theta), rp_index_form(n_i, n_t, theta),
                  schlick(n_i, n_t, c), schlick_f0(n_i, n_t), normal_incidence_reflectance(n_i, n_t)] {
            prop_assert!(x.is_finite() && (0.0..=1.0).contains(&x), "{x}");
        }
        prop_assert!(snell(n_i, n_t, theta).is_none_or(f32::is_finite));
        prop_assert!(critical_angle(n_i, n_t).is_none_or(f32::is_finite));
    }

    #[test]
    fn builtins_never_nan(i in any_vec(), n in any_vec(), eta in finite(), x in finite(), y in 0.0f32..64.0) {
        prop_assert!(normalize(i).is_finite());
        prop_assert!(reflect(i, n).is_finite());
        prop_assert!(refract(i, n, eta).is_finite());
        prop_assert!(refract(normalize(i), normalize(n), eta).is_finite());
        prop_assert!(!pow(x.min(1e3), y).is_nan());
        prop_assert!(lecture_refraction(normalize(n), normalize(i), eta).is_none_or(|t| t.is_finite()));
    }

    #[test]
    fn refract_near_eta_zero_and_one((i, n) in incident_and_normal(), e in 0.0f32..1e-3) {
        for eta in [e, 1.0 - e, 1.0 + e] {
            let t = refract(i, n, eta);
            prop_assert!(t.is_finite());
            if t != Vec3::ZERO { prop_assert!((t.length() - 1.0).abs() < 1e-5); }
        }
    }

    #[test]
    fn normalize_gives_unit_length_for_any_finite_non_zero(v in any_vec()) {
        prop_assume!(v != Vec3::ZERO);
        prop_assert!((normalize(v).length() - 1.0).abs() < 1e-6);
    }
}

/// A sampler whose colour is a function of the direction.
struct DirectionColour;
impl SamplerCube for DirectionColour {
    fn texture(&self, dir: Vec3) -> Vec4 {
        (normalize(dir) * 0.5 + Vec3::splat(0.5)).extend(1.0)
    }
}

/// A camera looking at a rotated, translated object.
fn transforms() -> impl Strategy<Value = Transforms> {
    (unit(), -3.1f32..3.1, moderate_vec(), 0.5f32..2.0).prop_map(|(axis, angle, offset, scale)| {
        let model =
            Mat4::from_scale_rotation_translation(Vec3::splat(scale), Quat::from_axis_angle(axis, angle), offset);
        let view = Mat4::from_translation(Vec3::new(0.0, 0.0, -30.0));
        Transforms::new(model, view, Mat4::perspective_rh_gl(1.0, 1.0, 0.1, 100.0))
    })
}

fn vertex() -> impl Strategy<Value = VertexIn> {
    (moderate_vec(), unit()).prop_map(|(position, normal)| VertexIn { position, normal })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn eta_one_refracts_along_the_view_direction(t in transforms(), v in vertex()) {
        let shader = Fresnel { eta: 1.0, ..Fresnel::default() };
        let ec = t.model_view * v.position.extend(1.0);
        let i = normalize(ec.truncate() / ec.w);
        // A front face: the normal flipped where it faces away (no rejection of half the draws).
        let v = if dot(i, t.normal_matrix * v.normal) > 0.0 { VertexIn { normal: -v.normal, ..v } } else { v };
        let n = normalize(t.normal_matrix * v.normal);
        let d = dot(i, n);
        prop_assume!(d < -1e-3);
        let (_, out) = shader.vertex(&t, &v);
        // At eta = 1, refract's `k = 1 - (1 - d²)` equals `d²` only up to the rounding of
        // `1 - d²` (≤ 2⁻²⁵, the subtraction from 1 is then exact), and `sqrt(k)` carries that
        // error divided by `2|d|` into the coefficient of `n`: f32's own conditioning at grazing
        // view angles, not a shader error. Bound: twice that, plus a few ulps for the rest.
        let tolerance = 2.0 * 2f32.powi(-25) / (2.0 * d.abs()) + 2e-6;
        prop_assert!((out.refract - i).length() < tolerance, "{} vs {} (i·n = {d})", out.refract, i);
    }

    #[test]
    fn ratio_is_f_at_normal_incidence(eta in 0.05f32..3.0, depth in 0.5f32..50.0) {
        let shader = Fresnel { eta, ..Fresnel::default() };
        let v = VertexIn { position: Vec3::new(0.0, 0.0, -depth), normal: Vec3::Z };
        let (_, out) = shader.vertex(&Transforms::default(), &v);
        let f = ((1.0 - eta) * (1.0 - eta)) / ((1.0 + eta) * (1.0 + eta));
        prop_assert!((out.ratio - f).abs() < 1e-6, "{} vs {f}", out.ratio);
    }

    #[test]
    fn chromatic_with_equal_etas_is_fresnel(t in transforms(), v in vertex(), eta in 0.3f32..1.5, power in 0.5f32..8.0) {
        let fresnel = Fresnel { eta, fresnel_power: power };
        let chromatic = Chromatic { eta_r: eta, eta_g: eta, eta_b: eta, fresnel_power: power };
        let (p, f) = fresnel.vertex(&t, &v);
        let (q, c) = chromatic.vertex(&t, &v);
        prop_assert_eq!(p, q);
        prop_assert_eq!(fresnel.fragment(&DirectionColour, &f), chromatic.fragment(&DirectionColour, &c));
        let (_, s) = fresnel.vertex_per_fragment(&t, &v);
        prop_assert_eq!(
            fresnel.fragment_per_fragment(&t, &DirectionColour, &s),
            chromatic.fragment_per_fragment(&t, &DirectionColour, &s)
        );
    }

    #[test]
    fn per_vertex_and_per_fragment_agree_at_a_vertex(t in transforms(), v in vertex()) {
        let fresnel = Fresnel::default();
        let (_, f) = fresnel.vertex(&t, &v);
        let (_, s) = fresnel.vertex_per_fragment(&t, &v);
        let (a, b) = (fresnel.fragment(&DirectionColour, &f), fresnel.fragment_per_fragment(&t, &DirectionColour, &s));
        prop_assert!((a - b).abs().max_element() < 1e-5, "fresnel {a} vs {b}");

        let chromatic = Chromatic::default();
        let (_, c) = chromatic.vertex(&t, &v);
        let (a, b) = (chromatic.fragment(&DirectionColour, &c), chromatic.fragment_per_fragment(&t, &DirectionColour, &s));
        prop_assert!((a - b).abs().max_element() < 1e-5, "chromatic {a} vs {b}");

        let phong = PhongRefract::default();
        let (_, g) = phong.vertex(&t, &v);
        let (a, b) = (phong.fragment(&DirectionColour, &g), phong.fragment_per_fragment(&t, &DirectionColour, &s));
        prop_assert!((a - b).abs().max_element() < 1e-4, "phong {a} vs {b}");
    }

    #[test]
    fn shaders_never_nan(t in transforms(), position in any_vec(), normal in any_vec()) {
        let v = VertexIn { position, normal };
        let (_, f) = Fresnel::default().vertex(&t, &v);
        let (_, c) = Chromatic::default().vertex(&t, &v);
        let (_, g) = PhongRefract::default().vertex(&t, &v);
        prop_assert!(!f.ratio.is_nan() && f.reflect.is_finite() && f.refract.is_finite());
        prop_assert!(!c.ratio.is_nan() && c.refract_r.is_finite());
        prop_assert!(g.color.is_finite());
    }
}
