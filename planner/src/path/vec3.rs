//! Small `[f64; 3]` helpers shared by the path shapes (private).

/// Three-vector.
pub(crate) type V3 = [f64; 3];

pub(crate) fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(crate) fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn scale(k: f64, a: V3) -> V3 {
    [k * a[0], k * a[1], k * a[2]]
}

/// `x·a + y·b`.
pub(crate) fn combine(x: f64, a: V3, y: f64, b: V3) -> V3 {
    [
        x * a[0] + y * b[0],
        x * a[1] + y * b[1],
        x * a[2] + y * b[2],
    ]
}

pub(crate) fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The Euclidean length (`hypot`: no overflow in the squares; `inf` only where the length
/// itself exceeds `f64::MAX`).
pub(crate) fn norm(a: V3) -> f64 {
    a[0].hypot(a[1]).hypot(a[2])
}

/// Largest absolute component.
pub(crate) fn max_abs(a: V3) -> f64 {
    a[0].abs().max(a[1].abs()).max(a[2].abs())
}

/// The unit vector along `a`, normalised without overflow or underflow: divided by its largest
/// component first, then by the length of that (between 1 and √3), so a finite non-zero `a`
/// always has a direction, whatever its size (`[1.5e308, 1.5e308, 0]` is `[1, 1, 0]/√2`).
/// `None` for a zero or non-finite vector.
pub(crate) fn unit(a: V3) -> Option<V3> {
    let m = max_abs(a);
    if m == 0.0 || !m.is_finite() {
        return None;
    }
    let w = [a[0] / m, a[1] / m, a[2] / m];
    Some(scale(1.0 / norm(w), w))
}
