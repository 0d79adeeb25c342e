//! A `planner = "pcm"` job: the path-constrained planner of [`crate::pcm`] on the job's
//! `[path]`, from the job's start on a branch that holds the whole path.

use std::time::Instant;

use super::error::{PlanError, PlanErrorKind};
use super::events::{self, EventTime};
use super::motion::Motion;
use super::options::{PlanOptions, Stage};
use super::task::locate;
use super::{Plan, Request, Timings, derivative_order, ms, pace, preview, verify};
use crate::Kinematics;
use crate::check::{CheckReport, ViolationKind};
use crate::ik::{GridError, IkSettings, IkTarget, JointGrid, PathIkError, fmt_small};
use crate::io::job::Job;
use crate::io::job::PcmMethod;
use crate::limits::Limits;
use crate::path::{AnyPath, Orientation, TaskPath, TaskPathPoint};
use crate::pcm::solver::AutoSolver;
use crate::pcm::{
    AccelerationLimited, BoundsError, CONSTANT_BOUNDS, ConstantBounds, Constraints, DEFAULT_KNOTS,
    KnotRows, OPTIMAL, OptimalSettings, OptimalSummary, PcmReport, PcmTimings, ReachError,
    RowSource, THESIS, Thesis, ThesisError, ThesisSettings, acceleration_limited, constant_bounds,
    optimal, thesis,
};
use crate::trajectory::{
    IkTrajectory, KnotLaw, MotionError, PathAlong, PathTime, ProfileLaw, SampleGrid, TimeLaw,
    Trajectory,
};

/// The time law `s(t)` of a path-constrained motion: the constant-bounds profile, or the
/// optimiser's law through its knots.
#[derive(Debug, Clone, PartialEq)]
pub enum PcmLaw {
    /// [`PcmMethod::ConstantBounds`]: a 1-D profile of `s` (boxed: it holds the profile's
    /// phases inline, ten times the size of the other).
    Profile(Box<ProfileLaw>),
    /// [`PcmMethod::Optimal`]: the law through the optimised knots.
    Knots(KnotLaw),
}

impl TimeLaw for PcmLaw {
    fn duration(&self) -> f64 {
        match self {
            PcmLaw::Profile(l) => l.duration(),
            PcmLaw::Knots(l) => l.duration(),
        }
    }

    fn at(&self, t: f64) -> PathTime {
        match self {
            PcmLaw::Profile(l) => l.at(t),
            PcmLaw::Knots(l) => l.at(t),
        }
    }

    fn phase_times(&self, out: &mut Vec<f64>) {
        match self {
            PcmLaw::Profile(l) => l.phase_times(out),
            PcmLaw::Knots(l) => l.phase_times(out),
        }
    }
}

/// The joint trajectory of a path-constrained motion: the task path travelled by the law
/// `s(t)`, mapped to the joints by continuation inverse kinematics.
pub type PcmTrajectory<'k, K> = IkTrajectory<'k, K, PathAlong<AnyPath, PcmLaw>>;

/// A constant-bounds motion slower than this many times the acceleration-limited estimate
/// is refused: its speed bound is set by a knot next to a singular pose (an arm stretched at the
/// end of the path), and its joint trajectory could not be followed to its end.
const SLOWEST: f64 = 1000.0;

/// Most knot intervals the optimiser of method `"optimal"` works on: a job with more (its
/// `[pcm] knots` above 200) gives it every second, third… knot. Its time grows a little
/// faster than the knots (the spiral: 120 ms on 200 intervals, 250 ms on 400, 550 ms on 800,
/// release build); 400 intervals keep the bundled paths within 0.3 % of their optimum.
pub const OPTIMAL_INTERVALS: usize = 400;

/// A planned path-constrained motion before its verification.
pub(crate) struct PcmPlanned<'k, K: Kinematics + ?Sized> {
    pub trajectory: PcmTrajectory<'k, K>,
    pub report: PcmReport,
    pub notes: Vec<String>,
    robot: &'k K,
    path: TaskPath<AnyPath>,
    start: Vec<f64>,
    fixed: Vec<bool>,
}

/// `P(s)` formatted for a message.
fn point_at(path: &TaskPath<AnyPath>, s: f64) -> String {
    let mut p = TaskPathPoint::new(path.kind());
    path.eval(s, &mut p);
    let v: Vec<String> = p.value()[..3].iter().map(|c| format!("{c:.4}")).collect();
    format!("[{}]", v.join(", "))
}

/// A grid failure as a plan error at `path`, naming `s` and the point.
fn grid_error(path: &TaskPath<AnyPath>, e: &GridError) -> PlanError {
    let s = e.parameter();
    PlanError::new(
        super::grid_kind(e),
        format!(
            "the path cannot be followed at s = {s:.6} (tool point {} m): {e}",
            point_at(path, s)
        ),
    )
    .caused_by(e.clone())
    .at_key("path")
}

/// The limit a row comes from, for messages.
fn limit_name(source: RowSource) -> String {
    match source {
        RowSource::Joint(j) => format!("joint {}", j + 1),
        RowSource::TaskAxis(i) => format!(
            "task axis {}",
            ["x", "y", "z", "roll", "pitch", "yaw"]
                .get(i)
                .copied()
                .unwrap_or("?")
        ),
        RowSource::TaskNorm => "the task position's magnitude".to_string(),
        RowSource::NextKnot => "the next knot's reachable set".to_string(),
    }
}

/// "the velocity limit of joint 2", for messages.
pub(crate) fn speed_limit_name(source: Option<(RowSource, u8)>) -> String {
    match source {
        Some((src, order)) => {
            let what = ["velocity", "acceleration", "jerk"][usize::from(order.clamp(1, 3)) - 1];
            format!("the {what} limit of {}", limit_name(src))
        }
        None => "the limits".to_string(),
    }
}

fn reach_error(path: &TaskPath<AnyPath>, rows: &[KnotRows], e: ReachError) -> PlanError {
    if let ReachError::Unbounded { s } = e
        && let Some(row) = nearest_row(rows, s)
        && let Some(source) = row.x_max_source.filter(|_| row.x_max.is_finite())
    {
        // A velocity limit does bound the speed, above the cap: the path is short for it.
        return PlanError::new(
            PlanErrorKind::Limits,
            format!(
                "the velocity limit of {} allows a path speed of {:.3e} 1/s at s = {s} (tool \
                 point {} m), above the planner's cap of {:.0e} 1/s: the path, {:.3e} m long, \
                 is too short for these limits (they would cover it in under a microsecond)",
                limit_name(source),
                row.x_max.sqrt(),
                point_at(path, s),
                crate::pcm::reachability::X_CAP.sqrt(),
                crate::path::Path::length(path.path())
            ),
        )
        .caused_by(e)
        .at_key("path");
    }
    let (kind, s) = match &e {
        ReachError::Cancelled => {
            return PlanError::new(PlanErrorKind::Cancelled, "planning was cancelled");
        }
        ReachError::Unbounded { s } => (PlanErrorKind::MissingLimit, *s),
        ReachError::Stop { s } | ReachError::Uncontrollable { s } => (PlanErrorKind::Limits, *s),
        ReachError::Solver { s, .. } => (PlanErrorKind::Invalid, *s),
        _ => (PlanErrorKind::Invalid, 0.0),
    };
    // Name the velocity limit that holds the speed at zero there, if one does.
    let which = nearest_row(rows, s)
        .and_then(|r| {
            r.x_max_source
                .filter(|_| r.x_max <= 0.0 || matches!(e, ReachError::Stop { .. }))
        })
        .map(|src| {
            format!(
                "; the binding velocity limit there is that of {}",
                limit_name(src)
            )
        })
        .unwrap_or_default();
    PlanError::new(
        kind,
        format!("{e} (tool point {} m){which}", point_at(path, s)),
    )
    .caused_by(e)
    .at_key("path")
}

/// The rows of the knot nearest `s`.
fn nearest_row(rows: &[KnotRows], s: f64) -> Option<&KnotRows> {
    rows.iter()
        .min_by(|a, b| (a.s - s).abs().total_cmp(&(b.s - s).abs()))
}

fn bounds_error(path: &TaskPath<AnyPath>, e: BoundsError) -> PlanError {
    let (kind, message) = match &e {
        BoundsError::NoSpeed { s } => (
            PlanErrorKind::Limits,
            format!("{e} (tool point {} m)", point_at(path, *s)),
        ),
        BoundsError::NoJerkLimit | BoundsError::NoAccelerationLimit => {
            (PlanErrorKind::MissingLimit, e.to_string())
        }
        _ => (PlanErrorKind::Invalid, e.to_string()),
    };
    PlanError::new(kind, message).caused_by(e).at_key("path")
}

/// The grid and rows of a `pcm` job: what the path-constrained planner works on, as plain
/// data (for plots, and for other per-knot solvers).
#[derive(Debug, Clone)]
pub struct PcmRows {
    /// The task path.
    pub path: TaskPath<AnyPath>,
    /// The joint path on `2N` knot intervals (`N` the job's `[pcm] knots`).
    pub grid: JointGrid,
    /// The rows of every knot of `grid`.
    pub rows: Vec<KnotRows>,
    /// `N`.
    pub knots: usize,
    /// The joints held (redundant arms).
    pub fixed: Vec<bool>,
    /// Notes on the start, the held joints and the branch.
    pub notes: Vec<String>,
}

impl PcmRows {
    /// The rows of every other knot: the `N`-interval problem.
    pub fn coarse(&self) -> Vec<KnotRows> {
        self.rows.iter().step_by(2).cloned().collect()
    }
}

/// The grid and rows of a `pcm` job for `robot` (steps 1–2 of [`crate::pcm`]): from the job's
/// start on a branch that holds the whole path, on `2N` knot intervals.
///
/// # Errors
/// A [`PlanError`] at `path` naming `s` and the point where the path cannot be followed.
pub fn pcm_rows<K: Kinematics + ?Sized>(
    job: &Job,
    robot: &K,
    options: &PlanOptions,
) -> Result<PcmRows, PlanError> {
    pcm_rows_timed(job, robot, options, &mut PcmTimings::default()).map_err(|e| locate(job, e))
}

fn pcm_rows_timed<K: Kinematics + ?Sized>(
    job: &Job,
    robot: &K,
    options: &PlanOptions,
    timings: &mut PcmTimings,
) -> Result<PcmRows, PlanError> {
    let path = job
        .task_path(robot.task())
        .map_err(|e| PlanError::new(PlanErrorKind::Invalid, e.to_string()).at_key("path"))?;
    // An orientation through pitch ±90° has unbounded roll and yaw rates there, wherever the
    // knots fall: found in closed form along the whole path, before any inverse kinematics.
    if let Some(s) = path.orientation().and_then(Orientation::gimbal_lock) {
        let mut p = TaskPathPoint::new(path.kind());
        path.eval(s, &mut p);
        let e = GridError::Path {
            error: PathIkError::TaskRates { s },
            target: p.value().to_vec(),
        };
        return Err(grid_error(&path, &e));
    }
    let knots = job.pcm.knots.unwrap_or(DEFAULT_KNOTS);
    let started = Instant::now();
    let mut first = TaskPathPoint::new(robot.task());
    path.eval(0.0, &mut first);
    let target = IkTarget::from_task_value(robot.task(), first.value())
        .map_err(|e| PlanError::new(PlanErrorKind::Invalid, e.to_string()).at_key("path"))?;
    let ((grid, fixed), mut notes) = super::on_a_branch(
        job,
        robot,
        (&target, "the path's start"),
        options,
        |start, fixed| {
            JointGrid::along(
                robot,
                &path,
                (0.0, 1.0),
                2 * knots,
                start,
                fixed,
                IkSettings::default(),
            )
            .map(|g| (g, fixed.to_vec()))
            .map_err(|e| grid_error(&path, &e))
        },
    )?;
    // Decided along the whole path, between knots as at them (`JointGrid::along`).
    notes.extend(grid.near_singular().iter().map(|d| {
        format!(
            "the path passes near a singular pose at s = {:.6} (tool point {} m): the \
             Jacobian's smallest singular value is {} there, {} of its largest (the joint \
             speeds grow as its inverse)",
            d.u,
            point_at(&path, d.u),
            fmt_small(d.sigma_min),
            fmt_small(d.condition)
        )
    }));
    timings.grid = ms(started);
    let t = Instant::now();
    let limits = job.limits(robot);
    let rows = Constraints::from_limits(&limits, robot.task().dim()).rows(&grid);
    timings.constraints = ms(t);
    Ok(PcmRows {
        path,
        grid,
        rows,
        knots,
        fixed,
        notes,
    })
}

/// Plan the job's path (see [`crate::pcm`]): grid on `2N` knot intervals, rows, the
/// acceleration-limited optimum on `N` and `2N`, the constant-bounds motion and its joint
/// trajectory.
pub(crate) fn pcm_motion<'k, K: Kinematics + ?Sized>(
    job: &Job,
    robot: &'k K,
    options: &PlanOptions,
) -> Result<PcmPlanned<'k, K>, PlanError> {
    let mut timings = PcmTimings::default();
    let rows = pcm_rows_timed(job, robot, options, &mut timings)?;
    let coarse = rows.coarse();
    let PcmRows {
        path,
        grid,
        rows: fine,
        knots,
        fixed,
        notes,
    } = rows;
    options.report(Stage::Planning, 0.3);
    let cancelled = || options.cancelled();
    if cancelled() {
        return Err(PlanError::new(
            PlanErrorKind::Cancelled,
            "planning was cancelled",
        ));
    }

    let t = Instant::now();
    let mut solver = AutoSolver::new();
    let estimate: AccelerationLimited = acceleration_limited(&coarse, &mut solver, &cancelled)
        .map_err(|e| reach_error(&path, &coarse, e))?;
    options.report(Stage::Planning, 0.5);
    let refined_estimate = acceleration_limited(&fine, &mut solver, &cancelled)
        .map_err(|e| reach_error(&path, &fine, e))?;
    let refined = refined_estimate.duration;
    timings.acceleration_limited = ms(t);
    options.report(Stage::Planning, 0.7);

    let t = Instant::now();
    let bounds = constant_bounds(&fine).map_err(|e| bounds_error(&path, e))?;
    let start = grid.joint(0).q.clone();
    let mut notes = notes;
    let mut summary = None;
    let mut thesis_summary = None;
    let mut law = None;
    if job.pcm.method == PcmMethod::Optimal {
        let started = Instant::now();
        let picked = optimiser_knots(estimate.duration, job.sample_rate, fine.len());
        let opt_rows: Vec<KnotRows> = picked.iter().map(|&k| fine[k].clone()).collect();
        let seed: Vec<f64> = picked.iter().map(|&k| refined_estimate.x[k]).collect();
        let (opt_rows, seed) =
            with_breakpoints(job, robot, (&path, &grid, &fixed), &picked, opt_rows, seed)?;
        let settings = OptimalSettings::default();
        let most = settings.max_iterations as f64;
        let progress = |iteration: usize, time: f64| {
            options.report_best(Stage::Optimising, iteration as f64 / most, Some(time));
        };
        match optimal(&opt_rows, &seed, &settings, &cancelled, &progress) {
            // On knots too few for the path (a circle of 400 turns on 10 intervals) the
            // rows between knots are unknown to both methods; the slower motion is not taken.
            Ok(o) if o.duration() > bounds.duration() => notes.push(format!(
                "the optimiser's motion ({:.6} s) is slower than the constant-bounds one \
                 ({:.6} s) on these knots: the motion is the constant-bounds one (more knots \
                 would let the optimiser follow the path)",
                o.duration(),
                bounds.duration()
            )),
            Ok(o) => {
                summary = Some(OptimalSummary {
                    iterations: o.iterations(),
                    objectives: o.objectives.clone(),
                    duration: o.duration(),
                });
                law = Some(PcmLaw::Knots(o.law));
            }
            Err(crate::pcm::OptimalError::Cancelled) => {
                return Err(PlanError::new(
                    PlanErrorKind::Cancelled,
                    "planning was cancelled",
                ));
            }
            Err(e) => notes.push(format!(
                "the optimiser found no motion ({e}): the motion is the constant-bounds one"
            )),
        }
        timings.optimiser = ms(started);
    }
    if job.pcm.method == PcmMethod::Thesis {
        let started = Instant::now();
        match thesis_motion(job, &fine, &refined_estimate, estimate.duration, options) {
            Ok(t) => {
                timings.genetic = t.summary.genetic_ms;
                timings.nelder_mead = t.summary.nelder_mead_ms;
                thesis_summary = Some(t.summary);
                law = Some(PcmLaw::Knots(t.law));
            }
            Err(crate::pcm::ThesisError::Cancelled) => {
                return Err(PlanError::new(
                    PlanErrorKind::Cancelled,
                    "planning was cancelled",
                ));
            }
            Err(e) => notes.push(format!(
                "the thesis method found no motion ({e}): the motion is the constant-bounds one"
            )),
        }
        timings.optimiser = ms(started);
    }
    // The optimiser's motion mapped to the joints; where that fails (a path ending at a
    // singular pose), the constant bounds decide, with their own refusal.
    let mut optimised = None;
    if let Some(law) = law {
        match joint_trajectory(robot, &path, law, &start, &fixed) {
            Ok(trajectory) => optimised = Some(trajectory),
            Err(e) => {
                summary = None;
                thesis_summary = None;
                notes.push(format!(
                    "the optimiser's motion cannot be followed ({e}): the motion is the \
                     constant-bounds one"
                ));
            }
        }
    }
    let trajectory = match optimised {
        Some(trajectory) => trajectory,
        None => {
            constant_bounds_trajectory(robot, &path, &bounds, estimate.duration, &start, &fixed)?
        }
    };
    let method = match trajectory.motion().law() {
        PcmLaw::Knots(_) if thesis_summary.is_some() => THESIS,
        PcmLaw::Knots(_) => OPTIMAL,
        PcmLaw::Profile(_) => CONSTANT_BOUNDS,
    };
    timings.motion = ms(t);
    Ok(PcmPlanned {
        trajectory,
        report: PcmReport {
            method,
            knots,
            acceleration_limited: estimate,
            refined_duration: refined,
            bounds,
            optimal: summary,
            thesis: thesis_summary,
            slowed: 1.0,
            timings,
        },
        notes,
        robot,
        path,
        start,
        fixed,
    })
}

/// The knots (indices into the fine grid of `knots` knots) an optimiser works on: at most
/// [`OPTIMAL_INTERVALS`] intervals, and none shorter than four sample periods (the estimate's
/// `duration` over the intervals), every `stride`-th knot of the fine grid. The law's jerk
/// changes at its knots; with four samples to every interval the samples resolve it, and the
/// verification checks the job's grid alone, as `trajtui check` checks the CSV.
fn optimiser_knots(duration: f64, sample_rate: f64, knots: usize) -> Vec<usize> {
    let resolved = (duration * sample_rate / 4.0).floor();
    let most = if resolved.is_finite() && resolved >= 8.0 {
        (resolved as usize).min(OPTIMAL_INTERVALS)
    } else {
        8
    };
    let stride = (knots - 1).div_ceil(most).max(1);
    (0..knots)
        .filter(|k| k % stride == 0 || *k == knots - 1)
        .collect()
}

/// Most knot intervals method `"thesis"` works on (every second, third… knot of the fine
/// grid beyond): each candidate is a motion on them, thousands of candidates a plan.
pub const THESIS_INTERVALS: usize = 200;

/// Method `"thesis"` ([`crate::pcm::thesis`](mod@crate::pcm::thesis)) on the knots of
/// [`optimiser_knots`] (at most [`THESIS_INTERVALS`]), with the limit curve of the
/// acceleration-limited estimate on the fine grid, seeded by the job's `seed`; progress as
/// [`Stage::Genetic`] and [`Stage::NelderMead`] with the best motion time so far.
fn thesis_motion(
    job: &Job,
    fine: &[KnotRows],
    refined: &AccelerationLimited,
    duration: f64,
    options: &PlanOptions,
) -> Result<Thesis, ThesisError> {
    let mut picked = optimiser_knots(duration, job.sample_rate, fine.len());
    if picked.len() > THESIS_INTERVALS + 1 {
        let stride = (picked.len() - 1).div_ceil(THESIS_INTERVALS);
        let last = picked[picked.len() - 1];
        picked = picked
            .iter()
            .copied()
            .enumerate()
            .filter(|&(i, k)| i % stride == 0 || k == last)
            .map(|(_, k)| k)
            .collect();
    }
    let rows: Vec<KnotRows> = picked.iter().map(|&k| fine[k].clone()).collect();
    let curve: Vec<f64> = picked.iter().map(|&k| refined.max_velocity[k]).collect();
    let o = &job.pcm.thesis;
    let mut settings = ThesisSettings::new(job.seed);
    settings.genetic.population = o.population;
    settings.genetic.crossover = o.crossover;
    settings.genetic.mutation = o.mutation;
    settings.genetic.generations = o.generations;
    settings.genetic.stall = o.stall;
    let progress = |phase: crate::pcm::thesis::Phase, fraction: f64, best: Option<f64>| {
        let stage = match phase {
            crate::pcm::thesis::Phase::Genetic => Stage::Genetic,
            crate::pcm::thesis::Phase::NelderMead => Stage::NelderMead,
        };
        options.report_best(stage, fraction, best);
    };
    thesis(&rows, &curve, &settings, &|| options.cancelled(), &progress)
}

/// The joint trajectory of `path` travelled under the constant `bounds`; refused where they are
/// more than [`SLOWEST`] times slower than the acceleration-limited `estimate` (s).
fn constant_bounds_trajectory<'k, K: Kinematics + ?Sized>(
    robot: &'k K,
    path: &TaskPath<AnyPath>,
    bounds: &ConstantBounds,
    estimate: f64,
    start: &[f64],
    fixed: &[bool],
) -> Result<PcmTrajectory<'k, K>, PlanError> {
    if bounds.duration() > SLOWEST * estimate {
        let at = bounds.speed_set_at;
        return Err(PlanError::new(
            PlanErrorKind::Limits,
            format!(
                "no usable constant-bounds motion: {} at s = {at:.6} (tool point {} m) \
                 allows a path speed of at most {:.3e} 1/s, a motion of {:.6e} s against \
                 the acceleration-limited estimate {:.6} s; the path comes too close to a \
                 singular pose there (the joint speeds grow without bound)",
                speed_limit_name(bounds.speed_set_by),
                point_at(path, at),
                bounds.velocity,
                bounds.duration(),
                estimate
            ),
        )
        .at_key("path"));
    }
    let law = PcmLaw::Profile(Box::new(ProfileLaw::new(bounds.profile.clone(), 1.0)));
    joint_trajectory(robot, path, law, start, fixed)
}

/// The joint trajectory of `path` travelled by `law`.
fn joint_trajectory<'k, K: Kinematics + ?Sized>(
    robot: &'k K,
    path: &TaskPath<AnyPath>,
    law: PcmLaw,
    start: &[f64],
    fixed: &[bool],
) -> Result<PcmTrajectory<'k, K>, PlanError> {
    IkTrajectory::with_fixed_joints(
        robot,
        PathAlong::new(path.clone(), law.clone()),
        start,
        IkSettings::default(),
        fixed,
    )
    .map_err(|e| {
        let s = law.at(e.time()).s;
        let kind = match &e {
            MotionError::BranchFlip { .. } => PlanErrorKind::BranchFlip,
            MotionError::Singular { .. } => PlanErrorKind::Singular,
            _ => PlanErrorKind::Unreachable,
        };
        PlanError::new(
            kind,
            format!(
                "the path cannot be followed at s = {s:.6} (tool point {} m) by the motion \
                 along it ({e})",
                point_at(path, s)
            ),
        )
        .caused_by(e)
        .at_key("path")
    })
}

impl<'k, K: Kinematics + ?Sized> PcmPlanned<'k, K> {
    /// `P(s)` of the path, formatted for a message.
    pub fn point_at(&self, s: f64) -> String {
        point_at(&self.path, s)
    }

    /// The same path travelled under the constant bounds this plan computed (its report's
    /// `bounds`), unslowed: the fallback of an optimised motion, with no grid or bound solved
    /// again.
    ///
    /// # Errors
    /// As the constant-bounds motion of [`pcm_motion`].
    pub fn with_constant_bounds(&self) -> Result<PcmPlanned<'k, K>, PlanError> {
        let report = &self.report;
        let trajectory = constant_bounds_trajectory(
            self.robot,
            &self.path,
            &report.bounds,
            report.acceleration_limited.duration,
            &self.start,
            &self.fixed,
        )?;
        Ok(PcmPlanned {
            trajectory,
            report: PcmReport {
                method: CONSTANT_BOUNDS,
                optimal: None,
                thesis: None,
                slowed: 1.0,
                ..report.clone()
            },
            notes: self.notes.clone(),
            robot: self.robot,
            path: self.path.clone(),
            start: self.start.clone(),
            fixed: self.fixed.clone(),
        })
    }

    /// Slow the motion by the time factor `lambda > 1` (after a check found it over a limit
    /// between knots) and map it to the joints again.
    pub fn slow(&mut self, lambda: f64) -> Result<(), PlanError> {
        let started = Instant::now();
        let law = match self.trajectory.motion().law() {
            PcmLaw::Knots(law) => PcmLaw::Knots(law.slowed(lambda)),
            PcmLaw::Profile(_) => {
                let bounds = self
                    .report
                    .bounds
                    .slowed(lambda)
                    .map_err(|e| bounds_error(&self.path, e))?;
                let law = PcmLaw::Profile(Box::new(ProfileLaw::new(bounds.profile.clone(), 1.0)));
                self.report.bounds = bounds;
                law
            }
        };
        self.trajectory = joint_trajectory(self.robot, &self.path, law, &self.start, &self.fixed)?;
        self.report.slowed *= lambda;
        self.report.timings.motion += ms(started);
        Ok(())
    }
}

/// The rows of `rows`' grid with the first and last `ends` intervals each split into
/// `factor` (the knots the jerk-limited optimiser works on, [`crate::pcm::optimal`](mod@crate::pcm::optimal)): near
/// a rest end `s̈` grows as `s^{1/3}`, which a law with `s̈` linear in `s` between knots
/// follows only on knots finer than the rest of the path needs. The end grids are solved by
/// continuation from the uniform grid's knots, like it.
///
/// # Errors
/// A [`PlanError`] at `path` where the path cannot be followed.
pub fn graded_rows<K: Kinematics + ?Sized>(
    job: &Job,
    robot: &K,
    rows: &PcmRows,
    ends: usize,
    factor: usize,
) -> Result<Vec<KnotRows>, PlanError> {
    let n = rows.rows.len() - 1;
    let ends = ends.min(n / 4);
    if ends == 0 || factor < 2 {
        return Ok(rows.rows.clone());
    }
    let limits = job.limits(robot);
    let constraints = Constraints::from_limits(&limits, robot.task().dim());
    let end_rows = |from: usize, to: usize| -> Result<Vec<KnotRows>, PlanError> {
        let range = (rows.rows[from].s, rows.rows[to].s);
        let grid = JointGrid::along(
            robot,
            &rows.path,
            range,
            (to - from) * factor,
            &rows.grid.joint(from).q,
            &rows.fixed,
            IkSettings::default(),
        )
        .map_err(|e| grid_error(&rows.path, &e))?;
        Ok(constraints.rows(&grid))
    };
    let mut out = end_rows(0, ends)?;
    out.pop();
    out.extend(rows.rows[ends..n - ends].iter().cloned());
    out.extend(end_rows(n - ends, n)?);
    // The end grids' first and last knots are the uniform grid's parameters exactly.
    out[0].s = 0.0;
    let len = out.len();
    out[len - 1].s = 1.0;
    Ok(out)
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

/// A `pcm` job end to end: the motion, verified, slowed until the check between the knots
/// accepts it, the constant-bounds motion where the optimiser's fails or is slower.
pub(super) fn plan_path<'k, K: Kinematics + ?Sized>(
    request: &Request<'_, 'k, K>,
) -> Result<Plan<'k, K>, PlanError> {
    let &Request {
        job,
        robot,
        options,
        ref limits,
        started,
    } = request;
    let mut planned = pcm_motion(job, robot, options)?;
    planned.notes.extend(super::task::pcm_ignored_keys(job));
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
    let mut verified = verify_slowing(job, robot, limits, options, &mut planned, &mut timings)?;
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
            let v = verify_slowing(job, robot, limits, options, &mut cb, &mut timings)?;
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
            speed_limit_name(planned.report.bounds.speed_set_by),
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
    planned: &mut PcmPlanned<'_, K>,
    timings: &mut Timings,
) -> Result<verify::Verified, PlanError> {
    pace::check_sample_count(job, &planned.trajectory, robot, limits)?;
    let mut rounds = 0;
    loop {
        if options.cancelled() {
            return Err(PlanError::cancelled());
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
            PcmLaw::Knots(_) => (1e-6 * 10f64.powi(rounds as i32)).min(1e-3),
            PcmLaw::Profile(_) => 1e-3,
        };
        let Some(lambda) = slowing_factor(&verified.report, margin) else {
            return Ok(verified);
        };
        planned.slow(lambda)?;
        rounds += 1;
    }
}

/// Where a breakpoint falls inside an interval of the optimiser's knots, its two knots are
/// this share of the interval either side of it.
const BREAKPOINT_SPLIT: f64 = 1e-3;

/// The optimiser's knots `rows` (the fine grid's knots `picked`, with the speeds `seed`) with
/// two knots more at each of the path's breakpoints (a spline's knots, where `P_sss` jumps):
/// just before and just after it, each with the rows of its side. Without them a breakpoint
/// inside an interval holds the rows of one side at the knot before it and those of the other
/// at the knot after, and the motion between them is free of both (a spline through five
/// points came out 5.5 % over its jerk limit just before a breakpoint and was slowed by 1.8 %).
/// A breakpoint within two splits of a knot is left to that knot (and the check).
///
/// # Errors
/// A [`PlanError`] at `path` where the path cannot be followed at the new knots.
fn with_breakpoints<K: Kinematics + ?Sized>(
    job: &Job,
    robot: &K,
    (path, grid, fixed): (&TaskPath<AnyPath>, &JointGrid, &[bool]),
    picked: &[usize],
    rows: Vec<KnotRows>,
    seed: Vec<f64>,
) -> Result<(Vec<KnotRows>, Vec<f64>), PlanError> {
    let breaks = crate::path::Path::breakpoints(path.path());
    if breaks.is_empty() {
        return Ok((rows, seed));
    }
    let constraints = Constraints::from_limits(&job.limits(robot), robot.task().dim());
    let (mut out_rows, mut out_seed) = (Vec::with_capacity(rows.len()), Vec::new());
    let mut next = breaks.iter().copied().peekable();
    for k in 0..rows.len() {
        out_rows.push(rows[k].clone());
        out_seed.push(seed[k]);
        let Some(after) = rows.get(k + 1) else {
            break;
        };
        let (a, b) = (rows[k].s, after.s);
        while next.peek().is_some_and(|&p| p <= a) {
            next.next();
        }
        let Some(&p) = next.peek() else {
            continue;
        };
        let delta = BREAKPOINT_SPLIT * (b - a);
        if p >= b || p - a < 2.0 * delta || b - p < 2.0 * delta {
            continue;
        }
        next.next();
        let split = JointGrid::along(
            robot,
            path,
            (p - delta, p + delta),
            1,
            &grid.joint(picked[k]).q,
            fixed,
            IkSettings::default(),
        )
        .map_err(|e| grid_error(path, &e))?;
        let at = |s: f64| seed[k] + (seed[k + 1] - seed[k]) * (s - a) / (b - a);
        for r in constraints.rows(&split) {
            out_seed.push(at(r.s));
            out_rows.push(r);
        }
    }
    Ok((out_rows, out_seed))
}
