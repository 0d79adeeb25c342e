//! Errors from building a path.

/// What is wrong with the input of a path constructor.
///
/// Every message names the offending input (e.g. `"circle radius"`, `"spline point 3"`), so it
/// can be shown to a user as it is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PathError {
    /// A number is NaN or infinite.
    #[error("{what} must be finite, got {value}")]
    NonFinite {
        /// The input, e.g. `"line start x"`.
        what: String,
        /// The value given.
        value: f64,
    },
    /// A number lies outside its allowed range.
    #[error("{what} must be {expected}, got {value}")]
    OutOfRange {
        /// The input, e.g. `"circle radius"`.
        what: String,
        /// The allowed range in words, e.g. `"> 0"`.
        expected: &'static str,
        /// The value given.
        value: f64,
    },
    /// The input describes no proper curve (zero-length line, parallel axes, coincident
    /// points, a path whose tangent vanishes, ...).
    #[error("{what}: {reason}")]
    Degenerate {
        /// The input, e.g. `"line"`.
        what: String,
        /// Why it is degenerate.
        reason: String,
    },
    /// Too few points for the requested construction.
    #[error("{what} needs at least {need} points, got {got}")]
    TooFewPoints {
        /// The construction, e.g. `"cubic spline"`.
        what: &'static str,
        /// The minimum number of points.
        need: usize,
        /// The number given.
        got: usize,
    },
    /// The path does not fit the task (e.g. a pose task without an orientation).
    #[error("task path: {0}")]
    Task(String),
}

/// `Ok(())` if `value` is finite, else [`PathError::NonFinite`].
pub(crate) fn finite(what: &str, value: f64) -> Result<(), PathError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(PathError::NonFinite {
            what: what.to_string(),
            value,
        })
    }
}

/// Checks every component of a three-vector; names them `"{what} x"`, `"{what} y"`, `"{what} z"`.
pub(crate) fn finite3(what: &str, v: [f64; 3]) -> Result<(), PathError> {
    for (name, x) in ["x", "y", "z"].iter().zip(v) {
        finite(&format!("{what} {name}"), x)?;
    }
    Ok(())
}

/// Checks a finite value is strictly positive.
pub(crate) fn positive(what: &str, value: f64) -> Result<(), PathError> {
    finite(what, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(PathError::OutOfRange {
            what: what.to_string(),
            expected: "> 0",
            value,
        })
    }
}

/// Checks a finite value is not zero.
pub(crate) fn nonzero(what: &str, value: f64) -> Result<(), PathError> {
    finite(what, value)?;
    if value != 0.0 {
        Ok(())
    } else {
        Err(PathError::OutOfRange {
            what: what.to_string(),
            expected: "non-zero",
            value,
        })
    }
}

/// Checks a finite value is `>= 0`.
pub(crate) fn non_negative(what: &str, value: f64) -> Result<(), PathError> {
    finite(what, value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(PathError::OutOfRange {
            what: what.to_string(),
            expected: ">= 0",
            value,
        })
    }
}

/// Checks a number of turns: finite, non-zero and at most [`MAX_TURNS`](super::MAX_TURNS) in
/// magnitude.
pub(crate) fn turns(what: &str, value: f64) -> Result<(), PathError> {
    nonzero(what, value)?;
    if value.abs() <= super::MAX_TURNS {
        Ok(())
    } else {
        Err(PathError::OutOfRange {
            what: what.to_string(),
            expected: "at most 1e6 in magnitude (MAX_TURNS: beyond, f64 does not resolve the \
                       angle 2π·turns·s to 1e-9 rad)",
            value,
        })
    }
}
