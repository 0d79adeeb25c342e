//! Problem data: kinematic limits and the 1-D point-to-point problem.

use super::error::PtpError;

/// Kinematic limits of a 1-D point-to-point motion (all finite and strictly positive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PtpLimits {
    /// Maximum velocity `vmax` (> 0).
    pub vmax: f64,
    /// Maximum acceleration (and deceleration) `amax` (> 0).
    pub amax: f64,
    /// Maximum jerk `jmax` (> 0).
    pub jmax: f64,
}

impl PtpLimits {
    /// Limits from `vmax`, `amax`, `jmax` (validated when a profile is computed).
    pub const fn new(vmax: f64, amax: f64, jmax: f64) -> Self {
        Self { vmax, amax, jmax }
    }

    /// Checks that every limit is finite and strictly positive.
    ///
    /// # Errors
    /// [`PtpError::InvalidParameter`] naming the first offending limit.
    pub fn validate(&self) -> Result<(), PtpError> {
        positive("vmax", self.vmax)?;
        positive("amax", self.amax)?;
        positive("jmax", self.jmax)
    }
}

/// A 1-D point-to-point problem (thesis Sec. 4.2.1): travel `distance` > 0 starting at
/// velocity `v0` and ending at velocity `ve` (both in `[0, vmax]`), with zero begin and
/// end acceleration, within `limits`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PtpProblem {
    /// Distance to travel, `x_max` in the thesis (> 0).
    pub distance: f64,
    /// Begin velocity `v0` in `[0, vmax]`.
    pub v0: f64,
    /// End velocity `ve` in `[0, vmax]`.
    pub ve: f64,
    /// Velocity, acceleration and jerk limits.
    pub limits: PtpLimits,
}

impl PtpProblem {
    /// A problem from its parts.
    pub const fn new(distance: f64, v0: f64, ve: f64, limits: PtpLimits) -> Self {
        Self {
            distance,
            v0,
            ve,
            limits,
        }
    }

    /// Checks all parameters: finite, positive limits, `distance > 0`,
    /// `v0, ve ∈ [0, vmax]`.
    ///
    /// # Errors
    /// [`PtpError::InvalidParameter`] naming the first offending parameter.
    pub fn validate(&self) -> Result<(), PtpError> {
        self.limits.validate()?;
        positive("distance", self.distance)?;
        in_range("v0", self.v0, self.limits.vmax)?;
        in_range("ve", self.ve, self.limits.vmax)
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), PtpError> {
    if !value.is_finite() {
        Err(PtpError::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        })
    } else if value <= 0.0 {
        Err(PtpError::InvalidParameter {
            name,
            value,
            reason: "must be strictly positive",
        })
    } else {
        Ok(())
    }
}

fn in_range(name: &'static str, value: f64, vmax: f64) -> Result<(), PtpError> {
    if !value.is_finite() {
        Err(PtpError::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        })
    } else if !(0.0..=vmax).contains(&value) {
        Err(PtpError::InvalidParameter {
            name,
            value,
            reason: "must lie in [0, vmax]",
        })
    } else {
        Ok(())
    }
}
