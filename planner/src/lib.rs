//! trajgen: time-optimal, jerk-limited trajectory generation for industrial manipulators.
//!
//! Describe a robot once — at compile time with [`robot!`], or at run time with
//! [`RuntimeRobot`] — and plan through the [`Kinematics`] trait both implement.
//!
//! The modules follow the pipeline, in the order data flows through it:
//!
//! 1. [`io`]: job files and CSV, the formats that feed the algorithms, and [`limits`]: what a
//!    motion is planned with and checked against;
//! 2. [`ik`]: inverse kinematics and joint-space path derivatives;
//! 3. [`path`]: Cartesian paths `P(s)` with exact derivatives;
//! 4. the planners: [`ptp`] (time-optimal point-to-point, joint and Cartesian), [`lswb`]
//!    (linear segments with blends);
//! 5. [`trajectory`]: the joint-space [`Trajectory`](trajectory::Trajectory) every planner
//!    returns, task motions mapped through inverse kinematics, time laws and sampling;
//! 6. [`check`]: the independent check of sampled trajectories against their limits;
//! 7. [`plan`](mod@plan): a job end to end — planner, samples, check, events.
//!
//! ```
//! trajgen::robot!(pub struct Planar2R from "../robots/planar2r.toml");
//!
//! let p = Planar2R::task_value(&[0.0, std::f64::consts::FRAC_PI_2]);
//! assert!((p[0] - 1.0).abs() < 1e-12 && (p[1] - 1.0).abs() < 1e-12);
//! ```

pub mod check;
pub mod ik;
pub mod io;
pub mod limits;
pub mod lswb;
pub mod path;
pub mod pcm;
pub mod plan;
pub mod ptp;
pub mod trajectory;

mod numeric;

pub use plan::plan;
pub use trajgen_kinematics as kinematics;
pub use trajgen_kinematics::description::{JointLimits, LoadOptions, RobotDescription, TaskKind};
pub use trajgen_kinematics::{Kinematics, PoseData, RuntimeRobot, TaskDerivatives, TaskRates};
pub use trajgen_macros::robot;
