//! Checks of a job against its robot.

use trajgen_kinematics::description::{JointLimits, TaskKind};
use trajgen_kinematics::{Kinematics, RuntimeRobot};

use super::{Job, JobError, JobErrorKind, PathOrientation, Space, Target};
use crate::limits::{Limits, cartesian_value};

impl Job {
    /// Open the job's robot file (with its `tip`). A job built in code without a robot path is
    /// a [`JobErrorKind::Missing`] error at `robot`: pass its robot to the planner directly.
    pub fn open_robot(&self) -> Result<RuntimeRobot, JobError> {
        let Some(robot) = &self.robot else {
            return Err(self.error(
                "robot",
                JobErrorKind::Missing,
                "the job names no robot file: a job built in code is checked and planned with \
                 its robot directly (Job::validate(&robot), plan(&job, &robot)), or give it one \
                 with JobBuilder::robot",
            ));
        };
        let is_dh = robot
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
        if is_dh && self.tip.is_some() {
            return Err(self.error(
                "tip",
                JobErrorKind::Value,
                "tip is for URDF robots only; a DH table ends at its tool frame",
            ));
        }
        RuntimeRobot::from_file(robot, &self.load_options()).map_err(|e| {
            let mut err = self.error(
                "robot",
                JobErrorKind::Robot,
                format!("cannot load the robot {}: {e}", robot.display()),
            );
            err.robot_error = Some(Box::new(e));
            err
        })
    }

    /// Check the job against a robot: joint and task dimensions, position limits, and (in joint
    /// space) that every joint has positive velocity, acceleration and jerk limits.
    pub fn validate<K: Kinematics + ?Sized>(&self, robot: &K) -> Result<(), JobError> {
        let dof = robot.dof();
        let task = robot.task();
        let limits = robot.joint_limits();

        for (name, value) in [
            ("velocity", &self.joint.velocity),
            ("acceleration", &self.joint.acceleration),
            ("jerk", &self.joint.jerk),
        ] {
            if let Some(v) = value
                && v.len() != 1
                && v.len() != dof
            {
                return Err(self.error(
                    &format!("limits.joint.{name}"),
                    JobErrorKind::Count,
                    format!(
                        "{} values, but the robot has {dof} joints (give one number for every joint, \
                         or {dof})",
                        v.len()
                    ),
                ));
            }
        }
        if let Some(c) = &self.cartesian {
            for (name, value) in [
                ("velocity", &c.velocity),
                ("acceleration", &c.acceleration),
                ("jerk", &c.jerk),
            ] {
                if let Some(v) = value
                    && v.len() != 1
                    && v.len() != task.dim()
                {
                    return Err(self.error(
                        &format!("limits.cartesian.{name}"),
                        JobErrorKind::Count,
                        format!(
                            "{} values, but a {} task has {} axes (give one number for every axis, \
                             or {})",
                            v.len(),
                            task.as_str(),
                            task.dim(),
                            task.dim()
                        ),
                    ));
                }
            }
        }

        if let Some(q) = &self.start_joints {
            self.check_joint_values(q, "start_joints", limits)?;
        }
        if let Some(names) = &self.hold_joints {
            let free = dof.saturating_sub(names.len());
            for (i, name) in names.iter().enumerate() {
                if !(0..dof).any(|j| robot.joint_name(j) == name) {
                    let known: Vec<String> = (0..dof)
                        .map(|j| format!("\"{}\"", robot.joint_name(j)))
                        .collect();
                    return Err(self.error(
                        &format!("hold_joints[{i}]"),
                        JobErrorKind::Value,
                        format!(
                            "the robot has no joint \"{name}\" (its joints: {})",
                            known.join(", ")
                        ),
                    ));
                }
            }
            // Exactly the redundancy n − m: fewer leave the joints undetermined by the tool's
            // path (their derivatives are not those of one joint path), more leave too few
            // joints to follow it.
            let redundancy = dof.saturating_sub(task.dim());
            if names.len() != redundancy {
                let message = if redundancy == 0 {
                    format!(
                        "the arm has {dof} joints for a {}-coordinate task and no joint to \
                         spare: hold none (leave hold_joints out)",
                        task.dim()
                    )
                } else if names.len() < redundancy {
                    format!(
                        "holding {} joints leaves {free} to follow a {}-coordinate task, {} more \
                         than it determines (the joints would not be a function of the tool's \
                         path): hold exactly {redundancy} (the arm's redundancy), or leave \
                         hold_joints out to let the planner choose",
                        names.len(),
                        task.dim(),
                        free - task.dim()
                    )
                } else {
                    format!(
                        "holding {} joints leaves {free} to follow a {}-coordinate task: hold \
                         exactly {redundancy} (the arm's redundancy)",
                        names.len(),
                        task.dim()
                    )
                };
                return Err(self.error("hold_joints", JobErrorKind::Count, message));
            }
        }
        for (i, w) in self.waypoints.iter().enumerate() {
            let base = format!("waypoints[{i}]");
            match &w.target {
                Target::Joints(q) => {
                    self.check_joint_values(q, &format!("{base}.joints"), limits)?;
                }
                Target::Position(_) | Target::Cylindrical { .. } => match (task, w.rpy) {
                    (TaskKind::Pose, None) => {
                        return Err(self.error(
                            &base,
                            JobErrorKind::Missing,
                            "the robot's task is a pose: give rpy = [roll, pitch, yaw] as well",
                        ));
                    }
                    (TaskKind::Position, Some(_)) => {
                        return Err(self.error(
                            &format!("{base}.rpy"),
                            JobErrorKind::Value,
                            "the robot's task is a position only: rpy is for pose robots",
                        ));
                    }
                    _ => {}
                },
            }
        }
        if let Some(spec) = &self.path {
            self.validate_path_orientation(&spec.orientation, task)?;
        }

        if self.space == Space::Joint {
            let effective = self.effective_joint_limits(limits);
            for (j, l) in effective.iter().enumerate() {
                for (name, value) in [
                    ("velocity", l.velocity),
                    ("acceleration", l.acceleration),
                    ("jerk", l.jerk),
                ] {
                    let key = format!("limits.joint.{name}");
                    let ok = value.is_some_and(|v| v.is_finite() && v > 0.0);
                    if !ok {
                        let what = match value {
                            None => "none".to_string(),
                            Some(v) => v.to_string(),
                        };
                        return Err(self.error(
                            &format!("{key}[{j}]"),
                            JobErrorKind::Missing,
                            format!(
                                "joint {} has no positive {name} limit (robot file: {what}); a \
                                 joint-space job needs one for every joint: set {key} in the job \
                                 or in the robot file",
                                j + 1
                            ),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// `[path]`'s orientation against the robot's task: required for a pose robot, refused for
    /// a position robot (as a waypoint's `rpy`).
    fn validate_path_orientation(
        &self,
        orientation: &PathOrientation,
        task: TaskKind,
    ) -> Result<(), JobError> {
        match (task, orientation) {
            (TaskKind::Pose, PathOrientation::None) => Err(self.error(
                "path",
                JobErrorKind::Missing,
                "the robot's task is a pose: give the tool orientation in [path] as well, \
                 rpy = [roll, pitch, yaw] (constant) or rpy_start and rpy_end (turned the short \
                 way along the path)",
            )),
            (TaskKind::Position, PathOrientation::Fixed(_)) => Err(self.error(
                "path.rpy",
                JobErrorKind::Value,
                "the robot's task is a position only: rpy is for pose robots",
            )),
            (TaskKind::Position, PathOrientation::Turn { .. }) => Err(self.error(
                "path.rpy_start",
                JobErrorKind::Value,
                "the robot's task is a position only: rpy_start and rpy_end are for pose robots",
            )),
            _ => Ok(()),
        }
    }

    /// The joint limits to plan with: the job's `[limits.joint]` where given, else the robot's.
    pub fn effective_joint_limits(&self, robot: &[JointLimits]) -> Vec<JointLimits> {
        let pick =
            |over: &Option<Vec<f64>>, j: usize, own: Option<f64>| cartesian_value(over, j).or(own);
        robot
            .iter()
            .enumerate()
            .map(|(j, l)| JointLimits {
                position: l.position,
                velocity: pick(&self.joint.velocity, j, l.velocity),
                acceleration: pick(&self.joint.acceleration, j, l.acceleration),
                jerk: pick(&self.joint.jerk, j, l.jerk),
            })
            .collect()
    }

    /// Every limit the job plans with and is checked against: the effective joint limits, and
    /// the job's Cartesian limits — or, for a Cartesian job that gives none, the robot file's
    /// default process limits (a joint-space job is checked against Cartesian limits only when
    /// it states them).
    pub fn limits<K: Kinematics + ?Sized>(&self, robot: &K) -> Limits {
        let defaults = match self.space {
            Space::Cartesian => robot.cartesian_limits().cloned(),
            Space::Joint => None,
        };
        Limits {
            joint: self.effective_joint_limits(robot.joint_limits()),
            cartesian: self.cartesian.clone().or(defaults),
        }
    }

    /// One value per joint, each inside its position limits.
    fn check_joint_values(
        &self,
        q: &[f64],
        key: &str,
        limits: &[JointLimits],
    ) -> Result<(), JobError> {
        let dof = limits.len();
        if q.len() != dof {
            return Err(self.error(
                key,
                JobErrorKind::Count,
                format!("{} joint values, but the robot has {dof} joints", q.len()),
            ));
        }
        for (j, (v, l)) in q.iter().zip(limits).enumerate() {
            if let Some([lo, hi]) = l.position
                && !(lo..=hi).contains(v)
            {
                return Err(self.error(
                    key,
                    JobErrorKind::Value,
                    format!(
                        "joint {} value {v} is outside its position limits [{lo}, {hi}] \
                         (key {key}[{j}])",
                        j + 1
                    ),
                ));
            }
        }
        Ok(())
    }
}
