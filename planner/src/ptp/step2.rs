//! Re-timing a rest-to-rest profile to a longer duration (time synchronisation of axes).
//!
//! A profile `p(t)` of duration `T₀` stretched to `T ≥ T₀` is `p(k·t)` with `k = T₀/T ≤ 1`:
//! velocity scales by `k`, acceleration by `k²`, jerk by `k³`, so none of the limits the
//! time-optimal profile respected can be exceeded. Stretching changes the begin and end
//! velocities by the same factor, so it is offered only for rest-to-rest profiles
//! (`v0 = ve = 0`), which is what a joint-space point-to-point move is.

use super::{Profile, PtpError, State};

/// A rest-to-rest profile stretched in time to a given duration.
#[derive(Debug, Clone, PartialEq)]
pub struct Stretched {
    profile: Profile,
    /// Time scale `k = T₀ / T` in (0, 1].
    scale: f64,
    duration: f64,
}

impl Stretched {
    /// Stretch `profile` to last `duration` seconds.
    ///
    /// Fails when the profile does not start and end at rest, or when `duration` is shorter
    /// than the profile or not finite.
    pub fn new(profile: Profile, duration: f64) -> Result<Stretched, PtpError> {
        if profile.v0() != 0.0 || profile.ve() != 0.0 {
            return Err(PtpError::InvalidParameter {
                name: "v0",
                value: profile.v0().max(profile.ve()),
                reason: "only rest-to-rest profiles can be stretched in time",
            });
        }
        let own = profile.duration();
        if !duration.is_finite() || duration < own {
            return Err(PtpError::InvalidParameter {
                name: "duration",
                value: duration,
                reason: "must be finite and at least the time-optimal duration",
            });
        }
        let scale = if duration > 0.0 { own / duration } else { 1.0 };
        Ok(Stretched {
            profile,
            scale,
            duration,
        })
    }

    /// The time-optimal profile this motion stretches.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// Duration after stretching.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Time scale `k = T₀ / T` (1 for the time-optimal profile itself).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Start times of the seven phases and the end time, stretched (the profile's
    /// [`Profile::phase_start_times`] divided by the time scale; the last is the duration).
    pub fn phase_start_times(&self) -> [f64; 8] {
        let mut t = self.profile.phase_start_times();
        for v in &mut t[..7] {
            *v /= self.scale;
        }
        t[7] = self.duration;
        t
    }

    /// State at time `t`; outside `[0, duration]` the start or end state (at rest).
    pub fn state_at(&self, t: f64) -> State {
        self.state_from(t, &mut 0)
    }

    /// [`Stretched::state_at`] with the phase cursor of [`Profile::state_from`]: exactly the
    /// same result, without a phase search per call for non-decreasing times.
    pub fn state_from(&self, t: f64, phase: &mut usize) -> State {
        let k = self.scale;
        let s = self.profile.state_from(
            (k * t.clamp(0.0, self.duration)).min(self.profile.duration()),
            phase,
        );
        State {
            position: s.position,
            velocity: k * s.velocity,
            acceleration: k * k * s.acceleration,
            jerk: if t < 0.0 || t > self.duration {
                0.0
            } else {
                k * k * k * s.jerk
            },
        }
    }
}
