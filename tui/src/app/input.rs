//! Key events → the session's new state (the update of state / update / view). Edits go
//! through the [`JobDocument`], which refuses invalid values
//! with a message and keeps the previous one; a change of the job sets
//! [`Session::replan`](super::session::Session::replan) for the event loop.
//!
//! Keys (also in the help overlay, `?`):
//!
//! | key | what it does |
//! |---|---|
//! | `Tab` / `Shift-Tab` | next / previous panel (waypoints, path, limits, planner) |
//! | arrows, `h` `j` `k` `l` | move the selection |
//! | `Enter` | edit the cell (a choice cell: the next choice); `Enter` again applies |
//! | typing, while editing | replaces the value while it is selected (as `Enter` opens it) |
//! | `←` `→` `Home` `End`, `Ctrl-A` `Ctrl-E` | move the cursor in the value being edited |
//! | `Backspace` `Delete`, `Ctrl-U` `Ctrl-W` | delete a character, all before the cursor, a word |
//! | `Esc` | cancel an edit, close an overlay |
//! | `a` `d` `c` | add a waypoint after the selected one, delete it, duplicate it |
//! | `K` `J` | move the selected waypoint up / down |
//! | `a` `d` `K` `J` on a spline point | add a point after it, delete it, move it (path panel) |
//! | `u` / `Ctrl-R` | undo / redo |
//! | `s` | save the job (asks for a file name when it has none) |
//! | `e` | export the CSV and its events next to the job (as `trajtui plan -o`) |
//! | `1`–`8` | plot: q, q̇, q̈, q⃛, tool speed, ṡ(s), top view, side view |
//! | `,` `.` (`<` `>` for big steps) | move the time cursor |
//! | `[` `]` | the time cursor to the previous / next waypoint or event |
//! | `m` `M` | select the next / previous margin row, the cursor to its worst sample |
//! | `+` `-` `0` | zoom the plots' time axis in / out around the cursor, the whole motion |
//! | `v` | switch to the jog view (at the time cursor's pose) and back |
//! | in the jog view: `c`, `Enter` | jog the joints or the tool along x y z; insert the pose as a waypoint |
//! | `?` | key help |
//! | `q`, `Ctrl-C` | quit (asks first when there are unsaved changes) |

use crossterm::event::{Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers};
use trajgen::{Kinematics as _, RuntimeRobot};

use super::document::{Cell, JobDocument, PointEdit, fields};
use super::session::{Edit, Overlay, Panel, Plot, Screen, Session};
use super::teach;
use super::update as jog;

/// Apply a terminal event (key presses only; other events change nothing).
pub fn handle_event(session: &mut Session, event: &Event, robot: &RuntimeRobot) {
    if let Event::Key(key) = event
        && key.kind != KeyEventKind::Release
    {
        handle_key(session, *key, robot);
    }
}

fn ctrl(key: &KeyEvent, c: char) -> bool {
    key.modifiers.contains(KeyModifiers::CONTROL) && key.code == KeyCode::Char(c)
}

/// Apply one key.
pub fn handle_key(session: &mut Session, key: KeyEvent, robot: &RuntimeRobot) {
    // Overlays first: they take every key.
    match session.overlay.clone() {
        Overlay::Help { scroll } => {
            if matches!(
                key.code,
                KeyCode::Esc | KeyCode::Char('?') | KeyCode::Char('q')
            ) || ctrl(&key, 'c')
            {
                session.overlay = Overlay::None;
            } else {
                let scroll = scrolled(scroll, key.code);
                session.overlay = Overlay::Help { scroll };
            }
            return;
        }
        Overlay::Notes { scroll } => {
            if matches!(
                key.code,
                KeyCode::Esc | KeyCode::Char('n') | KeyCode::Char('q')
            ) || ctrl(&key, 'c')
            {
                session.overlay = Overlay::None;
            } else {
                let scroll = scrolled(scroll, key.code);
                session.overlay = Overlay::Notes { scroll };
            }
            return;
        }
        Overlay::ConfirmQuit => {
            match key.code {
                KeyCode::Char('y') => session.quit = true,
                KeyCode::Char('s') => {
                    save(session);
                    if !session.document.is_dirty() {
                        session.quit = true;
                    }
                    if matches!(session.overlay, Overlay::ConfirmQuit) {
                        session.overlay = Overlay::None;
                    }
                }
                KeyCode::Char('n') | KeyCode::Esc => session.overlay = Overlay::None,
                _ if ctrl(&key, 'c') => session.quit = true,
                _ => {}
            }
            return;
        }
        Overlay::ConfirmOverwrite => {
            match key.code {
                KeyCode::Char('y') => {
                    session.overlay = Overlay::None;
                    write(session);
                }
                KeyCode::Char('n') | KeyCode::Esc => {
                    session.overlay = Overlay::None;
                    session.say(
                        "not saved: the file on disk is kept (the edits stay in the session)",
                        true,
                    );
                }
                _ if ctrl(&key, 'c') => session.overlay = Overlay::None,
                _ => {}
            }
            return;
        }
        Overlay::SaveAs { mut buffer } => {
            match key.code {
                KeyCode::Esc => session.overlay = Overlay::None,
                KeyCode::Enter => {
                    let path = std::path::PathBuf::from(buffer.trim());
                    let robot_file = session.robot_file.clone();
                    match session.document.save_as(&path, &robot_file) {
                        Ok(()) => {
                            session.overlay = Overlay::None;
                            session.say(format!("saved {}", path.display()), false);
                        }
                        Err(e) => session.say(e, true),
                    }
                }
                KeyCode::Backspace => {
                    buffer.pop();
                    session.overlay = Overlay::SaveAs { buffer };
                }
                KeyCode::Char(c) if !key.modifiers.contains(KeyModifiers::CONTROL) => {
                    buffer.push(c);
                    session.overlay = Overlay::SaveAs { buffer };
                }
                _ if ctrl(&key, 'c') => session.overlay = Overlay::None,
                _ => {}
            }
            return;
        }
        Overlay::None => {}
    }
    if session.edit.is_some() {
        edit_key(session, key, robot);
        return;
    }
    if ctrl(&key, 'c') || key.code == KeyCode::Char('q') {
        request_quit(session);
        return;
    }
    if session.repair.is_some() && repair_key(session, key, robot) {
        clamp_selection(session, robot);
        return;
    }
    if ctrl(&key, 'r') {
        if session.document.redo(robot) {
            session.replan = true;
            session.say("redone", false);
        }
        clamp_selection(session, robot);
        return;
    }
    match key.code {
        KeyCode::Char('?') => session.overlay = Overlay::Help { scroll: 0 },
        KeyCode::Char('n') if session.screen == Screen::Plan => {
            session.overlay = Overlay::Notes { scroll: 0 };
        }
        KeyCode::Char('v') => match session.screen {
            Screen::Plan => open_jog(session, robot),
            Screen::Jog => session.screen = Screen::Plan,
        },
        _ if session.screen == Screen::Jog => jog_key(session, key, robot),
        KeyCode::Tab | KeyCode::BackTab => {
            let panels = session.panels();
            let at = panels.iter().position(|p| *p == session.panel).unwrap_or(0);
            let n = panels.len();
            let next = if key.code == KeyCode::Tab {
                (at + 1) % n
            } else {
                (at + n - 1) % n
            };
            session.panel = panels[next];
            session.row = 0;
            session.col = 0;
        }
        KeyCode::Up | KeyCode::Char('k') => session.row = session.row.saturating_sub(1),
        KeyCode::Down | KeyCode::Char('j') => session.row += 1,
        // Page and ends (the selection is clamped to the table after every key).
        KeyCode::PageUp => session.row = session.row.saturating_sub(PAGE),
        KeyCode::PageDown => session.row = session.row.saturating_add(PAGE),
        KeyCode::Home => session.row = 0,
        KeyCode::End => session.row = usize::MAX,
        KeyCode::Left | KeyCode::Char('h') => session.col = session.col.saturating_sub(1),
        KeyCode::Right | KeyCode::Char('l') => session.col += 1,
        KeyCode::Enter => start_edit(session, robot),
        KeyCode::Char('u') => {
            if session.document.undo(robot) {
                session.replan = true;
                session.say("undone", false);
            } else {
                session.say("nothing to undo", false);
            }
        }
        KeyCode::Char('s') => save(session),
        KeyCode::Char('e') => export(session, robot),
        KeyCode::Char('a')
        | KeyCode::Char('d')
        | KeyCode::Char('c')
        | KeyCode::Char('K')
        | KeyCode::Char('J')
            if session.panel == Panel::Waypoints =>
        {
            waypoint_key(session, key.code, robot);
        }
        KeyCode::Char('a') | KeyCode::Char('d') | KeyCode::Char('K') | KeyCode::Char('J')
            if session.panel == Panel::Path =>
        {
            path_point_key(session, key.code, robot);
        }
        KeyCode::Char(c @ '1'..='8') => {
            let i = usize::from(c as u8 - b'1');
            session.plot = Plot::ALL[i];
        }
        KeyCode::Char(c @ ('[' | ']')) => jump_to_mark(session, c == ']'),
        KeyCode::Char(c @ ('m' | 'M')) => select_margin(session, c == 'm'),
        KeyCode::Char('+' | '=') => {
            session.zoom = (session.zoom + 1).min(super::session::MAX_ZOOM);
        }
        KeyCode::Char('-') => session.zoom = session.zoom.saturating_sub(1),
        KeyCode::Char('0') => session.zoom = 0,
        KeyCode::Char(c @ (',' | '.' | '<' | '>')) => {
            // Steps of the window shown (the whole motion unzoomed).
            let duration = session.view.as_ref().map_or(0.0, |v| v.duration);
            let shown = session.window().map_or(duration, |[a, b]| b - a);
            let step = shown / if matches!(c, '<' | '>') { 10.0 } else { 100.0 };
            let sign = if matches!(c, ',' | '<') { -1.0 } else { 1.0 };
            session.cursor = (session.cursor + sign * step).clamp(0.0, duration);
        }
        KeyCode::Esc => session.message = None,
        _ => {}
    }
    clamp_selection(session, robot);
}

/// Rows `PgUp` and `PgDn` move the selection by.
const PAGE: usize = 10;

/// An overlay's scroll after `code`: ↓ `j` one line down, ↑ `k` one up, `PgDn` `PgUp` ten,
/// `Home` to the top (the view stops at the last line).
fn scrolled(scroll: u16, code: KeyCode) -> u16 {
    match code {
        KeyCode::Down | KeyCode::Char('j') => scroll.saturating_add(1),
        KeyCode::Up | KeyCode::Char('k') => scroll.saturating_sub(1),
        KeyCode::PageDown => scroll.saturating_add(10),
        KeyCode::PageUp => scroll.saturating_sub(10),
        KeyCode::Home => 0,
        _ => scroll,
    }
}

/// Keep the selection on a row and column that exist.
fn clamp_selection(session: &mut Session, robot: &RuntimeRobot) {
    if !session.panels().contains(&session.panel) {
        session.panel = Panel::Waypoints;
    }
    let rows = session.table_rows(robot);
    session.row = session.row.min(rows.len().saturating_sub(1));
    let cols = rows.get(session.row).map_or(0, Vec::len);
    session.col = session.col.min(cols.saturating_sub(1));
}

/// `]` / `[`: the time cursor to the next / previous waypoint or event
/// ([`PlanView::marks`](super::worker::PlanView::marks)).
fn jump_to_mark(session: &mut Session, forward: bool) {
    let Some(view) = &session.view else {
        return;
    };
    let marks = view.marks();
    let now = session.cursor;
    let next = if forward {
        marks.iter().copied().find(|&t| t > now + 1e-9)
    } else {
        marks.iter().rev().copied().find(|&t| t < now - 1e-9)
    };
    match next {
        Some(t) => session.cursor = t,
        None => session.say(
            if forward {
                "no waypoint or event after the cursor"
            } else {
                "no waypoint or event before the cursor"
            },
            false,
        ),
    }
}

/// `m` / `M`: select the next / previous margin row and put the time cursor on its worst
/// sample (the binding order's).
fn select_margin(session: &mut Session, forward: bool) {
    let Some(view) = &session.view else {
        return;
    };
    let n = view.margins.len();
    if n == 0 {
        return;
    }
    let row = match (session.margin, forward) {
        (None, true) => 0,
        (None, false) => n - 1,
        (Some(i), true) => (i + 1) % n,
        (Some(i), false) => (i + n - 1) % n,
    };
    session.margin = Some(row);
    let m = &view.margins[row];
    match m.worst_time {
        Some(t) => session.cursor = t.clamp(0.0, view.duration),
        None => session.say(
            format!("{}: nothing binds (it does not move)", m.name),
            false,
        ),
    }
}

/// Open the jog view at the pose of the motion at the time cursor (the start pose without a
/// plan on screen).
fn open_jog(session: &mut Session, robot: &RuntimeRobot) {
    let shown = session
        .view
        .as_ref()
        .and_then(|v| teach::pose_at(v, session.cursor, robot.dof()));
    if let Some(q) = shown {
        session.jog.q = q;
        session.jog.notice = Some(format!(
            "the pose at t = {:.4} s (r: the start pose)",
            session.cursor
        ));
    }
    session.screen = Screen::Jog;
}

/// A key in the jog view: `c` switches between a joint and a tool jog, `Enter` inserts the
/// pose as a waypoint after the selected one; in a tool jog ↑ ↓ choose the axis and ← →
/// move the tool along it (inverse kinematics, [`teach::jog_tool`]); the rest as in
/// [`jog::update`].
fn jog_key(session: &mut Session, key: KeyEvent, robot: &RuntimeRobot) {
    let jog = &mut session.jog;
    match key.code {
        KeyCode::Char('c') => {
            jog.cartesian = !jog.cartesian;
            jog.notice = None;
            return;
        }
        KeyCode::Enter => {
            insert_pose(session, robot);
            return;
        }
        _ => {}
    }
    let action = jog::action_for_key(&key);
    match action {
        Some(jog::Action::Quit) | None => {}
        Some(jog::Action::SelectPrevious | jog::Action::SelectNext) if jog.cartesian => {
            let n = teach::TOOL_AXES.len();
            jog.axis = if action == Some(jog::Action::SelectNext) {
                (jog.axis + 1) % n
            } else {
                (jog.axis + n - 1) % n
            };
        }
        Some(a @ (jog::Action::Increase | jog::Action::Decrease)) if jog.cartesian => {
            let step = if a == jog::Action::Increase {
                jog.step_size()
            } else {
                -jog.step_size()
            };
            match teach::jog_tool(robot, &jog.q, jog.axis, step) {
                Ok(q) => {
                    jog.q = q;
                    jog.notice = None;
                }
                Err(e) => jog.notice = Some(e),
            }
        }
        Some(a) => *jog = jog::update(jog.clone(), a),
    }
}

/// Insert the jogged pose as a waypoint after the selected waypoint (after the last one when
/// the waypoint panel is not focused), and select it.
fn insert_pose(session: &mut Session, robot: &RuntimeRobot) {
    if session.repair.is_some() {
        session.jog.notice = Some("the job file has errors: fix them first".to_string());
        return;
    }
    let count = session.document.job().waypoints.len();
    let after = if session.panel == Panel::Waypoints {
        session.row.min(count.saturating_sub(1))
    } else {
        count.saturating_sub(1)
    };
    let after = (count > 0).then_some(after);
    let q = session.jog.q.clone();
    match session.document.insert_pose(after, &q, robot) {
        Ok(i) => {
            session.panel = Panel::Waypoints;
            session.row = i;
            session.replan = true;
            session.message = None;
            session.jog.notice = Some(format!("inserted as waypoints[{i}] (v: back to the job)"));
        }
        Err(e) => session.jog.notice = Some(format!("refused: {e}")),
    }
}

/// A key that acts otherwise on a job file being fixed (`true` when it was taken): `s` saves
/// the text as it is, `a` adds an empty line after the selected one and opens it, `d` deletes
/// the line; undo, redo, export and the waypoint keys wait until the file reads as a job.
fn repair_key(session: &mut Session, key: KeyEvent, robot: &RuntimeRobot) -> bool {
    let Some(fix) = session.repair.as_mut() else {
        return false;
    };
    let later = |session: &mut Session| {
        session.say(
            "the job file has errors: fix them first (this key works once it reads as a job)",
            true,
        );
    };
    match key.code {
        _ if ctrl(&key, 'r') => later(session),
        KeyCode::Char('u' | 'e' | 'c' | 'K' | 'J') => later(session),
        KeyCode::Char('s') => match fix.save() {
            Ok(()) => {
                let text = format!(
                    "saved {} (it still has errors: n reads them)",
                    fix.path.display()
                );
                session.say(text, false);
            }
            Err(e) => session.say(e, true),
        },
        KeyCode::Char('a') => {
            let line = fix.add_line(session.row);
            session.row = line;
            session.edit = Some(Edit::open(Cell::FileLine { line }, ""));
        }
        KeyCode::Char('d') => {
            if let Some(doc) = fix.delete_line(session.row, robot) {
                session.fixed(doc);
            }
        }
        _ => return false,
    }
    true
}

fn request_quit(session: &mut Session) {
    if session.is_dirty() {
        session.overlay = Overlay::ConfirmQuit;
    } else {
        session.quit = true;
    }
}

/// `s`: save the job, asking for a name when it has none and before writing over a file that
/// changed on disk since it was read.
fn save(session: &mut Session) {
    if session.document.path().is_none() {
        session.overlay = Overlay::SaveAs {
            buffer: String::from("job.toml"),
        };
        return;
    }
    if session.document.changed_on_disk() {
        session.overlay = Overlay::ConfirmOverwrite;
        return;
    }
    write(session);
}

/// Write the job to its file.
fn write(session: &mut Session) {
    match session.document.save() {
        Ok(path) => session.say(format!("saved {}", path.display()), false),
        Err(e) => session.say(e, true),
    }
}

/// Export the CSV and its events next to the job file (`JOB.csv`, `JOB.events.csv`).
fn export(session: &mut Session, robot: &RuntimeRobot) {
    let Some(job_file) = session.document.path().map(std::path::Path::to_path_buf) else {
        session.say(
            "save the job first (s): the CSV is written next to it",
            true,
        );
        return;
    };
    // The CSV goes next to the job file and is checked against it: it must be the job planned.
    if session.document.is_dirty() {
        session.say(
            "unsaved edits: save the job first (s), so the job file beside the CSV is the job it \
             was planned from",
            true,
        );
        return;
    }
    if session.plan_error.is_some() {
        session.say(
            "the job on screen has no motion (its plan failed): nothing to export",
            true,
        );
        return;
    }
    let output = job_file.with_extension("csv");
    match crate::plan::export(session.document.job(), robot, &job_file, &output) {
        Ok(text) => session.say(text, false),
        Err(e) => session.say(format!("export failed: {e}"), true),
    }
}

fn start_edit(session: &mut Session, robot: &RuntimeRobot) {
    let Some(field) = session.selected(robot) else {
        return;
    };
    if matches!(field.cell, Cell::FileLine { .. }) {
        // A line of a file being fixed: its text as it is.
        session.edit = Some(Edit::open(field.cell, &field.value));
        return;
    }
    // The value without the mark of where it comes from (the robot file, a default).
    let value = [fields::FROM_ROBOT, fields::DEFAULT]
        .iter()
        .fold(field.value.trim(), |v, mark| {
            v.strip_prefix(mark.trim_end()).unwrap_or(v).trim()
        });
    if let Some(choices) = JobDocument::choices(&field.cell) {
        // A choice: the next one the job accepts (a joint target in a Cartesian job is
        // skipped, not refused: cycling never traps).
        let at = choices.iter().position(|c| *c == value);
        let first = at.map_or(0, |i| i + 1);
        let mut refusal = None;
        for step in 0..choices.len() {
            let next = choices[(first + step) % choices.len()];
            if Some(next) == at.map(|i| choices[i]) {
                break;
            }
            match session.document.set(&field.cell, next, robot) {
                Ok(()) => {
                    session.replan = true;
                    session.message = None;
                    return;
                }
                Err(e) => {
                    refusal.get_or_insert(e);
                }
            }
        }
        if let Some(e) = refusal {
            session.say(format!("refused: {e}"), true);
        }
        return;
    }
    let buffer = if value == fields::NONE { "" } else { value };
    session.edit = Some(Edit::open(field.cell, buffer));
}

fn edit_key(session: &mut Session, key: KeyEvent, robot: &RuntimeRobot) {
    let Some(edit) = session.edit.as_mut() else {
        return;
    };
    match key.code {
        KeyCode::Esc => {
            session.edit = None;
            session.say("edit cancelled", false);
        }
        _ if ctrl(&key, 'c') => session.edit = None,
        KeyCode::Enter => {
            let (cell, text) = (edit.cell.clone(), edit.buffer.clone());
            if apply(session, &cell, &text, robot) {
                session.edit = None;
            }
        }
        _ if ctrl(&key, 'u') => edit.discard_line(),
        _ if ctrl(&key, 'w') => edit.discard_word(),
        _ if ctrl(&key, 'a') => edit.home(),
        _ if ctrl(&key, 'e') => edit.end(),
        KeyCode::Left => edit.left(),
        KeyCode::Right => edit.right(),
        KeyCode::Home => edit.home(),
        KeyCode::End => edit.end(),
        KeyCode::Backspace => edit.backspace(),
        KeyCode::Delete => edit.delete(),
        KeyCode::Char(c) if !key.modifiers.contains(KeyModifiers::CONTROL) => edit.insert(c),
        _ => {}
    }
}

/// Set `cell` to `text`: `true` when the document took it (a re-plan follows); else the
/// refusal is said and the previous value kept.
fn apply(
    session: &mut Session,
    cell: &super::document::Cell,
    text: &str,
    robot: &RuntimeRobot,
) -> bool {
    if let (Cell::FileLine { line }, Some(fix)) = (cell, session.repair.as_mut()) {
        // The line is taken; the file reads as a job, or says what is still wrong.
        match fix.set_line(*line, text, robot) {
            Some(doc) => session.fixed(doc),
            None => {
                let still = format!("still an error: {}", fix.error);
                session.say(still, true);
            }
        }
        return true;
    }
    match session.document.set(cell, text, robot) {
        Ok(()) => {
            session.replan = true;
            session.message = None;
            true
        }
        Err(e) => {
            session.say(format!("refused: {e}"), true);
            false
        }
    }
}

/// `a` `d` `K` `J` on a point of a `waypoints` path: add a point after it, delete it, move it
/// up or down; the selection follows the point.
fn path_point_key(session: &mut Session, code: KeyCode, robot: &RuntimeRobot) {
    let point = |cell: &Cell| match cell {
        Cell::PathKey {
            key,
            index: Some(i),
        } if key == "points" => Some(*i),
        _ => None,
    };
    let Some(i) = session.selected(robot).and_then(|f| point(&f.cell)) else {
        session.say(
            "a d K J edit the points of a waypoints path (select one: shape = waypoints)",
            true,
        );
        return;
    };
    let edit = match code {
        KeyCode::Char('a') => PointEdit::Add,
        KeyCode::Char('d') => PointEdit::Delete,
        KeyCode::Char('K') => PointEdit::Move { up: true },
        _ => PointEdit::Move { up: false },
    };
    match session.document.edit_path_point(edit, i, robot) {
        Ok(selected) => {
            let fields = session.fields(Panel::Path, robot);
            if let Some(row) = fields.iter().position(|f| point(&f.cell) == Some(selected)) {
                session.row = row;
            }
            session.replan = true;
            session.message = None;
        }
        Err(e) => session.say(format!("refused: {e}"), true),
    }
}

fn waypoint_key(session: &mut Session, code: KeyCode, robot: &RuntimeRobot) {
    let i = session.row;
    let doc = &mut session.document;
    let result = match code {
        KeyCode::Char('a') => doc.add_waypoint(Some(i), robot),
        KeyCode::Char('d') => doc.delete_waypoint(i, robot).map(|()| i),
        KeyCode::Char('c') => doc.duplicate_waypoint(i, robot),
        KeyCode::Char('K') => doc.move_waypoint(i, true, robot),
        KeyCode::Char('J') => doc.move_waypoint(i, false, robot),
        _ => return,
    };
    match result {
        Ok(row) => {
            session.row = row;
            session.replan = true;
            session.message = None;
        }
        Err(e) => session.say(format!("refused: {e}"), true),
    }
}
