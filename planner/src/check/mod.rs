//! The independent checker: limits, consistency and continuity of a sampled trajectory, from the
//! sample table alone.
//!
//! The checker knows nothing of the planner or of the robot's kinematics; it sees only a
//! [`SampleTable`] (the CSV of SPEC.md §4) and [`Limits`]. What it checks:
//!
//! * **Finite numbers** and **strictly increasing time**.
//! * **Joint limits**: `max |qd|`, `|qdd|`, `|qddd|` over the samples divided by the joint's
//!   limit (its *ratio*); positions inside the joint range.
//! * **Cartesian limits**: task velocity, acceleration and jerk are derived by divided differences
//!   of the task position columns (the table holds positions only): velocity `(x₊ − x)/h` at
//!   interval midpoints, acceleration `2·x[t₋, t, t₊]` at interior samples, jerk
//!   `6·x[t₋, t, t₊, t₊₊]` at interval midpoints (`x[…]` the divided differences; orientation
//!   columns `roll`, `pitch`, `yaw` are unwrapped first). Each of these is a weighted *average*
//!   (B-spline kernel) of the true derivative over its stencil, so it never exceeds the true
//!   maximum; to keep floating-point noise from raising a ratio, the ratio uses the magnitude
//!   minus a rounding allowance `16·2ᵖ·ε·max|x| / hᵖ` for derivative order `p`. With `norm`, the
//!   first axis's limits bound the Euclidean norm of the translational part (x, y, z); further
//!   axes are checked per component.
//! * **Consistency** of each derivative column with divided differences of the column before it,
//!   at interior samples `k` with `h₁ = t_k − t_{k−1}`, `h₂ = t_{k+1} − t_k`,
//!   `D = (f_{k+1} − f_{k−1}) / (h₁ + h₂)`, and `J` the joint's jerk bound (the larger of its jerk
//!   limit and the largest `|qddd|` in the table). From Taylor's theorem with the remainder bound:
//!   - q vs qd: `|D − qd_k| ≤ |qdd_k|·|h₂ − h₁|/2 + J·(h₁³ + h₂³) / (6(h₁ + h₂))`;
//!   - qd vs qdd: `|D − qdd_k| ≤ J·(h₁² + h₂²) / (2(h₁ + h₂))`;
//!   - qdd vs qddd (the jerk may jump, so no Taylor bound applies): the secant slope of `qdd`
//!     over the interval before sample `k`, or the one after it, must lie between the `qddd`
//!     values at the ends of that interval (it is their average when the jerk is monotone on the
//!     interval, e.g. constant or switching once), widened by the jerk's second difference
//!     `|qddd_{k+1} − 2 qddd_k + qddd_{k−1}|` for jerks that curve. Only a sample whose two
//!     neighbouring intervals both hold a short jerk pulse can be reported falsely.
//!
//!   Each bound is widened by the relative [`CheckOptions::tolerance`] and a rounding allowance
//!   `64·ε·(max|f| + |f'_k|·(h₁ + h₂)) / (h₁ + h₂)`.
//! * **Continuity**: `|qdd_{k+1} − qdd_k| ≤ jmax·h·(1 + tolerance)` plus rounding, where `jmax` is
//!   the joint's jerk limit, or the largest `|qddd|` in the table when it has none.
//!
//! The trajectory is [`CheckReport::feasible`] when no ratio exceeds `1 + ratio_tolerance` and
//! nothing else is violated.

use std::fmt;

use serde::Serialize;

use crate::io::csv::SampleTable;
use crate::limits::{AxisLimits, Limits};

/// Tolerances of the checker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckOptions {
    /// A ratio counts as a violation above `1 + ratio_tolerance` (default `1e-9`).
    pub ratio_tolerance: f64,
    /// Relative widening of the consistency and continuity bounds (default `1e-6`).
    pub tolerance: f64,
    /// Check the derivative columns against differences of the position columns (default on).
    pub consistency: bool,
}

impl Default for CheckOptions {
    fn default() -> CheckOptions {
        CheckOptions {
            ratio_tolerance: 1e-9,
            tolerance: 1e-6,
            consistency: true,
        }
    }
}

/// The largest |value| / limit of one column, and where it is.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Peak {
    /// Column (`qd2`) or derived quantity (`xd`: velocity of `x`; `|xyz|dd`: norm of the
    /// translational acceleration).
    pub column: String,
    /// Sample index (for quantities at interval midpoints: the interval's first sample).
    pub index: usize,
    /// Time the value refers to, s.
    pub time: f64,
    /// The value (magnitude for derived Cartesian quantities).
    pub value: f64,
    /// The limit.
    pub limit: f64,
    /// |value| / limit (for derived Cartesian quantities after the rounding allowance).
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

/// What kind of rule a sample broke.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ViolationKind {
    /// Table and limits do not fit together (or the table is empty).
    Layout,
    /// A NaN or infinite number.
    NonFinite,
    /// Time not strictly increasing.
    Time,
    /// A velocity, acceleration or jerk ratio above 1.
    Limit,
    /// A joint position outside its range.
    PositionRange,
    /// A derivative column disagrees with the differences of the column before it.
    Consistency,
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
    /// How bad: value / limit (infinite for structural violations).
    pub severity: f64,
    /// A sentence describing the worst instance.
    pub message: String,
}

/// The result of [`check`]. Serializes as
/// `{"samples", "duration", "max_ratio": {…six ratios…}, "feasible", "worst", "joints", "axes",
/// "violations"}`; its `Display` names the worst violation.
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
    /// Per-task-axis peaks (derived by differences).
    pub axes: Vec<AxisReport>,
    /// Violations, grouped by kind and column, structural ones first.
    pub violations: Vec<Violation>,
}

impl CheckReport {
    /// The worst violation: structural ones (layout, non-finite, time) first, then the largest
    /// severity.
    pub fn worst_violation(&self) -> Option<&Violation> {
        self.violations.iter().max_by(|a, b| {
            let structural = |v: &Violation| {
                matches!(
                    v.kind,
                    ViolationKind::Layout | ViolationKind::NonFinite | ViolationKind::Time
                )
            };
            structural(a)
                .cmp(&structural(b))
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

/// Collects violations grouped by (kind, column), keeping the worst of each group.
#[derive(Default)]
struct Violations(Vec<Violation>);

impl Violations {
    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        kind: ViolationKind,
        column: &str,
        index: usize,
        time: f64,
        value: f64,
        limit: f64,
        severity: f64,
        message: impl FnOnce() -> String,
    ) {
        if let Some(v) = self
            .0
            .iter_mut()
            .find(|v| v.kind == kind && v.column == column)
        {
            v.count += 1;
            if severity > v.severity {
                *v = Violation {
                    count: v.count,
                    kind,
                    column: column.to_string(),
                    index,
                    time,
                    value,
                    limit,
                    severity,
                    message: message(),
                };
            }
        } else {
            self.0.push(Violation {
                kind,
                column: column.to_string(),
                count: 1,
                index,
                time,
                value,
                limit,
                severity,
                message: message(),
            });
        }
    }
}

fn valid_limit(l: Option<f64>) -> Option<f64> {
    l.filter(|l| l.is_finite() && *l > 0.0)
}

/// Keep the larger peak.
fn bump(best: &mut Option<Peak>, candidate: &Option<Peak>) {
    if let Some(c) = candidate
        && best.as_ref().is_none_or(|b| c.ratio > b.ratio)
    {
        *best = Some(c.clone());
    }
}

/// Peak of |values| against `limit`; `points[i]` = (index, time) of value i; `allowance` is
/// subtracted from the magnitude before dividing.
fn peak(
    column: &str,
    values: &[f64],
    points: &[(usize, f64)],
    limit: Option<f64>,
    allowance: f64,
) -> Option<Peak> {
    let limit = valid_limit(limit)?;
    let mut best = Peak {
        column: column.to_string(),
        index: points.first().map_or(0, |p| p.0),
        time: points.first().map_or(0.0, |p| p.1),
        value: 0.0,
        limit,
        ratio: 0.0,
    };
    for (v, &(index, time)) in values.iter().zip(points) {
        let ratio = (v.abs() - allowance).max(0.0) / limit;
        if ratio > best.ratio {
            best = Peak {
                column: column.to_string(),
                index,
                time,
                value: *v,
                limit,
                ratio,
            };
        }
    }
    Some(best)
}

fn unwrap_angles(v: &mut [f64]) {
    let tau = std::f64::consts::TAU;
    let mut offset = 0.0;
    for k in 1..v.len() {
        let raw = v[k];
        let prev = v[k - 1];
        let d = raw + offset - prev;
        if d.abs() > std::f64::consts::PI {
            offset -= tau * (d / tau).round();
        }
        v[k] = raw + offset;
    }
}

/// Divided-difference derivatives of a sampled column (see the module documentation).
struct Derived {
    vel: Vec<f64>,
    vel_at: Vec<(usize, f64)>,
    acc: Vec<f64>,
    acc_at: Vec<(usize, f64)>,
    jerk: Vec<f64>,
    jerk_at: Vec<(usize, f64)>,
}

fn derive(t: &[f64], x: &[f64]) -> Derived {
    let n = t.len();
    let mut d = Derived {
        vel: Vec::new(),
        vel_at: Vec::new(),
        acc: Vec::new(),
        acc_at: Vec::new(),
        jerk: Vec::new(),
        jerk_at: Vec::new(),
    };
    for k in 0..n.saturating_sub(1) {
        d.vel.push((x[k + 1] - x[k]) / (t[k + 1] - t[k]));
        d.vel_at.push((k, 0.5 * (t[k] + t[k + 1])));
    }
    // acc at sample k (1..n-2) = 2·x[t_{k-1}, t_k, t_{k+1}].
    for k in 1..n.saturating_sub(1) {
        d.acc
            .push(2.0 * (d.vel[k] - d.vel[k - 1]) / (t[k + 1] - t[k - 1]));
        d.acc_at.push((k, t[k]));
    }
    // jerk on interval k..k+1 (1..n-3) = 6·x[t_{k-1}, …, t_{k+2}] = 3·(acc_{k+1} − acc_k)/(t_{k+2} − t_{k−1}).
    for k in 1..n.saturating_sub(2) {
        let (a0, a1) = (d.acc[k - 1], d.acc[k]);
        d.jerk.push(3.0 * (a1 - a0) / (t[k + 2] - t[k - 1]));
        d.jerk_at.push((k, 0.5 * (t[k] + t[k + 1])));
    }
    d
}

fn norm_of(parts: &[&[f64]]) -> Vec<f64> {
    let len = parts.first().map_or(0, |p| p.len());
    (0..len)
        .map(|i| parts.iter().map(|p| p[i] * p[i]).sum::<f64>().sqrt())
        .collect()
}

/// Check `table` against `limits` (see the module documentation for what and how).
pub fn check(table: &SampleTable, limits: &Limits, options: &CheckOptions) -> CheckReport {
    let rows = table.len();
    let n = table.dof();
    let m = table.task_dim();
    let mut viol = Violations::default();
    let mut report = CheckReport {
        samples: rows,
        ..CheckReport::default()
    };
    if rows == 0 {
        viol.add(
            ViolationKind::Layout,
            "t",
            0,
            0.0,
            0.0,
            0.0,
            f64::INFINITY,
            || "the table has no samples".to_string(),
        );
    }
    if limits.joint.len() != n {
        viol.add(
            ViolationKind::Layout,
            "q",
            0,
            0.0,
            limits.joint.len() as f64,
            n as f64,
            f64::INFINITY,
            || {
                format!(
                    "limits are given for {} joints, the table has {n}",
                    limits.joint.len()
                )
            },
        );
    }
    let t = table.column(table.t_col());
    report.duration = match (t.first(), t.last()) {
        (Some(a), Some(b)) => b - a,
        _ => 0.0,
    };

    // Finite numbers: report the first bad value of each column.
    let mut all_finite = true;
    for col in 0..table.width() {
        if let Some(k) = (0..rows).find(|&k| !table.get(k, col).is_finite()) {
            all_finite = false;
            let name = &table.header()[col];
            let v = table.get(k, col);
            let time = t[k];
            viol.add(
                ViolationKind::NonFinite,
                name,
                k,
                time,
                v,
                0.0,
                f64::INFINITY,
                || format!("sample {k} (t = {time} s): {name} = {v} is not a finite number"),
            );
        }
    }
    // Strictly increasing time.
    let mut time_ok = all_finite;
    for k in 1..rows {
        if t[k].partial_cmp(&t[k - 1]) != Some(std::cmp::Ordering::Greater) {
            time_ok = false;
            let (a, b) = (t[k - 1], t[k]);
            viol.add(ViolationKind::Time, "t", k, b, b, a, f64::INFINITY, || {
                format!("sample {k}: t = {b} s does not increase (previous {a} s)")
            });
        }
    }

    let eps = f64::EPSILON;
    let at: Vec<(usize, f64)> = t.iter().copied().enumerate().collect();
    let mut worst = WorstSamples::default();
    let mut max_ratio = MaxRatio::default();

    // Joints.
    for j in 0..n {
        let lim = limits.joint.get(j).copied().unwrap_or_default();
        let q = table.column(table.q_col(j));
        let qd = table.column(table.qd_col(j));
        let qdd = table.column(table.qdd_col(j));
        let qddd = table.column(table.qddd_col(j));
        let names = [
            table.header()[table.qd_col(j)].clone(),
            table.header()[table.qdd_col(j)].clone(),
            table.header()[table.qddd_col(j)].clone(),
        ];
        let rep = AxisReport {
            name: table.header()[table.q_col(j)].clone(),
            velocity: peak(&names[0], &qd, &at, lim.velocity, 0.0),
            acceleration: peak(&names[1], &qdd, &at, lim.acceleration, 0.0),
            jerk: peak(&names[2], &qddd, &at, lim.jerk, 0.0),
        };
        bump(&mut worst.joint_velocity, &rep.velocity);
        bump(&mut worst.joint_acceleration, &rep.acceleration);
        bump(&mut worst.joint_jerk, &rep.jerk);
        for (p, what) in [
            (&rep.velocity, "velocity"),
            (&rep.acceleration, "acceleration"),
            (&rep.jerk, "jerk"),
        ] {
            limit_violation(&mut viol, p, what, options);
        }
        report.joints.push(rep);

        if let Some([lo, hi]) = lim.position {
            let slack = options.ratio_tolerance * lo.abs().max(hi.abs()).max(1.0);
            let name = &table.header()[table.q_col(j)];
            for (k, &v) in q.iter().enumerate() {
                if v < lo - slack || v > hi + slack {
                    let out = if v < lo { lo - v } else { v - hi };
                    let time = t[k];
                    viol.add(
                        ViolationKind::PositionRange,
                        name,
                        k,
                        time,
                        v,
                        if v < lo { lo } else { hi },
                        1.0 + out / (hi - lo).abs().max(f64::MIN_POSITIVE),
                        || {
                            format!(
                                "sample {k} (t = {time} s): {name} = {v} is outside its range [{lo}, {hi}]"
                            )
                        },
                    );
                }
            }
        }

        if !time_ok || rows < 2 {
            continue;
        }
        let observed_jerk = qddd.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let jb = valid_limit(lim.jerk).map_or(observed_jerk, |l| l.max(observed_jerk));
        let jmax = valid_limit(lim.jerk).unwrap_or(observed_jerk);
        let scale = |f: &[f64]| f.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let (sq, sqd, sqdd) = (scale(&q), scale(&qd), scale(&qdd));
        let tol = 1.0 + options.tolerance;

        // Continuity of acceleration.
        let name = &names[1];
        for k in 0..rows - 1 {
            let h = t[k + 1] - t[k];
            let jump = (qdd[k + 1] - qdd[k]).abs();
            let allowed = jmax * h * tol + 64.0 * eps * sqdd;
            if jump > allowed {
                let time = t[k + 1];
                let (a0, a1) = (qdd[k], qdd[k + 1]);
                viol.add(
                    ViolationKind::Continuity,
                    name,
                    k + 1,
                    time,
                    jump,
                    allowed,
                    jump / allowed.max(f64::MIN_POSITIVE),
                    || {
                        format!(
                            "sample {} (t = {time} s): {name} jumps from {a0} to {a1}, more than jmax·dt = {allowed}",
                            k + 1
                        )
                    },
                );
            }
        }

        if !options.consistency {
            continue;
        }
        for k in 1..rows.saturating_sub(1) {
            let (h1, h2) = (t[k] - t[k - 1], t[k + 1] - t[k]);
            let hs = h1 + h2;
            let time = t[k];
            let round = |fmax: f64, dk: f64| 64.0 * eps * (fmax + dk.abs() * hs) / hs;
            // q vs qd.
            let d = (q[k + 1] - q[k - 1]) / hs;
            let bound = (qdd[k].abs() * (h2 - h1).abs() / 2.0
                + jb * (h1.powi(3) + h2.powi(3)) / (6.0 * hs))
                * tol
                + round(sq, qd[k]);
            consistency(
                &mut viol,
                &names[0],
                "q",
                k,
                time,
                qd[k],
                d,
                (qd[k] - d).abs(),
                bound,
            );
            // qd vs qdd.
            let d = (qd[k + 1] - qd[k - 1]) / hs;
            let bound = jb * (h1 * h1 + h2 * h2) / (2.0 * hs) * tol + round(sqd, qdd[k]);
            consistency(
                &mut viol,
                &names[1],
                "qd",
                k,
                time,
                qdd[k],
                d,
                (qdd[k] - d).abs(),
                bound,
            );
            // qdd vs qddd: the secant before (or after) sample k must lie between the jerks at
            // the ends of its interval, up to the jerk's curvature.
            let left = (qdd[k] - qdd[k - 1]) / h1;
            let right = (qdd[k + 1] - qdd[k]) / h2;
            let outside = |s: f64, a: f64, b: f64| (s - s.clamp(a.min(b), a.max(b))).abs();
            let (dl, dr) = (
                outside(left, qddd[k - 1], qddd[k]),
                outside(right, qddd[k], qddd[k + 1]),
            );
            let d = if dl <= dr { left } else { right };
            let mismatch = dl.min(dr);
            let bound = options.tolerance * jb
                + (qddd[k + 1] - 2.0 * qddd[k] + qddd[k - 1]).abs()
                + 64.0 * eps * (sqdd + qddd[k].abs() * h1.min(h2)) / h1.min(h2);
            consistency(
                &mut viol, &names[2], "qdd", k, time, qddd[k], d, mismatch, bound,
            );
        }
    }

    // Task axes.
    if let Some(cart) = &limits.cartesian {
        let given = [&cart.velocity, &cart.acceleration, &cart.jerk]
            .iter()
            .filter_map(|v| v.as_ref().map(Vec::len))
            .max()
            .unwrap_or(0);
        if given > 1 && given != m {
            viol.add(
                ViolationKind::Layout,
                "x",
                0,
                0.0,
                given as f64,
                m as f64,
                f64::INFINITY,
                || {
                    format!(
                        "Cartesian limits are given for {given} axes, the table has {m} task columns"
                    )
                },
            );
        }
        let axis = |i: usize| -> AxisLimits { crate::limits::cartesian_axis(cart, i) };
        if time_ok && rows >= 2 {
            let columns: Vec<Vec<f64>> = (0..m)
                .map(|i| {
                    let mut c = table.column(table.task_col(i));
                    let name = table.header()[table.task_col(i)].as_str();
                    if matches!(name, "roll" | "pitch" | "yaw") {
                        unwrap_angles(&mut c);
                    }
                    c
                })
                .collect();
            let hmin = t
                .windows(2)
                .map(|w| w[1] - w[0])
                .fold(f64::INFINITY, f64::min);
            let derived: Vec<Derived> = columns.iter().map(|c| derive(&t, c)).collect();
            let allowance = |p: i32, cols: &[usize]| {
                let x = cols
                    .iter()
                    .map(|&i| columns[i].iter().fold(0.0_f64, |a, v| a.max(v.abs())))
                    .fold(0.0_f64, f64::max);
                16.0 * 2f64.powi(p) * eps * x * (cols.len() as f64).sqrt() / hmin.powi(p)
            };
            let mut axis_reports = Vec::new();
            let first_component = if cart.norm && m >= 3 {
                let lim = axis(0);
                let d = &derived[..3];
                let v = norm_of(&[&d[0].vel, &d[1].vel, &d[2].vel]);
                let a = norm_of(&[&d[0].acc, &d[1].acc, &d[2].acc]);
                let jk = norm_of(&[&d[0].jerk, &d[1].jerk, &d[2].jerk]);
                axis_reports.push(AxisReport {
                    name: "|xyz|".into(),
                    velocity: peak(
                        "|xyz|d",
                        &v,
                        &d[0].vel_at,
                        lim.velocity,
                        allowance(1, &[0, 1, 2]),
                    ),
                    acceleration: peak(
                        "|xyz|dd",
                        &a,
                        &d[0].acc_at,
                        lim.acceleration,
                        allowance(2, &[0, 1, 2]),
                    ),
                    jerk: peak(
                        "|xyz|ddd",
                        &jk,
                        &d[0].jerk_at,
                        lim.jerk,
                        allowance(3, &[0, 1, 2]),
                    ),
                });
                3
            } else {
                0
            };
            for (i, d) in derived.iter().enumerate().skip(first_component) {
                let lim = axis(i);
                let name = table.header()[table.task_col(i)].clone();
                axis_reports.push(AxisReport {
                    velocity: peak(
                        &format!("{name}d"),
                        &d.vel,
                        &d.vel_at,
                        lim.velocity,
                        allowance(1, &[i]),
                    ),
                    acceleration: peak(
                        &format!("{name}dd"),
                        &d.acc,
                        &d.acc_at,
                        lim.acceleration,
                        allowance(2, &[i]),
                    ),
                    jerk: peak(
                        &format!("{name}ddd"),
                        &d.jerk,
                        &d.jerk_at,
                        lim.jerk,
                        allowance(3, &[i]),
                    ),
                    name,
                });
            }
            for rep in axis_reports {
                bump(&mut worst.cartesian_velocity, &rep.velocity);
                bump(&mut worst.cartesian_acceleration, &rep.acceleration);
                bump(&mut worst.cartesian_jerk, &rep.jerk);
                for (p, what) in [
                    (&rep.velocity, "Cartesian velocity"),
                    (&rep.acceleration, "Cartesian acceleration"),
                    (&rep.jerk, "Cartesian jerk"),
                ] {
                    limit_violation(&mut viol, p, what, options);
                }
                report.axes.push(rep);
            }
        }
    }

    let ratio = |p: &Option<Peak>| p.as_ref().map(|p| p.ratio);
    max_ratio.joint_velocity = ratio(&worst.joint_velocity);
    max_ratio.joint_acceleration = ratio(&worst.joint_acceleration);
    max_ratio.joint_jerk = ratio(&worst.joint_jerk);
    max_ratio.cartesian_velocity = ratio(&worst.cartesian_velocity);
    max_ratio.cartesian_acceleration = ratio(&worst.cartesian_acceleration);
    max_ratio.cartesian_jerk = ratio(&worst.cartesian_jerk);
    report.max_ratio = max_ratio;
    report.worst = worst;
    let mut violations = viol.0;
    violations.sort_by(|a, b| a.kind.cmp(&b.kind).then(b.severity.total_cmp(&a.severity)));
    report.feasible = violations.is_empty();
    report.violations = violations;
    report
}

fn limit_violation(viol: &mut Violations, p: &Option<Peak>, what: &str, options: &CheckOptions) {
    if let Some(p) = p
        && p.ratio > 1.0 + options.ratio_tolerance
    {
        let Peak {
            column,
            index,
            time,
            value,
            limit,
            ratio,
        } = p;
        viol.add(
            ViolationKind::Limit,
            column,
            *index,
            *time,
            *value,
            *limit,
            *ratio,
            || {
                format!(
                    "sample {index} (t = {time} s): {what} {column} = {value} exceeds the limit {limit} (ratio {ratio})"
                )
            },
        );
    }
}

#[allow(clippy::too_many_arguments)]
fn consistency(
    viol: &mut Violations,
    column: &str,
    from: &str,
    k: usize,
    time: f64,
    value: f64,
    differenced: f64,
    mismatch: f64,
    bound: f64,
) {
    if mismatch > bound || !mismatch.is_finite() {
        viol.add(
            ViolationKind::Consistency,
            column,
            k,
            time,
            mismatch,
            bound,
            mismatch / bound.max(f64::MIN_POSITIVE),
            || {
                format!(
                    "sample {k} (t = {time} s): {column} = {value} but differences of {from} give {differenced} (mismatch {mismatch} > tolerance {bound})"
                )
            },
        );
    }
}
