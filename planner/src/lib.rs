//! trajgen: time-optimal, jerk-limited trajectory generation for industrial manipulators.
//!
//! Describe a robot once — at compile time with [`robot!`], or at run time with
//! [`RuntimeRobot`] — and plan through the [`Kinematics`] trait both implement.
//!
//! ```
//! trajgen::robot!(pub struct Planar2R from "../robots/planar2r.toml");
//!
//! let p = Planar2R::task_value(&[0.0, std::f64::consts::FRAC_PI_2]);
//! assert!((p[0] - 1.0).abs() < 1e-12 && (p[1] - 1.0).abs() < 1e-12);
//! ```

pub mod cartesian_ptp;
pub mod check;
pub mod export;
pub mod ik;
pub mod job;
pub mod lswb;
pub mod motion;
pub mod path;
pub mod path_ik;
pub mod plan;
pub mod sampling;
pub mod timing;
pub mod trajectory;

mod tensor;

pub mod ptp;
pub use trajgen_kinematics as kinematics;
pub use trajgen_kinematics::description::{JointLimits, LoadOptions, RobotDescription, TaskKind};
pub use trajgen_kinematics::{Kinematics, PoseData, RuntimeRobot, TaskDerivatives};
pub use trajgen_macros::robot;
