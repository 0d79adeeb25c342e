//! The per-run criteria on runs whose answers are known.

use trajgen_dynamics::criteria::{evaluate, max_path_deviation, smoothness};
use trajgen_dynamics::sim::{JointTrajectory, PdGains, SimulatedRun};

/// A one-joint run at 10 Hz ticks: motion until 1.0 s, then settling until 2.0 s.
fn run(errors: &[f64]) -> SimulatedRun {
    let len = errors.len();
    SimulatedRun {
        dof: 1,
        times: (0..len).map(|k| k as f64 * 0.1).collect(),
        reference: vec![1.0; len],
        position: errors.iter().map(|e| 1.0 - e).collect(),
        velocity: vec![0.0; len],
        torque: (0..len).map(|k| if k == 3 { -7.0 } else { 1.0 }).collect(),
        saturated_ticks: vec![2],
        motion_end: 1.0,
        gains: PdGains {
            kp: vec![1.0],
            kd: vec![1.0],
            inertia: vec![1.0],
        },
    }
}

#[test]
fn tracking_settling_and_torque_figures() {
    // 11 ticks in the motion (0.0 ..= 1.0 s) alternating +-0.5, then decaying errors.
    let mut errors: Vec<f64> = (0..11)
        .map(|k| if k % 2 == 0 { 0.5 } else { -0.5 })
        .collect();
    errors.extend([
        0.3, 0.1, 0.04, 0.02, -0.01, 0.005, 0.004, 0.003, 0.002, 0.001,
    ]);
    let c = evaluate(&run(&errors), 0.05);
    assert_eq!(c.motion_time, 1.0);
    assert!((c.rms_error[0] - 0.5).abs() < 1e-12, "{:?}", c.rms_error);
    assert!((c.max_error[0] - 0.5).abs() < 1e-12);
    assert!((c.settling_error[0] - 0.001).abs() < 1e-12);
    // Last outside the 0.05 band: 0.1 at t = 1.2 s; settled from 1.3 s, 0.3 s after the end.
    assert!(
        (c.settling_time.unwrap_or(f64::NAN) - 0.3).abs() < 1e-12,
        "{:?}",
        c.settling_time
    );
    assert_eq!(c.peak_torque, vec![7.0]);
    assert!((c.saturated_share[0] - 2.0 / 21.0).abs() < 1e-12);
    // Never settling within the run.
    let mut late = errors.clone();
    late.push(0.2);
    assert_eq!(evaluate(&run(&late), 0.05).settling_time, None);
}

#[test]
fn path_deviation_is_the_distance_to_the_path_not_to_the_setpoint() {
    // Reference: x from 0 to 1 m in 1 s at 10 Hz samples; the tool lags 0.2 m behind along the
    // path and sits 0.01 m beside it.
    let k = 11;
    let trajectory = JointTrajectory {
        dof: 2,
        times: (0..k).map(|i| i as f64 * 0.1).collect(),
        position: (0..k).flat_map(|i| [i as f64 * 0.1, 0.0]).collect(),
        velocity: vec![0.0; 2 * k],
        acceleration: vec![0.0; 2 * k],
    };
    let mut r = run(&vec![0.0; k]);
    r.dof = 2;
    r.reference = trajectory.position.clone();
    r.position = (0..k)
        .flat_map(|i| [(i as f64 * 0.1 - 0.2).max(0.0), 0.01])
        .collect();
    r.torque = vec![0.0; 2 * k];
    let tool = |q: &[f64]| [q[0], q[1], 0.0];
    let d = max_path_deviation(&r, &trajectory, 5, tool);
    assert!((d - 0.01).abs() < 1e-12, "{d}");
    // With no window only the setpoint's own sample counts: the time-matched distance.
    let matched = max_path_deviation(&r, &trajectory, 0, tool);
    assert!(matched > 0.2, "{matched}");
}

#[test]
fn acceleration_jumps_stay_as_the_sampling_refines() {
    let profile = |rate: f64, jump: bool| {
        let k = (rate as usize) + 1;
        let times: Vec<f64> = (0..k).map(|i| i as f64 / rate).collect();
        let acceleration = times
            .iter()
            .map(|&t| {
                if jump {
                    if t < 0.5 { 1.0 } else { -1.0 }
                } else {
                    (std::f64::consts::PI * t).cos()
                }
            })
            .collect();
        JointTrajectory {
            dof: 1,
            position: vec![0.0; k],
            velocity: vec![0.0; k],
            times,
            acceleration,
        }
    };
    for rate in [100.0, 1000.0] {
        let s = smoothness(&profile(rate, true));
        assert_eq!(s.max_acceleration_step, vec![2.0]);
        let smooth = smoothness(&profile(rate, false));
        assert!(smooth.max_acceleration_step[0] < 4.0 / rate);
        assert!((smooth.peak_jerk[0] - std::f64::consts::PI).abs() < 0.01 * std::f64::consts::PI);
    }
}
