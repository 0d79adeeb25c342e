//! I/O events (thesis Sec. 3.2.5): when each fires in the planned trajectory.

use serde::Serialize;

use super::error::{PlanError, PlanErrorKind};
use super::pcm::PcmTrajectory;
use crate::Kinematics;
use crate::io::job::{EventAt, Job};
use crate::trajectory::{SampleGrid, TimeLaw};

/// The first grid sample at or after `time`.
fn sample_at_or_after(grid: &SampleGrid, time: f64) -> usize {
    let (mut lo, mut hi) = (0, grid.len() - 1);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if grid.time(mid) < time {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Times of the events of a `pcm` job's `[path]`: each fires where the motion has covered
/// its fraction `at` of the path's length (the time found by bisection on `s(t)`, which never
/// decreases; `at = 0` at the start and `at = 1` at the end exactly); sorted by time.
pub(crate) fn path_event_times<K: Kinematics + ?Sized>(
    job: &Job,
    trajectory: &PcmTrajectory<'_, K>,
    grid: &SampleGrid,
) -> Result<Vec<EventTime>, PlanError> {
    let Some(spec) = &job.path else {
        return Ok(Vec::new());
    };
    let motion = trajectory.motion();
    let law = motion.law();
    let mut out = Vec::with_capacity(spec.events.len());
    for e in &spec.events {
        let s = motion
            .path()
            .path()
            .parameter_at_fraction(e.at)
            .map_err(|err| {
                PlanError::new(PlanErrorKind::Invalid, err.to_string()).at_key("path")
            })?;
        let (mut lo, mut hi) = (0.0, law.duration());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if law.at(mid).s < s {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        // The ends exactly: `s(t)` is flat at rest, so near the end it rounds to 1 some
        // microseconds before the motion covers the last of the path.
        let time = if e.at <= 0.0 || s <= 0.0 {
            0.0
        } else if e.at >= 1.0 || s >= 1.0 {
            law.duration()
        } else {
            hi
        };
        out.push(EventTime {
            name: e.name.clone(),
            waypoint: None,
            at: Some(e.at),
            time,
            sample: sample_at_or_after(grid, time),
        });
    }
    out.sort_by(|a, b| a.time.total_cmp(&b.time));
    Ok(out)
}

/// When an I/O event fires in the planned trajectory.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventTime {
    /// Event name.
    pub name: String,
    /// Its waypoint: the 0-based index into the job's waypoints (`waypoints[k]`); `None` for
    /// an event of a `[path]`.
    pub waypoint: Option<usize>,
    /// For an event of a `[path]`: the fraction of the path's length where it fires (`at`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at: Option<f64>,
    /// Time, s.
    pub time: f64,
    /// Index of the sample at or just after that time.
    pub sample: usize,
}

/// Times of the job's events: on arrival at a waypoint (`arrivals[k]`, one per job waypoint),
/// or at a fraction of the time to the next waypoint; sorted by time.
pub(crate) fn event_times(job: &Job, arrivals: &[f64], grid: &SampleGrid) -> Vec<EventTime> {
    let mut out = Vec::new();
    for (k, w) in job.waypoints.iter().enumerate() {
        for e in &w.events {
            let time = match (e.at, arrivals.get(k + 1)) {
                (EventAt::Fraction(f), Some(&next)) => arrivals[k] + f * (next - arrivals[k]),
                _ => arrivals[k],
            };
            out.push(EventTime {
                name: e.name.clone(),
                waypoint: Some(k),
                at: None,
                time,
                sample: sample_at_or_after(grid, time),
            });
        }
    }
    out.sort_by(|a, b| a.time.total_cmp(&b.time));
    out
}
