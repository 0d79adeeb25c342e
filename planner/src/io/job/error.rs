//! Errors in job files: always the file, the line where known, the dotted key and the problem.

use std::fmt;
use std::path::{Path, PathBuf};

use trajgen_kinematics::description::DescriptionError;

/// What kind of problem a job file has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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

/// An error in a job file.
///
/// Displays as `file:line: key: message` (the line and key are left out where unknown). Array
/// indices in `key` are 0-based, as in `waypoints[0].joints[2]`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", render(.file, *.line, .key, .message))]
pub struct JobError {
    /// The job file.
    pub file: PathBuf,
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

fn render(file: &Path, line: Option<usize>, key: &str, message: &str) -> String {
    let mut s = file.display().to_string();
    if let Some(line) = line {
        s.push_str(&format!(":{line}"));
    }
    if !key.is_empty() {
        s.push_str(&format!(": {key}"));
    }
    s.push_str(&format!(": {message}"));
    s
}

impl JobError {
    /// A new error without a robot cause.
    pub fn new(
        file: &Path,
        line: Option<usize>,
        key: impl Into<String>,
        kind: JobErrorKind,
        message: impl Into<String>,
    ) -> JobError {
        JobError {
            file: file.to_path_buf(),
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

/// The 1-based line of byte offset `offset` in `text`.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}
