//! Closed-loop tracking simulation of a sampled joint trajectory (thesis Sec. 6.3).
//!
//! Method:
//! 1. Tune an independent PD position loop per joint for critical damping (ζ = 1) and the rise
//!    time asked ([`tune_pd`]): with the joint's inertia `J` (the diagonal of the mass matrix at
//!    the start, rotor inertia included), `Kp = J ωn²`, `Kd = 2 J ωn`, where ωn follows from the
//!    10–90 % rise time of the critically damped step response `1 − (1 + ωn t) e^(−ωn t)`
//!    ([`critical_rise_factor`]).
//! 2. Hold the setpoints (position, velocity, acceleration) of the trajectory's samples (zero-order
//!    hold at the trajectory's own sample instants).
//! 3. At each tick of the feedback loop (default 8 kHz, the thesis's loop) compute the
//!    controller torque `τ = Kp (q_r − q) + Kd (q̇_r − q̇) [+ ID(q_r, q̇_r, q̈_r)]` (the optional
//!    term is the inverse-dynamics feedforward of Sec. 3.3.1), saturate it (default ±10 N·m)
//!    and hold it over the tick.
//! 4. Integrate the robot `M(q) q̈ + C q̇ + g(q) = τ − τ_f(q̇)`, with Coulomb and viscous
//!    friction `τ_f = F_c sign(q̇) + F_v q̇` (defaults 2 N·m and 0.2 N·m·s), by one classical
//!    fourth-order Runge–Kutta step per tick ([`rk4_step`]).
//! 5. Keep going for a settling time after the last setpoint (its position held, with zero
//!    velocity and acceleration setpoints), record every
//!    tick, and stop with [`SimError::Diverged`] as soon as the state is not finite or a tracking
//!    error exceeds the divergence bound — a diverging run is never returned as numbers.

use std::path::Path;

use trajgen_kinematics::description::toml_read::{Document, ReadError};

use crate::model::{DynamicsError, RigidBodyModel, Scratch};

/// Every parameter of the closed-loop simulation, with the thesis's values as defaults (Sec. 6.3).
#[derive(Debug, Clone, PartialEq)]
pub struct SimSettings {
    /// 10–90 % rise time of each joint's position loop, s (default 0.2).
    pub rise_time: f64,
    /// Coulomb friction per joint, N·m (N for a prismatic joint) (default 2).
    pub coulomb_friction: f64,
    /// Viscous friction per joint, N·m·s/rad (N·s/m) (default 0.2).
    pub viscous_friction: f64,
    /// Torque saturation per joint, N·m (N); `None`: no saturation (default `Some(10)`).
    pub torque_limit: Option<f64>,
    /// Feedback loop and integration rate, Hz (default 8000).
    pub feedback_rate: f64,
    /// Add the inverse-dynamics feedforward `ID(q_r, q̇_r, q̈_r)` (default off: the thesis's
    /// simulations use feedback only).
    pub feedforward: bool,
    /// How long the end point is held after the last setpoint, s (default 1).
    pub settle_time: f64,
    /// Tracking error beyond which the run counts as diverged, rad (m) (default 2).
    pub divergence_error: f64,
}

impl Default for SimSettings {
    fn default() -> SimSettings {
        SimSettings {
            rise_time: 0.2,
            coulomb_friction: 2.0,
            viscous_friction: 0.2,
            torque_limit: Some(10.0),
            feedback_rate: 8000.0,
            feedforward: false,
            settle_time: 1.0,
            divergence_error: 2.0,
        }
    }
}

/// Why a simulation gave no run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A setting out of range.
    #[error("simulation setting `{key}`: {message}")]
    Setting {
        /// The setting's key (as in the `[eval]` table).
        key: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The `[eval]` table of a job file cannot be read.
    #[error("{file}{line}: {message}", line = line.map_or(String::new(), |l| format!(":{l}")))]
    Table {
        /// The job file.
        file: String,
        /// 1-based line, where known.
        line: Option<usize>,
        /// What is wrong, with the key.
        message: String,
    },
    /// The trajectory is malformed.
    #[error("trajectory: {0}")]
    Trajectory(String),
    /// The simulated robot left the reference without bound.
    #[error(
        "the simulation diverged at t = {time:.4} s: joint {joint} ({name}) {what}; no figures \
         are reported for this run"
    )]
    Diverged {
        /// Time of detection, s.
        time: f64,
        /// 1-based joint number.
        joint: usize,
        /// Joint name.
        name: String,
        /// What was seen.
        what: String,
    },
    /// The dynamics failed (a singular mass matrix).
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
}

const EVAL_KEYS: [&str; 8] = [
    "rise_time",
    "coulomb_friction",
    "viscous_friction",
    "torque_limit",
    "feedback_rate",
    "feedforward",
    "settle_time",
    "divergence_error",
];

impl SimSettings {
    /// Check every setting: rates and times positive, frictions non-negative, all finite.
    ///
    /// # Errors
    /// [`SimError::Setting`] naming the first bad key.
    pub fn validate(&self) -> Result<(), SimError> {
        let positive = [
            ("rise_time", self.rise_time),
            ("feedback_rate", self.feedback_rate),
            ("divergence_error", self.divergence_error),
        ];
        for (key, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(SimError::Setting {
                    key,
                    message: format!("must be a positive number, got {v}"),
                });
            }
        }
        let non_negative = [
            ("coulomb_friction", self.coulomb_friction),
            ("viscous_friction", self.viscous_friction),
            ("settle_time", self.settle_time),
        ];
        for (key, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SimError::Setting {
                    key,
                    message: format!("must be a non-negative number, got {v}"),
                });
            }
        }
        if let Some(v) = self.torque_limit
            && !(v.is_finite() && v > 0.0)
        {
            return Err(SimError::Setting {
                key: "torque_limit",
                message: format!("must be a positive number (or false for none), got {v}"),
            });
        }
        Ok(())
    }

    /// The settings of a job file's `[eval]` table (every key optional, defaults otherwise;
    /// `torque_limit = false` switches saturation off); `path` names the file in errors. A file
    /// without `[eval]` gives the defaults; the job's other keys are not looked at.
    ///
    /// # Errors
    /// [`SimError::Table`] with the line and key of a malformed, unknown or out-of-range value.
    pub fn from_job_text(text: &str, path: &Path) -> Result<SimSettings, SimError> {
        let file = path.display().to_string();
        let table_err = |doc: Option<&Document>, e: ReadError| SimError::Table {
            file: file.clone(),
            line: e.span.as_ref().and_then(|s| doc.map(|d| d.line(s.start))),
            message: format!("`{}`: {}", e.key, e.message),
        };
        let doc = Document::parse(text).map_err(|e| table_err(None, e))?;
        let mut s = SimSettings::default();
        let Some(eval) = doc.root().get("eval") else {
            return Ok(s);
        };
        let mut read = || -> Result<(), ReadError> {
            let t = eval.table()?;
            t.deny_unknown(&EVAL_KEYS)?;
            let number = |key: &str, slot: &mut f64| -> Result<(), ReadError> {
                if let Some(v) = t.get(key) {
                    *slot = v.f64()?;
                }
                Ok(())
            };
            number("rise_time", &mut s.rise_time)?;
            number("coulomb_friction", &mut s.coulomb_friction)?;
            number("viscous_friction", &mut s.viscous_friction)?;
            number("feedback_rate", &mut s.feedback_rate)?;
            number("settle_time", &mut s.settle_time)?;
            number("divergence_error", &mut s.divergence_error)?;
            if let Some(v) = t.get("feedforward") {
                s.feedforward = v.bool()?;
            }
            if let Some(v) = t.get("torque_limit") {
                s.torque_limit = match v.bool() {
                    Ok(false) => None,
                    Ok(true) => {
                        return Err(v.type_error("a positive number of N m, or false for none"));
                    }
                    Err(_) => Some(v.f64()?),
                };
            }
            Ok(())
        };
        read().map_err(|e| table_err(Some(&doc), e))?;
        s.validate().map_err(|e| match e {
            SimError::Setting { key, message } => SimError::Table {
                file: file.clone(),
                line: eval
                    .table()
                    .ok()
                    .and_then(|t| t.get(key))
                    .map(|v| doc.line(v.span().start)),
                message: format!("`eval.{key}`: {message}"),
            },
            other => other,
        })?;
        Ok(s)
    }
}

/// The 10–90 % rise time of the critically damped unit step response
/// `y(τ) = 1 − (1 + τ) e^(−τ)` in units of `1/ωn`: `τ₉₀ − τ₁₀` ≈ 3.3579. A loop with natural
/// frequency ωn rises in `critical_rise_factor() / ωn` seconds.
pub fn critical_rise_factor() -> f64 {
    let y = |t: f64| 1.0 - (1.0 + t) * (-t).exp();
    // y is increasing on (0, ∞); bisection to machine precision.
    let solve = |level: f64| {
        let (mut lo, mut hi) = (0.0, 20.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if y(mid) < level {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    solve(0.9) - solve(0.1)
}

/// PD gains of the independent joint loops.
#[derive(Debug, Clone, PartialEq)]
pub struct PdGains {
    /// Position gain per joint, N·m/rad (N/m).
    pub kp: Vec<f64>,
    /// Velocity gain per joint, N·m·s/rad (N·s/m).
    pub kd: Vec<f64>,
    /// The joint inertia each loop was tuned on (mass-matrix diagonal), kg·m² (kg).
    pub inertia: Vec<f64>,
}

/// Tune each joint's PD loop for critical damping and `rise_time` on the diagonal of M(q):
/// ωn = [`critical_rise_factor`] / `rise_time`, `Kp = J ωn²`, `Kd = 2 J ωn`.
pub fn tune_pd(model: &RigidBodyModel, q: &[f64], rise_time: f64) -> PdGains {
    let n = model.dof();
    let m = model.mass_matrix(q);
    let wn = critical_rise_factor() / rise_time;
    let inertia: Vec<f64> = (0..n).map(|i| m[i * n + i]).collect();
    PdGains {
        kp: inertia.iter().map(|j| j * wn * wn).collect(),
        kd: inertia.iter().map(|j| 2.0 * j * wn).collect(),
        inertia,
    }
}

/// A sampled joint trajectory: per sample its time and the joint positions, velocities and
/// accelerations (row-major: sample `k`, joint `j` at `k * dof + j`).
#[derive(Debug, Clone, PartialEq)]
pub struct JointTrajectory {
    /// Number of joints.
    pub dof: usize,
    /// Sample times, s, strictly increasing.
    pub times: Vec<f64>,
    /// Positions, rad (m).
    pub position: Vec<f64>,
    /// Velocities.
    pub velocity: Vec<f64>,
    /// Accelerations.
    pub acceleration: Vec<f64>,
}

impl JointTrajectory {
    /// Check the shape and values.
    ///
    /// # Errors
    /// [`SimError::Trajectory`] saying what is wrong.
    pub fn validate(&self, dof: usize) -> Result<(), SimError> {
        let bad = |m: String| Err(SimError::Trajectory(m));
        if self.dof != dof {
            return bad(format!(
                "the trajectory has {} joints, the robot {dof}",
                self.dof
            ));
        }
        let k = self.times.len();
        if k == 0 {
            return bad("no samples".into());
        }
        for (what, v) in [
            ("position", &self.position),
            ("velocity", &self.velocity),
            ("acceleration", &self.acceleration),
        ] {
            if v.len() != k * dof {
                return bad(format!(
                    "{what} holds {} values, expected {k} samples x {dof} joints",
                    v.len()
                ));
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return bad(format!(
                    "{what} of sample {} joint {} is not finite",
                    i / dof,
                    i % dof + 1
                ));
            }
        }
        if let Some(i) = self.times.iter().position(|t| !t.is_finite()) {
            return bad(format!("time of sample {i} is not finite"));
        }
        if let Some(i) = self.times.windows(2).position(|w| w[1] <= w[0]) {
            return bad(format!(
                "times must increase: sample {} at {} s follows {} s",
                i + 1,
                self.times[i + 1],
                self.times[i]
            ));
        }
        Ok(())
    }

    /// Sample `k`'s positions.
    pub fn position_at(&self, k: usize) -> &[f64] {
        &self.position[k * self.dof..(k + 1) * self.dof]
    }
}

/// A simulated run, recorded at every feedback tick (row-major: tick `k`, joint `j` at
/// `k * dof + j`).
#[derive(Debug, Clone, PartialEq)]
pub struct SimulatedRun {
    /// Number of joints.
    pub dof: usize,
    /// Tick times, s (from the first setpoint's time).
    pub times: Vec<f64>,
    /// The setpoint held at each tick, rad (m).
    pub reference: Vec<f64>,
    /// Simulated joint positions.
    pub position: Vec<f64>,
    /// Simulated joint velocities.
    pub velocity: Vec<f64>,
    /// Joint torque applied over the following tick (after saturation), N·m (N).
    pub torque: Vec<f64>,
    /// Ticks at which the torque of each joint was saturated.
    pub saturated_ticks: Vec<usize>,
    /// Time of the last setpoint, s: the motion ends here, the settling period follows.
    pub motion_end: f64,
    /// The gains used.
    pub gains: PdGains,
}

impl SimulatedRun {
    /// Number of recorded ticks.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether nothing was recorded (never, for a run returned by [`simulate`]).
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Tracking error `q_r − q` of joint `j` at tick `k`.
    pub fn error(&self, k: usize, j: usize) -> f64 {
        self.reference[k * self.dof + j] - self.position[k * self.dof + j]
    }
}

/// Coulomb and viscous friction `F_c sign(q̇) + F_v q̇` (sign(0) = 0).
fn friction(settings: &SimSettings, qd: f64) -> f64 {
    let sign = if qd > 0.0 {
        1.0
    } else if qd < 0.0 {
        -1.0
    } else {
        0.0
    };
    settings.coulomb_friction * sign + settings.viscous_friction * qd
}

/// Work space of [`rk4_step`].
#[derive(Debug, Clone, Default)]
pub struct Integrator {
    scratch: Scratch,
    stage_q: Vec<f64>,
    stage_qd: Vec<f64>,
    net: Vec<f64>,
    k_q: [Vec<f64>; 4],
    k_qd: [Vec<f64>; 4],
}

/// One classical Runge–Kutta step of length `h` of `M(q) q̈ + C q̇ + g = τ − τ_f(q̇)` with the
/// torque `tau` held, advancing `q` and `qd` in place.
///
/// # Errors
/// [`DynamicsError::SingularMassMatrix`] from the forward dynamics.
pub fn rk4_step(
    model: &RigidBodyModel,
    settings: &SimSettings,
    tau: &[f64],
    h: f64,
    q: &mut [f64],
    qd: &mut [f64],
    w: &mut Integrator,
) -> Result<(), DynamicsError> {
    let n = model.dof();
    if w.net.len() != n {
        w.stage_q.resize(n, 0.0);
        w.stage_qd.resize(n, 0.0);
        w.net.resize(n, 0.0);
        for k in 0..4 {
            w.k_q[k].resize(n, 0.0);
            w.k_qd[k].resize(n, 0.0);
        }
    }
    // Stage nodes of the classical Runge–Kutta method: 0, h/2, h/2, h.
    const STAGE: [f64; 4] = [0.0, 0.5, 0.5, 1.0];
    for (stage, node) in STAGE.iter().enumerate() {
        for i in 0..n {
            if stage == 0 {
                w.stage_q[i] = q[i];
                w.stage_qd[i] = qd[i];
            } else {
                let c = node * h;
                w.stage_q[i] = q[i] + c * w.k_q[stage - 1][i];
                w.stage_qd[i] = qd[i] + c * w.k_qd[stage - 1][i];
            }
            w.net[i] = tau[i] - friction(settings, w.stage_qd[i]);
        }
        w.k_q[stage].copy_from_slice(&w.stage_qd);
        let (k_qd, scratch) = (&mut w.k_qd[stage], &mut w.scratch);
        model.forward_dynamics_with(&w.stage_q, &w.stage_qd, &w.net, k_qd, scratch)?;
    }
    for i in 0..n {
        q[i] += h / 6.0 * (w.k_q[0][i] + 2.0 * w.k_q[1][i] + 2.0 * w.k_q[2][i] + w.k_q[3][i]);
        qd[i] += h / 6.0 * (w.k_qd[0][i] + 2.0 * w.k_qd[1][i] + 2.0 * w.k_qd[2][i] + w.k_qd[3][i]);
    }
    Ok(())
}

/// Simulate the closed loop following `trajectory`, starting in its first sample's position and
/// velocity; see the module documentation for the steps.
///
/// # Errors
/// [`SimError::Setting`] or [`SimError::Trajectory`] for bad input; [`SimError::Diverged`] if
/// the run diverges; [`SimError::Dynamics`] for a singular mass matrix.
pub fn simulate(
    model: &RigidBodyModel,
    trajectory: &JointTrajectory,
    settings: &SimSettings,
) -> Result<SimulatedRun, SimError> {
    trajectory.validate(model.dof())?;
    let n = model.dof();
    simulate_from(
        model,
        trajectory,
        settings,
        &trajectory.position[..n],
        &trajectory.velocity[..n],
    )
}

/// Simulate the closed loop following `trajectory` from the state (`q0`, `qd0`).
///
/// # Errors
/// As [`simulate`].
pub fn simulate_from(
    model: &RigidBodyModel,
    trajectory: &JointTrajectory,
    settings: &SimSettings,
    q0: &[f64],
    qd0: &[f64],
) -> Result<SimulatedRun, SimError> {
    settings.validate()?;
    let n = model.dof();
    trajectory.validate(n)?;
    if q0.len() != n || qd0.len() != n || q0.iter().chain(qd0).any(|v| !v.is_finite()) {
        return Err(SimError::Trajectory(format!(
            "the start state must hold {n} finite positions and velocities"
        )));
    }
    let h = 1.0 / settings.feedback_rate;
    let t0 = trajectory.times[0];
    let motion_end = *trajectory.times.last().unwrap_or(&t0);
    let ticks = ((motion_end + settings.settle_time - t0) / h).ceil() as usize;
    let gains = tune_pd(model, q0, settings.rise_time);
    let mut run = SimulatedRun {
        dof: n,
        times: Vec::with_capacity(ticks + 1),
        reference: Vec::with_capacity((ticks + 1) * n),
        position: Vec::with_capacity((ticks + 1) * n),
        velocity: Vec::with_capacity((ticks + 1) * n),
        torque: Vec::with_capacity((ticks + 1) * n),
        saturated_ticks: vec![0; n],
        motion_end,
        gains,
    };
    let (mut q, mut qd) = (q0.to_vec(), qd0.to_vec());
    let mut tau = vec![0.0; n];
    let mut w = Integrator::default();
    let mut ff_scratch = Scratch::default();
    let mut k = 0;
    let count = trajectory.times.len();
    let rest = vec![0.0; n];
    for tick in 0..=ticks {
        let t = t0 + tick as f64 * h;
        // The setpoint in force: the last sample at or before t (zero-order hold).
        while k + 1 < count && trajectory.times[k + 1] <= t + 1e-9 * h {
            k += 1;
        }
        let r = k * n..(k + 1) * n;
        let (q_r, qd_r, qdd_r) = if t > motion_end + 1e-9 * h {
            // Settling: the end point held at rest.
            (&trajectory.position[r], &rest[..], &rest[..])
        } else {
            (
                &trajectory.position[r.clone()],
                &trajectory.velocity[r.clone()],
                &trajectory.acceleration[r],
            )
        };
        for j in 0..n {
            let e = q_r[j] - q[j];
            if !(q[j].is_finite() && qd[j].is_finite()) || e.abs() > settings.divergence_error {
                return Err(SimError::Diverged {
                    time: t,
                    joint: j + 1,
                    name: model.joint_names[j].clone(),
                    what: if q[j].is_finite() && qd[j].is_finite() {
                        format!(
                            "is {e:.3} off its setpoint (more than divergence_error = {})",
                            settings.divergence_error
                        )
                    } else {
                        "has a non-finite position or velocity".to_string()
                    },
                });
            }
        }
        if settings.feedforward {
            model.inverse_dynamics_with(q_r, qd_r, qdd_r, true, &mut tau, &mut ff_scratch);
        } else {
            tau.fill(0.0);
        }
        for j in 0..n {
            tau[j] += run.gains.kp[j] * (q_r[j] - q[j]) + run.gains.kd[j] * (qd_r[j] - qd[j]);
            if let Some(limit) = settings.torque_limit
                && tau[j].abs() > limit
            {
                tau[j] = limit.copysign(tau[j]);
                run.saturated_ticks[j] += 1;
            }
        }
        run.times.push(t);
        run.reference.extend_from_slice(q_r);
        run.position.extend_from_slice(&q);
        run.velocity.extend_from_slice(&qd);
        run.torque.extend_from_slice(&tau);
        if tick < ticks {
            rk4_step(model, settings, &tau, h, &mut q, &mut qd, &mut w)?;
        }
    }
    Ok(run)
}
