//! A velocity ramp (thesis App. F): the jerk-limited bang-bang acceleration profile that
//! changes the velocity by `Δv ≥ 0` with zero acceleration at both ends, and its distance.
//!
//! * `Δv ≥ A = amax²/jmax` (conditions (4.5), (4.8)): `τ1 = τ3 = a/j`, `τ2 = Δv/a − a/j`
//!   ((4.6), (4.9), (F.4), (F.5));
//! * `Δv < A`: `τ1 = τ3 = √(Δv/j)`, `τ2 = 0` ((4.7), (4.10), (F.8)).
//!
//! The acceleration profile of a ramp is symmetric, so its distance is the mean velocity
//! times its duration: `D(u → w) = ½(u + w)(2τ1 + τ2)`, the terms of (4.11).

/// Time parameters of one ramp: `τ1 = τ3 = t_jerk`, `τ2 = t_acc`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Ramp {
    /// `τ1 = τ3` (or `τ5 = τ7`): the jerk phases.
    pub(super) t_jerk: f64,
    /// `τ2` (or `τ6`): the constant-acceleration phase.
    pub(super) t_acc: f64,
}

impl Ramp {
    /// (4.5)–(4.10): the ramp for a velocity change `dv ≥ 0`.
    #[inline]
    pub(super) fn new(dv: f64, a: f64, j: f64) -> Self {
        if dv * j >= a * a {
            // (4.5)/(4.8) hold: (4.6)/(4.9).
            Self {
                t_jerk: a / j,
                t_acc: (dv / a - a / j).max(0.0),
            }
        } else {
            // (4.7)/(4.10).
            Self {
                t_jerk: (dv.max(0.0) / j).sqrt(),
                t_acc: 0.0,
            }
        }
    }

    /// The ramp's duration `2τ1 + τ2`.
    #[inline]
    pub(super) fn duration(self) -> f64 {
        2.0 * self.t_jerk + self.t_acc
    }
}

/// Distance of the direct ramp between velocities `u` and `w` (either order), the
/// terms of (4.11).
#[inline]
pub fn ramp_distance(u: f64, w: f64, amax: f64, jmax: f64) -> f64 {
    0.5 * (u + w) * Ramp::new((w - u).abs(), amax, jmax).duration()
}

/// Distance and its derivative with respect to `s` of a ramp between the base velocity
/// `vb` and `w`, where `dv = |w − vb|` and `dw/d(s²) = sigma` (±1) and `dv = c + s²`, `c ≥ 0`.
#[inline]
pub(super) fn ramp_distance_ds(
    vb: f64,
    w: f64,
    dv: f64,
    s: f64,
    sigma: f64,
    a: f64,
    j: f64,
) -> (f64, f64) {
    let (t, dt_ds) = if dv * j >= a * a {
        (dv / a + a / j, 2.0 * s / a)
    } else {
        let sq = (dv.max(0.0) / j).sqrt();
        // dT/ds = 2s / (j √(dv/j)); at dv = 0 (then s = 0 and c = 0) the limit 2/√j.
        let d = if sq > 0.0 {
            2.0 * s / (j * sq)
        } else {
            2.0 / j.sqrt()
        };
        (2.0 * sq, d)
    };
    let mean = 0.5 * (vb + w);
    (mean * t, sigma * s * t + mean * dt_ds)
}
