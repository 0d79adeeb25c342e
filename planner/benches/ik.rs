//! Inverse-kinematics benchmark: one UR5 pose solve (position + rotation, 6 joints) from a
//! seed within 0.5 rad per joint of a configuration reaching the target, with the generated
//! kinematics (`robot!`) and with the runtime tape (`RuntimeRobot`) of the same URDF.
//!
//! Every iteration takes the next of 64 fixed (target, seed) pairs: targets are the tool poses
//! of deterministic pseudo-random configurations within the joint limits, seeds those
//! configurations perturbed by up to ±0.5 rad per joint (a fixed-seed xorshift, the same in
//! every run). Pairs that the solver does not solve are replaced during setup, so every timed
//! call is a successful solve; setup also checks every solution by forward kinematics.
//!
//! Groups:
//!
//! * `ik_solve/ur5/generated`, `ik_solve/ur5/tape`: [`IkSolver::solve_into`] with default
//!   settings (task tolerance 1e-10): steps by Cholesky solves of the Gram matrix, the SVD
//!   only where those would be ill conditioned;
//! * `ik_solve/ur5/generated_svd_only`: the same with every step by the SVD
//!   (`always_svd`), to show what the shortcut saves;
//! * `rotation_to_rpy/ours`, `rotation_to_rpy/nalgebra`: roll-pitch-yaw of 64 rotations by
//!   [`rotation_to_rpy`] and by nalgebra's `Rotation3::euler_angles`, per rotation.
//!
//! Setup also prints how well each of the two roll-pitch-yaw conversions rebuilds its rotation
//! near gimbal lock (the reason `rotation_to_rpy` is not nalgebra's).
//!
//! Run with `nice -n -19 taskset -c 1 cargo bench -p trajgen --bench ik`.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nalgebra::{Matrix3, Rotation3};
use trajgen::ik::{IkSettings, IkSolver, IkTarget, rotation_to_rpy, rpy_to_rotation};
use trajgen::{Kinematics, LoadOptions, PoseData, RuntimeRobot};

trajgen::robot!(struct Ur5 from "../robots/ur5.urdf", tip = "tool0", max_order = 1);

const UR5_FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/ur5.urdf");

/// Number of (target, seed) pairs cycled through (a power of two: the index wraps by a mask).
const PAIRS: usize = 64;

/// Deterministic numbers in [0, 1) (xorshift64).
struct Xorshift(u64);

impl Xorshift {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A (target, seed) pair: the pose of a random configuration within the limits, and that
/// configuration perturbed by up to ±0.5 rad per joint (clamped into the limits).
fn pair<K: Kinematics>(kin: &K, rng: &mut Xorshift) -> (IkTarget, [f64; 6]) {
    let limits = kin.joint_limits();
    let mut truth = [0.0; 6];
    let mut seed = [0.0; 6];
    for j in 0..6 {
        let [lo, hi] = limits[j]
            .position
            .unwrap_or([-std::f64::consts::PI, std::f64::consts::PI]);
        truth[j] = lo + (hi - lo) * rng.next();
        seed[j] = (truth[j] + (rng.next() - 0.5)).max(lo).min(hi);
    }
    let mut pose = PoseData::new(6);
    kin.pose(&truth, &mut pose);
    (IkTarget::pose(pose.position(), pose.rotation()), seed)
}

/// `PAIRS` pairs that the default solver solves, each solution verified by FK.
fn pairs(kin: &Ur5) -> Vec<(IkTarget, [f64; 6])> {
    let mut rng = Xorshift(0x1c_5eed_0005);
    let mut ik = match IkSolver::new(kin, IkSettings::default()) {
        Ok(ik) => ik,
        Err(e) => panic!("{e}"),
    };
    let mut out = Vec::new();
    let mut skipped = 0;
    while out.len() < PAIRS {
        let (target, seed) = pair(kin, &mut rng);
        let mut q = [0.0; 6];
        match ik.solve_into(&target, &seed, &mut q) {
            Ok(stats) => {
                let check = match ik.task_error(&target, &q) {
                    Ok(e) => e,
                    Err(e) => panic!("{e}"),
                };
                assert!(check <= 1e-10 && stats.task_error <= 1e-10);
                out.push((target, seed));
            }
            Err(_) => skipped += 1,
        }
    }
    if skipped > 0 {
        eprintln!("note: {skipped} unsolved pairs replaced during setup");
    }
    out
}

fn runtime_ur5() -> RuntimeRobot {
    let options = LoadOptions {
        tip: Some("tool0".into()),
        ..LoadOptions::default()
    };
    match RuntimeRobot::from_file(Path::new(UR5_FILE), &options) {
        Ok(robot) => robot,
        Err(e) => panic!("cannot open {UR5_FILE}: {e}"),
    }
}

/// Mean iterations and share of SVD steps over the pairs, for the record.
fn describe<K: Kinematics + ?Sized>(
    name: &str,
    ik: &mut IkSolver<'_, K>,
    set: &[(IkTarget, [f64; 6])],
) {
    let (mut iterations, mut svd, mut escapes) = (0, 0, 0);
    let mut q = [0.0; 6];
    for (target, seed) in set {
        match ik.solve_into(target, seed, &mut q) {
            Ok(stats) => {
                iterations += stats.iterations;
                svd += stats.svd_steps;
                escapes += stats.saddle_escapes;
            }
            Err(e) => panic!("{name}: {e}"),
        }
    }
    eprintln!(
        "{name}: {PAIRS} pairs, mean {:.2} iterations per solve, {:.1} % of steps by SVD, \
         {escapes} saddle escapes",
        iterations as f64 / PAIRS as f64,
        100.0 * svd as f64 / iterations.max(1) as f64
    );
}

fn ik(c: &mut Criterion) {
    let set = pairs(&Ur5);
    let tape = runtime_ur5();
    let svd_only = IkSettings {
        always_svd: true,
        ..IkSettings::default()
    };
    let mut generated = match IkSolver::new(&Ur5, IkSettings::default()) {
        Ok(ik) => ik,
        Err(e) => panic!("{e}"),
    };
    let mut generated_svd = match IkSolver::new(&Ur5, svd_only) {
        Ok(ik) => ik,
        Err(e) => panic!("{e}"),
    };
    let mut runtime = match IkSolver::new(&tape, IkSettings::default()) {
        Ok(ik) => ik,
        Err(e) => panic!("{e}"),
    };
    // Builds the tape's pose program outside the timing, and records the iteration counts.
    describe("generated", &mut generated, &set);
    describe("generated_svd_only", &mut generated_svd, &set);
    describe("tape", &mut runtime, &set);

    let mut group = c.benchmark_group("ik_solve");
    let mut q = [0.0; 6];
    macro_rules! bench {
        ($id:expr, $solver:expr) => {{
            let mut i = 0;
            group.bench_function(BenchmarkId::new("ur5", $id), |b| {
                b.iter(|| {
                    i = (i + 1) & (PAIRS - 1);
                    let (target, seed) = black_box(&set[i]);
                    let stats = $solver.solve_into(target, seed, &mut q);
                    black_box((&stats, &q));
                })
            });
        }};
    }
    bench!("generated", generated);
    bench!("generated_svd_only", generated_svd);
    bench!("tape", runtime);
    group.finish();
}

/// nalgebra's roll, pitch, yaw of a rotation (rows).
fn nalgebra_rpy(r: &[[f64; 3]; 3]) -> [f64; 3] {
    let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_fn(|i, j| r[i][j]));
    let (roll, pitch, yaw) = rotation.euler_angles();
    [roll, pitch, yaw]
}

/// Roll, pitch, yaw by the task vector's formulas (`trajgen_kinematics::model`; what
/// `rotation_to_rpy` computed up to 8144a28): roll = atan2(r₃₂, r₃₃), yaw = atan2(r₂₁, r₁₁).
fn task_vector_rpy(r: &[[f64; 3]; 3]) -> [f64; 3] {
    let roll = r[2][1].atan2(r[2][2]);
    let pitch = (-r[2][0]).atan2((r[0][0] * r[0][0] + r[1][0] * r[1][0]).sqrt());
    let yaw = r[1][0].atan2(r[0][0]);
    [roll, pitch, yaw]
}

/// Largest entry of `R(rpy(R)) − R` over rotations at `pitch = ±(π/2 − d)`, per distance `d`
/// from gimbal lock, for the three conversions; and the exactly locked rotations at ±π/2.
///
/// The rotations carry rounding like any computed one: `(R·Q)·Qᵀ` for a fixed rotation `Q`
/// (multiplied out, as forward kinematics multiplies), so their entries that vanish at the
/// lock are rounding noise there rather than exact products of `cos(pitch)`.
fn rpy_accuracy() {
    let rebuild_error = |rpy: fn(&[[f64; 3]; 3]) -> [f64; 3], r: &[[f64; 3]; 3]| {
        let back = rpy_to_rotation(rpy(r));
        (0..9).fold(0.0f64, |m, k| {
            m.max((back[k / 3][k % 3] - r[k / 3][k % 3]).abs())
        })
    };
    let mul = |a: &[[f64; 3]; 3], b: &[[f64; 3]; 3], transpose_b: bool| -> [[f64; 3]; 3] {
        std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let b_kj = |k: usize| if transpose_b { b[j][k] } else { b[k][j] };
                (0..3).map(|k| a[i][k] * b_kj(k)).sum()
            })
        })
    };
    let q = rpy_to_rotation([0.7, -0.4, 1.9]);
    let mut rng = Xorshift(0x5eed_0e01);
    for exponent in [1, 2, 4, 6, 8, 10, 12, 14] {
        let distance = 10f64.powi(-exponent);
        let (mut ours, mut theirs, mut task) = (0.0f64, 0.0f64, 0.0f64);
        for k in 0..1000 {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            let roll = std::f64::consts::PI * (2.0 * rng.next() - 1.0);
            let yaw = std::f64::consts::PI * (2.0 * rng.next() - 1.0);
            let exact =
                rpy_to_rotation([roll, sign * (std::f64::consts::FRAC_PI_2 - distance), yaw]);
            let r = mul(&mul(&exact, &q, false), &q, true);
            ours = ours.max(rebuild_error(rotation_to_rpy, &r));
            theirs = theirs.max(rebuild_error(nalgebra_rpy, &r));
            task = task.max(rebuild_error(task_vector_rpy, &r));
        }
        eprintln!(
            "rpy at 1e-{exponent} rad from gimbal lock: R(rpy(R)) off by {ours:.1e} \
             (rotation_to_rpy), {theirs:.1e} (nalgebra euler_angles), {task:.1e} (task-vector \
             formulas), worst of 1000"
        );
    }
    let (s, c) = 0.5f64.sin_cos();
    for (name, r) in [
        ("+π/2", [[0.0, s, c], [0.0, c, -s], [-1.0, 0.0, 0.0]]),
        ("−π/2", [[0.0, -s, -c], [0.0, c, -s], [1.0, 0.0, 0.0]]),
    ] {
        eprintln!(
            "rpy at exact gimbal lock, pitch {name}, roll ∓ yaw = 0.5: R(rpy(R)) off by {:.1e} \
             (rotation_to_rpy), {:.1e} (nalgebra euler_angles), {:.1e} (task-vector formulas)",
            rebuild_error(rotation_to_rpy, &r),
            rebuild_error(nalgebra_rpy, &r),
            rebuild_error(task_vector_rpy, &r)
        );
    }
}

/// Roll-pitch-yaw conversions, per rotation (64 random rotations in turn).
fn rpy(c: &mut Criterion) {
    rpy_accuracy();
    let mut rng = Xorshift(0x5eed_0e02);
    let rotations: Vec<[[f64; 3]; 3]> = (0..PAIRS)
        .map(|_| {
            let mut angle = |scale: f64| scale * (2.0 * rng.next() - 1.0);
            rpy_to_rotation([angle(3.1), angle(1.5), angle(3.1)])
        })
        .collect();
    let mut group = c.benchmark_group("rotation_to_rpy");
    let mut i = 0;
    group.bench_function("ours", |b| {
        b.iter(|| {
            i = (i + 1) & (PAIRS - 1);
            black_box(rotation_to_rpy(black_box(&rotations[i])))
        })
    });
    group.bench_function("nalgebra", |b| {
        b.iter(|| {
            i = (i + 1) & (PAIRS - 1);
            black_box(nalgebra_rpy(black_box(&rotations[i])))
        })
    });
    group.finish();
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
    targets = ik, rpy
}
criterion_main!(benches);
