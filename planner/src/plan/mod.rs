//! Planning a job end to end: what `trajtui plan` runs, and the entry of a Rust program.
//!
//! [`plan`]`(&job, &robot, &options)`, in steps:
//!
//! 1. **Read the job once** (this module): its limits, and a sample rate the checker can judge
//!    (refused up front otherwise, at `sample_rate`). Then the job's planner takes over: one
//!    file each.
//! 2. **Plan** with the job's planner in its space. A waypoint job (module `waypoints`) first
//!    prepares its waypoints (module `task`: consecutive waypoints that are the same target are
//!    merged, the same way for every planner, with a note; keys that do nothing for the chosen
//!    planner get a note; a job whose waypoints all coincide is refused), then plans
//!    joint-space point-to-point ([`crate::ptp::JointPath`]) or Cartesian point-to-point
//!    ([`crate::ptp::CartesianPtp`]) (module `ptp`), or linear segments with blends in joint
//!    ([`crate::lswb::JointLswb`]) or Cartesian space ([`crate::lswb::CartesianFit`], kept
//!    within the joint limits) (module `lswb`). A path job (module `pcm`) follows the job's
//!    `[path]` ([`crate::pcm`]: the acceleration-limited estimate, and the optimised or the
//!    constant-bounds motion). The result is one [`Motion`].
//! 3. **Verify** (module `verify`): evaluate the motion on the job's sample grid, densified where
//!    that grid is too coarse to judge it (at least 1000 rows, four per phase), and check every
//!    row with the independent checker ([`crate::check`]) against the job's [`Limits`]. A motion
//!    over a limit is reported infeasible with its worst sample, never exported as feasible.
//!    A fitted Cartesian motion over a limit is slowed where it is over and verified again; a
//!    path-constrained motion is slowed by the time factor that brings it within its limits.
//!    A motion too long to sample ([`MAX_SAMPLES`](crate::trajectory::MAX_SAMPLES) on the
//!    job's grid) is refused first, at the key of the limit it runs at (module `pace`).
//! 4. **Events**: the time and sample of every I/O event.
//!
//! [`PlanOptions`] carry a cancel flag, a progress callback and a [`Preview`] callback (for a
//! UI planning on a worker thread: the motion before its verdict). Errors are [`PlanError`]s
//! at the job's key and line.
//!
//! ```
//! use std::path::Path;
//! use trajgen::io::job::Job;
//! use trajgen::plan::{PlanOptions, plan};
//!
//! let (job, robot) = Job::load(Path::new("../robots/jobs/scorbot-joint-ptp.toml"))?;
//! let planned = plan(&job, &robot, &PlanOptions::default())?;
//! assert!(planned.report.feasible);
//! assert!(planned.samples().is_some_and(|s| s.len() > 1000));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod events;
mod lswb;
mod motion;
mod options;
mod pace;
mod pcm;
mod preview;
mod ptp;
mod start;
mod task;
mod verify;
mod waypoints;

use std::time::Instant;

pub use error::{PlanError, PlanErrorKind};
pub use events::EventTime;
pub use motion::{Motion, MotionScratch};
pub use options::{PlanOptions, Progress, ProgressFn, Stage};
pub use pcm::{PcmLaw, PcmRows, PcmTrajectory, graded_rows, pcm_rows};
pub use preview::{Preview, PreviewFn};
pub use start::BRANCH_SEEDS;
pub use verify::{MIN_ROWS, SHORTEST_PHASE};

pub use lswb::cartesian_lswb;
pub use ptp::joint_path;

use crate::Kinematics;
use crate::check::{CheckReport, shortest_ramp};
use crate::io::job::{Job, PlannerKind};
use crate::limits::{CartesianLimits, Limits, expand_cartesian};
use crate::numeric::Num;
use crate::trajectory::{SampleGrid, Samples};

use error::grid_kind;
use task::locate;
use waypoints::on_a_branch;

/// Wall-clock time of each step of [`plan`], ms.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Timings {
    /// Building the trajectory (step 2).
    pub planning_ms: f64,
    /// Evaluating and checking it (step 3): the sum of the two below and of the copies between
    /// them.
    pub verifying_ms: f64,
    /// Of the verification, evaluating the trajectory's joint states (and, where no Cartesian
    /// limit needs the task rates, the forward kinematics) at its rows, on every core.
    pub sampling_ms: f64,
    /// Of the verification, the checker: the task quantities through the kinematics, the
    /// limits and the consistency of the columns.
    pub checking_ms: f64,
}

impl Timings {
    /// Count one verification of `verifying` ms.
    fn add_verification(&mut self, verifying: f64, verified: &verify::Verified) {
        self.verifying_ms += verifying;
        self.sampling_ms += verified.sampling_ms;
        self.checking_ms += verified.check_ms;
    }
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

/// A planned and verified job.
#[derive(Debug)]
pub struct Plan<'k, K: Kinematics + ?Sized> {
    /// Which planner ran.
    pub planner: PlannerKind,
    /// The trajectory.
    pub motion: Motion<'k, K>,
    /// The robot it moves.
    pub robot: &'k K,
    /// Sample rate of the job, Hz.
    pub sample_rate: f64,
    /// Duration of the trajectory, s.
    pub duration: f64,
    /// Total planning time (trajectory, evaluation and check), ms.
    pub compute_ms: f64,
    /// The steps' times.
    pub timings: Timings,
    /// The independent check of every verification row against the job's limits.
    pub report: CheckReport,
    /// Number of samples on the job's grid (what an export writes).
    pub sample_count: usize,
    /// Number of rows the verdict rests on (the grid, densified; see the module docs).
    pub verified_rows: usize,
    /// The job's I/O events with their times and sample indices.
    pub events: Vec<EventTime>,
    /// What the planner changed in the task to make it plannable, or what has no effect, one
    /// sentence each (merged waypoints, LSwB's waypoint adjustments of Sec. 4.3, pieces slowed
    /// to keep the joint limits, keys the planner does not use).
    pub notes: Vec<String>,
    /// What the path-constrained planner found (a `pcm` job only): its acceleration-limited
    /// bound, the constant bounds of the motion, the time per stage.
    pub pcm: Option<crate::pcm::PcmReport>,
    samples: Option<Samples>,
}

impl<K: Kinematics + ?Sized> Plan<'_, K> {
    /// The samples on the job's grid, when there are at most [`PlanOptions::keep_samples`] of
    /// them (else `None`: use [`Plan::for_each_block`]).
    pub fn samples(&self) -> Option<&Samples> {
        self.samples.as_ref()
    }

    /// The samples on the job's grid, block by block in time order (the kept samples as one
    /// block, or the trajectory evaluated again in blocks), so a long motion is never held in
    /// memory whole.
    ///
    /// # Errors
    /// A [`PlanError`] of the evaluation (not expected after a successful verification), or
    /// the first error `each` returns.
    pub fn for_each_block<E>(
        &self,
        mut each: impl FnMut(&Samples) -> Result<(), E>,
    ) -> Result<(), E>
    where
        E: From<PlanError>,
    {
        if let Some(samples) = &self.samples {
            return each(samples);
        }
        let grid = SampleGrid::new(self.duration, self.sample_rate)
            .map_err(|e| PlanError::new(PlanErrorKind::Sampling, e.to_string()))?;
        let block = 1 << 15;
        let mut start = 0;
        while start < grid.len() {
            let end = (start + block).min(grid.len());
            let times = (start..end).map(|k| grid.time(k)).collect();
            let samples = crate::trajectory::sample_at(&self.motion, self.robot, times)
                .map_err(|e| PlanError::new(PlanErrorKind::Sampling, e.to_string()))?;
            each(&samples)?;
            start = end;
        }
        Ok(())
    }
}

/// Plan a job that [`Job::validate`] accepted for `robot` (see the module docs).
///
/// # Errors
/// [`PlanError`] naming the job key (and line) concerned.
pub fn plan<'k, K: Kinematics + ?Sized>(
    job: &Job,
    robot: &'k K,
    options: &PlanOptions,
) -> Result<Plan<'k, K>, PlanError> {
    plan_inner(job, robot, options).map_err(|e| locate(job, e))
}

/// A job on its way through [`plan`]: what every planner's adapter (modules `waypoints`,
/// `pcm`) reads, worked out once.
struct Request<'j, 'k, K: Kinematics + ?Sized> {
    job: &'j Job,
    robot: &'k K,
    options: &'j PlanOptions,
    /// The job's limits ([`Job::limits`]: the job's own over the robot file's).
    limits: Limits,
    /// When planning started (for [`Plan::compute_ms`]).
    started: Instant,
}

/// The dispatch: the job's limits read once, the sample rate judged, then the planner's
/// adapter (a `pcm` job before its waypoints are prepared: it follows its `[path]` and may
/// have none).
fn plan_inner<'k, K: Kinematics + ?Sized>(
    job: &Job,
    robot: &'k K,
    options: &PlanOptions,
) -> Result<Plan<'k, K>, PlanError> {
    let started = Instant::now();
    if options.cancelled() {
        return Err(PlanError::cancelled());
    }
    options.report(Stage::Planning, 0.0);
    // A job built in code may have skipped the builder's checks and `Job::validate`, or had a
    // public field changed since: both again, so a malformed job is an error, never a panic
    // (microseconds against a plan's milliseconds).
    job.check()
        .and_then(|()| job.validate(robot))
        .map_err(PlanError::from)?;
    let request = Request {
        job,
        robot,
        options,
        limits: job.limits(robot),
        started,
    };
    sample_rate_judgeable(&request)?;
    match job.planner {
        PlannerKind::Pcm => pcm::plan_path(&request),
        PlannerKind::Ptp | PlannerKind::Lswb => waypoints::plan_waypoints(&request),
    }
}

/// The job's sample rate gives samples the checker can judge (no further apart than
/// [`Ramp::longest_interval`](crate::check::Ramp::longest_interval) of its limits), or the error naming `sample_rate`: a motion is
/// never planned, verified on a denser grid and exported at a rate its own check refuses.
fn sample_rate_judgeable<K: Kinematics + ?Sized>(
    request: &Request<'_, '_, K>,
) -> Result<(), PlanError> {
    let Request {
        job, robot, limits, ..
    } = request;
    let names = crate::io::csv::task_column_names(robot.task());
    let Some(ramp) = shortest_ramp(robot.dof(), names, limits) else {
        return Ok(());
    };
    let rate = job.sample_rate;
    let longest = ramp.longest_interval();
    if rate.is_finite() && rate > 0.0 && 1.0 / rate > longest {
        return Err(PlanError::new(
            PlanErrorKind::Invalid,
            format!(
                "{} Hz puts the samples {} s apart, more than the check of a sampled motion \
                 accepts: {} s, a quarter of the shortest acceleration ramp ({} s, \
                 acceleration / jerk of {}), so that no jerk phase passes between two samples \
                 unseen; sample at {} Hz or faster",
                Num(rate),
                Num(1.0 / rate),
                Num(longest),
                Num(ramp.time),
                ramp.quantity,
                Num((1.0 / longest).ceil())
            ),
        )
        .at_key("sample_rate"));
    }
    Ok(())
}

/// The derivative order of a checker column: the number of `d`s before its joint number
/// (`qdd2`: 2) or at its end (`xddd`, `|xyz|d`: 3, 1).
fn derivative_order(column: &str) -> usize {
    column
        .trim_end_matches(|c: char| c.is_ascii_digit())
        .chars()
        .rev()
        .take_while(|&c| c == 'd')
        .count()
}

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
