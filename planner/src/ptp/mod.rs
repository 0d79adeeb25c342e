//! Time-optimal third-order (jerk-limited) 1-D point-to-point profiles, thesis
//! Sec. 4.2.1 and Appendices E–F.
//!
//! Given a distance `x > 0`, begin and end velocities `v0, ve ∈ [0, vmax]`, zero begin and
//! end acceleration and the limits `vmax`, `amax`, `jmax`, [`time_optimal`] returns the
//! seven-phase [`Profile`] (jerk `+j, 0, −j, 0, −j, 0, +j` with durations `τ1..τ7`) in
//! which at every instant one limit is active (jerk in τ1, τ3, τ5, τ7; acceleration in
//! τ2, τ6; velocity in τ4), together with its case number 1..=17 of thesis Figure E.1
//! ([`classify`]). The profile can be evaluated exactly at any time
//! ([`Profile::state_at`]).
//!
//! The method (module `step1`): first assume a cruise phase at `vmax` ((4.4)–(4.11)); if
//! the distance is too short for it, the peak velocity is found from the distance
//! equation — closed form (4.13) when both ramps reach `amax`, otherwise a bracketed,
//! safeguarded Halley solve with a tolerance stop (module `peak`). When even the direct ramp from `v0` to
//! `ve` is longer than `x`, [`PtpError::TooShort`] reports the reachable end velocity
//! (used by LSwB, Sec. 4.3). Invalid input gives [`PtpError::InvalidParameter`].
//!
//! Any finite magnitude is served. The 1-D problem is scale-invariant (distance, time and
//! therefore every limit can be rescaled), and floating point is scale-invariant under
//! powers of two until a number leaves the `f64` range. Inputs within `[2^−64, 2^64]`
//! (the ordinary case, checked by one range test) are computed in `f64`, where nothing
//! can leave the range; all others run the same algorithm in a float with the `f64`
//! significand and an unbounded exponent (module `wide`), which is that rescaling done
//! per number, and only the profile's own numbers are rounded to `f64`. A profile that
//! `f64` cannot hold to full precision (lasting longer than `f64::MAX` or less than
//! `2^−1022` seconds, or with subnormal velocities or accelerations over phases long
//! enough for their rounding to matter) is refused ([`PtpError::NotRepresentable`]).
//!
//! ```
//! use trajgen::ptp::{time_optimal, PtpLimits, PtpProblem};
//!
//! // Thesis Fig. 4.1: x = 1 m, v0 = 0.25 m/s, ve = 1.5 m/s, 2 m/s, 10 m/s², 100 m/s³.
//! let problem = PtpProblem::new(1.0, 0.25, 1.5, PtpLimits::new(2.0, 10.0, 100.0));
//! let profile = time_optimal(&problem)?;
//! let tau = profile.tau();
//! assert!(tau[1] > 0.0 && tau[3] > 0.0 && tau[5] == 0.0);
//! assert_eq!(profile.case(), 3);
//! let end = profile.state_at(profile.duration());
//! assert!((end.position - 1.0).abs() < 1e-12 && (end.velocity - 1.5).abs() < 1e-12);
//! # Ok::<(), trajgen::ptp::PtpError>(())
//! ```

mod cartesian;
mod error;
mod joint;
mod limits;
mod peak;
mod profile;
mod ramp;
mod step1;
mod step2;
mod wide;

pub use cartesian::{CartesianPtp, CartesianPtpError, CartesianWaypoint, LineMotion, line_limits};
pub use error::PtpError;
pub use joint::{JointMove, JointMoveError, JointPath};
pub use limits::{PtpLimits, PtpProblem};
pub use profile::{CASE_EPSILON, Profile, State, classify};
pub use ramp::ramp_distance;
pub use step1::time_optimal;
pub use step2::Stretched;
