//! Planning a job end to end: job → trajectory → samples → independent check → events.
//!
//! This is what `trajtui plan` runs. Planners that have not landed yet are reported as such,
//! never silently replaced by another.

use std::fmt;
use std::time::Instant;

use crate::check::{CheckOptions, CheckReport, check};
use crate::ik::IkSettings;
use crate::io::csv::SampleTable;
use crate::io::job::{EventAt, Job, PlannerKind, Space, Target};
use crate::limits::{CartesianLimits, Limits, expand_cartesian};
use crate::lswb::{
    CartesianLswb, JointFit, JointLswb, LswbError, LswbOptions, LswbWaypoint, PieceKind,
    plan_cartesian,
};
use crate::ptp::{CartesianPtp, CartesianPtpError, CartesianWaypoint};
use crate::ptp::{JointMoveError, JointPath, PtpLimits};
use crate::trajectory::IkTrajectory;
use crate::trajectory::Trajectory;
use crate::trajectory::{SampleError, Samples, sample};
use crate::{JointLimits, Kinematics};

/// A planned, sampled and checked job.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Which planner ran.
    pub planner: PlannerKind,
    /// Duration of the trajectory, s.
    pub duration: f64,
    /// Planning time (trajectory, sampling and check), ms.
    pub compute_ms: f64,
    /// The samples.
    pub samples: Samples,
    /// The independent check of the samples against the job's limits.
    pub report: CheckReport,
    /// The job's I/O events with their times and sample indices.
    pub events: Vec<EventTime>,
    /// What the planner changed in the task to make it plannable, one sentence each (LSwB:
    /// waypoint adjustments of Sec. 4.3, pieces slowed to keep the joint limits).
    pub notes: Vec<String>,
}

/// When an I/O event fires in the planned trajectory.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EventTime {
    /// Event name.
    pub name: String,
    /// Its waypoint (1-based).
    pub waypoint: usize,
    /// Time, s.
    pub time: f64,
    /// Index of the sample at or just after that time.
    pub sample: usize,
}

/// Why a job could not be planned.
#[derive(Debug)]
pub enum PlanError {
    /// The job asks for a planner (or space) that is not available yet.
    Unsupported(String),
    /// A joint has no velocity, acceleration or jerk limit.
    MissingLimit {
        /// Joint, 0-based.
        joint: usize,
        /// Which limit.
        what: &'static str,
    },
    /// A point-to-point move failed.
    Move(JointMoveError),
    /// A Cartesian point-to-point motion failed.
    Cartesian(Box<CartesianPtpError>),
    /// A linear-segments-with-blends motion could not be planned.
    Lswb(Box<LswbError>),
    /// Sampling failed.
    Sample(SampleError),
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanError::Unsupported(what) => write!(f, "{what} is not available yet"),
            PlanError::MissingLimit { joint, what } => {
                write!(
                    f,
                    "joint {} has no {what} limit (give it in [limits.joint] or the robot file)",
                    joint + 1
                )
            }
            PlanError::Move(e) => write!(f, "{e}"),
            PlanError::Cartesian(e) => write!(f, "{e}"),
            PlanError::Lswb(e) => write!(f, "{e}"),
            PlanError::Sample(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for PlanError {}

/// The job's Cartesian limits expanded to one value per task axis (the job's own, or for a
/// Cartesian job the robot file's defaults; see [`Job::limits`]).
pub fn cartesian_limits<K: Kinematics + ?Sized>(job: &Job, robot: &K) -> Option<CartesianLimits> {
    let dim = robot.task().dim();
    job.limits(robot)
        .cartesian
        .map(|c| expand_cartesian(&c, dim))
}

/// The limits a job's trajectory is checked against ([`Job::limits`]).
pub fn check_limits<K: Kinematics + ?Sized>(job: &Job, robot: &K) -> Limits {
    job.limits(robot)
}

/// The joint-space point-to-point trajectory of a `ptp` job in joint space: synchronised moves
/// through its joint waypoints with its effective joint limits.
pub fn joint_path<K: Kinematics + ?Sized>(job: &Job, robot: &K) -> Result<JointPath, PlanError> {
    let limits = ptp_limits(&job.effective_joint_limits(robot.joint_limits()))?;
    let waypoints: Vec<Vec<f64>> = job
        .waypoints
        .iter()
        .map(|w| match &w.target {
            Target::Joints(q) => Ok(q.clone()),
            _ => Err(PlanError::Unsupported(
                "a Cartesian waypoint in a joint-space job".into(),
            )),
        })
        .collect::<Result<_, _>>()?;
    JointPath::through(&waypoints, &limits).map_err(PlanError::Move)
}

/// The Cartesian point-to-point motion of a `ptp` job in Cartesian space: straight lines
/// through its waypoints with its Cartesian limits, IK from its start configuration.
pub fn cartesian_path<'k, K: Kinematics + ?Sized>(
    job: &Job,
    robot: &'k K,
) -> Result<CartesianPtp<'k, K>, PlanError> {
    let waypoints: Vec<CartesianWaypoint> = job
        .waypoints
        .iter()
        .map(|w| match w.target.cartesian() {
            Some(position) => Ok(CartesianWaypoint {
                position,
                rpy: w.rpy,
            }),
            None => Err(PlanError::Unsupported(
                "a joint waypoint in a Cartesian job".into(),
            )),
        })
        .collect::<Result<_, _>>()?;
    let limits = cartesian_limits(job, robot).ok_or_else(|| {
        PlanError::Cartesian(Box::new(CartesianPtpError::MissingLimit {
            what: "velocity",
        }))
    })?;
    let start = job.start_configuration(robot.joint_limits());
    CartesianPtp::through(robot, &waypoints, &limits, &start, IkSettings::default())
        .map_err(|e| PlanError::Cartesian(Box::new(e)))
}

/// The LSwB waypoints of a Cartesian job: position (and roll-pitch-yaw for pose robots), blend
/// radius and transition of each.
fn cartesian_lswb_waypoints<K: Kinematics + ?Sized>(
    job: &Job,
    robot: &K,
) -> Result<Vec<LswbWaypoint>, PlanError> {
    let pose = robot.task() == crate::TaskKind::Pose;
    job.waypoints
        .iter()
        .map(|w| {
            let Some(position) = w.target.cartesian() else {
                return Err(PlanError::Unsupported(
                    "a joint waypoint in a Cartesian job".into(),
                ));
            };
            let mut point = position.to_vec();
            if pose {
                // Job::validate requires rpy on pose robots; a missing one is reported here
                // rather than planned with a made-up orientation.
                let Some(rpy) = w.rpy else {
                    return Err(PlanError::Unsupported(
                        "a pose robot's waypoint without rpy".into(),
                    ));
                };
                point.extend_from_slice(&rpy);
            }
            Ok(LswbWaypoint::new(point, w.blend, w.transition))
        })
        .collect()
}

/// The Cartesian LSwB motion of an `lswb` job in Cartesian space (thesis Sec. 4.3): segments
/// and blends through its waypoints with its Cartesian limits, mapped to the joints by IK from
/// its start configuration, with pieces slowed where the joint limits require it
/// ([`crate::lswb::plan_cartesian`]). Also returns how it was fitted into the joint limits; the
/// times it passes the waypoints are `traj.motion().lswb().arrival_times()`.
pub fn cartesian_lswb<'k, K: Kinematics + ?Sized>(
    job: &Job,
    robot: &'k K,
) -> Result<(IkTrajectory<'k, K, CartesianLswb>, JointFit), PlanError> {
    let waypoints = cartesian_lswb_waypoints(job, robot)?;
    let limits = cartesian_limits(job, robot).ok_or_else(|| {
        PlanError::Lswb(Box::new(LswbError::InvalidLimit {
            axis: 0,
            what: "velocity",
            value: f64::NAN,
        }))
    })?;
    let joint = job.effective_joint_limits(robot.joint_limits());
    let start = job.start_configuration(robot.joint_limits());
    plan_cartesian(
        robot,
        &waypoints,
        &limits,
        &joint,
        &start,
        IkSettings::default(),
        &LswbOptions::default(),
    )
    .map_err(|e| PlanError::Lswb(Box::new(e)))
}

/// The joint-space LSwB motion of an `lswb` job in joint space (Sec. 4.4): segments and blends
/// through its joint waypoints with its effective joint limits.
pub fn joint_lswb<K: Kinematics + ?Sized>(job: &Job, robot: &K) -> Result<JointLswb, PlanError> {
    let limits = job.effective_joint_limits(robot.joint_limits());
    // Every joint needs all three limits (reported by joint as for ptp).
    ptp_limits(&limits)?;
    let waypoints: Vec<LswbWaypoint> = job
        .waypoints
        .iter()
        .map(|w| match &w.target {
            Target::Joints(q) => Ok(LswbWaypoint::new(q.clone(), w.blend, w.transition)),
            _ => Err(PlanError::Unsupported(
                "a Cartesian waypoint in a joint-space job".into(),
            )),
        })
        .collect::<Result<_, _>>()?;
    JointLswb::plan(&waypoints, &limits).map_err(|e| PlanError::Lswb(Box::new(e)))
}

/// Plan a job that [`Job::validate`] accepted for `robot`.
pub fn plan<K: Kinematics + ?Sized>(job: &Job, robot: &K) -> Result<Plan, PlanError> {
    let started = Instant::now();
    let count = job.waypoints.len();
    let mut notes = Vec::new();
    let (traj, arrivals): (Box<dyn Trajectory + '_>, Vec<f64>) = match (job.planner, job.space) {
        (PlannerKind::Ptp, Space::Joint) => {
            let path = joint_path(job, robot)?;
            let arrivals = (0..count).map(|k| path.arrival_time(k)).collect();
            (Box::new(path), arrivals)
        }
        (PlannerKind::Ptp, Space::Cartesian) => {
            let path = cartesian_path(job, robot)?;
            let arrivals = (0..count).map(|k| path.arrival_time(k)).collect();
            (Box::new(path), arrivals)
        }
        (PlannerKind::Lswb, Space::Cartesian) => {
            let (traj, fit) = cartesian_lswb(job, robot)?;
            let lswb = traj.motion().lswb();
            notes.extend(lswb.adjustments().iter().map(ToString::to_string));
            notes.extend(fit.slowed.iter().map(|p| {
                let piece = match p.kind {
                    PieceKind::Segment => format!("the segment from waypoint {}", p.waypoint + 1),
                    PieceKind::Blend => format!("the blend at waypoint {}", p.waypoint + 1),
                };
                format!(
                    "{piece} is slowed to keep the joint limits (time factor {:.4}, velocity \
                     limit factor {:.4})",
                    p.time, p.velocity
                )
            }));
            let arrivals = lswb.arrival_times().to_vec();
            (Box::new(traj), arrivals)
        }
        (PlannerKind::Lswb, Space::Joint) => {
            let motion = joint_lswb(job, robot)?;
            notes.extend(motion.lswb().adjustments().iter().map(ToString::to_string));
            let arrivals = motion.lswb().arrival_times().to_vec();
            (Box::new(motion), arrivals)
        }
        (planner, space) => {
            let space = Space::ALL
                .iter()
                .find(|(_, s)| *s == space)
                .map_or("?", |(name, _)| *name);
            return Err(PlanError::Unsupported(format!(
                "planner \"{}\" in {space} space",
                planner.as_str()
            )));
        }
    };
    let samples = sample(&traj, robot, job.sample_rate).map_err(PlanError::Sample)?;
    let table = SampleTable::from_samples(&samples);
    let report = check(&table, &check_limits(job, robot), &CheckOptions::default());
    let events = event_times(job, &arrivals, &samples);
    Ok(Plan {
        planner: job.planner,
        duration: traj.duration(),
        compute_ms: started.elapsed().as_secs_f64() * 1e3,
        samples,
        report,
        events,
        notes,
    })
}

/// Point-to-point limits per joint; every joint needs all three.
fn ptp_limits(limits: &[JointLimits]) -> Result<Vec<PtpLimits>, PlanError> {
    limits
        .iter()
        .enumerate()
        .map(|(joint, l)| {
            let get = |v: Option<f64>, what| v.ok_or(PlanError::MissingLimit { joint, what });
            Ok(PtpLimits::new(
                get(l.velocity, "velocity")?,
                get(l.acceleration, "acceleration")?,
                get(l.jerk, "jerk")?,
            ))
        })
        .collect()
}

/// Times of the job's events: on arrival at a waypoint (`arrivals[k]`), or at a fraction of
/// the duration of the segment leaving it.
fn event_times(job: &Job, arrivals: &[f64], samples: &Samples) -> Vec<EventTime> {
    let waypoints = job.waypoints.len();
    let times = samples.times();
    let mut out = Vec::new();
    for (k, w) in job.waypoints.iter().enumerate() {
        for e in &w.events {
            let time = match e.at {
                EventAt::Arrival => arrivals[k],
                EventAt::Fraction(f) if k + 1 < waypoints => {
                    arrivals[k] + f * (arrivals[k + 1] - arrivals[k])
                }
                EventAt::Fraction(_) => arrivals[k],
            };
            let sample = times
                .partition_point(|&t| t < time)
                .min(times.len().saturating_sub(1));
            out.push(EventTime {
                name: e.name.clone(),
                waypoint: k + 1,
                time,
                sample,
            });
        }
    }
    out.sort_by(|a, b| a.time.total_cmp(&b.time));
    out
}
