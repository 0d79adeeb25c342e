//! `[path]`: the path a `planner = "pcm"` job follows, its tool orientation and its events.

use trajgen_kinematics::description::TaskKind;

use super::{Job, JobError, JobErrorKind};
use crate::path::{AnyPath, PathGeometry, PathOrientation, PathShape, TaskPath, task_path};

/// A named I/O event along a path (`events = [{ name = "laser_on", at = 0.0 }]`).
#[derive(Debug, Clone, PartialEq)]
pub struct PathEvent {
    /// The event's name (non-empty).
    pub name: String,
    /// Where it fires: the fraction (in `[0, 1]`) of the path's length covered
    /// ([`AnyPath::parameter_at_fraction`] gives the path parameter there).
    pub at: f64,
    /// 1-based line in the job file (0 for a job built in code).
    pub line: usize,
}

impl PathEvent {
    /// The event `name` fired at the fraction `at` of the path's length.
    pub fn new(name: impl Into<String>, at: f64) -> PathEvent {
        PathEvent {
            name: name.into(),
            at,
            line: 0,
        }
    }
}

/// `[path]`: a fully specified path for the PCM planner, travelled rest to rest from its start
/// (`s = 0`) to its end (`s = 1`).
#[derive(Debug, Clone, PartialEq)]
pub struct PathSpec {
    /// The shape and its parameters.
    pub geometry: PathGeometry,
    /// The tool orientation along the path: required for pose robots, refused for position
    /// robots ([`Job::validate`]).
    pub orientation: PathOrientation,
    /// The events along the path, in the order given.
    pub events: Vec<PathEvent>,
    /// 1-based line of `[path]` (0 for a job built in code).
    pub line: usize,
}

impl PathSpec {
    /// The path `geometry`, without orientation (a position robot) and without events.
    pub fn new(geometry: PathGeometry) -> PathSpec {
        PathSpec {
            geometry,
            orientation: PathOrientation::None,
            events: Vec::new(),
            line: 0,
        }
    }

    /// The same path with the constant tool orientation `rpy = [roll, pitch, yaw]`.
    pub fn rpy(mut self, rpy: [f64; 3]) -> PathSpec {
        self.orientation = PathOrientation::Fixed(rpy);
        self
    }

    /// The same path with the tool turning the short way from `rpy_start` to `rpy_end`.
    pub fn rpy_turn(mut self, rpy_start: [f64; 3], rpy_end: [f64; 3]) -> PathSpec {
        self.orientation = PathOrientation::Turn {
            start: rpy_start,
            end: rpy_end,
        };
        self
    }

    /// The same path with one more event.
    pub fn event(mut self, event: PathEvent) -> PathSpec {
        self.events.push(event);
        self
    }

    /// The shape.
    pub fn shape(&self) -> PathShape {
        self.geometry.shape()
    }
}

impl Job {
    /// The task path of the job's `[path]` for a robot whose task is `task`
    /// ([`crate::path::task_path`]). Errors at `path` when the job has none, or when
    /// the path does not fit the task (an orientation for a position robot, none for a pose
    /// robot; [`Job::validate`] reports these at their keys first).
    pub fn task_path(&self, task: TaskKind) -> Result<TaskPath<AnyPath>, JobError> {
        let Some(spec) = &self.path else {
            return Err(self.error(
                "path",
                JobErrorKind::Missing,
                "the job has no [path] (planner = \"pcm\" needs one)",
            ));
        };
        task_path(&spec.geometry, &spec.orientation, task)
            .map_err(|e| self.error("path", JobErrorKind::Value, e.to_string()))
    }
}
