//! The limits a motion is planned with and checked against, in one place.
//!
//! * [`JointLimits`]: one joint's position range and velocity, acceleration and jerk bounds
//!   (actuator limits, thesis (5.3)), as a robot file gives them;
//! * [`CartesianLimits`]: velocity, acceleration and jerk of the task (process limits, (5.4)):
//!   one value for every task axis, or one per axis, on each component or on the magnitude of
//!   the translational part (`norm`);
//! * [`Limits`]: both together, as a job states them — what every planner keeps and the
//!   independent checker verifies;
//! * [`AxisLimits`]: the three bounds of one joint or task axis, as the checker looks them up.
//!
//! The algorithms take their own validated forms of these: the 1-D profile's
//! [`PtpLimits`](crate::ptp::PtpLimits) and the per-axis [`LswbLimits`](crate::lswb::LswbLimits).

use crate::Kinematics;

pub use trajgen_kinematics::description::{CartesianLimits, JointLimits};

/// Velocity, acceleration and jerk bounds of one joint or task axis (`None`: unbounded).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AxisLimits {
    /// Maximum |velocity|.
    pub velocity: Option<f64>,
    /// Maximum |acceleration|.
    pub acceleration: Option<f64>,
    /// Maximum |jerk|.
    pub jerk: Option<f64>,
}

impl AxisLimits {
    /// The three bounds as `[velocity, acceleration, jerk]`.
    pub fn as_array(&self) -> [Option<f64>; 3] {
        [self.velocity, self.acceleration, self.jerk]
    }
}

impl From<&JointLimits> for AxisLimits {
    fn from(l: &JointLimits) -> AxisLimits {
        AxisLimits {
            velocity: l.velocity,
            acceleration: l.acceleration,
            jerk: l.jerk,
        }
    }
}

/// The value of a Cartesian limit list for task axis `axis`: a single value applies to every
/// axis; `None` past the end of a shorter list.
pub fn cartesian_value(values: &Option<Vec<f64>>, axis: usize) -> Option<f64> {
    let v = values.as_ref()?;
    if v.len() == 1 {
        v.first().copied()
    } else {
        v.get(axis).copied()
    }
}

/// The bounds of task axis `axis` under `limits` (with `norm`, axis 0 carries the bound of the
/// translational magnitude).
pub fn cartesian_axis(limits: &CartesianLimits, axis: usize) -> AxisLimits {
    AxisLimits {
        velocity: cartesian_value(&limits.velocity, axis),
        acceleration: cartesian_value(&limits.acceleration, axis),
        jerk: cartesian_value(&limits.jerk, axis),
    }
}

/// Expand `limits` to one value per axis of a `dim`-axis task (a single value applies to
/// every axis; missing axes become NaN, which validation reports).
pub fn expand_cartesian(limits: &CartesianLimits, dim: usize) -> CartesianLimits {
    let expand = |v: &Option<Vec<f64>>| {
        v.as_ref().map(|_| {
            (0..dim)
                .map(|i| cartesian_value(v, i).unwrap_or(f64::NAN))
                .collect()
        })
    };
    CartesianLimits {
        velocity: expand(&limits.velocity),
        acceleration: expand(&limits.acceleration),
        jerk: expand(&limits.jerk),
        norm: limits.norm,
    }
}

/// Joint and Cartesian limits of one motion: what a planner keeps and the checker verifies.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Limits {
    /// One entry per joint.
    pub joint: Vec<JointLimits>,
    /// Process limits, if any.
    pub cartesian: Option<CartesianLimits>,
}

impl Limits {
    /// The limits of `kin`'s robot file: its joint limits and its default Cartesian limits.
    pub fn from_robot<K: Kinematics + ?Sized>(kin: &K) -> Limits {
        Limits {
            joint: kin.joint_limits().to_vec(),
            cartesian: kin.cartesian_limits().cloned(),
        }
    }

    /// The bounds of joint `j` (unbounded past the end).
    pub fn joint_axis(&self, j: usize) -> AxisLimits {
        self.joint.get(j).map(AxisLimits::from).unwrap_or_default()
    }

    /// The bounds of task axis `i`, if there are Cartesian limits.
    pub fn cartesian_axis(&self, i: usize) -> Option<AxisLimits> {
        self.cartesian.as_ref().map(|c| cartesian_axis(c, i))
    }
}

/// The largest velocity, acceleration and jerk ratios (|value| / limit, over every limited
/// joint and task axis) of a motion along a curve at one instant, by the chain rule (thesis
/// (5.9)–(5.11), the same for the task): with `[u̇, ü, u⃛]` the time derivatives of the curve
/// parameter and `[f_u, f_uu, f_uuu]` a coordinate's derivatives along the curve,
///
/// * `ḟ = f_u u̇`
/// * `f̈ = f_u ü + f_uu u̇²`
/// * `f⃛ = f_u u⃛ + 3 f_uu u̇ ü + f_uuu u̇³`
///
/// `joint[j]` and `task[i]` hold those derivatives per joint and task axis; with `norm` the
/// first axis's limits bound the magnitude of the translational (first three) components. A
/// NaN derivative gives an infinite ratio.
pub fn ratios_along(
    limits: &Limits,
    joint: &[[f64; 3]],
    task: &[[f64; 3]],
    [ud, udd, uddd]: [f64; 3],
) -> [f64; 3] {
    let time = |d: &[f64; 3]| {
        [
            d[0] * ud,
            d[0] * udd + d[1] * ud * ud,
            d[0] * uddd + 3.0 * d[1] * ud * udd + d[2] * ud * ud * ud,
        ]
    };
    let mut worst = [0.0f64; 3];
    let mut bump = |values: [f64; 3], bounds: [Option<f64>; 3]| {
        for ((w, v), b) in worst.iter_mut().zip(values).zip(bounds) {
            if let Some(b) = b.filter(|b| *b > 0.0) {
                let r = v.abs() / b;
                *w = if r.is_nan() { f64::INFINITY } else { w.max(r) };
            }
        }
    };
    for (j, d) in joint.iter().enumerate() {
        bump(time(d), limits.joint_axis(j).as_array());
    }
    if let Some(c) = &limits.cartesian {
        let first = if c.norm && task.len() >= 3 {
            let mut sq = [0.0f64; 3];
            for d in &task[..3] {
                for (s, v) in sq.iter_mut().zip(time(d)) {
                    *s += v * v;
                }
            }
            bump(sq.map(f64::sqrt), cartesian_axis(c, 0).as_array());
            3
        } else {
            0
        };
        for (i, d) in task.iter().enumerate().skip(first) {
            bump(time(d), cartesian_axis(c, i).as_array());
        }
    }
    worst
}
