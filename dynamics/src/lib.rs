//! Robot dynamics, closed-loop tracking simulation and the multi-criteria analysis of van Dijk
//! (2006), Chapter 6 and Appendix G.
//!
//! The pieces, each usable alone:
//! 1. [`model`]: a [`RigidBodyModel`] from a robot description with mass data (URDF
//!    `<inertial>`, or a DH file's `[dynamics]` table); recursive Newton–Euler inverse dynamics,
//!    the composite-rigid-body mass matrix, forward dynamics and energies.
//! 2. [`sim`]: the closed loop of thesis Sec. 6.3 — independent joint PD control tuned for
//!    critical damping and a rise time, Coulomb and viscous friction, torque saturation,
//!    setpoints held at the trajectory's sample rate, fixed-step RK4 at the feedback rate, and
//!    optional inverse-dynamics feedforward (Sec. 3.3.1): [`sim::simulate`] takes the model, a
//!    sampled joint trajectory and [`sim::SimSettings`] and returns the [`sim::SimulatedRun`].
//! 3. [`criteria`]: the quantitative criteria of Table 6.1 over a simulated run (motion time,
//!    RMS and maximum tracking error, end-point settling error and time, torques, task-space
//!    deviation from the planned path, the reference's smoothness).
//! 4. [`mca`]: the multi-criteria analysis of Appendix G — standardisation (G.1)–(G.2),
//!    quantitative and qualitative dominance (G.3)–(G.7), overall dominance (G.8)–(G.11), ranks,
//!    the weight sets of Tables G.1–G.3, and the qualitative scores derived from a profile's
//!    order of continuity and the limits a planner enforces.
//!
//! The crate depends on `trajgen-kinematics` only; the planner does not depend on it.

pub mod criteria;
pub mod mca;
pub mod model;
pub mod sim;

pub use model::{DynamicsError, RigidBodyModel};
