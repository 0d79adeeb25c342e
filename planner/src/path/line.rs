//! Straight line `P(s) = a + s·d` (thesis (4.1) with `r = s·‖d‖`; (6.2), (6.4)).

use super::error::{PathError, finite3};
use super::vec3::{V3, add, max_abs, norm, scale, sub};
use super::{Path, PathPoint};

/// Shortest accepted line, relative to the size of its coordinates.
const MIN_RELATIVE_LENGTH: f64 = 1e-12;

/// The straight line `P(s) = start + s·(end − start)`.
///
/// `P_s = end − start`, `P_ss = P_sss = 0`. The formula holds for every real `s`
/// (analytic extrapolation outside `[0, 1]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    start: V3,
    delta: V3,
}

impl Line {
    /// The line from `start` (`s = 0`) to `end` (`s = 1`).
    ///
    /// Errors on non-finite coordinates, on a zero-length line (length ≤ 1e-12 times the
    /// largest coordinate, or 1e-12 m) and on a line longer than `f64::MAX`.
    pub fn new(start: [f64; 3], end: [f64; 3]) -> Result<Line, PathError> {
        finite3("line start", start)?;
        finite3("line end", end)?;
        let delta = sub(end, start);
        if delta.iter().any(|d| !d.is_finite()) {
            return Err(too_long(start, end));
        }
        Line::with_direction(start, delta)
    }

    /// The line `P(s) = start + s·delta` (e.g. thesis (6.2): start `[0.4, −0.1, 0.3]`,
    /// delta `[0, 0.3, 0.2]`).
    pub fn with_direction(start: [f64; 3], delta: [f64; 3]) -> Result<Line, PathError> {
        finite3("line start", start)?;
        finite3("line direction", delta)?;
        finite3("line end", add(start, delta))?;
        let len = norm(delta);
        if len.is_infinite() {
            return Err(too_long(start, add(start, delta)));
        }
        let size = max_abs(start).max(max_abs(add(start, delta))).max(1.0);
        if len <= MIN_RELATIVE_LENGTH * size {
            return Err(PathError::Degenerate {
                what: "line".into(),
                reason: format!(
                    "start {start:?} and end {:?} coincide (length {len:e}): a line needs two \
                     distinct points",
                    add(start, delta)
                ),
            });
        }
        Ok(Line { start, delta })
    }

    /// The line of zero length standing at `point`: `P(s) = point`, `P_s = 0`. The position of
    /// a pure change of orientation (a pose robot turning its tool in place); [`Line::new`]
    /// refuses coinciding ends, as a path of the position alone would have no length.
    pub fn standing(point: [f64; 3]) -> Result<Line, PathError> {
        finite3("line start", point)?;
        Ok(Line {
            start: point,
            delta: [0.0; 3],
        })
    }

    /// Thesis (6.2), the Scorbot straight line: `P(s) = [0.4, 0.3s − 0.1, 0.2s + 0.3]` (m).
    pub fn thesis_6_2() -> Line {
        Line {
            start: [0.4, -0.1, 0.3],
            delta: [0.0, 0.3, 0.2],
        }
    }

    /// Thesis (6.3)–(6.4), the XY-stage line: `P(s) = [200, 100]·s` mm, here in metres and
    /// with `z = 0` (the XY stage's task is the 3-D position `(q₁, q₂, 0)`).
    pub fn thesis_6_4() -> Line {
        Line {
            start: [0.0, 0.0, 0.0],
            delta: [0.2, 0.1, 0.0],
        }
    }

    /// The start point `P(0)`.
    pub fn start(&self) -> [f64; 3] {
        self.start
    }

    /// The end point `P(1)`.
    pub fn end(&self) -> [f64; 3] {
        add(self.start, self.delta)
    }

    /// The constant tangent `P_s = end − start`.
    pub fn direction(&self) -> [f64; 3] {
        self.delta
    }
}

/// The error of a line whose length (or a component of `end − start`) exceeds `f64::MAX`.
fn too_long(start: V3, end: V3) -> PathError {
    PathError::Degenerate {
        what: "line".into(),
        reason: format!(
            "start {start:?} and end {end:?} are too far apart: the line's length (or a \
             component of end − start) exceeds the largest f64"
        ),
    }
}

impl Path for Line {
    fn eval(&self, s: f64, out: &mut PathPoint) {
        out.p = add(self.start, scale(s, self.delta));
        out.ps = self.delta;
        out.pss = [0.0; 3];
        out.psss = [0.0; 3];
    }

    /// Closed form `‖end − start‖`.
    fn length(&self) -> f64 {
        norm(self.delta)
    }
}
