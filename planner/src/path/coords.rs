//! Input coordinates: points given in Cartesian or cylindrical coordinates, converted to
//! Cartesian once before planning (thesis Sec. 3.2.4 and 3.3.1, "coordinate transformation").

use super::error::{PathError, finite, finite3, non_negative};

/// A point as the user gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Point {
    /// Cartesian `[x, y, z]` (m).
    Cartesian([f64; 3]),
    /// Cylindrical `(r, φ, z)` about the base z axis: `r ≥ 0` (m) the distance from the axis,
    /// `φ` (rad) the angle from the x axis towards y, `z` (m) the height.
    Cylindrical {
        /// Distance from the z axis, `>= 0`.
        r: f64,
        /// Angle about the z axis from the x axis (rad).
        phi: f64,
        /// Height (m).
        z: f64,
    },
}

impl Point {
    /// The Cartesian coordinates `[x, y, z]`.
    ///
    /// Errors on non-finite values and a negative cylindrical radius.
    pub fn to_cartesian(&self) -> Result<[f64; 3], PathError> {
        match *self {
            Point::Cartesian(p) => {
                finite3("point", p)?;
                Ok(p)
            }
            Point::Cylindrical { r, phi, z } => cylindrical_to_cartesian(r, phi, z),
        }
    }
}

/// Cylindrical `(r, φ, z)` to Cartesian `[r cos φ, r sin φ, z]` (thesis Sec. 3.3.1).
///
/// Errors on non-finite values and `r < 0`.
pub fn cylindrical_to_cartesian(r: f64, phi: f64, z: f64) -> Result<[f64; 3], PathError> {
    non_negative("cylindrical r", r)?;
    finite("cylindrical phi", phi)?;
    finite("cylindrical z", z)?;
    let (sin, cos) = phi.sin_cos();
    Ok([r * cos, r * sin, z])
}

/// Cartesian `[x, y, z]` to cylindrical `(r, φ, z)` with `r ≥ 0`, `φ ∈ (−π, π]` (`φ = 0` on
/// the axis).
pub fn cartesian_to_cylindrical(p: [f64; 3]) -> (f64, f64, f64) {
    (p[0].hypot(p[1]), p[1].atan2(p[0]), p[2])
}

/// Converts every point to Cartesian; an error names the point's index.
pub fn to_cartesian_all(points: &[Point]) -> Result<Vec<[f64; 3]>, PathError> {
    points
        .iter()
        .enumerate()
        .map(|(i, p)| p.to_cartesian().map_err(|e| with_index(e, i)))
        .collect()
}

/// Prefixes the `what` of an error with `point {i}`.
fn with_index(e: PathError, i: usize) -> PathError {
    match e {
        PathError::NonFinite { what, value } => PathError::NonFinite {
            what: format!("point {i}: {what}"),
            value,
        },
        PathError::OutOfRange {
            what,
            expected,
            value,
        } => PathError::OutOfRange {
            what: format!("point {i}: {what}"),
            expected,
            value,
        },
        other => other,
    }
}
