//! A `planner = "lswb"` job: linear segments with blends through the kept waypoints, in joint
//! space ([`crate::lswb::JointLswb`]) or in Cartesian space fitted into the joint limits
//! ([`crate::lswb::CartesianFit`]), from the job's start on a branch that holds the task.

use super::error::{PlanError, PlanErrorKind, grid_kind};
use super::options::PlanOptions;
use super::ptp::ptp_limits;
use super::task::{Prepared, locate, prepare, waypoint_key};
use super::waypoints::{
    cartesian_targets, first_waypoint, joint_targets, motion_error, on_a_branch, required_cartesian,
};
use crate::Kinematics;
use crate::ik::{GridError, IkSettings, PathIkError};
use crate::io::job::Job;
use crate::limits::Limits;
use crate::lswb::{
    CartesianFit, CartesianLswb, JointFit, JointLswb, LswbError, LswbOptions, LswbWaypoint,
};
use crate::trajectory::IkTrajectory;

/// The LSwB waypoints of the kept job waypoints: coordinates, blend radius (the largest of a
/// merged group, as LSwB's own check keeps) and transition.
fn lswb_waypoints(job: &Job, prepared: &Prepared, points: Vec<Vec<f64>>) -> Vec<LswbWaypoint> {
    let mut radius = vec![0.0f64; prepared.kept.len()];
    for (i, &k) in prepared.merged_into.iter().enumerate() {
        radius[k] = radius[k].max(job.waypoints[i].blend);
    }
    points
        .into_iter()
        .zip(&prepared.kept)
        .enumerate()
        .map(|(k, (p, &i))| LswbWaypoint::new(p, radius[k], job.waypoints[i].transition))
        .collect()
}

pub(super) fn lswb_error(job: &Job, prepared: &Prepared, e: LswbError) -> PlanError {
    if let LswbError::Ik(m) = &e {
        // The time of the failure is not a waypoint; the last waypoint names the motion.
        return motion_error(job, prepared, prepared.kept.len() - 1, "", m);
    }
    let job_index = |i: usize| prepared.kept.get(i).copied().unwrap_or(i);
    let key = e.waypoint().map_or_else(
        || "waypoints".to_string(),
        |w| {
            if is_gimbal_lock(&e) {
                format!("waypoints[{}].rpy", job_index(w))
            } else {
                waypoint_key(job, job_index(w))
            }
        },
    );
    let e = e.remapped(job_index);
    let kind = match &e {
        LswbError::InvalidLimit { .. } | LswbError::LimitCount { .. } => {
            PlanErrorKind::MissingLimit
        }
        LswbError::AllCoincident(_) => PlanErrorKind::Coincident,
        LswbError::Unfittable { .. } | LswbError::Endless { .. } => PlanErrorKind::Limits,
        LswbError::Geometry { error, .. } => grid_kind(error),
        _ => PlanErrorKind::Invalid,
    };
    PlanError::new(kind, e.to_string()).caused_by(e).at_key(key)
}

/// An LSwB failure at unbounded orientation rates (pitch = ±π/2).
fn is_gimbal_lock(e: &LswbError) -> bool {
    matches!(
        e,
        LswbError::Geometry { error, .. }
            if matches!(
                **error,
                GridError::Path {
                    error: PathIkError::TaskRates { .. },
                    ..
                }
            )
    )
}

/// The joint-space LSwB motion through the kept waypoints of a joint-space job.
pub(super) fn joint_lswb_motion(
    job: &Job,
    prepared: &Prepared,
    limits: &Limits,
) -> Result<JointLswb, PlanError> {
    // Every joint needs all three limits (reported by joint as for ptp).
    ptp_limits(&limits.joint)?;
    let waypoints = lswb_waypoints(job, prepared, joint_targets(job, prepared)?);
    JointLswb::plan(&waypoints, &limits.joint).map_err(|e| lswb_error(job, prepared, e))
}

/// The Cartesian LSwB motion through the kept waypoints, fitted into the joint limits, from the
/// job's start on a branch that holds it; with the notes of that choice.
pub(super) fn cartesian_fit<'k, K: Kinematics + ?Sized>(
    job: &Job,
    robot: &'k K,
    prepared: &Prepared,
    limits: &Limits,
    options: &PlanOptions,
) -> Result<(CartesianFit<'k, K>, Vec<String>), PlanError> {
    let targets = cartesian_targets(job, robot, prepared)?;
    let points = targets
        .iter()
        .map(|w| {
            let mut p = w.position.to_vec();
            if let Some(rpy) = w.rpy {
                p.extend_from_slice(&rpy);
            }
            p
        })
        .collect();
    let (target, name) = first_waypoint(&targets, prepared);
    let waypoints = lswb_waypoints(job, prepared, points);
    let cartesian = required_cartesian(limits, robot.task().dim())?;
    on_a_branch(job, robot, (&target, &name), options, |start, fixed| {
        CartesianFit::new(
            robot,
            &waypoints,
            &cartesian,
            limits,
            start,
            fixed,
            IkSettings::default(),
            &LswbOptions::default(),
        )
        .map_err(|e| lswb_error(job, prepared, e))
    })
}

/// The Cartesian LSwB motion of an `lswb` job in Cartesian space, with how it was fitted into
/// the joint limits.
///
/// # Errors
/// As [`plan`](super::plan).
pub fn cartesian_lswb<'k, K: Kinematics + ?Sized>(
    job: &Job,
    robot: &'k K,
) -> Result<(IkTrajectory<'k, K, CartesianLswb>, JointFit), PlanError> {
    let prepared = prepare(job).map_err(|e| locate(job, e))?;
    let (fit, _) = cartesian_fit(
        job,
        robot,
        &prepared,
        &job.limits(robot),
        &PlanOptions::default(),
    )
    .map_err(|e| locate(job, e))?;
    let traj = fit
        .trajectory()
        .map_err(|e| locate(job, lswb_error(job, &prepared, e)))?;
    Ok((traj, fit.report()))
}
