//! Circular helix about an axis (thesis (6.1), Sec. 6.3 case 2).

use super::error::{PathError, finite, positive};
use super::plane::Plane;
use super::polar::PolarCurve;
use super::{Path, PathPoint};
use std::f64::consts::TAU;

/// The helix `P(s) = o + R·(cos θ·u + sin θ·v) + h·s·n`, `θ = θ₀ + 2π·turns·s`, about the
/// axis through the plane's origin `o` along its normal `n`.
///
/// `o` is the centre of the base circle (at `s = 0`), `h` the total rise along `n`.
/// Positive `turns` wind counter-clockwise about `n`. Derivatives are exact (see the
/// private `polar` module); the formula holds for every real `s` (analytic extrapolation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Helix {
    curve: PolarCurve,
    turns: f64,
}

impl Helix {
    /// Helix of radius `radius` over the base plane `base`, starting at `start_angle` (rad,
    /// from `u` towards `v`), making `turns` signed turns (non-zero, may be fractional, at most
    /// [`MAX_TURNS`](super::MAX_TURNS) in magnitude) while
    /// rising `rise` (any finite value, 0 gives a circle) along the normal.
    ///
    /// For an axis direction instead of a plane use `Plane::from_normal(centre, axis)`.
    pub fn new(
        base: Plane,
        radius: f64,
        start_angle: f64,
        turns: f64,
        rise: f64,
    ) -> Result<Helix, PathError> {
        positive("helix radius", radius)?;
        finite("helix start angle", start_angle)?;
        super::error::turns("helix turns", turns)?;
        finite("helix rise", rise)?;
        let omega = TAU * turns;
        Ok(Helix {
            curve: PolarCurve {
                plane: base,
                rho0: radius,
                k: 0.0,
                theta0: start_angle,
                omega,
                rise,
            },
            turns,
        })
    }

    /// Helix about the axis through `centre` along `axis` (the base plane
    /// [`Plane::from_normal`]`(centre, axis)`, start angle 0 on its `u` axis).
    pub fn about_axis(
        centre: [f64; 3],
        axis: [f64; 3],
        radius: f64,
        turns: f64,
        rise: f64,
    ) -> Result<Helix, PathError> {
        Helix::new(Plane::from_normal(centre, axis)?, radius, 0.0, turns, rise)
    }

    /// Thesis (6.1), the Scorbot helix:
    /// `P(s) = [0.25 cos 2πs, 0.25 sin 2πs, 0.15 + (0.3585 − 0.15)s]` (m).
    pub fn thesis_6_1() -> Helix {
        Helix {
            curve: PolarCurve {
                plane: Plane::xy_unchecked([0.0, 0.0, 0.15]),
                rho0: 0.25,
                k: 0.0,
                theta0: 0.0,
                omega: TAU,
                rise: 0.3585 - 0.15,
            },
            turns: 1.0,
        }
    }

    /// The radius.
    pub fn radius(&self) -> f64 {
        self.curve.rho0
    }

    /// The signed number of turns.
    pub fn turns(&self) -> f64 {
        self.turns
    }

    /// The total rise along the axis.
    pub fn rise(&self) -> f64 {
        self.curve.rise
    }

    /// The base plane (origin: centre of the base circle; normal: the axis).
    pub fn plane(&self) -> &Plane {
        &self.curve.plane
    }
}

impl Path for Helix {
    fn eval(&self, s: f64, out: &mut PathPoint) {
        self.curve.eval(s, out);
    }

    /// Closed form `√((2π·turns·R)² + h²)`.
    fn length(&self) -> f64 {
        (self.curve.omega * self.curve.rho0).hypot(self.curve.rise)
    }
}
