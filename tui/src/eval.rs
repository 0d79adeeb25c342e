//! Everything the command line and the session show about one joint vector.

use nalgebra::{DMatrix, SVD};
use serde::Serialize;
use trajgen::ik::rotation_to_rpy;
use trajgen::{Kinematics, PoseData, TaskDerivatives, TaskKind};

/// Kinematics at one configuration, as nested arrays (rows first).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// Tool position in the base frame.
    pub position: [f64; 3],
    /// Tool rotation matrix in the base frame, rows.
    pub rotation: [[f64; 3]; 3],
    /// Roll, pitch, yaw of the rotation, `R = Rz(yaw)·Ry(pitch)·Rx(roll)`: the task vector's
    /// for a pose task, else [`rotation_to_rpy`].
    pub rpy: [f64; 3],
    /// The task vector (m values).
    pub task_value: Vec<f64>,
    /// Task Jacobian, m rows × n (order ≥ 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub jacobian: Option<Vec<Vec<f64>>>,
    /// Geometric Jacobian, 6 rows × n: linear velocity, then angular velocity (base frame).
    pub geometric_jacobian: Vec<Vec<f64>>,
    /// Second derivatives of the task, m × n × n (order ≥ 2).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hessian: Option<Vec<Vec<Vec<f64>>>>,
    /// Third derivatives of the task, m × n × n × n (order 3).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub third: Option<Vec<Vec<Vec<Vec<f64>>>>>,
}

impl Evaluation {
    /// Evaluate `robot` at `q` (of length `robot.dof()`) with task derivatives up to `order` (≤ 3).
    pub fn new<K: Kinematics + ?Sized>(robot: &K, q: &[f64], order: usize) -> Evaluation {
        let (m, n) = (robot.task().dim(), robot.dof());
        let order = order.min(3);
        let mut td = TaskDerivatives::new(m, n, order);
        robot.evaluate(q, &mut td);
        let mut pose = PoseData::new(n);
        robot.pose(q, &mut pose);
        let rotation = pose.rotation();
        let task_value = td.value().to_vec();
        let rpy = match robot.task() {
            TaskKind::Pose => [task_value[3], task_value[4], task_value[5]],
            TaskKind::Position => rotation_to_rpy(&rotation),
        };
        let jacobian = (order >= 1).then(|| {
            (0..m)
                .map(|i| (0..n).map(|j| td.jacobian(i, j)).collect())
                .collect()
        });
        let hessian = (order >= 2).then(|| {
            (0..m)
                .map(|i| {
                    (0..n)
                        .map(|j| (0..n).map(|k| td.hessian(i, j, k)).collect())
                        .collect()
                })
                .collect()
        });
        let third = (order >= 3).then(|| {
            (0..m)
                .map(|i| {
                    (0..n)
                        .map(|j| {
                            (0..n)
                                .map(|k| (0..n).map(|l| td.third(i, j, k, l)).collect())
                                .collect()
                        })
                        .collect()
                })
                .collect()
        });
        Evaluation {
            position: pose.position(),
            rotation,
            rpy,
            task_value,
            jacobian,
            geometric_jacobian: (0..6)
                .map(|r| (0..n).map(|j| pose.geometric_jacobian(r, j)).collect())
                .collect(),
            hessian,
            third,
        }
    }

    /// Smallest singular value of the task Jacobian (0 at a singular configuration), or `None`
    /// without a Jacobian or when the SVD does not converge.
    pub fn min_singular_value(&self) -> Option<f64> {
        min_singular_value(self.jacobian.as_deref()?)
    }
}

/// Smallest singular value of a matrix given as rows (min(m, n) singular values).
pub fn min_singular_value(rows: &[Vec<f64>]) -> Option<f64> {
    let m = rows.len();
    let n = rows.first().map_or(0, Vec::len);
    if m == 0 || n == 0 || rows.iter().any(|r| r.len() != n) {
        return None;
    }
    let matrix = DMatrix::from_fn(m, n, |i, j| rows[i][j]);
    let svd = SVD::try_new(matrix, false, false, f64::EPSILON, 10_000)?;
    svd.singular_values.iter().copied().reduce(f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rot(rpy: [f64; 3]) -> [[f64; 3]; 3] {
        let t = trajgen::kinematics::description::Transform::from_xyz_rpy([0.0; 3], rpy);
        t.rotation
    }

    #[test]
    fn rpy_inverts_rz_ry_rx() {
        for rpy in [[0.1, -0.2, 0.3], [2.5, 1.2, -3.0], [-1.0, -1.4, 0.7]] {
            let back = rotation_to_rpy(&rot(rpy));
            for (a, b) in back.iter().zip(rpy) {
                assert!((a - b).abs() < 1e-12, "{back:?} != {rpy:?}");
            }
        }
    }

    #[test]
    fn singular_values_of_simple_matrices() {
        let d = min_singular_value(&[vec![3.0, 0.0], vec![0.0, -0.5], vec![0.0, 0.0]]);
        assert!(d.is_some_and(|s| (s - 0.5).abs() < 1e-12), "{d:?}");
        let singular = min_singular_value(&[vec![1.0, 2.0], vec![2.0, 4.0]]);
        assert!(singular.is_some_and(|s| s.abs() < 1e-12), "{singular:?}");
        assert_eq!(min_singular_value(&[]), None);
    }
}
