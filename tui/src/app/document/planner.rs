//! Edits of the planner panel's keys: `planner` (to and from `pcm`, adding or removing
//! `[path]` and `[pcm]`), `space` (every waypoint converted), `[pcm] knots` and `method`, `seed`.

use super::*;

/// `planner`, with `[path]` added for pcm or removed (with `[pcm]`) for another planner.
pub(super) fn set_planner(
    doc: &mut DocumentMut,
    job: &Job,
    robot: &RuntimeRobot,
    name: &str,
) -> Result<(), String> {
    let planner = PlannerKind::ALL
        .iter()
        .find(|(n, _)| *n == name)
        .map_or(job.planner, |(_, p)| *p);
    if planner == job.planner {
        return Ok(());
    }
    edit::set_root_string(doc, "planner", name);
    if planner == PlannerKind::Pcm && job.path.is_none() {
        let (geometry, orientation) = convert::default_path(job, robot);
        let mut table = path_table(&geometry, &orientation);
        let at = edit::end_position(doc);
        edit::place(doc, &mut table, at);
        doc.insert("path", Item::Table(table));
    }
    if job.planner == PlannerKind::Pcm {
        edit::remove_table(doc, "", "path");
        edit::remove_table(doc, "", "pcm");
        if job.waypoints.len() < 2
            && let Some(spec) = &job.path
        {
            for (p, rpy) in convert::path_ends(spec)? {
                let table = waypoint_table(&Target::Position(p), rpy, None);
                let count = match edit::waypoints_mut(doc)? {
                    Some(list) => list.len(),
                    None => 0,
                };
                edit::insert_waypoint(doc, count, table)?;
            }
        }
    }
    Ok(())
}

/// `space`, converting every waypoint.
pub(super) fn set_space(
    doc: &mut DocumentMut,
    job: &Job,
    robot: &RuntimeRobot,
    name: &str,
) -> Result<(), String> {
    let space = if name == "joint" {
        Space::Joint
    } else {
        Space::Cartesian
    };
    if space == job.space && doc.contains_key("space") {
        return Ok(());
    }
    match space {
        Space::Joint => {
            let joints = convert::joints_of_waypoints(job, robot)?;
            for (i, (w, q)) in job.waypoints.iter().zip(&joints).enumerate() {
                let table = edit::waypoint_mut(doc, i)?;
                table.remove("rpy");
                edit::rename_key(table, target_key(&w.target), "joints", floats(q));
            }
        }
        Space::Cartesian => {
            for (i, w) in job.waypoints.iter().enumerate() {
                let Target::Joints(q) = &w.target else {
                    continue;
                };
                if q.len() != robot.dof() {
                    return Err(format!(
                        "waypoints[{i}].joints: {} joint values, but the robot has {}",
                        q.len(),
                        robot.dof()
                    ));
                }
                let (p, rpy) = convert::tool_point(robot, q);
                let table = edit::waypoint_mut(doc, i)?;
                edit::rename_key(table, "joints", "position", floats(&tidy3(p)));
                if let Some(r) = rpy {
                    set_value(table, "rpy", floats(&tidy3(r)), &WAYPOINT_KEYS);
                }
            }
        }
    }
    edit::set_root_string(doc, "space", name);
    Ok(())
}

/// `[pcm] knots` (empty: removed, and `[pcm]` with it when left empty).
pub(super) fn set_knots(doc: &mut DocumentMut, text: &str, key: &str) -> Result<(), String> {
    if text.is_empty() {
        if let Some(t) = edit::table_mut(doc, "", "pcm")? {
            t.remove("knots");
            if t.is_empty() {
                edit::remove_table(doc, "", "pcm");
            }
        }
        return Ok(());
    }
    let v = number(text, key)?;
    if v.fract() != 0.0 || !(0.0..=1e15).contains(&v) {
        return Err(format!(
            "{key}: the number of knot intervals is a whole number, got {text}"
        ));
    }
    let knots = v as i64;
    let at = edit::end_position(doc);
    let table = edit::table_or_create(doc, "", "pcm", at)?;
    if table.get("knots").and_then(Item::as_integer) != Some(knots) {
        set_value(table, "knots", Value::from(knots), &["knots"]);
    }
    Ok(())
}

/// `[pcm] method` (the table made where missing).
pub(super) fn set_pcm_method(doc: &mut DocumentMut, name: &str) -> Result<(), String> {
    let at = edit::end_position(doc);
    let table = edit::table_or_create(doc, "", "pcm", at)?;
    if table.get("method").and_then(Item::as_str) != Some(name) {
        set_value(table, "method", Value::from(name), &["knots", "method"]);
    }
    Ok(())
}

/// `seed`: a whole number >= 0, or no key (empty text).
pub(super) fn set_seed(doc: &mut DocumentMut, text: &str, key: &str) -> Result<(), String> {
    let root = doc.as_table_mut();
    let text = text.trim();
    if text.is_empty() {
        root.remove("seed");
        return Ok(());
    }
    let seed: i64 = text
        .parse()
        .ok()
        .filter(|s| *s >= 0)
        .ok_or_else(|| format!("{key}: a whole number >= 0, got \"{text}\""))?;
    if root.get("seed").and_then(Item::as_integer) != Some(seed) {
        set_value(root, "seed", Value::from(seed), &edit::ROOT_KEYS);
    }
    Ok(())
}
