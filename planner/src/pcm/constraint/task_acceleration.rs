//! Task acceleration limits: per axis `−aᵢ ≤ P_s,i u + P_ss,i x ≤ aᵢ`, linear in `(x, u)`; on
//! the magnitude of the position the second-order cone `‖P_s u + P_ss x‖ ≤ a` (thesis (5.13)
//! for the process limits (5.4), exact where the thesis bounds the magnitude axis by axis).

use super::{Constraint, Knot, xyz};
use crate::pcm::rows::{ConeRow, KnotRows, LinearRow, RowSource};

/// `|ẍᵢ| ≤ aᵢ` per task axis, and `‖(ẍ, ÿ, z̈)‖ ≤ a` on the magnitude.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskAcceleration {
    axes: Vec<Option<f64>>,
    magnitude: Option<f64>,
}

impl TaskAcceleration {
    /// One optional limit per task axis (m/s², rad/s² for orientation axes), and one on the
    /// magnitude of the position's acceleration.
    pub fn new(axes: Vec<Option<f64>>, magnitude: Option<f64>) -> TaskAcceleration {
        TaskAcceleration { axes, magnitude }
    }
}

impl Constraint for TaskAcceleration {
    fn add_rows(&self, knot: Knot<'_>, rows: &mut KnotRows) {
        let (ps, pss) = (knot.task.d1(), knot.task.d2());
        if let Some(limit) = self.magnitude.filter(|_| ps.len() >= 3) {
            rows.cones.push(ConeRow {
                a: xyz(ps),
                b: xyz(pss),
                limit,
                source: RowSource::TaskNorm,
            });
        }
        for (i, a) in self.axes.iter().enumerate() {
            let (Some(a), Some(&s), Some(&ss)) = (a, ps.get(i), pss.get(i)) else {
                continue;
            };
            if s == 0.0 && ss == 0.0 {
                continue;
            }
            rows.linear.push(LinearRow {
                a: s,
                b: ss,
                lo: -a,
                hi: *a,
                source: RowSource::TaskAxis(i),
            });
        }
    }
}
