//! Step 1: the time-optimal time parameters τ1..τ7 and the case selection
//! (thesis Sec. 4.2.1, equations (4.4)–(4.16), Appendices E and F).
//!
//! Notation: `x` = distance (`x_max`), `v0`/`ve` = begin/end velocity, `a` = `amax`,
//! `j` = `jmax`, `vp = v(t3)` = peak velocity, `A = a²/j` = the smallest velocity change
//! whose ramp reaches the acceleration limit.
//!
//! A *ramp* changes the velocity by `Δv ≥ 0` with zero acceleration at both ends using
//! the jerk-limited bang-bang acceleration profile of App. F:
//!
//! * `Δv ≥ A` (conditions (4.5), (4.8)): `τ1 = τ3 = a/j`, `τ2 = Δv/a − a/j` ((4.6), (4.9), (F.4), (F.5));
//! * `Δv < A`: `τ1 = τ3 = √(Δv/j)`, `τ2 = 0` ((4.7), (4.10), (F.8)).
//!
//! The acceleration profile of a ramp is symmetric, so its distance is the mean velocity
//! times its duration: `D(u → w) = ½(u + w)(2τ1 + τ2)` — the terms of (4.11).
//!
//! The algorithm:
//!
//! 1. Assume a cruise phase, (4.4): `vp = vmax`, ramps by (4.5)–(4.10); `τ4` from
//!    (4.11). If `τ4 ≥ 0` this is the optimum (cases 1–9).
//! 2. Otherwise `τ4 = 0` and `vp ∈ [max(v0, ve), vmax)` solves
//!    `d(vp) = D(v0 → vp) + D(vp → ve) = x` (cases 10–17). `d` is continuous and strictly
//!    increasing, so the root is unique. Its regime (which ramps reach `amax`) is fixed
//!    by evaluating `d` at the breakpoints `v0 + A`, `ve + A`:
//!    * both ramps reach `amax` ((4.12)): the quadratic (4.13), solved in closed form;
//!    * otherwise ((4.14)–(4.16)): a bracketed Halley solve in the variable
//!      `s = √(vp − max(v0, ve))`, in which `d` is smooth (no infinite slope at
//!      `vp = max(v0, ve)`) and, per regime, a quartic polynomial or a cubic plus one
//!      square root (module [`super::peak`]).
//! 3. If `x < d(max(v0, ve))`, the direct ramp from `v0` to `ve`, the distance is too short
//!    to change the velocity ([`PtpError::TooShort`]); the reachable end velocity solves
//!    `D(v0 → w) = x` for `w` between `v0` and `ve` (the ramp distance is concave in `√|w − v0|`
//!    and exceeds `x` at `w = ve`, so the first crossing from `v0` is unique).

use super::error::PtpError;
use super::limits::PtpProblem;
use super::peak::peak_velocity;
use super::profile::Profile;
use super::ramp::{Ramp, ramp_distance, ramp_distance_ds};
use crate::numeric::roots::{HalleyTolerance, RootError, last_float_where, safeguarded_newton};

/// Relative tolerance below the direct-ramp distance within which `x` is still accepted
/// (and served by the direct ramp, whose distance then differs from `x` by at most this).
const SHORT_TOLERANCE: f64 = 1e-12;

fn root_error(what: &'static str) -> impl Fn(RootError) -> PtpError {
    move |_| PtpError::NoConvergence { what }
}

/// The time-optimal profile of `problem` (see the module docs of [`super`]).
///
/// # Errors
/// [`PtpError::InvalidParameter`] for invalid input, [`PtpError::TooShort`] when the
/// distance cannot accommodate the velocity change, [`PtpError::NoConvergence`] never
/// in practice (a root solve that misses its tolerance is reported, not ignored).
pub fn time_optimal(problem: &PtpProblem) -> Result<Profile, PtpError> {
    problem.validate()?;
    let PtpProblem {
        distance: x,
        v0,
        ve,
        limits,
    } = *problem;
    let (vmax, a, j) = (limits.vmax, limits.amax, limits.jmax);

    // Step 1, (4.4)–(4.11): assume τ4 > 0, i.e. vp = vmax.
    let up = Ramp::new(vmax - v0, a, j);
    let down = Ramp::new(vmax - ve, a, j);
    let d_max = 0.5 * (vmax + v0) * up.duration() + 0.5 * (vmax + ve) * down.duration();
    if x >= d_max {
        let tau4 = (x - d_max) / vmax;
        return build(up, tau4, down, j, v0, ve, vmax);
    }

    // τ4 = 0. The direct ramp (vp = max(v0, ve)) is the shortest profile.
    let vlo = v0.max(ve);
    let x_min = ramp_distance(v0, ve, a, j);
    if x < x_min * (1.0 - SHORT_TOLERANCE) {
        return Err(PtpError::TooShort {
            distance: x,
            minimum: x_min,
            reachable_ve: reachable_end_velocity(x, v0, ve, a, j, x_min)?,
        });
    }
    let (vp, up, down) = if x <= x_min {
        (vlo, Ramp::new(vlo - v0, a, j), Ramp::new(vlo - ve, a, j))
    } else {
        peak_velocity(x, v0, ve, vmax, a, j)?
    };
    build(up, 0.0, down, j, v0, ve, vp)
}

/// The end velocity `w` between `v0` and `ve` whose direct ramp from `v0` covers exactly
/// `x` (given that the ramp to `ve` is longer than `x`).
fn reachable_end_velocity(
    x: f64,
    v0: f64,
    ve: f64,
    a: f64,
    j: f64,
    x_min: f64,
) -> Result<f64, PtpError> {
    let sigma = if ve >= v0 { 1.0 } else { -1.0 };
    let g = |s: f64| {
        let dv = s * s;
        let w = v0 + sigma * dv;
        let (d, dd) = ramp_distance_ds(v0, w, dv, s, sigma, a, j);
        (d - x, dd)
    };
    let s_hi = (ve - v0).abs().sqrt();
    // g(0) = −x < 0 and g(s_hi) = D(v0 → ve) − x > 0 were established by the caller; start
    // at the secant point. Quadratic convergence: stop on the step only at rounding level.
    let tol = HalleyTolerance {
        step_rtol: 0.0,
        predicted_rtol: 0.0,
        xtol: 4.0 * f64::EPSILON * s_hi,
        ftol: 0.0,
    };
    let start = s_hi * x / x_min;
    let s = safeguarded_newton(g, 0.0, s_hi, true, start, tol)
        .map_err(root_error("reachable end velocity"))?;
    // Move towards v0 until the direct ramp fits within x, so that the reported end
    // velocity is itself accepted by `time_optimal` (w carries the rounding of v0 ± s²,
    // and where the ramp distance is flat in w that can be many ulps). Between v0 and the
    // first crossing the ramp is shorter than x (its distance is concave in √|w − v0|), so
    // bisection between v0 (fits) and w (too long) ends on the last float that fits.
    let w = (v0 + sigma * s * s).clamp(v0.min(ve), v0.max(ve));
    if ramp_distance(v0, w, a, j) <= x {
        return Ok(w);
    }
    Ok(last_float_where(v0, w, |mid| {
        ramp_distance(v0, mid, a, j) <= x
    }))
}

fn build(
    up: Ramp,
    tau4: f64,
    down: Ramp,
    j: f64,
    v0: f64,
    ve: f64,
    vp: f64,
) -> Result<Profile, PtpError> {
    let tau = [
        up.t_jerk,
        up.t_acc,
        up.t_jerk,
        tau4,
        down.t_jerk,
        down.t_acc,
        down.t_jerk,
    ];
    Profile::new(tau, j, v0, ve, vp)
}
