//! [`IkTarget`]: what the tool is asked to reach, and the roll-pitch-yaw conversions of
//! thesis App. D.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion};

use crate::TaskKind;

use super::error::IkFailure;

/// A target of the inverse kinematics, in the base frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkTarget {
    /// Tool position `[x, y, z]` in metres; the orientation is free (m = 3).
    Position([f64; 3]),
    /// Tool position and orientation (m = 6).
    Pose {
        /// Position in metres.
        position: [f64; 3],
        /// Rotation matrix, row-major (columns are the tool axes in the base frame).
        rotation: [[f64; 3]; 3],
    },
}

impl IkTarget {
    /// A position target.
    pub fn position(position: [f64; 3]) -> IkTarget {
        IkTarget::Position(position)
    }

    /// A pose target from a position and a rotation matrix (row-major).
    pub fn pose(position: [f64; 3], rotation: [[f64; 3]; 3]) -> IkTarget {
        IkTarget::Pose { position, rotation }
    }

    /// A pose target from a position and roll, pitch, yaw (thesis App. D, as the task vector of
    /// a pose robot holds them): the rotation is [`rpy_to_rotation`]`(rpy)`.
    pub fn pose_rpy(position: [f64; 3], rpy: [f64; 3]) -> IkTarget {
        IkTarget::Pose {
            position,
            rotation: rpy_to_rotation(rpy),
        }
    }

    /// The target a task vector of `task` describes: `[x, y, z]` for a position task,
    /// `[x, y, z, roll, pitch, yaw]` for a pose task.
    pub fn from_task_value(task: TaskKind, value: &[f64]) -> Result<IkTarget, IkFailure> {
        match (task, value) {
            (TaskKind::Position, &[x, y, z]) => Ok(IkTarget::Position([x, y, z])),
            (TaskKind::Pose, &[x, y, z, roll, pitch, yaw]) => {
                Ok(IkTarget::pose_rpy([x, y, z], [roll, pitch, yaw]))
            }
            _ => Err(IkFailure::DimensionMismatch {
                expected: task.dim(),
                got: value.len(),
            }),
        }
    }

    /// Number of task coordinates the target fixes: 3 or 6.
    pub fn task_dim(&self) -> usize {
        match self {
            IkTarget::Position(_) => 3,
            IkTarget::Pose { .. } => 6,
        }
    }

    /// The target position.
    pub fn target_position(&self) -> [f64; 3] {
        match self {
            IkTarget::Position(p) | IkTarget::Pose { position: p, .. } => *p,
        }
    }

    /// Why the target is not a valid target, if it is not: a non-finite entry, or a rotation
    /// that is not orthonormal with determinant +1 (to 1e-9).
    pub fn check(&self) -> Result<(), IkFailure> {
        let p = self.target_position();
        if p.iter().any(|x| !x.is_finite()) {
            return Err(IkFailure::InvalidTarget("the position is not finite"));
        }
        if let IkTarget::Pose { rotation: r, .. } = self {
            if r.iter().flatten().any(|x| !x.is_finite()) {
                return Err(IkFailure::InvalidTarget("the rotation is not finite"));
            }
            for i in 0..3 {
                for j in 0..3 {
                    let dot: f64 = (0..3).map(|k| r[k][i] * r[k][j]).sum();
                    let want = if i == j { 1.0 } else { 0.0 };
                    if (dot - want).abs() > 1e-9 {
                        return Err(IkFailure::InvalidTarget(
                            "the rotation matrix is not orthonormal",
                        ));
                    }
                }
            }
            let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
                - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
                + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
            if det < 0.0 {
                return Err(IkFailure::InvalidTarget(
                    "the rotation matrix is a reflection (determinant −1)",
                ));
            }
        }
        Ok(())
    }
}

/// The rotation `R = Rz(yaw)·Ry(pitch)·Rx(roll)` of roll-pitch-yaw angles (rotations about the
/// fixed x, y, z axes in that order, thesis (D.1)); its transpose is the direction cosine matrix
/// (D.2). Row-major. [`rotation_to_rpy`] inverts it, as does the task vector of a pose robot.
///
/// nalgebra's `Rotation3::from_euler_angles(roll, pitch, yaw)`, which is this product.
pub fn rpy_to_rotation(rpy: [f64; 3]) -> [[f64; 3]; 3] {
    rows(Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).matrix())
}

/// Roll, pitch, yaw of a rotation `R = Rz(yaw)·Ry(pitch)·Rx(roll)` (row-major): pitch in
/// [−π/2, π/2], roll and yaw in [−π, π]; never NaN for a finite `r`.
///
/// Pitch = atan2(−r₃₁, √(r₁₁² + r₂₁²)) and yaw = atan2(r₂₁, r₁₁), as the task vector of a pose
/// robot computes them (`trajgen_kinematics::model`). Roll is read from the second row of
/// `Rz(yaw)ᵀ·R = Ry(pitch)·Rx(roll)`, `[0, cos roll, −sin roll]` (times cos pitch, which
/// atan2 ignores): away from gimbal lock it equals the task vector's atan2(r₃₂, r₃₃) to
/// rounding; near the lock, where roll and yaw are each ill conditioned, it is the roll that
/// goes with the computed yaw, so the three angles rebuild `R` to rounding at every pitch.
///
/// At gimbal lock (`√(r₁₁² + r₂₁²) ≤ ε`: pitch = ±π/2 to rounding) only roll ∓ yaw is defined;
/// then yaw = 0 and roll = atan2(−r₂₃, r₂₂) carries it all.
///
/// Hand-written rather than nalgebra's `Rotation3::euler_angles`, for accuracy near the lock.
/// That one (like the task vector's formulas, which this function used before) takes roll and
/// yaw each from entries that vanish at the lock, and pitch from asin(r₃₁); with the rounding
/// of a computed rotation (`(R·Q)·Qᵀ`) its angles rebuild `R` only to about ε/d at a distance
/// `d` from the lock. Worst of 1000 random rotations: at `d = 1e-4` off by 6.7e-16 with this
/// function and 2.4e-12 with nalgebra's, at `d = 1e-8` by 5.8e-16 and 2.0e-8, at `d = 1e-12`
/// by 5.6e-16 and 2.3e-4, at about the same cost (both ≈ 490 instructions); see
/// `docs/benchmarks.md` (inverse kinematics).
pub fn rotation_to_rpy(r: &[[f64; 3]; 3]) -> [f64; 3] {
    let cos_pitch = (r[0][0] * r[0][0] + r[1][0] * r[1][0]).sqrt();
    let pitch = (-r[2][0]).atan2(cos_pitch);
    // (sin yaw, cos yaw) · cos pitch.
    let (yaw, s, c) = if cos_pitch <= f64::EPSILON {
        (0.0, 0.0, 1.0)
    } else {
        (r[1][0].atan2(r[0][0]), r[1][0], r[0][0])
    };
    let roll = (s * r[0][2] - c * r[1][2]).atan2(c * r[1][1] - s * r[0][1]);
    [roll, pitch, yaw]
}

/// Rotation vector `ω = log(E)` of a rotation matrix `E` (row-major): `E = exp([ω]×)`,
/// `|ω| ∈ [0, π]`.
///
/// nalgebra's `UnitQuaternion::from_rotation_matrix(E).scaled_axis()`: the unit quaternion by
/// the branch on the trace or the largest diagonal entry, then `|ω| = 2·atan2(|v|, |w|)` along
/// `v/|v|`, so it is accurate for tiny angles (no `acos` near 1) and well defined at π (no
/// division by sin θ). (`Rotation3::scaled_axis` is neither: it takes the angle from
/// `acos((trace − 1)/2)` and the axis from the antisymmetric part.)
pub(crate) fn rotation_log(e: &[[f64; 3]; 3]) -> [f64; 3] {
    let matrix = Matrix3::from_fn(|i, j| e[i][j]);
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(matrix));
    q.scaled_axis().into()
}

/// A 3×3 matrix as rows.
fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rot_axis(axis: [f64; 3], angle: f64) -> [[f64; 3]; 3] {
        let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        let [x, y, z] = [axis[0] / n, axis[1] / n, axis[2] / n];
        let (s, c) = angle.sin_cos();
        let t = 1.0 - c;
        [
            [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
            [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
            [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
        ]
    }

    #[test]
    fn log_recovers_rotation_vectors_from_tiny_angles_to_pi() {
        let axis = [0.3, -0.5, 0.8];
        let n = (0.3f64 * 0.3 + 0.25 + 0.64).sqrt();
        for angle in [
            0.0,
            1e-12,
            1e-8,
            1e-3,
            0.5,
            2.0,
            3.0,
            std::f64::consts::PI - 1e-9,
        ] {
            let w = rotation_log(&rot_axis(axis, angle));
            for k in 0..3 {
                let want = axis[k] / n * angle;
                assert!(
                    (w[k] - want).abs() <= 1e-14 + 1e-12 * angle,
                    "angle {angle}: {w:?}"
                );
            }
        }
        // At π the axis is determined up to sign.
        let w = rotation_log(&rot_axis(axis, std::f64::consts::PI));
        let norm = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        assert!((norm - std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn rpy_round_trips_away_from_gimbal_lock() {
        for rpy in [[0.1, 0.2, 0.3], [-3.0, 1.2, 2.9], [2.5, -1.4, -0.7]] {
            let back = rotation_to_rpy(&rpy_to_rotation(rpy));
            for k in 0..3 {
                assert!((back[k] - rpy[k]).abs() < 1e-12, "{rpy:?} -> {back:?}");
            }
        }
    }

    /// `Rz(yaw)·Ry(pitch)·Rx(roll)` as a product of axis rotations.
    fn rz_ry_rx(rpy: [f64; 3]) -> [[f64; 3]; 3] {
        let mul = |a: [[f64; 3]; 3], b: [[f64; 3]; 3]| {
            std::array::from_fn(|i| {
                std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum())
            })
        };
        let rx = rot_axis([1.0, 0.0, 0.0], rpy[0]);
        let ry = rot_axis([0.0, 1.0, 0.0], rpy[1]);
        let rz = rot_axis([0.0, 0.0, 1.0], rpy[2]);
        mul(rz, mul(ry, rx))
    }

    fn max_difference(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> f64 {
        (0..9).fold(0.0, |m, k| m.max((a[k / 3][k % 3] - b[k / 3][k % 3]).abs()))
    }

    #[test]
    fn rpy_to_rotation_is_rz_ry_rx() {
        for rpy in [
            [0.1, 0.2, 0.3],
            [-3.0, 1.2, 2.9],
            [2.5, -1.4, -0.7],
            [0.3, -1.5, 3.1],
        ] {
            let d = max_difference(&rpy_to_rotation(rpy), &rz_ry_rx(rpy));
            assert!(d < 1e-15, "{rpy:?}: {d}");
        }
    }

    #[test]
    fn rpy_rebuilds_the_rotation_near_and_at_gimbal_lock() {
        use std::f64::consts::FRAC_PI_2;
        let mul = |a: [[f64; 3]; 3], b: [[f64; 3]; 3]| -> [[f64; 3]; 3] {
            std::array::from_fn(|i| {
                std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum())
            })
        };
        // (R·Q)·Qᵀ: the same rotation with the rounding of a computed one.
        let q = rpy_to_rotation([0.7, -0.4, 1.9]);
        let qt = std::array::from_fn(|i| std::array::from_fn(|j| q[j][i]));
        for sign in [1.0, -1.0] {
            for distance in [1e-3, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14, 0.0] {
                for (roll, yaw) in [(0.3, -0.2), (2.9, 3.0), (-1.0, 2.0)] {
                    let exact = rpy_to_rotation([roll, sign * (FRAC_PI_2 - distance), yaw]);
                    for r in [exact, mul(mul(exact, q), qt)] {
                        let rpy = rotation_to_rpy(&r);
                        assert!(rpy.iter().all(|x| x.is_finite()), "{rpy:?}");
                        let d = max_difference(&rpy_to_rotation(rpy), &r);
                        assert!(
                            d <= 1e-15,
                            "pitch {sign}·(π/2 − {distance}): {rpy:?} off by {d}"
                        );
                    }
                }
            }
        }
        // Exactly locked matrices (zeros where cos(pitch) multiplies): yaw = 0, roll = roll ∓ yaw.
        let (s, c) = 0.5f64.sin_cos();
        let up = [[0.0, s, c], [0.0, c, -s], [-1.0, 0.0, 0.0]];
        let down = [[0.0, -s, -c], [0.0, c, -s], [1.0, 0.0, 0.0]];
        for (r, pitch) in [(up, FRAC_PI_2), (down, -FRAC_PI_2)] {
            let [roll, p, yaw] = rotation_to_rpy(&r);
            assert!(
                (roll - 0.5).abs() < 1e-15 && p == pitch && yaw == 0.0,
                "{roll} {p} {yaw}"
            );
            assert!(max_difference(&rpy_to_rotation([roll, p, yaw]), &r) < 1e-15);
        }
    }

    #[test]
    fn invalid_targets_are_named() {
        assert!(IkTarget::position([f64::NAN, 0.0, 0.0]).check().is_err());
        let mut r = rpy_to_rotation([0.1, 0.2, 0.3]);
        r[0][0] += 1e-6;
        assert!(IkTarget::pose([0.0; 3], r).check().is_err());
        let flip = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]];
        assert!(IkTarget::pose([0.0; 3], flip).check().is_err());
        assert!(
            IkTarget::pose_rpy([0.0; 3], [1.0, 2.0, 3.0])
                .check()
                .is_ok()
        );
    }
}
