//! The checks of a job's values that need no robot, shared by job files and jobs built in code:
//! the same rules give the same errors, with the file and line where the job has them.

use super::{EventAt, Job, JobError, JobErrorKind, PlannerKind, Space, Target};

/// The key of value `i` of a list at `key`: the key itself for a single value (a scalar limit),
/// `key[i]` otherwise.
fn item_key(key: &str, len: usize, i: usize) -> String {
    if len == 1 {
        key.to_string()
    } else {
        format!("{key}[{i}]")
    }
}

impl Job {
    /// At least one value (or exactly `n`), all finite.
    fn check_numbers(
        &self,
        values: &[f64],
        key: &str,
        n: Option<usize>,
        hint: &str,
    ) -> Result<(), JobError> {
        let bad_len = match n {
            Some(n) => values.len() != n,
            None => values.is_empty(),
        };
        if bad_len {
            return Err(self.error(
                key,
                JobErrorKind::Count,
                format!("expected {hint}, got {} values", values.len()),
            ));
        }
        match values.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            Some((i, x)) => Err(self.error(
                &format!("{key}[{i}]"),
                JobErrorKind::Value,
                format!("must be a finite number, got {x}"),
            )),
            None => Ok(()),
        }
    }

    /// A limit: one or more positive finite numbers.
    fn check_limit(&self, values: &Option<Vec<f64>>, key: &str) -> Result<(), JobError> {
        let Some(values) = values else { return Ok(()) };
        if values.is_empty() {
            return Err(self.error(
                key,
                JobErrorKind::Count,
                "an empty array: give one number for every axis, or one per axis",
            ));
        }
        for (i, &v) in values.iter().enumerate() {
            if !(v.is_finite() && v > 0.0) {
                return Err(self.error(
                    &item_key(key, values.len(), i),
                    JobErrorKind::Value,
                    format!("limits must be positive finite numbers, got {v}"),
                ));
            }
        }
        Ok(())
    }

    /// Everything about a job that needs no robot (SPEC.md §3); [`Job::validate`] checks the
    /// rest against the robot.
    pub(super) fn check(&self) -> Result<(), JobError> {
        if let Some(tip) = &self.tip
            && tip.trim().is_empty()
        {
            return Err(self.error("tip", JobErrorKind::Value, "the tip link name is empty"));
        }
        if self.planner == PlannerKind::Pcm && self.space == Space::Joint {
            return Err(self.error(
                "space",
                JobErrorKind::Value,
                "the pcm planner follows a Cartesian path: space must be \"cartesian\"",
            ));
        }
        let rate = self.sample_rate;
        if !(rate.is_finite() && rate > 0.0) {
            return Err(self.error(
                "sample_rate",
                JobErrorKind::Value,
                format!("the sample rate (Hz) must be a positive finite number, got {rate}"),
            ));
        }
        if let Some(q) = &self.start_joints {
            self.check_numbers(q, "start_joints", None, "one value per joint")?;
        }
        if let Some(names) = &self.hold_joints {
            for (i, name) in names.iter().enumerate() {
                if name.trim().is_empty() || names[..i].contains(name) {
                    return Err(self.error(
                        &format!("hold_joints[{i}]"),
                        JobErrorKind::Value,
                        format!("\"{name}\" is empty or named twice: give each held joint once"),
                    ));
                }
            }
        }
        if let Some(c) = &self.cartesian {
            self.check_limit(&c.velocity, "limits.cartesian.velocity")?;
            self.check_limit(&c.acceleration, "limits.cartesian.acceleration")?;
            self.check_limit(&c.jerk, "limits.cartesian.jerk")?;
        }
        self.check_limit(&self.joint.velocity, "limits.joint.velocity")?;
        self.check_limit(&self.joint.acceleration, "limits.joint.acceleration")?;
        self.check_limit(&self.joint.jerk, "limits.joint.jerk")?;
        self.check_waypoints()?;

        if self.path.is_some() && self.planner != PlannerKind::Pcm {
            return Err(self.error(
                "path",
                JobErrorKind::Unknown,
                format!(
                    "[path] is for planner = \"pcm\" only (this job uses \"{}\")",
                    self.planner.as_str()
                ),
            ));
        }
        let count = self.waypoints.len();
        match self.planner {
            PlannerKind::Pcm if self.path.is_none() => Err(self.error(
                "path",
                JobErrorKind::Missing,
                "planner = \"pcm\" needs a [path] table with a shape",
            )),
            PlannerKind::Ptp | PlannerKind::Lswb if count < 2 => Err(self.error(
                "waypoints",
                if count == 0 {
                    JobErrorKind::Missing
                } else {
                    JobErrorKind::Count
                },
                format!(
                    "planner = \"{}\" needs at least 2 [[waypoints]], got {count}",
                    self.planner.as_str()
                ),
            )),
            _ => Ok(()),
        }
    }

    fn check_waypoints(&self) -> Result<(), JobError> {
        let count = self.waypoints.len();
        for (i, w) in self.waypoints.iter().enumerate() {
            let base = format!("waypoints[{i}]");
            let (name, cartesian) = match &w.target {
                Target::Position(p) => {
                    self.check_numbers(p, &format!("{base}.position"), Some(3), "[x, y, z]")?;
                    ("position", true)
                }
                Target::Cylindrical { r, phi, z } => {
                    let key = format!("{base}.cylindrical");
                    self.check_numbers(&[*r, *phi, *z], &key, Some(3), "[r, phi, z]")?;
                    ("cylindrical", true)
                }
                Target::Joints(q) => {
                    let key = format!("{base}.joints");
                    self.check_numbers(q, &key, None, "one value per joint")?;
                    ("joints", false)
                }
            };
            if let Some(rpy) = &w.rpy {
                self.check_numbers(rpy, &format!("{base}.rpy"), Some(3), "[roll, pitch, yaw]")?;
            }
            if !(w.blend.is_finite() && w.blend >= 0.0) {
                return Err(self.error(
                    &format!("{base}.blend"),
                    JobErrorKind::Value,
                    format!(
                        "the blend radius must be a finite number >= 0 (m), got {}",
                        w.blend
                    ),
                ));
            }
            for (k, e) in w.events.iter().enumerate() {
                let key = format!("{base}.events[{k}]");
                if e.name.trim().is_empty() {
                    return Err(self.error(
                        &format!("{key}.name"),
                        JobErrorKind::Value,
                        "the event name is empty",
                    ));
                }
                if let EventAt::Fraction(f) = e.at {
                    let fkey = format!("{key}.fraction");
                    if !(0.0..=1.0).contains(&f) {
                        return Err(self.error(
                            &fkey,
                            JobErrorKind::Value,
                            format!("the fraction of the segment must be in [0, 1], got {f}"),
                        ));
                    }
                    if i + 1 == count {
                        return Err(self.error(
                            &fkey,
                            JobErrorKind::Value,
                            "this is the last waypoint: no segment leaves it (drop the fraction \
                             to fire the event on arrival)",
                        ));
                    }
                }
            }
            let key = format!("{base}.{name}");
            match (cartesian, self.space) {
                (false, Space::Cartesian) => {
                    return Err(self.error(
                        &key,
                        JobErrorKind::Value,
                        "joint targets need space = \"joint\" (set it, or give position = [x, y, z])",
                    ));
                }
                (true, Space::Joint) => {
                    return Err(self.error(
                        &key,
                        JobErrorKind::Value,
                        format!(
                            "{name} is a Cartesian target, but space = \"joint\": give joints = [...]"
                        ),
                    ));
                }
                _ => {}
            }
            if self.space == Space::Joint && w.rpy.is_some() {
                return Err(self.error(
                    &format!("{base}.rpy"),
                    JobErrorKind::Value,
                    "rpy is a Cartesian orientation; joint-space waypoints take joints only",
                ));
            }
            if let (Target::Joints(q), Some(Target::Joints(first))) =
                (&w.target, self.waypoints.first().map(|first| &first.target))
                && q.len() != first.len()
            {
                return Err(self.error(
                    &key,
                    JobErrorKind::Count,
                    format!(
                        "{} joint values, but waypoints[0] has {}",
                        q.len(),
                        first.len()
                    ),
                ));
            }
        }
        Ok(())
    }
}
