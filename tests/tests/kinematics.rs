//! Kinematics of every bundled robot: exact derivatives against finite differences, generated
//! code against the runtime tape, the DH and URDF descriptions of one robot against each other,
//! and the UR5 against reference values computed with Pinocchio.

use std::path::{Path, PathBuf};

use trajgen::{
    Kinematics, LoadOptions, PoseData, RobotDescription, RuntimeRobot, TaskDerivatives, TaskRates,
};
use trajgen_integration::{finite_difference_errors, max_relative_difference, random_configs};

trajgen::robot!(struct Scorbot from "../robots/scorbot.toml");
trajgen::robot!(struct ScorbotUrdf from "../robots/scorbot.urdf", tip = "tool", task = "position");
trajgen::robot!(struct Planar2R from "../robots/planar2r.toml");
trajgen::robot!(struct XyStage from "../robots/xy-stage.toml");
trajgen::robot!(struct Ur5 from "../robots/ur5.urdf", tip = "tool0");
trajgen::robot!(struct Ur5Dh from "../robots/ur5.toml");
trajgen::robot!(struct Iiwa7 from "../robots/iiwa7.toml");
// Pose tasks on arms of fewer than six joints: orientation rows with constant operands
// (`atan2(0, x)`), which the scheduler once could not emit ("proc macro panicked").
trajgen::robot!(struct ScorbotPose from "../robots/scorbot.toml", task = "pose");
trajgen::robot!(struct ScorbotUrdfPose from "../robots/scorbot.urdf", tip = "tool", task = "pose");
trajgen::robot!(struct Planar2RPose from "../robots/planar2r.toml", task = "pose");

const CONFIGS: usize = 100;

fn robot_path(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../robots")
        .join(file)
}

fn load(
    file: &str,
    tip: Option<&str>,
    task: Option<trajgen::TaskKind>,
) -> (RobotDescription, RuntimeRobot) {
    let options = LoadOptions {
        tip: tip.map(str::to_string),
        task,
    };
    let desc = match RobotDescription::from_file(&robot_path(file), &options) {
        Ok(d) => d,
        Err(e) => panic!("{e}"),
    };
    (desc.clone(), RuntimeRobot::new(desc))
}

/// A bundled robot: its generated type, and the file (tip, task) it came from.
type Bundled = (
    Box<dyn Kinematics>,
    &'static str,
    Option<&'static str>,
    Option<trajgen::TaskKind>,
);

/// Every bundled robot.
fn bundled() -> Vec<Bundled> {
    vec![
        (Box::new(Scorbot), "scorbot.toml", None, None),
        (
            Box::new(ScorbotUrdf),
            "scorbot.urdf",
            Some("tool"),
            Some(trajgen::TaskKind::Position),
        ),
        (Box::new(Planar2R), "planar2r.toml", None, None),
        (Box::new(XyStage), "xy-stage.toml", None, None),
        (Box::new(Ur5), "ur5.urdf", Some("tool0"), None),
        (Box::new(Ur5Dh), "ur5.toml", None, None),
        (Box::new(Iiwa7), "iiwa7.toml", None, None),
        (
            Box::new(ScorbotPose),
            "scorbot.toml",
            None,
            Some(trajgen::TaskKind::Pose),
        ),
        (
            Box::new(ScorbotUrdfPose),
            "scorbot.urdf",
            Some("tool"),
            Some(trajgen::TaskKind::Pose),
        ),
        (
            Box::new(Planar2RPose),
            "planar2r.toml",
            None,
            Some(trajgen::TaskKind::Pose),
        ),
    ]
}

/// Central differences lose their accuracy near a gimbal lock of the roll-pitch-yaw angles
/// (pitch ±π/2, where roll and yaw rates grow without bound): configurations whose pitch is
/// within this of ±π/2 are left out of the comparison (at most a tenth of them).
const NEAR_GIMBAL_LOCK: f64 = 0.05;

#[test]
fn derivatives_match_central_finite_differences() {
    for (generated, file, tip, task) in bundled() {
        let (desc, runtime) = load(file, tip, task);
        let mut value = TaskDerivatives::for_robot(&runtime, 0);
        let mut left_out = 0;
        for (seed, q) in random_configs(&desc, CONFIGS, 1).into_iter().enumerate() {
            runtime.evaluate(&q, &mut value);
            let pose = value.value().len() == 6;
            if pose
                && (value.value()[4].abs() - std::f64::consts::FRAC_PI_2).abs() < NEAR_GIMBAL_LOCK
            {
                left_out += 1;
                continue;
            }
            for (backend, kin) in [
                ("generated", generated.as_ref()),
                ("tape", &runtime as &dyn Kinematics),
            ] {
                let errors = finite_difference_errors(kin, &q, 1e-6);
                assert!(
                    errors.iter().all(|&e| e <= 1e-6),
                    "{file} ({backend}) at config {seed} q = {q:?}: relative errors J {:.1e}, H {:.1e}, T {:.1e}",
                    errors[0],
                    errors[1],
                    errors[2]
                );
            }
        }
        assert!(
            left_out <= CONFIGS / 10,
            "{file}: {left_out} of {CONFIGS} configurations near a gimbal lock"
        );
    }
}

#[test]
fn generated_code_and_tape_agree() {
    for (generated, file, tip, task) in bundled() {
        let (desc, runtime) = load(file, tip, task);
        let mut a = TaskDerivatives::for_robot(generated.as_ref(), 3);
        let mut b = TaskDerivatives::for_robot(&runtime, 3);
        let mut pa = PoseData::new(desc.dof());
        let mut pb = PoseData::new(desc.dof());
        for q in random_configs(&desc, CONFIGS, 2) {
            for order in 0..=3 {
                let mut a = TaskDerivatives::for_robot(generated.as_ref(), order);
                let mut b = TaskDerivatives::for_robot(&runtime, order);
                generated.evaluate(&q, &mut a);
                runtime.evaluate(&q, &mut b);
                let d = max_relative_difference(a.as_slice(), b.as_slice());
                assert!(
                    d <= 1e-12,
                    "{file} order {order} at {q:?}: generated and tape differ by {d:e}"
                );
            }
            generated.evaluate(&q, &mut a);
            runtime.evaluate(&q, &mut b);
            generated.pose(&q, &mut pa);
            runtime.pose(&q, &mut pb);
            let d = max_relative_difference(pa.as_slice(), pb.as_slice());
            assert!(
                d <= 1e-12,
                "{file} pose at {q:?}: generated and tape differ by {d:e}"
            );
        }
    }
}

/// `Kinematics::task_rates` of every bundled robot by both routes — the generated code's
/// default through the derivative tensors, the tape's Taylor arithmetic through forward
/// kinematics — agree with each other, and with finite differences of the task value along the
/// joint motion `q(t) = q + q̇t + q̈t²/2 + q⃛t³/6`; the tape's value is its order-0 evaluation
/// bit for bit (the checker's task columns are compared with it).
#[test]
fn task_rates_by_tensors_and_by_taylor_arithmetic_agree_with_finite_differences() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for (generated, file, tip, task) in bundled() {
        let (desc, runtime) = load(file, tip, task);
        let (n, m) = (desc.dof(), runtime.task().dim());
        let mut by_tensors = TaskRates::for_robot(generated.as_ref());
        let mut by_taylor = TaskRates::for_robot(&runtime);
        let mut value = TaskDerivatives::for_robot(&runtime, 0);
        let mut worst = [0.0f64; 3];
        for q in random_configs(&desc, CONFIGS, 4) {
            let mut rate = || -> Vec<f64> { (0..n).map(|_| rng.random_range(-2.0..2.0)).collect() };
            let (qd, qdd, qddd) = (rate(), rate(), rate());
            generated.task_rates(&q, &qd, &qdd, &qddd, &mut by_tensors);
            runtime.task_rates(&q, &qd, &qdd, &qddd, &mut by_taylor);
            runtime.evaluate(&q, &mut value);
            // Near pitch ±90° the roll and yaw rates grow without bound and differences of a
            // fixed step say nothing: the agreement of the two routes is still asserted there.
            let near_gimbal_lock =
                m == 6 && value.value()[4].abs() > std::f64::consts::FRAC_PI_2 - 0.3;
            // x(t) along the cubic joint motion, for differences of step h.
            let at = |t: f64, out: &mut TaskDerivatives| {
                let qt: Vec<f64> = (0..n)
                    .map(|j| q[j] + t * (qd[j] + t * (qdd[j] / 2.0 + t * qddd[j] / 6.0)))
                    .collect();
                runtime.evaluate(&qt, out);
                out.value().to_vec()
            };
            // Central differences of steps h and 2h, combined by Richardson extrapolation
            // (truncation O(h⁴)); angles unwrapped against the middle value.
            let h = 1e-3;
            let mut scratch = TaskDerivatives::for_robot(&runtime, 0);
            let x: Vec<Vec<f64>> = (-4..=4).map(|k| at(k as f64 * h, &mut scratch)).collect();
            for (i, &fk) in value.value().iter().enumerate() {
                let a = by_tensors.derivatives(i);
                let b = by_taylor.derivatives(i);
                assert_eq!(
                    b[0].to_bits(),
                    fk.to_bits(),
                    "{file}: the Taylor value of coordinate {i} is not the order-0 evaluation"
                );
                for o in 1..4 {
                    let scale = 1.0 + a[o].abs();
                    assert!(
                        (a[o] - b[o]).abs() <= 1e-10 * scale,
                        "{file} coordinate {i} order {o} at q = {q:?}: tensors {} vs Taylor {}",
                        a[o],
                        b[o]
                    );
                }
                let tau = std::f64::consts::TAU;
                let u = |k: i32| {
                    let d = x[(k + 4) as usize][i] - x[4][i];
                    x[4][i] + d - tau * (d / tau).round()
                };
                let diffs = |s: i32| {
                    let hs = s as f64 * h;
                    [
                        (u(s) - u(-s)) / (2.0 * hs),
                        (u(s) - 2.0 * u(0) + u(-s)) / (hs * hs),
                        (u(2 * s) - 2.0 * u(s) + 2.0 * u(-s) - u(-2 * s)) / (2.0 * hs * hs * hs),
                    ]
                };
                let (fine, coarse) = (diffs(1), diffs(2));
                let fd: [f64; 3] = std::array::from_fn(|o| (4.0 * fine[o] - coarse[o]) / 3.0);
                for o in 0..3 {
                    let err = (fd[o] - b[o + 1]).abs() / (1.0 + b[o + 1].abs());
                    if !near_gimbal_lock {
                        worst[o] = worst[o].max(err);
                    }
                }
            }
        }
        // Measured worst (UR5): 1.5e-8, 4.6e-8, 1.3e-6 (the jerk's third difference carries
        // the rounding of x over h³).
        assert!(
            worst[0] <= 1e-6 && worst[1] <= 1e-6 && worst[2] <= 1e-5,
            "{file}: finite differences differ from the Taylor rates by {worst:?}"
        );
    }
}

#[test]
fn geometric_jacobian_is_the_velocity_of_the_tool_frame() {
    // Linear rows: ∂p/∂qⱼ by finite differences; angular rows: skew(ωⱼ) = (∂R/∂qⱼ)·Rᵀ.
    let h = 1e-6;
    for (generated, file, tip, task) in bundled() {
        let (desc, _) = load(file, tip, task);
        let n = desc.dof();
        let mut at = PoseData::new(n);
        let mut plus = PoseData::new(n);
        let mut minus = PoseData::new(n);
        for q in random_configs(&desc, 20, 3) {
            generated.pose(&q, &mut at);
            let r = at.rotation();
            for j in 0..n {
                let mut qp = q.clone();
                qp[j] += h;
                let mut qm = q.clone();
                qm[j] -= h;
                generated.pose(&qp, &mut plus);
                generated.pose(&qm, &mut minus);
                let (pp, pm) = (plus.position(), minus.position());
                for i in 0..3 {
                    let fd = (pp[i] - pm[i]) / (2.0 * h);
                    assert!(
                        (fd - at.geometric_jacobian(i, j)).abs() < 1e-7,
                        "{file} linear row {i} joint {j}"
                    );
                }
                let (rp, rm) = (plus.rotation(), minus.rotation());
                // W = Ṙ·Rᵀ
                let w = |a: usize, b: usize| {
                    (0..3)
                        .map(|k| (rp[a][k] - rm[a][k]) / (2.0 * h) * r[b][k])
                        .sum::<f64>()
                };
                let omega = [w(2, 1), w(0, 2), w(1, 0)];
                for (i, w) in omega.iter().enumerate() {
                    assert!(
                        (w - at.geometric_jacobian(3 + i, j)).abs() < 1e-7,
                        "{file} angular row {i} joint {j}: {w} vs {}",
                        at.geometric_jacobian(3 + i, j)
                    );
                }
            }
        }
    }
}

#[test]
fn scorbot_urdf_and_dh_table_agree() {
    let (desc, _) = load("scorbot.toml", None, None);
    for q in random_configs(&desc, CONFIGS, 4) {
        let q3: [f64; 3] = [q[0], q[1], q[2]];
        let (a, b) = (Scorbot::task_value(&q3), ScorbotUrdf::task_value(&q3));
        let d = max_relative_difference(&a, &b);
        assert!(d <= 1e-12, "at {q:?}: DH {a:?} vs URDF {b:?}");
        let (mut pa, mut pb) = (
            [0.0; Scorbot::OUTPUT_LEN[3]],
            [0.0; ScorbotUrdf::OUTPUT_LEN[3]],
        );
        Scorbot::order3(&q3, &mut pa);
        ScorbotUrdf::order3(&q3, &mut pb);
        assert!(
            max_relative_difference(&pa, &pb) <= 1e-12,
            "derivatives differ at {q:?}"
        );
    }
}

#[test]
fn ur5_urdf_and_dh_table_agree() {
    let (desc, _) = load("ur5.urdf", Some("tool0"), None);
    for q in random_configs(&desc, CONFIGS, 5) {
        let q6: [f64; 6] = std::array::from_fn(|i| q[i]);
        let (mut a, mut b) = ([0.0; Ur5::OUTPUT_LEN[1]], [0.0; Ur5Dh::OUTPUT_LEN[1]]);
        Ur5::order1(&q6, &mut a);
        Ur5Dh::order1(&q6, &mut b);
        // The value and Jacobian of the two descriptions come out bit for bit the same
        // (measured over all CONFIGS configurations).
        assert_eq!(a, b, "value and Jacobian differ at {q:?}");
        let (mut pa, mut pb) = ([0.0; 48], [0.0; 48]);
        Ur5::pose(&q6, &mut pa);
        Ur5Dh::pose(&q6, &mut pb);
        assert!(
            max_relative_difference(&pa, &pb) <= 1e-12,
            "pose differs at {q:?}"
        );
    }
}

/// Reference values computed with Pinocchio by `tests/data/make_ur5_reference.py`.
#[test]
fn ur5_matches_pinocchio() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("data/ur5_pinocchio.json"),
    )
    .unwrap_or_else(|e| panic!("reference data: {e}"));
    let cases: serde_json::Value =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("reference data: {e}"));
    let cases = cases
        .as_array()
        .unwrap_or_else(|| panic!("reference data is a list"));
    assert!(cases.len() >= 20);
    let num = |v: &serde_json::Value| v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"));
    let vec = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .unwrap_or_else(|| panic!("not a list: {v}"))
            .iter()
            .map(num)
            .collect()
    };
    for case in cases {
        let q = vec(&case["q"]);
        let q6: [f64; 6] = std::array::from_fn(|i| q[i]);
        let mut pose = [0.0; 48];
        Ur5::pose(&q6, &mut pose);
        let value = Ur5::task_value(&q6);
        let position = vec(&case["position"]);
        let rotation: Vec<f64> = case["rotation"]
            .as_array()
            .into_iter()
            .flatten()
            .flat_map(&vec)
            .collect();
        let jac: Vec<f64> = case["geometric_jacobian"]
            .as_array()
            .into_iter()
            .flatten()
            .flat_map(&vec)
            .collect();
        let rpy = vec(&case["rpy"]);
        assert!(
            max_relative_difference(&position, &pose[0..3]) <= 1e-12,
            "position at {q:?}"
        );
        assert!(
            max_relative_difference(&rotation, &pose[3..12]) <= 1e-12,
            "rotation at {q:?}"
        );
        assert!(
            max_relative_difference(&jac, &pose[12..48]) <= 1e-12,
            "geometric Jacobian at {q:?}"
        );
        for k in 0..3 {
            let d = trajgen_integration::wrap_angle(rpy[k] - value[3 + k]);
            assert!(
                d.abs() <= 1e-12,
                "rpy[{k}] at {q:?}: {} vs {}",
                rpy[k],
                value[3 + k]
            );
        }
    }
}
