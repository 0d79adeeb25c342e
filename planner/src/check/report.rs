//! The report of a check: peaks per joint and task axis, the six summary ratios, and the
//! violations grouped by kind and column.

use std::fmt;

use serde::Serialize;

/// The largest |value| / limit of one column, and where it is.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Peak {
    /// Column (`qd2`) or task quantity (`xd`: velocity of `x`; `|xyz|dd`: norm of the
    /// translational acceleration).
    pub column: String,
    /// Sample index.
    pub index: usize,
    /// Time the value refers to, s.
    pub time: f64,
    /// The value (the magnitude for a norm).
    pub value: f64,
    /// The limit.
    pub limit: f64,
    /// |value| / limit.
    pub ratio: f64,
}

/// Peaks of one joint or task axis.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct AxisReport {
    /// Joint (`q1`) or task axis (`x`, or `|xyz|` for a norm limit) name.
    pub name: String,
    /// Velocity peak, if limited.
    pub velocity: Option<Peak>,
    /// Acceleration peak, if limited.
    pub acceleration: Option<Peak>,
    /// Jerk peak, if limited.
    pub jerk: Option<Peak>,
}

/// One value for each of the six summary quantities of SPEC.md §4 (`max_ratio`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PerQuantity<T> {
    /// Joint velocity.
    pub joint_velocity: T,
    /// Joint acceleration.
    pub joint_acceleration: T,
    /// Joint jerk.
    pub joint_jerk: T,
    /// Cartesian velocity.
    pub cartesian_velocity: T,
    /// Cartesian acceleration.
    pub cartesian_acceleration: T,
    /// Cartesian jerk.
    pub cartesian_jerk: T,
}

/// The six summary ratios (maxima over joints / task axes); `None` (JSON `null`) where nothing
/// is limited.
pub type MaxRatio = PerQuantity<Option<f64>>;

/// The worst sample of each of the six summary ratios.
pub type WorstSamples = PerQuantity<Option<Peak>>;

/// What kind of rule a sample broke (in the order the report lists them: structural kinds
/// first).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ViolationKind {
    /// Table and limits do not fit together (or the table is empty).
    Layout,
    /// A NaN or infinite number.
    NonFinite,
    /// Time not strictly increasing.
    Time,
    /// Too few samples, or samples too far apart, to judge the motion (see the module
    /// documentation: fewer than 4 samples, or an interval longer than a quarter of the
    /// shortest acceleration ramp `acceleration / jerk` of the limits).
    TooSparse,
    /// A velocity, acceleration or jerk ratio above 1.
    Limit,
    /// A joint position outside its range.
    PositionRange,
    /// A derivative column disagrees with the differences of the column before it.
    Consistency,
    /// A task column disagrees with the forward kinematics of the joint columns.
    TaskColumn,
    /// A jump in acceleration larger than the jerk allows.
    Continuity,
}

/// All violations of one kind in one column: how many, and the worst.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Violation {
    /// Kind of rule.
    pub kind: ViolationKind,
    /// Column concerned.
    pub column: String,
    /// Number of samples violating it.
    pub count: usize,
    /// Sample index of the worst.
    pub index: usize,
    /// Its time, s.
    pub time: f64,
    /// Its value (for consistency: the mismatch; for continuity: the jump).
    pub value: f64,
    /// What it is compared with (limit, tolerance or allowed jump).
    pub limit: f64,
    /// How bad, to rank violations: value / limit; infinite for structural violations; for the
    /// sampled-jerk consistency bounds the mismatch relative to what any jerk-limited motion
    /// could produce (see the module documentation), so it may be below 1.
    pub severity: f64,
    /// A sentence describing the worst instance.
    pub message: String,
}

/// The result of [`check`](super::check) or [`Checker::finish`](super::Checker::finish).
/// Serializes as `{"samples", "duration", "max_ratio": {…six ratios…}, "feasible", "worst",
/// "joints", "axes", "violations"}`; its `Display` names the worst violation.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct CheckReport {
    /// Number of samples.
    pub samples: usize,
    /// Time of the last sample minus the first, s.
    pub duration: f64,
    /// The six summary ratios.
    pub max_ratio: MaxRatio,
    /// No ratio above `1 + ratio_tolerance` and no other violation.
    pub feasible: bool,
    /// The worst sample of each summary ratio.
    pub worst: WorstSamples,
    /// Per-joint peaks.
    pub joints: Vec<AxisReport>,
    /// Per-task-axis peaks (from the joint columns through the robot's kinematics).
    pub axes: Vec<AxisReport>,
    /// Violations, grouped by kind and column, structural ones first.
    pub violations: Vec<Violation>,
}

impl CheckReport {
    /// The worst violation: structural ones (layout, non-finite, time, too sparse) first, then
    /// the largest severity.
    pub fn worst_violation(&self) -> Option<&Violation> {
        self.violations.iter().max_by(|a, b| {
            a.kind
                .is_structural()
                .cmp(&b.kind.is_structural())
                .then(a.severity.total_cmp(&b.severity))
        })
    }
}

impl fmt::Display for CheckReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let r = &self.max_ratio;
        let ratios = [
            ("joint velocity", r.joint_velocity),
            ("joint acceleration", r.joint_acceleration),
            ("joint jerk", r.joint_jerk),
            ("cartesian velocity", r.cartesian_velocity),
            ("cartesian acceleration", r.cartesian_acceleration),
            ("cartesian jerk", r.cartesian_jerk),
        ];
        let list: Vec<String> = ratios
            .iter()
            .filter_map(|(name, v)| v.map(|v| format!("{name} {v:.6}")))
            .collect();
        let list = if list.is_empty() {
            "no limits".to_string()
        } else {
            list.join(", ")
        };
        if self.feasible {
            write!(
                f,
                "feasible: {} samples over {} s; max ratios: {list}",
                self.samples, self.duration
            )
        } else {
            write!(
                f,
                "infeasible: {} violation group(s) in {} samples",
                self.violations.len(),
                self.samples
            )?;
            if let Some(v) = self.worst_violation() {
                write!(f, "; worst: {}", v.message)?;
            }
            write!(f, "; max ratios: {list}")
        }
    }
}

impl ViolationKind {
    /// Layout, non-finite, time and too-sparse violations: the table cannot be judged at all.
    pub fn is_structural(self) -> bool {
        matches!(
            self,
            ViolationKind::Layout
                | ViolationKind::NonFinite
                | ViolationKind::Time
                | ViolationKind::TooSparse
        )
    }
}
