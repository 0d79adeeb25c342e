//! A `planner = "pcm"` job: the path-constrained planner of [`crate::pcm`] on the job's
//! `[path]`, from the job's start on a branch that holds the whole path.

use std::time::Instant;

use super::error::{PlanError, PlanErrorKind};
use super::options::{PlanOptions, Stage};
use crate::Kinematics;
use crate::ik::{GridError, IkSettings, IkTarget, JointGrid};
use crate::io::job::Job;
use crate::limits::Limits;
use crate::path::{AnyPath, TaskPath, TaskPathPoint};
use crate::pcm::solver::AutoSolver;
use crate::pcm::{
    AccelerationLimited, BoundsError, CONSTANT_BOUNDS, ConstantBounds, Constraints, DEFAULT_KNOTS,
    PcmReport, PcmTimings, ReachError, acceleration_limited, constant_bounds,
};
use crate::trajectory::{IkTrajectory, PathAlong, ProfileLaw};

/// The joint trajectory of a path-constrained motion: the task path travelled by the 1-D law
/// `s(t)`, mapped to the joints by continuation inverse kinematics.
pub type PcmTrajectory<'k, K> = IkTrajectory<'k, K, PathAlong<AnyPath, ProfileLaw>>;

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

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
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

fn reach_error(path: &TaskPath<AnyPath>, e: ReachError) -> PlanError {
    let (kind, s) = match &e {
        ReachError::Cancelled => {
            return PlanError::new(PlanErrorKind::Cancelled, "planning was cancelled");
        }
        ReachError::Unbounded { s } => (PlanErrorKind::MissingLimit, *s),
        ReachError::Stop { s } | ReachError::Uncontrollable { s } => (PlanErrorKind::Limits, *s),
        ReachError::Solver { s, .. } => (PlanErrorKind::Invalid, *s),
        _ => (PlanErrorKind::Invalid, 0.0),
    };
    PlanError::new(kind, format!("{e} (tool point {} m)", point_at(path, s)))
        .caused_by(e)
        .at_key("path")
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

/// Plan the job's path (see [`crate::pcm`]): grid on `2N` knot intervals, rows, the
/// acceleration-limited optimum on `N` and `2N`, the constant-bounds motion and its joint
/// trajectory.
pub(crate) fn pcm_motion<'k, K: Kinematics + ?Sized>(
    job: &Job,
    robot: &'k K,
    limits: &Limits,
    options: &PlanOptions,
) -> Result<PcmPlanned<'k, K>, PlanError> {
    let path = job
        .task_path(robot.task())
        .map_err(|e| PlanError::new(PlanErrorKind::Invalid, e.to_string()).at_key("path"))?;
    let knots = job.pcm.knots.unwrap_or(DEFAULT_KNOTS);
    let mut timings = PcmTimings::default();
    let started = Instant::now();
    let mut first = TaskPathPoint::new(robot.task());
    path.eval(0.0, &mut first);
    let target = IkTarget::from_task_value(robot.task(), first.value())
        .map_err(|e| PlanError::new(PlanErrorKind::Invalid, e.to_string()).at_key("path"))?;
    let ((grid, start, fixed), notes) = super::on_a_branch(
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
            .map(|g| {
                let q0 = g.joint(0).q.clone();
                (g, q0, fixed.to_vec())
            })
            .map_err(|e| grid_error(&path, &e))
        },
    )?;
    timings.grid = ms(started);
    options.report(Stage::Planning, 0.3);
    let cancelled = || options.cancelled();
    if cancelled() {
        return Err(PlanError::new(
            PlanErrorKind::Cancelled,
            "planning was cancelled",
        ));
    }

    let t = Instant::now();
    let constraints = Constraints::from_limits(limits, robot.task().dim());
    let fine = constraints.rows(&grid);
    let coarse: Vec<_> = fine.iter().step_by(2).cloned().collect();
    timings.constraints = ms(t);

    let t = Instant::now();
    let mut solver = AutoSolver::new();
    let bound: AccelerationLimited = acceleration_limited(&coarse, &mut solver, &cancelled)
        .map_err(|e| reach_error(&path, e))?;
    options.report(Stage::Planning, 0.5);
    let refined = acceleration_limited(&fine, &mut solver, &cancelled)
        .map_err(|e| reach_error(&path, e))?
        .duration;
    timings.bound = ms(t);
    options.report(Stage::Planning, 0.7);

    let t = Instant::now();
    let bounds = constant_bounds(&fine).map_err(|e| bounds_error(&path, e))?;
    let trajectory = joint_trajectory(robot, &path, &bounds, &start, &fixed)?;
    timings.motion = ms(t);
    Ok(PcmPlanned {
        trajectory,
        report: PcmReport {
            method: CONSTANT_BOUNDS,
            knots,
            acceleration_limited: bound,
            refined_duration: refined,
            bounds,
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

/// The joint trajectory of `path` travelled under `bounds`.
fn joint_trajectory<'k, K: Kinematics + ?Sized>(
    robot: &'k K,
    path: &TaskPath<AnyPath>,
    bounds: &ConstantBounds,
    start: &[f64],
    fixed: &[bool],
) -> Result<PcmTrajectory<'k, K>, PlanError> {
    let law = ProfileLaw::new(bounds.profile.clone(), 1.0);
    IkTrajectory::with_fixed_joints(
        robot,
        PathAlong::new(path.clone(), law),
        start,
        IkSettings::default(),
        fixed,
    )
    .map_err(|e| {
        PlanError::new(
            PlanErrorKind::Invalid,
            format!("the motion along the path (times from its start): {e}"),
        )
        .caused_by(e)
        .at_key("path")
    })
}

impl<K: Kinematics + ?Sized> PcmPlanned<'_, K> {
    /// Slow the motion by the time factor `lambda > 1` (after a check found it over a limit
    /// between knots) and map it to the joints again.
    pub fn slow(&mut self, lambda: f64) -> Result<(), PlanError> {
        let started = Instant::now();
        let bounds = self
            .report
            .bounds
            .slowed(lambda)
            .map_err(|e| bounds_error(&self.path, e))?;
        self.trajectory =
            joint_trajectory(self.robot, &self.path, &bounds, &self.start, &self.fixed)?;
        self.report.bounds = bounds;
        self.report.slowed *= lambda;
        self.report.timings.motion += ms(started);
        Ok(())
    }
}
