//! The checks of a job's values that need no robot, shared by job files and jobs built in code:
//! the same rules give the same errors, with the file and line where the job has them.

use super::{
    EventAt, Job, JobError, JobErrorKind, MAX_PCM_KNOTS, MIN_PCM_KNOTS, PathGeometry,
    PathOrientation, PathSpec, PlannerKind, Space, Target,
};
use crate::path::{Line, Plane, spline::chord_too_short};

/// The key of value `i` of a list at `key`: the key itself for a single value (a scalar limit),
/// `key[i]` otherwise.
fn item_key(key: &str, len: usize, i: usize) -> String {
    if len == 1 {
        key.to_string()
    } else {
        format!("{key}[{i}]")
    }
}

/// Why the table `[table]` (`path`, `pcm`) is refused for `planner` (any but pcm).
pub(super) fn pcm_only(table: &str, planner: PlannerKind) -> String {
    format!(
        "[{table}] is for planner = \"pcm\" only (this job uses \"{}\")",
        planner.as_str()
    )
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
        if let Some(knots) = self.pcm.knots {
            if self.planner != PlannerKind::Pcm {
                return Err(self.error(
                    "pcm.knots",
                    JobErrorKind::Unknown,
                    pcm_only("pcm", self.planner),
                ));
            }
            if !(MIN_PCM_KNOTS..=MAX_PCM_KNOTS).contains(&knots) {
                return Err(self.error(
                    "pcm.knots",
                    JobErrorKind::Value,
                    format!(
                        "knots is the number of knot intervals along the path: it must be in \
                         {MIN_PCM_KNOTS}..={MAX_PCM_KNOTS}, got {knots}"
                    ),
                ));
            }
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
                pcm_only("path", self.planner),
            ));
        }
        if let Some(spec) = &self.path {
            self.check_path(spec)?;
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

impl Job {
    /// A finite number.
    fn check_finite(&self, value: f64, key: &str, what: &str) -> Result<(), JobError> {
        if value.is_finite() {
            Ok(())
        } else {
            Err(self.error(
                key,
                JobErrorKind::Value,
                format!("{what} must be a finite number, got {value}"),
            ))
        }
    }

    /// A finite non-zero number of turns.
    fn check_turns(&self, turns: f64) -> Result<(), JobError> {
        self.check_finite(turns, "path.turns", "the number of turns")?;
        if turns == 0.0 {
            return Err(self.error(
                "path.turns",
                JobErrorKind::Value,
                "the number of turns must be non-zero (signed: negative turns wind clockwise \
                 about the normal)",
            ));
        }
        Ok(())
    }

    /// A finite radius `> 0` (`positive`) or `>= 0` at `key`.
    fn check_radius(&self, radius: f64, key: &str, positive: bool) -> Result<(), JobError> {
        let ok = radius.is_finite() && (radius > 0.0 || (!positive && radius == 0.0));
        if ok {
            return Ok(());
        }
        let range = if positive { "> 0" } else { ">= 0" };
        Err(self.error(
            key,
            JobErrorKind::Value,
            format!("the radius must be a finite number {range} (m), got {radius}"),
        ))
    }

    /// The centre, normal and start angle of a planar shape.
    fn check_plane(
        &self,
        centre: &[f64; 3],
        normal: &[f64; 3],
        start_angle: f64,
    ) -> Result<(), JobError> {
        self.check_numbers(centre, "path.centre", Some(3), "[x, y, z]")?;
        self.check_numbers(normal, "path.normal", Some(3), "[x, y, z]")?;
        if let Err(e) = Plane::from_normal(*centre, *normal) {
            return Err(self.error(
                "path.normal",
                JobErrorKind::Value,
                format!("the normal must be a non-zero vector: {e}"),
            ));
        }
        self.check_finite(start_angle, "path.start_angle", "the start angle (rad)")
    }

    /// `[path]`: every number of its shape, its orientation and its events; then the path is
    /// built, so that a checked job's path always builds.
    fn check_path(&self, spec: &PathSpec) -> Result<(), JobError> {
        match &spec.geometry {
            PathGeometry::Line { start, end } => {
                self.check_numbers(start, "path.start", Some(3), "[x, y, z]")?;
                self.check_numbers(end, "path.end", Some(3), "[x, y, z]")?;
                if let Err(e) = Line::new(*start, *end) {
                    return Err(self.error("path.end", JobErrorKind::Value, e.to_string()));
                }
            }
            PathGeometry::Circle {
                centre,
                radius,
                normal,
                start_angle,
                turns,
            } => {
                self.check_plane(centre, normal, *start_angle)?;
                self.check_radius(*radius, "path.radius", true)?;
                self.check_turns(*turns)?;
            }
            PathGeometry::Helix {
                centre,
                radius,
                normal,
                start_angle,
                turns,
                rise,
            } => {
                self.check_plane(centre, normal, *start_angle)?;
                self.check_radius(*radius, "path.radius", true)?;
                self.check_turns(*turns)?;
                self.check_finite(*rise, "path.rise", "the rise (m)")?;
            }
            PathGeometry::Spiral {
                centre,
                normal,
                start_radius,
                end_radius,
                start_angle,
                turns,
            } => {
                self.check_plane(centre, normal, *start_angle)?;
                self.check_radius(*start_radius, "path.start_radius", false)?;
                self.check_radius(*end_radius, "path.end_radius", false)?;
                if *start_radius == 0.0 && *end_radius == 0.0 {
                    return Err(self.error(
                        "path.end_radius",
                        JobErrorKind::Value,
                        "start_radius and end_radius are both 0: the spiral is a single point",
                    ));
                }
                self.check_turns(*turns)?;
            }
            PathGeometry::Waypoints { points } => {
                if points.len() < 2 {
                    return Err(self.error(
                        "path.points",
                        JobErrorKind::Count,
                        format!(
                            "a waypoints path needs at least 2 points, got {}",
                            points.len()
                        ),
                    ));
                }
                for (i, p) in points.iter().enumerate() {
                    let key = format!("path.points[{i}]");
                    self.check_numbers(p, &key, Some(3), "[x, y, z]")?;
                    if i > 0 && chord_too_short(points[i - 1], *p) {
                        return Err(self.error(
                            &key,
                            JobErrorKind::Value,
                            format!(
                                "points {} and {i} coincide ({p:?}): consecutive points must be \
                                 distinct",
                                i - 1
                            ),
                        ));
                    }
                }
            }
        }
        let hint = "[roll, pitch, yaw]";
        match &spec.orientation {
            PathOrientation::None => {}
            PathOrientation::Fixed(rpy) => self.check_numbers(rpy, "path.rpy", Some(3), hint)?,
            PathOrientation::Turn { start, end } => {
                self.check_numbers(start, "path.rpy_start", Some(3), hint)?;
                self.check_numbers(end, "path.rpy_end", Some(3), hint)?;
            }
        }
        for (k, e) in spec.events.iter().enumerate() {
            let key = format!("path.events[{k}]");
            if e.name.trim().is_empty() {
                return Err(self.error(
                    &format!("{key}.name"),
                    JobErrorKind::Value,
                    "the event name is empty",
                ));
            }
            if !(0.0..=1.0).contains(&e.at) {
                return Err(self.error(
                    &format!("{key}.at"),
                    JobErrorKind::Value,
                    format!(
                        "at is the fraction of the path's length where the event fires: it \
                         must be in [0, 1], got {}",
                        e.at
                    ),
                ));
            }
        }
        // Whatever the checks above let through (e.g. 2π·turns overflowing) is refused here.
        if let Err(e) = spec.geometry.path() {
            return Err(self.error(
                "path",
                JobErrorKind::Value,
                format!("the path cannot be built: {e}"),
            ));
        }
        if let Err(e) = spec.orientation.orientation() {
            return Err(self.error(
                "path",
                JobErrorKind::Value,
                format!("the orientation cannot be built: {e}"),
            ));
        }
        Ok(())
    }
}
