//! From TOML text to a [`Job`]: keys, types and structure, read from toml's spanned parse tree.
//!
//! The reader knows each table's keys and their types; it records the line of every key and
//! array element it reads (for [`Job::line`] and the errors of later checks). The values are
//! then checked by [`check`](super::check), the same checks as for a job built in code.

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;

use trajgen_kinematics::description::toml_read::{
    Document, ReadError, ReadErrorKind, Table, Value,
};

use super::error::{JobError, JobErrorKind, line_of};
use super::{
    CartesianLimits, Event, EventAt, Job, JointLimitOverrides, PathEvent, PathGeometry,
    PathOrientation, PathShape, PathSpec, PcmMethod, PcmOptions, PlannerKind, Space, Target,
    ThesisOptions, Transition, Waypoint,
};
use crate::path::{DEFAULT_NORMAL, DEFAULT_START_ANGLE, DEFAULT_TURNS};

/// The top-level keys of a job file.
const JOB_KEYS: [&str; 12] = [
    "robot",
    "tip",
    "planner",
    "space",
    "sample_rate",
    "seed",
    "start_joints",
    "hold_joints",
    "limits",
    "waypoints",
    "path",
    "pcm",
];

/// Reads one file: builds errors with its path and records the line of every key read.
struct Reader<'a> {
    text: &'a str,
    path: &'a Path,
    lines: BTreeMap<String, usize>,
}

impl Reader<'_> {
    fn line(&self, span: &Range<usize>) -> usize {
        line_of(self.text, span.start)
    }

    fn note(&mut self, value: &Value) {
        let line = self.line(&value.span());
        self.lines.insert(value.path().to_string(), line);
    }

    fn note_table(&mut self, table: &Table) {
        if let Some(span) = table.span() {
            let line = self.line(&span);
            self.lines.insert(table.path().to_string(), line);
        }
    }

    fn err(
        &self,
        span: Option<&Range<usize>>,
        key: &str,
        kind: JobErrorKind,
        message: impl Into<String>,
    ) -> JobError {
        JobError::new(
            Some(self.path),
            span.map(|s| self.line(s)),
            key,
            kind,
            message,
        )
    }

    /// A reader error as a job error: its kind, key and line come from the tree.
    fn fail(&self, e: ReadError) -> JobError {
        let (kind, message) = match e.kind {
            ReadErrorKind::Syntax => (
                JobErrorKind::Syntax,
                format!("malformed TOML: {}", e.message),
            ),
            ReadErrorKind::Unknown => (JobErrorKind::Unknown, e.message),
            ReadErrorKind::Missing => (JobErrorKind::Missing, e.message),
            ReadErrorKind::Type => (JobErrorKind::Type, e.message),
            _ => (JobErrorKind::Value, e.message),
        };
        self.err(e.span.as_ref(), &e.key, kind, message)
    }

    fn deny_unknown(&self, table: &Table, known: &[&str]) -> Result<(), JobError> {
        table.deny_unknown(known).map_err(|e| self.fail(e))
    }

    fn table<'a, 'i>(&mut self, value: &Value<'a, 'i>) -> Result<Table<'a, 'i>, JobError> {
        let table = value.table().map_err(|e| self.fail(e))?;
        self.note(value);
        Ok(table)
    }

    fn string(&mut self, value: &Value) -> Result<String, JobError> {
        self.note(value);
        value.str().map(str::to_string).map_err(|e| self.fail(e))
    }

    fn number(&mut self, value: &Value) -> Result<f64, JobError> {
        self.note(value);
        value.f64().map_err(|e| self.fail(e))
    }

    /// An array of numbers; every element's line is recorded.
    fn numbers(&mut self, value: &Value) -> Result<Vec<f64>, JobError> {
        self.note(value);
        let items = value.array().map_err(|e| self.fail(e))?;
        items.iter().map(|item| self.number(item)).collect()
    }

    /// Three numbers, e.g. `position = [x, y, z]`.
    fn vec3(&mut self, value: &Value, hint: &str) -> Result<[f64; 3], JobError> {
        match self.numbers(value)?.as_slice() {
            &[x, y, z] => Ok([x, y, z]),
            other => Err(self.err(
                Some(&value.span()),
                value.path(),
                JobErrorKind::Count,
                format!("expected {hint}, got {} values", other.len()),
            )),
        }
    }

    /// A limit: one number (kept as a one-element list) or an array of numbers.
    fn limit(&mut self, value: Option<Value>) -> Result<Option<Vec<f64>>, JobError> {
        let Some(value) = value else { return Ok(None) };
        if matches!(value.de(), toml::de::DeValue::Array(_)) {
            return self.numbers(&value).map(Some);
        }
        if matches!(
            value.de(),
            toml::de::DeValue::Float(_) | toml::de::DeValue::Integer(_)
        ) {
            return Ok(Some(vec![self.number(&value)?]));
        }
        Err(self.fail(value.type_error("a number or an array of numbers")))
    }

    /// Look a name up in `table`, or say which names are allowed; errors at `span`.
    fn choice<T: Copy>(
        &self,
        name: &str,
        key: &str,
        span: &Range<usize>,
        what: &str,
        table: &[(&str, T)],
    ) -> Result<T, JobError> {
        match table.iter().find(|(n, _)| *n == name) {
            Some((_, v)) => Ok(*v),
            None => {
                let allowed: Vec<String> = table.iter().map(|(n, _)| format!("\"{n}\"")).collect();
                Err(self.err(
                    Some(span),
                    key,
                    JobErrorKind::Value,
                    format!(
                        "unknown {what} \"{name}\" (expected one of {})",
                        allowed.join(", ")
                    ),
                ))
            }
        }
    }

    fn named<T: Copy>(
        &mut self,
        value: &Value,
        what: &str,
        table: &[(&str, T)],
    ) -> Result<T, JobError> {
        let name = self.string(value)?;
        self.choice(&name, value.path(), &value.span(), what, table)
    }

    /// The `[pcm]` keys of method `"thesis"` in `t`: each checked, and refused under another
    /// `method`.
    fn thesis_options(&mut self, t: &Table, method: PcmMethod) -> Result<ThesisOptions, JobError> {
        let mut options = ThesisOptions::default();
        for key in ThesisOptions::KEYS {
            let Some(v) = t.get(key) else { continue };
            if method != PcmMethod::Thesis {
                return Err(self.err(
                    Some(&v.span()),
                    v.path(),
                    JobErrorKind::Unknown,
                    format!(
                        "{key} is a setting of the genetic algorithm of method = \"thesis\"; \
                         this job's method is \"{}\" (give method = \"thesis\" or remove {key})",
                        method.as_str()
                    ),
                ));
            }
            match key {
                "crossover" | "mutation" => {
                    let x = self.number(&v)?;
                    if !(0.0..=1.0).contains(&x) {
                        return Err(self.err(
                            Some(&v.span()),
                            v.path(),
                            JobErrorKind::Value,
                            format!("{key} must be a share in [0, 1], got {x}"),
                        ));
                    }
                    if key == "crossover" {
                        options.crossover = x;
                    } else {
                        options.mutation = x;
                    }
                }
                _ => {
                    self.note(&v);
                    let count = v.u64().map_err(|e| self.fail(e))?;
                    let count = usize::try_from(count).unwrap_or(usize::MAX);
                    let least = if key == "population" { 4 } else { 1 };
                    if !(least..=ThesisOptions::MOST).contains(&count) {
                        return Err(self.err(
                            Some(&v.span()),
                            v.path(),
                            JobErrorKind::Value,
                            format!(
                                "{key} must be a whole number in {least}..={}, got {count}",
                                ThesisOptions::MOST
                            ),
                        ));
                    }
                    match key {
                        "population" => options.population = count,
                        "generations" => options.generations = count,
                        _ => options.stall = count,
                    }
                }
            }
        }
        Ok(options)
    }

    fn cartesian(&mut self, value: &Value) -> Result<CartesianLimits, JobError> {
        let t = self.table(value)?;
        self.deny_unknown(&t, &["velocity", "acceleration", "jerk", "norm"])?;
        let norm = match t.get("norm") {
            None => false,
            Some(v) => {
                self.note(&v);
                v.bool().map_err(|e| self.fail(e))?
            }
        };
        Ok(CartesianLimits {
            velocity: self.limit(t.get("velocity"))?,
            acceleration: self.limit(t.get("acceleration"))?,
            jerk: self.limit(t.get("jerk"))?,
            norm,
        })
    }

    fn joint(&mut self, value: &Value) -> Result<JointLimitOverrides, JobError> {
        let t = self.table(value)?;
        self.deny_unknown(&t, &["velocity", "acceleration", "jerk"])?;
        Ok(JointLimitOverrides {
            velocity: self.limit(t.get("velocity"))?,
            acceleration: self.limit(t.get("acceleration"))?,
            jerk: self.limit(t.get("jerk"))?,
        })
    }

    fn event(&mut self, value: &Value) -> Result<Event, JobError> {
        let t = self.table(value)?;
        self.deny_unknown(&t, &["name", "fraction"])?;
        let name = match t.get("name") {
            Some(n) => self.string(&n)?,
            None => {
                return Err(self.fail(t.missing(
                    "name",
                    "an event needs a name, e.g. { name = \"laser_on\" }",
                )));
            }
        };
        let at = match t.get("fraction") {
            None => EventAt::Arrival,
            Some(f) => EventAt::Fraction(self.number(&f)?),
        };
        Ok(Event {
            name,
            at,
            line: self.line(&value.span()),
        })
    }

    fn waypoint(&mut self, t: &Table) -> Result<Waypoint, JobError> {
        self.note_table(t);
        self.deny_unknown(
            t,
            &[
                "position",
                "cylindrical",
                "joints",
                "rpy",
                "blend",
                "transition",
                "events",
            ],
        )?;
        let span = t.span();
        let line = span.as_ref().map_or(0, |s| self.line(s));
        let given: Vec<&str> = ["position", "cylindrical", "joints"]
            .into_iter()
            .filter(|k| t.get(k).is_some())
            .collect();
        if given.len() > 1 {
            return Err(self.err(
                span.as_ref(),
                t.path(),
                JobErrorKind::Value,
                format!(
                    "give only one of position, cylindrical and joints (this waypoint has {})",
                    given.join(" and ")
                ),
            ));
        }
        let target = if let Some(p) = t.get("position") {
            Target::Position(self.vec3(&p, "[x, y, z]")?)
        } else if let Some(c) = t.get("cylindrical") {
            let [r, phi, z] = self.vec3(&c, "[r, phi, z]")?;
            Target::Cylindrical { r, phi, z }
        } else if let Some(j) = t.get("joints") {
            Target::Joints(self.numbers(&j)?)
        } else {
            return Err(self.err(
                span.as_ref(),
                t.path(),
                JobErrorKind::Missing,
                "no target: give position = [x, y, z], cylindrical = [r, phi, z] or joints = [...]",
            ));
        };
        let rpy = match t.get("rpy") {
            Some(r) => Some(self.vec3(&r, "[roll, pitch, yaw]")?),
            None => None,
        };
        let blend = match t.get("blend") {
            Some(b) => self.number(&b)?,
            None => 0.0,
        };
        let transition = match t.get("transition") {
            Some(v) => self.named(&v, "transition", &super::TRANSITIONS)?,
            None => Transition::Normal,
        };
        let mut events = Vec::new();
        if let Some(list) = t.get("events") {
            self.note(&list);
            for e in list.array().map_err(|e| self.fail(e))? {
                events.push(self.event(&e)?);
            }
        }
        Ok(Waypoint {
            target,
            rpy,
            blend,
            transition,
            events,
            line,
        })
    }

    /// A number under `key` of `t`: its value, else `default`, else a missing-key error at the
    /// table (`needs` says what to give).
    fn number_key(
        &mut self,
        t: &Table,
        key: &str,
        default: Option<f64>,
        needs: &str,
    ) -> Result<f64, JobError> {
        match (t.get(key), default) {
            (Some(v), _) => self.number(&v),
            (None, Some(d)) => Ok(d),
            (None, None) => Err(self.fail(t.missing(key, needs))),
        }
    }

    /// Three numbers under `key` of `t` (`hint` names them): its value, else `default`, else a
    /// missing-key error at the table (`needs` says what to give).
    fn vec3_key(
        &mut self,
        t: &Table,
        key: &str,
        hint: &str,
        default: Option<[f64; 3]>,
        needs: &str,
    ) -> Result<[f64; 3], JobError> {
        match (t.get(key), default) {
            (Some(v), _) => self.vec3(&v, hint),
            (None, Some(d)) => Ok(d),
            (None, None) => Err(self.fail(t.missing(key, needs))),
        }
    }

    /// Refuse every key of `[path]` its shape does not take: a key of another shape names the
    /// shapes it belongs to, any other key is unknown; both list the keys the shape takes.
    fn path_keys(&self, t: &Table, shape: PathShape) -> Result<(), JobError> {
        let keys = shape.keys();
        for (name, value) in t.entries() {
            if keys.contains(&name) {
                continue;
            }
            let owners: Vec<String> = PathShape::ALL
                .iter()
                .filter(|(_, s)| s.keys().contains(&name))
                .map(|(n, _)| format!("\"{n}\""))
                .collect();
            if owners.is_empty() {
                return self.deny_unknown(t, keys);
            }
            let accepted: Vec<String> = keys.iter().map(|k| format!("`{k}`")).collect();
            return Err(self.err(
                Some(&value.span()),
                value.path(),
                JobErrorKind::Unknown,
                format!(
                    "`{name}` is not a key of shape = \"{}\" (it is for shape = {}); this shape \
                     takes {}",
                    shape.as_str(),
                    owners.join(" | "),
                    accepted.join(", ")
                ),
            ));
        }
        Ok(())
    }

    /// The shape's parameters in `[path]`, with the defaults of [`crate::path`].
    fn path_geometry(&mut self, t: &Table, shape: PathShape) -> Result<PathGeometry, JobError> {
        let name = shape.as_str();
        let needs = |key: &str, what: &str| format!("shape = \"{name}\" needs {key} = {what}");
        let point = "[x, y, z]";
        Ok(match shape {
            PathShape::Line => PathGeometry::Line {
                start: self.vec3_key(t, "start", point, None, &needs("start", point))?,
                end: self.vec3_key(t, "end", point, None, &needs("end", point))?,
            },
            PathShape::Circle | PathShape::Helix => {
                let centre = self.vec3_key(t, "centre", point, None, &needs("centre", point))?;
                let radius = self.number_key(t, "radius", None, &needs("radius", "r (m)"))?;
                let normal = self.vec3_key(t, "normal", point, Some(DEFAULT_NORMAL), "")?;
                let start_angle =
                    self.number_key(t, "start_angle", Some(DEFAULT_START_ANGLE), "")?;
                let turns = self.number_key(t, "turns", Some(DEFAULT_TURNS), "")?;
                if shape == PathShape::Circle {
                    PathGeometry::Circle {
                        centre,
                        radius,
                        normal,
                        start_angle,
                        turns,
                    }
                } else {
                    let rise = self.number_key(
                        t,
                        "rise",
                        None,
                        &needs("rise", "h (m along the normal over the whole path)"),
                    )?;
                    PathGeometry::Helix {
                        centre,
                        radius,
                        normal,
                        start_angle,
                        turns,
                        rise,
                    }
                }
            }
            PathShape::Spiral => PathGeometry::Spiral {
                centre: self.vec3_key(t, "centre", point, None, &needs("centre", point))?,
                normal: self.vec3_key(t, "normal", point, Some(DEFAULT_NORMAL), "")?,
                start_radius: self.number_key(
                    t,
                    "start_radius",
                    None,
                    &needs("start_radius", "r0 (m, >= 0)"),
                )?,
                end_radius: self.number_key(
                    t,
                    "end_radius",
                    None,
                    &needs("end_radius", "r1 (m, >= 0)"),
                )?,
                start_angle: self.number_key(t, "start_angle", Some(DEFAULT_START_ANGLE), "")?,
                turns: self.number_key(t, "turns", Some(DEFAULT_TURNS), "")?,
            },
            PathShape::Waypoints => {
                let Some(list) = t.get("points") else {
                    return Err(self.fail(t.missing(
                        "points",
                        needs("points", "[[x, y, z], ...] (at least 2 points)"),
                    )));
                };
                self.note(&list);
                let items = list.array().map_err(|e| self.fail(e))?;
                let mut points = Vec::with_capacity(items.len());
                for item in &items {
                    points.push(self.vec3(item, point)?);
                }
                PathGeometry::Waypoints { points }
            }
        })
    }

    /// `rpy`, or `rpy_start` with `rpy_end`, in `[path]`.
    fn path_orientation(&mut self, t: &Table) -> Result<PathOrientation, JobError> {
        let hint = "[roll, pitch, yaw]";
        let mut get = |key: &str| match t.get(key) {
            Some(v) => self.vec3(&v, hint).map(|r| Some((r, v))),
            None => Ok(None),
        };
        let rpy = get("rpy")?;
        let start = get("rpy_start")?;
        let end = get("rpy_end")?;
        match (rpy, start, end) {
            (None, None, None) => Ok(PathOrientation::None),
            (Some((r, _)), None, None) => Ok(PathOrientation::Fixed(r)),
            (None, Some((start, _)), Some((end, _))) => Ok(PathOrientation::Turn { start, end }),
            (Some((_, v)), _, _) => Err(self.err(
                Some(&v.span()),
                v.path(),
                JobErrorKind::Value,
                "give either rpy (a constant orientation) or rpy_start and rpy_end (turned \
                 along the path), not both",
            )),
            (None, Some(_), None) => Err(self.fail(t.missing(
                "rpy_end",
                "rpy_start needs rpy_end = [roll, pitch, yaw], the orientation at the end \
                 (or give a constant rpy instead)",
            ))),
            (None, None, Some(_)) => Err(self.fail(t.missing(
                "rpy_start",
                "rpy_end needs rpy_start = [roll, pitch, yaw], the orientation at the start \
                 (or give a constant rpy instead)",
            ))),
        }
    }

    /// One of `[path]`'s `events`: `{ name = "...", at = fraction }`.
    fn path_event(&mut self, value: &Value) -> Result<PathEvent, JobError> {
        let t = self.table(value)?;
        self.deny_unknown(&t, &["name", "at"])?;
        let example = "e.g. { name = \"laser_on\", at = 0.0 }";
        let name = match t.get("name") {
            Some(n) => self.string(&n)?,
            None => {
                return Err(
                    self.fail(t.missing("name", format!("a path event needs a name, {example}")))
                );
            }
        };
        let at = match t.get("at") {
            Some(a) => self.number(&a)?,
            None => {
                return Err(self.fail(t.missing(
                    "at",
                    format!(
                        "a path event needs at = the fraction of the path's length in [0, 1] \
                         where it fires, {example}"
                    ),
                )));
            }
        };
        Ok(PathEvent {
            name,
            at,
            line: self.line(&value.span()),
        })
    }

    /// `[path]`: its shape (errors at the table, as `[path]` is one unit), the shape's keys,
    /// the orientation and the events.
    fn path_spec(&mut self, value: &Value) -> Result<PathSpec, JobError> {
        let t = self.table(value)?;
        let span = value.span();
        let shape = match t.get("shape") {
            None => {
                return Err(self.err(
                    Some(&span),
                    "path.shape",
                    JobErrorKind::Missing,
                    "[path] needs shape = \"line\" | \"circle\" | \"helix\" | \"spiral\" | \"waypoints\"",
                ));
            }
            Some(s) => {
                self.note(&s);
                match s.str() {
                    Ok(name) => {
                        self.choice(name, "path.shape", &span, "path shape", &PathShape::ALL)?
                    }
                    Err(_) => {
                        return Err(self.err(
                            Some(&span),
                            "path.shape",
                            JobErrorKind::Type,
                            format!("expected a string, found {}", s.type_str()),
                        ));
                    }
                }
            }
        };
        self.path_keys(&t, shape)?;
        let geometry = self.path_geometry(&t, shape)?;
        let orientation = self.path_orientation(&t)?;
        let mut events = Vec::new();
        if let Some(list) = t.get("events") {
            self.note(&list);
            for e in list.array().map_err(|e| self.fail(e))? {
                events.push(self.path_event(&e)?);
            }
        }
        Ok(PathSpec {
            geometry,
            orientation,
            events,
            line: self.line(&span),
        })
    }

    fn job(&mut self, root: &Table) -> Result<Job, JobError> {
        self.deny_unknown(root, &JOB_KEYS)?;
        let robot = match root.get("robot") {
            Some(r) => {
                let robot = self.string(&r)?;
                if robot.trim().is_empty() {
                    return Err(self.err(
                        Some(&r.span()),
                        "robot",
                        JobErrorKind::Value,
                        "the robot path is empty",
                    ));
                }
                robot
            }
            None => {
                return Err(self.err(
                    None,
                    "robot",
                    JobErrorKind::Missing,
                    "missing the robot file: add robot = \"path/to/robot.toml\" (relative to the job)",
                ));
            }
        };
        let robot = self.path.parent().unwrap_or(Path::new("")).join(robot);
        let tip = match root.get("tip") {
            Some(t) => Some(self.string(&t)?),
            None => None,
        };
        let planner = match root.get("planner") {
            Some(p) => self.named(&p, "planner", &PlannerKind::ALL)?,
            None => {
                return Err(self.err(
                    None,
                    "planner",
                    JobErrorKind::Missing,
                    "missing the planner: add planner = \"ptp\" | \"lswb\" | \"pcm\"",
                ));
            }
        };
        let space = match root.get("space") {
            Some(s) => self.named(&s, "space", &Space::ALL)?,
            None => Space::Cartesian,
        };
        let sample_rate = match root.get("sample_rate") {
            Some(r) => self.number(&r)?,
            None => 2000.0,
        };
        let seed = match root.get("seed") {
            Some(s) => {
                self.note(&s);
                s.u64().map_err(|e| self.fail(e))?
            }
            None => 0,
        };
        let start_joints = match root.get("start_joints") {
            Some(j) => Some(self.numbers(&j)?),
            None => None,
        };
        let hold_joints = match root.get("hold_joints") {
            Some(h) => {
                self.note(&h);
                let items = h.array().map_err(|e| self.fail(e))?;
                let mut names = Vec::with_capacity(items.len());
                for item in &items {
                    names.push(self.string(item)?);
                }
                Some(names)
            }
            None => None,
        };
        let (mut cartesian, mut joint) = (None, JointLimitOverrides::default());
        if let Some(limits) = root.get("limits") {
            let limits = self.table(&limits)?;
            self.deny_unknown(&limits, &["cartesian", "joint"])?;
            if let Some(c) = limits.get("cartesian") {
                cartesian = Some(self.cartesian(&c)?);
            }
            if let Some(j) = limits.get("joint") {
                joint = self.joint(&j)?;
            }
        }
        let mut waypoints = Vec::new();
        if let Some(list) = root.get("waypoints") {
            self.note(&list);
            for t in list.tables().map_err(|e| self.fail(e))? {
                waypoints.push(self.waypoint(&t)?);
            }
        }
        let path = match root.get("path") {
            // Refused before its keys are read: they mean nothing to this planner.
            Some(p) if planner != PlannerKind::Pcm => {
                return Err(self.err(
                    Some(&p.span()),
                    "path",
                    JobErrorKind::Unknown,
                    super::check::pcm_only("path", planner),
                ));
            }
            Some(p) => Some(self.path_spec(&p)?),
            None => None,
        };
        let pcm = match root.get("pcm") {
            Some(p) if planner != PlannerKind::Pcm => {
                return Err(self.err(
                    Some(&p.span()),
                    "pcm",
                    JobErrorKind::Unknown,
                    super::check::pcm_only("pcm", planner),
                ));
            }
            Some(p) => {
                let t = self.table(&p)?;
                let mut keys = vec!["knots", "method"];
                keys.extend(ThesisOptions::KEYS);
                self.deny_unknown(&t, &keys)?;
                let mut options = PcmOptions::default();
                if let Some(m) = t.get("method") {
                    options.method = self.named(&m, "pcm method", &PcmMethod::ALL)?;
                }
                options.thesis = self.thesis_options(&t, options.method)?;
                if let Some(k) = t.get("knots") {
                    self.note(&k);
                    let knots = k.u64().map_err(|e| self.fail(e))?;
                    options.knots = Some(usize::try_from(knots).unwrap_or(usize::MAX));
                }
                options
            }
            None => PcmOptions::default(),
        };
        Ok(Job {
            file: Some(self.path.to_path_buf()),
            robot: Some(robot),
            tip,
            planner,
            space,
            sample_rate,
            seed,
            start_joints,
            hold_joints,
            cartesian,
            joint,
            waypoints,
            path,
            pcm,
            lines: std::mem::take(&mut self.lines),
        })
    }
}

/// Parse and check job text (everything that needs no robot).
pub(super) fn parse(text: &str, path: &Path) -> Result<Job, JobError> {
    let mut reader = Reader {
        text,
        path,
        lines: BTreeMap::new(),
    };
    let doc = Document::parse(text).map_err(|e| reader.fail(e))?;
    let job = reader.job(&doc.root())?;
    job.check()?;
    Ok(job)
}
