//! Planning a job end to end: job → trajectory → samples → independent check → events.
//!
//! This is what `trajtui plan` runs. Planners that have not landed yet are reported as such,
//! never silently replaced by another.

use std::fmt;
use std::time::Instant;

use crate::check::{CheckLimits, CheckOptions, CheckReport, check};
use crate::export::SampleTable;
use crate::job::{EventAt, Job, PlannerKind, Space, Target};
use crate::kinematics::description::CartesianLimits;
use crate::ptp::{JointMoveError, JointPath, PtpLimits};
use crate::sampling::{SampleError, Samples, sample};
use crate::trajectory::Trajectory;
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
            PlanError::Sample(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for PlanError {}

/// The job's Cartesian limits in the form the checker takes.
pub fn cartesian_limits(job: &Job, task_dim: usize) -> Option<CartesianLimits> {
    job.cartesian.as_ref().map(|c| CartesianLimits {
        velocity: c.velocity.as_ref().map(|v| v.expand(task_dim)),
        acceleration: c.acceleration.as_ref().map(|v| v.expand(task_dim)),
        jerk: c.jerk.as_ref().map(|v| v.expand(task_dim)),
        norm: c.norm,
    })
}

/// The limits a job's trajectory is checked against: its effective joint limits and its
/// Cartesian limits.
pub fn check_limits<K: Kinematics + ?Sized>(job: &Job, robot: &K) -> CheckLimits {
    let cartesian = cartesian_limits(job, robot.task().dim());
    let joint: Vec<JointLimits> = job.effective_joint_limits(robot.joint_limits());
    CheckLimits {
        joint: joint.iter().map(Into::into).collect(),
        ..CheckLimits::from_robot(robot, cartesian.as_ref())
    }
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

/// Plan a job that [`Job::validate`] accepted for `robot`.
pub fn plan<K: Kinematics + ?Sized>(job: &Job, robot: &K) -> Result<Plan, PlanError> {
    let started = Instant::now();
    let path = match (job.planner, job.space) {
        (PlannerKind::Ptp, Space::Joint) => joint_path(job, robot)?,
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
    let samples = sample(&path, robot, job.sample_rate).map_err(PlanError::Sample)?;
    let table = SampleTable::from_samples(&samples);
    let report = check(&table, &check_limits(job, robot), &CheckOptions::default());
    let events = event_times(job, &path, &samples);
    Ok(Plan {
        planner: job.planner,
        duration: path.duration(),
        compute_ms: started.elapsed().as_secs_f64() * 1e3,
        samples,
        report,
        events,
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

/// Times of the job's events: on arrival at a waypoint, or at a fraction of the duration of
/// the segment leaving it.
fn event_times(job: &Job, path: &JointPath, samples: &Samples) -> Vec<EventTime> {
    let waypoints = job.waypoints.len();
    let times = samples.times();
    let mut out = Vec::new();
    for (k, w) in job.waypoints.iter().enumerate() {
        for e in &w.events {
            let time = match e.at {
                EventAt::Arrival => path.arrival_time(k),
                EventAt::Fraction(f) if k + 1 < waypoints => {
                    let start = path.arrival_time(k);
                    start + f * (path.arrival_time(k + 1) - start)
                }
                EventAt::Fraction(_) => path.arrival_time(k),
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
