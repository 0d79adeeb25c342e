//! A velocity ramp (thesis App. F): the jerk-limited bang-bang acceleration profile that
//! changes the velocity by `Δv ≥ 0` with zero acceleration at both ends, and its distance.
//!
//! * `Δv ≥ A = amax²/jmax` (conditions (4.5), (4.8)): `τ1 = τ3 = a/j`, `τ2 = Δv/a − a/j`
//!   ((4.6), (4.9), (F.4), (F.5));
//! * `Δv < A`: `τ1 = τ3 = √(Δv/j)`, `τ2 = 0` ((4.7), (4.10), (F.8)).
//!
//! The acceleration profile of a ramp is symmetric, so its distance is the mean velocity
//! times its duration: `D(u → w) = ½(u + w)(2τ1 + τ2)`, the terms of (4.11).
//!
//! Generic over the scalar type ([`Real`]: `f64`, or [`Wide`] for extreme magnitudes).

use super::step1::ordinary;
use super::wide::Wide;
use crate::numeric::roots::Real;

/// Time parameters of one ramp: `τ1 = τ3 = t_jerk`, `τ2 = t_acc`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Ramp<R = f64> {
    /// `τ1 = τ3` (or `τ5 = τ7`): the jerk phases.
    pub(super) t_jerk: R,
    /// `τ2` (or `τ6`): the constant-acceleration phase.
    pub(super) t_acc: R,
}

impl<R: Real> Ramp<R> {
    /// (4.5)–(4.10): the ramp for a velocity change `dv ≥ 0`.
    #[inline]
    pub(super) fn new(dv: R, a: R, j: R) -> Self {
        if dv * j >= a * a {
            // (4.5)/(4.8) hold: (4.6)/(4.9).
            Self {
                t_jerk: a / j,
                t_acc: (dv / a - a / j).max(R::ZERO),
            }
        } else {
            // (4.7)/(4.10).
            Self {
                t_jerk: (dv.max(R::ZERO) / j).sqrt(),
                t_acc: R::ZERO,
            }
        }
    }

    /// The ramp's duration `2τ1 + τ2`.
    #[inline]
    pub(super) fn duration(self) -> R {
        self.t_jerk * 2.0 + self.t_acc
    }
}

/// Distance of the direct ramp between velocities `u` and `w` (either order), the
/// terms of (4.11).
///
/// Exact to rounding for all finite arguments (`amax, jmax > 0`): when a value lies outside
/// the range where `f64` products are safe, the formula is evaluated in a float with an
/// unbounded exponent and rounded once; a distance beyond `f64::MAX` is `+∞`.
#[inline]
pub fn ramp_distance(u: f64, w: f64, amax: f64, jmax: f64) -> f64 {
    let plain = |v: f64| v == 0.0 || ordinary(v);
    if plain(u) && plain(w) && ordinary(amax) && ordinary(jmax) {
        distance(u, w, amax, jmax)
    } else {
        distance(
            Wide::from_f64(u),
            Wide::from_f64(w),
            Wide::from_f64(amax),
            Wide::from_f64(jmax),
        )
        .to_f64()
    }
}

/// [`ramp_distance`] in the scalar type `R`.
#[inline]
pub(super) fn distance<R: Real>(u: R, w: R, amax: R, jmax: R) -> R {
    (u + w) * 0.5 * Ramp::new((w - u).abs(), amax, jmax).duration()
}

/// Distance and its derivative with respect to `s` of a ramp between the base velocity
/// `vb` and `w`, where `dv = |w − vb|` and `dw/d(s²) = sigma` (±1) and `dv = c + s²`, `c ≥ 0`.
#[inline]
pub(super) fn ramp_distance_ds<R: Real>(
    vb: R,
    w: R,
    dv: R,
    s: R,
    sigma: f64,
    a: R,
    j: R,
) -> (R, R) {
    let (t, dt_ds) = if dv * j >= a * a {
        (dv / a + a / j, s * 2.0 / a)
    } else {
        let sq = (dv.max(R::ZERO) / j).sqrt();
        // dT/ds = 2s / (j √(dv/j)); at dv = 0 (then s = 0 and c = 0) the limit 2/√j.
        let d = if sq > 0.0 {
            s * 2.0 / (j * sq)
        } else {
            R::from_f64(2.0) / j.sqrt()
        };
        (sq * 2.0, d)
    };
    let mean = (vb + w) * 0.5;
    (mean * t, s * sigma * t + mean * dt_ds)
}
