//! The two kinds of failure of the command line and their exit codes.

use std::fmt;
use std::process::ExitCode;

/// Why a command failed; printed to stderr as `error: MESSAGE`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Failure {
    /// The command line is wrong (exit code 2).
    Usage(String),
    /// A file cannot be read or is malformed, or the terminal failed (exit code 1).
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
