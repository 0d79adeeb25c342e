//! The limits of a job in path coordinates, one module per kind (as TOPP-RA's `constraint/`).
//!
//! Each kind turns the derivatives of the joint path (`q_s`, `q_ss`, `q_sss`) or of the task
//! path (`P_s`, `P_ss`, `P_sss`) at one [`Knot`] into rows of a [`KnotRows`] by the exact chain
//! rule of thesis (5.9)–(5.11) (see [`crate::pcm::rows`]):
//!
//! * velocity ([`JointVelocity`], [`TaskVelocity`]): `y_s² x ≤ v²`, folded into `x_max`
//!   (thesis (5.12)); on a magnitude `‖P_s‖² x ≤ v²`;
//! * acceleration ([`JointAcceleration`], [`TaskAcceleration`]): `−a ≤ y_s u + y_ss x ≤ a`, a
//!   linear row in `(x, u)` (thesis (5.13)); on a magnitude the second-order cone
//!   `‖P_s u + P_ss x‖ ≤ a`;
//! * jerk ([`JointJerk`], [`TaskJerk`]): the coefficients of
//!   `y⃛ = y_s s⃛ + 3 y_ss ṡ s̈ + y_sss ṡ³`, kept exactly (thesis (5.14) in its signed form).
//!
//! The thesis writes the velocity and acceleration bounds with absolute values and divides by
//! `y_s` ((5.25)–(5.31)); the rows here are the signed forms themselves, which are exact,
//! and never divide: a coordinate with `y_s = 0` (a joint at rest along the path, a task axis
//! the path does not move) bounds `x` only through its `y_ss`, and a straight path
//! (`P_ss = 0`) gives rows in `u` alone.

mod joint_acceleration;
mod joint_jerk;
mod joint_velocity;
mod task_acceleration;
mod task_jerk;
mod task_velocity;

pub use joint_acceleration::JointAcceleration;
pub use joint_jerk::JointJerk;
pub use joint_velocity::JointVelocity;
pub use task_acceleration::TaskAcceleration;
pub use task_jerk::TaskJerk;
pub use task_velocity::TaskVelocity;

use super::rows::{KnotRows, RowSource};
use crate::ik::{JointGrid, JointPathPoint};
use crate::limits::{Limits, cartesian_axis};
use crate::path::TaskPathPoint;

/// The path's derivatives at one knot: what a constraint reads.
#[derive(Debug, Clone, Copy)]
pub struct Knot<'a> {
    /// `q`, `q_s`, `q_ss`, `q_sss` (and `s`).
    pub joint: &'a JointPathPoint,
    /// `P`, `P_s`, `P_ss`, `P_sss`.
    pub task: &'a TaskPathPoint,
}

/// One kind of limit in path coordinates.
pub trait Constraint: std::fmt::Debug + Send + Sync {
    /// Add this limit's rows at `knot` to `rows`.
    fn add_rows(&self, knot: Knot<'_>, rows: &mut KnotRows);
}

/// Fold the velocity bound `y_s² x ≤ v²` into `rows.x_max` (nothing when `y_s = 0`).
pub(crate) fn bound_speed(rows: &mut KnotRows, ys_squared: f64, v: f64, source: RowSource) {
    if ys_squared > 0.0 {
        let bound = v * v / ys_squared;
        if bound < rows.x_max {
            rows.x_max = bound;
            rows.x_max_source = Some(source);
        }
    }
}

/// The translational part (x, y, z) of a task derivative.
pub(crate) fn xyz(v: &[f64]) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

/// The limits of a job as constraints: every joint limit, every task axis limit (on the
/// magnitude of x, y, z with `norm`; orientation axes per axis).
#[derive(Debug)]
pub struct Constraints {
    list: Vec<Box<dyn Constraint>>,
}

impl Constraints {
    /// The constraints of `limits` for a task of `dim` coordinates.
    pub fn from_limits(limits: &Limits, dim: usize) -> Constraints {
        let n = limits.joint.len();
        let joint = |pick: fn(&crate::limits::JointLimits) -> Option<f64>| -> Vec<Option<f64>> {
            limits.joint.iter().map(pick).collect()
        };
        let mut list: Vec<Box<dyn Constraint>> = Vec::new();
        if n > 0 {
            list.push(Box::new(JointVelocity::new(joint(|l| l.velocity))));
            list.push(Box::new(JointAcceleration::new(joint(|l| l.acceleration))));
            list.push(Box::new(JointJerk::new(joint(|l| l.jerk))));
        }
        if let Some(c) = &limits.cartesian {
            let norm = c.norm && dim >= 3;
            let first = if norm { 3 } else { 0 };
            let axes = |order: usize| -> (Option<f64>, Vec<Option<f64>>) {
                let pick = |i: usize| cartesian_axis(c, i).as_array()[order];
                let magnitude = if norm { pick(0) } else { None };
                let per_axis = (0..dim)
                    .map(|i| if i < first { None } else { pick(i) })
                    .collect();
                (magnitude, per_axis)
            };
            let (m, a) = axes(0);
            list.push(Box::new(TaskVelocity::new(a, m)));
            let (m, a) = axes(1);
            list.push(Box::new(TaskAcceleration::new(a, m)));
            let (m, a) = axes(2);
            list.push(Box::new(TaskJerk::new(a, m)));
        }
        Constraints { list }
    }

    /// A constraint list of its own.
    pub fn new(list: Vec<Box<dyn Constraint>>) -> Constraints {
        Constraints { list }
    }

    /// The rows at one knot.
    pub fn knot_rows(&self, knot: Knot<'_>) -> KnotRows {
        let mut rows = KnotRows::new(knot.joint.s);
        for c in &self.list {
            c.add_rows(knot, &mut rows);
        }
        rows
    }

    /// The rows at every knot of `grid`.
    pub fn rows(&self, grid: &JointGrid) -> Vec<KnotRows> {
        (0..grid.len())
            .map(|k| {
                self.knot_rows(Knot {
                    joint: grid.joint(k),
                    task: grid.task(k),
                })
            })
            .collect()
    }
}
