//! [`AnyPath`]: one of the shapes of this module, chosen at run time (a job file's `[path]`).

use super::{ArcLength, Circle, Helix, Line, Path, PathError, PathPoint, Spiral, Spline};

/// Any of the position paths of this module; it implements [`Path`] by delegating to the
/// shape it holds, so a planner can follow a path whose shape is only known at run time.
#[derive(Debug, Clone, PartialEq)]
pub enum AnyPath {
    /// A straight [`Line`].
    Line(Line),
    /// A circular arc ([`Circle`]).
    Circle(Circle),
    /// A [`Helix`].
    Helix(Helix),
    /// An Archimedean [`Spiral`].
    Spiral(Spiral),
    /// A cubic [`Spline`] through points.
    Spline(Spline),
}

impl AnyPath {
    /// The shape held, as a [`Path`] trait object.
    pub fn as_path(&self) -> &dyn Path {
        match self {
            AnyPath::Line(p) => p,
            AnyPath::Circle(p) => p,
            AnyPath::Helix(p) => p,
            AnyPath::Spiral(p) => p,
            AnyPath::Spline(p) => p,
        }
    }

    /// The parameter `s` where the path has covered `fraction` (in `[0, 1]`, clamped) of its
    /// length, e.g. where a job's path event (`at = fraction`) fires. Exactly `fraction` for
    /// the line, circle and helix, whose speed `‖P_s‖` is constant; from the arc-length table
    /// ([`ArcLength`]) for the spiral and the spline, which errors on a path that is not
    /// regular.
    pub fn parameter_at_fraction(&self, fraction: f64) -> Result<f64, PathError> {
        match self {
            AnyPath::Line(_) | AnyPath::Circle(_) | AnyPath::Helix(_) => {
                Ok(fraction.clamp(0.0, 1.0))
            }
            AnyPath::Spiral(_) | AnyPath::Spline(_) => {
                Ok(ArcLength::new(self)?.parameter_at(fraction))
            }
        }
    }
}

impl Path for AnyPath {
    fn eval(&self, s: f64, out: &mut PathPoint) {
        match self {
            AnyPath::Line(p) => p.eval(s, out),
            AnyPath::Circle(p) => p.eval(s, out),
            AnyPath::Helix(p) => p.eval(s, out),
            AnyPath::Spiral(p) => p.eval(s, out),
            AnyPath::Spline(p) => p.eval(s, out),
        }
    }

    fn length(&self) -> f64 {
        self.as_path().length()
    }

    fn breakpoints(&self) -> &[f64] {
        self.as_path().breakpoints()
    }
}

impl From<Line> for AnyPath {
    fn from(p: Line) -> AnyPath {
        AnyPath::Line(p)
    }
}

impl From<Circle> for AnyPath {
    fn from(p: Circle) -> AnyPath {
        AnyPath::Circle(p)
    }
}

impl From<Helix> for AnyPath {
    fn from(p: Helix) -> AnyPath {
        AnyPath::Helix(p)
    }
}

impl From<Spiral> for AnyPath {
    fn from(p: Spiral) -> AnyPath {
        AnyPath::Spiral(p)
    }
}

impl From<Spline> for AnyPath {
    fn from(p: Spline) -> AnyPath {
        AnyPath::Spline(p)
    }
}
