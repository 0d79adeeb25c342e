//! The peak velocity of a profile without cruise phase (`τ4 = 0`, cases 10–17): the root
//! of the distance equation `d(vp) = D(v0 → vp) + D(vp → ve) = x`, thesis (4.12)–(4.16).
//!
//! Notation as in [`super::step1`]: `vlo = max(v0, ve)`, `c = vlo − min(v0, ve) ≥ 0` (the
//! ramp from the smaller end velocity changes the velocity by `c` more than the other),
//! `m = vlo + min(v0, ve)`, `A = a²/j`. The unknown is `s = √(vp − vlo)`, in which `d` is
//! smooth: the ramp from `vlo` changes the velocity by exactly `s²`, the other by `c + s²`.
//!
//! The ramp from `vlo` is the smaller one, so it can reach `amax` only if the other does
//! too. That leaves three regimes, fixed by the breakpoints `vp = min(v0, ve) + A` and
//! `vp = vlo + A`:
//!
//! * **both ramps at `amax`** ((4.12)–(4.13)): a quadratic in `vp`, closed form;
//! * **only the larger ramp at `amax`**: `d·√j·…` is the quartic
//!   `½(m + s²)((c + s²)/a + a/j) + (2·vlo + s²)·s/√j` in `s` (no square root);
//! * **neither ramp at `amax`** ((4.14)–(4.16)):
//!   `d·√j = (2·vlo + s²)·s + (m + s²)·√(c + s²)`.
//!
//! In the last two regimes `g(s) = d − x` is increasing and convex in `s` (a polynomial
//! with non-negative coefficients plus `(m + s²)·√(c + s²)`, whose second derivative
//! `2u + 4s²/u + (m + s²)·c/u³`, `u = √(c + s²)`, is positive), so Halley/Newton steps
//! started above the root descend onto it; [`safeguarded_halley`] keeps them inside the
//! bracket regardless.

use super::error::PtpError;
use super::ramp::Ramp;
use crate::numeric::cubic::{depressed_cubic_guess, depressed_cubic_root};
use crate::numeric::roots::{HalleyTolerance, RootError, safeguarded_halley};

/// Stop when a Halley step is at most this fraction of `s`: the step's error is then of
/// the order of the cube of this (the method converges cubically), far below `f64`.
const HALLEY_STEP_TOL: f64 = 1e-6;

/// Stop when the predicted error after a Halley step (its asymptotic error constant times
/// the step cubed, see [`HalleyTolerance`]) is at most this fraction of `s`.
const HALLEY_PREDICTED_TOL: f64 = 1e-14;

/// Solves `d(vp) = x` for `vp ∈ (vlo, vmax)`, given `d(vlo) < x < d(vmax)` (checked by
/// the caller).
///
/// Returns `(vp, up ramp, down ramp)`. The ramps' time parameters are computed from `s`
/// itself, not from `vp` (a change of one ulp of `vp` shifts a square-root ramp's distance
/// by `~√ulp`): the ramp from `vlo` lasts `2s/√j`, the other `2√(c + s²)/√j` or, at
/// amax, its (4.9) form.
#[inline]
pub(super) fn peak_velocity(
    x: f64,
    v0: f64,
    ve: f64,
    vmax: f64,
    a: f64,
    j: f64,
) -> Result<(f64, Ramp, Ramp), PtpError> {
    let (vlo, vmin) = (v0.max(ve), v0.min(ve));
    let (c, m) = (vlo - vmin, vlo + vmin);
    let big_a = a * a / j;
    let rj = j.sqrt();
    let (inv_rj, a_j) = (1.0 / rj, a / j);
    let s_max = (vmax - vlo).sqrt();
    // The regime holding the root, from the sign of d − x at the breakpoints, which in s
    // are s1 = √(A − c) (the larger ramp reaches amax; its Δ = A, so √(Δ) = a/√j) and
    // s2 = a/√j (the smaller ramp reaches amax too).
    let s1 = (big_a - c).max(0.0).sqrt();
    let s2 = a / rj;
    let (lo, hi, s, larger) = if s1 > 0.0
        && (s1 >= s_max || {
            // d·√j at s1 with neither ramp at amax (u = √(c + s1²) = a/√j there).
            let s1_sq = big_a - c;
            (2.0 * vlo + s1_sq) * s1 + (m + s1_sq) * s2 >= x * rj
        }) {
        let hi = s1.min(s_max);
        let s = neither_at_amax(x * rj, vlo, c, m, hi)?;
        let larger = Ramp {
            t_jerk: ((c + s * s).sqrt() * inv_rj).min(a_j),
            t_acc: 0.0,
        };
        (0.0, hi, s, larger)
    } else if s2 >= s_max || {
        // d at s2 with the larger ramp at amax (the smaller one just reaches it).
        0.5 * (m + big_a) * ((c + big_a) / a + a / j) + (2.0 * vlo + big_a) * (a / j) >= x
    } {
        let (lo, hi) = (s1.min(s_max), s2.min(s_max));
        // The quartic k4 s⁴ + k3 s³ + k2 s² + k1 s + k0.
        let (k4, k3, k2, k1) = (
            0.5 / a,
            1.0 / rj,
            0.5 * (2.0 * vlo + big_a) / a,
            2.0 * vlo / rj,
        );
        let k0 = 0.5 * m * (c + big_a) / a - x;
        // The guess of [`upper_start`] (a ramp-duration bound): here only a start, since
        // the bracket is the regime's own.
        let start = depressed_cubic_guess(0.5 * (4.0 * vlo - c), 0.5 * x * rj)
            .map_or(hi, |s| s.clamp(lo, hi));
        let s = solve(|s| quartic(k0, k1, k2, k3, k4, s), lo, hi, true, start)?;
        (lo, hi, s, Ramp::new(c + s * s, a, j))
    } else {
        // (4.12)–(4.13): both ramps reach amax; the quadratic
        // 2 vp² + 2 A vp + C = 0, C = A (v0 + ve) − v0² − ve² − 2 a x, in the
        // cancellation-free form vp = −C / (A + √(A² − 2C)).
        let cq = big_a * (v0 + ve) - v0 * v0 - ve * ve - 2.0 * a * x;
        let vp = (-cq / (big_a + (big_a * big_a - 2.0 * cq).max(0.0).sqrt()))
            .clamp((vlo + big_a).min(vmax), vmax);
        return Ok((vp, Ramp::new(vp - v0, a, j), Ramp::new(vp - ve, a, j)));
    };
    // The ramp from vlo changes the velocity by exactly s², without reaching amax.
    let smaller = Ramp {
        t_jerk: (s * inv_rj).min(a_j),
        t_acc: 0.0,
    };
    let vp = (vlo + s * s).clamp(vlo + lo * lo, vlo + hi * hi);
    Ok(if v0 >= ve {
        (vp, smaller, larger)
    } else {
        (vp, larger, smaller)
    })
}

/// `s` in the regime where neither ramp reaches amax ((4.14)–(4.16)), on `[0, hi]`;
/// `xs = x·√j`.
#[inline]
fn neither_at_amax(xs: f64, vlo: f64, c: f64, m: f64, hi: f64) -> Result<f64, PtpError> {
    // Scaled by √j, g(s) = L(s) + R(s) with L = (2·vlo + s²)·s − x√j and
    // R = (m + s²)·√(c + s²) ≥ 0. Where L ≤ 0, g = 0 is equivalent to L² = R², which
    // expands to the quartic (the s⁶ terms cancel)
    //   Q(s) = c s⁴ − 2X s³ + c² s² − 4·vlo·X s + X² − m² c,  X = x√j,
    // and Q = (L − R)(L + R) has the opposite sign of g, since L − R < 0. L is
    // increasing, so L ≤ 0 on the whole bracket once it holds at its upper end.
    if c == 0.0 {
        // v0 = ve (rest to rest among them): u = s, so g = 2(2·vlo + s²)s − x√j and the
        // root is that of the depressed cubic s³ + 2·vlo·s = x√j/2, in closed form
        // ((4.16) with τ1 = τ5), to a few ulps.
        return Ok(depressed_cubic_root(2.0 * vlo, 0.5 * xs).clamp(0.0, hi));
    }
    // g and its first two derivatives; u = √(c + s²) > 0 since c > 0.
    let g = |s: f64| {
        let s2 = s * s;
        let u = (c + s2).sqrt();
        let inv_u = 1.0 / u;
        let w = m + s2;
        let f = (2.0 * vlo + s2) * s + w * u - xs;
        let df = 2.0 * vlo + 3.0 * s2 + 2.0 * s * u + w * s * inv_u;
        let ddf = 6.0 * s + 2.0 * u + 4.0 * s2 * inv_u + w * c * inv_u * inv_u * inv_u;
        [f, df, ddf, f64::NAN]
    };
    let start = upper_start(xs, vlo, c, m, hi);
    if (2.0 * vlo + start * start) * start <= xs {
        let (k3, k2, k1, k0) = (-2.0 * xs, c * c, -4.0 * vlo * xs, xs * xs - m * m * c);
        return solve(|s| quartic(k0, k1, k2, k3, c, s), 0.0, start, false, start);
    }
    solve(g, 0.0, hi, true, start)
}

/// A start for the root solve in the regime where neither ramp reaches amax (`c > 0`):
/// an upper bound of the root `s`, at most `hi`, usually within a few percent of it.
///
/// First a guess: a ramp changing the velocity by Δ lasts at least 2√(Δ/j) (exactly that
/// without a constant-acceleration phase, Δ/a + a/j ≥ 2√(Δ/j) with one), so it covers at
/// least (v_start + v_end)·√(Δ/j); with Δ = s² for the ramp from vlo and Δ = c + s² ≥ s²
/// for the other, d ≥ (2s³ + (4·vlo − c)·s)/√j, and the root of that cubic (estimated by
/// [`depressed_cubic_guess`]) is near the true root when `s² ≳ c`; a quadratic bound serves
/// where `s² < 4c/9`, decided from `g` at that point. Then one Newton step on `g`: `g` is
/// convex, so its tangent at any point lies below it, and the tangent's zero is at or
/// above the root, from any guess. The result carries a few ulps of margin for the
/// rounding of that step.
#[inline]
fn upper_start(xs: f64, vlo: f64, c: f64, m: f64, hi: f64) -> f64 {
    let rc = c.sqrt();
    // g·√j at s = (2/3)·√c, where √(c + s²) = √13·√c/3: below it the root has s² < 4c/9.
    let split = rc
        * ((2.0 * vlo + (4.0 / 9.0) * c) * (2.0 / 3.0) + (m + (4.0 / 9.0) * c) * (SQRT_13 / 3.0));
    let s = if xs < split {
        // s² ≪ c is possible here (x just above the direct ramp), where the cubic guess,
        // which ignores c, is far off. √(c + s²) ≥ √c gives
        // g ≥ √c·s² + 2·vlo·s + m√c − x√j, whose positive root (cancellation-free) bounds
        // the root from above and is close to it when s² ≪ c.
        let e = xs - m * rc;
        (e / (vlo + (vlo * vlo + rc * e).sqrt())).max(0.0)
    } else if let Some(s) = depressed_cubic_guess(0.5 * (4.0 * vlo - c), 0.5 * xs) {
        s
    } else {
        return hi;
    };
    let s2 = s * s;
    let u = (c + s2).sqrt();
    let w = m + s2;
    // g·u and g′·u (one division for the Newton step).
    let gu = ((2.0 * vlo + s2) * s + w * u - xs) * u;
    let dgu = (2.0 * vlo + 3.0 * s2) * u + 2.0 * s * (c + s2) + w * s;
    let next = (s - gu / dgu) * (1.0 + NEWTON_MARGIN);
    if next > 0.0 { next.min(hi) } else { hi }
}

/// √13, for the split point of [`upper_start`].
const SQRT_13: f64 = 3.605_551_275_463_989;

/// Relative margin on the Newton upper bound of [`upper_start`], for its rounding.
const NEWTON_MARGIN: f64 = 16.0 * f64::EPSILON;

/// The quartic `k0 + k1 s + k2 s² + k3 s³ + k4 s⁴` of both polynomial regimes and its first
/// three derivatives at `s`, by Estrin's scheme (shorter dependency chains than Horner).
#[inline(always)]
fn quartic(k0: f64, k1: f64, k2: f64, k3: f64, k4: f64, s: f64) -> [f64; 4] {
    let s2 = s * s;
    let f = (k0 + k1 * s) + s2 * ((k2 + k3 * s) + k4 * s2);
    let df = (k1 + 2.0 * k2 * s) + s2 * (3.0 * k3 + 4.0 * k4 * s);
    let ddf = (12.0 * k4 * s + 6.0 * k3) * s + 2.0 * k2;
    [f, df, ddf, 24.0 * k4 * s + 6.0 * k3]
}

/// The bracketed Halley solve shared by the root regimes; `rising` as in
/// [`safeguarded_halley`].
fn solve<F>(g: F, lo: f64, hi: f64, rising: bool, start: f64) -> Result<f64, PtpError>
where
    F: FnMut(f64) -> [f64; 4],
{
    let tol = HalleyTolerance {
        step_rtol: HALLEY_STEP_TOL,
        predicted_rtol: HALLEY_PREDICTED_TOL,
        xtol: 4.0 * f64::EPSILON * hi,
        ftol: 0.0,
    };
    // g(lo) < 0 ≤ g(hi) (or the reverse) was established by the caller.
    safeguarded_halley(g, lo, hi, rising, start, tol).map_err(|_: RootError| {
        PtpError::NoConvergence {
            what: "peak velocity",
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `g` of [`neither_at_amax`] scaled by √j, at `s`.
    fn g(s: f64, vlo: f64, c: f64, m: f64) -> f64 {
        (2.0 * vlo + s * s) * s + (m + s * s) * (c + s * s).sqrt()
    }

    #[test]
    fn newton_start_bounds_the_root_from_above() {
        // Roots placed over many decades: x√j built from a chosen s, then the start must
        // not fall below it, and the usual start is close.
        let (mut lowest, mut highest) = (f64::INFINITY, 0.0f64);
        for ev in -8..=4 {
            for ec in -12..=0 {
                for es in -6..=3 {
                    for frac in [0.0, 0.3, 0.7] {
                        let vlo = 10f64.powi(ev);
                        let c = vlo * 10f64.powi(ec) * (1.0 - frac * 0.5);
                        let m = 2.0 * vlo - c;
                        let s = vlo.sqrt() * 10f64.powf(es as f64 + frac);
                        let xs = g(s, vlo, c, m);
                        let start = upper_start(xs, vlo, c, m, f64::INFINITY);
                        // At or above the root of the rounded xs: g there is not below
                        // xs (up to the rounding of g itself).
                        let excess = (g(start, vlo, c, m) - xs) / xs;
                        lowest = lowest.min(excess);
                        highest = highest.max(start / s);
                    }
                }
            }
        }
        assert!(
            lowest >= -4.0 * f64::EPSILON,
            "start below the root: {lowest:e}"
        );
        assert!(highest < 1.06, "start {highest} times the root");
    }
}
