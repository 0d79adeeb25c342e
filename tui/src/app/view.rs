//! State → ratatui widgets.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style, Stylize};
use ratatui::text::Line;
use ratatui::widgets::{Block, Cell, Paragraph, Row, Table, TableState};
use trajgen::kinematics::description::JointKind;

use super::state::State;
use crate::eval::Evaluation;
use crate::text;

/// Width of the tool panel.
const TOOL_WIDTH: u16 = 24;

/// Width of one Jacobian cell (`-0.1234` with room).
const CELL_WIDTH: u16 = 9;

/// A limit for a table cell: the number, or a dash when the file gives none.
fn limit(v: Option<f64>) -> String {
    v.map_or_else(|| "—".to_string(), text::short)
}

/// `n` as a terminal height or width.
fn cells(n: usize) -> u16 {
    u16::try_from(n).unwrap_or(u16::MAX)
}

/// Draw the whole session: joints on top, tool pose and Jacobian below (side by side when the
/// terminal is wide enough), notice, key help at the bottom.
pub fn draw(frame: &mut Frame, state: &State, evaluation: &Evaluation) {
    draw_in(frame, frame.area(), state, evaluation);
}

/// [`draw`] into `area` of the frame.
pub fn draw_in(frame: &mut Frame, area: Rect, state: &State, evaluation: &Evaluation) {
    let m = evaluation.task_value.len();
    let n = state.joints.len();
    let jacobian_width = 2 + 6 + cells(n).saturating_mul(CELL_WIDTH + 1);
    let side_by_side = area.width >= TOOL_WIDTH + jacobian_width;
    let tool_height = 9;
    let jacobian_height = cells(m).saturating_add(3);
    let lower_height = if side_by_side {
        tool_height.max(jacobian_height)
    } else {
        tool_height + jacobian_height
    };
    let [joints, lower, notice, help] = Layout::vertical([
        Constraint::Length(cells(n).saturating_add(3)),
        Constraint::Length(lower_height),
        Constraint::Fill(1),
        Constraint::Length(1),
    ])
    .areas(area);
    let [tool, jacobian] = if side_by_side {
        Layout::horizontal([Constraint::Length(TOOL_WIDTH), Constraint::Fill(1)]).areas(lower)
    } else {
        Layout::vertical([Constraint::Length(tool_height), Constraint::Fill(1)]).areas(lower)
    };
    draw_joints(frame, joints, state);
    draw_tool(frame, tool, state, evaluation);
    draw_jacobian(frame, jacobian, evaluation);
    if let Some(message) = &state.notice {
        frame.render_widget(Paragraph::new(message.as_str()).fg(Color::Yellow), notice);
    }
    frame.render_widget(help_line(state), help);
}

fn draw_joints(frame: &mut Frame, area: Rect, state: &State) {
    // Column widths; the joint name takes what is left (fits 80 columns for short names).
    const W: [u16; 10] = [3, 6, 9, 7, 7, 6, 6, 6, 10, 6];
    let right = |s: &str, w: u16| Cell::from(format!("{s:>w$}", w = usize::from(w)));
    let header = Row::new([
        Cell::from("#"),
        Cell::from("joint"),
        Cell::from("kind"),
        right("lower", W[3]),
        right("upper", W[4]),
        right("vmax", W[5]),
        right("amax", W[6]),
        right("jmax", W[7]),
        right("value", W[8]),
        right("deg", W[9]),
    ])
    .style(Style::new().add_modifier(Modifier::BOLD));
    let rows = state
        .joints
        .iter()
        .zip(&state.q)
        .enumerate()
        .map(|(i, (j, &q))| {
            let [lo, hi] = j
                .limits
                .position
                .map_or([None, None], |[lo, hi]| [Some(lo), Some(hi)]);
            let degrees = match j.kind {
                JointKind::Revolute => format!("{:.1}", q.to_degrees()),
                JointKind::Prismatic => String::new(),
            };
            let q = if q == 0.0 { 0.0 } else { q };
            Row::new([
                Cell::from(format!("q{}", i + 1)),
                Cell::from(j.name.clone()),
                Cell::from(j.kind_name()),
                right(&limit(lo), W[3]),
                right(&limit(hi), W[4]),
                right(&limit(j.limits.velocity), W[5]),
                right(&limit(j.limits.acceleration), W[6]),
                right(&limit(j.limits.jerk), W[7]),
                right(&format!("{q:.6}"), W[8]),
                right(&degrees, W[9]),
            ])
        });
    let widths = W.iter().enumerate().map(|(i, &w)| {
        if i == 1 {
            Constraint::Min(w)
        } else {
            Constraint::Length(w)
        }
    });
    let title = format!(" {} — {} ", state.robot, state.source);
    let table = Table::new(rows, widths)
        .header(header)
        .block(Block::bordered().title(title))
        .row_highlight_style(Style::new().reversed())
        .highlight_symbol("▶ ");
    // A Cartesian jog selects a tool axis (in the tool panel), not a joint.
    let selected = (!state.cartesian).then_some(state.selected);
    let mut table_state = TableState::default().with_selected(selected);
    frame.render_stateful_widget(table, area, &mut table_state);
}

fn draw_tool(frame: &mut Frame, area: Rect, state: &State, e: &Evaluation) {
    let labels = ["x", "y", "z", "roll", "pitch", "yaw"];
    let values = e.position.iter().chain(&e.rpy);
    let mut lines: Vec<Line> = labels
        .iter()
        .zip(values)
        .enumerate()
        .map(|(i, (l, &v))| {
            let line = Line::from(format!("{l:<6}{}", text::num(v)));
            if state.cartesian && i == state.axis {
                line.reversed()
            } else {
                line
            }
        })
        .collect();
    lines.push(Line::from("m, rad; Rz·Ry·Rx").dim());
    frame.render_widget(
        Paragraph::new(lines).block(Block::bordered().title(" tool ")),
        area,
    );
}

fn draw_jacobian(frame: &mut Frame, area: Rect, e: &Evaluation) {
    let Some(jacobian) = &e.jacobian else {
        frame.render_widget(Block::bordered().title(" jacobian "), area);
        return;
    };
    let n = jacobian.first().map_or(0, Vec::len);
    let sigma = e
        .min_singular_value()
        .map_or_else(|| "—".to_string(), text::general);
    let title = format!(
        " jacobian {}×{n} · smallest singular value {sigma} ",
        jacobian.len()
    );
    let w = usize::from(CELL_WIDTH);
    let header = std::iter::once(Cell::from(""))
        .chain((1..=n).map(|i| Cell::from(format!("{:>w$}", format!("q{i}")))))
        .collect::<Row>()
        .style(Style::new().add_modifier(Modifier::BOLD));
    let rows = text::task_labels(jacobian.len())
        .into_iter()
        .zip(jacobian)
        .map(|(label, row)| {
            std::iter::once(Cell::from(label))
                .chain(
                    row.iter()
                        .map(|&v| Cell::from(format!("{:>w$.4}", if v == 0.0 { 0.0 } else { v }))),
                )
                .collect::<Row>()
        });
    let widths = std::iter::once(Constraint::Length(6))
        .chain((0..n).map(|_| Constraint::Length(CELL_WIDTH)));
    let table = Table::new(rows, widths)
        .header(header)
        .block(Block::bordered().title(title));
    frame.render_widget(table, area);
}

/// The key help at the bottom: short, or every key with `?`.
fn help_line(state: &State) -> Line<'static> {
    let step = state.step_size();
    let (what, unit) = if state.cartesian {
        ("tool axis", " m")
    } else {
        ("joint", "")
    };
    if state.help {
        Line::from(format!(
            "↑↓ {what} · ←→ move by {step}{unit} · [ ] step · r reset · ? less · q/Esc quit"
        ))
    } else {
        Line::from(format!("step {step}{unit} · ? keys · q quit")).dim()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::state::JointInfo;
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;
    use trajgen::JointLimits;
    use trajgen::kinematics::description::JointKind;

    #[test]
    fn draws_joints_tool_and_jacobian() {
        let joint = |name: &str| JointInfo {
            name: name.into(),
            kind: JointKind::Revolute,
            limits: JointLimits {
                position: Some([-1.0, 1.0]),
                ..JointLimits::default()
            },
        };
        let state = State::new(
            "two".into(),
            "two.toml".into(),
            vec![joint("base"), joint("elbow")],
            None,
        );
        let evaluation = Evaluation {
            position: [0.5, -0.25, 1.0],
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            rpy: [0.0; 3],
            task_value: vec![0.5, -0.25, 1.0],
            jacobian: Some(vec![vec![1.0, 0.0], vec![0.0, 2.0], vec![0.0, 0.0]]),
            geometric_jacobian: vec![vec![0.0; 2]; 6],
            hessian: None,
            third: None,
        };
        let Ok(mut terminal) = Terminal::new(TestBackend::new(100, 24));
        let drawn = terminal.draw(|f| draw(f, &state, &evaluation));
        assert!(drawn.is_ok());
        let buffer = terminal.backend().buffer();
        let screen: String = buffer.content().iter().map(|c| c.symbol()).collect();
        for needle in [
            "two — two.toml",
            "base",
            "elbow",
            "revolute",
            "-0.250000",
            "smallest singular value 1.000000",
            "-0.2500",
            "q quit",
        ] {
            assert!(screen.contains(needle), "{needle:?} not on screen");
        }
    }
}
