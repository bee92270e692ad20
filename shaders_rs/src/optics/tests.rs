use super::*;
use crate::materials::{AIR, MATERIALS};
use core::f32::consts::FRAC_PI_2;

#[test]
fn snell_round_trips() {
    let theta_t = snell(1.0, 1.5, 0.5).unwrap();
    let back = snell_incident(1.0, 1.5, theta_t).unwrap();
    assert!((back - 0.5).abs() < 1e-6);
}

#[test]
fn critical_angle_only_from_the_denser_side() {
    assert_eq!(critical_angle(1.0, 1.5), None);
    let c = critical_angle(1.5, 1.0).unwrap();
    assert!((c - (1.0f32 / 1.5).asin()).abs() < 1e-7);
    assert!(!is_total_internal_reflection(1.5, 1.0, c - 1e-4));
    assert!(is_total_internal_reflection(1.5, 1.0, c + 1e-4));
}

#[test]
fn lecture_vector_is_glsl_refract_of_minus_l() {
    let n = Vec3::Y;
    let l = Vec3::new(0.6, 0.8, 0.0);
    let t = lecture_refraction(n, l, 1.0 / 1.5).unwrap();
    assert!((t - glsl_refraction(n, l, 1.0 / 1.5)).length() < 1e-6);
    assert!(lecture_refraction(n, l, 1.5 / 0.5).is_none());
}

#[test]
fn normal_incidence_glass_reflects_four_percent() {
    let r = fresnel_exact(1.0, 1.5, 0.0);
    assert!((r.r - 0.04).abs() < 1e-6, "{r:?}");
    assert_eq!(rs_angle_form(1.0, 1.5, 0.0), rp_angle_form(1.0, 1.5, 0.0));
    assert!((rs_angle_form(1.0, 1.5, 0.0) - 0.04).abs() < 1e-6);
}

#[test]
fn brewster_angle_has_no_p_reflection() {
    let brewster = 1.5f32.atan();
    assert!(rp_index_form(1.0, 1.5, brewster) < 1e-10);
    assert!(rp_angle_form(1.0, 1.5, brewster) < 1e-10);
}

#[test]
fn grazing_reflects_everything() {
    let r = fresnel_exact(1.0, 1.5, FRAC_PI_2);
    assert!((r.r - 1.0).abs() < 1e-6, "{r:?}");
    assert!((schlick(1.0, 1.5, 0.0) - 1.0).abs() < 1e-6);
}

/// The worst `|Schlick - exact|` over `[0°, 90°]`, in f64, light from `n1` into `n2`.
fn schlick_max_error(n1: f64, n2: f64) -> (f64, f64) {
    let mut worst = (0f64, 0f64);
    for step in 0..=90_000 {
        let theta = step as f64 / 90_000.0 * std::f64::consts::FRAC_PI_2;
        let (ci, st) = (theta.cos(), n1 / n2 * theta.sin());
        let ct = (1.0 - st * st).max(0.0).sqrt();
        let rs = ((n1 * ci - n2 * ct) / (n1 * ci + n2 * ct)).powi(2);
        let rp = ((n1 * ct - n2 * ci) / (n1 * ct + n2 * ci)).powi(2);
        let exact = if st > 1.0 { 1.0 } else { 0.5 * (rs + rp) };
        let f = ((1.0 - n1 / n2) / (1.0 + n1 / n2)).powi(2);
        let error = (f + (1.0 - f) * (1.0 - ci).powi(5) - exact).abs();
        if error > worst.0 {
            worst = (error, theta.to_degrees());
        }
    }
    worst
}

#[test]
fn schlick_max_error_per_material() {
    // The figures documented on `schlick`, air (20 °C) into each material of the table.
    let documented = [0.8091, 0.9999, 0.0600, 0.0389, 0.0345, 0.0316];
    for (m, expected) in MATERIALS.into_iter().zip(documented) {
        let (worst, at) = schlick_max_error(AIR.index as f64, m.index as f64);
        println!("Schlick max error, air -> {}: {worst:.4} at {at:.1}°", m.name);
        assert!(
            (worst - expected).abs() < 1e-4,
            "{}: {worst} (documented {expected})",
            m.name
        );
    }
}
