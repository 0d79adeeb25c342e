//! Typed errors of the point-to-point planner.

use thiserror::Error;

/// Why a point-to-point profile could not be computed.
///
/// Numbers in the messages are printed in `Debug` form (`1e300`, not three hundred digits).
///
/// No input ever makes [`time_optimal`](super::time_optimal) panic or return a wrong
/// profile: invalid input names the offending parameter, a distance too short for the
/// requested velocity change says which end velocity is reachable instead, and a profile
/// that exists but cannot be held in `f64` says which quantity leaves the range and which
/// parameter puts it there.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum PtpError {
    /// A parameter is not finite or out of its domain.
    #[error("invalid point-to-point parameter `{name}` = {value:?}: {reason}")]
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
        "distance {distance:?} is too short to change velocity from v0 to ve: the direct ramp needs {minimum:?}; the end velocity reachable within {distance:?} is {reachable_ve:?}"
    )]
    TooShort {
        /// The requested distance.
        distance: f64,
        /// Distance of the direct (time-optimal) ramp from `v0` to `ve`, which is larger
        /// than `distance` (`+∞` when it exceeds `f64::MAX`).
        minimum: f64,
        /// The end velocity whose direct ramp from `v0` covers exactly `distance`
        /// (lies strictly between `v0` and `ve`).
        reachable_ve: f64,
    },
    /// The time-optimal profile exists, but `f64` cannot hold it to full precision: it
    /// would last longer than `f64::MAX` seconds or less than `f64::MIN_POSITIVE`
    /// (`2^−1022`) seconds, or its velocities or accelerations would lie below
    /// `f64::MIN_POSITIVE` (where `f64` keeps fewer than 53 significant bits, to
    /// `2^−1074` absolute) during a phase long enough for that rounding to move the
    /// evaluated position by more than a rounding of the distance.
    ///
    /// `name` is the parameter that puts the profile out of range: for a duration too long,
    /// the limit whose phases take most of the time (`vmax` for the cruise, about
    /// `distance/vmax`; `amax` for the constant-acceleration phases, about
    /// `√(distance/amax)`); for one too short, the faster of `v0` and `ve` (passing the
    /// distance at that speed); for velocities or accelerations too small, the limit that
    /// keeps them small (the smallest of `vmax`, `√(distance·amax)` and `∛(distance²·jmax)`
    /// for velocities; of `amax`, `∛(distance·jmax²)` and `vmax²/distance` for
    /// accelerations).
    #[error(
        "the time-optimal profile for distance {distance:?} with `{name}` = {value:?} cannot be represented in f64 to full precision: its {quantity} would be about 2^{log2:.0} (its duration about 2^{log2_duration:.0} s); supported are profiles lasting between 2^-1022 and 2^1024 s whose velocities and accelerations are zero or at least 2^-1022 (f64::MIN_POSITIVE) wherever their rounding would move the position by more than a rounding of the distance"
    )]
    NotRepresentable {
        /// The requested distance.
        distance: f64,
        /// The parameter that puts the profile out of range: `vmax`, `amax`, `jmax`, `v0`
        /// or `ve`.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The quantity out of range: `"duration (s)"`, `"velocity"` or `"acceleration"`.
        quantity: &'static str,
        /// Base-2 logarithm of that quantity's magnitude (for a velocity or acceleration,
        /// the largest in the offending phase).
        log2: f64,
        /// Base-2 logarithm of the profile's duration in seconds.
        log2_duration: f64,
    },
    /// The bracketed root solve did not meet its tolerance (never expected; reported
    /// instead of returning an inaccurate profile).
    #[error("root solve for `{what}` did not converge")]
    NoConvergence {
        /// Which quantity was being solved for.
        what: &'static str,
    },
}
