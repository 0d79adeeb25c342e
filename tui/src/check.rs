//! `trajtui check`: the independent check of a sampled trajectory.

use std::io::Write;

use trajgen::check::{CheckOptions, Checker};
use trajgen::io::csv::CsvReader;
use trajgen::io::job::Job;
use trajgen::limits::Limits;

use crate::cli::CheckArgs;
use crate::error::{Failure, written};
use crate::robot;

/// Rows read and checked together.
const ROWS_PER_BLOCK: usize = 1 << 14;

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
    // Block by block: a CSV of any length is checked in constant memory, the task quantities
    // of each block on every core.
    let failed = |e: trajgen::io::csv::CsvError| Failure::File(e.to_string());
    let mut reader = CsvReader::open(&args.csv).map_err(failed)?;
    let dof = reader.dof();
    let names: Vec<String> = reader.header()[1 + 4 * dof..].to_vec();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut checker = Checker::new(&robot, &names, &limits, &CheckOptions::default());
    let mut row = Vec::with_capacity(reader.width());
    let mut block = Vec::with_capacity(ROWS_PER_BLOCK * reader.width());
    loop {
        let more = reader.read_row(&mut row).map_err(failed)?.is_some();
        if more {
            block.extend_from_slice(&row);
        }
        if block.len() >= ROWS_PER_BLOCK * reader.width() || (!more && !block.is_empty()) {
            checker.push_rows(&block);
            block.clear();
        }
        if !more {
            break;
        }
    }
    let report = checker.finish();
    let text = if args.json {
        serde_json::to_string(&report).map_err(|e| Failure::File(e.to_string()))?
    } else {
        report.to_string()
    };
    written(writeln!(out, "{text}"))?;
    if report.feasible {
        Ok(())
    } else {
        Err(Failure::File(format!("{}: {report}", args.csv.display())))
    }
}
