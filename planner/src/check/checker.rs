//! The streaming checker: fed one row at a time, it keeps the last four rows and the running
//! peaks, nothing else.

use super::CheckOptions;
use super::cartesian::Task;
use super::joint::Joint;
use super::report::{CheckReport, MaxRatio, Peak, ViolationKind, WorstSamples};
use super::structure::Structure;
use super::violations::{Found, Violations};
use super::window::Window;
use crate::Kinematics;
use crate::io::csv::{column_names, task_column_names};
use crate::limits::Limits;

/// A check in progress: [`new`](Checker::new), one [`push`](Checker::push) per sample in
/// time order (or [`push_rows`](Checker::push_rows) for a block of them), then
/// [`finish`](Checker::finish). Memory does not grow with the number of samples;
/// [`check`](super::check) is this fed with every row of a table, so both give the same
/// report.
///
/// ```
/// use trajgen::check::{CheckOptions, Checker};
/// use trajgen::limits::{JointLimits, Limits};
///
/// let limits = Limits {
///     joint: vec![JointLimits { velocity: Some(1.0), ..JointLimits::default() }],
///     cartesian: None,
/// };
/// let mut checker = Checker::joints_only(1, &limits, &CheckOptions::default());
/// for k in 0..5 {
///     let t = k as f64 * 0.001;
///     // t, q, qd, qdd, qddd: a constant velocity of 0.5.
///     checker.push(&[t, 0.5 * t, 0.5, 0.0, 0.0]);
/// }
/// let report = checker.finish();
/// assert!(report.feasible, "{report}");
/// assert_eq!(report.max_ratio.joint_velocity, Some(0.5));
/// ```
#[derive(Debug)]
pub struct Checker<'k, K: Kinematics + ?Sized = dyn Kinematics> {
    options: CheckOptions,
    names: Vec<String>,
    width: usize,
    rows: usize,
    /// Times of the first and the last well-formed row.
    span: Option<(f64, f64)>,
    structure: Structure,
    joints: Vec<Joint>,
    task: Option<Task<'k, K>>,
    window: Window,
    viol: Violations,
}

/// A layout violation found before any row.
fn layout(viol: &mut Violations, column: &str, value: f64, limit: f64, message: String) {
    viol.add(
        Found {
            kind: ViolationKind::Layout,
            column,
            index: 0,
            time: 0.0,
            value,
            limit,
            severity: f64::INFINITY,
        },
        || message,
    );
}

impl Checker<'static> {
    /// A checker of joint columns alone — rows `t, q1..qn, qd1..qdn, qdd1..qddn, qddd1..qdddn`,
    /// `dof` = n — against the joint limits of `limits`. Cartesian limits need the robot's
    /// kinematics ([`Checker::new`]): given here, they are a layout violation.
    pub fn joints_only(dof: usize, limits: &Limits, options: &CheckOptions) -> Checker<'static> {
        let mut checker = Checker::build(dof, &[], &[], limits, options, None);
        if limits.cartesian.is_some() {
            layout(
                &mut checker.viol,
                "x",
                0.0,
                0.0,
                "Cartesian limits are checked through the robot's kinematics, and this check has no robot".to_string(),
            );
        }
        checker
    }
}

impl<'k, K: Kinematics + ?Sized> Checker<'k, K> {
    /// A checker of rows laid out as the CSV of SPEC.md §4 — `t, q1..qn, qd1..qdn,
    /// qdd1..qddn, qddd1..qdddn` and then the task columns `task_columns` — for `robot`
    /// against `limits`. The task velocity, acceleration and jerk are computed from the joint
    /// columns through the robot's kinematics ([`Kinematics::task_rates`]), exact at any
    /// sample rate; the task columns (none, or the first of the robot's task coordinates
    /// `x, y, z[, roll, pitch, yaw]`, in that order) are compared with the forward kinematics
    /// of the joint columns. Limits for another number of joints, Cartesian limits for
    /// another number of task axes, or task columns the robot does not have are a layout
    /// violation.
    pub fn new(
        robot: &'k K,
        task_columns: &[&str],
        limits: &Limits,
        options: &CheckOptions,
    ) -> Checker<'k, K> {
        let dof = robot.dof();
        let task = Task::new(
            robot,
            1 + 4 * dof,
            task_columns.len(),
            limits.cartesian.as_ref(),
            options,
        );
        let own = task_column_names(robot.task());
        let mut checker = Checker::build(dof, task_columns, own, limits, options, Some(task));
        if task_columns.len() > own.len() || own[..task_columns.len()] != *task_columns {
            let given = task_columns.join(", ");
            let want = own.join(", ");
            layout(
                &mut checker.viol,
                task_columns.first().copied().unwrap_or("x"),
                task_columns.len() as f64,
                own.len() as f64,
                format!(
                    "the task columns are {given}; {} has the task coordinates {want} (a table has none, or the first of them in that order)",
                    robot.name()
                ),
            );
        }
        let m = own.len();
        if let Some(cart) = &limits.cartesian {
            let given = [&cart.velocity, &cart.acceleration, &cart.jerk]
                .iter()
                .filter_map(|v| v.as_ref().map(Vec::len))
                .max()
                .unwrap_or(0);
            if given > 1 && given != m {
                layout(
                    &mut checker.viol,
                    "x",
                    given as f64,
                    m as f64,
                    format!(
                        "Cartesian limits are given for {given} axes, {} has {m} task coordinates",
                        robot.name()
                    ),
                );
            }
            if cart.norm {
                for (what, v) in [
                    ("velocity", &cart.velocity),
                    ("acceleration", &cart.acceleration),
                    ("jerk", &cart.jerk),
                ] {
                    if let Some(v) = v
                        && v.len() >= 3
                        && !(v[0] == v[1] && v[1] == v[2])
                    {
                        layout(
                            &mut checker.viol,
                            "|xyz|",
                            v[1],
                            v[0],
                            format!(
                                "Cartesian {what} = {v:?} with norm = true: the magnitude of the translation has one limit, so x, y and z must be given the same value"
                            ),
                        );
                    }
                }
            }
        }
        checker
    }

    /// The checker of rows with `task_columns`, the robot's task coordinates being `task`.
    fn build(
        dof: usize,
        task_columns: &[&str],
        task_names: &[&str],
        limits: &Limits,
        options: &CheckOptions,
        task: Option<Task<'k, K>>,
    ) -> Checker<'k, K> {
        let names = column_names(dof, task_columns);
        let mut viol = Violations::default();
        if limits.joint.len() != dof {
            let given = limits.joint.len();
            layout(
                &mut viol,
                "q",
                given as f64,
                dof as f64,
                format!("limits are given for {given} joints, the table has {dof}"),
            );
        }
        let joints = (0..dof)
            .map(|j| Joint::new(j, dof, limits.joint.get(j).copied().unwrap_or_default()))
            .collect();
        Checker {
            options: *options,
            structure: Structure::new(names.len(), dof, task_names, limits),
            task: task.filter(Task::needed),
            width: names.len(),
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
        if let Some(task) = &mut self.task
            && row.len() == self.width
        {
            task.eval_mut().one(row);
        }
        self.push_evaluated(row, 0, true, true);
    }

    /// Check the next samples: `rows` holds whole rows back to back, each as in
    /// [`push`](Checker::push) (a trailing partial row is a layout violation). The task
    /// quantities of the block are evaluated on every core first; the report is the one
    /// pushing the rows one by one gives.
    pub fn push_rows(&mut self, rows: &[f64]) {
        let width = self.width;
        let whole = rows.len() / width * width;
        if let Some(task) = &mut self.task {
            task.eval_mut().block(&rows[..whole], width);
        }
        self.push_block(rows, true, true);
    }

    /// [`push_rows`](Checker::push_rows) of rows whose task columns are left to the checker:
    /// it writes into them the forward kinematics of each row's joint columns — the values its
    /// Cartesian checks use — and checks the rows. For a producer that has the joint columns
    /// alone (the planner's verification): the forward kinematics runs once per row, and the
    /// task columns exported are the checker's own. Rows of a checker without task columns are
    /// checked as they are.
    pub fn fill_and_push_rows(&mut self, rows: &mut [f64]) {
        let width = self.width;
        let whole = rows.len() / width * width;
        if let Some(task) = &mut self.task {
            task.eval_mut().block(&rows[..whole], width);
            task.fill(&mut rows[..whole], width);
        }
        self.push_block(rows, false, true);
    }

    /// [`push_rows`](Checker::push_rows) of rows whose task columns are the forward kinematics
    /// ([`Kinematics::evaluate`]) of their joint columns by this checker's robot, computed by
    /// the caller (the planner's verification samples them together with the joints, on every
    /// core): they are not evaluated or compared again. The task rates, where Cartesian limits
    /// need them, are evaluated as in [`push_rows`](Checker::push_rows).
    pub fn push_rows_with_kinematics(&mut self, rows: &[f64]) {
        let width = self.width;
        let whole = rows.len() / width * width;
        let evaluated = match &mut self.task {
            Some(task) if task.checks_rates() => {
                task.eval_mut().block(&rows[..whole], width);
                true
            }
            _ => false,
        };
        self.push_block(rows, false, evaluated);
    }

    /// Push the whole rows of `rows` (row `r` of the block is row `r` of the task evaluation,
    /// see [`push_evaluated`](Checker::push_evaluated) for `compare` and `evaluated`), then a
    /// trailing partial row, which is a layout violation and reaches no task check.
    fn push_block(&mut self, rows: &[f64], compare: bool, evaluated: bool) {
        let width = self.width;
        let (full, rest) = rows.split_at(rows.len() / width * width);
        for (r, row) in full.chunks(width).enumerate() {
            self.push_evaluated(row, r, compare, evaluated);
        }
        if !rest.is_empty() {
            self.push_evaluated(rest, 0, false, false);
        }
    }

    /// Whether the checks need the task rates of the rows (some Cartesian limit): then the
    /// rows' task quantities are evaluated whichever way they are pushed.
    pub fn checks_task_rates(&self) -> bool {
        self.task.as_ref().is_some_and(|t| t.checks_rates())
    }

    /// [`push`](Checker::push) of a row whose task quantities are row `r` of the task
    /// evaluation's last block; `compare`: its task columns are to be compared with the
    /// forward kinematics (they were not filled from it); `evaluated`: the task evaluation holds
    /// the row (else the task checks are skipped: only for rows neither compared nor rated).
    fn push_evaluated(&mut self, row: &[f64], r: usize, compare: bool, evaluated: bool) {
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
        if let Some(task) = &mut self.task
            && evaluated
        {
            task.check(k, row, r, compare, &mut self.viol);
        }
        self.window.push(k, row);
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
