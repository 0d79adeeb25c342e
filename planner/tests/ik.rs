//! Numerical inverse kinematics (thesis Sec. 3.3.2, App. B–C), measured:
//!
//! * App. C: the planar 2R from q0 = [1, 1] follows a path between both singular poses (links
//!   folded, links stretched) by continuation, within 1e-4 at every sample, without a stall;
//! * random reachable targets of the UR5 (pose) and the 7-joint iiwa (pose, redundant) from seeds
//!   within 0.5 rad per joint: success rate ≥ 99.5 % at 1e-10, every solution checked by its
//!   own forward kinematics and the joint limits, the iiwa's solutions near their seeds;
//! * unreachable targets (twice the reach) are errors saying "out of reach", never solutions;
//! * targets reachable only outside the joint limits are joint-limit errors;
//! * solves at and near singular poses (UR5 wrist, stretched arm) stay bounded;
//! * invalid input (NaN, wrong lengths) is a typed error; results are deterministic.

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trajgen::ik::{
    IkContinuation, IkError, IkFailure, IkSettings, IkSolver, IkTarget, rotation_to_rpy,
    rpy_to_rotation, solve_path,
};
use trajgen::{Kinematics, LoadOptions, PoseData, RuntimeRobot, TaskDerivatives};

trajgen::robot!(struct Planar2R from "../robots/planar2r.toml", max_order = 1);
trajgen::robot!(struct Ur5 from "../robots/ur5.urdf", tip = "tool0", max_order = 1);
trajgen::robot!(struct Iiwa7 from "../robots/iiwa7.toml", max_order = 1);
trajgen::robot!(struct Scorbot from "../robots/scorbot.toml", max_order = 1);

const TOL: f64 = 1e-10;

fn solver<K: Kinematics + ?Sized>(kin: &K, settings: IkSettings) -> IkSolver<'_, K> {
    match IkSolver::new(kin, settings) {
        Ok(s) => s,
        Err(e) => panic!("cannot build the solver: {e}"),
    }
}

fn pose_of<K: Kinematics + ?Sized>(kin: &K, q: &[f64]) -> PoseData {
    let mut pose = PoseData::new(kin.dof());
    kin.pose(q, &mut pose);
    pose
}

/// The pose target of configuration `q`.
fn pose_target<K: Kinematics + ?Sized>(kin: &K, q: &[f64]) -> IkTarget {
    let pose = pose_of(kin, q);
    IkTarget::pose(pose.position(), pose.rotation())
}

/// Task error of `q` for `target`, computed independently of the solver: position distance,
/// and the rotation angle from the Frobenius distance of the rotation matrices
/// (‖R − R_t‖_F = 2√2·sin(θ/2)).
fn independent_error<K: Kinematics + ?Sized>(kin: &K, target: &IkTarget, q: &[f64]) -> f64 {
    let pose = pose_of(kin, q);
    let p = pose.position();
    let pt = target.target_position();
    let dp2: f64 = (0..3).map(|k| (p[k] - pt[k]) * (p[k] - pt[k])).sum();
    let angle = match target {
        IkTarget::Position(_) => 0.0,
        IkTarget::Pose { rotation, .. } => {
            let r = pose.rotation();
            let frob: f64 = (0..3)
                .flat_map(|i| (0..3).map(move |j| (i, j)))
                .map(|(i, j)| (r[i][j] - rotation[i][j]).powi(2))
                .sum::<f64>()
                .sqrt();
            2.0 * (frob / (2.0 * 2f64.sqrt())).min(1.0).asin()
        }
    };
    (dp2 + angle * angle).sqrt()
}

/// Joint values within the position limits?
fn within_limits<K: Kinematics + ?Sized>(kin: &K, q: &[f64]) -> bool {
    kin.joint_limits()
        .iter()
        .zip(q)
        .all(|(l, &v)| l.position.is_none_or(|[lo, hi]| lo <= v && v <= hi))
}

/// A uniformly random configuration within the limits (±π where a joint has none).
fn random_configuration<K: Kinematics + ?Sized>(kin: &K, rng: &mut ChaCha8Rng) -> Vec<f64> {
    kin.joint_limits()
        .iter()
        .map(|l| {
            let [lo, hi] = l.position.unwrap_or([-PI, PI]);
            rng.random_range(lo..=hi)
        })
        .collect()
}

/// `q` perturbed by up to ±`radius` per joint, clamped into the limits.
fn perturbed<K: Kinematics + ?Sized>(
    kin: &K,
    q: &[f64],
    radius: f64,
    rng: &mut ChaCha8Rng,
) -> Vec<f64> {
    q.iter()
        .zip(kin.joint_limits())
        .map(|(&v, l)| {
            let v = v + rng.random_range(-radius..=radius);
            match l.position {
                Some([lo, hi]) => v.max(lo).min(hi),
                None => v,
            }
        })
        .collect()
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Solves a UR5 target path by continuation from `q0`, checks every solution against its
/// target by forward kinematics, and returns the solutions with the largest joint-space
/// step between consecutive ones (from `q0` to the first included).
fn solve_ur5_path(targets: &[IkTarget], q0: &[f64]) -> (Vec<Vec<f64>>, f64) {
    let solutions = match solve_path(&Ur5, IkSettings::default(), targets, q0) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    let mut largest = 0.0f64;
    let mut previous = q0.to_vec();
    for (target, q) in targets.iter().zip(&solutions) {
        assert!(independent_error(&Ur5, target, q) <= TOL * 1.01);
        largest = largest.max(distance(q, &previous));
        previous = q.clone();
    }
    (solutions, largest)
}

/// Outcome of a batch of random seeded solves.
#[derive(Debug, Default)]
struct Batch {
    solved: usize,
    total: usize,
    worst_error: f64,
    iterations: usize,
    max_iterations: usize,
    svd_steps: usize,
    /// Largest ‖q − seed‖ / max(‖q_true − seed‖, 1e-3) over the solutions.
    worst_seed_ratio: f64,
    largest_seed_distance: f64,
    failures: Vec<IkError>,
}

/// Solve `count` random reachable pose targets from seeds within `radius` of the true
/// configuration; verify every solution by forward kinematics and limits.
fn random_batch<K: Kinematics + ?Sized>(kin: &K, count: usize, radius: f64, seed: u64) -> Batch {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut ik = solver(kin, IkSettings::default());
    let mut batch = Batch::default();
    let mut q = vec![0.0; kin.dof()];
    for k in 0..count {
        let truth = random_configuration(kin, &mut rng);
        let seed_q = perturbed(kin, &truth, radius, &mut rng);
        // Half the targets as rotation matrices, half as roll-pitch-yaw from the task vector.
        let target = if k % 2 == 0 {
            pose_target(kin, &truth)
        } else {
            let mut td = TaskDerivatives::for_robot(kin, 0);
            kin.evaluate(&truth, &mut td);
            match IkTarget::from_task_value(kin.task(), td.value()) {
                Ok(t) => t,
                Err(e) => panic!("task vector: {e}"),
            }
        };
        batch.total += 1;
        match ik.solve_into(&target, &seed_q, &mut q) {
            Ok(stats) => {
                let err = independent_error(kin, &target, &q);
                assert!(
                    err <= TOL * (1.0 + 1e-6) + 1e-15,
                    "{}: solution {q:?} has task error {err:e}",
                    kin.name()
                );
                assert!(
                    (stats.task_error - err).abs() <= 1e-13,
                    "reported error {} vs {err}",
                    stats.task_error
                );
                assert!(
                    within_limits(kin, &q),
                    "{}: {q:?} outside limits",
                    kin.name()
                );
                batch.solved += 1;
                batch.worst_error = batch.worst_error.max(err);
                batch.iterations += stats.iterations;
                batch.max_iterations = batch.max_iterations.max(stats.iterations);
                batch.svd_steps += stats.svd_steps;
                let d = distance(&q, &seed_q);
                batch.largest_seed_distance = batch.largest_seed_distance.max(d);
                let ratio = d / distance(&truth, &seed_q).max(1e-3);
                batch.worst_seed_ratio = batch.worst_seed_ratio.max(ratio);
            }
            Err(e) => {
                assert!(
                    e.task_error > TOL,
                    "an error with task error {}",
                    e.task_error
                );
                assert!(within_limits(kin, &e.closest));
                batch.failures.push(e);
            }
        }
    }
    batch
}

fn report(name: &str, b: &Batch) -> f64 {
    let rate = b.solved as f64 / b.total as f64;
    eprintln!(
        "{name}: solved {}/{} = {:.2} %, worst task error {:.2e}, mean iterations {:.2}, max {}, \
         SVD steps {:.1} % of all, largest ‖q − seed‖ {:.3}, worst ‖q − seed‖/‖q_true − seed‖ {:.3}",
        b.solved,
        b.total,
        100.0 * rate,
        b.worst_error,
        b.iterations as f64 / b.solved.max(1) as f64,
        b.max_iterations,
        100.0 * b.svd_steps as f64 / b.iterations.max(1) as f64,
        b.largest_seed_distance,
        b.worst_seed_ratio,
    );
    for e in b.failures.iter().take(10) {
        eprintln!("  failure: {e}");
    }
    rate
}

// ---------------------------------------------------------------- App. C

/// Thesis App. C: a two-link arm (L1 = L2 = 1) from q0 = [1, 1] along a path from the folded
/// pose (tool at the base, q2 = ±π) out to the stretched pose (|p| = 2, q2 = 0) and back along
/// an arc-shaped curve: every sample within 1e-4 (App. C's ε; we ask 1e-10), no stall, and the
/// elbow keeps its side between the two singular poses.
#[test]
fn app_c_planar_2r_moves_between_both_singular_poses_without_deadlock() {
    let kin = Planar2R;
    let samples = 500;
    let phi = PI / 4.0;
    let mut targets = Vec::new();
    // Out: straight from the folded pose (the origin) to the stretched pose at radius 2.
    for k in 0..=samples {
        let r = 2.0 * k as f64 / samples as f64;
        targets.push(IkTarget::position([r * phi.cos(), r * phi.sin(), 0.0]));
    }
    // Back: a curve through the interior to the folded pose, turning by π/2 on the way.
    for k in 1..=samples {
        let s = k as f64 / samples as f64;
        let r = 2.0 * (1.0 - s);
        let angle = phi + FRAC_PI_2 * (PI * s).sin();
        targets.push(IkTarget::position([r * angle.cos(), r * angle.sin(), 0.0]));
    }
    let settings = IkSettings::default();
    let mut path = match IkContinuation::new(&kin, settings, &[1.0, 1.0]) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    };
    let mut worst = 0.0f64;
    let mut max_iterations = 0;
    let mut solutions = Vec::new();
    for (k, target) in targets.iter().enumerate() {
        let q = match path.solve_next(target) {
            Ok(q) => q.to_vec(),
            Err(e) => panic!("App. C stalled at sample {k}: {e}"),
        };
        let err = independent_error(&kin, target, &q);
        assert!(err <= 1e-4, "sample {k}: task error {err:e}");
        worst = worst.max(err);
        if let Some(stats) = path.last_stats() {
            max_iterations = max_iterations.max(stats.iterations);
        }
        solutions.push(q);
    }
    // The singular poses are really reached.
    let folded = &solutions[0];
    let stretched = &solutions[samples];
    assert!(((folded[1].abs() - PI).abs()) < 1e-4, "folded: {folded:?}");
    assert!(stretched[1].abs() < 1e-4, "stretched: {stretched:?}");
    // Between the singular poses the elbow keeps its side (no branch flip).
    for leg in [1..samples, samples + 1..2 * samples] {
        let side = solutions[leg.start][1].sin().signum();
        for k in leg {
            assert_eq!(
                solutions[k][1].sin().signum(),
                side,
                "elbow flipped at sample {k}: {:?}",
                solutions[k]
            );
        }
    }
    // Continuity: consecutive interior solutions are close.
    let mut largest_jump = 0.0f64;
    for k in 2..2 * samples {
        if k != samples && k != samples + 1 {
            largest_jump = largest_jump.max(distance(&solutions[k], &solutions[k - 1]));
        }
    }
    eprintln!(
        "App. C: {} samples, worst task error {worst:.2e}, max iterations {max_iterations}, \
         largest joint change between interior samples {largest_jump:.4} rad, folded q = {:?}, \
         stretched q = {:?}",
        targets.len(),
        folded,
        stretched
    );
    assert!(largest_jump < 0.2, "a jump of {largest_jump} rad");
}

/// The same path with the thesis's tolerance ε = 1e-4, through `solve_path`.
#[test]
fn app_c_with_the_thesis_tolerance() {
    let targets: Vec<IkTarget> = (0..=200)
        .map(|k| {
            let r = 2.0 * k as f64 / 200.0;
            IkTarget::position([r, 0.0, 0.0])
        })
        .collect();
    let settings = IkSettings {
        task_tolerance: 1e-4,
        ..IkSettings::default()
    };
    let solutions = match solve_path(&Planar2R, settings, &targets, &[1.0, 1.0]) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(solutions.len(), targets.len());
    for (target, q) in targets.iter().zip(&solutions) {
        assert!(independent_error(&Planar2R, target, q) <= 1e-4);
    }
}

// ---------------------------------------------------------------- random reachable targets

#[test]
fn ur5_random_pose_targets_from_nearby_seeds() {
    assert_eq!(Ur5.task(), trajgen::TaskKind::Pose);
    let batch = random_batch(&Ur5, 2000, 0.5, 0x0005_ee55);
    let rate = report("UR5 (pose, generated)", &batch);
    assert!(rate >= 0.995, "UR5 success rate {rate}");
}

#[test]
fn iiwa7_random_pose_targets_stay_near_their_seeds() {
    assert_eq!(Iiwa7.task(), trajgen::TaskKind::Pose);
    assert_eq!(Iiwa7.dof(), 7);
    let batch = random_batch(&Iiwa7, 2000, 0.5, 0x0071_1aa7);
    let rate = report("iiwa7 (pose, 7 joints)", &batch);
    assert!(rate >= 0.995, "iiwa7 success rate {rate}");
    // Minimum-norm steps plus the null-space pull: never much further from the seed than the
    // configuration the target came from (which is at most 0.5·√7 ≈ 1.32 away).
    assert!(
        batch.largest_seed_distance <= 2.0,
        "a solution {} from its seed",
        batch.largest_seed_distance
    );
    assert!(
        batch.worst_seed_ratio <= 2.0,
        "worst ratio {}",
        batch.worst_seed_ratio
    );
}

/// The runtime tape evaluates the same arithmetic as the generated code, so the solver gives the
/// same solutions bit for bit.
#[test]
fn runtime_tape_gives_the_same_solutions_as_generated_code() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/ur5.urdf");
    let options = LoadOptions {
        tip: Some("tool0".into()),
        ..LoadOptions::default()
    };
    let tape = match RuntimeRobot::from_file(&path, &options) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut generated = solver(&Ur5, IkSettings::default());
    let mut runtime = solver(&tape, IkSettings::default());
    for _ in 0..50 {
        let truth = random_configuration(&Ur5, &mut rng);
        let seed = perturbed(&Ur5, &truth, 0.3, &mut rng);
        let target = pose_target(&Ur5, &truth);
        let a = generated.solve(&target, &seed).map(|s| s.q);
        let b = runtime.solve(&target, &seed).map(|s| s.q);
        match (&a, &b) {
            (Ok(x), Ok(y)) => assert_eq!(x, y, "generated and tape solutions differ"),
            (Err(x), Err(y)) => assert_eq!(x.reason, y.reason),
            _ => panic!("generated {a:?} vs tape {b:?}"),
        }
    }
}

#[test]
fn cholesky_solves_and_full_svd_agree() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut fast = solver(&Ur5, IkSettings::default());
    let mut svd = solver(
        &Ur5,
        IkSettings {
            always_svd: true,
            ..IkSettings::default()
        },
    );
    let mut agree = 0;
    for _ in 0..200 {
        let truth = random_configuration(&Ur5, &mut rng);
        let seed = perturbed(&Ur5, &truth, 0.2, &mut rng);
        let target = pose_target(&Ur5, &truth);
        if let (Ok(a), Ok(b)) = (fast.solve(&target, &seed), svd.solve(&target, &seed)) {
            assert_eq!(b.stats.svd_steps, b.stats.iterations);
            assert!(a.stats.iterations == b.stats.iterations, "{a:?} vs {b:?}");
            assert!(distance(&a.q, &b.q) < 1e-8, "{:?} vs {:?}", a.q, b.q);
            agree += 1;
        }
    }
    assert!(agree >= 195, "only {agree} of 200 solved by both");
}

#[test]
fn rpy_targets_reproduce_their_roll_pitch_yaw() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut ik = solver(&Ur5, IkSettings::default());
    let mut checked = 0;
    for _ in 0..100 {
        let truth = random_configuration(&Ur5, &mut rng);
        let seed = perturbed(&Ur5, &truth, 0.2, &mut rng);
        let value = Ur5::task_value(&match <[f64; 6]>::try_from(truth.as_slice()) {
            Ok(a) => a,
            Err(_) => panic!("six joints"),
        });
        let target = IkTarget::pose_rpy(
            [value[0], value[1], value[2]],
            [value[3], value[4], value[5]],
        );
        let Ok(solution) = ik.solve(&target, &seed) else {
            continue;
        };
        let q: [f64; 6] = match solution.q.as_slice().try_into() {
            Ok(a) => a,
            Err(_) => panic!("six joints"),
        };
        let got = Ur5::task_value(&q);
        if value[4].abs() < 1.5 {
            for k in 0..6 {
                let mut d = got[k] - value[k];
                if k >= 3 {
                    d = (d + PI).rem_euclid(2.0 * PI) - PI;
                }
                assert!(d.abs() < 1e-9, "task value {k}: {got:?} vs {value:?}");
            }
            checked += 1;
        }
    }
    assert!(checked > 80, "{checked}");
    // RPY helpers invert each other, also at gimbal lock (pitch = π/2) up to roll − yaw.
    let r = rpy_to_rotation([0.3, FRAC_PI_2, -0.2]);
    let back = rpy_to_rotation(rotation_to_rpy(&r));
    for i in 0..3 {
        for j in 0..3 {
            assert!((r[i][j] - back[i][j]).abs() < 1e-12);
        }
    }
}

/// Orientation by rotation matrices: a path of roll-pitch-yaw targets whose roll runs across ±π
/// and whose pitch ends exactly at gimbal lock (π/2) is followed without a jump, and the last
/// solution has the target rotation matrix.
#[test]
fn rpy_wrap_and_gimbal_lock_do_not_disturb_the_solve() {
    let q0 = [0.3, -1.6, 2.0, -1.9, -1.5, 0.4];
    let value = Ur5::task_value(&q0);
    let [x, y, z, roll0, pitch0, yaw0] = value;
    // Roll from its start (near π) across +π, where the task vector's roll wraps to −π, and
    // pitch to π/2, where roll and yaw are no longer separately defined; yaw turns a little.
    let (roll1, pitch1, yaw1) = (roll0 + 0.4, FRAC_PI_2, yaw0 + 0.3);
    assert!(
        roll0 < PI && roll1 > PI,
        "the path must cross roll = π: {roll0}"
    );
    let steps = 300;
    let targets: Vec<IkTarget> = (0..=steps)
        .map(|k| {
            let s = k as f64 / steps as f64;
            IkTarget::pose_rpy(
                [x, y, z],
                [
                    roll0 + s * (roll1 - roll0),
                    pitch0 + s * (pitch1 - pitch0),
                    yaw0 + s * (yaw1 - yaw0),
                ],
            )
        })
        .collect();
    let (solutions, largest) = solve_ur5_path(&targets, &q0);
    assert!(largest < 0.1, "a jump of {largest} rad");
    let Some(last) = solutions.last() else {
        panic!("no solutions")
    };
    let rotation = pose_of(&Ur5, last).rotation();
    let want = rpy_to_rotation([roll1, pitch1, yaw1]);
    for i in 0..3 {
        for j in 0..3 {
            assert!((rotation[i][j] - want[i][j]).abs() < 1e-9);
        }
    }
    let pitch = rotation_to_rpy(&rotation)[1];
    assert!((pitch - FRAC_PI_2).abs() < 1e-4, "pitch {pitch}");
    // At the lock roll and yaw are separately ill conditioned (the entries of the computed
    // rotation that vanish there are rounding noise), but together they rebuild the rotation.
    let back = rpy_to_rotation(rotation_to_rpy(&rotation));
    let off = (0..9).fold(0.0f64, |m, k| {
        m.max((back[k / 3][k % 3] - rotation[k / 3][k % 3]).abs())
    });
    assert!(
        off < 2e-15,
        "roll-pitch-yaw at gimbal lock rebuild the rotation to {off:e}"
    );
    eprintln!(
        "RPY path across roll ±π into gimbal lock: {} targets, largest joint change {largest:.4} rad",
        targets.len()
    );
}

// ---------------------------------------------------------------- unreachable and limits

/// Largest tool distance from the base over many random configurations.
fn reach<K: Kinematics + ?Sized>(kin: &K, rng: &mut ChaCha8Rng) -> f64 {
    (0..2000)
        .map(|_| {
            let q = random_configuration(kin, rng);
            let p = pose_of(kin, &q).position();
            (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt()
        })
        .fold(0.0, f64::max)
}

fn unreachable_are_out_of_reach<K: Kinematics + ?Sized>(kin: &K, pose: bool, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let radius = 2.0 * reach(kin, &mut rng);
    let mut ik = solver(kin, IkSettings::default());
    let mut iterations = 0;
    for _ in 0..100 {
        // A random direction at twice the reach.
        let (theta, z): (f64, f64) = (rng.random_range(-PI..PI), rng.random_range(-1.0..1.0));
        let z = if kin.dof() == 2 { 0.0 } else { z };
        let rho = (1.0 - z * z).sqrt();
        let p = [
            radius * rho * theta.cos(),
            radius * rho * theta.sin(),
            radius * z,
        ];
        let target = if pose {
            let rpy = [
                rng.random_range(-PI..PI),
                rng.random_range(-1.5..1.5),
                rng.random_range(-PI..PI),
            ];
            IkTarget::pose_rpy(p, rpy)
        } else {
            IkTarget::position(p)
        };
        let seed_q = random_configuration(kin, &mut rng);
        match ik.solve(&target, &seed_q) {
            Ok(s) => panic!(
                "{}: unreachable {target:?} 'solved' by {:?}",
                kin.name(),
                s.q
            ),
            Err(e) => {
                assert_eq!(e.reason, IkFailure::OutOfReach, "{}: {e}", kin.name());
                assert!(e.task_error >= 0.9 * radius / 2.0, "{e}");
                assert!(within_limits(kin, &e.closest));
                iterations = iterations.max(e.iterations);
            }
        }
    }
    eprintln!(
        "{}: 100 targets at twice the reach ({radius:.3} m): all OutOfReach, at most {iterations} iterations",
        kin.name()
    );
}

#[test]
fn targets_at_twice_the_reach_are_out_of_reach() {
    unreachable_are_out_of_reach(&Planar2R, false, 1);
    unreachable_are_out_of_reach(&Ur5, true, 2);
    unreachable_are_out_of_reach(&Ur5, false, 3);
    unreachable_are_out_of_reach(&Iiwa7, true, 4);
    unreachable_are_out_of_reach(&Scorbot, false, 5);
}

#[test]
fn planar_target_off_the_plane_is_out_of_reach() {
    let mut ik = solver(&Planar2R, IkSettings::default());
    match ik.solve(&IkTarget::position([1.0, 0.5, 0.1]), &[1.0, 1.0]) {
        Ok(s) => panic!("solved {:?}", s.q),
        Err(e) => {
            assert_eq!(e.reason, IkFailure::OutOfReach, "{e}");
            assert!((e.task_error - 0.1).abs() < 1e-9, "{e}");
        }
    }
}

#[test]
fn target_reachable_only_outside_the_limits_is_a_joint_limit_error() {
    // Scorbot: the upper arm is limited to q2 ∈ [−2.2, 0.6]; q2 = 1.2 lowers it past the stop.
    let truth = [0.3, 1.2, -0.4];
    assert!(!within_limits(&Scorbot, &truth));
    let target = IkTarget::position(pose_of(&Scorbot, &truth).position());
    let mut ik = solver(&Scorbot, IkSettings::default());
    match ik.solve(&target, &[0.3, 0.5, -0.4]) {
        Ok(s) => {
            // Another branch within the limits would be a genuine solution.
            assert!(within_limits(&Scorbot, &s.q));
            assert!(independent_error(&Scorbot, &target, &s.q) <= TOL * 1.01);
            panic!("expected the limit to block, got {:?}", s.q);
        }
        Err(e) => {
            let IkFailure::JointLimit { joint, value } = e.reason else {
                panic!("expected a joint-limit error, got {e}");
            };
            assert_eq!(joint, 1, "{e}");
            assert!(value > 0.6, "{e}");
            assert!(within_limits(&Scorbot, &e.closest), "{:?}", e.closest);
            assert!(e.closest[1] == 0.6, "{:?}", e.closest);
            eprintln!("joint limit: {e}");
        }
    }
    // The same target with the seed on the far side of the stop: still never outside.
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for _ in 0..50 {
        let seed = perturbed(&Scorbot, &[0.3, 0.4, -0.4], 0.3, &mut rng);
        match ik.solve(&target, &seed) {
            Ok(s) => {
                assert!(within_limits(&Scorbot, &s.q));
                assert!(independent_error(&Scorbot, &target, &s.q) <= TOL * 1.01);
            }
            Err(e) => assert!(
                matches!(
                    e.reason,
                    IkFailure::JointLimit { .. } | IkFailure::OutOfReach
                ),
                "{e}"
            ),
        }
    }
}

#[test]
fn iiwa_solutions_respect_tight_limits() {
    // Targets from configurations near the a2/a4/a6 stops (±120°), seeds pushed beyond them.
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut ik = solver(&Iiwa7, IkSettings::default());
    let mut solved = 0;
    for _ in 0..200 {
        let mut truth = random_configuration(&Iiwa7, &mut rng);
        truth[3] = if truth[3] >= 0.0 { 2.0 } else { -2.0 };
        let seed = perturbed(&Iiwa7, &truth, 0.5, &mut rng);
        let target = pose_target(&Iiwa7, &truth);
        match ik.solve(&target, &seed) {
            Ok(s) => {
                assert!(within_limits(&Iiwa7, &s.q));
                assert!(independent_error(&Iiwa7, &target, &s.q) <= TOL * 1.01);
                solved += 1;
            }
            Err(e) => assert!(within_limits(&Iiwa7, &e.closest)),
        }
    }
    eprintln!("iiwa7 near the a4 stop: {solved}/200 solved");
    assert!(solved >= 190);
}

// ---------------------------------------------------------------- singular poses

#[test]
fn solves_at_and_near_singular_poses_stay_bounded() {
    let settings = IkSettings::default();
    let mut ik = solver(&Ur5, settings);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut outcomes = [0usize; 2];
    for k in 0..200 {
        let mut singular = random_configuration(&Ur5, &mut rng);
        // Wrist singular (q5 = 0: wrist 1 and wrist 3 axes aligned) or arm stretched (q3 = 0).
        if k % 2 == 0 {
            singular[4] = 0.0;
        } else {
            singular[2] = 0.0;
        }
        let near = perturbed(&Ur5, &singular, 1e-3, &mut rng);
        let cases = [
            // Target at the singular pose, seed nearby.
            (pose_target(&Ur5, &singular), near.clone()),
            // Seed exactly singular, target nearby.
            (pose_target(&Ur5, &near), singular.clone()),
            // Seed exactly singular, target further away.
            (
                pose_target(&Ur5, &perturbed(&Ur5, &singular, 0.3, &mut rng)),
                singular.clone(),
            ),
        ];
        for (target, seed) in cases {
            match ik.solve(&target, &seed) {
                Ok(s) => {
                    assert!(s.stats.largest_step <= settings.max_step);
                    assert!(s.q.iter().all(|x| x.is_finite()));
                    assert!(independent_error(&Ur5, &target, &s.q) <= TOL * 1.01);
                    outcomes[0] += 1;
                }
                Err(e) => {
                    assert!(e.closest.iter().all(|x| x.is_finite()), "{e}");
                    assert!(e.task_error.is_finite(), "{e}");
                    outcomes[1] += 1;
                }
            }
        }
    }
    eprintln!(
        "UR5 at/near singular poses: {} solved, {} clean errors",
        outcomes[0], outcomes[1]
    );
    assert!(outcomes[0] >= 590, "{outcomes:?}");
    // Stretched arm pointing at a target just beyond the reach: out of reach, bounded.
    let stretched = [0.4, -0.7, 0.0, 0.3, 1.1, 0.2];
    let pose = pose_of(&Ur5, &stretched);
    let p = pose.position();
    let beyond = IkTarget::position([p[0] * 1.01, p[1] * 1.01, p[2] * 1.01]);
    match ik.solve(&beyond, &stretched) {
        Ok(s) => {
            assert!(independent_error(&Ur5, &beyond, &s.q) <= TOL * 1.01);
        }
        Err(e) => assert!(
            matches!(e.reason, IkFailure::OutOfReach | IkFailure::NoConvergence),
            "{e}"
        ),
    }
}

#[test]
fn ur5_continuation_along_a_line_keeps_its_branch() {
    // A straight tool line at fixed orientation; every solution seeded from the last.
    let q0 = [0.2, -1.3, 1.6, -1.9, -1.57, 0.3];
    let start = pose_of(&Ur5, &q0);
    let p0 = start.position();
    let targets: Vec<IkTarget> = (0..=400)
        .map(|k| {
            let s = k as f64 / 400.0;
            IkTarget::pose(
                [p0[0] + 0.3 * s, p0[1] - 0.2 * s, p0[2] + 0.1 * s],
                start.rotation(),
            )
        })
        .collect();
    let (_, largest) = solve_ur5_path(&targets, &q0);
    eprintln!("UR5 line: 401 targets, largest joint change between samples {largest:.4} rad");
    assert!(largest < 0.05, "{largest}");
}

// ---------------------------------------------------------------- input and determinism

#[test]
fn invalid_input_is_a_typed_error() {
    let mut ik = solver(&Ur5, IkSettings::default());
    let q = [0.1; 6];
    let cases: [(IkTarget, Vec<f64>); 4] = [
        (IkTarget::position([f64::NAN, 0.0, 0.0]), q.to_vec()),
        (
            IkTarget::pose([0.3, 0.2, 0.1], [[f64::INFINITY; 3]; 3]),
            q.to_vec(),
        ),
        (
            IkTarget::position([0.3, 0.2, 0.1]),
            vec![0.1, f64::NAN, 0.0, 0.0, 0.0, 0.0],
        ),
        (IkTarget::position([0.3, 0.2, 0.1]), vec![0.1; 5]),
    ];
    let expected = [
        IkFailure::InvalidTarget("the position is not finite"),
        IkFailure::InvalidTarget("the rotation is not finite"),
        IkFailure::InvalidSeed("a joint value is not finite"),
        IkFailure::DimensionMismatch {
            expected: 6,
            got: 5,
        },
    ];
    for ((target, seed), want) in cases.iter().zip(expected) {
        match ik.solve(target, seed) {
            Ok(s) => panic!("solved {:?}", s.q),
            Err(e) => assert_eq!(e.reason, want),
        }
    }
    let bad = IkSettings {
        task_tolerance: f64::NAN,
        ..IkSettings::default()
    };
    assert!(matches!(
        IkSolver::new(&Ur5, bad),
        Err(IkError {
            reason: IkFailure::InvalidSettings {
                name: "task_tolerance",
                ..
            },
            ..
        })
    ));
    // A failure in a path names its index.
    let targets = [
        IkTarget::position([1.0, 0.5, 0.0]),
        IkTarget::position([1.2, 0.5, 0.0]),
        IkTarget::position([5.0, 0.5, 0.0]),
    ];
    match solve_path(&Planar2R, IkSettings::default(), &targets, &[1.0, 1.0]) {
        Ok(_) => panic!("an unreachable target was solved"),
        Err(e) => {
            assert_eq!(e.target, 2);
            assert_eq!(e.reason, IkFailure::OutOfReach);
        }
    }
    assert!(matches!(
        IkTarget::from_task_value(trajgen::TaskKind::Pose, &[1.0, 2.0, 3.0]),
        Err(IkFailure::DimensionMismatch {
            expected: 6,
            got: 3
        })
    ));
}

#[test]
fn same_input_gives_bit_identical_output() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut reused = solver(&Iiwa7, IkSettings::default());
    for _ in 0..50 {
        let truth = random_configuration(&Iiwa7, &mut rng);
        let seed = perturbed(&Iiwa7, &truth, 0.5, &mut rng);
        let target = pose_target(&Iiwa7, &truth);
        let mut fresh = solver(&Iiwa7, IkSettings::default());
        let a = fresh.solve(&target, &seed);
        let b = reused.solve(&target, &seed);
        let bits = |r: &Result<trajgen::ik::IkSolution, IkError>| match r {
            Ok(s) => s.q.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            Err(e) => e.closest.iter().map(|x| x.to_bits()).collect(),
        };
        assert_eq!(bits(&a), bits(&b));
    }
}

/// A tolerance below rounding is never met: the solve ends with an error, quickly, and its
/// closest configuration is at the rounding level (callers polishing to rounding use it).
#[test]
fn tolerance_below_rounding_ends_with_the_closest_configuration() {
    let settings = IkSettings {
        task_tolerance: 1e-18,
        step_tolerance: 1e-18,
        ..IkSettings::default()
    };
    let mut ik = solver(&Ur5, settings);
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    for _ in 0..20 {
        let truth = random_configuration(&Ur5, &mut rng);
        let seed = perturbed(&Ur5, &truth, 0.2, &mut rng);
        let target = pose_target(&Ur5, &truth);
        match ik.solve(&target, &seed) {
            Ok(s) => assert!(s.stats.task_error <= 1e-18),
            Err(e) => {
                assert!(e.task_error < 1e-13, "{e}");
                assert!(independent_error(&Ur5, &target, &e.closest) < 1e-13);
                assert!(within_limits(&Ur5, &e.closest));
                assert!(e.iterations <= 30, "{e}");
            }
        }
    }
}

/// The branch guard on a planar 2R arm (equal links, a singular pose at the base): a line
/// passing at `δ` from the base turns the shoulder by nearly π within a few `δ`. Down to
/// δ = 1e-4 m the grid follows it on its elbow (the end equals the closed-form IK of the end on
/// the start's elbow, no extra turn); closer, the turn happens within one finest interval, and
/// the grid reports a branch flip at the pass (u = 0.5) instead of landing a whole turn or
/// another elbow away (δ = 1e-6 once ended with the shoulder wound by 62 rad, elbow flipped).
#[test]
fn branch_guard_follows_a_fast_turn_or_names_where_it_would_flip()
-> Result<(), Box<dyn std::error::Error>> {
    use trajgen::ik::{GridError, JointGrid};
    use trajgen::path::{Line, TaskPath};
    let robot = RuntimeRobot::from_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/planar2r.toml"),
        &LoadOptions::default(),
    )?;
    // Elbow-up closed-form IK of (x, y) for unit links.
    let ik = |x: f64, y: f64| {
        let q2 = ((x * x + y * y - 2.0) / 2.0f64).acos();
        [y.atan2(x) - q2.sin().atan2(1.0 + q2.cos()), q2]
    };
    for delta in [1e-1, 1e-3, 1e-4, 1e-6, 1e-8] {
        let line = Line::new([0.5, delta, 0.0], [-0.5, delta, 0.0])?;
        let path = TaskPath::for_task(robot.task(), line, None)?;
        let start = ik(0.5, delta);
        let grid = JointGrid::along(
            &robot,
            &path,
            (0.0, 1.0),
            64,
            &start,
            &[false, false],
            IkSettings::default(),
        );
        match grid {
            Ok(g) if delta >= 1e-4 => {
                let want = ik(-0.5, delta);
                for (got, want) in g.end().iter().zip(want) {
                    assert!(
                        (got - want).abs() < 1e-8,
                        "δ = {delta}: end {:?}, want {want}",
                        g.end()
                    );
                }
            }
            Err(GridError::BranchFlip { u, .. }) if delta < 1e-4 => {
                assert!((u - 0.5).abs() < 1e-3, "δ = {delta}: flip at u = {u}");
            }
            Ok(g) => panic!("δ = {delta}: followed to {:?}", g.end()),
            Err(e) => panic!("δ = {delta}: {e}"),
        }
    }
    Ok(())
}
