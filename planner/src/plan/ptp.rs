//! A `planner = "ptp"` job: joint-space point-to-point moves through the kept waypoints
//! ([`crate::ptp::JointPath`]), or Cartesian straight lines between them
//! ([`crate::ptp::CartesianPtp`]) from the job's start on a branch that holds them.

use super::error::{PlanError, PlanErrorKind, grid_kind};
use super::options::PlanOptions;
use super::task::{Prepared, locate, prepare, waypoint_key};
use super::waypoints::{
    cartesian_targets, first_waypoint, joint_targets, motion_error, on_a_branch, required_cartesian,
};
use crate::Kinematics;
use crate::ik::{GridError, IkSettings, PathIkError};
use crate::io::job::Job;
use crate::limits::{JointLimits, Limits};
use crate::ptp::{CartesianPtp, CartesianPtpError, JointPath, PtpLimits};

/// Point-to-point limits per joint; every joint needs all three.
pub(super) fn ptp_limits(limits: &[JointLimits]) -> Result<Vec<PtpLimits>, PlanError> {
    limits
        .iter()
        .enumerate()
        .map(|(joint, l)| {
            let get = |v: Option<f64>, what: &str| {
                v.ok_or_else(|| {
                    PlanError::new(
                        PlanErrorKind::MissingLimit,
                        format!(
                            "joint {} has no {what} limit (give it in [limits.joint] or the robot \
                             file)",
                            joint + 1
                        ),
                    )
                    .at_key(format!("limits.joint.{what}"))
                })
            };
            Ok(PtpLimits::new(
                get(l.velocity, "velocity")?,
                get(l.acceleration, "acceleration")?,
                get(l.jerk, "jerk")?,
            ))
        })
        .collect()
}

/// The joint-space point-to-point path through the kept waypoints of a joint-space job.
pub(super) fn joint_ptp(
    job: &Job,
    prepared: &Prepared,
    limits: &Limits,
) -> Result<JointPath, PlanError> {
    let ptp = ptp_limits(&limits.joint)?;
    let targets = joint_targets(job, prepared)?;
    JointPath::through(&targets, &ptp).map_err(|e| {
        let w = prepared.kept[e.segment + 1];
        PlanError::new(
            PlanErrorKind::Invalid,
            format!(
                "the move from waypoints[{}], joint {}: {}",
                prepared.kept[e.segment],
                e.joint + 1,
                e.error
            ),
        )
        .at_key(waypoint_key(job, w))
    })
}

/// The Cartesian straight lines through the kept waypoints, from the job's start on a branch
/// that holds them; with the notes of that choice.
pub(super) fn cartesian_ptp<'k, K: Kinematics + ?Sized>(
    job: &Job,
    robot: &'k K,
    prepared: &Prepared,
    limits: &Limits,
    options: &PlanOptions,
) -> Result<(CartesianPtp<'k, K>, Vec<String>), PlanError> {
    let waypoints = cartesian_targets(job, robot, prepared)?;
    let cartesian = required_cartesian(limits, robot.task().dim())?;
    let (target, name) = first_waypoint(&waypoints, prepared);
    on_a_branch(job, robot, (&target, &name), options, |start, fixed| {
        CartesianPtp::within(
            robot,
            &waypoints,
            &cartesian,
            limits,
            start,
            fixed,
            IkSettings::default(),
        )
        .map_err(|e| ptp_error(job, prepared, e))
    })
}

/// A Cartesian point-to-point error as a [`PlanError`] at the job key of the waypoint the
/// failing line runs to.
pub(super) fn ptp_error(job: &Job, prepared: &Prepared, e: CartesianPtpError) -> PlanError {
    let segment = e.segment().unwrap_or(0);
    let last = prepared.kept.len() - 1;
    let (from, to) = (
        prepared.kept[segment.min(last)],
        prepared.kept[(segment + 1).min(last)],
    );
    if let CartesianPtpError::Ik { error, .. } = &e {
        let piece = format!("the line from waypoints[{from}] (times from its start): ");
        return motion_error(job, prepared, segment + 1, &piece, error);
    }
    let kind = match &e {
        CartesianPtpError::Unfittable { .. } | CartesianPtpError::Endless { .. } => {
            PlanErrorKind::Limits
        }
        CartesianPtpError::Geometry { error, .. } => grid_kind(error),
        CartesianPtpError::MissingLimit { .. } => PlanErrorKind::MissingLimit,
        _ => PlanErrorKind::Invalid,
    };
    // Unbounded orientation rates are the orientation's doing: name the nearer end's `rpy`.
    let key = match &e {
        CartesianPtpError::Geometry { error, .. }
            if matches!(
                **error,
                GridError::Path {
                    error: PathIkError::TaskRates { .. },
                    ..
                }
            ) =>
        {
            let end = if error.parameter() < 0.5 { from } else { to };
            format!("waypoints[{end}].rpy")
        }
        _ => waypoint_key(job, to),
    };
    PlanError::new(kind, e.describe(from, to))
        .caused_by(e)
        .at_key(key)
}

/// The joint-space point-to-point trajectory of a `ptp` job in joint space.
///
/// # Errors
/// As [`plan`](super::plan).
pub fn joint_path<K: Kinematics + ?Sized>(job: &Job, robot: &K) -> Result<JointPath, PlanError> {
    let prepared = prepare(job).map_err(|e| locate(job, e))?;
    joint_ptp(job, &prepared, &job.limits(robot)).map_err(|e| locate(job, e))
}
