//! A plane with an origin and a right-handed orthonormal frame `(u, v, n)`, in which the
//! planar shapes ([`Circle`](super::Circle), [`Helix`](super::Helix), [`Spiral`](super::Spiral))
//! are drawn.

use super::error::{PathError, finite3};
use super::vec3::{V3, add, combine, cross, dot, norm, scale, sub};

/// Smallest accepted length of a direction vector given by the user.
const MIN_DIRECTION: f64 = 1e-12;
/// Largest accepted `|û·v̂|` for in-plane axes that must be orthogonal.
const ORTHOGONALITY: f64 = 1e-9;

/// A plane through `origin` with in-plane unit axes `u`, `v` and unit normal `n = u × v`.
///
/// Angles in the plane are measured from `u` towards `v`, i.e. positive angles turn
/// counter-clockwise about `n` (right-hand rule).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    pub(crate) origin: V3,
    pub(crate) u: V3,
    pub(crate) v: V3,
    pub(crate) n: V3,
}

impl Plane {
    /// The plane `z = origin[2]` with `u = x`, `v = y`, `n = z` (world axes).
    pub fn xy(origin: [f64; 3]) -> Result<Plane, PathError> {
        finite3("plane origin", origin)?;
        Ok(Plane::xy_unchecked(origin))
    }

    /// [`Plane::xy`] for an origin known to be finite.
    pub(crate) const fn xy_unchecked(origin: V3) -> Plane {
        Plane {
            origin,
            u: [1.0, 0.0, 0.0],
            v: [0.0, 1.0, 0.0],
            n: [0.0, 0.0, 1.0],
        }
    }

    /// The plane through `origin` with the given normal (any non-zero length).
    ///
    /// The in-plane axis `u` is the world axis most nearly perpendicular to the normal (the
    /// first of x, y, z on a tie), projected into the plane and normalised; `v = n × u`. So a
    /// normal along `+z` gives `u = x`, `v = y`; along `+x` gives `u = y`, `v = z`.
    pub fn from_normal(origin: [f64; 3], normal: [f64; 3]) -> Result<Plane, PathError> {
        finite3("plane origin", origin)?;
        finite3("plane normal", normal)?;
        let len = norm(normal);
        if len.is_nan() || len < MIN_DIRECTION {
            return Err(PathError::Degenerate {
                what: "plane normal".into(),
                reason: format!("the normal {normal:?} has (nearly) zero length {len:e}"),
            });
        }
        let n = scale(1.0 / len, normal);
        let mut axis = 0;
        for i in 1..3 {
            if n[i].abs() < n[axis].abs() {
                axis = i;
            }
        }
        let mut e = [0.0; 3];
        e[axis] = 1.0;
        let projected = sub(e, scale(dot(e, n), n));
        let u = scale(1.0 / norm(projected), projected);
        let v = cross(n, u);
        Ok(Plane { origin, u, v, n })
    }

    /// The plane through `origin` spanned by the in-plane axes `u` and `v`.
    ///
    /// Both are normalised (any non-zero length is accepted) but must be orthogonal
    /// (`|û·v̂| ≤ 1e-9`); the normal is `n = û × v̂`.
    pub fn from_axes(origin: [f64; 3], u: [f64; 3], v: [f64; 3]) -> Result<Plane, PathError> {
        finite3("plane origin", origin)?;
        finite3("plane axis u", u)?;
        finite3("plane axis v", v)?;
        let (lu, lv) = (norm(u), norm(v));
        for (name, vec, len) in [("u", u, lu), ("v", v, lv)] {
            if len.is_nan() || len < MIN_DIRECTION {
                return Err(PathError::Degenerate {
                    what: format!("plane axis {name}"),
                    reason: format!("the axis {vec:?} has (nearly) zero length {len:e}"),
                });
            }
        }
        let u = scale(1.0 / lu, u);
        let v = scale(1.0 / lv, v);
        let cos = dot(u, v);
        if cos.abs() > ORTHOGONALITY {
            return Err(PathError::Degenerate {
                what: "plane axes".into(),
                reason: format!(
                    "the in-plane axes u and v must be orthogonal, but û·v̂ = {cos:e} \
                     (angle {:.6} rad)",
                    cos.clamp(-1.0, 1.0).acos()
                ),
            });
        }
        // Remove the tiny residual so that (u, v, n) is orthonormal to rounding.
        let v = sub(v, scale(cos, u));
        let v = scale(1.0 / norm(v), v);
        let n = cross(u, v);
        Ok(Plane { origin, u, v, n })
    }

    /// The origin.
    pub fn origin(&self) -> [f64; 3] {
        self.origin
    }

    /// The first in-plane unit axis (angle 0).
    pub fn u(&self) -> [f64; 3] {
        self.u
    }

    /// The second in-plane unit axis (angle π/2).
    pub fn v(&self) -> [f64; 3] {
        self.v
    }

    /// The unit normal `u × v`.
    pub fn normal(&self) -> [f64; 3] {
        self.n
    }

    /// The point `origin + a·u + b·v + c·n` (plane coordinates to Cartesian).
    pub fn point(&self, a: f64, b: f64, c: f64) -> [f64; 3] {
        add(
            self.origin,
            add(combine(a, self.u, b, self.v), scale(c, self.n)),
        )
    }
}
