//! Task velocity limits: per axis `P_s,i² x ≤ vᵢ²`; on the magnitude of the position
//! `‖P_s‖² x ≤ v²` (thesis (5.12) for the process limits (5.4)).

use super::{Constraint, Knot, bound_speed, xyz};
use crate::pcm::rows::{KnotRows, RowSource};

/// `|ẋᵢ| ≤ vᵢ` per task axis, and `‖(ẋ, ẏ, ż)‖ ≤ v` on the magnitude.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskVelocity {
    axes: Vec<Option<f64>>,
    magnitude: Option<f64>,
}

impl TaskVelocity {
    /// One optional limit per task axis (m/s, rad/s for orientation axes), and one on the
    /// magnitude of the position's velocity.
    pub fn new(axes: Vec<Option<f64>>, magnitude: Option<f64>) -> TaskVelocity {
        TaskVelocity { axes, magnitude }
    }
}

impl Constraint for TaskVelocity {
    fn add_rows(&self, knot: Knot<'_>, rows: &mut KnotRows) {
        let ps = knot.task.d1();
        if let Some(v) = self.magnitude.filter(|_| ps.len() >= 3) {
            let squared = xyz(ps).iter().map(|c| c * c).sum();
            bound_speed(rows, squared, v, RowSource::TaskNorm);
        }
        for (i, v) in self.axes.iter().enumerate() {
            if let (Some(v), Some(&d)) = (v, ps.get(i)) {
                bound_speed(rows, d * d, *v, RowSource::TaskAxis(i));
            }
        }
    }
}
