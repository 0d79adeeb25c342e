//! A task-space motion mapped to the joints by inverse kinematics.

use std::cell::RefCell;

use thiserror::Error;

use super::TaskMotion;
use crate::Kinematics;
use crate::ik::{DerivativeScratch, JointPathPoint, PathIkError, path_derivatives};
use crate::ik::{IkContinuation, IkError, IkSettings, IkSolver, IkTarget};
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

/// `[x, y, z, …]` with four decimals, for messages.
fn fmt_target(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.4}")).collect();
    format!("[{}]", parts.join(", "))
}

/// Why a task motion could not be mapped to the joints.
#[derive(Debug, Clone, PartialEq, Error)]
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
    /// The motion and the robot disagree on the task, or the start has the wrong size.
    #[error("dimension mismatch: {0}")]
    Dimension(String),
}

/// Evaluation scratch, reused by every call.
#[derive(Debug)]
struct Scratch<'k, K: Kinematics + ?Sized> {
    ik: IkSolver<'k, K>,
    derivatives: DerivativeScratch,
    point: TaskPathPoint,
    joint: JointPathPoint,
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
/// (minimum-norm solutions for redundant arms).
///
/// **Branch and determinism.** At construction the motion is solved by continuation IK on a
/// grid of knots in time, from the start configuration, so the branch is the one continued
/// from the start and never flips. An evaluation at `t` seeds IK with the knot nearest to
/// `t`, so the result depends on `t` alone: the same `t` gives the same bits whatever was
/// evaluated before. An evaluation that fails (not expected once the knots solved) gives a
/// NaN state, which the independent checker reports as infeasible.
#[derive(Debug)]
pub struct IkTrajectory<'k, K: Kinematics + ?Sized, M> {
    kin: &'k K,
    motion: M,
    /// Knot spacing in time and the knots' joint configurations (row-major).
    dt: f64,
    knot_q: Vec<f64>,
    /// The task error an evaluation must meet (the settings' `task_tolerance`).
    accept: f64,
    scratch: RefCell<Scratch<'k, K>>,
}

impl<'k, K: Kinematics + ?Sized, M: TaskMotion> IkTrajectory<'k, K, M> {
    /// `motion` for `kin`, on the IK branch continued from `start`.
    ///
    /// # Errors
    /// [`MotionError`] naming the time and target where IK or a derivative solve fails.
    pub fn new(
        kin: &'k K,
        motion: M,
        start: &[f64],
        settings: IkSettings,
    ) -> Result<IkTrajectory<'k, K, M>, MotionError> {
        if motion.task() != kin.task() {
            return Err(MotionError::Dimension(format!(
                "the motion is a {} motion, the robot has a {} task",
                motion.task().as_str(),
                kin.task().as_str()
            )));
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
        let wrap_start = |error: IkError| MotionError::Ik {
            t: 0.0,
            target: Vec::new(),
            error,
        };
        let ik = IkSolver::new(kin, polish).map_err(wrap_start)?;
        let mut traj = IkTrajectory {
            kin,
            motion,
            dt,
            knot_q: Vec::with_capacity((intervals + 1) * kin.dof()),
            accept: settings.task_tolerance,
            scratch: RefCell::new(Scratch {
                ik,
                derivatives: DerivativeScratch::new(kin),
                point: TaskPathPoint::new(kin.task()),
                joint: JointPathPoint::new(kin.dof()),
            }),
        };
        let mut cont = IkContinuation::new(kin, settings, start).map_err(wrap_start)?;
        {
            let mut guard = traj.scratch.borrow_mut();
            let sc = &mut *guard;
            for k in 0..=intervals {
                let t = if k == intervals {
                    duration
                } else {
                    k as f64 * dt
                };
                traj.motion.eval(t, &mut sc.point);
                let target = traj.target(&sc.point)?;
                let q = cont.solve_next(&target).map_err(|error| MotionError::Ik {
                    t,
                    target: sc.point.value().to_vec(),
                    error,
                })?;
                traj.knot_q.extend_from_slice(q);
                // The derivatives there too, so a singular pose is an error now, not later.
                sc.joint.q.copy_from_slice(q);
                sc.joint.s = t;
                path_derivatives(kin, &sc.point, &mut sc.derivatives, &mut sc.joint)
                    .map_err(|e| singular(t, &sc.point, e))?;
            }
        }
        Ok(traj)
    }

    /// The task motion.
    pub fn motion(&self) -> &M {
        &self.motion
    }

    /// The joint configuration at the end (the last knot).
    pub fn end_configuration(&self) -> &[f64] {
        let n = self.kin.dof();
        &self.knot_q[self.knot_q.len() - n..]
    }

    fn target(&self, point: &TaskPathPoint) -> Result<IkTarget, MotionError> {
        IkTarget::from_task_value(self.kin.task(), point.value())
            .map_err(|reason| MotionError::Dimension(reason.to_string()))
    }

    /// IK and time derivatives at `t` into the scratch.
    fn solve_at(&self, t: f64, sc: &mut Scratch<'k, K>) -> Result<(), MotionError> {
        self.motion.eval(t, &mut sc.point);
        let target = self.target(&sc.point)?;
        let n = self.kin.dof();
        let knots = self.knot_q.len() / n;
        let k = if self.dt > 0.0 {
            ((t / self.dt).round().max(0.0) as usize).min(knots - 1)
        } else {
            0
        };
        let seed = &self.knot_q[k * n..(k + 1) * n];
        match sc.ik.solve_into(&target, seed, &mut sc.joint.q) {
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

impl<K: Kinematics + ?Sized, M: TaskMotion> Trajectory for IkTrajectory<'_, K, M> {
    fn duration(&self) -> f64 {
        self.motion.duration()
    }

    fn dof(&self) -> usize {
        self.kin.dof()
    }

    fn joint_state(&self, t: f64, out: &mut JointState) {
        let t = if t.is_nan() {
            0.0
        } else {
            t.clamp(0.0, self.duration())
        };
        let mut guard = self.scratch.borrow_mut();
        let sc = &mut *guard;
        if self.solve_at(t, sc).is_err() {
            for v in [&mut out.q, &mut out.qd, &mut out.qdd, &mut out.qddd] {
                v.fill(f64::NAN);
            }
            return;
        }
        let jp = &sc.joint;
        out.q.copy_from_slice(&jp.q);
        out.qd.copy_from_slice(&jp.qs);
        out.qdd.copy_from_slice(&jp.qss);
        out.qddd.copy_from_slice(&jp.qsss);
    }
}
