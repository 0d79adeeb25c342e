//! The interactive session without a terminal: key events drive `input::handle_key` and the
//! tests assert on the session's state; the main screens render through ratatui's
//! `TestBackend` into insta snapshots (compute times fixed by `Session::clock_ms`, the
//! checkout's folder filtered out); random key sequences at sizes down to 20×5 never panic.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use proptest::prelude::*;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use trajgen::plan::{PlanOptions, plan};
use trajgen::{LoadOptions, RuntimeRobot};
use trajtui::app::session::{Overlay, Panel, Session};
use trajtui::app::worker::PlanView;
use trajtui::app::{input, open_session, screen};
use trajtui::eval::Evaluation;

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

/// A copy of the Scorbot and its default job in a fresh folder (edits never touch the
/// checkout).
fn scorbot_copy(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trajtui-session-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    assert!(std::fs::create_dir_all(dir.join("jobs")).is_ok());
    for file in ["scorbot.toml", "jobs/pick-and-place.toml"] {
        assert!(std::fs::copy(robots().join(file), dir.join(file)).is_ok());
    }
    dir
}

fn load(robot_file: &Path) -> RuntimeRobot {
    match RuntimeRobot::from_file(robot_file, &LoadOptions::default()) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

/// A session on the Scorbot copy in `dir`, with its first plan delivered.
fn session(dir: &Path) -> (Session, RuntimeRobot) {
    let robot_file = dir.join("scorbot.toml");
    let robot = load(&robot_file);
    let mut s = match open_session(None, &robot_file, &robot) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    deliver(&mut s, &robot);
    s.clock_ms = Some(12.5);
    (s, robot)
}

/// Plan the session's job now (what the worker does) and show it.
fn deliver(s: &mut Session, robot: &RuntimeRobot) {
    let job = s.document.job().clone();
    match plan(&job, robot, &PlanOptions::default()) {
        Ok(p) => {
            s.view = Some(PlanView::from_plan(&p, &job, robot, 1200));
            s.plan_error = None;
        }
        Err(e) => s.plan_error = Some(e.to_string()),
    }
    s.replan = false;
}

fn key(code: KeyCode) -> KeyEvent {
    KeyEvent::new(code, KeyModifiers::NONE)
}

fn press(s: &mut Session, robot: &RuntimeRobot, codes: &[KeyCode]) {
    for c in codes {
        input::handle_key(s, key(*c), robot);
    }
}

fn typed(s: &mut Session, robot: &RuntimeRobot, text: &str) {
    for c in text.chars() {
        input::handle_key(s, key(KeyCode::Char(c)), robot);
    }
}

/// Select waypoint 1's blend cell (target kind, x, y, z, blend) and open it for editing,
/// cleared.
fn edit_blend(s: &mut Session, robot: &RuntimeRobot) {
    press(
        s,
        robot,
        &[
            KeyCode::Down,
            KeyCode::Right,
            KeyCode::Right,
            KeyCode::Right,
            KeyCode::Right,
            KeyCode::Enter,
        ],
    );
    assert!(s.edit.is_some(), "no edit opened");
    press(s, robot, &[KeyCode::Backspace; 12]);
}

fn render(s: &Session, robot: &RuntimeRobot, width: u16, height: u16) -> String {
    let backend = TestBackend::new(width, height);
    let mut terminal = match Terminal::new(backend) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    let evaluation = Evaluation::new(robot, &s.jog.q, 1);
    if let Err(e) = terminal.draw(|f| screen::draw(f, s, robot, &evaluation)) {
        panic!("{e}");
    }
    let buffer = terminal.backend().buffer().clone();
    let mut text = String::new();
    for y in 0..buffer.area.height {
        for x in 0..buffer.area.width {
            text.push_str(buffer[(x, y)].symbol());
        }
        text.push('\n');
    }
    text
}

/// The screen text with the temporary folder `dir` written as `[dir]` (its name holds the
/// process id), then snapshotted.
macro_rules! snapshot {
    ($name:expr, $text:expr, $dir:expr) => {
        let text: String = $text;
        let dir = $dir.display().to_string();
        // Lines without their trailing blanks: the folder's length (the process id) moves
        // the end of the title line.
        // The title line ends with the job's path, cut to the width: shown as "[job]".
        let shown: Vec<String> = text
            .replace(&dir, "[dir]")
            .lines()
            .map(|l| match (l.starts_with("trajtui — "), l.find("  ")) {
                (true, Some(at)) => format!("{}  [job]", &l[..at]),
                _ => l.trim_end().to_string(),
            })
            .collect();
        insta::assert_snapshot!($name, shown.join("\n"));
    };
}

#[test]
fn a_robot_file_opens_its_default_job_and_plans_it() {
    let dir = scorbot_copy("open");
    let (s, robot) = session(&dir);
    assert_eq!(
        s.document.path(),
        Some(dir.join("jobs/pick-and-place.toml").as_path())
    );
    let view = s.view.as_ref().map(|v| (v.feasible, v.duration));
    assert!(
        matches!(view, Some((true, d)) if (d - 5.767).abs() < 1e-3),
        "{view:?}"
    );
    let screen = render(&s, &robot, 100, 30);
    // Every margin row is on screen, the last (z: its acceleration binds) too (issue 18, 3).
    let rows: Vec<&str> = screen
        .lines()
        .filter_map(|l| l.split("││").nth(1))
        .filter_map(|r| r.split_whitespace().next())
        .collect();
    for axis in ["q1", "q2", "q3", "x", "y", "z"] {
        assert!(
            rows.contains(&axis),
            "{axis} not in the margins: {rows:?}\n{screen}"
        );
    }
    snapshot!("start_screen", screen, dir);
}

#[test]
fn a_blend_radius_edit_changes_the_job_and_asks_for_a_plan() {
    let dir = scorbot_copy("edit");
    let (mut s, robot) = session(&dir);
    edit_blend(&mut s, &robot);
    typed(&mut s, &robot, "0.05");
    snapshot!("editing_a_cell", render(&s, &robot, 100, 30), dir);
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert!(s.edit.is_none(), "{:?} {:?}", s.edit, s.message);
    assert!(s.replan);
    assert_eq!(s.document.job().waypoints[1].blend, 0.05);
    assert!(s.document.is_dirty());
    let before = s.view.as_ref().map(|v| v.duration);
    deliver(&mut s, &robot);
    assert_ne!(before, s.view.as_ref().map(|v| v.duration));
    // Undo and redo.
    press(&mut s, &robot, &[KeyCode::Char('u')]);
    assert_eq!(s.document.job().waypoints[1].blend, 0.1);
    input::handle_key(
        &mut s,
        KeyEvent::new(KeyCode::Char('r'), KeyModifiers::CONTROL),
        &robot,
    );
    assert_eq!(s.document.job().waypoints[1].blend, 0.05);
}

#[test]
fn enter_on_a_default_choice_moves_to_the_next_and_a_default_number_edits_as_its_number() {
    use trajgen::io::job::Transition;
    let dir = scorbot_copy("defaults");
    let (mut s, robot) = session(&dir);
    // Waypoint 1's transition is the default (normal): Enter makes it special.
    let right = [KeyCode::Right; 5];
    press(&mut s, &robot, &[KeyCode::Down]);
    press(&mut s, &robot, &right);
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert_eq!(
        s.document.job().waypoints[1].transition,
        Transition::Special,
        "{:?}",
        s.message
    );
    // The planner panel's seed (not in the job): its edit starts from the number alone.
    press(&mut s, &robot, &[KeyCode::Tab, KeyCode::Tab]);
    assert_eq!(s.panel, Panel::Planner);
    press(&mut s, &robot, &[KeyCode::Down; 3]);
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert_eq!(s.edit.as_ref().map(|e| e.buffer.as_str()), Some("0"));
    typed(&mut s, &robot, "7");
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert_eq!(s.document.job().seed, 7, "{:?}", s.message);
}

#[test]
fn an_invalid_entry_is_refused_at_the_cell_and_the_value_kept() {
    let dir = scorbot_copy("refuse");
    let (mut s, robot) = session(&dir);
    let text = s.document.text();
    edit_blend(&mut s, &robot);
    typed(&mut s, &robot, "-1");
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert!(s.edit.is_some(), "the edit stays open");
    assert!(
        s.message
            .as_ref()
            .is_some_and(|m| m.error && m.text.contains("blend")),
        "{:?}",
        s.message
    );
    assert_eq!(s.document.text(), text);
    assert_eq!(s.document.job().waypoints[1].blend, 0.1);
    snapshot!("invalid_entry_refused", render(&s, &robot, 100, 30), dir);
    // Esc cancels the edit; it does not quit.
    press(&mut s, &robot, &[KeyCode::Esc]);
    assert!(s.edit.is_none() && !s.quit);
}

#[test]
fn quitting_with_unsaved_changes_asks_first() {
    let dir = scorbot_copy("quit");
    let (mut s, robot) = session(&dir);
    press(&mut s, &robot, &[KeyCode::Char('q')]);
    assert!(s.quit, "nothing to save: quits at once");
    let (mut s, robot) = session(&dir);
    edit_blend(&mut s, &robot);
    typed(&mut s, &robot, "0.03");
    press(&mut s, &robot, &[KeyCode::Enter, KeyCode::Char('q')]);
    assert_eq!(s.overlay, Overlay::ConfirmQuit);
    assert!(!s.quit);
    press(&mut s, &robot, &[KeyCode::Char('n')]);
    assert_eq!(s.overlay, Overlay::None);
    press(&mut s, &robot, &[KeyCode::Char('q'), KeyCode::Char('s')]);
    assert!(s.quit, "saved and quit");
    let saved = std::fs::read_to_string(dir.join("jobs/pick-and-place.toml")).unwrap_or_default();
    assert!(
        saved.contains("blend = 0.03") && saved.contains("# pick location"),
        "{saved}"
    );
}

#[test]
fn tab_moves_between_panels_and_the_help_overlay_opens_and_closes() {
    let dir = scorbot_copy("tabs");
    let (mut s, robot) = session(&dir);
    assert_eq!(
        s.panels(),
        vec![Panel::Waypoints, Panel::Limits, Panel::Planner]
    );
    press(&mut s, &robot, &[KeyCode::Tab]);
    assert_eq!(s.panel, Panel::Limits);
    press(&mut s, &robot, &[KeyCode::BackTab, KeyCode::BackTab]);
    assert_eq!(s.panel, Panel::Planner);
    press(&mut s, &robot, &[KeyCode::Char('?')]);
    assert_eq!(s.overlay, Overlay::Help { scroll: 0 });
    snapshot!("help_overlay", render(&s, &robot, 100, 30), dir);
    press(&mut s, &robot, &[KeyCode::Esc]);
    assert_eq!(s.overlay, Overlay::None);
    assert!(!s.quit);
}

#[test]
fn a_plan_in_progress_and_a_violated_margin_show_on_screen() {
    let dir = scorbot_copy("progress");
    let (mut s, robot) = session(&dir);
    let view = s.view.take();
    s.progress = Some(trajgen::plan::Progress {
        stage: trajgen::plan::Stage::Planning,
        fraction: 0.4,
        best: None,
    });
    snapshot!("plan_in_progress", render(&s, &robot, 100, 30), dir);
    s.progress = None;
    s.view = view;
    if let Some(v) = s.view.as_mut() {
        v.feasible = false;
        if let Some(m) = v.margins.first_mut() {
            m.ratio[1] = Some(1.25);
            m.violated = true;
        }
    }
    let text = render(&s, &robot, 100, 30);
    assert!(text.contains('!'), "{text}");
    snapshot!("violated_margin", text, dir);
}

/// The robot and one plan view, shared by the property test's cases.
fn view_once() -> &'static (Option<PlanView>, RuntimeRobot) {
    static ONCE: OnceLock<(Option<PlanView>, RuntimeRobot)> = OnceLock::new();
    ONCE.get_or_init(|| {
        let (s, robot) = session(&scorbot_copy("prop"));
        (s.view, robot)
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]
    #[test]
    fn no_key_sequence_panics(
        codes in proptest::collection::vec(0usize..40, 0..60),
        width in 20u16..140,
        height in 5u16..50,
    ) {
        let (template, robot) = view_once();
        let dir = scorbot_copy(&format!("p{}", codes.len()));
        let robot_file = dir.join("scorbot.toml");
        let mut s = match open_session(None, &robot_file, robot) {
            Ok(s) => s,
            Err(e) => panic!("{e}"),
        };
        s.view = template.clone();
        s.clock_ms = Some(1.0);
        const KEYS: [KeyCode; 40] = [
            KeyCode::Up, KeyCode::Down, KeyCode::Left, KeyCode::Right, KeyCode::Enter,
            KeyCode::Esc, KeyCode::Tab, KeyCode::BackTab, KeyCode::Backspace,
            KeyCode::Char('a'), KeyCode::Char('d'), KeyCode::Char('c'), KeyCode::Char('K'),
            KeyCode::Char('J'), KeyCode::Char('u'), KeyCode::Char('?'), KeyCode::Char('v'),
            KeyCode::Char('1'), KeyCode::Char('2'), KeyCode::Char('3'), KeyCode::Char('4'),
            KeyCode::Char('5'), KeyCode::Char('6'), KeyCode::Char('7'), KeyCode::Char('8'),
            KeyCode::Char(','), KeyCode::Char('.'), KeyCode::Char('<'), KeyCode::Char('>'),
            KeyCode::Char('0'), KeyCode::Char('-'), KeyCode::Char('9'), KeyCode::Char('x'),
            KeyCode::Char('h'), KeyCode::Char('j'), KeyCode::Char('k'), KeyCode::Char('l'),
            KeyCode::Char('n'), KeyCode::Char('x'), KeyCode::Char(' '),
        ];
        for c in codes {
            input::handle_key(&mut s, key(KEYS[c]), robot);
            if s.quit {
                break;
            }
            let _ = render(&s, robot, width, height);
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn the_start_screen_is_usable_in_80_by_24() {
    let dir = scorbot_copy("small");
    let (s, robot) = session(&dir);
    let text = render(&s, &robot, 80, 24);
    // The waypoint table keeps every waypoint, the status line its verdict.
    for row in 0..5 {
        assert!(text.contains(&format!("│{row} ")), "row {row}:\n{text}");
    }
    assert!(text.contains("feasible"), "{text}");
    snapshot!("start_screen_80x24", text, dir);
}

/// A session on a bundled file opened as `trajtui FILE` opens it (nothing is edited).
fn open_bundled(file: &str) -> (Session, RuntimeRobot) {
    match trajtui::app::open(&robots().join(file), &trajtui::cli::RobotArgs::default()) {
        Ok(x) => x,
        Err(e) => panic!("{file}: {e}"),
    }
}

#[test]
fn a_pcm_job_has_a_path_panel_whose_edits_re_plan() {
    let dir = std::env::temp_dir().join(format!("trajtui-session-pcm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    assert!(std::fs::create_dir_all(dir.join("jobs")).is_ok());
    for file in ["scorbot.toml", "jobs/scorbot-helix.toml"] {
        assert!(std::fs::copy(robots().join(file), dir.join(file)).is_ok());
    }
    let robot_file = dir.join("scorbot.toml");
    let robot = load(&robot_file);
    let mut s = match open_session(
        Some(&dir.join("jobs/scorbot-helix.toml")),
        &robot_file,
        &robot,
    ) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(
        s.panels(),
        vec![Panel::Waypoints, Panel::Path, Panel::Limits, Panel::Planner]
    );
    // A pcm job opens on its path (issue 18, item 10).
    assert_eq!(s.panel, Panel::Path);
    let fields = s.fields(Panel::Path, &robot);
    let radius = fields
        .iter()
        .position(|f| f.label == "radius")
        .unwrap_or(usize::MAX);
    assert!(radius < fields.len(), "{fields:?}");
    for _ in 0..radius {
        press(&mut s, &robot, &[KeyCode::Down]);
    }
    press(&mut s, &robot, &[KeyCode::Enter]);
    press(&mut s, &robot, &[KeyCode::Backspace; 12]);
    typed(&mut s, &robot, "0.3");
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert!(s.edit.is_none() && s.replan, "{:?}", s.message);
    let path = s.document.job().path.clone();
    assert!(
        matches!(path.map(|p| p.geometry), Some(trajgen::path::PathGeometry::Helix { radius, .. }) if radius == 0.3)
    );
    deliver(&mut s, &robot);
    let estimate = s
        .view
        .as_ref()
        .and_then(|v| v.pcm.as_ref())
        .map(|p| p.estimate);
    assert!(estimate.is_some_and(|b| b > 4.6), "{estimate:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_urdf_robot_shows_the_limits_it_lacks() {
    // A URDF carries no acceleration or jerk limits: the generated job's limits panel says so.
    let (s, robot) = open_bundled("ur5.urdf");
    assert!(s.document.path().is_none(), "a generated job");
    let missing: Vec<String> = s
        .fields(Panel::Limits, &robot)
        .into_iter()
        .filter(|f| f.note.is_some())
        .map(|f| f.label)
        .collect();
    assert!(
        missing.iter().any(|l| l.contains("acceleration")),
        "{missing:?}"
    );
    assert!(missing.iter().any(|l| l.contains("jerk")), "{missing:?}");
}

#[test]
fn export_writes_the_csv_and_events_that_check_accepts() {
    let dir = scorbot_copy("export");
    let (mut s, robot) = session(&dir);
    // Unsaved edits are not exported beside the unchanged job file (issue 18, item 5).
    edit_blend(&mut s, &robot);
    typed(&mut s, &robot, "0.05");
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert!(s.document.is_dirty());
    press(&mut s, &robot, &[KeyCode::Char('e')]);
    assert!(
        s.message
            .as_ref()
            .is_some_and(|m| m.error && m.text.contains("save the job first")),
        "{:?}",
        s.message
    );
    assert!(!dir.join("jobs/pick-and-place.csv").exists());
    press(&mut s, &robot, &[KeyCode::Char('u')]);
    assert!(!s.document.is_dirty());
    deliver(&mut s, &robot);
    press(&mut s, &robot, &[KeyCode::Char('e')]);
    assert!(
        s.message
            .as_ref()
            .is_some_and(|m| !m.error && m.text.contains("exported")),
        "{:?}",
        s.message
    );
    let csv = dir.join("jobs/pick-and-place.csv");
    let events =
        std::fs::read_to_string(dir.join("jobs/pick-and-place.events.csv")).unwrap_or_default();
    assert!(
        events.contains("gripper_close") && events.contains("gripper_open"),
        "{events}"
    );
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_trajtui"))
        .args(["check"])
        .arg(dir.join("scorbot.toml"))
        .arg(&csv)
        .arg("--job")
        .arg(dir.join("jobs/pick-and-place.toml"))
        .output();
    assert!(
        o.is_ok_and(|o| o.status.success()),
        "check refused the export"
    );
}

#[test]
fn every_bundled_robot_and_job_opens() {
    for file in [
        "scorbot.toml",
        "scorbot.urdf",
        "xy-stage.toml",
        "ur5.toml",
        "ur5.urdf",
        "planar2r.toml",
        "iiwa7.toml",
        "jobs/pick-and-place.toml",
        "jobs/multi-waypoint.toml",
        "jobs/scorbot-helix.toml",
        "jobs/ur5-joint-ptp.toml",
        "jobs/ur5-pose-line.toml",
        "jobs/xy-stage-spiral.toml",
    ] {
        let (mut s, robot) = open_bundled(file);
        deliver(&mut s, &robot);
        assert!(s.plan_error.is_none(), "{file}: {:?}", s.plan_error);
        let text = render(&s, &robot, 100, 30);
        assert!(text.contains("feasible"), "{file}:\n{text}");
    }
}

#[test]
fn a_preview_is_shown_until_its_verdict_and_an_error_brings_the_last_checked_plan_back() {
    let dir = scorbot_copy("deliver");
    let (mut s, _robot) = session(&dir);
    let Some(checked) = s.view.clone() else {
        panic!("no first plan");
    };
    assert!(checked.checked);
    let mut preview = checked.clone();
    preview.checked = false;
    preview.feasible = false;
    preview.margins.clear();
    preview.duration = checked.duration + 1.0;
    s.deliver(Ok(preview.clone()));
    assert_eq!(s.view.as_ref(), Some(&preview));
    // The verdict replaces the preview.
    s.deliver(Ok(checked.clone()));
    assert_eq!(s.view.as_ref(), Some(&checked));
    // A preview, then an error: the last checked plan is shown with the error.
    s.deliver(Ok(preview));
    s.deliver(Err("waypoints[2]: out of reach".to_string()));
    assert_eq!(s.view.as_ref(), Some(&checked));
    assert_eq!(s.plan_error.as_deref(), Some("waypoints[2]: out of reach"));
    // An error after a checked plan keeps that plan.
    s.deliver(Err("again".to_string()));
    assert_eq!(s.view.as_ref(), Some(&checked));
}

/// Issue 18, item 1: after a re-plan fails, the screen says so and keeps no verdict: the status
/// line names the motion still drawn the last good one (no "feasible"), the margins are titled
/// as the last good motion's; a plan that succeeds again brings the verdict back.
#[test]
fn a_failed_re_plan_shows_no_verdict_for_the_job_on_screen() {
    let dir = scorbot_copy("failed");
    let (mut s, robot) = session(&dir);
    let Some(good) = s.view.clone() else {
        panic!("no first plan");
    };
    let before = render(&s, &robot, 100, 30);
    assert!(before.contains("│ feasible │"), "{before}");
    s.deliver(Err("limits.cartesian.acceleration: no motion".to_string()));
    let after = render(&s, &robot, 100, 30);
    let status = after
        .lines()
        .find(|l| l.contains("plan failed"))
        .unwrap_or_default()
        .to_string();
    assert!(
        status.starts_with("✗ plan failed │ showing the last good motion (lswb, 5.7667 s)"),
        "{after}"
    );
    assert!(!after.contains("feasible"), "{after}");
    assert!(after.contains("margins of the last good motion"), "{after}");
    s.deliver(Ok(good));
    let again = render(&s, &robot, 100, 30);
    assert!(
        again.contains("│ feasible │") && !again.contains("plan failed"),
        "{again}"
    );
}

/// Issue 18, item 8: the target kind of a Cartesian job's waypoint cycles position →
/// cylindrical → position; `joints`, which a Cartesian job refuses, is skipped instead of
/// trapping the cycle in a refusal.
#[test]
fn choices_cycle_through_what_the_job_accepts() {
    use trajgen::io::job::Target;
    let dir = scorbot_copy("cycle");
    let (mut s, robot) = session(&dir);
    let kind = |s: &Session| match s.document.job().waypoints[0].target {
        Target::Position(_) => "position",
        Target::Cylindrical { .. } => "cylindrical",
        _ => "other",
    };
    assert_eq!(kind(&s), "position");
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert_eq!(kind(&s), "cylindrical", "{:?}", s.message);
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert_eq!(kind(&s), "position", "{:?}", s.message);
    assert!(
        s.message.as_ref().is_none_or(|m| !m.error),
        "{:?}",
        s.message
    );
}

/// Issue 18, item 2: `n` lists every note of the plan and the full error, wrapped (the
/// status line says how to open it); Esc closes it.
#[test]
fn the_notes_overlay_shows_every_note_and_the_whole_error() {
    let dir = scorbot_copy("notes");
    let (mut s, robot) = session(&dir);
    let screen = render(&s, &robot, 100, 30);
    assert!(screen.contains("1 note (n: read)"), "{screen}");
    press(&mut s, &robot, &[KeyCode::Char('n')]);
    let shown = render(&s, &robot, 100, 30);
    // The note in full: its end, cut on the message line, is inside the overlay.
    assert!(shown.contains("notes (↑ ↓ scroll, Esc closes)"), "{shown}");
    assert!(shown.contains("velocity limit factor 0.741894)"), "{shown}");
    assert!(
        !screen.contains("velocity limit factor 0.741894)"),
        "{screen}"
    );
    press(&mut s, &robot, &[KeyCode::Esc]);
    assert!(!render(&s, &robot, 100, 30).contains("notes (↑ ↓ scroll"));
    let long = format!(
        "limits.cartesian.acceleration: {} the end",
        "word ".repeat(60)
    );
    s.deliver(Err(long));
    press(&mut s, &robot, &[KeyCode::Char('n')]);
    let shown = render(&s, &robot, 100, 30);
    assert!(shown.contains("the end"), "{shown}");
}

/// Issue 18, item 4: the UR5's limits panel (more rows than fit) scrolls with its selection:
/// its last row, selected, is on screen at 100×30 and at 80×24.
#[test]
fn a_long_table_scrolls_with_its_selection() {
    let (mut s, robot) = open_bundled("ur5.toml");
    press(&mut s, &robot, &[KeyCode::Tab]);
    while s.panel != trajtui::app::session::Panel::Limits {
        press(&mut s, &robot, &[KeyCode::Tab]);
    }
    let fields = s.fields(s.panel, &robot);
    assert!(fields.len() > 30, "{} limit rows", fields.len());
    press(&mut s, &robot, &[KeyCode::End]);
    assert_eq!(s.row, fields.len() - 1);
    press(&mut s, &robot, &[KeyCode::PageUp]);
    assert_eq!(s.row, fields.len() - 11);
    press(&mut s, &robot, &[KeyCode::Home]);
    assert_eq!(s.row, 0);
    for _ in 0..fields.len() {
        press(&mut s, &robot, &[KeyCode::Down]);
    }
    assert_eq!(s.row, fields.len() - 1);
    let label = fields[fields.len() - 1].label.clone();
    for (w, h) in [(100, 30), (80, 24)] {
        // At 80 columns the label is cut to the column (item 7): its first 20 characters.
        let last: String = label
            .chars()
            .take(if w < 100 { 20 } else { label.len() })
            .collect();
        let screen = render(&s, &robot, w, h);
        assert!(
            screen.lines().any(|l| l.contains(&last)),
            "{last} not on screen at {w}x{h}:\n{screen}"
        );
    }
}

fn ctrl_key(s: &mut Session, robot: &RuntimeRobot, c: char) {
    input::handle_key(
        s,
        KeyEvent::new(KeyCode::Char(c), KeyModifiers::CONTROL),
        robot,
    );
}

/// Issue 18, item 6: `Enter` opens the value selected, so typing replaces it (no Backspaces);
/// `←` `→` `Home` `End` move a cursor inside it and typing inserts there; the cell and the edit
/// line show the whole buffer with the cursor inside.
#[test]
fn typing_replaces_a_value_and_the_cursor_edits_inside_it() {
    let dir = scorbot_copy("cursor");
    let (mut s, robot) = session(&dir);
    // Waypoint 1's blend (0.1): typed over.
    press(
        &mut s,
        &robot,
        &[
            KeyCode::Down,
            KeyCode::Right,
            KeyCode::Right,
            KeyCode::Right,
            KeyCode::Right,
            KeyCode::Enter,
        ],
    );
    assert_eq!(s.edit.as_ref().map(|e| e.buffer.as_str()), Some("0.1"));
    typed(&mut s, &robot, "0.05");
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert_eq!(s.document.job().waypoints[1].blend, 0.05, "{:?}", s.message);
    // Into the value: Home, two to the right (after "0."), a 2: 0.205.
    press(
        &mut s,
        &robot,
        &[
            KeyCode::Enter,
            KeyCode::Home,
            KeyCode::Right,
            KeyCode::Right,
        ],
    );
    typed(&mut s, &robot, "2");
    let shown = render(&s, &robot, 100, 30);
    assert!(shown.contains("0.2▏05"), "{shown}");
    assert!(
        shown.contains("edit waypoints[1].blend: 0.2▏05"),
        "the edit line shows the whole value:\n{shown}"
    );
    snapshot!("editing_with_the_cursor_inside", shown, dir);
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert_eq!(
        s.document.job().waypoints[1].blend,
        0.205,
        "{:?}",
        s.message
    );
    // Backspace deletes before the cursor, Delete under it: End, ← ← (before "05"), Backspace
    // (the 2), Delete (the 0): 0.5.
    press(
        &mut s,
        &robot,
        &[
            KeyCode::Enter,
            KeyCode::End,
            KeyCode::Left,
            KeyCode::Left,
            KeyCode::Backspace,
            KeyCode::Delete,
            KeyCode::Enter,
        ],
    );
    assert_eq!(s.document.job().waypoints[1].blend, 0.5, "{:?}", s.message);
}

/// Issue 18, item 6: a list is taken as the job file writes it, `[0.1, -0.2, 0.3]`, or without
/// brackets; `Ctrl-W` deletes the word before the cursor, `Ctrl-U` everything before it.
#[test]
fn lists_are_taken_with_brackets_and_ctrl_w_ctrl_u_delete_as_in_a_shell() {
    let dir = scorbot_copy("list");
    let (mut s, robot) = session(&dir);
    press(&mut s, &robot, &[KeyCode::Tab, KeyCode::Tab]);
    assert_eq!(s.panel, Panel::Planner);
    press(&mut s, &robot, &[KeyCode::Down; 4]);
    assert_eq!(
        s.selected(&robot).map(|f| f.label),
        Some("start joints".to_string())
    );
    press(&mut s, &robot, &[KeyCode::Enter]);
    typed(&mut s, &robot, "[0.1, -0.2, 0.3]");
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert!(s.edit.is_none(), "{:?}", s.message);
    assert_eq!(s.document.job().start_joints, Some(vec![0.1, -0.2, 0.3]));
    // Ctrl-W at the end: "0.1, -0.2, " is left; 0.4 typed after it.
    press(&mut s, &robot, &[KeyCode::Enter, KeyCode::End]);
    ctrl_key(&mut s, &robot, 'w');
    assert_eq!(
        s.edit.as_ref().map(|e| e.buffer.as_str()),
        Some("0.1, -0.2, ")
    );
    typed(&mut s, &robot, "0.4");
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert_eq!(s.document.job().start_joints, Some(vec![0.1, -0.2, 0.4]));
    // Ctrl-U before the last number: only "0.4" is left, the cursor at its start.
    press(&mut s, &robot, &[KeyCode::Enter, KeyCode::End]);
    press(&mut s, &robot, &[KeyCode::Left; 3]);
    ctrl_key(&mut s, &robot, 'u');
    assert_eq!(
        s.edit.as_ref().map(|e| (e.buffer.as_str(), e.cursor)),
        Some(("0.4", 0))
    );
    typed(&mut s, &robot, "0, 0.2, ");
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert_eq!(s.document.job().start_joints, Some(vec![0.0, 0.2, 0.4]));
    // A bracket left open is refused, naming the key.
    press(&mut s, &robot, &[KeyCode::Enter]);
    typed(&mut s, &robot, "[0.1, 0.2, 0.3");
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert!(
        s.message.as_ref().is_some_and(|m| m.error
            && m.text.contains("start_joints")
            && m.text.contains("\"]\"")),
        "{:?}",
        s.message
    );
}

/// Issue 18, item 7: the UR5's joints by their names, shortened apart and never cut to the
/// same seven letters: in the waypoint header, the margins and the plot's legend; under
/// `NO_COLOR` the legend names each joint's mark; the top and side views give their axes' spans
/// in m.
#[test]
fn the_ur5_joints_are_named_apart_and_told_apart_without_colour() {
    let (mut s, robot) = open_bundled("jobs/ur5-joint-ptp.toml");
    deliver(&mut s, &robot);
    s.clock_ms = Some(1.0);
    s.monochrome = false;
    let screen = render(&s, &robot, 100, 30);
    assert!(!screen.contains("shoulde"), "{screen}");
    let header = screen
        .lines()
        .find(|l| l.contains("targ"))
        .unwrap_or_default();
    for name in ["sho_pan", "sh_lift", "elbow"] {
        assert!(header.contains(name), "{name} not in the header:\n{screen}");
    }
    // The margins (right of the panel, after "││") and the legend (inside the plot).
    let right: Vec<&str> = screen
        .lines()
        .filter_map(|l| l.split("││").nth(1))
        .collect();
    for name in [
        "sho_pan", "sh_lift", "elbow", "wrist_1", "wrist_2", "wrist_3",
    ] {
        let margin = right.iter().any(|r| r.starts_with(name));
        let legend = right.iter().any(|r| r.contains(&format!("│{name}")));
        assert!(
            margin && legend,
            "{name}: margin {margin}, legend {legend}\n{screen}"
        );
    }
    s.monochrome = true;
    let plain = render(&s, &robot, 100, 30);
    for mark in [
        "⠒ sho_pan",
        "• sh_lift",
        "▄ elbow",
        "█ wrist_1",
        "▀ wrist_2",
        "▚ wrist_3",
    ] {
        assert!(plain.contains(mark), "{mark}:\n{plain}");
    }
    press(&mut s, &robot, &[KeyCode::Char('8')]);
    let side = render(&s, &robot, 100, 30);
    assert!(
        side.lines()
            .any(|l| l.contains("└x -0.525 … -0.119 m, z 0.299 … 0.552 m─")),
        "{side}"
    );
}

/// The tool point at joints `q`.
fn tool_at(robot: &RuntimeRobot, q: &[f64]) -> [f64; 3] {
    Evaluation::new(robot, q, 0).position
}

/// Issue 18, item 9: the jog view opens at the pose of the motion at the time cursor; a joint
/// jog and a tool jog along x (inverse kinematics: the tool moves by the step along x alone)
/// move it; `Enter` inserts the pose as a waypoint after the selected one; the keys are in `?`.
#[test]
fn the_jog_view_teaches_a_waypoint_from_the_time_cursors_pose() {
    use trajgen::io::job::Target;
    let dir = scorbot_copy("teach");
    let (mut s, robot) = session(&dir);
    let Some(view) = s.view.clone() else {
        panic!("no plan");
    };
    // The cursor half-way: the jog opens at the motion's pose there.
    press(&mut s, &robot, &[KeyCode::Char('>'); 5]);
    let k = view.index_at(s.cursor);
    let expected: Vec<f64> = view.series.q.iter().map(|q| q[k].1).collect();
    press(&mut s, &robot, &[KeyCode::Char('v')]);
    assert_eq!(s.jog.q, expected);
    // A tool jog along x: the tool moves 0.05 m along -x (outwards), y and z stay.
    let before = tool_at(&robot, &s.jog.q);
    press(&mut s, &robot, &[KeyCode::Char('c'), KeyCode::Left]);
    assert!(s.jog.cartesian);
    let after = tool_at(&robot, &s.jog.q);
    assert!(
        (after[0] - before[0] + 0.05).abs() < 1e-6
            && (after[1] - before[1]).abs() < 1e-6
            && (after[2] - before[2]).abs() < 1e-6,
        "{before:?} → {after:?}: {:?}",
        s.jog.notice
    );
    // ↓ selects y; ← moves the tool back along y.
    press(&mut s, &robot, &[KeyCode::Down, KeyCode::Left]);
    let y = tool_at(&robot, &s.jog.q);
    assert!((y[1] - after[1] + 0.05).abs() < 1e-6, "{y:?}");
    // A joint jog: back to joints, q1 up by the step.
    press(&mut s, &robot, &[KeyCode::Char('c')]);
    let q1 = s.jog.q[0];
    press(
        &mut s,
        &robot,
        &[KeyCode::Up, KeyCode::Up, KeyCode::Up, KeyCode::Right],
    );
    assert!((s.jog.q[0] - q1 - 0.05).abs() < 1e-12, "{:?}", s.jog);
    // Enter: the pose after the selected waypoint (0), as its tool point.
    let count = s.document.job().waypoints.len();
    let tool = tool_at(&robot, &s.jog.q);
    press(&mut s, &robot, &[KeyCode::Enter]);
    let job = s.document.job();
    assert_eq!(job.waypoints.len(), count + 1, "{:?}", s.jog.notice);
    match &job.waypoints[1].target {
        Target::Position(p) => {
            for i in 0..3 {
                assert!((p[i] - tool[i]).abs() < 1e-9, "{p:?} vs {tool:?}");
            }
        }
        t => panic!("{t:?}"),
    }
    assert!(s.replan && s.row == 1);
    // Its keys are in the help.
    press(&mut s, &robot, &[KeyCode::Char('?')]);
    let help = render(&s, &robot, 100, 40);
    assert!(
        help.contains("jog Enter") && help.contains("insert the pose as a waypoint"),
        "{help}"
    );
}

/// Issue 18, item 9: a pose robot's tool jog keeps its orientation, and a joint-space job
/// takes the jogged joints as they are.
#[test]
fn a_ur5_tool_jog_keeps_the_orientation_and_a_joint_job_takes_the_joints() {
    use trajgen::io::job::Target;
    let (mut s, robot) = open_bundled("jobs/ur5-joint-ptp.toml");
    deliver(&mut s, &robot);
    press(&mut s, &robot, &[KeyCode::Char('v')]);
    let start = Evaluation::new(&robot, &s.jog.q, 0);
    press(
        &mut s,
        &robot,
        &[KeyCode::Char('c'), KeyCode::Down, KeyCode::Down],
    );
    press(&mut s, &robot, &[KeyCode::Char('[')]);
    press(&mut s, &robot, &[KeyCode::Right]);
    let moved = Evaluation::new(&robot, &s.jog.q, 0);
    assert!(
        (moved.position[2] - start.position[2] - 0.01).abs() < 1e-6,
        "{:?}",
        s.jog.notice
    );
    for i in 0..3 {
        for j in 0..3 {
            assert!((moved.rotation[i][j] - start.rotation[i][j]).abs() < 1e-6);
        }
    }
    let q = s.jog.q.clone();
    press(&mut s, &robot, &[KeyCode::Enter]);
    match &s.document.job().waypoints[1].target {
        Target::Joints(got) => {
            for (a, b) in got.iter().zip(&q) {
                assert!((a - b).abs() < 1e-11);
            }
        }
        t => panic!("{t:?}"),
    }
}

/// Issue 18, item 10: the points of a spline (`waypoints`) path are added, deleted and moved in
/// the path panel (`a` `d` `K` `J`), the selection following the point, the job re-planned;
/// a path keeps at least two points.
#[test]
fn a_spline_path_gets_points_added_moved_and_deleted() {
    use trajgen::io::job::PathGeometry;
    let dir = std::env::temp_dir().join(format!("trajtui-session-spline-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    assert!(std::fs::create_dir_all(dir.join("jobs")).is_ok());
    assert!(std::fs::copy(robots().join("scorbot.toml"), dir.join("scorbot.toml")).is_ok());
    let job = "robot = \"../scorbot.toml\"\nplanner = \"pcm\"\nspace = \"cartesian\"\n\n\
               [limits.cartesian]\nvelocity = 0.37\nacceleration = 0.89\njerk = 4.45\n\n\
               [path]\nshape = \"waypoints\"\n\
               points = [[0.25, 0.0, 0.3], [0.2, 0.15, 0.3], [0.1, 0.25, 0.3]]\n";
    assert!(std::fs::write(dir.join("jobs/spline.toml"), job).is_ok());
    let robot_file = dir.join("scorbot.toml");
    let robot = load(&robot_file);
    let mut s = match open_session(Some(&dir.join("jobs/spline.toml")), &robot_file, &robot) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    let points = |s: &Session| match s.document.job().path.as_ref().map(|p| &p.geometry) {
        Some(PathGeometry::Waypoints { points }) => points.clone(),
        other => panic!("{other:?}"),
    };
    assert_eq!(s.panel, Panel::Path);
    let first_point = s
        .fields(Panel::Path, &robot)
        .iter()
        .position(|f| f.label == "point 0")
        .unwrap_or(usize::MAX);
    assert!(first_point < 10);
    for _ in 0..first_point {
        press(&mut s, &robot, &[KeyCode::Down]);
    }
    // a: a point half-way to the next, selected.
    press(&mut s, &robot, &[KeyCode::Char('a')]);
    assert_eq!(points(&s)[1], [0.225, 0.075, 0.3], "{:?}", s.message);
    assert_eq!(points(&s).len(), 4);
    assert!(s.replan);
    assert_eq!(s.selected(&robot).map(|f| f.label), Some("point 1".into()));
    // J: moved down one (swapped with the next); K back.
    press(&mut s, &robot, &[KeyCode::Char('J')]);
    assert_eq!(points(&s)[2], [0.225, 0.075, 0.3]);
    assert_eq!(s.selected(&robot).map(|f| f.label), Some("point 2".into()));
    press(&mut s, &robot, &[KeyCode::Char('K')]);
    assert_eq!(points(&s)[1], [0.225, 0.075, 0.3]);
    // After the last point: as far on as the last two are apart.
    press(&mut s, &robot, &[KeyCode::End]);
    let last = s.selected(&robot).map(|f| f.label);
    if last != Some("point 3".into()) {
        // The path panel has rows after the points (events): go up to the last point.
        while s.selected(&robot).map(|f| f.label) != Some("point 3".into()) && s.row > 0 {
            press(&mut s, &robot, &[KeyCode::Up]);
        }
    }
    press(&mut s, &robot, &[KeyCode::Char('a')]);
    let p = points(&s);
    assert_eq!(p.len(), 5);
    assert!(
        (p[4][0] - 0.0).abs() < 1e-12 && (p[4][1] - 0.35).abs() < 1e-12,
        "{p:?}"
    );
    // d: deleted, down to two points; the third deletion is refused.
    for _ in 0..3 {
        press(&mut s, &robot, &[KeyCode::Char('d')]);
    }
    assert_eq!(points(&s).len(), 2);
    press(&mut s, &robot, &[KeyCode::Char('d')]);
    assert_eq!(points(&s).len(), 2);
    assert!(
        s.message
            .as_ref()
            .is_some_and(|m| m.error && m.text.contains("path")),
        "{:?}",
        s.message
    );
    // Undo takes the points back one edit at a time.
    press(&mut s, &robot, &[KeyCode::Char('u')]);
    assert_eq!(points(&s).len(), 3);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 18, item 11: saving over a job file another program changed since it was read asks
/// first; `n` keeps the file, `y` writes the session's job.
#[test]
fn saving_over_a_file_changed_on_disk_asks_first() {
    let dir = scorbot_copy("conflict");
    let (mut s, robot) = session(&dir);
    let file = dir.join("jobs/pick-and-place.toml");
    edit_blend(&mut s, &robot);
    typed(&mut s, &robot, "0.03");
    press(&mut s, &robot, &[KeyCode::Enter]);
    let theirs = format!(
        "{}\n# written by another program\n",
        std::fs::read_to_string(&file).unwrap_or_default()
    );
    assert!(std::fs::write(&file, &theirs).is_ok());
    press(&mut s, &robot, &[KeyCode::Char('s')]);
    assert_eq!(s.overlay, Overlay::ConfirmOverwrite);
    assert!(render(&s, &robot, 100, 30).contains("changed on disk"));
    press(&mut s, &robot, &[KeyCode::Char('n')]);
    assert_eq!(
        std::fs::read_to_string(&file).ok().as_deref(),
        Some(theirs.as_str())
    );
    assert!(s.document.is_dirty());
    press(&mut s, &robot, &[KeyCode::Char('s'), KeyCode::Char('y')]);
    let saved = std::fs::read_to_string(&file).unwrap_or_default();
    assert!(
        saved.contains("blend = 0.03") && !saved.contains("another program"),
        "{saved}"
    );
    assert!(!s.document.is_dirty());
    // Saved: the file is the session's again, s writes without asking.
    press(&mut s, &robot, &[KeyCode::Char('s')]);
    assert_eq!(s.overlay, Overlay::None);
}

/// Issue 18, item 11: a generated job has no file, so its plan's errors name none (not
/// `unsaved-job.toml:18`).
#[test]
fn a_generated_jobs_errors_name_no_file() {
    use trajgen::io::job::Target;
    let (s, robot) = open_bundled("ur5.urdf");
    assert!(s.document.path().is_none());
    assert_eq!(s.document.job().file, None);
    let mut far = s.document.job().clone();
    match far.waypoints.last_mut().map(|w| &mut w.target) {
        Some(Target::Position(p)) => p[0] = 30.0,
        Some(Target::Joints(q)) => q[0] = 300.0,
        other => panic!("{other:?}"),
    }
    let error = match plan(&far, &robot, &PlanOptions::default()) {
        Ok(_) => panic!("30 m away was planned"),
        Err(e) => e.to_string(),
    };
    assert!(!error.contains("unsaved-job"), "{error}");
}

/// Issue 18, navigation: `]` `[` put the time cursor on the next / previous waypoint or event
/// (every event's time among them), `m` `M` select a margin row and put the cursor on its
/// worst sample, `+` `-` `0` zoom the plots' time axis around the cursor.
#[test]
fn the_cursor_jumps_to_waypoints_events_and_worst_samples_and_the_plots_zoom() {
    let dir = scorbot_copy("navigate");
    let (mut s, robot) = session(&dir);
    let Some(view) = s.view.clone() else {
        panic!("no plan");
    };
    let marks = view.marks();
    assert!(marks.len() >= view.waypoints.len(), "{marks:?}");
    let mut visited = vec![s.cursor];
    for _ in 0..marks.len() + 1 {
        press(&mut s, &robot, &[KeyCode::Char(']')]);
        visited.push(s.cursor);
    }
    for (name, t) in &view.events {
        assert!(
            visited.contains(t),
            "{name} at {t} not visited: {visited:?}"
        );
    }
    // The waypoints passed in order: each mark is where the tool comes nearest to a waypoint.
    let times = view.waypoint_times();
    assert_eq!(times.len(), view.waypoints.len());
    assert!(times.windows(2).all(|w| w[0] <= w[1]), "{times:?}");
    let k = view.index_at(times[2]);
    let d: f64 = (0..3)
        .map(|i| (view.series.xyz[k][i] - view.waypoints[2][i]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(d <= view.blends[2] + 1e-9, "{d}");
    assert_eq!(s.cursor, view.duration, "the last mark is the end");
    press(&mut s, &robot, &[KeyCode::Char('[')]);
    assert!(s.cursor < view.duration);
    // m: the first margin row (q1), its worst sample; M from there: the last row (z).
    press(&mut s, &robot, &[KeyCode::Char('m')]);
    assert_eq!(s.margin, Some(0));
    assert_eq!(Some(s.cursor), view.margins[0].worst_time);
    press(&mut s, &robot, &[KeyCode::Char('M')]);
    let last = view.margins.len() - 1;
    assert_eq!(s.margin, Some(last));
    assert_eq!(Some(s.cursor), view.margins[last].worst_time);
    // Zoom: a quarter of the motion around the cursor, on the plot's time axis.
    press(&mut s, &robot, &[KeyCode::Char('+'), KeyCode::Char('+')]);
    let Some([a, b]) = s.window() else {
        panic!("no zoom");
    };
    assert!((b - a - view.duration / 4.0).abs() < 1e-9 && a <= s.cursor && s.cursor <= b);
    let screen = render(&s, &robot, 100, 30);
    assert!(screen.contains(&format!("{b:.2}")), "{b}:\n{screen}");
    press(&mut s, &robot, &[KeyCode::Char('-')]);
    assert!(
        s.window()
            .is_some_and(|[a, b]| (b - a - view.duration / 2.0).abs() < 1e-9)
    );
    press(&mut s, &robot, &[KeyCode::Char('0')]);
    assert_eq!(s.window(), None);
}

/// The text of the reversed (selected) cells in the left `width` columns of the screen.
fn selected_text(s: &Session, robot: &RuntimeRobot, width: u16, height: u16, left: u16) -> String {
    let mut terminal = match Terminal::new(TestBackend::new(width, height)) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    let evaluation = Evaluation::new(robot, &s.jog.q, 1);
    if let Err(e) = terminal.draw(|f| screen::draw(f, s, robot, &evaluation)) {
        panic!("{e}");
    }
    let buffer = terminal.backend().buffer().clone();
    let mut text = String::new();
    // Below the title and the tabs (the focused tab is reversed too).
    for y in 2..height {
        for x in 0..left {
            let cell = &buffer[(x, y)];
            if cell.modifier.contains(ratatui::style::Modifier::REVERSED) {
                text.push_str(cell.symbol());
            }
        }
    }
    text
}

/// Issue 18, item 8: at 80×24 the 7-axis iiwa's session keeps every panel reachable and the
/// selected cell in sight: on every row and column of every panel the reversed cell on screen
/// is the selected field's value (its start, where the column is narrower).
#[test]
fn the_iiwa_at_80_by_24_keeps_every_selection_in_sight() {
    let (mut s, robot) = open_bundled("iiwa7.toml");
    deliver(&mut s, &robot);
    s.clock_ms = Some(1.0);
    let mut seen = Vec::new();
    for _ in 0..s.panels().len() {
        let panel = s.panel;
        seen.push(panel);
        press(&mut s, &robot, &[KeyCode::Home]);
        let rows = s.table_rows(&robot);
        for (r, row) in rows.iter().enumerate() {
            for _ in 0..s.col {
                press(&mut s, &robot, &[KeyCode::Left]);
            }
            for c in 0..row.len() {
                assert_eq!((s.row, s.col.min(row.len() - 1)), (r, c));
                let Some(field) = s.selected(&robot) else {
                    panic!("{panel:?} row {r} col {c}: nothing selected");
                };
                let value = field
                    .value
                    .strip_prefix("(default) ")
                    .unwrap_or(&field.value);
                let shown = match &field.note {
                    Some(note) => format!("{value} ({note})"),
                    None => value.to_string(),
                };
                // The reversed cell (blank for an empty value) starts the value.
                let raw = selected_text(&s, &robot, 80, 24, 40);
                let selected = raw.trim();
                assert!(
                    !raw.is_empty() && shown.starts_with(selected),
                    "{panel:?} row {r} col {c}: {shown:?} shown as {selected:?}\n{}",
                    render(&s, &robot, 80, 24)
                );
                if panel == Panel::Waypoints {
                    press(&mut s, &robot, &[KeyCode::Right]);
                }
            }
            if panel == Panel::Waypoints {
                // Back to the first column, then the next row.
                for _ in 0..row.len() {
                    press(&mut s, &robot, &[KeyCode::Left]);
                }
            }
            press(&mut s, &robot, &[KeyCode::Down]);
        }
        press(&mut s, &robot, &[KeyCode::Tab]);
    }
    assert_eq!(seen, s.panels());
}

/// Issue 18, item 11: a job file with an error opens to be fixed, not refused: its lines the
/// only panel, the selection on the line the error names, the error in the notes overlay,
/// nothing planned; the line edited, the file reads as a job and is planned; `s` saves it
/// with its comments.
#[test]
fn a_job_file_with_an_error_opens_to_be_fixed_in_the_session() {
    let dir = scorbot_copy("broken");
    let file = dir.join("jobs/pick-and-place.toml");
    let good = std::fs::read_to_string(&file).unwrap_or_default();
    let broken = good.replacen("blend = 0.1", "blend = -1", 1);
    assert_ne!(broken, good);
    assert!(std::fs::write(&file, &broken).is_ok());
    let robot_file = dir.join("scorbot.toml");
    let robot = load(&robot_file);
    let mut s = match open_session(None, &robot_file, &robot) {
        Ok(s) => s,
        Err(e) => panic!("refused at start-up: {e}"),
    };
    assert_eq!(s.panels(), vec![Panel::File]);
    assert!(!s.replan && s.view.is_none());
    assert_eq!(s.overlay, Overlay::Notes { scroll: 0 });
    let screen = render(&s, &robot, 100, 30);
    assert!(
        screen.contains("the job file has errors") && screen.contains("blend"),
        "{screen}"
    );
    // The selection is on the line with the error.
    assert_eq!(
        s.selected(&robot).map(|f| f.value),
        Some("blend = -1".to_string())
    );
    // A line that still does not read: the new error, still no plan.
    press(&mut s, &robot, &[KeyCode::Esc, KeyCode::Enter]);
    typed(&mut s, &robot, "blend = -2");
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert!(s.repair.is_some() && !s.replan);
    assert!(
        s.message
            .as_ref()
            .is_some_and(|m| m.error && m.text.contains("-2")),
        "{:?}",
        s.message
    );
    // Fixed: the job is read and planned, unsaved.
    press(&mut s, &robot, &[KeyCode::Enter]);
    typed(&mut s, &robot, "blend = 0.05");
    press(&mut s, &robot, &[KeyCode::Enter]);
    assert!(s.repair.is_none(), "{:?}", s.message);
    assert!(s.replan && s.document.is_dirty());
    assert_eq!(s.document.job().waypoints[1].blend, 0.05);
    assert_eq!(
        std::fs::read_to_string(&file).ok().as_deref(),
        Some(broken.as_str())
    );
    press(&mut s, &robot, &[KeyCode::Char('s')]);
    let saved = std::fs::read_to_string(&file).unwrap_or_default();
    assert_eq!(saved, good.replacen("blend = 0.1", "blend = 0.05", 1));
}

/// Issue 18, item 11: a line a job file must not have is deleted with `d`; a file saved
/// while it has errors keeps them (`s` writes the text as it is).
#[test]
fn a_bad_line_is_deleted_and_a_file_with_errors_can_be_saved() {
    let dir = scorbot_copy("bogus");
    let file = dir.join("jobs/pick-and-place.toml");
    let good = std::fs::read_to_string(&file).unwrap_or_default();
    let broken = format!("bogus_key = 1\n{good}");
    assert!(std::fs::write(&file, &broken).is_ok());
    let robot_file = dir.join("scorbot.toml");
    let robot = load(&robot_file);
    let mut s = match open_session(None, &robot_file, &robot) {
        Ok(s) => s,
        Err(e) => panic!("refused at start-up: {e}"),
    };
    assert!(s.repair.is_some());
    press(
        &mut s,
        &robot,
        &[KeyCode::Esc, KeyCode::Home, KeyCode::Char('a')],
    );
    typed(&mut s, &robot, "# a comment");
    press(&mut s, &robot, &[KeyCode::Enter, KeyCode::Char('s')]);
    let saved = std::fs::read_to_string(&file).unwrap_or_default();
    assert!(saved.starts_with("bogus_key = 1\n# a comment\n"), "{saved}");
    press(&mut s, &robot, &[KeyCode::Home, KeyCode::Char('d')]);
    assert!(s.repair.is_none(), "{:?}", s.message);
    assert!(s.replan);
}
