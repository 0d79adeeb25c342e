//! `trajtui`: the terminal UI and headless command line of trajgen.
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

use std::process::ExitCode;

use clap::Parser;

use trajtui::cli::{Cli, Command};
use trajtui::error::Failure;
use trajtui::{app, check, kin, plan, ptp};
fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match (&cli.command, &cli.target) {
        (Some(Command::Kin(args)), _) => kin::run(args, &mut std::io::stdout().lock()),
        (Some(Command::Plan(args)), _) => plan::run(args, &mut std::io::stdout().lock()),
        (Some(Command::Ptp(args)), _) => ptp::run(args, &mut std::io::stdout().lock()),
        (Some(Command::Check(args)), _) => check::run(args, &mut std::io::stdout().lock()),
        (None, Some(target)) => app::run(target, &cli.robot),
        (None, None) => Err(Failure::Usage(
            "give a robot or job file (see --help)".to_string(),
        )),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("error: {failure}");
            failure.exit_code()
        }
    }
}
