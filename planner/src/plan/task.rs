//! From a job to what the planners take: the waypoints planned through (consecutive duplicates
//! merged, the same way for every planner), notes on keys that do nothing for the job's planner,
//! and where a planner's error points in the job.

use crate::ik::rpy_to_rotation;
use crate::io::job::{Job, PlannerKind, Space, Target, Waypoint};
use crate::lswb::{COINCIDENT_TOLERANCE, Transition};

use super::error::{PlanError, PlanErrorKind};

/// The waypoints a job is planned through.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Prepared {
    /// Indices into the job's waypoints of those planned through, in order.
    pub kept: Vec<usize>,
    /// For every job waypoint, the position in `kept` of the waypoint it is (or was merged
    /// into).
    pub merged_into: Vec<usize>,
    /// What was changed or has no effect, one sentence each.
    pub notes: Vec<String>,
}

impl Prepared {
    /// Per job waypoint, its arrival time from the arrival times of the kept ones.
    pub fn arrivals(&self, kept_arrivals: &[f64]) -> Vec<f64> {
        self.merged_into
            .iter()
            .map(|&k| kept_arrivals.get(k).copied().unwrap_or(0.0))
            .collect()
    }
}

/// Whether `a` and `b` (consecutive waypoints) are the same target: every coordinate within
/// [`COINCIDENT_TOLERANCE`] relative to `max(1, |coordinate|)`, and for orientations the same
/// rotation (rotation-matrix entries within the tolerance).
fn coincide(a: &Waypoint, b: &Waypoint) -> bool {
    let close = |x: &[f64], y: &[f64]| {
        x.len() == y.len()
            && x.iter()
                .zip(y)
                .all(|(p, q)| (p - q).abs() <= COINCIDENT_TOLERANCE * p.abs().max(q.abs()).max(1.0))
    };
    let same_target = match (&a.target, &b.target) {
        (Target::Joints(p), Target::Joints(q)) => close(p, q),
        _ => match (a.target.cartesian(), b.target.cartesian()) {
            (Some(p), Some(q)) => close(&p, &q),
            _ => false,
        },
    };
    let same_orientation = match (a.rpy, b.rpy) {
        (None, None) => true,
        (Some(r), Some(s)) => {
            let (ra, rb) = (rpy_to_rotation(r), rpy_to_rotation(s));
            close(ra.as_flattened(), rb.as_flattened())
        }
        _ => false,
    };
    same_target && same_orientation
}

/// Merge consecutive duplicates and collect the notes (see the module docs).
///
/// # Errors
/// [`PlanErrorKind::Coincident`] when every waypoint is the same target.
pub(crate) fn prepare(job: &Job) -> Result<Prepared, PlanError> {
    let mut kept: Vec<usize> = Vec::with_capacity(job.waypoints.len());
    let mut merged_into = Vec::with_capacity(job.waypoints.len());
    let mut notes = Vec::new();
    for (i, w) in job.waypoints.iter().enumerate() {
        match kept.last() {
            Some(&last) if coincide(&job.waypoints[last], w) => {
                notes.push(format!(
                    "waypoints[{i}] is the same target as waypoints[{last}] and was merged into it"
                ));
                merged_into.push(kept.len() - 1);
            }
            _ => {
                merged_into.push(kept.len());
                kept.push(i);
            }
        }
    }
    if kept.len() < 2 {
        return Err(PlanError::new(
            PlanErrorKind::Coincident,
            format!(
                "all {} waypoints are the same target: there is nothing to travel",
                job.waypoints.len()
            ),
        )
        .at_key("waypoints"));
    }
    notes.extend(ignored_keys(job));
    Ok(Prepared {
        kept,
        merged_into,
        notes,
    })
}

/// Notes on keys the job gives that do nothing for its planner and space.
fn ignored_keys(job: &Job) -> Vec<String> {
    let mut notes = Vec::new();
    let given = |key: &str| job.line(key).is_some();
    if job.planner == PlannerKind::Ptp {
        for (i, w) in job.waypoints.iter().enumerate() {
            let key = format!("waypoints[{i}].blend");
            if w.blend > 0.0 || given(&key) {
                notes.push(format!(
                    "{key} has no effect with planner = \"ptp\" (it stops at every waypoint; blends \
                     are for \"lswb\")"
                ));
            }
            let key = format!("waypoints[{i}].transition");
            if w.transition != Transition::Normal || given(&key) {
                notes.push(format!(
                    "{key} has no effect with planner = \"ptp\" (transitions shape lswb blends)"
                ));
            }
        }
    }
    if job.space == Space::Joint {
        if job.start_joints.is_some() {
            notes.push(
                "start_joints has no effect in joint space (the motion starts at the first \
                 waypoint's joints)"
                    .to_string(),
            );
        }
        if job.cartesian.is_some() {
            notes.push(
                "[limits.cartesian] is checked but not planned for in joint space (a joint-space \
                 planner keeps the joint limits only)"
                    .to_string(),
            );
        }
    }
    if job.planner != PlannerKind::Pcm && given("seed") {
        notes.push(format!(
            "seed has no effect with planner = \"{}\" (it has no randomness)",
            job.planner.as_str()
        ));
    }
    notes
}

/// Notes on keys a `pcm` job gives that do nothing for it: its `[[waypoints]]` (it follows its
/// `[path]`; waypoints are for the point-to-point and LSwB planners).
pub(crate) fn pcm_ignored_keys(job: &Job) -> Vec<String> {
    let mut notes = Vec::new();
    let count = job.waypoints.len();
    if count > 0 {
        notes.push(format!(
            "[[waypoints]] ({count} given) has no effect with planner = \"pcm\" (it follows \
             [path]; waypoints are for \"ptp\" and \"lswb\")"
        ));
    }
    notes
}

/// The job key of waypoint `i` (0-based, in the job's numbering) and of its target.
pub(crate) fn waypoint_key(job: &Job, i: usize) -> String {
    let field = match job.waypoints.get(i).map(|w| &w.target) {
        Some(Target::Joints(_)) => "joints",
        Some(Target::Cylindrical { .. }) => "cylindrical",
        _ => "position",
    };
    format!("waypoints[{i}].{field}")
}

/// Fill in the file and line of `error` from the job, and the key if it has none.
pub(crate) fn locate(job: &Job, mut error: PlanError) -> PlanError {
    error.file = job.file.clone();
    if error.line.is_none() && !error.key.is_empty() {
        // The key's own line, else the line of the table it belongs to.
        let table = error.key.split('.').next().unwrap_or("");
        error.line = job.line(&error.key).or_else(|| job.line(table));
    }
    error
}
