//! Orientation along a path for pose robots: roll, pitch, yaw (thesis App. D) as a function of
//! the path parameter — fixed, turned the short way (the geodesic between two rotations), or
//! interpolated linearly in the angles as given (thesis (4.3)).
//!
//! The task vector of a pose robot holds roll, pitch and yaw, and the job's limits are on their
//! rates; the path's derivatives `φ_s, φ_ss, φ_sss` are those of the angles of the rotation
//! `R(s)`. For a geodesic `R(s) = R₀·exp(s[ω]×)` they come from the unit quaternion
//! `q(s) = q₀ ⊗ (cos(sθ/2), sin(sθ/2)·n)`, `ω = θn`, through [`rpy_of_quaternion`] in Taylor
//! arithmetic (exact derivatives, no differencing). At pitch = ±π/2 (gimbal lock) roll and yaw
//! are not functions of the rotation and their rates are unbounded: the derivatives there are
//! NaN, which the planners report as such (an error naming the path parameter).

use super::error::{PathError, finite3};
use super::vec3::{V3, add, scale, sub};
use trajgen_kinematics::Jet;

/// Roll, pitch, yaw and their first three `s`-derivatives at one `s`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OrientationPoint {
    /// `[roll, pitch, yaw]` (rad).
    pub rpy: [f64; 3],
    /// First derivative with respect to `s`.
    pub d1: [f64; 3],
    /// Second derivative.
    pub d2: [f64; 3],
    /// Third derivative.
    pub d3: [f64; 3],
}

/// How the orientation moves.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Motion {
    /// `φ(s) = φ₀ + s·Δ` in the angles as given (thesis (4.3)); fixed when `Δ = 0`.
    Linear { start: V3, delta: V3 },
    /// `q(s) = q₀ ⊗ (cos(sθ/2), sin(sθ/2)·n)`: the shortest rotation from the start to the end.
    Geodesic {
        start: [f64; 4],
        axis: V3,
        angle: f64,
        start_rpy: V3,
        end_rpy: V3,
    },
}

/// The orientation of a pose task along a path (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orientation {
    motion: Motion,
}

/// The unit quaternion `(w, x, y, z)` of `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.
pub(crate) fn quaternion_of_rpy(rpy: [f64; 3]) -> [f64; 4] {
    let q = nalgebra::UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]);
    [q.w, q.i, q.j, q.k]
}

/// `a ⊗ b` for quaternions `(w, x, y, z)` of jets.
pub(crate) fn quaternion_product(a: [Jet; 4], b: [Jet; 4]) -> [Jet; 4] {
    let [aw, ax, ay, az] = a;
    let [bw, bx, by, bz] = b;
    [
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ]
}

/// Relative size below which `cos(pitch)` counts as 0 (gimbal lock).
const GIMBAL: f64 = 1e-9;

/// Whether the orientation `rpy = [roll, pitch, yaw]` is at gimbal lock: `|cos(pitch)|` at
/// most 1e-9 (pitch = ±π/2 to rounding), the same test as [`rpy_of_quaternion`]'s. There the
/// rotation is well defined but roll and yaw are not functions of it: their rates, which the
/// limits bound, have no bound, and the task Jacobian of roll, pitch and yaw loses a rank
/// (inverse kinematics would call the arm singular where only the angles are).
pub(crate) fn at_gimbal_lock(rpy: [f64; 3]) -> bool {
    rpy[1].cos().abs() <= GIMBAL
}

/// Roll, pitch, yaw of the rotation of the quaternion `q` (any positive scale: the angles are
/// ratios of its rotation matrix `M = |q|²R`), as jets; `None` at gimbal lock
/// (`cos(pitch) < 1e-9`), where roll and yaw are not functions of the rotation.
///
/// roll = atan2(M₂₁, M₂₂), pitch = atan2(−M₂₀, √(M₀₀² + M₁₀²)), yaw = atan2(M₁₀, M₀₀), as
/// [`rotation_to_rpy`](crate::ik::rotation_to_rpy).
pub(crate) fn rpy_of_quaternion(q: [Jet; 4]) -> Option<[Jet; 3]> {
    let [w, x, y, z] = q;
    let two = |j: Jet| j.scale(2.0);
    let m00 = w * w + x * x - y * y - z * z;
    let m10 = two(x * y + w * z);
    let m20 = two(x * z - w * y);
    let m21 = two(y * z + w * x);
    let m22 = w * w - x * x - y * y + z * z;
    let sq = m00 * m00 + m10 * m10;
    let size = (w * w + x * x + y * y + z * z).value();
    let floor = (GIMBAL * size) * (GIMBAL * size);
    if sq.value().is_nan() || sq.value() <= floor {
        return None;
    }
    Some([m21.atan2(m22), (-m20).atan2(sq.sqrt()), m10.atan2(m00)])
}

impl Orientation {
    /// The constant orientation `rpy`.
    pub fn fixed(rpy: [f64; 3]) -> Result<Orientation, PathError> {
        finite3("orientation rpy", rpy)?;
        Ok(Orientation {
            motion: Motion::Linear {
                start: rpy,
                delta: [0.0; 3],
            },
        })
    }

    /// Linear interpolation of the angles from `start` (`s = 0`) to `end` (`s = 1`), thesis
    /// (4.3): `φ_s = end − start`, `φ_ss = φ_sss = 0`, for every real `s`. The angles are
    /// interpolated as given, without wrapping (roll 3.1 → −3.1 turns 6.2 rad); prefer
    /// [`Orientation::geodesic`], which turns the short way.
    pub fn linear(start: [f64; 3], end: [f64; 3]) -> Result<Orientation, PathError> {
        finite3("orientation start rpy", start)?;
        finite3("orientation end rpy", end)?;
        let delta = sub(end, start);
        finite3("orientation change", delta)?;
        Ok(Orientation {
            motion: Motion::Linear { start, delta },
        })
    }

    /// The shortest rotation from `start` (`s = 0`) to `end` (`s = 1`), at a constant angular
    /// rate (see the module docs): roll 3.1 → −3.1 turns 0.08 rad.
    pub fn geodesic(start: [f64; 3], end: [f64; 3]) -> Result<Orientation, PathError> {
        finite3("orientation start rpy", start)?;
        finite3("orientation end rpy", end)?;
        let (qa, qb) = (quaternion_of_rpy(start), quaternion_of_rpy(end));
        let a = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            qa[0], qa[1], qa[2], qa[3],
        ));
        let b = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            qb[0], qb[1], qb[2], qb[3],
        ));
        // The relative rotation, the short way round (w ≥ 0).
        let mut rel = a.inverse() * b;
        if rel.w < 0.0 {
            rel = nalgebra::UnitQuaternion::new_unchecked(-rel.into_inner());
        }
        let v = rel.imag();
        let norm = v.norm();
        let angle = 2.0 * norm.atan2(rel.w);
        let axis = if norm > 0.0 {
            [v.x / norm, v.y / norm, v.z / norm]
        } else {
            [0.0; 3]
        };
        Ok(Orientation {
            motion: Motion::Geodesic {
                start: qa,
                axis,
                angle,
                start_rpy: start,
                end_rpy: end,
            },
        })
    }

    /// Whether the orientation is constant.
    pub fn is_fixed(&self) -> bool {
        match self.motion {
            Motion::Linear { delta, .. } => delta == [0.0; 3],
            Motion::Geodesic { angle, .. } => angle == 0.0,
        }
    }

    /// Roll, pitch, yaw at `s = 0` (as given).
    pub fn start(&self) -> [f64; 3] {
        match self.motion {
            Motion::Linear { start, .. } => start,
            Motion::Geodesic { start_rpy, .. } => start_rpy,
        }
    }

    /// Roll, pitch, yaw at `s = 1` (as given).
    pub fn end(&self) -> [f64; 3] {
        match self.motion {
            Motion::Linear { start, delta } => add(start, delta),
            Motion::Geodesic { end_rpy, .. } => end_rpy,
        }
    }

    /// The angle turned from `s = 0` to `s = 1`, rad (of the rotation; for a linear
    /// interpolation of the angles, the norm of their change).
    pub fn angle(&self) -> f64 {
        match self.motion {
            Motion::Linear { delta, .. } => super::vec3::norm(delta),
            Motion::Geodesic { angle, .. } => angle,
        }
    }

    /// Where the orientation comes closest to gimbal lock (pitch = ±90°, where roll and yaw
    /// rates have no bound): `(s, cos(pitch))` at the `s ∈ [0, 1]` of the smallest
    /// `cos(pitch)`, in closed form, between any knots.
    ///
    /// A geodesic `R(φ) = R₀·Rot(n, φ)`, `φ = sθ`, has (Rodrigues)
    /// `R₂₀(φ) = −sin(pitch) = A + B sin φ + C (1 − cos φ)` with `r` the last row of `R₀`,
    /// `A = r_x`, `B = r·(n × e_x)`, `C = n_x (r·n) − r_x`: its extremes are at `φ = 0`, `θ`
    /// and where `(sin φ, cos φ) ∝ ±(B, −C)`; `cos(pitch) = √(M₀₀² + M₁₀²)` is evaluated at
    /// each from the quaternion (no cancellation next to the lock). The angles interpolated
    /// as given have `|cos(pitch(s))|` smallest at an end or where the pitch crosses ±90°.
    pub fn closest_to_gimbal_lock(&self) -> (f64, f64) {
        match self.motion {
            Motion::Linear { start, delta } => {
                let pitch = |s: f64| start[1] + s * delta[1];
                let mut best = [0.0, 1.0]
                    .map(|s| (s, pitch(s).cos().abs()))
                    .into_iter()
                    .fold((0.0, f64::INFINITY), |b, c| if c.1 < b.1 { c } else { b });
                if delta[1] != 0.0 {
                    // The first crossing of ±90° inside [0, 1].
                    let half = std::f64::consts::FRAC_PI_2;
                    let (a, b) = (pitch(0.0), pitch(1.0));
                    let k = ((a.min(b) - half) / std::f64::consts::PI).ceil();
                    let crossing = half + k * std::f64::consts::PI;
                    if crossing <= a.max(b) {
                        let s = ((crossing - start[1]) / delta[1]).clamp(0.0, 1.0);
                        best = (s, pitch(s).cos().abs());
                    }
                }
                best
            }
            Motion::Geodesic {
                start, axis, angle, ..
            } => {
                let [w, x, y, z] = start;
                let r = [
                    2.0 * (x * z - w * y),
                    2.0 * (y * z + w * x),
                    1.0 - 2.0 * (x * x + y * y),
                ];
                let [nx, ny, nz] = axis;
                let b = r[1] * nz - r[2] * ny;
                let c = nx * (r[0] * nx + r[1] * ny + r[2] * nz) - r[0];
                let tau = std::f64::consts::TAU;
                let peak = b.atan2(-c).rem_euclid(tau);
                let cos_pitch = |phi: f64| {
                    let (sn, cs) = (0.5 * phi).sin_cos();
                    let q = quaternion_product(
                        start.map(Jet::constant),
                        [cs, sn * nx, sn * ny, sn * nz].map(Jet::constant),
                    )
                    .map(|j| j.value());
                    let [w, x, y, z] = q;
                    let size = w * w + x * x + y * y + z * z;
                    let m00 = w * w + x * x - y * y - z * z;
                    let m10 = 2.0 * (x * y + w * z);
                    m00.hypot(m10) / size
                };
                let mut candidates = vec![0.0, angle];
                for phi in [peak, (peak + std::f64::consts::PI).rem_euclid(tau)] {
                    if (b != 0.0 || c != 0.0) && phi <= angle {
                        candidates.push(phi);
                    }
                }
                candidates
                    .into_iter()
                    .map(|phi| {
                        let s = if angle > 0.0 { phi / angle } else { 0.0 };
                        (s, cos_pitch(phi))
                    })
                    .fold((0.0, f64::INFINITY), |b, c| if c.1 < b.1 { c } else { b })
            }
        }
    }

    /// The `s` where the orientation passes through gimbal lock (`cos(pitch) < 1e-9`, as
    /// [`Orientation::eval`] takes it), anywhere in `[0, 1]`, or `None`
    /// ([`Orientation::closest_to_gimbal_lock`]).
    pub fn gimbal_lock(&self) -> Option<f64> {
        let (s, cos_pitch) = self.closest_to_gimbal_lock();
        (cos_pitch.is_nan() || cos_pitch < GIMBAL).then_some(s)
    }

    /// Roll, pitch, yaw and derivatives at `s`. At gimbal lock (geodesic only) the
    /// derivatives are NaN.
    pub fn eval(&self, s: f64, out: &mut OrientationPoint) {
        match self.motion {
            Motion::Linear { start, delta } => {
                out.rpy = add(start, scale(s, delta));
                out.d1 = delta;
                out.d2 = [0.0; 3];
                out.d3 = [0.0; 3];
            }
            Motion::Geodesic {
                start, axis, angle, ..
            } => {
                let half = Jet([0.5 * angle * s, 0.5 * angle, 0.0, 0.0]);
                let (sn, cs) = half.sin_cos();
                let rel = [cs, sn.scale(axis[0]), sn.scale(axis[1]), sn.scale(axis[2])];
                let q = quaternion_product(start.map(Jet::constant), rel);
                match rpy_of_quaternion(q) {
                    Some(angles) => {
                        for (i, a) in angles.iter().enumerate() {
                            let [v, d1, d2, d3] = a.derivatives();
                            out.rpy[i] = v;
                            out.d1[i] = d1;
                            out.d2[i] = d2;
                            out.d3[i] = d3;
                        }
                    }
                    None => {
                        // Gimbal lock: the rotation is well defined, its angles' rates are not.
                        let rpy = crate::ik::rotation_to_rpy(&rotation_of(q));
                        out.rpy = rpy;
                        out.d1 = [f64::NAN; 3];
                        out.d2 = [f64::NAN; 3];
                        out.d3 = [f64::NAN; 3];
                    }
                }
            }
        }
    }
}

/// The rotation matrix (row-major) of the value of a quaternion of jets.
fn rotation_of(q: [Jet; 4]) -> [[f64; 3]; 3] {
    let [w, x, y, z] = q.map(|j| j.value());
    let n = (w * w + x * x + y * y + z * z).sqrt();
    let (w, x, y, z) = (w / n, x / n, y / n, z / n);
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ik::{rotation_to_rpy, rpy_to_rotation};

    #[test]
    fn geodesic_turns_the_short_way_and_its_derivatives_match_differences() {
        // The case: roll −3.14159 → 3.1 is 0.04 rad the short way.
        #[allow(clippy::approx_constant)]
        let (a, b) = ([-3.14159, 0.2, 0.5], [3.1, 0.25, 0.45]);
        let o = Orientation::geodesic(a, b).unwrap_or_else(|e| panic!("{e}"));
        assert!(o.angle() < 0.1, "{}", o.angle());
        let rot = |s: f64| {
            let mut p = OrientationPoint::default();
            o.eval(s, &mut p);
            p
        };
        // Ends are the rotations given.
        for (s, rpy) in [(0.0, a), (1.0, b)] {
            let (r, want) = (rpy_to_rotation(rot(s).rpy), rpy_to_rotation(rpy));
            for i in 0..3 {
                for j in 0..3 {
                    assert!((r[i][j] - want[i][j]).abs() < 1e-12);
                }
            }
        }
        // Derivatives against central differences of the angles (unwrapped).
        let h = 1e-4;
        for s in [0.1, 0.5, 0.9] {
            let (p, m, c) = (rot(s + h), rot(s - h), rot(s));
            for i in 0..3 {
                let wrap = |d: f64| d - std::f64::consts::TAU * (d / std::f64::consts::TAU).round();
                let d1 = wrap(p.rpy[i] - m.rpy[i]) / (2.0 * h);
                assert!(
                    (d1 - c.d1[i]).abs() < 1e-6,
                    "d1 {i} at {s}: {d1} vs {}",
                    c.d1[i]
                );
                let d2 = (p.d1[i] - m.d1[i]) / (2.0 * h);
                assert!(
                    (d2 - c.d2[i]).abs() < 1e-6,
                    "d2 {i} at {s}: {d2} vs {}",
                    c.d2[i]
                );
                let d3 = (p.d2[i] - m.d2[i]) / (2.0 * h);
                assert!(
                    (d3 - c.d3[i]).abs() < 1e-5,
                    "d3 {i} at {s}: {d3} vs {}",
                    c.d3[i]
                );
            }
        }
        // The angles are those of the rotation.
        let c = rot(0.3);
        let back = rotation_to_rpy(&rpy_to_rotation(c.rpy));
        for (b, r) in back.iter().zip(c.rpy) {
            let d = b - r;
            assert!(
                (d - std::f64::consts::TAU * (d / std::f64::consts::TAU).round()).abs() < 1e-12
            );
        }
    }

    #[test]
    fn gimbal_lock_gives_nan_rates_not_nan_angles() {
        let half_pi = std::f64::consts::FRAC_PI_2;
        let o = Orientation::geodesic([0.0, half_pi - 0.2, 0.0], [0.0, half_pi + 0.2, 0.0])
            .unwrap_or_else(|e| panic!("{e}"));
        let mut p = OrientationPoint::default();
        o.eval(0.5, &mut p);
        assert!(p.rpy.iter().all(|v| v.is_finite()), "{p:?}");
        assert!(p.d1.iter().any(|v| v.is_nan()), "{p:?}");
        o.eval(0.25, &mut p);
        assert!(p.d1.iter().all(|v| v.is_finite()), "{p:?}");
    }
}
