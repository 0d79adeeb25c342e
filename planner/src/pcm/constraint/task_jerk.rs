//! Task jerk limits: per axis the coefficients of `x⃛ᵢ = P_s,i s⃛ + 3 P_ss,i ṡ s̈ + P_sss,i ṡ³`,
//! on the magnitude of the position the three vectors (thesis (5.14) for the process limits
//! (5.4), signed).

use super::{Constraint, Knot, xyz};
use crate::pcm::rows::{JerkConeRow, JerkRow, KnotRows, RowSource};

/// `|x⃛ᵢ| ≤ jᵢ` per task axis, and `‖(x⃛, y⃛, z⃛)‖ ≤ j` on the magnitude.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskJerk {
    axes: Vec<Option<f64>>,
    magnitude: Option<f64>,
}

impl TaskJerk {
    /// One optional limit per task axis (m/s³, rad/s³ for orientation axes), and one on the
    /// magnitude of the position's jerk.
    pub fn new(axes: Vec<Option<f64>>, magnitude: Option<f64>) -> TaskJerk {
        TaskJerk { axes, magnitude }
    }
}

impl Constraint for TaskJerk {
    fn add_rows(&self, knot: Knot<'_>, rows: &mut KnotRows) {
        let t = knot.task;
        let (ps, pss, psss) = (t.d1(), t.d2(), t.d3());
        if let Some(limit) = self.magnitude.filter(|_| ps.len() >= 3) {
            rows.jerk_cones.push(JerkConeRow {
                s: xyz(ps),
                ss3: xyz(pss).map(|v| 3.0 * v),
                sss: xyz(psss),
                limit,
                source: RowSource::TaskNorm,
            });
        }
        for (i, limit) in self.axes.iter().enumerate() {
            let (Some(limit), Some(&s), Some(&ss), Some(&sss)) =
                (limit, ps.get(i), pss.get(i), psss.get(i))
            else {
                continue;
            };
            rows.jerk.push(JerkRow {
                s,
                ss3: 3.0 * ss,
                sss,
                limit: *limit,
                source: RowSource::TaskAxis(i),
            });
        }
    }
}
