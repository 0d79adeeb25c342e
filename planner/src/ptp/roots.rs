//! A robust bracketed scalar root solve: safeguarded Newton with bisection fallback
//! (the classic `rtsafe` scheme).
//!
//! The bracket always contains a sign change; every iterate that leaves the bracket, or
//! that does not shrink the step fast enough, is replaced by a bisection step, so the
//! bracket width at least halves every two iterations. The loop stops on a tolerance
//! (step or bracket width below `xtol`, or an exact zero), never on an iteration count:
//! the iteration cap only turns a (practically impossible) failure into an error.

/// Maximum number of iterations before giving up with an error. With the bisection
/// safeguard this allows a bracket reduction far below `f64` resolution, so hitting it
/// means the function is not continuous (a bug), never "slow convergence".
const MAX_ITER: usize = 400;

/// The root solve failed: no sign change on the bracket, or no convergence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RootError {
    /// `f(lo)` and `f(hi)` have the same strict sign (or one is NaN).
    NotBracketed,
    /// The tolerance was not met within [`MAX_ITER`] iterations.
    NoConvergence,
}

/// Finds `s ∈ [lo, hi]` with `f(s) = 0`, where `f` returns `(value, derivative)` and
/// `f_lo = f(lo)`, `f_hi = f(hi)` (values the caller already has, or `None` to evaluate
/// them) have opposite signs; a zero at either end is returned as is.
///
/// `start` is the first iterate; it may be an end of the bracket (Newton from the end on
/// the convex side converges monotonically). `None` starts at the secant point of the
/// bracket. Stops when the last step or the bracket is at most `xtol` wide, or `f` is
/// exactly 0.
///
/// `known_bracket`: the caller has proven the sign change analytically; if rounding in
/// `f` makes both ends show the same sign, the root is within rounding of an end, and
/// the end with the smaller `|f|` is returned instead of [`RootError::NotBracketed`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn safeguarded_newton<F>(
    mut f: F,
    lo: f64,
    hi: f64,
    f_lo: Option<f64>,
    f_hi: Option<f64>,
    start: Option<f64>,
    xtol: f64,
    known_bracket: bool,
) -> Result<f64, RootError>
where
    F: FnMut(f64) -> (f64, f64),
{
    let flo = f_lo.unwrap_or_else(|| f(lo).0);
    if flo == 0.0 {
        return Ok(lo);
    }
    let fhi = f_hi.unwrap_or_else(|| f(hi).0);
    if fhi == 0.0 {
        return Ok(hi);
    }
    if flo.is_nan() || fhi.is_nan() {
        return Err(RootError::NotBracketed);
    }
    if (flo > 0.0) == (fhi > 0.0) {
        return if known_bracket {
            Ok(if flo.abs() <= fhi.abs() { lo } else { hi })
        } else {
            Err(RootError::NotBracketed)
        };
    }
    // Orient: f(neg) < 0 < f(pos).
    let (mut neg, mut pos) = if flo < 0.0 { (lo, hi) } else { (hi, lo) };
    let secant = lo - flo * (hi - lo) / (fhi - flo);
    let mut s = match start {
        Some(g) if (lo..=hi).contains(&g) => g,
        _ if secant > lo && secant < hi => secant,
        _ => 0.5 * (lo + hi),
    };
    // Allow any first Newton step that stays inside the bracket.
    let mut dx_old = 2.0 * (hi - lo).abs();
    let mut dx = dx_old;
    for _ in 0..MAX_ITER {
        let (fs, dfs) = f(s);
        if fs == 0.0 {
            return Ok(s);
        }
        if fs < 0.0 {
            neg = s;
        } else {
            pos = s;
        }
        let (a, b) = if neg < pos { (neg, pos) } else { (pos, neg) };
        let newton = s - fs / dfs;
        let newton_ok = newton.is_finite()
            && newton > a
            && newton < b
            && (2.0 * fs).abs() <= (dx_old * dfs).abs();
        dx_old = dx;
        let next = if newton_ok { newton } else { 0.5 * (a + b) };
        dx = (next - s).abs();
        s = next;
        if dx <= xtol || b - a <= xtol {
            return Ok(s);
        }
    }
    Err(RootError::NoConvergence)
}

/// Stopping tolerances of [`safeguarded_halley`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HalleyTolerance {
    /// Stop after a Halley step of at most `step_rtol·|s|` (cubic convergence: the error
    /// left is of the order of `step_rtol³`).
    pub step_rtol: f64,
    /// Stop after a Halley step whose predicted remaining error `|C|·|Δs|³` is at most
    /// `predicted_rtol·|s|`, where `C = f″²/(4f′²) − f‴/(6f′)` is Halley's asymptotic
    /// error constant at the iterate (needs `f‴`; a NaN third derivative disables it).
    pub predicted_rtol: f64,
    /// Stop when a step or the bracket is at most this wide (absolute).
    pub xtol: f64,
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
pub(crate) fn safeguarded_halley<F>(
    mut f: F,
    lo: f64,
    hi: f64,
    rising: bool,
    start: f64,
    tol: HalleyTolerance,
) -> Result<f64, RootError>
where
    F: FnMut(f64) -> [f64; 4],
{
    let (mut neg, mut pos) = if rising { (lo, hi) } else { (hi, lo) };
    let mut s = if (lo..=hi).contains(&start) {
        start
    } else {
        0.5 * (lo + hi)
    };
    let mut dx_old = 2.0 * (hi - lo).abs();
    let mut dx = dx_old;
    for _ in 0..MAX_ITER {
        let [fs, d1, d2, d3] = f(s);
        if fs == 0.0 {
            return Ok(s);
        }
        if fs < 0.0 {
            neg = s;
        } else {
            pos = s;
        }
        let (a, b) = if neg < pos { (neg, pos) } else { (pos, neg) };
        let accept = |next: f64| {
            next.is_finite() && next > a && next < b && 2.0 * (next - s).abs() <= dx_old
        };
        let halley = s - 2.0 * fs * d1 / (2.0 * d1 * d1 - fs * d2);
        let (next, cubic) = if accept(halley) {
            (halley, true)
        } else {
            let newton = s - fs / d1;
            let next = if accept(newton) {
                newton
            } else {
                0.5 * (a + b)
            };
            (next, false)
        };
        dx_old = dx;
        dx = (next - s).abs();
        s = next;
        if cubic {
            // |C|·dx³ ≤ rtol·|s| with C = (3f″² − 2f′f‴)/(12f′²), free of divisions.
            let predicted = (3.0 * d2 * d2 - 2.0 * d1 * d3).abs() * (dx * dx * dx);
            if dx <= tol.step_rtol * s.abs()
                || predicted <= tol.predicted_rtol * s.abs() * 12.0 * d1 * d1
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_cube_root() {
        let r = safeguarded_newton(
            |s| (s * s * s - 2.0, 3.0 * s * s),
            0.0,
            2.0,
            None,
            None,
            Some(1.0),
            1e-15,
            false,
        );
        let r = r.unwrap_or(f64::NAN);
        assert!((r - 2f64.cbrt()).abs() < 1e-14, "{r}");
    }

    #[test]
    fn decreasing_function_and_bad_derivative() {
        // Derivative deliberately useless: bisection must still converge.
        let r = safeguarded_newton(
            |s| (1.0 - s, 0.0),
            0.0,
            3.0,
            None,
            None,
            Some(2.9),
            1e-14,
            false,
        );
        let r = r.unwrap_or(f64::NAN);
        assert!((r - 1.0).abs() < 1e-13, "{r}");
    }

    #[test]
    fn not_bracketed() {
        let r = safeguarded_newton(
            |s| (s * s + 1.0, 2.0 * s),
            -1.0,
            1.0,
            None,
            None,
            None,
            1e-14,
            false,
        );
        assert_eq!(r, Err(RootError::NotBracketed));
    }

    #[test]
    fn known_bracket_returns_nearest_end() {
        let r = safeguarded_newton(
            |s| (s + 1e-17, 1.0),
            0.0,
            1.0,
            None,
            None,
            None,
            1e-14,
            true,
        );
        assert_eq!(r, Ok(0.0));
    }

    #[test]
    fn zero_at_endpoint() {
        assert_eq!(
            safeguarded_newton(|s| (s, 1.0), 0.0, 1.0, None, None, None, 1e-14, false),
            Ok(0.0)
        );
    }
}
