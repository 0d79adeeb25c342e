//! Edits of `[limits.cartesian]` (created from the robot file's values when the job has none)
//! and `[limits.joint]` (one value per joint).

use super::*;

/// The job's `[limits.cartesian]`, created with the robot file's values (in Cartesian space)
/// when missing, before the waypoints and the path.
pub(super) fn cartesian_table<'d>(
    doc: &'d mut DocumentMut,
    job: &Job,
    robot: &RuntimeRobot,
) -> Result<&'d mut Table, String> {
    if edit::table_mut(doc, "limits", "cartesian")?.is_some() {
        return edit::table_mut(doc, "limits", "cartesian")?
            .ok_or_else(|| edit::inline("limits.cartesian"));
    }
    let at = match doc
        .get("limits")
        .and_then(|l| l.get("joint"))
        .and_then(Item::as_table)
        .and_then(Table::position)
    {
        Some(p) => p,
        None => body_position(doc),
    };
    let table = edit::table_or_create(doc, "limits", "cartesian", at)?;
    if job.space == Space::Cartesian
        && let Some(c) = robot.cartesian_limits()
    {
        for (name, values) in [
            ("velocity", &c.velocity),
            ("acceleration", &c.acceleration),
            ("jerk", &c.jerk),
        ] {
            match values.as_deref() {
                Some([one]) => {
                    table.insert(name, Item::Value(float(*one)));
                }
                Some(many) => {
                    table.insert(name, Item::Value(floats(many)));
                }
                None => {}
            }
        }
        table.insert("norm", Item::Value(Value::from(c.norm)));
    }
    Ok(table)
}

/// Where a new `[limits.*]` table goes: before the waypoints, the path and `[pcm]`, else at
/// the end.
pub(super) fn body_position(doc: &mut DocumentMut) -> isize {
    edit::first_position(doc, &["waypoints", "path", "pcm"])
        .unwrap_or_else(|| edit::end_position(doc))
}

/// A Cartesian limit (see [`Cell::CartesianLimit`]).
pub(super) fn set_cartesian_limit(
    doc: &mut DocumentMut,
    job: &Job,
    robot: &RuntimeRobot,
    order: usize,
    axis: Option<usize>,
    text: &str,
    key: &str,
) -> Result<(), String> {
    let Some(name) = LIMIT_ORDERS.get(order).copied() else {
        return Err(format!(
            "{key}: the order is 0 (velocity), 1 (acceleration) or 2 (jerk)"
        ));
    };
    let dim = robot.task().dim();
    if axis.is_some_and(|a| a >= dim) {
        return Err(format!(
            "{key}: a {} task has {dim} axes",
            robot.task().as_str()
        ));
    }
    let values = if text.is_empty() {
        None
    } else {
        Some(fields::parse_numbers(text, key)?)
    };
    let table = cartesian_table(doc, job, robot)?;
    match (axis, values) {
        (None, None) => {
            table.remove(name);
        }
        (None, Some(v)) if v.len() == 1 => set_number(table, name, v[0], &CARTESIAN_KEYS),
        (None, Some(v)) => {
            if table.get(name).and_then(numbers_of).as_deref() != Some(v.as_slice()) {
                set_value(table, name, floats(&v), &CARTESIAN_KEYS);
            }
        }
        (Some(_), None) => {
            return Err(format!(
                "{key}: enter a number (clear the whole limit to remove it)"
            ));
        }
        (Some(a), Some(v)) => {
            let [v] = v.as_slice() else {
                return Err(format!("{key}: expected one number, got {}", v.len()));
            };
            let current = table.get(name);
            let scalar = current.and_then(number_of);
            let array_len = current.and_then(Item::as_array).map(toml_edit::Array::len);
            match (scalar, array_len) {
                (_, Some(n)) if a < n => {
                    if let Some(item) = table.get_mut(name) {
                        set_number_element(item, a, *v);
                    }
                }
                (Some(s), _) => {
                    let mut all = vec![s; dim];
                    all[a] = *v;
                    set_value(table, name, floats(&all), &CARTESIAN_KEYS);
                }
                _ => {
                    set_value(table, name, floats(&vec![*v; dim]), &CARTESIAN_KEYS);
                }
            }
        }
    }
    Ok(())
}

/// A joint limit override (see [`Cell::JointLimit`]).
pub(super) fn set_joint_limit(
    doc: &mut DocumentMut,
    job: &Job,
    robot: &RuntimeRobot,
    order: usize,
    joint: usize,
    text: &str,
    key: &str,
) -> Result<(), String> {
    let Some(name) = LIMIT_ORDERS.get(order).copied() else {
        return Err(format!(
            "{key}: the order is 0 (velocity), 1 (acceleration) or 2 (jerk)"
        ));
    };
    let dof = robot.dof();
    if joint >= dof {
        return Err(format!("{key}: the robot has {dof} joints"));
    }
    let own: Vec<Option<f64>> = robot
        .joint_limits()
        .iter()
        .map(|l| match order {
            0 => l.velocity,
            1 => l.acceleration,
            _ => l.jerk,
        })
        .collect();
    let over = match order {
        0 => &job.joint.velocity,
        1 => &job.joint.acceleration,
        _ => &job.joint.jerk,
    };
    let given = |k: usize| {
        over.as_ref().and_then(|v| match v.as_slice() {
            [one] => Some(*one),
            many => many.get(k).copied(),
        })
    };
    let value = if text.is_empty() {
        if over.is_none() {
            return Ok(());
        }
        match own[joint] {
            Some(v) => v,
            None => {
                return Err(format!(
                    "{key}: the robot file gives joint {} no {name} limit: enter a number",
                    joint + 1
                ));
            }
        }
    } else {
        number(text, key)?
    };
    let all: Vec<f64> = (0..dof)
        .map(|k| {
            if k == joint {
                value
            } else {
                given(k).or(own[k]).unwrap_or(value)
            }
        })
        .collect();
    let at = match doc
        .get("limits")
        .and_then(|l| l.get("cartesian"))
        .and_then(Item::as_table)
        .and_then(Table::position)
    {
        Some(p) => p + 1,
        None => body_position(doc),
    };
    if all.iter().zip(&own).all(|(v, o)| Some(*v) == *o) && text.is_empty() {
        if let Some(t) = edit::table_mut(doc, "limits", "joint")? {
            t.remove(name);
            if t.is_empty() {
                edit::remove_table(doc, "limits", "joint");
            }
        }
        return Ok(());
    }
    let table = edit::table_or_create(doc, "limits", "joint", at)?;
    let per_joint = table
        .get(name)
        .and_then(Item::as_array)
        .is_some_and(|a| a.len() == dof);
    match table.get_mut(name) {
        Some(item) if per_joint => {
            set_number_element(item, joint, value);
        }
        _ => set_value(table, name, floats(&all), &JOINT_KEYS),
    }
    Ok(())
}
