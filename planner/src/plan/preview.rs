//! The motion before its verdict: for a user interface that shows a plan as soon as it is
//! planned and its verdict when the check ends.
//!
//! With [`PlanOptions::preview`](super::PlanOptions::preview) set, [`plan`](super::plan)
//! calls it once, after planning and before the first verification, with a [`Preview`]: the
//! motion evaluated at [`PlanOptions::preview_points`](super::PlanOptions::preview_points)
//! instants evenly spaced over its duration, its I/O events and the notes so far. Nothing in a
//! preview has been checked: the plan that [`plan`](super::plan) returns afterwards carries
//! the verdict, and may be another motion (a fitted Cartesian motion the check finds over a
//! limit is slowed and verified again; a path-constrained one likewise).

use std::sync::Arc;

use super::events::EventTime;
use super::options::PlanOptions;
use crate::Kinematics;
use crate::io::job::PlannerKind;
use crate::pcm::PcmReport;
use crate::trajectory::{Samples, Trajectory, sample_at};

/// The motion as planned, before its verification (see the module docs).
#[derive(Debug, Clone)]
pub struct Preview {
    /// Which planner ran.
    pub planner: PlannerKind,
    /// Duration of the motion, s.
    pub duration: f64,
    /// The motion at evenly spaced instants, the first at 0 and the last at the end.
    pub samples: Samples,
    /// The job's I/O events with their times.
    pub events: Vec<EventTime>,
    /// The planner's notes so far.
    pub notes: Vec<String>,
    /// The path-constrained planner's report so far (a `pcm` job only).
    pub pcm: Option<PcmReport>,
    /// Planning time so far, ms.
    pub planning_ms: f64,
}

/// A preview callback, called from the planning thread.
pub type PreviewFn = Arc<dyn Fn(Preview) + Send + Sync>;

/// The parts of a [`Preview`] besides its samples.
pub(crate) struct PreviewOf<'a> {
    pub planner: PlannerKind,
    pub events: &'a dyn Fn() -> Vec<EventTime>,
    pub notes: &'a [String],
    pub pcm: Option<&'a PcmReport>,
    pub planning_ms: f64,
}

/// Call the preview callback of `options`, if any, with `traj` evaluated at its preview
/// instants. A motion that cannot be evaluated gets no preview (the verification that follows
/// reports why).
pub(crate) fn send<T, K>(options: &PlanOptions, traj: &T, robot: &K, of: PreviewOf<'_>)
where
    T: Trajectory + Sync + ?Sized,
    K: Kinematics + ?Sized,
{
    let Some(call) = &options.preview else {
        return;
    };
    let duration = traj.duration();
    let points = options.preview_points.max(2);
    let times = (0..points)
        .map(|i| duration * (i as f64 / (points - 1) as f64))
        .collect();
    let Ok(samples) = sample_at(traj, robot, times) else {
        return;
    };
    call(Preview {
        planner: of.planner,
        duration,
        samples,
        events: (of.events)(),
        notes: of.notes.to_vec(),
        pcm: of.pcm.cloned(),
        planning_ms: of.planning_ms,
    });
}
