//! The spline's knots: the switching points of the limit curve (thesis Sec. 5.4, after Shin
//! and McKay and Pfeiffer and Johanni), found by the sign change of the slope difference
//! (thesis (5.57))
//!
//! `κ(s) = dṡ/ds − dg/ds`,
//!
//! with `g(s)` the boundary curve (the maximum velocity curve of the acceleration rows and the
//! velocity bounds, `g = √x_max`) and `dṡ/ds = s̈/ṡ = b(s, g)/g` the slope of the fastest
//! accelerating trajectory through the curve (`b` the largest admissible `s̈` there, thesis
//! (5.35)). Where `κ` changes sign a trajectory along the curve must switch between the
//! largest and the smallest acceleration: the thesis puts the spline's intermediate points
//! there.
//!
//! The steps: `g` and `b` at every knot, `g'` by central differences, the knots where `κ`
//! changes sign (away from the rest ends), merged where closer than a minimum spacing.

use crate::pcm::rows::KnotRows;

/// The smallest and largest `u = s̈` the acceleration rows of `row` admit at `x = ṡ²`
/// (thesis (5.34), (5.35)): linear rows in closed form, cones by their quadratic in `u`; where
/// the admissible set is empty (rounding at the curve) the middle of the nearest bounds, twice.
pub fn acceleration_bounds(row: &KnotRows, x: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for r in &row.linear {
        if r.a == 0.0 {
            continue;
        }
        let (a, b) = ((r.lo - r.b * x) / r.a, (r.hi - r.b * x) / r.a);
        let (a, b) = if r.a > 0.0 { (a, b) } else { (b, a) };
        lo = lo.max(a);
        hi = hi.min(b);
    }
    for c in &row.cones {
        // |a|² u² + 2 (a·b) x u + |b|² x² − L² ≤ 0.
        let aa: f64 = c.a.iter().map(|v| v * v).sum();
        if aa == 0.0 {
            continue;
        }
        let ab: f64 = (0..3).map(|i| c.a[i] * c.b[i]).sum::<f64>() * x;
        let bb: f64 = c.b.iter().map(|v| v * v).sum::<f64>() * x * x - c.limit * c.limit;
        let disc = ab * ab - aa * bb;
        let centre = -ab / aa;
        let half = disc.max(0.0).sqrt() / aa;
        lo = lo.max(centre - half);
        hi = hi.min(centre + half);
    }
    if hi >= lo || !lo.is_finite() || !hi.is_finite() {
        (lo, hi)
    } else {
        let mid = 0.5 * (lo + hi);
        (mid, mid)
    }
}

/// The slope difference `κ` of thesis (5.57) at every knot (0 at the first and last), from
/// the maximum velocity curve `max_x` (`x` per knot), for the trajectory of the largest
/// acceleration (`fastest`, `dṡ/ds = b/g`) or of the smallest (`dṡ/ds = a/g`).
pub fn slope_difference(rows: &[KnotRows], max_x: &[f64], fastest: bool) -> Vec<f64> {
    let n = rows.len();
    let g: Vec<f64> = max_x.iter().map(|x| x.max(0.0).sqrt()).collect();
    (0..n)
        .map(|k| {
            if k == 0 || k == n - 1 || !(g[k] > 0.0 && g[k].is_finite()) {
                return 0.0;
            }
            let slope_g = (g[k + 1] - g[k - 1]) / (rows[k + 1].s - rows[k - 1].s);
            let (a, b) = acceleration_bounds(&rows[k], max_x[k]);
            let u = if fastest { b } else { a };
            let slope = if u.is_finite() {
                u / g[k]
            } else {
                f64::MAX.copysign(u)
            };
            slope - slope_g
        })
        .collect()
}

/// The knots (indices into `rows`) where the slope difference of the largest or of the
/// smallest acceleration changes sign (thesis (5.57)): where a trajectory along the limit
/// curve can no longer follow it and must switch. None within `end_gap` knots of a rest end,
/// and of two closer than `gap` knots the first kept.
pub fn switching_points(
    rows: &[KnotRows],
    max_x: &[f64],
    gap: usize,
    end_gap: usize,
) -> Vec<usize> {
    let n = rows.len();
    let up = slope_difference(rows, max_x, true);
    let down = slope_difference(rows, max_x, false);
    let mut found: Vec<usize> = Vec::new();
    for kappa in [&up, &down] {
        for k in end_gap.max(1)..n.saturating_sub(end_gap.max(1) + 1) {
            let (a, b) = (kappa[k], kappa[k + 1]);
            if (a > 0.0) != (b > 0.0) && a.is_finite() && b.is_finite() {
                found.push(k + 1);
            }
        }
    }
    found.sort_unstable();
    let mut out: Vec<usize> = Vec::new();
    for at in found {
        if out.last().is_none_or(|&last| at >= last + gap) {
            out.push(at);
        }
    }
    out
}

/// Add knots midway in the widest gaps of `points` (sorted indices between 0 and `last`,
/// the rest ends) until there are `least` (the first of equal gaps first).
pub fn fill_widest_gaps(points: &mut Vec<usize>, last: usize, least: usize) {
    while points.len() < least {
        let mut bounds = vec![0];
        bounds.extend(points.iter().copied());
        bounds.push(last);
        let Some((i, width)) = bounds.windows(2).map(|w| w[1] - w[0]).enumerate().fold(
            None,
            |best: Option<(usize, usize)>, (i, w)| match best {
                Some((_, bw)) if bw >= w => best,
                _ => Some((i, w)),
            },
        ) else {
            return;
        };
        if width < 2 {
            return;
        }
        points.insert(i, bounds[i] + width / 2);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pcm::rows::{LinearRow, RowSource};

    /// A knot with `|u + c x| ≤ 1` (a path whose curvature term is `c`) and `x ≤ x_max`.
    fn row(s: f64, c: f64, x_max: f64) -> KnotRows {
        let mut r = KnotRows::new(s);
        r.x_max = x_max;
        r.linear.push(LinearRow {
            a: 1.0,
            b: c,
            lo: -1.0,
            hi: 1.0,
            source: RowSource::Joint(0),
        });
        r
    }

    #[test]
    fn gaps_are_filled_widest_first() {
        let mut points = vec![];
        fill_widest_gaps(&mut points, 200, 4);
        assert_eq!(points, vec![25, 50, 100, 150]);
        let mut points = vec![10, 20];
        fill_widest_gaps(&mut points, 40, 3);
        assert_eq!(points, vec![10, 20, 30]);
        let mut few = vec![];
        fill_widest_gaps(&mut few, 2, 5);
        assert_eq!(few, vec![1]);
    }

    #[test]
    fn the_acceleration_bounds_are_the_rows_bounds() {
        let r = row(0.5, 2.0, 10.0);
        // |u + 2x| ≤ 1 at x = 0.25: u ∈ [−1.5, 0.5].
        assert_eq!(acceleration_bounds(&r, 0.25), (-1.5, 0.5));
        assert_eq!(acceleration_bounds(&r, 0.5), (-2.0, 0.0));
    }

    #[test]
    fn the_bottom_of_a_dip_of_the_limit_curve_is_a_switching_point() {
        // The curvature term peaks at s = 0.5: the curve g = 1/√c dips there, and at the
        // curve the largest acceleration is 0 (`u ∈ [−2, 0]`): κ = −g' is positive going
        // down and negative going up, so the trajectory switches at the bottom.
        let n = 201;
        let rows: Vec<KnotRows> = (0..n)
            .map(|k| {
                let s = k as f64 / (n - 1) as f64;
                let c = 1.0 + 50.0 * (-((s - 0.5) / 0.1).powi(2)).exp();
                row(s, c, 1e9)
            })
            .collect();
        let max_x: Vec<f64> = rows.iter().map(|r| 1.0 / r.linear[0].b).collect();
        let kappa = slope_difference(&rows, &max_x, true);
        assert!(kappa[60] > 0.0 && kappa[140] < 0.0, "{kappa:?}");
        let points = switching_points(&rows, &max_x, 5, 2);
        assert!(
            points.iter().any(|&k| (rows[k].s - 0.5).abs() <= 0.005),
            "{points:?}"
        );
        for w in points.windows(2) {
            assert!(w[1] >= w[0] + 5);
        }
    }
}
