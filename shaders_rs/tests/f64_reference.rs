//! The f32 built-ins and optics against an f64 evaluation of the same formulas, over a million
//! deterministic pseudo-random inputs each. Prints the worst absolute error found; the figures
//! are those stated in the docs of `optics` and `glsl`, and the asserted bounds sit just above.

use core::f64::consts::FRAC_PI_2;

use glam::{DVec3, Vec3};
use prism_shaders::glsl::{normalize, reflect, refract};
use prism_shaders::optics::{fresnel_exact, lecture_refraction, schlick};

const SAMPLES: usize = 1_000_000;

/// xorshift64*: a small deterministic generator, uniform in `[0, 1)`.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
    fn unit(&mut self) -> Vec3 {
        loop {
            let v = Vec3::new(
                self.range(-1.0, 1.0) as f32,
                self.range(-1.0, 1.0) as f32,
                self.range(-1.0, 1.0) as f32,
            );
            if v.length() > 0.1 {
                return normalize(v);
            }
        }
    }
}

fn d(v: Vec3) -> DVec3 {
    v.as_dvec3()
}

/// GLSL `refract` in f64, `None` on TIR.
fn refract64(i: DVec3, n: DVec3, eta: f64) -> Option<DVec3> {
    let c = n.dot(i);
    let k = 1.0 - eta * eta * (1.0 - c * c);
    (k >= 0.0).then(|| eta * i - (eta * c + k.sqrt()) * n)
}

/// Exact unpolarized reflectance in f64 (index forms).
fn reflectance64(n_i: f64, n_t: f64, theta: f64) -> f64 {
    let (ci, st) = (theta.cos().max(0.0), n_i / n_t * theta.sin());
    if st > 1.0 {
        return 1.0;
    }
    let ct = (1.0 - st * st).sqrt();
    let rs = ((n_i * ci - n_t * ct) / (n_i * ci + n_t * ct)).powi(2);
    let rp = ((n_i * ct - n_t * ci) / (n_i * ct + n_t * ci)).powi(2);
    0.5 * (rs + rp)
}

/// Worst error found, with the `k` (the radicand, `1 - (sin θt)²`) where it was found.
#[derive(Default, Debug)]
struct Worst {
    error: f64,
    at_k: f64,
}
impl Worst {
    fn see(&mut self, error: f64, k: f64) {
        if error > self.error {
            *self = Worst { error, at_k: k };
        }
    }
}

/// Bounds on the worst refract error for `k ≥ 1e-1, 1e-2, 1e-3, 1e-4, 0`.
const REFRACT_BOUNDS: [f64; 5] = [1e-6, 2.5e-6, 6e-6, 1.2e-5, 2e-5];

#[test]
fn reflect_and_refract_against_f64() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let (mut reflect_worst, mut refract_all, mut lecture_all) = (Worst::default(), Worst::default(), Worst::default());
    // The error grows as the radicand k -> 0 (sqrt is ill-conditioned there): binned by k.
    let bins = [1e-1, 1e-2, 1e-3, 1e-4, 0.0];
    let mut refract_by_k: [Worst; 5] = Default::default();
    for _ in 0..SAMPLES {
        let (i, mut n) = (rng.unit(), rng.unit());
        if n.dot(i) > 0.0 {
            n = -n;
        }
        let eta = rng.range(0.3, 2.0) as f32;
        reflect_worst.see(
            (d(reflect(i, n)) - (d(i) - 2.0 * d(n).dot(d(i)) * d(n)))
                .abs()
                .max_element(),
            1.0,
        );
        let c = d(n).dot(d(i));
        let k = 1.0 - (eta as f64).powi(2) * (1.0 - c * c);
        if let (t, Some(t64)) = (refract(i, n, eta), refract64(d(i), d(n), eta as f64))
            && t != Vec3::ZERO
        {
            let error = (d(t) - t64).abs().max_element();
            refract_all.see(error, k);
            let bin = bins.iter().position(|&lo| k >= lo).unwrap_or(4);
            refract_by_k[bin].see(error, k);
        }
        // The slide's T with L = -I: the same vector, written the lecture's way.
        if let (Some(t), Some(t64)) = (lecture_refraction(n, -i, eta), refract64(d(i), d(n), eta as f64)) {
            lecture_all.see((d(t) - t64).abs().max_element(), k);
        }
    }
    println!("reflect: worst |f32 - f64| = {:.2e}", reflect_worst.error);
    println!(
        "refract: worst {:.2e} (at k = {:.1e})",
        refract_all.error, refract_all.at_k
    );
    for (lo, w) in bins.iter().zip(&refract_by_k) {
        println!(
            "refract with k >= {lo:.0e}: worst {:.2e} (sqrt(k)·error = {:.2e})",
            w.error,
            w.error * w.at_k.sqrt()
        );
    }
    println!(
        "lecture T: worst {:.2e} (at k = {:.1e})",
        lecture_all.error, lecture_all.at_k
    );
    assert!(reflect_worst.error < 5e-7, "{reflect_worst:?}");
    for (bound, w) in REFRACT_BOUNDS.iter().zip(&refract_by_k) {
        assert!(w.error < *bound, "{w:?} above {bound}");
    }
    assert!(refract_all.error < 2e-5, "{refract_all:?}");
    assert!(lecture_all.error < 2e-5, "{lecture_all:?}");
}

#[test]
fn fresnel_and_schlick_against_f64() {
    let mut rng = Rng(0xD1B5_4A32_D192_ED03);
    let (mut fresnel_worst, mut fresnel_clear, mut schlick_worst) =
        (Worst::default(), Worst::default(), Worst::default());
    for _ in 0..SAMPLES {
        let (n_i, n_t) = (rng.range(1.0, 2.5) as f32, rng.range(1.0, 2.5) as f32);
        let theta = rng.range(0.0, FRAC_PI_2) as f32;
        let st = n_i as f64 / n_t as f64 * (theta as f64).sin();
        let k = 1.0 - st * st;
        if k.abs() > 1e-5 {
            // Away from the critical angle, where R jumps from its grazing value to 1.
            let r = fresnel_exact(n_i, n_t, theta).r as f64;
            let error = (r - reflectance64(n_i as f64, n_t as f64, theta as f64)).abs();
            fresnel_worst.see(error, k);
            if k > 1e-2 {
                fresnel_clear.see(error, k);
            }
        }
        let cos = (theta as f64).cos().max(0.0);
        let f = ((1.0 - n_i as f64 / n_t as f64) / (1.0 + n_i as f64 / n_t as f64)).powi(2);
        let s64 = f + (1.0 - f) * (1.0 - cos).powi(5);
        schlick_worst.see((schlick(n_i, n_t, cos as f32) as f64 - s64).abs(), k);
    }
    println!(
        "Fresnel R: worst |f32 - f64| = {:.2e} (at k = {:.1e})",
        fresnel_worst.error, fresnel_worst.at_k
    );
    println!("Fresnel R with k > 1e-2: worst {:.2e}", fresnel_clear.error);
    println!("Schlick F: worst |f32 - f64| = {:.2e}", schlick_worst.error);
    // Computed in f64 and rounded once (tests/exact_reference.rs measures them in ulps): half an
    // f32 ulp of values up to 1, plus the f64 reference's own error near the critical angle.
    assert!(fresnel_worst.error < 1e-7, "{fresnel_worst:?}");
    assert!(fresnel_clear.error < 1e-7, "{fresnel_clear:?}");
    assert!(schlick_worst.error < 1e-7, "{schlick_worst:?}");
}
