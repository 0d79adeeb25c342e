//! Orientation along a path for pose robots: roll, pitch, yaw (thesis App. D) as a function
//! of the path parameter, fixed or interpolated linearly (thesis (4.3)).

use super::error::{PathError, finite3};
use super::vec3::{V3, add, scale, sub};

/// Roll, pitch, yaw and their first three `s`-derivatives at one `s`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OrientationPoint {
    /// `[roll, pitch, yaw]` (rad).
    pub rpy: [f64; 3],
    /// First derivative with respect to `s`.
    pub d1: [f64; 3],
    /// Second derivative.
    pub d2: [f64; 3],
    /// Third derivative.
    pub d3: [f64; 3],
}

/// Orientation `φ(s) = φ₀ + s·(φ₁ − φ₀)`: thesis (4.3) with `r/‖φ₁ − φ₀‖ = s`. A fixed
/// orientation is the case `φ₁ = φ₀`.
///
/// `φ_s = φ₁ − φ₀` (constant), `φ_ss = φ_sss = 0`, exactly; the formula holds for every real
/// `s` (linear extrapolation). The angles are interpolated as given, without wrapping: give
/// `yaw₁ = 3.0` rather than `−3.28` to turn the short way, as you intend.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orientation {
    start: V3,
    delta: V3,
}

impl Orientation {
    /// The constant orientation `rpy`.
    pub fn fixed(rpy: [f64; 3]) -> Result<Orientation, PathError> {
        finite3("orientation rpy", rpy)?;
        Ok(Orientation {
            start: rpy,
            delta: [0.0; 3],
        })
    }

    /// Linear interpolation from `start` (`s = 0`) to `end` (`s = 1`), thesis (4.3).
    pub fn linear(start: [f64; 3], end: [f64; 3]) -> Result<Orientation, PathError> {
        finite3("orientation start rpy", start)?;
        finite3("orientation end rpy", end)?;
        let delta = sub(end, start);
        finite3("orientation change", delta)?;
        Ok(Orientation { start, delta })
    }

    /// Whether the orientation is constant.
    pub fn is_fixed(&self) -> bool {
        self.delta == [0.0; 3]
    }

    /// Roll, pitch, yaw at `s = 0`.
    pub fn start(&self) -> [f64; 3] {
        self.start
    }

    /// Roll, pitch, yaw at `s = 1`.
    pub fn end(&self) -> [f64; 3] {
        add(self.start, self.delta)
    }

    /// Roll, pitch, yaw and derivatives at `s`.
    pub fn eval(&self, s: f64, out: &mut OrientationPoint) {
        out.rpy = add(self.start, scale(s, self.delta));
        out.d1 = self.delta;
        out.d2 = [0.0; 3];
        out.d3 = [0.0; 3];
    }
}
