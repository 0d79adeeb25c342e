//! From TOML text to a [`Job`]: every check that needs no robot.

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;

use toml::Spanned;

use super::error::{JobError, JobErrorKind, line_of};
use super::raw::{self, RawCartesian, RawJob, RawJointLimits, RawWaypoint};
use super::{
    CartesianLimits, Event, EventAt, Job, JointLimitOverrides, PathShape, PathSpec, PlannerKind,
    Space, Target, Transition, Waypoint,
};

/// Builds errors for one file and records the line of every key read.
pub(super) struct Ctx<'a> {
    pub text: &'a str,
    pub path: &'a Path,
    pub lines: BTreeMap<String, usize>,
}

impl Ctx<'_> {
    fn line(&self, span: &Range<usize>) -> usize {
        line_of(self.text, span.start)
    }

    fn note(&mut self, key: &str, span: &Range<usize>) -> usize {
        let line = self.line(span);
        self.lines.insert(key.to_string(), line);
        line
    }

    fn err(
        &self,
        span: Option<&Range<usize>>,
        key: &str,
        kind: JobErrorKind,
        message: impl Into<String>,
    ) -> JobError {
        JobError::new(self.path, span.map(|s| self.line(s)), key, kind, message)
    }

    /// Translate a TOML deserialisation error into a [`JobError`] with the dotted key.
    fn toml_error(&self, e: &toml::de::Error) -> JobError {
        let raw = e.message().trim();
        let kind = if raw.starts_with("unknown field") {
            JobErrorKind::Unknown
        } else if raw.starts_with("missing field") {
            JobErrorKind::Missing
        } else if raw.starts_with("invalid type") {
            JobErrorKind::Type
        } else if raw.starts_with("duplicate key") {
            JobErrorKind::Syntax
        } else {
            JobErrorKind::Value
        };
        let message = raw
            .replace("expected f64", "expected a number")
            .replace("expected u64", "expected an integer >= 0")
            .replace("expected a sequence", "expected an array")
            .replace("expected a boolean", "expected true or false");
        let span = e.span();
        let mut key = span
            .as_ref()
            .and_then(|s| raw::key_at(self.text, s.start))
            .unwrap_or_default();
        if kind == JobErrorKind::Missing
            && let Some(field) = raw.split('`').nth(1)
        {
            if !key.is_empty() {
                key.push('.');
            }
            key.push_str(field);
        }
        self.err(span.as_ref(), &key, kind, message)
    }

    /// Look a name up in `table`, or say which names are allowed.
    fn choice<T: Copy>(
        &mut self,
        value: &Spanned<String>,
        key: &str,
        what: &str,
        table: &[(&str, T)],
    ) -> Result<T, JobError> {
        self.note(key, &value.span());
        let name = value.get_ref().as_str();
        match table.iter().find(|(n, _)| *n == name) {
            Some((_, v)) => Ok(*v),
            None => {
                let allowed: Vec<String> = table.iter().map(|(n, _)| format!("\"{n}\"")).collect();
                Err(self.err(
                    Some(&value.span()),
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

    fn positive(&mut self, value: &Spanned<f64>, key: &str, what: &str) -> Result<f64, JobError> {
        self.note(key, &value.span());
        let v = *value.get_ref();
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(
                Some(&value.span()),
                key,
                JobErrorKind::Value,
                format!("{what} must be a positive finite number, got {v}"),
            ))
        }
    }

    /// A scalar-or-array limit: finite positive numbers, a scalar kept as a one-element list (the
    /// length is checked against the robot).
    fn limit(
        &mut self,
        value: &Option<Spanned<toml::Value>>,
        key: &str,
    ) -> Result<Option<Vec<f64>>, JobError> {
        let Some(value) = value else { return Ok(None) };
        let span = value.span();
        self.note(key, &span);
        let number = |v: &toml::Value| match v {
            toml::Value::Float(f) => Some(*f),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        };
        let check = |v: f64, k: &str| -> Result<f64, JobError> {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(self.err(
                    Some(&span),
                    k,
                    JobErrorKind::Value,
                    format!("limits must be positive finite numbers, got {v}"),
                ))
            }
        };
        match value.get_ref() {
            toml::Value::Array(items) => {
                if items.is_empty() {
                    return Err(self.err(
                        Some(&span),
                        key,
                        JobErrorKind::Count,
                        "an empty array: give one number for every axis, or one per axis",
                    ));
                }
                let mut values = Vec::with_capacity(items.len());
                for (i, item) in items.iter().enumerate() {
                    let k = format!("{key}[{i}]");
                    let Some(v) = number(item) else {
                        return Err(self.err(
                            Some(&span),
                            &k,
                            JobErrorKind::Type,
                            format!("expected a number, found {}", item.type_str()),
                        ));
                    };
                    values.push(check(v, &k)?);
                }
                Ok(Some(values))
            }
            other => match number(other) {
                Some(v) => Ok(Some(vec![check(v, key)?])),
                None => Err(self.err(
                    Some(&span),
                    key,
                    JobErrorKind::Type,
                    format!(
                        "expected a number or an array of numbers, found {}",
                        other.type_str()
                    ),
                )),
            },
        }
    }

    /// `n` finite numbers (or any number of them, at least one, when `n` is `None`).
    fn numbers(
        &mut self,
        value: &Spanned<Vec<f64>>,
        key: &str,
        n: Option<usize>,
        hint: &str,
    ) -> Result<Vec<f64>, JobError> {
        let span = value.span();
        self.note(key, &span);
        let v = value.get_ref();
        let bad_len = match n {
            Some(n) => v.len() != n,
            None => v.is_empty(),
        };
        if bad_len {
            return Err(self.err(
                Some(&span),
                key,
                JobErrorKind::Count,
                format!("expected {hint}, got {} values", v.len()),
            ));
        }
        if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(self.err(
                Some(&span),
                &format!("{key}[{i}]"),
                JobErrorKind::Value,
                format!("must be a finite number, got {x}"),
            ));
        }
        Ok(v.clone())
    }

    fn vec3(
        &mut self,
        value: &Spanned<Vec<f64>>,
        key: &str,
        hint: &str,
    ) -> Result<[f64; 3], JobError> {
        let v = self.numbers(value, key, Some(3), hint)?;
        Ok([v[0], v[1], v[2]])
    }

    fn cartesian(&mut self, c: &RawCartesian) -> Result<CartesianLimits, JobError> {
        Ok(CartesianLimits {
            velocity: self.limit(&c.velocity, "limits.cartesian.velocity")?,
            acceleration: self.limit(&c.acceleration, "limits.cartesian.acceleration")?,
            jerk: self.limit(&c.jerk, "limits.cartesian.jerk")?,
            norm: c.norm.unwrap_or(false),
        })
    }

    fn joint(&mut self, j: &RawJointLimits) -> Result<JointLimitOverrides, JobError> {
        Ok(JointLimitOverrides {
            velocity: self.limit(&j.velocity, "limits.joint.velocity")?,
            acceleration: self.limit(&j.acceleration, "limits.joint.acceleration")?,
            jerk: self.limit(&j.jerk, "limits.joint.jerk")?,
        })
    }

    fn waypoint(
        &mut self,
        raw: &Spanned<RawWaypoint>,
        index: usize,
        last: bool,
    ) -> Result<Waypoint, JobError> {
        let base = format!("waypoints[{index}]");
        let span = raw.span();
        let line = self.note(&base, &span);
        let w = raw.get_ref();
        let given: Vec<&str> = [
            ("position", w.position.is_some()),
            ("cylindrical", w.cylindrical.is_some()),
            ("joints", w.joints.is_some()),
        ]
        .iter()
        .filter(|(_, g)| *g)
        .map(|(n, _)| *n)
        .collect();
        if given.len() > 1 {
            return Err(self.err(
                Some(&span),
                &base,
                JobErrorKind::Value,
                format!(
                    "give only one of position, cylindrical and joints (this waypoint has {})",
                    given.join(" and ")
                ),
            ));
        }
        let target = if let Some(p) = &w.position {
            Target::Position(self.vec3(p, &format!("{base}.position"), "[x, y, z]")?)
        } else if let Some(c) = &w.cylindrical {
            let [r, phi, z] = self.vec3(c, &format!("{base}.cylindrical"), "[r, phi, z]")?;
            Target::Cylindrical { r, phi, z }
        } else if let Some(j) = &w.joints {
            Target::Joints(self.numbers(
                j,
                &format!("{base}.joints"),
                None,
                "one value per joint",
            )?)
        } else {
            return Err(self.err(
                Some(&span),
                &base,
                JobErrorKind::Missing,
                "no target: give position = [x, y, z], cylindrical = [r, phi, z] or joints = [...]",
            ));
        };
        let rpy = match &w.rpy {
            Some(r) => Some(self.vec3(r, &format!("{base}.rpy"), "[roll, pitch, yaw]")?),
            None => None,
        };
        let blend = match &w.blend {
            None => 0.0,
            Some(b) => {
                let key = format!("{base}.blend");
                self.note(&key, &b.span());
                let v = *b.get_ref();
                if !(v.is_finite() && v >= 0.0) {
                    return Err(self.err(
                        Some(&b.span()),
                        &key,
                        JobErrorKind::Value,
                        format!("the blend radius must be a finite number >= 0 (m), got {v}"),
                    ));
                }
                v
            }
        };
        let transition = match &w.transition {
            None => Transition::Normal,
            Some(t) => self.choice(
                t,
                &format!("{base}.transition"),
                "transition",
                &super::TRANSITIONS,
            )?,
        };
        let mut events = Vec::new();
        for (i, e) in w.events.iter().flatten().enumerate() {
            let key = format!("{base}.events[{i}]");
            let espan = e.span();
            let eline = self.note(&key, &espan);
            let raw = e.get_ref();
            let name = match &raw.name {
                Some(n) if !n.get_ref().trim().is_empty() => n.get_ref().clone(),
                Some(n) => {
                    return Err(self.err(
                        Some(&n.span()),
                        &format!("{key}.name"),
                        JobErrorKind::Value,
                        "the event name is empty",
                    ));
                }
                None => {
                    return Err(self.err(
                        Some(&espan),
                        &format!("{key}.name"),
                        JobErrorKind::Missing,
                        "an event needs a name, e.g. { name = \"laser_on\" }",
                    ));
                }
            };
            let at = match &raw.fraction {
                None => EventAt::Arrival,
                Some(f) => {
                    let fkey = format!("{key}.fraction");
                    let v = *f.get_ref();
                    if !(0.0..=1.0).contains(&v) {
                        return Err(self.err(
                            Some(&f.span()),
                            &fkey,
                            JobErrorKind::Value,
                            format!("the fraction of the segment must be in [0, 1], got {v}"),
                        ));
                    }
                    if last {
                        return Err(self.err(
                            Some(&f.span()),
                            &fkey,
                            JobErrorKind::Value,
                            "this is the last waypoint: no segment leaves it (drop the fraction \
                             to fire the event on arrival)",
                        ));
                    }
                    EventAt::Fraction(v)
                }
            };
            events.push(Event {
                name,
                at,
                line: eline,
            });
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

    fn path_spec(&mut self, p: &Spanned<toml::Table>) -> Result<PathSpec, JobError> {
        let span = p.span();
        let line = self.note("path", &span);
        let mut params = p.get_ref().clone();
        let shape = match params.remove("shape") {
            None => {
                return Err(self.err(
                    Some(&span),
                    "path.shape",
                    JobErrorKind::Missing,
                    "[path] needs shape = \"line\" | \"circle\" | \"helix\" | \"spiral\" | \"waypoints\"",
                ));
            }
            Some(toml::Value::String(s)) => s,
            Some(other) => {
                return Err(self.err(
                    Some(&span),
                    "path.shape",
                    JobErrorKind::Type,
                    format!("expected a string, found {}", other.type_str()),
                ));
            }
        };
        let shape = self.choice(
            &Spanned::new(span.clone(), shape),
            "path.shape",
            "path shape",
            &PathShape::ALL,
        )?;
        Ok(PathSpec {
            shape,
            params,
            line,
        })
    }
}

/// Parse and check job text (everything that needs no robot).
pub(super) fn parse(text: &str, path: &Path) -> Result<Job, JobError> {
    let mut ctx = Ctx {
        text,
        path,
        lines: BTreeMap::new(),
    };
    if let Err(e) = toml::de::DeTable::parse(text) {
        let span = e.span();
        return Err(ctx.err(
            span.as_ref(),
            "",
            JobErrorKind::Syntax,
            format!("malformed TOML: {}", e.message().trim()),
        ));
    }
    let raw: RawJob = toml::from_str(text).map_err(|e| ctx.toml_error(&e))?;

    let robot = match &raw.robot {
        Some(r) if !r.get_ref().trim().is_empty() => {
            ctx.note("robot", &r.span());
            r.get_ref().clone()
        }
        Some(r) => {
            return Err(ctx.err(
                Some(&r.span()),
                "robot",
                JobErrorKind::Value,
                "the robot path is empty",
            ));
        }
        None => {
            return Err(ctx.err(
                None,
                "robot",
                JobErrorKind::Missing,
                "missing the robot file: add robot = \"path/to/robot.toml\" (relative to the job)",
            ));
        }
    };
    let robot = path.parent().unwrap_or(Path::new("")).join(robot);
    let tip = match &raw.tip {
        None => None,
        Some(t) => {
            ctx.note("tip", &t.span());
            if t.get_ref().trim().is_empty() {
                return Err(ctx.err(
                    Some(&t.span()),
                    "tip",
                    JobErrorKind::Value,
                    "the tip link name is empty",
                ));
            }
            Some(t.get_ref().clone())
        }
    };
    let planner = match &raw.planner {
        Some(p) => ctx.choice(p, "planner", "planner", &PlannerKind::ALL)?,
        None => {
            return Err(ctx.err(
                None,
                "planner",
                JobErrorKind::Missing,
                "missing the planner: add planner = \"ptp\" | \"lswb\" | \"pcm\"",
            ));
        }
    };
    let space = match &raw.space {
        Some(s) => ctx.choice(s, "space", "space", &Space::ALL)?,
        None => Space::Cartesian,
    };
    if planner == PlannerKind::Pcm && space == Space::Joint {
        let span = raw.space.as_ref().map(|s| s.span());
        return Err(ctx.err(
            span.as_ref(),
            "space",
            JobErrorKind::Value,
            "the pcm planner follows a Cartesian path: space must be \"cartesian\"",
        ));
    }
    let sample_rate = match &raw.sample_rate {
        Some(r) => ctx.positive(r, "sample_rate", "the sample rate (Hz)")?,
        None => 2000.0,
    };
    let seed = match &raw.seed {
        Some(s) => {
            ctx.note("seed", &s.span());
            *s.get_ref()
        }
        None => 0,
    };
    let start_joints = match &raw.start_joints {
        Some(j) => Some(ctx.numbers(j, "start_joints", None, "one value per joint")?),
        None => None,
    };
    let limits = raw.limits.as_ref();
    let cartesian = match limits.and_then(|l| l.cartesian.as_ref()) {
        Some(c) => Some(ctx.cartesian(c)?),
        None => None,
    };
    let joint = match limits.and_then(|l| l.joint.as_ref()) {
        Some(j) => ctx.joint(j)?,
        None => JointLimitOverrides::default(),
    };

    let raw_waypoints = raw.waypoints.as_deref().unwrap_or(&[]);
    let mut waypoints = Vec::with_capacity(raw_waypoints.len());
    for (i, w) in raw_waypoints.iter().enumerate() {
        let wp = ctx.waypoint(w, i, i + 1 == raw_waypoints.len())?;
        let base = format!("waypoints[{i}]");
        let (tkey, ok) = match (&wp.target, space) {
            (Target::Joints(_), Space::Cartesian) => ("joints", false),
            (Target::Position(_), Space::Joint) => ("position", false),
            (Target::Cylindrical { .. }, Space::Joint) => ("cylindrical", false),
            _ => ("", true),
        };
        if !ok {
            let key = format!("{base}.{tkey}");
            let message = if space == Space::Joint {
                format!("{tkey} is a Cartesian target, but space = \"joint\": give joints = [...]")
            } else {
                "joint targets need space = \"joint\" (set it, or give position = [x, y, z])"
                    .to_string()
            };
            return Err(ctx
                .err(None, &key, JobErrorKind::Value, message)
                .at(ctx.lines.get(&key).copied()));
        }
        if space == Space::Joint && wp.rpy.is_some() {
            let key = format!("{base}.rpy");
            return Err(ctx
                .err(
                    None,
                    &key,
                    JobErrorKind::Value,
                    "rpy is a Cartesian orientation; joint-space waypoints take joints only",
                )
                .at(ctx.lines.get(&key).copied()));
        }
        if let (
            Target::Joints(q),
            Some(Waypoint {
                target: Target::Joints(first),
                ..
            }),
        ) = (&wp.target, waypoints.first())
            && q.len() != first.len()
        {
            let key = format!("{base}.joints");
            return Err(ctx
                .err(
                    None,
                    &key,
                    JobErrorKind::Count,
                    format!(
                        "{} joint values, but waypoints[0] has {}",
                        q.len(),
                        first.len()
                    ),
                )
                .at(ctx.lines.get(&key).copied()));
        }
        waypoints.push(wp);
    }

    let path_spec = match &raw.path {
        Some(p) => {
            if planner != PlannerKind::Pcm {
                return Err(ctx.err(
                    Some(&p.span()),
                    "path",
                    JobErrorKind::Unknown,
                    format!(
                        "[path] is for planner = \"pcm\" only (this job uses \"{}\")",
                        planner.as_str()
                    ),
                ));
            }
            Some(ctx.path_spec(p)?)
        }
        None => None,
    };
    match planner {
        PlannerKind::Pcm if path_spec.is_none() => {
            return Err(ctx.err(
                None,
                "path",
                JobErrorKind::Missing,
                "planner = \"pcm\" needs a [path] table with a shape",
            ));
        }
        PlannerKind::Ptp | PlannerKind::Lswb if waypoints.len() < 2 => {
            let kind = if waypoints.is_empty() {
                JobErrorKind::Missing
            } else {
                JobErrorKind::Count
            };
            return Err(ctx
                .err(
                    None,
                    "waypoints",
                    kind,
                    format!(
                        "planner = \"{}\" needs at least 2 [[waypoints]], got {}",
                        planner.as_str(),
                        waypoints.len()
                    ),
                )
                .at(ctx.lines.get("waypoints[0]").copied()));
        }
        _ => {}
    }

    Ok(Job {
        file: path.to_path_buf(),
        robot,
        tip,
        planner,
        space,
        sample_rate,
        seed,
        start_joints,
        cartesian,
        joint,
        waypoints,
        path: path_spec,
        lines: ctx.lines,
    })
}

impl JobError {
    /// The same error at `line` (kept if `line` is `None`).
    pub(super) fn at(mut self, line: Option<usize>) -> JobError {
        if line.is_some() {
            self.line = line;
        }
        self
    }
}
