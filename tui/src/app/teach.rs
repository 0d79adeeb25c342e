//! Teaching in the jog view: the pose the jog starts from, a jog of the tool along a base
//! axis through inverse kinematics, and the jogged pose recorded as a waypoint.
//!
//! Method of a tool jog ([`jog_tool`]):
//! 1. the task value at the jogged joints, `x(q)` (the tool point, and roll, pitch, yaw for a
//!    pose robot);
//! 2. the target: the same value with the chosen coordinate (x, y or z) moved by the step, the
//!    orientation of a pose robot held;
//! 3. Newton's method with the damped pseudo-inverse of the Jacobian (thesis (3.1)–(3.5),
//!    App. B; [`IkSolver`]) seeded with the jogged joints, so the arm stays on its branch and a
//!    redundant arm near its pose; a target out of reach or beyond a joint limit is refused
//!    with the solver's reason and the joints are kept.

use trajgen::ik::{IkSettings, IkSolver, IkTarget};
use trajgen::{Kinematics, RuntimeRobot, TaskDerivatives};

use super::worker::PlanView;

/// The names of the tool axes a jog moves along, in selection order.
pub const TOOL_AXES: [&str; 3] = ["x", "y", "z"];

/// The joints of the motion at time `t` (the plot's time cursor), when `view` has samples of
/// as many joints as the robot has.
pub fn pose_at(view: &PlanView, t: f64, dof: usize) -> Option<Vec<f64>> {
    let k = view.index_at(t);
    let q: Vec<f64> = view
        .series
        .q
        .iter()
        .map(|series| series.get(k).map(|p| p.1))
        .collect::<Option<Vec<f64>>>()?;
    (q.len() == dof && q.iter().all(|v| v.is_finite())).then_some(q)
}

/// The joints that move the tool by `step` m along base axis `axis` (0 x, 1 y, 2 z) from the
/// pose at `q`, the orientation of a pose robot held (see the [module documentation](self)).
///
/// # Errors
/// An axis that is not x, y or z, or a target the solver cannot reach (out of reach, a joint
/// limit, no convergence), in words naming the axis and the step.
pub fn jog_tool(
    robot: &RuntimeRobot,
    q: &[f64],
    axis: usize,
    step: f64,
) -> Result<Vec<f64>, String> {
    let name = TOOL_AXES
        .get(axis)
        .ok_or_else(|| format!("no tool axis {axis} (x, y, z are 0, 1, 2)"))?;
    let mut d = TaskDerivatives::for_robot(robot, 0);
    robot.evaluate(q, &mut d);
    let mut value = d.value().to_vec();
    value[axis] += step;
    let refused = |why: String| format!("the tool cannot move {step:+} m along {name}: {why}");
    let target =
        IkTarget::from_task_value(robot.task(), &value).map_err(|e| refused(e.to_string()))?;
    let mut ik = IkSolver::new(robot, IkSettings::default()).map_err(|e| refused(e.to_string()))?;
    ik.solve(&target, q)
        .map(|s| s.q)
        .map_err(|e| refused(e.to_string()))
}
