//! Scalar root finding, the one place the planners solve `f(s) = 0`.
//!
//! * [`safeguarded_halley`]: a robust bracketed solve, safeguarded Halley steps with Newton and
//!   bisection fallbacks (the `rtsafe` scheme with a third-order step; with `f″ = 0` the steps
//!   are Newton steps, see [`safeguarded_newton`]). Used by the point-to-point peak velocity and
//!   reachable end velocity, the roots of blend polynomials and the arc-length inverse.
//! * [`last_float_where`]: bisection down to adjacent floats, for a result that must itself
//!   satisfy a predicate exactly (not only to a tolerance).
//!
//! The solvers are generic over the scalar type [`Real`]: `f64`, or a float with the same
//! 53-bit significand and an unbounded exponent (the point-to-point planner's path for inputs
//! of extreme magnitude, `ptp::wide`). Both round every operation correctly, so one algorithm
//! serves both; `f64` compiles to the same code as a non-generic solver.
//!
//! The bracket always contains a sign change; every iterate that leaves the bracket, or
//! that does not shrink the step fast enough, is replaced by a bisection step, so the
//! bracket width at least halves every two iterations. The loop stops on a tolerance
//! (a step, the bracket, or the predicted error, see [`HalleyTolerance`]), never on an
//! iteration count: the iteration cap only turns a (practically impossible) failure into an
//! error.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A real scalar type the solvers (and the point-to-point planner) compute in: `f64`, or a
/// type with the same correctly rounded arithmetic on a 53-bit significand but a wider
/// exponent range. Mixed operations with an `f64` constant on the right (`x * 0.5`) convert
/// the constant exactly.
pub(crate) trait Real:
    Copy
    + PartialOrd
    + PartialOrd<f64>
    + PartialEq<f64>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// Zero.
    const ZERO: Self;
    /// One.
    const ONE: Self;
    /// NaN (an unknown derivative).
    const NAN: Self;
    /// The value of an `f64`, exactly.
    fn from_f64(x: f64) -> Self;
    /// The nearest `f64` (±∞ beyond its range, 0 or a subnormal below it).
    fn to_f64(self) -> f64;
    /// Correctly rounded square root (NaN for a negative argument).
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// The smaller value, ignoring a NaN (as [`f64::min`]).
    fn min(self, other: Self) -> Self;
    /// The larger value, ignoring a NaN (as [`f64::max`]).
    fn max(self, other: Self) -> Self;
    /// `self` limited to `[lo, hi]` (`lo ≤ hi`; a NaN stays NaN).
    fn clamp(self, lo: Self, hi: Self) -> Self;
    /// Neither infinite nor NaN.
    fn is_finite(self) -> bool;
}

impl Real for f64 {
    const ZERO: f64 = 0.0;
    const ONE: f64 = 1.0;
    const NAN: f64 = f64::NAN;
    #[inline(always)]
    fn from_f64(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn min(self, other: f64) -> f64 {
        f64::min(self, other)
    }
    #[inline(always)]
    fn max(self, other: f64) -> f64 {
        f64::max(self, other)
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> f64 {
        // Not `f64::clamp`, which panics when its bounds are out of order by rounding.
        if self < lo {
            lo
        } else if self > hi {
            hi
        } else {
            self
        }
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
}

/// Maximum number of iterations before giving up with an error. With the bisection
/// safeguard this allows a bracket reduction far below `f64` resolution, so hitting it
/// means the function is not continuous (a bug), never "slow convergence".
const MAX_ITER: usize = 400;

/// The root solve failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RootError {
    /// The tolerance was not met within [`MAX_ITER`] iterations.
    NoConvergence,
}

/// Stopping tolerances of [`safeguarded_halley`] (`xtol` and `ftol` in the solver's scalar type).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HalleyTolerance<R = f64> {
    /// Stop after a Halley step of at most `step_rtol·|s|` (cubic convergence: the error
    /// left is of the order of `step_rtol³`).
    pub step_rtol: f64,
    /// Stop after a Halley step whose predicted remaining error `|C|·|Δs|³` is at most
    /// `predicted_rtol·|s|`, where `C = f″²/(4f′²) − f‴/(6f′)` is Halley's asymptotic
    /// error constant at the iterate (needs `f‴`; a NaN third derivative disables it).
    pub predicted_rtol: f64,
    /// Stop when a step or the bracket is at most this wide (absolute).
    pub xtol: R,
    /// Stop when `|f(s)|` is at most this (absolute; `0` stops only on an exact zero).
    pub ftol: R,
}

/// Finds `s ∈ [lo, hi]` with `f(s) = 0` by Halley steps, where `f` returns
/// `[value, f′, f″, f‴]` (`f‴` may be NaN when not known).
///
/// The caller has proven the sign change analytically: `rising` means `f(lo) < 0 ≤ f(hi)`,
/// otherwise `f(lo) > 0 ≥ f(hi)`; rounding near an end then only moves the result within
/// rounding of that end. Each iterate takes the Halley step when it stays inside the
/// bracket and at most half the step before last, else the Newton step under the same
/// conditions, else bisection, so the bracket keeps shrinking.
///
/// Stops on the tolerances of [`HalleyTolerance`] or when `f` is exactly 0, never on an
/// iteration count: the cap only turns a (practically impossible) failure into
/// [`RootError::NoConvergence`].
pub(crate) fn safeguarded_halley<R, F>(
    mut f: F,
    lo: R,
    hi: R,
    rising: bool,
    start: R,
    tol: HalleyTolerance<R>,
) -> Result<R, RootError>
where
    R: Real,
    F: FnMut(R) -> [R; 4],
{
    let (mut neg, mut pos) = if rising { (lo, hi) } else { (hi, lo) };
    let mut s = if lo <= start && start <= hi {
        start
    } else {
        (lo + hi) * 0.5
    };
    let mut dx_old = (hi - lo).abs() * 2.0;
    let mut dx = dx_old;
    for _ in 0..MAX_ITER {
        let [fs, d1, d2, d3] = f(s);
        if fs.abs() <= tol.ftol {
            return Ok(s);
        }
        if fs < 0.0 {
            neg = s;
        } else {
            pos = s;
        }
        let (a, b) = if neg < pos { (neg, pos) } else { (pos, neg) };
        let accept =
            |next: R| next.is_finite() && next > a && next < b && (next - s).abs() * 2.0 <= dx_old;
        let halley = s - fs * 2.0 * d1 / (d1 * 2.0 * d1 - fs * d2);
        let (next, cubic) = if accept(halley) {
            (halley, true)
        } else {
            let newton = s - fs / d1;
            let next = if accept(newton) {
                newton
            } else {
                (a + b) * 0.5
            };
            (next, false)
        };
        dx_old = dx;
        dx = (next - s).abs();
        s = next;
        if cubic {
            // |C|·dx³ ≤ rtol·|s| with C = (3f″² − 2f′f‴)/(12f′²), free of divisions.
            let predicted = (d2 * 3.0 * d2 - d1 * 2.0 * d3).abs() * (dx * dx * dx);
            if dx <= s.abs() * tol.step_rtol
                || predicted <= s.abs() * tol.predicted_rtol * 12.0 * d1 * d1
            {
                return Ok(s);
            }
        }
        if dx <= tol.xtol || b - a <= tol.xtol {
            return Ok(s);
        }
    }
    Err(RootError::NoConvergence)
}

/// [`safeguarded_halley`] with Newton steps: `f` returns `(value, f′)`.
pub(crate) fn safeguarded_newton<R, F>(
    mut f: F,
    lo: R,
    hi: R,
    rising: bool,
    start: R,
    tol: HalleyTolerance<R>,
) -> Result<R, RootError>
where
    R: Real,
    F: FnMut(R) -> (R, R),
{
    let newton = HalleyTolerance {
        step_rtol: 0.0,
        predicted_rtol: 0.0,
        ..tol
    };
    safeguarded_halley(
        |s| {
            let (v, d) = f(s);
            [v, d, R::ZERO, R::NAN]
        },
        lo,
        hi,
        rising,
        start,
        newton,
    )
}

/// The float nearest `no` (towards `yes`) on the `yes` side of a predicate that holds at `yes`
/// and fails at `no`: bisection until the two are adjacent floats, then `yes`.
pub(crate) fn last_float_where(mut yes: f64, mut no: f64, holds: impl Fn(f64) -> bool) -> f64 {
    loop {
        let mid = 0.5 * (yes + no);
        if mid == yes || mid == no {
            return yes;
        }
        if holds(mid) {
            yes = mid;
        } else {
            no = mid;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIGHT: HalleyTolerance = HalleyTolerance {
        step_rtol: 0.0,
        predicted_rtol: 0.0,
        xtol: 1e-15,
        ftol: 0.0,
    };

    #[test]
    fn finds_cube_root_by_halley() {
        let f = |s: f64| [s * s * s - 2.0, 3.0 * s * s, 6.0 * s, 6.0];
        let r = safeguarded_halley(f, 0.0, 2.0, true, 1.0, TIGHT).unwrap_or(f64::NAN);
        assert!((r - 2f64.cbrt()).abs() < 1e-14, "{r}");
    }

    #[test]
    fn newton_steps_when_the_second_derivative_is_zero() {
        let f = |s: f64| [s * s * s - 2.0, 3.0 * s * s, 0.0, f64::NAN];
        let r = safeguarded_halley(f, 0.0, 2.0, true, 2.0, TIGHT).unwrap_or(f64::NAN);
        assert!((r - 2f64.cbrt()).abs() < 1e-14, "{r}");
    }

    #[test]
    fn decreasing_function_and_bad_derivative() {
        // Derivative deliberately useless: bisection must still converge.
        let f = |s: f64| [1.0 - s, 0.0, 0.0, f64::NAN];
        let tol = HalleyTolerance {
            xtol: 1e-14,
            ..TIGHT
        };
        let r = safeguarded_halley(f, 0.0, 3.0, false, 2.9, tol).unwrap_or(f64::NAN);
        assert!((r - 1.0).abs() < 1e-13, "{r}");
    }

    #[test]
    fn predicted_error_stops_early_and_exactly() {
        let mut evals = 0;
        let f = |s: f64| {
            evals += 1;
            [s * s - 2.0, 2.0 * s, 2.0, 0.0]
        };
        let tol = HalleyTolerance {
            step_rtol: 0.0,
            predicted_rtol: 1e-15,
            xtol: 0.0,
            ftol: 0.0,
        };
        let r = safeguarded_halley(f, 1.0, 2.0, true, 1.5, tol).unwrap_or(f64::NAN);
        assert!((r - 2f64.sqrt()).abs() <= 4.0 * f64::EPSILON, "{r}");
        assert!(evals <= 3, "{evals} evaluations");
    }

    #[test]
    fn last_float_is_adjacent_to_the_first_failure() {
        let x = last_float_where(0.0, 1.0, |x| x * x <= 0.5);
        assert!(x * x <= 0.5);
        let next = f64::from_bits(x.to_bits() + 1);
        assert!(next * next > 0.5);
    }
}
