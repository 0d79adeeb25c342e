//! [`IkTarget`]: what the tool is asked to reach, and the roll-pitch-yaw conversions of
//! thesis App. D.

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
pub fn rpy_to_rotation(rpy: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// Roll, pitch, yaw of a rotation (row-major), as the task vector of a pose robot computes them
/// (`trajgen_kinematics::model`): roll = atan2(r₃₂, r₃₃), pitch = atan2(−r₃₁, √(r₁₁² + r₂₁²)),
/// yaw = atan2(r₂₁, r₁₁). Pitch is in [−π/2, π/2], roll and yaw in (−π, π]; at pitch = ±π/2
/// (gimbal lock) only roll ∓ yaw is determined.
pub fn rotation_to_rpy(r: &[[f64; 3]; 3]) -> [f64; 3] {
    let roll = r[2][1].atan2(r[2][2]);
    let pitch = (-r[2][0]).atan2((r[0][0] * r[0][0] + r[1][0] * r[1][0]).sqrt());
    let yaw = r[1][0].atan2(r[0][0]);
    [roll, pitch, yaw]
}

/// Rotation vector `ω = log(E)` of a rotation matrix `E` (row-major): `E = exp([ω]×)`,
/// `|ω| ∈ [0, π]`.
///
/// Goes through the unit quaternion (Shepperd's branch on the largest diagonal term) and
/// `|ω| = 2·atan2(|v|, w)`, so it is accurate for tiny angles (no `acos` near 1) and well
/// defined at π (no division by sin θ).
pub(crate) fn rotation_log(e: &[[f64; 3]; 3]) -> [f64; 3] {
    let trace = e[0][0] + e[1][1] + e[2][2];
    // Quaternion (w, x, y, z) up to scale: the branch with the largest of 4w², 4x², 4y², 4z².
    let (w, v) = if trace >= e[0][0] && trace >= e[1][1] && trace >= e[2][2] {
        let s = (1.0 + trace).max(0.0).sqrt() * 2.0; // 4w
        (
            0.25 * s,
            [
                (e[2][1] - e[1][2]) / s,
                (e[0][2] - e[2][0]) / s,
                (e[1][0] - e[0][1]) / s,
            ],
        )
    } else if e[0][0] >= e[1][1] && e[0][0] >= e[2][2] {
        let s = (1.0 + e[0][0] - e[1][1] - e[2][2]).max(0.0).sqrt() * 2.0; // 4x
        (
            (e[2][1] - e[1][2]) / s,
            [0.25 * s, (e[0][1] + e[1][0]) / s, (e[0][2] + e[2][0]) / s],
        )
    } else if e[1][1] >= e[2][2] {
        let s = (1.0 - e[0][0] + e[1][1] - e[2][2]).max(0.0).sqrt() * 2.0; // 4y
        (
            (e[0][2] - e[2][0]) / s,
            [(e[0][1] + e[1][0]) / s, 0.25 * s, (e[1][2] + e[2][1]) / s],
        )
    } else {
        let s = (1.0 - e[0][0] - e[1][1] + e[2][2]).max(0.0).sqrt() * 2.0; // 4z
        (
            (e[1][0] - e[0][1]) / s,
            [(e[0][2] + e[2][0]) / s, (e[1][2] + e[2][1]) / s, 0.25 * s],
        )
    };
    // The shortest rotation: w ≥ 0.
    let (w, v) = if w < 0.0 {
        (-w, [-v[0], -v[1], -v[2]])
    } else {
        (w, v)
    };
    let norm_v = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if norm_v == 0.0 {
        return [0.0; 3];
    }
    // θ = 2·atan2(|v|, w); ω = θ·v/|v| (scale of (w, v) cancels).
    let factor = 2.0 * norm_v.atan2(w) / norm_v;
    [factor * v[0], factor * v[1], factor * v[2]]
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
