//! The task-space path a planner follows: position, plus roll-pitch-yaw for pose robots, as
//! the flat m-vector of the [`Kinematics`](crate::Kinematics) task (m = 3 or 6).

use super::error::PathError;
use super::orientation::{Orientation, OrientationPoint};
use super::{Path, PathPoint};
use crate::TaskKind;

/// Largest task dimension (a pose task).
pub const MAX_TASK_DIM: usize = 6;

/// The task target `x(s)` and its first three `s`-derivatives as flat vectors of the task
/// dimension m: `[x, y, z]` for a position task, `[x, y, z, roll, pitch, yaw]` for a pose task
/// (the order of [`TaskKind`] and of the kinematics' task vector).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskPathPoint {
    dim: usize,
    d: [[f64; MAX_TASK_DIM]; 4],
}

impl Default for TaskPathPoint {
    fn default() -> Self {
        TaskPathPoint::new(TaskKind::Position)
    }
}

impl TaskPathPoint {
    /// A zeroed point for a task of the given kind ([`TaskPath::eval`] also sets the kind).
    pub fn new(kind: TaskKind) -> TaskPathPoint {
        TaskPathPoint {
            dim: kind.dim(),
            d: [[0.0; MAX_TASK_DIM]; 4],
        }
    }

    /// The task dimension m (3 or 6).
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The task target `x(s)` (length m).
    pub fn value(&self) -> &[f64] {
        &self.d[0][..self.dim]
    }

    /// `x_s` (length m).
    pub fn d1(&self) -> &[f64] {
        &self.d[1][..self.dim]
    }

    /// `x_ss` (length m).
    pub fn d2(&self) -> &[f64] {
        &self.d[2][..self.dim]
    }

    /// `x_sss` (length m).
    pub fn d3(&self) -> &[f64] {
        &self.d[3][..self.dim]
    }

    /// Sets the task dimension from `kind` (the values keep their contents).
    pub fn set_kind(&mut self, kind: TaskKind) {
        self.dim = kind.dim();
    }

    /// The derivative of order `order` (0 = value, … 3) for writing, length m; an empty slice
    /// for `order > 3`. Lets any task motion (not only a [`TaskPath`]) fill a point.
    pub fn derivative_mut(&mut self, order: usize) -> &mut [f64] {
        let dim = self.dim;
        match self.d.get_mut(order) {
            Some(d) => &mut d[..dim],
            None => &mut [],
        }
    }

    /// The derivative of order `order` (0 = value, … 3), length m; an empty slice for
    /// `order > 3`.
    pub fn derivative(&self, order: usize) -> &[f64] {
        match self.d.get(order) {
            Some(d) => &d[..self.dim],
            None => &[],
        }
    }
}

/// A position [`Path`] with, for pose tasks, an [`Orientation`] along it.
///
/// Both are functions of the same `s`; wrap the position path in
/// [`ArcLength`](super::ArcLength) first to make `s` proportional to arc length.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskPath<P> {
    path: P,
    orientation: Option<Orientation>,
}

impl<P: Path> TaskPath<P> {
    /// A position task (m = 3).
    pub fn position(path: P) -> TaskPath<P> {
        TaskPath {
            path,
            orientation: None,
        }
    }

    /// A pose task (m = 6): position from `path`, roll-pitch-yaw from `orientation`.
    pub fn pose(path: P, orientation: Orientation) -> TaskPath<P> {
        TaskPath {
            path,
            orientation: Some(orientation),
        }
    }

    /// The task path for a robot's task kind: a pose task needs an orientation, a position
    /// task must not be given one.
    pub fn for_task(
        kind: TaskKind,
        path: P,
        orientation: Option<Orientation>,
    ) -> Result<TaskPath<P>, PathError> {
        match (kind, orientation) {
            (TaskKind::Position, None) => Ok(TaskPath::position(path)),
            (TaskKind::Pose, Some(o)) => Ok(TaskPath::pose(path, o)),
            (TaskKind::Position, Some(_)) => Err(PathError::Task(
                "an orientation was given, but the robot's task is position only (m = 3)".into(),
            )),
            (TaskKind::Pose, None) => Err(PathError::Task(
                "the robot's task is a pose (position and roll, pitch, yaw; m = 6): give an \
                 orientation (fixed or interpolated rpy)"
                    .into(),
            )),
        }
    }

    /// Position or pose.
    pub fn kind(&self) -> TaskKind {
        if self.orientation.is_some() {
            TaskKind::Pose
        } else {
            TaskKind::Position
        }
    }

    /// The task dimension m (3 or 6).
    pub fn dim(&self) -> usize {
        self.kind().dim()
    }

    /// The position path.
    pub fn path(&self) -> &P {
        &self.path
    }

    /// The orientation (pose tasks).
    pub fn orientation(&self) -> Option<&Orientation> {
        self.orientation.as_ref()
    }

    /// The task target and its first three derivatives at `s` (no allocation).
    pub fn eval(&self, s: f64, out: &mut TaskPathPoint) {
        let mut p = PathPoint::default();
        self.path.eval(s, &mut p);
        out.dim = self.dim();
        for (dst, src) in out.d.iter_mut().zip([p.p, p.ps, p.pss, p.psss]) {
            dst[..3].copy_from_slice(&src);
        }
        if let Some(o) = &self.orientation {
            let mut r = OrientationPoint::default();
            o.eval(s, &mut r);
            for (dst, src) in out.d.iter_mut().zip([r.rpy, r.d1, r.d2, r.d3]) {
                dst[3..].copy_from_slice(&src);
            }
        }
    }
}
