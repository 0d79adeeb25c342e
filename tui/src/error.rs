//! The two kinds of failure of the command line and their exit codes: 2 only for a wrong
//! command line, 1 for everything the files say (unreadable, malformed, or content that
//! cannot be planned or is infeasible) and for failures of the terminal or the output.

use std::fmt;
use std::process::ExitCode;

/// Why a command failed; printed to stderr as `error: MESSAGE`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Failure {
    /// The command line is wrong: a bad argument, an option that does not fit its file, an
    /// output path that is refused (exit code 2).
    Usage(String),
    /// A file cannot be read or is malformed, its content cannot be planned (an unreachable
    /// target, waypoints that all coincide) or violates its limits, an output cannot be
    /// written, or the terminal failed (exit code 1).
    File(String),
}

impl Failure {
    /// The process exit code of this failure.
    pub fn exit_code(&self) -> ExitCode {
        match self {
            Failure::Usage(_) => ExitCode::from(2),
            Failure::File(_) => ExitCode::from(1),
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Usage(m) | Failure::File(m) => f.write_str(m),
        }
    }
}

/// The outcome of writing the output: a reader that went away (`trajtui kin ... | head`) is not
/// a failure; any other write error is.
pub fn written(result: std::io::Result<()>) -> Result<(), Failure> {
    match result {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(Failure::File(format!("cannot write the output: {e}")))
        }
        _ => Ok(()),
    }
}
