//! `trajtui`: the terminal UI and headless command line of trajgen, as a library (the binary
//! `src/main.rs` parses the command line and runs one of these; tests and benchmarks drive the
//! session's state, update and view directly).
//!
//! * `trajtui ROBOT_OR_JOB` — the interactive session (text once when stdout is not a terminal);
//! * `trajtui kin ROBOT --q q1,q2,... [--tip LINK] [--order 0..3] [--task position|pose] [--json]`
//!   — the kinematics at one joint vector;
//! * `trajtui plan JOB [-o traj.csv] [--json]` — plan, sample, check and export a job;
//! * `trajtui ptp DISTANCE --vmax V --amax A --jmax J [--v0 V0] [--ve VE] [--json]` — one 1-D
//!   time-optimal profile;
//! * `trajtui check ROBOT traj.csv [--job JOB] [--json]` — the independent check (exit 1 on a
//!   violation).
//!
//! Errors go to stderr as `error: MESSAGE`; the exit code is 2 only for a wrong command line
//! (including a refused `-o` target) and 1 for everything else: unreadable or malformed files,
//! jobs whose content cannot be planned, infeasible trajectories, failed writes.

pub mod app;
pub mod check;
pub mod cli;
pub mod error;
pub mod eval;
pub mod kin;
pub mod plan;
pub mod ptp;
pub mod robot;
pub mod text;
