//! The [`Trajectory`] every planner returns, and task-space quantities along it.
//!
//! A trajectory is a joint-space motion `q(t)` on `[0, duration]` with its first three time
//! derivatives. Task-space position, velocity, acceleration and jerk follow from the joint state
//! through the kinematic tensors (never by differencing), see [`task_state`]:
//!
//! * ẋ = J q̇
//! * ẍ = J q̈ + H(q̇, q̇)
//! * x⃛ = J q⃛ + 3 H(q̈, q̇) + T(q̇, q̇, q̇)
//!
//! where `H(a, b)ᵢ = Σⱼₖ Hᵢⱼₖ aⱼ bₖ` and `T(a, b, c)ᵢ = Σⱼₖₗ Tᵢⱼₖₗ aⱼ bₖ cₗ` run over the full
//! symmetric tensors.

mod along;
mod ik_trajectory;
pub(crate) mod knot_law;
mod motion;
mod sampling;
mod time_law;

pub use along::PathAlong;
pub use ik_trajectory::{
    DEFAULT_KNOT_INTERVALS, IkScratch, IkTrajectory, MotionError, POLISH_TOLERANCE,
};
pub use knot_law::{KnotLaw, KnotLawError};
pub use motion::TaskMotion;
pub(crate) use sampling::sample_joints_at;
pub use sampling::{
    BLOCK, DEFAULT_SAMPLE_RATE, MAX_SAMPLES, SampleError, SampleGrid, Samples,
    TaskDerivativeSamples, sample, sample_at, sample_times, task_derivatives,
};
pub use time_law::{PathTime, ProfileLaw, TimeLaw};

use crate::{Kinematics, TaskDerivatives};

/// Joint positions and their first three time derivatives at one instant.
///
/// Allocated once with [`JointState::new`] and overwritten by [`Trajectory::joint_state`].
#[derive(Debug, Clone, PartialEq)]
pub struct JointState {
    /// Joint positions q (rad or m).
    pub q: Vec<f64>,
    /// Joint velocities q̇.
    pub qd: Vec<f64>,
    /// Joint accelerations q̈.
    pub qdd: Vec<f64>,
    /// Joint jerks q⃛.
    pub qddd: Vec<f64>,
}

impl JointState {
    /// A zero state for `n` joints.
    pub fn new(n: usize) -> JointState {
        JointState {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            qddd: vec![0.0; n],
        }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.q.len()
    }
}

/// Task position and its first three time derivatives at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskState {
    /// Task vector x (position, then roll-pitch-yaw for pose tasks).
    pub x: Vec<f64>,
    /// Task velocity ẋ.
    pub xd: Vec<f64>,
    /// Task acceleration ẍ.
    pub xdd: Vec<f64>,
    /// Task jerk x⃛.
    pub xddd: Vec<f64>,
}

impl TaskState {
    /// A zero state for `m` task coordinates.
    pub fn new(m: usize) -> TaskState {
        TaskState {
            x: vec![0.0; m],
            xd: vec![0.0; m],
            xdd: vec![0.0; m],
            xddd: vec![0.0; m],
        }
    }

    /// Buffers sized for the task of `kin`.
    pub fn for_robot<K: Kinematics + ?Sized>(kin: &K) -> TaskState {
        TaskState::new(kin.task().dim())
    }

    /// Number of task coordinates.
    pub fn task_dim(&self) -> usize {
        self.x.len()
    }
}

/// A joint-space motion on `[0, duration]`, as every planner returns it.
///
/// The trajectory itself is immutable (Pinocchio's *model*); what an evaluation writes into is
/// its [`Scratch`](Trajectory::Scratch) (the *data*), allocated once with
/// [`scratch`](Trajectory::scratch) — one per thread, so a trajectory can be sampled on
/// several threads at once. The result of an evaluation depends on `t` alone, never on what
/// was evaluated before with the same scratch.
///
/// Evaluation outside the interval holds the boundary state: for `t < 0` (and NaN)
/// [`joint_state`](Trajectory::joint_state) gives the start state, for `t > duration` the end
/// state, including their velocity, acceleration and jerk at the boundary (which are zero for a
/// trajectory that starts and ends at rest).
pub trait Trajectory {
    /// Scratch memory of an evaluation (`()` for trajectories evaluated in closed form).
    type Scratch: Send;

    /// Duration in seconds (finite, ≥ 0).
    fn duration(&self) -> f64;

    /// Number of joints.
    fn dof(&self) -> usize;

    /// A new scratch for [`joint_state`](Trajectory::joint_state) (allocates).
    fn scratch(&self) -> Self::Scratch;

    /// Joint state at time `t` into `out` (sized with [`JointState::new`]`(self.dof())`).
    ///
    /// `t < 0` gives the start state, `t > duration` the end state (held).
    ///
    /// # Errors
    /// [`MotionError`] where a trajectory mapped through inverse kinematics cannot be
    /// evaluated (closed-form trajectories never fail); `out` is then unspecified.
    ///
    /// # Panics
    /// May panic if `out` was sized for another number of joints.
    fn joint_state(
        &self,
        t: f64,
        scratch: &mut Self::Scratch,
        out: &mut JointState,
    ) -> Result<(), MotionError>;

    /// [`joint_state`](Trajectory::joint_state) with a scratch of its own: a convenience for
    /// single evaluations (it allocates the scratch on every call; evaluate many times with one
    /// scratch instead).
    ///
    /// # Errors
    /// As [`joint_state`](Trajectory::joint_state).
    fn state(&self, t: f64, out: &mut JointState) -> Result<(), MotionError> {
        let mut scratch = self.scratch();
        self.joint_state(t, &mut scratch, out)
    }

    /// Joint states at every time of `times` into `out` (row `k` for `times[k]`).
    ///
    /// Bit for bit what [`joint_state`](Trajectory::joint_state) gives at each time; a
    /// trajectory may override it to walk its pieces once for non-decreasing times
    /// (a sampler's grid) instead of searching per time. The default calls
    /// `joint_state` per time.
    ///
    /// # Errors
    /// The first [`MotionError`] of an evaluation.
    ///
    /// # Panics
    /// If a buffer of `out` is not `times.len() · dof()` long.
    fn joint_states(
        &self,
        times: &[f64],
        scratch: &mut Self::Scratch,
        out: &mut JointRows<'_>,
    ) -> Result<(), MotionError> {
        joint_states_per_time(self, times, scratch, out)
    }

    /// Appends the times in `[0, duration]` where the motion changes phase (where a jerk may
    /// switch: the ends of every profile phase and of every piece), ascending. A verifier
    /// evaluates every phase at several points, however short it is.
    fn phase_times(&self, out: &mut Vec<f64>);
}

/// [`Trajectory::joint_states`] by one [`Trajectory::joint_state`] call per time (the
/// trait's default, also the fallback of overrides for times they cannot walk).
///
/// # Errors
/// The first [`MotionError`] of an evaluation.
///
/// # Panics
/// If a buffer of `out` is not `times.len() · traj.dof()` long.
pub fn joint_states_per_time<T: Trajectory + ?Sized>(
    traj: &T,
    times: &[f64],
    scratch: &mut T::Scratch,
    out: &mut JointRows<'_>,
) -> Result<(), MotionError> {
    let n = traj.dof();
    out.check(times.len(), n);
    let mut js = JointState::new(n);
    for (k, &t) in times.iter().enumerate() {
        traj.joint_state(t, scratch, &mut js)?;
        out.set_row(k, &js);
    }
    Ok(())
}

/// Sort the phase times appended to `out` from index `first` on and drop repeated ones (the
/// finishing step of a [`Trajectory::phase_times`] that gathers them unordered).
pub fn sort_phase_times(out: &mut Vec<f64>, first: usize) {
    out[first..].sort_by(f64::total_cmp);
    let mut kept = first;
    for i in first..out.len() {
        if kept == first || out[i] > out[kept - 1] {
            out[kept] = out[i];
            kept += 1;
        }
    }
    out.truncate(kept);
}

/// Row-major output of [`Trajectory::joint_states`]: sample `k`, joint `j` at index
/// `k · dof + j` of each buffer.
#[derive(Debug)]
pub struct JointRows<'a> {
    /// Joint positions.
    pub q: &'a mut [f64],
    /// Joint velocities.
    pub qd: &'a mut [f64],
    /// Joint accelerations.
    pub qdd: &'a mut [f64],
    /// Joint jerks.
    pub qddd: &'a mut [f64],
}

impl JointRows<'_> {
    /// Panics unless every buffer holds `rows · dof` values.
    pub fn check(&self, rows: usize, dof: usize) {
        let len = rows * dof;
        assert!(
            self.q.len() == len
                && self.qd.len() == len
                && self.qdd.len() == len
                && self.qddd.len() == len,
            "joint rows: buffers must hold {rows} × {dof} values"
        );
    }

    /// Copies `js` into row `k`.
    pub fn set_row(&mut self, k: usize, js: &JointState) {
        let n = js.dof();
        let r = k * n..(k + 1) * n;
        self.q[r.clone()].copy_from_slice(&js.q);
        self.qd[r.clone()].copy_from_slice(&js.qd);
        self.qdd[r.clone()].copy_from_slice(&js.qdd);
        self.qddd[r].copy_from_slice(&js.qddd);
    }
}

impl<T: Trajectory + ?Sized> Trajectory for &T {
    type Scratch = T::Scratch;
    fn duration(&self) -> f64 {
        (**self).duration()
    }
    fn dof(&self) -> usize {
        (**self).dof()
    }
    fn scratch(&self) -> T::Scratch {
        (**self).scratch()
    }
    fn joint_state(
        &self,
        t: f64,
        scratch: &mut T::Scratch,
        out: &mut JointState,
    ) -> Result<(), MotionError> {
        (**self).joint_state(t, scratch, out)
    }
    fn joint_states(
        &self,
        times: &[f64],
        scratch: &mut T::Scratch,
        out: &mut JointRows<'_>,
    ) -> Result<(), MotionError> {
        (**self).joint_states(times, scratch, out)
    }
    fn state(&self, t: f64, out: &mut JointState) -> Result<(), MotionError> {
        (**self).state(t, out)
    }
    fn phase_times(&self, out: &mut Vec<f64>) {
        (**self).phase_times(out)
    }
}

/// Task position, velocity, acceleration and jerk of `kin` at the joint state `joints`.
///
/// `scratch` holds the kinematic derivatives and must be sized for `kin` with order 3
/// ([`TaskDerivatives::for_robot`]`(kin, 3)`); `out` with [`TaskState::for_robot`]. Uses the
/// formulas of the module documentation; the symmetric sums are taken over the unique tensor
/// entries with their multiplicities, which equals the sum over the full tensor. Allocates nothing.
///
/// # Panics
/// If `scratch.order() < 3`, or a buffer is sized for another robot.
pub fn task_state<K: Kinematics + ?Sized>(
    kin: &K,
    joints: &JointState,
    scratch: &mut TaskDerivatives,
    out: &mut TaskState,
) {
    assert!(
        scratch.order() >= 3,
        "task_state needs kinematic derivatives up to order 3, the scratch holds {}",
        scratch.order()
    );
    let n = kin.dof();
    let m = kin.task().dim();
    assert!(
        joints.dof() == n && out.task_dim() == m,
        "task_state: buffers sized for another robot"
    );
    kin.evaluate(&joints.q, scratch);
    let d = &*scratch;
    let (qd, qdd, qddd) = (&joints.qd, &joints.qdd, &joints.qddd);
    out.x.copy_from_slice(d.value());
    for i in 0..m {
        let (mut v, mut a, mut jk) = (0.0, 0.0, 0.0);
        for j in 0..n {
            let jac = d.jacobian(i, j);
            v += jac * qd[j];
            a += jac * qdd[j];
            jk += jac * qddd[j];
        }
        let h_vv = d.hessian_form(i, qd, qd);
        let h_av = d.hessian_form(i, qdd, qd);
        let t_vvv = d.third_form(i, qd);
        out.xd[i] = v;
        out.xdd[i] = a + h_vv;
        out.xddd[i] = jk + 3.0 * h_av + t_vvv;
    }
}
