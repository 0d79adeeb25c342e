//! Joint velocity limits: `|q̇ⱼ| = |q_s,j| ṡ ≤ vⱼ`, so `q_s,j² x ≤ vⱼ²` (thesis (5.12)).

use super::{Constraint, Knot, bound_speed};
use crate::pcm::rows::{KnotRows, RowSource};

/// `|q̇ⱼ| ≤ vⱼ` for every joint with a limit.
#[derive(Debug, Clone, PartialEq)]
pub struct JointVelocity {
    limits: Vec<Option<f64>>,
}

impl JointVelocity {
    /// One optional limit per joint (rad/s or m/s).
    pub fn new(limits: Vec<Option<f64>>) -> JointVelocity {
        JointVelocity { limits }
    }
}

impl Constraint for JointVelocity {
    fn add_rows(&self, knot: Knot<'_>, rows: &mut KnotRows) {
        for (j, v) in self.limits.iter().enumerate() {
            if let (Some(v), Some(&qs)) = (v, knot.joint.qs.get(j)) {
                bound_speed(rows, qs * qs, *v, RowSource::Joint(j));
            }
        }
    }
}
