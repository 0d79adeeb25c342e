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
//! * **both ramps at `amax`** ((4.12)–(4.13)): a quadratic in the velocity increment
//!   `u = vp − vlo` (= `s²`), closed form;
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
//!
//! Generic over the scalar type ([`CubeRoot`]: `f64`, or the wide-exponent float of module
//! `wide` for inputs of extreme magnitude); nothing here depends on the magnitudes, only
//! on their ratios: the stopping tolerances are relative to the root.

use super::error::PtpError;
use super::ramp::Ramp;
use crate::numeric::cubic::{CubeRoot, depressed_cubic_guess, depressed_cubic_root};
use crate::numeric::roots::{HalleyTolerance, RootError, safeguarded_halley};

/// Stop when a Halley step is at most this fraction of `s`: the step's error is then of
/// the order of the cube of this (the method converges cubically), far below `f64`.
const HALLEY_STEP_TOL: f64 = 1e-6;

/// Stop when the predicted error after a Halley step (its asymptotic error constant times
/// the step cubed, see [`HalleyTolerance`]) is at most this fraction of `s`.
const HALLEY_PREDICTED_TOL: f64 = 1e-15;

/// Solves `d(vp) = x` for `vp ∈ (vlo, vmax)`, given `d(vlo) < x < d(vmax)` (checked by
/// the caller).
///
/// Returns `(vp, up ramp, down ramp)`. The ramps' time parameters are computed from `s`
/// itself, not from `vp` (a change of one ulp of `vp` shifts a square-root ramp's distance
/// by `~√ulp`): the ramp from `vlo` lasts `2s/√j`, the other `2√(c + s²)/√j` or, at
/// amax, its (4.9) form. Likewise, where both ramps reach amax, from the velocity
/// increment `u = vp − vlo` (4.13).
#[inline]
pub(super) fn peak_velocity<R: CubeRoot>(
    x: R,
    v0: R,
    ve: R,
    vmax: R,
    a: R,
    j: R,
) -> Result<(R, Ramp<R>, Ramp<R>), PtpError> {
    let (vlo, vmin) = (v0.max(ve), v0.min(ve));
    let (c, m) = (vlo - vmin, vlo + vmin);
    let big_a = a * a / j;
    let rj = j.sqrt();
    let (inv_rj, a_j) = (R::ONE / rj, a / j);
    let s_max = (vmax - vlo).sqrt();
    // The regime holding the root, from the sign of d − x at the breakpoints, which in s
    // are s1 = √(A − c) (the larger ramp reaches amax; its Δ = A, so √(Δ) = a/√j) and
    // s2 = a/√j (the smaller ramp reaches amax too).
    let s1 = (big_a - c).max(R::ZERO).sqrt();
    let s2 = a / rj;
    let (lo, hi, s, larger) = if s1 > 0.0
        && (s1 >= s_max || {
            // d·√j at s1 with neither ramp at amax (u = √(c + s1²) = a/√j there).
            let s1_sq = big_a - c;
            (vlo * 2.0 + s1_sq) * s1 + (m + s1_sq) * s2 >= x * rj
        }) {
        let hi = s1.min(s_max);
        let s = neither_at_amax(x * rj, vlo, c, m, hi)?;
        let larger = Ramp {
            t_jerk: ((c + s * s).sqrt() * inv_rj).min(a_j),
            t_acc: R::ZERO,
        };
        (R::ZERO, hi, s, larger)
    } else if s2 >= s_max || {
        // d at s2 with the larger ramp at amax (the smaller one just reaches it).
        (m + big_a) * 0.5 * ((c + big_a) / a + a / j) + (vlo * 2.0 + big_a) * (a / j) >= x
    } {
        let (lo, hi) = (s1.min(s_max), s2.min(s_max));
        // The quartic k4 s⁴ + k3 s³ + k2 s² + k1 s + k0.
        let (k4, k3, k2, k1) = (
            R::from_f64(0.5) / a,
            R::ONE / rj,
            (vlo * 2.0 + big_a) * 0.5 / a,
            vlo * 2.0 / rj,
        );
        let k0 = m * 0.5 * (c + big_a) / a - x;
        // The guess of [`upper_start`] (a ramp-duration bound): here only a start, since
        // the bracket is the regime's own.
        let start = depressed_cubic_guess((vlo * 4.0 - c) * 0.5, x * 0.5 * rj)
            .map_or(hi, |s| s.clamp(lo, hi));
        let s = solve(|s| quartic(k0, k1, k2, k3, k4, s), lo, hi, true, start)?;
        (lo, hi, s, Ramp::new(c + s * s, a, j))
    } else {
        // (4.12)–(4.13): both ramps reach amax. With vp = vlo + u, (4.13) is the quadratic
        // u² + (2·vlo + A)·u − K = 0, K = a·x − ½(c·m + A·(2·vlo + m)), solved for the
        // velocity increment u itself in the cancellation-free form
        // u = 2K / (b + √(b² + 4K)), b = 2·vlo + A: the ramps change the velocity by u and
        // c + u, which vp − v0 and vp − ve would give only to the rounding of vp (all digits
        // lost when u ≪ vp). K carries the rounding of a·x, which moves the distance by
        // a rounding of x.
        let b = vlo * 2.0 + big_a;
        let k = a * x - (c * m + big_a * (vlo * 2.0 + m)) * 0.5;
        let du_max = vmax - vlo;
        let u = (k * 2.0 / (b + (b * b + k * 4.0).max(R::ZERO).sqrt()))
            .clamp(big_a.min(du_max), du_max);
        let (smaller, larger) = (Ramp::new(u, a, j), Ramp::new(c + u, a, j));
        let vp = (vlo + u).min(vmax);
        return Ok(if v0 >= ve {
            (vp, smaller, larger)
        } else {
            (vp, larger, smaller)
        });
    };
    // The ramp from vlo changes the velocity by exactly s², without reaching amax.
    let smaller = Ramp {
        t_jerk: (s * inv_rj).min(a_j),
        t_acc: R::ZERO,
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
fn neither_at_amax<R: CubeRoot>(xs: R, vlo: R, c: R, m: R, hi: R) -> Result<R, PtpError> {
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
        return Ok(depressed_cubic_root(vlo * 2.0, xs * 0.5).clamp(R::ZERO, hi));
    }
    // g and its first two derivatives; u = √(c + s²) > 0 since c > 0.
    let g = |s: R| {
        let s2 = s * s;
        let u = (c + s2).sqrt();
        let inv_u = R::ONE / u;
        let w = m + s2;
        let f = (vlo * 2.0 + s2) * s + w * u - xs;
        let df = vlo * 2.0 + s2 * 3.0 + s * 2.0 * u + w * s * inv_u;
        let ddf = s * 6.0 + u * 2.0 + s2 * 4.0 * inv_u + w * c * inv_u * inv_u * inv_u;
        [f, df, ddf, R::NAN]
    };
    let start = upper_start(xs, vlo, c, m, hi);
    if start == 0.0 {
        return Ok(start);
    }
    if (vlo * 2.0 + start * start) * start <= xs {
        let (k3, k2, k1, k0) = (-(xs * 2.0), c * c, -(vlo * 4.0) * xs, xs * xs - m * m * c);
        return solve(
            |s| quartic(k0, k1, k2, k3, c, s),
            R::ZERO,
            start,
            false,
            start,
        );
    }
    solve(g, R::ZERO, hi, true, start)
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
/// rounding of that step; it is 0 when the tangent's zero is not positive (the root is 0
/// to rounding).
#[inline]
fn upper_start<R: CubeRoot>(xs: R, vlo: R, c: R, m: R, hi: R) -> R {
    let rc = c.sqrt();
    // g·√j at s = (2/3)·√c, where √(c + s²) = √13·√c/3: below it the root has s² < 4c/9.
    let split = rc
        * ((vlo * 2.0 + c * (4.0 / 9.0)) * (2.0 / 3.0) + (m + c * (4.0 / 9.0)) * (SQRT_13 / 3.0));
    let s = if xs < split {
        // s² ≪ c is possible here (x just above the direct ramp), where the cubic guess,
        // which ignores c, is far off. √(c + s²) ≥ √c gives
        // g ≥ √c·s² + 2·vlo·s + m√c − x√j, whose positive root (cancellation-free) bounds
        // the root from above and is close to it when s² ≪ c.
        let e = xs - m * rc;
        (e / (vlo + (vlo * vlo + rc * e).sqrt())).max(R::ZERO)
    } else if let Some(s) = depressed_cubic_guess((vlo * 4.0 - c) * 0.5, xs * 0.5) {
        s
    } else {
        return hi;
    };
    let s2 = s * s;
    let u = (c + s2).sqrt();
    let w = m + s2;
    // g·u and g′·u (one division for the Newton step).
    let gu = ((vlo * 2.0 + s2) * s + w * u - xs) * u;
    let dgu = (vlo * 2.0 + s2 * 3.0) * u + s * 2.0 * (c + s2) + w * s;
    let next = (s - gu / dgu) * (1.0 + NEWTON_MARGIN);
    // A tangent zero at or below 0 bounds the root there: g(0) ≥ 0 to rounding, x is
    // within rounding of the direct ramp and the root is s = 0.
    if next > 0.0 { next.min(hi) } else { R::ZERO }
}

/// √13, for the split point of [`upper_start`].
const SQRT_13: f64 = 3.605_551_275_463_989;

/// Relative margin on the Newton upper bound of [`upper_start`], for its rounding.
const NEWTON_MARGIN: f64 = 16.0 * f64::EPSILON;

/// The quartic `k0 + k1 s + k2 s² + k3 s³ + k4 s⁴` of both polynomial regimes and its first
/// three derivatives at `s`, by Estrin's scheme (shorter dependency chains than Horner).
#[inline(always)]
fn quartic<R: CubeRoot>(k0: R, k1: R, k2: R, k3: R, k4: R, s: R) -> [R; 4] {
    let s2 = s * s;
    let f = (k0 + k1 * s) + s2 * ((k2 + k3 * s) + k4 * s2);
    let df = (k1 + k2 * 2.0 * s) + s2 * (k3 * 3.0 + k4 * 4.0 * s);
    let ddf = (k4 * 12.0 * s + k3 * 6.0) * s + k2 * 2.0;
    [f, df, ddf, k4 * 24.0 * s + k3 * 6.0]
}

/// The bracketed Halley solve shared by the root regimes; `rising` as in
/// [`safeguarded_halley`]. `start` is within a few tens of percent of the root (an upper
/// bound or the cubic guess), so the absolute step tolerance is taken relative to it, not
/// to `hi`, which may exceed the root by many orders of magnitude (a `vmax` far above the
/// velocities the distance allows).
fn solve<R, F>(g: F, lo: R, hi: R, rising: bool, start: R) -> Result<R, PtpError>
where
    R: CubeRoot,
    F: FnMut(R) -> [R; 4],
{
    let tol = HalleyTolerance {
        step_rtol: HALLEY_STEP_TOL,
        predicted_rtol: HALLEY_PREDICTED_TOL,
        xtol: start * (4.0 * f64::EPSILON),
        ftol: R::ZERO,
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
