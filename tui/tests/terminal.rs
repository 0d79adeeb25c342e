//! A scripted session in a real terminal: tmux runs `trajtui` on a temporary copy of
//! `robots/scorbot.toml` and its default job (the pick and place), changes a blend radius,
//! sees the motion time change on the screen, saves, quits, and the saved file keeps its
//! comments; and SIGTERM ends a session with the terminal restored. `.ci/run` installs tmux
//! and `pgrep` (procps) when they are missing; without them these tests fail (they never pass
//! by doing nothing).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::thread::sleep;
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn tmux(args: &[&str]) -> String {
    match Command::new("tmux").args(args).output() {
        Ok(o) => String::from_utf8_lossy(&o.stdout).into_owned(),
        Err(e) => panic!("tmux is needed for this test (.ci/run installs it): {e}"),
    }
}

/// The screen as text.
fn screen(session: &str) -> String {
    tmux(&["capture-pane", "-p", "-t", session])
}

/// The motion time on the status line ("… 5.767 s …" after the planner's name).
fn motion_time(text: &str) -> Option<f64> {
    let line = text
        .lines()
        .find(|l| l.contains("lswb") && l.contains(" s"))?;
    let after = &line[line.find("lswb")?..];
    after
        .split_whitespace()
        .zip(after.split_whitespace().skip(1))
        .find(|(_, unit)| *unit == "s" || unit.starts_with("s,") || unit.starts_with("s "))
        .and_then(|(n, _)| {
            n.trim_start_matches(|c: char| !c.is_ascii_digit())
                .parse()
                .ok()
        })
}

/// Wait until `ok` holds for the screen (or fail after `secs`).
fn wait_for(session: &str, secs: u64, what: &str, ok: impl Fn(&str) -> bool) -> String {
    let start = Instant::now();
    loop {
        let text = screen(session);
        if ok(&text) {
            return text;
        }
        if start.elapsed() > Duration::from_secs(secs) {
            let _ = tmux(&["kill-session", "-t", session]);
            panic!("timed out waiting for {what}; the screen:\n{text}");
        }
        sleep(Duration::from_millis(100));
    }
}

fn keys(session: &str, keys: &[&str]) {
    for k in keys {
        tmux(&["send-keys", "-t", session, k]);
        sleep(Duration::from_millis(60));
    }
}

/// A fresh copy of `robots/scorbot.toml` and its default job in a temporary folder named
/// after `name` and this process.
fn scorbot_copy(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trajtui-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    assert!(std::fs::create_dir_all(dir.join("jobs")).is_ok());
    for file in ["scorbot.toml", "jobs/pick-and-place.toml"] {
        assert!(std::fs::copy(root().join("robots").join(file), dir.join(file)).is_ok());
    }
    dir
}

/// A detached tmux session `session`, 120×36, running `command`.
fn start(session: &str, command: &str) {
    tmux(&[
        "new-session",
        "-d",
        "-s",
        session,
        "-x",
        "120",
        "-y",
        "36",
        command,
    ]);
}

#[test]
fn edit_a_blend_radius_watch_the_motion_time_change_save_and_quit() {
    let dir = scorbot_copy("terminal");
    let job = dir.join("jobs/pick-and-place.toml");
    let original = std::fs::read_to_string(&job).unwrap_or_default();
    let session = format!("trajtui-test-{}", std::process::id());
    let command = format!(
        "{} {}",
        env!("CARGO_BIN_EXE_trajtui"),
        dir.join("scorbot.toml").display()
    );
    start(&session, &command);
    let first = wait_for(&session, 60, "the first plan", |t| motion_time(t).is_some());
    let before = motion_time(&first).unwrap_or(f64::NAN);
    // Waypoint 1's blend: down one row, right to the blend column (target kind, x, y, z,
    // blend), edit.
    keys(
        &session,
        &["Down", "Right", "Right", "Right", "Right", "Enter"],
    );
    keys(&session, &["BSpace"; 8]);
    keys(&session, &["0", ".", "0", "2", "Enter"]);
    let edited = wait_for(&session, 60, "the re-plan", |t| {
        motion_time(t).is_some_and(|m| (m - before).abs() > 1e-3)
    });
    let after = motion_time(&edited).unwrap_or(f64::NAN);
    assert!(edited.contains("[modified]"), "{edited}");
    keys(&session, &["s"]);
    wait_for(&session, 10, "the save", |t| t.contains("saved"));
    keys(&session, &["q"]);
    let start = Instant::now();
    while Command::new("tmux")
        .args(["has-session", "-t", &session])
        .status()
        .is_ok_and(|s| s.success())
    {
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "trajtui did not quit"
        );
        sleep(Duration::from_millis(100));
    }
    let saved = std::fs::read_to_string(&job).unwrap_or_default();
    assert_ne!(saved, original, "nothing saved");
    // Comments and the other keys kept; the second waypoint's blend is the new value.
    for line in original.lines().filter(|l| l.trim_start().starts_with('#')) {
        assert!(saved.contains(line), "comment {line:?} lost:\n{saved}");
    }
    let table: toml::Table = match saved.parse() {
        Ok(t) => t,
        Err(e) => panic!("{e}\n{saved}"),
    };
    let blend = table["waypoints"]
        .as_array()
        .and_then(|w| w.get(1))
        .and_then(|w| w.get("blend"))
        .and_then(toml::Value::as_float);
    assert_eq!(blend, Some(0.02), "{saved}");
    assert!(before.is_finite() && after.is_finite() && before != after);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 18, item 11: SIGTERM ends the session as `q` does: the terminal is back in its normal
/// screen with the cursor shown (tmux's `alternate_on` 0, `cursor_flag` 1), and trajtui exits 0.
/// A shell runs it and stays, so the pane can be read after it ends.
#[test]
fn sigterm_restores_the_terminal() {
    let dir = scorbot_copy("sigterm");
    let session = format!("trajtui-sigterm-{}", std::process::id());
    let command = format!(
        "sh -c '\"$0\" \"$1\"; echo \"EXITED $?\"; sleep 60' {} {}",
        env!("CARGO_BIN_EXE_trajtui"),
        dir.join("scorbot.toml").display()
    );
    start(&session, &command);
    wait_for(&session, 60, "the first plan", |t| motion_time(t).is_some());
    let flag = |name: &str| tmux(&["display", "-p", "-t", &session, &format!("#{{{name}}}")]);
    assert_eq!(
        flag("alternate_on").trim(),
        "1",
        "the session is not in the alternate screen"
    );
    let shell = flag("pane_pid");
    let child = Command::new("pgrep")
        .args(["-P", shell.trim()])
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    assert!(!child.is_empty(), "no trajtui under the shell {shell}");
    let killed = Command::new("kill").args(["-TERM", &child]).status();
    assert!(killed.is_ok_and(|s| s.success()), "kill -TERM {child}");
    let after = wait_for(&session, 10, "trajtui to end", |t| t.contains("EXITED"));
    assert!(after.contains("EXITED 0"), "{after}");
    assert_eq!(
        flag("alternate_on").trim(),
        "0",
        "left in the alternate screen"
    );
    assert_eq!(flag("cursor_flag").trim(), "1", "the cursor left hidden");
    let _ = tmux(&["kill-session", "-t", &session]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 18, items 1 and 2 in a real terminal: on the iiwa's generated job (four notes) `n`
/// lists them all, the second too; a re-plan that fails (waypoint 1 moved 3 m out) leaves no
/// "feasible" anywhere on the screen, the status line saying the plan failed.
#[test]
fn notes_are_read_with_n_and_a_failed_re_plan_shows_no_verdict() {
    let session = format!("trajtui-fail-{}", std::process::id());
    let command = format!(
        "{} {}",
        env!("CARGO_BIN_EXE_trajtui"),
        root().join("robots/iiwa7.toml").display()
    );
    start(&session, &command);
    let first = wait_for(&session, 60, "the first plan's verdict", |t| {
        motion_time(t).is_some() && t.contains("feasible")
    });
    assert!(first.contains("4 notes"), "{first}");
    keys(&session, &["n"]);
    wait_for(&session, 10, "the notes overlay", |t| {
        t.contains("notes (↑ ↓ scroll")
            && t.contains("holds a3")
            && t.contains("segment from waypoints[0]")
    });
    keys(&session, &["Escape"]);
    // Waypoint 1's x (target kind, then x): typed over with 3 m.
    keys(&session, &["Down", "Right", "Enter", "3", "Enter"]);
    let failed = wait_for(&session, 60, "the failed re-plan", |t| {
        t.contains("✗ plan failed")
    });
    assert!(!failed.contains("feasible"), "{failed}");
    let _ = tmux(&["kill-session", "-t", &session]);
}
