//! DH tables in TOML.
//!
//! A robot file lists the Denavit–Hartenberg parameters of each joint, in the standard
//! convention `A_i = Rz(θ_i + q_i)·Tz(d_i)·Tx(a_i)·Rx(α_i)` or the modified (Craig) convention
//! `A_i = Rx(α_{i-1})·Tx(a_{i-1})·Rz(θ_i + q_i)·Tz(d_i)`, where the row of joint `i` holds its
//! own `a` and `alpha` (meaning `a_{i-1}`, `α_{i-1}`). For a prismatic joint `d` is the constant
//! added to the joint variable and `theta` the constant joint angle.
//!
//! ```toml
//! name = "Scorbot ER VII"
//! convention = "standard"        # "standard" (default) | "modified"
//! task = "position"              # "position" (default) | "pose"
//! default_job = "jobs/pick-and-place.toml"
//! home = [0.0, -0.6, 1.2]        # optional: one value per joint, inside its position limits
//! [base]                         # optional fixed transform before joint 1
//! xyz = [0.0, 0.0, 0.0]
//! rpy = [0.0, 0.0, 0.0]
//! [tool]                         # optional tool offset after the last DH frame
//! xyz = [0.0, 0.0, 0.1]
//! [limits.cartesian]             # optional: a scalar or one value per task axis
//! velocity = 0.37
//! acceleration = 0.89
//! jerk = 4.45
//! norm = false                   # true: the first value bounds the magnitude of the position
//!                                # (then x, y and z take one value; different ones are refused)
//! [[joints]]
//! name = "q1"                    # optional; default q1, q2, ...
//! type = "revolute"              # "revolute" | "prismatic"
//! a = 0.05                       # m (default 0)
//! d = 0.3585                     # m (default 0)
//! alpha = -1.5707963267948966    # rad (default 0)
//! theta = 0.0                    # rad (default 0)
//! position = [-2.7, 2.7]         # optional limits
//! velocity = 1.0
//! acceleration = 2.0
//! jerk = 10.0
//! ```
//!
//! A scalar Cartesian limit is kept as a one-element vector.
//!
//! An optional `[dynamics]` table gives the mass data the dynamics need (planning never reads
//! it): the gravity vector and one `[[dynamics.links]]` entry per joint, for the link the joint
//! moves, in joint order:
//!
//! ```toml
//! [dynamics]
//! gravity = [0.0, 0.0, -9.81]    # m/s^2 in the base frame (default [0, 0, -9.81])
//! [[dynamics.links]]
//! mass = 2.0                     # kg
//! com = [-0.15, 0.0, 0.037]      # m, centre of mass in DH frame i (default [0, 0, 0])
//! inertia = [0.003, 0.0, 0.0, 0.02, 0.0, 0.02]  # ixx ixy ixz iyy iyz izz, kg m^2 about the
//!                                # centre of mass, DH frame i axes
//! gear_ratio = 1.0               # optional (default 1)
//! rotor_inertia = 0.0            # optional, kg m^2 on the motor side (default 0)
//! ```
//!
//! Here the values are checked for type and finiteness only; whether the mass is positive and
//! the inertia positive definite is checked by the dynamics, which name the key.

use std::ops::Range;
use std::path::Path;

use toml::Spanned;

use super::error::line_of;
use super::toml_read::{Document, ReadError, ReadErrorKind, Table, Value};
use super::{
    CartesianLimits, ChainStep, DescriptionError, Drive, ErrorKind, Inertial, Joint, JointKind,
    JointLimits, LoadOptions, RobotDescription, TaskKind, Transform,
};

/// The robot file as read from the TOML tree: every value that may need an error message keeps
/// its span.
#[derive(Debug)]
struct RawRobot {
    name: Option<Spanned<String>>,
    convention: Option<Spanned<String>>,
    task: Option<Spanned<String>>,
    default_job: Option<String>,
    home: Option<Spanned<Vec<f64>>>,
    base: Option<RawFrame>,
    tool: Option<RawFrame>,
    cartesian: Option<RawCartesian>,
    joints: Option<Spanned<Vec<RawJoint>>>,
    dynamics: Option<RawDynamics>,
}

#[derive(Debug)]
struct RawDynamics {
    gravity: Option<Spanned<Vec<f64>>>,
    links: Option<Spanned<Vec<RawLink>>>,
}

#[derive(Debug)]
struct RawLink {
    /// The `[[dynamics.links]]` header's span.
    span: Option<Range<usize>>,
    mass: Spanned<f64>,
    com: Option<Spanned<Vec<f64>>>,
    inertia: Spanned<Vec<f64>>,
    gear_ratio: Option<Spanned<f64>>,
    rotor_inertia: Option<Spanned<f64>>,
}

#[derive(Debug)]
struct RawFrame {
    xyz: Option<Spanned<Vec<f64>>>,
    rpy: Option<Spanned<Vec<f64>>>,
}

#[derive(Debug)]
struct RawCartesian {
    velocity: Option<Spanned<toml::Value>>,
    acceleration: Option<Spanned<toml::Value>>,
    jerk: Option<Spanned<toml::Value>>,
    norm: Option<bool>,
}

#[derive(Debug)]
struct RawJoint {
    name: Option<Spanned<String>>,
    kind: Spanned<String>,
    a: Option<Spanned<f64>>,
    d: Option<Spanned<f64>>,
    alpha: Option<Spanned<f64>>,
    theta: Option<Spanned<f64>>,
    position: Option<Spanned<Vec<f64>>>,
    velocity: Option<Spanned<f64>>,
    acceleration: Option<Spanned<f64>>,
    jerk: Option<Spanned<f64>>,
}

/// The value of `key` read by `read`, with its span, if the table has the key.
fn opt<'a, 'i, T>(
    table: &Table<'a, 'i>,
    key: &str,
    read: impl FnOnce(&Value<'a, 'i>) -> Result<T, ReadError>,
) -> Result<Option<Spanned<T>>, ReadError> {
    table
        .get(key)
        .map(|v| Ok(Spanned::new(v.span(), read(&v)?)))
        .transpose()
}

fn string(v: &Value) -> Result<String, ReadError> {
    v.str().map(str::to_string)
}

fn frame(table: &Table, key: &str) -> Result<Option<RawFrame>, ReadError> {
    let Some(value) = table.get(key) else {
        return Ok(None);
    };
    let t = value.table()?;
    t.deny_unknown(&["xyz", "rpy"])?;
    Ok(Some(RawFrame {
        xyz: opt(&t, "xyz", Value::f64s)?,
        rpy: opt(&t, "rpy", Value::f64s)?,
    }))
}

fn cartesian(table: &Table) -> Result<Option<RawCartesian>, ReadError> {
    let Some(limits) = table.get("limits") else {
        return Ok(None);
    };
    let limits = limits.table()?;
    limits.deny_unknown(&["cartesian"])?;
    let Some(c) = limits.get("cartesian") else {
        return Ok(None);
    };
    let c = c.table()?;
    c.deny_unknown(&["velocity", "acceleration", "jerk", "norm"])?;
    Ok(Some(RawCartesian {
        velocity: opt(&c, "velocity", Value::to_toml)?,
        acceleration: opt(&c, "acceleration", Value::to_toml)?,
        jerk: opt(&c, "jerk", Value::to_toml)?,
        norm: c.get("norm").map(|v| v.bool()).transpose()?,
    }))
}

fn joint(t: &Table) -> Result<RawJoint, ReadError> {
    t.deny_unknown(&[
        "name",
        "type",
        "a",
        "d",
        "alpha",
        "theta",
        "position",
        "velocity",
        "acceleration",
        "jerk",
    ])?;
    let kind = t.require("type")?;
    Ok(RawJoint {
        name: opt(t, "name", string)?,
        kind: Spanned::new(kind.span(), string(&kind)?),
        a: opt(t, "a", Value::f64)?,
        d: opt(t, "d", Value::f64)?,
        alpha: opt(t, "alpha", Value::f64)?,
        theta: opt(t, "theta", Value::f64)?,
        position: opt(t, "position", Value::f64s)?,
        velocity: opt(t, "velocity", Value::f64)?,
        acceleration: opt(t, "acceleration", Value::f64)?,
        jerk: opt(t, "jerk", Value::f64)?,
    })
}

fn dynamics(table: &Table) -> Result<Option<RawDynamics>, ReadError> {
    let Some(value) = table.get("dynamics") else {
        return Ok(None);
    };
    let t = value.table()?;
    t.deny_unknown(&["gravity", "links"])?;
    let links = match t.get("links") {
        None => None,
        Some(v) => {
            let tables = v.tables()?;
            let links = tables
                .iter()
                .map(|l| {
                    l.deny_unknown(&["mass", "com", "inertia", "gear_ratio", "rotor_inertia"])?;
                    let mass = l.require("mass")?;
                    let inertia = l.require("inertia")?;
                    Ok(RawLink {
                        span: l.span(),
                        mass: Spanned::new(mass.span(), mass.f64()?),
                        com: opt(l, "com", Value::f64s)?,
                        inertia: Spanned::new(inertia.span(), inertia.f64s()?),
                        gear_ratio: opt(l, "gear_ratio", Value::f64)?,
                        rotor_inertia: opt(l, "rotor_inertia", Value::f64)?,
                    })
                })
                .collect::<Result<_, ReadError>>()?;
            Some(Spanned::new(v.span(), links))
        }
    };
    Ok(Some(RawDynamics {
        gravity: opt(&t, "gravity", Value::f64s)?,
        links,
    }))
}

/// Read the keys and types of a robot file (the values are checked by [`parse`]).
fn read(doc: &Document) -> Result<RawRobot, ReadError> {
    let root = doc.root();
    root.deny_unknown(&[
        "name",
        "convention",
        "task",
        "default_job",
        "home",
        "base",
        "tool",
        "limits",
        "joints",
        "dynamics",
    ])?;
    let joints = match root.get("joints") {
        None => None,
        Some(v) => {
            let tables = v.tables()?;
            let joints = tables.iter().map(joint).collect::<Result<_, _>>()?;
            Some(Spanned::new(v.span(), joints))
        }
    };
    Ok(RawRobot {
        name: opt(&root, "name", string)?,
        convention: opt(&root, "convention", string)?,
        task: opt(&root, "task", string)?,
        default_job: opt(&root, "default_job", string)?.map(Spanned::into_inner),
        home: opt(&root, "home", Value::f64s)?,
        base: frame(&root, "base")?,
        tool: frame(&root, "tool")?,
        cartesian: cartesian(&root)?,
        joints,
        dynamics: dynamics(&root)?,
    })
}

/// Where a key path is, in a robot file's words: `joint 2` for `joints[1]`, `` `base` `` for
/// `base`; `None` at the top level.
fn place(path: &str) -> Option<String> {
    if path.is_empty() {
        return None;
    }
    let joint = path
        .strip_prefix("joints[")
        .and_then(|rest| rest.strip_suffix(']'))
        .and_then(|i| i.parse::<usize>().ok());
    Some(match joint {
        Some(i) => format!("joint {}", i + 1),
        None => format!("`{path}`"),
    })
}

/// Which DH convention the table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Convention {
    Standard,
    Modified,
}

/// Builds errors for one file.
struct Ctx<'a> {
    text: &'a str,
    path: &'a Path,
}

impl Ctx<'_> {
    fn err(
        &self,
        span: Option<Range<usize>>,
        kind: ErrorKind,
        message: String,
    ) -> DescriptionError {
        DescriptionError::new(
            self.path,
            span.map(|s| line_of(self.text, s.start)),
            kind,
            message,
        )
    }

    /// A reader error in the robot file's words: the place (`joint 2`, `` `tool` ``) and, for
    /// wrong values, the key (`` `a`: expected a number, found string ``).
    fn read_error(&self, e: ReadError) -> DescriptionError {
        let key = e.key;
        let (parent, last) = match key.rfind('.') {
            Some(i) => (&key[..i], &key[i + 1..]),
            None => ("", key.as_str()),
        };
        let (kind, message) = match e.kind {
            ReadErrorKind::Syntax => (ErrorKind::Syntax, format!("malformed TOML: {}", e.message)),
            ReadErrorKind::Unknown => (ErrorKind::Unknown, e.message),
            ReadErrorKind::Missing => (ErrorKind::Missing, e.message),
            _ => (ErrorKind::Value, format!("`{last}`: {}", e.message)),
        };
        let message = match (e.kind, place(parent)) {
            (ReadErrorKind::Syntax, _) | (_, None) => message,
            (_, Some(place)) => format!("{place}: {message}"),
        };
        self.err(e.span, kind, message)
    }

    fn finite(&self, value: &Spanned<f64>, what: &str) -> Result<f64, DescriptionError> {
        let v = *value.get_ref();
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(
                Some(value.span()),
                ErrorKind::Value,
                format!("{what} must be a finite number, got {v}"),
            ))
        }
    }

    fn positive(&self, value: &Spanned<f64>, what: &str) -> Result<f64, DescriptionError> {
        let v = *value.get_ref();
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(
                Some(value.span()),
                ErrorKind::Value,
                format!("{what} must be a positive number, got {v}"),
            ))
        }
    }

    fn vec3(
        &self,
        value: &Option<Spanned<Vec<f64>>>,
        what: &str,
    ) -> Result<[f64; 3], DescriptionError> {
        let Some(value) = value else {
            return Ok([0.0; 3]);
        };
        let v = value.get_ref();
        match v.as_slice() {
            [x, y, z] if v.iter().all(|c| c.is_finite()) => Ok([*x, *y, *z]),
            [_, _, _] => Err(self.err(
                Some(value.span()),
                ErrorKind::Value,
                format!("{what} must hold finite numbers, got {v:?}"),
            )),
            _ => Err(self.err(
                Some(value.span()),
                ErrorKind::Value,
                format!("{what} must hold 3 numbers, got {}", v.len()),
            )),
        }
    }

    fn frame(&self, frame: &Option<RawFrame>, table: &str) -> Result<Transform, DescriptionError> {
        let Some(frame) = frame else {
            return Ok(Transform::IDENTITY);
        };
        let xyz = self.vec3(&frame.xyz, &format!("`{table}.xyz`"))?;
        let rpy = self.vec3(&frame.rpy, &format!("`{table}.rpy`"))?;
        Ok(Transform::from_xyz_rpy(xyz, rpy))
    }

    /// A Cartesian limit: one positive number, or one per task axis. With `norm` (the first
    /// value bounds the magnitude of the position) x, y and z must be given one value: a
    /// per-axis vector whose y or z differs from x is refused ([`norm_with_axes`]), as only x's
    /// would be used.
    fn cartesian_value(
        &self,
        value: &Option<Spanned<toml::Value>>,
        key: &str,
        task: TaskKind,
        norm: bool,
    ) -> Result<Option<Vec<f64>>, DescriptionError> {
        let Some(value) = value else { return Ok(None) };
        let span = Some(value.span());
        let what = format!("`limits.cartesian.{key}`");
        let number = |v: &toml::Value| match v {
            toml::Value::Float(f) => Some(*f),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        };
        let values = match value.get_ref() {
            toml::Value::Array(items) => {
                let mut values = Vec::with_capacity(items.len());
                for item in items {
                    let Some(v) = number(item) else {
                        return Err(self.err(
                            span,
                            ErrorKind::Value,
                            format!("{what}: expected numbers, found {}", item.type_str()),
                        ));
                    };
                    values.push(v);
                }
                if values.len() != task.dim() {
                    return Err(self.err(
                        span,
                        ErrorKind::Value,
                        format!(
                            "{what} holds {} values, but a {} task has {} axes (give one number for \
                             every axis, or {})",
                            values.len(),
                            task.as_str(),
                            task.dim(),
                            task.dim()
                        ),
                    ));
                }
                values
            }
            other => match number(other) {
                Some(v) => vec![v],
                None => {
                    return Err(self.err(
                        span,
                        ErrorKind::Value,
                        format!(
                            "{what}: expected a number or an array of numbers, found {}",
                            other.type_str()
                        ),
                    ));
                }
            },
        };
        if let Some(bad) = values.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            return Err(self.err(
                span,
                ErrorKind::Value,
                format!("{what} must be positive numbers, got {bad}"),
            ));
        }
        if norm
            && let [x, y, z, ..] = values[..]
            && (y != x || z != x)
        {
            return Err(self.err(
                span,
                ErrorKind::Value,
                format!("{what}: {}", norm_with_axes(key, [x, y, z])),
            ));
        }
        Ok(Some(values))
    }
}

/// Why the Cartesian limit `limits.cartesian.{key}` (`velocity`, `acceleration`, `jerk`) given
/// as `[x, y, z, ...]` with different x, y and z is refused under `norm = true`: the magnitude
/// of the position has one limit, the first value, and the others would be dropped unread.
/// Shared by robot files and job files.
pub fn norm_with_axes(key: &str, [x, y, z]: [f64; 3]) -> String {
    format!(
        "norm = true limits the magnitude of the tool's {key} with one number, but x, y \
         and z are given different values ({x}, {y}, {z}), and only the first would be used: \
         give one number (the magnitude's limit; a pose task may add one per orientation \
         axis, [v, v, v, roll, pitch, yaw]), or set norm = false for a limit per axis"
    )
}

/// Append a constant step to `chain`, merging it into a preceding constant step and dropping
/// identities.
pub(super) fn push_fixed(chain: &mut Vec<ChainStep>, t: Transform) {
    if t.is_identity() {
        return;
    }
    if let Some(ChainStep::Fixed(last)) = chain.last_mut() {
        *last = last.then(&t);
        if last.is_identity() {
            chain.pop();
        }
    } else {
        chain.push(ChainStep::Fixed(t));
    }
}

const Z: [f64; 3] = [0.0, 0.0, 1.0];

/// Parse a DH robot file (TOML); `path` names the file in errors and is kept as the source.
pub fn parse(
    text: &str,
    path: &Path,
    options: &LoadOptions,
) -> Result<RobotDescription, DescriptionError> {
    let ctx = Ctx { text, path };
    let doc = Document::parse(text).map_err(|e| ctx.read_error(e))?;
    let raw = read(&doc).map_err(|e| ctx.read_error(e))?;

    let convention = match &raw.convention {
        None => Convention::Standard,
        Some(c) => {
            match c.get_ref().as_str() {
                "standard" => Convention::Standard,
                "modified" => Convention::Modified,
                other => {
                    return Err(ctx.err(
                    Some(c.span()),
                    ErrorKind::Value,
                    format!("unknown DH convention \"{other}\" (expected \"standard\" or \"modified\")"),
                ));
                }
            }
        }
    };
    let file_task = match &raw.task {
        None => TaskKind::Position,
        Some(t) => match t.get_ref().as_str() {
            "position" => TaskKind::Position,
            "pose" => TaskKind::Pose,
            other => {
                return Err(ctx.err(
                    Some(t.span()),
                    ErrorKind::Value,
                    format!("unknown task \"{other}\" (expected \"position\" or \"pose\")"),
                ));
            }
        },
    };
    let task = options.task.unwrap_or(file_task);

    let base = ctx.frame(&raw.base, "base")?;
    let tool = ctx.frame(&raw.tool, "tool")?;

    let raw_joints = match &raw.joints {
        Some(j) if !j.get_ref().is_empty() => j.get_ref(),
        other => {
            return Err(ctx.err(
                other.as_ref().map(|j| j.span()),
                ErrorKind::Missing,
                "the DH table has no joints: add one [[joints]] table per joint".to_string(),
            ));
        }
    };

    let mut joints: Vec<Joint> = Vec::with_capacity(raw_joints.len());
    // Per joint: DH frame i in the frame right after the joint's motion step.
    let mut after_motion: Vec<Transform> = Vec::with_capacity(raw_joints.len());
    let mut chain = Vec::new();
    push_fixed(&mut chain, base);
    for (index, rj) in raw_joints.iter().enumerate() {
        let number = index + 1;
        let name = match &rj.name {
            Some(n) => {
                if joints.iter().any(|j| j.name == *n.get_ref()) {
                    return Err(ctx.err(
                        Some(n.span()),
                        ErrorKind::Value,
                        format!(
                            "joint {number}: the name \"{}\" is used by an earlier joint",
                            n.get_ref()
                        ),
                    ));
                }
                n.get_ref().clone()
            }
            None => format!("q{number}"),
        };
        let label = format!("joint {number} (\"{name}\")");
        let kind = match rj.kind.get_ref().as_str() {
            "revolute" => JointKind::Revolute,
            "prismatic" => JointKind::Prismatic,
            other => {
                return Err(ctx.err(
                    Some(rj.kind.span()),
                    ErrorKind::JointType,
                    format!("{label}: unknown joint type \"{other}\" (expected \"revolute\" or \"prismatic\")"),
                ));
            }
        };
        let param = |v: &Option<Spanned<f64>>, key: &str| match v {
            Some(v) => ctx.finite(v, &format!("{label}: `{key}`")),
            None => Ok(0.0),
        };
        let a = param(&rj.a, "a")?;
        let d = param(&rj.d, "d")?;
        let alpha = param(&rj.alpha, "alpha")?;
        let theta = param(&rj.theta, "theta")?;

        let position = match &rj.position {
            None => None,
            Some(p) => {
                let span = Some(p.span());
                match p.get_ref().as_slice() {
                    [lo, hi] if lo.is_finite() && hi.is_finite() => {
                        if lo > hi {
                            return Err(ctx.err(
                                span,
                                ErrorKind::Value,
                                format!(
                                    "{label}: `position` limits [{lo}, {hi}] are reversed (the lower limit \
                                     must not exceed the upper)"
                                ),
                            ));
                        }
                        Some([*lo, *hi])
                    }
                    [_, _] => {
                        return Err(ctx.err(
                            span,
                            ErrorKind::Value,
                            format!(
                                "{label}: `position` limits must be finite numbers, got {:?}",
                                p.get_ref()
                            ),
                        ));
                    }
                    other => {
                        return Err(ctx.err(
                            span,
                            ErrorKind::Value,
                            format!(
                                "{label}: `position` must be [lower, upper], got {} values",
                                other.len()
                            ),
                        ));
                    }
                }
            }
        };
        let limit = |v: &Option<Spanned<f64>>, key: &str| match v {
            Some(v) => ctx
                .positive(v, &format!("{label}: `{key}` limit"))
                .map(Some),
            None => Ok(None),
        };
        let limits = JointLimits {
            position,
            velocity: limit(&rj.velocity, "velocity")?,
            acceleration: limit(&rj.acceleration, "acceleration")?,
            jerk: limit(&rj.jerk, "jerk")?,
        };

        match (convention, kind) {
            (Convention::Standard, JointKind::Revolute) => {
                chain.push(ChainStep::Joint {
                    index,
                    axis: Z,
                    offset: theta,
                });
                let after = Transform::translation(a, 0.0, d).then(&Transform::rot_x(alpha));
                push_fixed(&mut chain, after);
                after_motion.push(after);
            }
            (Convention::Standard, JointKind::Prismatic) => {
                push_fixed(&mut chain, Transform::rot_z(theta));
                chain.push(ChainStep::Joint {
                    index,
                    axis: Z,
                    offset: d,
                });
                let after = Transform::translation(a, 0.0, 0.0).then(&Transform::rot_x(alpha));
                push_fixed(&mut chain, after);
                after_motion.push(after);
            }
            (Convention::Modified, JointKind::Revolute) => {
                push_fixed(
                    &mut chain,
                    Transform::rot_x(alpha).then(&Transform::translation(a, 0.0, 0.0)),
                );
                chain.push(ChainStep::Joint {
                    index,
                    axis: Z,
                    offset: theta,
                });
                let after = Transform::translation(0.0, 0.0, d);
                push_fixed(&mut chain, after);
                after_motion.push(after);
            }
            (Convention::Modified, JointKind::Prismatic) => {
                push_fixed(
                    &mut chain,
                    Transform::rot_x(alpha).then(&Transform::translation(a, 0.0, 0.0)),
                );
                push_fixed(&mut chain, Transform::rot_z(theta));
                chain.push(ChainStep::Joint {
                    index,
                    axis: Z,
                    offset: d,
                });
                after_motion.push(Transform::IDENTITY);
            }
        }
        joints.push(Joint { name, kind, limits });
    }
    push_fixed(&mut chain, tool);

    let cartesian_limits = match &raw.cartesian {
        None => None,
        Some(c) => Some({
            let norm = c.norm.unwrap_or(false);
            CartesianLimits {
                velocity: ctx.cartesian_value(&c.velocity, "velocity", task, norm)?,
                acceleration: ctx.cartesian_value(&c.acceleration, "acceleration", task, norm)?,
                jerk: ctx.cartesian_value(&c.jerk, "jerk", task, norm)?,
                norm,
            }
        }),
    };

    let home = match &raw.home {
        None => None,
        Some(h) => {
            let span = Some(h.span());
            let q = h.get_ref();
            if q.len() != joints.len() {
                return Err(ctx.err(
                    span,
                    ErrorKind::Value,
                    format!(
                        "`home` holds {} values, but the robot has {} joints",
                        q.len(),
                        joints.len()
                    ),
                ));
            }
            for (j, (&v, joint)) in q.iter().zip(&joints).enumerate() {
                let outside = joint
                    .limits
                    .position
                    .is_some_and(|[lo, hi]| !(lo..=hi).contains(&v));
                if !v.is_finite() || outside {
                    return Err(ctx.err(
                        span,
                        ErrorKind::Value,
                        format!(
                            "`home[{j}]` = {v} for joint {} ({}) is not a finite value inside its \
                             position limits",
                            j + 1,
                            joint.name
                        ),
                    ));
                }
            }
            Some(q.clone())
        }
    };

    let name = match &raw.name {
        Some(n) => n.get_ref().clone(),
        None => path
            .file_stem()
            .map_or_else(|| "robot".to_string(), |s| s.to_string_lossy().into_owned()),
    };

    let (inertials, drives, gravity) = match &raw.dynamics {
        None => (Vec::new(), Vec::new(), None),
        Some(dynamics) => ctx.dynamics(dynamics, &joints, &after_motion)?,
    };
    let links = joints.iter().map(|j| j.name.clone()).collect();

    Ok(RobotDescription {
        name,
        source: path.to_path_buf(),
        joints,
        chain,
        task,
        cartesian_limits,
        default_job: raw.default_job,
        home,
        inertials,
        links,
        drives,
        gravity,
    })
}

/// Standard gravity pointing down the base z axis, the default of `[dynamics].gravity`.
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.80665];

/// What [`Ctx::dynamics`] reads from a `[dynamics]` table.
type DynamicsData = (Vec<Inertial>, Vec<Drive>, Option<[f64; 3]>);

impl Ctx<'_> {
    /// The `[dynamics]` table: one link per joint, values finite, the inertia six numbers.
    fn dynamics(
        &self,
        raw: &RawDynamics,
        joints: &[Joint],
        after_motion: &[Transform],
    ) -> Result<DynamicsData, DescriptionError> {
        let gravity = match &raw.gravity {
            None => DEFAULT_GRAVITY,
            gravity => self.vec3(gravity, "`dynamics.gravity`")?,
        };
        let Some(links) = &raw.links else {
            return Err(self.err(
                None,
                ErrorKind::Missing,
                format!(
                    "`dynamics` has no `links`: add one [[dynamics.links]] table per joint ({})",
                    joints.len()
                ),
            ));
        };
        if links.get_ref().len() != joints.len() {
            return Err(self.err(
                Some(links.span()),
                ErrorKind::Value,
                format!(
                    "`dynamics.links` has {} entries, but the robot has {} joints (one link per \
                     joint, in joint order)",
                    links.get_ref().len(),
                    joints.len()
                ),
            ));
        }
        let mut inertials = Vec::with_capacity(joints.len());
        let mut drives = Vec::with_capacity(joints.len());
        for (i, (link, joint)) in links.get_ref().iter().zip(joints).enumerate() {
            let key = format!("dynamics.links[{i}]");
            let mass = self.finite(&link.mass, &format!("`{key}.mass`"))?;
            let com = self.vec3(&link.com, &format!("`{key}.com`"))?;
            let values = link.inertia.get_ref();
            let inertia: [f64; 6] = match values.as_slice() {
                [a, b, c, d, e, f] if values.iter().all(|v| v.is_finite()) => {
                    [*a, *b, *c, *d, *e, *f]
                }
                _ => {
                    return Err(self.err(
                        Some(link.inertia.span()),
                        ErrorKind::Value,
                        format!(
                            "`{key}.inertia` must hold 6 finite numbers [ixx, ixy, ixz, iyy, iyz, \
                             izz], got {values:?}"
                        ),
                    ));
                }
            };
            let gear_ratio = match &link.gear_ratio {
                Some(g) => self.positive(g, &format!("`{key}.gear_ratio`"))?,
                None => 1.0,
            };
            let rotor_inertia = match &link.rotor_inertia {
                Some(r) => {
                    let v = self.finite(r, &format!("`{key}.rotor_inertia`"))?;
                    if v < 0.0 {
                        return Err(self.err(
                            Some(r.span()),
                            ErrorKind::Value,
                            format!("`{key}.rotor_inertia` must not be negative, got {v}"),
                        ));
                    }
                    v
                }
                None => 0.0,
            };
            let origin = Transform::translation(com[0], com[1], com[2]);
            let line = link.span.as_ref().map_or(String::new(), |s| {
                format!(" (line {})", line_of(self.text, s.start))
            });
            inertials.push(Inertial {
                link: joint.name.clone(),
                origin,
                mass,
                inertia,
                body: Some(i),
                placement: after_motion[i].then(&origin),
                key: format!("`{key}`{line}"),
            });
            drives.push(Drive {
                gear_ratio,
                rotor_inertia,
            });
        }
        Ok((inertials, drives, Some(gravity)))
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// Multiply out a chain at joint values `q` (test-only evaluator).
    pub(crate) fn eval_chain(desc: &RobotDescription, q: &[f64]) -> Transform {
        let mut t = Transform::IDENTITY;
        for step in &desc.chain {
            let s = match step {
                ChainStep::Fixed(f) => *f,
                ChainStep::Joint {
                    index,
                    axis,
                    offset,
                } => {
                    let v = q[*index] + offset;
                    match desc.joints[*index].kind {
                        JointKind::Revolute => axis_angle(*axis, v),
                        JointKind::Prismatic => {
                            Transform::translation(axis[0] * v, axis[1] * v, axis[2] * v)
                        }
                    }
                }
            };
            t = t.then(&s);
        }
        t
    }

    /// Rotation about the unit vector `k` by `angle` (Rodrigues).
    pub(crate) fn axis_angle(k: [f64; 3], angle: f64) -> Transform {
        let (s, c) = angle.sin_cos();
        let v = 1.0 - c;
        let [x, y, z] = k;
        Transform {
            rotation: [
                [c + x * x * v, x * y * v - z * s, x * z * v + y * s],
                [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
                [z * x * v - y * s, z * y * v + x * s, c + z * z * v],
            ],
            translation: [0.0; 3],
        }
    }

    /// Standard DH matrix `Rz(θ)·Tz(d)·Tx(a)·Rx(α)`, written out.
    fn dh_standard(theta: f64, d: f64, a: f64, alpha: f64) -> Transform {
        let (st, ct) = theta.sin_cos();
        let (sa, ca) = alpha.sin_cos();
        Transform {
            rotation: [
                [ct, -st * ca, st * sa],
                [st, ct * ca, -ct * sa],
                [0.0, sa, ca],
            ],
            translation: [a * ct, a * st, d],
        }
    }

    /// Modified (Craig) DH matrix `Rx(α)·Tx(a)·Rz(θ)·Tz(d)`, written out.
    fn dh_modified(alpha: f64, a: f64, theta: f64, d: f64) -> Transform {
        let (st, ct) = theta.sin_cos();
        let (sa, ca) = alpha.sin_cos();
        Transform {
            rotation: [
                [ct, -st, 0.0],
                [st * ca, ct * ca, -sa],
                [st * sa, ct * sa, ca],
            ],
            translation: [a, -sa * d, ca * d],
        }
    }

    pub(crate) fn assert_close(a: &Transform, b: &Transform) {
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (a.rotation[i][j] - b.rotation[i][j]).abs() < 1e-12,
                    "rotation {a:?} != {b:?}"
                );
            }
            assert!(
                (a.translation[i] - b.translation[i]).abs() < 1e-12,
                "translation {a:?} != {b:?}"
            );
        }
    }

    fn ok(text: &str) -> RobotDescription {
        match parse(text, Path::new("robot.toml"), &LoadOptions::default()) {
            Ok(d) => d,
            Err(e) => panic!("unexpected error: {e}"),
        }
    }

    fn err(text: &str) -> DescriptionError {
        match parse(text, Path::new("robot.toml"), &LoadOptions::default()) {
            Ok(d) => panic!("expected an error, got {d:?}"),
            Err(e) => e,
        }
    }

    fn check_err(text: &str, kind: ErrorKind, line: Option<usize>, needle: &str) {
        let e = err(text);
        assert_eq!(e.kind, kind, "{e}");
        assert_eq!(e.line, line, "{e}");
        assert!(
            e.message.contains(needle),
            "message {:?} lacks {needle:?}",
            e.message
        );
        assert_eq!(e.file, Path::new("robot.toml"));
    }

    const TWO_JOINTS: &str = r#"
name = "two"
[[joints]]
type = "revolute"
a = 0.3
d = 0.2
alpha = 0.7
theta = 0.1
[[joints]]
type = "revolute"
a = 0.25
d = -0.05
alpha = -1.2
theta = -0.4
"#;

    #[test]
    fn standard_two_joint_chain() {
        let d = ok(TWO_JOINTS);
        assert_eq!(d.name, "two");
        assert_eq!(d.task, TaskKind::Position);
        assert_eq!(d.dof(), 2);
        assert_eq!(d.joints[0].name, "q1");
        assert_eq!(d.joints[1].name, "q2");
        assert_eq!(d.chain.len(), 4);
        assert_eq!(
            d.chain[0],
            ChainStep::Joint {
                index: 0,
                axis: Z,
                offset: 0.1
            }
        );
        assert_eq!(
            d.chain[2],
            ChainStep::Joint {
                index: 1,
                axis: Z,
                offset: -0.4
            }
        );
        for q in [[0.0, 0.0], [0.3, -1.1], [2.5, 0.8]] {
            let expected = dh_standard(q[0] + 0.1, 0.2, 0.3, 0.7).then(&dh_standard(
                q[1] - 0.4,
                -0.05,
                0.25,
                -1.2,
            ));
            assert_close(&eval_chain(&d, &q), &expected);
        }
    }

    #[test]
    fn modified_two_joint_chain() {
        let text = TWO_JOINTS.replace(
            "name = \"two\"",
            "name = \"two\"\nconvention = \"modified\"",
        );
        let d = ok(&text);
        assert!(matches!(d.chain[0], ChainStep::Fixed(_)));
        assert_eq!(
            d.chain[1],
            ChainStep::Joint {
                index: 0,
                axis: Z,
                offset: 0.1
            }
        );
        assert_eq!(
            d.chain[3],
            ChainStep::Joint {
                index: 1,
                axis: Z,
                offset: -0.4
            }
        );
        assert_eq!(d.chain.len(), 5);
        for q in [[0.0, 0.0], [0.3, -1.1], [2.5, 0.8]] {
            let expected = dh_modified(0.7, 0.3, q[0] + 0.1, 0.2).then(&dh_modified(
                -1.2,
                0.25,
                q[1] - 0.4,
                -0.05,
            ));
            assert_close(&eval_chain(&d, &q), &expected);
        }
    }

    #[test]
    fn base_and_tool_frames() {
        let text = format!(
            "{TWO_JOINTS}[base]\nxyz = [0.1, 0.2, 0.3]\nrpy = [0.1, -0.2, 0.3]\n[tool]\nxyz = [0, 0, 0.1]\n"
        );
        let d = ok(&text);
        assert_eq!(d.chain.len(), 5, "{:?}", d.chain);
        let base = Transform::from_xyz_rpy([0.1, 0.2, 0.3], [0.1, -0.2, 0.3]);
        let tool = Transform::translation(0.0, 0.0, 0.1);
        let q = [0.4, -0.9];
        let expected = base
            .then(&dh_standard(q[0] + 0.1, 0.2, 0.3, 0.7))
            .then(&dh_standard(q[1] - 0.4, -0.05, 0.25, -1.2))
            .then(&tool);
        assert_close(&eval_chain(&d, &q), &expected);
    }

    #[test]
    fn prismatic_joints() {
        let table = r#"
[[joints]]
type = "prismatic"
a = 0.1
d = 0.5
alpha = 1.5707963267948966
theta = 0.3
[[joints]]
type = "revolute"
a = 0.2
"#;
        let d = ok(table);
        assert_eq!(d.joints[0].kind, JointKind::Prismatic);
        assert_eq!(d.chain[0], ChainStep::Fixed(Transform::rot_z(0.3)));
        assert_eq!(
            d.chain[1],
            ChainStep::Joint {
                index: 0,
                axis: Z,
                offset: 0.5
            }
        );
        let q = [0.25, 0.6];
        let expected = dh_standard(0.3, 0.5 + q[0], 0.1, std::f64::consts::FRAC_PI_2)
            .then(&dh_standard(q[1], 0.0, 0.2, 0.0));
        assert_close(&eval_chain(&d, &q), &expected);
        // exact cos(π/2) = 0 in the merged fixed step
        let ChainStep::Fixed(f) = &d.chain[2] else {
            panic!("expected a fixed step")
        };
        assert_eq!(f.rotation[1][1], 0.0);

        let d = ok(&format!("convention = \"modified\"\n{table}"));
        assert_eq!(
            d.chain[1],
            ChainStep::Joint {
                index: 0,
                axis: Z,
                offset: 0.5
            }
        );
        let expected = dh_modified(std::f64::consts::FRAC_PI_2, 0.1, 0.3, 0.5 + q[0])
            .then(&dh_modified(0.0, 0.2, q[1], 0.0));
        assert_close(&eval_chain(&d, &q), &expected);
    }

    #[test]
    fn identity_steps_dropped_and_fixed_merged() {
        let d = ok(
            "[[joints]]\ntype = \"revolute\"\n[[joints]]\ntype = \"prismatic\"\n[tool]\nrpy = [0, 0, 0]\n",
        );
        assert_eq!(
            d.chain,
            vec![
                ChainStep::Joint {
                    index: 0,
                    axis: Z,
                    offset: 0.0
                },
                ChainStep::Joint {
                    index: 1,
                    axis: Z,
                    offset: 0.0
                },
            ]
        );
        // modified: Rx(α)Tx(a) of joint 2 merges with Tz(d) of joint 1
        let d = ok(
            "convention = \"modified\"\n[[joints]]\ntype = \"revolute\"\nd = 1\n[[joints]]\ntype = \"revolute\"\na = 2\n",
        );
        assert_eq!(d.chain.len(), 3);
        assert_eq!(
            d.chain[1],
            ChainStep::Fixed(Transform::translation(2.0, 0.0, 1.0))
        );
    }

    #[test]
    fn limits_names_and_options() {
        let text = r#"
name = "r"
task = "pose"
default_job = "jobs/a.toml"
[limits.cartesian]
velocity = 1
acceleration = [1, 1, 1, 4, 5, 6.5]
norm = true
[[joints]]
name = "shoulder"
type = "revolute"
position = [-2, 2.5]
velocity = 1
acceleration = 2.0
jerk = 10
"#;
        let d = ok(text);
        assert_eq!(d.task, TaskKind::Pose);
        assert_eq!(d.default_job.as_deref(), Some("jobs/a.toml"));
        assert_eq!(d.joints[0].name, "shoulder");
        assert_eq!(
            d.joints[0].limits,
            JointLimits {
                position: Some([-2.0, 2.5]),
                velocity: Some(1.0),
                acceleration: Some(2.0),
                jerk: Some(10.0)
            }
        );
        assert_eq!(
            d.cartesian_limits,
            Some(CartesianLimits {
                velocity: Some(vec![1.0]),
                acceleration: Some(vec![1.0, 1.0, 1.0, 4.0, 5.0, 6.5]),
                jerk: None,
                norm: true,
            })
        );
        assert_eq!(d.source, Path::new("robot.toml"));
        assert!(d.inertials.is_empty());

        let options = LoadOptions {
            tip: None,
            task: Some(TaskKind::Position),
        };
        let d = parse(TWO_JOINTS, Path::new("x.toml"), &options);
        assert!(matches!(d, Ok(d) if d.task == TaskKind::Position));
        let unnamed = ok("[[joints]]\ntype = \"revolute\"\n");
        assert_eq!(unnamed.name, "robot");
        assert_eq!(unnamed.cartesian_limits, None);
    }

    /// `norm = true` bounds the magnitude of the position by the first value: a per-axis
    /// vector with different x, y, z is refused at its line, naming the key; the same value
    /// for x, y and z (and, for a pose task, orientation axes of their own) is read.
    #[test]
    fn norm_with_different_axes_is_refused() {
        check_err(
            "[limits.cartesian]\nnorm = true\nvelocity = 0.3\nacceleration = [0.37, 0.37, 0.01]\n\
             [[joints]]\ntype = \"revolute\"\n",
            ErrorKind::Value,
            Some(4),
            "`limits.cartesian.acceleration`: norm = true limits the magnitude",
        );
        let d = ok("task = \"pose\"\n[limits.cartesian]\nnorm = true\n\
             velocity = [0.3, 0.3, 0.3, 1.0, 2.0, 3.0]\n[[joints]]\ntype = \"revolute\"\n");
        assert!(d.cartesian_limits.is_some_and(|c| c.norm));
        let per_axis = ok(
            "[limits.cartesian]\nvelocity = [0.37, 0.37, 0.01]\n[[joints]]\ntype = \"revolute\"\n",
        );
        assert!(per_axis.cartesian_limits.is_some_and(|c| !c.norm));
    }

    #[test]
    fn syntax_error_line() {
        check_err(
            "name = \"x\"\n[[joints]]\ntype = \n",
            ErrorKind::Syntax,
            Some(3),
            "malformed TOML",
        );
    }

    #[test]
    fn unknown_key_line() {
        check_err(
            "name = \"x\"\n[[joints]]\ntype = \"revolute\"\nalfa = 1.0\n",
            ErrorKind::Unknown,
            Some(4),
            "alfa",
        );
        check_err(
            "colour = 1\n[[joints]]\ntype = \"revolute\"\n",
            ErrorKind::Unknown,
            Some(1),
            "colour",
        );
        check_err(
            "[limits.joint]\nvelocity = 1\n[[joints]]\ntype = \"revolute\"\n",
            ErrorKind::Unknown,
            Some(1),
            "joint",
        );
    }

    #[test]
    fn wrong_type_line() {
        check_err(
            "[[joints]]\ntype = \"revolute\"\n\na = \"0.5\"\n",
            ErrorKind::Value,
            Some(4),
            "`a`",
        );
        check_err(
            "name = 3\n[[joints]]\ntype = \"revolute\"\n",
            ErrorKind::Value,
            Some(1),
            "`name`",
        );
        check_err(
            "[[joints]]\ntype = \"revolute\"\nposition = 1.0\n",
            ErrorKind::Value,
            Some(3),
            "`position`",
        );
    }

    #[test]
    fn errors_name_the_key_from_the_tree() {
        // An element of a multi-line array: its own line, and the key with its index (the
        // line holds no `key =` to guess it from).
        check_err(
            "[[joints]]\ntype = \"revolute\"\nposition = [\n  -1.0,\n  \"x\",\n]\n",
            ErrorKind::Value,
            Some(5),
            "joint 1: `position[1]`: expected a number, found string",
        );
        // A table where a number belongs.
        check_err(
            "[[joints]]\ntype = \"revolute\"\n[joints.a]\nx = 1\n",
            ErrorKind::Value,
            Some(3),
            "joint 1: `a`: expected a number, found table",
        );
        // An unknown key names the table it is in and the keys it has.
        check_err(
            "[tool]\nxyz = [0, 0, 0]\nzyx = 1\n[[joints]]\ntype = \"revolute\"\n",
            ErrorKind::Unknown,
            Some(3),
            "`tool`: unknown field `zyx`, expected one of `xyz`, `rpy`",
        );
        check_err(
            "[[joints]]\ntype = \"revolute\"\n[[joints]]\ntype = \"revolute\"\nalfa = 0.1\n",
            ErrorKind::Unknown,
            Some(5),
            "joint 2: unknown field `alfa`",
        );
        // A missing key names the joint; its line is the joint's table.
        check_err(
            "[[joints]]\ntype = \"revolute\"\n\n[[joints]]\nd = 0.1\n",
            ErrorKind::Missing,
            Some(4),
            "joint 2: missing field `type`",
        );
        // A wrong type of a top-level key, and a negative integer where a number is fine.
        check_err(
            "home = \"zero\"\n[[joints]]\ntype = \"revolute\"\n",
            ErrorKind::Value,
            Some(1),
            "`home`: expected an array, found string",
        );
        let d = ok("[[joints]]\ntype = \"prismatic\"\nd = -1\n");
        assert_eq!(
            d.chain,
            vec![ChainStep::Joint {
                index: 0,
                axis: Z,
                offset: -1.0
            }]
        );
    }

    #[test]
    fn missing_type() {
        check_err(
            "name = \"x\"\n[[joints]]\na = 1.0\n",
            ErrorKind::Missing,
            Some(2),
            "type",
        );
    }

    #[test]
    fn unknown_joint_type_line() {
        check_err(
            "[[joints]]\ntype = \"revolute\"\n[[joints]]\ntype = \"revolut\"\n",
            ErrorKind::JointType,
            Some(4),
            "unknown joint type \"revolut\" (expected \"revolute\" or \"prismatic\")",
        );
    }

    #[test]
    fn unknown_convention_and_task() {
        check_err(
            "\nconvention = \"craig\"\n[[joints]]\ntype = \"revolute\"\n",
            ErrorKind::Value,
            Some(2),
            "\"craig\"",
        );
        check_err(
            "task = \"orientation\"\n[[joints]]\ntype = \"revolute\"\n",
            ErrorKind::Value,
            Some(1),
            "\"orientation\"",
        );
    }

    #[test]
    fn no_joints() {
        check_err("name = \"x\"\n", ErrorKind::Missing, None, "no joints");
        check_err(
            "name = \"x\"\njoints = []\n",
            ErrorKind::Missing,
            Some(2),
            "no joints",
        );
    }

    #[test]
    fn non_finite_numbers() {
        check_err(
            "[[joints]]\ntype = \"revolute\"\nalpha = nan\n",
            ErrorKind::Value,
            Some(3),
            "`alpha`",
        );
        check_err(
            "[[joints]]\ntype = \"revolute\"\nposition = [-inf, 1]\n",
            ErrorKind::Value,
            Some(3),
            "finite",
        );
        check_err(
            "[tool]\nxyz = [0, 0, inf]\n[[joints]]\ntype = \"revolute\"\n",
            ErrorKind::Value,
            Some(2),
            "tool.xyz",
        );
        check_err(
            "[tool]\nxyz = [0, 0]\n[[joints]]\ntype = \"revolute\"\n",
            ErrorKind::Value,
            Some(2),
            "3 numbers",
        );
    }

    #[test]
    fn reversed_position_limits() {
        check_err(
            "[[joints]]\ntype = \"revolute\"\nposition = [1.0, -1.0]\n",
            ErrorKind::Value,
            Some(3),
            "reversed",
        );
        check_err(
            "[[joints]]\ntype = \"revolute\"\nposition = [1.0]\n",
            ErrorKind::Value,
            Some(3),
            "[lower, upper]",
        );
    }

    #[test]
    fn non_positive_limits() {
        for key in ["velocity", "acceleration", "jerk"] {
            for value in ["0", "-1.5", "inf"] {
                let text = format!("[[joints]]\ntype = \"revolute\"\n{key} = {value}\n");
                check_err(
                    &text,
                    ErrorKind::Value,
                    Some(3),
                    &format!("`{key}` limit must be a positive"),
                );
            }
        }
        check_err(
            "[limits.cartesian]\njerk = [1, 0, 1]\n[[joints]]\ntype = \"revolute\"\n",
            ErrorKind::Value,
            Some(2),
            "positive",
        );
    }

    #[test]
    fn cartesian_limits_wrong_length() {
        check_err(
            "[limits.cartesian]\nvelocity = 1.0\nacceleration = [1, 2, 3, 4, 5, 6]\n[[joints]]\ntype = \"revolute\"\n",
            ErrorKind::Value,
            Some(3),
            "a position task has 3 axes",
        );
        check_err(
            "task = \"pose\"\n[limits.cartesian]\nvelocity = [1, 2, 3]\n[[joints]]\ntype = \"revolute\"\n",
            ErrorKind::Value,
            Some(3),
            "a pose task has 6 axes",
        );
        check_err(
            "[limits.cartesian]\nvelocity = \"fast\"\n[[joints]]\ntype = \"revolute\"\n",
            ErrorKind::Value,
            Some(2),
            "expected a number",
        );
    }

    #[test]
    fn duplicate_joint_name() {
        check_err(
            "[[joints]]\nname = \"a\"\ntype = \"revolute\"\n[[joints]]\nname = \"a\"\ntype = \"revolute\"\n",
            ErrorKind::Value,
            Some(5),
            "used by an earlier joint",
        );
    }

    #[test]
    fn dynamics_table_leaves_the_kinematics_alone() {
        let plain = "name = \"r\"\n[[joints]]\ntype = \"revolute\"\na = 0.3\nalpha = 1.0\n\
                     [[joints]]\ntype = \"prismatic\"\na = 0.1\n";
        let with = format!(
            "{plain}[dynamics]\ngravity = [0.0, -9.81, 0.0]\n[[dynamics.links]]\nmass = 2.0\n\
             com = [-0.15, 0.0, 0.0]\ninertia = [0.01, 0.0, 0.0, 0.02, 0.0, 0.02]\n\
             gear_ratio = 50.0\nrotor_inertia = 1e-5\n[[dynamics.links]]\nmass = 1.0\n\
             inertia = [0.01, 0.0, 0.0, 0.01, 0.0, 0.01]\n"
        );
        let (a, b) = (ok(plain), ok(&with));
        assert_eq!((&a.joints, &a.chain, a.task), (&b.joints, &b.chain, b.task));
        assert!(a.inertials.is_empty() && a.drives.is_empty() && a.gravity.is_none());
        assert_eq!(b.gravity, Some([0.0, -9.81, 0.0]));
        assert_eq!(b.drives[0].gear_ratio, 50.0);
        assert_eq!(b.drives[1].rotor_inertia, 0.0);
        // Link 1's centre of mass, in the frame after joint 1's motion: Tx(a) Rx(alpha) * com.
        assert_eq!(b.inertials[0].body, Some(0));
        assert!((b.inertials[0].placement.translation[0] - 0.15).abs() < 1e-15);
        assert_eq!(b.links, vec!["q1".to_string(), "q2".to_string()]);
        check_err(
            &format!("{plain}[dynamics]\nmass = 1.0\n"),
            ErrorKind::Unknown,
            Some(10),
            "unknown field `mass`",
        );
        check_err(
            &format!("{plain}[dynamics]\ngravity = [0.0, 9.81]\n"),
            ErrorKind::Value,
            Some(10),
            "`dynamics.gravity` must hold 3 numbers",
        );
    }
}
