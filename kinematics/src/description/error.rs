//! Errors in robot descriptions: always with the file, the line where known, and the problem.

use std::fmt;
use std::path::{Path, PathBuf};

/// What kind of problem a robot file has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The file cannot be read.
    Io,
    /// The file type is not recognised.
    Format,
    /// The TOML or XML is malformed.
    Syntax,
    /// A required key or element is missing.
    Missing,
    /// A key, element or attribute the format does not have.
    Unknown,
    /// A value of the wrong type, or a number that is malformed, non-finite or out of range.
    Value,
    /// A joint type the engine does not know.
    JointType,
    /// URDF: the requested tip link is not in the tree.
    TipNotFound,
    /// URDF: the links do not form a tree (a cycle, a second root, a link with two parents,
    /// several leaves and no tip given).
    Structure,
    /// Something the file may say but the engine cannot model (URDF: a `<mimic>` joint on the
    /// chain).
    Unsupported,
}

/// An error in a robot description, naming the file, the line (1-based) where known, and what
/// is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct DescriptionError {
    /// The robot file.
    pub file: PathBuf,
    /// 1-based line number, where known.
    pub line: Option<usize>,
    /// The kind of problem.
    pub kind: ErrorKind,
    /// What is wrong, in words a motion engineer can act on.
    pub message: String,
}

impl DescriptionError {
    /// A new error.
    pub fn new(
        file: &Path,
        line: Option<usize>,
        kind: ErrorKind,
        message: String,
    ) -> DescriptionError {
        DescriptionError {
            file: file.to_path_buf(),
            line,
            kind,
            message,
        }
    }
}

impl fmt::Display for DescriptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}", self.file.display(), line, self.message),
            None => write!(f, "{}: {}", self.file.display(), self.message),
        }
    }
}

impl std::error::Error for DescriptionError {}

/// The 1-based line of byte offset `offset` in `text`.
pub fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}
