//! Polynomials on `[0, 1]` in the monomial basis: evaluation, derivatives, products and the
//! exact maximum of `|p(s)|` over `s ∈ [0, 1]`.
//!
//! The blend of thesis (4.33) is a combination of two fixed polynomials in `s` (the weights of
//! the two segment directions), so every component of its velocity, acceleration and jerk — and
//! the squared magnitude of their translational part — is a polynomial in `s`. Its peak on
//! `[0, 1]` is found exactly (to rounding) from the real roots of the derivative, which are
//! isolated recursively: the roots of `p'` split `[0, 1]` into intervals on which `p` is
//! monotone, so each holds at most one root of `p`, found by a safeguarded Newton solve. This is
//! what bounds the blend speed where the closed forms (4.34)–(4.38) are not exact (SPECIAL
//! shapes, per-axis limits), see [`crate::lswb::BlendShape`].

use super::roots::{HalleyTolerance, safeguarded_newton};

/// Largest degree held (the squared magnitude of the blend velocity has degree 10).
pub const MAX_DEGREE: usize = 12;

/// A real polynomial `Σ cᵢ sⁱ` of degree at most [`MAX_DEGREE`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Poly {
    c: [f64; MAX_DEGREE + 1],
    /// Number of coefficients in use (degree + 1), at least 1.
    len: usize,
}

impl Poly {
    /// The polynomial with coefficients `c` (`c[i]` multiplies `sⁱ`); coefficients past
    /// [`MAX_DEGREE`] are ignored.
    pub fn new(c: &[f64]) -> Poly {
        let mut out = Poly {
            c: [0.0; MAX_DEGREE + 1],
            len: c.len().clamp(1, MAX_DEGREE + 1),
        };
        for (o, v) in out.c.iter_mut().zip(c) {
            *o = *v;
        }
        out
    }

    /// The coefficients in use (constant term first).
    pub fn coefficients(&self) -> &[f64] {
        &self.c[..self.len]
    }

    /// `p(s)` by Horner's rule.
    #[inline]
    pub fn eval(&self, s: f64) -> f64 {
        let mut acc = 0.0;
        for &c in self.c[..self.len].iter().rev() {
            acc = acc * s + c;
        }
        acc
    }

    /// `p'(s)`.
    pub fn derivative(&self) -> Poly {
        let mut out = Poly {
            c: [0.0; MAX_DEGREE + 1],
            len: (self.len - 1).max(1),
        };
        for i in 1..self.len {
            out.c[i - 1] = i as f64 * self.c[i];
        }
        out
    }

    /// `a·p + b·q`.
    pub fn combine(a: f64, p: &Poly, b: f64, q: &Poly) -> Poly {
        let len = p.len.max(q.len);
        let mut out = Poly {
            c: [0.0; MAX_DEGREE + 1],
            len,
        };
        for i in 0..len {
            out.c[i] = a * p.c[i] + b * q.c[i];
        }
        out
    }

    /// `p·q` (degrees beyond [`MAX_DEGREE`] are dropped; the callers stay below it).
    pub fn mul(&self, q: &Poly) -> Poly {
        let len = (self.len + q.len - 1).min(MAX_DEGREE + 1);
        let mut out = Poly {
            c: [0.0; MAX_DEGREE + 1],
            len,
        };
        for i in 0..self.len {
            for j in 0..q.len {
                if i + j < len {
                    out.c[i + j] += self.c[i] * q.c[j];
                }
            }
        }
        out
    }

    /// Degree after dropping exactly-zero leading coefficients (0 for a constant).
    fn degree(&self) -> usize {
        let mut d = self.len - 1;
        while d > 0 && self.c[d] == 0.0 {
            d -= 1;
        }
        d
    }

    /// The real roots of `p` in `[0, 1]`, ascending, into `out`; returns how many. A
    /// polynomial that is identically zero has none reported.
    pub fn roots_unit(&self, out: &mut [f64; MAX_DEGREE]) -> usize {
        let d = self.degree();
        match d {
            0 => 0,
            1 => {
                let r = -self.c[0] / self.c[1];
                if (0.0..=1.0).contains(&r) {
                    out[0] = r;
                    1
                } else {
                    0
                }
            }
            _ => {
                let mut crit = [0.0; MAX_DEGREE];
                let m = self.derivative().roots_unit(&mut crit);
                let mut n = 0;
                let mut a = 0.0;
                let mut fa = self.eval(a);
                for &b in crit[..m].iter().chain(std::iter::once(&1.0)) {
                    let fb = self.eval(b);
                    if fa == 0.0 {
                        if n == 0 || out[n - 1] != a {
                            out[n] = a;
                            n += 1;
                        }
                    } else if fa * fb < 0.0 {
                        out[n] = bisect(self, a, fa, b);
                        n += 1;
                    }
                    a = b;
                    fa = fb;
                }
                if fa == 0.0 && (n == 0 || out[n - 1] != a) && n < MAX_DEGREE {
                    out[n] = a;
                    n += 1;
                }
                n
            }
        }
    }

    /// `max |p(s)|` over `s ∈ [0, 1]`, exact to rounding (at the ends or at a root of `p'`).
    pub fn max_abs_unit(&self) -> f64 {
        let mut crit = [0.0; MAX_DEGREE];
        let m = self.derivative().roots_unit(&mut crit);
        let mut best = self.eval(0.0).abs().max(self.eval(1.0).abs());
        for &s in &crit[..m] {
            best = best.max(self.eval(s).abs());
        }
        best
    }

    /// `max p(s)` over `s ∈ [0, 1]` (exact to rounding).
    pub fn max_unit(&self) -> f64 {
        let mut crit = [0.0; MAX_DEGREE];
        let m = self.derivative().roots_unit(&mut crit);
        let mut best = self.eval(0.0).max(self.eval(1.0));
        for &s in &crit[..m] {
            best = best.max(self.eval(s));
        }
        best
    }
}

/// The root of `p` in `(a, b)` where `p` is monotone and `p(a) = fa` and `p(b)` have opposite
/// signs: safeguarded Newton steps ([`safeguarded_newton`]) to a step of rounding size.
fn bisect(p: &Poly, a: f64, fa: f64, b: f64) -> f64 {
    let dp = p.derivative();
    let tol = HalleyTolerance {
        step_rtol: 0.0,
        predicted_rtol: 0.0,
        xtol: 2.0 * f64::EPSILON * a.abs().max(b.abs()),
        ftol: 0.0,
    };
    let mid = 0.5 * (a + b);
    // The bracket always holds a sign change, so the solve converges (bisection safeguard);
    // the midpoint is only the answer of a (never seen) iteration cap.
    safeguarded_newton(|x| (p.eval(x), dp.eval(x)), a, b, fa < 0.0, mid, tol).unwrap_or(mid)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_and_maxima() {
        // (s − 0.25)(s − 0.5)(s − 0.75) = s³ − 1.5 s² + 0.6875 s − 0.09375.
        let p = Poly::new(&[-0.09375, 0.6875, -1.5, 1.0]);
        let mut r = [0.0; MAX_DEGREE];
        let n = p.roots_unit(&mut r);
        assert_eq!(n, 3);
        for (x, want) in r[..n].iter().zip([0.25, 0.5, 0.75]) {
            assert!((x - want).abs() < 1e-15, "{x} vs {want}");
        }
        // max |p| on [0, 1]: at the ends, 0.09375.
        assert!((p.max_abs_unit() - 0.09375).abs() < 1e-16);
        // 4s(1 − s): peak 1 at s = 1/2.
        let q = Poly::new(&[0.0, 4.0, -4.0]);
        assert!((q.max_abs_unit() - 1.0).abs() < 1e-15);
        assert_eq!(Poly::new(&[0.0]).roots_unit(&mut r), 0);
        let sq = q.mul(&q);
        assert!((sq.max_unit() - 1.0).abs() < 1e-15);
    }
}
