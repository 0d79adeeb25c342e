//! `trajtui check`: the independent check of a sampled trajectory.

use std::io::Write;

use trajgen::check::{CheckOptions, check};
use trajgen::io::csv::read_csv;
use trajgen::io::job::Job;
use trajgen::limits::Limits;

use crate::cli::CheckArgs;
use crate::error::{Failure, written};
use crate::robot;

/// Run `trajtui check`: exit code 1 (a `Failure::File`) when the trajectory violates a limit.
pub fn run(args: &CheckArgs, out: &mut impl Write) -> Result<(), Failure> {
    let robot = robot::load(&args.robot_file, &args.robot)?;
    let limits = match &args.job {
        Some(path) => {
            let job = Job::from_file(path).map_err(|e| Failure::File(e.to_string()))?;
            job.validate(&robot)
                .map_err(|e| Failure::File(e.to_string()))?;
            trajgen::plan::check_limits(&job, &robot)
        }
        None => Limits::from_robot(&robot),
    };
    let table = read_csv(&args.csv).map_err(|e| Failure::File(e.to_string()))?;
    let report = check(&table, &limits, &CheckOptions::default());
    let text = if args.json {
        serde_json::to_string(&report).map_err(|e| Failure::File(e.to_string()))?
    } else {
        report.to_string()
    };
    written(writeln!(out, "{text}"))?;
    if report.feasible {
        Ok(())
    } else {
        Err(Failure::File(format!(
            "{}: infeasible: {report}",
            args.csv.display()
        )))
    }
}
