//! The error model every allowance is built from (see the module documentation, "Rounding and
//! time"): how far a value of a right table may be from the exact motion, and how far the
//! checker's own arithmetic may be from exact.

/// Machine epsilon ε = 2⁻⁵² (the relative spacing of doubles).
pub(super) const EPS: f64 = f64::EPSILON;

/// Rounding of a joint value or of a time derivative, and of the checker's few operations on
/// it, as a multiple of ε times its magnitude.
pub(super) const VALUE_ROUNDING: f64 = 64.0;

/// Rounding of a task coordinate, as a multiple of ε times the coordinate's scale (the
/// distance of the tool point from the origin for `x, y, z`; `max(|angle|, π)` for angles).
pub(super) const TASK_ROUNDING: f64 = 32.0;

/// The producer's time error, as a multiple of ε·|t|: a value of a right table is the exact
/// motion at a time within this of its `t`.
pub(super) const TIME_JITTER: f64 = 2.0;

/// Largest time error of a value sampled at `t`, s.
pub(super) fn jitter(t: f64) -> f64 {
    TIME_JITTER * EPS * t.abs()
}

/// Rounding allowance of a sum of terms of the given magnitudes.
pub(super) fn rounding(magnitudes: f64) -> f64 {
    VALUE_ROUNDING * EPS * magnitudes
}
