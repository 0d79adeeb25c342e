//! Errors in jobs: the file (none for a job built in code), the line where known, the dotted key
//! and the problem.

use std::fmt;
use std::path::{Path, PathBuf};

use trajgen_kinematics::description::DescriptionError;

/// What kind of problem a job file has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum JobErrorKind {
    /// The job file cannot be read.
    Io,
    /// The TOML is malformed (or the file is not UTF-8 text).
    Syntax,
    /// A key the job format does not have.
    Unknown,
    /// A required key is missing.
    Missing,
    /// A value of the wrong type (a string where a number belongs, ...).
    Type,
    /// A value out of range: non-finite, non-positive, an unknown name, outside a limit.
    Value,
    /// The wrong number of values (joint values per waypoint, per-joint or per-axis limits).
    Count,
    /// The robot file is missing, unreadable or invalid.
    Robot,
}

/// An error in a job.
///
/// Displays as `file:line: key: message` (the line and key are left out where unknown, the file
/// for a job built in code: `waypoints[1].blend: message`). Array indices in `key` are 0-based,
/// as in `waypoints[0].joints[2]`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", render(.file.as_deref(), *.line, .key, .message))]
pub struct JobError {
    /// The job file; `None` for a job built in code.
    pub file: Option<PathBuf>,
    /// 1-based line in the job file, where known.
    pub line: Option<usize>,
    /// The dotted key the problem is at, e.g. `limits.joint.velocity[1]`; empty if none.
    pub key: String,
    /// The kind of problem.
    pub kind: JobErrorKind,
    /// What is wrong, in words a motion engineer can act on.
    pub message: String,
    /// The robot file's own error, for [`JobErrorKind::Robot`].
    #[source]
    pub robot_error: Option<Box<DescriptionError>>,
}

fn render(file: Option<&Path>, line: Option<usize>, key: &str, message: &str) -> String {
    let mut parts = Vec::new();
    match (file, line) {
        (Some(file), Some(line)) => parts.push(format!("{}:{line}", file.display())),
        (Some(file), None) => parts.push(file.display().to_string()),
        (None, Some(line)) => parts.push(format!("line {line}")),
        (None, None) => {}
    }
    if !key.is_empty() {
        parts.push(key.to_string());
    }
    parts.push(message.to_string());
    parts.join(": ")
}

impl JobError {
    /// A new error without a robot cause; `file` is `None` for a job built in code.
    pub fn new(
        file: Option<&Path>,
        line: Option<usize>,
        key: impl Into<String>,
        kind: JobErrorKind,
        message: impl Into<String>,
    ) -> JobError {
        JobError {
            file: file.map(Path::to_path_buf),
            line,
            key: key.into(),
            kind,
            message: message.into(),
            robot_error: None,
        }
    }
}

impl fmt::Display for JobErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            JobErrorKind::Io => "io",
            JobErrorKind::Syntax => "syntax",
            JobErrorKind::Unknown => "unknown key",
            JobErrorKind::Missing => "missing key",
            JobErrorKind::Type => "wrong type",
            JobErrorKind::Value => "bad value",
            JobErrorKind::Count => "wrong number of values",
            JobErrorKind::Robot => "robot",
        };
        f.write_str(s)
    }
}

pub(crate) use trajgen_kinematics::description::error::line_of;
