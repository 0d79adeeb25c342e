//! The curve behind circles, helices and spirals (private): in a [`Plane`] with axes
//! `(u, v, n)`,
//!
//! `P(s) = o + ρ(s)·e(θ(s)) + h(s)·n`, with `ρ = ρ₀ + k·s`, `θ = θ₀ + ω·s`, `h = c·s`,
//!
//! where `e(θ) = cos θ·u + sin θ·v` and `e⊥(θ) = de/dθ = −sin θ·u + cos θ·v`. Since `ρ`, `θ`
//! and `h` are affine in `s`, the derivatives are exact:
//!
//! * `P_s   = k·e + ρω·e⊥ + c·n`
//! * `P_ss  = 2kω·e⊥ − ρω²·e`
//! * `P_sss = −3kω²·e − ρω³·e⊥`
//!
//! and the formula holds for every real `s` (analytic extrapolation outside `[0, 1]`).

use super::PathPoint;
use super::plane::Plane;
use super::vec3::{V3, add, combine, scale};

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PolarCurve {
    pub(crate) plane: Plane,
    /// Radius at `s = 0`.
    pub(crate) rho0: f64,
    /// Radius rate `dρ/ds`.
    pub(crate) k: f64,
    /// Angle at `s = 0`.
    pub(crate) theta0: f64,
    /// Angle rate `dθ/ds`.
    pub(crate) omega: f64,
    /// Axial rate `dh/ds` (along the plane normal).
    pub(crate) rise: f64,
}

impl PolarCurve {
    pub(crate) fn eval(&self, s: f64, out: &mut PathPoint) {
        let Plane { origin, u, v, n } = self.plane;
        let rho = self.rho0 + self.k * s;
        let theta = self.theta0 + self.omega * s;
        let (sin, cos) = theta.sin_cos();
        let e: V3 = combine(cos, u, sin, v);
        let ep: V3 = combine(-sin, u, cos, v);
        let (k, w) = (self.k, self.omega);
        out.p = add(
            origin,
            add(combine(rho * cos, u, rho * sin, v), scale(self.rise * s, n)),
        );
        out.ps = add(combine(k, e, rho * w, ep), scale(self.rise, n));
        out.pss = combine(2.0 * k * w, ep, -rho * w * w, e);
        out.psss = combine(-3.0 * k * w * w, e, -rho * w * w * w, ep);
    }
}
