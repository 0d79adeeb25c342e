//! The seven-phase profile (thesis Fig. 4.1, App. E): time parameters τ1..τ7, the
//! case number of Figure E.1 and exact evaluation at any time.

use super::error::PtpError;
use crate::numeric::roots::Real;

/// Relative threshold (with respect to the total duration) below which a time parameter
/// counts as zero when the case number of Figure E.1 is determined. The time parameters
/// themselves are kept as computed, so the profile stays exact.
pub const CASE_EPSILON: f64 = 1e-10;

/// Kinematic state of the 1-D motion at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// Travelled distance from the start.
    pub position: f64,
    /// Velocity.
    pub velocity: f64,
    /// Acceleration.
    pub acceleration: f64,
    /// Jerk (the piecewise-constant input of the phase containing the instant).
    pub jerk: f64,
}

/// A time-optimal third-order point-to-point profile: seven phases of constant jerk
/// `+j, 0, −j, 0, −j, 0, +j` with durations `τ1..τ7` (thesis Sec. 4.2.1).
///
/// Phases 1–3 ramp the velocity from `v0` up to the peak velocity `vp`, phase 4 cruises at
/// `vp` (only when `vp = vmax`), phases 5–7 ramp down to `ve`. The states at the eight
/// phase boundaries are computed once, so [`Profile::state_at`] is O(1).
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    tau: [f64; 7],
    jerk: f64,
    v0: f64,
    ve: f64,
    peak_velocity: f64,
    case: u8,
    /// Start time of phase k (index 7: the total duration).
    t: [f64; 8],
    /// Position, velocity, acceleration at the start of phase k (index 7: the end).
    p: [f64; 8],
    v: [f64; 8],
    a: [f64; 8],
}

/// Start time, position, velocity and acceleration at the eight phase boundaries (index 7:
/// the end), in the scalar type of the computation.
pub(crate) struct Boundaries<R> {
    pub(crate) t: [R; 8],
    pub(crate) p: [R; 8],
    pub(crate) v: [R; 8],
    pub(crate) a: [R; 8],
}

impl<R: Real> Boundaries<R> {
    /// The boundary states of the phases `tau` with jerk `+j, 0, −j, 0, −j, 0, +j`, from
    /// rest in acceleration at velocity `v0` (see [`boundary_states`]).
    pub(crate) fn new(tau: &[R; 7], jerk: R, v0: R) -> Self {
        let mut b = Self {
            t: [R::ZERO; 8],
            p: [R::ZERO; 8],
            v: [R::ZERO; 8],
            a: [R::ZERO; 8],
        };
        boundary_states(tau, jerk, v0, &mut b.t, &mut b.p, &mut b.v, &mut b.a);
        b
    }

    /// Each value rounded to `f64`.
    pub(crate) fn to_f64(&self) -> Boundaries<f64> {
        Boundaries {
            t: self.t.map(R::to_f64),
            p: self.p.map(R::to_f64),
            v: self.v.map(R::to_f64),
            a: self.a.map(R::to_f64),
        }
    }
}

/// Fills `t, p, v, a` (zero on entry) with the start time and state of each phase of
/// `tau` (index 7: the end), jerk `+j, 0, −j, 0, −j, 0, +j`, starting at velocity `v0`
/// with zero acceleration: each phase's polynomial evaluated at its end.
#[inline(always)]
fn boundary_states<R: Real>(
    tau: &[R; 7],
    jerk: R,
    v0: R,
    t: &mut [R; 8],
    p: &mut [R; 8],
    v: &mut [R; 8],
    a: &mut [R; 8],
) {
    v[0] = v0;
    // Phase k with jerk `jk`; the constant-acceleration phases (jerk 0: k = 1, 3, 5)
    // drop the jerk terms, which are exactly zero there.
    let mut phase = |k: usize, jk: Option<R>| {
        let d = tau[k];
        t[k + 1] = t[k] + d;
        if let Some(jk) = jk {
            p[k + 1] = p[k] + d * (v[k] + d * (a[k] * 0.5 + d * jk * (1.0 / 6.0)));
            v[k + 1] = v[k] + d * (a[k] + d * 0.5 * jk);
            a[k + 1] = a[k] + d * jk;
        } else {
            p[k + 1] = p[k] + d * (v[k] + d * (a[k] * 0.5));
            v[k + 1] = v[k] + d * a[k];
            a[k + 1] = a[k];
        }
    };
    for (k, jk) in [
        Some(jerk),
        None,
        Some(-jerk),
        None,
        Some(-jerk),
        None,
        Some(jerk),
    ]
    .into_iter()
    .enumerate()
    {
        phase(k, jk);
    }
}

impl Profile {
    /// Builds a profile from its time parameters; computes the phase-boundary states and
    /// the case number.
    pub(crate) fn new(
        tau: [f64; 7],
        jerk: f64,
        v0: f64,
        ve: f64,
        peak_velocity: f64,
    ) -> Result<Self, PtpError> {
        let (mut t, mut p, mut v, mut a) = ([0.0; 8], [0.0; 8], [0.0; 8], [0.0; 8]);
        boundary_states(&tau, jerk, v0, &mut t, &mut p, &mut v, &mut a);
        let case = classify_with_total(&tau, t[7]).ok_or(PtpError::NoConvergence {
            what: "case classification (empty profile)",
        })?;
        Ok(Self {
            tau,
            jerk,
            v0,
            ve,
            peak_velocity,
            case,
            t,
            p,
            v,
            a,
        })
    }

    /// A profile from its time parameters and boundary states computed in a wider type
    /// (module `wide`: for extreme magnitudes, where a product such as `τ³·j` may not fit
    /// in `f64` although the position it contributes to does), rounded to `f64` once.
    pub(crate) fn from_boundaries(
        tau: [f64; 7],
        jerk: f64,
        v0: f64,
        ve: f64,
        peak_velocity: f64,
        states: Boundaries<f64>,
    ) -> Result<Self, PtpError> {
        let Boundaries { t, p, v, a } = states;
        let case = classify_with_total(&tau, t[7]).ok_or(PtpError::NoConvergence {
            what: "case classification (empty profile)",
        })?;
        Ok(Self {
            tau,
            jerk,
            v0,
            ve,
            peak_velocity,
            case,
            t,
            p,
            v,
            a,
        })
    }

    fn phase_jerks_of(j: f64) -> [f64; 7] {
        [j, 0.0, -j, 0.0, -j, 0.0, j]
    }

    /// The time parameters `[τ1, …, τ7]`.
    pub fn tau(&self) -> [f64; 7] {
        self.tau
    }

    /// The jerk magnitude used (`jmax`).
    pub fn jerk(&self) -> f64 {
        self.jerk
    }

    /// The jerk of each of the seven phases: `[+j, 0, −j, 0, −j, 0, +j]`.
    pub fn phase_jerks(&self) -> [f64; 7] {
        Self::phase_jerks_of(self.jerk)
    }

    /// Begin velocity.
    pub fn v0(&self) -> f64 {
        self.v0
    }

    /// End velocity.
    pub fn ve(&self) -> f64 {
        self.ve
    }

    /// Peak velocity `vp = v(t3)` reached after the up ramp.
    pub fn peak_velocity(&self) -> f64 {
        self.peak_velocity
    }

    /// The case number 1..=17 of thesis Figure E.1 (see [`classify`]).
    pub fn case(&self) -> u8 {
        self.case
    }

    /// Total duration `T = τ1 + … + τ7`.
    pub fn duration(&self) -> f64 {
        self.t[7]
    }

    /// Distance covered by the profile (equals the problem's distance to rounding).
    pub fn distance(&self) -> f64 {
        self.p[7]
    }

    /// Start times of the seven phases followed by the total duration.
    pub fn phase_start_times(&self) -> [f64; 8] {
        self.t
    }

    /// The state at the start of phase `k` (`k = 0..7`; `k = 7` is the end state), with
    /// the jerk of phase `k` (0 for `k = 7`). Returns `None` for `k > 7`.
    pub fn boundary_state(&self, k: usize) -> Option<State> {
        (k <= 7).then(|| State {
            position: self.p[k],
            velocity: self.v[k],
            acceleration: self.a[k],
            jerk: if k < 7 { self.phase_jerks()[k] } else { 0.0 },
        })
    }

    /// The exact state at time `t` (piecewise cubic position).
    ///
    /// Phase `k` covers `[t_k, t_{k+1})`; at a boundary the jerk of the following phase is
    /// reported. Outside the profile the motion is continued at constant velocity with
    /// zero acceleration and jerk — the profile starts and ends with zero acceleration, so
    /// this is the natural C² continuation:
    ///
    /// * `t < 0`: position `v0·t`, velocity `v0`;
    /// * `t ≥ T`: position `x + ve·(t − T)`, velocity `ve` (at `t = T` exactly the end state).
    ///
    /// A sampler that wants the end state held should therefore not sample past `T` unless
    /// `ve = 0`. A NaN `t` gives a NaN state.
    pub fn state_at(&self, t: f64) -> State {
        self.state_from(t, &mut 0)
    }

    /// [`Profile::state_at`] with the phase search starting at phase `*phase` (0-based)
    /// and `*phase` updated to the phase of `t`. For non-decreasing times, starting from the
    /// previous answer gives exactly the result of [`Profile::state_at`] while the whole
    /// walk passes over the phases once (a sampler's loop); for an earlier `t` the phase
    /// found is wrong, so reset `*phase` to 0 when times go back.
    pub fn state_from(&self, t: f64, phase: &mut usize) -> State {
        // A NaN `t` fails every comparison below and stays in phase `*phase` with d = NaN:
        // a NaN state.
        if t < 0.0 {
            return State {
                position: self.v0 * t,
                velocity: self.v0,
                acceleration: 0.0,
                jerk: 0.0,
            };
        }
        if t >= self.t[7] {
            return State {
                position: self.p[7] + self.v[7] * (t - self.t[7]),
                velocity: self.v[7],
                acceleration: self.a[7],
                jerk: 0.0,
            };
        }
        let mut k = (*phase).min(6);
        while k < 6 && t >= self.t[k + 1] {
            k += 1;
        }
        *phase = k;
        let jk = if t.is_nan() {
            f64::NAN
        } else {
            self.phase_jerks()[k]
        };
        let d = t - self.t[k];
        State {
            position: self.p[k] + d * (self.v[k] + d * (0.5 * self.a[k] + d * jk * (1.0 / 6.0))),
            velocity: self.v[k] + d * (self.a[k] + 0.5 * d * jk),
            acceleration: self.a[k] + d * jk,
            jerk: jk,
        }
    }
}

/// Shape of one velocity ramp for the case table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ramp {
    /// No ramp (τ1 = τ2 = τ3 = 0, i.e. the peak velocity equals the end-point velocity).
    None,
    /// Jerk phases only (τ2 = 0): the acceleration limit is not reached.
    Jerk,
    /// With a constant-acceleration phase (τ2 > 0).
    Full,
}

/// The case number 1..=17 of thesis Figure E.1 for the time parameters `tau`, or `None`
/// for an empty profile (all τ = 0, impossible for a distance > 0).
///
/// A τ counts as zero when `τ ≤ CASE_EPSILON · T` ([`CASE_EPSILON`], `T` the
/// duration). Ties are classified by this rule, i.e. by which phases are present:
///
/// * `vp = v0` (no up ramp) gives cases 7, 8, 9, 16, 17; `vp = ve` (no down ramp) gives
///   cases 5, 6, 9, 14, 15; `v0 = ve = vp = vmax` (cruise only) is case 9;
/// * a velocity change of exactly `amax²/jmax` has `τ2 = 0` (acceleration limit touched
///   for an instant, no constant-acceleration phase), so it is a "`τ2 = 0`" case;
/// * a distance of exactly the one needed to reach `vmax` has `τ4 = 0` (cases 10–17).
///
/// Table (up ramp / τ4 / down ramp; "full" = τ2 or τ6 > 0, "jerk" = only τ1,τ3 or τ5,τ7):
///
/// | τ4 > 0 | up    | down  | case | | τ4 = 0 | up   | down | case |
/// |--------|-------|-------|------|-|--------|------|------|------|
/// |        | full  | full  | 1    | |        | full | full | 10   |
/// |        | jerk  | jerk  | 2    | |        | full | jerk | 11   |
/// |        | full  | jerk  | 3    | |        | jerk | full | 12   |
/// |        | jerk  | full  | 4    | |        | jerk | jerk | 13   |
/// |        | full  | none  | 5    | |        | jerk | none | 14   |
/// |        | jerk  | none  | 6    | |        | full | none | 15   |
/// |        | none  | full  | 7    | |        | none | jerk | 16   |
/// |        | none  | jerk  | 8    | |        | none | full | 17   |
/// |        | none  | none  | 9    | |        |      |      |      |
pub fn classify(tau: &[f64; 7]) -> Option<u8> {
    classify_with_total(tau, tau.iter().sum())
}

/// [`classify`] with the duration `total = τ1 + … + τ7` already known.
fn classify_with_total(tau: &[f64; 7], total: f64) -> Option<u8> {
    if total.is_nan() || total <= 0.0 {
        return None;
    }
    let eps = CASE_EPSILON * total;
    let zero = |x: f64| x <= eps;
    let ramp = |tj: f64, ta: f64| {
        if zero(tj) && zero(ta) {
            Ramp::None
        } else if zero(ta) {
            Ramp::Jerk
        } else {
            Ramp::Full
        }
    };
    let up = ramp(tau[0].max(tau[2]), tau[1]);
    let down = ramp(tau[4].max(tau[6]), tau[5]);
    use Ramp::{Full, Jerk, None as No};
    let case = if !zero(tau[3]) {
        match (up, down) {
            (Full, Full) => 1,
            (Jerk, Jerk) => 2,
            (Full, Jerk) => 3,
            (Jerk, Full) => 4,
            (Full, No) => 5,
            (Jerk, No) => 6,
            (No, Full) => 7,
            (No, Jerk) => 8,
            (No, No) => 9,
        }
    } else {
        match (up, down) {
            (Full, Full) => 10,
            (Full, Jerk) => 11,
            (Jerk, Full) => 12,
            (Jerk, Jerk) => 13,
            (Jerk, No) => 14,
            (Full, No) => 15,
            (No, Jerk) => 16,
            (No, Full) => 17,
            (No, No) => return None,
        }
    };
    Some(case)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classify_table() {
        let c = |t: [f64; 7]| classify(&t);
        assert_eq!(c([1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]), Some(1));
        assert_eq!(c([1.0, 0.0, 1.0, 1.0, 1.0, 0.0, 1.0]), Some(2));
        assert_eq!(c([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]), Some(9));
        assert_eq!(c([0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0]), Some(17));
        assert_eq!(c([1.0, 1e-14, 1.0, 0.0, 0.0, 0.0, 0.0]), Some(14));
        assert_eq!(c([0.0; 7]), None);
    }

    #[test]
    fn evaluation_outside() {
        let p = Profile::new([1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0], 1.0, 0.5, 0.5, 1.5);
        let p = match p {
            Ok(p) => p,
            Err(e) => panic!("{e}"),
        };
        assert_eq!(p.case(), 13);
        let s = p.state_at(-2.0);
        assert_eq!((s.position, s.velocity), (-1.0, 0.5));
        let end = p.state_at(p.duration());
        let later = p.state_at(p.duration() + 2.0);
        assert!((later.position - end.position - 1.0).abs() < 1e-12);
        assert!(p.state_at(f64::NAN).position.is_nan());
    }
}
