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
use super::roots::{HalleyTolerance, RootError, safeguarded_halley};

/// Stop when a Halley step is at most this fraction of `s`: the step's error is then of
/// the order of the cube of this (the method converges cubically), far below `f64`.
const HALLEY_STEP_TOL: f64 = 1e-6;

/// Stop when the predicted error after a Halley step (its asymptotic error constant times
/// the step cubed, see [`HalleyTolerance`]) is at most this fraction of `s`.
const HALLEY_PREDICTED_TOL: f64 = 1e-14;

/// Solves `d(vp) = x` for `vp ∈ (vlo, vmax)`, given `d(vlo) < x < d(vmax)` (checked by
/// the caller).
///
/// Returns `(vp, vp − v0, vp − ve)`. The two velocity changes are returned separately
/// because near `vp = vlo` they are far more precise than `vp − v0` recomputed from the
/// rounded `vp` (a change of one ulp of `vp` shifts a square-root ramp's distance by
/// `~√ulp`).
pub(super) fn peak_velocity(
    x: f64,
    v0: f64,
    ve: f64,
    vmax: f64,
    a: f64,
    j: f64,
) -> Result<(f64, f64, f64), PtpError> {
    let (vlo, vmin) = (v0.max(ve), v0.min(ve));
    let (c, m) = (vlo - vmin, vlo + vmin);
    let big_a = a * a / j;
    let rj = j.sqrt();
    let s_max = (vmax - vlo).sqrt();
    // The regime holding the root, from the sign of d − x at the breakpoints, which in s
    // are s1 = √(A − c) (the larger ramp reaches amax; its Δ = A, so √(Δ) = a/√j) and
    // s2 = a/√j (the smaller ramp reaches amax too).
    let s1 = (big_a - c).max(0.0).sqrt();
    let s2 = a / rj;
    let (lo, hi, s) = if s1 > 0.0
        && (s1 >= s_max || {
            // d·√j at s1 with neither ramp at amax (u = √(c + s1²) = a/√j there).
            let s1_sq = big_a - c;
            (2.0 * vlo + s1_sq) * s1 + (m + s1_sq) * s2 >= x * rj
        }) {
        let hi = s1.min(s_max);
        (0.0, hi, neither_at_amax(x * rj, vlo, c, m, hi)?)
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
        let g = |s: f64| {
            // Estrin's scheme (shorter dependency chains than Horner).
            let s2 = s * s;
            let f = (k0 + k1 * s) + s2 * ((k2 + k3 * s) + k4 * s2);
            let df = (k1 + 2.0 * k2 * s) + s2 * (3.0 * k3 + 4.0 * k4 * s);
            let ddf = (12.0 * k4 * s + 6.0 * k3) * s + 2.0 * k2;
            [f, df, ddf, 24.0 * k4 * s + 6.0 * k3]
        };
        let start = cubic_bound(x * rj, vlo, c).clamp(lo, hi);
        (lo, hi, solve(g, lo, hi, true, start)?)
    } else {
        // (4.12)–(4.13): both ramps reach amax; the quadratic
        // 2 vp² + 2 A vp + C = 0, C = A (v0 + ve) − v0² − ve² − 2 a x, in the
        // cancellation-free form vp = −C / (A + √(A² − 2C)).
        let cq = big_a * (v0 + ve) - v0 * v0 - ve * ve - 2.0 * a * x;
        let vp = (-cq / (big_a + (big_a * big_a - 2.0 * cq).max(0.0).sqrt()))
            .clamp((vlo + big_a).min(vmax), vmax);
        return Ok((vp, vp - v0, vp - ve));
    };
    let s2 = s * s;
    // The ramp from the larger end velocity changes by exactly s², the other by
    // (vlo − other) + s².
    Ok((
        (vlo + s2).clamp(vlo + lo * lo, vlo + hi * hi),
        (vlo - v0) + s2,
        (vlo - ve) + s2,
    ))
}

/// `s` in the regime where neither ramp reaches amax ((4.14)–(4.16)), on `[0, hi]`;
/// `xs = x·√j`.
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
        // ((4.16) with τ1 = τ5). Within a few ulps: [`cbrt_positive`] is accurate to rounding.
        return Ok(depressed_cubic_root(2.0 * vlo, 0.5 * xs, PRECISE).clamp(0.0, hi));
    }
    let start = cubic_bound(xs, vlo, c).min(hi);
    if (2.0 * vlo + start * start) * start <= xs {
        let (k3, k2, k1, k0) = (-2.0 * xs, c * c, -4.0 * vlo * xs, xs * xs - m * m * c);
        let q = |s: f64| {
            // Estrin's scheme (shorter dependency chains than Horner).
            let s2 = s * s;
            let f = (k0 + k1 * s) + s2 * ((k2 + k3 * s) + c * s2);
            let df = (k1 + 2.0 * k2 * s) + s2 * (3.0 * k3 + 4.0 * c * s);
            let ddf = (12.0 * c * s + 6.0 * k3) * s + 2.0 * k2;
            [f, df, ddf, 24.0 * c * s + 6.0 * k3]
        };
        return solve(q, 0.0, start, false, start);
    }
    let g = |s: f64| {
        let s2 = s * s;
        let u = (c + s2).sqrt();
        // u = 0 only at s = c = 0, where (m + s²)·s/u → m and c/u³ does not occur.
        let (s_u, inv_u) = if u > 0.0 {
            (s / u, 1.0 / u)
        } else {
            (1.0, 0.0)
        };
        let w = m + s2;
        let f = (2.0 * vlo + s2) * s + w * u - xs;
        let df = 2.0 * vlo + 3.0 * s2 + 2.0 * s * u + w * s_u;
        let ddf = 6.0 * s + 2.0 * u + 4.0 * s2 * inv_u + w * c * inv_u * inv_u * inv_u;
        [f, df, ddf, f64::NAN]
    };
    solve(g, 0.0, hi, true, start)
}

/// An upper bound of the root `s`, close to it when `c ≪ s²`; `xs = x·√j`.
///
/// A ramp changing the velocity by Δ lasts at least 2√(Δ/j) (exactly that without a
/// constant-acceleration phase, Δ/a + a/j ≥ 2√(Δ/j) with one), so it covers at least
/// (v_start + v_end)·√(Δ/j). With Δ = s² for the ramp from vlo and Δ = c + s² ≥ s² for
/// the other, d ≥ (2s³ + (4·vlo − c)·s)/√j: the root of that cubic bounds the true root
/// from above (with a margin for its own rounding).
fn cubic_bound(xs: f64, vlo: f64, c: f64) -> f64 {
    depressed_cubic_root(0.5 * (4.0 * vlo - c), 0.5 * xs, ROUGH) * (1.0 + START_MARGIN)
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
    };
    // g(lo) < 0 ≤ g(hi) (or the reverse) was established by the caller.
    safeguarded_halley(g, lo, hi, rising, start, tol).map_err(|_: RootError| {
        PtpError::NoConvergence {
            what: "peak velocity",
        }
    })
}

/// Relative margin added to the cubic bound so that its error (≲ 2e-12 with [`ROUGH`], see
/// [`cbrt_positive`]) can never put it below the root it bounds.
const START_MARGIN: f64 = 1e-10;

/// The real root of `s³ + p·s − q = 0` for `p ≥ 0`, `q > 0` (Cardano; one real root),
/// in the cancellation-free form `s = q / (r² + p/3 + (p/(3r))²)`, `r³ = q/2 + √(q²/4 + p³/27)`
/// (the usual `r − p/(3r)` loses all digits when `p³ ≫ q²`). Relative error: that of the
/// cube root with `steps` Halley steps ([`cbrt_positive`]), plus a few ulps.
fn depressed_cubic_root(p: f64, q: f64, steps: usize) -> f64 {
    let r = cbrt_positive(0.5 * q + (0.25 * q * q + p * p * p / 27.0).sqrt(), steps);
    let k = p / (3.0 * r);
    let s = q / (r * r + p / 3.0 + k * k);
    if s.is_finite() { s } else { 0.0 }
}

/// Halley steps of [`cbrt_positive`] for a result accurate to rounding.
const PRECISE: usize = 3;

/// Halley steps of [`cbrt_positive`] for a start value (relative error ≲ 2e-12).
const ROUGH: usize = 2;

/// Cube root of `w > 0`: an initial guess from the exponent bits (within about 6 %) and
/// `steps` Halley steps, each of which cubes the relative error (times 2/3): about 1e-4,
/// 2e-12, then rounding (a few ulps). Several times cheaper than the correctly rounded `cbrt`
/// of the platform library. Subnormal, huge or non-finite `w` take [`f64::cbrt`].
fn cbrt_positive(w: f64, steps: usize) -> f64 {
    if !(f64::MIN_POSITIVE..=1e300).contains(&w) {
        return w.cbrt();
    }
    let mut r = f64::from_bits(w.to_bits() / 3 + 0x2a9f_7893_782d_a1ce);
    for _ in 0..steps {
        let r3 = r * r * r;
        r *= (r3 + 2.0 * w) / (2.0 * r3 + w);
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_cube_root_is_accurate_over_all_magnitudes() {
        let (mut worst, mut rough) = (0.0f64, 0.0f64);
        for e in -300..300 {
            for m in 0..64 {
                let w = (1.0 + m as f64 / 64.0) * 10f64.powi(e);
                let exact = w.cbrt();
                worst = worst.max(((cbrt_positive(w, PRECISE) - exact) / exact).abs());
                rough = rough.max(((cbrt_positive(w, ROUGH) - exact) / exact).abs());
            }
        }
        assert!(worst < 8.0 * f64::EPSILON, "worst relative error {worst:e}");
        assert!(
            rough < 0.1 * START_MARGIN,
            "rough: worst relative error {rough:e}"
        );
    }

    #[test]
    fn cubic_root_without_cancellation() {
        for (p, q) in [
            (1.0, 1.0),
            (1e12, 1e-6),
            (0.0, 8.0),
            (1e-9, 3.0),
            (4.0, 1e-300),
        ] {
            let s = depressed_cubic_root(p, q, PRECISE);
            let residual = s * s * s + p * s - q;
            assert!(
                residual.abs() <= 1e-10 * q,
                "p {p} q {q}: s {s}, residual {residual:e}"
            );
        }
    }
}
