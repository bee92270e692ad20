//! The optics against exact values: [`snell`], [`critical_angle`], the Fresnel terms and
//! [`schlick`] at f32 inputs, each compared with the textbook formula evaluated in 192-bit
//! arithmetic (astro-float: about 57 decimal digits, of which at least 40 are correct where the
//! formulas cancel most, checked against 256 bits) and measured in ulps of the f32 result.
//!
//! The sweep: a grid of incidence angles, the critical angle ± 1e-4 .. 1e-7 rad and ± a few ulps,
//! grazing incidence (90° minus 1e-1 .. 1e-7 rad and the last f32 values below π/2), normal
//! incidence and tiny angles, Brewster's angle ± a few ulps; index pairs from the lecture's table,
//! equal indices (1 and 1, 1.0003 and 1.0003), air against vacuum (1.0003 and 1), and pseudo-random
//! pairs. `cargo test -p prism-shaders --test exact_reference -- --nocapture` prints the worst
//! error of each function and where it was found.

use astro_float::{BigFloat, Consts, Radix, RoundingMode};
use prism_shaders::optics::{critical_angle, fresnel_exact, schlick, snell};

/// Precision of the references, in bits.
const P: usize = 192;
/// The bound every function must meet, in f32 ulps.
const MAX_ULPS: f64 = 4.0;
const RM: RoundingMode = RoundingMode::ToEven;

/// Arbitrary-precision arithmetic at one precision, with its constant cache.
struct Exact {
    p: usize,
    cc: Consts,
}

impl Exact {
    fn new(p: usize) -> Exact {
        Exact {
            p,
            cc: Consts::new().expect("astro-float constants"),
        }
    }
    fn num(&self, x: f32) -> BigFloat {
        BigFloat::from_f32(x, self.p)
    }
    fn int(&self, x: u32) -> BigFloat {
        BigFloat::from_u32(x, self.p)
    }
    fn add(&self, a: &BigFloat, b: &BigFloat) -> BigFloat {
        a.add(b, self.p, RM)
    }
    fn sub(&self, a: &BigFloat, b: &BigFloat) -> BigFloat {
        a.sub(b, self.p, RM)
    }
    fn mul(&self, a: &BigFloat, b: &BigFloat) -> BigFloat {
        a.mul(b, self.p, RM)
    }
    fn div(&self, a: &BigFloat, b: &BigFloat) -> BigFloat {
        a.div(b, self.p, RM)
    }
    fn square(&self, a: &BigFloat) -> BigFloat {
        self.mul(a, a)
    }
    fn gt(a: &BigFloat, b: &BigFloat) -> bool {
        a.cmp(b).is_some_and(|c| c > 0)
    }
    fn half_pi(&mut self) -> BigFloat {
        let pi = self.cc.pi(self.p, RM);
        self.div(&pi, &self.int(2))
    }
    /// The value as the nearest f64 (through 60 decimal digits: the parse rounds correctly).
    fn nearest_f64(&mut self, x: &BigFloat) -> f64 {
        let text = x.format(Radix::Dec, RM, &mut self.cc).expect("format");
        text.parse::<f64>().unwrap_or_else(|_| panic!("cannot parse {text}"))
    }

    /// An index as the optics take it: at least `f32::MIN_POSITIVE`.
    fn index(&self, n: f32) -> BigFloat {
        self.num(if n >= f32::MIN_POSITIVE { n } else { f32::MIN_POSITIVE })
    }

    /// `(sin θi, cos θi)` of the incidence angle clamped to `[0, π/2]` (π/2 exactly above it).
    fn incidence(&mut self, theta: f32) -> (BigFloat, BigFloat) {
        let t = self.num(theta.max(0.0));
        let half_pi = self.half_pi();
        if Self::gt(&t, &half_pi) {
            return (self.int(1), self.int(0));
        }
        (t.sin(self.p, RM, &mut self.cc), t.cos(self.p, RM, &mut self.cc))
    }

    /// `sin θt = (n_i/n_t)·sin θi`, `cos θt = sqrt(1 - sin²θt)`, or `None` on TIR (`sin θt > 1`).
    fn refracted(&self, n_i: &BigFloat, n_t: &BigFloat, sin_i: &BigFloat) -> Option<(BigFloat, BigFloat)> {
        let sin_t = self.div(&self.mul(n_i, sin_i), n_t);
        let k = self.sub(&self.int(1), &self.square(&sin_t));
        (!k.is_negative()).then(|| {
            let cos_t = k.sqrt(self.p, RM);
            (sin_t, cos_t)
        })
    }

    /// Snell: `asin((n_i/n_t)·sin θi)`, `None` on TIR.
    fn snell_big(&mut self, n_i: f32, n_t: f32, theta: f32) -> Option<BigFloat> {
        let (ni, nt) = (self.index(n_i), self.index(n_t));
        let (sin_i, _) = self.incidence(theta);
        let (sin_t, _) = self.refracted(&ni, &nt, &sin_i)?;
        Some(sin_t.asin(self.p, RM, &mut self.cc))
    }

    fn snell(&mut self, n_i: f32, n_t: f32, theta: f32) -> Option<f64> {
        let t = self.snell_big(n_i, n_t, theta)?;
        Some(self.nearest_f64(&t))
    }

    /// `asin(n_t/n_i)` for `n_t < n_i`.
    fn critical_angle(&mut self, n_i: f32, n_t: f32) -> Option<f64> {
        let (ni, nt) = (self.index(n_i), self.index(n_t));
        if !Self::gt(&ni, &nt) {
            return None;
        }
        let c = self.div(&nt, &ni).asin(self.p, RM, &mut self.cc);
        Some(self.nearest_f64(&c))
    }

    /// `(Rs, Rp, R, T = 1 - R)` by the index forms, `None` on TIR.
    fn fresnel(&mut self, n_i: f32, n_t: f32, theta: f32) -> Option<[f64; 4]> {
        let [rs, rp, r] = self.fresnel_big(n_i, n_t, theta)?;
        let t = self.sub(&self.int(1), &r);
        Some([
            self.nearest_f64(&rs),
            self.nearest_f64(&rp),
            self.nearest_f64(&r),
            self.nearest_f64(&t),
        ])
    }

    fn fresnel_big(&mut self, n_i: f32, n_t: f32, theta: f32) -> Option<[BigFloat; 3]> {
        let (ni, nt) = (self.index(n_i), self.index(n_t));
        let (sin_i, cos_i) = self.incidence(theta);
        let (_, cos_t) = self.refracted(&ni, &nt, &sin_i)?;
        // Equal indices at grazing incidence are 0/0: the limit over the angle, 0, as the optics
        // define it (no interface, nothing reflected).
        let ratio = |e: &Exact, a: BigFloat, b: BigFloat| {
            let sum = e.add(&a, &b);
            if sum.is_zero() {
                return e.int(0);
            }
            e.square(&e.div(&e.sub(&a, &b), &sum))
        };
        let rs = ratio(self, self.mul(&ni, &cos_i), self.mul(&nt, &cos_t));
        let rp = ratio(self, self.mul(&ni, &cos_t), self.mul(&nt, &cos_i));
        let r = self.div(&self.add(&rs, &rp), &self.int(2));
        Some([rs, rp, r])
    }

    /// Schlick: `f + (1 - f)(1 - c)^5`, `f = ((1 - n1/n2)/(1 + n1/n2))²`, `c` clamped to `[0, 1]`.
    fn schlick(&mut self, n1: f32, n2: f32, c: f32) -> f64 {
        let one = self.int(1);
        let r = self.div(&self.index(n1), &self.index(n2));
        let f = self.square(&self.div(&self.sub(&one, &r), &self.add(&one, &r)));
        let c = self.num(c.clamp(0.0, 1.0));
        let tail = self.sub(&one, &c).powi(5, self.p, RM);
        let value = self.add(&f, &self.mul(&self.sub(&one, &f), &tail));
        self.nearest_f64(&value)
    }
}

/// One f32 ulp at `x`: the spacing of f32 values around it (`2^-149` below the normal range).
fn ulp(x: f64) -> f64 {
    let x = x.abs();
    if x < f64::from(f32::MIN_POSITIVE) {
        return 2f64.powi(-149);
    }
    2f64.powi(x.log2().floor() as i32 - 23)
}

/// `|ours - exact|` in f32 ulps of the exact value.
fn ulps(ours: f32, exact: f64) -> f64 {
    (f64::from(ours) - exact).abs() / ulp(exact)
}

/// The worst error seen by one function, and where.
#[derive(Debug, Default)]
struct Worst {
    ulps: f64,
    at: String,
    samples: usize,
}

impl Worst {
    fn see(&mut self, ours: f32, exact: f64, at: impl FnOnce() -> String) {
        self.samples += 1;
        let e = ulps(ours, exact);
        if e > self.ulps || e.is_nan() {
            self.ulps = if e.is_nan() { f64::INFINITY } else { e };
            self.at = format!("{} (ours {ours:e}, exact {exact:e})", at());
        }
    }
    fn report(&self, name: &str) {
        println!(
            "{name}: worst {:.3} ulp over {} samples, at {}",
            self.ulps, self.samples, self.at
        );
        assert!(self.ulps <= MAX_ULPS, "{name}: {self:?}");
    }
}

/// xorshift64*: a small deterministic generator, uniform in `[0, 1)`.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The f32 `k` steps of one ulp away from `x` (negative: below).
fn ulp_step(x: f32, k: i32) -> f32 {
    f32::from_bits((x.to_bits() as i64 + i64::from(k)) as u32)
}

/// Index pairs `(n_i, n_t)`: the table's materials against air and vacuum both ways, equal
/// indices, air against vacuum, and pseudo-random pairs.
fn index_pairs() -> Vec<(f32, f32)> {
    let table = [1.0f32, 1.0003, 1.33, 1.46, 1.52, 1.66];
    let mut pairs = Vec::new();
    for &a in &table {
        for &b in &table {
            pairs.push((a, b));
        }
    }
    pairs.extend([(2.5, 1.0), (1.0, 2.5), (1.000_000_1, 1.0), (1.0, 1.000_000_1)]);
    let mut rng = Rng(0x5DEE_CE66_D1CE_4E5B);
    for _ in 0..24 {
        pairs.push((1.0 + 1.5 * rng.next() as f32, 1.0 + 1.5 * rng.next() as f32));
    }
    pairs
}

/// The incidence angles swept for one pair.
fn angles(n_i: f32, n_t: f32) -> Vec<f32> {
    use std::f32::consts::FRAC_PI_2;
    let mut out: Vec<f32> = (0..=400).map(|k| k as f32 / 400.0 * FRAC_PI_2).collect();
    out.extend([0.0, 1e-30, 1e-12, 1e-6, 1e-3, f32::from_bits(1), FRAC_PI_2, 2.0, -0.5]);
    for d in [1e-1f32, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7] {
        out.push(FRAC_PI_2 - d);
    }
    out.extend((1..=8).map(|k| ulp_step(FRAC_PI_2, -k)));
    let mut around = |centre: f32| {
        for d in [1e-4f32, 1e-5, 1e-6, 1e-7] {
            out.extend([centre - d, centre + d]);
        }
        out.extend((-8..=8).map(|k| ulp_step(centre, k)));
    };
    if let Some(c) = critical_angle(n_i, n_t) {
        around(c);
    }
    around((f64::from(n_t) / f64::from(n_i)).atan() as f32); // Brewster's angle
    out
}

#[test]
fn snell_and_fresnel_are_exact_in_f32() {
    let mut e = Exact::new(P);
    let [mut snell_worst, mut rs_worst, mut rp_worst, mut r_worst, mut t_worst]: [Worst; 5] = Default::default();
    let (mut at_rounded_critical, mut tir) = (0, 0);
    for (n_i, n_t) in index_pairs() {
        let critical = critical_angle(n_i, n_t);
        for theta in angles(n_i, n_t) {
            let at = || format!("n_i {n_i}, n_t {n_t}, theta {theta:e}");
            let ours = snell(n_i, n_t, theta);
            let f = fresnel_exact(n_i, n_t, theta);
            match (ours, e.snell(n_i, n_t, theta)) {
                (Some(t), Some(exact)) => snell_worst.see(t, exact, at),
                (None, None) => tir += 1,
                (Some(t), None) => {
                    // Only at the critical angle as rounded to f32, when it rounds up past the exact
                    // one: the light leaves at 90° (documented), and R = 1 as the exact TIR.
                    assert_eq!(Some(theta), critical, "{}: refracts, exact TIR", at());
                    assert_eq!(t, std::f32::consts::FRAC_PI_2, "{}", at());
                    at_rounded_critical += 1;
                }
                (None, Some(_)) => panic!("{}: TIR, exact refracts", at()),
            }
            let exact = e.fresnel(n_i, n_t, theta).unwrap_or([1.0, 1.0, 1.0, 0.0]);
            rs_worst.see(f.rs, exact[0], at);
            rp_worst.see(f.rp, exact[1], at);
            r_worst.see(f.r, exact[2], at);
            t_worst.see(f.t, exact[3], at);
        }
    }
    println!("{tir} inputs totally reflected, {at_rounded_critical} at a critical angle rounded up");
    snell_worst.report("snell");
    rs_worst.report("fresnel_exact Rs");
    rp_worst.report("fresnel_exact Rp");
    r_worst.report("fresnel_exact R");
    t_worst.report("fresnel_exact T");
}

#[test]
fn critical_angle_is_exact_in_f32() {
    let mut e = Exact::new(P);
    let mut worst = Worst::default();
    let mut pairs = index_pairs();
    pairs.extend([(1.0003, 1.0), (1.000_000_1, 1.0), (2.0, 1.0), (1e30, 1.0), (1.0, 1e-30)]);
    let mut rng = Rng(0x0123_4567_89AB_CDEF);
    for _ in 0..2000 {
        let a = 1.0 + 1.5 * rng.next() as f32;
        pairs.push((a, a * (1.0 - (rng.next() as f32).powi(4))));
    }
    for (n_i, n_t) in pairs {
        match (critical_angle(n_i, n_t), e.critical_angle(n_i, n_t)) {
            (Some(c), Some(exact)) => worst.see(c, exact, || format!("n_i {n_i}, n_t {n_t}")),
            (None, None) => {}
            (ours, exact) => panic!("n_i {n_i}, n_t {n_t}: {ours:?} against {exact:?}"),
        }
    }
    worst.report("critical_angle");
}

#[test]
fn schlick_is_exact_in_f32() {
    let mut e = Exact::new(P);
    let mut worst = Worst::default();
    let mut cosines: Vec<f32> = (0..=200).map(|k| k as f32 / 200.0).collect();
    cosines.extend([1e-7, 1e-30, 0.999_999_9, -1.0, 2.0]);
    cosines.extend((1..=4).map(|k| ulp_step(1.0, -k)));
    for (n1, n2) in index_pairs() {
        for &c in &cosines {
            worst.see(schlick(n1, n2, c), e.schlick(n1, n2, c), || {
                format!("n1 {n1}, n2 {n2}, cos {c:e}")
            });
        }
    }
    worst.report("schlick");
}

#[test]
fn references_have_at_least_thirty_correct_digits() {
    // The same references at 256 bits: where the formulas cancel most (critical angle ± 1e-7,
    // grazing, equal and close indices) the 192-bit values agree with them to 1e-40 (relative,
    // or absolute below 1).
    let (mut lo, mut hi) = (Exact::new(P), Exact::new(256));
    let mut checked = 0;
    for (n_i, n_t) in [(1.0003f32, 1.0f32), (1.52, 1.0), (1.0, 1.0003), (1.33, 1.33)] {
        let mut thetas = vec![0.3f32, std::f32::consts::FRAC_PI_2 - 1e-7];
        if let Some(c) = critical_angle(n_i, n_t) {
            thetas.extend([c - 1e-7, c - 1e-6, ulp_step(c, -1)]);
        }
        for theta in thetas {
            let mut pairs: Vec<(BigFloat, BigFloat)> = Vec::new();
            if let (Some(a), Some(b)) = (lo.fresnel_big(n_i, n_t, theta), hi.fresnel_big(n_i, n_t, theta)) {
                pairs.extend(a.into_iter().zip(b));
            }
            if let (Some(a), Some(b)) = (lo.snell_big(n_i, n_t, theta), hi.snell_big(n_i, n_t, theta)) {
                pairs.push((a, b));
            }
            for (a, b) in pairs {
                let difference = hi.sub(&a, &b);
                let scale = hi.nearest_f64(&b).abs().max(1.0);
                let error = hi.nearest_f64(&difference).abs() / scale;
                assert!(error <= 1e-40, "{n_i} {n_t} {theta}: differs by {error:e}");
                checked += 1;
            }
        }
    }
    assert!(checked > 40, "{checked}");
}
