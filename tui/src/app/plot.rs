//! The plots of the interactive session: widgets as pure functions of a [`PlanView`], with no
//! state of their own.
//!
//! * [`profile_chart`]: one quantity over time, one series per joint, the ± limits dotted, the
//!   time cursor as a vertical line;
//! * [`path_canvas`]: the tool path from the top (x–y) or the side (x–z), the waypoints, the
//!   blend spheres and the tool at the cursor, on equal scales;
//! * [`margins`]: per joint and task axis, how close the motion came to each limit;
//! * [`status_line`]: the one-line summary, or the progress of a plan running;
//! * [`render_dashboard`]: all of them laid out in one area (what the benchmark renders).
//!
//! Colours read on dark and light backgrounds alike: text keeps the terminal's default
//! colours, series use [`PALETTE`]; whatever colour says (a violation) a symbol says too, so
//! the screen reads under `NO_COLOR`. Every widget renders into any area, down to 0 × 0.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Circle, Context, Line as CanvasLine, Points, Rectangle};
use ratatui::widgets::{Axis, Block, Chart, Dataset, GraphType, Paragraph, Widget};
use trajgen::plan::{Progress, Stage};

use super::worker::PlanView;

/// Series colours, in joint order (repeated beyond six joints).
pub const PALETTE: [Color; 6] = [
    Color::Cyan,
    Color::Magenta,
    Color::Yellow,
    Color::Green,
    Color::Blue,
    Color::Red,
];

/// Under `NO_COLOR`, the series are told apart by their marks instead: in joint order (repeated
/// beyond six joints), each with the glyph the legend shows before the joint's name.
pub const MONOCHROME: [(Marker, &str); 6] = [
    (Marker::Braille, "⠒"),
    (Marker::Dot, "•"),
    (Marker::Bar, "▄"),
    (Marker::Block, "█"),
    (Marker::HalfBlock, "▀"),
    (Marker::Quadrant, "▚"),
];

/// Whether the terminal is asked for no colours (`NO_COLOR` set and not empty, see
/// no-color.org): the series get [`MONOCHROME`] marks.
pub fn no_color() -> bool {
    std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty())
}

/// Colour of a violated limit (always shown with [`VIOLATION`] too).
const ALARM: Color = Color::Red;

/// The symbol of a violated limit.
pub const VIOLATION: &str = "!";

/// The symbol of the binding limit of a joint or axis (its largest ratio).
pub const BINDING: &str = "*";

/// Points of a dotted limit line across a chart (sparse enough to stay dotted in a narrow
/// chart, dense enough to read as a line in a wide one).
const DASH_POINTS: usize = 31;

/// The colour of series `i`.
pub fn series_color(i: usize) -> Color {
    PALETTE[i % PALETTE.len()]
}

/// What a [`profile_chart`] shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// Joint positions.
    Position,
    /// Joint velocities.
    Velocity,
    /// Joint accelerations.
    Acceleration,
    /// Joint jerks.
    Jerk,
    /// The tool speed `|ẋyz|`.
    TaskSpeed,
    /// A path-constrained plan: `ṡ(s)` of the motion under the maximum velocity curve, with the
    /// acceleration-limited optimum.
    PathSpeed,
}

impl Quantity {
    /// Every quantity, in the order of the UI's selector.
    pub const ALL: [Quantity; 6] = [
        Quantity::Position,
        Quantity::Velocity,
        Quantity::Acceleration,
        Quantity::Jerk,
        Quantity::TaskSpeed,
        Quantity::PathSpeed,
    ];

    /// The chart's title.
    pub fn title(self) -> &'static str {
        match self {
            Quantity::Position => "joint position",
            Quantity::Velocity => "joint velocity",
            Quantity::Acceleration => "joint acceleration",
            Quantity::Jerk => "joint jerk",
            Quantity::TaskSpeed => "tool speed |xyz'|",
            Quantity::PathSpeed => "path speed s'(s)",
        }
    }

    /// The time derivative of the joint quantities (0 position … 3 jerk).
    fn order(self) -> Option<usize> {
        match self {
            Quantity::Position => Some(0),
            Quantity::Velocity => Some(1),
            Quantity::Acceleration => Some(2),
            Quantity::Jerk => Some(3),
            Quantity::TaskSpeed | Quantity::PathSpeed => None,
        }
    }
}

/// A number for an axis label: short, in the precision its size needs.
fn label(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".to_string()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.1e}")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 1.0 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    }
}

/// `[lo, hi]` of the finite values, or `None`.
fn range(values: impl Iterator<Item = f64>) -> Option<[f64; 2]> {
    values.filter(|v| v.is_finite()).fold(None, |r, v| match r {
        None => Some([v, v]),
        Some([lo, hi]) => Some([lo.min(v), hi.max(v)]),
    })
}

/// `r` widened by 5 % on each side, never empty.
fn padded(r: Option<[f64; 2]>) -> [f64; 2] {
    match r {
        None => [-1.0, 1.0],
        Some([lo, hi]) => {
            let span = hi - lo;
            if span > 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
                [lo - 0.05 * span, hi + 0.05 * span]
            } else {
                let d = (0.1 * lo.abs()).max(1e-9);
                [lo - d, hi + d]
            }
        }
    }
}

/// Three labels: the ends and the middle (a middle within rounding of 0 is 0).
fn labels(bounds: [f64; 2]) -> Vec<Line<'static>> {
    let mut mid = 0.5 * (bounds[0] + bounds[1]);
    if mid.abs() <= 1e-9 * (bounds[1] - bounds[0]).abs() {
        mid = 0.0;
    }
    [bounds[0], mid, bounds[1]]
        .iter()
        .map(|&v| Line::from(label(v)))
        .collect()
}

/// The unit of the joint quantities: `rad`, `m`, or `rad|m` for a mix.
fn joint_unit(view: &PlanView) -> &'static str {
    let revolute = view.joint_units.contains(&"rad");
    let prismatic = view.joint_units.contains(&"m");
    match (revolute, prismatic) {
        (true, true) => "rad|m",
        (false, true) => "m",
        _ => "rad",
    }
}

/// A dotted horizontal line at `y` over `x ∈ [x0, x1]` (points for a scatter dataset).
fn dashed(x0: f64, x1: f64, y: f64) -> Vec<(f64, f64)> {
    (0..DASH_POINTS)
        .map(|i| (x0 + (x1 - x0) * i as f64 / (DASH_POINTS - 1) as f64, y))
        .collect()
}

/// A named series of a chart: name, colour, points.
type Curve<'a> = (String, Color, &'a [(f64, f64)]);

/// A chart of `quantity` of `view`, with the time `cursor` (s) as a vertical line.
///
/// Ratatui's datasets borrow their points, so the lines the chart adds to the view's series —
/// the dotted ± limits and the cursor — are written into `limit_lines`, which the caller keeps
/// for as long as the chart (cleared first; one `Vec` per chart drawn in a frame, reusable
/// across frames). One series per joint in [`PALETTE`] order (Braille lines, named in the
/// legend), each joint's limits dotted in its colour (a limit shared by several joints in the
/// default colour, once); the y range covers the series and the ± limits (for positions the
/// series only: a range limit far away would flatten the motion). [`Quantity::PathSpeed`]
/// plots over `s` instead of time, the cursor at the motion's `s` at that time; a view without
/// such curves (not a `pcm` plan) gives an empty chart saying so. `monochrome` (under
/// `NO_COLOR`, [`no_color`]): each series is drawn with its [`MONOCHROME`] mark, named in the
/// legend with it. `window` (a zoom on the time axis): the part of the motion shown, the y
/// range fitted to the samples inside it.
pub fn profile_chart<'a>(
    view: &'a PlanView,
    quantity: Quantity,
    cursor: Option<f64>,
    limit_lines: &'a mut Vec<Vec<(f64, f64)>>,
    monochrome: bool,
    window: Option<[f64; 2]>,
) -> Chart<'a> {
    limit_lines.clear();
    let mut title = quantity.title().to_string();
    // The series: (name, colour, points).
    let mut curves: Vec<Curve<'a>> = Vec::new();
    // The overlay lines: colour and whether the line is the cursor (a line, not dashes).
    let mut overlay: Vec<(Color, GraphType)> = Vec::new();
    let x_bounds;
    let x_title;
    let y_title;
    let mut y_values: Vec<f64> = Vec::new();
    match quantity {
        Quantity::PathSpeed => {
            x_bounds = [0.0, 1.0];
            x_title = "s".to_string();
            y_title = "1/s".to_string();
            match &view.pcm {
                Some(p) => {
                    curves.push(("max velocity".into(), Color::Red, &p.max_velocity));
                    curves.push(("accel-limited".into(), Color::Cyan, &p.limited));
                    curves.push(("motion".into(), Color::Magenta, &p.motion));
                    // The maximum velocity curve may be far above the motion where the path is
                    // easy: the range follows the acceleration-limited motion and the motion.
                    let top = p
                        .limited
                        .iter()
                        .chain(&p.motion)
                        .map(|v| v.1)
                        .filter(|v| v.is_finite())
                        .fold(0.0f64, f64::max);
                    y_values.extend([0.0, 1.3 * top]);
                    if let Some(t) = cursor {
                        let k = view.index_at(t);
                        if let Some(&(s, _)) = p.motion.get(k) {
                            let [lo, hi] = padded(range(y_values.iter().copied()));
                            limit_lines.push(vec![(s, lo), (s, hi)]);
                            overlay.push((Color::Reset, GraphType::Line));
                        }
                    }
                }
                None => title.push_str(" — not a path-constrained plan"),
            }
        }
        _ => {
            let duration = if view.duration > 0.0 && view.duration.is_finite() {
                view.duration
            } else {
                1.0
            };
            x_bounds = window
                .filter(|[a, b]| a.is_finite() && b > a)
                .unwrap_or([0.0, duration]);
            x_title = "t s".to_string();
            let data: Vec<&'a Vec<(f64, f64)>> = match quantity.order() {
                Some(0) => view.series.q.iter().collect(),
                Some(1) => view.series.qd.iter().collect(),
                Some(2) => view.series.qdd.iter().collect(),
                Some(3) => view.series.qddd.iter().collect(),
                _ => vec![&view.series.speed],
            };
            y_title = match quantity {
                Quantity::TaskSpeed => "m/s".to_string(),
                Quantity::Position => joint_unit(view).to_string(),
                Quantity::Velocity => format!("{}/s", joint_unit(view)),
                Quantity::Acceleration => format!("{}/s²", joint_unit(view)),
                _ => format!("{}/s³", joint_unit(view)),
            };
            for (j, d) in data.iter().enumerate() {
                let name = match quantity {
                    Quantity::TaskSpeed => "|xyz'|".to_string(),
                    _ => view.joint_names.get(j).cloned().unwrap_or_default(),
                };
                curves.push((name, series_color(j), d.as_slice()));
                let inside = |p: &&(f64, f64)| p.0 >= x_bounds[0] && p.0 <= x_bounds[1];
                y_values.extend(d.iter().filter(inside).map(|p| p.1));
            }
            if view.series.is_empty() {
                title.push_str(" — no samples");
            }
            // The limits, each distinct value once: (value, colour).
            let mut limits: Vec<(f64, Color)> = Vec::new();
            let mut add = |value: f64, color: Color| {
                if !value.is_finite() {
                    return;
                }
                match limits
                    .iter_mut()
                    .find(|(v, _)| (v - value).abs() <= 1e-12 * value.abs().max(1e-300))
                {
                    Some(existing) => existing.1 = Color::Reset,
                    None => limits.push((value, color)),
                }
            };
            match quantity.order() {
                Some(0) => {
                    for (j, p) in view.position_limits.iter().enumerate() {
                        if let Some([lo, hi]) = p {
                            add(*lo, series_color(j));
                            add(*hi, series_color(j));
                        }
                    }
                }
                Some(order) => {
                    for (j, l) in view.joint_limits.iter().enumerate() {
                        if let Some(v) = l[order - 1] {
                            add(v, series_color(j));
                            add(-v, series_color(j));
                        }
                    }
                }
                None => {
                    if let Some(v) = view.speed_limit {
                        add(v, Color::Reset);
                    }
                }
            }
            if quantity != Quantity::Position {
                y_values.extend(limits.iter().map(|l| l.0));
            }
            for (value, color) in limits {
                limit_lines.push(dashed(x_bounds[0], x_bounds[1], value));
                overlay.push((color, GraphType::Scatter));
            }
            if let Some(t) = cursor.filter(|t| t.is_finite()) {
                let [lo, hi] = padded(range(y_values.iter().copied()));
                let t = t.clamp(x_bounds[0], x_bounds[1]);
                limit_lines.push(vec![(t, lo), (t, hi)]);
                overlay.push((Color::Reset, GraphType::Line));
            }
        }
    }
    let y_bounds = padded(range(y_values.into_iter()));
    let lines: &'a Vec<Vec<(f64, f64)>> = limit_lines;
    let mut datasets: Vec<Dataset<'a>> = curves
        .into_iter()
        .enumerate()
        .map(|(i, (name, color, data))| {
            let (marker, name) = if monochrome {
                let (marker, glyph) = MONOCHROME[i % MONOCHROME.len()];
                (marker, format!("{glyph} {name}"))
            } else {
                (Marker::Braille, name)
            };
            Dataset::default()
                .name(name)
                .marker(marker)
                .graph_type(GraphType::Line)
                .style(Style::default().fg(color))
                .data(data)
        })
        .collect();
    datasets.extend(lines.iter().zip(overlay).map(|(data, (color, kind))| {
        let style = match color {
            Color::Reset => Style::default(),
            c => Style::default().fg(c),
        };
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(kind)
            .style(style)
            .data(data)
    }));
    Chart::new(datasets)
        .block(Block::bordered().title(title))
        // The legend names the joints' colours (a 6-axis arm's six rows too); hidden only where
        // it would cover most of the plot.
        .hidden_legend_constraints((Constraint::Ratio(1, 3), Constraint::Ratio(2, 3)))
        .x_axis(
            Axis::default()
                .title(x_title)
                .bounds(x_bounds)
                .labels(labels(x_bounds)),
        )
        .y_axis(
            Axis::default()
                .title(y_title)
                .bounds(y_bounds)
                .labels(labels(y_bounds)),
        )
}

/// The world bounds of a path plot of `points` in an area of `cols × rows` cells, equal scales:
/// a cell is taken as twice as tall as it is wide (so a Braille dot is square).
fn equal_bounds(
    points: &[(f64, f64)],
    pad: &[(f64, f64, f64)],
    cols: u16,
    rows: u16,
) -> [[f64; 2]; 2] {
    let xs = range(
        points
            .iter()
            .map(|p| p.0)
            .chain(pad.iter().flat_map(|&(x, _, r)| [x - r, x + r])),
    );
    let ys = range(
        points
            .iter()
            .map(|p| p.1)
            .chain(pad.iter().flat_map(|&(_, y, r)| [y - r, y + r])),
    );
    let [x0, x1] = xs.unwrap_or([-1.0, 1.0]);
    let [y0, y1] = ys.unwrap_or([-1.0, 1.0]);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let mut hw = 0.5 * (x1 - x0) * 1.08;
    let mut hh = 0.5 * (y1 - y0) * 1.08;
    let floor = 1e-3f64.max(1e-3 * hw.max(hh));
    hw = hw.max(floor);
    hh = hh.max(floor);
    let width = f64::from(cols.max(1));
    let height = 2.0 * f64::from(rows.max(1));
    // World units per physical unit: the larger of the two, for both axes.
    let scale = (2.0 * hw / width).max(2.0 * hh / height);
    hw = 0.5 * scale * width;
    hh = 0.5 * scale * height;
    [[cx - hw, cx + hw], [cy - hh, cy + hh]]
}

/// The tool path of `view` in the plane x–y (`top`) or x–z, to be rendered into `area` (its
/// size sets the equal scaling; the block's borders are taken into account): the path as a
/// line, the waypoints as small squares, each blend sphere as its circle in the plane, and the
/// tool at the `cursor` time as `●`; the span of each axis in m under the view.
pub fn path_canvas(
    view: &PlanView,
    top: bool,
    cursor: Option<f64>,
    area: Rect,
) -> Canvas<'_, impl Fn(&mut Context<'_>) + '_> {
    let axis = if top { 1 } else { 2 };
    let project = move |p: &[f64; 3]| (p[0], p[axis]);
    let path: Vec<(f64, f64)> = view.series.xyz.iter().map(project).collect();
    let spheres: Vec<(f64, f64, f64)> = view
        .waypoints
        .iter()
        .enumerate()
        .map(|(i, w)| {
            let (x, y) = project(w);
            (x, y, view.blends.get(i).copied().unwrap_or(0.0).max(0.0))
        })
        .collect();
    let inner = Block::bordered().inner(area);
    let [xb, yb] = equal_bounds(&path, &spheres, inner.width, inner.height);
    // The axes: what each spans, in m, under the view (the scales are equal).
    let vertical = if top { "y" } else { "z" };
    let block = Block::bordered()
        .title(if top { "top x–y m" } else { "side x–z m" })
        .title_bottom(format!(
            "x {} … {} m, {vertical} {} … {} m",
            label(xb[0]),
            label(xb[1]),
            label(yb[0]),
            label(yb[1])
        ));
    // One Braille dot in world units, for the waypoint squares.
    let dot = (xb[1] - xb[0]) / (2.0 * f64::from(inner.width.max(1)));
    let tool = cursor
        .filter(|_| !path.is_empty())
        .map(|t| path[view.index_at(t).min(path.len() - 1)]);
    Canvas::default()
        .block(block)
        .marker(Marker::Braille)
        .x_bounds(xb)
        .y_bounds(yb)
        .paint(move |ctx| {
            for &(x, y, r) in &spheres {
                if r > 0.0 {
                    ctx.draw(&Circle::new(x, y, r, Color::Magenta));
                }
            }
            for w in path.windows(2) {
                ctx.draw(&CanvasLine::new(
                    w[0].0,
                    w[0].1,
                    w[1].0,
                    w[1].1,
                    Color::Cyan,
                ));
            }
            if path.len() == 1 {
                ctx.draw(&Points::new(&path, Color::Cyan));
            }
            ctx.layer();
            for &(x, y, _) in &spheres {
                ctx.draw(&Rectangle::new(
                    x - dot,
                    y - dot,
                    2.0 * dot,
                    2.0 * dot,
                    Color::Yellow,
                ));
            }
            if let Some((x, y)) = tool {
                ctx.print(
                    x,
                    y,
                    Span::styled("●", Style::default().add_modifier(Modifier::BOLD)),
                );
            }
        })
}

/// The margins of a view: see [`margins`].
#[derive(Debug, Clone, Copy)]
pub struct Margins<'a> {
    view: &'a PlanView,
    title: &'static str,
    selected: Option<usize>,
}

/// Per joint and task axis, one row: bars of peak / limit for velocity, acceleration and jerk
/// (the bar's width is 0 … 1, `│` marks 1.0), the ratio, [`BINDING`] on the largest ratio,
/// [`VIOLATION`] (and red) on a ratio over its limit, and the time of the binding order's worst
/// sample. Rows beyond the area's height are cut; narrow areas drop the bars first.
pub fn margins(view: &PlanView) -> Margins<'_> {
    Margins {
        view,
        title: "margins: peak / limit",
        selected: None,
    }
}

impl<'a> Margins<'a> {
    /// The margins of a motion that is no longer the job's (its re-plan failed), titled so.
    pub fn of_last_good(self) -> Margins<'a> {
        Margins {
            title: "margins of the last good motion (its re-plan failed)",
            ..self
        }
    }
}

/// Eighths of a cell, for bars.
const EIGHTHS: [&str; 8] = [" ", "▏", "▎", "▍", "▌", "▋", "▊", "▉"];

/// A bar of `width` cells for `ratio` (0 … 1 of the width).
fn bar(ratio: f64, width: usize) -> String {
    let eighths = ((ratio.clamp(0.0, 1.0) * (width * 8) as f64).round()) as usize;
    let full = eighths / 8;
    let mut s = "█".repeat(full.min(width));
    if full < width {
        s.push_str(EIGHTHS[eighths % 8]);
        s.push_str(&" ".repeat(width - full - 1));
    }
    s
}

/// A ratio in five characters.
fn ratio_text(r: f64) -> String {
    if r.is_nan() {
        "  NaN".to_string()
    } else if r < 10.0 {
        format!("{r:>5.3}")
    } else if r < 100.0 {
        format!("{r:>5.2}")
    } else if r < 99_999.5 {
        format!("{r:>5.0}")
    } else {
        "≫1e5 ".to_string()
    }
}

impl Margins<'_> {
    /// Row `row` selected (`m` `M`): shown reversed, and the rows scrolled to keep it in
    /// sight.
    #[must_use]
    pub fn selected(mut self, row: Option<usize>) -> Self {
        self.selected = row;
        self
    }

    /// The rows for an area `width` cells wide.
    fn lines(&self, width: u16) -> Vec<Line<'static>> {
        let view = self.view;
        let tolerance = trajgen::check::CheckOptions::default().ratio_tolerance;
        let name_width = view
            .margins
            .iter()
            .map(|m| m.name.chars().count())
            .max()
            .unwrap_or(4)
            .clamp(4, 8);
        // The name and its flag; per order a space, the bar and its 1.0 mark, the ratio (5)
        // and its flag; the worst time (" t 12.345 s").
        let fixed = name_width + 1 + 3 * (1 + 1 + 5 + 1) + 11;
        let bar_width = (usize::from(width).saturating_sub(fixed) / 3).min(30);
        let order_width = 1 + bar_width + usize::from(bar_width > 0) + 5 + 1;
        let cell = |text: &str, w: usize| format!("{text:<w$}");
        let mut header = vec![Span::raw(cell("axis", name_width + 1))];
        for what in ["velocity", "acceleration", "jerk"] {
            let what: String = what.chars().take(order_width - 1).collect();
            header.push(Span::raw(format!(" {}", cell(&what, order_width - 1))));
        }
        header.push(Span::raw(" worst"));
        let mut lines =
            vec![Line::from(header).style(Style::default().add_modifier(Modifier::DIM))];
        if !view.checked {
            lines.push(Line::from("checking the motion…"));
        } else if view.margins.is_empty() {
            lines.push(Line::from("no limits checked"));
        }
        for (row, m) in view.margins.iter().enumerate() {
            let mut spans = Vec::new();
            let name: String = m.name.chars().take(name_width).collect();
            let mut name_style = if m.violated {
                Style::default().fg(ALARM).add_modifier(Modifier::BOLD)
            } else {
                Style::default()
            };
            if self.selected == Some(row) {
                name_style = name_style.add_modifier(Modifier::REVERSED);
            }
            let flag = if m.violated { VIOLATION } else { "" };
            spans.push(Span::styled(
                cell(&format!("{name}{flag}"), name_width + 1),
                name_style,
            ));
            for (k, ratio) in m.ratio.iter().enumerate() {
                spans.push(Span::raw(" "));
                let binding = m.binding == Some(k);
                match ratio {
                    Some(r) => {
                        let over = r.is_nan() || *r > 1.0 + tolerance;
                        let style = if over {
                            Style::default().fg(ALARM).add_modifier(Modifier::BOLD)
                        } else if binding {
                            Style::default()
                                .fg(Color::Yellow)
                                .add_modifier(Modifier::BOLD)
                        } else {
                            Style::default().fg(Color::Cyan)
                        };
                        if bar_width > 0 {
                            spans.push(Span::styled(bar(*r, bar_width), style));
                            spans.push(Span::raw("│"));
                        }
                        spans.push(Span::styled(ratio_text(*r), style));
                        let flag = if over {
                            VIOLATION
                        } else if binding {
                            BINDING
                        } else {
                            " "
                        };
                        spans.push(Span::styled(flag, style));
                    }
                    None => {
                        if bar_width > 0 {
                            spans.push(Span::raw(" ".repeat(bar_width)));
                            spans.push(Span::raw("│"));
                        }
                        spans.push(Span::raw(format!("{:>5} ", "—")));
                    }
                }
            }
            if let Some(t) = m.worst_time {
                spans.push(Span::raw(format!(" t {t:.3} s")));
            }
            lines.push(Line::from(spans));
        }
        lines
    }
}

impl Widget for Margins<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let block = Block::bordered().title(self.title);
        let inner = block.inner(area);
        // The selected row (after the header) in sight.
        let scroll = self.selected.map_or(0, |row| {
            let line = u16::try_from(row + 2).unwrap_or(u16::MAX);
            line.saturating_sub(inner.height)
        });
        Paragraph::new(self.lines(inner.width))
            .block(block)
            .scroll((scroll, 0))
            .render(area, buf);
    }
}

/// The overall fraction of a plan done, in percent: planning is the first half, verifying the
/// second.
fn percent(p: Progress) -> f64 {
    let f = if p.fraction.is_finite() {
        p.fraction.clamp(0.0, 1.0)
    } else {
        0.0
    };
    match p.stage {
        Stage::Planning | Stage::Optimising | Stage::Genetic | Stage::NelderMead => 50.0 * f,
        Stage::Verifying => 50.0 + 50.0 * f,
        _ => 100.0 * f,
    }
}

/// The status line: planner, motion time, compute time (`clock_ms` instead of the view's own,
/// so snapshots are deterministic), feasible or not ([`VIOLATION`] too; `checking…` for the
/// motion before its verification), the path-constrained
/// acceleration-limited estimate, the number of notes; `planning… 40 %` first while a plan runs.
pub fn status_line(
    view: Option<&PlanView>,
    busy: Option<Progress>,
    clock_ms: Option<f64>,
) -> Line<'static> {
    let sep = || Span::styled(" │ ", Style::default().add_modifier(Modifier::DIM));
    let mut spans: Vec<Span<'static>> = Vec::new();
    if let Some(p) = busy {
        let text = match (p.stage, p.best) {
            // The optimiser: its program count and the motion time reached so far.
            (Stage::Optimising, Some(best)) => format!(
                "optimising… program {:.0}, {best:.4} s",
                // The fraction is the program count over the optimiser's most programs.
                (p.fraction * trajgen::pcm::OptimalSettings::default().max_iterations as f64)
                    .round()
            ),
            // The thesis's method: its stage, how far through it, the best time so far.
            (Stage::Genetic, best) | (Stage::NelderMead, best) => {
                let stage = if p.stage == Stage::Genetic {
                    "genetic search"
                } else {
                    "Nelder–Mead"
                };
                let best = best.map_or_else(
                    || "no feasible candidate yet".to_string(),
                    |b| format!("{b:.4} s"),
                );
                format!(
                    "{stage}… {:.0} %, {best}",
                    100.0 * p.fraction.clamp(0.0, 1.0)
                )
            }
            _ => format!("planning… {:.0} %", percent(p)),
        };
        spans.push(Span::styled(
            text,
            Style::default().add_modifier(Modifier::BOLD),
        ));
    }
    match view {
        Some(v) => {
            if !spans.is_empty() {
                spans.push(sep());
            }
            spans.push(Span::raw(v.planner.clone()));
            spans.push(sep());
            spans.push(Span::raw(format!("{:.4} s", v.duration)));
            if let Some(rate) = v.preview {
                spans.push(Span::raw(format!(" (preview at {rate:.0} Hz)")));
            }
            spans.push(sep());
            spans.push(Span::raw(format!(
                "computed in {:.1} ms",
                clock_ms.unwrap_or(v.compute_ms)
            )));
            spans.push(sep());
            if !v.checked {
                spans.push(Span::styled(
                    "checking…",
                    Style::default().add_modifier(Modifier::BOLD),
                ));
            } else if v.feasible {
                spans.push(Span::styled("feasible", Style::default().fg(Color::Green)));
            } else {
                spans.push(Span::styled(
                    format!("{VIOLATION} infeasible"),
                    Style::default().fg(ALARM).add_modifier(Modifier::BOLD),
                ));
            }
            if let Some(p) = &v.pcm {
                spans.push(sep());
                spans.push(Span::raw(format!("estimate {:.4} s", p.estimate)));
            }
            spans.push(sep());
            let n = v.notes.len();
            spans.push(Span::raw(format!(
                "{n} note{}",
                if n == 1 { "" } else { "s" }
            )));
        }
        None if spans.is_empty() => spans.push(Span::raw("no plan")),
        None => {}
    }
    Line::from(spans)
}

/// Everything in `area`: the status line at the bottom over the whole width, the margins
/// above it (one row per joint and task axis, at most a third of the height); above them on
/// the left four charts (position, velocity, acceleration, jerk — a `pcm` plan shows the path
/// speed instead of the position), on the right the top view of the path.
pub fn render_dashboard(
    view: &PlanView,
    cursor: Option<f64>,
    busy: Option<Progress>,
    clock_ms: Option<f64>,
    area: Rect,
    buf: &mut Buffer,
) {
    let monochrome = no_color();
    let rows = u16::try_from(view.margins.len().max(1) + 3).unwrap_or(u16::MAX);
    let [main, table, status] = Layout::vertical([
        Constraint::Fill(1),
        Constraint::Length(rows.min(area.height / 3)),
        Constraint::Length(1),
    ])
    .areas(area);
    status_line(Some(view), busy, clock_ms).render(status, buf);
    margins(view).render(table, buf);
    let [charts, path] =
        Layout::horizontal([Constraint::Percentage(62), Constraint::Fill(1)]).areas(main);
    let [upper, lower] = Layout::vertical([Constraint::Fill(1); 2]).areas(charts);
    let [c0, c1] = Layout::horizontal([Constraint::Fill(1); 2]).areas(upper);
    let [c2, c3] = Layout::horizontal([Constraint::Fill(1); 2]).areas(lower);
    let first = if view.pcm.is_some() {
        Quantity::PathSpeed
    } else {
        Quantity::Position
    };
    let quantities = [
        first,
        Quantity::Velocity,
        Quantity::Acceleration,
        Quantity::Jerk,
    ];
    let mut scratch: [Vec<Vec<(f64, f64)>>; 4] = Default::default();
    for ((q, a), lines) in quantities
        .iter()
        .zip([c0, c1, c2, c3])
        .zip(scratch.iter_mut())
    {
        profile_chart(view, *q, cursor, lines, monochrome, None).render(a, buf);
    }
    path_canvas(view, true, cursor, path).render(path, buf);
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use ratatui::Terminal;
    use ratatui::backend::TestBackend;
    use trajgen::io::job::Job;
    use trajgen::plan::{PlanOptions, plan};

    use super::*;
    use crate::app::worker::{Margin, PlanView};

    fn view(rel: &str) -> PlanView {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(rel);
        let (job, robot) = match Job::load(&path) {
            Ok(x) => x,
            Err(e) => panic!("{e}"),
        };
        let planned = match plan(&job, &robot, &PlanOptions::default()) {
            Ok(p) => p,
            Err(e) => panic!("{e}"),
        };
        PlanView::from_plan(&planned, &job, &robot, 400)
    }

    /// A view over its limits: joint 2's acceleration at 1.25 of its limit.
    fn violated() -> PlanView {
        let mut v = view("robots/jobs/multi-waypoint.toml");
        v.feasible = false;
        v.verdict = "infeasible: 1 violation group(s)".to_string();
        v.margins = vec![
            Margin {
                name: "q1".to_string(),
                ratio: [Some(0.5), Some(0.9), Some(0.2)],
                binding: Some(1),
                worst_time: Some(1.25),
                violated: false,
            },
            Margin {
                name: "q2".to_string(),
                ratio: [Some(0.7), Some(1.25), None],
                binding: Some(1),
                worst_time: Some(2.5),
                violated: true,
            },
        ];
        v
    }

    fn text(buf: &Buffer) -> Vec<String> {
        let area = buf.area;
        (area.top()..area.bottom())
            .map(|y| {
                (area.left()..area.right())
                    .map(|x| buf[(x, y)].symbol().to_string())
                    .collect()
            })
            .collect()
    }

    /// Every widget of `view` into a `width × height` buffer.
    fn render_all(view: &PlanView, width: u16, height: u16) {
        let area = Rect::new(0, 0, width, height);
        let mut buf = Buffer::empty(area);
        let cursor = Some(0.3 * view.duration);
        for q in Quantity::ALL {
            for c in [None, cursor, Some(-1.0), Some(f64::NAN), Some(1e9)] {
                let mut lines = Vec::new();
                profile_chart(view, q, c, &mut lines, false, None).render(area, &mut buf);
            }
        }
        for top in [true, false] {
            path_canvas(view, top, cursor, area).render(area, &mut buf);
            path_canvas(view, top, None, area).render(area, &mut buf);
        }
        margins(view).render(area, &mut buf);
        status_line(Some(view), None, Some(1.0)).render(area, &mut buf);
        let busy = Progress {
            stage: Stage::Verifying,
            fraction: 0.5,
            best: None,
        };
        status_line(None, Some(busy), None).render(area, &mut buf);
        render_dashboard(view, cursor, Some(busy), None, area, &mut buf);
        render_dashboard(view, None, None, None, area, &mut buf);
    }

    #[test]
    fn every_widget_renders_into_every_size() {
        let views = [
            PlanView::default(),
            view("robots/jobs/multi-waypoint.toml"),
            view("robots/jobs/scorbot-helix.toml"),
            view("robots/jobs/scorbot-joint-ptp.toml"),
            violated(),
        ];
        let mut sizes = vec![
            (0, 0),
            (0, 7),
            (7, 0),
            (20, 5),
            (40, 12),
            (80, 24),
            (120, 40),
        ];
        sizes.extend((1..=22).flat_map(|w| (1..=7).map(move |h| (w, h))));
        sizes.push((200, 60));
        for v in &views {
            for &(w, h) in &sizes {
                render_all(v, w, h);
            }
        }
    }

    #[test]
    fn the_dashboard_renders_through_a_terminal() {
        let v = view("robots/jobs/scorbot-helix.toml");
        let mut terminal = match Terminal::new(TestBackend::new(120, 40)) {
            Ok(t) => t,
            Err(e) => panic!("{e}"),
        };
        let drawn = terminal.draw(|frame| {
            let area = frame.area();
            render_dashboard(&v, Some(1.0), None, Some(2.0), area, frame.buffer_mut());
        });
        assert!(drawn.is_ok());
        let lines = text(terminal.backend().buffer());
        let all = lines.join("\n");
        for title in [
            "path speed",
            "joint velocity",
            "joint acceleration",
            "joint jerk",
        ] {
            assert!(all.contains(title), "{title}\n{all}");
        }
        assert!(all.contains("top x–y m"), "{all}");
        assert!(all.contains("margins: peak / limit"), "{all}");
        assert!(
            lines[39].starts_with(
                "pcm │ 4.8212 s │ computed in 2.0 ms │ feasible │ estimate 4.6096 s │ 1 note"
            ),
            "{}",
            lines[39]
        );
        // Braille series were drawn.
        assert!(all.chars().any(|c| ('\u{2801}'..='\u{28ff}').contains(&c)));
    }

    #[test]
    fn a_violation_shows_its_symbol_and_colour() {
        let v = violated();
        let area = Rect::new(0, 0, 90, 6);
        let mut buf = Buffer::empty(area);
        margins(&v).render(area, &mut buf);
        let lines = text(&buf);
        let q2 = lines.iter().position(|l| l.contains("q2")).unwrap_or(0);
        assert!(q2 > 0, "{lines:?}");
        assert!(lines[q2].contains("q2!"), "{}", lines[q2]);
        assert!(lines[q2].contains("1.250!"), "{}", lines[q2]);
        assert!(lines[q2].contains("t 2.500 s"), "{}", lines[q2]);
        // The binding acceleration of q1 is marked, its other orders are not.
        let q1 = lines.iter().position(|l| l.contains("q1")).unwrap_or(0);
        assert!(lines[q1].contains("0.900*"), "{}", lines[q1]);
        assert!(!lines[q1].contains("0.500*"), "{}", lines[q1]);
        assert!(!lines[q1].contains('!'), "{}", lines[q1]);
        // Red where it is violated.
        let x = lines[q2].chars().position(|c| c == '!').unwrap_or(0);
        assert_eq!(buf[(x as u16, q2 as u16)].fg, ALARM);
        // The unlimited jerk of q2 is a dash; bars fill to 1.0 at most.
        assert!(lines[q2].contains('—'), "{}", lines[q2]);
        // Narrow: the numbers and the symbols stay, the bars go.
        let area = Rect::new(0, 0, 40, 6);
        let mut buf = Buffer::empty(area);
        margins(&v).render(area, &mut buf);
        let lines = text(&buf);
        assert!(lines.iter().any(|l| l.contains("q2!")), "{lines:?}");
        assert!(!lines.join("").contains('█'), "{lines:?}");
        let line = status_line(Some(&v), None, Some(3.0));
        let s: String = line.spans.iter().map(|s| s.content.as_ref()).collect();
        assert!(s.contains("! infeasible"), "{s}");
    }

    #[test]
    fn the_status_line_says_what_is_going_on() {
        let v = view("robots/jobs/multi-waypoint.toml");
        let plain = |l: Line<'_>| {
            l.spans
                .iter()
                .map(|s| s.content.to_string())
                .collect::<String>()
        };
        assert_eq!(
            plain(status_line(Some(&v), None, Some(1.25))),
            "lswb │ 4.0442 s │ computed in 1.2 ms │ feasible │ 0 notes"
        );
        let busy = Progress {
            stage: Stage::Planning,
            fraction: 0.8,
            best: None,
        };
        assert_eq!(plain(status_line(None, Some(busy), None)), "planning… 40 %");
        assert!(
            plain(status_line(Some(&v), Some(busy), Some(1.0)))
                .starts_with("planning… 40 % │ lswb")
        );
        assert_eq!(plain(status_line(None, None, None)), "no plan");
        // The optimiser of a pcm job: its program and the motion time so far.
        let optimising = Progress {
            stage: Stage::Optimising,
            fraction: 2.0 / trajgen::pcm::OptimalSettings::default().max_iterations as f64,
            best: Some(4.82012),
        };
        assert_eq!(
            plain(status_line(None, Some(optimising), None)),
            "optimising… program 2, 4.8201 s"
        );
        // The thesis's method: the search stage, how far, and its best time (or none yet).
        for (stage, best, text) in [
            (
                Stage::Genetic,
                None,
                "genetic search… 25 %, no feasible candidate yet",
            ),
            (
                Stage::NelderMead,
                Some(5.55321),
                "Nelder–Mead… 25 %, 5.5532 s",
            ),
        ] {
            let busy = Progress {
                stage,
                fraction: 0.25,
                best,
            };
            assert_eq!(plain(status_line(None, Some(busy), None)), text);
        }
        let mut preview = v.clone();
        preview.preview = Some(250.0);
        preview.notes = vec!["one".to_string()];
        assert_eq!(
            plain(status_line(Some(&preview), None, Some(1.25))),
            "lswb │ 4.0442 s (preview at 250 Hz) │ computed in 1.2 ms │ feasible │ 1 note"
        );
        // The motion before its verification: no verdict yet, and the margins say so.
        let mut unchecked = v.clone();
        unchecked.checked = false;
        unchecked.feasible = false;
        unchecked.margins.clear();
        assert_eq!(
            plain(status_line(Some(&unchecked), None, Some(1.25))),
            "lswb │ 4.0442 s │ computed in 1.2 ms │ checking… │ 0 notes"
        );
        let area = Rect::new(0, 0, 60, 4);
        let mut buf = Buffer::empty(area);
        margins(&unchecked).render(area, &mut buf);
        let text: String = buf.content().iter().map(|c| c.symbol()).collect();
        assert!(text.contains("checking the motion…"), "{text}");
        assert!(!text.contains("no limits checked"), "{text}");
    }

    #[test]
    fn charts_carry_the_limits_and_the_cursor() {
        let v = view("robots/jobs/scorbot-joint-ptp.toml");
        let mut lines = Vec::new();
        let _ = profile_chart(&v, Quantity::Velocity, Some(0.5), &mut lines, false, None);
        // Distinct ± velocity limits, then the cursor.
        let mut limits: Vec<f64> = v.joint_limits.iter().filter_map(|l| l[0]).collect();
        limits.sort_by(f64::total_cmp);
        limits.dedup();
        assert_eq!(lines.len(), 2 * limits.len() + 1);
        let cursor = &lines[lines.len() - 1];
        assert_eq!(cursor.len(), 2);
        assert_eq!(cursor[0].0, 0.5);
        assert_eq!(cursor[1].0, 0.5);
        assert!(cursor[0].1 < -limits[limits.len() - 1] && cursor[1].1 > limits[limits.len() - 1]);
        for line in &lines[..lines.len() - 1] {
            let y = line[0].1;
            assert!(line.iter().all(|p| p.1 == y));
            assert!(limits.iter().any(|l| (l.abs() - y.abs()).abs() < 1e-12));
        }
        // Without a path there are no path speed curves, and the chart says so.
        let _ = profile_chart(&v, Quantity::PathSpeed, Some(0.5), &mut lines, false, None);
        assert!(lines.is_empty());
        let helix = view("robots/jobs/scorbot-helix.toml");
        let _ = profile_chart(
            &helix,
            Quantity::PathSpeed,
            Some(1.0),
            &mut lines,
            false,
            None,
        );
        assert_eq!(lines.len(), 1);
        let s = lines[0][0].0;
        assert!(s > 0.0 && s < 1.0);
    }

    #[test]
    fn the_path_is_drawn_on_equal_scales() {
        let points = [(0.0, 0.0), (1.0, 0.25)];
        for (cols, rows) in [(40u16, 10u16), (10, 40), (1, 1), (200, 3)] {
            let [x, y] = equal_bounds(&points, &[], cols, rows);
            let per_col = (x[1] - x[0]) / f64::from(cols);
            let per_row = (y[1] - y[0]) / f64::from(rows);
            assert!((per_row - 2.0 * per_col).abs() < 1e-12 * per_row.max(1.0));
            assert!(x[0] <= 0.0 && x[1] >= 1.0 && y[0] <= 0.0 && y[1] >= 0.25);
        }
        // Blend spheres are inside too.
        let [x, _] = equal_bounds(&points, &[(1.0, 0.25, 0.5)], 40, 10);
        assert!(x[1] >= 1.5);
        // Nothing to draw: a unit box.
        let [x, y] = equal_bounds(&[], &[], 0, 0);
        assert!(x[1] > x[0] && y[1] > y[0]);
    }

    #[test]
    fn bars_fill_in_eighths() {
        assert_eq!(bar(0.0, 4), "    ");
        assert_eq!(bar(1.0, 4), "████");
        assert_eq!(bar(7.0, 4), "████");
        assert_eq!(bar(0.5, 4), "██  ");
        assert_eq!(bar(0.5 + 1.0 / 32.0, 4), "██▏ ");
        assert_eq!(bar(f64::NAN, 3).chars().count(), 3);
        assert_eq!(bar(0.3, 0), "");
    }
}
