//! [`PlanOptions`]: how a job is planned, beyond what the job itself says — a cancel flag, a
//! progress callback, how many samples to keep, the checker's tolerances, a preview of the
//! motion before its verdict.

use std::fmt;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use super::preview::PreviewFn;
use crate::check::CheckOptions;

/// What the planner is doing when it reports progress.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stage {
    /// Building the trajectory (waypoint checks, profiles, inverse kinematics, limit fitting).
    Planning,
    /// The jerk-limited optimiser of a `pcm` job (`[pcm] method = "optimal"`): one report per
    /// convex program, with the motion time it reached in [`Progress::best`].
    Optimising,
    /// The genetic algorithm of a `pcm` job's method `"thesis"`: one report per generation
    /// (the fraction: generations over the most), with the best motion time so far in
    /// [`Progress::best`] (`None` while no candidate holds every limit).
    Genetic,
    /// The Nelder–Mead method of method `"thesis"`: one report per iteration (the fraction:
    /// evaluations over the most of all its runs), with the best motion time so far.
    NelderMead,
    /// Evaluating the trajectory at the sample times and checking it.
    Verifying,
}

/// A progress report: the stage and the fraction of it done, in `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// The stage.
    pub stage: Stage,
    /// Fraction of the stage done.
    pub fraction: f64,
    /// The best motion time found so far, s, in a stage that searches for one
    /// ([`Stage::Optimising`], [`Stage::Genetic`], [`Stage::NelderMead`]); `None` elsewhere.
    pub best: Option<f64>,
}

/// A progress callback, called from the planning thread.
pub type ProgressFn = Arc<dyn Fn(Progress) + Send + Sync>;

/// Options of [`plan`](super::plan). A plain struct: start from [`PlanOptions::default`].
///
/// ```
/// use std::sync::Arc;
/// use std::sync::atomic::AtomicBool;
/// use trajgen::plan::PlanOptions;
///
/// let cancel = Arc::new(AtomicBool::new(false));
/// let options = PlanOptions { cancel: Some(cancel.clone()), ..PlanOptions::default() };
/// assert_eq!(options.keep_samples, 500_000);
/// ```
#[derive(Clone)]
pub struct PlanOptions {
    /// Set to `true` (from any thread) to stop planning: [`plan`](super::plan) then returns
    /// [`PlanErrorKind::Cancelled`](super::PlanErrorKind::Cancelled) at its next check (between
    /// planning rounds and sample blocks). Default: none.
    pub cancel: Option<Arc<AtomicBool>>,
    /// Called with the stage and fraction done as planning advances. Default: none.
    pub progress: Option<ProgressFn>,
    /// The plan keeps its samples (for [`Plan::samples`](super::Plan::samples)) when there are
    /// at most this many; longer motions are sampled again when exported, block by block, so no
    /// more than a block is held in memory (default `500_000` rows).
    pub keep_samples: usize,
    /// Tolerances of the independent check (default: [`CheckOptions::default`]).
    pub check: CheckOptions,
    /// Called once with the motion before its verification ([`Preview`](super::Preview)),
    /// for a UI that shows it at once and the verdict when the check ends. Default: none.
    pub preview: Option<PreviewFn>,
    /// Instants a preview is evaluated at (default 1200, at least 2).
    pub preview_points: usize,
}

impl Default for PlanOptions {
    fn default() -> PlanOptions {
        PlanOptions {
            cancel: None,
            progress: None,
            keep_samples: 500_000,
            check: CheckOptions::default(),
            preview: None,
            preview_points: 1200,
        }
    }
}

impl fmt::Debug for PlanOptions {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("PlanOptions")
            .field("cancel", &self.cancel)
            .field("progress", &self.progress.as_ref().map(|_| "Fn(Progress)"))
            .field("keep_samples", &self.keep_samples)
            .field("check", &self.check)
            .field("preview", &self.preview.as_ref().map(|_| "Fn(Preview)"))
            .field("preview_points", &self.preview_points)
            .finish()
    }
}

impl PlanOptions {
    /// Whether the cancel flag is set.
    pub fn cancelled(&self) -> bool {
        self.cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// Report progress, if there is a callback.
    pub fn report(&self, stage: Stage, fraction: f64) {
        self.report_best(stage, fraction, None);
    }

    /// [`report`](PlanOptions::report) with the best motion time found so far.
    pub(crate) fn report_best(&self, stage: Stage, fraction: f64, best: Option<f64>) {
        if let Some(f) = &self.progress {
            f(Progress {
                stage,
                fraction: fraction.clamp(0.0, 1.0),
                best,
            });
        }
    }
}
