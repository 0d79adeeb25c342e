//! The quantitative criteria of a simulated run (thesis Table 6.1 and Sec. 6.2), for the
//! evaluation matrix.
//!
//! Method:
//! 1. Motion time: from the first to the last setpoint (Sec. 6.2).
//! 2. Path following accuracy: the RMS of each joint's tracking error `q_r − q` over the motion,
//!    the thesis's measure (Table 6.5), and its maximum over the whole run.
//! 3. End-point settling: each joint's error at the end of the settling period (the
//!    steady-state error, signed as in Table 6.5), and the settling time: how long after the
//!    last setpoint every joint's error stays within a band.
//! 4. Torques: each joint's peak torque and the share of ticks spent in saturation.
//! 5. Task-space deviation ([`max_path_deviation`]): the largest distance of the simulated tool
//!    point from the planned path (the polyline through the reference samples' tool points).
//! 6. Smoothness of the reference ([`smoothness`]): its peak jerk and largest acceleration step
//!    between samples (a jump that does not shrink with the sample interval is a discontinuity).

use crate::sim::{JointTrajectory, SimulatedRun};

/// The quantitative criteria of one run, per joint where the thesis reports per axis.
#[derive(Debug, Clone, PartialEq)]
pub struct RunCriteria {
    /// Time from the first to the last setpoint, s.
    pub motion_time: f64,
    /// RMS tracking error over the motion, per joint, rad (m).
    pub rms_error: Vec<f64>,
    /// Largest absolute tracking error over the run, per joint.
    pub max_error: Vec<f64>,
    /// Tracking error at the end of the settling period, per joint (signed, `q_r − q`).
    pub settling_error: Vec<f64>,
    /// Time after the last setpoint from which every joint's error stays within the band, s;
    /// `None` if some joint is still outside at the end of the run.
    pub settling_time: Option<f64>,
    /// Largest absolute torque per joint, N·m (N).
    pub peak_torque: Vec<f64>,
    /// Share of the ticks each joint's torque was saturated.
    pub saturated_share: Vec<f64>,
}

/// The criteria of `run`; `band` is the settling band on every joint's error, rad (m).
pub fn evaluate(run: &SimulatedRun, band: f64) -> RunCriteria {
    let n = run.dof;
    let len = run.len();
    let t0 = run.times.first().copied().unwrap_or(0.0);
    let in_motion = run
        .times
        .iter()
        .take_while(|&&t| t <= run.motion_end)
        .count();
    let mut rms_error = vec![0.0; n];
    let mut max_error = vec![0.0f64; n];
    let mut peak_torque = vec![0.0f64; n];
    for k in 0..len {
        for j in 0..n {
            let e = run.error(k, j);
            if k < in_motion {
                rms_error[j] += e * e;
            }
            max_error[j] = max_error[j].max(e.abs());
            peak_torque[j] = peak_torque[j].max(run.torque[k * n + j].abs());
        }
    }
    for v in &mut rms_error {
        *v = (*v / in_motion.max(1) as f64).sqrt();
    }
    let settling_error = (0..n)
        .map(|j| if len > 0 { run.error(len - 1, j) } else { 0.0 })
        .collect();
    // The last tick outside the band; settled from the tick after it.
    let last_outside = (0..len)
        .rev()
        .find(|&k| (0..n).any(|j| run.error(k, j).abs() > band));
    let settling_time = match last_outside {
        None => Some(0.0),
        Some(k) if k + 1 < len => Some((run.times[k + 1] - run.motion_end).max(0.0)),
        Some(_) => None,
    };
    RunCriteria {
        motion_time: run.motion_end - t0,
        rms_error,
        max_error,
        settling_error,
        settling_time,
        peak_torque,
        saturated_share: run
            .saturated_ticks
            .iter()
            .map(|&s| s as f64 / len.max(1) as f64)
            .collect(),
    }
}

/// Distance from `p` to the segment `a`–`b`.
fn segment_distance(p: &[f64; 3], a: &[f64; 3], b: &[f64; 3]) -> f64 {
    let ab: [f64; 3] = std::array::from_fn(|i| b[i] - a[i]);
    let ap: [f64; 3] = std::array::from_fn(|i| p[i] - a[i]);
    let len2: f64 = ab.iter().map(|x| x * x).sum();
    let t = if len2 > 0.0 {
        (ab.iter().zip(&ap).map(|(x, y)| x * y).sum::<f64>() / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ap.iter()
        .zip(&ab)
        .map(|(x, y)| (x - t * y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The largest distance of the simulated tool point (`tool(q)` at every tick) from the planned
/// path: the polyline through `tool` of the reference samples of `trajectory`. Each tick is
/// compared with the segments around the setpoint then in force (`window` samples back and
/// forth; the tool lags its setpoint, so a window covering the largest lag suffices); m.
pub fn max_path_deviation(
    run: &SimulatedRun,
    trajectory: &JointTrajectory,
    window: usize,
    mut tool: impl FnMut(&[f64]) -> [f64; 3],
) -> f64 {
    let n = run.dof;
    let path: Vec<[f64; 3]> = (0..trajectory.times.len())
        .map(|k| tool(trajectory.position_at(k)))
        .collect();
    let mut worst = 0.0f64;
    let mut k = 0;
    for tick in 0..run.len() {
        let t = run.times[tick];
        while k + 1 < trajectory.times.len() && trajectory.times[k + 1] <= t {
            k += 1;
        }
        let p = tool(&run.position[tick * n..(tick + 1) * n]);
        let lo = k.saturating_sub(window);
        let hi = (k + window).min(path.len() - 1);
        let d = if lo == hi {
            segment_distance(&p, &path[lo], &path[lo])
        } else {
            (lo..hi)
                .map(|s| segment_distance(&p, &path[s], &path[s + 1]))
                .fold(f64::INFINITY, f64::min)
        };
        worst = worst.max(d);
    }
    worst
}

/// Smoothness figures of a reference trajectory, per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Smoothness {
    /// Largest `|Δq̈ / Δt|` between consecutive samples, rad/s³ (m/s³).
    pub peak_jerk: Vec<f64>,
    /// Largest `|Δq̈|` between consecutive samples, rad/s² (m/s²): it shrinks with the sample
    /// interval for a continuous acceleration and stays for a jump.
    pub max_acceleration_step: Vec<f64>,
}

/// The smoothness of `trajectory`'s accelerations (finite differences between samples).
pub fn smoothness(trajectory: &JointTrajectory) -> Smoothness {
    let n = trajectory.dof;
    let mut peak_jerk = vec![0.0f64; n];
    let mut max_acceleration_step = vec![0.0f64; n];
    for k in 1..trajectory.times.len() {
        let dt = trajectory.times[k] - trajectory.times[k - 1];
        for j in 0..n {
            let step = (trajectory.acceleration[k * n + j]
                - trajectory.acceleration[(k - 1) * n + j])
                .abs();
            max_acceleration_step[j] = max_acceleration_step[j].max(step);
            peak_jerk[j] = peak_jerk[j].max(step / dt);
        }
    }
    Smoothness {
        peak_jerk,
        max_acceleration_step,
    }
}
