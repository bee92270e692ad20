//! The real roots of a polynomial of degree at most 4 on an interval, robustly: the roots of
//! the derivative split the interval into pieces on which the polynomial is monotone, and each
//! piece whose ends differ in sign holds exactly one root, found by Newton's method kept inside
//! its bracket (a bisection step whenever Newton would leave it). No closed form, so no
//! cancellation in Ferrari's resolvent; a double root (a ray grazing a torus) is found where the
//! polynomial touches zero only if rounding makes it cross, which is a set of rays of measure
//! zero.

/// At most four roots, ascending.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Roots {
    /// How many.
    pub len: usize,
    /// The roots, `values[..len]` ascending.
    pub values: [f64; 4],
}

impl Roots {
    fn push(&mut self, x: f64) {
        if self.len < 4 {
            self.values[self.len] = x;
            self.len += 1;
        }
    }

    /// The roots found.
    pub fn as_slice(&self) -> &[f64] {
        &self.values[..self.len]
    }
}

/// `c[0] + c[1]·x + … + c[n]·x^n` by Horner's rule.
fn eval(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * x + k)
}

/// The derivative's coefficients (one fewer).
fn derivative(c: &[f64]) -> ([f64; 4], usize) {
    let mut d = [0.0; 4];
    for k in 1..c.len() {
        d[k - 1] = c[k] * k as f64;
    }
    (d, c.len() - 1)
}

/// The one root of `c` in `[lo, hi]`, where `c` is monotone and `c(lo)`, `c(hi)` differ in sign.
fn bracketed(c: &[f64], dc: &[f64], mut lo: f64, mut hi: f64) -> f64 {
    let rising = eval(c, hi) > eval(c, lo);
    // Steps below f64's rounding at the interval's scale end the search (a root at 0 has no
    // relative precision to reach).
    let tolerance = 2.0 * f64::EPSILON * hi.abs().max(lo.abs()).max(hi - lo);
    let mut x = 0.5 * (lo + hi);
    for _ in 0..100 {
        let fx = eval(c, x);
        if fx == 0.0 {
            return x;
        }
        if (fx > 0.0) == rising {
            hi = x;
        } else {
            lo = x;
        }
        let step = fx / eval(dc, x);
        let newton = x - step;
        let inside = newton > lo && newton < hi && step.is_finite();
        if step.abs() <= tolerance {
            return if inside { newton } else { x }; // converged
        }
        x = if inside { newton } else { 0.5 * (lo + hi) };
        if hi - lo <= tolerance {
            break;
        }
    }
    x
}

/// The real roots of `c` (ascending coefficients, degree ≤ 4) in `[lo, hi]`, ascending.
pub fn roots_in(c: &[f64], lo: f64, hi: f64) -> Roots {
    let mut out = Roots::default();
    // Trim zero leading coefficients: the degree is that of the last non-zero one.
    let degree = c.iter().rposition(|&k| k != 0.0).unwrap_or(0);
    let c = &c[..=degree.min(4)];
    if degree == 0 || lo > hi {
        return out;
    }
    if degree == 1 {
        let x = -c[0] / c[1];
        if (lo..=hi).contains(&x) {
            out.push(x);
        }
        return out;
    }
    let (d, n) = derivative(c);
    let critical = if degree == 2 {
        // The parabola's vertex, in closed form: the one critical point.
        let mut vertex = Roots::default();
        let x = -c[1] / (2.0 * c[2]);
        if (lo..=hi).contains(&x) {
            vertex.push(x);
        }
        vertex
    } else {
        roots_in(&d[..n], lo, hi)
    };
    let mut ends = [lo; 6];
    ends[1..=critical.len].copy_from_slice(critical.as_slice());
    ends[critical.len + 1] = hi;
    let mut previous = f64::NAN;
    for w in ends[..critical.len + 2].windows(2) {
        let (a, b) = (w[0], w[1]);
        let (fa, fb) = (eval(c, a), eval(c, b));
        let x = if fa == 0.0 {
            a
        } else if fb == 0.0 {
            b
        } else if (fa < 0.0) != (fb < 0.0) {
            bracketed(c, &d[..n], a, b)
        } else {
            continue;
        };
        if x != previous {
            out.push(x);
            previous = x;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The polynomial with these roots (and leading coefficient 1), ascending coefficients.
    fn with_roots(r: &[f64]) -> Vec<f64> {
        let mut c = vec![1.0];
        for &x in r {
            let mut next = vec![0.0; c.len() + 1];
            for (k, &a) in c.iter().enumerate() {
                next[k + 1] += a;
                next[k] -= a * x;
            }
            c = next;
        }
        c
    }

    /// What rounding the coefficients allows: `ε·Σ|c_k|·|x|^k / |f'(x)|` at the root, times 16.
    fn conditioning(c: &[f64], x: f64) -> f64 {
        let size: f64 = c
            .iter()
            .enumerate()
            .map(|(k, a)| a.abs() * x.abs().powi(k as i32))
            .sum();
        let (d, n) = derivative(c);
        16.0 * f64::EPSILON * size / eval(&d[..n], x).abs()
    }

    #[test]
    fn finds_four_separate_roots() {
        let r = [-1.3, -0.2, 0.45, 2.0];
        let found = roots_in(&with_roots(&r), -10.0, 10.0);
        assert_eq!(found.len, 4);
        for (a, b) in found.as_slice().iter().zip(r) {
            assert!((a - b).abs() < 1e-14, "{a} vs {b}");
        }
    }

    #[test]
    fn finds_close_roots_and_only_those_in_the_interval() {
        let r = [0.5, 0.5 + 1e-6, 3.0, 4.0];
        let c = with_roots(&r);
        let found = roots_in(&c, 0.0, 3.5);
        assert_eq!(found.len, 3, "{found:?}");
        for (a, b) in found.as_slice().iter().zip(r) {
            assert!((a - b).abs() <= conditioning(&c, b), "{a} vs {b}");
        }
        assert!(found.values[0] < found.values[1]);
    }

    #[test]
    fn no_real_roots_and_lower_degrees() {
        // (x² + 1)(x² + 4): none.
        assert_eq!(roots_in(&[4.0, 0.0, 5.0, 0.0, 1.0], -100.0, 100.0).len, 0);
        let q = roots_in(&[-2.0, 0.0, 1.0, 0.0, 0.0], -5.0, 5.0);
        assert_eq!(q.as_slice().len(), 2);
        assert!((q.values[1] - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(roots_in(&[1.0, 0.0, 0.0], -1.0, 1.0).len, 0);
    }

    #[test]
    fn random_quartics_have_their_roots_found() {
        let mut seed = 3u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        for _ in 0..2000 {
            let mut r = [next(), next(), next(), next()];
            r.sort_by(f64::total_cmp);
            if r.windows(2).any(|w| w[1] - w[0] < 1e-3) {
                continue;
            }
            let c = with_roots(&r);
            let found = roots_in(&c, -2.5, 2.5);
            assert_eq!(found.len, 4, "{r:?} {found:?}");
            for (a, b) in found.as_slice().iter().zip(r) {
                assert!((a - b).abs() <= conditioning(&c, b), "{r:?}: {a} vs {b}");
            }
        }
    }
}
