//! The streaming checker: fed one row at a time, it keeps the last four rows and the running
//! peaks, nothing else.

use super::CheckOptions;
use super::cartesian::Task;
use super::joint::Joint;
use super::report::{CheckReport, MaxRatio, Peak, ViolationKind, WorstSamples};
use super::structure::Structure;
use super::violations::{Found, Violations};
use super::window::Window;
use crate::io::csv::column_names;
use crate::limits::Limits;

/// A check in progress: [`new`](Checker::new), one [`push`](Checker::push) per sample in
/// time order, then [`finish`](Checker::finish). Memory does not grow with the number of
/// samples; [`check`](super::check) is this fed with every row of a table, so both give the
/// same report.
///
/// ```
/// use trajgen::check::{CheckOptions, Checker};
/// use trajgen::limits::{JointLimits, Limits};
///
/// let limits = Limits {
///     joint: vec![JointLimits { velocity: Some(1.0), ..JointLimits::default() }],
///     cartesian: None,
/// };
/// let mut checker = Checker::new(1, &[], &limits, &CheckOptions::default());
/// for k in 0..5 {
///     let t = k as f64 * 0.001;
///     // t, q, qd, qdd, qddd: a constant velocity of 0.5.
///     checker.push(&[t, 0.5 * t, 0.5, 0.0, 0.0]);
/// }
/// let report = checker.finish();
/// assert!(report.feasible, "{report}");
/// assert_eq!(report.max_ratio.joint_velocity, Some(0.5));
/// ```
#[derive(Debug, Clone)]
pub struct Checker {
    options: CheckOptions,
    names: Vec<String>,
    rows: usize,
    /// Times of the first and the last well-formed row.
    span: Option<(f64, f64)>,
    structure: Structure,
    joints: Vec<Joint>,
    task: Option<Task>,
    window: Window,
    viol: Violations,
}

impl Checker {
    /// A checker of rows laid out as the CSV of SPEC.md §4 — `t, q1..qn, qd1..qdn,
    /// qdd1..qddn, qddd1..qdddn` and then the task coordinates `task_names` (`x, y, z[, roll,
    /// pitch, yaw]`) — against `limits`, `dof` = n. Limits for another number of joints, or
    /// Cartesian limits for another number of task axes, are a layout violation.
    pub fn new(
        dof: usize,
        task_names: &[&str],
        limits: &Limits,
        options: &CheckOptions,
    ) -> Checker {
        let names = column_names(dof, task_names);
        let m = task_names.len();
        let mut viol = Violations::default();
        if limits.joint.len() != dof {
            let given = limits.joint.len();
            viol.add(
                Found {
                    kind: ViolationKind::Layout,
                    column: "q",
                    index: 0,
                    time: 0.0,
                    value: given as f64,
                    limit: dof as f64,
                    severity: f64::INFINITY,
                },
                || format!("limits are given for {given} joints, the table has {dof}"),
            );
        }
        if let Some(cart) = &limits.cartesian {
            let given = [&cart.velocity, &cart.acceleration, &cart.jerk]
                .iter()
                .filter_map(|v| v.as_ref().map(Vec::len))
                .max()
                .unwrap_or(0);
            if given > 1 && given != m {
                viol.add(
                    Found {
                        kind: ViolationKind::Layout,
                        column: "x",
                        index: 0,
                        time: 0.0,
                        value: given as f64,
                        limit: m as f64,
                        severity: f64::INFINITY,
                    },
                    || {
                        format!(
                            "Cartesian limits are given for {given} axes, the table has {m} task columns"
                        )
                    },
                );
            }
        }
        let joints = (0..dof)
            .map(|j| Joint::new(j, dof, limits.joint.get(j).copied().unwrap_or_default()))
            .collect();
        Checker {
            options: *options,
            structure: Structure::new(names.len(), dof, task_names, limits),
            task: limits
                .cartesian
                .as_ref()
                .map(|c| Task::new(1 + 4 * dof + task_names.len(), task_names, c)),
            names,
            rows: 0,
            span: None,
            joints,
            window: Window::default(),
            viol,
        }
    }

    /// The longest interval between samples that [`push`](Checker::push) accepts, s (a
    /// quarter of the shortest `acceleration / jerk` of the limits), if any quantity has both
    /// limits.
    pub fn longest_interval(&self) -> Option<f64> {
        self.structure.longest_interval()
    }

    /// Number of rows pushed so far.
    pub fn samples(&self) -> usize {
        self.rows
    }

    /// Check the next sample: `row` = `t, q.., qd.., qdd.., qddd.., task..` as in
    /// [`new`](Checker::new). A row of another length is a layout violation (and is skipped);
    /// a row with a non-finite number or a time not after the previous one ends the run of
    /// rows the stencils difference (both are violations).
    pub fn push(&mut self, row: &[f64]) {
        let k = self.rows;
        self.rows += 1;
        if !self.structure.layout(k, row, &mut self.viol) {
            self.end_run();
            return;
        }
        let t = row[0];
        self.span = Some((self.span.map_or(t, |s| s.0), t));
        for joint in &mut self.joints {
            joint.row(k, row, &mut self.viol, &self.options);
        }
        let finite = self.structure.finite(k, row, &self.names, &mut self.viol);
        let ordered = self.structure.time_order(k, t, &mut self.viol);
        if !(finite && ordered) {
            self.end_run();
        }
        if !finite {
            return;
        }
        self.window.push(k, row);
        if let Some(task) = &mut self.task {
            task.enter(&mut self.window);
        }
        let w = &self.window;
        let n = w.len();
        if n >= 2 {
            self.structure
                .interval(w.index(n - 2), w.t(n - 2), w.t(n - 1), &mut self.viol);
        }
        if n >= 3 {
            for joint in &mut self.joints {
                joint.interval(w, n - 3, &mut self.viol, &self.options);
            }
        }
        if let Some(task) = &mut self.task {
            task.newest(w);
        }
    }

    /// The run of good rows ended: the last interval (no row after it) and the pending
    /// judgements.
    fn end_run(&mut self) {
        let n = self.window.len();
        for joint in &mut self.joints {
            if n >= 2 {
                joint.interval(&self.window, n - 2, &mut self.viol, &self.options);
            }
            joint.end_run(&mut self.viol);
        }
        self.window.clear();
    }

    /// The report of every row pushed.
    pub fn finish(mut self) -> CheckReport {
        self.end_run();
        self.structure.finish(self.rows, &mut self.viol);
        let o = self.options;
        let mut viol = self.viol;
        let mut worst = WorstSamples::default();
        let joints: Vec<_> = self
            .joints
            .into_iter()
            .map(|joint| {
                let rep = joint.finish();
                bump(&mut worst.joint_velocity, &rep.velocity);
                bump(&mut worst.joint_acceleration, &rep.acceleration);
                bump(&mut worst.joint_jerk, &rep.jerk);
                viol.limit(&rep.velocity, "velocity", &o);
                viol.limit(&rep.acceleration, "acceleration", &o);
                viol.limit(&rep.jerk, "jerk", &o);
                rep
            })
            .collect();
        let axes = self.task.map_or_else(Vec::new, |t| t.finish(&mut viol, &o));
        for rep in &axes {
            bump(&mut worst.cartesian_velocity, &rep.velocity);
            bump(&mut worst.cartesian_acceleration, &rep.acceleration);
            bump(&mut worst.cartesian_jerk, &rep.jerk);
        }
        let ratio = |p: &Option<Peak>| p.as_ref().map(|p| p.ratio);
        let max_ratio = MaxRatio {
            joint_velocity: ratio(&worst.joint_velocity),
            joint_acceleration: ratio(&worst.joint_acceleration),
            joint_jerk: ratio(&worst.joint_jerk),
            cartesian_velocity: ratio(&worst.cartesian_velocity),
            cartesian_acceleration: ratio(&worst.cartesian_acceleration),
            cartesian_jerk: ratio(&worst.cartesian_jerk),
        };
        let violations = viol.into_sorted();
        CheckReport {
            samples: self.rows,
            duration: self.span.map_or(0.0, |(first, last)| last - first),
            max_ratio,
            feasible: violations.is_empty(),
            worst,
            joints,
            axes,
            violations,
        }
    }
}

/// Keep the larger peak (the first of equal ones).
fn bump(best: &mut Option<Peak>, candidate: &Option<Peak>) {
    if let Some(c) = candidate
        && best.as_ref().is_none_or(|b| c.ratio > b.ratio)
    {
        *best = Some(c.clone());
    }
}
