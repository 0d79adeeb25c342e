//! A plane with an origin and a right-handed orthonormal frame `(u, v, n)`, in which the
//! planar shapes ([`Circle`](super::Circle), [`Helix`](super::Helix), [`Spiral`](super::Spiral))
//! are drawn.

use super::error::{PathError, finite3};
use super::vec3::{V3, add, combine, cross, dot, norm, scale, sub, unit};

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

    /// The plane through `origin` with the given normal (any length from 1e-12 up to the
    /// largest finite components: it is normalised without overflow, `direction`).
    ///
    /// The in-plane axis `u` is the world axis most nearly perpendicular to the normal (the
    /// first of x, y, z on a tie), projected into the plane and normalised; `v = n × u`. So a
    /// normal along `+z` gives `u = x`, `v = y`; along `+x` gives `u = y`, `v = z`.
    pub fn from_normal(origin: [f64; 3], normal: [f64; 3]) -> Result<Plane, PathError> {
        finite3("plane origin", origin)?;
        finite3("plane normal", normal)?;
        let n = direction("plane normal", "the normal", normal)?;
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
    /// Both are normalised (`direction`: any length of at least 1e-12) but must be orthogonal
    /// (`|û·v̂| ≤ 1e-9`); the normal is `n = û × v̂`.
    pub fn from_axes(origin: [f64; 3], u: [f64; 3], v: [f64; 3]) -> Result<Plane, PathError> {
        finite3("plane origin", origin)?;
        finite3("plane axis u", u)?;
        finite3("plane axis v", v)?;
        let u = direction("plane axis u", "the axis", u)?;
        let v = direction("plane axis v", "the axis", v)?;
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

/// The unit vector along `vector` (the `what` of a [`PathError`], `the` its name in the
/// reason), normalised without overflow or underflow: divided by its largest component before
/// its length is taken, so `[1.5e308, 1.5e308, 0]` (whose length exceeds `f64::MAX`) is the
/// direction `[1, 1, 0]/√2`, not the zero vector `1/‖v‖ = 0` would give. Refused when shorter
/// than [`MIN_DIRECTION`] (zero, or so short that its direction is rounding).
fn direction(what: &str, the: &str, vector: V3) -> Result<V3, PathError> {
    let len = norm(vector);
    match unit(vector) {
        Some(n) if len >= MIN_DIRECTION => Ok(n),
        _ => Err(PathError::Degenerate {
            what: what.into(),
            reason: format!("{the} {vector:?} has (nearly) zero length {len:e}"),
        }),
    }
}
