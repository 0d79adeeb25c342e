//! Joint-space path derivatives: `q(s)` along a task path by continuation IK, and `q_s`,
//! `q_ss`, `q_sss` from the kinematic tensors — never by differencing `q` (thesis Sec. 5.2,
//! (5.5)–(5.8) and their derivatives).
//!
//! Differentiating the path constraint `R(q(s)) = P(s)` (5.5) with respect to `s`:
//!
//! * `J q_s = P_s` (5.8);
//! * `J q_ss = P_ss − H(q_s, q_s)`;
//! * `J q_sss = P_sss − 3 H(q_ss, q_s) − T(q_s, q_s, q_s)`,
//!
//! with the task Jacobian `J`, second- and third-derivative tensors `H`, `T` of the robot.
//! The three systems share `J`, factorised once. For a redundant arm (n > m) each is solved
//! by the pseudo-inverse (minimum-norm solution, thesis App. B). A system the Jacobian cannot
//! satisfy (a singular pose where the path asks for a task velocity the arm cannot make) is
//! an error naming the path parameter, never a silently wrong derivative.

use thiserror::Error;

use crate::ik::pseudo_inverse::{Damping, PseudoInverse};
use crate::ik::{IkContinuation, IkError, IkSettings, IkTarget};
use crate::path::{Path, TaskPath, TaskPathPoint};
use crate::{Kinematics, TaskDerivatives};

/// Largest relative residual `‖J x − b‖ / ‖b‖` accepted from a derivative solve. Regular
/// poses solve to rounding (≈ 1e-15 relative); above this the system is singular.
pub const SOLVE_RESIDUAL_TOLERANCE: f64 = 1e-7;

/// The joint configuration at a path parameter and its first three `s`-derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct JointPathPoint {
    /// The path parameter `s`.
    pub s: f64,
    /// `q(s)`.
    pub q: Vec<f64>,
    /// `q_s`.
    pub qs: Vec<f64>,
    /// `q_ss`.
    pub qss: Vec<f64>,
    /// `q_sss`.
    pub qsss: Vec<f64>,
}

impl JointPathPoint {
    /// A zero point for `n` joints.
    pub fn new(n: usize) -> JointPathPoint {
        JointPathPoint {
            s: 0.0,
            q: vec![0.0; n],
            qs: vec![0.0; n],
            qss: vec![0.0; n],
            qsss: vec![0.0; n],
        }
    }
}

/// Why joint-space path derivatives could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PathIkError {
    /// The inverse kinematics failed at a path point.
    #[error(
        "at path parameter s = {s}: no joint configuration reaches the path: {} (task error {:.3e} m/rad after {} iterations)",
        .error.reason,
        .error.task_error,
        .error.iterations
    )]
    Ik {
        /// The path parameter.
        s: f64,
        /// The IK error (its `target` is the index into the grid).
        error: IkError,
    },
    /// The Jacobian cannot produce the derivative the path asks for (a singular pose).
    #[error(
        "at path parameter s = {s}: the arm is singular there; the order-{order} path derivative cannot be followed (relative residual {residual:.2e})"
    )]
    Singular {
        /// The path parameter.
        s: f64,
        /// Derivative order 1, 2 or 3.
        order: usize,
        /// `‖J x − b‖ / ‖b‖` of the best (minimum-norm least-squares) solution.
        residual: f64,
    },
    /// The path's own derivatives are not finite at `s`: for a pose task, the orientation
    /// passes pitch = ±π/2, where roll and yaw are not functions of the rotation and their rates
    /// are unbounded.
    #[error(
        "at path parameter s = {s}: the task's rates are unbounded there (gimbal lock: the orientation reaches pitch = ±90°, where the roll and yaw rates the limits bound have no bound; keep the pitch off ±90°)"
    )]
    TaskRates {
        /// The path parameter.
        s: f64,
    },
    /// The path and the robot have different task dimensions, or the start has the wrong
    /// number of joints.
    #[error("dimension mismatch: {0}")]
    Dimension(String),
    /// A grid value is not finite.
    #[error("grid value {index} is not finite ({s})")]
    BadGrid {
        /// Index into the grid.
        index: usize,
        /// The value.
        s: f64,
    },
}

/// Scratch of [`path_derivatives`]: the kinematic derivatives to order 3 and the
/// factorisation of the Jacobian, allocated once per robot.
#[derive(Debug, Clone)]
pub struct DerivativeScratch {
    derivatives: TaskDerivatives,
    pinv: PseudoInverse,
    rhs: Vec<f64>,
    /// Joints held at their value ([`DerivativeScratch::fix_joints`]) and the Jacobian with
    /// their columns zeroed.
    fixed: Vec<bool>,
    jac: Vec<f64>,
}

impl DerivativeScratch {
    /// Scratch for `kin`.
    pub fn new<K: Kinematics + ?Sized>(kin: &K) -> DerivativeScratch {
        DerivativeScratch {
            derivatives: TaskDerivatives::for_robot(kin, 3),
            pinv: PseudoInverse::new(kin.dof()),
            rhs: vec![0.0; kin.task().dim()],
            fixed: vec![false; kin.dof()],
            jac: vec![0.0; kin.task().dim() * kin.dof()],
        }
    }

    /// The Jacobian of the last [`path_derivatives`] call (the columns of held joints zeroed),
    /// row-major m×n.
    pub(crate) fn last_jacobian(&self) -> &[f64] {
        jacobian(&self.fixed, &self.jac, &self.derivatives)
    }

    /// Hold the joints whose entry of `fixed` is `true`: their derivatives are zero and the
    /// other joints follow the path alone (the extended task of a redundant arm with n − m
    /// joints held, which makes every system square and its solution unique).
    ///
    /// # Panics
    /// If `fixed` does not have one entry per joint.
    pub fn fix_joints(&mut self, fixed: &[bool]) {
        assert_eq!(fixed.len(), self.fixed.len(), "one entry per joint");
        self.fixed.copy_from_slice(fixed);
    }
}

/// The Jacobian the systems are solved with: the task Jacobian, or with held joints the copy
/// whose columns of those joints are zeroed.
fn jacobian<'a>(fixed: &[bool], jac: &'a [f64], derivatives: &'a TaskDerivatives) -> &'a [f64] {
    if fixed.iter().any(|&f| f) {
        jac
    } else {
        derivatives.jacobian_rows()
    }
}

/// Solve with the factorised Jacobian and verify the residual; `order` names the system.
fn solve_checked(
    scratch: &mut DerivativeScratch,
    s: f64,
    order: usize,
    x: &mut [f64],
) -> Result<(), PathIkError> {
    let jac = jacobian(&scratch.fixed, &scratch.jac, &scratch.derivatives);
    scratch.pinv.apply(jac, &scratch.rhs, x);
    let n = x.len();
    let (mut res2, mut rhs2) = (0.0, 0.0);
    for (i, &b) in scratch.rhs.iter().enumerate() {
        let row = &jac[i * n..(i + 1) * n];
        let jx: f64 = row.iter().zip(x.iter()).map(|(a, b)| a * b).sum();
        res2 += (jx - b) * (jx - b);
        rhs2 += b * b;
    }
    let residual = if rhs2 > 0.0 {
        (res2 / rhs2).sqrt()
    } else {
        res2.sqrt()
    };
    if residual > SOLVE_RESIDUAL_TOLERANCE || x.iter().any(|v| !v.is_finite()) {
        return Err(PathIkError::Singular { s, order, residual });
    }
    Ok(())
}

/// `q_s`, `q_ss`, `q_sss` at the configuration `out.q` (which solves the path point) from
/// the path derivatives in `point` (see the module documentation for the equations).
///
/// Allocates nothing. `out.s` is used for error messages only.
///
/// # Errors
/// [`PathIkError::Singular`] when a system has no exact solution (singular pose).
///
/// # Panics
/// If `out`, `point` or `scratch` are sized for another robot.
pub fn path_derivatives<K: Kinematics + ?Sized>(
    kin: &K,
    point: &TaskPathPoint,
    scratch: &mut DerivativeScratch,
    out: &mut JointPathPoint,
) -> Result<(), PathIkError> {
    let m = kin.task().dim();
    let n = kin.dof();
    assert!(
        point.dim() == m && out.q.len() == n && scratch.rhs.len() == m,
        "path_derivatives: buffers sized for another robot"
    );
    kin.evaluate(&out.q, &mut scratch.derivatives);
    // Exact solves: no damping, the Cholesky shortcut whenever the Gram matrix is regular.
    let exact = Damping {
        threshold: 0.0,
        lambda2: 0.0,
        always_svd: false,
    };
    if scratch.fixed.iter().any(|&f| f) {
        scratch
            .jac
            .copy_from_slice(scratch.derivatives.jacobian_rows());
        for (c, _) in scratch.fixed.iter().enumerate().filter(|(_, f)| **f) {
            for r in 0..m {
                scratch.jac[r * n + c] = 0.0;
            }
        }
    }
    let jac = jacobian(&scratch.fixed, &scratch.jac, &scratch.derivatives);
    scratch.pinv.factor(jac, m, n, exact);
    let s = out.s;
    // J q_s = P_s, (5.8).
    scratch.rhs.copy_from_slice(point.d1());
    solve_checked(scratch, s, 1, &mut out.qs)?;
    // J q_ss = P_ss − H(q_s, q_s).
    for i in 0..m {
        scratch.rhs[i] = point.d2()[i] - scratch.derivatives.hessian_form(i, &out.qs, &out.qs);
    }
    solve_checked(scratch, s, 2, &mut out.qss)?;
    // J q_sss = P_sss − 3 H(q_ss, q_s) − T(q_s, q_s, q_s).
    for i in 0..m {
        let d = &scratch.derivatives;
        scratch.rhs[i] =
            point.d3()[i] - 3.0 * d.hessian_form(i, &out.qss, &out.qs) - d.third_form(i, &out.qs);
    }
    solve_checked(scratch, s, 3, &mut out.qsss)
}

/// `q(s)` by continuation IK from `start` over the `grid` of path parameters (in the order
/// given, each solve seeded from the last), with `q_s`, `q_ss`, `q_sss` at every point.
///
/// # Errors
/// [`PathIkError::Ik`] naming the first `s` whose IK fails, [`PathIkError::Singular`] where
/// the derivatives cannot be followed, [`PathIkError::Dimension`] for mismatched sizes.
pub fn solve_along<K: Kinematics + ?Sized, P: Path>(
    kin: &K,
    path: &TaskPath<P>,
    grid: &[f64],
    start: &[f64],
    settings: IkSettings,
) -> Result<Vec<JointPathPoint>, PathIkError> {
    let (n, task) = (kin.dof(), kin.task());
    if path.kind() != task {
        return Err(PathIkError::Dimension(format!(
            "the path is a {} path, the robot has a {} task",
            path.kind().as_str(),
            task.as_str()
        )));
    }
    if let Some((index, &s)) = grid.iter().enumerate().find(|(_, s)| !s.is_finite()) {
        return Err(PathIkError::BadGrid { index, s });
    }
    let ik_error = |s: f64, error: IkError| PathIkError::Ik { s, error };
    let mut ik = IkContinuation::new(kin, settings, start).map_err(|e| ik_error(0.0, e))?;
    let mut scratch = DerivativeScratch::new(kin);
    let mut point = TaskPathPoint::new(task);
    let mut out = Vec::with_capacity(grid.len());
    for &s in grid {
        path.eval(s, &mut point);
        let target = IkTarget::from_task_value(task, point.value())
            .map_err(|reason| PathIkError::Dimension(reason.to_string()))?;
        let mut jp = JointPathPoint::new(n);
        jp.s = s;
        jp.q.copy_from_slice(ik.solve_next(&target).map_err(|e| ik_error(s, e))?);
        path_derivatives(kin, &point, &mut scratch, &mut jp)?;
        out.push(jp);
    }
    Ok(out)
}
