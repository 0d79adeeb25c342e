//! The conic solver: Clarabel's interior-point method for linear rows and second-order cones.
//!
//! The method:
//!
//! 1. Check the numbers and fold the box as [`Seidel`](super::Seidel) does; degenerate linear
//!    rows are decided up front the same way (vacuous, or the program is infeasible).
//! 2. Write the program in Clarabel's form: minimise `qᵀz` with `z = (x, u)`, `q = −objective`
//!    (no quadratic term), subject to `s = b − A z ∈ K`, where `K` is, in this order,
//!    * a zero cone for the equalities: a row with `lo = hi`, and `x` or `u` when its range is
//!      a point (`A` row `n`, `b = d`);
//!    * a nonnegative cone for the half-planes `n·z ≤ d`: each finite side of a linear row and
//!      of the box (`A` row `n`, `b = d`, so `s = d − n·z ≥ 0`);
//!    * one second-order cone of dimension 4 per [`ConeRow`](crate::pcm::rows::ConeRow)
//!      `‖a·u + b·x‖ ≤ limit`: `s = (limit, −(a·u + b·x))`, i.e. `A` rows `(0, 0)` and
//!      `(b_k, a_k)` for `k = 0, 1, 2`, `b = (limit, 0, 0, 0)`; `s₀ ≥ ‖s₁..₃‖` is the row.
//! 3. Solve with tight tolerances ([`ClarabelSettings`]). `Solved` and `AlmostSolved` give the
//!    optimum, `PrimalInfeasible` and `AlmostPrimalInfeasible` give `Ok(None)`, every other
//!    status is an error.
//! 4. Polish (when [`ClarabelSettings::polish`] is on). An interior-point method stops close
//!    to, not on, the optimal face, so the point is moved onto its active constraints:
//!    * linear rows only: the half-planes whose slack at Clarabel's point is below
//!      [`ClarabelSettings::active_tol`] (relative to the row's scale) are taken as active;
//!      every pair of non-parallel active lines gives a vertex by a 2×2 solve, and the best
//!      one that is feasible within [`FEASIBILITY_TOL`](super::FEASIBILITY_TOL) is returned.
//!      With a single active line (the optimum is an edge met in its middle) Clarabel's point
//!      is projected onto it. The polished point replaces Clarabel's only if it is feasible
//!      and its objective is no worse than Clarabel's by more than the active tolerance;
//!    * cones: the point Clarabel returns lies strictly inside the cones (its slack is in the
//!      cone's interior), so it is feasible up to the equation residual; if a cone is violated
//!      all the same, the point is pulled along the segment towards the box centre by
//!      bisection until it is not (a handful of steps), which keeps it feasible at the cost
//!      of a residual-sized loss of objective.
//!
//! Clarabel builds its matrices and factorisation anew for every program, so a solve
//! allocates; that is accepted here (the solver is the fallback for knots with cones).

use ::clarabel::algebra::CscMatrix;
use ::clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

use super::{
    CheckedBox, FEASIBILITY_TOL, Half, KnotLp, KnotOptimum, KnotSolver, SolverError, check_lp,
};
use crate::pcm::rows::ConeRow;

/// Clarabel's tolerances and the polish step.
#[derive(Debug, Clone, PartialEq)]
pub struct ClarabelSettings {
    /// Absolute duality-gap tolerance (Clarabel's `tol_gap_abs`).
    pub tol_gap_abs: f64,
    /// Relative duality-gap tolerance (Clarabel's `tol_gap_rel`).
    pub tol_gap_rel: f64,
    /// Primal and dual feasibility tolerance (Clarabel's `tol_feas`).
    pub tol_feas: f64,
    /// Absolute and relative infeasibility-certificate tolerance (Clarabel's
    /// `tol_infeas_abs` and `tol_infeas_rel`).
    pub tol_infeas: f64,
    /// Iteration limit.
    pub max_iter: u32,
    /// Move the interior-point solution onto its active constraints (see the module docs).
    pub polish: bool,
    /// The slack, relative to a row's scale over the box, below which the polish step takes a
    /// linear row as active.
    pub active_tol: f64,
}

impl Default for ClarabelSettings {
    fn default() -> ClarabelSettings {
        ClarabelSettings {
            tol_gap_abs: 1e-11,
            tol_gap_rel: 1e-11,
            tol_feas: 1e-11,
            tol_infeas: 1e-10,
            max_iter: 200,
            polish: true,
            active_tol: 1e-7,
        }
    }
}

/// The Clarabel-backed solver (linear rows and cones).
#[derive(Debug, Clone, Default)]
pub struct ClarabelSolver {
    /// Its settings.
    pub settings: ClarabelSettings,
    /// Scratch: the program's half-planes (box sides and row sides), for the polish.
    halves: Vec<Half>,
    /// Scratch: equality rows `n·z = d`.
    equalities: Vec<([f64; 2], f64)>,
}

impl ClarabelSolver {
    /// A solver with the given settings.
    pub fn new(settings: ClarabelSettings) -> ClarabelSolver {
        ClarabelSolver {
            settings,
            ..ClarabelSolver::default()
        }
    }

    fn clarabel_settings(&self) -> DefaultSettings<f64> {
        let s = &self.settings;
        DefaultSettings {
            verbose: false,
            max_iter: s.max_iter,
            tol_gap_abs: s.tol_gap_abs,
            tol_gap_rel: s.tol_gap_rel,
            tol_feas: s.tol_feas,
            tol_infeas_abs: s.tol_infeas,
            tol_infeas_rel: s.tol_infeas,
            ..DefaultSettings::default()
        }
    }

    /// Steps 1 and 2: fill the scratch; `false` when a degenerate row is infeasible.
    fn collect(&mut self, lp: &KnotLp<'_>, bx: &CheckedBox) -> bool {
        self.halves.clear();
        self.equalities.clear();
        let push = |n: [f64; 2], d: f64, halves: &mut Vec<Half>| match bx.half(n, d) {
            Ok(Some(h)) => {
                halves.push(h);
                true
            }
            Ok(None) => true,
            Err(()) => false,
        };
        for (k, range) in [bx.x, bx.u].into_iter().enumerate() {
            let mut n = [0.0, 0.0];
            n[k] = 1.0;
            if range.0 == range.1 {
                self.equalities.push((n, range.0));
            }
            self.halves.push(Half {
                n,
                d: range.1,
                tol: bx.tol(n, range.1),
            });
            let m = [-n[0], -n[1]];
            self.halves.push(Half {
                n: m,
                d: -range.0,
                tol: bx.tol(m, -range.0),
            });
        }
        for row in lp.linear_rows() {
            let n = [row.b, row.a];
            let before = self.halves.len();
            if row.hi < f64::INFINITY && !push(n, row.hi, &mut self.halves) {
                return false;
            }
            if row.lo > f64::NEG_INFINITY && !push([-n[0], -n[1]], -row.lo, &mut self.halves) {
                return false;
            }
            if row.lo == row.hi && self.halves.len() == before + 2 {
                self.equalities.push((n, row.hi));
            }
        }
        true
    }

    /// Step 2: the conic program; the equality rows go to the zero cone, the half-planes that
    /// are not one side of an equality to the nonnegative cone.
    fn program(&self, cones: &[ConeRow]) -> (CscMatrix<f64>, Vec<f64>, Vec<SupportedConeT<f64>>) {
        let mut coeffs: Vec<[f64; 2]> = Vec::new();
        let mut b: Vec<f64> = Vec::new();
        let mut kinds = Vec::new();
        for &(n, d) in &self.equalities {
            coeffs.push(n);
            b.push(d);
        }
        if !self.equalities.is_empty() {
            kinds.push(SupportedConeT::ZeroConeT(self.equalities.len()));
        }
        let mut ineq = 0;
        for h in &self.halves {
            let is_equality = self
                .equalities
                .iter()
                .any(|&(n, d)| (h.n == n && h.d == d) || (h.n == [-n[0], -n[1]] && h.d == -d));
            if !is_equality {
                coeffs.push(h.n);
                b.push(h.d);
                ineq += 1;
            }
        }
        if ineq > 0 {
            kinds.push(SupportedConeT::NonnegativeConeT(ineq));
        }
        for cone in cones {
            coeffs.push([0.0, 0.0]);
            b.push(cone.limit);
            for k in 0..3 {
                coeffs.push([cone.b[k], cone.a[k]]);
                b.push(0.0);
            }
            kinds.push(SupportedConeT::SecondOrderConeT(4));
        }
        let m = coeffs.len();
        let mut colptr = Vec::with_capacity(3);
        let mut rowval = Vec::with_capacity(2 * m);
        let mut nzval = Vec::with_capacity(2 * m);
        colptr.push(0);
        for col in 0..2 {
            for (row, c) in coeffs.iter().enumerate() {
                if c[col] != 0.0 {
                    rowval.push(row);
                    nzval.push(c[col]);
                }
            }
            colptr.push(rowval.len());
        }
        (CscMatrix::new(m, 2, colptr, rowval, nzval), b, kinds)
    }

    /// Step 4 for linear rows: the best feasible vertex of the active lines, or the projection
    /// onto the one active line.
    fn polish_linear(&self, z: [f64; 2], c: [f64; 2]) -> Option<[f64; 2]> {
        let halves = &self.halves;
        let active =
            |h: &Half| -h.residual(z) <= self.settings.active_tol * h.tol / FEASIBILITY_TOL;
        let feasible = |p: [f64; 2]| halves.iter().all(|h| h.residual(p) <= h.tol);
        let value = |p: [f64; 2]| c[0] * p[0] + c[1] * p[1];
        let mut best: Option<[f64; 2]> = None;
        let mut first_active: Option<&Half> = None;
        for (j, hj) in halves.iter().enumerate() {
            if !active(hj) {
                continue;
            }
            first_active.get_or_insert(hj);
            for hk in halves[j + 1..].iter().filter(|h| active(h)) {
                let det = hj.n[0] * hk.n[1] - hj.n[1] * hk.n[0];
                let nj = hj.n[0].hypot(hj.n[1]);
                let nk = hk.n[0].hypot(hk.n[1]);
                if det.abs() <= super::seidel::PARALLEL_TOL * nj * nk {
                    continue;
                }
                let p = [
                    (hj.d * hk.n[1] - hk.d * hj.n[1]) / det,
                    (hj.n[0] * hk.d - hk.n[0] * hj.d) / det,
                ];
                if feasible(p) && best.is_none_or(|q| value(p) > value(q)) {
                    best = Some(p);
                }
            }
        }
        if best.is_none()
            && let Some(h) = first_active
        {
            let nn = h.n[0] * h.n[0] + h.n[1] * h.n[1];
            let r = h.residual(z) / nn;
            let p = [z[0] - r * h.n[0], z[1] - r * h.n[1]];
            if feasible(p) {
                best = Some(p);
            }
        }
        let p = best?;
        let scale = 1.0f64.max(value(z).abs());
        (value(p) >= value(z) - self.settings.active_tol * scale).then_some(p)
    }
}

/// `‖a·u + b·x‖ − limit` at `z = (x, u)`.
fn cone_excess(cone: &ConeRow, z: [f64; 2]) -> f64 {
    let v = [0, 1, 2].map(|k| cone.a[k] * z[1] + cone.b[k] * z[0]);
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt() - cone.limit
}

impl KnotSolver for ClarabelSolver {
    fn name(&self) -> &'static str {
        "clarabel"
    }

    fn solve(&mut self, lp: &KnotLp<'_>) -> Result<Option<KnotOptimum>, SolverError> {
        let Some(bx) = check_lp(lp)? else {
            return Ok(None);
        };
        if !self.collect(lp, &bx) {
            return Ok(None);
        }
        for cone in &lp.rows.cones {
            if cone.limit < 0.0 {
                return Ok(None);
            }
        }
        let (a, b, kinds) = self.program(&lp.rows.cones);
        let p = CscMatrix::zeros((2, 2));
        let q = [-lp.objective[0], -lp.objective[1]];
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &kinds, self.clarabel_settings())
            .map_err(|e| SolverError::ClarabelSetup(e.to_string()))?;
        solver.solve();
        let status = solver.solution.status;
        match status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                return Ok(None);
            }
            _ => {
                return Err(SolverError::Clarabel {
                    status: format!("{status:?}"),
                });
            }
        }
        let mut z = [solver.solution.x[0], solver.solution.x[1]];
        if !z.iter().all(|v| v.is_finite()) {
            return Err(SolverError::Clarabel {
                status: format!("{status:?} with a non-finite solution"),
            });
        }
        if self.settings.polish {
            if lp.rows.cones.is_empty() {
                if let Some(p) = self.polish_linear(z, lp.objective) {
                    z = p;
                }
            } else {
                z = pull_inside(z, &bx, &lp.rows.cones);
            }
        }
        Ok(Some(KnotOptimum { x: z[0], u: z[1] }))
    }
}

/// Step 4 for cones: if `z` violates a cone, bisect on the segment from the box centre to `z`
/// for the last point that satisfies every cone (when the centre does).
fn pull_inside(z: [f64; 2], bx: &CheckedBox, cones: &[ConeRow]) -> [f64; 2] {
    let worst = |p: [f64; 2]| {
        cones
            .iter()
            .map(|c| cone_excess(c, p) / c.limit.max(f64::MIN_POSITIVE))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    if worst(z) <= 0.0 {
        return z;
    }
    let centre = [0.5 * (bx.x.0 + bx.x.1), 0.5 * (bx.u.0 + bx.u.1)];
    if worst(centre) > 0.0 {
        return z;
    }
    let at = |t: f64| {
        [
            centre[0] + t * (z[0] - centre[0]),
            centre[1] + t * (z[1] - centre[1]),
        ]
    };
    let (mut inside, mut outside) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (inside + outside);
        if worst(at(mid)) <= 0.0 {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    at(inside)
}
