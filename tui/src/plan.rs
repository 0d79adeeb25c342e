//! `trajtui plan`: plan a job headless, check it, write the CSV and print the summary.
//!
//! `-o traj.csv` writes two files as one result: the samples to `traj.csv` and the events to
//! `traj.events.csv` (a header only when the job has no events), both prepared completely as
//! temporary files before either is renamed into place; if the second rename fails the first
//! is undone, so the pair on disk is always from one run. A target that is a symbolic link, a
//! FIFO, a device or a directory, or that is the job or robot file itself, is refused before
//! planning (a wrong command line, exit code 2).

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;
use trajgen::Kinematics;
use trajgen::RuntimeRobot;
use trajgen::check::MaxRatio;
use trajgen::io::csv::{CsvError, CsvWriter, check_target, commit_all, format_f64};
use trajgen::io::job::Job;
use trajgen::plan::{EventTime, Plan, PlanError, PlanOptions, plan};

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
    /// A `pcm` job: the acceleration-limited estimate (s): the duration of the time-optimal
    /// motion with the jerk unbounded and the limits imposed at `N` knots — an estimate of the
    /// acceleration-limited optimum, not a bound on the motion (`trajgen::pcm::reachability`).
    #[serde(skip_serializing_if = "Option::is_none")]
    acceleration_limited_duration: Option<f64>,
    /// A `pcm` job: the estimate on twice the knots, and its change.
    #[serde(skip_serializing_if = "Option::is_none")]
    acceleration_limited_refinement: Option<Refinement>,
    /// A `pcm` job: the method, knots and stage times.
    #[serde(skip_serializing_if = "Option::is_none")]
    pcm: Option<PcmSummary<'a>>,
}

/// The acceleration-limited estimate on `2N` knot intervals.
#[derive(Debug, Serialize)]
struct Refinement {
    /// `2N`.
    knots: usize,
    /// The estimate there, s.
    duration: f64,
    /// Its relative change from `N` knot intervals.
    relative_change: f64,
}

/// `"pcm"` of `plan --json`.
#[derive(Debug, Serialize)]
struct PcmSummary<'a> {
    method: &'static str,
    knots: usize,
    /// The constant bounds on ṡ, |s̈|, |s⃛| of the motion (method `constant-bounds` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    bounds: Option<[f64; 3]>,
    /// The optimiser's iterations and their motion times (method `optimal` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    optimal: Option<&'a trajgen::pcm::OptimalSummary>,
    /// The thesis method's search: generations, evaluations, … (method `thesis` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    thesis: Option<&'a trajgen::pcm::ThesisSummary>,
    /// The time factor the check between knots slowed the motion by.
    slowed: f64,
    timings_ms: trajgen::pcm::PcmTimings,
}

/// A failure while streaming the samples into the CSV.
enum Export {
    Csv(CsvError),
    Plan(PlanError),
}

impl From<PlanError> for Export {
    fn from(e: PlanError) -> Export {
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

/// The header of the events file.
const EVENTS_HEADER: [&str; 4] = ["name", "waypoint", "time", "sample"];

/// Whether `target` (which may not exist yet) is the file `input`: the same file (device and
/// inode) if both exist, else the same canonical path.
fn same_file(target: &Path, input: &Path) -> bool {
    let Ok(input) = std::fs::canonicalize(input) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(a), Ok(b)) = (std::fs::metadata(target), std::fs::metadata(&input)) {
            return (a.dev(), a.ino()) == (b.dev(), b.ino());
        }
    }
    let folder = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    match (std::fs::canonicalize(folder), target.file_name()) {
        (Ok(folder), Some(name)) => folder.join(name) == input,
        _ => false,
    }
}

/// Check the targets of `-o` (the CSV and its events file) before planning: each must be a
/// regular file or a new name, and neither the job nor its robot file. A refusal is a wrong
/// command line.
fn check_outputs(output: &Path, job: &Job, job_file: &Path) -> Result<PathBuf, Failure> {
    let events = events_path(output);
    for target in [output, events.as_path()] {
        check_target(target)
            .map_err(|e| Failure::Usage(format!("-o {}: {e}", output.display())))?;
        let inputs = [
            Some(("job", job_file)),
            job.robot.as_deref().map(|r| ("robot", r)),
        ];
        for (what, input) in inputs.into_iter().flatten() {
            if same_file(target, input) {
                return Err(Failure::Usage(format!(
                    "-o {}: {} is the {what} file {}; choose another output path",
                    output.display(),
                    target.display(),
                    input.display()
                )));
            }
        }
    }
    Ok(events)
}

/// Write the samples to `output` and the events to `events`, as one result (see the module
/// documentation).
fn write_outputs<K: Kinematics + ?Sized>(
    result: &Plan<'_, K>,
    output: &Path,
    events: &Path,
) -> Result<(), Failure> {
    let failed = |e: CsvError| Failure::File(e.to_string());
    let robot = result.robot;
    let mut csv = CsvWriter::for_samples(output, robot.dof(), robot.task()).map_err(failed)?;
    result
        .for_each_block(|block| csv.write_samples(block).map_err(Export::Csv))
        .map_err(|e| match e {
            Export::Csv(e) => failed(e),
            Export::Plan(e) => Failure::File(e.to_string()),
        })?;
    let mut ev = CsvWriter::create(events, &EVENTS_HEADER).map_err(failed)?;
    let mut time = String::new();
    for e in &result.events {
        time.clear();
        format_f64(&mut time, e.time);
        let fields = [
            e.name.clone(),
            e.waypoint.map(|w| w.to_string()).unwrap_or_default(),
            time.clone(),
            e.sample.to_string(),
        ];
        ev.write_record(&fields).map_err(failed)?;
    }
    commit_all(vec![
        csv.finish().map_err(failed)?,
        ev.finish().map_err(failed)?,
    ])
    .map_err(failed)
}

/// Plan `job` (read from `job_file`) and export it to `output` and its events file, as
/// `trajtui plan JOB -o OUTPUT` does: the same checks of the targets, the same writer, and
/// nothing written for an infeasible plan. Returns the summary line.
///
/// # Errors
/// The refusal of a target, a planning error, an infeasible verdict or a failed write, as text.
pub fn export(
    job: &Job,
    robot: &RuntimeRobot,
    job_file: &Path,
    output: &Path,
) -> Result<String, String> {
    let events = check_outputs(output, job, job_file).map_err(|e| e.to_string())?;
    let result = plan(job, robot, &PlanOptions::default()).map_err(|e| e.to_string())?;
    if !result.report.feasible {
        return Err(format!("the trajectory is {}", result.report));
    }
    write_outputs(&result, output, &events).map_err(|e| e.to_string())?;
    Ok(format!(
        "exported {} samples ({:.6} s) to {} and {}",
        result.sample_count,
        result.duration,
        output.display(),
        events.display()
    ))
}

/// Run `trajtui plan`, writing the summary to `out`. An infeasible result is reported (with the
/// worst sample) and ends with exit code 1; no CSV is written for it. A job that cannot be
/// planned (an unreachable target, waypoints that all coincide) is exit code 1 too, like a
/// malformed file; only a wrong command line (such as a refused `-o`) is 2.
pub fn run(args: &PlanArgs, out: &mut impl Write) -> Result<(), Failure> {
    let (job, robot) = Job::load(&args.job).map_err(|e| Failure::File(e.to_string()))?;
    let events = match &args.output {
        Some(output) => Some(check_outputs(output, &job, &args.job)?),
        None => None,
    };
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
        acceleration_limited_duration: result.pcm.as_ref().map(|p| p.acceleration_limited.duration),
        acceleration_limited_refinement: result.pcm.as_ref().map(|p| Refinement {
            knots: 2 * p.knots,
            duration: p.refined_duration,
            relative_change: (p.refined_duration - p.acceleration_limited.duration)
                / p.acceleration_limited.duration,
        }),
        pcm: result.pcm.as_ref().map(|p| PcmSummary {
            method: p.method,
            knots: p.knots,
            bounds: (p.method == trajgen::pcm::CONSTANT_BOUNDS).then_some([
                p.bounds.velocity,
                p.bounds.acceleration,
                p.bounds.jerk,
            ]),
            optimal: p.optimal.as_ref(),
            thesis: p.thesis.as_ref(),
            slowed: p.slowed,
            timings_ms: p.timings,
        }),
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
                result.report.to_string()
            }
        );
        if let Some(p) = &result.pcm {
            let how = match (&p.optimal, &p.thesis) {
                (Some(o), _) => format!("{} convex programs", o.iterations),
                (None, Some(t)) => format!(
                    "{} spline points, {} generations, {} Nelder-Mead iterations, {} evaluations",
                    t.knots.len(),
                    t.generations,
                    t.nelder_mead_iterations,
                    t.evaluations
                ),
                (None, None) => format!(
                    "ṡ ≤ {:.6}, |s̈| ≤ {:.6}, |s⃛| ≤ {:.6}",
                    p.bounds.velocity, p.bounds.acceleration, p.bounds.jerk
                ),
            };
            t.push_str(&format!(
                "\nacceleration-limited estimate {:.6} s on {} knot intervals ({:.6} s on {}, \
                 change {:+.2e}); motion by {} ({how})",
                p.acceleration_limited.duration,
                p.knots,
                p.refined_duration,
                2 * p.knots,
                (p.refined_duration - p.acceleration_limited.duration)
                    / p.acceleration_limited.duration,
                p.method,
            ));
        }
        for n in summary.notes {
            t.push_str(&format!("\nnote: {n}"));
        }
        for e in summary.events {
            let at = match (e.waypoint, e.at) {
                (Some(w), _) => format!("waypoints[{w}]"),
                (None, Some(f)) => format!("path at {f} of its length"),
                (None, None) => "path".to_string(),
            };
            t.push_str(&format!(
                "\nevent {} ({at}): t = {:.6} s, sample {}",
                e.name, e.time, e.sample
            ));
        }
        t
    };
    written(writeln!(out, "{text}"))?;
    if !result.report.feasible {
        return Err(Failure::File(format!(
            "{}: the trajectory is {}",
            args.job.display(),
            result.report
        )));
    }
    if let (Some(output), Some(events)) = (&args.output, &events) {
        write_outputs(&result, output, events)?;
    }
    Ok(())
}
