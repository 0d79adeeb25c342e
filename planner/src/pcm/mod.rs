//! Path-constrained motion (thesis Ch. 5): the fastest motion along a given path `P(s)`,
//! `s ∈ [0, 1]`, rest to rest, under joint and task velocity, acceleration and jerk limits.
//!
//! The method, in steps (the pipeline reads off the modules, as TOPP-RA's does):
//!
//! 1. **Grid** ([`crate::ik::JointGrid`] over the task path): knots `s_k`, the joint path
//!    `q(s)` by continuation inverse kinematics on one branch, and its exact derivatives `q_s`,
//!    `q_ss`, `q_sss` with the task path's `P_s`, `P_ss`, `P_sss` (thesis Sec. 5.2).
//! 2. **Constraints** ([`constraint`], one module per kind): every limit at every knot as rows
//!    in `x = ṡ²` and `u = s̈` ([`KnotRows`], thesis (5.9)–(5.46)): velocity rows bound `x`,
//!    acceleration rows are linear in `(x, u)` or second-order cones (magnitude limits), jerk
//!    rows keep their coefficients.
//! 3. **Per-knot solvers** ([`solver`]): a closed-form two-variable LP (Seidel) for linear
//!    rows, Clarabel for cones and as its cross-check.
//! 4. **The acceleration-limited optimum** ([`reachability`]): maximum velocity curve,
//!    backward controllable sets, forward pass — the time-optimal motion with the jerk
//!    unbounded and the limits imposed at the knots, an *estimate* of the continuous
//!    acceleration-limited optimum (which no jerk-limited motion beats), reported with its
//!    change from `N` to `2N` knots. It is not a bound: on few knots it can exceed the
//!    duration of a jerk-limited motion that the checker accepts (see [`reachability`]).
//! 5. **A jerk-limited motion** ([`constant_bounds`](mod@constant_bounds)): the 1-D time-optimal profile of `s`
//!    under constant bounds on `ṡ`, `|s̈|`, `|s⃛|` that hold every knot's rows with the coupling
//!    terms bounded; the planner checks it between the knots and slows it where needed. The
//!    job's `[pcm] method` may instead take [`optimal`](mod@optimal) (sequential convex
//!    programming, the default) or [`thesis`](mod@thesis) (the thesis's GA + Nelder–Mead over a
//!    spline of `ṡ(s)`).
//!
//! The planner ([`crate::plan`](mod@crate::plan)) maps the motion `s(t)` to the joints by continuation inverse
//! kinematics and checks it independently like every other motion.

pub mod constant_bounds;
pub mod constraint;
pub mod optimal;
pub mod reachability;
pub mod rows;
pub mod solver;
pub mod thesis;

pub use constant_bounds::{BoundsError, ConstantBounds, constant_bounds};
pub use constraint::{Constraint, Constraints, Knot};
pub use optimal::{OPTIMAL, Optimal, OptimalError, OptimalSettings, optimal};
pub use reachability::{AccelerationLimited, ReachError, acceleration_limited};
pub use rows::{ConeRow, JerkConeRow, JerkRow, KnotRows, LinearRow, RowSource};
pub use thesis::{THESIS, Thesis, ThesisError, ThesisSettings, ThesisSummary, thesis};

/// Knot intervals along the path when the job gives no `[pcm] knots`.
pub const DEFAULT_KNOTS: usize = 200;

/// The name of the jerk-limited method of [`constant_bounds()`] in reports.
pub const CONSTANT_BOUNDS: &str = "constant-bounds";

/// Wall time of each stage of a path-constrained plan, ms.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct PcmTimings {
    /// The grid: inverse kinematics and derivatives at every knot (step 1).
    pub grid: f64,
    /// The rows of every knot (step 2).
    pub constraints: f64,
    /// The acceleration-limited estimate on `N` and `2N` knots (step 4).
    pub acceleration_limited: f64,
    /// The jerk-limited motion, its joint trajectory, and any slowing after a check (step 5).
    pub motion: f64,
    /// Of `motion`, the optimiser of method `"optimal"`, or the whole search of method
    /// `"thesis"` (switching points, genetic algorithm, Nelder–Mead).
    pub optimiser: f64,
    /// Of `optimiser`, the genetic algorithm of method `"thesis"`.
    pub genetic: f64,
    /// Of `optimiser`, the Nelder–Mead method of method `"thesis"`.
    pub nelder_mead: f64,
    /// Evaluating the trajectory on the verification rows.
    pub sampling: f64,
    /// Checking them.
    pub check: f64,
}

/// What the jerk-limited optimiser of method `"optimal"` did ([`optimal()`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OptimalSummary {
    /// Convex programs solved.
    pub iterations: usize,
    /// The motion time of each program (its objective), s.
    pub objectives: Vec<f64>,
    /// The duration of the optimised motion before any slowing, s.
    pub duration: f64,
}

/// What the path-constrained planner found, beside the motion itself.
#[derive(Debug, Clone, PartialEq)]
pub struct PcmReport {
    /// The jerk-limited method that made the motion ([`OPTIMAL`], [`THESIS`] or
    /// [`CONSTANT_BOUNDS`]).
    pub method: &'static str,
    /// Knot intervals `N`.
    pub knots: usize,
    /// The acceleration-limited optimum of the problem discretised on `N` knot intervals
    /// (curves kept for plots). Its duration is an estimate of the continuous
    /// acceleration-limited optimum (thesis Sec. 5.3 with the jerk unbounded), not a bound
    /// on the jerk-limited motion: see [`reachability`].
    pub acceleration_limited: AccelerationLimited,
    /// The same estimate on `2N` intervals, s: its change from
    /// `acceleration_limited.duration` measures the discretisation error.
    pub refined_duration: f64,
    /// The constant-bounds motion (after any slowing, when it is the motion): computed for
    /// every method, as the preview of the interactive session and the fallback of
    /// [`OPTIMAL`].
    pub bounds: ConstantBounds,
    /// The optimiser's figures when [`OPTIMAL`] made the motion.
    pub optimal: Option<OptimalSummary>,
    /// The search's figures when [`THESIS`] made the motion.
    pub thesis: Option<ThesisSummary>,
    /// The time factor the check between knots slowed the motion by (1: not slowed).
    pub slowed: f64,
    /// Wall time per stage.
    pub timings: PcmTimings,
}
