//! Sampling throughput: the UR5 joint-space job of `robots/jobs/ur5-joint-ptp.toml` (four
//! waypoints, three synchronised 6-joint moves) evaluated on its 2 kHz sample grid.
//!
//! * `joint_states`: q, q̇, q̈, q⃛ of all six joints at every sample (the setpoint stream),
//!   one `Trajectory::joint_state` call per sample; throughput is reported in joint-samples
//!   (samples × joints).
//! * `joint_states_batch`: the same values by `Trajectory::joint_states` over the whole
//!   grid, which walks moves and phases once (what `sampling::sample` uses).
//! * `with_task`: the full `trajectory::sample`, which adds the task position through the
//!   runtime tape (forward kinematics) at every sample, on every core.

use std::path::Path;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use trajgen::RuntimeRobot;
use trajgen::io::job::Job;
use trajgen::plan::joint_path;
use trajgen::ptp::JointPath;
use trajgen::trajectory::{JointRows, JointState, Trajectory};
use trajgen::trajectory::{sample, sample_times};

fn setup() -> (JointPath, RuntimeRobot, f64) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/jobs/ur5-joint-ptp.toml");
    let (job, robot) = match Job::load(&path) {
        Ok(x) => x,
        Err(e) => panic!("{e}"),
    };
    match joint_path(&job, &robot) {
        Ok(traj) => (traj, robot, job.sample_rate),
        Err(e) => panic!("{e}"),
    }
}

fn sampling(c: &mut Criterion) {
    let (traj, robot, rate) = setup();
    let times = match sample_times(traj.duration(), rate) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    let mut group = c.benchmark_group("sampling");
    group.throughput(Throughput::Elements((times.len() * traj.dof()) as u64));
    group.bench_function("joint_states", |b| {
        let mut js = JointState::new(traj.dof());
        let mut out = vec![0.0; times.len() * 4 * traj.dof()];
        b.iter(|| {
            let n = traj.dof();
            for (k, &t) in times.iter().enumerate() {
                if let Err(e) = traj.joint_state(std::hint::black_box(t), &mut (), &mut js) {
                    panic!("{e}");
                }
                let row = &mut out[k * 4 * n..(k + 1) * 4 * n];
                row[..n].copy_from_slice(&js.q);
                row[n..2 * n].copy_from_slice(&js.qd);
                row[2 * n..3 * n].copy_from_slice(&js.qdd);
                row[3 * n..].copy_from_slice(&js.qddd);
            }
            std::hint::black_box(&out);
        });
    });
    group.bench_function("joint_states_batch", |b| {
        let len = times.len() * traj.dof();
        let (mut q, mut qd, mut qdd, mut qddd) = (
            vec![0.0; len],
            vec![0.0; len],
            vec![0.0; len],
            vec![0.0; len],
        );
        b.iter(|| {
            let rows = traj.joint_states(
                std::hint::black_box(&times),
                &mut (),
                &mut JointRows {
                    q: &mut q,
                    qd: &mut qd,
                    qdd: &mut qdd,
                    qddd: &mut qddd,
                },
            );
            if let Err(e) = rows {
                panic!("{e}");
            }
            std::hint::black_box((&q, &qd, &qdd, &qddd));
        });
    });
    group.sample_size(10);
    group.bench_function("with_task_position", |b| {
        b.iter(|| match sample(&traj, &robot, rate) {
            Ok(s) => std::hint::black_box(s.len()),
            Err(e) => panic!("{e}"),
        });
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(std::time::Duration::from_secs(3)).warm_up_time(std::time::Duration::from_secs(1));
    targets = sampling
}
criterion_main!(benches);
