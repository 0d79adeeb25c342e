//! Closed-loop simulation speed: a representative 5 s Scorbot reference (the base turning a full
//! circle, as on the thesis helix (6.1), with the shoulder and elbow rising on sinusoids)
//! sampled at 2 kHz, simulated at the thesis's 8 kHz loop with the default settings (PD,
//! friction, saturation) and the 1 s settling period: 6 s of robot time per iteration.
//!
//! `cargo bench -p trajgen-dynamics --bench simulate`

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use trajgen_dynamics::RigidBodyModel;
use trajgen_dynamics::sim::{JointTrajectory, SimSettings, simulate};
use trajgen_kinematics::description::{LoadOptions, RobotDescription};

/// Minimum-jerk 0 → 1 over [0, 1]: value, first and second derivative.
fn min_jerk(s: f64) -> [f64; 3] {
    let s2 = s * s;
    [
        s2 * s * (10.0 - 15.0 * s + 6.0 * s2),
        30.0 * s2 * (1.0 - s) * (1.0 - s),
        60.0 * s * (1.0 - s) * (1.0 - 2.0 * s),
    ]
}

fn reference(duration: f64, rate: f64) -> JointTrajectory {
    let count = (duration * rate).round() as usize + 1;
    let mut t = JointTrajectory {
        dof: 3,
        times: Vec::with_capacity(count),
        position: Vec::with_capacity(3 * count),
        velocity: Vec::with_capacity(3 * count),
        acceleration: Vec::with_capacity(3 * count),
    };
    let turn = std::f64::consts::TAU;
    for k in 0..count {
        let time = k as f64 / rate;
        let [p, v, a] = min_jerk(time / duration);
        let w = std::f64::consts::PI / duration;
        let (s, c) = (w * time).sin_cos();
        t.times.push(time);
        t.position
            .extend([turn * p, -0.6 - 0.3 * s * s, 1.2 - 0.4 * s * s]);
        t.velocity
            .extend([turn * v / duration, -0.6 * w * s * c, -0.8 * w * s * c]);
        let d2 = 2.0 * w * w * (c * c - s * s);
        t.acceleration
            .extend([turn * a / (duration * duration), -0.3 * d2, -0.4 * d2]);
    }
    t
}

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/scorbot.toml");
    let desc = match RobotDescription::from_file(&path, &LoadOptions::default()) {
        Ok(d) => d,
        Err(e) => panic!("{e}"),
    };
    let model = match RigidBodyModel::new(&desc) {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    };
    let traj = reference(5.0, 2000.0);
    let settings = SimSettings::default();
    let mut group = c.benchmark_group("simulate");
    group.sample_size(20);
    group.bench_function("scorbot_5s_2kHz_setpoints_8kHz_loop", |b| {
        b.iter(|| simulate(black_box(&model), black_box(&traj), &settings).map(|r| r.len()))
    });
    let ff = SimSettings {
        feedforward: true,
        ..SimSettings::default()
    };
    group.bench_function("scorbot_5s_2kHz_setpoints_8kHz_loop_feedforward", |b| {
        b.iter(|| simulate(black_box(&model), black_box(&traj), &ff).map(|r| r.len()))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
