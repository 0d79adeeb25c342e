//! Cartesian paths `P(s)`, `s ∈ [0, 1]`, with exact derivatives (thesis Sec. 3.3.1, 5.2).
//!
//! A [`Path`] gives the tool position `P(s)` and its first three derivatives `P_s`, `P_ss`,
//! `P_sss`, all analytic (never finite differences), which the path-constrained planner
//! needs for velocity, acceleration and jerk along the path. Shapes:
//!
//! * [`Line`] between two points (thesis (4.1), (6.2), (6.4));
//! * [`Circle`] arc in a [`Plane`] (a predefined shape, Sec. 3.2.4);
//! * [`Helix`] about an axis (thesis (6.1));
//! * planar Archimedean [`Spiral`] (thesis (6.5));
//! * C² cubic [`Spline`] through points, by normalised chord length.
//!
//! Points may be given in Cartesian or cylindrical coordinates ([`Point`]), converted to
//! Cartesian once (Sec. 3.3.1). [`ArcLength`] reparameterises any regular path by arc length;
//! [`arc_length`] integrates `‖P_s‖`. For pose robots a [`TaskPath`] adds an
//! [`Orientation`] (fixed, or roll-pitch-yaw interpolated linearly as in thesis (4.3)) and
//! yields the task target and its derivatives as the flat m-vector (m = 3 or 6) of the
//! [`Kinematics`](crate::Kinematics) task.
//!
//! A path described by its numbers, as a job file's `[path]` table gives it, is a
//! [`PathGeometry`] with a [`PathOrientation`]; [`task_path`] builds its [`TaskPath`] over
//! [`AnyPath`], the shapes chosen at run time.
//!
//! Constructors validate their input and return [`PathError`] naming what is wrong; evaluation
//! never panics and never allocates. **Outside `[0, 1]`** every shape extrapolates
//! analytically (its formula holds for all real `s`; a spline continues its end cubics),
//! while [`ArcLength`] clamps `σ` to `[0, 1]`.
//!
//! ```
//! use trajgen::path::{Helix, Path, PathPoint};
//!
//! let helix = Helix::thesis_6_1();
//! let mut pt = PathPoint::default();
//! helix.eval(0.25, &mut pt);
//! assert!((pt.p[1] - 0.25).abs() < 1e-15);
//! assert!((helix.length() - (0.5 * std::f64::consts::PI).hypot(0.2085)).abs() < 1e-15);
//! ```

mod any;
mod arclength;
mod circle;
mod coords;
mod error;
mod helix;
mod line;
pub(crate) mod orientation;
mod plane;
mod polar;
mod spec;
mod spiral;
pub(crate) mod spline;
mod task;
mod vec3;

pub use any::AnyPath;
pub use arclength::{ArcLength, arc_length};
pub use circle::Circle;
pub use coords::{Point, cartesian_to_cylindrical, cylindrical_to_cartesian, to_cartesian_all};
pub use error::PathError;
pub use helix::Helix;
pub use line::Line;
pub use orientation::{Orientation, OrientationPoint};
pub use plane::Plane;
pub use spec::{
    DEFAULT_NORMAL, DEFAULT_START_ANGLE, DEFAULT_TURNS, MAX_TURNS, PathGeometry, PathOrientation,
    PathShape, WAYPOINT_SPLINE_ENDS, task_path,
};
pub use spiral::Spiral;
pub use spline::{Spline, SplineEnds};
pub use task::{MAX_TASK_DIM, TaskPath, TaskPathPoint};

/// Position on a path and its first three derivatives with respect to the path parameter.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathPoint {
    /// `P(s)` (m).
    pub p: [f64; 3],
    /// `P_s = dP/ds`.
    pub ps: [f64; 3],
    /// `P_ss = d²P/ds²`.
    pub pss: [f64; 3],
    /// `P_sss = d³P/ds³`.
    pub psss: [f64; 3],
}

/// A Cartesian path `P(s)`, `s ∈ [0, 1]`, with exact derivatives up to the third.
pub trait Path {
    /// Writes `P(s)`, `P_s`, `P_ss` and `P_sss` into `out` (no allocation). Outside `[0, 1]`
    /// see the implementation (module docs: shapes extrapolate, [`ArcLength`] clamps).
    fn eval(&self, s: f64, out: &mut PathPoint);

    /// [`Path::eval`], returning the point.
    fn point(&self, s: f64) -> PathPoint {
        let mut out = PathPoint::default();
        self.eval(s, &mut out);
        out
    }

    /// The position `P(s)`.
    fn position(&self, s: f64) -> [f64; 3] {
        self.point(s).p
    }

    /// The arc length over `s ∈ [0, 1]`: a closed form where the shape has one, else
    /// adaptive quadrature ([`arc_length`]).
    fn length(&self) -> f64 {
        arc_length(self, 0.0, 1.0)
    }

    /// Interior parameters in `(0, 1)`, ascending, where the path is not analytic (e.g. the
    /// spline knots, where `P_sss` jumps); quadrature splits there. Default: none.
    fn breakpoints(&self) -> &[f64] {
        &[]
    }
}

impl<P: Path + ?Sized> Path for &P {
    fn eval(&self, s: f64, out: &mut PathPoint) {
        (**self).eval(s, out);
    }
    fn length(&self) -> f64 {
        (**self).length()
    }
    fn breakpoints(&self) -> &[f64] {
        (**self).breakpoints()
    }
}

impl<P: Path + ?Sized> Path for Box<P> {
    fn eval(&self, s: f64, out: &mut PathPoint) {
        (**self).eval(s, out);
    }
    fn length(&self) -> f64 {
        (**self).length()
    }
    fn breakpoints(&self) -> &[f64] {
        (**self).breakpoints()
    }
}
