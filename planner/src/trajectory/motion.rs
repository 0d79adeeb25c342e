//! Task-space motions: what a Cartesian planner produces before inverse kinematics.
//!
//! A [`TaskMotion`] is the tool's task vector `x(t)` (position, plus roll-pitch-yaw for pose
//! robots) with its first three time derivatives, as a planner in Cartesian space produces it:
//! a path travelled by a time law ([`PathAlong`], the point-to-point line of thesis
//! (4.1)–(4.3)), or the segments and blends of LSwB. [`IkTrajectory`] maps it to the joints by
//! inverse kinematics, with `q̇, q̈, q⃛` from the Jacobian and its tensors
//! (see [`IkTrajectory`]), and is the [`Trajectory`](crate::trajectory::Trajectory) a
//! Cartesian planner returns.

use crate::TaskKind;
use crate::path::TaskPathPoint;

/// A task-space motion `x(t)` on `[0, duration]`.
///
/// Outside the interval the boundary state is held (`t < 0` and NaN: the start; `t >
/// duration`: the end).
pub trait TaskMotion {
    /// Position or pose: the task vector's kind (and dimension).
    fn task(&self) -> TaskKind;

    /// Duration, s.
    fn duration(&self) -> f64;

    /// `x(t)` and its first three time derivatives into `out` (value, `d1` = ẋ, `d2` = ẍ,
    /// `d3` = x⃛), without allocation.
    fn eval(&self, t: f64, out: &mut TaskPathPoint);

    /// Appends the times in `[0, duration]` where the motion changes phase, ascending (see
    /// [`Trajectory::phase_times`](crate::trajectory::Trajectory::phase_times)).
    fn phase_times(&self, out: &mut Vec<f64>);
}
