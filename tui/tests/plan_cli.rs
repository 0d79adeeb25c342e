//! `trajtui plan`, `trajtui check` and `trajtui ptp` as a user runs them.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn trajtui(args: &[&str]) -> Output {
    match Command::new(env!("CARGO_BIN_EXE_trajtui"))
        .args(args)
        .current_dir(root())
        .output()
    {
        Ok(o) => o,
        Err(e) => panic!("cannot run trajtui: {e}"),
    }
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trajtui-plan-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    if let Err(e) = std::fs::create_dir_all(&dir) {
        panic!("{e}");
    }
    dir
}

fn json(o: &Output) -> serde_json::Value {
    match serde_json::from_slice(&o.stdout) {
        Ok(v) => v,
        Err(e) => panic!("not JSON ({e}): {}", String::from_utf8_lossy(&o.stdout)),
    }
}

#[test]
fn ur5_joint_job_plans_feasible_and_check_accepts_its_csv() {
    let dir = scratch("ur5");
    let csv = dir.join("ur5.csv");
    let csv_arg = csv.to_string_lossy().into_owned();
    let o = trajtui(&[
        "plan",
        "robots/jobs/ur5-joint-ptp.toml",
        "-o",
        &csv_arg,
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = json(&o);
    assert_eq!(s["planner"], "ptp");
    assert_eq!(s["feasible"], true);
    for key in ["joint_velocity", "joint_acceleration", "joint_jerk"] {
        let r = s["max_ratio"][key].as_f64().unwrap_or(f64::NAN);
        assert!(r <= 1.0 + 1e-9, "{key} = {r}");
    }
    assert!(s["duration"].as_f64().unwrap_or(0.0) > 0.0);
    assert_eq!(s["events"].as_array().map(Vec::len), Some(2));
    assert!(dir.join("ur5.events.csv").exists());
    let o = trajtui(&[
        "check",
        "robots/ur5.urdf",
        &csv_arg,
        "--job",
        "robots/jobs/ur5-joint-ptp.toml",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(json(&o)["feasible"], true);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_rejects_a_trajectory_over_its_limits_and_names_the_worst_sample() {
    let dir = scratch("tight");
    let csv = dir.join("ur5.csv");
    let csv_arg = csv.to_string_lossy().into_owned();
    let o = trajtui(&["plan", "robots/jobs/ur5-joint-ptp.toml", "-o", &csv_arg]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The same samples against a job with half the acceleration limit.
    let text = match std::fs::read_to_string(root().join("robots/jobs/ur5-joint-ptp.toml")) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    let tight = text
        .replace(
            "robot = \"../ur5.urdf\"",
            &format!("robot = \"{}\"", root().join("robots/ur5.urdf").display()),
        )
        .replace("acceleration = 5.0", "acceleration = 2.5");
    let job = dir.join("tight.toml");
    if let Err(e) = std::fs::write(&job, tight) {
        panic!("{e}");
    }
    let o = trajtui(&[
        "check",
        "robots/ur5.urdf",
        &csv_arg,
        "--job",
        &job.to_string_lossy(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("infeasible") && err.contains("sample"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_jobs_fail_clearly_without_output() {
    let dir = scratch("bad");
    let csv = dir.join("out.csv");
    let csv_arg = csv.to_string_lossy().into_owned();
    let text = match std::fs::read_to_string(root().join("robots/jobs/ur5-joint-ptp.toml")) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    let robot = format!("robot = \"{}\"", root().join("robots/ur5.urdf").display());
    let cases = [
        ("negative", text.replace("jerk = 50.0", "jerk = -50.0")),
        ("nan", text.replace("jerk = 50.0", "jerk = nan")),
        ("unknown-key", text.replace("sample_rate", "sample_rat")),
        (
            "joint-count",
            text.replace(
                "joints = [0.8, -1.2, 1.2, -1.6, -1.5708, 0.5]",
                "joints = [0.8, -1.2]",
            ),
        ),
        ("truncated", text[..text.len() / 2].to_string()),
    ];
    for (name, body) in cases {
        let job = dir.join(format!("{name}.toml"));
        if let Err(e) = std::fs::write(&job, body.replace("robot = \"../ur5.urdf\"", &robot)) {
            panic!("{e}");
        }
        let o = trajtui(&["plan", &job.to_string_lossy(), "-o", &csv_arg]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{name}: succeeded");
        assert!(
            err.starts_with("error: ") && err.contains(&format!("{name}.toml")),
            "{name}: {err}"
        );
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(!csv.exists(), "{name}: wrote an output file");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn ptp_prints_the_thesis_example() {
    let o = trajtui(&[
        "ptp", "1", "--vmax", "2", "--amax", "10", "--jmax", "100", "--v0", "0.25", "--ve", "1.5",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v["case"], 3);
    let tau: Vec<f64> = v["tau"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(serde_json::Value::as_f64)
        .collect();
    assert_eq!(tau.len(), 7);
    assert!(tau[1] > 0.0 && tau[3] > 0.0 && tau[5] == 0.0);
    // A planning refusal is exit code 1 (2 is for a malformed command line).
    let o = trajtui(&[
        "ptp", "0.001", "--vmax", "2", "--amax", "10", "--jmax", "100", "--ve", "1.5",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("too short"));
}

/// The straight line (6.2) as a Cartesian point-to-point job: the 1-D optimum (≈ 1.590 s),
/// feasible with every ratio ≤ 1, and `trajtui check` accepts the CSV.
#[test]
fn straight_line_cartesian_job_plans_feasible_and_check_accepts_its_csv() {
    let dir = scratch("line");
    let csv = dir.join("line.csv");
    let csv_arg = csv.to_string_lossy().into_owned();
    let o = trajtui(&[
        "plan",
        "robots/jobs/straight-line.toml",
        "-o",
        &csv_arg,
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = json(&o);
    assert_eq!(s["feasible"], true);
    let duration = s["duration"].as_f64().unwrap_or(f64::NAN);
    assert!((duration - 1.5902).abs() < 1e-4, "duration {duration}");
    for key in [
        "joint_velocity",
        "joint_acceleration",
        "joint_jerk",
        "cartesian_velocity",
        "cartesian_acceleration",
        "cartesian_jerk",
    ] {
        let r = s["max_ratio"][key].as_f64().unwrap_or(f64::NAN);
        // At the limit to rounding (the task rates are exact, not differenced).
        assert!(r <= 1.0 + 1e-12, "{key} = {r}");
    }
    let o = trajtui(&[
        "check",
        "robots/scorbot.toml",
        &csv_arg,
        "--job",
        "robots/jobs/straight-line.toml",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

/// LSwB through the command line: the thesis pick and place (Table 6.4) is feasible, faster
/// than the thesis's 5.8325 s, and the summary lists what the planner changed.
#[test]
fn pick_and_place_lswb_plans_feasible_with_notes() {
    let o = trajtui(&["plan", "robots/jobs/pick-and-place.toml", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = json(&o);
    assert_eq!(s["planner"], "lswb");
    assert_eq!(s["feasible"], true);
    let duration = s["duration"].as_f64().unwrap_or(f64::NAN);
    assert!(duration < 5.8325, "duration {duration}");
    assert!(s["notes"].is_array(), "{s}");
}

/// The files in `dir`, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn read(path: &Path) -> String {
    match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => panic!("{}: {e}", path.display()),
    }
}

fn write(path: &Path, text: &str) {
    if let Err(e) = std::fs::write(path, text) {
        panic!("{}: {e}", path.display());
    }
}

/// The straight-line job (no events) in `dir`, with its robot path made absolute.
fn line_job(dir: &Path) -> PathBuf {
    let text = read(&root().join("robots/jobs/straight-line.toml")).replace(
        "robot = \"../scorbot.toml\"",
        &format!(
            "robot = \"{}\"",
            root().join("robots/scorbot.toml").display()
        ),
    );
    let job = dir.join("line.toml");
    write(&job, &text);
    job
}

/// A job whose content cannot be planned is exit code 1 (like a malformed file), not 2: only
/// a wrong command line is 2.
#[test]
fn unplannable_jobs_exit_1() {
    let dir = scratch("unplannable");
    let robot = root().join("robots/scorbot.toml");
    let line = read(&line_job(&dir));
    let cases = [
        (
            "coincide",
            format!(
                "robot = \"{}\"\nplanner = \"lswb\"\n[limits.cartesian]\nvelocity = 0.3\n\
                 acceleration = 1.0\njerk = 5.0\n[[waypoints]]\nposition = [0.4, 0.1, 0.3]\n\
                 [[waypoints]]\nposition = [0.4, 0.1, 0.3]\n",
                robot.display()
            ),
            "coincide",
        ),
        (
            "unreachable",
            line.replace("position = [0.4, 0.2, 0.5]", "position = [4.0, 2.0, 5.0]"),
            "out of reach",
        ),
    ];
    for (name, text, words) in cases {
        let job = dir.join(format!("{name}.toml"));
        write(&job, &text);
        let csv = dir.join(format!("{name}.csv"));
        let o = trajtui(&["plan", &job.to_string_lossy(), "-o", &csv.to_string_lossy()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{name}: {err}");
        assert!(
            err.starts_with("error: ")
                && err.contains(&format!("{name}.toml"))
                && err.contains(words),
            "{name}: {err}"
        );
        assert!(!csv.exists(), "{name}: wrote an output");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `-o` onto a FIFO, a device, a directory or a symbolic link (for the CSV or its events file)
/// is a wrong command line: refused before planning, nothing replaced or written.
#[cfg(unix)]
#[test]
fn output_onto_a_fifo_device_directory_or_link_is_refused() {
    use std::os::unix::fs::FileTypeExt;
    let dir = scratch("targets");
    let job = line_job(&dir);
    let job_arg = job.to_string_lossy().into_owned();
    let fifo = dir.join("fifo.csv");
    let made = Command::new("mkfifo").arg(&fifo).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo failed");
    let real = dir.join("real.csv");
    write(&real, "keep me");
    let link = dir.join("link.csv");
    if let Err(e) = std::os::unix::fs::symlink(&real, &link) {
        panic!("{e}");
    }
    let sub = dir.join("sub.csv");
    if let Err(e) = std::fs::create_dir(&sub) {
        panic!("{e}");
    }
    // The events file of `pair.csv` is a FIFO: the pair is refused as a whole.
    let pair_events = dir.join("pair.events.csv");
    let made = Command::new("mkfifo").arg(&pair_events).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo failed");
    let before = entries(&dir);
    for (target, words) in [
        (fifo.clone(), "FIFO"),
        (PathBuf::from("/dev/null"), "character device"),
        (sub.clone(), "directory"),
        (link.clone(), "symbolic link"),
        (
            dir.join("pair.csv"),
            "pair.events.csv: refusing to write: it is a FIFO",
        ),
    ] {
        let o = trajtui(&["plan", &job_arg, "-o", &target.to_string_lossy()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}: {err}", target.display());
        assert!(
            err.starts_with("error: -o ") && err.contains(words),
            "{err}"
        );
        assert!(
            o.stdout.is_empty(),
            "planned anyway: {}",
            String::from_utf8_lossy(&o.stdout)
        );
    }
    assert_eq!(entries(&dir), before);
    assert!(matches!(std::fs::symlink_metadata(&fifo), Ok(m) if m.file_type().is_fifo()));
    assert!(matches!(std::fs::symlink_metadata(&link), Ok(m) if m.file_type().is_symlink()));
    assert_eq!(read(&real), "keep me");
    assert!(matches!(std::fs::metadata("/dev/null"), Ok(m) if m.file_type().is_char_device()));
    // A folder that does not exist is a failed write (exit 1), not a wrong command line.
    let missing = dir.join("no/such/folder/out.csv");
    let o = trajtui(&["plan", &job_arg, "-o", &missing.to_string_lossy()]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `-o` naming the job or the robot file (however spelled, for the CSV or its events file) is
/// refused, and the file is left as it was.
#[test]
fn output_onto_the_job_or_robot_file_is_refused() {
    let dir = scratch("inputs");
    let robot = dir.join("robot.toml");
    write(&robot, &read(&root().join("robots/scorbot.toml")));
    let text = read(&root().join("robots/jobs/straight-line.toml"))
        .replace("robot = \"../scorbot.toml\"", "robot = \"robot.toml\"");
    let job = dir.join("line.toml");
    write(&job, &text);
    // A job whose name is the events file of `-o out.csv`.
    let events_job = dir.join("out.events.csv");
    write(&events_job, &text);
    let sub = dir.join("sub");
    if let Err(e) = std::fs::create_dir(&sub) {
        panic!("{e}");
    }
    let cases = [
        (job.clone(), job.clone(), "the job file"),
        (job.clone(), sub.join("../line.toml"), "the job file"),
        (job.clone(), robot.clone(), "the robot file"),
        (job.clone(), sub.join("../robot.toml"), "the robot file"),
        (
            events_job.clone(),
            dir.join("out.csv"),
            "out.events.csv is the job file",
        ),
    ];
    for (job, output, words) in cases {
        let o = trajtui(&[
            "plan",
            &job.to_string_lossy(),
            "-o",
            &output.to_string_lossy(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}: {err}", output.display());
        assert!(
            err.starts_with("error: -o ") && err.contains(words),
            "{err}"
        );
    }
    assert_eq!(read(&job), text);
    assert_eq!(read(&events_job), text);
    assert_eq!(read(&robot), read(&root().join("robots/scorbot.toml")));
    assert_eq!(
        entries(&dir),
        ["line.toml", "out.events.csv", "robot.toml", "sub"]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The CSV and its events file are one result: the events file is always written (a header
/// only without events), so no stale events survive a later run; event names are CSV-quoted.
#[test]
fn the_events_file_always_comes_with_its_csv() {
    let dir = scratch("events");
    let csv = dir.join("traj.csv");
    let events = dir.join("traj.events.csv");
    let csv_arg = csv.to_string_lossy().into_owned();
    // A run with events, whose names need quoting.
    let text = read(&root().join("robots/jobs/ur5-joint-ptp.toml"))
        .replace(
            "robot = \"../ur5.urdf\"",
            &format!("robot = \"{}\"", root().join("robots/ur5.urdf").display()),
        )
        .replace("name = \"approach\"", "name = 'approach, \"slow\"'");
    let job = dir.join("ur5.toml");
    write(&job, &text);
    let o = trajtui(&["plan", &job.to_string_lossy(), "-o", &csv_arg, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = json(&o);
    let first = &s["events"][0];
    assert_eq!(first["name"], "approach, \"slow\"");
    let lines: Vec<String> = read(&events).lines().map(str::to_string).collect();
    assert_eq!(lines.len(), 3, "{lines:?}");
    assert_eq!(lines[0], "name,waypoint,time,sample");
    let time = first["time"].as_f64().unwrap_or(f64::NAN);
    let sample = first["sample"].as_u64().unwrap_or(0);
    assert_eq!(
        lines[1],
        format!("\"approach, \"\"slow\"\"\",0,{time},{sample}")
    );
    assert!(lines[2].starts_with("gripper_close,2,"), "{lines:?}");
    // A later run without events over the same pair: the events file is rewritten, empty.
    let o = trajtui(&["plan", &line_job(&dir).to_string_lossy(), "-o", &csv_arg]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(read(&events), "name,waypoint,time,sample\n");
    assert!(
        read(&csv).starts_with("t,q1,q2,q3,"),
        "the CSV is the new run's"
    );
    assert_eq!(
        entries(&dir),
        ["line.toml", "traj.csv", "traj.events.csv", "ur5.toml"]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every bundled path-constrained job: `trajtui plan` writes a feasible CSV with its events,
/// `--json` carries the acceleration-limited estimate and the per-stage times, and `trajtui check`
/// accepts the CSV against the job's limits.
#[test]
fn bundled_pcm_jobs_plan_and_pass_check() {
    let dir = scratch("pcm");
    for (job, robot, events) in [
        ("scorbot-helix", "robots/scorbot.toml", 0),
        ("scorbot-line-pcm", "robots/scorbot.toml", 0),
        ("xy-stage-spiral", "robots/xy-stage.toml", 0),
        ("ur5-pose-line", "robots/ur5.toml", 2),
    ] {
        let path = format!("robots/jobs/{job}.toml");
        let csv = dir.join(format!("{job}.csv"));
        let csv_arg = csv.to_string_lossy().into_owned();
        let o = trajtui(&["plan", &path, "-o", &csv_arg, "--json"]);
        assert!(
            o.status.success(),
            "{job}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let s = json(&o);
        assert_eq!(s["planner"], "pcm", "{job}");
        assert_eq!(s["feasible"], true, "{job}");
        let duration = s["duration"].as_f64().unwrap_or(f64::NAN);
        // On the default 200 knots the estimate is below the motion (README).
        let estimate = s["acceleration_limited_duration"]
            .as_f64()
            .unwrap_or(f64::NAN);
        assert!(
            estimate > 0.0 && duration >= estimate,
            "{job}: {duration} vs {estimate}"
        );
        let refined = &s["acceleration_limited_refinement"];
        assert_eq!(
            refined["knots"],
            2 * s["pcm"]["knots"].as_u64().unwrap_or(0),
            "{job}"
        );
        assert!(
            refined["relative_change"]
                .as_f64()
                .is_some_and(|c| c.abs() < 1e-3),
            "{s}"
        );
        // The optimiser, or the constant bounds where they are as fast (on a line).
        assert!(
            s["pcm"]["method"] == "optimal" || s["pcm"]["method"] == "constant-bounds",
            "{job}: {}",
            s["pcm"]["method"]
        );
        for stage in [
            "grid",
            "constraints",
            "acceleration_limited",
            "motion",
            "sampling",
            "check",
        ] {
            let ms = s["pcm"]["timings_ms"][stage].as_f64().unwrap_or(-1.0);
            assert!(ms >= 0.0, "{job}: {stage} = {ms}");
        }
        assert_eq!(s["events"].as_array().map(Vec::len), Some(events), "{job}");
        let events_csv = read(&dir.join(format!("{job}.events.csv")));
        assert_eq!(
            events_csv.lines().count(),
            1 + events,
            "{job}: {events_csv}"
        );
        let o = trajtui(&["check", robot, &csv_arg, "--job", &path]);
        assert!(
            o.status.success(),
            "{job}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The text summary of a `pcm` plan names the acceleration-limited figure an estimate (never a
/// bound: on few knots it can exceed the motion's duration) and gives its change from `N` to
/// `2N` knot intervals, as `--json` does.
#[test]
fn the_pcm_summary_reports_an_estimate_with_its_change() {
    let o = trajtui(&["plan", "robots/jobs/scorbot-helix.toml"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let o = trajtui(&["plan", "robots/jobs/scorbot-helix.toml", "--json"]);
    let s = json(&o);
    let n = s["acceleration_limited_duration"]
        .as_f64()
        .unwrap_or(f64::NAN);
    let refined = &s["acceleration_limited_refinement"];
    let r = refined["duration"].as_f64().unwrap_or(f64::NAN);
    let change = refined["relative_change"].as_f64().unwrap_or(f64::NAN);
    assert!((change - (r - n) / n).abs() <= 1e-15, "{s}");
    let line = format!(
        "acceleration-limited estimate {n:.6} s on 200 knot intervals ({r:.6} s on 400, change \
         {change:+.2e}); motion by optimal ("
    );
    assert!(text.contains(&line), "{line}\n{text}");
    assert!(!text.contains("bound "), "{text}");
    let s = s.to_string();
    assert!(!s.contains("bound\""), "{s}");
}
