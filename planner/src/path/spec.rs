//! A path described by its defining numbers (a job file's `[path]` table), and the task path
//! built from it.
//!
//! [`PathGeometry`] holds a shape's parameters as a user states them (centre, radius, normal,
//! start angle, turns, ...), [`PathOrientation`] the orientation of a pose robot's tool along
//! it; [`task_path`] builds the [`TaskPath`] a planner follows, with the shape's own
//! parameter `s ∈ [0, 1]` running from the start (`s = 0`) to the end (`s = 1`), travelled rest
//! to rest. Every shape is built by its constructor here ([`Line::new`], [`Circle::new`],
//! [`Helix::new`], [`Spiral::new`], [`Spline::new`]), which checks its numbers.
//!
//! ```
//! use trajgen::TaskKind;
//! use trajgen::path::{Path, PathGeometry, PathOrientation, task_path};
//!
//! // Thesis (6.1): the Scorbot helix, radius 0.25 m about the z axis, rising 0.2085 m.
//! let helix = PathGeometry::helix([0.0, 0.0, 0.15], 0.25, 0.2085);
//! let path = task_path(&helix, &PathOrientation::None, TaskKind::Position)?;
//! let start = path.path().position(0.0);
//! assert!((start[0] - 0.25).abs() < 1e-15 && (start[2] - 0.15).abs() < 1e-15);
//! # Ok::<(), trajgen::path::PathError>(())
//! ```

use std::f64::consts::TAU;

use super::error::PathError;
use super::{
    AnyPath, Circle, Helix, Line, Orientation, Plane, Spiral, Spline, SplineEnds, TaskPath,
};
use crate::TaskKind;

/// The normal of a planar shape when none is given: `+z` (the shape lies in a horizontal
/// plane, angles start on `+x`).
pub const DEFAULT_NORMAL: [f64; 3] = [0.0, 0.0, 1.0];

/// The start angle (rad) of a planar shape when none is given.
pub const DEFAULT_START_ANGLE: f64 = 0.0;

/// The signed number of turns of a planar shape when none is given.
pub const DEFAULT_TURNS: f64 = 1.0;

/// The most turns (in magnitude) a circle, helix or spiral takes. Beyond, `f64` no longer
/// resolves the angle `2π·turns·s` near the end of the path to 1e-9 rad (its rounding,
/// `2π·turns·2⁻⁵³`, is 7e-10 rad at 1e6 turns), so the path's points are not where its
/// numbers put them; far beyond (`turns = 1e300`) the derivatives `R·(2π·turns)³` overflow.
pub const MAX_TURNS: f64 = 1e6;

/// The end conditions of the spline through a `waypoints` path's points: natural (zero
/// second derivative at both ends).
pub const WAYPOINT_SPLINE_ENDS: SplineEnds = SplineEnds::Natural;

/// The shape of a path, with its name in job files (`shape = "..."`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathShape {
    /// A straight line.
    Line,
    /// A circular arc (possibly several turns).
    Circle,
    /// A circular helix.
    Helix,
    /// A planar Archimedean spiral.
    Spiral,
    /// The C² cubic spline through points.
    Waypoints,
}

impl PathShape {
    /// Every shape, with its name in job files.
    pub const ALL: [(&'static str, PathShape); 5] = [
        ("line", PathShape::Line),
        ("circle", PathShape::Circle),
        ("helix", PathShape::Helix),
        ("spiral", PathShape::Spiral),
        ("waypoints", PathShape::Waypoints),
    ];

    /// The keys of a job file's `[path]` table for this shape, in their documented order:
    /// `shape`, the shape's parameters, then the orientation and the events (every shape takes
    /// those). The job reader refuses any other key; the session's editor writes them in this
    /// order.
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            PathShape::Line => &[
                "shape",
                "start",
                "end",
                "rpy",
                "rpy_start",
                "rpy_end",
                "events",
            ],
            PathShape::Circle => &[
                "shape",
                "centre",
                "radius",
                "normal",
                "start_angle",
                "turns",
                "rpy",
                "rpy_start",
                "rpy_end",
                "events",
            ],
            PathShape::Helix => &[
                "shape",
                "centre",
                "radius",
                "normal",
                "start_angle",
                "turns",
                "rise",
                "rpy",
                "rpy_start",
                "rpy_end",
                "events",
            ],
            PathShape::Spiral => &[
                "shape",
                "centre",
                "normal",
                "start_radius",
                "end_radius",
                "start_angle",
                "turns",
                "rpy",
                "rpy_start",
                "rpy_end",
                "events",
            ],
            PathShape::Waypoints => &["shape", "points", "rpy", "rpy_start", "rpy_end", "events"],
        }
    }

    /// The name in job files.
    pub fn as_str(self) -> &'static str {
        match self {
            PathShape::Line => "line",
            PathShape::Circle => "circle",
            PathShape::Helix => "helix",
            PathShape::Spiral => "spiral",
            PathShape::Waypoints => "waypoints",
        }
    }
}

/// The position part of a path, by shape, with the parameters a user gives (m and rad).
///
/// The planar shapes lie in the plane [`Plane::from_normal`]`(centre, normal)`; their angles
/// are measured from that plane's `u` axis (`+x` for a normal along `+z`) towards `v`, and
/// positive turns wind counter-clockwise about the normal.
#[derive(Debug, Clone, PartialEq)]
pub enum PathGeometry {
    /// `P(s) = start + s·(end − start)`.
    Line {
        /// The start point `P(0)` (m).
        start: [f64; 3],
        /// The end point `P(1)` (m).
        end: [f64; 3],
    },
    /// A circular arc of `turns` turns from `start_angle`.
    Circle {
        /// The centre (m).
        centre: [f64; 3],
        /// The radius (m), `> 0`.
        radius: f64,
        /// The normal of the circle's plane (any non-zero length).
        normal: [f64; 3],
        /// The angle of the start point (rad, from the plane's `u` axis).
        start_angle: f64,
        /// The signed number of turns, non-zero (may be fractional: 0.25 is a quarter arc).
        turns: f64,
    },
    /// A circular helix: the circle's parameters, rising `rise` along the normal.
    Helix {
        /// The centre of the base circle, at `s = 0` (m).
        centre: [f64; 3],
        /// The radius (m), `> 0`.
        radius: f64,
        /// The axis (any non-zero length).
        normal: [f64; 3],
        /// The angle of the start point (rad, from the base plane's `u` axis).
        start_angle: f64,
        /// The signed number of turns, non-zero.
        turns: f64,
        /// The rise along the unit normal over the whole path (m; any sign).
        rise: f64,
    },
    /// A planar Archimedean spiral: the radius goes linearly from `start_radius` to
    /// `end_radius` while the angle turns `turns` times from `start_angle`.
    Spiral {
        /// The centre (m).
        centre: [f64; 3],
        /// The normal of the spiral's plane (any non-zero length).
        normal: [f64; 3],
        /// The radius at `s = 0` (m), `>= 0`.
        start_radius: f64,
        /// The radius at `s = 1` (m), `>= 0` (not both zero).
        end_radius: f64,
        /// The angle of the start point (rad, from the plane's `u` axis).
        start_angle: f64,
        /// The signed number of turns, non-zero.
        turns: f64,
    },
    /// The C² cubic spline through `points` (at least 2, consecutive points distinct),
    /// parameterised by normalised chord length, with [`WAYPOINT_SPLINE_ENDS`].
    Waypoints {
        /// The points passed, in order (m).
        points: Vec<[f64; 3]>,
    },
}

impl PathGeometry {
    /// The line from `start` to `end`.
    pub fn line(start: [f64; 3], end: [f64; 3]) -> PathGeometry {
        PathGeometry::Line { start, end }
    }

    /// One full counter-clockwise turn of a circle about `+z`, starting on `+x` of `centre`
    /// (the defaults: [`DEFAULT_NORMAL`], [`DEFAULT_START_ANGLE`], [`DEFAULT_TURNS`]).
    pub fn circle(centre: [f64; 3], radius: f64) -> PathGeometry {
        PathGeometry::Circle {
            centre,
            radius,
            normal: DEFAULT_NORMAL,
            start_angle: DEFAULT_START_ANGLE,
            turns: DEFAULT_TURNS,
        }
    }

    /// One full counter-clockwise turn of a helix about `+z`, starting on `+x` of `centre`
    /// and rising `rise` (the defaults of [`PathGeometry::circle`]).
    pub fn helix(centre: [f64; 3], radius: f64, rise: f64) -> PathGeometry {
        PathGeometry::Helix {
            centre,
            radius,
            normal: DEFAULT_NORMAL,
            start_angle: DEFAULT_START_ANGLE,
            turns: DEFAULT_TURNS,
            rise,
        }
    }

    /// One full counter-clockwise turn of a spiral about `+z` from `start_radius` to
    /// `end_radius`, starting in the direction `+x` from `centre` (the defaults of
    /// [`PathGeometry::circle`]).
    pub fn spiral(centre: [f64; 3], start_radius: f64, end_radius: f64) -> PathGeometry {
        PathGeometry::Spiral {
            centre,
            normal: DEFAULT_NORMAL,
            start_radius,
            end_radius,
            start_angle: DEFAULT_START_ANGLE,
            turns: DEFAULT_TURNS,
        }
    }

    /// The spline through `points`.
    pub fn waypoints(points: impl Into<Vec<[f64; 3]>>) -> PathGeometry {
        PathGeometry::Waypoints {
            points: points.into(),
        }
    }

    /// The shape.
    pub fn shape(&self) -> PathShape {
        match self {
            PathGeometry::Line { .. } => PathShape::Line,
            PathGeometry::Circle { .. } => PathShape::Circle,
            PathGeometry::Helix { .. } => PathShape::Helix,
            PathGeometry::Spiral { .. } => PathShape::Spiral,
            PathGeometry::Waypoints { .. } => PathShape::Waypoints,
        }
    }

    /// The position path, built by the shape's constructor (which checks every number).
    pub fn path(&self) -> Result<AnyPath, PathError> {
        Ok(match self {
            PathGeometry::Line { start, end } => AnyPath::Line(Line::new(*start, *end)?),
            PathGeometry::Circle {
                centre,
                radius,
                normal,
                start_angle,
                turns,
            } => {
                super::error::turns("circle turns", *turns)?;
                let sweep = TAU * turns;
                let plane = Plane::from_normal(*centre, *normal)?;
                AnyPath::Circle(Circle::new(plane, *radius, *start_angle, sweep)?)
            }
            PathGeometry::Helix {
                centre,
                radius,
                normal,
                start_angle,
                turns,
                rise,
            } => {
                let plane = Plane::from_normal(*centre, *normal)?;
                AnyPath::Helix(Helix::new(plane, *radius, *start_angle, *turns, *rise)?)
            }
            PathGeometry::Spiral {
                centre,
                normal,
                start_radius,
                end_radius,
                start_angle,
                turns,
            } => {
                let plane = Plane::from_normal(*centre, *normal)?;
                AnyPath::Spiral(Spiral::new(
                    plane,
                    *start_radius,
                    *end_radius,
                    *start_angle,
                    *turns,
                )?)
            }
            PathGeometry::Waypoints { points } => {
                AnyPath::Spline(Spline::new(points, WAYPOINT_SPLINE_ENDS)?)
            }
        })
    }
}

/// The orientation of the tool along a path (pose robots; position robots take none).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum PathOrientation {
    /// No orientation: the robot's task is a position.
    #[default]
    None,
    /// The constant orientation `[roll, pitch, yaw]` (rad, `R = Rz(yaw)·Ry(pitch)·Rx(roll)`).
    Fixed([f64; 3]),
    /// From `start` (`s = 0`) to `end` (`s = 1`), turned the short way at a constant angular
    /// rate in `s` ([`Orientation::geodesic`]).
    Turn {
        /// Roll, pitch, yaw at the start (rad).
        start: [f64; 3],
        /// Roll, pitch, yaw at the end (rad).
        end: [f64; 3],
    },
}

impl PathOrientation {
    /// The orientation along the path, `None` for [`PathOrientation::None`].
    pub fn orientation(&self) -> Result<Option<Orientation>, PathError> {
        match *self {
            PathOrientation::None => Ok(None),
            PathOrientation::Fixed(rpy) => Orientation::fixed(rpy).map(Some),
            PathOrientation::Turn { start, end } => Orientation::geodesic(start, end).map(Some),
        }
    }
}

/// The task path of `geometry` with `orientation` for a robot whose task is `task`: the
/// position path from [`PathGeometry::path`], `s ∈ [0, 1]` from its start to its end, and
/// for a pose task the orientation ([`TaskPath::for_task`]: a pose task needs one, a position
/// task refuses one).
pub fn task_path(
    geometry: &PathGeometry,
    orientation: &PathOrientation,
    task: TaskKind,
) -> Result<TaskPath<AnyPath>, PathError> {
    TaskPath::for_task(task, geometry.path()?, orientation.orientation()?)
}
