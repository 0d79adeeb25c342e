//! A waypoint job (`planner = "ptp"` or `"lswb"`), end to end: the waypoints prepared (module
//! `task`), the motion of the job's planner and space (modules `ptp`, `lswb`), verified, and a
//! fitted Cartesian motion over a limit slowed where it is over and verified again; what the
//! planners share: the waypoints' targets, the start configuration and the branch it continues.

use std::time::Instant;

use super::error::{PlanError, PlanErrorKind};
use super::events::{self, EventTime};
use super::lswb::{cartesian_fit, joint_lswb_motion, lswb_error};
use super::motion::Motion;
use super::options::{PlanOptions, Stage};
use super::ptp::{cartesian_ptp, joint_ptp, ptp_error};
use super::task::{Prepared, prepare, waypoint_key};
use super::{Plan, Request, Timings, derivative_order, ms, pace, preview, start, verify};
use crate::check::ViolationKind;
use crate::ik::{IkFailure, IkTarget};
use crate::io::job::{Job, PlannerKind, Space, Target};
use crate::limits::{CartesianLimits, Limits, expand_cartesian};
use crate::lswb::PieceKind;
use crate::ptp::CartesianWaypoint;
use crate::trajectory::{MotionError, SampleGrid, Trajectory};
use crate::{Kinematics, TaskKind};

/// Most rounds of slowing a fitted Cartesian motion further after its verification.
const MAX_REFITS: usize = 4;

/// A waypoint job (see the module docs): its motion, verified, a fitted Cartesian motion
/// slowed where the check finds it over a limit.
pub(super) fn plan_waypoints<'k, K: Kinematics + ?Sized>(
    request: &Request<'_, 'k, K>,
) -> Result<Plan<'k, K>, PlanError> {
    let &Request {
        job,
        robot,
        options,
        ref limits,
        started,
    } = request;
    let prepared = prepare(job)?;
    let mut notes = prepared.notes.clone();
    let mut fit = None;
    let motion = match (job.planner, job.space) {
        (PlannerKind::Ptp, Space::Joint) => Motion::JointPtp(joint_ptp(job, &prepared, limits)?),
        (PlannerKind::Ptp, Space::Cartesian) => {
            let (ptp, start_notes) = cartesian_ptp(job, robot, &prepared, limits, options)?;
            notes.extend(start_notes);
            Motion::CartesianPtp(Box::new(ptp))
        }
        (PlannerKind::Lswb, Space::Joint) => {
            let motion = joint_lswb_motion(job, &prepared, limits)?;
            notes.extend(
                motion
                    .lswb()
                    .adjustments()
                    .iter()
                    .map(|a| a.remapped(|i| prepared.kept[i]).to_string()),
            );
            Motion::JointLswb(Box::new(motion))
        }
        (PlannerKind::Lswb, Space::Cartesian) => {
            let (f, start_notes) = cartesian_fit(job, robot, &prepared, limits, options)?;
            notes.extend(start_notes);
            let traj = f.trajectory().map_err(|e| lswb_error(job, &prepared, e))?;
            fit = Some(f);
            Motion::CartesianLswb(Box::new(traj))
        }
        (PlannerKind::Pcm, _) => {
            return Err(PlanError::new(
                PlanErrorKind::Unsupported,
                "a pcm job follows its [path], not waypoints",
            )
            .at_key("planner"));
        }
    };
    let mut planning_ms = started.elapsed().as_secs_f64() * 1e3;
    if options.cancelled() {
        return Err(PlanError::cancelled());
    }
    options.report(Stage::Planning, 1.0);
    let mut motion = motion;
    preview::send(
        options,
        &motion,
        robot,
        preview::PreviewOf {
            planner: job.planner,
            events: &|| waypoint_events(job, &prepared, &motion),
            notes: &notes,
            pcm: None,
            planning_ms,
        },
    );
    pace::check_sample_count(job, &motion, robot, limits)?;
    let mut timings = Timings::default();
    let mut verified;
    let mut refits = 0;
    loop {
        let verifying = Instant::now();
        verified = verify::verify(&motion, robot, job.sample_rate, limits, options)?;
        timings.add_verification(ms(verifying), &verified);
        // A fitted Cartesian motion found over a limit by the verification: slow the pieces
        // concerned further and verify again (module `lswb::fit`, step 5).
        let fitted = fit.is_some() || matches!(motion, Motion::CartesianPtp(_));
        if verified.report.feasible || !fitted || refits >= MAX_REFITS {
            break;
        }
        let replanning = Instant::now();
        let mut tightened = false;
        for v in &verified.report.violations {
            if v.kind != ViolationKind::Limit {
                continue;
            }
            let mut ratios = [0.0; 3];
            ratios[derivative_order(&v.column).clamp(1, 3) - 1] = v.severity;
            tightened |= match (&mut motion, fit.as_mut()) {
                (Motion::CartesianPtp(p), _) => p
                    .tighten(v.time, ratios)
                    .map_err(|e| ptp_error(job, &prepared, e))?,
                (_, Some(f)) => f
                    .tighten(v.time, ratios)
                    .map_err(|e| lswb_error(job, &prepared, e))?,
                _ => false,
            };
        }
        if !tightened {
            break;
        }
        refits += 1;
        if let Some(f) = &fit {
            motion = Motion::CartesianLswb(Box::new(
                f.trajectory().map_err(|e| lswb_error(job, &prepared, e))?,
            ));
        }
        planning_ms += replanning.elapsed().as_secs_f64() * 1e3;
    }
    if let Motion::CartesianPtp(p) = &motion {
        notes.extend(p.slowed().iter().map(|l| {
            format!(
                "the line from waypoints[{}] is slowed to keep the joint limits (time factor \
                 {:.6}, velocity limit factor {:.6})",
                prepared.kept[l.segment], l.time, l.velocity
            )
        }));
    }
    if let Some(f) = &fit {
        let lswb = f.motion().lswb();
        notes.extend(
            lswb.adjustments()
                .iter()
                .map(|a| a.remapped(|i| prepared.kept[i]).to_string()),
        );
        notes.extend(f.report().slowed.iter().map(|p| {
            let w = prepared.kept[p.waypoint];
            let piece = match p.kind {
                PieceKind::Segment => format!("the segment from waypoints[{w}]"),
                PieceKind::Blend => format!("the blend at waypoints[{w}]"),
            };
            format!(
                "{piece} is slowed to keep the joint limits (time factor {:.6}, velocity limit \
                 factor {:.6})",
                p.time, p.velocity
            )
        }));
    }
    let events = waypoint_events(job, &prepared, &motion);
    Ok(Plan {
        planner: job.planner,
        duration: motion.duration(),
        motion,
        robot,
        sample_rate: job.sample_rate,
        compute_ms: started.elapsed().as_secs_f64() * 1e3,
        timings: Timings {
            planning_ms,
            ..timings
        },
        report: verified.report,
        sample_count: verified.grid_len,
        verified_rows: verified.rows,
        events,
        notes,
        pcm: None,
        samples: verified.samples,
    })
}

/// The I/O events of a waypoint motion on the job's sample grid (none when the grid cannot be
/// built: the verification reports why).
fn waypoint_events<K: Kinematics + ?Sized>(
    job: &Job,
    prepared: &Prepared,
    motion: &Motion<'_, K>,
) -> Vec<EventTime> {
    match SampleGrid::new(motion.duration(), job.sample_rate) {
        Ok(grid) => events::event_times(job, &prepared.arrivals(&motion.arrival_times()), &grid),
        Err(_) => Vec::new(),
    }
}

/// The joint targets of the kept waypoints of a joint-space job.
pub(super) fn joint_targets(job: &Job, prepared: &Prepared) -> Result<Vec<Vec<f64>>, PlanError> {
    prepared
        .kept
        .iter()
        .map(|&i| match &job.waypoints[i].target {
            Target::Joints(q) => Ok(q.clone()),
            _ => Err(PlanError::new(
                PlanErrorKind::Unsupported,
                "a Cartesian target in a joint-space job",
            )
            .at_key(waypoint_key(job, i))),
        })
        .collect()
}

/// The Cartesian targets (position, and rpy for pose robots) of the kept waypoints.
pub(super) fn cartesian_targets<K: Kinematics + ?Sized>(
    job: &Job,
    robot: &K,
    prepared: &Prepared,
) -> Result<Vec<CartesianWaypoint>, PlanError> {
    let pose = robot.task() == TaskKind::Pose;
    prepared
        .kept
        .iter()
        .map(|&i| {
            let w = &job.waypoints[i];
            let Some(position) = w.target.cartesian() else {
                return Err(PlanError::new(
                    PlanErrorKind::Unsupported,
                    "a joint target in a Cartesian job",
                )
                .at_key(waypoint_key(job, i)));
            };
            if pose && w.rpy.is_none() {
                return Err(PlanError::new(
                    PlanErrorKind::Invalid,
                    "the robot's task is a pose: give rpy = [roll, pitch, yaw]",
                )
                .at_key(format!("waypoints[{i}]")));
            }
            Ok(CartesianWaypoint {
                position,
                rpy: w.rpy,
            })
        })
        .collect()
}

/// The Cartesian limits a Cartesian planner needs.
pub(super) fn required_cartesian(
    limits: &Limits,
    dim: usize,
) -> Result<CartesianLimits, PlanError> {
    limits
        .cartesian
        .as_ref()
        .map(|c| expand_cartesian(c, dim))
        .ok_or_else(|| {
            PlanError::new(
                PlanErrorKind::MissingLimit,
                "a Cartesian planner needs Cartesian velocity, acceleration and jerk limits: \
                 give [limits.cartesian] in the job or the robot file",
            )
            .at_key("limits.cartesian")
        })
}

/// The configuration inverse kinematics starts from: `start_joints`, else the robot's `home`,
/// else the documented non-singular default ([`start::default_start`]).
fn start_configuration<K: Kinematics + ?Sized>(job: &Job, robot: &K) -> Vec<f64> {
    match (&job.start_joints, robot.home()) {
        (Some(q), _) => q.clone(),
        (None, Some(home)) => home.to_vec(),
        (None, None) => start::default_start(job, robot),
    }
}

/// A [`MotionError`] of the motion through the kept waypoints as a [`PlanError`] at the job
/// key of the waypoint the failing piece runs to; `piece` says which piece, for the message.
pub(super) fn motion_error(
    job: &Job,
    prepared: &Prepared,
    to: usize,
    piece: &str,
    e: &MotionError,
) -> PlanError {
    let kind = match e {
        MotionError::Ik { error, .. } if matches!(error.reason, IkFailure::JointLimit { .. }) => {
            PlanErrorKind::JointRange
        }
        MotionError::Ik { .. } => PlanErrorKind::Unreachable,
        MotionError::Singular { .. } => PlanErrorKind::Singular,
        MotionError::BranchFlip { .. } => PlanErrorKind::BranchFlip,
        _ => PlanErrorKind::Invalid,
    };
    let w = prepared.kept[to.min(prepared.kept.len() - 1)];
    PlanError::new(kind, format!("{piece}{e}"))
        .caused_by(e.clone())
        .at_key(waypoint_key(job, w))
}

/// The IK target of the first kept waypoint and its name (`waypoints[i]`).
pub(super) fn first_waypoint(
    targets: &[CartesianWaypoint],
    prepared: &Prepared,
) -> (IkTarget, String) {
    let w = &targets[0];
    let target = match w.rpy {
        Some(rpy) => IkTarget::pose_rpy(w.position, rpy),
        None => IkTarget::position(w.position),
    };
    (target, format!("waypoints[{}]", prepared.kept[0]))
}

/// Build a Cartesian motion from the job's start (module `start`): on the branch continued
/// from it, or — where that branch cannot hold the task inside the joint ranges — on the
/// nearest other branch of the first waypoint that can. Returns the motion and the notes.
pub(super) fn on_a_branch<K: Kinematics + ?Sized, T>(
    job: &Job,
    robot: &K,
    (target, first_name): (&IkTarget, &str),
    options: &PlanOptions,
    build: impl Fn(&[f64], &[bool]) -> Result<T, PlanError>,
) -> Result<(T, Vec<String>), PlanError> {
    let start = start_configuration(job, robot);
    let (fixed, held) = start::held_joints(job, robot, &start);
    let mut notes: Vec<String> = held.into_iter().collect();
    let first = match build(&start, &fixed) {
        Ok(t) => return Ok((t, notes)),
        Err(e)
            if matches!(
                e.kind,
                PlanErrorKind::JointRange | PlanErrorKind::BranchFlip
            ) =>
        {
            e
        }
        Err(e) => return Err(e),
    };
    let seeds = start::branch_seeds(robot, target, &start, &fixed);
    let count = seeds.len();
    for seed in seeds {
        if options.cancelled() {
            return Err(PlanError::new(
                PlanErrorKind::Cancelled,
                "planning was cancelled",
            ));
        }
        if let Ok(t) = build(&seed, &fixed) {
            let q: Vec<String> = seed.iter().map(|v| format!("{v:.4}")).collect();
            notes.push(format!(
                "the branch continued from the start configuration cannot hold the task ({}: \
                 {}); planned instead on the nearest of {count} other branches of {first_name} \
                 that can, starting at joints [{}]",
                first.key,
                first.message,
                q.join(", ")
            ));
            return Ok((t, notes));
        }
    }
    Err(first)
}
