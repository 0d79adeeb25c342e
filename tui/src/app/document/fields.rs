//! What the session shows of the job: the waypoint table, the planner, limit and path panels,
//! and the text forms of numbers and events.

use toml_edit::{Item, Value};
use trajgen::io::job::{EventAt, PlannerKind, Space, Target, Transition};
use trajgen::path::{DEFAULT_NORMAL, DEFAULT_START_ANGLE, DEFAULT_TURNS, PathGeometry};
use trajgen::{Kinematics, RuntimeRobot, TaskKind};

use super::convert::quoted;
use super::{Cell, Field, JobDocument, LIMIT_ORDERS};

/// Marks a value the robot file gives (the job does not).
pub const FROM_ROBOT: &str = "(robot) ";

/// Marks a default value (the job does not give the key).
pub const DEFAULT: &str = "(default) ";

/// Shown for a value nobody gives.
pub const NONE: &str = "—";

/// The note of a limit the chosen planner needs and neither the job nor the robot file gives.
pub const MISSING: &str = "missing: the planner needs it";

/// The note of a joint limit nobody gives, in a Cartesian job (the motion is not checked
/// against it).
pub const MISSING_UNCHECKED: &str =
    "missing: not limited (neither the job nor the robot file gives it)";

/// A number as the session shows it: its shortest form that reads back as the same number
/// (`0.25`, `2000`, `-1.5707963267948966`), so an edit that keeps the shown text changes
/// nothing; `-0` as `0`; from 10⁷ up and below 10⁻⁴ with an exponent (`1e20`, `2.5e-6`), so a
/// narrow cell does not show `1e20` as its first digits `1000000`.
pub fn number(v: f64) -> String {
    let v = if v == 0.0 { 0.0 } else { v };
    let a = v.abs();
    if a >= 1e7 || (a > 0.0 && a < 1e-4) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Numbers as `a, b, c`.
pub fn numbers(values: &[f64]) -> String {
    values
        .iter()
        .map(|&v| number(v))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Names of the task axes.
const AXES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];

/// Names of the roll, pitch, yaw elements.
const RPY: [&str; 3] = ["roll", "pitch", "yaw"];

/// An event name in the events text: as it is, or in double quotes (with `\"` and `\\`) when
/// it is empty, holds `,`, `@`, `"` or `\`, or starts or ends with white space.
fn event_name(name: &str) -> String {
    let plain = !name.is_empty()
        && !name.contains([',', '@', '"', '\\'])
        && name.trim() == name
        && !name.chars().any(char::is_control);
    if plain {
        name.to_string()
    } else {
        quoted(name)
    }
}

/// Events as text: `name` (fires on arrival) or `name@fraction`, joined by `, `.
pub fn events_text<'a>(events: impl IntoIterator<Item = (&'a str, Option<f64>)>) -> String {
    events
        .into_iter()
        .map(|(name, at)| match at {
            None => event_name(name),
            Some(f) => format!("{}@{}", event_name(name), number(f)),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Parse the events text (see the module documentation of [`super`]): `key` names the cell
/// in errors. Empty text is no events.
pub fn parse_events(text: &str, key: &str) -> Result<Vec<(String, Option<f64>)>, String> {
    let mut out = Vec::new();
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    let skip = |i: &mut usize| {
        while *i < chars.len() && chars[*i].is_whitespace() {
            *i += 1;
        }
    };
    loop {
        skip(&mut i);
        if i >= chars.len() {
            break;
        }
        let name = if chars[i] == '"' {
            i += 1;
            let mut name = String::new();
            loop {
                match chars.get(i) {
                    None => {
                        return Err(format!(
                            "{key}: a quoted event name has no closing \" (names are name or \
                             \"name\", then @fraction if it does not fire on arrival)"
                        ));
                    }
                    Some('"') => {
                        i += 1;
                        break;
                    }
                    Some('\\') => {
                        match chars.get(i + 1) {
                            Some('n') => name.push('\n'),
                            Some('t') => name.push('\t'),
                            Some(&c) => name.push(c),
                            None => {}
                        }
                        i += 2;
                    }
                    Some(&c) => {
                        name.push(c);
                        i += 1;
                    }
                }
            }
            name
        } else {
            let start = i;
            while i < chars.len() && chars[i] != ',' && chars[i] != '@' {
                i += 1;
            }
            chars[start..i]
                .iter()
                .collect::<String>()
                .trim()
                .to_string()
        };
        skip(&mut i);
        let at = if chars.get(i) == Some(&'@') {
            i += 1;
            let start = i;
            while i < chars.len() && chars[i] != ',' {
                i += 1;
            }
            let number: String = chars[start..i].iter().collect();
            let number = number.trim();
            match number.parse::<f64>() {
                Ok(v) if v.is_finite() => Some(v),
                _ => {
                    return Err(format!(
                        "{key}: event {}: \"{number}\" after @ is not a number (name@fraction)",
                        event_name(&name)
                    ));
                }
            }
        } else {
            None
        };
        skip(&mut i);
        out.push((name, at));
        match chars.get(i) {
            None => break,
            Some(',') => i += 1,
            Some(c) => {
                return Err(format!(
                    "{key}: unexpected '{c}' after event {} (separate events by commas)",
                    event_name(&out.last().map_or(String::new(), |e| e.0.clone()))
                ));
            }
        }
    }
    Ok(out)
}

/// Numbers separated by commas (or spaces), with or without the brackets of the job file's
/// arrays (`0.3, 0.4, 0.5` or `[0.3, 0.4, 0.5]`): `key` names the cell in errors.
pub fn parse_numbers(text: &str, key: &str) -> Result<Vec<f64>, String> {
    let text = text.trim();
    let text = match text.strip_prefix('[') {
        Some(inner) => inner
            .strip_suffix(']')
            .ok_or_else(|| format!("{key}: \"[\" without its \"]\" in \"{text}\""))?,
        None => text,
    };
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(|s| super::number(s, key))
        .collect()
}

/// The robot's joint names as columns and labels show them: at most
/// [`JOINT_NAME_WIDTH`](crate::app::names::JOINT_NAME_WIDTH) characters, told apart
/// ([`crate::app::names::short`]).
pub fn joint_names(robot: &RuntimeRobot) -> Vec<String> {
    let names: Vec<&str> = (0..robot.dof()).map(|j| robot.joint_name(j)).collect();
    crate::app::names::short(&names, crate::app::names::JOINT_NAME_WIDTH)
}

fn field(cell: Cell, label: impl Into<String>, value: impl Into<String>) -> Field {
    Field {
        cell,
        label: label.into(),
        value: value.into(),
        note: None,
    }
}

fn noted(mut f: Field, note: Option<&str>) -> Field {
    f.note = note.map(str::to_string);
    f
}

impl JobDocument {
    /// Whether the document gives the dotted `key` (`space`, `pcm.knots`, `path.normal`,
    /// `limits.cartesian.norm`) or waypoint `i`'s `key` (with `waypoint = Some(i)`).
    fn gives(&self, waypoint: Option<usize>, key: &str) -> bool {
        let mut item: Option<&Item> = None;
        let parts: Vec<&str> = key.split('.').collect();
        let root = match waypoint {
            Some(i) => self
                .doc
                .get("waypoints")
                .and_then(Item::as_array_of_tables)
                .and_then(|a| a.get(i)),
            None => Some(self.doc.as_table()),
        };
        let Some(mut table) = root else {
            return false;
        };
        for (k, part) in parts.iter().enumerate() {
            let Some(next) = table.get(part) else {
                return false;
            };
            if k + 1 == parts.len() {
                item = Some(next);
            } else if let Some(t) = next.as_table() {
                table = t;
            } else {
                return false;
            }
        }
        item.is_some()
    }

    /// The column titles of the waypoint table: `#`, `target` (the waypoint's kind), the
    /// coordinates (`x y z`, `r phi z`, `x|r y|phi z` when both kinds are used, or the joint
    /// names), `roll pitch yaw` for a pose robot in Cartesian space, `blend`, `transition`,
    /// `events`. One more than the fields of each row of [`JobDocument::waypoint_rows`].
    pub fn waypoint_header(&self, robot: &RuntimeRobot) -> Vec<String> {
        let mut header = vec!["#".to_string(), "target".to_string()];
        header.extend(self.coordinate_names(robot));
        if self.job.space == Space::Cartesian && robot.task() == TaskKind::Pose {
            header.extend(RPY.iter().map(|s| (*s).to_string()));
        }
        header.extend(["blend", "transition", "events"].map(str::to_string));
        header
    }

    /// The coordinate column titles (see [`JobDocument::waypoint_header`]).
    fn coordinate_names(&self, robot: &RuntimeRobot) -> Vec<String> {
        if self.job.space == Space::Joint {
            return joint_names(robot);
        }
        let cylindrical = self
            .job
            .waypoints
            .iter()
            .filter(|w| matches!(w.target, Target::Cylindrical { .. }))
            .count();
        let names: [&str; 3] = if cylindrical == 0 {
            ["x", "y", "z"]
        } else if cylindrical == self.job.waypoints.len() {
            ["r", "phi", "z"]
        } else {
            ["x|r", "y|phi", "z"]
        };
        names.map(str::to_string).to_vec()
    }

    /// One row per waypoint, one [`Field`] per column of [`JobDocument::waypoint_header`]
    /// after `#`: the target kind ([`Cell::Coordinates`]), the coordinates
    /// ([`Cell::Coordinate`], labelled `x`, `r`, `phi`, or the joint's name), roll, pitch, yaw
    /// ([`Cell::Rpy`]; pose robots in Cartesian space), blend, transition and events (the
    /// events text of the [module documentation](super)). Notes say what a planner ignores.
    pub fn waypoint_rows(&self, robot: &RuntimeRobot) -> Vec<Vec<Field>> {
        let pose = self.job.space == Space::Cartesian && robot.task() == TaskKind::Pose;
        let columns = self.coordinate_names(robot).len();
        let planner = self.job.planner;
        self.job
            .waypoints
            .iter()
            .enumerate()
            .map(|(i, w)| {
                let mut row = Vec::new();
                let (kind, values, labels): (&str, Vec<f64>, Vec<String>) = match &w.target {
                    Target::Position(p) => (
                        "position",
                        p.to_vec(),
                        ["x", "y", "z"].map(str::to_string).to_vec(),
                    ),
                    Target::Cylindrical { r, phi, z } => (
                        "cylindrical",
                        vec![*r, *phi, *z],
                        ["r", "phi", "z"].map(str::to_string).to_vec(),
                    ),
                    Target::Joints(q) => (
                        "joints",
                        q.clone(),
                        (0..q.len())
                            .map(|j| {
                                if j < robot.dof() {
                                    robot.joint_name(j).to_string()
                                } else {
                                    format!("q{}", j + 1)
                                }
                            })
                            .collect(),
                    ),
                };
                let target_note =
                    (planner == PlannerKind::Pcm).then_some("not followed: pcm follows [path]");
                row.push(noted(
                    field(Cell::Coordinates { waypoint: i }, "target", kind),
                    target_note,
                ));
                for axis in 0..columns {
                    let (label, value) = match (labels.get(axis), values.get(axis)) {
                        (Some(l), Some(v)) => (l.clone(), number(*v)),
                        _ => (format!("{axis}"), NONE.to_string()),
                    };
                    row.push(field(Cell::Coordinate { waypoint: i, axis }, label, value));
                }
                if pose {
                    for (axis, name) in RPY.iter().enumerate() {
                        let value = w.rpy.map_or(NONE.to_string(), |r| number(r[axis]));
                        row.push(field(Cell::Rpy { waypoint: i, axis }, *name, value));
                    }
                }
                let ignored = match planner {
                    PlannerKind::Ptp => Some("ptp stops at every waypoint: not used"),
                    PlannerKind::Pcm => Some("not used by pcm"),
                    PlannerKind::Lswb => None,
                };
                let blend = if self.gives(Some(i), "blend") {
                    number(w.blend)
                } else {
                    format!("{DEFAULT}{}", number(w.blend))
                };
                row.push(noted(
                    field(Cell::Blend { waypoint: i }, "blend", blend),
                    ignored.filter(|_| w.blend > 0.0),
                ));
                let transition = match w.transition {
                    Transition::Normal => "normal",
                    Transition::Special => "special",
                };
                let transition = if self.gives(Some(i), "transition") {
                    transition.to_string()
                } else {
                    format!("{DEFAULT}{transition}")
                };
                row.push(noted(
                    field(Cell::Transition { waypoint: i }, "transition", transition),
                    ignored.filter(|_| self.gives(Some(i), "transition")),
                ));
                let events = events_text(w.events.iter().map(|e| {
                    let at = match e.at {
                        EventAt::Arrival => None,
                        EventAt::Fraction(f) => Some(f),
                    };
                    (e.name.as_str(), at)
                }));
                row.push(field(Cell::Events { waypoint: i }, "events", events));
                row
            })
            .collect()
    }

    /// The planner panel: planner, space, sample rate, (pcm only) knots, seed, and for a
    /// Cartesian job where inverse kinematics starts (`start_joints`, else the robot's home)
    /// and, for a redundant arm, the joints it holds; defaults marked `(default) `.
    pub fn planner_fields(&self, robot: &RuntimeRobot) -> Vec<Field> {
        let given = |key: &str, value: String| {
            if self.gives(None, key) {
                value
            } else {
                format!("{DEFAULT}{value}")
            }
        };
        let space = match self.job.space {
            Space::Cartesian => "cartesian",
            Space::Joint => "joint",
        };
        let mut fields = vec![
            field(Cell::Planner, "planner", self.job.planner.as_str()),
            field(Cell::Space, "space", given("space", space.to_string())),
            field(
                Cell::SampleRate,
                "sample rate (Hz)",
                given("sample_rate", number(self.job.sample_rate)),
            ),
        ];
        if self.job.planner == PlannerKind::Pcm {
            let knots = self.job.pcm.knots.unwrap_or(trajgen::pcm::DEFAULT_KNOTS);
            fields.push(field(
                Cell::Knots,
                "knots",
                given("pcm.knots", knots.to_string()),
            ));
            fields.push(field(
                Cell::PcmMethod,
                "method",
                given("pcm.method", self.job.pcm.method.as_str().to_string()),
            ));
        }
        fields.push(field(
            Cell::Seed,
            "seed",
            given("seed", self.job.seed.to_string()),
        ));
        if self.job.space == Space::Cartesian {
            let start = match (&self.job.start_joints, robot.home()) {
                (Some(q), _) => numbers(q),
                (None, Some(home)) => format!("{FROM_ROBOT}{}", numbers(home)),
                (None, None) => format!("{DEFAULT}{NONE}"),
            };
            let note = (self.job.start_joints.is_none() && robot.home().is_none())
                .then_some("the planner's non-singular default start");
            fields.push(noted(field(Cell::StartJoints, "start joints", start), note));
            if robot.dof() > robot.task().dim() {
                let held = match &self.job.hold_joints {
                    Some(names) => names.join(", "),
                    None => format!("{DEFAULT}{NONE}"),
                };
                let note = self
                    .job
                    .hold_joints
                    .is_none()
                    .then_some("the best-conditioned choice, noted when planned");
                fields.push(noted(field(Cell::HoldJoints, "hold joints", held), note));
            }
        }
        fields
    }

    /// The limits panel: Cartesian velocity, acceleration and jerk (one field for a scalar,
    /// one per task axis otherwise), norm, then the joint velocity, acceleration and jerk of
    /// every joint. Values the job does not give but the robot file does are marked
    /// `(robot) `; a limit nobody gives shows `—`, with the note [`MISSING`] when the chosen
    /// planner needs it (Cartesian limits in Cartesian space, joint limits in joint space) and
    /// [`MISSING_UNCHECKED`] for a joint limit of a Cartesian job (URDF robots carry no
    /// acceleration or jerk limits).
    pub fn limit_fields(&self, robot: &RuntimeRobot) -> Vec<Field> {
        let dim = robot.task().dim();
        let cartesian_space = self.job.space == Space::Cartesian;
        let mut fields = Vec::new();
        let (limits, prefix) = match (&self.job.cartesian, robot.cartesian_limits()) {
            (Some(c), _) => (Some(c.clone()), ""),
            (None, Some(c)) if cartesian_space => (Some(c.clone()), FROM_ROBOT),
            _ => (None, ""),
        };
        for (order, name) in LIMIT_ORDERS.iter().enumerate() {
            let values = limits.as_ref().and_then(|c| match order {
                0 => c.velocity.clone(),
                1 => c.acceleration.clone(),
                _ => c.jerk.clone(),
            });
            let label = format!("cartesian {name}");
            match values {
                Some(v) if v.len() == 1 => fields.push(field(
                    Cell::CartesianLimit { order, axis: None },
                    label,
                    format!("{prefix}{}", number(v[0])),
                )),
                Some(v) => {
                    for (axis, value) in v.iter().enumerate().take(dim) {
                        fields.push(field(
                            Cell::CartesianLimit {
                                order,
                                axis: Some(axis),
                            },
                            format!("{label} {}", AXES[axis.min(5)]),
                            format!("{prefix}{}", number(*value)),
                        ));
                    }
                }
                None => fields.push(noted(
                    field(Cell::CartesianLimit { order, axis: None }, label, NONE),
                    cartesian_space.then_some(MISSING),
                )),
            }
        }
        let norm = match (&self.job.cartesian, &limits) {
            (Some(c), _) if self.gives(None, "limits.cartesian.norm") => c.norm.to_string(),
            (Some(c), _) => format!("{DEFAULT}{}", c.norm),
            (None, Some(c)) => format!("{FROM_ROBOT}{}", c.norm),
            (None, None) => format!("{DEFAULT}false"),
        };
        fields.push(field(Cell::Norm, "cartesian norm", norm));
        let joints = joint_names(robot);
        for (order, name) in LIMIT_ORDERS.iter().enumerate() {
            let over = match order {
                0 => &self.job.joint.velocity,
                1 => &self.job.joint.acceleration,
                _ => &self.job.joint.jerk,
            };
            for (joint, l) in robot.joint_limits().iter().enumerate() {
                let own = match order {
                    0 => l.velocity,
                    1 => l.acceleration,
                    _ => l.jerk,
                };
                let given = over.as_ref().and_then(|v| match v.as_slice() {
                    [one] => Some(*one),
                    many => many.get(joint).copied(),
                });
                let label = format!("joint {name} {}", joints[joint]);
                let cell = Cell::JointLimit { order, joint };
                fields.push(match (given, own) {
                    (Some(v), _) => field(cell, label, number(v)),
                    (None, Some(v)) => field(cell, label, format!("{FROM_ROBOT}{}", number(v))),
                    (None, None) => noted(
                        field(cell, label, NONE),
                        Some(if cartesian_space {
                            MISSING_UNCHECKED
                        } else {
                            MISSING
                        }),
                    ),
                });
            }
        }
        fields
    }

    /// The path panel (pcm jobs; empty otherwise): the shape ([`Cell::PathShape`]), then every
    /// key of the shape ([`Cell::PathKey`]; three fields for a point or vector, labelled
    /// `centre x` ..., with index `Some(0..3)`; one field per point of a `waypoints` path as
    /// `x, y, z`), optional keys not given shown with their default marked `(default) `, the
    /// orientation of a pose robot (`rpy`, or `rpy_start` and `rpy_end`, by element) and the
    /// events (`name@at, ...`, index `None`).
    pub fn path_fields(&self) -> Vec<Field> {
        let Some(spec) = &self.job.path else {
            return Vec::new();
        };
        let mut fields = vec![field(Cell::PathShape, "shape", spec.shape().as_str())];
        let key = |key: &str, index: Option<usize>| Cell::PathKey {
            key: key.to_string(),
            index,
        };
        let vector = |fields: &mut Vec<Field>, name: &str, v: [f64; 3], names: [&str; 3]| {
            let default = !self.gives(None, &format!("path.{name}"));
            for (i, axis) in names.iter().enumerate() {
                let value = if default {
                    format!("{DEFAULT}{}", number(v[i]))
                } else {
                    number(v[i])
                };
                fields.push(field(key(name, Some(i)), format!("{name} {axis}"), value));
            }
        };
        let xyz = ["x", "y", "z"];
        let scalar = |name: &str, v: f64| {
            let value = if self.gives(None, &format!("path.{name}")) {
                number(v)
            } else {
                format!("{DEFAULT}{}", number(v))
            };
            field(key(name, None), name.replace('_', " "), value)
        };
        match &spec.geometry {
            PathGeometry::Line { start, end } => {
                vector(&mut fields, "start", *start, xyz);
                vector(&mut fields, "end", *end, xyz);
            }
            PathGeometry::Circle {
                centre,
                radius,
                normal,
                start_angle,
                turns,
            } => {
                vector(&mut fields, "centre", *centre, xyz);
                fields.push(scalar("radius", *radius));
                vector(&mut fields, "normal", *normal, xyz);
                fields.push(scalar("start_angle", *start_angle));
                fields.push(scalar("turns", *turns));
            }
            PathGeometry::Helix {
                centre,
                radius,
                normal,
                start_angle,
                turns,
                rise,
            } => {
                vector(&mut fields, "centre", *centre, xyz);
                fields.push(scalar("radius", *radius));
                vector(&mut fields, "normal", *normal, xyz);
                fields.push(scalar("start_angle", *start_angle));
                fields.push(scalar("turns", *turns));
                fields.push(scalar("rise", *rise));
            }
            PathGeometry::Spiral {
                centre,
                normal,
                start_radius,
                end_radius,
                start_angle,
                turns,
            } => {
                vector(&mut fields, "centre", *centre, xyz);
                vector(&mut fields, "normal", *normal, xyz);
                fields.push(scalar("start_radius", *start_radius));
                fields.push(scalar("end_radius", *end_radius));
                fields.push(scalar("start_angle", *start_angle));
                fields.push(scalar("turns", *turns));
            }
            PathGeometry::Waypoints { points } => {
                for (i, p) in points.iter().enumerate() {
                    fields.push(field(
                        key("points", Some(i)),
                        format!("point {i}"),
                        numbers(p),
                    ));
                }
            }
        }
        match spec.orientation {
            trajgen::path::PathOrientation::None => {}
            trajgen::path::PathOrientation::Fixed(r) => vector(&mut fields, "rpy", r, RPY),
            trajgen::path::PathOrientation::Turn { start, end } => {
                vector(&mut fields, "rpy_start", start, RPY);
                vector(&mut fields, "rpy_end", end, RPY);
            }
        }
        let events = events_text(spec.events.iter().map(|e| (e.name.as_str(), Some(e.at))));
        fields.push(field(key("events", None), "events", events));
        fields
    }
}

/// The defaults of the optional `[path]` keys.
pub(super) fn path_default(key: &str) -> Option<Value> {
    match key {
        "normal" => Some(super::edit::floats(&DEFAULT_NORMAL)),
        "start_angle" => Some(super::edit::float(DEFAULT_START_ANGLE)),
        "turns" => Some(super::edit::float(DEFAULT_TURNS)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn events_text_reads_back() {
        let events = vec![
            ("gripper_close".to_string(), None),
            ("valve".to_string(), Some(0.5)),
            ("a, b @c \"d\"".to_string(), Some(1.0)),
            (" padded".to_string(), None),
        ];
        let text = events_text(events.iter().map(|(n, a)| (n.as_str(), *a)));
        assert_eq!(
            text,
            "gripper_close, valve@0.5, \"a, b @c \\\"d\\\"\"@1, \" padded\""
        );
        assert_eq!(parse_events(&text, "k"), Ok(events));
        assert_eq!(parse_events("  ", "k"), Ok(vec![]));
        assert_eq!(
            parse_events("a @ 0.25 , b,", "k"),
            Ok(vec![("a".to_string(), Some(0.25)), ("b".to_string(), None)])
        );
        assert!(
            matches!(parse_events("a@x", "k"), Err(m) if m.contains("\"x\" after @ is not a number"))
        );
        assert!(matches!(parse_events("\"a", "k"), Err(m) if m.contains("no closing")));
        assert!(matches!(parse_events("\"a\" b", "k"), Err(m) if m.contains("unexpected 'b'")));
    }

    #[test]
    fn numbers_read_back_exactly() {
        for v in [
            0.25,
            2000.0,
            -std::f64::consts::FRAC_PI_2,
            1e-3,
            1e-12,
            -0.0,
            1e20,
            -3.25e9,
            2.5e-6,
        ] {
            assert_eq!(
                number(v).parse::<f64>().ok(),
                Some(if v == 0.0 { 0.0 } else { v })
            );
        }
        assert_eq!(number(2000.0), "2000");
        assert_eq!(number(-0.0), "0");
        // Large and small numbers with their exponent: a blend of 1e20 is not `1000000…`.
        assert_eq!(number(1e20), "1e20");
        assert_eq!(number(2.5e-6), "2.5e-6");
        assert_eq!(number(1234567.0), "1234567");
    }
}
