//! A task-space motion mapped to the joints by inverse kinematics.
//!
//! The method, at construction:
//!
//! 1. a uniform grid of *knots* in time (one per 10 ms, at least
//!    [`DEFAULT_KNOT_INTERVALS`] intervals), solved as a [`JointGrid`] of the motion (`x(t)`
//!    seen as a task curve of its time): continuation IK with Taylor-predicted seeds, `q̇`, `q̈`
//!    at every knot from the Jacobian and its tensors, and the grid's **branch guard**, which
//!    refuses a motion whose inverse kinematics would flip branch
//!    ([`MotionError::BranchFlip`], naming the time);
//!
//! and at evaluation (any `t`, any order, on any thread with its own [`IkScratch`]):
//!
//! 2. IK seeded with the Taylor prediction `q + q̇·h + ½q̈·h² + ⅙q⃛·h³` from the nearest knot
//!    (with the third-order term fewer samples need a second Newton step: sampling 10–13 %
//!    faster, `benches/plan.rs`), polished to rounding ([`POLISH_TOLERANCE`]); the result
//!    depends on `t` alone;
//! 3. `q̇`, `q̈`, `q⃛` from the Jacobian and its tensors, never by differencing `q`.
//!
//! **Redundant arms** (n > m): joints may be *fixed* at their start value
//! ([`IkTrajectory::with_fixed_joints`]); with n − m of them fixed every system is square, so
//! `q` is a function of the task target alone and `q̇`, `q̈`, `q⃛` are exactly its time
//! derivatives (an extended task: the fixed joints are the extra coordinates, held constant).

use thiserror::Error;

use super::TaskMotion;
use crate::ik::{
    GridError, GridSolver, IkError, IkSettings, JointGrid, JointPathPoint, PathIkError, TaskCurve,
};
use crate::path::TaskPathPoint;
use crate::trajectory::{JointState, Trajectory};
use crate::{Kinematics, TaskKind};

/// Task error (m, rad) every evaluation aims for: rounding level, so that divided differences
/// of the sampled task position (the checker's jerk is a third difference, which at 2 kHz
/// amplifies an error `e` to about `8e/h³ ≈ 6·10¹⁰·e`) see the motion, not the IK tolerance.
/// When rounding keeps IK from reaching it, the closest configuration is taken if it meets the
/// settings' `task_tolerance`.
pub const POLISH_TOLERANCE: f64 = 1e-15;

/// Default (and smallest) number of knot intervals solved at construction; long motions get
/// one knot per 10 ms.
pub const DEFAULT_KNOT_INTERVALS: usize = 256;

/// Largest number of knot intervals.
const MAX_KNOT_INTERVALS: usize = 100_000;

/// `[x, y, z, …]` with four decimals, for messages.
fn fmt_target(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.4}")).collect();
    format!("[{}]", parts.join(", "))
}

/// Why a task motion could not be mapped to the joints (or evaluated there).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MotionError {
    /// No joint configuration reaches the task target at time `t`.
    #[error(
        "at t = {t:.4} s (tool target {}): no joint configuration reaches it: {} (task error {:.3e} after {} iterations)",
        fmt_target(.target),
        .error.reason,
        .error.task_error,
        .error.iterations
    )]
    Ik {
        /// Time into the motion, s.
        t: f64,
        /// The task target there.
        target: Vec<f64>,
        /// The IK error.
        error: IkError,
    },
    /// The arm is singular at time `t` in a direction the motion moves in.
    #[error(
        "at t = {t:.4} s (tool target {}): the arm is singular there and cannot follow the order-{order} motion (relative residual {residual:.2e})",
        fmt_target(.target)
    )]
    Singular {
        /// Time into the motion, s.
        t: f64,
        /// The task target there.
        target: Vec<f64>,
        /// Derivative order 1, 2 or 3.
        order: usize,
        /// Relative residual of the best solution.
        residual: f64,
    },
    /// Continuation would leave the branch it started on at time `t`: the solution jumps
    /// where the joint velocity does not carry it, even on the finest interval tried.
    #[error(
        "at t = {t:.4} s (tool target {}): the inverse kinematics would flip to another branch (joint {} jumps by {jump:.3e} more than its velocity carries it over {step:.2e} s)",
        fmt_target(.target),
        .joint + 1
    )]
    BranchFlip {
        /// Time into the motion, s.
        t: f64,
        /// The task target there.
        target: Vec<f64>,
        /// The joint that jumps (0-based; 1-based in the message).
        joint: usize,
        /// Its mismatch with the integrated velocity.
        jump: f64,
        /// Length of the finest interval tried, s.
        step: f64,
    },
    /// The motion and the robot disagree on the task, or the start has the wrong size.
    #[error("dimension mismatch: {0}")]
    Dimension(String),
}

impl MotionError {
    /// The same error with its time moved by `t0` (a piece's error as the error of the whole
    /// motion the piece starts in at `t0`).
    pub fn shifted(mut self, t0: f64) -> MotionError {
        match &mut self {
            MotionError::Ik { t, .. }
            | MotionError::Singular { t, .. }
            | MotionError::BranchFlip { t, .. } => *t += t0,
            MotionError::Dimension(_) => {}
        }
        self
    }

    /// The time into the motion the error refers to (0 for a dimension mismatch).
    pub fn time(&self) -> f64 {
        match self {
            MotionError::Ik { t, .. }
            | MotionError::Singular { t, .. }
            | MotionError::BranchFlip { t, .. } => *t,
            MotionError::Dimension(_) => 0.0,
        }
    }
}

/// The scratch of [`IkTrajectory`] evaluations: the IK solver's workspace, the derivative
/// solves' factorisation and the task and joint points, allocated once per thread.
pub struct IkScratch<'k, K: Kinematics + ?Sized> {
    solver: GridSolver<'k, K>,
    joint: JointPathPoint,
    seed: Vec<f64>,
}

impl<K: Kinematics + ?Sized> std::fmt::Debug for IkScratch<'_, K> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("IkScratch")
            .field("joint", &self.joint)
            .finish()
    }
}

/// A [`TaskMotion`] seen as a task curve of its time.
struct MotionCurve<'a, M>(&'a M);

impl<M: TaskMotion> TaskCurve for MotionCurve<'_, M> {
    fn task(&self) -> TaskKind {
        self.0.task()
    }

    fn eval(&self, t: f64, out: &mut TaskPathPoint) {
        self.0.eval(t, out);
    }
}

/// A [`TaskMotion`] mapped to the joints of `kin`: the [`Trajectory`] of a Cartesian planner.
///
/// At time `t`: the motion gives `x, ẋ, ẍ, x⃛`; IK gives `q`; the Jacobian `J` and the
/// tensors `H`, `T` give (thesis Sec. 3.3.2: never by differencing `q`)
///
/// * `J q̇ = ẋ`
/// * `J q̈ = ẍ − H(q̇, q̇)`
/// * `J q⃛ = x⃛ − 3 H(q̈, q̇) − T(q̇, q̇, q̇)`
///
/// (see the module docs for the knots, the branch guard and redundant arms).
#[derive(Debug)]
pub struct IkTrajectory<'k, K: Kinematics + ?Sized, M> {
    kin: &'k K,
    motion: M,
    /// Settings of every evaluation's polish, and the task error it must meet.
    polish: IkSettings,
    accept: f64,
    /// Joints fixed at their start value.
    fixed: Vec<bool>,
    /// The knots (in time).
    knots: JointGrid,
}

impl<'k, K: Kinematics + ?Sized, M: TaskMotion> IkTrajectory<'k, K, M> {
    /// `motion` for `kin`, on the IK branch continued from `start` (for a redundant arm with
    /// the minimum-norm steps of [`IkSolver`](crate::ik::IkSolver); prefer [`IkTrajectory::with_fixed_joints`]).
    ///
    /// # Errors
    /// [`MotionError`] naming the time and target where IK, a derivative solve or the branch
    /// guard fails.
    pub fn new(
        kin: &'k K,
        motion: M,
        start: &[f64],
        settings: IkSettings,
    ) -> Result<IkTrajectory<'k, K, M>, MotionError> {
        IkTrajectory::with_fixed_joints(kin, motion, start, settings, &vec![false; kin.dof()])
    }

    /// [`IkTrajectory::new`] with the joints whose entry of `fixed` is `true` held at their
    /// value in `start` for the whole motion (see the module docs: for a redundant arm, fix
    /// n − m joints).
    ///
    /// # Errors
    /// As [`IkTrajectory::new`]; [`MotionError::Dimension`] when `start` or `fixed` do not
    /// have one entry per joint.
    pub fn with_fixed_joints(
        kin: &'k K,
        motion: M,
        start: &[f64],
        settings: IkSettings,
        fixed: &[bool],
    ) -> Result<IkTrajectory<'k, K, M>, MotionError> {
        let duration = motion.duration();
        let intervals =
            ((duration * 100.0).ceil() as usize).clamp(DEFAULT_KNOT_INTERVALS, MAX_KNOT_INTERVALS);
        // Polish to rounding: the step test must not stop the iteration first (a step of
        // 1e-14 rad is still a 1e-14 m error on a short arm).
        let polish = IkSettings {
            task_tolerance: POLISH_TOLERANCE.min(settings.task_tolerance),
            step_tolerance: settings.step_tolerance.min(1e-18),
            ..settings
        };
        let accept = settings.task_tolerance;
        let knots = JointGrid::along_accepting(
            kin,
            &MotionCurve(&motion),
            (0.0, duration),
            intervals,
            start,
            fixed,
            polish,
            accept,
        )
        .map_err(motion_error)?;
        Ok(IkTrajectory {
            kin,
            motion,
            polish,
            accept,
            fixed: fixed.to_vec(),
            knots,
        })
    }

    /// The task motion.
    pub fn motion(&self) -> &M {
        &self.motion
    }

    /// The joints fixed at their start value.
    pub fn fixed_joints(&self) -> &[bool] {
        &self.fixed
    }

    /// The knots: `q`, `q̇`, `q̈`, `q⃛` on the uniform grid in time.
    pub fn knots(&self) -> &JointGrid {
        &self.knots
    }

    /// The joint configuration at the start (the first knot).
    pub fn start_configuration(&self) -> &[f64] {
        &self.knots.joint(0).q
    }

    /// The joint configuration at the end (the last knot).
    pub fn end_configuration(&self) -> &[f64] {
        self.knots.end()
    }
}

/// A grid error of the knots (in time) as a motion error.
fn motion_error(e: GridError) -> MotionError {
    match e {
        GridError::BranchFlip {
            u,
            joint,
            jump,
            step,
            target,
        } => MotionError::BranchFlip {
            t: u,
            target,
            joint,
            jump,
            step,
        },
        GridError::Path {
            error: PathIkError::Ik { s, error },
            target,
        } => MotionError::Ik {
            t: s,
            target,
            error,
        },
        GridError::Path {
            error: PathIkError::Singular {
                s, order, residual, ..
            },
            target,
        } => MotionError::Singular {
            t: s,
            target,
            order,
            residual,
        },
        other => MotionError::Dimension(other.to_string()),
    }
}

impl<'k, K: Kinematics + ?Sized, M: TaskMotion> Trajectory for IkTrajectory<'k, K, M> {
    type Scratch = IkScratch<'k, K>;

    fn duration(&self) -> f64 {
        self.motion.duration()
    }

    fn dof(&self) -> usize {
        self.kin.dof()
    }

    /// A scratch; the settings were checked by [`IkSolver::new`](crate::ik::IkSolver::new) at construction.
    fn scratch(&self) -> IkScratch<'k, K> {
        IkScratch {
            solver: GridSolver::new(self.kin, self.polish, self.accept, &self.fixed),
            joint: JointPathPoint::new(self.kin.dof()),
            seed: vec![0.0; self.kin.dof()],
        }
    }

    fn joint_state(
        &self,
        t: f64,
        sc: &mut IkScratch<'k, K>,
        out: &mut JointState,
    ) -> Result<(), MotionError> {
        let t = if t.is_nan() {
            0.0
        } else {
            t.clamp(0.0, self.duration())
        };
        let (k, h) = self.knots.nearest(t);
        let knot = self.knots.joint(k);
        for (j, seed) in sc.seed.iter_mut().enumerate() {
            *seed = knot.q[j] + h * (knot.qs[j] + 0.5 * h * (knot.qss[j] + h / 3.0 * knot.qsss[j]));
        }
        let curve = MotionCurve(&self.motion);
        sc.solver
            .solve(&curve, t, &sc.seed, &mut sc.joint)
            .map_err(|error| {
                motion_error(GridError::Path {
                    error,
                    target: sc.solver.point().value().to_vec(),
                })
            })?;
        let jp = &sc.joint;
        out.q.copy_from_slice(&jp.q);
        out.qd.copy_from_slice(&jp.qs);
        out.qdd.copy_from_slice(&jp.qss);
        out.qddd.copy_from_slice(&jp.qsss);
        Ok(())
    }

    fn phase_times(&self, out: &mut Vec<f64>) {
        self.motion.phase_times(out);
    }
}
