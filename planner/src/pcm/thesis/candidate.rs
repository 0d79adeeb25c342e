//! A candidate of the search made a motion on the grid, and checked there by the closed-form
//! rows.
//!
//! The steps:
//!
//! 1. the spline `ṡ(s)` of the candidate at every knot: `x̂ = ṡ²` and `û = s̈ = ṡ dṡ/ds`;
//! 2. the motion of [`KnotLaw`] through them: `s̈` linear in `s` between interior knots, so
//!    `x_{k+1} = x_k + (u_k + u_{k+1}) Δs_k`, integrated from the first knot with
//!    `u = û + w`, `w` one constant that takes out the trapezoid's drift from the spline (so
//!    `x` meets the spline's at the last knot but one); the first and last interval the
//!    jerk-limited start and stop `s = j t³/6` (`u₁ = (2/3) x₁/s₁`, the same at the end, one
//!    linear equation there), which the thesis's spline, with a finite slope at rest, lacks
//!    (`ṡ ≈ k s` never leaves rest);
//! 3. the path jerk on each side of every knot: `s⃛ = κ_k ṡ` inside, `j` in the start and stop;
//! 4. every row at every knot: the sum of the shares by which rows exceed their limit.

use super::spline::DirectionalSpline;
use crate::pcm::rows::KnotRows;
use crate::trajectory::knot_law::START_KAPPA;

/// A candidate's motion on the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct GridMotion {
    /// `x = ṡ²` at every knot (0 at the ends).
    pub x: Vec<f64>,
    /// `u = s̈` at every knot (0 at the ends).
    pub u: Vec<f64>,
    /// The path jerk `s⃛` at every knot on the interval before it (0 at the first knot).
    pub left: Vec<f64>,
    /// The path jerk at every knot on the interval after it (0 at the last knot).
    pub right: Vec<f64>,
}

/// The motion of `spline` on the knots `s` (step 1–3 of the module docs), or how far its
/// speed falls below zero (the sum over the knots of `−x/x_top`, positive) where it does.
pub fn grid_motion(s: &[f64], spline: &DirectionalSpline) -> Result<GridMotion, f64> {
    let n = s.len();
    let m = n - 1;
    let (mut v, mut hat_u) = (vec![0.0; n], vec![0.0; n]);
    for k in 1..m {
        let (value, slope) = spline.eval(s[k]);
        v[k] = value;
        hat_u[k] = value * slope;
    }
    let top = v
        .iter()
        .fold(0.0f64, |a, &b| a.max(b * b))
        .max(f64::MIN_POSITIVE);
    let mut x = vec![0.0; n];
    let mut u = vec![0.0; n];
    // The start: x₁ the spline's, u₁ the jerk-limited start's.
    x[1] = v[1].max(0.0).powi(2);
    u[1] = 2.0 / 3.0 * x[1] / s[1];
    // Inside, u = û + w: the trapezoid's drift from the spline (second order in the knot
    // spacing) taken out by one constant w, so x meets the spline at knot m − 2 exactly.
    let integrate = |x: &mut [f64], u: &mut [f64], w: f64| {
        for k in 1..m - 2 {
            u[k + 1] = hat_u[k + 1] + w;
            x[k + 1] = x[k] + (u[k] + u[k + 1]) * (s[k + 1] - s[k]);
        }
    };
    integrate(&mut x, &mut u, 0.0);
    let reach = s[2] - s[1] + 2.0 * (s[m - 2] - s[2]);
    let w = (v[m - 2] * v[m - 2] - x[m - 2]) / reach;
    integrate(&mut x, &mut u, w);
    // The stop: u_{m−1} = −(2/3) x_{m−1}/(1 − s_{m−1}) and
    // x_{m−1} = x_{m−2} + (u_{m−2} + u_{m−1}) h, one linear equation in x_{m−1}.
    let (h, sigma) = (s[m - 1] - s[m - 2], 1.0 - s[m - 1]);
    x[m - 1] = (x[m - 2] + u[m - 2] * h) / (1.0 + 2.0 / 3.0 * h / sigma);
    u[m - 1] = -2.0 / 3.0 * x[m - 1] / sigma;
    // The speed must stay positive at the knots and between them (x is quadratic in s): the
    // spline's own and the integrated one.
    let v_top = v
        .iter()
        .fold(0.0f64, |a, &b| a.max(b))
        .max(f64::MIN_POSITIVE);
    let mut below: f64 = v.iter().map(|&value| (-value).max(0.0) / v_top).sum();
    for &xk in &x[1..m] {
        below += (-xk).max(0.0) / top;
        if xk <= 0.0 {
            below += 1e-9;
        }
    }
    for k in 1..m - 1 {
        let (h, kappa) = (s[k + 1] - s[k], (u[k + 1] - u[k]) / (s[k + 1] - s[k]));
        if kappa > 0.0 {
            let at = -u[k] / kappa;
            if at > 0.0 && at < h {
                let least = x[k] - u[k] * u[k] / kappa;
                if least <= 0.0 {
                    below += -least / top + 1e-9;
                }
            }
        }
    }
    if below > 0.0 {
        return Err(below);
    }
    let (mut left, mut right) = (vec![0.0; n], vec![0.0; n]);
    let start = START_KAPPA * x[1] * x[1].sqrt() / (s[1] * s[1]);
    let stop_len = 1.0 - s[m - 1];
    let stop = START_KAPPA * x[m - 1] * x[m - 1].sqrt() / (stop_len * stop_len);
    right[0] = start;
    left[1] = start;
    right[m - 1] = stop;
    left[m] = stop;
    for k in 1..m - 1 {
        let kappa = (u[k + 1] - u[k]) / (s[k + 1] - s[k]);
        right[k] = kappa * x[k].sqrt();
        left[k + 1] = kappa * x[k + 1].sqrt();
    }
    Ok(GridMotion { x, u, left, right })
}

/// Each row's value over its limit at knot `k` of `motion`, through `f` (velocity, linear
/// and cone acceleration rows, the jerk rows on both sides).
pub fn for_each_ratio(row: &KnotRows, motion: &GridMotion, k: usize, mut f: impl FnMut(f64)) {
    let (x, u) = (motion.x[k], motion.u[k]);
    if row.x_max.is_finite() {
        f(x / row.x_max);
    }
    for r in &row.linear {
        let value = r.a * u + r.b * x;
        let up = if r.hi > 0.0 { value / r.hi } else { 0.0 };
        let down = if r.lo < 0.0 { value / r.lo } else { 0.0 };
        f(up.max(down));
    }
    let norm = |v: [f64; 3]| v.iter().map(|c| c * c).sum::<f64>().sqrt();
    for c in &row.cones {
        f(norm([0, 1, 2].map(|i| c.a[i] * u + c.b[i] * x)) / c.limit);
    }
    let v = x.max(0.0).sqrt();
    for jerk in [motion.left[k], motion.right[k]] {
        for r in &row.jerk {
            f((r.s * jerk + r.ss3 * v * u + r.sss * v * x).abs() / r.limit);
        }
        for r in &row.jerk_cones {
            let w = [0, 1, 2].map(|i| r.s[i] * jerk + r.ss3[i] * v * u + r.sss[i] * v * x);
            f(norm(w) / r.limit);
        }
    }
}

/// The sum over every knot and row of the share by which the row exceeds its limit at
/// `motion` (0 when every row holds), and the largest ratio.
pub fn excess(rows: &[KnotRows], motion: &GridMotion) -> (f64, f64) {
    let (mut sum, mut peak) = (0.0, 0.0f64);
    for (k, row) in rows.iter().enumerate() {
        for_each_ratio(row, motion, k, |r| {
            peak = peak.max(r);
            if r > 1.0 + super::EXCESS || r.is_nan() {
                sum += if r.is_nan() { 1.0 } else { r - 1.0 };
            }
        });
    }
    (sum, peak)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::{KnotLaw, TimeLaw};

    #[test]
    fn the_grid_motion_is_a_knot_law_close_to_the_spline() -> Result<(), String> {
        let s: Vec<f64> = (0..=100).map(|k| f64::from(k) / 100.0).collect();
        let spline =
            DirectionalSpline::new(&[0.0, 0.3, 0.7, 1.0], &[0.0, 1.0, 1.2, 0.0], 6.0, -6.0)
                .ok_or("spline")?;
        let motion = grid_motion(&s, &spline).map_err(|e| format!("below {e}"))?;
        let law = KnotLaw::new(&s, &motion.x, &motion.u).map_err(|e| e.to_string())?;
        assert!(law.duration().is_finite() && law.duration() > 0.0);
        // Away from the rest ends the speed is the spline's, to the trapezoid's error.
        for (k, &at) in s.iter().enumerate().take(91).skip(10) {
            let v = spline.eval(at).0;
            assert!(
                (motion.x[k].sqrt() - v).abs() < 2e-3,
                "knot {k}: {} {v}",
                motion.x[k].sqrt()
            );
        }
        // The start's jerk at both its knots, positive.
        assert!(motion.right[0] > 0.0 && motion.right[0] == motion.left[1]);
        Ok(())
    }

    #[test]
    fn a_spline_below_zero_is_measured_not_made() -> Result<(), String> {
        let s: Vec<f64> = (0..=50).map(|k| f64::from(k) / 50.0).collect();
        let spline = DirectionalSpline::new(&[0.0, 0.5, 1.0], &[0.0, -1.0, 0.0], 1.0, 1.0)
            .ok_or("spline")?;
        assert!(grid_motion(&s, &spline).is_err_and(|e| e > 0.0));
        Ok(())
    }
}
