//! Kinematics benchmarks: the straight-line code `robot!` generates against the same
//! kinematics evaluated by the runtime tape ([`RuntimeRobot`]), and, for the UR5, against the
//! `k` crate reading the same URDF.
//!
//! Groups (each with generated and tape side by side):
//!
//! * `fk`: task value (`order0`); for the UR5 also k's forward kinematics (full pose);
//! * `fk_jacobian`: task value + task Jacobian (`order1`), and for the UR5 also `pose`
//!   (position + rotation + geometric Jacobian) next to k's FK + geometric Jacobian, and the
//!   six `sin_cos` calls alone (the libm floor under every UR5 function);
//! * `derivatives_3`: value, Jacobian, second- and third-derivative tensors (`order3`);
//! * `task_rates`: the task vector and its first three time derivatives at a joint state (the
//!   checker's per-sample quantity): generated code through the tensors, the tape by Taylor
//!   arithmetic through forward kinematics.
//!
//! Every iteration takes the next of a fixed, deterministic set of configurations, so the
//! trigonometry sees varied inputs and nothing can be constant-folded. Before timing, setup
//! checks that generated code, tape and k agree (k's tool position, rotation and Jacobian to
//! 1e-9), so the comparison is like for like.
//!
//! Run with `cargo bench -p trajgen --bench kinematics`; results are in `docs/benchmarks.md`.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use trajgen::{Kinematics, LoadOptions, PoseData, RuntimeRobot, TaskDerivatives, TaskRates};

trajgen::robot!(struct Scorbot from "../robots/scorbot.toml");
trajgen::robot!(struct Ur5 from "../robots/ur5.urdf", tip = "tool0");

const SCORBOT_FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/scorbot.toml");
const UR5_FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/ur5.urdf");
const UR5_TIP: &str = "tool0";

/// Number of configurations cycled through (a power of two, so the index wraps with a mask).
const CONFIGS: usize = 16;

/// Deterministic joint configurations in [-π, π) (a fixed-seed xorshift, no dependency).
fn configurations<const N: usize>(seed: u64) -> [[f64; N]; CONFIGS] {
    let mut state = seed | 1;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        // 53 random bits → [0, 1) → [-π, π).
        ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * std::f64::consts::TAU
    };
    std::array::from_fn(|_| std::array::from_fn(|_| next()))
}

fn runtime_robot(path: &str, tip: Option<&str>) -> RuntimeRobot {
    let options = LoadOptions {
        tip: tip.map(str::to_owned),
        ..LoadOptions::default()
    };
    match RuntimeRobot::from_file(Path::new(path), &options) {
        Ok(robot) => robot,
        Err(e) => panic!("cannot open {path}: {e}"),
    }
}

/// The UR5 in the `k` crate: the chain from the URDF root to the tool link.
struct KArm {
    serial: k::SerialChain<f64>,
}

impl KArm {
    fn open() -> KArm {
        let chain = match k::Chain::<f64>::from_urdf_file(UR5_FILE) {
            Ok(chain) => chain,
            Err(e) => panic!("k cannot read {UR5_FILE}: {e}"),
        };
        let Some(tip) = chain.find_link(UR5_TIP) else {
            panic!("k finds no link {UR5_TIP} in {UR5_FILE}")
        };
        KArm {
            serial: k::SerialChain::from_end(tip),
        }
    }

    /// Forward kinematics: the tool pose.
    #[inline]
    fn fk(&self, q: &[f64]) -> k::Isometry3<f64> {
        self.serial.set_joint_positions_unchecked(q);
        let transforms = self.serial.update_transforms();
        match transforms.last() {
            Some(t) => *t,
            None => k::Isometry3::identity(),
        }
    }

    /// Forward kinematics and the geometric Jacobian (6×n, linear rows first, base frame).
    #[inline]
    fn fk_jacobian(&self, q: &[f64]) -> (k::Isometry3<f64>, k::nalgebra::DMatrix<f64>) {
        let pose = self.fk(q);
        (pose, k::jacobian(&self.serial))
    }
}

fn assert_close(what: &str, ours: f64, theirs: f64, tol: f64) {
    assert!(
        (ours - theirs).abs() <= tol,
        "{what}: ours {ours} vs {theirs} (difference {:e})",
        ours - theirs
    );
}

/// Setup checks, outside any timing: generated = tape (bit for bit is the design), and our
/// UR5 pose = k's pose and Jacobian to 1e-9.
fn check_agreement(scorbot: &RuntimeRobot, ur5: &RuntimeRobot, arm: &KArm) {
    for q in configurations::<{ Scorbot::DOF }>(1) {
        let mut generated = [0.0; Scorbot::OUTPUT_LEN[3]];
        Scorbot::order3(&q, &mut generated);
        let mut tape = TaskDerivatives::for_robot(scorbot, 3);
        scorbot.evaluate(&q, &mut tape);
        for (i, (&a, &b)) in generated.iter().zip(tape.as_slice()).enumerate() {
            assert_close(
                &format!("scorbot order3[{i}] generated vs tape"),
                a,
                b,
                1e-12,
            );
        }
    }
    let mut bitwise = true;
    for q in configurations::<{ Ur5::DOF }>(2) {
        let mut generated = [0.0; Ur5::OUTPUT_LEN[3]];
        Ur5::order3(&q, &mut generated);
        let mut tape = TaskDerivatives::for_robot(ur5, 3);
        ur5.evaluate(&q, &mut tape);
        for (i, (&a, &b)) in generated.iter().zip(tape.as_slice()).enumerate() {
            assert_close(&format!("ur5 order3[{i}] generated vs tape"), a, b, 1e-12);
            bitwise &= a.to_bits() == b.to_bits();
        }

        let mut pose = [0.0; trajgen::kinematics::kinematics::pose_len(Ur5::DOF)];
        Ur5::pose(&q, &mut pose);
        let mut tape_pose = PoseData::new(Ur5::DOF);
        ur5.pose(&q, &mut tape_pose);
        for (i, (&a, &b)) in pose.iter().zip(tape_pose.as_slice()).enumerate() {
            assert_close(&format!("ur5 pose[{i}] generated vs tape"), a, b, 1e-12);
            bitwise &= a.to_bits() == b.to_bits();
        }

        // The pose task value starts with the position; order0 and pose must agree on it.
        let mut value = [0.0; Ur5::OUTPUT_LEN[0]];
        Ur5::order0(&q, &mut value);
        for i in 0..3 {
            assert_close(
                &format!("ur5 order0[{i}] vs pose position"),
                value[i],
                pose[i],
                1e-12,
            );
        }

        let (iso, jac) = arm.fk_jacobian(&q);
        let t = iso.translation.vector;
        let r = iso.rotation.to_rotation_matrix();
        for i in 0..3 {
            assert_close(
                &format!("ur5 position[{i}] vs k at {q:?}"),
                pose[i],
                t[i],
                1e-9,
            );
            for j in 0..3 {
                assert_close(
                    &format!("ur5 rotation[{i}][{j}] vs k"),
                    pose[3 + 3 * i + j],
                    r[(i, j)],
                    1e-9,
                );
            }
        }
        assert_eq!(jac.shape(), (6, Ur5::DOF), "k's Jacobian shape");
        for row in 0..6 {
            for joint in 0..Ur5::DOF {
                let ours = pose[12 + row * Ur5::DOF + joint];
                assert_close(
                    &format!("ur5 jacobian[{row}][{joint}] vs k"),
                    ours,
                    jac[(row, joint)],
                    1e-9,
                );
            }
        }
    }
    if !bitwise {
        eprintln!("note: UR5 generated code and tape agree to 1e-12 but not bit for bit");
    }
}

/// Times `f` on the configurations in turn.
macro_rules! bench_cycle {
    ($group:expr, $id:expr, $configs:expr, |$q:ident| $body:expr) => {{
        let configs = $configs;
        $group.bench_function($id, |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) & (CONFIGS - 1);
                let $q = black_box(&configs[i]);
                $body
            })
        });
    }};
}

fn kinematics(c: &mut Criterion) {
    let scorbot = runtime_robot(SCORBOT_FILE, None);
    let ur5 = runtime_robot(UR5_FILE, Some(UR5_TIP));
    let arm = KArm::open();
    assert_eq!(Scorbot::DOF, 3);
    assert_eq!(Ur5::DOF, 6);
    assert_eq!(ur5.dof(), Ur5::DOF);
    assert_eq!(
        arm.serial.dof(),
        Ur5::DOF,
        "k's chain to {UR5_TIP} has another joint count"
    );
    // Builds every tape this benchmark uses, outside the timing.
    check_agreement(&scorbot, &ur5, &arm);

    let qs = configurations::<{ Scorbot::DOF }>(0x5c0b_0b07);
    let qu = configurations::<{ Ur5::DOF }>(0x0005_ee55);

    // Task value.
    {
        let mut group = c.benchmark_group("fk");
        let mut out = [0.0; Scorbot::OUTPUT_LEN[0]];
        bench_cycle!(group, BenchmarkId::new("scorbot", "generated"), qs, |q| {
            Scorbot::order0(q, &mut out);
            black_box(&out);
        });
        let mut td = TaskDerivatives::for_robot(&scorbot, 0);
        scorbot.evaluate(&qs[0], &mut td);
        bench_cycle!(group, BenchmarkId::new("scorbot", "tape"), qs, |q| {
            scorbot.evaluate(q, &mut td);
            black_box(&td);
        });
        let mut out = [0.0; Ur5::OUTPUT_LEN[0]];
        bench_cycle!(group, BenchmarkId::new("ur5", "generated"), qu, |q| {
            Ur5::order0(q, &mut out);
            black_box(&out);
        });
        let mut td = TaskDerivatives::for_robot(&ur5, 0);
        ur5.evaluate(&qu[0], &mut td);
        bench_cycle!(group, BenchmarkId::new("ur5", "tape"), qu, |q| {
            ur5.evaluate(q, &mut td);
            black_box(&td);
        });
        // k's forward kinematics (tool pose as an isometry), for reference.
        bench_cycle!(group, BenchmarkId::new("ur5", "k_pose"), qu, |q| {
            black_box(arm.fk(q));
        });
        group.finish();
    }

    // Task value + task Jacobian; for the UR5 also pose + geometric Jacobian, and k.
    {
        let mut group = c.benchmark_group("fk_jacobian");
        let mut out = [0.0; Scorbot::OUTPUT_LEN[1]];
        bench_cycle!(group, BenchmarkId::new("scorbot", "generated"), qs, |q| {
            Scorbot::order1(q, &mut out);
            black_box(&out);
        });
        let mut td = TaskDerivatives::for_robot(&scorbot, 1);
        scorbot.evaluate(&qs[0], &mut td);
        bench_cycle!(group, BenchmarkId::new("scorbot", "tape"), qs, |q| {
            scorbot.evaluate(q, &mut td);
            black_box(&td);
        });
        let mut out = [0.0; Ur5::OUTPUT_LEN[1]];
        bench_cycle!(group, BenchmarkId::new("ur5", "generated"), qu, |q| {
            Ur5::order1(q, &mut out);
            black_box(&out);
        });
        let mut td = TaskDerivatives::for_robot(&ur5, 1);
        ur5.evaluate(&qu[0], &mut td);
        bench_cycle!(group, BenchmarkId::new("ur5", "tape"), qu, |q| {
            ur5.evaluate(q, &mut td);
            black_box(&td);
        });
        let mut out = [0.0; trajgen::kinematics::kinematics::pose_len(Ur5::DOF)];
        bench_cycle!(group, BenchmarkId::new("ur5_pose", "generated"), qu, |q| {
            Ur5::pose(q, &mut out);
            black_box(&out);
        });
        let mut pd = PoseData::new(Ur5::DOF);
        ur5.pose(&qu[0], &mut pd);
        bench_cycle!(group, BenchmarkId::new("ur5_pose", "tape"), qu, |q| {
            ur5.pose(q, &mut pd);
            black_box(&pd);
        });
        bench_cycle!(group, BenchmarkId::new("ur5_pose", "k"), qu, |q| {
            black_box(arm.fk_jacobian(q));
        });
        // The floor under every UR5 function: the six `sin_cos` calls alone (libm).
        let mut trig = [(0.0, 0.0); Ur5::DOF];
        bench_cycle!(
            group,
            BenchmarkId::new("ur5_pose", "sin_cos_only"),
            qu,
            |q| {
                for (t, x) in trig.iter_mut().zip(q) {
                    *t = x.sin_cos();
                }
                black_box(&trig);
            }
        );
        group.finish();
    }

    // Value, Jacobian, second- and third-derivative tensors.
    {
        let mut group = c.benchmark_group("derivatives_3");
        let mut out = [0.0; Scorbot::OUTPUT_LEN[3]];
        bench_cycle!(group, BenchmarkId::new("scorbot", "generated"), qs, |q| {
            Scorbot::order3(q, &mut out);
            black_box(&out);
        });
        let mut td = TaskDerivatives::for_robot(&scorbot, 3);
        scorbot.evaluate(&qs[0], &mut td);
        bench_cycle!(group, BenchmarkId::new("scorbot", "tape"), qs, |q| {
            scorbot.evaluate(q, &mut td);
            black_box(&td);
        });
        let mut out = [0.0; Ur5::OUTPUT_LEN[3]];
        bench_cycle!(group, BenchmarkId::new("ur5", "generated"), qu, |q| {
            Ur5::order3(q, &mut out);
            black_box(&out);
        });
        let mut td = TaskDerivatives::for_robot(&ur5, 3);
        ur5.evaluate(&qu[0], &mut td);
        bench_cycle!(group, BenchmarkId::new("ur5", "tape"), qu, |q| {
            ur5.evaluate(q, &mut td);
            black_box(&td);
        });
        group.finish();
    }

    // The task vector and its first three time derivatives at a joint state (what the checker
    // computes per sample): the generated code's default through the order-3 tensors and
    // their contractions, and the tape's Taylor arithmetic through forward kinematics.
    {
        let mut group = c.benchmark_group("task_rates");
        let rates = |n: usize, k: usize| -> Vec<f64> {
            (0..n).map(|j| 0.3 + 0.1 * (j + k) as f64).collect()
        };
        for (name, generated, runtime, configs) in [
            (
                "scorbot",
                &Scorbot as &dyn Kinematics,
                &scorbot,
                qs.iter().map(|q| q.to_vec()).collect::<Vec<_>>(),
            ),
            (
                "ur5",
                &Ur5 as &dyn Kinematics,
                &ur5,
                qu.iter().map(|q| q.to_vec()).collect::<Vec<_>>(),
            ),
        ] {
            let n = generated.dof();
            let (qd, qdd, qddd) = (rates(n, 0), rates(n, 1), rates(n, 2));
            let mut out = TaskRates::for_robot(generated);
            bench_cycle!(
                group,
                BenchmarkId::new(name, "generated_tensors"),
                &configs,
                |q| {
                    generated.task_rates(q, &qd, &qdd, &qddd, &mut out);
                    black_box(&out);
                }
            );
            let mut out = TaskRates::for_robot(runtime);
            bench_cycle!(
                group,
                BenchmarkId::new(name, "tape_taylor"),
                &configs,
                |q| {
                    runtime.task_rates(q, &qd, &qdd, &qddd, &mut out);
                    black_box(&out);
                }
            );
        }
        group.finish();
    }
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(50)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
}

criterion_group! {
    name = benches;
    config = config();
    targets = kinematics
}
criterion_main!(benches);
