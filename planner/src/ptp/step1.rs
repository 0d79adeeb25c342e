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
//!
//! The algorithm is generic over its scalar type: `f64` when every input lies in
//! `[2^−64, 2^64]` (one range test), else [`Wide`], the `f64` significand with an unbounded
//! exponent, followed by the checks that `f64` can hold the resulting profile
//! ([`PtpError::NotRepresentable`]).

use super::error::PtpError;
use super::limits::PtpProblem;
use super::peak::peak_velocity;
use super::profile::{Boundaries, Profile};
use super::ramp::{Ramp, distance, ramp_distance_ds};
use super::wide::Wide;
use crate::numeric::cubic::{CubeRoot, depressed_cubic_root};
use crate::numeric::roots::{
    HalleyTolerance, Real, RootError, last_float_where, safeguarded_newton,
};

/// Relative tolerance below the direct-ramp distance within which `x` is still accepted
/// (and served by the direct ramp, whose distance then differs from `x` by at most this).
const SHORT_TOLERANCE: f64 = 1e-12;

/// Bounds of the `f64` path: `2^−64` and `2^64`. With the distance and all limits in this
/// range (and `v0`, `ve` zero or in it), every intermediate quantity of the algorithm — at
/// most a product of six of them, e.g. `A² = a⁴/j²`, or a derivative squared times a step
/// cubed in the root solve — stays far inside the normal `f64` range (`2^±1022`), so no
/// operation overflows, underflows or loses bits to a subnormal result: `f64` rounds every
/// step as [`Wide`] would (only the cube roots differ, both to a few ulps).
const ORDINARY_MIN: f64 = 5.421_010_862_427_522e-20;
const ORDINARY_MAX: f64 = 18_446_744_073_709_551_616.0;

/// Whether `v` lies in `[2^−64, 2^64]` (false for NaN, infinities, zero and negatives):
/// for positive floats the bit patterns order like the values, so this is one subtraction
/// and one comparison.
#[inline(always)]
pub(super) fn ordinary(v: f64) -> bool {
    v.to_bits().wrapping_sub(ORDINARY_MIN.to_bits())
        <= ORDINARY_MAX.to_bits() - ORDINARY_MIN.to_bits()
}

/// The largest distance, `vmax` or `amax` accepted on the [`Wide`] path:
/// `f64::MAX·(1 − 2^−40)`, so that the profile's positions, velocities and accelerations,
/// which reach these values up to a few roundings, stay below `f64::MAX`.
const NEAR_MAX: f64 = f64::MAX - f64::MAX / 1_099_511_627_776.0;

fn root_error(what: &'static str) -> impl Fn(RootError) -> PtpError {
    move |_| PtpError::NoConvergence { what }
}

/// The time-optimal profile of `problem` (see the module docs of [`super`]).
///
/// Valid input of any magnitude is served: when the distance, a limit or a velocity lies
/// outside `[2^−64, 2^64]`, the same algorithm runs in a float with the `f64` significand
/// and an unbounded exponent, so nothing overflows or underflows on the way, and only the
/// profile's own numbers are rounded to `f64` (a subnormal position of a subnormal
/// distance is the nearest subnormal). The profile is as exact as for ordinary input, or,
/// where `f64` cannot hold it, refused ([`PtpError::NotRepresentable`]).
///
/// # Errors
/// [`PtpError::InvalidParameter`] for invalid input (including a distance, `vmax` or `amax`
/// within `2^−40` of `f64::MAX`, whose profile states could round beyond it),
/// [`PtpError::TooShort`] when the distance cannot accommodate the velocity change,
/// [`PtpError::NotRepresentable`] when `f64` cannot hold the time-optimal profile to full
/// precision (a duration beyond `f64::MAX` or below `2^−1022` seconds, or velocities or
/// accelerations below `2^−1022` over phases long enough for their rounding to move the
/// position beyond a rounding of the distance), [`PtpError::NoConvergence`] never in
/// practice (a root solve that misses its tolerance is reported, not ignored).
pub fn time_optimal(problem: &PtpProblem) -> Result<Profile, PtpError> {
    let PtpProblem {
        distance: x,
        v0,
        ve,
        limits,
    } = *problem;
    let (vmax, a, j) = (limits.vmax, limits.amax, limits.jmax);
    // The cheap range test: also a complete validation of ordinary input.
    let velocity = |v: f64| v == 0.0 || ordinary(v);
    if ordinary(x)
        & ordinary(vmax)
        & ordinary(a)
        & ordinary(j)
        & velocity(v0)
        & velocity(ve)
        & (v0 <= vmax)
        & (ve <= vmax)
    {
        let opt = optimum(x, v0, ve, vmax, a, j)?;
        return Profile::new(opt.tau, j, v0, ve, opt.vp);
    }
    problem.validate()?;
    wide_profile(problem)
}

/// [`time_optimal`] for a valid problem outside the `f64` range: the optimum in [`Wide`],
/// then the refusals for what `f64` cannot hold.
#[cold]
fn wide_profile(problem: &PtpProblem) -> Result<Profile, PtpError> {
    let PtpProblem {
        distance: x,
        v0,
        ve,
        limits,
    } = *problem;
    for (name, value) in [
        ("distance", x),
        ("vmax", limits.vmax),
        ("amax", limits.amax),
    ] {
        if value > NEAR_MAX {
            return Err(PtpError::InvalidParameter {
                name,
                value,
                reason: "must be at most f64::MAX·(1 − 2⁻⁴⁰) ≈ 1.7976931348607e308, so that \
                         the profile's states, which reach it up to rounding, stay finite",
            });
        }
    }
    let w = Wide::from_f64;
    let opt = optimum(
        w(x),
        w(v0),
        w(ve),
        w(limits.vmax),
        w(limits.amax),
        w(limits.jmax),
    )?;
    let tau = opt.tau;
    let jerk = w(limits.jmax);
    let states = Boundaries::new(&tau, jerk, w(v0));
    if let Some(e) = unrepresentable(problem, &tau, &states) {
        return Err(e);
    }
    Profile::from_boundaries(
        tau.map(Wide::to_f64),
        limits.jmax,
        v0,
        ve,
        opt.vp.to_f64(),
        states.to_f64(),
    )
}

/// The [`PtpError::NotRepresentable`] refusal of the profile with time parameters `tau`
/// and boundary states `b`, if `f64` cannot hold it to full precision.
///
/// The profile is stored as `f64` boundary states and evaluated from them in `f64`
/// ([`Profile::state_at`]). Its times keep full precision when the duration `T` lies in
/// `[2^−1022, f64::MAX]`. Each other rounding, of a state or of an intermediate product of
/// the evaluation, is within `ε` relative — except below the normal range, where it is up to
/// `2^−1074` absolute. Over a phase of length `d` such an error in a velocity moves the
/// position by up to `d·2^−1074`, in an acceleration (or in the product `d·j` of a short
/// stretch of a jerk phase) by up to `d²·2^−1074` and the velocity by `d·2^−1074`. Those can
/// only arise in a phase whose velocities (accelerations) are all below `2^−1022`; the
/// profile is refused when they exceed a rounding of the distance (of the peak velocity).
fn unrepresentable(
    problem: &PtpProblem,
    tau: &[Wide; 7],
    b: &Boundaries<Wide>,
) -> Option<PtpError> {
    let PtpProblem {
        distance: x,
        v0,
        ve,
        limits,
    } = *problem;
    let w = Wide::from_f64;
    let (vmax, amax, jmax) = (w(limits.vmax), w(limits.amax), w(limits.jmax));
    let total = b.t[7];
    let refuse = |name: &'static str, value: f64, quantity: &'static str, q: Wide| {
        Some(PtpError::NotRepresentable {
            distance: x,
            name,
            value,
            quantity,
            log2: q.log2(),
            log2_duration: total.log2(),
        })
    };
    if total.to_f64() == f64::INFINITY {
        // Name the limit whose phases take the most time.
        let jerk = tau[0] + tau[2] + tau[4] + tau[6];
        let acc = tau[1] + tau[5];
        let (name, value) = if tau[3] >= jerk && tau[3] >= acc {
            ("vmax", limits.vmax)
        } else if acc >= jerk {
            ("amax", limits.amax)
        } else {
            ("jmax", limits.jmax)
        };
        return refuse(name, value, "duration (s)", total);
    }
    if total < f64::MIN_POSITIVE {
        let (name, value) = if v0 >= ve { ("v0", v0) } else { ("ve", ve) };
        return refuse(name, value, "duration (s)", total);
    }
    let tiny = w(f64::from_bits(1));
    let (xw, normal) = (w(x), w(f64::MIN_POSITIVE));
    let peak = |s: &[Wide; 8]| s.iter().fold(Wide::ZERO, |m, q| m.max(q.abs()));
    let v_peak = peak(&b.v);
    // The limit that keeps the velocities (accelerations) small: the smallest of the
    // characteristic values.
    let smallest = |c: [(&'static str, f64, Wide); 3]| {
        let m = c
            .into_iter()
            .fold(c[0], |m, c| if c.2 < m.2 { c } else { m });
        (m.0, m.1)
    };
    for k in 0..7 {
        let d = tau[k];
        if d == 0.0 {
            continue;
        }
        // The largest magnitude in the phase (the states are monotone within a phase but
        // for the velocity of a jerk phase, whose extreme is at an end as well).
        let small = |s: &[Wide; 8]| {
            let m = s[k].abs().max(s[k + 1].abs());
            (m > 0.0 && m < f64::MIN_POSITIVE).then_some(m)
        };
        let slow = small(&b.v);
        let weak = small(&b.a);
        // d'·j below the normal range for d' < 2^−1022/j, in a jerk phase.
        let short = if k % 2 == 0 {
            d.min(normal / jmax)
        } else {
            Wide::ZERO
        };
        let (from_v, from_a, from_j) = (
            slow.map_or(Wide::ZERO, |_| d * tiny),
            weak.map_or(Wide::ZERO, |_| d * d * tiny),
            short * short * tiny,
        );
        let position = from_v + from_a + from_j;
        let velocity = weak.map_or(Wide::ZERO, |_| d * tiny) + short * tiny;
        if position <= xw * f64::EPSILON + tiny && velocity <= v_peak * f64::EPSILON + tiny {
            continue;
        }
        return if from_v >= from_a.max(from_j) {
            let (name, value) = smallest([
                ("vmax", limits.vmax, vmax),
                ("amax", limits.amax, (xw * amax).sqrt()),
                ("jmax", limits.jmax, (xw * xw * jmax).cbrt_positive()),
            ]);
            refuse(name, value, "velocity", slow.unwrap_or(Wide::ZERO))
        } else if let Some(a) = weak.filter(|_| from_a >= from_j) {
            let (name, value) = smallest([
                ("amax", limits.amax, amax),
                ("jmax", limits.jmax, (xw * jmax * jmax).cbrt_positive()),
                ("vmax", limits.vmax, vmax * vmax / xw),
            ]);
            refuse(name, value, "acceleration", a)
        } else {
            refuse("jmax", limits.jmax, "acceleration", short * jmax)
        };
    }
    None
}

/// The time parameters `τ1..τ7` and the peak velocity of the optimum, in the scalar type of
/// the computation.
struct Optimum<R> {
    tau: [R; 7],
    vp: R,
}

/// The algorithm of the module docs in the scalar type `R` (`f64`, or [`Wide`] for extreme
/// magnitudes). A [`PtpError::TooShort`] carries its numbers rounded to `f64`.
#[inline(always)]
fn optimum<R: CubeRoot>(x: R, v0: R, ve: R, vmax: R, a: R, j: R) -> Result<Optimum<R>, PtpError> {
    // Step 1, (4.4)–(4.11): assume τ4 > 0, i.e. vp = vmax.
    let up = Ramp::new(vmax - v0, a, j);
    let down = Ramp::new(vmax - ve, a, j);
    let d_max = (vmax + v0) * 0.5 * up.duration() + (vmax + ve) * 0.5 * down.duration();
    if x >= d_max {
        let tau4 = (x - d_max) / vmax;
        return Ok(phases(up, tau4, down, vmax));
    }

    // τ4 = 0. The direct ramp (vp = max(v0, ve)) is the shortest profile.
    let vlo = v0.max(ve);
    let x_min = distance(v0, ve, a, j);
    // Compared as the f64 it is reported as (the same number on the f64 path), so that a
    // refusal's `minimum` is always above the distance, also where both are subnormal.
    let reported = x_min.to_f64();
    if x < R::from_f64(reported) * (1.0 - SHORT_TOLERANCE) {
        return Err(PtpError::TooShort {
            distance: x.to_f64(),
            minimum: reported,
            reachable_ve: reachable_end_velocity(x, v0, ve, a, j, x_min)?,
        });
    }
    let (vp, up, down) = if x <= x_min {
        (vlo, Ramp::new(vlo - v0, a, j), Ramp::new(vlo - ve, a, j))
    } else {
        peak_velocity(x, v0, ve, vmax, a, j)?
    };
    Ok(phases(up, R::ZERO, down, vp))
}

/// The end velocity `w` between `v0` and `ve` whose direct ramp from `v0` covers exactly
/// `x` (given that the ramp to `ve` is longer than `x`), rounded to the `f64` nearest it on
/// the side of `v0` whose ramp fits within `x`.
///
/// With `w = v0 ± Δ`, the ramp covers `D(Δ) = (v0 ± Δ/2)·T(Δ)`, `T = 2√(Δ/j)` below
/// `A = a²/j` and `Δ/a + a/j` from it ((4.6)–(4.10)). The regime holding the root follows
/// from `D(A)`; accelerating, the root is that of the depressed cubic
/// `s³ + 2·v0·s = x√j` (`s = √Δ`) or of the quadratic `Δ² + (2·v0 + A)·Δ = 2(a·x − v0·A)`,
/// both in closed form; decelerating, the quadratic's smaller root, or the cubic
/// `2·v0·s − s³ = x√j` started from `x√j/(2·v0)`, below its first root. Newton steps on
/// `D − x` then polish that start (it is exact up to rounding but for the decelerating
/// cubic), so the count of steps does not grow with the ratio of the magnitudes.
#[cold]
fn reachable_end_velocity<R: CubeRoot>(
    x: R,
    v0: R,
    ve: R,
    a: R,
    j: R,
    x_min: R,
) -> Result<f64, PtpError> {
    let sigma = if ve >= v0 { 1.0 } else { -1.0 };
    let g = |s: R| {
        let dv = s * s;
        let w = v0 + dv * sigma;
        let (d, dd) = ramp_distance_ds(v0, w, dv, s, sigma, a, j);
        (d - x, dd)
    };
    let dv_max = (ve - v0).abs();
    let s_hi = dv_max.sqrt();
    let big_a = a * a / j;
    let xs = x * j.sqrt();
    // D(A) = (v0 ± A/2)·2a/j: where x is at least that, the root ramp reaches amax.
    let at_amax = big_a < dv_max && x > (v0 * 2.0 + big_a * sigma) * (a / j);
    let start = match (sigma > 0.0, at_amax) {
        (true, false) => depressed_cubic_root(v0 * 2.0, xs),
        (true, true) => {
            let (b, k) = (v0 * 2.0 + big_a, (a * x - v0 * big_a) * 2.0);
            (k * 2.0 / (b + (b * b + k * 4.0).sqrt())).sqrt()
        }
        (false, false) => xs / (v0 * 2.0),
        (false, true) => {
            let (b, k) = (v0 * 2.0 - big_a, (a * x - v0 * big_a) * 2.0);
            (k * 2.0 / (b + (b * b - k * 4.0).max(R::ZERO).sqrt())).sqrt()
        }
    };
    // g(0) = −x < 0 and g(s_hi) = D(v0 → ve) − x > 0 were established by the caller.
    // Quadratic convergence: stop when the ramp covers x to rounding (|g| ≤ 8 ulps of x),
    // or when the step vanishes; no absolute step tolerance, since the root may lie orders
    // of magnitude below s_hi (a short x after a fast v0).
    let tol = HalleyTolerance {
        step_rtol: 0.0,
        predicted_rtol: 0.0,
        xtol: R::ZERO,
        ftol: x * (8.0 * f64::EPSILON),
    };
    let start = if start > 0.0 && start < s_hi {
        start
    } else {
        s_hi * x / x_min
    };
    let s = safeguarded_newton(g, R::ZERO, s_hi, true, start, tol)
        .map_err(root_error("reachable end velocity"))?;
    // Move towards v0 until the direct ramp fits within x, so that the reported end
    // velocity is itself accepted by `time_optimal` (w carries the rounding of v0 ± s² and
    // of the conversion to f64, and where the ramp distance is flat in w that can be many
    // ulps). Between v0 and the first crossing the ramp is shorter than x, so bisection
    // between v0 (fits) and w (too long) ends on the last float that fits.
    let (v0_f, ve_f) = (v0.to_f64(), ve.to_f64());
    let w = (v0 + s * s * sigma)
        .to_f64()
        .clamp(v0_f.min(ve_f), v0_f.max(ve_f));
    let fits = |w: f64| distance(v0, R::from_f64(w), a, j) <= x;
    if fits(w) {
        return Ok(w);
    }
    Ok(last_float_where(v0_f, w, fits))
}

/// `[τ1, …, τ7]` of an up ramp, a cruise of `tau4` and a down ramp.
#[inline(always)]
fn phases<R: Real>(up: Ramp<R>, tau4: R, down: Ramp<R>, vp: R) -> Optimum<R> {
    Optimum {
        tau: [
            up.t_jerk,
            up.t_acc,
            up.t_jerk,
            tau4,
            down.t_jerk,
            down.t_acc,
            down.t_jerk,
        ],
        vp,
    }
}
