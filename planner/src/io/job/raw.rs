//! The job file as serde reads it: every value that may need an error message keeps its span.

use serde::Deserialize;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// The whole job file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawJob {
    pub robot: Option<Spanned<String>>,
    pub tip: Option<Spanned<String>>,
    pub planner: Option<Spanned<String>>,
    pub space: Option<Spanned<String>>,
    pub sample_rate: Option<Spanned<f64>>,
    pub seed: Option<Spanned<u64>>,
    pub start_joints: Option<Spanned<Vec<f64>>>,
    pub limits: Option<RawLimits>,
    pub waypoints: Option<Vec<Spanned<RawWaypoint>>>,
    pub path: Option<Spanned<toml::Table>>,
}

/// `[limits]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLimits {
    pub cartesian: Option<RawCartesian>,
    pub joint: Option<RawJointLimits>,
}

/// `[limits.cartesian]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCartesian {
    pub velocity: Option<Spanned<toml::Value>>,
    pub acceleration: Option<Spanned<toml::Value>>,
    pub jerk: Option<Spanned<toml::Value>>,
    pub norm: Option<bool>,
}

/// `[limits.joint]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawJointLimits {
    pub velocity: Option<Spanned<toml::Value>>,
    pub acceleration: Option<Spanned<toml::Value>>,
    pub jerk: Option<Spanned<toml::Value>>,
}

/// One `[[waypoints]]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawWaypoint {
    pub position: Option<Spanned<Vec<f64>>>,
    pub cylindrical: Option<Spanned<Vec<f64>>>,
    pub joints: Option<Spanned<Vec<f64>>>,
    pub rpy: Option<Spanned<Vec<f64>>>,
    pub blend: Option<Spanned<f64>>,
    pub transition: Option<Spanned<String>>,
    pub events: Option<Vec<Spanned<RawEvent>>>,
}

/// One entry of `events = [...]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawEvent {
    pub name: Option<Spanned<String>>,
    pub fraction: Option<Spanned<f64>>,
}

/// The dotted key (0-based array indices) of the innermost key or value at byte `offset` of
/// `text`, e.g. `waypoints[1].joints[2]`; `None` if the text does not parse or nothing is there.
pub(crate) fn key_at(text: &str, offset: usize) -> Option<String> {
    let doc = DeTable::parse(text).ok()?;
    let mut path = String::new();
    find_in_table(doc.get_ref(), offset, &mut path).then_some(path)
}

fn contains(span: &std::ops::Range<usize>, offset: usize) -> bool {
    span.start <= offset && offset < span.end.max(span.start + 1)
}

fn find_in_table(table: &DeTable<'_>, offset: usize, path: &mut String) -> bool {
    for (key, value) in table.iter() {
        let len = path.len();
        if !path.is_empty() {
            path.push('.');
        }
        path.push_str(key.get_ref());
        if contains(&key.span(), offset) {
            return true;
        }
        if find_in_value(value, offset, path) {
            return true;
        }
        path.truncate(len);
    }
    false
}

fn find_in_value(value: &Spanned<DeValue<'_>>, offset: usize, path: &mut String) -> bool {
    match value.get_ref() {
        DeValue::Table(t) => find_in_table(t, offset, path) || contains(&value.span(), offset),
        DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let len = path.len();
                path.push_str(&format!("[{i}]"));
                if find_in_value(item, offset, path) {
                    return true;
                }
                path.truncate(len);
            }
            contains(&value.span(), offset)
        }
        _ => contains(&value.span(), offset),
    }
}
