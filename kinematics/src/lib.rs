//! Symbolic kinematics for serial manipulators.
//!
//! The data path: a robot file ([`description`]) → a symbolic model ([`model`]) built on a
//! hash-consed expression graph ([`expr`]) with exact derivatives → a straight-line program
//! after common-subexpression elimination ([`schedule`]) → either Rust source for the `robot!`
//! macro ([`codegen`]) or an evaluation tape for files opened at run time ([`tape`],
//! [`RuntimeRobot`]). Both back ends implement [`Kinematics`].

pub mod codegen;
pub mod description;
pub mod expr;
pub mod jet;
pub mod kinematics;
pub mod model;
pub mod runtime;
pub mod schedule;
pub mod tape;

pub use description::{RobotDescription, TaskKind};
pub use jet::Jet;
pub use kinematics::{
    Kinematics, PoseData, TaskDerivatives, TaskRates, derivatives_len, pose_len, sym2_index,
    sym2_len, sym3_index, sym3_len,
};
pub use runtime::RuntimeRobot;
pub use tape::Tape;
