//! A task-space motion mapped to the joints by inverse kinematics.
//!
//! The method, at construction:
//!
//! 1. a uniform grid of *knots* in time (one per 10 ms, at least
//!    [`DEFAULT_KNOT_INTERVALS`] intervals);
//! 2. continuation IK from the start configuration along the knots, each solve seeded with the
//!    Taylor prediction `q + q̇·Δt + ½q̈·Δt²` of the knot before, with `q̇`, `q̈` at every knot from
//!    the Jacobian and its tensors (module [`crate::ik`], `path_derivatives`);
//! 3. a **branch guard** on every knot interval: the new knot must agree with the integral of the
//!    joint velocity over the interval (the corrected trapezoid
//!    `q₀ + ½(q̇₀ + q̇₁)Δt + (q̈₀ − q̈₁)Δt²/12`, exact to `O(Δt⁵)`); an interval that does not is
//!    solved again in halves, down to [`BRANCH_DEPTH`] halvings, and where it still jumps the
//!    motion is refused with [`MotionError::BranchFlip`], naming the time;
//!
//! and at evaluation (any `t`, any order, on any thread with its own [`IkScratch`]):
//!
//! 4. IK seeded with the Taylor prediction from the nearest knot, polished to rounding
//!    ([`POLISH_TOLERANCE`]); the result depends on `t` alone;
//! 5. `q̇`, `q̈`, `q⃛` from the Jacobian and its tensors, never by differencing `q`.
//!
//! **Redundant arms** (n > m): joints may be *fixed* at their start value
//! ([`IkTrajectory::with_fixed_joints`]); with n − m of them fixed every system is square, so
//! `q` is a function of the task target alone and `q̇`, `q̈`, `q⃛` are exactly its time
//! derivatives (an extended task: the fixed joints are the extra coordinates, held constant).

use thiserror::Error;

use super::TaskMotion;
use crate::Kinematics;
use crate::ik::{
    DerivativeScratch, IkError, IkSettings, IkSolver, IkTarget, JointPathPoint, PathIkError,
    path_derivatives,
};
use crate::path::TaskPathPoint;
use crate::trajectory::{JointState, Trajectory};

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

/// Most halvings of a knot interval whose end disagrees with the integrated joint velocity
/// before the motion is refused as a branch flip.
pub const BRANCH_DEPTH: usize = 8;

/// A knot interval passes the branch guard when its end is within this of the integrated
/// joint velocity, relative to the joint step (plus [`BRANCH_ABSOLUTE`]).
const BRANCH_RELATIVE: f64 = 1e-2;

/// Absolute part of the branch guard, rad or m.
const BRANCH_ABSOLUTE: f64 = 1e-9;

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
#[derive(Debug)]
pub struct IkScratch<'k, K: Kinematics + ?Sized> {
    ik: IkSolver<'k, K>,
    derivatives: DerivativeScratch,
    point: TaskPathPoint,
    joint: JointPathPoint,
    seed: Vec<f64>,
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
    /// Knot spacing in time and the knots' joint positions, velocities and accelerations
    /// (row-major).
    dt: f64,
    knot_q: Vec<f64>,
    knot_qd: Vec<f64>,
    knot_qdd: Vec<f64>,
}

/// One solved knot: time and joint state (position, velocity, acceleration).
struct Knot {
    t: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

impl<'k, K: Kinematics + ?Sized, M: TaskMotion> IkTrajectory<'k, K, M> {
    /// `motion` for `kin`, on the IK branch continued from `start` (for a redundant arm with
    /// the minimum-norm steps of [`IkSolver`]; prefer [`IkTrajectory::with_fixed_joints`]).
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
        let n = kin.dof();
        if motion.task() != kin.task() {
            return Err(MotionError::Dimension(format!(
                "the motion is a {} motion, the robot has a {} task",
                motion.task().as_str(),
                kin.task().as_str()
            )));
        }
        if start.len() != n || fixed.len() != n {
            return Err(MotionError::Dimension(format!(
                "the robot has {n} joints, the start configuration {} and the fixed-joint mask {}",
                start.len(),
                fixed.len()
            )));
        }
        if start.iter().any(|v| !v.is_finite()) {
            return Err(MotionError::Dimension(
                "the start configuration has a value that is not finite".into(),
            ));
        }
        let duration = motion.duration();
        let intervals =
            ((duration * 100.0).ceil() as usize).clamp(DEFAULT_KNOT_INTERVALS, MAX_KNOT_INTERVALS);
        let dt = duration / intervals as f64;
        // Polish to rounding: the step test must not stop the iteration first (a step of
        // 1e-14 rad is still a 1e-14 m error on a short arm).
        let polish = IkSettings {
            task_tolerance: POLISH_TOLERANCE.min(settings.task_tolerance),
            step_tolerance: settings.step_tolerance.min(1e-18),
            ..settings
        };
        let mut traj = IkTrajectory {
            kin,
            motion,
            polish,
            accept: settings.task_tolerance,
            fixed: fixed.to_vec(),
            dt,
            knot_q: Vec::with_capacity((intervals + 1) * n),
            knot_qd: Vec::with_capacity((intervals + 1) * n),
            knot_qdd: Vec::with_capacity((intervals + 1) * n),
        };
        // Checks the settings and the joint limits once; every scratch reuses them.
        IkSolver::new(kin, polish).map_err(|error| MotionError::Ik {
            t: 0.0,
            target: Vec::new(),
            error,
        })?;
        let mut sc = traj.new_scratch();
        let mut knot = traj.solve_knot(0.0, start, &mut sc)?;
        traj.push(&knot);
        for k in 1..=intervals {
            let t = if k == intervals {
                duration
            } else {
                k as f64 * dt
            };
            knot = traj.advance(&knot, t, BRANCH_DEPTH, &mut sc)?;
            traj.push(&knot);
        }
        Ok(traj)
    }

    /// The task motion.
    pub fn motion(&self) -> &M {
        &self.motion
    }

    /// The joints fixed at their start value.
    pub fn fixed_joints(&self) -> &[bool] {
        &self.fixed
    }

    /// The joint configuration at the start (the first knot).
    pub fn start_configuration(&self) -> &[f64] {
        &self.knot_q[..self.kin.dof()]
    }

    /// The joint configuration at the end (the last knot).
    pub fn end_configuration(&self) -> &[f64] {
        let n = self.kin.dof();
        &self.knot_q[self.knot_q.len() - n..]
    }

    /// A scratch; the settings were checked by [`IkSolver::new`] at construction.
    fn new_scratch(&self) -> IkScratch<'k, K> {
        let mut ik = IkSolver::with_checked_settings(self.kin, self.polish);
        ik.fix_joints(&self.fixed);
        let mut derivatives = DerivativeScratch::new(self.kin);
        derivatives.fix_joints(&self.fixed);
        IkScratch {
            ik,
            derivatives,
            point: TaskPathPoint::new(self.kin.task()),
            joint: JointPathPoint::new(self.kin.dof()),
            seed: vec![0.0; self.kin.dof()],
        }
    }

    fn push(&mut self, knot: &Knot) {
        self.knot_q.extend_from_slice(&knot.q);
        self.knot_qd.extend_from_slice(&knot.qd);
        self.knot_qdd.extend_from_slice(&knot.qdd);
    }

    /// The knot at `t`, solved from `seed`.
    fn solve_knot(
        &self,
        t: f64,
        seed: &[f64],
        sc: &mut IkScratch<'k, K>,
    ) -> Result<Knot, MotionError> {
        sc.seed.copy_from_slice(seed);
        self.solve_at(t, sc)?;
        Ok(Knot {
            t,
            q: sc.joint.q.clone(),
            qd: sc.joint.qs.clone(),
            qdd: sc.joint.qss.clone(),
        })
    }

    /// The knot at `t` continued from `from`: solved from its Taylor prediction and checked by
    /// the branch guard; an interval that fails either is solved again in halves (`depth` more
    /// times at most).
    fn advance(
        &self,
        from: &Knot,
        t: f64,
        depth: usize,
        sc: &mut IkScratch<'k, K>,
    ) -> Result<Knot, MotionError> {
        let h = t - from.t;
        let seed: Vec<f64> = (0..from.q.len())
            .map(|j| from.q[j] + h * (from.qd[j] + 0.5 * h * from.qdd[j]))
            .collect();
        let failure = match self.solve_knot(t, &seed, sc) {
            Ok(knot) => match guard(from, &knot, h) {
                Some(g) if !g.passes() => MotionError::BranchFlip {
                    t,
                    target: sc.point.value().to_vec(),
                    joint: g.joint,
                    jump: g.mismatch,
                    step: h,
                },
                _ => return Ok(knot),
            },
            Err(e) => e,
        };
        if depth == 0 || h <= 0.0 {
            return Err(failure);
        }
        let mid = self.advance(from, from.t + 0.5 * h, depth - 1, sc)?;
        self.advance(&mid, t, depth - 1, sc)
    }

    fn target(&self, point: &TaskPathPoint) -> Result<IkTarget, MotionError> {
        IkTarget::from_task_value(self.kin.task(), point.value())
            .map_err(|reason| MotionError::Dimension(reason.to_string()))
    }

    /// IK from `sc.seed` and time derivatives at `t` into `sc.joint`.
    fn solve_at(&self, t: f64, sc: &mut IkScratch<'k, K>) -> Result<(), MotionError> {
        self.motion.eval(t, &mut sc.point);
        let target = self.target(&sc.point)?;
        let n = self.kin.dof();
        match sc.ik.solve_into(&target, &sc.seed, &mut sc.joint.q) {
            Ok(_) => {}
            // Rounding stopped the polish short of POLISH_TOLERANCE, within the acceptance.
            Err(e) if e.task_error <= self.accept && e.closest.len() == n => {
                sc.joint.q.copy_from_slice(&e.closest);
            }
            Err(error) => {
                return Err(MotionError::Ik {
                    t,
                    target: sc.point.value().to_vec(),
                    error,
                });
            }
        }
        sc.joint.s = t;
        path_derivatives(self.kin, &sc.point, &mut sc.derivatives, &mut sc.joint)
            .map_err(|e| singular(t, &sc.point, e))
    }
}

/// The branch guard's verdict on one knot interval: the joint that disagrees most with the
/// integrated velocity, by how much, and what it may.
struct Guard {
    joint: usize,
    mismatch: f64,
    allowed: f64,
}

impl Guard {
    fn passes(&self) -> bool {
        self.mismatch <= self.allowed
    }
}

/// The branch guard on the interval from `a` to `b` of length `h` (see the module docs);
/// `None` for an empty interval.
fn guard(a: &Knot, b: &Knot, h: f64) -> Option<Guard> {
    if h <= 0.0 {
        return None;
    }
    let mut worst: Option<Guard> = None;
    for j in 0..a.q.len() {
        let integrated =
            a.q[j] + 0.5 * h * (a.qd[j] + b.qd[j]) + h * h * (a.qdd[j] - b.qdd[j]) / 12.0;
        let mismatch = (b.q[j] - integrated).abs();
        let step = (b.q[j] - a.q[j]).abs();
        let allowed = BRANCH_RELATIVE * step + BRANCH_ABSOLUTE;
        let ratio = mismatch / allowed;
        if worst
            .as_ref()
            .is_none_or(|w| ratio > w.mismatch / w.allowed || !mismatch.is_finite())
        {
            worst = Some(Guard {
                joint: j,
                mismatch,
                allowed,
            });
        }
    }
    worst
}

fn singular(t: f64, point: &TaskPathPoint, e: PathIkError) -> MotionError {
    match e {
        PathIkError::Singular {
            order, residual, ..
        } => MotionError::Singular {
            t,
            target: point.value().to_vec(),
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

    fn scratch(&self) -> IkScratch<'k, K> {
        self.new_scratch()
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
        let n = self.kin.dof();
        let knots = self.knot_q.len() / n;
        let k = if self.dt > 0.0 {
            ((t / self.dt).round().max(0.0) as usize).min(knots - 1)
        } else {
            0
        };
        let h = t - (k as f64 * self.dt).min(self.duration());
        let r = k * n..(k + 1) * n;
        let (q, qd, qdd) = (
            &self.knot_q[r.clone()],
            &self.knot_qd[r.clone()],
            &self.knot_qdd[r],
        );
        for j in 0..n {
            sc.seed[j] = q[j] + h * (qd[j] + 0.5 * h * qdd[j]);
        }
        self.solve_at(t, sc)?;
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
