//! Re-planning on a worker thread, and [`PlanView`]: everything the screen shows of a plan,
//! owned and built on that thread.
//!
//! A [`Worker`] owns one thread that plans jobs for one robot. [`Worker::submit`] hands it a
//! job and returns the job's *generation* (1, 2, …); a newer submit cancels the plan running
//! (through [`PlanOptions::cancel`]) and replaces any job still waiting, so only the newest job
//! is planned and the jobs in between are dropped unplanned. [`Worker::poll`] never blocks: it
//! returns the newest [`Outcome`] not yet returned — the finished plan, or before it the view of
//! the motion as planned, before its verification ([`PlanOptions::preview`]; the view is not
//! [`checked`](PlanView::checked)); outcomes of generations older than the newest submitted are
//! discarded on the worker thread and never returned. The UI thread therefore never waits for
//! a plan: it submits on every edit and polls on every frame, drawing [`Worker::progress`]
//! while [`Worker::busy`].
//!
//! ```no_run
//! use std::path::Path;
//! use std::sync::Arc;
//! use std::time::Duration;
//! use trajgen::io::job::Job;
//! use trajtui::app::worker::Worker;
//!
//! let (job, robot) = Job::load(Path::new("robots/jobs/multi-waypoint.toml"))?;
//! let mut worker = Worker::spawn(Arc::new(robot));
//! let generation = worker.submit(job);
//! let view = loop {
//!     let outcome = worker.wait(Duration::from_secs(10)).ok_or("no outcome")?;
//!     assert_eq!(outcome.generation, generation);
//!     let view = outcome.result?;
//!     if view.checked {
//!         break view;
//!     }
//!     println!("{} s, checking…", view.duration);
//! };
//! println!("{} s, feasible: {}", view.duration, view.feasible);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use trajgen::check::CheckReport;
use trajgen::check::{AxisReport, CheckOptions, Peak, RAMP_FRACTION};
use trajgen::io::job::PlannerKind;
use trajgen::io::job::{Job, Target};
use trajgen::kinematics::description::JointKind;
use trajgen::limits::cartesian_value;
use trajgen::pcm::PcmReport;
use trajgen::plan::{EventTime, Motion, Plan, PlanOptions, Preview, Progress, Stage};
use trajgen::trajectory::{Samples, TimeLaw, sample_at};
use trajgen::{Kinematics, RuntimeRobot, TaskDerivatives};

/// Samples per series of a [`PlanView`] unless told otherwise ([`WorkerOptions::points`]).
pub const DEFAULT_POINTS: usize = 1200;

/// How a [`Worker`] plans.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkerOptions {
    /// Samples per series of the views (at least 2; default [`DEFAULT_POINTS`]).
    pub points: usize,
    /// Plan at this sample rate (Hz) instead of the job's, when lower — see [`preview_rate`]
    /// for the floor that keeps the checker's density rule; `None` (the default): the job's
    /// own rate, so the verdict is the one `trajtui plan` gives.
    ///
    /// Most of a re-plan is the verification of every sample on the job's grid (at 2 kHz,
    /// 8090 rows for `multi-waypoint.toml`); the planner verifies at least 1000 rows and four
    /// per phase whatever the rate, so a preview at a few hundred Hz is checked as densely as
    /// the planner requires of any job, in a fraction of the time. The motion is the same
    /// unless a fitted Cartesian motion is slowed after its verification (then noted).
    pub preview_rate: Option<f64>,
}

impl Default for WorkerOptions {
    fn default() -> WorkerOptions {
        WorkerOptions {
            points: DEFAULT_POINTS,
            preview_rate: None,
        }
    }
}

/// The sample rate to preview `job` at, given the `wanted` rate: at least `wanted`, at least
/// twice the density the checker demands (an interval at most [`RAMP_FRACTION`] of the
/// shortest acceleration ramp `acceleration / jerk` of the job's limits), at most the job's
/// own rate.
pub fn preview_rate(job: &Job, robot: &RuntimeRobot, wanted: f64) -> f64 {
    let limits = job.limits(robot);
    let mut ramps: Vec<f64> = limits
        .joint
        .iter()
        .filter_map(|l| Some(l.acceleration? / l.jerk?))
        .collect();
    if let Some(c) = &limits.cartesian {
        for axis in 0..robot.task().dim() {
            if let (Some(a), Some(j)) = (
                cartesian_value(&c.acceleration, axis),
                cartesian_value(&c.jerk, axis),
            ) {
                ramps.push(a / j);
            }
        }
    }
    let shortest = ramps
        .into_iter()
        .filter(|r| r.is_finite() && *r > 0.0)
        .fold(f64::INFINITY, f64::min);
    let floor = if shortest.is_finite() {
        2.0 / (RAMP_FRACTION * shortest)
    } else {
        0.0
    };
    let wanted = if wanted.is_finite() && wanted > 0.0 {
        wanted
    } else {
        job.sample_rate
    };
    wanted.max(floor).min(job.sample_rate)
}

/// The worker thread's robot must be shareable between threads.
const _: () = {
    const fn shareable<T: Send + Sync>() {}
    shareable::<RuntimeRobot>();
    shareable::<Job>();
    shareable::<PlanView>();
};

/// The result of one submitted job: first, while it is verified, the view of its motion before
/// the verdict (`checked` is `false`), then the view of the checked plan or why there is none.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The generation [`Worker::submit`] returned for the job.
    pub generation: u64,
    /// The view of the plan (or of its motion before the verdict), or why there is none: the
    /// job's or the planner's error as it displays (`file:line: key: message`).
    pub result: Result<PlanView, String>,
}

/// What the UI thread and the worker thread share, behind one mutex.
#[derive(Debug, Default)]
struct Shared {
    /// The newest submitted generation.
    latest: u64,
    /// The job waiting to be planned (only the newest is kept).
    pending: Option<(u64, Job)>,
    /// The generation being planned, and its cancel flag.
    running: Option<(u64, Arc<AtomicBool>)>,
    /// The newest finished outcome not yet returned.
    finished: Option<Outcome>,
    /// The motion of the plan running before its verification, not yet returned.
    preview: Option<Outcome>,
    /// Progress of the plan running.
    progress: Option<Progress>,
    /// The worker is to end.
    quit: bool,
}

#[derive(Debug, Default)]
struct Channel {
    shared: Mutex<Shared>,
    /// Signalled when a job is submitted or the worker is to end (the worker thread waits).
    job: Condvar,
    /// Signalled when an outcome is ready (for [`Worker::wait`]).
    done: Condvar,
}

impl Channel {
    /// The shared state; a panic on the other thread while it held the lock does not make
    /// the state unusable (every update leaves it consistent).
    fn lock(&self) -> MutexGuard<'_, Shared> {
        self.shared.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// A thread that plans jobs for one robot; planning never blocks the thread that owns the
/// worker (see the module docs). Dropping it cancels the plan running and joins the thread.
#[derive(Debug)]
pub struct Worker {
    channel: Arc<Channel>,
    thread: Option<JoinHandle<()>>,
}

impl Worker {
    /// Start the worker thread for `robot` with the default [`WorkerOptions`].
    pub fn spawn(robot: Arc<RuntimeRobot>) -> Worker {
        Worker::with_options(robot, WorkerOptions::default())
    }

    /// Start the worker thread for `robot`.
    pub fn with_options(robot: Arc<RuntimeRobot>, options: WorkerOptions) -> Worker {
        let channel = Arc::new(Channel::default());
        let thread_channel = Arc::clone(&channel);
        let options = WorkerOptions {
            points: options.points.max(2),
            ..options
        };
        let thread = std::thread::Builder::new()
            .name("trajtui-planner".to_string())
            .spawn(move || run(&thread_channel, &robot, options));
        match thread {
            Ok(handle) => Worker {
                channel,
                thread: Some(handle),
            },
            Err(e) => {
                // No thread: every job is answered with the reason at once.
                let worker = Worker {
                    channel,
                    thread: None,
                };
                worker.channel.lock().finished = Some(Outcome {
                    generation: 0,
                    result: Err(format!("cannot start the planning thread: {e}")),
                });
                worker
            }
        }
    }

    /// Plan `job` (for the worker's robot), cancelling the plan running and dropping any job
    /// still waiting. Returns the job's generation, one more than the last.
    pub fn submit(&mut self, job: Job) -> u64 {
        let mut shared = self.channel.lock();
        shared.latest += 1;
        let generation = shared.latest;
        if let Some((_, cancel)) = &shared.running {
            cancel.store(true, Ordering::Relaxed);
        }
        if self.thread.is_none() {
            shared.finished = Some(Outcome {
                generation,
                result: Err("the planning thread could not be started".to_string()),
            });
            return generation;
        }
        shared.pending = Some((generation, job));
        drop(shared);
        self.channel.job.notify_all();
        generation
    }

    /// The newest outcome not yet returned, without waiting (`None`: nothing new): a finished
    /// plan, else the preview of the one running (its view not `checked`).
    pub fn poll(&mut self) -> Option<Outcome> {
        let mut shared = self.channel.lock();
        shared.finished.take().or_else(|| shared.preview.take())
    }

    /// Wait up to `timeout` for an outcome (for tests and headless use; the UI polls).
    pub fn wait(&mut self, timeout: Duration) -> Option<Outcome> {
        let deadline = Instant::now() + timeout;
        let mut shared = self.channel.lock();
        loop {
            if let Some(outcome) = shared.finished.take().or_else(|| shared.preview.take()) {
                return Some(outcome);
            }
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return None;
            }
            shared = match self.channel.done.wait_timeout(shared, left) {
                Ok((guard, _)) => guard,
                Err(e) => e.into_inner().0,
            };
        }
    }

    /// Progress of the plan running (a job waiting to start counts as planning at 0); `None`
    /// when idle.
    pub fn progress(&self) -> Option<Progress> {
        let shared = self.channel.lock();
        match (&shared.running, &shared.pending) {
            (Some(_), _) => shared.progress.or(Some(Progress {
                stage: Stage::Planning,
                fraction: 0.0,
                best: None,
            })),
            (None, Some(_)) => Some(Progress {
                stage: Stage::Planning,
                fraction: 0.0,
                best: None,
            }),
            (None, None) => None,
        }
    }

    /// Whether a job is being planned or waiting to be.
    pub fn busy(&self) -> bool {
        let shared = self.channel.lock();
        shared.running.is_some() || shared.pending.is_some()
    }

    /// The generation being planned now (`None`: idle, or a job waiting to start).
    pub fn running(&self) -> Option<u64> {
        self.channel.lock().running.as_ref().map(|(g, _)| *g)
    }

    /// The newest generation submitted (0 before the first submit).
    pub fn generation(&self) -> u64 {
        self.channel.lock().latest
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        {
            let mut shared = self.channel.lock();
            shared.quit = true;
            shared.pending = None;
            if let Some((_, cancel)) = &shared.running {
                cancel.store(true, Ordering::Relaxed);
            }
        }
        self.channel.job.notify_all();
        if let Some(thread) = self.thread.take() {
            // A panic on the worker thread has been reported there already.
            let _ = thread.join();
        }
    }
}

/// The worker thread: wait for a job, plan it, publish the outcome if it is still the newest.
fn run(channel: &Arc<Channel>, robot: &Arc<RuntimeRobot>, options: WorkerOptions) {
    loop {
        let (generation, job, cancel) = {
            let mut shared = channel.lock();
            loop {
                if shared.quit {
                    return;
                }
                if let Some((generation, job)) = shared.pending.take() {
                    let cancel = Arc::new(AtomicBool::new(false));
                    shared.running = Some((generation, Arc::clone(&cancel)));
                    shared.progress = Some(Progress {
                        stage: Stage::Planning,
                        fraction: 0.0,
                        best: None,
                    });
                    break (generation, job, cancel);
                }
                shared = match channel.job.wait(shared) {
                    Ok(guard) => guard,
                    Err(e) => e.into_inner(),
                };
            }
        };
        let result = plan_view(channel, robot, job, generation, cancel, options);
        let mut shared = channel.lock();
        shared.running = None;
        shared.progress = None;
        shared.preview = None;
        // Older generations are discarded: a newer job is waiting or was submitted.
        if generation == shared.latest && !shared.quit {
            shared.finished = Some(Outcome { generation, result });
            drop(shared);
            channel.done.notify_all();
        }
    }
}

/// Validate and plan `job`, and build its view; a panic of the planner is an error too. The
/// motion before its verification is published as a preview outcome (its view's `checked`
/// is `false`) while it is the newest generation.
fn plan_view(
    channel: &Arc<Channel>,
    robot: &Arc<RuntimeRobot>,
    mut job: Job,
    generation: u64,
    cancel: Arc<AtomicBool>,
    worker: WorkerOptions,
) -> Result<PlanView, String> {
    job.validate(robot.as_ref()).map_err(|e| e.to_string())?;
    let job_rate = job.sample_rate;
    if let Some(wanted) = worker.preview_rate {
        job.sample_rate = preview_rate(&job, robot, wanted);
    }
    let preview = (job.sample_rate < job_rate).then_some(job.sample_rate);
    let progress = Arc::clone(channel);
    let (previews, preview_job, preview_robot) =
        (Arc::clone(channel), job.clone(), Arc::clone(robot));
    let options = PlanOptions {
        cancel: Some(cancel),
        progress: Some(Arc::new(move |p: Progress| {
            progress.lock().progress = Some(p);
        })),
        preview: Some(Arc::new(move |p: Preview| {
            let view = PlanView {
                preview,
                ..PlanView::from_preview(&p, &preview_job, &preview_robot)
            };
            let mut shared = previews.lock();
            if shared.latest == generation && !shared.quit {
                shared.preview = Some(Outcome {
                    generation,
                    result: Ok(view),
                });
                drop(shared);
                previews.done.notify_all();
            }
        })),
        preview_points: worker.points,
        ..PlanOptions::default()
    };
    let robot: &RuntimeRobot = robot;
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        trajgen::plan::plan(&job, robot, &options)
            .map(|plan| PlanView {
                preview,
                ..PlanView::from_plan(&plan, &job, robot, worker.points)
            })
            .map_err(|e| e.to_string())
    }));
    outcome.unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown cause".to_string());
        Err(format!("the planner failed unexpectedly: {what}"))
    })
}

/// The sampled profiles of a plan, decimated for plots: every vector has one entry per kept
/// sample, in time order, the first at `t = 0` and the last at the motion's end.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Per joint: `(t, q)`.
    pub q: Vec<Vec<(f64, f64)>>,
    /// Per joint: `(t, q̇)`.
    pub qd: Vec<Vec<(f64, f64)>>,
    /// Per joint: `(t, q̈)`.
    pub qdd: Vec<Vec<(f64, f64)>>,
    /// Per joint: `(t, q⃛)`.
    pub qddd: Vec<Vec<(f64, f64)>>,
    /// `(t, |ẋyz|)`: the speed of the tool point, m/s (from the Jacobian, not differences).
    pub speed: Vec<(f64, f64)>,
    /// The tool point `[x, y, z]`, m.
    pub xyz: Vec<[f64; 3]>,
}

impl Series {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// The smallest ratio that binds: half the last digit the margins show (`0.000` is not
/// marked binding).
pub const BINDING_FLOOR: f64 = 5e-4;

/// How close one joint or task axis came to its limits.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Margin {
    /// The joint (`q1`) or task axis (`x`, `|xyz|` for a magnitude limit), as the checker
    /// names it.
    pub name: String,
    /// Peak |value| / limit of velocity, acceleration and jerk (`None`: not limited).
    pub ratio: [Option<f64>; 3],
    /// The binding order (0 velocity, 1 acceleration, 2 jerk): the largest ratio, when it is
    /// at least [`BINDING_FLOOR`] (an axis that does not move, or moves by rounding noise,
    /// binds nothing).
    pub binding: Option<usize>,
    /// Time of the binding order's worst sample, s.
    pub worst_time: Option<f64>,
    /// A ratio above `1 + ratio_tolerance` of the checker.
    pub violated: bool,
}

impl Margin {
    /// The margin of one checker axis report (`tolerance`: the checker's ratio tolerance).
    pub fn from_axis(axis: &AxisReport, tolerance: f64) -> Margin {
        let peaks: [Option<&Peak>; 3] = [
            axis.velocity.as_ref(),
            axis.acceleration.as_ref(),
            axis.jerk.as_ref(),
        ];
        let ratio = peaks.map(|p| p.map(|p| p.ratio));
        let binding = (0..3)
            .filter_map(|k| ratio[k].filter(|r| !r.is_nan()).map(|r| (k, r)))
            .filter(|(_, r)| *r >= BINDING_FLOOR)
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(k, _)| k);
        Margin {
            name: axis.name.clone(),
            ratio,
            binding,
            worst_time: binding.and_then(|k| peaks[k]).map(|p| p.time),
            violated: ratio
                .iter()
                .flatten()
                .any(|&r| r.is_nan() || r > 1.0 + tolerance),
        }
    }
}

/// The curves of a path-constrained plan, over the path parameter `s ∈ [0, 1]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PcmCurves {
    /// The knots' path parameters.
    pub s: Vec<f64>,
    /// The maximum velocity curve, `(s, ṡ = √x_max)` per knot, 1/s.
    pub max_velocity: Vec<(f64, f64)>,
    /// The acceleration-limited optimum on the knots (the estimate's motion), `(s, ṡ)` per
    /// knot.
    pub limited: Vec<(f64, f64)>,
    /// The planned motion, `(s(t), ṡ(t))` at the series' sample times.
    pub motion: Vec<(f64, f64)>,
    /// The acceleration-limited estimate of the duration (on `N` knot intervals), s: not a
    /// bound on the motion (`trajgen::pcm::reachability`).
    pub estimate: f64,
    /// The estimate on `2N` intervals, s.
    pub refined_estimate: f64,
    /// The jerk-limited method.
    pub method: String,
}

/// Everything the screen shows of one plan: owned, `Send`, built on the worker thread.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlanView {
    /// The planner (`ptp`, `lswb`, `pcm`).
    pub planner: String,
    /// Motion time, s.
    pub duration: f64,
    /// Planning time (trajectory, evaluation and check; of a preview, the planning so far), ms.
    pub compute_ms: f64,
    /// The verdict and the margins are the independent check's; `false` for the motion before
    /// its verification (a preview: no verdict, no margins yet).
    pub checked: bool,
    /// The independent check accepted every verification row.
    pub feasible: bool,
    /// `"feasible"`, or the check report's verdict naming the worst violation.
    pub verdict: String,
    /// The planner's notes, and any problem sampling the plots.
    pub notes: Vec<String>,
    /// Joint names, in chain order, shortened for columns and legends
    /// ([`fields::joint_names`](super::document::fields::joint_names)).
    pub joint_names: Vec<String>,
    /// Joint units: `"rad"` (revolute) or `"m"` (prismatic).
    pub joint_units: Vec<&'static str>,
    /// The decimated profiles.
    pub series: Series,
    /// Per joint: the velocity, acceleration and jerk limit the job plans with.
    pub joint_limits: Vec<[Option<f64>; 3]>,
    /// Per joint: the position range.
    pub position_limits: Vec<Option<[f64; 2]>>,
    /// The limit of the tool speed `|ẋyz|` when the job limits the magnitude (`norm = true`);
    /// per-axis limits do not bound the magnitude and give `None`.
    pub speed_limit: Option<f64>,
    /// One per joint, then one per limited task axis.
    pub margins: Vec<Margin>,
    /// The job's waypoints as tool points (joint waypoints through forward kinematics), m.
    pub waypoints: Vec<[f64; 3]>,
    /// Their blend radii, m (rad or m per joint for joint-space jobs).
    pub blends: Vec<f64>,
    /// The job's I/O events: name and time, s.
    pub events: Vec<(String, f64)>,
    /// Path-constrained plans: the curves over `s`.
    pub pcm: Option<PcmCurves>,
    /// The sample rate (Hz) the job was planned and verified at, when the worker planned a
    /// preview below the job's own rate ([`WorkerOptions::preview_rate`]).
    pub preview: Option<f64>,
}

/// What a [`PlanView`] is built from: a verified plan, or a preview of its motion.
struct Parts<'a> {
    planner: PlannerKind,
    duration: f64,
    compute_ms: f64,
    /// The check of the verification rows (`None` for a preview).
    report: Option<&'a CheckReport>,
    notes: Vec<String>,
    /// The samples for the plots, at most the view's points.
    samples: Option<&'a Samples>,
    events: &'a [EventTime],
    /// A `pcm` job's report, with the motion whose time law it ended with (a preview has the
    /// constant-bounds profile's).
    pcm: Option<(&'a PcmReport, Option<&'a Motion<'a, RuntimeRobot>>)>,
}

/// `len` indices into `0..total`, evenly spread, the first 0 and the last `total - 1`.
fn spread(total: usize, points: usize) -> Vec<usize> {
    if total <= points {
        return (0..total).collect();
    }
    let points = points.max(2);
    let last = (total - 1) as f64;
    let mut out: Vec<usize> = (0..points)
        .map(|i| ((i as f64) * last / ((points - 1) as f64)).round() as usize)
        .collect();
    out.dedup();
    out
}

impl PlanView {
    /// The view of `plan` of `job` for `robot`, its series decimated to at most `points`
    /// samples (at least 2) evenly in time: the plan's kept samples where it kept them, else
    /// the motion sampled at those times.
    pub fn from_plan(
        plan: &Plan<'_, RuntimeRobot>,
        job: &Job,
        robot: &RuntimeRobot,
        points: usize,
    ) -> PlanView {
        let points = points.max(2);
        let mut notes = plan.notes.clone();
        let decimated;
        let samples: Option<&Samples> = match plan.samples() {
            Some(s) if s.len() <= points => Some(s),
            Some(s) => {
                let mut d = Samples::empty(s.dof(), s.task());
                d.append(s, spread(s.len(), points).into_iter());
                decimated = d;
                Some(&decimated)
            }
            None => {
                let times: Vec<f64> = (0..points)
                    .map(|i| plan.duration * i as f64 / (points - 1) as f64)
                    .collect();
                match sample_at(&plan.motion, robot, times) {
                    Ok(s) => {
                        decimated = s;
                        Some(&decimated)
                    }
                    Err(e) => {
                        notes.push(format!(
                            "the motion could not be sampled for the plots: {e}"
                        ));
                        None
                    }
                }
            }
        };
        PlanView::build(
            Parts {
                planner: plan.planner,
                duration: plan.duration,
                compute_ms: plan.compute_ms,
                report: Some(&plan.report),
                notes,
                samples,
                events: &plan.events,
                pcm: plan.pcm.as_ref().map(|r| (r, Some(&plan.motion))),
            },
            job,
            robot,
        )
    }

    /// The view of the motion of `job` before its verification (`checked` is `false`: no
    /// verdict, no margins yet), from the planner's [`Preview`].
    pub fn from_preview(preview: &Preview, job: &Job, robot: &RuntimeRobot) -> PlanView {
        PlanView::build(
            Parts {
                planner: preview.planner,
                duration: preview.duration,
                compute_ms: preview.planning_ms,
                report: None,
                notes: preview.notes.clone(),
                samples: Some(&preview.samples),
                events: &preview.events,
                pcm: preview.pcm.as_ref().map(|r| (r, None)),
            },
            job,
            robot,
        )
    }

    fn build(parts: Parts<'_>, job: &Job, robot: &RuntimeRobot) -> PlanView {
        let n = robot.dof();
        let series = parts
            .samples
            .map_or_else(Series::default, |s| series(s, robot));
        let limits = job.limits(robot);
        let joint_limits = (0..n)
            .map(|j| {
                limits
                    .joint
                    .get(j)
                    .map_or([None; 3], |l| [l.velocity, l.acceleration, l.jerk])
            })
            .collect();
        let speed_limit = limits
            .cartesian
            .as_ref()
            .filter(|c| c.norm)
            .and_then(|c| c.velocity.as_ref()?.first().copied());
        let tolerance = CheckOptions::default().ratio_tolerance;
        let joint_names = super::document::fields::joint_names(robot);
        let margins = parts.report.map_or_else(Vec::new, |report| {
            // The joints by the robot's names (the checker says q1, q2, ...).
            report
                .joints
                .iter()
                .enumerate()
                .map(|(j, a)| {
                    let mut m = Margin::from_axis(a, tolerance);
                    if let Some(name) = joint_names.get(j) {
                        m.name.clone_from(name);
                    }
                    m
                })
                .chain(
                    report
                        .axes
                        .iter()
                        .filter(|a| {
                            a.velocity.is_some() || a.acceleration.is_some() || a.jerk.is_some()
                        })
                        .map(|a| Margin::from_axis(a, tolerance)),
                )
                .collect()
        });
        let mut d = TaskDerivatives::for_robot(robot, 0);
        let waypoints = job
            .waypoints
            .iter()
            .filter_map(|w| match &w.target {
                Target::Joints(q) if q.len() == n => {
                    robot.evaluate(q, &mut d);
                    let v = d.value();
                    Some([v[0], v[1], v[2]])
                }
                target => target.cartesian(),
            })
            .collect();
        let blends = job.waypoints.iter().map(|w| w.blend).collect();
        let pcm = parts
            .pcm
            .map(|(report, motion)| pcm_curves(report, motion, &series));
        let feasible = parts.report.is_some_and(|r| r.feasible);
        PlanView {
            planner: parts.planner.as_str().to_string(),
            duration: parts.duration,
            compute_ms: parts.compute_ms,
            checked: parts.report.is_some(),
            feasible,
            verdict: match parts.report {
                Some(r) if !r.feasible => r.to_string(),
                Some(_) => "feasible".to_string(),
                None => "not checked yet".to_string(),
            },
            notes: parts.notes,
            joint_names,
            joint_units: robot
                .description()
                .joints
                .iter()
                .map(|j| match j.kind {
                    JointKind::Revolute => "rad",
                    JointKind::Prismatic => "m",
                })
                .collect(),
            series,
            joint_limits,
            position_limits: robot.joint_limits().iter().map(|l| l.position).collect(),
            speed_limit,
            margins,
            waypoints,
            blends,
            events: parts
                .events
                .iter()
                .map(|e| (e.name.clone(), e.time))
                .collect(),
            pcm,
            preview: None,
        }
    }

    /// When the motion reaches each waypoint: per waypoint in order, the time of the sample
    /// nearest to it, searched forward from the previous waypoint's (a blend passes near its
    /// waypoint, not through it); empty without samples.
    pub fn waypoint_times(&self) -> Vec<f64> {
        let xyz = &self.series.xyz;
        let mut from = 0;
        let mut out = Vec::with_capacity(self.waypoints.len());
        for w in &self.waypoints {
            let distance = |p: &[f64; 3]| (0..3).map(|i| (p[i] - w[i]).powi(2)).sum::<f64>();
            let Some(k) =
                (from..xyz.len()).min_by(|&a, &b| distance(&xyz[a]).total_cmp(&distance(&xyz[b])))
            else {
                break;
            };
            out.push(self.series.t[k]);
            from = k;
        }
        out
    }

    /// The times the cursor jumps between (`[` `]`): the waypoints' ([`PlanView::waypoint_times`])
    /// and the events', in order, each once.
    pub fn marks(&self) -> Vec<f64> {
        let mut marks = self.waypoint_times();
        marks.extend(self.events.iter().map(|e| e.1).filter(|t| t.is_finite()));
        marks.sort_by(f64::total_cmp);
        marks.dedup_by(|a, b| (*a - *b).abs() <= 1e-9);
        marks
    }

    /// The index of the series sample nearest to `t` (0 for an empty series).
    pub fn index_at(&self, t: f64) -> usize {
        let times = &self.series.t;
        if times.is_empty() || t.is_nan() {
            return 0;
        }
        let i = times.partition_point(|&x| x < t);
        if i == 0 {
            return 0;
        }
        if i >= times.len() {
            return times.len() - 1;
        }
        if t - times[i - 1] <= times[i] - t {
            i - 1
        } else {
            i
        }
    }

    /// The state at the series sample nearest to `t`, as lines for a panel: the time, one line
    /// per joint (q, q̇, q̈, q⃛; the units under the titles), the tool point and its speed.
    pub fn state_text(&self, t: f64) -> Vec<String> {
        if self.series.is_empty() {
            return vec!["no samples".to_string()];
        }
        let k = self.index_at(t);
        let s = &self.series;
        let at = |v: &Vec<Vec<(f64, f64)>>, j: usize| v.get(j).and_then(|d| d.get(k)).map(|p| p.1);
        // Each column's unit under its title (rad, rad/s, rad/s², rad/s³; `rad|m` for a mix of
        // revolute and prismatic joints).
        let unit = match self.joint_units.first() {
            Some(u) if self.joint_units.iter().all(|v| v == u) => *u,
            Some(_) => "rad|m",
            None => "",
        };
        let mut lines = vec![
            format!("t {:.4} s of {:.4} s", s.t[k], self.duration),
            format!(
                "{:<8}{:>9}{:>10}{:>10}{:>10}",
                "joint", "q", "q'", "q''", "q'''"
            ),
            format!(
                "{:<8}{:>9}{:>10}{:>10}{:>10}",
                "",
                unit,
                format!("{unit}/s"),
                format!("{unit}/s²"),
                format!("{unit}/s³")
            ),
        ];
        let number = |v: Option<f64>| v.map_or_else(|| "—".to_string(), |v| format!("{v:.4}"));
        for (j, name) in self.joint_names.iter().enumerate() {
            lines.push(format!(
                "{:<8}{:>9}{:>10}{:>10}{:>10}",
                name,
                number(at(&s.q, j)),
                number(at(&s.qd, j)),
                number(at(&s.qdd, j)),
                number(at(&s.qddd, j)),
            ));
        }
        if let Some(p) = s.xyz.get(k) {
            lines.push(format!("x {:.4}  y {:.4}  z {:.4} m", p[0], p[1], p[2]));
        }
        if let Some((_, v)) = s.speed.get(k) {
            lines.push(format!("speed {v:.4} m/s"));
        }
        lines
    }
}

/// The series of (already decimated) samples, with the tool speed from the Jacobian.
fn series(samples: &Samples, robot: &RuntimeRobot) -> Series {
    let rows = samples.len();
    let n = samples.dof();
    let per_joint = || vec![Vec::with_capacity(rows); n];
    let mut out = Series {
        t: samples.times().to_vec(),
        q: per_joint(),
        qd: per_joint(),
        qdd: per_joint(),
        qddd: per_joint(),
        speed: Vec::with_capacity(rows),
        xyz: Vec::with_capacity(rows),
    };
    let mut d = TaskDerivatives::for_robot(robot, 1);
    let dof_matches = robot.dof() == n;
    for k in 0..rows {
        let t = samples.t(k);
        let (q, qd) = (samples.q(k), samples.qd(k));
        for j in 0..n {
            out.q[j].push((t, q[j]));
            out.qd[j].push((t, qd[j]));
            out.qdd[j].push((t, samples.qdd(k)[j]));
            out.qddd[j].push((t, samples.qddd(k)[j]));
        }
        let x = samples.x(k);
        out.xyz.push([x[0], x[1], x[2]]);
        let speed = if dof_matches {
            robot.evaluate(q, &mut d);
            (0..3)
                .map(|i| {
                    let v: f64 = (0..n).map(|j| d.jacobian(i, j) * qd[j]).sum();
                    v * v
                })
                .sum::<f64>()
                .sqrt()
        } else {
            f64::NAN
        };
        out.speed.push((t, speed));
    }
    out
}

/// The curves of a `pcm` plan: the knots' maximum velocity curve and acceleration-limited
/// profile as `ṡ`, and the motion's `ṡ(s)` at the series' times (from its time law, or
/// before the verification from the constant bounds' profile).
fn pcm_curves(
    report: &PcmReport,
    motion: Option<&Motion<'_, RuntimeRobot>>,
    series: &Series,
) -> PcmCurves {
    let limited = &report.acceleration_limited;
    let root = |x: f64| x.max(0.0).sqrt();
    let motion = match motion {
        Some(Motion::Pcm(traj)) => {
            let law = traj.motion().law();
            series
                .t
                .iter()
                .map(|&t| {
                    let p = law.at(t);
                    (p.s, p.sd)
                })
                .collect()
        }
        // Before the verification (a preview): the law is the constant bounds' profile.
        _ => {
            let profile = &report.bounds.profile;
            series
                .t
                .iter()
                .map(|&t| {
                    let st = profile.state_at(t);
                    (st.position, st.velocity)
                })
                .collect()
        }
    };
    PcmCurves {
        s: limited.s.clone(),
        max_velocity: limited
            .s
            .iter()
            .zip(&limited.max_velocity)
            .map(|(&s, &x)| (s, root(x)))
            .collect(),
        limited: limited
            .s
            .iter()
            .zip(&limited.x)
            .map(|(&s, &x)| (s, root(x)))
            .collect(),
        motion,
        estimate: limited.duration,
        refined_estimate: report.refined_duration,
        method: report.method.to_string(),
    }
}
