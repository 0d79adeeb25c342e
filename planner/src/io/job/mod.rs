//! Job files: which robot, which planner, which limits and which task.
//!
//! A job is a TOML file. [`Job::from_file`] reads it and checks everything that needs no robot;
//! [`Job::load`] also opens the robot it names and checks the job against it (number of joints,
//! task dimension, limits). Every problem is a [`JobError`] naming the file, the 1-based line,
//! the dotted key (`waypoints[2].joints`, `limits.joint.velocity[1]`; array indices are 0-based)
//! and what is wrong. No input makes these functions panic.
//!
//! The file is read from toml's spanned parse tree by a typed reader
//! ([`trajgen_kinematics::description::toml_read`]) that knows every table's keys and types: the
//! kind of each error (unknown key, missing key, wrong type, ...) and its key path come from
//! the tree, never from an error message. The checks of the values are shared with jobs built
//! in code.
//!
//! # Jobs built in code
//!
//! [`Job::builder`] builds the same [`Job`] without a file: a built job has no
//! [`file`](Job::file), no line numbers ([`Job::line`] is `None`, `line` fields are 0) and
//! usually no [`robot`](Job::robot) path — its robot is passed to [`Job::validate`] and the
//! planner directly. [`JobBuilder::build`] runs the same checks with the same errors as a file
//! (everything that needs no robot); its errors name the key without a file or line.
//!
//! ```
//! use trajgen::io::job::{
//!     CartesianLimits, Event, Job, JobErrorKind, PlannerKind, Transition, Waypoint,
//! };
//! use trajgen::{LoadOptions, RuntimeRobot};
//!
//! let job = Job::builder(PlannerKind::Lswb)
//!     .sample_rate(1000.0)
//!     .cartesian_limits(CartesianLimits {
//!         velocity: Some(vec![0.3]),
//!         acceleration: Some(vec![1.0]),
//!         jerk: Some(vec![5.0]),
//!         norm: false,
//!     })
//!     .waypoint(Waypoint::position([0.4, -0.1, 0.3]).event(Event::arrival("laser_on")))
//!     .waypoint(Waypoint::position([0.4, 0.1, 0.3]).blend(0.02).transition(Transition::Special))
//!     .waypoint(Waypoint::cylindrical(0.45, 0.5, 0.2))
//!     .build()?;
//! assert_eq!(job.waypoints[1].blend, 0.02);
//! assert_eq!((job.file.as_deref(), job.line("waypoints[1].blend")), (None, None));
//!
//! // The robot is given directly; the job is checked against it as a file's would be.
//! let robot = RuntimeRobot::from_file("../robots/scorbot.toml".as_ref(), &LoadOptions::default())?;
//! job.validate(&robot)?;
//!
//! // The same checks and errors as a file, without file and line.
//! let err = Job::builder(PlannerKind::Lswb)
//!     .waypoint(Waypoint::position([0.4, -0.1, 0.3]))
//!     .waypoint(Waypoint::position([0.4, 0.1, 0.3]).blend(-0.1))
//!     .build()
//!     .err()
//!     .ok_or("expected an error")?;
//! assert_eq!((err.kind, err.key.as_str(), err.line), (JobErrorKind::Value, "waypoints[1].blend", None));
//! assert_eq!(
//!     err.to_string(),
//!     "waypoints[1].blend: the blend radius must be a finite number >= 0 (m), got -0.1"
//! );
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Keys
//!
//! ```toml
//! robot = "../scorbot.toml"   # required: the robot file (DH .toml or .urdf), relative to the job
//! tip = "tool0"               # optional, URDF robots only: the tool link (default: the single leaf)
//! planner = "ptp"             # required: "ptp" | "lswb" | "pcm"
//! space = "joint"             # "cartesian" | "joint" (default "cartesian"; pcm is always cartesian)
//! sample_rate = 2000.0        # Hz, > 0 (default 2000, the thesis's setpoint rate)
//! seed = 1                    # integer >= 0 for planners with randomness (default 0)
//! start_joints = [0.0, 0.5, -1.0]  # Cartesian jobs: the joint configuration inverse kinematics
//!                             # starts from, which picks the arm's branch (elbow up or down);
//!                             # one value per joint inside the position limits (default: the
//!                             # robot file's `home`, else the first non-singular configuration
//!                             # of a fixed list: every joint at 0 moved into its limits, then
//!                             # that with joints turned by ±0.5 rad; see `plan::start`)
//! hold_joints = ["a3"]        # Cartesian jobs on redundant arms (more joints than task axes):
//!                             # the n − m joints held at their start value, by name: exactly
//!                             # n − m (fewer, as [], leave the joints undetermined by the tool's
//!                             # path; none on an arm without redundancy) (default: chosen where
//!                             # the arm is best conditioned at the start, noted)
//!
//! [limits.cartesian]          # optional process limits (5.4): a scalar (every task axis) or one
//! velocity = 0.37             # positive value per task axis (3 for position robots, 6 for pose)
//! acceleration = 0.89
//! jerk = 4.45
//! norm = false                # false: per-axis |component| limits; true: the first value on
//!                             # the magnitude of the position (x, y, z then take one value: a
//!                             # vector with different x, y, z is refused; a pose task's roll,
//!                             # pitch, yaw stay per axis)
//!
//! [limits.joint]              # optional actuator limits (5.3), override the robot file's:
//! velocity = [1.0, 1.0, 1.0]  # a scalar (every joint) or one positive value per joint
//! acceleration = [2.0, 2.0, 2.0]
//! jerk = [10.0, 10.0, 10.0]
//!
//! [[waypoints]]               # ptp / lswb: at least 2; pcm: optional (checked, not followed:
//!                             # pcm follows [path]; a note says so)
//! position = [-0.20, -0.40, 0.15]   # space = "cartesian": x, y, z (m, at most 1e150 each); or
//! # cylindrical = [0.45, -2.03, 0.15] # r (m), phi (rad), z (m); or, with space = "joint",
//! # joints = [0.0, -0.5, 1.0]        # one value per joint (rad or m), inside the position limits
//! rpy = [3.14159, 0.0, 0.0]   # pose robots (required there, refused otherwise): roll, pitch, yaw
//!                             # (R = Rz(yaw)·Ry(pitch)·Rx(roll)); the orientation turns the short
//!                             # way between waypoints, and the limits are on these angles' rates;
//!                             # pitch = ±π/2 (gimbal lock) is refused
//! blend = 0.0                 # blend sphere radius (m), >= 0 (default 0 = stop here)
//! transition = "normal"       # "normal" | "special" (Sec. 4.3; default "normal")
//! events = [{ name = "laser_on" }, { name = "valve", fraction = 0.5 }]
//!                             # I/O events (Sec. 3.2.5): without fraction on arrival at this
//!                             # waypoint; with fraction in [0, 1] at that fraction of the segment
//!                             # leaving it (not on the last waypoint). Names must be non-empty.
//!
//! [path]                      # pcm only, and required there: the path P(s), s in [0, 1],
//!                             # travelled rest to rest from its start (s = 0) to its end (s = 1)
//! shape = "helix"             # required: "line" | "circle" | "helix" | "spiral" | "waypoints"
//! # shape = "line":
//! #   start = [0.4, -0.1, 0.3]  # required: P(0), x, y, z (m)
//! #   end = [0.4, 0.2, 0.5]     # required: P(1) (m), distinct from start
//! # shape = "circle" (and "helix"):
//! centre = [0.0, 0.0, 0.15]   # required: the centre (of the base circle for a helix) (m)
//! radius = 0.25               # required: > 0 (m)
//! normal = [0.0, 0.0, 1.0]    # the plane's normal, the helix's axis; any length from 1e-12 to
//!                             # the largest f64 (normalised without overflow; default +z)
//! start_angle = 0.0           # rad from the plane's u axis towards v (default 0); u is the
//!                             # world axis most nearly perpendicular to the normal, projected
//!                             # into the plane (+x for a normal along +z), v = normal x u
//! turns = 1.0                 # signed, non-zero, may be fractional, |turns| <= 1e6 (default
//!                             # 1); positive turns wind counter-clockwise about the normal
//! # shape = "helix" only:
//! rise = 0.2085               # required: along the unit normal over the whole path (m)
//! # shape = "spiral" (Archimedean, in a plane): centre, normal, start_angle, turns as above, and
//! #   start_radius = 0.0        # required: radius at s = 0 (m), >= 0
//! #   end_radius = 0.05         # required: radius at s = 1 (m), >= 0, not both zero
//! # shape = "waypoints": the C2 cubic spline (natural ends, chord-length parameter) through
//! #   points = [[0.4, -0.1, 0.3], [0.45, 0.0, 0.35], [0.4, 0.1, 0.3]]
//! #                           # required: at least 2 points, consecutive points distinct and
//! #                           # at least 1e-9 of the chord polygon's length apart (m)
//! # Pose robots (required there, refused for position robots), one of:
//! # rpy = [3.14159, 0.0, 0.0]       # a constant orientation: roll, pitch, yaw (rad), or
//! # rpy_start = [3.14159, 0.0, 0.0] # the orientation at the start and
//! # rpy_end = [3.14159, 0.0, 0.5]   # at the end, turned the short way at a constant rate in s
//! #                                 # (pitch = ±π/2, gimbal lock, refused in each)
//! # Every shape: at least 1 µm long (MIN_PATH_LENGTH); its coordinates and their s-derivatives
//! # at most 1e150 in magnitude (MAX_COORDINATE), refused at the key that makes them larger.
//! events = [{ name = "laser_on", at = 0.0 }, { name = "laser_off", at = 1.0 }]
//!                             # I/O events: name (non-empty) and at, required, in [0, 1]: the
//!                             # fraction of the path's length where the event fires (at = 1:
//!                             # at the end of the motion exactly)
//!                             # A key of another shape (rise on a circle) is refused, naming it.
//!
//! [pcm]                       # pcm only: options of the path-constrained planner
//! knots = 200                 # knot intervals N along the path, 4..=100000 (default 200,
//!                             # crate::pcm::DEFAULT_KNOTS); the grid is solved on 2N intervals
//! ```
//!
//! When `space = "joint"`, every joint needs a positive velocity, acceleration and jerk limit,
//! from `[limits.joint]` or else from the robot file.

mod builder;
mod check;
mod error;
mod path;
mod read;
mod validate;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

pub use builder::JobBuilder;
pub use check::{MAX_COORDINATE, MIN_CHORD_FRACTION, MIN_PATH_LENGTH};
pub use error::{JobError, JobErrorKind};
pub use path::{PathEvent, PathSpec};

use trajgen_kinematics::description::{JointLimits, LoadOptions};

pub use crate::limits::CartesianLimits;
pub use crate::lswb::Transition;
pub use crate::path::{PathGeometry, PathOrientation, PathShape};

/// Which planner a job asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlannerKind {
    /// Time-optimal point-to-point through the waypoints, stopping at each.
    Ptp,
    /// Linear segments with blends (Sec. 4.3).
    Lswb,
    /// Path-constrained motion along `[path]` (Chapter 5).
    Pcm,
}

impl PlannerKind {
    /// Every planner, with its name in job files.
    pub const ALL: [(&'static str, PlannerKind); 3] = [
        ("ptp", PlannerKind::Ptp),
        ("lswb", PlannerKind::Lswb),
        ("pcm", PlannerKind::Pcm),
    ];

    /// The name in job files.
    pub fn as_str(self) -> &'static str {
        match self {
            PlannerKind::Ptp => "ptp",
            PlannerKind::Lswb => "lswb",
            PlannerKind::Pcm => "pcm",
        }
    }
}

/// Where the waypoints (and the interpolation) live.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Space {
    /// Task space: waypoints are `position` or `cylindrical` (plus `rpy` for pose robots).
    Cartesian,
    /// Joint space: waypoints are `joints`.
    Joint,
}

impl Space {
    /// Every space, with its name in job files.
    pub const ALL: [(&'static str, Space); 2] =
        [("cartesian", Space::Cartesian), ("joint", Space::Joint)];
}

/// Every blend transition, with its name in job files.
pub const TRANSITIONS: [(&str, Transition); 2] = [
    ("normal", Transition::Normal),
    ("special", Transition::Special),
];

/// `[limits.joint]`: actuator limits overriding the robot file's. Each is one value for every
/// joint (a one-element list) or one value per joint.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointLimitOverrides {
    /// Velocity limit (rad/s or m/s).
    pub velocity: Option<Vec<f64>>,
    /// Acceleration limit.
    pub acceleration: Option<Vec<f64>>,
    /// Jerk limit.
    pub jerk: Option<Vec<f64>>,
}

/// What a waypoint asks the robot to reach.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// `position = [x, y, z]` (m).
    Position([f64; 3]),
    /// `cylindrical = [r, phi, z]` (m, rad, m).
    Cylindrical {
        /// Distance from the z axis.
        r: f64,
        /// Angle about the z axis from the x axis.
        phi: f64,
        /// Height.
        z: f64,
    },
    /// `joints = [...]`: one value per joint.
    Joints(Vec<f64>),
}

impl Target {
    /// The Cartesian position `[x, y, z]` of a position or cylindrical target; `None` for joints.
    pub fn cartesian(&self) -> Option<[f64; 3]> {
        match self {
            Target::Position(p) => Some(*p),
            Target::Cylindrical { r, phi, z } => {
                let (s, c) = phi.sin_cos();
                Some([r * c, r * s, *z])
            }
            Target::Joints(_) => None,
        }
    }
}

/// When an I/O event fires.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EventAt {
    /// On arrival at its waypoint.
    Arrival,
    /// At this fraction (in [0, 1]) of the segment leaving its waypoint.
    Fraction(f64),
}

/// A named I/O event (Sec. 3.2.5).
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// The event's name (non-empty).
    pub name: String,
    /// When it fires.
    pub at: EventAt,
    /// 1-based line in the job file (0 for a job built in code).
    pub line: usize,
}

impl Event {
    /// An event fired on arrival at its waypoint (`{ name = "..." }`).
    pub fn arrival(name: impl Into<String>) -> Event {
        Event {
            name: name.into(),
            at: EventAt::Arrival,
            line: 0,
        }
    }

    /// An event fired at `fraction` (in [0, 1]) of the segment leaving its waypoint
    /// (`{ name = "...", fraction = f }`).
    pub fn at_fraction(name: impl Into<String>, fraction: f64) -> Event {
        Event {
            name: name.into(),
            at: EventAt::Fraction(fraction),
            line: 0,
        }
    }
}

/// One `[[waypoints]]` entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoint {
    /// Where to go.
    pub target: Target,
    /// Roll, pitch, yaw (pose robots).
    pub rpy: Option<[f64; 3]>,
    /// Blend radius (m), >= 0.
    pub blend: f64,
    /// How the waypoint is passed.
    pub transition: Transition,
    /// Events attached to this waypoint.
    pub events: Vec<Event>,
    /// 1-based line of the waypoint in the job file (0 for a job built in code).
    pub line: usize,
}

impl Waypoint {
    /// A waypoint reaching `target`: no orientation, no blend (it stops there), a normal
    /// transition and no events.
    pub fn new(target: Target) -> Waypoint {
        Waypoint {
            target,
            rpy: None,
            blend: 0.0,
            transition: Transition::Normal,
            events: Vec::new(),
            line: 0,
        }
    }

    /// `position = [x, y, z]` (m).
    pub fn position(p: [f64; 3]) -> Waypoint {
        Waypoint::new(Target::Position(p))
    }

    /// `cylindrical = [r, phi, z]` (m, rad, m).
    pub fn cylindrical(r: f64, phi: f64, z: f64) -> Waypoint {
        Waypoint::new(Target::Cylindrical { r, phi, z })
    }

    /// `joints = [...]`: one value per joint (joint-space jobs).
    pub fn joints(q: impl Into<Vec<f64>>) -> Waypoint {
        Waypoint::new(Target::Joints(q.into()))
    }

    /// The same waypoint with `rpy = [roll, pitch, yaw]` (pose robots).
    pub fn rpy(mut self, rpy: [f64; 3]) -> Waypoint {
        self.rpy = Some(rpy);
        self
    }

    /// The same waypoint with blend radius `radius` (m in Cartesian space, rad or m per joint
    /// in joint space).
    pub fn blend(mut self, radius: f64) -> Waypoint {
        self.blend = radius;
        self
    }

    /// The same waypoint passed with `transition`.
    pub fn transition(mut self, transition: Transition) -> Waypoint {
        self.transition = transition;
        self
    }

    /// The same waypoint with one more event.
    pub fn event(mut self, event: Event) -> Waypoint {
        self.events.push(event);
        self
    }
}

/// `[pcm] method`: how the jerk-limited motion along the path is found.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum PcmMethod {
    /// `"optimal"` (the default): the time-optimal motion under every limit by sequential
    /// convex programming over the whole grid ([`crate::pcm::optimal`](mod@crate::pcm::optimal)).
    #[default]
    Optimal,
    /// `"constant-bounds"`: the 1-D time-optimal profile of `s` under bounds on `ṡ`, `s̈`,
    /// `s⃛` that hold at every knot ([`crate::pcm::constant_bounds`](mod@crate::pcm::constant_bounds)):
    /// optimal on a line, slower on curves.
    ConstantBounds,
    /// `"thesis"`: the thesis's method (Sec. 5.4), a cubic spline of `ṡ(s)` through the
    /// switching points found by a genetic algorithm and the Nelder–Mead method
    /// ([`crate::pcm::thesis`](mod@crate::pcm::thesis)); its settings are [`ThesisOptions`].
    Thesis,
}

impl PcmMethod {
    /// Every method with its name in a job file.
    pub const ALL: [(&'static str, PcmMethod); 3] = [
        ("optimal", PcmMethod::Optimal),
        ("constant-bounds", PcmMethod::ConstantBounds),
        ("thesis", PcmMethod::Thesis),
    ];

    /// The name in a job file.
    pub fn as_str(self) -> &'static str {
        match self {
            PcmMethod::Optimal => "optimal",
            PcmMethod::ConstantBounds => "constant-bounds",
            PcmMethod::Thesis => "thesis",
        }
    }
}

/// The `[pcm]` keys of method `"thesis"`: its genetic algorithm (thesis Sec. 5.4; the
/// defaults are the thesis's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThesisOptions {
    /// `population`: candidates per generation, at least 4 (default 100).
    pub population: usize,
    /// `crossover`: the share of children made by crossover, in `[0, 1]` (default 0.2).
    pub crossover: f64,
    /// `mutation`: the probability that a mutated child's gene changes, in `[0, 1]`
    /// (default 0.25).
    pub mutation: f64,
    /// `generations`: most generations, at least 1 (default 40).
    pub generations: usize,
    /// `stall`: stop after this many generations without improvement, at least 1 (default 10).
    pub stall: usize,
}

impl Default for ThesisOptions {
    fn default() -> ThesisOptions {
        ThesisOptions {
            population: 100,
            crossover: 0.2,
            mutation: 0.25,
            generations: 40,
            stall: 10,
        }
    }
}

impl ThesisOptions {
    /// The keys, in `[pcm]`.
    pub const KEYS: [&'static str; 5] = [
        "population",
        "crossover",
        "mutation",
        "generations",
        "stall",
    ];

    /// Most `population` and `generations` accepted.
    pub const MOST: usize = 100_000;
}

/// `[pcm]`: options of the path-constrained planner (`planner = "pcm"` only).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PcmOptions {
    /// `knots`: the number of knot intervals along the path, at least
    /// [`MIN_PCM_KNOTS`] and at most [`MAX_PCM_KNOTS`] (default
    /// [`crate::pcm::DEFAULT_KNOTS`]).
    pub knots: Option<usize>,
    /// `method` (default [`PcmMethod::Optimal`]).
    pub method: PcmMethod,
    /// The keys of method `"thesis"` (refused with another method).
    pub thesis: ThesisOptions,
}

/// Fewest knot intervals `[pcm] knots` accepts.
pub const MIN_PCM_KNOTS: usize = 4;

/// Most knot intervals `[pcm] knots` accepts.
pub const MAX_PCM_KNOTS: usize = 100_000;

/// A parsed and checked job.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    /// The job file; `None` for a job built in code.
    pub file: Option<PathBuf>,
    /// The robot file, resolved against the job file's folder (always given in a file); a job
    /// built in code may name one, or leave it `None` and be planned with its robot directly.
    pub robot: Option<PathBuf>,
    /// URDF tool link.
    pub tip: Option<String>,
    /// The planner.
    pub planner: PlannerKind,
    /// Joint or Cartesian space.
    pub space: Space,
    /// Sample rate in Hz.
    pub sample_rate: f64,
    /// Seed for planners with randomness.
    pub seed: u64,
    /// `start_joints`: where inverse kinematics starts in a Cartesian job.
    pub start_joints: Option<Vec<f64>>,
    /// `hold_joints`: the joints (by name) a redundant arm holds at their start value in a
    /// Cartesian job (default: chosen by the planner, see [`crate::plan`](mod@crate::plan)).
    pub hold_joints: Option<Vec<String>>,
    /// Process limits, if the job gives them (a one-element list applies to every task axis);
    /// without them the robot file's apply.
    pub cartesian: Option<CartesianLimits>,
    /// Actuator limit overrides.
    pub joint: JointLimitOverrides,
    /// The waypoints, in order.
    pub waypoints: Vec<Waypoint>,
    /// The PCM path.
    pub path: Option<PathSpec>,
    /// `[pcm]`: options of the path-constrained planner.
    pub pcm: PcmOptions,
    /// 1-based line of every key and array element read, by dotted key (empty for a job built
    /// in code).
    lines: BTreeMap<String, usize>,
}

impl Job {
    /// The configuration inverse kinematics starts from: `start_joints`, or every joint at 0
    /// moved into its position limits.
    pub fn start_configuration(&self, limits: &[JointLimits]) -> Vec<f64> {
        match &self.start_joints {
            Some(q) => q.clone(),
            None => limits
                .iter()
                .map(|l| match l.position {
                    Some([lo, hi]) => 0.0f64.clamp(lo, hi),
                    None => 0.0,
                })
                .collect(),
        }
    }

    /// A job built in code for `planner` (see the module documentation): Cartesian space,
    /// 2000 Hz, seed 0, no limits, no waypoints until they are added.
    pub fn builder(planner: PlannerKind) -> JobBuilder {
        JobBuilder::new(planner)
    }

    /// Read and check a job file (everything that needs no robot).
    pub fn from_file(path: &Path) -> Result<Job, JobError> {
        let bytes = std::fs::read(path).map_err(|e| {
            JobError::new(
                Some(path),
                None,
                "",
                JobErrorKind::Io,
                format!("cannot read the job file: {e}"),
            )
        })?;
        match String::from_utf8(bytes) {
            Ok(text) => Job::parse_str(&text, path),
            Err(e) => {
                let valid = e.utf8_error().valid_up_to();
                let text = String::from_utf8_lossy(e.as_bytes());
                let line = error::line_of(&text, valid);
                Err(JobError::new(
                    Some(path),
                    Some(line),
                    "",
                    JobErrorKind::Syntax,
                    "the job file is not UTF-8 text",
                ))
            }
        }
    }

    /// Parse and check job text; `path` names the file in errors and anchors the robot path.
    pub fn parse_str(text: &str, path: &Path) -> Result<Job, JobError> {
        read::parse(text, path)
    }

    /// Read a job file, open its robot and check the job against the robot.
    pub fn load(path: &Path) -> Result<(Job, trajgen_kinematics::RuntimeRobot), JobError> {
        let job = Job::from_file(path)?;
        let robot = job.open_robot()?;
        job.validate(&robot)?;
        Ok((job, robot))
    }

    /// The options to load this job's robot with.
    pub fn load_options(&self) -> LoadOptions {
        LoadOptions {
            tip: self.tip.clone(),
            task: None,
        }
    }

    /// The 1-based line of a dotted key (as in [`JobError::key`]; array elements too, as in
    /// `waypoints[1].joints[2]`), if the job file gives that key; `None` for a job built in code.
    pub fn line(&self, key: &str) -> Option<usize> {
        self.lines.get(key).copied()
    }

    /// The line of `key`, or of the array holding it (`limits.joint.velocity[1]` falls back to
    /// `limits.joint.velocity`); never the line of an enclosing table.
    fn line_near(&self, key: &str) -> Option<usize> {
        let mut key = key;
        loop {
            if let Some(line) = self.line(key) {
                return Some(line);
            }
            key = key.strip_suffix(']')?.rsplit_once('[')?.0;
        }
    }

    /// An error at `key` of this job (with its file and, where it has one, the line).
    fn error(&self, key: &str, kind: JobErrorKind, message: impl Into<String>) -> JobError {
        JobError::new(
            self.file.as_deref(),
            self.line_near(key),
            key,
            kind,
            message,
        )
    }

    /// Every event with the index of its waypoint, in waypoint order.
    pub fn events(&self) -> impl Iterator<Item = (usize, &Event)> {
        self.waypoints
            .iter()
            .enumerate()
            .flat_map(|(i, w)| w.events.iter().map(move |e| (i, e)))
    }
}
