//! Truncated Taylor series ("jets") of order 3: a value and its first three derivatives carried
//! through arithmetic exactly, by the rules of Taylor-series arithmetic.
//!
//! A [`Jet`] holds the Taylor coefficients `c₀ … c₃` of `f(u + h) = Σ cₖ hᵏ`; its derivatives
//! are `f⁽ᵏ⁾ = k!·cₖ`. Products, quotients, square roots, `atan2`, `sin` and `cos` follow the
//! recurrences of Taylor arithmetic (Griewank & Walther, *Evaluating Derivatives*, ch. 13), so a
//! formula written once gives its derivatives to third order without differencing.
//!
//! Jets carry a joint motion through the forward kinematics ([`crate::Tape::eval_jet`],
//! [`crate::Kinematics::task_rates`]): with `qⱼ(t₀ + h)` given by its Taylor coefficients, the
//! task coordinates come out with theirs, i.e. the exact task velocity, acceleration and jerk
//! at `t₀` — by a route independent of the symbolic derivative tensors. The planner uses them
//! for the roll-pitch-yaw of an orientation given as a rotation (a quaternion along a path).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A value and its first three derivatives, as Taylor coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Jet(pub [f64; 4]);

impl Jet {
    /// A constant.
    pub fn constant(v: f64) -> Jet {
        Jet([v, 0.0, 0.0, 0.0])
    }

    /// The jet of value `v` and derivatives `d1, d2, d3`.
    pub fn from_derivatives(v: f64, d1: f64, d2: f64, d3: f64) -> Jet {
        Jet([v, d1, d2 / 2.0, d3 / 6.0])
    }

    /// Value and derivatives `[f, f′, f″, f‴]`.
    pub fn derivatives(&self) -> [f64; 4] {
        let c = self.0;
        [c[0], c[1], 2.0 * c[2], 6.0 * c[3]]
    }

    /// The value.
    pub fn value(&self) -> f64 {
        self.0[0]
    }

    /// `self · k`.
    pub fn scale(self, k: f64) -> Jet {
        Jet(self.0.map(|c| c * k))
    }

    /// `1 / self` (`self₀ ≠ 0`); the value is `1 / a₀` exactly.
    pub fn recip(self) -> Jet {
        Jet::constant(1.0) / self
    }

    /// `self + k` for a constant `k`.
    pub fn add_const(self, k: f64) -> Jet {
        let c = self.0;
        Jet([c[0] + k, c[1], c[2], c[3]])
    }

    /// `√self` (`self₀ > 0`).
    pub fn sqrt(self) -> Jet {
        let a = self.0;
        let mut c = [0.0; 4];
        c[0] = a[0].sqrt();
        for k in 1..4 {
            let s: f64 = (1..k).map(|i| c[i] * c[k - i]).sum();
            c[k] = (a[k] - s) / (2.0 * c[0]);
        }
        Jet(c)
    }

    /// `atan2(self, x)` (`self₀² + x₀² > 0`): the angle's derivative is
    /// `(x y′ − y x′)/(x² + y²)`, integrated term by term.
    pub fn atan2(self, x: Jet) -> Jet {
        let y = self;
        let r = y * y + x * x;
        let slope = (x * y.derivative() - y * x.derivative()) / r;
        let mut c = [y.0[0].atan2(x.0[0]), 0.0, 0.0, 0.0];
        for (k, ck) in c.iter_mut().enumerate().skip(1) {
            *ck = slope.0[k - 1] / k as f64;
        }
        Jet(c)
    }

    /// `(sin self, cos self)`.
    pub fn sin_cos(self) -> (Jet, Jet) {
        let a = self.0;
        let (s0, c0) = a[0].sin_cos();
        let (mut s, mut c) = ([s0, 0.0, 0.0, 0.0], [c0, 0.0, 0.0, 0.0]);
        for k in 1..4 {
            let (mut ds, mut dc) = (0.0, 0.0);
            for i in 1..=k {
                ds += i as f64 * a[i] * c[k - i];
                dc -= i as f64 * a[i] * s[k - i];
            }
            s[k] = ds / k as f64;
            c[k] = dc / k as f64;
        }
        (Jet(s), Jet(c))
    }

    /// The derivative as a jet (its coefficient of order 3 is unknown and set to 0: only
    /// orders 0–2 of the result are exact).
    pub fn derivative(self) -> Jet {
        let c = self.0;
        Jet([c[1], 2.0 * c[2], 3.0 * c[3], 0.0])
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, b: Jet) -> Jet {
        Jet([0, 1, 2, 3].map(|k| self.0[k] + b.0[k]))
    }
}

impl Sub for Jet {
    type Output = Jet;
    fn sub(self, b: Jet) -> Jet {
        Jet([0, 1, 2, 3].map(|k| self.0[k] - b.0[k]))
    }
}

impl Neg for Jet {
    type Output = Jet;
    fn neg(self) -> Jet {
        Jet(self.0.map(|c| -c))
    }
}

impl Mul for Jet {
    type Output = Jet;
    /// The Cauchy product truncated after order 3; the value is `a₀ · b₀` exactly.
    fn mul(self, b: Jet) -> Jet {
        let (a, b) = (self.0, b.0);
        Jet([
            a[0] * b[0],
            a[0] * b[1] + a[1] * b[0],
            a[0] * b[2] + a[1] * b[1] + a[2] * b[0],
            a[0] * b[3] + a[1] * b[2] + a[2] * b[1] + a[3] * b[0],
        ])
    }
}

impl Div for Jet {
    type Output = Jet;
    /// `self / b` (`b₀ ≠ 0`): `c = (a − Σᵢ₌₁ bᵢ c₋ᵢ) / b₀` term by term; the value is `a₀ / b₀`
    /// exactly, as in plain arithmetic.
    fn div(self, b: Jet) -> Jet {
        let (a, b) = (self.0, b.0);
        let c0 = a[0] / b[0];
        let c1 = (a[1] - b[1] * c0) / b[0];
        let c2 = (a[2] - (b[1] * c1 + b[2] * c0)) / b[0];
        let c3 = (a[3] - (b[1] * c2 + b[2] * c1 + b[3] * c0)) / b[0];
        Jet([c0, c1, c2, c3])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `f(u)` at `u0` as a jet, by its derivatives (the test's reference).
    fn close(j: Jet, want: [f64; 4]) {
        for (k, (a, b)) in j.derivatives().iter().zip(want).enumerate() {
            assert!(
                (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                "order {k}: {a} vs {b}"
            );
        }
    }

    #[test]
    fn rules_match_closed_form_derivatives() {
        let u = Jet::from_derivatives(0.7, 1.0, 0.0, 0.0);
        // sin(u)·u², at 0.7.
        let (s, c) = u.sin_cos();
        let f = s * u * u;
        let (sv, cv) = 0.7f64.sin_cos();
        let x = 0.7f64;
        close(
            f,
            [
                sv * x * x,
                cv * x * x + 2.0 * x * sv,
                -sv * x * x + 4.0 * x * cv + 2.0 * sv,
                -cv * x * x - 6.0 * x * sv + 6.0 * cv,
            ],
        );
        let _ = c;
        // sqrt(u): derivatives u^{1/2}, ½u^{-1/2}, −¼u^{-3/2}, ⅜u^{-5/2}.
        close(
            u.sqrt(),
            [
                x.sqrt(),
                0.5 / x.sqrt(),
                -0.25 * x.powf(-1.5),
                0.375 * x.powf(-2.5),
            ],
        );
        // atan2(u, 1) = atan(u): 1/(1+u²), −2u/(1+u²)², (6u² − 2)/(1+u²)³.
        let d = 1.0 + x * x;
        close(
            u.atan2(Jet::constant(1.0)),
            [
                x.atan(),
                1.0 / d,
                -2.0 * x / (d * d),
                (6.0 * x * x - 2.0) / (d * d * d),
            ],
        );
        // 1/u.
        close(
            Jet::constant(1.0) / u,
            [1.0 / x, -1.0 / (x * x), 2.0 / x.powi(3), -6.0 / x.powi(4)],
        );
    }
}
