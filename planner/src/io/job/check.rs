//! The checks of a job's values that need no robot, shared by job files and jobs built in code:
//! the same rules give the same errors, with the file and line where the job has them.

use trajgen_kinematics::description::dh::norm_with_axes;

use super::{
    EventAt, Job, JobError, JobErrorKind, MAX_PCM_KNOTS, MIN_PCM_KNOTS, PathGeometry,
    PathOrientation, PathSpec, PlannerKind, Space, Target,
};
use crate::path::orientation::at_gimbal_lock;
use crate::path::spline::{chord, chord_too_short};
use crate::path::{AnyPath, Line, MAX_TURNS, Path, PathPoint, Plane};

/// The largest magnitude a job's coordinates take (m): waypoint positions and the values and
/// `s`-derivatives of a `[path]`. Far beyond any robot's reach, and small enough that the
/// product of two (a squared length, a chain rule's `P_s²`) stays finite: beyond it the
/// planners' arithmetic overflows and the failure would name another cause.
pub const MAX_COORDINATE: f64 = 1e150;

/// The shortest `[path]` (m): one micrometre, below what a manipulator resolves; the
/// path-constrained planner caps the path speed `ṡ` at 1e6 1/s, which a shorter path at any
/// usual speed would exceed.
pub const MIN_PATH_LENGTH: f64 = 1e-6;

/// The shortest chord between consecutive points of a `waypoints` path, as a fraction of the
/// chord polygon's length: the spline through a shorter chord turns within it (its curvature
/// grows as the chord shrinks), a corner the motion would have to crawl through.
pub const MIN_CHORD_FRACTION: f64 = 1e-9;

/// Path parameters at which [`Job::check`] evaluates a `[path]` for [`MAX_COORDINATE`]: the
/// ends, the breakpoints and this many interior points.
const MAGNITUDE_SAMPLES: usize = 64;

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
    pub(crate) fn check(&self) -> Result<(), JobError> {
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
            for (name, values) in [
                ("velocity", &c.velocity),
                ("acceleration", &c.acceleration),
                ("jerk", &c.jerk),
            ] {
                let key = format!("limits.cartesian.{name}");
                self.check_limit(values, &key)?;
                // With norm, the first value bounds the magnitude: others for y, z are refused.
                if c.norm
                    && let Some(&[x, y, z, ..]) = values.as_deref()
                    && (y != x || z != x)
                {
                    return Err(self.error(
                        &key,
                        JobErrorKind::Value,
                        norm_with_axes(name, [x, y, z]),
                    ));
                }
            }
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
            if let Some(p) = w.target.cartesian() {
                let key = format!(
                    "{base}.{}",
                    if matches!(w.target, Target::Position(_)) {
                        "position"
                    } else {
                        "cylindrical"
                    }
                );
                self.check_magnitude(&p, &key, "the waypoint's coordinates")?;
            }
            if let Some(rpy) = &w.rpy {
                let key = format!("{base}.rpy");
                self.check_numbers(rpy, &key, Some(3), "[roll, pitch, yaw]")?;
                self.check_gimbal(*rpy, &key)?;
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

    /// A finite non-zero number of turns, at most [`MAX_TURNS`] in magnitude.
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
        if turns.abs() > MAX_TURNS {
            return Err(self.error(
                "path.turns",
                JobErrorKind::Value,
                format!(
                    "{turns:e} turns is more than the {MAX_TURNS:e} a path takes: beyond, f64 \
                     does not resolve the angle 2π·turns·s to 1e-9 rad, so the path's points \
                     would not be where its numbers put them"
                ),
            ));
        }
        Ok(())
    }

    /// Every component of `values` at most [`MAX_COORDINATE`] in magnitude (`what` names them).
    fn check_magnitude(&self, values: &[f64], key: &str, what: &str) -> Result<(), JobError> {
        match values
            .iter()
            .find(|v| v.is_nan() || v.abs() > MAX_COORDINATE)
        {
            Some(v) => Err(self.error(
                key,
                JobErrorKind::Value,
                format!(
                    "{what} reach {v:e}, beyond {MAX_COORDINATE:e} m: no robot reaches that far, \
                     and the planners' arithmetic (squares of lengths) would overflow"
                ),
            )),
            None => Ok(()),
        }
    }

    /// An orientation off gimbal lock (pitch = ±π/2, [`at_gimbal_lock`]).
    fn check_gimbal(&self, rpy: [f64; 3], key: &str) -> Result<(), JobError> {
        if !at_gimbal_lock(rpy) {
            return Ok(());
        }
        Err(self.error(
            key,
            JobErrorKind::Value,
            format!(
                "pitch {} is ±π/2, gimbal lock: roll and yaw are not defined by the rotation \
                 there, their rates (which the limits bound) have no bound, and inverse \
                 kinematics cannot follow roll, pitch and yaw; keep the pitch off ±π/2 (a \
                 tool symmetric about its axis can be turned about that axis: the pitch of the \
                 turned orientation is off ±π/2)",
                rpy[1]
            ),
        ))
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
                    self.check_magnitude(p, &key, "the point's coordinates")?;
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
                self.check_chords(points)?;
            }
        }
        let hint = "[roll, pitch, yaw]";
        match &spec.orientation {
            PathOrientation::None => {}
            PathOrientation::Fixed(rpy) => {
                self.check_numbers(rpy, "path.rpy", Some(3), hint)?;
                self.check_gimbal(*rpy, "path.rpy")?;
            }
            PathOrientation::Turn { start, end } => {
                self.check_numbers(start, "path.rpy_start", Some(3), hint)?;
                self.check_numbers(end, "path.rpy_end", Some(3), hint)?;
                self.check_gimbal(*start, "path.rpy_start")?;
                self.check_gimbal(*end, "path.rpy_end")?;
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
        // Whatever the checks above let through is refused here.
        let path = match spec.geometry.path() {
            Ok(path) => path,
            Err(e) => {
                return Err(self.error(
                    "path",
                    JobErrorKind::Value,
                    format!("the path cannot be built: {e}"),
                ));
            }
        };
        self.check_path_size(&spec.geometry, &path)?;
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

impl Job {
    /// The chords of a `waypoints` path: none too long for `f64`, none shorter than
    /// [`MIN_CHORD_FRACTION`] of the chord polygon's length.
    fn check_chords(&self, points: &[[f64; 3]]) -> Result<(), JobError> {
        let chords: Vec<f64> = points.windows(2).map(|w| chord(w[0], w[1])).collect();
        let total: f64 = chords.iter().sum();
        for (i, &c) in chords.iter().enumerate() {
            let key = format!("path.points[{}]", i + 1);
            if c.is_infinite() || total.is_infinite() {
                return Err(self.error(
                    &key,
                    JobErrorKind::Value,
                    format!(
                        "points {i} and {} are too far apart: the length of the chords up to \
                         here exceeds the largest f64",
                        i + 1
                    ),
                ));
            }
            if c < MIN_CHORD_FRACTION * total {
                return Err(self.error(
                    &key,
                    JobErrorKind::Value,
                    format!(
                        "points {i} and {} are {c:e} m apart, {:.1e} of the path's chord length \
                         {total:e} m (less than {MIN_CHORD_FRACTION:e}): the spline through them \
                         turns within that distance, a corner the motion would have to crawl \
                         through; merge them (drop one) or space them out",
                        i + 1,
                        c / total
                    ),
                ));
            }
        }
        Ok(())
    }

    /// A built `[path]`: its values and derivatives at most [`MAX_COORDINATE`] in magnitude,
    /// its length at least [`MIN_PATH_LENGTH`]; each refused at the key that makes it so.
    fn check_path_size(&self, geometry: &PathGeometry, path: &AnyPath) -> Result<(), JobError> {
        let mut largest = 0.0f64;
        let mut point = PathPoint::default();
        let interior = (1..MAGNITUDE_SAMPLES).map(|k| k as f64 / MAGNITUDE_SAMPLES as f64);
        for s in [0.0, 1.0]
            .into_iter()
            .chain(path.breakpoints().iter().copied())
            .chain(interior)
        {
            path.eval(s, &mut point);
            for v in [point.p, point.ps, point.pss, point.psss].as_flattened() {
                largest = if v.is_nan() {
                    f64::INFINITY
                } else {
                    largest.max(v.abs())
                };
            }
        }
        if largest > MAX_COORDINATE {
            let reaches = if largest.is_finite() {
                format!("reach {largest:e}")
            } else {
                "overflow f64".to_string()
            };
            return Err(self.error(
                &largest_key(geometry),
                JobErrorKind::Value,
                format!(
                    "the path's coordinates in m (or their derivatives along it) {reaches}, \
                     beyond {MAX_COORDINATE:e}: no robot reaches that far, and the planner's \
                     arithmetic (products of two) would overflow"
                ),
            ));
        }
        let length = path.length();
        if length.is_nan() || length < MIN_PATH_LENGTH {
            let (key, what) = short_key(geometry);
            return Err(self.error(
                key,
                JobErrorKind::Value,
                format!(
                    "the path is {length:e} m long, shorter than {MIN_PATH_LENGTH:e} m ({what}): \
                     below what a robot resolves, and the path-constrained planner would need \
                     a path speed beyond its cap of 1e6 1/s"
                ),
            ));
        }
        Ok(())
    }
}

/// The key of the largest length parameter of `geometry` (the one that makes its values or
/// derivatives too large).
fn largest_key(geometry: &PathGeometry) -> String {
    let big = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let candidates: Vec<(String, f64)> = match geometry {
        PathGeometry::Line { start, end } => vec![
            ("path.start".into(), big(start)),
            ("path.end".into(), big(end)),
        ],
        PathGeometry::Circle { centre, radius, .. } => vec![
            ("path.centre".into(), big(centre)),
            ("path.radius".into(), radius.abs()),
        ],
        PathGeometry::Helix {
            centre,
            radius,
            rise,
            ..
        } => vec![
            ("path.centre".into(), big(centre)),
            ("path.radius".into(), radius.abs()),
            ("path.rise".into(), rise.abs()),
        ],
        PathGeometry::Spiral {
            centre,
            start_radius,
            end_radius,
            ..
        } => vec![
            ("path.centre".into(), big(centre)),
            ("path.start_radius".into(), start_radius.abs()),
            ("path.end_radius".into(), end_radius.abs()),
        ],
        PathGeometry::Waypoints { points } => points
            .iter()
            .enumerate()
            .map(|(i, p)| (format!("path.points[{i}]"), big(p)))
            .collect(),
    };
    candidates
        .into_iter()
        .fold(None, |best: Option<(String, f64)>, (k, v)| match best {
            Some((_, b)) if b >= v => best,
            _ => Some((k, v)),
        })
        .map_or_else(|| "path".to_string(), |(k, _)| k)
}

/// The key that makes a `[path]` too short, and why in words: the arc's turns where they are
/// a fraction of a turn (else the radius), the line's end, the spline's points.
fn short_key(geometry: &PathGeometry) -> (&'static str, String) {
    match geometry {
        PathGeometry::Line { .. } => ("path.end", "the distance from start to end".into()),
        PathGeometry::Circle { radius, turns, .. } | PathGeometry::Helix { radius, turns, .. }
            if turns.abs() < 1.0 =>
        {
            (
                "path.turns",
                format!("{turns:e} turns of radius {radius} m"),
            )
        }
        PathGeometry::Circle { radius, turns, .. } | PathGeometry::Helix { radius, turns, .. } => (
            "path.radius",
            format!("{turns} turns of radius {radius:e} m"),
        ),
        PathGeometry::Spiral { turns, .. } if turns.abs() < 1.0 => {
            ("path.turns", format!("{turns:e} turns"))
        }
        PathGeometry::Spiral { .. } => ("path.end_radius", "the spiral's radii".into()),
        PathGeometry::Waypoints { points } => (
            "path.points",
            format!("the spline through {} points", points.len()),
        ),
    }
}
