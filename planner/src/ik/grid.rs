//! [`JointGrid`]: the joint-space image of a task curve on a uniform grid of its parameter —
//! `q`, `q_u`, `q_uu`, `q_uuu` at every knot (thesis Sec. 5.2), the data limit fitting and the
//! path-constrained planner work on.
//!
//! The method:
//!
//! 1. continuation IK from a start configuration along the knots, each solve seeded with the
//!    Taylor prediction `q + q_u·h + ½q_uu·h²` of the knot before;
//! 2. the derivatives at every knot from the Jacobian and its tensors
//!    ([`path_derivatives`]), never by differencing `q`;
//! 3. a **branch guard** on every interval: the new knot must agree with the integral of `q_u`
//!    over the interval (the corrected trapezoid `q₀ + ½(q_u,0 + q_u,1)h + (q_uu,0 − q_uu,1)h²/12`,
//!    exact to `O(h⁵)`) within 1 % of the joint step plus 1e-9; an interval that does not is
//!    solved again in halves, down to [`BRANCH_DEPTH`] halvings. Where at the finest interval a
//!    joint still disagrees with the integral and either moved more than 0.1 rad (or m) or
//!    lands further from the integral than half of what `q_u` carries it (plus 1e-6) and moved
//!    further than that — a jump, not a derivative growing without end next to a singular
//!    pose — the solve stops
//!    with [`GridError::BranchFlip`] naming the parameter. Continuation therefore never flips
//!    branch silently (a solution a whole turn away, another elbow, a wrist flip).
//!
//! Joints may be *fixed* at their start value ([`IkSolver::fix_joints`]): for a redundant arm
//! with n − m fixed joints every system is square and `q` is a function of the curve
//! parameter alone.

use thiserror::Error;

use super::derivatives::{DerivativeScratch, JointPathPoint, PathIkError, path_derivatives};
use super::{IkSettings, IkSolver, IkTarget};
use crate::limits::{JointLimits, Limits, ratios_along};
use crate::path::{Path, TaskPath, TaskPathPoint};
use crate::ptp::{PtpLimits, PtpProblem, time_optimal};
use crate::{Kinematics, TaskKind};

/// Most halvings of an interval whose end disagrees with the integrated `q_u` before the
/// solve is refused as a branch flip.
pub const BRANCH_DEPTH: usize = 8;

/// An interval passes the branch guard when its end is within this share of the joint step of
/// the integrated `q_u` (plus [`BRANCH_ABSOLUTE`]).
const BRANCH_RELATIVE: f64 = 1e-2;

/// Absolute part of the branch guard, rad or m.
const BRANCH_ABSOLUTE: f64 = 1e-9;

/// At the finest interval a joint that moved further than this (rad or m) while disagreeing
/// with the integrated `q_u` has jumped, however large `q_u` is: the interval is 1/256 of a
/// knot interval, and a joint turning that fast (a curve passing within micrometres of a
/// singular pose, the base axis say) cannot be followed — continuation there lands a whole
/// turn or another elbow away.
const BRANCH_FINEST_STEP: f64 = 0.1;

/// A knot whose Jacobian has a smallest singular value below this share of its largest is a
/// singular pose ([`GridError::Path`] with [`PathIkError::Singular`]): a curve through the
/// base axis of an arm, say, where the joints would have to move without bound. (Inverse
/// kinematics to its tolerance leaves an arm that should sit exactly on a singular pose a
/// little off it, so this catches exact singularities of the curve, not every approach to
/// one; limit fitting refuses the rest, see [`JointGrid::joint_move_time`].)
pub const SINGULAR_CONDITION: f64 = 1e-9;

/// Instants added on each side of a peak by [`JointGrid::peak_ratios`].
pub const PEAK_REFINEMENT: usize = 15;

/// A pose whose Jacobian has a smallest singular value below this share of its largest is
/// *near* a singular pose: [`JointGrid::along`] keeps where the curve passes one
/// ([`JointGrid::near_singular`]), for a note.
pub const NEAR_SINGULAR: f64 = 1e-4;

/// The golden-section search of [`JointGrid::singular_dips`] stops when its bracket is this
/// share of the two knot intervals it starts from (the parameter of a pose the curve passes
/// through is then known to about 1e-12 of the curve's range, where the condition, linear in
/// the distance to it, is far below [`SINGULAR_CONDITION`])...
const DIP_TOLERANCE: f64 = 1e-11;

/// ...or after this many steps.
const DIP_ITERATIONS: usize = 64;

/// A point of a curve where the Jacobian's conditioning is least (locally), between knots
/// or at one ([`JointGrid::singular_dips`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ConditionDip {
    /// The curve parameter.
    pub u: f64,
    /// The Jacobian's smallest singular value there.
    pub sigma_min: f64,
    /// Its ratio to the largest.
    pub condition: f64,
    /// The task target there.
    pub target: Vec<f64>,
}

/// A curve in task space: the task vector and its first three derivatives with respect to the
/// curve's parameter `u`.
pub trait TaskCurve {
    /// Position or pose.
    fn task(&self) -> TaskKind;

    /// `x(u)`, `x_u`, `x_uu`, `x_uuu` into `out` (no allocation).
    fn eval(&self, u: f64, out: &mut TaskPathPoint);
}

impl<P: Path> TaskCurve for TaskPath<P> {
    fn task(&self) -> TaskKind {
        self.kind()
    }

    fn eval(&self, u: f64, out: &mut TaskPathPoint) {
        TaskPath::eval(self, u, out);
    }
}

impl<C: TaskCurve + ?Sized> TaskCurve for &C {
    fn task(&self) -> TaskKind {
        (**self).task()
    }

    fn eval(&self, u: f64, out: &mut TaskPathPoint) {
        (**self).eval(u, out);
    }
}

/// Why a joint grid could not be solved.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum GridError {
    /// IK or a derivative solve failed (a target out of reach, a singular pose).
    #[error("{error} (tool target {})", fmt_target(.target))]
    Path {
        /// Why, at which parameter.
        error: PathIkError,
        /// The task target there (empty where none was evaluated).
        target: Vec<f64>,
    },
    /// The curve passes through a singular pose at `u`, between knots or at one: the
    /// Jacobian's smallest singular value there is below [`SINGULAR_CONDITION`] of its
    /// largest ([`JointGrid::singular_dips`]), where the joint path's derivatives are not
    /// determined by the curve (or have no bound).
    #[error(
        "at u = {u} (tool target {}): the curve passes through a singular pose there (the Jacobian's smallest singular value is {}, {} of its largest, below {SINGULAR_CONDITION:e}: the joint path's derivatives are not determined by the path there; keep the path off it)",
        fmt_target(.target),
        fmt_small(*.sigma_min),
        fmt_small(*.condition)
    )]
    SingularPose {
        /// The curve parameter.
        u: f64,
        /// The smallest singular value of the Jacobian there.
        sigma_min: f64,
        /// Its ratio to the largest.
        condition: f64,
        /// The task target there.
        target: Vec<f64>,
    },
    /// Continuation would leave its branch at `u`.
    #[error(
        "at u = {u} (tool target {}): the inverse kinematics would flip to another branch (joint {} jumps by {jump:.3e} more than q_u carries it over {step:.2e})",
        fmt_target(.target),
        .joint + 1
    )]
    BranchFlip {
        /// The task target there.
        target: Vec<f64>,
        /// The curve parameter.
        u: f64,
        /// The joint that jumps (0-based; 1-based in the message).
        joint: usize,
        /// Its mismatch with the integrated `q_u`.
        jump: f64,
        /// Length of the finest interval tried.
        step: f64,
    },
}

/// A small positive number for messages: `1.234e-7`, or `0`.
pub(crate) fn fmt_small(v: f64) -> String {
    if v == 0.0 {
        "0".to_string()
    } else {
        format!("{v:.3e}")
    }
}

/// `[x, y, z, …]` with four decimals, for messages.
fn fmt_target(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.4}")).collect();
    format!("[{}]", parts.join(", "))
}

impl GridError {
    /// The curve parameter the error is at.
    pub fn parameter(&self) -> f64 {
        match self {
            GridError::Path {
                error:
                    PathIkError::Ik { s, .. }
                    | PathIkError::Singular { s, .. }
                    | PathIkError::TaskRates { s },
                ..
            } => *s,
            GridError::BranchFlip { u, .. } | GridError::SingularPose { u, .. } => *u,
            GridError::Path { .. } => 0.0,
        }
    }

    /// A path error without a target.
    fn bare(error: PathIkError) -> GridError {
        GridError::Path {
            error,
            target: Vec::new(),
        }
    }
}

/// `q`, `q_u`, `q_uu`, `q_uuu` and the task derivatives on a uniform grid of a curve's
/// parameter (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct JointGrid {
    u0: f64,
    du: f64,
    joints: Vec<JointPathPoint>,
    task: Vec<TaskPathPoint>,
    /// Per knot, the squared-condition measure of its Jacobian (a lower bound of
    /// `(σ_min/σ_max)²`, or that itself; see [`GridSolver::regularity_bound`]).
    regularity: Vec<f64>,
    /// Where the curve passes near a singular pose ([`NEAR_SINGULAR`]), by
    /// [`JointGrid::along`].
    near_singular: Vec<ConditionDip>,
}

/// The solver state of one grid solve: IK and derivative scratch, the task point.
pub(crate) struct GridSolver<'k, K: Kinematics + ?Sized> {
    kin: &'k K,
    ik: IkSolver<'k, K>,
    derivatives: DerivativeScratch,
    point: TaskPathPoint,
    accept: f64,
    /// The squared-condition measure of the last knot solve ([`GridSolver::solve_knot`]):
    /// the bound of [`GridSolver::regularity_bound`] where it is computed, else
    /// `(σ_min/σ_max)²`.
    regularity: f64,
}

impl<'k, K: Kinematics + ?Sized> GridSolver<'k, K> {
    /// A solver polishing with `settings` and accepting what meets `accept` (task error),
    /// `fixed` joints held. The settings must have been accepted by [`IkSolver::new`].
    pub(crate) fn new(kin: &'k K, settings: IkSettings, accept: f64, fixed: &[bool]) -> Self {
        let mut ik = IkSolver::with_checked_settings(kin, settings);
        ik.fix_joints(fixed);
        let mut derivatives = DerivativeScratch::new(kin);
        derivatives.fix_joints(fixed);
        GridSolver {
            kin,
            ik,
            derivatives,
            point: TaskPathPoint::new(kin.task()),
            accept,
            regularity: f64::NAN,
        }
    }

    /// IK of `curve` at `u` from `seed` and the derivatives there, into `out`; the task point
    /// stays in `self.point`.
    pub(crate) fn solve<C: TaskCurve + ?Sized>(
        &mut self,
        curve: &C,
        u: f64,
        seed: &[f64],
        out: &mut JointPathPoint,
    ) -> Result<(), PathIkError> {
        curve.eval(u, &mut self.point);
        let target = IkTarget::from_task_value(self.kin.task(), self.point.value())
            .map_err(|reason| PathIkError::Dimension(reason.to_string()))?;
        let p = &self.point;
        if p.d1()
            .iter()
            .chain(p.d2())
            .chain(p.d3())
            .any(|v| !v.is_finite())
        {
            return Err(PathIkError::TaskRates { s: u });
        }
        let n = self.kin.dof();
        match self.ik.solve_into(&target, seed, &mut out.q) {
            Ok(_) => {}
            // Rounding stopped the polish short of its tolerance, within the acceptance.
            Err(e) if e.task_error <= self.accept && e.closest.len() == n => {
                out.q.copy_from_slice(&e.closest);
            }
            Err(error) => return Err(PathIkError::Ik { s: u, error }),
        }
        out.s = u;
        path_derivatives(self.kin, &self.point, &mut self.derivatives, out)
    }

    /// Whether the Jacobian of the last solve is certainly better conditioned than
    /// [`SINGULAR_CONDITION`], by a bound that needs no SVD: with `G = J Jᵀ` (m × m) and its
    /// eigenvalues `λ₁ ≤ … ≤ λₘ`, `det G ≤ λ₁ λₘ^(m−1)` and `λₘ ≤ tr G`, so
    /// `(σ_min/σ_max)² = λ₁/λₘ ≥ det G / (tr G)^m`. `false` means "compute it"
    /// ([`GridSolver::condition`]); the SVD per knot was 4 % of planning a 200-waypoint circle
    /// (`benches/plan.rs`), this bound decides nearly every knot alone.
    fn surely_regular(bound: Option<f64>) -> bool {
        bound.is_some_and(|b| b.is_finite() && b >= 100.0 * SINGULAR_CONDITION * SINGULAR_CONDITION)
    }

    /// The bound `det G / (tr G)^m ≤ (σ_min/σ_max)²` of [`GridSolver::surely_regular`] for the
    /// Jacobian of the last solve (`None` where it is not computed: more than six task
    /// coordinates, or fewer free joints than task coordinates, where it is 0).
    fn regularity_bound(&self) -> Option<f64> {
        let n = self.kin.dof();
        let jac = self.derivatives.last_jacobian();
        let m = jac.len() / n.max(1);
        if m == 0 || m > 6 || jac.len() != m * n {
            return None;
        }
        let free = self.ik.fixed_joints().iter().filter(|f| !**f).count();
        if free < m {
            return None;
        }
        let mut g = [[0.0f64; 6]; 6];
        let mut trace = 0.0;
        for r in 0..m {
            for c in 0..m {
                g[r][c] = (0..n).map(|k| jac[r * n + k] * jac[c * n + k]).sum();
            }
            trace += g[r][r];
        }
        // The determinant by elimination with partial pivoting.
        let mut det = 1.0;
        for col in 0..m {
            let pivot = (col..m).fold(col, |p, r| {
                if g[r][col].abs() > g[p][col].abs() {
                    r
                } else {
                    p
                }
            });
            if g[pivot][col] == 0.0 {
                return Some(0.0);
            }
            if pivot != col {
                g.swap(pivot, col);
                det = -det;
            }
            det *= g[col][col];
            let (top, rest) = g.split_at_mut(col + 1);
            let pivot_row = &top[col];
            for row in rest.iter_mut().take(m - col - 1) {
                let f = row[col] / pivot_row[col];
                for (x, y) in row[col..m].iter_mut().zip(&pivot_row[col..m]) {
                    *x -= f * y;
                }
            }
        }
        // A margin of 100 on the squared bound covers the rounding of G and its elimination.
        Some(det / trace.powi(i32::try_from(m).unwrap_or(i32::MAX)))
    }

    /// The smallest over the largest singular value of the Jacobian of the last solve.
    fn condition(&self) -> f64 {
        self.singular_values().1
    }

    /// The smallest singular value of the Jacobian of the last solve and its ratio to the
    /// largest ([`GridSolver::condition`]).
    fn singular_values(&self) -> (f64, f64) {
        let n = self.kin.dof();
        let jac = self.derivatives.last_jacobian();
        let m = jac.len() / n;
        let mut sv = nalgebra::DMatrix::from_row_slice(m, n, jac).singular_values();
        sv.as_mut_slice().sort_by(f64::total_cmp);
        let (lo, hi) = (sv[0], sv[sv.len() - 1]);
        // Columns of fixed joints are zero: the rank to keep is min(m, free joints).
        let free = self.ik.fixed_joints().iter().filter(|f| !**f).count();
        let lo = if free < m.min(n) {
            sv[m.min(n) - free]
        } else {
            lo
        };
        (lo, if hi > 0.0 { lo / hi } else { 0.0 })
    }

    /// The Jacobian's smallest singular value and condition at `u` of `curve`, solved from the
    /// Taylor prediction of the knot `from`; `None` where inverse kinematics fails there.
    fn conditioning_at<C: TaskCurve + ?Sized>(
        &mut self,
        curve: &C,
        u: f64,
        from: &JointPathPoint,
    ) -> Option<ConditionDip> {
        let h = u - from.s;
        let seed: Vec<f64> = (0..from.q.len())
            .map(|j| {
                from.q[j] + h * (from.qs[j] + 0.5 * h * (from.qss[j] + h * from.qsss[j] / 3.0))
            })
            .collect();
        let mut out = JointPathPoint::new(from.q.len());
        out.s = u;
        match self.solve(curve, u, &seed, &mut out) {
            // A derivative that cannot be followed comes after the Jacobian's evaluation.
            Ok(()) | Err(PathIkError::Singular { .. }) => {}
            Err(_) => return None,
        }
        let (sigma_min, condition) = self.singular_values();
        Some(ConditionDip {
            u,
            sigma_min,
            condition: if condition.is_nan() { 0.0 } else { condition },
            target: self.point.value().to_vec(),
        })
    }

    /// The least conditioned pose of `curve` on `[lo, hi]` (see [`JointGrid::singular_dips`]):
    /// golden-section search of the Jacobian's condition, each point solved from the knot of
    /// `knots` nearest to it; `start` is a point already known (the knot the search is
    /// around), kept when nothing beats it.
    fn least_conditioned<C: TaskCurve + ?Sized>(
        &mut self,
        curve: &C,
        knots: &[JointPathPoint],
        (lo, hi): (f64, f64),
        start: Option<ConditionDip>,
    ) -> Option<ConditionDip> {
        let nearest = |u: f64| {
            let k = knots.partition_point(|p| p.s < u);
            match (k.checked_sub(1).map(|i| &knots[i]), knots.get(k)) {
                (Some(a), Some(b)) => {
                    if u - a.s <= b.s - u {
                        a
                    } else {
                        b
                    }
                }
                (Some(a), None) => a,
                (None, Some(b)) => b,
                (None, None) => unreachable!("a grid has at least one knot"),
            }
        };
        let mut best = start;
        let mut eval = |this: &mut Self, u: f64| -> f64 {
            let Some(d) = this.conditioning_at(curve, u, nearest(u)) else {
                return f64::INFINITY;
            };
            let c = d.condition;
            if best.as_ref().is_none_or(|b| c < b.condition) {
                best = Some(d);
            }
            c
        };
        let ratio = 0.5 * (5.0f64.sqrt() - 1.0);
        let (mut a, mut b) = (lo, hi);
        let tol = DIP_TOLERANCE * (hi - lo).abs().max(f64::MIN_POSITIVE);
        let mut c = b - ratio * (b - a);
        let mut d = a + ratio * (b - a);
        let mut fc = eval(self, c);
        let mut fd = eval(self, d);
        for _ in 0..DIP_ITERATIONS {
            if b - a <= tol {
                break;
            }
            if fc < fd {
                b = d;
                d = c;
                fd = fc;
                c = b - ratio * (b - a);
                fc = eval(self, c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + ratio * (b - a);
                fd = eval(self, d);
            }
        }
        best
    }

    /// [`GridSolver::solve`] at a knot of a grid: also refuses a singular pose (see
    /// [`SINGULAR_CONDITION`]).
    fn solve_knot<C: TaskCurve + ?Sized>(
        &mut self,
        curve: &C,
        u: f64,
        seed: &[f64],
        out: &mut JointPathPoint,
    ) -> Result<(), PathIkError> {
        self.regularity = f64::NAN;
        self.solve(curve, u, seed, out)?;
        let bound = self.regularity_bound();
        if Self::surely_regular(bound) {
            self.regularity = bound.unwrap_or(f64::NAN);
            return Ok(());
        }
        let condition = self.condition();
        self.regularity = bound.unwrap_or(condition * condition);
        if condition.is_nan() || condition < SINGULAR_CONDITION {
            return Err(PathIkError::Singular {
                s: u,
                order: 1,
                residual: condition,
            });
        }
        Ok(())
    }

    /// The task point of the last solve.
    pub(crate) fn point(&self) -> &TaskPathPoint {
        &self.point
    }

    /// The point at `u` continued from `from`: solved from its Taylor prediction and checked
    /// by the branch guard; an interval that fails either is solved again in halves (`depth`
    /// more times at most).
    fn advance<C: TaskCurve + ?Sized>(
        &mut self,
        curve: &C,
        from: &JointPathPoint,
        u: f64,
        depth: usize,
    ) -> Result<JointPathPoint, GridError> {
        let h = u - from.s;
        let n = from.q.len();
        let seed: Vec<f64> = (0..n)
            .map(|j| from.q[j] + h * (from.qs[j] + 0.5 * h * from.qss[j]))
            .collect();
        let mut next = JointPathPoint::new(n);
        let failure = match self.solve_knot(curve, u, &seed, &mut next) {
            Ok(()) => match guard(from, &next, h) {
                Some(g) if depth == 0 && !g.jumps() => {
                    // At the finest interval the end still disagrees with the integrated
                    // `q_u` by a share of the step, not by a jump: derivatives that grow fast
                    // (next to a singular pose), not another branch.
                    return Ok(next);
                }
                Some(g) => GridError::BranchFlip {
                    target: self.point.value().to_vec(),
                    u,
                    joint: g.joint,
                    jump: g.mismatch,
                    step: h,
                },
                None => return Ok(next),
            },
            Err(error) => GridError::Path {
                error,
                target: self.point.value().to_vec(),
            },
        };
        if depth == 0 || h == 0.0 {
            return Err(self.root_cause(curve, from, h, failure));
        }
        let mid = self.advance(curve, from, from.s + 0.5 * h, depth - 1)?;
        self.advance(curve, &mid, u, depth - 1)
    }

    /// A branch flip where the curve is about to leave the workspace (the branches of an arm
    /// meet at its boundary) is reported as what it is: the first target a little further on
    /// that no configuration reaches. Probes [`LOOK_AHEAD`] intervals of length `h` past
    /// `from` (seeded from `from`); any other failure is returned as it is.
    fn root_cause<C: TaskCurve + ?Sized>(
        &mut self,
        curve: &C,
        from: &JointPathPoint,
        h: f64,
        failure: GridError,
    ) -> GridError {
        if !matches!(failure, GridError::BranchFlip { .. }) {
            return failure;
        }
        let mut probe = JointPathPoint::new(from.q.len());
        for k in 1..=LOOK_AHEAD {
            let u = from.s + k as f64 * h;
            if let Err(error @ PathIkError::Ik { .. }) = self.solve(curve, u, &from.q, &mut probe) {
                return GridError::Path {
                    error,
                    target: self.point.value().to_vec(),
                };
            }
        }
        failure
    }
}

/// [`JointGrid::singular_dips`] searches a dip whose predicted least condition comes within
/// this factor of the threshold (the prediction is a model).
const DIP_MARGIN: f64 = 10.0;

/// The least value over the two knot intervals around knot `k` of the parabola through the
/// measure `r` at `k` and its neighbours (at an end, through the three end knots, over the end
/// interval), at most `r[k]` ([`JointGrid::singular_dips`]).
fn predicted_least(r: &[f64], k: usize) -> f64 {
    let last = r.len() - 1;
    if last < 2 {
        return r.iter().copied().fold(r[k], f64::min);
    }
    // The middle knot of the three and the range of t (in knot intervals from it).
    let (mid, range) = if k == 0 {
        (1, (-1.0, 0.0))
    } else if k == last {
        (last - 1, (0.0, 1.0))
    } else {
        (k, (-1.0, 1.0))
    };
    let (r0, r1, r2) = (r[mid - 1], r[mid], r[mid + 1]);
    let a = 0.5 * (r2 + r0) - r1;
    let b = 0.5 * (r2 - r0);
    let at = |t: f64| r1 + t * (b + a * t);
    let mut least = at(range.0).min(at(range.1));
    if a > 0.0 {
        least = least.min(at((-b / (2.0 * a)).clamp(range.0, range.1)));
    }
    if least.is_nan() {
        r[k]
    } else {
        least.min(r[k])
    }
}

/// Intervals probed past a branch flip for a target out of reach ([`GridSolver::root_cause`]).
const LOOK_AHEAD: usize = 64;

/// A joint that fails the branch guard on an interval.
struct Guard {
    joint: usize,
    /// `|q₁ − ∫q_u|`.
    mismatch: f64,
    /// `|∫q_u − q₀|`: how far the velocity carries the joint over the interval.
    carried: f64,
    /// `|q₁ − q₀|`: how far the joint moved.
    moved: f64,
}

impl Guard {
    /// Whether the mismatch is a jump — the joint lands further from the integral than half of
    /// what the velocity carries it (plus 1e-6), and moved further than that: the verdict at
    /// the finest interval. (Next to a singular pose it is the other way round: `q_u` grows
    /// without end, the joint itself hardly moves.)
    fn jumps(&self) -> bool {
        let beyond = |x: f64, bound: f64| x.is_nan() || x > bound;
        beyond(self.moved, BRANCH_FINEST_STEP)
            || (beyond(self.mismatch, 0.5 * self.carried + 1e-6)
                && beyond(self.moved, self.carried))
    }
}

/// The joint that breaks the branch guard on the interval from `a` to `b` of length `h` (the
/// worst by mismatch over allowance); `None` when the interval passes.
fn guard(a: &JointPathPoint, b: &JointPathPoint, h: f64) -> Option<Guard> {
    let mut worst: Option<(Guard, f64)> = None;
    for j in 0..a.q.len() {
        let integrated =
            a.q[j] + 0.5 * h * (a.qs[j] + b.qs[j]) + h * h * (a.qss[j] - b.qss[j]) / 12.0;
        let mismatch = (b.q[j] - integrated).abs();
        let allowed = BRANCH_RELATIVE * (b.q[j] - a.q[j]).abs() + BRANCH_ABSOLUTE;
        let ratio = if mismatch.is_finite() {
            mismatch / allowed
        } else {
            f64::INFINITY
        };
        if ratio > 1.0 && worst.as_ref().is_none_or(|w| ratio > w.1) {
            let carried = (integrated - a.q[j]).abs();
            worst = Some((
                Guard {
                    joint: j,
                    mismatch,
                    carried,
                    moved: (b.q[j] - a.q[j]).abs(),
                },
                ratio,
            ));
        }
    }
    worst.map(|(g, _)| g)
}

impl JointGrid {
    /// Solve `curve` on `intervals + 1` uniform knots of `[u0, u1]` by continuation from
    /// `start`, `fixed` joints held at their value in `start` (see the module docs).
    ///
    /// # Errors
    /// [`GridError`] naming the parameter where IK, a derivative solve or the branch guard
    /// fails; [`PathIkError::Dimension`] for mismatched sizes, [`PathIkError::Ik`] with an
    /// invalid-settings reason for settings [`IkSolver::new`] refuses.
    pub fn along<K: Kinematics + ?Sized, C: TaskCurve + ?Sized>(
        kin: &K,
        curve: &C,
        range: (f64, f64),
        intervals: usize,
        start: &[f64],
        fixed: &[bool],
        settings: IkSettings,
    ) -> Result<JointGrid, GridError> {
        let accept = settings.task_tolerance;
        let mut solver = GridSolver::new(kin, settings, accept, fixed);
        let grid = JointGrid::solve(
            kin,
            curve,
            range,
            intervals,
            start,
            fixed,
            settings,
            &mut solver,
            true,
        )?;
        grid.decide_singular(&mut solver, curve)
    }

    /// [`JointGrid::along`], polishing with `settings` but accepting a solve whose rounding
    /// stops it short of their tolerance if it meets `accept`; singular poses are decided at
    /// the knots only (a motion in time, whose path [`JointGrid::along`] decided).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn along_accepting<K: Kinematics + ?Sized, C: TaskCurve + ?Sized>(
        kin: &K,
        curve: &C,
        range: (f64, f64),
        intervals: usize,
        start: &[f64],
        fixed: &[bool],
        settings: IkSettings,
        accept: f64,
    ) -> Result<JointGrid, GridError> {
        let mut solver = GridSolver::new(kin, settings, accept, fixed);
        JointGrid::solve(
            kin,
            curve,
            range,
            intervals,
            start,
            fixed,
            settings,
            &mut solver,
            false,
        )
    }

    /// The continuation of [`JointGrid::along_accepting`]; with `refine`, a knot refused as
    /// singular is reported as the least conditioned pose around it
    /// ([`GridError::SingularPose`]).
    #[allow(clippy::too_many_arguments)]
    fn solve<K: Kinematics + ?Sized, C: TaskCurve + ?Sized>(
        kin: &K,
        curve: &C,
        (u0, u1): (f64, f64),
        intervals: usize,
        start: &[f64],
        fixed: &[bool],
        settings: IkSettings,
        solver: &mut GridSolver<'_, K>,
        refine: bool,
    ) -> Result<JointGrid, GridError> {
        let n = kin.dof();
        if curve.task() != kin.task() {
            return Err(GridError::bare(PathIkError::Dimension(format!(
                "the curve is a {} curve, the robot has a {} task",
                curve.task().as_str(),
                kin.task().as_str()
            ))));
        }
        if start.len() != n || fixed.len() != n || start.iter().any(|v| !v.is_finite()) {
            return Err(GridError::bare(PathIkError::Dimension(format!(
                "the robot has {n} joints: give one finite start value and one fixed flag per \
                 joint (got {} and {})",
                start.len(),
                fixed.len()
            ))));
        }
        if !(u0.is_finite() && u1.is_finite()) {
            return Err(GridError::bare(PathIkError::BadGrid { index: 0, s: u0 }));
        }
        IkSolver::new(kin, settings)
            .map_err(|error| GridError::bare(PathIkError::Ik { s: u0, error }))?;
        let intervals = intervals.max(1);
        let du = (u1 - u0) / intervals as f64;
        let mut first = JointPathPoint::new(n);
        if let Err(error) = solver.solve_knot(curve, u0, start, &mut first) {
            let target = solver.point().value().to_vec();
            return Err(match error {
                // The curve starts at a singular pose: the Jacobian there names it.
                PathIkError::Singular { .. } if refine => {
                    let (sigma_min, condition) = solver.singular_values();
                    GridError::SingularPose {
                        u: u0,
                        sigma_min,
                        condition,
                        target,
                    }
                }
                error => GridError::Path { error, target },
            });
        }
        let mut grid = JointGrid {
            u0,
            du,
            joints: Vec::with_capacity(intervals + 1),
            task: Vec::with_capacity(intervals + 1),
            regularity: Vec::with_capacity(intervals + 1),
            near_singular: Vec::new(),
        };
        grid.task.push(*solver.point());
        grid.joints.push(first);
        grid.regularity.push(solver.regularity);
        for k in 1..=intervals {
            let u = if k == intervals {
                u1
            } else {
                u0 + k as f64 * du
            };
            let next = match grid.joints.last() {
                Some(last) => solver.advance(curve, last, u, BRANCH_DEPTH),
                None => unreachable!("the first knot was pushed above"),
            };
            let next = match next {
                Ok(next) => next,
                Err(
                    e @ GridError::Path {
                        error: PathIkError::Singular { .. },
                        ..
                    },
                ) if refine => {
                    // Refused at (or just before) a knot: the least conditioned pose of the
                    // curve around it, as between knots.
                    let at = e.parameter();
                    let bracket = ((at - du).max(u0.min(u1)), (at + du).min(u0.max(u1)));
                    return Err(solver
                        .least_conditioned(curve, &grid.joints, bracket, None)
                        .map_or(e, |d| GridError::SingularPose {
                            u: d.u,
                            sigma_min: d.sigma_min,
                            condition: d.condition,
                            target: d.target,
                        }));
                }
                Err(e) => return Err(e),
            };
            grid.task.push(*solver.point());
            grid.joints.push(next);
            grid.regularity.push(solver.regularity);
        }
        Ok(grid)
    }

    /// Decide the singular poses of the curve between the knots ([`JointGrid::singular_dips`]):
    /// a pose below [`SINGULAR_CONDITION`] refuses the curve, those below [`NEAR_SINGULAR`]
    /// are kept in [`JointGrid::near_singular`].
    fn decide_singular<K: Kinematics + ?Sized, C: TaskCurve + ?Sized>(
        mut self,
        solver: &mut GridSolver<'_, K>,
        curve: &C,
    ) -> Result<JointGrid, GridError> {
        let dips = self.dips(solver, curve, NEAR_SINGULAR);
        if let Some(d) = dips
            .iter()
            .filter(|d| d.condition < SINGULAR_CONDITION)
            .min_by(|a, b| a.condition.total_cmp(&b.condition))
        {
            return Err(GridError::SingularPose {
                u: d.u,
                sigma_min: d.sigma_min,
                condition: d.condition,
                target: d.target.clone(),
            });
        }
        self.near_singular = dips;
        Ok(self)
    }

    /// Where the curve passes near a singular pose (the Jacobian's condition below
    /// [`NEAR_SINGULAR`]), anywhere between the knots, as [`JointGrid::along`] found it.
    pub fn near_singular(&self) -> &[ConditionDip] {
        &self.near_singular
    }

    /// The least conditioned poses of the curve, between knots, whose condition (smallest
    /// over largest singular value of the Jacobian, held joints left out) is below `below`.
    ///
    /// The method: every knot's Jacobian already has a measure `r` of its squared condition
    /// (the bound `det G / (tr G)^m` of the singularity test, or the condition squared);
    /// at each knot where `r` is least locally, `r` — smooth, about quadratic where the
    /// condition is linear in the distance to a singular pose the curve crosses, as it is
    /// for a curve through one — is fitted by the parabola through that knot and its
    /// neighbours, whose least value over the two intervals predicts the condition's least
    /// value there (scaled by the knot's own condition). Where that prediction (or the knot
    /// itself) comes within ten times `below`, a golden-section search of the condition over
    /// the two intervals finds the least conditioned pose (inverse kinematics at each point
    /// from the nearest knot), to about 1e-11 of the bracket. The decision therefore does not
    /// depend on where the knots fall: a curve through a singular pose is found between knots
    /// as at one. `curve`, `fixed` and `settings` are those the grid was solved with.
    pub fn singular_dips<K: Kinematics + ?Sized, C: TaskCurve + ?Sized>(
        &self,
        kin: &K,
        curve: &C,
        fixed: &[bool],
        settings: IkSettings,
        below: f64,
    ) -> Vec<ConditionDip> {
        if IkSolver::new(kin, settings).is_err() || fixed.len() != kin.dof() {
            return Vec::new();
        }
        let mut solver = GridSolver::new(kin, settings, settings.task_tolerance, fixed);
        self.dips(&mut solver, curve, below)
    }

    fn dips<K: Kinematics + ?Sized, C: TaskCurve + ?Sized>(
        &self,
        solver: &mut GridSolver<'_, K>,
        curve: &C,
        below: f64,
    ) -> Vec<ConditionDip> {
        let r = &self.regularity;
        let last = r.len().saturating_sub(1);
        let mut found: Vec<ConditionDip> = Vec::new();
        if r.len() != self.joints.len() || r.is_empty() {
            return found;
        }
        for k in 0..=last {
            // A knot where the measure is least locally (the first of a plateau).
            let below_before = k == 0 || r[k] < r[k - 1];
            let not_above_after = k == last || r[k] <= r[k + 1];
            if !(below_before && not_above_after) {
                continue;
            }
            let predicted = predicted_least(r, k);
            if predicted.sqrt() >= DIP_MARGIN * below {
                // r bounds the squared condition from below: nothing near.
                continue;
            }
            let knot = &self.joints[k];
            let Some(at_knot) = solver.conditioning_at(curve, knot.s, knot) else {
                continue;
            };
            let share = if r[k] > 0.0 {
                (predicted.max(0.0) / r[k]).min(1.0).sqrt()
            } else {
                0.0
            };
            if at_knot.condition * share >= DIP_MARGIN * below {
                continue;
            }
            let lo = self.joints[k.saturating_sub(1)].s;
            let hi = self.joints[(k + 1).min(last)].s;
            let Some(dip) = solver.least_conditioned(
                curve,
                &self.joints,
                (lo.min(hi), lo.max(hi)),
                Some(at_knot),
            ) else {
                continue;
            };
            if dip.condition < below && !found.iter().any(|d| d.u == dip.u) {
                found.push(dip);
            }
        }
        found.sort_by(|a, b| a.u.total_cmp(&b.u));
        found
    }

    /// Number of knots.
    pub fn len(&self) -> usize {
        self.joints.len()
    }

    /// Never empty: a grid has at least its two end knots.
    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }

    /// The knot spacing.
    pub fn spacing(&self) -> f64 {
        self.du
    }

    /// The joint point (`q`, `q_u`, `q_uu`, `q_uuu`) of knot `k`.
    pub fn joint(&self, k: usize) -> &JointPathPoint {
        &self.joints[k]
    }

    /// The task point (`x`, `x_u`, `x_uu`, `x_uuu`) of knot `k`.
    pub fn task(&self, k: usize) -> &TaskPathPoint {
        &self.task[k]
    }

    /// The knots' joint points.
    pub fn joints(&self) -> &[JointPathPoint] {
        &self.joints
    }

    /// The configuration at the last knot.
    pub fn end(&self) -> &[f64] {
        match self.joints.last() {
            Some(p) => &p.q,
            None => &[],
        }
    }

    /// The time-optimal duration of a synchronised joint-space move from the first knot's
    /// configuration to the last's, within `limits` (thesis Sec. 4.2.1): the time scale of
    /// what the joints do along the curve. `None` when a moving joint lacks a limit. A
    /// Cartesian motion along the curve that must be slowed far beyond it to keep the joint
    /// limits is next to a singular pose.
    pub fn joint_move_time(&self, limits: &[JointLimits]) -> Option<f64> {
        let (a, b) = (&self.joints.first()?.q, self.end());
        let mut worst = 0.0f64;
        for (j, l) in limits.iter().enumerate().take(a.len()) {
            let d = (b[j] - a[j]).abs();
            if d == 0.0 {
                continue;
            }
            let lim = PtpLimits::new(l.velocity?, l.acceleration?, l.jerk?);
            let p = time_optimal(&PtpProblem::new(d, 0.0, 0.0, lim)).ok()?;
            worst = worst.max(p.duration());
        }
        Some(worst)
    }

    /// The knot nearest `u`, and `u` minus its parameter.
    pub fn nearest(&self, u: f64) -> (usize, f64) {
        let last = self.joints.len() - 1;
        let k = if self.du != 0.0 {
            let x = ((u - self.u0) / self.du).round();
            if x.is_nan() || x <= 0.0 {
                0
            } else {
                (x as usize).min(last)
            }
        } else {
            0
        };
        (k, u - self.joints[k].s)
    }

    /// The largest velocity, acceleration and jerk ratios against `limits` (joints and task
    /// axes, [`ratios_along`]) of the curve travelled by a time law `law(τ) = [u, u̇, ü, u⃛]`,
    /// the derivatives interpolated at each `u` ([`JointGrid::derivatives_at`]).
    ///
    /// The law is evaluated at the instants `times` and then, for each order, at
    /// `PEAK_REFINEMENT` (15) more instants on each side of the instant of its largest ratio (up to
    /// the neighbouring instants): a peak that falls between two instants (a joint turning
    /// fastest where the path passes closest to its axis) is found to within the square of
    /// that finer spacing, and every value taken is one the motion has, so the result never
    /// overstates it.
    pub fn peak_ratios(
        &self,
        limits: &Limits,
        times: impl IntoIterator<Item = f64>,
        law: impl Fn(f64) -> [f64; 4],
    ) -> [f64; 3] {
        let n = self.joints.first().map_or(0, |p| p.q.len());
        let m = self.task.first().map_or(0, TaskPathPoint::dim);
        let mut joint = vec![[0.0; 3]; n];
        let mut task = vec![[0.0; 3]; m];
        let mut ratios = |tau: f64| {
            let [u, ud, udd, uddd] = law(tau);
            self.derivatives_at(u, &mut joint, &mut task);
            ratios_along(limits, &joint, &task, [ud, udd, uddd])
        };
        let mut times: Vec<f64> = times.into_iter().collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        let at: Vec<[f64; 3]> = times.iter().map(|&t| ratios(t)).collect();
        let mut worst = [0.0f64; 3];
        for r in &at {
            for (w, r) in worst.iter_mut().zip(r) {
                *w = w.max(*r);
            }
        }
        for order in 0..3 {
            let Some(k) = (0..at.len()).max_by(|&a, &b| at[a][order].total_cmp(&at[b][order]))
            else {
                continue;
            };
            let (a, b) = (
                times[k.saturating_sub(1)],
                times[(k + 1).min(times.len() - 1)],
            );
            let t = times[k];
            for i in 1..=PEAK_REFINEMENT {
                let f = i as f64 / (PEAK_REFINEMENT + 1) as f64;
                for tau in [t + (a - t) * f, t + (b - t) * f] {
                    for (w, r) in worst.iter_mut().zip(ratios(tau)) {
                        *w = w.max(r);
                    }
                }
            }
        }
        worst
    }

    /// `q_u`, `q_uu`, `q_uuu` of joint `j` and `x_u`, `x_uu`, `x_uuu` of task axis `i`
    /// interpolated at `u`: the cubic Hermite interpolant of each first derivative (with the
    /// second derivative as its slope), the second and third derivatives likewise from the
    /// derivatives above them (the third linearly). Accurate to `O(du⁴)` in `q_u`; for limit
    /// fitting, whose result is then verified on the trajectory itself.
    pub fn derivatives_at(&self, u: f64, joint_out: &mut [[f64; 3]], task_out: &mut [[f64; 3]]) {
        let last = self.joints.len() - 1;
        let x = if self.du != 0.0 {
            ((u - self.u0) / self.du).clamp(0.0, last as f64)
        } else {
            0.0
        };
        let k = (x.floor() as usize).min(last.saturating_sub(1));
        let t = (x - k as f64).clamp(0.0, 1.0);
        let h = self.du;
        let k1 = (k + 1).min(last);
        let hermite = |p0: f64, m0: f64, p1: f64, m1: f64| {
            let (t2, t3) = (t * t, t * t * t);
            (2.0 * t3 - 3.0 * t2 + 1.0) * p0
                + (t3 - 2.0 * t2 + t) * h * m0
                + (-2.0 * t3 + 3.0 * t2) * p1
                + (t3 - t2) * h * m1
        };
        let lerp = |a: f64, b: f64| a + t * (b - a);
        let (a, b) = (&self.joints[k], &self.joints[k1]);
        for (j, o) in joint_out.iter_mut().enumerate() {
            o[0] = hermite(a.qs[j], a.qss[j], b.qs[j], b.qss[j]);
            o[1] = hermite(a.qss[j], a.qsss[j], b.qss[j], b.qsss[j]);
            o[2] = lerp(a.qsss[j], b.qsss[j]);
        }
        let (a, b) = (&self.task[k], &self.task[k1]);
        for (i, o) in task_out.iter_mut().enumerate() {
            o[0] = hermite(a.d1()[i], a.d2()[i], b.d1()[i], b.d2()[i]);
            o[1] = hermite(a.d2()[i], a.d3()[i], b.d2()[i], b.d3()[i]);
            o[2] = lerp(a.d3()[i], b.d3()[i]);
        }
    }
}
