//! Typed errors of the inverse kinematics: which target failed, by how much, and why.

use thiserror::Error;

/// Why a target was not solved.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum IkFailure {
    /// The iteration stalled at (or crept toward) a stationary point of the task error above the
    /// tolerance: the residual is orthogonal to every direction the tool can move in
    /// (`Jᵀe ≈ 0`), or the error stopped falling. The target lies outside the workspace, or
    /// (rarely) the seed led into a local minimum.
    #[error("the target is out of reach (the task error is stationary above the tolerance)")]
    OutOfReach,
    /// The target is reachable from the seed only with a joint outside its position limits:
    /// the iteration stalled against the limits, and without them it converges.
    #[error(
        "the target is reachable only with joint {} outside its limits (it would be at {value})",
        .joint + 1
    )]
    JointLimit {
        /// Index (0-based; 1-based in the message) of the joint whose limit blocks the solution
        /// (the one furthest outside).
        joint: usize,
        /// Its value in the solution found without limits.
        value: f64,
    },
    /// The iteration ran out of iterations, or stalled away from a stationary point.
    #[error("no convergence within the iteration limit")]
    NoConvergence,
    /// The target has a non-finite coordinate or a rotation that is not a rotation matrix.
    #[error("invalid target: {0}")]
    InvalidTarget(&'static str),
    /// The seed (start configuration) has a non-finite entry.
    #[error("invalid seed: {0}")]
    InvalidSeed(&'static str),
    /// The seed, or a task vector, has the wrong length.
    #[error("expected {expected} values, got {got}")]
    DimensionMismatch {
        /// The length required.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A joint's position limits are not finite-or-absent with lower ≤ upper.
    #[error(
        "joint {} has invalid position limits (lower must not exceed upper)",
        .joint + 1
    )]
    InvalidLimits {
        /// Index of the joint (0-based; 1-based in the message).
        joint: usize,
    },
    /// A setting is out of its domain.
    #[error("invalid setting `{name}`: {requirement}")]
    InvalidSettings {
        /// The field of [`IkSettings`](super::IkSettings).
        name: &'static str,
        /// What it must satisfy.
        requirement: &'static str,
    },
}

/// A target that was not solved. Never carries a solution: a configuration is only ever
/// returned as `Ok` after its forward kinematics has met the tolerance within the joint limits.
#[derive(Debug, Clone, PartialEq, Error)]
#[error(
    "inverse kinematics failed for target {target}: {reason} (task error {task_error:.3e} after {iterations} iterations)"
)]
pub struct IkError {
    /// Index of the target (0 for a single solve; the position in the slice for a path).
    pub target: usize,
    /// Why it failed.
    pub reason: IkFailure,
    /// The remaining task error at [`closest`](Self::closest) (infinite when the input was
    /// invalid and nothing was evaluated).
    pub task_error: f64,
    /// Newton iterations spent.
    pub iterations: usize,
    /// The configuration with the smallest task error reached, within the joint limits (empty
    /// when the input was invalid). For diagnosis only: it is not a solution.
    pub closest: Vec<f64>,
}

impl IkError {
    /// An error for invalid input (nothing evaluated).
    pub(crate) fn invalid(target: usize, reason: IkFailure) -> IkError {
        IkError {
            target,
            reason,
            task_error: f64::INFINITY,
            iterations: 0,
            closest: Vec::new(),
        }
    }
}
