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
//!    solved again in halves, down to [`BRANCH_DEPTH`] halvings, and where it still jumps the
//!    solve stops with [`GridError::BranchFlip`] naming the parameter. Continuation therefore
//!    never flips branch silently (a solution a whole turn away, another elbow, a wrist flip).
//!
//! Joints may be *fixed* at their start value ([`IkSolver::fix_joints`]): for a redundant arm
//! with n − m fixed joints every system is square and `q` is a function of the curve
//! parameter alone.

use thiserror::Error;

use super::derivatives::{DerivativeScratch, JointPathPoint, PathIkError, path_derivatives};
use super::{IkSettings, IkSolver, IkTarget};
use crate::limits::{Limits, ratios_along};
use crate::path::{Path, TaskPath, TaskPathPoint};
use crate::{Kinematics, TaskKind};

/// Most halvings of an interval whose end disagrees with the integrated `q_u` before the
/// solve is refused as a branch flip.
pub const BRANCH_DEPTH: usize = 8;

/// An interval passes the branch guard when its end is within this share of the joint step of
/// the integrated `q_u` (plus [`BRANCH_ABSOLUTE`]).
const BRANCH_RELATIVE: f64 = 1e-2;

/// Absolute part of the branch guard, rad or m.
const BRANCH_ABSOLUTE: f64 = 1e-9;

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
    #[error("{0}")]
    Path(#[from] PathIkError),
    /// Continuation would leave its branch at `u`.
    #[error(
        "at u = {u}: the inverse kinematics would flip to another branch (joint {} jumps by {jump:.3e} more than q_u carries it over {step:.2e})",
        .joint + 1
    )]
    BranchFlip {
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

impl GridError {
    /// The curve parameter the error is at.
    pub fn parameter(&self) -> f64 {
        match self {
            GridError::Path(PathIkError::Ik { s, .. } | PathIkError::Singular { s, .. }) => *s,
            GridError::BranchFlip { u, .. } => *u,
            GridError::Path(_) => 0.0,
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
}

/// The solver state of one grid solve: IK and derivative scratch, the task point.
pub(crate) struct GridSolver<'k, K: Kinematics + ?Sized> {
    kin: &'k K,
    ik: IkSolver<'k, K>,
    derivatives: DerivativeScratch,
    point: TaskPathPoint,
    accept: f64,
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
        let failure = match self.solve(curve, u, &seed, &mut next) {
            Ok(()) => match guard(from, &next, h) {
                Some((joint, jump)) => GridError::BranchFlip {
                    u,
                    joint,
                    jump,
                    step: h,
                },
                None => return Ok(next),
            },
            Err(e) => GridError::Path(e),
        };
        if depth == 0 || h == 0.0 {
            return Err(failure);
        }
        let mid = self.advance(curve, from, from.s + 0.5 * h, depth - 1)?;
        self.advance(curve, &mid, u, depth - 1)
    }
}

/// The joint that breaks the branch guard on the interval from `a` to `b` of length `h`, and
/// its mismatch; `None` when the interval passes.
fn guard(a: &JointPathPoint, b: &JointPathPoint, h: f64) -> Option<(usize, f64)> {
    let mut worst: Option<(usize, f64, f64)> = None;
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
        if ratio > 1.0 && worst.is_none_or(|w| ratio > w.2) {
            worst = Some((j, mismatch, ratio));
        }
    }
    worst.map(|(j, mismatch, _)| (j, mismatch))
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
        JointGrid::along_accepting(kin, curve, range, intervals, start, fixed, settings, accept)
    }

    /// [`JointGrid::along`], polishing with `settings` but accepting a solve whose rounding
    /// stops it short of their tolerance if it meets `accept`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn along_accepting<K: Kinematics + ?Sized, C: TaskCurve + ?Sized>(
        kin: &K,
        curve: &C,
        (u0, u1): (f64, f64),
        intervals: usize,
        start: &[f64],
        fixed: &[bool],
        settings: IkSettings,
        accept: f64,
    ) -> Result<JointGrid, GridError> {
        let n = kin.dof();
        if curve.task() != kin.task() {
            return Err(PathIkError::Dimension(format!(
                "the curve is a {} curve, the robot has a {} task",
                curve.task().as_str(),
                kin.task().as_str()
            ))
            .into());
        }
        if start.len() != n || fixed.len() != n || start.iter().any(|v| !v.is_finite()) {
            return Err(PathIkError::Dimension(format!(
                "the robot has {n} joints: give one finite start value and one fixed flag per \
                 joint (got {} and {})",
                start.len(),
                fixed.len()
            ))
            .into());
        }
        if !(u0.is_finite() && u1.is_finite()) {
            return Err(PathIkError::BadGrid { index: 0, s: u0 }.into());
        }
        IkSolver::new(kin, settings).map_err(|error| PathIkError::Ik { s: u0, error })?;
        let intervals = intervals.max(1);
        let du = (u1 - u0) / intervals as f64;
        let mut solver = GridSolver::new(kin, settings, accept, fixed);
        let mut first = JointPathPoint::new(n);
        solver.solve(curve, u0, start, &mut first)?;
        let mut grid = JointGrid {
            u0,
            du,
            joints: Vec::with_capacity(intervals + 1),
            task: Vec::with_capacity(intervals + 1),
        };
        grid.task.push(*solver.point());
        grid.joints.push(first);
        for k in 1..=intervals {
            let u = if k == intervals {
                u1
            } else {
                u0 + k as f64 * du
            };
            let next = match grid.joints.last() {
                Some(last) => solver.advance(curve, last, u, BRANCH_DEPTH)?,
                None => unreachable!("the first knot was pushed above"),
            };
            grid.task.push(*solver.point());
            grid.joints.push(next);
        }
        Ok(grid)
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
    /// axes, [`ratios_along`]) of the curve travelled by a time law given at some instants as
    /// `[u, u̇, ü, u⃛]`, the derivatives interpolated at each `u` ([`JointGrid::derivatives_at`]).
    pub fn peak_ratios(
        &self,
        limits: &Limits,
        law: impl IntoIterator<Item = [f64; 4]>,
    ) -> [f64; 3] {
        let n = self.joints.first().map_or(0, |p| p.q.len());
        let m = self.task.first().map_or(0, TaskPathPoint::dim);
        let mut joint = vec![[0.0; 3]; n];
        let mut task = vec![[0.0; 3]; m];
        let mut worst = [0.0f64; 3];
        for [u, ud, udd, uddd] in law {
            self.derivatives_at(u, &mut joint, &mut task);
            let r = ratios_along(limits, &joint, &task, [ud, udd, uddd]);
            for (w, r) in worst.iter_mut().zip(r) {
                *w = w.max(r);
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
