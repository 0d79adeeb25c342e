//! Planning a job end to end: what `trajtui plan` runs, and the entry of a Rust program.
//!
//! [`plan`]`(&job, &robot, &options)`, in steps:
//!
//! 1. **Prepare** the job (module `task`): consecutive waypoints that are the same target are
//!    merged, the same way for every planner, with a note; keys that do nothing for the chosen
//!    planner get a note; a job whose waypoints all coincide is refused.
//! 2. **Plan** with the job's planner in its space: joint-space point-to-point
//!    ([`crate::ptp::JointPath`]), Cartesian point-to-point ([`crate::ptp::CartesianPtp`]),
//!    linear segments with blends in joint ([`crate::lswb::JointLswb`]) or Cartesian space
//!    ([`crate::lswb::CartesianFit`], kept within the joint limits), or path-constrained
//!    motion along the job's `[path]` ([`crate::pcm`]: the acceleration-limited estimate and the
//!    constant-bounds motion, module `pcm`). The result is one [`Motion`].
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
mod motion;
mod options;
mod pace;
mod pcm;
mod preview;
mod start;
mod task;
mod verify;

use std::time::Instant;

pub use error::{PlanError, PlanErrorKind};
pub use events::EventTime;
pub use motion::{Motion, MotionScratch};
pub use options::{PlanOptions, Progress, ProgressFn, Stage};
pub use pcm::{PcmLaw, PcmRows, PcmTrajectory, graded_rows, pcm_rows};
pub use preview::{Preview, PreviewFn};
pub use start::BRANCH_SEEDS;
pub use verify::{MIN_ROWS, SHORTEST_PHASE};

use crate::check::{CheckReport, ViolationKind, shortest_ramp};
use crate::ik::{GridError, IkFailure, IkSettings, IkTarget, PathIkError};
use crate::io::job::{Job, PlannerKind, Space, Target};
use crate::limits::{CartesianLimits, JointLimits, Limits, expand_cartesian};
use crate::lswb::{
    CartesianFit, CartesianLswb, JointFit, JointLswb, LswbError, LswbOptions, LswbWaypoint,
    PieceKind,
};
use crate::numeric::Num;
use crate::ptp::{CartesianPtp, CartesianPtpError, CartesianWaypoint, JointPath, PtpLimits};
use crate::trajectory::{IkTrajectory, MotionError, SampleGrid, Samples, Trajectory};
use crate::{Kinematics, TaskKind};

use task::{Prepared, locate, prepare, waypoint_key};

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

fn plan_inner<'k, K: Kinematics + ?Sized>(
    job: &Job,
    robot: &'k K,
    options: &PlanOptions,
) -> Result<Plan<'k, K>, PlanError> {
    let started = Instant::now();
    let cancelled = || PlanError::new(PlanErrorKind::Cancelled, "planning was cancelled");
    if options.cancelled() {
        return Err(cancelled());
    }
    options.report(Stage::Planning, 0.0);
    sample_rate_judgeable(job, robot)?;
    if job.planner == PlannerKind::Pcm {
        // Before the waypoints are prepared: a pcm job follows its [path], and may have none.
        return plan_pcm(job, robot, options, started);
    }
    let limits = job.limits(robot);
    let prepared = prepare(job)?;
    let mut notes = prepared.notes.clone();
    let mut fit = None;
    let motion = match (job.planner, job.space) {
        (PlannerKind::Ptp, Space::Joint) => Motion::JointPtp(joint_ptp(job, &prepared, &limits)?),
        (PlannerKind::Ptp, Space::Cartesian) => {
            let (ptp, start_notes) = cartesian_ptp(job, robot, &prepared, &limits, options)?;
            notes.extend(start_notes);
            Motion::CartesianPtp(Box::new(ptp))
        }
        (PlannerKind::Lswb, Space::Joint) => {
            let motion = joint_lswb_motion(job, &prepared, &limits)?;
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
            let (f, start_notes) = cartesian_fit(job, robot, &prepared, &limits, options)?;
            notes.extend(start_notes);
            let traj = f.trajectory().map_err(|e| lswb_error(job, &prepared, e))?;
            fit = Some(f);
            Motion::CartesianLswb(Box::new(traj))
        }
        (planner @ PlannerKind::Pcm, _) => {
            return Err(PlanError::new(
                PlanErrorKind::Unsupported,
                format!("planner \"{}\" is not available yet", planner.as_str()),
            )
            .at_key("planner"));
        }
    };
    let mut planning_ms = started.elapsed().as_secs_f64() * 1e3;
    if options.cancelled() {
        return Err(cancelled());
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
    pace::check_sample_count(job, &motion, robot, &limits)?;
    let mut timings = Timings::default();
    let mut verified;
    let mut refits = 0;
    loop {
        let verifying = Instant::now();
        verified = verify::verify(&motion, robot, job.sample_rate, &limits, options)?;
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

/// The job's sample rate gives samples the checker can judge (no further apart than
/// [`Ramp::longest_interval`](crate::check::Ramp::longest_interval) of its limits), or the error naming `sample_rate`: a motion is
/// never planned, verified on a denser grid and exported at a rate its own check refuses.
fn sample_rate_judgeable<K: Kinematics + ?Sized>(job: &Job, robot: &K) -> Result<(), PlanError> {
    let limits = job.limits(robot);
    let names = crate::io::csv::task_column_names(robot.task());
    let Some(ramp) = shortest_ramp(robot.dof(), names, &limits) else {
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

/// The I/O events of a path-constrained motion on the job's sample grid.
fn path_events<K: Kinematics + ?Sized>(
    job: &Job,
    trajectory: &PcmTrajectory<'_, K>,
) -> Result<Vec<EventTime>, PlanError> {
    let grid = SampleGrid::new(trajectory.duration(), job.sample_rate)
        .map_err(|e| PlanError::new(PlanErrorKind::Sampling, e.to_string()))?;
    events::path_event_times(job, trajectory, &grid)
}

/// Most rounds of slowing a fitted Cartesian motion further after its verification.
const MAX_REFITS: usize = 4;

/// Most rounds of slowing a path-constrained motion after its verification.
const MAX_SLOWINGS: usize = 8;

/// The time factor that brings every limit violation of `report` within its limit: a
/// violation of ratio `r` in derivative order `d` needs `r^(1/d)` (a time factor `λ` scales
/// the order-`d` derivatives of a path motion by `λ^-d`), with a margin `margin`; `None` when
/// there is no limit violation to fix that way.
fn slowing_factor(report: &CheckReport, margin: f64) -> Option<f64> {
    let lambda = report
        .violations
        .iter()
        .filter(|v| v.kind == ViolationKind::Limit && v.severity.is_finite() && v.severity > 1.0)
        .map(|v| {
            let order = derivative_order(&v.column).clamp(1, 3) as f64;
            v.severity.powf(1.0 / order)
        })
        .fold(None, |best: Option<f64>, l| {
            Some(best.map_or(l, |b| b.max(l)))
        })?;
    Some(lambda * (1.0 + margin))
}

/// A `pcm` job (module `pcm`): the motion, verified, slowed until the check between the knots
/// accepts it.
fn plan_pcm<'k, K: Kinematics + ?Sized>(
    job: &Job,
    robot: &'k K,
    options: &PlanOptions,
    started: Instant,
) -> Result<Plan<'k, K>, PlanError> {
    let limits = job.limits(robot);
    let mut planned = pcm::pcm_motion(job, robot, options)?;
    planned.notes.extend(task::pcm_ignored_keys(job));
    let mut planning_ms = ms(started);
    options.report(Stage::Planning, 1.0);
    preview::send(
        options,
        &planned.trajectory,
        robot,
        preview::PreviewOf {
            planner: job.planner,
            events: &|| path_events(job, &planned.trajectory).unwrap_or_default(),
            notes: &planned.notes,
            pcm: Some(&planned.report),
            planning_ms,
        },
    );
    let mut timings = Timings::default();
    let mut verified = verify_slowing(job, robot, &limits, options, &mut planned, &mut timings)?;
    planning_ms = ms(started) - timings.verifying_ms;
    if (planned.report.method == crate::pcm::OPTIMAL
        && (!verified.report.feasible || planned.report.slowed > 1.0 + 1e-3))
        || (planned.report.method == crate::pcm::THESIS && !verified.report.feasible)
    {
        // The optimiser's motion failed the check for another reason than a limit between
        // knots (which slowing mends), or slowed much to keep the limits between its knots
        // (few knots for the path): the constant-bounds motion this plan computed too, where
        // the check accepts it (and, against a feasible optimised motion, it is faster).
        let optimised = (planned.report.slowed, planned.trajectory.duration());
        let failure = (!verified.report.feasible).then(|| {
            verified
                .report
                .violations
                .first()
                .map_or_else(|| "no detail".to_string(), |v| v.message.clone())
        });
        let fallback = planned.with_constant_bounds().and_then(|mut cb| {
            let v = verify_slowing(job, robot, &limits, options, &mut cb, &mut timings)?;
            Ok((cb, v))
        });
        match (fallback, failure) {
            (Err(e), Some(_)) => return Err(e),
            (Ok((cb, v)), Some(failure)) => {
                planned = cb;
                verified = v;
                planned.notes.insert(
                    0,
                    format!(
                        "the optimiser's motion failed the check ({failure}): the motion is the \
                         constant-bounds one"
                    ),
                );
            }
            (Ok((cb, v)), None) if v.report.feasible && cb.trajectory.duration() < optimised.1 => {
                planned = cb;
                verified = v;
                planned.notes.insert(
                    0,
                    format!(
                        "the optimiser's motion, slowed by the time factor {:.6} to keep the \
                         limits between its knots, takes {:.6} s: the constant-bounds motion is \
                         faster on these knots (more knots would let the optimiser follow the \
                         path)",
                        optimised.0, optimised.1
                    ),
                );
            }
            _ => {}
        }
    }
    let mut notes = planned.notes.clone();
    if planned.report.slowed > 1.0 {
        notes.push(format!(
            "the motion along the path is slowed by the time factor {:.6} to keep the limits \
             between the knots (found by the check of the sampled motion)",
            planned.report.slowed
        ));
    }
    let duration = planned.trajectory.duration();
    let estimate = planned.report.acceleration_limited.duration;
    if planned.report.method == crate::pcm::CONSTANT_BOUNDS && duration > 2.0 * estimate {
        notes.push(format!(
            "the constant-bounds motion takes {duration:.6} s against the acceleration-limited \
             estimate {estimate:.6} s: its speed bound is set where the path is hardest, by {} at \
             s = {:.6} (tool point {} m)",
            pcm::speed_limit_name(planned.report.bounds.speed_set_by),
            planned.report.bounds.speed_set_at,
            planned.point_at(planned.report.bounds.speed_set_at)
        ));
    }
    let events = path_events(job, &planned.trajectory)?;
    Ok(Plan {
        planner: job.planner,
        duration,
        motion: Motion::Pcm(Box::new(planned.trajectory)),
        robot,
        sample_rate: job.sample_rate,
        compute_ms: ms(started),
        timings: Timings {
            planning_ms,
            ..timings
        },
        report: verified.report,
        sample_count: verified.grid_len,
        verified_rows: verified.rows,
        events,
        notes,
        pcm: Some(planned.report),
        samples: verified.samples,
    })
}

/// Verify `planned` at the job's rate, slowing it until the check between the knots accepts
/// it (at most [`MAX_SLOWINGS`] rounds): the last verification, its time counted in `timings`.
fn verify_slowing<K: Kinematics + ?Sized>(
    job: &Job,
    robot: &K,
    limits: &Limits,
    options: &PlanOptions,
    planned: &mut pcm::PcmPlanned<'_, K>,
    timings: &mut Timings,
) -> Result<verify::Verified, PlanError> {
    pace::check_sample_count(job, &planned.trajectory, robot, limits)?;
    let mut rounds = 0;
    loop {
        if options.cancelled() {
            return Err(PlanError::new(
                PlanErrorKind::Cancelled,
                "planning was cancelled",
            ));
        }
        let t = Instant::now();
        let verified =
            verify::verify(&planned.trajectory, robot, job.sample_rate, limits, options)?;
        timings.add_verification(ms(t), &verified);
        planned.report.timings.sampling += verified.sampling_ms;
        planned.report.timings.check += verified.check_ms;
        if verified.report.feasible || rounds >= MAX_SLOWINGS {
            return Ok(verified);
        }
        // A law through knots slows by exact time scaling (every ratio of order n falls by
        // λⁿ): a margin for rounding alone, 1e-6, growing tenfold a round (to 1e-3) where a
        // peak between samples still shows over the limit (a slowed motion samples its peaks
        // at other instants). The constant bounds are slowed with a margin of 1e-3, as they
        // always were.
        let margin = match planned.trajectory.motion().law() {
            pcm::PcmLaw::Knots(_) => (1e-6 * 10f64.powi(rounds as i32)).min(1e-3),
            pcm::PcmLaw::Profile(_) => 1e-3,
        };
        let Some(lambda) = slowing_factor(&verified.report, margin) else {
            return Ok(verified);
        };
        planned.slow(lambda)?;
        rounds += 1;
    }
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

/// Point-to-point limits per joint; every joint needs all three.
fn ptp_limits(limits: &[JointLimits]) -> Result<Vec<PtpLimits>, PlanError> {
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

/// The joint targets of the kept waypoints of a joint-space job.
fn joint_targets(job: &Job, prepared: &Prepared) -> Result<Vec<Vec<f64>>, PlanError> {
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
fn cartesian_targets<K: Kinematics + ?Sized>(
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
fn required_cartesian(limits: &Limits, dim: usize) -> Result<CartesianLimits, PlanError> {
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
fn motion_error(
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

fn joint_ptp(job: &Job, prepared: &Prepared, limits: &Limits) -> Result<JointPath, PlanError> {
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

fn cartesian_ptp<'k, K: Kinematics + ?Sized>(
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
fn ptp_error(job: &Job, prepared: &Prepared, e: CartesianPtpError) -> PlanError {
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

/// The plan error kind of a joint-grid failure.
fn grid_kind(e: &GridError) -> PlanErrorKind {
    match e {
        GridError::BranchFlip { .. } => PlanErrorKind::BranchFlip,
        GridError::SingularPose { .. } => PlanErrorKind::Singular,
        GridError::Path {
            error: PathIkError::Singular { .. } | PathIkError::TaskRates { .. },
            ..
        } => PlanErrorKind::Singular,
        GridError::Path {
            error: PathIkError::Ik { error, .. },
            ..
        } if matches!(error.reason, IkFailure::JointLimit { .. }) => PlanErrorKind::JointRange,
        GridError::Path {
            error: PathIkError::Ik { .. },
            ..
        } => PlanErrorKind::Unreachable,
        _ => PlanErrorKind::Invalid,
    }
}

/// The IK target of the first kept waypoint and its name (`waypoints[i]`).
fn first_waypoint(targets: &[CartesianWaypoint], prepared: &Prepared) -> (IkTarget, String) {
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
fn on_a_branch<K: Kinematics + ?Sized, T>(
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

fn lswb_error(job: &Job, prepared: &Prepared, e: LswbError) -> PlanError {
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

fn joint_lswb_motion(
    job: &Job,
    prepared: &Prepared,
    limits: &Limits,
) -> Result<JointLswb, PlanError> {
    // Every joint needs all three limits (reported by joint as for ptp).
    ptp_limits(&limits.joint)?;
    let waypoints = lswb_waypoints(job, prepared, joint_targets(job, prepared)?);
    JointLswb::plan(&waypoints, &limits.joint).map_err(|e| lswb_error(job, prepared, e))
}

fn cartesian_fit<'k, K: Kinematics + ?Sized>(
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

/// The joint-space point-to-point trajectory of a `ptp` job in joint space.
///
/// # Errors
/// As [`plan`].
pub fn joint_path<K: Kinematics + ?Sized>(job: &Job, robot: &K) -> Result<JointPath, PlanError> {
    let prepared = prepare(job).map_err(|e| locate(job, e))?;
    joint_ptp(job, &prepared, &job.limits(robot)).map_err(|e| locate(job, e))
}

/// The Cartesian LSwB motion of an `lswb` job in Cartesian space, with how it was fitted into
/// the joint limits.
///
/// # Errors
/// As [`plan`].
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
