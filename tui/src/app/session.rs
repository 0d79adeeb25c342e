//! The state of the interactive session on a job: the job being edited, what the user is
//! looking at, and the newest plan the worker delivered. Nothing here plans or draws.

use std::path::PathBuf;

use trajgen::io::job::PlannerKind;
use trajgen::plan::Progress;

use super::document::{Cell, Field, JobDocument};
#[cfg(doc)]
use super::plot;
use super::repair::Repair;
use super::state::State;
use super::worker::PlanView;

/// The deepest time-axis zoom: 1/1024 of the motion.
pub const MAX_ZOOM: u32 = 10;

/// The editing panels, in `Tab` order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Panel {
    /// The waypoint table.
    Waypoints,
    /// `[path]` of a pcm job.
    Path,
    /// Joint and Cartesian limits.
    Limits,
    /// Planner, space, sample rate, knots.
    Planner,
    /// The text of a job file with errors, line by line (the only panel while it has them).
    File,
}

impl Panel {
    /// Every panel in `Tab` order.
    pub const ALL: [Panel; 4] = [Panel::Waypoints, Panel::Path, Panel::Limits, Panel::Planner];

    /// Its title.
    pub fn title(self) -> &'static str {
        match self {
            Panel::Waypoints => "waypoints",
            Panel::Path => "path",
            Panel::Limits => "limits",
            Panel::Planner => "planner",
            Panel::File => "job file with errors",
        }
    }
}

/// What the plot area shows (keys `1`–`8`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plot {
    /// Joint positions against time.
    Position,
    /// Joint velocities.
    Velocity,
    /// Joint accelerations.
    Acceleration,
    /// Joint jerks.
    Jerk,
    /// The tool's speed.
    TaskSpeed,
    /// PCM: ṡ(s) under the maximum velocity curve.
    PathSpeed,
    /// The tool path seen from above (x–y).
    TopView,
    /// The tool path seen from the side (x–z).
    SideView,
}

impl Plot {
    /// Every plot, in key order (`1` is the first).
    pub const ALL: [Plot; 8] = [
        Plot::Position,
        Plot::Velocity,
        Plot::Acceleration,
        Plot::Jerk,
        Plot::TaskSpeed,
        Plot::PathSpeed,
        Plot::TopView,
        Plot::SideView,
    ];

    /// Its name in the key help.
    pub fn name(self) -> &'static str {
        match self {
            Plot::Position => "q",
            Plot::Velocity => "q̇",
            Plot::Acceleration => "q̈",
            Plot::Jerk => "q⃛",
            Plot::TaskSpeed => "tool speed",
            Plot::PathSpeed => "ṡ(s)",
            Plot::TopView => "top view",
            Plot::SideView => "side view",
        }
    }
}

/// Which screen is shown (`v` switches).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Screen {
    /// The job: panels, plots, margins.
    Plan,
    /// The joint jog view: kinematics at jogged joints.
    Jog,
}

/// A window over the screen.
#[derive(Debug, Clone, PartialEq)]
pub enum Overlay {
    /// Nothing.
    None,
    /// The key help (`?`), scrolled by `scroll` lines (↑ ↓, PgUp PgDn, Home).
    Help {
        /// Lines scrolled off the top.
        scroll: u16,
    },
    /// Quit with unsaved changes: `y` quits, `s` saves first, `n` / Esc stays.
    ConfirmQuit,
    /// Save over a job file that changed on disk since it was read: `y` overwrites it, `n` /
    /// Esc keeps it (and the edits in the session).
    ConfirmOverwrite,
    /// Every note of the plan and its full error (`n`), scrolled by `scroll` lines.
    Notes {
        /// Lines scrolled off the top.
        scroll: u16,
    },
    /// The file name to save a job that has none yet.
    SaveAs {
        /// What is typed.
        buffer: String,
    },
}

/// A cell being edited, as a shell's command line: the text, a cursor in it, and whether the
/// whole text is still selected (as `Enter` opens it: typing replaces the value, a cursor key
/// or `Backspace` edits it instead).
///
/// The buffer is exactly what is shown (the cell and the edit line show the same text): no
/// hidden digits.
#[derive(Debug, Clone, PartialEq)]
pub struct Edit {
    /// The cell.
    pub cell: Cell,
    /// The text typed so far (starts as the cell's value).
    pub buffer: String,
    /// The cursor, in characters from the start (0 ..= the buffer's length).
    pub cursor: usize,
    /// The whole value is selected: the next character typed replaces it.
    pub selected: bool,
}

impl Edit {
    /// An edit of `cell` opened on `value`, the cursor at its end, the value selected.
    pub fn open(cell: Cell, value: &str) -> Edit {
        Edit {
            cell,
            buffer: value.to_string(),
            cursor: value.chars().count(),
            selected: !value.is_empty(),
        }
    }

    /// The byte offset of character `at` of the buffer.
    fn byte(&self, at: usize) -> usize {
        self.buffer
            .char_indices()
            .nth(at)
            .map_or(self.buffer.len(), |(i, _)| i)
    }

    fn len(&self) -> usize {
        self.buffer.chars().count()
    }

    /// Type `c` at the cursor (replacing the value while it is selected).
    pub fn insert(&mut self, c: char) {
        if self.selected {
            self.buffer.clear();
            self.cursor = 0;
            self.selected = false;
        }
        let at = self.byte(self.cursor);
        self.buffer.insert(at, c);
        self.cursor += 1;
    }

    /// `←`: one character left (a selection ends, the cursor at its start).
    pub fn left(&mut self) {
        if std::mem::take(&mut self.selected) {
            self.cursor = 0;
        } else {
            self.cursor = self.cursor.saturating_sub(1);
        }
    }

    /// `→`: one character right (a selection ends, the cursor at its end).
    pub fn right(&mut self) {
        if std::mem::take(&mut self.selected) {
            self.cursor = self.len();
        } else {
            self.cursor = (self.cursor + 1).min(self.len());
        }
    }

    /// `Home`, `Ctrl-A`: to the start.
    pub fn home(&mut self) {
        self.selected = false;
        self.cursor = 0;
    }

    /// `End`, `Ctrl-E`: to the end.
    pub fn end(&mut self) {
        self.selected = false;
        self.cursor = self.len();
    }

    /// Remove the characters `from..to` (character indices), the cursor at `from`.
    fn remove(&mut self, from: usize, to: usize) {
        let (a, b) = (self.byte(from), self.byte(to));
        self.buffer.replace_range(a..b, "");
        self.cursor = from;
    }

    /// A selected value is removed by `Backspace`, `Delete`, `Ctrl-U` and `Ctrl-W`: `true`
    /// when it was.
    fn remove_selection(&mut self) -> bool {
        if std::mem::take(&mut self.selected) {
            self.buffer.clear();
            self.cursor = 0;
            return true;
        }
        false
    }

    /// `Backspace`: the character before the cursor.
    pub fn backspace(&mut self) {
        if !self.remove_selection() && self.cursor > 0 {
            self.remove(self.cursor - 1, self.cursor);
        }
    }

    /// `Delete`: the character under the cursor.
    pub fn delete(&mut self) {
        if !self.remove_selection() && self.cursor < self.len() {
            self.remove(self.cursor, self.cursor + 1);
        }
    }

    /// `Ctrl-U`: everything before the cursor (as a shell's line discard).
    pub fn discard_line(&mut self) {
        if !self.remove_selection() {
            self.remove(0, self.cursor);
        }
    }

    /// `Ctrl-W`: the word before the cursor and the blanks after it; words end at white space,
    /// `,` and `;` (the separators of lists), so `0.3, 0.4, 0.5` loses `0.5`.
    pub fn discard_word(&mut self) {
        if self.remove_selection() {
            return;
        }
        let chars: Vec<char> = self.buffer.chars().collect();
        let separator = |c: char| c.is_whitespace() || c == ',' || c == ';';
        let mut from = self.cursor;
        while from > 0 && separator(chars[from - 1]) {
            from -= 1;
        }
        while from > 0 && !separator(chars[from - 1]) {
            from -= 1;
        }
        self.remove(from, self.cursor);
    }

    /// The text before and after the cursor.
    pub fn split(&self) -> (&str, &str) {
        self.buffer.split_at(self.byte(self.cursor))
    }
}

/// A message under the panels: what happened last.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    /// The text.
    pub text: String,
    /// Whether it reports a refusal or a failure.
    pub error: bool,
}

/// The interactive session on a job.
#[derive(Debug)]
pub struct Session {
    /// The robot's name.
    pub robot_name: String,
    /// The robot file.
    pub robot_file: PathBuf,
    /// The job being edited.
    pub document: JobDocument,
    /// The newest plan delivered, if any.
    pub view: Option<PlanView>,
    /// The newest planning error (the plan of the current job failed), if any.
    pub plan_error: Option<String>,
    /// Progress of the plan running, if one is.
    pub progress: Option<Progress>,
    /// The focused panel.
    pub panel: Panel,
    /// The selected row of the focused panel.
    pub row: usize,
    /// The selected column (waypoint table).
    pub col: usize,
    /// The cell being edited, if any.
    pub edit: Option<Edit>,
    /// The last message.
    pub message: Option<Message>,
    /// The window over the screen.
    pub overlay: Overlay,
    /// The plot shown.
    pub plot: Plot,
    /// The time cursor (s).
    pub cursor: f64,
    /// The selected margin row (`m` `M`), if any.
    pub margin: Option<usize>,
    /// The time-axis zoom of the plots: they show `1 / 2^zoom` of the motion around the
    /// cursor (`+` `-`, `0` the whole motion).
    pub zoom: u32,
    /// The screen shown.
    pub screen: Screen,
    /// The joint jog view's state.
    pub jog: State,
    /// The job file being fixed, while it has errors (the document is then a stand-in, never
    /// shown, planned or saved).
    pub repair: Option<Repair>,
    /// The job changed: plan it again.
    pub replan: bool,
    /// The session should end.
    pub quit: bool,
    /// Series told apart by marks, not colours (`NO_COLOR`, [`plot::no_color`]).
    pub monochrome: bool,
    /// A fixed compute time for the status line (tests), instead of the plan's.
    pub clock_ms: Option<f64>,
    /// The last checked view while `view` is the preview of a newer plan (shown again if
    /// that plan ends in an error).
    checked: Option<PlanView>,
}

impl Session {
    /// A session on `document` for the robot `robot_name` read from `robot_file`, with the
    /// jog view `jog`; the first plan is requested. A pcm job opens on its path panel, any
    /// other on its waypoints.
    pub fn new(
        robot_name: String,
        robot_file: PathBuf,
        document: JobDocument,
        jog: State,
    ) -> Session {
        // A pcm job is its path: it opens there (its waypoints are not followed).
        let panel = if document.job().planner == PlannerKind::Pcm {
            Panel::Path
        } else {
            Panel::Waypoints
        };
        Session {
            robot_name,
            robot_file,
            document,
            view: None,
            plan_error: None,
            progress: None,
            panel,
            row: 0,
            col: 0,
            edit: None,
            message: None,
            overlay: Overlay::None,
            plot: Plot::Velocity,
            cursor: 0.0,
            margin: None,
            zoom: 0,
            screen: Screen::Plan,
            jog,
            repair: None,
            replan: true,
            quit: false,
            monochrome: super::plot::no_color(),
            clock_ms: None,
            checked: None,
        }
    }

    /// Take in the outcome of the newest plan: a checked view replaces what is shown; the
    /// preview of a motion before its verdict is shown in the meantime (the last checked view
    /// kept aside); an error is shown with the last checked view, never with a preview left
    /// `checking…`.
    pub fn deliver(&mut self, result: Result<PlanView, String>) {
        match result {
            Ok(view) => {
                if !view.checked {
                    if let Some(shown) = self.view.take().filter(|v| v.checked) {
                        self.checked = Some(shown);
                    }
                } else {
                    self.checked = None;
                }
                self.cursor = self.cursor.min(view.duration);
                self.margin = self.margin.filter(|&i| i < view.margins.len());
                self.view = Some(view);
                self.plan_error = None;
            }
            Err(e) => {
                if self.view.as_ref().is_some_and(|v| !v.checked) {
                    self.view = self.checked.take();
                }
                self.plan_error = Some(e);
            }
        }
    }

    /// The panels this job has (`path` only for pcm; the file alone while it has errors).
    pub fn panels(&self) -> Vec<Panel> {
        if self.repair.is_some() {
            return vec![Panel::File];
        }
        Panel::ALL
            .into_iter()
            .filter(|p| *p != Panel::Path || self.document.job().planner == PlannerKind::Pcm)
            .collect()
    }

    /// The fields of a list panel (path, limits, planner); the waypoint table has rows of
    /// fields instead ([`Session::table_rows`]).
    pub fn fields(&self, panel: Panel, robot: &trajgen::RuntimeRobot) -> Vec<Field> {
        match panel {
            Panel::File => self.repair.as_ref().map_or_else(Vec::new, |r| {
                r.lines
                    .iter()
                    .enumerate()
                    .map(|(line, text)| Field {
                        cell: Cell::FileLine { line },
                        label: format!("{}", line + 1),
                        value: text.clone(),
                        note: None,
                    })
                    .collect()
            }),
            Panel::Waypoints => Vec::new(),
            Panel::Path => self.document.path_fields(),
            Panel::Limits => self.document.limit_fields(robot),
            Panel::Planner => self.document.planner_fields(robot),
        }
    }

    /// The rows of the focused panel as fields: the waypoint table's rows, or one field per row.
    pub fn table_rows(&self, robot: &trajgen::RuntimeRobot) -> Vec<Vec<Field>> {
        match self.panel {
            Panel::Waypoints => self.document.waypoint_rows(robot),
            panel => self
                .fields(panel, robot)
                .into_iter()
                .map(|f| vec![f])
                .collect(),
        }
    }

    /// The selected field, if the selection is on one.
    pub fn selected(&self, robot: &trajgen::RuntimeRobot) -> Option<Field> {
        let rows = self.table_rows(robot);
        let row = rows.get(self.row)?;
        let col = if self.panel == Panel::Waypoints {
            self.col
        } else {
            0
        };
        row.get(col).cloned()
    }

    /// Open the job file `repair` to be fixed: its lines the only panel, the selection on
    /// `line`, the error in the notes overlay, nothing planned until it reads.
    pub fn fix(&mut self, repair: Repair, line: Option<usize>) {
        self.repair = Some(repair);
        self.panel = Panel::File;
        self.row = line.unwrap_or(0);
        self.col = 0;
        self.replan = false;
        self.view = None;
        self.plan_error = None;
        self.overlay = Overlay::Notes { scroll: 0 };
    }

    /// The fixed text read as a job: `document` replaces the stand-in, the panels come back
    /// and the job is planned.
    pub fn fixed(&mut self, document: JobDocument) {
        self.panel = if document.job().planner == PlannerKind::Pcm {
            Panel::Path
        } else {
            Panel::Waypoints
        };
        self.document = document;
        self.repair = None;
        self.row = 0;
        self.col = 0;
        self.replan = true;
        self.say(
            "the job file reads now: it is planned (s saves the fix)",
            false,
        );
    }

    /// Whether the job (or a file being fixed) has changes not saved.
    pub fn is_dirty(&self) -> bool {
        self.repair
            .as_ref()
            .map_or_else(|| self.document.is_dirty(), Repair::is_dirty)
    }

    /// The time window the plots show: the whole motion, or at zoom `z` a `1 / 2^z` part of
    /// it around the cursor, moved inside `[0, duration]`.
    pub fn window(&self) -> Option<[f64; 2]> {
        let duration = self.view.as_ref()?.duration;
        if self.zoom == 0 || duration.is_nan() || duration <= 0.0 {
            return None;
        }
        let width = duration / f64::from(2u32.saturating_pow(self.zoom.min(MAX_ZOOM)));
        let start = (self.cursor - 0.5 * width).clamp(0.0, duration - width);
        Some([start, start + width])
    }

    /// Say `text` (an error when `error`).
    pub fn say(&mut self, text: impl Into<String>, error: bool) {
        self.message = Some(Message {
            text: text.into(),
            error,
        });
    }
}
