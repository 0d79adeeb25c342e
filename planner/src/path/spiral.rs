//! Planar Archimedean spiral (thesis (6.5), Sec. 6.4 experiment 3).

use super::error::{PathError, finite, non_negative};
use super::plane::Plane;
use super::polar::PolarCurve;
use super::{Path, PathPoint};
use std::f64::consts::TAU;

/// The Archimedean spiral `P(s) = o + ρ(s)·(cos θ·u + sin θ·v)` with
/// `ρ = ρ₀ + (ρ₁ − ρ₀)·s` and `θ = θ₀ + 2π·turns·s`, in a [`Plane`] with origin `o`.
///
/// Derivatives are exact (see the private `polar` module); the formula holds for every real
/// `s` (analytic extrapolation; for `s` beyond the radius' zero the radius turns negative).
/// Its arc length has no closed form used here and comes from adaptive quadrature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spiral {
    curve: PolarCurve,
    turns: f64,
}

impl Spiral {
    /// Spiral from radius `start_radius` to `end_radius` (both `>= 0`, not both zero) about
    /// the plane's origin, starting at `start_angle` (rad) and making `turns` signed turns
    /// (non-zero, at most [`MAX_TURNS`](super::MAX_TURNS) in magnitude; positive is
    /// counter-clockwise about the normal).
    pub fn new(
        plane: Plane,
        start_radius: f64,
        end_radius: f64,
        start_angle: f64,
        turns: f64,
    ) -> Result<Spiral, PathError> {
        non_negative("spiral start radius", start_radius)?;
        non_negative("spiral end radius", end_radius)?;
        if start_radius == 0.0 && end_radius == 0.0 {
            return Err(PathError::Degenerate {
                what: "spiral".into(),
                reason: "start and end radius are both zero: the spiral is a single point".into(),
            });
        }
        finite("spiral start angle", start_angle)?;
        super::error::turns("spiral turns", turns)?;
        let omega = TAU * turns;
        Ok(Spiral {
            curve: PolarCurve {
                plane,
                rho0: start_radius,
                k: end_radius - start_radius,
                theta0: start_angle,
                omega,
                rise: 0.0,
            },
            turns,
        })
    }

    /// Thesis (6.5), the XY-stage spiral: `P(s) = [r·s·cos 4πs, r·s·sin 4πs]`, `r = 50` mm,
    /// here in metres with `z = 0` (the XY stage's task is the 3-D position `(q₁, q₂, 0)`).
    pub fn thesis_6_5() -> Spiral {
        Spiral {
            curve: PolarCurve {
                plane: Plane::xy_unchecked([0.0; 3]),
                rho0: 0.0,
                k: 0.05,
                theta0: 0.0,
                omega: 2.0 * TAU,
                rise: 0.0,
            },
            turns: 2.0,
        }
    }

    /// The radius at `s = 0`.
    pub fn start_radius(&self) -> f64 {
        self.curve.rho0
    }

    /// The radius at `s = 1`.
    pub fn end_radius(&self) -> f64 {
        self.curve.rho0 + self.curve.k
    }

    /// The signed number of turns.
    pub fn turns(&self) -> f64 {
        self.turns
    }

    /// The plane (origin: the centre).
    pub fn plane(&self) -> &Plane {
        &self.curve.plane
    }
}

impl Path for Spiral {
    fn eval(&self, s: f64, out: &mut PathPoint) {
        self.curve.eval(s, out);
    }
}
