//! Joint acceleration limits: `q̈ⱼ = q_s,j u + q_ss,j x`, so `−aⱼ ≤ q_s,j u + q_ss,j x ≤ aⱼ`
//! (thesis (5.13), signed).

use super::{Constraint, Knot};
use crate::pcm::rows::{KnotRows, LinearRow, RowSource};

/// `|q̈ⱼ| ≤ aⱼ` for every joint with a limit.
#[derive(Debug, Clone, PartialEq)]
pub struct JointAcceleration {
    limits: Vec<Option<f64>>,
}

impl JointAcceleration {
    /// One optional limit per joint (rad/s² or m/s²).
    pub fn new(limits: Vec<Option<f64>>) -> JointAcceleration {
        JointAcceleration { limits }
    }
}

impl Constraint for JointAcceleration {
    fn add_rows(&self, knot: Knot<'_>, rows: &mut KnotRows) {
        let p = knot.joint;
        for (j, a) in self.limits.iter().enumerate() {
            let (Some(a), Some(&qs), Some(&qss)) = (a, p.qs.get(j), p.qss.get(j)) else {
                continue;
            };
            if qs == 0.0 && qss == 0.0 {
                continue;
            }
            rows.linear.push(LinearRow {
                a: qs,
                b: qss,
                lo: -a,
                hi: *a,
                source: RowSource::Joint(j),
            });
        }
    }
}
