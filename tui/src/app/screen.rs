//! The session → widgets (the view of state / update / view): the editing panel on the left,
//! the plot and the constraint margins on the right, the message, status and key lines at the
//! bottom, overlays on top. Usable in 80×24; larger terminals get a wider table and taller
//! plots. Nothing here changes the session.

use ratatui::Frame;
use ratatui::layout::{Constraint, Flex, Layout, Rect};
use ratatui::style::{Color, Modifier, Style, Stylize};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Row, Table, TableState, Tabs, Wrap};
use trajgen::RuntimeRobot;

use super::plot;
use super::session::{Edit, Overlay, Panel, Plot, Screen, Session};
use crate::eval::Evaluation;

/// The key help, one `(keys, what)` per line.
pub const KEYS: [(&str, &str); 28] = [
    ("Tab / Shift-Tab", "next / previous panel"),
    ("arrows, h j k l", "move the selection"),
    (
        "PgUp PgDn Home End",
        "move it by a page, to the first / last row",
    ),
    (
        "Enter",
        "edit the cell (a choice: the next one); Enter applies",
    ),
    (
        "  typing",
        "replaces the selected value; ← → Home End move in it",
    ),
    (
        "  Ctrl-U Ctrl-W",
        "delete before the cursor, the word before it",
    ),
    ("Esc", "cancel an edit, close this help"),
    (
        "a  d  c",
        "add / delete / duplicate a waypoint (a d: a spline point)",
    ),
    ("K  J", "move the waypoint or spline point up / down"),
    ("u  Ctrl-R", "undo / redo"),
    ("s", "save the job (comments kept)"),
    ("e", "export the CSV and events next to the job"),
    ("1 2 3 4", "plot q, q̇, q̈, q⃛ against time"),
    ("5 6", "plot the tool speed, ṡ(s) (pcm)"),
    ("7 8", "the tool path from above, from the side"),
    (", .  < >", "move the time cursor (small, big steps)"),
    (
        "[  ]",
        "time cursor to the previous / next waypoint or event",
    ),
    (
        "m  M",
        "next / previous margin row, the cursor to its worst sample",
    ),
    (
        "+  -  0",
        "zoom the time axis in / out around the cursor, all of it",
    ),
    ("v", "jog view (at the time cursor's pose) and back"),
    (
        "jog ↑ ↓ ← →",
        "select a joint or tool axis, move it by the step",
    ),
    (
        "jog [ ]  r",
        "smaller / larger step, back to the start pose",
    ),
    ("jog c", "jog the joints, or the tool along x y z (IK)"),
    (
        "jog Enter",
        "insert the pose as a waypoint after the selected one",
    ),
    (
        "n",
        "every note of the plan and its full error (↑ ↓ scroll)",
    ),
    ("?", "this help"),
    ("q  Ctrl-C", "quit (asks first with unsaved changes)"),
    (
        "",
        "re-planned after each edit; progress on the status line",
    ),
];

/// Draw the session.
pub fn draw(frame: &mut Frame, session: &Session, robot: &RuntimeRobot, evaluation: &Evaluation) {
    let area = frame.area();
    if session.screen == Screen::Jog {
        let [jog, keys] =
            Layout::vertical([Constraint::Fill(1), Constraint::Length(1)]).areas(area);
        super::view::draw_in(frame, jog, &session.jog, evaluation);
        let mode = if session.jog.cartesian {
            "c: jog joints"
        } else {
            "c: jog the tool (x y z)"
        };
        frame.render_widget(
            Line::from(format!(
                "v: back to the job   Enter: insert as a waypoint   {mode}   ?: keys   q: quit"
            ))
            .dim(),
            keys,
        );
        draw_overlay(frame, session);
        return;
    }
    let [title, main, message, status_area, keys] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Fill(1),
        Constraint::Length(1),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(area);
    frame.render_widget(title_line(session), title);
    let left_width = (area.width / 2).max(40.min(area.width));
    let [left, right] =
        Layout::horizontal([Constraint::Length(left_width), Constraint::Fill(1)]).areas(main);
    draw_panel(frame, left, session, robot);
    // One row per margin, the header row and the two borders.
    let margin_height = session
        .view
        .as_ref()
        .map_or(3, |v| {
            u16::try_from(v.margins.len())
                .unwrap_or(u16::MAX)
                .saturating_add(3)
        })
        .min(right.height / 2);
    let [plot_area, margins] =
        Layout::vertical([Constraint::Fill(1), Constraint::Length(margin_height)]).areas(right);
    draw_plot(frame, plot_area, session);
    match (&session.view, &session.plan_error) {
        (Some(view), None) => {
            frame.render_widget(plot::margins(view).selected(session.margin), margins);
        }
        (Some(view), Some(_)) => frame.render_widget(
            plot::margins(view).of_last_good().selected(session.margin),
            margins,
        ),
        (None, _) => frame.render_widget(Block::bordered().title("margins"), margins),
    }
    frame.render_widget(message_line(session), message);
    frame.render_widget(status(session), status_area);
    match &session.edit {
        Some(edit) => frame.render_widget(edit_line(session, edit, keys.width), keys),
        None => frame.render_widget(
            Line::from("?: keys  Tab: panel  Enter: edit  u: undo  s: save  1-8: plot  q: quit")
                .dim(),
            keys,
        ),
    }
    draw_overlay(frame, session);
}

/// Characters of a value being edited shown in its cell: the ones around the cursor (the
/// whole value is on the edit line).
const EDIT_CELL: usize = 8;

/// The edit line (in place of the key line while a cell is edited): the cell's key and its
/// whole value with the cursor, scrolled so the cursor is in sight, then the keys.
fn edit_line(session: &Session, edit: &Edit, width: u16) -> Line<'static> {
    let key = session.document.cell_key(&edit.cell);
    let prefix = format!("edit {key}: ");
    let keys = if edit.selected {
        "  (typing replaces it; ← → Home End move in it; Enter applies, Esc cancels)"
    } else {
        "  (Ctrl-U Ctrl-W delete; Enter applies, Esc cancels)"
    };
    let room = usize::from(width).saturating_sub(prefix.chars().count() + 1);
    let (before, after) = edit.split();
    let (before, after) = window(before, after, room);
    let value = if edit.selected {
        Style::new().add_modifier(Modifier::REVERSED)
    } else {
        Style::new()
    };
    Line::from(vec![
        Span::styled(prefix, Style::new().add_modifier(Modifier::BOLD)),
        Span::styled(before, value),
        Span::styled("▏", Style::new().fg(Color::Yellow)),
        Span::styled(after, value),
        Span::raw(keys).dim(),
    ])
}

/// The text before and after a cursor cut to `room` characters with the cursor in sight
/// (`…` where text is left out): all of it when it fits, else the end of `before` and what
/// of `after` fits.
fn window(before: &str, after: &str, room: usize) -> (String, String) {
    let (b, a) = (before.chars().count(), after.chars().count());
    if b + a <= room {
        return (before.to_string(), after.to_string());
    }
    // After the cursor: up to a third of the room; before it, the rest.
    let shown_after = a.min(room / 3);
    let shown_before = b.min(room.saturating_sub(shown_after));
    let mut head: String = before.chars().skip(b - shown_before).collect();
    if shown_before < b && !head.is_empty() {
        head.replace_range(..head.chars().next().map_or(0, char::len_utf8), "…");
    }
    let mut tail: String = after.chars().take(shown_after).collect();
    if shown_after < a && !tail.is_empty() {
        tail.pop();
        tail.push('…');
    }
    (head, tail)
}

fn title_line(session: &Session) -> Line<'static> {
    let job = match &session.repair {
        Some(fix) => format!("{} (with errors)", fix.path.display()),
        None => session.document.path().map_or_else(
            || "(new job, not saved)".to_string(),
            |p| p.display().to_string(),
        ),
    };
    let dirty = if session.is_dirty() {
        " [modified]"
    } else {
        ""
    };
    Line::from(vec![
        Span::styled(
            format!("trajtui — {}", session.robot_name),
            Style::new().add_modifier(Modifier::BOLD),
        ),
        Span::raw(format!("  {job}{dirty}")),
    ])
}

/// The status line; after a failed re-plan it says so first and names the motion still shown
/// the last good one, with no verdict of its own (the job on screen has none).
fn status(session: &Session) -> Line<'static> {
    if session.repair.is_some() {
        return Line::from(vec![
            Span::styled(
                "✗ the job file has errors",
                Style::default().fg(Color::Red).add_modifier(Modifier::BOLD),
            ),
            Span::raw(" │ no plan until it reads as a job"),
            Span::raw(" │ n: the error in full").dim(),
        ]);
    }
    let mut line = plot::status_line(session.view.as_ref(), session.progress, session.clock_ms);
    let noted = session.view.as_ref().is_some_and(|v| !v.notes.is_empty());
    if session.plan_error.is_none() {
        if noted {
            line.spans.push(Span::raw(" (n: read)").dim());
        }
        return line;
    }
    let mut spans = vec![
        Span::styled(
            "✗ plan failed",
            Style::default().fg(Color::Red).add_modifier(Modifier::BOLD),
        ),
        Span::raw(" │ "),
    ];
    match &session.view {
        Some(v) => spans.push(Span::raw(format!(
            "showing the last good motion ({}, {:.4} s), not this job's",
            v.planner, v.duration
        ))),
        None => spans.push(Span::raw("no motion")),
    }
    if let Some(p) = session.progress {
        spans.push(Span::raw(" │ "));
        spans.extend(plot::status_line(None, Some(p), None).spans);
    }
    spans.push(Span::raw(" │ n: the error in full").dim());
    Line::from(spans)
}

/// The lines of the notes overlay: the plan's error in full, then every note.
fn notes_lines(session: &Session) -> Vec<Line<'static>> {
    let mut lines = Vec::new();
    if let Some(fix) = &session.repair {
        lines.push(Line::from(format!("✗ the job file has errors: {}", fix.error)).fg(Color::Red));
        lines.push(Line::default());
        lines.push(Line::from(
            "Fix it in the file panel: Enter edits the selected line, a adds a line, d deletes              one; the file is read again after each; s saves the text as it is.",
        ));
    }
    if let Some(e) = &session.plan_error {
        lines.push(Line::from(format!("✗ the plan failed: {e}")).fg(Color::Red));
        lines.push(Line::default());
    }
    let notes = session
        .view
        .as_ref()
        .map_or(&[][..], |v| v.notes.as_slice());
    for n in notes {
        lines.push(Line::from(format!("• {n}")));
    }
    if lines.is_empty() {
        lines.push(Line::from("no notes").dim());
    }
    lines
}

fn message_line(session: &Session) -> Line<'static> {
    if let Some(m) = &session.message {
        return if m.error {
            Line::from(format!("✗ {}", m.text)).fg(Color::Red)
        } else {
            Line::from(m.text.clone())
        };
    }
    if let Some(e) = &session.plan_error {
        return Line::from(format!("✗ plan: {e}")).fg(Color::Red);
    }
    if let Some(n) = session.view.as_ref().and_then(|v| v.notes.first()) {
        return Line::from(format!("note: {n}")).dim();
    }
    Line::default()
}

/// The tabs, the table of the focused panel, and below it (where there is room) the state at
/// the time cursor.
fn draw_panel(frame: &mut Frame, area: Rect, session: &Session, robot: &RuntimeRobot) {
    let rows = session.table_rows(robot);
    let state = session
        .view
        .as_ref()
        .map(|v| v.state_text(session.cursor))
        .unwrap_or_default();
    let table_height = u16::try_from(rows.len())
        .unwrap_or(u16::MAX)
        .saturating_add(3);
    let state_height = u16::try_from(state.len())
        .unwrap_or(u16::MAX)
        .saturating_add(2);
    // The state only where the table keeps all its rows.
    let show_state = !state.is_empty() && area.height > 1 + table_height + state_height.min(5);
    let [tabs, table, cursor] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Fill(1),
        Constraint::Length(if show_state {
            state_height.min(area.height.saturating_sub(1 + table_height))
        } else {
            0
        }),
    ])
    .areas(area);
    if show_state {
        let lines: Vec<Line> = state.into_iter().map(Line::from).collect();
        frame.render_widget(
            Paragraph::new(lines).block(Block::bordered().title("at the time cursor (, .)")),
            cursor,
        );
    }
    let panels = session.panels();
    let selected = panels.iter().position(|p| *p == session.panel).unwrap_or(0);
    frame.render_widget(
        Tabs::new(panels.iter().map(|p| p.title()))
            .select(selected)
            .highlight_style(Style::new().add_modifier(Modifier::BOLD | Modifier::REVERSED)),
        tabs,
    );
    let header: Vec<String> = match session.panel {
        Panel::Waypoints => session.document.waypoint_header(robot),
        Panel::File => vec!["line".into(), "text".into()],
        _ => vec!["".into(), "value".into()],
    };
    let columns = header.len().max(1);
    // The waypoint table's columns in sight: "#" and, from the first one scrolled to, as many
    // as fit with the selected one among them (the table scrolls sideways with its
    // selection, as it does down).
    let shown: Vec<usize> = match session.panel {
        Panel::Waypoints => {
            let widths: Vec<u16> = header
                .iter()
                .enumerate()
                .map(|(i, h)| column_width(i, h))
                .collect();
            visible_columns(&widths, session.col + 1, table.width.saturating_sub(2))
        }
        _ => (0..columns).collect(),
    };
    let body: Vec<Row> = rows
        .iter()
        .enumerate()
        .map(|(r, fields)| {
            let mut cells: Vec<ratatui::widgets::Cell> = Vec::with_capacity(columns);
            match session.panel {
                Panel::Waypoints => cells.push(format!("{r}").into()),
                _ => cells.push(
                    fields
                        .first()
                        .map(|f| f.label.clone())
                        .unwrap_or_default()
                        .into(),
                ),
            }
            for (c, field) in fields.iter().enumerate() {
                let col = if session.panel == Panel::Waypoints {
                    c
                } else {
                    0
                };
                let here = r == session.row && col == session.col;
                let editing = here && session.edit.is_some();
                // "(default) normal" reads as the value, dimmed.
                let (value, default) = match field.value.strip_prefix("(default) ") {
                    Some(v) => (v.to_string(), true),
                    None => (field.value.clone(), false),
                };
                let text = match (&session.edit, editing) {
                    (Some(edit), true) => {
                        let (before, after) = edit.split();
                        let (before, after) = window(before, after, EDIT_CELL);
                        format!("{before}▏{after}")
                    }
                    _ => match &field.note {
                        Some(note) => format!("{value} ({note})"),
                        None => value,
                    },
                };
                let mut style = Style::new();
                if default {
                    style = style.add_modifier(Modifier::DIM);
                }
                if field.note.is_some() {
                    style = style.fg(Color::Yellow);
                }
                if here {
                    style = style.add_modifier(Modifier::REVERSED);
                }
                if editing {
                    style = Style::new().fg(Color::Yellow).add_modifier(Modifier::BOLD);
                }
                cells.push(ratatui::widgets::Cell::from(text).style(style));
            }
            Row::new(
                cells
                    .into_iter()
                    .enumerate()
                    .filter(|(i, _)| shown.contains(i))
                    .map(|(_, c)| c),
            )
        })
        .collect();
    let mut title = session.panel.title().to_string();
    let widths: Vec<Constraint> = match session.panel {
        Panel::Waypoints => {
            let last = shown.last().copied().unwrap_or(0);
            let left_out = shown.get(1).is_some_and(|&first| first > 1);
            let right_out = last + 1 < columns;
            if left_out || right_out {
                title = format!(
                    "{title} {}columns {}–{} of {}{}",
                    if left_out { "◂ " } else { "" },
                    shown.get(1).copied().unwrap_or(1),
                    last,
                    columns - 1,
                    if right_out { " ▸" } else { "" }
                );
            }
            shown
                .iter()
                .map(|&i| match header[i].as_str() {
                    "events" => Constraint::Fill(1),
                    h => Constraint::Length(column_width(i, h)),
                })
                .collect()
        }
        Panel::File => vec![Constraint::Length(4), Constraint::Fill(1)],
        _ => vec![Constraint::Percentage(55), Constraint::Percentage(45)],
    };
    let header: Vec<String> = shown.iter().map(|&i| header[i].clone()).collect();
    let header_row = Row::new(header).style(Style::new().add_modifier(Modifier::BOLD));
    // The table scrolls with its selection (a state made for this frame: the view keeps
    // nothing, the selected row is always in sight).
    let mut scroll = TableState::default().with_selected(Some(session.row));
    frame.render_stateful_widget(
        Table::new(body, widths)
            .header(header_row)
            .column_spacing(1)
            .block(Block::bordered().title(title)),
        table,
        &mut scroll,
    );
}

/// The width of column `i` of the waypoint table titled `title`: `#` 2, the target kind 4
/// (shown by its first letters), transition 7, events at least 8 (it takes what is left), the
/// numbers 7 (a joint's name, shortened to 7, and `-1.5708`).
fn column_width(i: usize, title: &str) -> u16 {
    match (i, title) {
        (0, _) => 2,
        (1, _) => 4,
        (_, "transition") => 7,
        (_, "events") => 8,
        _ => 7,
    }
}

/// The columns of a table with columns `widths` (one cell apart) in sight in `room` cells with
/// column `selected` among them: column 0 always, then from the first column that lets the
/// selected one fit, as many as fit.
fn visible_columns(widths: &[u16], selected: usize, room: u16) -> Vec<usize> {
    let n = widths.len();
    let selected = selected.min(n.saturating_sub(1));
    let cost = |i: usize| widths[i].saturating_add(1);
    let fixed = widths.first().map_or(0, |_| cost(0));
    let span = |from: usize, to: usize| (from..=to).map(cost).fold(fixed, u16::saturating_add);
    let mut first = 1.min(n);
    while first < selected && span(first, selected) > room {
        first += 1;
    }
    let mut last = selected.max(first);
    while last + 1 < n && span(first, last + 1) <= room {
        last += 1;
    }
    std::iter::once(0)
        .chain(first.max(1)..=last.min(n.saturating_sub(1)))
        .filter(|&i| i < n)
        .collect()
}

/// The plot chosen with `1`–`8`.
fn draw_plot(frame: &mut Frame, area: Rect, session: &Session) {
    let Some(view) = &session.view else {
        let text = if session.progress.is_some() {
            "planning…"
        } else {
            "no plan yet"
        };
        frame.render_widget(
            Paragraph::new(text).block(Block::bordered().title(session.plot.name())),
            area,
        );
        return;
    };
    let cursor = Some(session.cursor);
    match session.plot {
        Plot::TopView | Plot::SideView => frame.render_widget(
            plot::path_canvas(view, session.plot == Plot::TopView, cursor, area),
            area,
        ),
        p => {
            let quantity = match p {
                Plot::Position => plot::Quantity::Position,
                Plot::Velocity => plot::Quantity::Velocity,
                Plot::Acceleration => plot::Quantity::Acceleration,
                Plot::Jerk => plot::Quantity::Jerk,
                Plot::TaskSpeed => plot::Quantity::TaskSpeed,
                _ => plot::Quantity::PathSpeed,
            };
            let mut lines = Vec::new();
            frame.render_widget(
                plot::profile_chart(
                    view,
                    quantity,
                    cursor,
                    &mut lines,
                    session.monochrome,
                    session.window(),
                ),
                area,
            );
        }
    }
}

/// A box of `width` × `height` in the middle of `area`.
fn centred(area: Rect, width: u16, height: u16) -> Rect {
    let [v] = Layout::vertical([Constraint::Length(height.min(area.height))])
        .flex(Flex::Center)
        .areas(area);
    let [h] = Layout::horizontal([Constraint::Length(width.min(area.width))])
        .flex(Flex::Center)
        .areas(v);
    h
}

fn draw_overlay(frame: &mut Frame, session: &Session) {
    let area = frame.area();
    match &session.overlay {
        Overlay::None => {}
        Overlay::Help { scroll } => {
            let lines: Vec<Line> = KEYS
                .iter()
                .map(|(k, what)| {
                    Line::from(vec![
                        Span::styled(
                            format!("{k:>16}  "),
                            Style::new().add_modifier(Modifier::BOLD),
                        ),
                        Span::raw(*what),
                    ])
                })
                .collect();
            let height = u16::try_from(lines.len())
                .unwrap_or(u16::MAX)
                .saturating_add(2);
            let boxed = centred(area, 76, height);
            // Where the keys do not all fit, they scroll (to the last line, no further).
            let rows = boxed.height.saturating_sub(2);
            let hidden = height.saturating_sub(2).saturating_sub(rows);
            let title = if hidden > 0 {
                "keys (↑ ↓ scroll, Esc closes)"
            } else {
                "keys (Esc closes)"
            };
            frame.render_widget(Clear, boxed);
            frame.render_widget(
                Paragraph::new(lines)
                    .block(Block::bordered().title(title))
                    .scroll(((*scroll).min(hidden), 0)),
                boxed,
            );
        }
        Overlay::Notes { scroll } => {
            let lines = notes_lines(session);
            let width = area.width.saturating_sub(4).min(110);
            let height = area.height.saturating_sub(4).max(3);
            let boxed = centred(area, width, height);
            frame.render_widget(Clear, boxed);
            frame.render_widget(
                Paragraph::new(lines)
                    .block(Block::bordered().title("notes (↑ ↓ scroll, Esc closes)"))
                    .wrap(Wrap { trim: false })
                    .scroll((*scroll, 0)),
                boxed,
            );
        }
        Overlay::ConfirmQuit => {
            let boxed = centred(area, 60, 3);
            frame.render_widget(Clear, boxed);
            frame.render_widget(
                Paragraph::new("unsaved changes — y: quit  s: save and quit  n: stay")
                    .block(Block::bordered().title("quit?")),
                boxed,
            );
        }
        Overlay::ConfirmOverwrite => {
            let boxed = centred(area, 72, 4);
            frame.render_widget(Clear, boxed);
            frame.render_widget(
                Paragraph::new(
                    "the job file changed on disk since it was read\n\
                     y: overwrite it with the session's job  n: keep the file",
                )
                .block(Block::bordered().title("save over a changed file?")),
                boxed,
            );
        }
        Overlay::SaveAs { buffer } => {
            let boxed = centred(area, 64, 3);
            frame.render_widget(Clear, boxed);
            frame.render_widget(
                Paragraph::new(format!("{buffer}▏"))
                    .block(Block::bordered().title("save as (Enter saves, Esc cancels)")),
                boxed,
            );
        }
    }
}
