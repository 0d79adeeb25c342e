//! [`PlanError`]: why a job could not be planned, at the job's key and line.

use std::error::Error;
use std::fmt;
use std::path::PathBuf;

use crate::ik::{GridError, IkFailure, PathIkError};

/// What kind of problem stopped the planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum PlanErrorKind {
    /// [`PlanOptions::cancel`](super::PlanOptions::cancel) was set.
    Cancelled,
    /// The job asks for a planner (or a combination) that is not available.
    Unsupported,
    /// A limit the planner needs is not given (in the job or the robot file).
    MissingLimit,
    /// Every waypoint coincides: there is nothing to travel.
    Coincident,
    /// No joint configuration reaches a target: it is out of the arm's reach.
    Unreachable,
    /// A target is reachable only with a joint outside its range (on every branch tried).
    JointRange,
    /// The arm is singular where the motion needs it to move (or stop).
    Singular,
    /// Inverse kinematics would have to change branch along the motion.
    BranchFlip,
    /// The motion cannot be brought within its limits (it would have to slow down without end).
    Limits,
    /// The planned motion could not be evaluated or sampled.
    Sampling,
    /// Input a planner refused (a value out of its domain).
    Invalid,
}

/// Why a job could not be planned.
///
/// Displays as `file:line: key: message`, like a [`JobError`](crate::io::job::JobError): the
/// key names the waypoint or limit concerned in the job's own numbering (`waypoints[1]`,
/// 0-based), the line is that key's line in the job file (neither for a job built in code).
#[derive(Debug)]
pub struct PlanError {
    /// The kind of problem.
    pub kind: PlanErrorKind,
    /// The job file, if the job was read from one.
    pub file: Option<PathBuf>,
    /// The 1-based line of [`key`](Self::key) in the job file, where known.
    pub line: Option<usize>,
    /// The job key concerned (`waypoints[2].position`, `limits.joint.jerk`); empty if none.
    pub key: String,
    /// What is wrong, in words a motion engineer can act on.
    pub message: String,
    source: Option<Box<dyn Error + Send + Sync>>,
}

impl PlanError {
    /// An error of `kind` with a message and no location.
    pub fn new(kind: PlanErrorKind, message: impl Into<String>) -> PlanError {
        PlanError {
            kind,
            file: None,
            line: None,
            key: String::new(),
            message: message.into(),
            source: None,
        }
    }

    /// The error of a plan stopped by [`PlanOptions::cancel`](super::PlanOptions::cancel).
    pub fn cancelled() -> PlanError {
        PlanError::new(PlanErrorKind::Cancelled, "planning was cancelled")
    }

    /// The same error with its cause attached.
    pub fn caused_by(mut self, source: impl Error + Send + Sync + 'static) -> PlanError {
        self.source = Some(Box::new(source));
        self
    }

    /// The same error at `key` (line and file are filled in by the planner from the job).
    pub fn at_key(mut self, key: impl Into<String>) -> PlanError {
        self.key = key.into();
        self
    }
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{}", file.display())?;
            if let Some(line) = self.line {
                write!(f, ":{line}")?;
            }
            f.write_str(": ")?;
        }
        if !self.key.is_empty() {
            write!(f, "{}: ", self.key)?;
        }
        f.write_str(&self.message)
    }
}

impl Error for PlanError {
    fn source(&self) -> Option<&(dyn Error + 'static)> {
        self.source.as_deref().map(|e| e as &(dyn Error + 'static))
    }
}

/// The plan error kind of a joint-grid failure.
pub(super) fn grid_kind(e: &GridError) -> PlanErrorKind {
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

impl From<crate::io::job::JobError> for PlanError {
    /// A job's own error (its checks, or its checks against the robot) as a plan error of
    /// kind [`PlanErrorKind::Invalid`] at the same file, line and key, with the same message
    /// (and no source repeating it).
    fn from(e: crate::io::job::JobError) -> PlanError {
        PlanError {
            kind: PlanErrorKind::Invalid,
            file: e.file,
            line: e.line,
            key: e.key,
            message: e.message,
            source: None,
        }
    }
}
