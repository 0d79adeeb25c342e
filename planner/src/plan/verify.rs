//! The planner's verdict: the trajectory evaluated densely enough to judge it, and checked by
//! the independent checker.
//!
//! The rows checked are the union, in time order, of
//!
//! 1. the job's sample grid (what is exported);
//! 2. a uniform grid of [`MIN_ROWS`] points when the job's grid has fewer;
//! 3. four interior points of every phase (between consecutive
//!    [`phase_times`](crate::trajectory::Trajectory::phase_times)) that the uniform grids give
//!    fewer than four points, down to phases of [`SHORTEST_PHASE`];
//!
//! points within a thousandth of the finest grid period of one already taken are left out (they
//! would only make intervals too short to difference). So the verdict never rests on fewer than
//! [`MIN_ROWS`] evaluations, nor on fewer than four per phase, whatever the sample rate. Rows are
//! evaluated and checked block by block; the exported samples are kept only up to
//! [`PlanOptions::keep_samples`].

use std::time::Instant;

use crate::Kinematics;
use crate::check::{CheckReport, Checker};
use crate::io::csv::task_column_names;
use crate::limits::Limits;
use crate::trajectory::{SampleGrid, Samples, Trajectory, sample_at, sample_joints_at};

use super::error::{PlanError, PlanErrorKind};
use super::options::{PlanOptions, Stage};

/// Fewest rows a verdict rests on.
pub const MIN_ROWS: usize = 1000;

/// Phases shorter than this (s) get no points of their own: the jerk acts over at most 1 µs there,
/// so they cannot move a velocity or acceleration by anything a limit could see.
pub const SHORTEST_PHASE: f64 = 1e-6;

/// Rows evaluated and checked together.
const ROWS_PER_BLOCK: usize = 1 << 15;

/// Rows handed to the checker at a time: its buffers (the rows, their task quantities) stay
/// small and in cache. Handing it a whole block at once cost 700 page faults more, 1.5 ms of
/// the 5 ms verification of `ur5-joint-ptp.toml` (`perf stat`, fresh process).
const ROWS_PER_CHECK: usize = 1024;

/// What the verification found.
#[derive(Debug)]
pub(crate) struct Verified {
    /// The checker's report on every row checked.
    pub report: CheckReport,
    /// The samples on the job's grid, if at most `keep_samples`.
    pub samples: Option<Samples>,
    /// Number of samples on the job's grid.
    pub grid_len: usize,
    /// Number of rows checked.
    pub rows: usize,
    /// Wall time evaluating the rows, ms.
    pub sampling_ms: f64,
    /// Wall time checking them, ms.
    pub check_ms: f64,
}

/// A time to evaluate, and whether it is on the job's grid (exported).
#[derive(Debug, Clone, Copy)]
struct Row {
    t: f64,
    exported: bool,
}

/// The extra verification times (dense grid and phase points) in order, without the job grid.
fn extra_times<T: Trajectory + ?Sized>(traj: &T, grid: &SampleGrid) -> Vec<f64> {
    let duration = traj.duration();
    let mut extra = Vec::new();
    let mut period = 1.0 / grid.rate();
    if grid.len() < MIN_ROWS && duration > 0.0 {
        let dense = (MIN_ROWS - 1) as f64;
        period = period.min(duration / dense);
        extra.extend((1..MIN_ROWS - 1).map(|k| duration * (k as f64 / dense)));
    }
    let mut phases = Vec::new();
    traj.phase_times(&mut phases);
    for w in phases.windows(2) {
        let (a, b) = (w[0].max(0.0), w[1].min(duration));
        let width = b - a;
        if width >= SHORTEST_PHASE && width < 5.0 * period {
            extra.extend((1..=4).map(|i| a + width * (i as f64 / 5.0)));
        }
    }
    extra.sort_by(f64::total_cmp);
    extra.dedup();
    extra
}

/// Merge the job grid with the extra times, leaving out extra points within `gap` of a point
/// already taken.
fn merged(grid: &SampleGrid, extra: &[f64], gap: f64) -> Vec<Row> {
    let mut rows: Vec<Row> = Vec::with_capacity(grid.len() + extra.len());
    let (mut k, mut e) = (0, 0);
    let mut last = f64::NEG_INFINITY;
    while k < grid.len() || e < extra.len() {
        let take_grid = e >= extra.len() || (k < grid.len() && grid.time(k) <= extra[e]);
        if take_grid {
            let t = grid.time(k);
            // An extra point just before a grid point is replaced by the grid point.
            if let Some(prev) = rows.last_mut()
                && !prev.exported
                && t - prev.t < gap
            {
                rows.pop();
            }
            rows.push(Row { t, exported: true });
            last = t;
            k += 1;
        } else {
            let t = extra[e];
            let next_grid = if k < grid.len() {
                grid.time(k)
            } else {
                f64::INFINITY
            };
            if t - last >= gap && next_grid - t >= gap {
                rows.push(Row { t, exported: false });
                last = t;
            }
            e += 1;
        }
    }
    rows
}

/// The rows the verdict on `traj` sampled on `grid` rests on (the module docs' union), in time
/// order.
fn verification_rows<T: Trajectory + ?Sized>(traj: &T, grid: &SampleGrid) -> Vec<Row> {
    let extra = extra_times(traj, grid);
    let period = (1.0 / grid.rate()).min(if grid.len() < MIN_ROWS && traj.duration() > 0.0 {
        traj.duration() / (MIN_ROWS - 1) as f64
    } else {
        f64::INFINITY
    });
    merged(grid, &extra, 1e-3 * period)
}

/// Evaluate `traj` on the verification rows, check them against `limits` and keep the job-grid
/// samples (see the module docs).
pub(crate) fn verify<T, K>(
    traj: &T,
    robot: &K,
    rate: f64,
    limits: &Limits,
    options: &PlanOptions,
) -> Result<Verified, PlanError>
where
    T: Trajectory + Sync + ?Sized,
    K: Kinematics + ?Sized,
{
    let sampling = |e: crate::trajectory::SampleError| {
        PlanError::new(PlanErrorKind::Sampling, e.to_string()).caused_by(e)
    };
    let grid = SampleGrid::new(traj.duration(), rate).map_err(sampling)?;
    let rows = verification_rows(traj, &grid);
    let keep = grid.len() <= options.keep_samples;
    let (dof, task) = (robot.dof(), robot.task());
    let mut kept = keep.then(|| Samples::empty(dof, task));
    let mut checker = Checker::new(robot, task_column_names(task), limits, &options.check);
    let mut row = Vec::with_capacity(1 + 4 * dof + task.dim());
    let mut flat = Vec::new();
    let blocks = rows.len().div_ceil(ROWS_PER_BLOCK).max(1);
    let (mut sampling_ms, mut check_ms) = (0.0, 0.0);
    for (b, block) in rows.chunks(ROWS_PER_BLOCK).enumerate() {
        if options.cancelled() {
            return Err(PlanError::new(
                PlanErrorKind::Cancelled,
                "planning was cancelled",
            ));
        }
        let times: Vec<f64> = block.iter().map(|r| r.t).collect();
        let t = Instant::now();
        // Where no Cartesian limit needs the task rates, the forward kinematics is sampled
        // with the joints (on every core, while their values are at hand); else the checker
        // writes the task columns from the rates it evaluates anyway.
        let with_kinematics = !checker.checks_task_rates();
        let mut samples = if with_kinematics {
            sample_at(traj, robot, times)
        } else {
            sample_joints_at(traj, robot, times)
        }
        .map_err(sampling)?;
        sampling_ms += t.elapsed().as_secs_f64() * 1e3;
        let t = Instant::now();
        for start in (0..samples.len()).step_by(ROWS_PER_CHECK) {
            let end = (start + ROWS_PER_CHECK).min(samples.len());
            flat.clear();
            for k in start..end {
                samples.row_into(k, &mut row);
                flat.extend_from_slice(&row);
            }
            if with_kinematics {
                checker.push_rows_with_kinematics(&flat);
            } else {
                // The task positions are the checker's, from the joint columns.
                checker.fill_and_push_rows(&mut flat);
                let width = row.len();
                for (k, r) in (start..end).zip(flat.chunks(width)) {
                    samples.x_mut(k).copy_from_slice(&r[width - task.dim()..]);
                }
            }
        }
        check_ms += t.elapsed().as_secs_f64() * 1e3;
        if let Some(kept) = &mut kept {
            kept.append(
                &samples,
                block
                    .iter()
                    .enumerate()
                    .filter(|(_, r)| r.exported)
                    .map(|(k, _)| k),
            );
        }
        options.report(Stage::Verifying, (b + 1) as f64 / blocks as f64);
    }
    Ok(Verified {
        report: checker.finish(),
        samples: kept,
        grid_len: grid.len(),
        rows: rows.len(),
        sampling_ms,
        check_ms,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merge_keeps_the_grid_and_drops_extras_next_to_it() {
        let grid = SampleGrid::new(1.0, 4.0).unwrap_or_else(|e| panic!("{e}"));
        let rows = merged(&grid, &[0.1, 0.25 + 1e-9, 0.6, 1.0], 1e-6);
        let times: Vec<f64> = rows.iter().map(|r| r.t).collect();
        assert_eq!(times, vec![0.0, 0.1, 0.25, 0.5, 0.6, 0.75, 1.0]);
        assert_eq!(rows.iter().filter(|r| r.exported).count(), grid.len());
    }

    /// `scorbot-joint-ptp.toml` sampled at 40 Hz (a few hundred exported samples): the rows
    /// the plan verified are at least [`MIN_ROWS`], and every phase of at least
    /// [`SHORTEST_PHASE`] has four of them inside it.
    #[test]
    fn every_phase_has_four_rows_at_a_coarse_sample_rate() -> Result<(), Box<dyn std::error::Error>>
    {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../robots/jobs/scorbot-joint-ptp.toml");
        let (mut job, robot) = crate::io::job::Job::load(&path)?;
        job.sample_rate = 40.0;
        let p = crate::plan(&job, &robot, &PlanOptions::default())?;
        let grid = SampleGrid::new(p.motion.duration(), job.sample_rate)?;
        assert!(grid.len() < 400, "{} samples", grid.len());
        let rows = verification_rows(&p.motion, &grid);
        assert_eq!(rows.len(), p.verified_rows);
        assert!(rows.len() >= MIN_ROWS, "{} rows", rows.len());
        let mut phases = Vec::new();
        p.motion.phase_times(&mut phases);
        let (mut judged, mut fewest) = (0, usize::MAX);
        for w in phases.windows(2) {
            let (a, b) = (w[0].max(0.0), w[1].min(p.motion.duration()));
            if b - a < SHORTEST_PHASE {
                continue;
            }
            let inside = rows.iter().filter(|r| r.t > a && r.t < b).count();
            assert!(inside >= 4, "phase [{a}, {b}] s: {inside} rows");
            judged += 1;
            fewest = fewest.min(inside);
        }
        eprintln!(
            "{judged} phases of {}, fewest rows in one {fewest}",
            phases.len() - 1
        );
        assert!(judged > 10, "{judged} phases");
        Ok(())
    }
}
