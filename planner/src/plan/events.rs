//! I/O events (thesis Sec. 3.2.5): when each fires in the planned trajectory.

use serde::Serialize;

use crate::io::job::{EventAt, Job};
use crate::trajectory::SampleGrid;

/// When an I/O event fires in the planned trajectory.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventTime {
    /// Event name.
    pub name: String,
    /// Its waypoint: the 0-based index into the job's waypoints (`waypoints[k]`).
    pub waypoint: usize,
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
            // The first grid sample at or after `time`.
            let (mut lo, mut hi) = (0, grid.len() - 1);
            while lo < hi {
                let mid = (lo + hi) / 2;
                if grid.time(mid) < time {
                    lo = mid + 1;
                } else {
                    hi = mid;
                }
            }
            out.push(EventTime {
                name: e.name.clone(),
                waypoint: k,
                time,
                sample: lo,
            });
        }
    }
    out.sort_by(|a, b| a.time.total_cmp(&b.time));
    out
}
