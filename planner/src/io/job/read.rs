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
    CartesianLimits, Event, EventAt, Job, JointLimitOverrides, PathShape, PathSpec, PlannerKind,
    Space, Target, Transition, Waypoint,
};

/// The top-level keys of a job file.
const JOB_KEYS: [&str; 11] = [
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

    /// `[path]`: its shape (errors at the table, as `[path]` is one unit) and the other keys as
    /// they are.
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
        let mut params = t.to_toml().map_err(|e| self.fail(e))?;
        params.remove("shape");
        Ok(PathSpec {
            shape,
            params,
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
            Some(p) => Some(self.path_spec(&p)?),
            None => None,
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
