//! Circular arc in a plane (a predefined shape, thesis Sec. 3.2.4).

use super::error::{PathError, nonzero, positive};
use super::plane::Plane;
use super::polar::PolarCurve;
use super::{Path, PathPoint};

/// The circular arc `P(s) = o + R·(cos θ·u + sin θ·v)`, `θ = θ₀ + Δθ·s`, in a [`Plane`]
/// with origin `o` (the centre) and axes `u`, `v`.
///
/// `P_s = RΔθ·e⊥`, `P_ss = −RΔθ²·e`, `P_sss = −RΔθ³·e⊥` with `e = cos θ·u + sin θ·v`,
/// `e⊥ = −sin θ·u + cos θ·v`. The formula holds for every real `s` (analytic extrapolation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    curve: PolarCurve,
}

impl Circle {
    /// Arc of radius `radius` about the plane's origin, from angle `start_angle` (rad, from
    /// the plane's `u` axis towards `v`) through the signed angle `sweep` (rad; positive is
    /// counter-clockwise about the plane normal; `|sweep|` may exceed 2π).
    ///
    /// Errors on a radius that is not `> 0`, a zero sweep or one of more than
    /// [`MAX_TURNS`](super::MAX_TURNS) turns, or non-finite values.
    pub fn new(
        plane: Plane,
        radius: f64,
        start_angle: f64,
        sweep: f64,
    ) -> Result<Circle, PathError> {
        positive("circle radius", radius)?;
        super::error::finite("circle start angle", start_angle)?;
        nonzero("circle sweep angle", sweep)?;
        if sweep.abs() > std::f64::consts::TAU * super::MAX_TURNS {
            return Err(PathError::OutOfRange {
                what: "circle sweep angle".into(),
                expected: "at most 2π·1e6 rad in magnitude (MAX_TURNS turns)",
                value: sweep,
            });
        }
        Ok(Circle {
            curve: PolarCurve {
                plane,
                rho0: radius,
                k: 0.0,
                theta0: start_angle,
                omega: sweep,
                rise: 0.0,
            },
        })
    }

    /// The full circle (`start_angle = 0`, `sweep = 2π`) about `centre` in the plane with the
    /// given `normal` (see [`Plane::from_normal`] for the in-plane axes).
    pub fn full(centre: [f64; 3], normal: [f64; 3], radius: f64) -> Result<Circle, PathError> {
        Circle::new(
            Plane::from_normal(centre, normal)?,
            radius,
            0.0,
            std::f64::consts::TAU,
        )
    }

    /// The centre.
    pub fn centre(&self) -> [f64; 3] {
        self.curve.plane.origin
    }

    /// The radius.
    pub fn radius(&self) -> f64 {
        self.curve.rho0
    }

    /// The plane of the circle.
    pub fn plane(&self) -> &Plane {
        &self.curve.plane
    }

    /// The start angle θ₀ (rad).
    pub fn start_angle(&self) -> f64 {
        self.curve.theta0
    }

    /// The signed sweep Δθ (rad).
    pub fn sweep(&self) -> f64 {
        self.curve.omega
    }
}

impl Path for Circle {
    fn eval(&self, s: f64, out: &mut PathPoint) {
        self.curve.eval(s, out);
    }

    /// Closed form `R·|Δθ|`.
    fn length(&self) -> f64 {
        self.curve.rho0 * self.curve.omega.abs()
    }
}
