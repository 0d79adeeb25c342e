//! The state of the interactive session: what the user has chosen, nothing derived.
//!
//! Kinematics computed from the state (tool pose, Jacobian) is kept apart, in
//! [`crate::eval::Evaluation`], so the state can be built and updated without a robot.

use trajgen::JointLimits;
use trajgen::kinematics::description::{Joint, JointKind};

/// Step sizes for Left/Right, in rad (revolute) or m (prismatic); `[` and `]` choose one.
pub const STEPS: [f64; 7] = [0.001, 0.005, 0.01, 0.05, 0.1, 0.2, 0.5];

/// Index into [`STEPS`] at the start of a session.
pub const DEFAULT_STEP: usize = 3;

/// One joint as the session shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct JointInfo {
    /// Name from the robot file.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Limits from the robot file.
    pub limits: JointLimits,
}

impl From<&Joint> for JointInfo {
    fn from(j: &Joint) -> JointInfo {
        JointInfo {
            name: j.name.clone(),
            kind: j.kind,
            limits: j.limits,
        }
    }
}

impl JointInfo {
    /// The middle of the position range, or 0 without position limits (where the jog starts
    /// when neither the job nor the robot file gives a start).
    pub fn home(&self) -> f64 {
        self.limits.position.map_or(0.0, |[lo, hi]| 0.5 * (lo + hi))
    }

    /// `value` moved into the position range (unchanged without position limits).
    pub fn clamp(&self, value: f64) -> f64 {
        self.limits
            .position
            .map_or(value, |[lo, hi]| value.clamp(lo, hi))
    }

    /// `"revolute"` or `"prismatic"`.
    pub fn kind_name(&self) -> &'static str {
        match self.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// The interactive session.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Robot name.
    pub robot: String,
    /// The file the robot was read from, as given.
    pub source: String,
    /// The joints, in chain order.
    pub joints: Vec<JointInfo>,
    /// The current joint vector, one value per joint.
    pub q: Vec<f64>,
    /// Where the jog starts and `r` returns to: the job's start (see
    /// [`start_configuration`](crate::app::start_configuration)), else the middle of each
    /// joint's range.
    pub home: Vec<f64>,
    /// Index of the selected joint.
    pub selected: usize,
    /// Index into [`STEPS`].
    pub step: usize,
    /// Whether the jog moves the tool along a base axis (through inverse kinematics) instead
    /// of one joint.
    pub cartesian: bool,
    /// The tool axis a Cartesian jog moves along (0 x, 1 y, 2 z).
    pub axis: usize,
    /// Whether the key help is expanded.
    pub help: bool,
    /// Whether the session should end.
    pub quit: bool,
    /// A message for the user (for example about a job file), if any.
    pub notice: Option<String>,
}

impl State {
    /// A session at the start configuration of `joints`.
    pub fn new(
        robot: String,
        source: String,
        joints: Vec<JointInfo>,
        notice: Option<String>,
    ) -> State {
        let q: Vec<f64> = joints.iter().map(JointInfo::home).collect();
        State {
            robot,
            source,
            joints,
            home: q.clone(),
            q,
            selected: 0,
            step: DEFAULT_STEP,
            cartesian: false,
            axis: 0,
            help: false,
            quit: false,
            notice,
        }
    }

    /// The current step size.
    pub fn step_size(&self) -> f64 {
        STEPS[self.step.min(STEPS.len() - 1)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn starts_in_the_middle_of_the_range() {
        let limited = JointInfo {
            name: "a".into(),
            kind: JointKind::Revolute,
            limits: JointLimits {
                position: Some([-1.0, 2.0]),
                ..JointLimits::default()
            },
        };
        let free = JointInfo {
            name: "b".into(),
            kind: JointKind::Prismatic,
            limits: JointLimits::default(),
        };
        let s = State::new("r".into(), "r.toml".into(), vec![limited, free], None);
        assert_eq!(s.q, vec![0.5, 0.0]);
        assert_eq!(s.step_size(), 0.05);
        assert_eq!(s.joints[1].kind_name(), "prismatic");
        assert_eq!(s.joints[0].clamp(3.0), 2.0);
        assert_eq!(s.joints[1].clamp(3.0), 3.0);
    }
}
