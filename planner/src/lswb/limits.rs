//! Velocity, acceleration and jerk limits of an LSwB motion, one per axis of its space (task
//! axes or joints), with the optional magnitude limit on the translational part.

use super::error::LswbError;
use crate::JointLimits;
use crate::kinematics::description::CartesianLimits;
use crate::ptp::PtpLimits;
use crate::ptp::line_limits;

/// Limits of every axis, validated: finite and positive (thesis (4.45) per axis; with `norm`
/// the first value bounds the magnitude of the first three components, the position).
#[derive(Debug, Clone, PartialEq)]
pub struct LswbLimits {
    limits: CartesianLimits,
    dim: usize,
}

impl LswbLimits {
    /// Limits for `dim` axes from one value (every axis) or one value per axis of each kind;
    /// `norm` bounds the translational magnitude by the first value (needs `dim >= 3`).
    ///
    /// # Errors
    /// [`LswbError::LimitCount`] for a list of another length, [`LswbError::InvalidLimit`] for a
    /// value that is not finite and positive (or `norm` with fewer than 3 axes).
    pub fn new(
        velocity: &[f64],
        acceleration: &[f64],
        jerk: &[f64],
        norm: bool,
        dim: usize,
    ) -> Result<LswbLimits, LswbError> {
        let expand = |v: &[f64], what: &'static str| -> Result<Vec<f64>, LswbError> {
            let out: Vec<f64> = match v.len() {
                1 => vec![v[0]; dim],
                n if n == dim => v.to_vec(),
                got => {
                    return Err(LswbError::LimitCount {
                        what,
                        expected: dim,
                        got,
                    });
                }
            };
            for (axis, &value) in out.iter().enumerate() {
                // With `norm`, axes 2 and 3 of the position are not used.
                let used = !(norm && (1..3).contains(&axis));
                if used && !(value.is_finite() && value > 0.0) {
                    return Err(LswbError::InvalidLimit { axis, what, value });
                }
            }
            Ok(out)
        };
        if norm && dim < 3 {
            return Err(LswbError::InvalidLimit {
                axis: 0,
                what: "velocity",
                value: f64::NAN,
            });
        }
        Ok(LswbLimits {
            limits: CartesianLimits {
                velocity: Some(expand(velocity, "velocity")?),
                acceleration: Some(expand(acceleration, "acceleration")?),
                jerk: Some(expand(jerk, "jerk")?),
                norm,
            },
            dim,
        })
    }

    /// From Cartesian limits (a robot's or a job's, expanded to the task dimension `dim`).
    ///
    /// # Errors
    /// As [`LswbLimits::new`]; a missing kind of limit is [`LswbError::InvalidLimit`] with a
    /// NaN value.
    pub fn from_cartesian(limits: &CartesianLimits, dim: usize) -> Result<LswbLimits, LswbError> {
        let get = |v: &Option<Vec<f64>>| v.clone().unwrap_or_else(|| vec![f64::NAN]);
        LswbLimits::new(
            &get(&limits.velocity),
            &get(&limits.acceleration),
            &get(&limits.jerk),
            limits.norm,
            dim,
        )
    }

    /// Per-joint limits for a joint-space motion (Sec. 4.4); every joint needs all three.
    ///
    /// # Errors
    /// [`LswbError::InvalidLimit`] naming the first joint without a positive limit.
    pub fn from_joints(limits: &[JointLimits]) -> Result<LswbLimits, LswbError> {
        let nan = f64::NAN;
        let v: Vec<f64> = limits.iter().map(|l| l.velocity.unwrap_or(nan)).collect();
        let a: Vec<f64> = limits
            .iter()
            .map(|l| l.acceleration.unwrap_or(nan))
            .collect();
        let j: Vec<f64> = limits.iter().map(|l| l.jerk.unwrap_or(nan)).collect();
        LswbLimits::new(&v, &a, &j, false, limits.len())
    }

    /// Number of axes.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Whether the first value bounds the translational magnitude.
    pub fn norm(&self) -> bool {
        self.limits.norm
    }

    /// Leading components bounded by their magnitude: 3 with `norm`, else 0.
    pub fn norm_dims(&self) -> usize {
        if self.limits.norm { 3 } else { 0 }
    }

    fn values(v: &Option<Vec<f64>>) -> &[f64] {
        v.as_deref().unwrap_or(&[])
    }

    /// Velocity limit of each axis.
    pub fn velocity(&self) -> &[f64] {
        Self::values(&self.limits.velocity)
    }

    /// Acceleration limit of each axis.
    pub fn acceleration(&self) -> &[f64] {
        Self::values(&self.limits.acceleration)
    }

    /// Jerk limit of each axis.
    pub fn jerk(&self) -> &[f64] {
        Self::values(&self.limits.jerk)
    }

    /// The limits as [`CartesianLimits`] (every kind given, one value per axis).
    pub fn as_cartesian(&self) -> &CartesianLimits {
        &self.limits
    }

    /// Limits of the path coordinate `r` on a straight line whose coordinates change by
    /// `delta` over the length `length`, thesis (4.44)–(4.46): per axis `lim_k·L/|Δ_k|`, the
    /// smallest over the axes that move (with `norm`, the magnitude for the position).
    ///
    /// # Errors
    /// [`LswbError::InvalidLimit`] when no axis moves (never for a segment of positive length).
    pub fn segment(&self, delta: &[f64], length: f64) -> Result<PtpLimits, LswbError> {
        line_limits(delta, length, &self.limits).map_err(|_| LswbError::InvalidLimit {
            axis: 0,
            what: "velocity",
            value: f64::NAN,
        })
    }
}
