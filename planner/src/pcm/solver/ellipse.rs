//! The closed-form solver for knots with linear rows and one second-order cone.
//!
//! A cone row `‖a·u + b·x‖ ≤ limit` (the magnitude of the tool's acceleration) is, in
//! `(x, u)`, the ellipse `‖M z‖ ≤ limit` with `M = [b a]` centred on the origin, or a strip
//! `|r·z| ≤ limit` when `MᵀM` has rank one (a straight path: `b = 0`). The feasible set is that
//! ellipse cut by the half-planes of the box and the linear rows, a convex set whose optimum in
//! the direction `c` is one of few points. The method:
//!
//! 1. Check the numbers and fold the box as [`Seidel`](super::Seidel) does; collect the box
//!    sides and the rows as half-planes. A cone with a negative limit leaves nothing; a strip
//!    is two more half-planes, and Seidel's LP over them is the answer.
//! 2. Seidel's LP over the half-planes alone: nothing there means nothing at all; an optimum
//!    inside the ellipse (within [`FEASIBILITY_TOL`]) is the optimum, as the set is a part of
//!    the polygon.
//! 3. The maximiser of `c·z` over the ellipse alone: inside every half-plane, it is the
//!    optimum, as the set is a part of the ellipse.
//! 4. Otherwise the optimum is a corner of the set: the best of the points two of its
//!    boundaries determine — two lines (a 2×2 solve), a line and the ellipse (the two roots
//!    of a quadratic along the line) — that is feasible within [`FEASIBILITY_TOL`]. (An
//!    optimal edge has a corner at each end; an optimum on the ellipse's arc is the point of
//!    step 3.) No feasible corner: the ellipse and the polygon do not meet.
//!
//! Nothing is iterated, and nothing is allocated once the scratch has grown to the largest
//! knot seen. Against Clarabel (interior point plus a polish to the same corners) on every
//! knot of the bundled magnitude jobs the optima agree to 1e-9 (`tests/pcm_solver.rs`), at a
//! small fraction of the time (`benches/pcm.rs`, `docs/benchmarks.md`).
//!
//! [`FEASIBILITY_TOL`]: super::FEASIBILITY_TOL

use super::geometry::{Ellipse, cone_alone, line_meets_cone, vertex};
use super::seidel::{program_halves, solve_halves};
use super::{Half, KnotLp, KnotOptimum, KnotSolver, SolverError};

/// The closed-form solver for linear rows and at most one cone row (see the module docs).
#[derive(Debug, Clone, Default)]
pub struct EllipseSolver {
    halves: Vec<Half>,
}

impl EllipseSolver {
    /// A solver with an empty scratch.
    pub fn new() -> EllipseSolver {
        EllipseSolver::default()
    }
}

impl KnotSolver for EllipseSolver {
    fn name(&self) -> &'static str {
        "ellipse"
    }

    fn solve(&mut self, lp: &KnotLp<'_>) -> Result<Option<KnotOptimum>, SolverError> {
        let cones = &lp.rows.cones;
        if cones.len() > 1 {
            return Err(SolverError::ConesUnsupported {
                solver: "ellipse",
                s: lp.rows.s,
                cones: cones.len(),
            });
        }
        let halves = &mut self.halves;
        let Some(bx) = program_halves(lp, halves)? else {
            return Ok(None);
        };
        let c = lp.objective;
        let done = |z: Option<[f64; 2]>| Ok(z.map(|[x, u]| KnotOptimum { x, u }));
        // Step 1.
        let Some(cone) = cones.first() else {
            return done(solve_halves(halves, &bx, c));
        };
        if cone.limit < 0.0 {
            return Ok(None);
        }
        let e = Ellipse::new(cone, &bx);
        if let Some(strip) = e.strip(&bx) {
            halves.extend(strip);
            return done(solve_halves(halves, &bx, c));
        }
        // Step 2.
        let Some(p) = solve_halves(halves, &bx, c) else {
            return Ok(None);
        };
        let inside = |z: [f64; 2]| e.norm(z) - e.limit <= e.tol;
        if inside(p) {
            return done(Some(p));
        }
        let in_polygon = |z: [f64; 2]| halves.iter().all(|h| h.residual(z) <= h.tol);
        // Step 3.
        if let Some(z) = cone_alone(&e, c)
            && in_polygon(z)
        {
            return done(Some(z));
        }
        // Step 4.
        let value = |z: [f64; 2]| c[0] * z[0] + c[1] * z[1];
        let mut best: Option<[f64; 2]> = None;
        let mut consider = |z: Option<[f64; 2]>| {
            if let Some(z) = z
                && z.iter().all(|v| v.is_finite())
                && best.is_none_or(|b| value(z) > value(b))
                && inside(z)
                && in_polygon(z)
            {
                best = Some(z);
            }
        };
        for (i, hi) in halves.iter().enumerate() {
            for hj in &halves[i + 1..] {
                consider(vertex(hi, hj));
            }
            for z in line_meets_cone(hi, &e) {
                consider(z);
            }
        }
        done(best)
    }
}
