//! Edits of the waypoints: a target's kind (converted), a fresh waypoint's table, events, and
//! adding, inserting (a taught pose), deleting, duplicating and moving waypoints.

use super::*;

/// The key of a waypoint's target.
pub(super) fn target_key(target: &Target) -> &'static str {
    match target {
        Target::Position(_) => "position",
        Target::Cylindrical { .. } => "cylindrical",
        Target::Joints(_) => "joints",
    }
}

/// A fresh `[[waypoints]]` table: the target, `rpy`, and `blend` / `transition` where given.
pub(super) fn waypoint_table(target: &Target, rpy: Option<[f64; 3]>, blend: Option<f64>) -> Table {
    let mut t = Table::new();
    let values = match target {
        Target::Position(p) => p.to_vec(),
        Target::Cylindrical { r, phi, z } => vec![*r, *phi, *z],
        Target::Joints(q) => q.clone(),
    };
    t.insert(target_key(target), Item::Value(floats(&values)));
    if let Some(r) = rpy {
        t.insert("rpy", Item::Value(floats(&r)));
    }
    if let Some(b) = blend {
        t.insert("blend", Item::Value(float(b)));
    }
    t
}

/// An events array: `[{ name = "a" }, { name = "b", fraction = 0.5 }]` (`field` is
/// `fraction` or `at`).
pub(super) fn events_value(events: &[(String, Option<f64>)], field: &str) -> Result<Value, String> {
    let items: Vec<String> = events
        .iter()
        .map(|(name, at)| match at {
            None => format!("{{ name = {} }}", convert::quoted(name)),
            Some(v) => format!("{{ name = {}, {field} = {v:?} }}", convert::quoted(name)),
        })
        .collect();
    format!("[{}]", items.join(", "))
        .parse::<Value>()
        .map_err(|e| format!("events: {e}"))
}

/// A waypoint's target kind: position ↔ cylindrical converted; joints refused.
pub(super) fn set_target_kind(
    doc: &mut DocumentMut,
    job: &Job,
    i: usize,
    kind: &str,
    key: &str,
) -> Result<(), String> {
    let Some(w) = job.waypoints.get(i) else {
        return Err(format!(
            "{key}: no such waypoint (the job has {})",
            job.waypoints.len()
        ));
    };
    let current = target_key(&w.target);
    if current == kind {
        return Ok(());
    }
    let (new, values) = match (&w.target, kind) {
        (Target::Position(p), "cylindrical") => {
            let (r, phi, z) = cartesian_to_cylindrical(*p);
            ("cylindrical", tidy3([r, phi, z]))
        }
        (Target::Cylindrical { r, phi, z }, "position") => {
            let p = cylindrical_to_cartesian(*r, *phi, *z)
                .map_err(|e| format!("{key}.cylindrical: {e}"))?;
            ("position", tidy3(p))
        }
        (_, "joints") => {
            return Err(format!(
                "{key}: joint targets need space = \"joint\": change the space to convert every \
                 waypoint"
            ));
        }
        _ => {
            return Err(format!(
                "{key}: in joint space every waypoint is joints = [...]: change the space to \
                 convert every waypoint"
            ));
        }
    };
    let table = edit::waypoint_mut(doc, i)?;
    edit::rename_key(table, current, new, floats(&values));
    Ok(())
}

impl JobDocument {
    /// Add a waypoint after waypoint `after` (`None`: before the first): a copy of that
    /// waypoint (the first one for `None`) moved a little — 0.02 m along x, 0.05 rad in phi,
    /// or the first joint by 0.05 — with its orientation, blend and transition but no events;
    /// in a job without waypoints, the tool point (or joints) of the robot's home. Returns the
    /// new waypoint's index.
    pub fn add_waypoint(
        &mut self,
        after: Option<usize>,
        robot: &RuntimeRobot,
    ) -> Result<usize, String> {
        let count = self.job.waypoints.len();
        if let Some(i) = after
            && i >= count
        {
            return Err(format!(
                "waypoints[{i}]: no such waypoint (the job has {count})"
            ));
        }
        let index = after.map_or(0, |i| i + 1);
        let neighbour = after.or((count > 0).then_some(0));
        let table = match neighbour.and_then(|i| self.job.waypoints.get(i)) {
            Some(w) => {
                let target = match &w.target {
                    Target::Position(p) => Target::Position(tidy3([p[0] + 0.02, p[1], p[2]])),
                    Target::Cylindrical { r, phi, z } => Target::Cylindrical {
                        r: *r,
                        phi: convert::tidy(phi + 0.05),
                        z: *z,
                    },
                    Target::Joints(q) => {
                        let mut moved = q.clone();
                        if let Some(first) = moved.first_mut() {
                            let upper = robot.joint_limits().first().and_then(|l| l.position);
                            let step = match upper {
                                Some([_, hi]) if *first + 0.05 > hi => -0.05,
                                _ => 0.05,
                            };
                            *first = convert::tidy(*first + step);
                        }
                        Target::Joints(convert::clamp(robot, &moved))
                    }
                };
                let blend = (w.blend > 0.0).then_some(w.blend);
                let mut t = waypoint_table(&target, w.rpy, blend);
                if w.transition == trajgen::io::job::Transition::Special {
                    t.insert("transition", Item::Value(Value::from("special")));
                }
                t
            }
            None => {
                let q = convert::start(&self.job, robot);
                match self.job.space {
                    Space::Joint => waypoint_table(&Target::Joints(q), None, None),
                    Space::Cartesian => {
                        let (p, rpy) = convert::tool_point(robot, &q);
                        waypoint_table(&Target::Position(tidy3(p)), rpy.map(tidy3), None)
                    }
                }
            }
        };
        self.apply(robot, |doc, _| edit::insert_waypoint(doc, index, table))?;
        Ok(index)
    }

    /// Insert the pose at joints `q` as a waypoint after waypoint `after` (first when `None`):
    /// the joints in a joint-space job, the tool point (and roll, pitch, yaw for a pose robot)
    /// in a Cartesian one, written to twelve decimals; returns its index.
    ///
    /// # Errors
    /// No waypoint `after`, or the job refusing the waypoint (the job reader's message).
    pub fn insert_pose(
        &mut self,
        after: Option<usize>,
        q: &[f64],
        robot: &RuntimeRobot,
    ) -> Result<usize, String> {
        let count = self.job.waypoints.len();
        if let Some(i) = after
            && i >= count
        {
            return Err(format!(
                "waypoints[{i}]: no such waypoint (the job has {count})"
            ));
        }
        let index = after.map_or(0, |i| i + 1);
        let table = match self.job.space {
            Space::Joint => {
                let q: Vec<f64> = q.iter().map(|&v| convert::tidy(v)).collect();
                waypoint_table(&Target::Joints(q), None, None)
            }
            Space::Cartesian => {
                let (p, rpy) = convert::tool_point(robot, q);
                waypoint_table(&Target::Position(tidy3(p)), rpy.map(tidy3), None)
            }
        };
        self.apply(robot, |doc, _| edit::insert_waypoint(doc, index, table))?;
        Ok(index)
    }

    /// Delete waypoint `i` (refused when the planner needs more, with the job reader's
    /// message).
    pub fn delete_waypoint(&mut self, i: usize, robot: &RuntimeRobot) -> Result<(), String> {
        self.apply(robot, |doc, _| edit::remove_waypoint(doc, i))
    }

    /// Insert a copy of waypoint `i` after it (its comments left with the original); returns
    /// the copy's index. The planner merges consecutive equal waypoints, with a note.
    pub fn duplicate_waypoint(&mut self, i: usize, robot: &RuntimeRobot) -> Result<usize, String> {
        let count = self.job.waypoints.len();
        let mut tables = self.doc.clone();
        let table = edit::waypoints_mut(&mut tables)?.and_then(|list| list.get(i).cloned());
        let Some(mut table) = table else {
            return Err(format!(
                "waypoints[{i}]: no such waypoint (the job has {count})"
            ));
        };
        *table.decor_mut() = toml_edit::Decor::new("\n", "");
        self.apply(robot, |doc, _| edit::insert_waypoint(doc, i + 1, table))?;
        Ok(i + 1)
    }

    /// Move waypoint `i` one place up (towards 0) or down; returns its new index.
    pub fn move_waypoint(
        &mut self,
        i: usize,
        up: bool,
        robot: &RuntimeRobot,
    ) -> Result<usize, String> {
        let count = self.job.waypoints.len();
        if i >= count {
            return Err(format!(
                "waypoints[{i}]: no such waypoint (the job has {count})"
            ));
        }
        let j = match (up, i) {
            (true, 0) => return Err(format!("waypoints[{i}] is the first waypoint already")),
            (true, _) => i - 1,
            (false, _) if i + 1 == count => {
                return Err(format!("waypoints[{i}] is the last waypoint already"));
            }
            (false, _) => i + 1,
        };
        self.apply(robot, |doc, _| {
            edit::swap_waypoints(doc, i.min(j), i.max(j))
        })?;
        Ok(j)
    }
}
