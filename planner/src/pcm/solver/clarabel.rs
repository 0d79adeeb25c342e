//! The conic solver: Clarabel's interior-point method for linear rows and second-order cones.
//!
//! The method:
//!
//! 1. Check the numbers and fold the box as [`Seidel`](super::Seidel) does; degenerate linear
//!    rows are decided up front the same way (vacuous, or the program is infeasible), and a
//!    cone with a negative limit makes it infeasible.
//! 2. Change variables to a frame `z = centre + scale∘w` around the box centre: first the
//!    box's own (`scale` the half-widths, so `w ∈ [−1, 1]²`), and, only if Clarabel fails in
//!    it, the centred one (`scale = 1`). Write the program in Clarabel's form: minimise `qᵀw`
//!    (`q = −objective∘scale`, normalised; no quadratic term) subject to `s = b − A w ∈ K`,
//!    where `K` is, in this order,
//!    * a zero cone for the equalities: a row with `lo = hi`, and `x` or `u` when its range is
//!      a point;
//!    * a nonnegative cone for the half-planes `n·z ≤ d`: each finite side of a linear row and
//!      of the box (`A` row `n∘scale`, `b = d − n·centre`, so `s = d − n·z ≥ 0`), each row
//!      scaled to a largest coefficient of one;
//!    * one second-order cone of dimension 4 per [`ConeRow`]
//!      `‖a·u + b·x‖ ≤ limit`: `s = (limit, a·u + b·x)`, so `s₀ ≥ ‖s₁..₃‖` is the row. With
//!      `M` the 3×2 matrix of rows `(b_k, a_k)`, that is `A` rows `(0, 0)` and `−(M∘scale)`,
//!      `b = (limit, M·centre)`, the block scaled by its largest entry.
//! 3. Solve with tight tolerances ([`ClarabelSettings`]). `Solved` and `AlmostSolved` give a
//!    point, `PrimalInfeasible` and `AlmostPrimalInfeasible` give `Ok(None)`; any other status
//!    moves on to the next frame, and after the last one is the error.
//! 4. Polish (when [`ClarabelSettings::polish`] is on; it is by default). An interior-point
//!    method stops close to the optimal face, not on it, and on thin sets its point can be
//!    outside by a little and better than the optimum by much more. So the rows and cones
//!    whose slack at Clarabel's point is below [`ClarabelSettings::active_tol`] (relative to
//!    their scale) are taken as possibly active, and every point they determine exactly is a
//!    candidate:
//!    * two lines: their intersection, by a 2×2 solve;
//!    * a line and a cone: the two roots of the quadratic along the line;
//!    * a cone alone: the maximiser of the objective over the ellipse `‖M z‖ ≤ limit`,
//!      `z = limit·w/‖M w‖` with `w = (MᵀM)⁻¹·objective` (a cone with `MᵀM` of rank one, e.g.
//!      `b = 0`, is a strip `|r·z| ≤ limit` and gives two lines instead);
//!    * two cones: Newton's method on the two boundary equations from Clarabel's point.
//!
//!    The best candidate that is feasible within [`FEASIBILITY_TOL`]
//!    is returned: no feasible point beats the optimum, and the optimum is a candidate as soon
//!    as Clarabel's point is near it, so this is the optimum, on its active constraints. With
//!    no such candidate, the best feasible projection of Clarabel's point onto one active line
//!    (an optimal edge met in its middle). With none of either, Clarabel's own point is
//!    returned if its status is `Solved` (an optimum inside the set: the zero objective);
//!    an `AlmostSolved` point is not trusted and the next frame is tried.
//!
//! Clarabel builds its matrices and factorisation anew for every program, so a solve
//! allocates; that is accepted here (the solver is the fallback for knots with cones). The
//! scratch of the polish is kept in the solver.

use ::clarabel::algebra::CscMatrix;
use ::clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

use super::geometry::{Ellipse, cone_alone, cones_meet, line_meets_cone, vertex};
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
    /// The slack, relative to a row's or a cone's scale over the box, below which the polish
    /// step takes it as possibly active. Wide on purpose: a candidate must still be feasible
    /// and the best one wins, so an extra row costs only time.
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
            active_tol: 1e-4,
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
    /// Scratch: the cone rows as ellipses, for the polish.
    ellipses: Vec<Ellipse>,
    /// Scratch: the boundary lines of the cones that are strips, for the polish.
    strips: Vec<Half>,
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

    /// Steps 2 and 3 in one frame: Clarabel's point in `w`, or what its status means.
    fn run_clarabel(&self, lp: &KnotLp<'_>, frame: &Frame) -> Result<Run, SolverError> {
        let (a, b, kinds) = self.program(&lp.rows.cones, frame);
        let p = CscMatrix::zeros((2, 2));
        let q = frame.coefficients([-lp.objective[0], -lp.objective[1]]);
        let size = q[0].abs().max(q[1].abs());
        let q = if size > 0.0 {
            [q[0] / size, q[1] / size]
        } else {
            q
        };
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &kinds, self.clarabel_settings())
            .map_err(|e| SolverError::ClarabelSetup(e.to_string()))?;
        solver.solve();
        let status = solver.solution.status;
        Ok(match status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                let w = [solver.solution.x[0], solver.solution.x[1]];
                if w.iter().all(|v| v.is_finite()) {
                    Run::Point(w, status)
                } else {
                    Run::Failed(status)
                }
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                Run::Infeasible
            }
            _ => Run::Failed(status),
        })
    }

    /// Step 2: the conic program in `frame`; the equality rows go to the zero cone, the
    /// half-planes that are not one side of an equality to the nonnegative cone, each row
    /// scaled to unit largest coefficient, and each cone block scaled by its largest entry.
    fn program(
        &self,
        cones: &[ConeRow],
        frame: &Frame,
    ) -> (CscMatrix<f64>, Vec<f64>, Vec<SupportedConeT<f64>>) {
        let mut coeffs: Vec<[f64; 2]> = Vec::new();
        let mut b: Vec<f64> = Vec::new();
        let mut kinds = Vec::new();
        let mut linear = |n: [f64; 2], d: f64| {
            let (n, d) = frame.row(n, d);
            coeffs.push(n);
            b.push(d);
        };
        for &(n, d) in &self.equalities {
            linear(n, d);
        }
        let mut ineq = 0;
        for h in &self.halves {
            let is_equality = self
                .equalities
                .iter()
                .any(|&(n, d)| (h.n == n && h.d == d) || (h.n == [-n[0], -n[1]] && h.d == -d));
            if !is_equality {
                linear(h.n, h.d);
                ineq += 1;
            }
        }
        if !self.equalities.is_empty() {
            kinds.push(SupportedConeT::ZeroConeT(self.equalities.len()));
        }
        if ineq > 0 {
            kinds.push(SupportedConeT::NonnegativeConeT(ineq));
        }
        for cone in cones {
            // s = (limit, M·centre + (M∘scale)·w) = b − A w, scaled by its largest entry.
            let rows = [0, 1, 2].map(|k| {
                let m = [cone.b[k], cone.a[k]];
                (frame.coefficients(m), frame.offset(m))
            });
            let sigma = rows
                .iter()
                .map(|(m, c)| m[0].abs().max(m[1].abs()).max(c.abs()))
                .fold(cone.limit, f64::max);
            let sigma = if sigma > 0.0 { sigma } else { 1.0 };
            coeffs.push([0.0, 0.0]);
            b.push(cone.limit / sigma);
            for (m, c) in rows {
                coeffs.push([-m[0] / sigma, -m[1] / sigma]);
                b.push(c / sigma);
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
}

/// What one Clarabel run gave.
enum Run {
    /// A solution, in the frame's `w`, and its status (`Solved` or `AlmostSolved`).
    Point([f64; 2], SolverStatus),
    /// An infeasibility certificate.
    Infeasible,
    /// Any other status.
    Failed(SolverStatus),
}

/// A frame for the variables: `z = centre + scale∘w`, with the box centre moved to the origin
/// (so that the right-hand sides are as small as the box allows) and, in the box's frame, its
/// half-widths scaled to one (so that both variables are of order one).
#[derive(Debug, Clone, Copy)]
struct Frame {
    centre: [f64; 2],
    scale: [f64; 2],
}

impl Frame {
    /// `z = centre + w`.
    fn centred(bx: &CheckedBox) -> Frame {
        Frame {
            centre: [0.5 * (bx.x.0 + bx.x.1), 0.5 * (bx.u.0 + bx.u.1)],
            scale: [1.0, 1.0],
        }
    }

    /// `z = centre + half∘w`, `w ∈ [−1, 1]²` (a fixed variable keeps the scale 1).
    fn boxed(bx: &CheckedBox) -> Frame {
        let half = |r: (f64, f64)| {
            let h = 0.5 * (r.1 - r.0);
            if h > 0.0 { h } else { 1.0 }
        };
        Frame {
            scale: [half(bx.x), half(bx.u)],
            ..Frame::centred(bx)
        }
    }

    /// A row's coefficients in `w`.
    fn coefficients(&self, n: [f64; 2]) -> [f64; 2] {
        [n[0] * self.scale[0], n[1] * self.scale[1]]
    }

    /// `n·z` at the centre.
    fn offset(&self, n: [f64; 2]) -> f64 {
        n[0] * self.centre[0] + n[1] * self.centre[1]
    }

    /// `n·z ≤ d` (or `=`) in `w`, scaled to unit largest coefficient.
    fn row(&self, n: [f64; 2], d: f64) -> ([f64; 2], f64) {
        let m = self.coefficients(n);
        let d = d - self.offset(n);
        let size = m[0].abs().max(m[1].abs());
        if size > 0.0 {
            ([m[0] / size, m[1] / size], d / size)
        } else {
            (m, d)
        }
    }

    fn point(&self, w: [f64; 2]) -> [f64; 2] {
        [
            self.centre[0] + self.scale[0] * w[0],
            self.centre[1] + self.scale[1] * w[1],
        ]
    }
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
        if self.settings.polish {
            let ellipses = lp.rows.cones.iter().map(|c| Ellipse::new(c, &bx));
            self.ellipses.clear();
            self.ellipses.extend(ellipses);
            self.strips.clear();
            for e in &self.ellipses {
                self.strips.extend(e.strip(&bx).into_iter().flatten());
            }
        }
        let mut last = String::new();
        for frame in [Frame::boxed(&bx), Frame::centred(&bx)] {
            let (w, status) = match self.run_clarabel(lp, &frame)? {
                Run::Point(w, status) => (w, status),
                Run::Infeasible => return Ok(None),
                Run::Failed(status) => {
                    last = format!("{status:?}");
                    continue;
                }
            };
            let z = frame.point(w);
            if !self.settings.polish {
                return Ok(Some(KnotOptimum { x: z[0], u: z[1] }));
            }
            let polish = Polish {
                halves: &self.halves,
                ellipses: &self.ellipses,
                strips: &self.strips,
                c: lp.objective,
                active_tol: self.settings.active_tol,
            };
            match polish.run(z) {
                Some(p) => return Ok(Some(KnotOptimum { x: p[0], u: p[1] })),
                // Nothing active: an optimum inside the set (the zero objective).
                None if status == SolverStatus::Solved => {
                    return Ok(Some(KnotOptimum { x: z[0], u: z[1] }));
                }
                // A reduced-accuracy point with no feasible point on its active constraints
                // nearby is not trusted: try the next frame.
                None => last = format!("{status:?} with no feasible point on its active rows"),
            }
        }
        Err(SolverError::Clarabel { status: last })
    }
}

/// Step 4: move Clarabel's point onto its active constraints.
struct Polish<'a> {
    halves: &'a [Half],
    ellipses: &'a [Ellipse],
    /// The two boundary lines of each rank-one cone (a strip `|r·z| ≤ limit`).
    strips: &'a [Half],
    c: [f64; 2],
    active_tol: f64,
}

impl Polish<'_> {
    fn value(&self, p: [f64; 2]) -> f64 {
        self.c[0] * p[0] + self.c[1] * p[1]
    }

    fn feasible(&self, p: [f64; 2]) -> bool {
        p.iter().all(|v| v.is_finite())
            && self.halves.iter().all(|h| h.residual(p) <= h.tol)
            && self.ellipses.iter().all(|e| e.norm(p) - e.limit <= e.tol)
    }

    fn line_active(&self, h: &Half, z: [f64; 2]) -> bool {
        -h.residual(z) <= self.active_tol * h.tol / FEASIBILITY_TOL
    }

    fn cone_active(&self, e: &Ellipse, z: [f64; 2]) -> bool {
        e.limit - e.norm(z) <= self.active_tol * e.tol / FEASIBILITY_TOL
    }

    /// The best feasible point among those that two active constraints determine (two lines,
    /// a line and a cone, two cones) or one cone alone determines (its boundary meets the
    /// objective's level lines in one point); failing any, the best feasible projection of
    /// Clarabel's point onto one active line.
    fn run(&self, z: [f64; 2]) -> Option<[f64; 2]> {
        let mut best: Option<[f64; 2]> = None;
        let lines = || {
            self.halves
                .iter()
                .chain(self.strips)
                .filter(|h| self.line_active(h, z))
        };
        let cones = || self.ellipses.iter().filter(|e| self.cone_active(e, z));
        for (j, hj) in lines().enumerate() {
            for hk in lines().skip(j + 1) {
                self.consider(&mut best, vertex(hj, hk));
            }
            for e in cones() {
                for p in line_meets_cone(hj, e) {
                    self.consider(&mut best, p);
                }
            }
        }
        for (j, e) in cones().enumerate() {
            self.consider(&mut best, cone_alone(e, self.c));
            for f in cones().skip(j + 1) {
                self.consider(&mut best, cones_meet(e, f, z));
            }
        }
        if best.is_some() {
            return best;
        }
        for h in lines() {
            let nn = h.n[0] * h.n[0] + h.n[1] * h.n[1];
            let r = h.residual(z) / nn;
            self.consider(&mut best, Some([z[0] - r * h.n[0], z[1] - r * h.n[1]]));
        }
        best
    }

    /// Keep `p` in `best` if it is feasible and better.
    fn consider(&self, best: &mut Option<[f64; 2]>, p: Option<[f64; 2]>) {
        if let Some(p) = p
            && self.feasible(p)
            && best.is_none_or(|q| self.value(p) > self.value(q))
        {
            *best = Some(p);
        }
    }
}
