//! Joint jerk limits: `q⃛ⱼ = q_s,j s⃛ + 3 q_ss,j ṡ s̈ + q_sss,j ṡ³` (thesis (5.14), signed): not
//! convex in `(x, u)`, so the coefficients are kept for the jerk-limited motion.

use super::{Constraint, Knot};
use crate::pcm::rows::{JerkRow, KnotRows, RowSource};

/// `|q⃛ⱼ| ≤ jⱼ` for every joint with a limit.
#[derive(Debug, Clone, PartialEq)]
pub struct JointJerk {
    limits: Vec<Option<f64>>,
}

impl JointJerk {
    /// One optional limit per joint (rad/s³ or m/s³).
    pub fn new(limits: Vec<Option<f64>>) -> JointJerk {
        JointJerk { limits }
    }
}

impl Constraint for JointJerk {
    fn add_rows(&self, knot: Knot<'_>, rows: &mut KnotRows) {
        let p = knot.joint;
        for (j, limit) in self.limits.iter().enumerate() {
            let (Some(limit), Some(&s), Some(&ss), Some(&sss)) =
                (limit, p.qs.get(j), p.qss.get(j), p.qsss.get(j))
            else {
                continue;
            };
            rows.jerk.push(JerkRow {
                s,
                ss3: 3.0 * ss,
                sss,
                limit: *limit,
                source: RowSource::Joint(j),
            });
        }
    }
}
