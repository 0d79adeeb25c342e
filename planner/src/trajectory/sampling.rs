//! Sampling a [`Trajectory`] at a fixed rate into [`Samples`].
//!
//! Sample `k` is taken at `t_k = k / rate` (computed as one correctly rounded division, so times
//! do not drift), for every `t_k` before the end, and the **last sample is exactly at
//! `t = duration`**. When the duration is not a whole number of periods the last interval is
//! shorter than a period; when it is a whole number of periods to within a relative `1e-9`, the
//! last regular sample is replaced by the one at `duration` (so no interval is vanishingly short).
//! A trajectory of duration 0 gives one sample at `t = 0`.

use std::collections::TryReserveError;

use thiserror::Error;

use crate::trajectory::{JointRows, JointState, TaskState, Trajectory, task_state};
use crate::{Kinematics, TaskDerivatives, TaskKind};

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
    /// The output buffers could not be allocated.
    #[error("cannot allocate {samples} samples: {source}")]
    Allocation {
        /// Samples requested.
        samples: usize,
        /// The allocator's error.
        source: TryReserveError,
    },
}

/// A sampled trajectory: times, joint states and task states, row-major per quantity.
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
    xd: Vec<f64>,
    xdd: Vec<f64>,
    xddd: Vec<f64>,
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

    /// Task velocity of sample `k`.
    pub fn xd(&self, k: usize) -> &[f64] {
        Self::row(&self.xd, self.task_dim(), k)
    }

    /// Task acceleration of sample `k`.
    pub fn xdd(&self, k: usize) -> &[f64] {
        Self::row(&self.xdd, self.task_dim(), k)
    }

    /// Task jerk of sample `k`.
    pub fn xddd(&self, k: usize) -> &[f64] {
        Self::row(&self.xddd, self.task_dim(), k)
    }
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

/// Sample times for `duration` at `rate` Hz (see the module documentation).
pub fn sample_times(duration: f64, rate: f64) -> Result<Vec<f64>, SampleError> {
    let count = intervals(duration, rate)?;
    let mut t = Vec::new();
    t.try_reserve_exact(count + 1)
        .map_err(|source| SampleError::Allocation {
            samples: count + 1,
            source,
        })?;
    t.extend((0..count).map(|k| k as f64 / rate));
    t.push(duration);
    Ok(t)
}

/// Sample `traj` at `rate` Hz (e.g. [`DEFAULT_SAMPLE_RATE`]): joint states and, through `kin`,
/// task states (see [`task_state`]), with the last sample exactly at the end.
///
/// Allocates the output once; nothing per sample.
pub fn sample<T, K>(traj: &T, kin: &K, rate: f64) -> Result<Samples, SampleError>
where
    T: Trajectory + ?Sized,
    K: Kinematics + ?Sized,
{
    let n = traj.dof();
    if n != kin.dof() {
        return Err(SampleError::DofMismatch {
            trajectory: n,
            robot: kin.dof(),
        });
    }
    let t = sample_times(traj.duration(), rate)?;
    let rows = t.len();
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
        xd: alloc(m)?,
        xdd: alloc(m)?,
        xddd: alloc(m)?,
        t,
    };
    traj.joint_states(
        &out.t,
        &mut JointRows {
            q: &mut out.q,
            qd: &mut out.qd,
            qdd: &mut out.qdd,
            qddd: &mut out.qddd,
        },
    );
    let mut js = JointState::new(n);
    let mut ts = TaskState::new(m);
    let mut scratch = TaskDerivatives::for_robot(kin, 3);
    for k in 0..rows {
        let (jr, tr) = (k * n..(k + 1) * n, k * m..(k + 1) * m);
        js.q.copy_from_slice(&out.q[jr.clone()]);
        js.qd.copy_from_slice(&out.qd[jr.clone()]);
        js.qdd.copy_from_slice(&out.qdd[jr.clone()]);
        js.qddd.copy_from_slice(&out.qddd[jr]);
        task_state(kin, &js, &mut scratch, &mut ts);
        out.x[tr.clone()].copy_from_slice(&ts.x);
        out.xd[tr.clone()].copy_from_slice(&ts.xd);
        out.xdd[tr.clone()].copy_from_slice(&ts.xdd);
        out.xddd[tr].copy_from_slice(&ts.xddd);
    }
    Ok(out)
}
