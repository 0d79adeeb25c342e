//! Collecting violations: one group per (kind, column), counting the samples that broke the rule
//! and keeping the worst instance.

use super::CheckOptions;
use super::report::{Peak, Violation, ViolationKind};
use crate::numeric::Num;

/// One instance of a broken rule, before it joins its group.
#[derive(Debug, Clone, Copy)]
pub(super) struct Found<'a> {
    /// Kind of rule.
    pub kind: ViolationKind,
    /// Column concerned.
    pub column: &'a str,
    /// Sample index.
    pub index: usize,
    /// Its time, s.
    pub time: f64,
    /// The value found (mismatch, jump, …).
    pub value: f64,
    /// What it is compared with.
    pub limit: f64,
    /// How bad (orders the instances of a group and the groups of a report).
    pub severity: f64,
}

/// A group and the last sample it counted (a sample that breaks a rule twice counts once).
#[derive(Debug, Clone)]
struct Group {
    violation: Violation,
    last_index: usize,
}

/// Violations grouped by (kind, column), each group keeping the worst instance.
#[derive(Debug, Clone, Default)]
pub(super) struct Violations(Vec<Group>);

impl Violations {
    /// Add one instance; `message` describes it and is only built when it is the worst so far.
    pub(super) fn add(&mut self, found: Found<'_>, message: impl FnOnce() -> String) {
        let make = |count: usize, message: String| Violation {
            kind: found.kind,
            column: found.column.to_string(),
            count,
            index: found.index,
            time: found.time,
            value: found.value,
            limit: found.limit,
            severity: found.severity,
            message,
        };
        match self
            .0
            .iter_mut()
            .find(|g| g.violation.kind == found.kind && g.violation.column == found.column)
        {
            Some(group) => {
                if group.last_index != found.index {
                    group.violation.count += 1;
                    group.last_index = found.index;
                }
                if found.severity > group.violation.severity {
                    group.violation = make(group.violation.count, message());
                }
            }
            None => self.0.push(Group {
                violation: make(1, message()),
                last_index: found.index,
            }),
        }
    }

    /// A limit violation if the peak's ratio is above `1 + ratio_tolerance`; `what` names the
    /// quantity in the message ("velocity", "Cartesian jerk").
    pub(super) fn limit(&mut self, peak: &Option<Peak>, what: &str, options: &CheckOptions) {
        let Some(p) = peak else { return };
        if p.ratio <= 1.0 + options.ratio_tolerance {
            return;
        }
        let Peak {
            column,
            index,
            time,
            value,
            limit,
            ratio,
        } = p;
        self.add(
            Found {
                kind: ViolationKind::Limit,
                column,
                index: *index,
                time: *time,
                value: *value,
                limit: *limit,
                severity: *ratio,
            },
            || {
                let (time, value, limit, ratio) = (Num(*time), Num(*value), Num(*limit), Num(*ratio));
                format!(
                    "sample {index} (t = {time} s): {what} {column} = {value} exceeds the limit {limit} (ratio {ratio})"
                )
            },
        );
    }

    /// The violations, structural kinds first (by kind), then by decreasing severity.
    pub(super) fn into_sorted(self) -> Vec<Violation> {
        let mut v: Vec<Violation> = self.0.into_iter().map(|g| g.violation).collect();
        v.sort_by(|a, b| a.kind.cmp(&b.kind).then(b.severity.total_cmp(&a.severity)));
        v
    }
}
