//! Edits of `[path]`: its shape (the keys of a shape left earlier come back), its keys, the
//! points of a `waypoints` path (one or all at once; added, deleted and moved).

use super::*;

/// The `[path]` keys holding three numbers.
pub(super) const VECTOR_KEYS: [&str; 7] = [
    "start",
    "end",
    "centre",
    "normal",
    "rpy",
    "rpy_start",
    "rpy_end",
];

/// The `[path]` keys holding one number.
pub(super) const SCALAR_KEYS: [&str; 6] = [
    "radius",
    "start_angle",
    "turns",
    "rise",
    "start_radius",
    "end_radius",
];

/// The `[path]` table of a geometry and orientation: `shape` and the shape's parameters
/// (optional ones only where they differ from the default), then the orientation.
pub(super) fn path_table(geometry: &PathGeometry, orientation: &PathOrientation) -> Table {
    let mut t = Table::new();
    t.insert("shape", Item::Value(Value::from(geometry.shape().as_str())));
    for (key, value) in shape_values(geometry) {
        t.insert(key, Item::Value(value));
    }
    match orientation {
        PathOrientation::None => {}
        PathOrientation::Fixed(r) => {
            t.insert("rpy", Item::Value(floats(r)));
        }
        PathOrientation::Turn { start, end } => {
            t.insert("rpy_start", Item::Value(floats(start)));
            t.insert("rpy_end", Item::Value(floats(end)));
        }
    }
    t
}

/// The keys and values of a shape's parameters (optional ones left out at their default).
pub(super) fn shape_values(geometry: &PathGeometry) -> Vec<(&'static str, Value)> {
    use trajgen::path::{DEFAULT_NORMAL, DEFAULT_START_ANGLE, DEFAULT_TURNS};
    let mut out = Vec::new();
    let plane = |out: &mut Vec<(&'static str, Value)>, normal: &[f64; 3], a: f64, t: f64| {
        if *normal != DEFAULT_NORMAL {
            out.push(("normal", floats(normal)));
        }
        if a != DEFAULT_START_ANGLE {
            out.push(("start_angle", float(a)));
        }
        if t != DEFAULT_TURNS {
            out.push(("turns", float(t)));
        }
    };
    match geometry {
        PathGeometry::Line { start, end } => {
            out.push(("start", floats(start)));
            out.push(("end", floats(end)));
        }
        PathGeometry::Circle {
            centre,
            radius,
            normal,
            start_angle,
            turns,
        } => {
            out.push(("centre", floats(centre)));
            out.push(("radius", float(*radius)));
            plane(&mut out, normal, *start_angle, *turns);
        }
        PathGeometry::Helix {
            centre,
            radius,
            normal,
            start_angle,
            turns,
            rise,
        } => {
            out.push(("centre", floats(centre)));
            out.push(("radius", float(*radius)));
            plane(&mut out, normal, *start_angle, *turns);
            out.push(("rise", float(*rise)));
        }
        PathGeometry::Spiral {
            centre,
            normal,
            start_radius,
            end_radius,
            start_angle,
            turns,
        } => {
            out.push(("centre", floats(centre)));
            out.push(("start_radius", float(*start_radius)));
            out.push(("end_radius", float(*end_radius)));
            plane(&mut out, normal, *start_angle, *turns);
        }
        PathGeometry::Waypoints { points } => {
            let mut array: toml_edit::Array = points.iter().map(|p| floats(p)).collect();
            array.fmt();
            out.push(("points", Value::Array(array)));
        }
    }
    out
}

/// `[path] shape = name` with the shape's defaults fitted to the current path's ends, then the
/// `remembered` parameters over them.
pub(super) fn set_shape(
    doc: &mut DocumentMut,
    job: &Job,
    name: &str,
    key: &str,
    remembered: Option<&[(String, Value)]>,
) -> Result<(), String> {
    let Some(spec) = &job.path else {
        return Err(format!(
            "{key}: the job has no [path] (choose planner = \"pcm\" first)"
        ));
    };
    let Some(shape) = PathShape::ALL
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, s)| *s)
    else {
        return Err(format!("{key}: unknown shape \"{name}\""));
    };
    if shape == spec.shape() {
        return Ok(());
    }
    let ends = convert::path_points(spec, &[0.0, 1.0])?;
    let (p0, p1) = match ends.as_slice() {
        [a, b] => (a.0, b.0),
        _ => ([0.0; 3], [0.0; 3]),
    };
    let geometry = convert::shape_defaults(shape, p0, p1);
    let Some(table) = edit::table_mut(doc, "", "path")? else {
        return Err(format!("{key}: the job has no [path]"));
    };
    for old in spec.shape().keys() {
        if !SHARED_PATH_KEYS.contains(old) {
            table.remove(old);
        }
    }
    set_value(table, "shape", Value::from(name), shape.keys());
    for (k, v) in shape_values(&geometry) {
        edit::insert_ordered(table, k, Item::Value(v), shape.keys());
    }
    for (k, v) in remembered.unwrap_or_default() {
        set_value(table, k, v.clone(), shape.keys());
    }
    Ok(())
}

/// Another `[path]` key (see [`Cell::PathKey`]).
pub(super) fn set_path_key(
    doc: &mut DocumentMut,
    job: &Job,
    name: &str,
    index: Option<usize>,
    text: &str,
    key: &str,
) -> Result<(), String> {
    let Some(spec) = &job.path else {
        return Err(format!(
            "{key}: the job has no [path] (choose planner = \"pcm\" first)"
        ));
    };
    let order = spec.shape().keys();
    let Some(table) = edit::table_mut(doc, "", "path")? else {
        return Err(format!("{key}: the job has no [path]"));
    };
    if name == "events" {
        let events = fields::parse_events(text, key)?;
        let mut checked = Vec::with_capacity(events.len());
        for (i, (n, at)) in events.into_iter().enumerate() {
            let Some(at) = at else {
                return Err(format!(
                    "{key}[{i}]: a path event needs @at, the fraction of the path's length \
                     where it fires (name@0.5)"
                ));
            };
            checked.push((n, Some(at)));
        }
        let current: Vec<(String, Option<f64>)> = spec
            .events
            .iter()
            .map(|e| (e.name.clone(), Some(e.at)))
            .collect();
        if checked == current {
            return Ok(());
        }
        if checked.is_empty() {
            table.remove("events");
        } else {
            set_value(table, "events", events_value(&checked, "at")?, order);
        }
        return Ok(());
    }
    if name == "points" {
        return set_points(table, index, text, key);
    }
    if SCALAR_KEYS.contains(&name) {
        if index.is_some() {
            return Err(format!("{key}: path.{name} is one number"));
        }
        if text.is_empty() {
            table.remove(name);
        } else {
            set_number(table, name, number(text, key)?, order);
        }
        return Ok(());
    }
    if !VECTOR_KEYS.contains(&name) {
        return Err(format!("{key}: not a key of [path]"));
    }
    // Switch between a constant orientation and a turning one.
    if name == "rpy"
        && !table.contains_key("rpy")
        && let PathOrientation::Turn { start, .. } = spec.orientation
    {
        table.remove("rpy_end");
        edit::rename_key(table, "rpy_start", "rpy", floats(&start));
    }
    if matches!(name, "rpy_start" | "rpy_end")
        && !table.contains_key(name)
        && let PathOrientation::Fixed(r) = spec.orientation
    {
        edit::rename_key(table, "rpy", "rpy_start", floats(&r));
        edit::insert_ordered(table, "rpy_end", Item::Value(floats(&r)), order);
    }
    match index {
        None if text.is_empty() => {
            table.remove(name);
        }
        None => {
            let v = fields::parse_numbers(text, key)?;
            if v.len() != 3 {
                return Err(format!("{key}: expected 3 numbers, got {}", v.len()));
            }
            if table.get(name).and_then(numbers_of).as_deref() != Some(v.as_slice()) {
                set_value(table, name, floats(&v), order);
            }
        }
        Some(i) if i >= 3 => return Err(format!("{key}: path.{name} has 3 elements")),
        Some(_) if text.is_empty() => {
            return Err(format!(
                "{key}: enter a number (clear path.{name} as a whole to remove it)"
            ));
        }
        Some(i) => {
            let v = number(text, key)?;
            let done = table
                .get_mut(name)
                .is_some_and(|item| set_number_element(item, i, v));
            if !done {
                let mut base = match fields::path_default(name) {
                    Some(d) => d.as_array().map_or(vec![0.0; 3], |a| {
                        a.iter().filter_map(Value::as_float).collect()
                    }),
                    None => vec![0.0; 3],
                };
                base.resize(3, 0.0);
                base[i] = v;
                set_value(table, name, floats(&base), order);
            }
        }
    }
    Ok(())
}

/// `[path] points` of a `waypoints` path (see [`Cell::PathKey`]).
pub(super) fn set_points(
    table: &mut Table,
    index: Option<usize>,
    text: &str,
    key: &str,
) -> Result<(), String> {
    let order = PathShape::Waypoints.keys();
    let point = |text: &str| -> Result<Vec<f64>, String> {
        let v = fields::parse_numbers(text, key)?;
        if v.len() == 3 {
            Ok(v)
        } else {
            Err(format!(
                "{key}: a point is x, y, z (3 numbers), got {}",
                v.len()
            ))
        }
    };
    match index {
        None => {
            // `a; b` or the job file's `[[x, y, z], [x, y, z]]`: one point per `[…]`.
            let text = text.trim();
            let text = match text.strip_prefix("[[").and_then(|t| t.strip_suffix("]]")) {
                Some(inner) => inner.replace(']', ";").replace('[', ""),
                None => text.to_string(),
            };
            let points = text
                .split(';')
                .filter(|p| !p.trim().is_empty())
                .map(point)
                .collect::<Result<Vec<_>, _>>()?;
            let mut array: toml_edit::Array = points.iter().map(|p| floats(p)).collect();
            array.fmt();
            set_value(table, "points", Value::Array(array), order);
        }
        Some(i) => {
            let Some(array) = table.get_mut("points").and_then(Item::as_array_mut) else {
                return Err(format!("{key}: path.points is not an array"));
            };
            if i > array.len() {
                return Err(format!(
                    "{key}: the path has {} points (point {} appends one)",
                    array.len(),
                    array.len()
                ));
            }
            if text.is_empty() {
                if i < array.len() {
                    array.remove(i);
                }
                return Ok(());
            }
            let p = point(text)?;
            let current = array.get(i).and_then(|v| {
                v.as_array()
                    .map(|a| a.iter().filter_map(Value::as_float).collect::<Vec<_>>())
            });
            if current.as_deref() == Some(p.as_slice()) {
                return Ok(());
            }
            if i == array.len() {
                let mut value = floats(&p);
                if let Some(last) = array.get(i.wrapping_sub(1)) {
                    *value.decor_mut() = last.decor().clone();
                }
                array.push_formatted(value);
            } else {
                array.replace(i, floats(&p));
            }
        }
    }
    Ok(())
}

impl JobDocument {
    /// `[path] shape`: the new shape's parameters are the ones it had when it was left (in this
    /// session), else defaults fitted to the current path's ends; the parameters of the shape
    /// left are remembered.
    pub(super) fn set_shape(
        &mut self,
        name: &str,
        robot: &RuntimeRobot,
        key: &str,
    ) -> Result<(), String> {
        let leaving = self.job.path.as_ref().map(|spec| {
            let shape = spec.shape();
            let values = match self.doc.get("path").and_then(Item::as_table_like) {
                Some(table) => shape
                    .keys()
                    .iter()
                    .filter(|k| !SHARED_PATH_KEYS.contains(*k))
                    .filter_map(|k| {
                        let v = table.get(k)?.as_value()?.clone();
                        Some(((*k).to_string(), v))
                    })
                    .collect(),
                None => Vec::new(),
            };
            (shape.as_str(), values)
        });
        let remembered = self
            .shapes
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.clone());
        self.apply(robot, |doc, job| {
            set_shape(doc, job, name, key, remembered.as_deref())
        })?;
        if let Some((left, values)) = leaving
            && left != name
        {
            self.shapes.retain(|(n, _)| *n != left);
            self.shapes.push((left, values));
        }
        Ok(())
    }

    /// A point of a `waypoints` path ([`PointEdit`]) on point `i`; returns the index of the
    /// point the edit leaves selected (the new one, the one moved, or the one after the
    /// deleted one).
    ///
    /// A point added after `i` is half-way to the next one, or after the last one as far
    /// on as the last two are apart (0.02 m along x after a lone point).
    ///
    /// # Errors
    /// A job without a `waypoints` path, no point `i`, a move off either end, or the job
    /// refusing the result (a path needs two points; the job reader's message).
    pub fn edit_path_point(
        &mut self,
        edit: PointEdit,
        i: usize,
        robot: &RuntimeRobot,
    ) -> Result<usize, String> {
        let key = format!("path.points[{i}]");
        let points = match self.job.path.as_ref().map(|p| &p.geometry) {
            Some(PathGeometry::Waypoints { points }) => points.clone(),
            _ => return Err(format!("{key}: the path is not a waypoints path")),
        };
        let n = points.len();
        if i >= n {
            return Err(format!("{key}: no such point (the path has {n})"));
        }
        // The point added, and where a moved point goes.
        let p = points[i];
        let added: [f64; 3] = match (points.get(i + 1), i.checked_sub(1).map(|k| points[k])) {
            (Some(next), _) => std::array::from_fn(|k| 0.5 * (p[k] + next[k])),
            (None, Some(before)) => std::array::from_fn(|k| 2.0 * p[k] - before[k]),
            (None, None) => [p[0] + 0.02, p[1], p[2]],
        };
        let selected = match edit {
            PointEdit::Add => i + 1,
            PointEdit::Delete => i.min(n.saturating_sub(2)),
            PointEdit::Move { up } => {
                let to = if up {
                    i.checked_sub(1)
                } else {
                    Some(i + 1).filter(|&k| k < n)
                };
                to.ok_or_else(|| {
                    format!(
                        "{key}: already the {} point",
                        if up { "first" } else { "last" }
                    )
                })?
            }
        };
        self.apply(robot, |doc, _| {
            let Some(table) = edit::table_mut(doc, "", "path")? else {
                return Err(format!("{key}: the job has no [path]"));
            };
            let Some(array) = table.get_mut("points").and_then(Item::as_array_mut) else {
                return Err(format!("{key}: path.points is not an array"));
            };
            match edit {
                PointEdit::Add => {
                    let mut value = floats(&tidy3(added));
                    // Laid out as the point it follows (one point a line stays so).
                    if let Some(before) = array.get(i) {
                        *value.decor_mut() = before.decor().clone();
                    }
                    array.insert_formatted(selected, value);
                }
                PointEdit::Delete => {
                    array.remove(i);
                }
                PointEdit::Move { .. } => {
                    let moved = array.remove(i);
                    array.insert_formatted(selected, moved);
                }
            }
            Ok(())
        })?;
        Ok(selected)
    }
}
