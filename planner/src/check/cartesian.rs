//! Task axes: the tool's velocity, acceleration and jerk at every sample from the joint columns
//! through the robot's kinematics ([`Kinematics::task_rates`]: exact, whatever the sample
//! rate), against the Cartesian limits per component or on the norm of the translational part;
//! and the table's own task columns, where it has them, against the forward kinematics of its
//! joint columns.

use rayon::prelude::*;

use super::CheckOptions;
use super::peak::PeakTracker;
use super::report::{AxisReport, ViolationKind};
use super::rounding::{EPS, TASK_ROUNDING};
use super::violations::{Found, Violations};
use crate::io::csv::task_column_names;
use crate::limits::{CartesianLimits, cartesian_axis};
use crate::numeric::Num;
use crate::{Kinematics, TaskDerivatives, TaskRates};

/// Rows whose task quantities are evaluated by one worker of [`TaskEval::block`].
const ROWS_PER_WORKER: usize = 256;

/// What a task coordinate is, for its agreement check.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Coordinate {
    /// `x`, `y` or `z`: its rounding scale is the distance of the tool point from the origin.
    Translation,
    /// `roll`, `pitch` or `yaw`: compared modulo 2π, rounding scale π.
    Angle,
}

/// Peaks of one task axis or of the translational norm.
#[derive(Debug, Clone)]
struct Axis {
    name: String,
    velocity: PeakTracker,
    acceleration: PeakTracker,
    jerk: PeakTracker,
}

impl Axis {
    fn new(name: &str, limits: &CartesianLimits, i: usize) -> Axis {
        let l = cartesian_axis(limits, i);
        Axis {
            name: name.to_string(),
            velocity: PeakTracker::new(format!("{name}d"), l.velocity),
            acceleration: PeakTracker::new(format!("{name}dd"), l.acceleration),
            jerk: PeakTracker::new(format!("{name}ddd"), l.jerk),
        }
    }

    /// Offer the axis's velocity, acceleration and jerk at sample `k`.
    fn offer(&mut self, k: usize, t: f64, [v, a, j]: [f64; 3]) {
        self.velocity.offer(k, t, v, 0.0);
        self.acceleration.offer(k, t, a, 0.0);
        self.jerk.offer(k, t, j, 0.0);
    }

    fn is_limited(&self) -> bool {
        self.velocity.is_limited() || self.acceleration.is_limited() || self.jerk.is_limited()
    }

    fn finish(self) -> AxisReport {
        AxisReport {
            name: self.name,
            velocity: self.velocity.finish(),
            acceleration: self.acceleration.finish(),
            jerk: self.jerk.finish(),
        }
    }
}

/// The evaluation of the task quantities of a row: the robot and its scratch.
#[derive(Debug)]
pub(super) struct TaskEval<'k, K: Kinematics + ?Sized> {
    robot: &'k K,
    dof: usize,
    /// Rates are needed (some Cartesian limit); otherwise only the task values.
    rates: bool,
    scratch: Scratch,
    /// `[x, ẋ, ẍ, x⃛]` per task coordinate of each row of the last block.
    block: Vec<[f64; 4]>,
}

/// One worker's evaluation buffers.
#[derive(Debug, Clone)]
struct Scratch {
    rates: TaskRates,
    values: TaskDerivatives,
}

impl Scratch {
    fn new<K: Kinematics + ?Sized>(robot: &K) -> Scratch {
        Scratch {
            rates: TaskRates::for_robot(robot),
            values: TaskDerivatives::for_robot(robot, 0),
        }
    }
}

impl<'k, K: Kinematics + ?Sized> TaskEval<'k, K> {
    fn new(robot: &'k K, rates: bool) -> TaskEval<'k, K> {
        TaskEval {
            robot,
            dof: robot.dof(),
            rates,
            scratch: Scratch::new(robot),
            block: Vec::new(),
        }
    }

    /// Task dimension of the robot.
    fn dim(&self) -> usize {
        self.robot.task().dim()
    }

    /// `[x, ẋ, ẍ, x⃛]` of every task coordinate at `row` (`t, q.., qd.., qdd.., qddd..`) into
    /// `out`; NaN for a row whose joint values are not all finite (it is reported as such).
    fn row(
        robot: &K,
        dof: usize,
        rates: bool,
        scratch: &mut Scratch,
        row: &[f64],
        out: &mut [[f64; 4]],
    ) {
        let joints = &row[1..1 + 4 * dof];
        if joints.iter().any(|v| !v.is_finite()) {
            out.fill([f64::NAN; 4]);
            return;
        }
        let q = &joints[..dof];
        if rates {
            let (qd, rest) = joints[dof..].split_at(dof);
            let (qdd, qddd) = rest.split_at(dof);
            robot.task_rates(q, qd, qdd, qddd, &mut scratch.rates);
            for (i, o) in out.iter_mut().enumerate() {
                *o = scratch.rates.derivatives(i);
            }
        } else {
            robot.evaluate(q, &mut scratch.values);
            for (o, &x) in out.iter_mut().zip(scratch.values.value()) {
                *o = [x, 0.0, 0.0, 0.0];
            }
        }
    }

    /// Evaluate one row into the block buffer; the result is [`row_values`](Self::row_values)`(0)`.
    pub(super) fn one(&mut self, row: &[f64]) {
        let m = self.dim();
        self.block.resize(m, [0.0; 4]);
        Self::row(
            self.robot,
            self.dof,
            self.rates,
            &mut self.scratch,
            row,
            &mut self.block,
        );
    }

    /// Evaluate the rows of `rows` (each `width` long, back to back) on every core into the
    /// block buffer: row `r`'s quantities are [`row_values`](Self::row_values)`(r)`. Each row
    /// depends on itself alone, so the result is the same on any number of threads.
    pub(super) fn block(&mut self, rows: &[f64], width: usize) {
        let m = self.dim();
        let count = rows.len() / width;
        self.block.resize(count * m, [0.0; 4]);
        let (robot, dof, rates) = (self.robot, self.dof, self.rates);
        if !rates {
            // The forward kinematics alone (about 0.5 µs a row on the UR5) is not worth handing
            // the rows to other cores: on two cores that was slower than this loop.
            for (row, out) in rows.chunks(width).zip(self.block.chunks_mut(m)) {
                Self::row(robot, dof, rates, &mut self.scratch, row, out);
            }
            return;
        }
        rows.par_chunks(width * ROWS_PER_WORKER)
            .zip(self.block.par_chunks_mut(m * ROWS_PER_WORKER))
            .for_each_init(
                || Scratch::new(robot),
                |scratch, (rows, out)| {
                    for (row, out) in rows.chunks(width).zip(out.chunks_mut(m)) {
                        Self::row(robot, dof, rates, scratch, row, out);
                    }
                },
            );
    }

    /// The quantities of row `r` of the last evaluation.
    pub(super) fn row_values(&self, r: usize) -> &[[f64; 4]] {
        let m = self.dim();
        &self.block[r * m..(r + 1) * m]
    }
}

/// The task-axis checks.
#[derive(Debug)]
pub(super) struct Task<'k, K: Kinematics + ?Sized> {
    eval: TaskEval<'k, K>,
    /// Column of the first task coordinate in a row.
    first_col: usize,
    /// Names of the robot's task coordinates.
    names: &'static [&'static str],
    kinds: Vec<Coordinate>,
    /// How many task columns the table has (a prefix of the robot's coordinates).
    columns: usize,
    /// The norm of the translational part (`x, y, z`) is limited, with the first axis's limits.
    norm: Option<Axis>,
    /// Per-component axes (all, or those after `x, y, z` with a norm).
    axes: Vec<(usize, Axis)>,
    /// The largest distance of the tool point from the origin seen so far: the scale of the
    /// arithmetic the task positions come out of.
    radius: f64,
    /// Absolute tolerance of a task column against the forward kinematics.
    tolerance: f64,
}

impl<'k, K: Kinematics + ?Sized> Task<'k, K> {
    /// The task checks of `robot` for a table whose task columns start at `first_col` and
    /// are the robot's first `columns` task coordinates, under `limits`.
    pub(super) fn new(
        robot: &'k K,
        first_col: usize,
        columns: usize,
        limits: Option<&CartesianLimits>,
        options: &CheckOptions,
    ) -> Task<'k, K> {
        let names = task_column_names(robot.task());
        let m = names.len();
        let kinds = names
            .iter()
            .map(|n| match *n {
                "roll" | "pitch" | "yaw" => Coordinate::Angle,
                _ => Coordinate::Translation,
            })
            .collect();
        let (norm, axes) = match limits {
            Some(limits) => {
                let with_norm = limits.norm && m >= 3;
                let norm = with_norm.then(|| Axis::new("|xyz|", limits, 0));
                let first = if with_norm { 3 } else { 0 };
                let axes: Vec<_> = (first..m)
                    .map(|i| (i, Axis::new(names[i], limits, i)))
                    .filter(|(_, a)| a.is_limited())
                    .collect();
                (norm.filter(Axis::is_limited), axes)
            }
            None => (None, Vec::new()),
        };
        let rates = norm.is_some() || !axes.is_empty();
        Task {
            eval: TaskEval::new(robot, rates),
            first_col,
            names,
            kinds,
            columns,
            norm,
            axes,
            radius: 0.0,
            tolerance: options.task_tolerance,
        }
    }

    /// Whether the rows need the robot at all (a task column to compare, or a limit).
    pub(super) fn needed(&self) -> bool {
        self.columns > 0 || self.eval.rates
    }

    /// Whether some Cartesian limit needs the task rates.
    pub(super) fn checks_rates(&self) -> bool {
        self.eval.rates
    }

    /// The evaluation of the rows' task quantities.
    pub(super) fn eval_mut(&mut self) -> &mut TaskEval<'k, K> {
        &mut self.eval
    }

    /// Write the task values of the last evaluation into the task columns of `rows` (each
    /// `width` long).
    pub(super) fn fill(&self, rows: &mut [f64], width: usize) {
        for (r, row) in rows.chunks_mut(width).enumerate() {
            let values = self.eval.row_values(r);
            let cols = &mut row[self.first_col..self.first_col + self.columns];
            for (c, d) in cols.iter_mut().zip(values) {
                *c = d[0];
            }
        }
    }

    /// Check sample `k` (`row`), whose quantities are row `r` of the last evaluation: its task
    /// columns against the forward kinematics (with `compare`: they were not filled from it),
    /// its task rates against the limits.
    pub(super) fn check(
        &mut self,
        k: usize,
        row: &[f64],
        r: usize,
        compare: bool,
        viol: &mut Violations,
    ) {
        let t = row[0];
        let values = self.eval.row_values(r);
        if values.iter().any(|d| d[0].is_nan()) {
            return; // a non-finite joint value: reported by the structural rules
        }
        let columns = if compare { self.columns } else { 0 };
        if columns > 0 {
            let r2: f64 = values.iter().take(3).map(|d| d[0] * d[0]).sum();
            self.radius = self.radius.max(r2.sqrt());
        }
        for i in 0..columns {
            let fk = values[i][0];
            let given = row[self.first_col + i];
            let (diff, scale) = match self.kinds[i] {
                Coordinate::Translation => (given - fk, self.radius),
                Coordinate::Angle => {
                    let tau = std::f64::consts::TAU;
                    let d = given - fk;
                    (d - tau * (d / tau).round(), std::f64::consts::PI)
                }
            };
            let allowed = self.tolerance + TASK_ROUNDING * EPS * scale.max(given.abs());
            if diff.abs() > allowed || diff.is_nan() {
                let name = self.names[i];
                viol.add(
                    Found {
                        kind: ViolationKind::TaskColumn,
                        column: name,
                        index: k,
                        time: t,
                        value: diff.abs(),
                        limit: allowed,
                        severity: diff.abs() / allowed,
                    },
                    || {
                        let (t, given, fk) = (Num(t), Num(given), Num(fk));
                        let (off, allowed) = (Num(diff.abs()), Num(allowed));
                        format!(
                            "sample {k} (t = {t} s): {name} = {given}, but the forward kinematics of the joint columns gives {fk} (off by {off}, tolerance {allowed})"
                        )
                    },
                );
            }
        }
        if !self.eval.rates {
            return;
        }
        let order = |d: &[f64; 4]| [d[1], d[2], d[3]];
        if let Some(axis) = &mut self.norm {
            let mut norm = [0.0; 3];
            for (o, n) in norm.iter_mut().enumerate() {
                *n = values[..3]
                    .iter()
                    .map(|d| d[o + 1] * d[o + 1])
                    .sum::<f64>()
                    .sqrt();
            }
            report_unbounded(k, t, "|xyz|", &norm, viol);
            axis.offer(k, t, norm);
        }
        for (i, axis) in &mut self.axes {
            let d = order(&values[*i]);
            report_unbounded(k, t, self.names[*i], &d, viol);
            axis.offer(k, t, d);
        }
    }

    /// The axis reports, with a limit violation for each peak above its limit.
    pub(super) fn finish(self, viol: &mut Violations, o: &CheckOptions) -> Vec<AxisReport> {
        let axes = self
            .norm
            .into_iter()
            .chain(self.axes.into_iter().map(|(_, a)| a));
        axes.map(|a| {
            let rep = a.finish();
            viol.limit(&rep.velocity, "Cartesian velocity", o);
            viol.limit(&rep.acceleration, "Cartesian acceleration", o);
            viol.limit(&rep.jerk, "Cartesian jerk", o);
            rep
        })
        .collect()
    }
}

/// A task rate that is not finite at a finite joint state: the task has no bounded rate there
/// (a pose task at pitch ±90°, where roll and yaw are not functions of the rotation).
fn report_unbounded(k: usize, t: f64, name: &str, d: &[f64; 3], viol: &mut Violations) {
    if d.iter().all(|v| v.is_finite()) {
        return;
    }
    viol.add(
        Found {
            kind: ViolationKind::NonFinite,
            column: name,
            index: k,
            time: t,
            value: f64::NAN,
            limit: 0.0,
            severity: f64::INFINITY,
        },
        || {
            let t = Num(t);
            format!(
                "sample {k} (t = {t} s): the rates of {name} are not finite there (the orientation is at pitch = ±90°, where roll and yaw have no bounded rate: gimbal lock)"
            )
        },
    );
}
