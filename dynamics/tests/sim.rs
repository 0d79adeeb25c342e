//! The closed-loop simulation: ideal tracking with feedforward, energy conservation of the
//! unforced model, the PD tuning's rise time, divergence and settings errors.

use std::path::Path;

use trajgen_dynamics::RigidBodyModel;
use trajgen_dynamics::sim::{
    Integrator, JointTrajectory, SimError, SimSettings, critical_rise_factor, rk4_step, simulate,
    simulate_from,
};
use trajgen_kinematics::description::{LoadOptions, RobotDescription};

fn model(file: &str) -> RigidBodyModel {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../robots")
        .join(file);
    let desc = RobotDescription::from_file(&path, &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    RigidBodyModel::new(&desc).unwrap_or_else(|e| panic!("{e}"))
}

/// q_j(t) = c_j + A_j sin(w_j t), with exact derivatives, sampled at `rate` for `duration`.
fn sinusoids(centre: &[f64], rate: f64, duration: f64) -> JointTrajectory {
    let n = centre.len();
    let amp = [0.4, 0.3, 0.5];
    let w = [2.0, 3.0, 2.5];
    let count = (duration * rate).round() as usize + 1;
    let mut t = JointTrajectory {
        dof: n,
        times: Vec::new(),
        position: Vec::new(),
        velocity: Vec::new(),
        acceleration: Vec::new(),
    };
    for k in 0..count {
        let time = k as f64 / rate;
        t.times.push(time);
        for j in 0..n {
            let (a, w) = (amp[j % 3], w[j % 3]);
            t.position.push(centre[j] + a * (w * time).sin());
            t.velocity.push(a * w * (w * time).cos());
            t.acceleration.push(-a * w * w * (w * time).sin());
        }
    }
    t
}

fn max_error(run: &trajgen_dynamics::sim::SimulatedRun) -> f64 {
    (0..run.len())
        .flat_map(|k| (0..run.dof).map(move |j| (k, j)))
        .map(|(k, j)| run.error(k, j).abs())
        .fold(0.0, f64::max)
}

fn ideal() -> SimSettings {
    SimSettings {
        coulomb_friction: 0.0,
        viscous_friction: 0.0,
        torque_limit: None,
        feedforward: true,
        settle_time: 0.0,
        ..SimSettings::default()
    }
}

#[test]
fn ideal_feedforward_follows_the_reference_to_integration_accuracy() {
    let scorbot = model("scorbot.toml");
    let reference = sinusoids(&[0.0, -0.6, 1.2], 8000.0, 2.0);
    let run = simulate(&scorbot, &reference, &ideal()).unwrap_or_else(|e| panic!("{e}"));
    let with_ff = max_error(&run);
    // The same loop without feedforward lags by degrees: the test can see a wrong torque.
    let pd_only = SimSettings {
        feedforward: false,
        ..ideal()
    };
    let lag =
        max_error(&simulate(&scorbot, &reference, &pd_only).unwrap_or_else(|e| panic!("{e}")));
    // Halving the step (and the setpoint interval) shrinks the error: it is discretisation.
    let fine = SimSettings {
        feedback_rate: 16000.0,
        ..ideal()
    };
    let finer = max_error(
        &simulate(&scorbot, &sinusoids(&[0.0, -0.6, 1.2], 16000.0, 2.0), &fine)
            .unwrap_or_else(|e| panic!("{e}")),
    );
    eprintln!("max error: feedforward {with_ff:e} rad (16 kHz {finer:e}), PD only {lag:e} rad");
    assert!(with_ff < 1e-5, "feedforward error {with_ff:e} rad");
    assert!(lag > 1e-2, "PD-only error {lag:e} rad");
    assert!(
        finer < 0.6 * with_ff,
        "16 kHz {finer:e} vs 8 kHz {with_ff:e}"
    );
}

/// Total energy of the unforced, frictionless Scorbot over 10 s.
fn energy_drift(rate: f64) -> f64 {
    let scorbot = model("scorbot.toml");
    let settings = ideal();
    let (mut q, mut qd) = (vec![0.3, -0.2, 0.9], vec![1.0, -0.5, 0.8]);
    let energy =
        |q: &[f64], qd: &[f64]| scorbot.kinetic_energy(q, qd) + scorbot.potential_energy(q);
    let e0 = energy(&q, &qd);
    let mut w = Integrator::default();
    let h = 1.0 / rate;
    let mut worst = 0.0f64;
    for _ in 0..(10.0 * rate) as usize {
        rk4_step(&scorbot, &settings, &[0.0; 3], h, &mut q, &mut qd, &mut w)
            .unwrap_or_else(|e| panic!("{e}"));
        worst = worst.max((energy(&q, &qd) - e0).abs());
    }
    worst / e0.abs()
}

#[test]
fn unforced_frictionless_model_conserves_energy_to_rk4_accuracy() {
    let coarse = energy_drift(1000.0);
    let fine = energy_drift(2000.0);
    eprintln!("relative energy drift over 10 s: 1 kHz {coarse:e}, 2 kHz {fine:e}");
    assert!(coarse < 1e-8, "drift {coarse:e}");
    // Fourth order: halving the step divides the drift by about 16 (at least 8 here).
    assert!(coarse / fine > 8.0, "ratio {}", coarse / fine);
}

#[test]
fn pd_tuning_gives_the_rise_time_asked() {
    let stage = model("xy-stage.toml");
    for rise_time in [0.2, 0.05] {
        let settings = SimSettings {
            rise_time,
            settle_time: 1.0,
            ..ideal()
        };
        let settings = SimSettings {
            feedforward: false,
            ..settings
        };
        let step = 0.01;
        let target = JointTrajectory {
            dof: 2,
            times: vec![0.0],
            position: vec![step, step],
            velocity: vec![0.0; 2],
            acceleration: vec![0.0; 2],
        };
        let run = simulate_from(&stage, &target, &settings, &[0.0, 0.0], &[0.0, 0.0])
            .unwrap_or_else(|e| panic!("{e}"));
        for j in 0..2 {
            let crossing = |level: f64| {
                let k = (1..run.len())
                    .find(|&k| run.position[k * 2 + j] >= level * step)
                    .unwrap_or(0);
                let (a, b) = (run.position[(k - 1) * 2 + j], run.position[k * 2 + j]);
                run.times[k - 1] + (level * step - a) / (b - a) * (run.times[k] - run.times[k - 1])
            };
            let measured = crossing(0.9) - crossing(0.1);
            eprintln!("axis {j}: rise time asked {rise_time} s, measured {measured:.6} s");
            assert!(
                (measured - rise_time).abs() < 2e-3 * rise_time,
                "axis {j}: measured {measured} s for {rise_time} s"
            );
            // Critical damping: no overshoot beyond the discretisation.
            let peak = (0..run.len())
                .map(|k| run.position[k * 2 + j])
                .fold(0.0, f64::max);
            assert!(
                peak < step * (1.0 + 1e-4),
                "overshoot {}",
                peak / step - 1.0
            );
        }
    }
    assert!((critical_rise_factor() - 3.357_908).abs() < 1e-6);
}

#[test]
fn a_diverging_loop_is_an_error_not_numbers() {
    let scorbot = model("scorbot.toml");
    // A 5 ms rise time sampled at 100 Hz: the discrete loop is unstable.
    let settings = SimSettings {
        rise_time: 0.005,
        feedback_rate: 100.0,
        torque_limit: None,
        ..SimSettings::default()
    };
    let reference = sinusoids(&[0.0, -0.6, 1.2], 100.0, 2.0);
    match simulate(&scorbot, &reference, &settings) {
        Err(SimError::Diverged { joint, .. }) => assert!(joint >= 1),
        other => panic!("expected a divergence, got {:?}", other.map(|r| r.len())),
    }
}

#[test]
fn eval_table_is_read_with_defaults_and_clear_errors() {
    let path = Path::new("job.toml");
    let s =
        SimSettings::from_job_text("robot = \"r.toml\"\n", path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s, SimSettings::default());
    let s = SimSettings::from_job_text(
        "robot = \"r.toml\"\n[eval]\nrise_time = 0.1\ntorque_limit = false\nfeedforward = true\n",
        path,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.rise_time, 0.1);
    assert_eq!(s.torque_limit, None);
    assert!(s.feedforward);
    let err = |text: &str| {
        SimSettings::from_job_text(text, path)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    };
    assert_eq!(
        err("[eval]\nrise_time = -0.2\n"),
        "job.toml:2: `eval.rise_time`: must be a positive number, got -0.2"
    );
    let unknown = err("[eval]\nrise = 0.2\n");
    assert!(
        unknown.starts_with("job.toml:2: `eval.rise`: unknown field `rise`"),
        "{unknown}"
    );
    let wrong = err("[eval]\nfeedback_rate = \"fast\"\n");
    assert!(
        wrong.starts_with("job.toml:2: `eval.feedback_rate`:"),
        "{wrong}"
    );
    assert!(err("[eval]\ntorque_limit = true\n").contains("torque_limit"));
}

#[test]
fn thesis_defaults_saturate_and_lag_but_settle() {
    // The Scorbot on sinusoids with the thesis's loop: friction, 10 N m saturation, PD only.
    let scorbot = model("scorbot.toml");
    let reference = sinusoids(&[0.0, -0.6, 1.2], 2000.0, 2.0);
    let run =
        simulate(&scorbot, &reference, &SimSettings::default()).unwrap_or_else(|e| panic!("{e}"));
    let c = trajgen_dynamics::criteria::evaluate(&run, 0.01);
    eprintln!("{c:?}");
    for j in 0..3 {
        assert!(c.peak_torque[j] <= 10.0, "joint {j}: {:?}", c.peak_torque);
        // A feedback-only loop lags: errors of a degree or more, not zero.
        assert!(
            c.rms_error[j] > 1e-3 && c.rms_error[j] < 0.2,
            "{:?}",
            c.rms_error
        );
    }
    // The shoulder hits the saturation, and the applied torque stops there.
    assert!(run.saturated_ticks[1] > 0, "{:?}", run.saturated_ticks);
    assert_eq!(c.peak_torque[1], 10.0);
    // The end point held at rest for a second: friction and gravity leave errors of degrees.
    assert!(
        c.settling_error.iter().all(|e| e.abs() < 0.05),
        "{:?}",
        c.settling_error
    );
    // 2 s of motion plus 1 s settling at 8 kHz.
    assert_eq!(run.len(), 24001);
}
