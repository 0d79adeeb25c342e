//! Time laws along a path: the path parameter `s(t)` and its first three time derivatives.
//!
//! A planner that moves along a path `P(s)`, `s ∈ [0, 1]`, decides how fast: a [`TimeLaw`].
//! The point-to-point law of thesis (4.1)–(4.3) travels a straight line by the 1-D profile
//! `r(t)` of its length ([`ProfileLaw`]); LSwB and PCM bring their own.

use crate::ptp::Profile;

/// The path parameter and its time derivatives at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathTime {
    /// `s`.
    pub s: f64,
    /// `ṡ`, 1/s.
    pub sd: f64,
    /// `s̈`, 1/s².
    pub sdd: f64,
    /// `s⃛`, 1/s³.
    pub sddd: f64,
}

/// A time law `s(t)` on `[0, duration]` from `s = 0` to `s = 1`.
///
/// Outside the interval the boundary state is held, as [`crate::trajectory::Trajectory`]
/// requires: `t < 0` (and NaN) gives the start, `t > duration` the end.
pub trait TimeLaw {
    /// Duration, s.
    fn duration(&self) -> f64;

    /// `s` and its derivatives at `t`.
    fn at(&self, t: f64) -> PathTime;

    /// Appends the times in `[0, duration]` where the law changes phase, ascending.
    fn phase_times(&self, out: &mut Vec<f64>);
}

/// A 1-D point-to-point profile `r(t)` over a path of length `L`: `s = r/L`, so
/// `ṡ = ṙ/L`, `s̈ = r̈/L`, `s⃛ = r⃛/L` (thesis (4.1)–(4.3)).
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileLaw {
    profile: Profile,
    length: f64,
}

impl ProfileLaw {
    /// The law of `profile` over a path of length `length` (> 0; the profile's distance).
    pub fn new(profile: Profile, length: f64) -> ProfileLaw {
        ProfileLaw { profile, length }
    }

    /// The profile of `r(t)`.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// The length `L` the profile travels.
    pub fn length(&self) -> f64 {
        self.length
    }
}

impl TimeLaw for ProfileLaw {
    fn duration(&self) -> f64 {
        self.profile.duration()
    }

    fn phase_times(&self, out: &mut Vec<f64>) {
        let first = out.len();
        out.extend(self.profile.phase_start_times());
        super::sort_phase_times(out, first);
    }

    fn at(&self, t: f64) -> PathTime {
        let end = self.profile.duration();
        if t.is_nan() || t <= 0.0 {
            return PathTime {
                s: 0.0,
                sd: self.profile.v0() / self.length,
                ..PathTime::default()
            };
        }
        if t >= end {
            // Exactly at the end point (the profile's own end position carries its rounding).
            return PathTime {
                s: 1.0,
                sd: self.profile.ve() / self.length,
                ..PathTime::default()
            };
        }
        let st = self.profile.state_at(t);
        PathTime {
            s: (st.position / self.length).clamp(0.0, 1.0),
            sd: st.velocity / self.length,
            sdd: st.acceleration / self.length,
            sddd: st.jerk / self.length,
        }
    }
}
