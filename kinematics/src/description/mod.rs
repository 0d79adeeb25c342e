//! Robot descriptions: what a robot file says, before any kinematics is derived from it.
//!
//! A [`RobotDescription`] is the immutable model of a serial chain: the actuated joints with
//! their limits, and the chain of elementary steps from the base frame to the tool frame. Both
//! file formats, the DH table in TOML ([`dh`]) and URDF ([`urdf`]), are parsed into this one
//! form; the symbolic engine never sees the file format. TOML files are read with the typed
//! reader of [`toml_read`], which gives every problem its key path and line.

pub mod dh;
pub mod error;
pub mod toml_read;
pub mod urdf;

use std::path::{Path, PathBuf};

pub use error::{DescriptionError, ErrorKind};

/// Most joints a chain may have (the symbolic engine keeps joint dependencies as a 64-bit set).
pub const MAX_JOINTS: usize = 64;

/// What the task vector holds (SPEC.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TaskKind {
    /// Tool position `[x, y, z]` in the base frame.
    Position,
    /// Tool position and roll-pitch-yaw angles `[x, y, z, roll, pitch, yaw]` (thesis App. D).
    Pose,
}

impl TaskKind {
    /// Number of task coordinates: 3 for a position task, 6 for a pose task.
    pub fn dim(self) -> usize {
        match self {
            TaskKind::Position => 3,
            TaskKind::Pose => 6,
        }
    }

    /// The name used in robot files: `"position"` or `"pose"`.
    pub fn as_str(self) -> &'static str {
        match self {
            TaskKind::Position => "position",
            TaskKind::Pose => "pose",
        }
    }
}

/// The kind of motion an actuated joint makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// Rotation about the joint axis; the joint variable is an angle in radians.
    Revolute,
    /// Translation along the joint axis; the joint variable is a length in metres.
    Prismatic,
}

/// Limits of one actuated joint, in SI units (rad or m, per second, squared, cubed).
///
/// A limit that the file does not give is `None`; the planner then asks for it in the job.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointLimits {
    /// Lower and upper position limit.
    pub position: Option<[f64; 2]>,
    /// Maximum absolute velocity.
    pub velocity: Option<f64>,
    /// Maximum absolute acceleration.
    pub acceleration: Option<f64>,
    /// Maximum absolute jerk.
    pub jerk: Option<f64>,
}

/// One actuated joint of the chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Name from the file (URDF joint name, or `q1`, `q2`, ... for a DH table).
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Limits from the file.
    pub limits: JointLimits,
}

/// A rigid transform: `p_parent = rotation * p_child + translation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Rotation matrix, row-major.
    pub rotation: [[f64; 3]; 3],
    /// Translation in metres.
    pub translation: [f64; 3],
}

impl Transform {
    /// The identity transform.
    pub const IDENTITY: Transform = Transform {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        translation: [0.0, 0.0, 0.0],
    };

    /// A pure translation.
    pub fn translation(x: f64, y: f64, z: f64) -> Transform {
        Transform {
            translation: [x, y, z],
            ..Transform::IDENTITY
        }
    }

    /// A rotation about the x axis by `angle` radians.
    pub fn rot_x(angle: f64) -> Transform {
        let (s, c) = exact_sin_cos(angle);
        Transform {
            rotation: [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
            translation: [0.0; 3],
        }
    }

    /// A rotation about the y axis by `angle` radians.
    pub fn rot_y(angle: f64) -> Transform {
        let (s, c) = exact_sin_cos(angle);
        Transform {
            rotation: [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]],
            translation: [0.0; 3],
        }
    }

    /// A rotation about the z axis by `angle` radians.
    pub fn rot_z(angle: f64) -> Transform {
        let (s, c) = exact_sin_cos(angle);
        Transform {
            rotation: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
            translation: [0.0; 3],
        }
    }

    /// The rotation `Rz(yaw) * Ry(pitch) * Rx(roll)` (URDF `rpy`, thesis (D.2) transposed)
    /// followed by the translation `xyz`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Transform {
        let r = Transform::rot_z(rpy[2])
            .then(&Transform::rot_y(rpy[1]))
            .then(&Transform::rot_x(rpy[0]));
        Transform {
            translation: xyz,
            ..r
        }
    }

    /// The composition `self * other`: first `self`, then `other` in `self`'s child frame.
    pub fn then(&self, other: &Transform) -> Transform {
        let a = &self.rotation;
        let rotation = std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).map(|k| a[i][k] * other.rotation[k][j]).sum())
        });
        let translation = std::array::from_fn(|i| {
            self.translation[i] + (0..3).map(|k| a[i][k] * other.translation[k]).sum::<f64>()
        });
        Transform {
            rotation,
            translation,
        }
    }

    /// Whether this is exactly the identity transform.
    pub fn is_identity(&self) -> bool {
        *self == Transform::IDENTITY
    }
}

/// Sine and cosine of a constant angle, exact (0, ±1) at multiples of π/2.
///
/// A DH table writes α = -π/2 as a rounded decimal or as `-1.5707963267948966`; its cosine in
/// floating point is 6e-17, not 0, which would leave dead terms in every generated expression.
/// Angles within 1e-12 rad of a multiple of π/2 are taken as that multiple.
pub fn exact_sin_cos(angle: f64) -> (f64, f64) {
    let quarter = angle / std::f64::consts::FRAC_PI_2;
    let k = quarter.round();
    if (angle - k * std::f64::consts::FRAC_PI_2).abs() < 1e-12 {
        match (k as i64).rem_euclid(4) {
            0 => (0.0, 1.0),
            1 => (1.0, 0.0),
            2 => (0.0, -1.0),
            _ => (-1.0, 0.0),
        }
    } else {
        angle.sin_cos()
    }
}

/// One elementary step of the chain from the base frame to the tool frame.
#[derive(Debug, Clone, PartialEq)]
pub enum ChainStep {
    /// A constant transform.
    Fixed(Transform),
    /// The motion of actuated joint `index` (into [`RobotDescription::joints`]): a rotation about
    /// the unit vector `axis` by `q + offset` (revolute), or a translation along `axis` by
    /// `q + offset` (prismatic), both in the frame reached so far.
    Joint {
        /// Index of the joint variable.
        index: usize,
        /// Unit axis in the current frame.
        axis: [f64; 3],
        /// Constant added to the joint variable (DH θ for revolute, d for prismatic joints).
        offset: f64,
    },
}

/// Mass properties of a link (URDF `<inertial>`, or a link of a DH file's `[dynamics]` table),
/// kept for the dynamics; planning never reads them.
#[derive(Debug, Clone, PartialEq)]
pub struct Inertial {
    /// Link name.
    pub link: String,
    /// Frame of the centre of mass relative to the link frame (URDF link frame, or DH frame i).
    pub origin: Transform,
    /// Mass in kg.
    pub mass: f64,
    /// Inertia tensor entries `[ixx, ixy, ixz, iyy, iyz, izz]` in kg·m², about the centre of
    /// mass, in the axes of the `origin` frame.
    pub inertia: [f64; 6],
    /// The actuated joint whose motion carries the link (`None`: the link is fixed to the base).
    pub body: Option<usize>,
    /// The centre-of-mass frame in the body frame: the frame reached right after the motion
    /// step of joint `body` in [`RobotDescription::chain`] (the base frame for `body = None`).
    pub placement: Transform,
    /// Where the data is in the file, for error messages: `` link "forearm" <inertial> (line 43) ``
    /// or `` `dynamics.links[1]` (line 30) ``.
    pub key: String,
}

/// Drive data of one actuated joint (a DH file's `[dynamics]` link entry); torques and
/// inertias are on the joint side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// Gear ratio `G` (motor turns per joint turn), default 1.
    pub gear_ratio: f64,
    /// Rotor inertia `J_m` on the motor side, kg·m² (kg for a linear motor); the joint sees
    /// `G² J_m`. Default 0.
    pub rotor_inertia: f64,
}

impl Default for Drive {
    fn default() -> Drive {
        Drive {
            gear_ratio: 1.0,
            rotor_inertia: 0.0,
        }
    }
}

/// Default Cartesian (process) limits of a robot file, per task axis or scalar.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CartesianLimits {
    /// Velocity limit(s), m/s (and rad/s for orientation axes).
    pub velocity: Option<Vec<f64>>,
    /// Acceleration limit(s).
    pub acceleration: Option<Vec<f64>>,
    /// Jerk limit(s).
    pub jerk: Option<Vec<f64>>,
    /// `true`: limits on the magnitude; `false`: per-axis limits.
    pub norm: bool,
}

/// The immutable description of a serial robot.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotDescription {
    /// Robot name.
    pub name: String,
    /// The file it was read from.
    pub source: PathBuf,
    /// Actuated joints, in chain order; joint variable `q[i]` belongs to `joints[i]`.
    pub joints: Vec<Joint>,
    /// Steps from the base frame to the tool frame (the tool offset is the last fixed step).
    pub chain: Vec<ChainStep>,
    /// What the task vector holds.
    pub task: TaskKind,
    /// Default Cartesian limits, if the file gives them.
    pub cartesian_limits: Option<CartesianLimits>,
    /// Default job for the interactive session (a path relative to the robot file).
    pub default_job: Option<String>,
    /// Home configuration, one value per joint inside its position limits: where Cartesian
    /// jobs start inverse kinematics when they give no `start_joints`.
    pub home: Option<Vec<f64>>,
    /// Link inertials, in chain order (URDF `<inertial>`, or the DH `[dynamics]` links).
    pub inertials: Vec<Inertial>,
    /// Name of the link each actuated joint moves (URDF child link; DH: the joint's name), one
    /// per joint.
    pub links: Vec<String>,
    /// Drive data, one per joint, when the file gives it (DH `[dynamics]`); empty otherwise.
    pub drives: Vec<Drive>,
    /// Gravitational acceleration in the base frame, m/s², when the file gives it (DH
    /// `[dynamics].gravity`).
    pub gravity: Option<[f64; 3]>,
}

/// Options when loading a robot file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoadOptions {
    /// URDF: the tool link; default the single leaf link.
    pub tip: Option<String>,
    /// Override the task kind (URDF files carry none: default pose for six or more joints,
    /// position otherwise).
    pub task: Option<TaskKind>,
}

impl RobotDescription {
    /// Read a robot file, choosing the format by extension (`.toml` or `.urdf`/`.xml`).
    pub fn from_file(
        path: &Path,
        options: &LoadOptions,
    ) -> Result<RobotDescription, DescriptionError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            DescriptionError::new(
                path,
                None,
                ErrorKind::Io,
                format!("cannot read the robot file: {e}"),
            )
        })?;
        Self::from_str_with_format(&text, path, options)
    }

    /// Parse robot file text; `path` names the file in errors and chooses the format.
    pub fn from_str_with_format(
        text: &str,
        path: &Path,
        options: &LoadOptions,
    ) -> Result<RobotDescription, DescriptionError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        let desc = match ext.as_str() {
            "toml" => dh::parse(text, path, options),
            "urdf" | "xml" => urdf::parse(text, path, options),
            _ => Err(DescriptionError::new(
                path,
                None,
                ErrorKind::Format,
                "unknown robot file type: expected a .toml DH table or a .urdf file".to_string(),
            )),
        }?;
        if desc.dof() > MAX_JOINTS {
            return Err(DescriptionError::new(
                path,
                None,
                ErrorKind::Structure,
                format!(
                    "the chain has {} movable joints; at most {MAX_JOINTS} are supported",
                    desc.dof()
                ),
            ));
        }
        Ok(desc)
    }

    /// Number of actuated joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// README: angles within 1e-12 rad of a multiple of π/2 are taken as exact; 2e-12 away
    /// they are not.
    #[test]
    fn angles_within_1e_12_of_a_quarter_turn_are_exact() {
        let quarter = std::f64::consts::FRAC_PI_2;
        let exact = [(0.0, 1.0), (1.0, 0.0), (0.0, -1.0), (-1.0, 0.0)];
        for k in -4i32..=4 {
            let want = exact[k.rem_euclid(4) as usize];
            let at = f64::from(k) * quarter;
            for off in [0.0, 9e-13, -9e-13] {
                assert_eq!(exact_sin_cos(at + off), want, "{k}·π/2 {off:+e}");
            }
            for off in [2e-12, -2e-12] {
                let (s, c) = exact_sin_cos(at + off);
                assert_eq!((s, c), (at + off).sin_cos(), "{k}·π/2 {off:+e}");
                assert!(s.abs().min(c.abs()) > 1e-12, "{k}·π/2 {off:+e}: ({s}, {c})");
            }
        }
    }

    #[test]
    fn too_many_joints_is_an_error_not_a_panic() {
        let joint = "[[joints]]\ntype = \"revolute\"\na = 0.1\n";
        let text = format!("name = \"snake\"\n{}", joint.repeat(MAX_JOINTS + 1));
        let err = RobotDescription::from_str_with_format(
            &text,
            Path::new("snake.toml"),
            &LoadOptions::default(),
        )
        .err()
        .map(|e| (e.kind, e.to_string()));
        assert_eq!(
            err,
            Some((
                ErrorKind::Structure,
                "snake.toml: the chain has 65 movable joints; at most 64 are supported".into()
            ))
        );
        let text = format!("name = \"snake\"\n{}", joint.repeat(MAX_JOINTS));
        assert!(
            RobotDescription::from_str_with_format(
                &text,
                Path::new("snake.toml"),
                &LoadOptions::default()
            )
            .is_ok()
        );
    }

    #[test]
    fn unknown_extension_is_named() {
        let err = RobotDescription::from_str_with_format(
            "",
            Path::new("robot.yaml"),
            &LoadOptions::default(),
        )
        .err();
        assert_eq!(err.map(|e| e.kind), Some(ErrorKind::Format));
    }
}
