//! Structural rules: does the table have the layout of the limits, finite numbers, increasing
//! time, and samples dense enough to judge the motion at all.

use super::peak::valid_limit;
use super::report::ViolationKind;
use super::violations::{Found, Violations};
use crate::limits::{Limits, cartesian_axis};
use crate::numeric::Num;

/// Fewest samples a table needs: the task jerk is a third difference (four positions).
pub const MIN_SAMPLES: usize = 4;

/// The longest interval allowed, as a fraction of the shortest acceleration ramp
/// `acceleration / jerk` of the limits.
pub const RAMP_FRACTION: f64 = 0.25;

/// Relative slack of the density rule: grid times `k / rate` differ from whole periods by a
/// few units in the last place of `t`, so an interval of exactly the longest allowed may come
/// out a little longer.
const INTERVAL_SLACK: f64 = 1e-9;

/// The shortest acceleration ramp of a set of limits: `acceleration / jerk` of one joint or
/// checked task quantity, the time its jerk limit needs to take the acceleration from zero to
/// its limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Ramp {
    /// `acceleration / jerk`, s.
    pub time: f64,
    /// The joint (`q2`) or task quantity (`x`, `|xyz|`) it belongs to.
    pub quantity: String,
}

impl Ramp {
    /// The longest interval between samples the checker accepts:
    /// [`RAMP_FRACTION`] of the ramp, s.
    pub fn longest_interval(&self) -> f64 {
        RAMP_FRACTION * self.time
    }
}

/// The structural rules and their state between rows.
#[derive(Debug, Clone)]
pub(super) struct Structure {
    width: usize,
    /// Time of the previous row, if it was finite.
    prev_t: Option<f64>,
    ramp: Option<Ramp>,
}

/// The shortest `acceleration / jerk` over the `dof` joints and the task quantities (task
/// coordinates `task_names`, or the norm of `x, y, z`) that have both limits: what the
/// density rule of the checker is built from.
pub fn shortest_ramp(dof: usize, task_names: &[&str], limits: &Limits) -> Option<Ramp> {
    let mut best: Option<Ramp> = None;
    let mut offer = |a: Option<f64>, j: Option<f64>, name: &dyn Fn() -> String| {
        if let (Some(a), Some(j)) = (valid_limit(a), valid_limit(j)) {
            let time = a / j;
            if best.as_ref().is_none_or(|b| time < b.time) {
                best = Some(Ramp {
                    time,
                    quantity: name(),
                });
            }
        }
    };
    for j in 0..dof {
        let l = limits.joint_axis(j);
        offer(l.acceleration, l.jerk, &|| format!("q{}", j + 1));
    }
    if let Some(cart) = &limits.cartesian {
        let m = task_names.len();
        let first = if cart.norm && m >= 3 {
            let l = cartesian_axis(cart, 0);
            offer(l.acceleration, l.jerk, &|| "|xyz|".to_string());
            3
        } else {
            0
        };
        for (i, name) in task_names.iter().enumerate().skip(first) {
            let l = cartesian_axis(cart, i);
            offer(l.acceleration, l.jerk, &|| name.to_string());
        }
    }
    best
}

impl Structure {
    /// The rules for rows of `width` values under `limits`.
    pub(super) fn new(width: usize, dof: usize, task_names: &[&str], limits: &Limits) -> Structure {
        Structure {
            width,
            prev_t: None,
            ramp: shortest_ramp(dof, task_names, limits),
        }
    }

    /// The longest interval allowed, s, if any quantity has both an acceleration and a jerk
    /// limit.
    pub(super) fn longest_interval(&self) -> Option<f64> {
        self.ramp.as_ref().map(Ramp::longest_interval)
    }

    /// Row `k` has the table's width; a row that does not is a layout violation.
    pub(super) fn layout(&mut self, k: usize, row: &[f64], viol: &mut Violations) -> bool {
        if row.len() == self.width {
            return true;
        }
        self.prev_t = None;
        let (found, width) = (row.len(), self.width);
        viol.add(
            Found {
                kind: ViolationKind::Layout,
                column: "t",
                index: k,
                time: row.first().copied().unwrap_or(f64::NAN),
                value: found as f64,
                limit: width as f64,
                severity: f64::INFINITY,
            },
            || format!("row {k} has {found} values, the table has {width} columns"),
        );
        false
    }

    /// Every value of row `k` is finite; each non-finite one is a violation of its column.
    pub(super) fn finite(
        &mut self,
        k: usize,
        row: &[f64],
        names: &[String],
        viol: &mut Violations,
    ) -> bool {
        let mut ok = true;
        let time = row[0];
        for (v, name) in row.iter().zip(names) {
            if !v.is_finite() {
                ok = false;
                viol.add(
                    Found {
                        kind: ViolationKind::NonFinite,
                        column: name,
                        index: k,
                        time,
                        value: *v,
                        limit: 0.0,
                        severity: f64::INFINITY,
                    },
                    || {
                        let time = Num(time);
                        format!("sample {k} (t = {time} s): {name} = {v} is not a finite number")
                    },
                );
            }
        }
        ok
    }

    /// The time of row `k` is larger than that of the row before (when both are finite).
    pub(super) fn time_order(&mut self, k: usize, t: f64, viol: &mut Violations) -> bool {
        let prev = std::mem::replace(&mut self.prev_t, Some(t).filter(|t| t.is_finite()));
        match prev {
            Some(a) if t.is_finite() && t <= a => {
                viol.add(
                    Found {
                        kind: ViolationKind::Time,
                        column: "t",
                        index: k,
                        time: t,
                        value: t,
                        limit: a,
                        severity: f64::INFINITY,
                    },
                    || {
                        let (t, a) = (Num(t), Num(a));
                        format!("sample {k}: t = {t} s does not increase (previous {a} s)")
                    },
                );
                false
            }
            _ => true,
        }
    }

    /// The interval from sample `a` (time `ta`) to the next, `tb`, is not longer than
    /// [`longest_interval`](Self::longest_interval).
    pub(super) fn interval(&self, a: usize, ta: f64, tb: f64, viol: &mut Violations) {
        let (Some(ramp), Some(allowed)) = (&self.ramp, self.longest_interval()) else {
            return;
        };
        let h = tb - ta;
        if h <= allowed * (1.0 + INTERVAL_SLACK) {
            return;
        }
        let b = a + 1;
        viol.add(
            Found {
                kind: ViolationKind::TooSparse,
                column: "t",
                index: b,
                time: tb,
                value: h,
                limit: allowed,
                severity: h / allowed,
            },
            || {
                let (ta, tb, h, allowed) = (Num(ta), Num(tb), Num(h), Num(allowed));
                format!(
                    "samples {a} and {b} (t = {ta} s and {tb} s) are {h} s apart, more than a quarter of the shortest acceleration ramp ({} s, acceleration / jerk of {}): a whole jerk phase could pass between them unseen; the longest interval allowed is {allowed} s",
                    ramp.time, ramp.quantity
                )
            },
        );
    }

    /// The table has at least [`MIN_SAMPLES`] samples (an empty table is a layout violation).
    pub(super) fn finish(&self, rows: usize, viol: &mut Violations) {
        if rows == 0 {
            viol.add(
                Found {
                    kind: ViolationKind::Layout,
                    column: "t",
                    index: 0,
                    time: 0.0,
                    value: 0.0,
                    limit: 0.0,
                    severity: f64::INFINITY,
                },
                || "the table has no samples".to_string(),
            );
        } else if rows < MIN_SAMPLES {
            viol.add(
                Found {
                    kind: ViolationKind::TooSparse,
                    column: "t",
                    index: 0,
                    time: 0.0,
                    value: rows as f64,
                    limit: MIN_SAMPLES as f64,
                    severity: f64::INFINITY,
                },
                || {
                    format!(
                        "the table has {rows} sample(s), too few to judge: a jerk is a third difference of positions, so at least {MIN_SAMPLES} samples are needed"
                    )
                },
            );
        }
    }
}
