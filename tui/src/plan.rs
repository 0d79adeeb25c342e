//! `trajtui plan`: plan a job headless, check it, write the CSV and print the summary.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;
use trajgen::Kinematics;
use trajgen::check::MaxRatio;
use trajgen::io::csv::{write_atomic, write_csv_header, write_csv_rows};
use trajgen::io::job::Job;
use trajgen::plan::{EventTime, PlanOptions, plan};

use crate::cli::PlanArgs;
use crate::error::{Failure, written};

/// The JSON summary of SPEC.md §4, plus the events and the planner's notes.
#[derive(Debug, Serialize)]
struct Summary<'a> {
    planner: &'static str,
    duration: f64,
    compute_ms: f64,
    /// Planning and verification times, ms.
    timings: trajgen::plan::Timings,
    samples: usize,
    max_ratio: &'a MaxRatio,
    feasible: bool,
    events: &'a [EventTime],
    /// What the planner changed (LSwB waypoint adjustments, slowed pieces).
    notes: &'a [String],
}

/// A failure while streaming the samples into the CSV.
enum Export {
    Io(std::io::Error),
    Plan(trajgen::plan::PlanError),
}

impl From<trajgen::plan::PlanError> for Export {
    fn from(e: trajgen::plan::PlanError) -> Export {
        Export::Plan(e)
    }
}

/// Where the events of `output` go: `traj.csv` → `traj.events.csv`.
fn events_path(output: &Path) -> PathBuf {
    let stem = output
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    output.with_file_name(format!("{stem}.events.csv"))
}

/// Run `trajtui plan`, writing the summary to `out`. An infeasible result is reported (with the
/// worst sample) and ends with exit code 1; no CSV is written for it.
pub fn run(args: &PlanArgs, out: &mut impl Write) -> Result<(), Failure> {
    let (job, robot) = Job::load(&args.job).map_err(|e| Failure::File(e.to_string()))?;
    let result =
        plan(&job, &robot, &PlanOptions::default()).map_err(|e| Failure::File(e.to_string()))?;
    let summary = Summary {
        planner: result.planner.as_str(),
        duration: result.duration,
        compute_ms: result.compute_ms,
        timings: result.timings,
        samples: result.sample_count,
        max_ratio: &result.report.max_ratio,
        feasible: result.report.feasible,
        events: &result.events,
        notes: &result.notes,
    };
    let text = if args.json {
        serde_json::to_string(&summary).map_err(|e| Failure::File(e.to_string()))?
    } else {
        let mut t = format!(
            "{}: {} samples, duration {:.6} s, planned in {:.2} ms, {}",
            summary.planner,
            summary.samples,
            summary.duration,
            summary.compute_ms,
            if summary.feasible {
                "feasible".to_string()
            } else {
                format!("INFEASIBLE: {}", result.report)
            }
        );
        for n in summary.notes {
            t.push_str(&format!("\nnote: {n}"));
        }
        for e in summary.events {
            t.push_str(&format!(
                "\nevent {} (waypoint {}): t = {:.6} s, sample {}",
                e.name, e.waypoint, e.time, e.sample
            ));
        }
        t
    };
    written(writeln!(out, "{text}"))?;
    if !result.report.feasible {
        return Err(Failure::File(format!(
            "{}: the trajectory violates its limits: {}",
            args.job.display(),
            result.report
        )));
    }
    if let Some(output) = &args.output {
        write_atomic(output, |w| {
            write_csv_header(robot.dof(), robot.task(), w)?;
            result
                .for_each_block(|block| write_csv_rows(block, w).map_err(Export::Io))
                .map_err(|e| match e {
                    Export::Io(e) => e,
                    Export::Plan(e) => std::io::Error::other(e.to_string()),
                })
        })
        .map_err(|e| Failure::File(e.to_string()))?;
        if !result.events.is_empty() {
            let path = events_path(output);
            write_atomic(&path, |w| {
                writeln!(w, "name,waypoint,time,sample")?;
                for e in &result.events {
                    writeln!(w, "{},{},{},{}", e.name, e.waypoint, e.time, e.sample)?;
                }
                Ok(())
            })
            .map_err(|e| Failure::File(e.to_string()))?;
        }
    }
    Ok(())
}
