//! Typed errors of the point-to-point planner.

use thiserror::Error;

/// Why a point-to-point profile could not be computed.
///
/// No input ever makes [`time_optimal`](super::time_optimal) panic or return a wrong
/// profile: invalid input names the offending parameter, and a distance too short for the
/// requested velocity change says which end velocity is reachable instead.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum PtpError {
    /// A parameter is not finite or out of its domain.
    #[error("invalid point-to-point parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter (`distance`, `v0`, `ve`, `vmax`, `amax`, `jmax`).
        name: &'static str,
        /// The value that was given.
        value: f64,
        /// What the parameter must satisfy.
        reason: &'static str,
    },
    /// The distance is too short to change the velocity from `v0` to `ve` with the
    /// given acceleration and jerk limits (thesis Sec. 4.2.1, last paragraph; Sec. 4.3
    /// redefines the velocities).
    #[error(
        "distance {distance} is too short to change velocity from v0 to ve: the direct ramp needs {minimum}; the end velocity reachable within {distance} is {reachable_ve}"
    )]
    TooShort {
        /// The requested distance.
        distance: f64,
        /// Distance of the direct (time-optimal) ramp from `v0` to `ve`, which is larger
        /// than `distance`.
        minimum: f64,
        /// The end velocity whose direct ramp from `v0` covers exactly `distance`
        /// (lies strictly between `v0` and `ve`).
        reachable_ve: f64,
    },
    /// The bracketed root solve did not meet its tolerance (never expected; reported
    /// instead of returning an inaccurate profile).
    #[error("root solve for `{what}` did not converge")]
    NoConvergence {
        /// Which quantity was being solved for.
        what: &'static str,
    },
}
