//! Typed errors of the LSwB planner. Waypoints are named by their 0-based index into the
//! caller's list, as `waypoints[2]` (the key of a job file); segment `k` runs from waypoint `k`
//! to the next one kept. Axes and joints count from 1 in messages.

use thiserror::Error;

use super::motion::PieceKind;
use crate::ik::GridError;
use crate::ptp::PtpError;
use crate::trajectory::MotionError;

fn piece_name(kind: PieceKind) -> &'static str {
    match kind {
        PieceKind::Segment => "segment",
        PieceKind::Blend => "blend",
    }
}

fn piece_place(kind: PieceKind, waypoint: usize) -> String {
    match kind {
        PieceKind::Segment => format!("from waypoints[{waypoint}]"),
        PieceKind::Blend => format!("at waypoints[{waypoint}]"),
    }
}

/// Why a linear-segments-with-blends motion could not be planned (thesis Sec. 4.3).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum LswbError {
    /// Fewer than two waypoints were given.
    #[error("linear segments with blends need at least 2 waypoints, got {0}")]
    TooFewWaypoints(usize),
    /// After coincident waypoints were dropped, fewer than two distinct ones remain.
    #[error("all {0} waypoints coincide: there is no segment to travel")]
    AllCoincident(usize),
    /// A waypoint has the wrong number of coordinates.
    #[error("waypoints[{waypoint}]: {got} coordinates, expected {expected}")]
    Dimension {
        /// Waypoint, 0-based.
        waypoint: usize,
        /// Coordinates expected (task axes or joints).
        expected: usize,
        /// Coordinates given.
        got: usize,
    },
    /// A waypoint coordinate is NaN or infinite.
    #[error("waypoints[{waypoint}]: coordinate {} is {value}, not a finite number", .axis + 1)]
    NonFinite {
        /// Waypoint, 0-based.
        waypoint: usize,
        /// Coordinate, 0-based.
        axis: usize,
        /// The value given.
        value: f64,
    },
    /// A blend radius is negative, NaN or infinite.
    #[error("waypoints[{waypoint}]: blend radius {radius} must be finite and >= 0")]
    InvalidRadius {
        /// Waypoint, 0-based.
        waypoint: usize,
        /// The radius given.
        radius: f64,
    },
    /// A velocity, acceleration or jerk limit is missing, or not finite and positive.
    #[error("axis {}: {what} limit {value} must be finite and > 0 (missing limits read as NaN)", .axis + 1)]
    InvalidLimit {
        /// Axis (task axis or joint), 0-based.
        axis: usize,
        /// `"velocity"`, `"acceleration"` or `"jerk"`.
        what: &'static str,
        /// The value given (NaN when missing).
        value: f64,
    },
    /// A limit list has the wrong length.
    #[error("{what} limits: {got} values for {expected} axes (give one, or one per axis)")]
    LimitCount {
        /// `"velocity"`, `"acceleration"` or `"jerk"`.
        what: &'static str,
        /// Axes of the motion.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// The one-dimensional profile of a linear segment failed.
    #[error("the segment from waypoints[{from}] to waypoints[{to}]: {error}")]
    Segment {
        /// Waypoint the segment starts at, 0-based.
        from: usize,
        /// Waypoint it ends at, 0-based.
        to: usize,
        /// The profile error.
        error: PtpError,
    },
    /// A blend came out with no positive speed (never expected: the waypoint checks keep a
    /// line of positive length between every blend and a stop).
    #[error("waypoints[{waypoint}]: the blend speed came out as {speed}, not positive")]
    BlendSpeed {
        /// Waypoint, 0-based.
        waypoint: usize,
        /// The speed.
        speed: f64,
    },
    /// The acceleration compensation is outside `[5, 15/2]`.
    #[error("acceleration compensation kappa = {0} must lie in [5, 7.5]")]
    InvalidKappa(f64),
    /// Inverse kinematics along the Cartesian motion failed.
    #[error("{0}")]
    Ik(Box<MotionError>),
    /// The joint-space geometry of a piece could not be solved (a target out of reach, a
    /// singular pose, a branch flip).
    #[error("the {} {}: {error}", piece_name(*.kind), piece_place(*.kind, *.waypoint))]
    Geometry {
        /// Segment or blend.
        kind: PieceKind,
        /// The blend's waypoint or the segment's first waypoint, 0-based.
        waypoint: usize,
        /// Why, at which parameter of the piece.
        error: Box<GridError>,
    },
    /// A piece cannot be brought within the joint (or orientation) limits by slowing it: a
    /// ratio that is not finite, or one slowing does not bring down — the arm is at or next to
    /// a singular pose there.
    #[error(
        "the {} {} cannot keep the joint limits by slowing down (a ratio of {ratio:.3e} remains): the arm is at or next to a singular pose there; move the waypoint away from it",
        piece_name(*.kind),
        piece_place(*.kind, *.waypoint)
    )]
    Unfittable {
        /// Segment or blend.
        kind: PieceKind,
        /// The blend's waypoint or the segment's first waypoint, 0-based.
        waypoint: usize,
        /// The largest ratio left.
        ratio: f64,
    },
    /// A piece would have to be slowed without end to keep the joint limits (beyond
    /// [`SLOWDOWN_SPAN`](super::SLOWDOWN_SPAN) times the joints' own move between its ends):
    /// its joint derivatives grow without bound — an arm stopping on a singular pose.
    #[error(
        "the {} {} would have to last {duration:.3e} s to keep the joint limits (the joints alone move between its ends in {joint_time:.3} s): its joint accelerations grow without bound, the arm stops on or passes next to a singular pose; move the waypoint away from it",
        piece_name(*.kind),
        piece_place(*.kind, *.waypoint)
    )]
    Endless {
        /// Segment or blend.
        kind: PieceKind,
        /// The blend's waypoint or the segment's first waypoint, 0-based.
        waypoint: usize,
        /// The duration the slowed piece would have, s.
        duration: f64,
        /// The joints' own time-optimal move between its ends, s.
        joint_time: f64,
    },
    /// The speed planning of Fig. 4.3 did not settle (never expected; reported rather than
    /// looping).
    #[error("the segment speeds did not settle after {0} recalculations")]
    NoConvergence(usize),
}

impl LswbError {
    /// The waypoint the error concerns, if one (0-based, in the list planned through; a
    /// segment's problem at the waypoint the segment runs to).
    pub fn waypoint(&self) -> Option<usize> {
        match self {
            LswbError::Dimension { waypoint, .. }
            | LswbError::NonFinite { waypoint, .. }
            | LswbError::InvalidRadius { waypoint, .. }
            | LswbError::BlendSpeed { waypoint, .. } => Some(*waypoint),
            LswbError::Segment { to, .. } => Some(*to),
            // A segment whose very start cannot be reached is its first waypoint's trouble.
            LswbError::Geometry {
                kind: PieceKind::Segment,
                waypoint,
                error,
            } if error.parameter() == 0.0 => Some(*waypoint),
            // Otherwise a segment's trouble is named at the waypoint it runs to.
            LswbError::Geometry { kind, waypoint, .. }
            | LswbError::Unfittable { kind, waypoint, .. }
            | LswbError::Endless { kind, waypoint, .. } => Some(match kind {
                PieceKind::Segment => waypoint + 1,
                PieceKind::Blend => *waypoint,
            }),
            _ => None,
        }
    }

    /// The same error with every waypoint index `i` replaced by `map(i)` (the indices of a
    /// longer list the waypoints were taken from).
    pub fn remapped(self, map: impl Fn(usize) -> usize) -> LswbError {
        match self {
            LswbError::Dimension {
                waypoint,
                expected,
                got,
            } => LswbError::Dimension {
                waypoint: map(waypoint),
                expected,
                got,
            },
            LswbError::NonFinite {
                waypoint,
                axis,
                value,
            } => LswbError::NonFinite {
                waypoint: map(waypoint),
                axis,
                value,
            },
            LswbError::InvalidRadius { waypoint, radius } => LswbError::InvalidRadius {
                waypoint: map(waypoint),
                radius,
            },
            LswbError::Segment { from, to, error } => LswbError::Segment {
                from: map(from),
                to: map(to),
                error,
            },
            LswbError::BlendSpeed { waypoint, speed } => LswbError::BlendSpeed {
                waypoint: map(waypoint),
                speed,
            },
            LswbError::Geometry {
                kind,
                waypoint,
                error,
            } => LswbError::Geometry {
                kind,
                waypoint: map(waypoint),
                error,
            },
            LswbError::Unfittable {
                kind,
                waypoint,
                ratio,
            } => LswbError::Unfittable {
                kind,
                waypoint: map(waypoint),
                ratio,
            },
            LswbError::Endless {
                kind,
                waypoint,
                duration,
                joint_time,
            } => LswbError::Endless {
                kind,
                waypoint: map(waypoint),
                duration,
                joint_time,
            },
            other => other,
        }
    }
}
