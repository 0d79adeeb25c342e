//! Sampling a [`Trajectory`] at a fixed rate into [`Samples`].
//!
//! Sample `k` is taken at `t_k = k / rate` (computed as one correctly rounded division, so times
//! do not drift), for every `t_k` before the end, and the **last sample is exactly at
//! `t = duration`**. When the duration is not a whole number of periods the last interval is
//! shorter than a period; when it is a whole number of periods to within a relative `1e-9`, the
//! last regular sample is replaced by the one at `duration` (so no interval is vanishingly short).
//! A trajectory of duration 0 gives one sample at `t = 0`.
//!
//! Each sample holds the joint state (`q`, `q̇`, `q̈`, `q⃛`) and the task position `x(q)` (the
//! robot's task vector by forward kinematics, what the CSV and the checker take). Task velocity,
//! acceleration and jerk are computed on request ([`task_derivatives`]): they cost a third-order
//! kinematics evaluation per sample.
//!
//! Samples are evaluated in blocks of [`BLOCK`] rows on every core (rayon), each worker with its
//! own trajectory scratch; every value depends on its time alone, so the result is bit for bit
//! the same on any number of threads.

use std::collections::TryReserveError;

use rayon::prelude::*;
use thiserror::Error;

use crate::trajectory::{JointRows, JointState, MotionError, TaskState, Trajectory, task_state};
use crate::{Kinematics, TaskDerivatives, TaskKind};

/// Rows evaluated together by one worker.
pub const BLOCK: usize = 256;

/// The thesis's setpoint rate, Hz.
pub const DEFAULT_SAMPLE_RATE: f64 = 2000.0;

/// Largest number of samples (rows) [`sample`] produces.
pub const MAX_SAMPLES: usize = 50_000_000;

/// Why a trajectory could not be sampled.
#[derive(Debug, Error)]
pub enum SampleError {
    /// The rate is not finite and positive.
    #[error("sample rate must be a finite number > 0 Hz, got {0}")]
    InvalidRate(f64),
    /// The trajectory's duration is not finite and non-negative.
    #[error("trajectory duration must be finite and >= 0 s, got {0}")]
    InvalidDuration(f64),
    /// Too many samples.
    #[error(
        "{duration} s at {rate} Hz needs {samples} samples, more than the maximum {max}",
        max = MAX_SAMPLES
    )]
    TooManySamples {
        /// Duration, s.
        duration: f64,
        /// Rate, Hz.
        rate: f64,
        /// Samples needed (saturated).
        samples: f64,
    },
    /// Trajectory and robot disagree on the number of joints.
    #[error("the trajectory has {trajectory} joints, the robot {robot}")]
    DofMismatch {
        /// Joints of the trajectory.
        trajectory: usize,
        /// Joints of the robot.
        robot: usize,
    },
    /// The trajectory could not be evaluated at a sample time.
    #[error("at sample t = {t} s: {source}")]
    Eval {
        /// The sample time, s.
        t: f64,
        /// Why.
        source: Box<MotionError>,
    },
    /// The output buffers could not be allocated.
    #[error("cannot allocate {samples} samples: {source}")]
    Allocation {
        /// Samples requested.
        samples: usize,
        /// The allocator's error.
        source: TryReserveError,
    },
}

/// A sampled trajectory: times, joint states and task positions, row-major per quantity.
///
/// For sample `k`, `q(k)` is the slice of its `dof()` joint positions, `x(k)` of its
/// `task_dim()` task coordinates, and so on.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    dof: usize,
    task: TaskKind,
    t: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    qddd: Vec<f64>,
    x: Vec<f64>,
}

impl Samples {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// `true` if there are no samples (never the case for the output of [`sample`]).
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The task kind of the robot sampled.
    pub fn task(&self) -> TaskKind {
        self.task
    }

    /// Number of task coordinates m.
    pub fn task_dim(&self) -> usize {
        self.task.dim()
    }

    /// Sample times, s.
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// Time of sample `k`.
    pub fn t(&self, k: usize) -> f64 {
        self.t[k]
    }

    fn row(data: &[f64], width: usize, k: usize) -> &[f64] {
        &data[k * width..(k + 1) * width]
    }

    /// Joint positions of sample `k`.
    pub fn q(&self, k: usize) -> &[f64] {
        Self::row(&self.q, self.dof, k)
    }

    /// Joint velocities of sample `k`.
    pub fn qd(&self, k: usize) -> &[f64] {
        Self::row(&self.qd, self.dof, k)
    }

    /// Joint accelerations of sample `k`.
    pub fn qdd(&self, k: usize) -> &[f64] {
        Self::row(&self.qdd, self.dof, k)
    }

    /// Joint jerks of sample `k`.
    pub fn qddd(&self, k: usize) -> &[f64] {
        Self::row(&self.qddd, self.dof, k)
    }

    /// Task coordinates of sample `k`.
    pub fn x(&self, k: usize) -> &[f64] {
        Self::row(&self.x, self.task_dim(), k)
    }

    /// An empty set of samples for `dof` joints and a `task` robot (to [`append`](Self::append)
    /// to).
    pub fn empty(dof: usize, task: TaskKind) -> Samples {
        Samples {
            dof,
            task,
            t: Vec::new(),
            q: Vec::new(),
            qd: Vec::new(),
            qdd: Vec::new(),
            qddd: Vec::new(),
            x: Vec::new(),
        }
    }

    /// Append the rows `rows` of `other` (same robot), in the order given.
    ///
    /// # Panics
    /// If `other` has another number of joints or task kind, or a row is out of range.
    pub fn append(&mut self, other: &Samples, rows: impl Iterator<Item = usize>) {
        assert!(
            other.dof == self.dof && other.task == self.task,
            "samples of another robot"
        );
        for k in rows {
            self.t.push(other.t[k]);
            self.q.extend_from_slice(other.q(k));
            self.qd.extend_from_slice(other.qd(k));
            self.qdd.extend_from_slice(other.qdd(k));
            self.qddd.extend_from_slice(other.qddd(k));
            self.x.extend_from_slice(other.x(k));
        }
    }

    /// Row `k` in the CSV layout of SPEC.md §4: `t`, `q`, `q̇`, `q̈`, `q⃛`, task position, into
    /// `out` (cleared first).
    pub fn row_into(&self, k: usize, out: &mut Vec<f64>) {
        out.clear();
        out.push(self.t[k]);
        out.extend_from_slice(self.q(k));
        out.extend_from_slice(self.qd(k));
        out.extend_from_slice(self.qdd(k));
        out.extend_from_slice(self.qddd(k));
        out.extend_from_slice(self.x(k));
    }

    /// The task coordinates of sample `k`, to write.
    pub(crate) fn x_mut(&mut self, k: usize) -> &mut [f64] {
        let m = self.task_dim();
        &mut self.x[k * m..(k + 1) * m]
    }

    /// The joint state of sample `k` into `out`.
    pub fn joint_state(&self, k: usize, out: &mut JointState) {
        out.q.copy_from_slice(self.q(k));
        out.qd.copy_from_slice(self.qd(k));
        out.qdd.copy_from_slice(self.qdd(k));
        out.qddd.copy_from_slice(self.qddd(k));
    }
}

/// Task velocity, acceleration and jerk at every sample, row-major (`m` per sample).
#[derive(Debug, Clone, PartialEq)]
pub struct TaskDerivativeSamples {
    dim: usize,
    xd: Vec<f64>,
    xdd: Vec<f64>,
    xddd: Vec<f64>,
}

impl TaskDerivativeSamples {
    /// Task velocity of sample `k`.
    pub fn xd(&self, k: usize) -> &[f64] {
        &self.xd[k * self.dim..(k + 1) * self.dim]
    }

    /// Task acceleration of sample `k`.
    pub fn xdd(&self, k: usize) -> &[f64] {
        &self.xdd[k * self.dim..(k + 1) * self.dim]
    }

    /// Task jerk of sample `k`.
    pub fn xddd(&self, k: usize) -> &[f64] {
        &self.xddd[k * self.dim..(k + 1) * self.dim]
    }
}

/// Task velocity, acceleration and jerk of `samples` through `kin` ([`task_state`]: the
/// Jacobian and the second and third derivative tensors at each sample, never differences).
///
/// # Panics
/// If `kin` has another number of joints or task kind than the samples.
pub fn task_derivatives<K: Kinematics + ?Sized>(
    samples: &Samples,
    kin: &K,
) -> TaskDerivativeSamples {
    assert!(
        kin.dof() == samples.dof() && kin.task() == samples.task(),
        "task_derivatives: samples of another robot"
    );
    let (n, m) = (samples.dof(), samples.task_dim());
    let rows = samples.len();
    let mut out = TaskDerivativeSamples {
        dim: m,
        xd: vec![0.0; rows * m],
        xdd: vec![0.0; rows * m],
        xddd: vec![0.0; rows * m],
    };
    let mut js = JointState::new(n);
    let mut ts = TaskState::new(m);
    let mut scratch = TaskDerivatives::for_robot(kin, 3);
    for k in 0..rows {
        samples.joint_state(k, &mut js);
        task_state(kin, &js, &mut scratch, &mut ts);
        let r = k * m..(k + 1) * m;
        out.xd[r.clone()].copy_from_slice(&ts.xd);
        out.xdd[r.clone()].copy_from_slice(&ts.xdd);
        out.xddd[r].copy_from_slice(&ts.xddd);
    }
    out
}

/// Number of samples and whether the last regular sample is replaced by `duration`, see the
/// module documentation. Returns the number of intervals (samples − 1).
fn intervals(duration: f64, rate: f64) -> Result<usize, SampleError> {
    if !(rate.is_finite() && rate > 0.0) {
        return Err(SampleError::InvalidRate(rate));
    }
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(SampleError::InvalidDuration(duration));
    }
    let periods = duration * rate;
    let too_many = |samples: f64| SampleError::TooManySamples {
        duration,
        rate,
        samples,
    };
    if !periods.is_finite() || periods >= MAX_SAMPLES as f64 {
        return Err(too_many(periods.ceil() + 1.0));
    }
    let nearest = periods.round();
    let count = if (periods - nearest).abs() <= 1e-9 * nearest.max(1.0) {
        nearest
    } else {
        periods.ceil()
    };
    // `count` is a whole number in [0, MAX_SAMPLES], so the conversion is exact.
    let count = count as usize;
    if count + 1 > MAX_SAMPLES {
        return Err(too_many((count + 1) as f64));
    }
    Ok(count)
}

/// The uniform sample grid of a trajectory: `count` samples, the last exactly at the end (see
/// the module documentation). Times are computed, never stored, so a sampler can stream.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleGrid {
    rate: f64,
    duration: f64,
    intervals: usize,
}

impl SampleGrid {
    /// The grid of `duration` seconds at `rate` Hz.
    ///
    /// # Errors
    /// [`SampleError`] for a rate or duration out of range, or more than [`MAX_SAMPLES`]
    /// samples.
    pub fn new(duration: f64, rate: f64) -> Result<SampleGrid, SampleError> {
        Ok(SampleGrid {
            rate,
            duration,
            intervals: intervals(duration, rate)?,
        })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.intervals + 1
    }

    /// Never empty: a grid has at least the sample at `t = 0`.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Time of sample `k` (`k < len()`).
    pub fn time(&self, k: usize) -> f64 {
        if k >= self.intervals {
            self.duration
        } else {
            k as f64 / self.rate
        }
    }

    /// The sample rate, Hz.
    pub fn rate(&self) -> f64 {
        self.rate
    }
}

/// Sample times for `duration` at `rate` Hz (see the module documentation).
pub fn sample_times(duration: f64, rate: f64) -> Result<Vec<f64>, SampleError> {
    let grid = SampleGrid::new(duration, rate)?;
    let mut t = Vec::new();
    t.try_reserve_exact(grid.len())
        .map_err(|source| SampleError::Allocation {
            samples: grid.len(),
            source,
        })?;
    t.extend((0..grid.len()).map(|k| grid.time(k)));
    Ok(t)
}

/// Sample `traj` at `rate` Hz (e.g. [`DEFAULT_SAMPLE_RATE`]): joint states and, through `kin`,
/// task positions, with the last sample exactly at the end.
///
/// # Errors
/// [`SampleError`] for a bad rate or duration, a grid too large, or a trajectory that cannot
/// be evaluated at a sample time ([`SampleError::Eval`], the earliest such time).
pub fn sample<T, K>(traj: &T, kin: &K, rate: f64) -> Result<Samples, SampleError>
where
    T: Trajectory + Sync + ?Sized,
    K: Kinematics + ?Sized,
{
    let t = sample_times(traj.duration(), rate)?;
    sample_at(traj, kin, t)
}

/// Sample `traj` at the given `times` (any order; each row depends on its time alone).
///
/// # Errors
/// As [`sample`].
pub fn sample_at<T, K>(traj: &T, kin: &K, times: Vec<f64>) -> Result<Samples, SampleError>
where
    T: Trajectory + Sync + ?Sized,
    K: Kinematics + ?Sized,
{
    sample_rows(traj, kin, times, true)
}

/// [`sample_at`] with the joint states alone: the task positions are left at 0, for a caller
/// that computes them itself (the planner's verification, whose checker evaluates the forward
/// kinematics of every row anyway).
pub(crate) fn sample_joints_at<T, K>(
    traj: &T,
    kin: &K,
    times: Vec<f64>,
) -> Result<Samples, SampleError>
where
    T: Trajectory + Sync + ?Sized,
    K: Kinematics + ?Sized,
{
    sample_rows(traj, kin, times, false)
}

fn sample_rows<T, K>(
    traj: &T,
    kin: &K,
    times: Vec<f64>,
    with_task: bool,
) -> Result<Samples, SampleError>
where
    T: Trajectory + Sync + ?Sized,
    K: Kinematics + ?Sized,
{
    let n = traj.dof();
    if n != kin.dof() {
        return Err(SampleError::DofMismatch {
            trajectory: n,
            robot: kin.dof(),
        });
    }
    let rows = times.len();
    let task = kin.task();
    let m = task.dim();
    let alloc = |width: usize| -> Result<Vec<f64>, SampleError> {
        let mut v = Vec::new();
        let len = rows.saturating_mul(width).min(isize::MAX as usize);
        v.try_reserve_exact(len)
            .map_err(|source| SampleError::Allocation {
                samples: rows,
                source,
            })?;
        v.resize(len, 0.0);
        Ok(v)
    };
    let mut out = Samples {
        dof: n,
        task,
        q: alloc(n)?,
        qd: alloc(n)?,
        qdd: alloc(n)?,
        qddd: alloc(n)?,
        x: alloc(m)?,
        t: times,
    };
    let (bn, bm) = (BLOCK * n, BLOCK * m);
    let results: Vec<Result<(), SampleError>> = out
        .t
        .par_chunks(BLOCK)
        .zip(out.q.par_chunks_mut(bn.max(1)))
        .zip(out.qd.par_chunks_mut(bn.max(1)))
        .zip(out.qdd.par_chunks_mut(bn.max(1)))
        .zip(out.qddd.par_chunks_mut(bn.max(1)))
        .zip(out.x.par_chunks_mut(bm.max(1)))
        .map_init(
            || (traj.scratch(), TaskDerivatives::for_robot(kin, 0)),
            |(scratch, fk), (((((t, q), qd), qdd), qddd), x)| {
                let mut rows = JointRows { q, qd, qdd, qddd };
                traj.joint_states(t, scratch, &mut rows)
                    .map_err(|source| SampleError::Eval {
                        t: source.time(),
                        source: Box::new(source),
                    })?;
                if with_task {
                    for (k, xk) in x.chunks_mut(m).enumerate() {
                        kin.evaluate(&rows.q[k * n..(k + 1) * n], fk);
                        xk.copy_from_slice(fk.value());
                    }
                }
                Ok(())
            },
        )
        .collect();
    // The earliest block's error, whatever the threads did first.
    results.into_iter().collect::<Result<(), SampleError>>()?;
    Ok(out)
}
