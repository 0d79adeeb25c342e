//! The margin of a candidate at one spline knot: a Clarabel quadratic program that finds how
//! far the candidate's `(x, u, s⃛)` lies outside the knot's feasible set (0 inside), so the
//! search ranks an infeasible candidate by how far off it is (the thesis gives every
//! infeasible candidate the same time, `10⁹⁹`, (5.58)).
//!
//! The program, in the knot's scaled variables `z = (x/X, u/X, s⃛₋/X^{3/2}, s⃛₊/X^{3/2})`
//! (`X` the knot's maximum velocity curve; `s⃛₋`, `s⃛₊` the path jerk of the intervals before
//! and after the knot):
//!
//! `min ½‖z − ẑ‖²` subject to `0 ≤ x ≤ x_max`, the acceleration rows (linear, cones on a
//! magnitude), and the jerk rows `|y_s s⃛ + 3 y_ss v̂ u + y_sss v̂ x| ≤ J` on both sides with
//! `ṡ` fixed at the candidate's `v̂ = √x̂` (so the rows are linear, or cones, in `z`, and equal
//! the true rows at `ẑ`: the margin is 0 exactly where the candidate holds every row).
//!
//! The margin is `‖z* − ẑ‖`. One solver is built per knot (its rows fix the program's shape)
//! and only `q = −ẑ` and the entries of `A` that carry `v̂` are updated between candidates
//! (`DefaultSolver::update_q`, `update_A`, presolve off), not rebuilt.

use ::clarabel::algebra::CscMatrix;
use ::clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

use crate::pcm::rows::KnotRows;

/// One row of `A` (4 columns): its entries are `fixed + v̂ · speed`.
#[derive(Debug, Clone, Copy)]
struct RowTemplate {
    fixed: [f64; 4],
    speed: [f64; 4],
}

impl RowTemplate {
    fn new(fixed: [f64; 4], speed: [f64; 4]) -> RowTemplate {
        RowTemplate { fixed, speed }
    }
}

/// The margin program of one knot (see the module docs).
pub struct KnotMargin {
    solver: DefaultSolver<f64>,
    rows: Vec<RowTemplate>,
    /// `(row, column)` of every stored entry of `A`, in its column-major order.
    entries: Vec<(usize, usize)>,
    /// Scratch: the entries' values.
    values: Vec<f64>,
    /// The knot's scales `X`, `X`, `X^{3/2}`, `X^{3/2}`.
    scale: [f64; 4],
}

impl std::fmt::Debug for KnotMargin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KnotMargin")
            .field("rows", &self.rows.len())
            .field("scale", &self.scale)
            .finish_non_exhaustive()
    }
}

/// Clarabel's settings for the margin programs: presolve off (so data can be updated in
/// place), no zeros dropped.
fn settings() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        presolve_enable: false,
        input_sparse_dropzeros: false,
        max_iter: 100,
        // A margin ranks candidates: 1e-7 is far finer than the search needs.
        tol_gap_abs: 1e-7,
        tol_gap_rel: 1e-7,
        tol_feas: 1e-7,
        ..DefaultSettings::default()
    }
}

/// The rows of the program at `knot` and the cones they fill.
fn templates(
    knot: &KnotRows,
    scale: [f64; 4],
) -> (Vec<RowTemplate>, Vec<f64>, Vec<SupportedConeT<f64>>) {
    let [x_s, u_s, j_s, _] = scale;
    let (mut rows, mut b) = (Vec::new(), Vec::new());
    let mut push = |rows: &mut Vec<RowTemplate>, t: RowTemplate, bound: f64| {
        rows.push(t);
        b.push(bound);
    };
    // Nonnegative cone: b − A z ≥ 0.
    push(
        &mut rows,
        RowTemplate::new([-x_s, 0.0, 0.0, 0.0], [0.0; 4]),
        0.0,
    );
    if knot.x_max.is_finite() {
        push(
            &mut rows,
            RowTemplate::new([x_s, 0.0, 0.0, 0.0], [0.0; 4]),
            knot.x_max,
        );
    }
    for r in &knot.linear {
        let c = [r.b * x_s, r.a * u_s, 0.0, 0.0];
        if r.hi.is_finite() {
            push(&mut rows, RowTemplate::new(c, [0.0; 4]), r.hi);
        }
        if r.lo.is_finite() {
            push(&mut rows, RowTemplate::new(c.map(|v| -v), [0.0; 4]), -r.lo);
        }
    }
    for side in [2, 3] {
        for r in &knot.jerk {
            let mut fixed = [0.0; 4];
            fixed[side] = r.s * j_s;
            let speed = [r.sss * x_s, r.ss3 * u_s, 0.0, 0.0];
            push(&mut rows, RowTemplate::new(fixed, speed), r.limit);
            push(
                &mut rows,
                RowTemplate::new(fixed.map(|v| -v), speed.map(|v| -v)),
                r.limit,
            );
        }
    }
    let nonnegative = rows.len();
    let mut cones = vec![SupportedConeT::NonnegativeConeT(nonnegative)];
    // Second-order cones: (L, w) with ‖w‖ ≤ L, w = −(A z) on the last three rows.
    for c in &knot.cones {
        push(&mut rows, RowTemplate::new([0.0; 4], [0.0; 4]), c.limit);
        for i in 0..3 {
            let t = RowTemplate::new([-c.b[i] * x_s, -c.a[i] * u_s, 0.0, 0.0], [0.0; 4]);
            push(&mut rows, t, 0.0);
        }
        cones.push(SupportedConeT::SecondOrderConeT(4));
    }
    for side in [2, 3] {
        for c in &knot.jerk_cones {
            push(&mut rows, RowTemplate::new([0.0; 4], [0.0; 4]), c.limit);
            for i in 0..3 {
                let mut fixed = [0.0; 4];
                fixed[side] = -c.s[i] * j_s;
                let speed = [-c.sss[i] * x_s, -c.ss3[i] * u_s, 0.0, 0.0];
                push(&mut rows, RowTemplate::new(fixed, speed), 0.0);
            }
            cones.push(SupportedConeT::SecondOrderConeT(4));
        }
    }
    (rows, b, cones)
}

impl KnotMargin {
    /// The margin program of `knot`, whose maximum velocity curve is `max_x` (the scale of
    /// its variables). `None` when Clarabel refuses the program's data.
    pub fn new(knot: &KnotRows, max_x: f64) -> Option<KnotMargin> {
        let x = if max_x.is_finite() && max_x > 0.0 {
            max_x
        } else {
            1.0
        };
        let scale = [x, x, x.powf(1.5), x.powf(1.5)];
        let (rows, b, cones) = templates(knot, scale);
        // Every entry that can be nonzero is stored, so the pattern holds for every v̂.
        let mut entries = Vec::new();
        let mut colptr = vec![0];
        for c in 0..4 {
            for (r, t) in rows.iter().enumerate() {
                if t.fixed[c] != 0.0 || t.speed[c] != 0.0 {
                    entries.push((r, c));
                }
            }
            colptr.push(entries.len());
        }
        let values: Vec<f64> = entries
            .iter()
            .map(|&(r, c)| rows[r].fixed[c] + rows[r].speed[c])
            .collect();
        let rowval: Vec<usize> = entries.iter().map(|&(r, _)| r).collect();
        let a = CscMatrix::new(rows.len(), 4, colptr, rowval, values.clone());
        let p = CscMatrix::new(4, 4, vec![0, 1, 2, 3, 4], vec![0, 1, 2, 3], vec![1.0; 4]);
        let solver = DefaultSolver::new(&p, &[0.0; 4], &a, &b, &cones, settings()).ok()?;
        Some(KnotMargin {
            solver,
            rows,
            entries,
            values,
            scale,
        })
    }

    /// The candidate's margin at this knot: the distance, in the scaled variables, of
    /// `(x, u, s⃛₋, s⃛₊)` from the feasible set (0 inside, to the solver's tolerance). `None`
    /// when Clarabel solves neither exactly nor almost.
    pub fn margin(&mut self, x: f64, u: f64, jerk: [f64; 2]) -> Option<f64> {
        let v = x.max(0.0).sqrt();
        for (value, &(r, c)) in self.values.iter_mut().zip(&self.entries) {
            *value = self.rows[r].fixed[c] + v * self.rows[r].speed[c];
        }
        let target = [
            x / self.scale[0],
            u / self.scale[1],
            jerk[0] / self.scale[2],
            jerk[1] / self.scale[3],
        ];
        let q = target.map(|t| -t);
        self.solver.update_A(&self.values).ok()?;
        self.solver.update_q(&q.to_vec()).ok()?;
        self.solver.solve();
        let solution = &self.solver.solution;
        match solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                let d: f64 = (0..4)
                    .map(|i| (solution.x[i] - target[i]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                Some(if d < 1e-6 { 0.0 } else { d })
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pcm::rows::{JerkRow, LinearRow, RowSource};

    fn knot() -> KnotRows {
        let mut k = KnotRows::new(0.5);
        k.x_max = 4.0;
        k.linear.push(LinearRow {
            a: 1.0,
            b: 0.5,
            lo: -2.0,
            hi: 2.0,
            source: RowSource::Joint(0),
        });
        k.jerk.push(JerkRow {
            s: 1.0,
            ss3: 0.3,
            sss: 0.1,
            limit: 10.0,
            source: RowSource::Joint(0),
        });
        k
    }

    #[test]
    fn inside_the_margin_is_zero_and_outside_it_is_the_distance() -> Result<(), String> {
        let mut m = KnotMargin::new(&knot(), 4.0).ok_or("no solver")?;
        assert_eq!(m.margin(1.0, 0.5, [1.0, -1.0]), Some(0.0));
        // x = 5 above x_max = 4 alone (u = 0, no jerk): distance 1 in x, 1/4 scaled.
        let d = m.margin(5.0, -2.5, [0.0, 0.0]).ok_or("not solved")?;
        assert!((d - 0.25).abs() < 1e-5, "{d}");
        // Updated in place again: the same candidate, the same margin.
        assert_eq!(m.margin(1.0, 0.5, [1.0, -1.0]), Some(0.0));
        // The jerk row at ṡ = 1: s⃛ + 0.3·0.5 + 0.1 ≤ 10, so s⃛₊ = 12 is 2.25 over; its
        // distance in z (j scaled by 8) is at most 2.25/8 and positive.
        let d = m.margin(1.0, 0.5, [0.0, 12.0]).ok_or("not solved")?;
        assert!(d > 0.2 && d <= 2.25 / 8.0 + 1e-6, "{d}");
        Ok(())
    }

    #[test]
    fn the_speed_of_each_candidate_enters_its_jerk_rows() -> Result<(), String> {
        // |s⃛ + y_sss ṡ³| ≤ 10 with y_sss = 1: at x = 4 (ṡ = 2) and s⃛₋ = 5 the row is 13, over
        // by 3; in z (X = 4) its coefficients on x and s⃛₋ are 2·4 and 4^{3/2}: the distance
        // to its plane is 3/√128 (at ṡ = 1, the program's first data, it would be inside).
        let mut k = KnotRows::new(0.5);
        k.x_max = 4.0;
        k.jerk.push(JerkRow {
            s: 1.0,
            ss3: 0.0,
            sss: 1.0,
            limit: 10.0,
            source: RowSource::Joint(0),
        });
        let mut m = KnotMargin::new(&k, 4.0).ok_or("no solver")?;
        let d = m.margin(4.0, 0.0, [5.0, 0.0]).ok_or("not solved")?;
        assert!((d - 3.0 / 128f64.sqrt()).abs() < 1e-5, "{d}");
        Ok(())
    }
}
