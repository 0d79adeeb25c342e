//! The job the interactive session edits: a job file kept as a `toml_edit` document.
//!
//! The source of truth is the document, so saving keeps the file's comments, blank lines and
//! key order. Every edit changes the document, then reads its text back as a job
//! ([`Job::parse_str`]) and checks it against the robot ([`Job::validate`]); if either fails,
//! the edit is refused — the document is left exactly as it was — and the error is returned
//! as `key: message` (the job reader's words, without the file and line) for display at the
//! cell. An accepted edit can be undone and redone ([`super::history`]): undoing restores the
//! text byte for byte.
//!
//! The edits are kept by what they edit, as the panels are: `planner.rs` (planner, space,
//! `[pcm]`, seed), `waypoints.rs`, `limits.rs` (`[limits.*]`), `path.rs` (`[path]`); cell
//! text ↔ TOML values in `edit.rs` and `fields.rs`, conversions in `convert.rs`. Files are
//! written with the planner's atomic writer (`trajgen::io::csv::write_atomic`).
//!
//! # What a cell's text is
//!
//! * Numbers: any `f64` Rust reads (`0.25`, `-1`, `1e-3`), finite; written back as TOML floats
//!   (`0.25`, never `"0.25"`), in place of the old value with its spacing and comment kept. An
//!   element of an inline array is replaced alone, the array's other elements and layout kept.
//!   Entering the number a key holds already changes nothing (`0.20` stays as written).
//! * Choices ([`JobDocument::choices`]): by name (`lswb`, `cylindrical`, `special`, `true`).
//! * Empty text removes an optional key (a waypoint's `blend`, a job override in
//!   `[limits.joint]`, the whole of a Cartesian limit with `axis: None`, `[pcm] knots`, an
//!   optional `[path]` key such as `normal`), so its default applies again.
//! * Lists of numbers (a Cartesian limit with `axis: None`, a `[path]` point or vector with
//!   `index: None`): numbers separated by commas, `0.4, -0.1, 0.3`, with or without the
//!   brackets the job file writes (`[0.4, -0.1, 0.3]`); all the points of a `waypoints` path
//!   at once separated by `;` or as the job file writes them, `[[0, 0, 0], [0.1, 0, 0]]`.
//! * **Events** ([`Cell::Events`], and `[path]` `events` as [`Cell::PathKey`]): a list
//!   separated by commas, each `name` (fires on arrival at the waypoint) or `name@fraction`
//!   (at that fraction of the segment leaving the waypoint; for path events, `name@at` with
//!   `at` the fraction of the path's length, required). White space around names and numbers
//!   is ignored. A name that is empty, holds `,`, `@`, `"` or `\`, or starts or ends with white
//!   space is written in double quotes, with `\"` and `\\` inside: `gripper_close,
//!   valve@0.5, "a, b"@1`. Empty text: no events.
//!
//! # Edits that change more than one key
//!
//! * [`Cell::Coordinates`] converts the waypoint: `position` ↔ `cylindrical`
//!   ([`cartesian_to_cylindrical`], [`cylindrical_to_cartesian`]); to `joints` it is refused
//!   (change the space instead).
//! * [`Cell::Space`] converts every waypoint: Cartesian → joint by inverse kinematics continued
//!   from `start_joints` or the robot's home (the message names the waypoint IK fails for),
//!   joint → Cartesian by forward kinematics (`rpy` added for pose robots).
//! * [`Cell::Planner`]: to `pcm` adds a `[path]` when there is none (a line from the first
//!   waypoint's tool point to the second's, or a short line at the tool point of the start);
//!   away from `pcm` removes `[path]` and `[pcm]` (the job format refuses them for other
//!   planners), adding the path's start and end as waypoints when fewer than two are left.
//! * [`Cell::PathShape`] replaces the shape's keys by the ones that shape had when it was left
//!   earlier in the session, else by values around the old path's start (a circle or helix of
//!   radius 0.05 m starting there, a spiral centred there, ...); the orientation and the events
//!   stay.
//! * A waypoint edit (a cell, add, delete, duplicate, move) in a job whose waypoints are an
//!   inline array (`waypoints = [{ ... }, ...]`) first rewrites them as `[[waypoints]]` tables
//!   at the end of the file, their keys and values as they were (comments inside the inline
//!   array are not kept; undo restores the text).
//! * A Cartesian limit or `norm` edited in a job without `[limits.cartesian]` creates it with
//!   the robot file's values (the job's table replaces the robot file's as a whole).
//! * [`Cell::JointLimit`] writes `[limits.joint]` as one value per joint, the other joints
//!   keeping the value they had (the job's, else the robot file's; a joint with neither takes
//!   the entered value too).
//!
//! Values shown in [`Field::value`] are the numbers' shortest forms that read back as the same
//! number, so entering the shown text again changes nothing; a value the job does not give is
//! marked `(robot) ` (from the robot file) or `(default) `, and `—` is a value nobody gives.

mod convert;
mod edit;
pub mod fields;
mod limits;
mod path;
mod planner;
#[cfg(test)]
mod tests;
mod waypoints;

use std::path::{Component, Path, PathBuf};

use toml_edit::{DocumentMut, Item, Table, Value};
use trajgen::io::job::{
    EventAt, Job, JobError, PathGeometry, PathShape, PlannerKind, Space, Target,
};
use trajgen::path::{PathOrientation, cartesian_to_cylindrical, cylindrical_to_cartesian};
use trajgen::{Kinematics, RuntimeRobot};

use super::history::History;
use convert::tidy3;
use edit::{
    CARTESIAN_KEYS, JOINT_KEYS, WAYPOINT_KEYS, float, floats, number_of, numbers_of, set_number,
    set_number_element, set_value,
};
use limits::{cartesian_table, set_cartesian_limit, set_joint_limit};
use path::{path_table, set_path_key, set_shape};
use planner::{set_knots, set_pcm_method, set_planner, set_seed, set_space};
use waypoints::{events_value, set_target_kind, target_key, waypoint_table};

/// The names of the three limit orders, as in `[limits.*]`.
pub const LIMIT_ORDERS: [&str; 3] = ["velocity", "acceleration", "jerk"];

/// The planner choices.
static PLANNERS: [&str; 3] = ["ptp", "lswb", "pcm"];
/// The space choices.
static SPACES: [&str; 2] = ["cartesian", "joint"];
/// The `[pcm] method` names, in cycling order (the job reader's, `PcmMethod::ALL`).
static PCM_METHODS: [&str; trajgen::io::job::PcmMethod::ALL.len()] = {
    let all = trajgen::io::job::PcmMethod::ALL;
    let mut names = [""; trajgen::io::job::PcmMethod::ALL.len()];
    let mut i = 0;
    while i < names.len() {
        names[i] = all[i].0;
        i += 1;
    }
    names
};
/// The target kinds of a waypoint.
static TARGETS: [&str; 3] = ["position", "cylindrical", "joints"];
/// The transition choices.
static TRANSITIONS: [&str; 2] = ["normal", "special"];
/// `norm`.
static BOOLS: [&str; 2] = ["false", "true"];
/// The path shapes.
static SHAPES: [&str; 5] = ["line", "circle", "helix", "spiral", "waypoints"];

/// The file name a generated job is read under until it is saved (its folder is the current
/// one, so a relative robot path is read as given).
const UNSAVED_NAME: &str = "unsaved-job.toml";

/// The job being edited: the document, the last valid job read from it, where it is saved and
/// its undo history.
#[derive(Debug, Clone)]
pub struct JobDocument {
    doc: DocumentMut,
    job: Job,
    path: Option<PathBuf>,
    saved: String,
    style: Style,
    history: History,
    /// The `[path]` parameters of each shape left by a shape change, by shape name: a shape
    /// chosen again gets them back instead of its defaults.
    shapes: Vec<(&'static str, Vec<(String, Value)>)>,
}

/// Which editable value a field is.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// `planner`: `ptp`, `lswb` or `pcm`.
    Planner,
    /// `space`: `cartesian` or `joint` (converts every waypoint).
    Space,
    /// `sample_rate` (Hz).
    SampleRate,
    /// `[pcm] knots` (a whole number; empty for the default).
    Knots,
    /// `[pcm] method`: `optimal`, `constant-bounds` or `thesis`.
    PcmMethod,
    /// `seed` (a whole number; empty for the default, 0).
    Seed,
    /// `start_joints` of a Cartesian job (numbers, one per joint; empty: the robot's home).
    StartJoints,
    /// `hold_joints` of a redundant arm's Cartesian job (joint names; empty: the planner's
    /// choice).
    HoldJoints,
    /// The kind of a waypoint's target: `position`, `cylindrical` or `joints` (converts it).
    Coordinates {
        /// Index of the waypoint.
        waypoint: usize,
    },
    /// One number of a waypoint's `position`, `cylindrical` or `joints`.
    Coordinate {
        /// Index of the waypoint.
        waypoint: usize,
        /// Index in the array.
        axis: usize,
    },
    /// One of a waypoint's roll, pitch, yaw (pose robots).
    Rpy {
        /// Index of the waypoint.
        waypoint: usize,
        /// 0 roll, 1 pitch, 2 yaw.
        axis: usize,
    },
    /// A waypoint's `blend` radius (empty: no key, 0).
    Blend {
        /// Index of the waypoint.
        waypoint: usize,
    },
    /// A waypoint's `transition`: `normal` or `special`.
    Transition {
        /// Index of the waypoint.
        waypoint: usize,
    },
    /// A waypoint's `events`, as the events text of the [module documentation](self).
    Events {
        /// Index of the waypoint.
        waypoint: usize,
    },
    /// A `[limits.cartesian]` limit.
    CartesianLimit {
        /// 0 velocity, 1 acceleration, 2 jerk.
        order: usize,
        /// The task axis; `None`: the scalar for every axis (or a list of one per axis).
        axis: Option<usize>,
    },
    /// `[limits.cartesian] norm`: `false` or `true`.
    Norm,
    /// A `[limits.joint]` override of one joint.
    JointLimit {
        /// 0 velocity, 1 acceleration, 2 jerk.
        order: usize,
        /// Index of the joint.
        joint: usize,
    },
    /// `[path] shape`: `line`, `circle`, `helix`, `spiral` or `waypoints`.
    PathShape,
    /// A line of a job file with errors being fixed ([`super::repair`]); not a job key.
    FileLine {
        /// 0-based line.
        line: usize,
    },
    /// Another `[path]` key: `radius`, `centre` with `index: Some(1)` (one element) or `None`
    /// (`x, y, z`), `points` with `Some(i)` (point `i` as `x, y, z`; `i` = the number of points
    /// appends one, empty text deletes it), `rpy`, `rpy_start`, `rpy_end`, `events` (text).
    PathKey {
        /// The key in `[path]`.
        key: String,
        /// The element, for arrays.
        index: Option<usize>,
    },
}

/// An edit of one point of a `waypoints` path ([`JobDocument::edit_path_point`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointEdit {
    /// A point after it.
    Add,
    /// Remove it.
    Delete,
    /// Swap it with the point before (`up`) or after it.
    Move {
        /// Towards the start of the path.
        up: bool,
    },
}

/// One editable value as the session shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// What it edits.
    pub cell: Cell,
    /// Its name (`blend`, `x`, `cartesian velocity`, `joint jerk q2`, `centre y`).
    pub label: String,
    /// The value formatted for display (see the [module documentation](self)): `0.25`,
    /// `(robot) 1.5`, `(default) normal`, `—`.
    pub value: String,
    /// Something to know about it, e.g. [`fields::MISSING`].
    pub note: Option<String>,
}

/// A job error as shown at a cell: `key: message`, without the file and line.
fn message(e: &JobError) -> String {
    if e.key.is_empty() {
        e.message.clone()
    } else {
        format!("{}: {}", e.key, e.message)
    }
}

/// A number from a cell's text (`key` names the cell in the error).
fn number(text: &str, key: &str) -> Result<f64, String> {
    let text = text.trim();
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("{key}: must be a finite number, got {text}")),
        Err(_) => Err(format!("{key}: expected a number, got \"{text}\"")),
    }
}

/// One of `options`, by name.
fn choice<'c>(text: &str, options: &[&'c str], key: &str) -> Result<&'c str, String> {
    let text = text.trim();
    options
        .iter()
        .find(|o| o.eq_ignore_ascii_case(text))
        .copied()
        .ok_or_else(|| {
            let allowed: Vec<String> = options.iter().map(|o| format!("\"{o}\"")).collect();
            format!(
                "{key}: unknown value \"{text}\" (expected one of {})",
                allowed.join(", ")
            )
        })
}

/// `path` relative to the folder `base` (both absolute), with `/` between components; `path`
/// itself when they share no root.
fn relative(path: &Path, base: &Path) -> String {
    let p: Vec<Component> = path.components().collect();
    let b: Vec<Component> = base.components().collect();
    let common = p.iter().zip(&b).take_while(|(x, y)| x == y).count();
    if common == 0 {
        return path.to_string_lossy().into_owned();
    }
    let mut parts: Vec<String> = vec!["..".to_string(); b.len() - common];
    parts.extend(
        p[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    if parts.is_empty() {
        ".".to_string()
    } else {
        parts.join("/")
    }
}

/// Whether `a` (which may not exist yet) and the existing file `b` are the same file.
fn same_file(a: &Path, b: &Path) -> bool {
    let Ok(b) = std::fs::canonicalize(b) else {
        return false;
    };
    if let Ok(a) = std::fs::canonicalize(a) {
        return a == b;
    }
    let folder = match a.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    match (std::fs::canonicalize(folder), a.file_name()) {
        (Ok(folder), Some(name)) => folder.join(name) == b,
        _ => false,
    }
}

/// Write `text` to `path` atomically: a temporary file in the same folder, flushed to disk,
/// renamed over `path` (an existing file's permissions kept). Never leaves a partial file or
/// the temporary file behind.
pub(super) fn write_atomic(path: &Path, text: &str) -> Result<(), String> {
    // The planner's writer, as for its CSV files: a temporary file beside the target, synced
    // and renamed over it, the target's permissions kept (a new file: 0666 less the umask).
    trajgen::io::csv::write_atomic(path, |w| w.write_all(text.as_bytes()))
        .map_err(|e| e.to_string())
}

/// How a file writes what `toml_edit` does not keep: `\r\n` line ends (read as `\n`) and a
/// byte order mark (dropped).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
struct Style {
    crlf: bool,
    bom: bool,
}

impl Style {
    /// The style of a file's text.
    fn of(text: &str) -> Style {
        Style {
            crlf: text.contains("\r\n"),
            bom: text.starts_with('\u{feff}'),
        }
    }
}

/// The text of `doc` in the file's style.
fn render(doc: &DocumentMut, style: Style) -> String {
    let mut text = doc.to_string();
    if style.crlf {
        text = text.replace("\r\n", "\n").replace('\n', "\r\n");
    }
    if style.bom && !text.starts_with('\u{feff}') {
        text.insert(0, '\u{feff}');
    }
    text
}

/// `text` with its top-level `robot` set to `robot` (unchanged if it is not a job document).
fn with_robot(text: &str, robot: &str, style: Style) -> String {
    match text.parse::<DocumentMut>() {
        Ok(mut doc) => {
            edit::set_root_string(&mut doc, "robot", robot);
            render(&doc, style)
        }
        Err(_) => text.to_string(),
    }
}

impl JobDocument {
    /// Read a job file, parse it and check it against `robot`. The error is the job's
    /// `file:line: key: message`.
    pub fn open(path: &Path, robot: &RuntimeRobot) -> Result<JobDocument, String> {
        let bytes = std::fs::read(path)
            .map_err(|e| format!("{}: cannot read the job file: {e}", path.display()))?;
        let text = String::from_utf8(bytes)
            .map_err(|_| format!("{}: the job file is not UTF-8 text", path.display()))?;
        JobDocument::from_text(path, &text, &text, robot)
    }

    /// The job `text` of the file `path`, whose text on disk is `saved` (a text fixed in the
    /// session and not saved yet differs from it).
    ///
    /// # Errors
    /// The text is not a valid job for `robot` (the job reader's error, with file and line).
    pub fn from_text(
        path: &Path,
        text: &str,
        saved: &str,
        robot: &RuntimeRobot,
    ) -> Result<JobDocument, String> {
        let job = Job::parse_str(text, path).map_err(|e| e.to_string())?;
        job.validate(robot).map_err(|e| e.to_string())?;
        let doc = text
            .parse::<DocumentMut>()
            .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(JobDocument {
            doc,
            job,
            path: Some(path.to_path_buf()),
            style: Style::of(text),
            saved: saved.to_string(),
            history: History::new(),
            shapes: Vec::new(),
        })
    }

    /// A job for a robot file without `default_job`, not saved anywhere yet ([`path`] is
    /// `None`): a Cartesian LSwB job through three tool points around the robot's home (its
    /// `home`, else the middle of each joint range or 0, turned away from a singular pose) with
    /// the first joint at −0.2, 0 and +0.2 (rad or m), blend 0.01 m at the middle one, robot
    /// `robot_file` as given, the robot file's limits (illustrative Cartesian limits, marked so
    /// in a comment, where it gives none, so the job can be planned) and `start_joints` where
    /// the robot has no `home`. Points reached by forward kinematics are always reachable. It
    /// is not dirty until edited.
    ///
    /// [`path`]: JobDocument::path
    ///
    /// # Errors
    /// Both candidate jobs invalid for this robot (not expected: the last resort is a line at
    /// the home tool point), with the planner's message.
    pub fn generated(robot_file: &Path, robot: &RuntimeRobot) -> Result<JobDocument, String> {
        let candidates = [
            convert::generated_text(robot_file, robot),
            convert::fallback_text(robot_file, robot),
        ];
        let unsaved = Path::new(UNSAVED_NAME);
        let mut last = None;
        for text in candidates {
            let checked =
                Job::parse_str(&text, unsaved).and_then(|job| job.validate(robot).map(|()| job));
            let doc = text.parse::<DocumentMut>();
            match (checked, doc) {
                (Ok(mut job), Ok(doc)) => {
                    // Not a file yet: the plan's errors must not name one.
                    job.file = None;
                    return Ok(JobDocument {
                        doc,
                        job,
                        path: None,
                        saved: text,
                        style: Style::default(),
                        history: History::new(),
                        shapes: Vec::new(),
                    });
                }
                (Err(e), _) => last = Some(e.to_string()),
                (_, Err(e)) => last = Some(e.to_string()),
            }
        }
        // The fallback is a line at the home tool point, which every robot should accept.
        Err(format!(
            "{}: no job could be generated for this robot ({}); open a job file instead",
            robot_file.display(),
            last.unwrap_or_default()
        ))
    }

    /// The last valid job (what the document's text says).
    pub fn job(&self) -> &Job {
        &self.job
    }

    /// The document's text, as it would be saved.
    pub fn text(&self) -> String {
        render(&self.doc, self.style)
    }

    /// The job file; `None` for a generated job not saved yet.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Whether the text differs from the one opened, generated or last saved (undoing back to
    /// it makes the document clean again).
    pub fn is_dirty(&self) -> bool {
        self.text() != self.saved
    }

    /// Whether there is an edit to undo.
    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }

    /// Whether there is an edit to redo.
    pub fn can_redo(&self) -> bool {
        self.history.can_redo()
    }

    /// The names a choice cell takes, in cycling order; `None` for a cell edited as text.
    pub fn choices(cell: &Cell) -> Option<&'static [&'static str]> {
        match cell {
            Cell::Planner => Some(&PLANNERS),
            Cell::Space => Some(&SPACES),
            Cell::PcmMethod => Some(&PCM_METHODS),
            Cell::Coordinates { .. } => Some(&TARGETS),
            Cell::Transition { .. } => Some(&TRANSITIONS),
            Cell::Norm => Some(&BOOLS),
            Cell::PathShape => Some(&SHAPES),
            _ => None,
        }
    }

    /// The dotted key of a cell, as the job reader names it in errors.
    pub fn cell_key(&self, cell: &Cell) -> String {
        let wp = |w: &usize| format!("waypoints[{w}]");
        match cell {
            Cell::FileLine { line } => format!("line {}", line + 1),
            Cell::Planner => "planner".into(),
            Cell::Space => "space".into(),
            Cell::SampleRate => "sample_rate".into(),
            Cell::Knots => "pcm.knots".into(),
            Cell::PcmMethod => "pcm.method".into(),
            Cell::Seed => "seed".into(),
            Cell::StartJoints => "start_joints".into(),
            Cell::HoldJoints => "hold_joints".into(),
            Cell::Coordinates { waypoint } => wp(waypoint),
            Cell::Coordinate { waypoint, axis } => {
                let kind = self
                    .job
                    .waypoints
                    .get(*waypoint)
                    .map_or("position", |w| target_key(&w.target));
                format!("{}.{kind}[{axis}]", wp(waypoint))
            }
            Cell::Rpy { waypoint, axis } => format!("{}.rpy[{axis}]", wp(waypoint)),
            Cell::Blend { waypoint } => format!("{}.blend", wp(waypoint)),
            Cell::Transition { waypoint } => format!("{}.transition", wp(waypoint)),
            Cell::Events { waypoint } => format!("{}.events", wp(waypoint)),
            Cell::CartesianLimit { order, axis } => {
                let name = LIMIT_ORDERS.get(*order).copied().unwrap_or("limit");
                match axis {
                    Some(a) => format!("limits.cartesian.{name}[{a}]"),
                    None => format!("limits.cartesian.{name}"),
                }
            }
            Cell::Norm => "limits.cartesian.norm".into(),
            Cell::JointLimit { order, joint } => {
                let name = LIMIT_ORDERS.get(*order).copied().unwrap_or("limit");
                format!("limits.joint.{name}[{joint}]")
            }
            Cell::PathShape => "path.shape".into(),
            Cell::PathKey { key, index } => match index {
                Some(i) => format!("path.{key}[{i}]"),
                None => format!("path.{key}"),
            },
        }
    }

    /// The name a generated job is read under (robot paths relative to the current folder).
    fn parse_path(&self) -> PathBuf {
        self.path
            .clone()
            .unwrap_or_else(|| PathBuf::from(UNSAVED_NAME))
    }

    /// Read `text` as the job and check it against `robot`.
    fn check(&self, text: &str, robot: &RuntimeRobot) -> Result<Job, String> {
        let mut job = Job::parse_str(text, &self.parse_path()).map_err(|e| message(&e))?;
        job.validate(robot).map_err(|e| message(&e))?;
        if self.path.is_none() {
            // Not a file yet: the plan's errors must not name one.
            job.file = None;
        }
        Ok(job)
    }

    /// Whether the job file changed on disk since the session read or last saved it (another
    /// program wrote it): its text is not the one read. A file that is gone has not changed
    /// (saving writes it again); a job without a file neither.
    pub fn changed_on_disk(&self) -> bool {
        self.path
            .as_ref()
            .and_then(|p| std::fs::read(p).ok())
            .is_some_and(|bytes| bytes != self.saved.as_bytes())
    }

    /// Make `text` the document (already known to be a valid job, or checked here).
    fn load(&mut self, text: &str, robot: &RuntimeRobot) -> Result<(), String> {
        let job = self.check(text, robot)?;
        let doc = text.parse::<DocumentMut>().map_err(|e| e.to_string())?;
        self.doc = doc;
        self.job = job;
        Ok(())
    }

    /// Edit a copy of the document with `f`; keep it if its text is a valid job (the old text
    /// goes on the undo stack), else leave everything as it was and return the error. An edit
    /// that changes no text is accepted and not recorded.
    fn apply(
        &mut self,
        robot: &RuntimeRobot,
        f: impl FnOnce(&mut DocumentMut, &Job) -> Result<(), String>,
    ) -> Result<(), String> {
        let before = self.text();
        let mut doc = self.doc.clone();
        f(&mut doc, &self.job)?;
        let text = render(&doc, self.style);
        if text == before {
            return Ok(());
        }
        let job = self.check(&text, robot)?;
        // Read back from the text, so that every table has its place in the text.
        self.doc = text.parse::<DocumentMut>().map_err(|e| e.to_string())?;
        self.job = job;
        self.history.record(before);
        Ok(())
    }

    /// Set a cell from its text (see the [module documentation](self) for the forms), edit
    /// the document and check the job. On an error nothing changes and the message names
    /// what is wrong (`waypoints[1].blend: the blend radius must be ...`).
    pub fn set(&mut self, cell: &Cell, text: &str, robot: &RuntimeRobot) -> Result<(), String> {
        let key = self.cell_key(cell);
        let text = text.trim();
        if *cell == Cell::PathShape {
            return self.set_shape(choice(text, &SHAPES, &key)?, robot, &key);
        }
        self.apply(robot, |doc, job| {
            edit_cell(doc, job, robot, cell, text, &key)
        })
    }

    /// Undo the last accepted edit; `false` if there is none (or its text no longer checks
    /// against `robot`, when nothing changes).
    pub fn undo(&mut self, robot: &RuntimeRobot) -> bool {
        let current = self.text();
        let Some(previous) = self.history.undo(current) else {
            return false;
        };
        if self.load(&previous, robot).is_ok() {
            true
        } else {
            self.history.cancel_undo(previous);
            false
        }
    }

    /// Redo the last undone edit; `false` if there is none.
    pub fn redo(&mut self, robot: &RuntimeRobot) -> bool {
        let current = self.text();
        let Some(next) = self.history.redo(current) else {
            return false;
        };
        if self.load(&next, robot).is_ok() {
            true
        } else {
            self.history.cancel_redo(next);
            false
        }
    }

    /// Save to the job's file, atomically (a temporary file in the same folder, renamed over
    /// it; through a symbolic link, the file it points to). Returns the path; an error for a
    /// generated job not saved yet (use [`JobDocument::save_as`]).
    pub fn save(&mut self) -> Result<PathBuf, String> {
        let Some(path) = self.path.clone() else {
            return Err(
                "the job has no file yet: save it under a name first (save as)".to_string(),
            );
        };
        let is_link = std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_symlink());
        let target = if is_link {
            std::fs::canonicalize(&path)
                .map_err(|e| format!("cannot follow the link {}: {e}", path.display()))?
        } else {
            path.clone()
        };
        let text = self.text();
        write_atomic(&target, &text)?;
        self.saved = text;
        Ok(path)
    }

    /// Save under `path` (atomically, as [`JobDocument::save`]) and keep editing it there.
    /// Refused: the robot file `robot_file` itself, a directory, a symbolic link, anything but
    /// a regular file, a folder that does not exist. `robot = "..."` is rewritten relative to
    /// the new folder (in the undo history too).
    pub fn save_as(&mut self, path: &Path, robot_file: &Path) -> Result<(), String> {
        if let Ok(meta) = std::fs::symlink_metadata(path) {
            let kind = meta.file_type();
            if kind.is_symlink() {
                return Err(format!(
                    "{} is a symbolic link: save to the file itself",
                    path.display()
                ));
            }
            if kind.is_dir() {
                return Err(format!("{} is a directory", path.display()));
            }
            if !kind.is_file() {
                return Err(format!("{} is not a regular file", path.display()));
            }
        }
        if same_file(path, robot_file) {
            return Err(format!(
                "{} is the robot file: choose another name for the job",
                path.display()
            ));
        }
        let folder = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let folder = std::fs::canonicalize(folder)
            .map_err(|e| format!("cannot save in {}: {e}", folder.display()))?;
        let robot_abs = std::fs::canonicalize(robot_file)
            .map_err(|e| format!("cannot find the robot file {}: {e}", robot_file.display()))?;
        let robot = relative(&robot_abs, &folder);
        let mut doc = self.doc.clone();
        edit::set_root_string(&mut doc, "robot", &robot);
        let text = render(&doc, self.style);
        let job = Job::parse_str(&text, path).map_err(|e| message(&e))?;
        write_atomic(path, &text)?;
        self.doc = text.parse::<DocumentMut>().map_err(|e| e.to_string())?;
        self.job = job;
        self.path = Some(path.to_path_buf());
        self.saved = text;
        let style = self.style;
        self.history.rewrite(|t| with_robot(t, &robot, style));
        Ok(())
    }
}

/// The edit of one cell (see [`JobDocument::set`]).
fn edit_cell(
    doc: &mut DocumentMut,
    job: &Job,
    robot: &RuntimeRobot,
    cell: &Cell,
    text: &str,
    key: &str,
) -> Result<(), String> {
    match cell {
        Cell::FileLine { .. } => Err(format!(
            "{key}: a line of the file's text, edited while the file has errors"
        )),
        Cell::Planner => set_planner(doc, job, robot, choice(text, &PLANNERS, key)?),
        Cell::Space => set_space(doc, job, robot, choice(text, &SPACES, key)?),
        Cell::SampleRate => {
            let v = number(text, key)?;
            set_number(doc.as_table_mut(), "sample_rate", v, &edit::ROOT_KEYS);
            Ok(())
        }
        Cell::Knots => set_knots(doc, text, key),
        Cell::PcmMethod => set_pcm_method(doc, choice(text, &PCM_METHODS, key)?),
        Cell::Seed => set_seed(doc, text, key),
        Cell::StartJoints => {
            let root = doc.as_table_mut();
            if text.trim().is_empty() {
                root.remove("start_joints");
            } else {
                let q = fields::parse_numbers(text, key)?;
                set_value(root, "start_joints", floats(&q), &edit::ROOT_KEYS);
            }
            Ok(())
        }
        Cell::HoldJoints => {
            let root = doc.as_table_mut();
            let names: Vec<&str> = text
                .split(|c: char| c == ',' || c.is_whitespace())
                .filter(|n| !n.is_empty())
                .collect();
            if names.is_empty() {
                root.remove("hold_joints");
            } else {
                let list: toml_edit::Array = names.into_iter().collect();
                set_value(root, "hold_joints", Value::Array(list), &edit::ROOT_KEYS);
            }
            Ok(())
        }
        Cell::Coordinates { waypoint } => {
            set_target_kind(doc, job, *waypoint, choice(text, &TARGETS, key)?, key)
        }
        Cell::Coordinate { waypoint, axis } => {
            let v = number(text, key)?;
            let kind = job
                .waypoints
                .get(*waypoint)
                .map_or("position", |w| target_key(&w.target));
            let table = edit::waypoint_mut(doc, *waypoint)?;
            let ok = table
                .get_mut(kind)
                .is_some_and(|item| set_number_element(item, *axis, v));
            if ok {
                Ok(())
            } else {
                Err(format!("{key}: the waypoint has no such coordinate"))
            }
        }
        Cell::Rpy { waypoint, axis } => {
            let v = number(text, key)?;
            if *axis >= 3 {
                return Err(format!("{key}: rpy has 3 angles (0 roll, 1 pitch, 2 yaw)"));
            }
            let current = job.waypoints.get(*waypoint).and_then(|w| w.rpy);
            let table = edit::waypoint_mut(doc, *waypoint)?;
            let done = table
                .get_mut("rpy")
                .is_some_and(|item| set_number_element(item, *axis, v));
            if !done {
                let mut r = current.unwrap_or([0.0; 3]);
                r[*axis] = v;
                set_value(table, "rpy", floats(&r), &WAYPOINT_KEYS);
            }
            Ok(())
        }
        Cell::Blend { waypoint } => {
            let table = edit::waypoint_mut(doc, *waypoint)?;
            if text.is_empty() {
                table.remove("blend");
            } else {
                set_number(table, "blend", number(text, key)?, &WAYPOINT_KEYS);
            }
            Ok(())
        }
        Cell::Transition { waypoint } => {
            let name = choice(text, &TRANSITIONS, key)?;
            let table = edit::waypoint_mut(doc, *waypoint)?;
            if table.get("transition").and_then(Item::as_str) != Some(name) {
                set_value(table, "transition", Value::from(name), &WAYPOINT_KEYS);
            }
            Ok(())
        }
        Cell::Events { waypoint } => {
            let events = fields::parse_events(text, key)?;
            let current: Vec<(String, Option<f64>)> = job
                .waypoints
                .get(*waypoint)
                .map(|w| {
                    w.events
                        .iter()
                        .map(|e| {
                            let at = match e.at {
                                EventAt::Arrival => None,
                                EventAt::Fraction(f) => Some(f),
                            };
                            (e.name.clone(), at)
                        })
                        .collect()
                })
                .unwrap_or_default();
            let table = edit::waypoint_mut(doc, *waypoint)?;
            if events == current {
                return Ok(());
            }
            if events.is_empty() {
                table.remove("events");
            } else {
                set_value(
                    table,
                    "events",
                    events_value(&events, "fraction")?,
                    &WAYPOINT_KEYS,
                );
            }
            Ok(())
        }
        Cell::CartesianLimit { order, axis } => {
            set_cartesian_limit(doc, job, robot, *order, *axis, text, key)
        }
        Cell::Norm => {
            let norm = choice(text, &BOOLS, key)? == "true";
            let table = cartesian_table(doc, job, robot)?;
            if table.get("norm").and_then(Item::as_bool) != Some(norm) {
                set_value(table, "norm", Value::from(norm), &CARTESIAN_KEYS);
            }
            Ok(())
        }
        Cell::JointLimit { order, joint } => {
            set_joint_limit(doc, job, robot, *order, *joint, text, key)
        }
        Cell::PathShape => set_shape(doc, job, choice(text, &SHAPES, key)?, key, None),
        Cell::PathKey { key: name, index } => set_path_key(doc, job, name, *index, text, key),
    }
}

/// `[path] shape`: the old shape's keys replaced by values around its start.
/// Keys of `[path]` that belong to every shape (kept by a shape change).
const SHARED_PATH_KEYS: [&str; 5] = ["shape", "rpy", "rpy_start", "rpy_end", "events"];
