//! Helpers shared by the integration tests: seeded random configurations and finite-difference
//! checks of the kinematic derivatives.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trajgen::kinematics::description::JointKind;
use trajgen::{Kinematics, RobotDescription, TaskDerivatives};

/// `count` random joint vectors for `desc`, inside its position limits (±π, or ±0.5 m for
/// unlimited joints), from a fixed seed.
pub fn random_configs(desc: &RobotDescription, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            desc.joints
                .iter()
                .map(|j| {
                    let [lo, hi] = j.limits.position.unwrap_or(match j.kind {
                        JointKind::Revolute => [-std::f64::consts::PI, std::f64::consts::PI],
                        JointKind::Prismatic => [-0.5, 0.5],
                    });
                    rng.random_range(lo..=hi)
                })
                .collect()
        })
        .collect()
}

/// Largest finite-difference mismatch of each derivative level at `q`, relative to the size of
/// that level: `[jacobian, hessian, third]`.
///
/// Level k is compared with central differences (step `h`) of level k − 1. Differences of the
/// roll-pitch-yaw rows are wrapped into (−π, π] so a branch cut of atan2 cannot fake an error.
pub fn finite_difference_errors<K: Kinematics + ?Sized>(kin: &K, q: &[f64], h: f64) -> [f64; 3] {
    let n = kin.dof();
    let m = kin.task().dim();
    let mut at = TaskDerivatives::for_robot(kin, 3);
    kin.evaluate(q, &mut at);
    let mut plus = TaskDerivatives::for_robot(kin, 2);
    let mut minus = TaskDerivatives::for_robot(kin, 2);
    let mut worst = [0.0f64; 3];
    let mut scale = [0.0f64; 3];
    for l in 0..n {
        let mut qp = q.to_vec();
        qp[l] += h;
        let mut qm = q.to_vec();
        qm[l] -= h;
        kin.evaluate(&qp, &mut plus);
        kin.evaluate(&qm, &mut minus);
        for i in 0..m {
            let mut dv = plus.value()[i] - minus.value()[i];
            if i >= 3 {
                dv = wrap_angle(dv);
            }
            let fd = dv / (2.0 * h);
            let exact = at.jacobian(i, l);
            worst[0] = worst[0].max((fd - exact).abs());
            scale[0] = scale[0].max(exact.abs());
            for j in 0..n {
                let fd = (plus.jacobian(i, j) - minus.jacobian(i, j)) / (2.0 * h);
                let exact = at.hessian(i, j, l);
                worst[1] = worst[1].max((fd - exact).abs());
                scale[1] = scale[1].max(exact.abs());
                for k in j..n {
                    let fd = (plus.hessian(i, j, k) - minus.hessian(i, j, k)) / (2.0 * h);
                    let exact = at.third(i, j, k, l);
                    worst[2] = worst[2].max((fd - exact).abs());
                    scale[2] = scale[2].max(exact.abs());
                }
            }
        }
    }
    std::array::from_fn(|k| worst[k] / scale[k].max(1.0))
}

/// `x` wrapped into (−π, π].
pub fn wrap_angle(x: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let y = x.rem_euclid(tau);
    if y > std::f64::consts::PI { y - tau } else { y }
}

/// Largest absolute difference between two equally long slices, relative to `max(1, |a|)`.
pub fn max_relative_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / x.abs().max(1.0))
        .fold(0.0, f64::max)
}
