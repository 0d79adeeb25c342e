//! Interchangeable per-knot solvers: one small program in `(x, u) = (ṡ², s̈)` at a time.
//!
//! Reachability analysis (TOPP-RA) sweeps the knots and, at each one, asks the same kind of
//! question: over the knot's admissible set — its [`KnotRows`] intersected with a few extra
//! linear rows such as the next knot's reachable interval — how large or how small can `x` be
//! (or `u`)? TOPP-RA answers it through a thin "solver wrapper" layer, so the sweep does not care
//! whether a closed-form LP or a general conic solver does the work. This module follows the
//! same idea:
//!
//! 1. a [`KnotLp`] states one program: the knot's rows, the `extra` rows, a finite box on `x`
//!    and `u`, and a linear objective to maximise;
//! 2. a [`KnotSolver`] answers it: `Ok(Some(optimum))`, `Ok(None)` when the program is
//!    infeasible, or a [`SolverError`] when the input is malformed or the solver fails;
//! 3. the solvers are [`Seidel`] (exact closed-form 2-variable LP, linear rows only; the
//!    default in TOPP-RA too), [`EllipseSolver`] (closed form for linear rows and one
//!    second-order cone: the magnitude of the tool's acceleration), [`ClarabelSolver`] (the
//!    interior-point conic solver `clarabel`, linear rows and any number of second-order
//!    cones) and [`AutoSolver`], which picks Seidel at knots without cones, the ellipse solver
//!    at knots with one, and Clarabel elsewhere.
//!
//! The variable order everywhere is `(x, u)`: `objective[0]` multiplies `x`, `objective[1]`
//! multiplies `u`, and a [`LinearRow`] `lo ≤ a·u + b·x ≤ hi` has normal `(b, a)`.
//!
//! Jerk rows ([`KnotRows::jerk`], [`KnotRows::jerk_cones`]) are not convex in `(x, u)` and are
//! ignored here.

pub mod clarabel;
pub mod ellipse;
mod geometry;
pub mod seidel;

pub use self::clarabel::{ClarabelSettings, ClarabelSolver};
pub use self::ellipse::EllipseSolver;
pub use self::seidel::Seidel;

use crate::pcm::rows::{KnotRows, LinearRow};

/// The relative feasibility tolerance shared by the solvers' checks.
///
/// A half-plane `n·(x, u) ≤ d` counts as satisfied at a point when
/// `n·(x, u) − d ≤ FEASIBILITY_TOL · (|n_x|·X + |n_u|·U + |d|)`, where `X` and `U` are the
/// largest magnitudes of `x` and `u` over the box: the tolerance is relative to the size the
/// row's terms can take; a cone `‖a·u + b·x‖ ≤ limit` likewise, with the scale
/// `limit + Σₖ (|b_k|·X + |a_k|·U)`. A row whose variable part `|n_x|·X + |n_u|·U` is at most
/// `FEASIBILITY_TOL · |d|` is degenerate: it is vacuous when `d ≥ 0` and makes the program
/// infeasible otherwise.
pub const FEASIBILITY_TOL: f64 = 1e-12;

/// One small program at a knot: maximise `objective[0]·x + objective[1]·u` subject to the
/// knot's linear rows and cones, the `extra` linear rows (e.g. `lo ≤ x + 2Δ·u ≤ hi`, the next
/// knot's set), `x_range.0 ≤ x ≤ x_range.1` and `x ≤ rows.x_max`,
/// `u_range.0 ≤ u ≤ u_range.1` (both ranges finite; `lo` may equal `hi`).
#[derive(Debug, Clone, Copy)]
pub struct KnotLp<'a> {
    /// The knot's limits (linear rows, cones and `x_max`; jerk rows are ignored).
    pub rows: &'a KnotRows,
    /// More linear rows in the same variables (their `source` is not read).
    pub extra: &'a [LinearRow],
    /// `x_range.0 ≤ x ≤ x_range.1` (finite).
    pub x_range: (f64, f64),
    /// `u_range.0 ≤ u ≤ u_range.1` (finite).
    pub u_range: (f64, f64),
    /// Maximise `objective[0]·x + objective[1]·u`.
    pub objective: [f64; 2],
}

impl KnotLp<'_> {
    /// The objective at `opt`: `objective[0]·x + objective[1]·u`.
    pub fn value(&self, opt: &KnotOptimum) -> f64 {
        self.objective[0] * opt.x + self.objective[1] * opt.u
    }

    /// Every linear row of the program: the knot's rows, then the extra rows.
    pub fn linear_rows(&self) -> impl Iterator<Item = &LinearRow> + '_ {
        self.rows.linear.iter().chain(self.extra.iter())
    }
}

/// An optimum of a [`KnotLp`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnotOptimum {
    /// `x = ṡ²`.
    pub x: f64,
    /// `u = s̈`.
    pub u: f64,
}

/// A solver of [`KnotLp`]s.
pub trait KnotSolver {
    /// A short name for reports (`"seidel"`, `"clarabel"`, `"auto"`).
    fn name(&self) -> &'static str;

    /// Solve one program: `Ok(Some(optimum))`, or `Ok(None)` when it is infeasible.
    fn solve(&mut self, lp: &KnotLp<'_>) -> Result<Option<KnotOptimum>, SolverError>;
}

/// Why a solver gave no answer (infeasibility is an answer: `Ok(None)`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolverError {
    /// The solver handles linear rows only and the knot has cone rows.
    #[error(
        "the {solver} solver handles linear rows only; the knot at s = {s} has {cones} cone rows"
    )]
    ConesUnsupported {
        /// The solver's name.
        solver: &'static str,
        /// The knot's path parameter.
        s: f64,
        /// How many cone rows it has.
        cones: usize,
    },
    /// An input that must be finite (or a bound that must not be NaN) is not.
    #[error("non-finite input: {what} = {value}")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// Clarabel rejected the problem data or its settings.
    #[error("clarabel rejected the problem: {0}")]
    ClarabelSetup(String),
    /// Clarabel stopped without a solution or an infeasibility certificate.
    #[error("clarabel stopped with status {status}")]
    Clarabel {
        /// Clarabel's status, as it prints it.
        status: String,
    },
}

/// Seidel at knots without cone rows, the ellipse solver at knots with one, Clarabel at the
/// others.
#[derive(Debug, Default)]
pub struct AutoSolver {
    /// The solver for knots without cones.
    pub seidel: Seidel,
    /// The solver for knots with one cone.
    pub ellipse: EllipseSolver,
    /// The solver for knots with more cones.
    pub clarabel: ClarabelSolver,
}

impl AutoSolver {
    /// Both solvers with their defaults.
    pub fn new() -> AutoSolver {
        AutoSolver::default()
    }
}

impl KnotSolver for AutoSolver {
    fn name(&self) -> &'static str {
        "auto"
    }

    fn solve(&mut self, lp: &KnotLp<'_>) -> Result<Option<KnotOptimum>, SolverError> {
        match lp.rows.cones.len() {
            0 => self.seidel.solve(lp),
            1 => self.ellipse.solve(lp),
            _ => self.clarabel.solve(lp),
        }
    }
}

/// A half-plane `n·(x, u) ≤ d` with its feasibility tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Half {
    /// The normal `(n_x, n_u)`.
    pub n: [f64; 2],
    /// The bound.
    pub d: f64,
    /// `FEASIBILITY_TOL` times the row's scale over the box.
    pub tol: f64,
}

impl Half {
    /// `n·z − d`: positive when violated.
    pub fn residual(&self, z: [f64; 2]) -> f64 {
        self.n[0] * z[0] + self.n[1] * z[1] - self.d
    }
}

/// The checked box of a program: `x ∈ [x.0, x.1]`, `u ∈ [u.0, u.1]`, with `x.1` already
/// folded with `x_max`, and the magnitudes `X`, `U` that scale the tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CheckedBox {
    pub x: (f64, f64),
    pub u: (f64, f64),
    pub scale: [f64; 2],
}

impl CheckedBox {
    /// The tolerance of a half-plane over this box.
    pub fn tol(&self, n: [f64; 2], d: f64) -> f64 {
        FEASIBILITY_TOL * (n[0].abs() * self.scale[0] + n[1].abs() * self.scale[1] + d.abs())
    }

    /// The half-plane `n·z ≤ d` with its tolerance, or what a degenerate one means:
    /// `Ok(None)` when it is vacuous, `Err(())` when it is violated everywhere.
    pub fn half(&self, n: [f64; 2], d: f64) -> Result<Option<Half>, ()> {
        let variable = n[0].abs() * self.scale[0] + n[1].abs() * self.scale[1];
        if variable <= FEASIBILITY_TOL * d.abs() {
            return if d >= 0.0 { Ok(None) } else { Err(()) };
        }
        Ok(Some(Half {
            n,
            d,
            tol: self.tol(n, d),
        }))
    }
}

/// Check a program's numbers and fold its box: `Ok(None)` when the box is empty.
///
/// The box is empty when `x_range.0 > min(x_range.1, x_max)` or `u_range.0 > u_range.1` by
/// more than [`FEASIBILITY_TOL`] relative to the bounds; within that, the range collapses to
/// the point at its upper bound.
pub(crate) fn check_lp(lp: &KnotLp<'_>) -> Result<Option<CheckedBox>, SolverError> {
    let finite = |what: &'static str, value: f64| {
        if value.is_finite() {
            Ok(())
        } else {
            Err(SolverError::NonFinite { what, value })
        }
    };
    finite("x_range.0", lp.x_range.0)?;
    finite("x_range.1", lp.x_range.1)?;
    finite("u_range.0", lp.u_range.0)?;
    finite("u_range.1", lp.u_range.1)?;
    finite("objective[0]", lp.objective[0])?;
    finite("objective[1]", lp.objective[1])?;
    if lp.rows.x_max.is_nan() || lp.rows.x_max == f64::NEG_INFINITY {
        return Err(SolverError::NonFinite {
            what: "x_max",
            value: lp.rows.x_max,
        });
    }
    for row in lp.linear_rows() {
        finite("row a", row.a)?;
        finite("row b", row.b)?;
        if row.lo.is_nan() || row.lo == f64::INFINITY {
            return Err(SolverError::NonFinite {
                what: "row lo",
                value: row.lo,
            });
        }
        if row.hi.is_nan() || row.hi == f64::NEG_INFINITY {
            return Err(SolverError::NonFinite {
                what: "row hi",
                value: row.hi,
            });
        }
    }
    for cone in &lp.rows.cones {
        for k in 0..3 {
            finite("cone a", cone.a[k])?;
            finite("cone b", cone.b[k])?;
        }
        finite("cone limit", cone.limit)?;
    }
    let fold = |lo: f64, hi: f64| -> Option<(f64, f64)> {
        if lo <= hi {
            Some((lo, hi))
        } else if lo - hi <= FEASIBILITY_TOL * lo.abs().max(hi.abs()) {
            Some((hi, hi))
        } else {
            None
        }
    };
    let Some(x) = fold(lp.x_range.0, lp.x_range.1.min(lp.rows.x_max)) else {
        return Ok(None);
    };
    let Some(u) = fold(lp.u_range.0, lp.u_range.1) else {
        return Ok(None);
    };
    let scale = [x.0.abs().max(x.1.abs()), u.0.abs().max(u.1.abs())];
    Ok(Some(CheckedBox { x, u, scale }))
}

/// The linear rows of a program as half-planes, box sides excluded, appended to `out`:
/// `Ok(false)` when a degenerate row makes the program infeasible.
pub(crate) fn row_halves(lp: &KnotLp<'_>, bx: &CheckedBox, out: &mut Vec<Half>) -> bool {
    for row in lp.linear_rows() {
        let n = [row.b, row.a];
        if row.hi < f64::INFINITY {
            match bx.half(n, row.hi) {
                Ok(Some(h)) => out.push(h),
                Ok(None) => {}
                Err(()) => return false,
            }
        }
        if row.lo > f64::NEG_INFINITY {
            match bx.half([-n[0], -n[1]], -row.lo) {
                Ok(Some(h)) => out.push(h),
                Ok(None) => {}
                Err(()) => return false,
            }
        }
    }
    true
}
