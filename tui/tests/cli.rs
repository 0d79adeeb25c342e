//! The `trajtui` binary end to end: `kin` output, its errors and exit codes, the
//! non-terminal session, and `ptp` at the edges of the f64 range.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;
use trajgen::{Kinematics, LoadOptions, PoseData, RuntimeRobot};

/// The workspace root: the binary runs there, so robot paths read `robots/...`.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn trajtui(args: &[&str]) -> Output {
    match Command::new(env!("CARGO_BIN_EXE_trajtui"))
        .args(args)
        .current_dir(root())
        .output()
    {
        Ok(output) => output,
        Err(e) => panic!("cannot run trajtui: {e}"),
    }
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Run a command that must fail with `code`, and return its stderr (checked: one `error: ` line
/// and no panic).
fn failing(args: &[&str], code: i32) -> String {
    let o = trajtui(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(code), "{args:?}: stderr {err}");
    assert!(err.starts_with("error: "), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(o.stdout.is_empty(), "{args:?}: printed {}", stdout(&o));
    err
}

/// `trajtui kin ROBOT --q Q --json` plus `extra`, parsed.
fn kin(robot: &str, q: &[f64], extra: &[&str]) -> Value {
    let q: Vec<String> = q.iter().map(|v| v.to_string()).collect();
    let q = q.join(",");
    let mut args = vec!["kin", robot, "--q", q.as_str(), "--json"];
    args.extend_from_slice(extra);
    let o = trajtui(&args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    let text = stdout(&o);
    assert_eq!(
        text.trim_end().lines().count(),
        1,
        "one JSON object on one line: {text}"
    );
    match serde_json::from_str(&text) {
        Ok(v) => v,
        Err(e) => panic!("not JSON ({e}): {text}"),
    }
}

fn numbers(v: &Value) -> Vec<f64> {
    match v.as_array() {
        Some(items) => items
            .iter()
            .map(|x| x.as_f64().unwrap_or(f64::NAN))
            .collect(),
        None => panic!("not an array: {v}"),
    }
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    match v.as_array() {
        Some(rows) => rows.iter().map(numbers).collect(),
        None => panic!("not a matrix: {v}"),
    }
}

fn assert_close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b}");
}

#[test]
fn scorbot_at_zero_matches_the_dh_table() {
    let v = kin("robots/scorbot.toml", &[0.0, 0.0, 0.0], &[]);
    assert_eq!(v["dof"], 3);
    assert_eq!(v["task"], "position");
    assert_eq!(v["order"], 1);
    assert_eq!(numbers(&v["q"]), [0.0, 0.0, 0.0]);
    // Standard DH, A_i = Rz(q_i)·Tz(d_i)·Tx(a_i)·Rx(α_i), by hand at q = 0:
    //   A1: frame 1 at (a1, 0, d1) = (0.05, 0, 0.3585), rotated by Rx(-π/2), whose third column
    //       (0, 1, 0) puts the frame-1 z axis along base +y (frame-1 x stays base x);
    //   A2: d2 = -0.037 along frame-1 z = base y, then a2 = 0.3 along base x (q2 = 0);
    //   A3: a3 = 0.25 along base x (α2 = 0, q3 = 0).
    //   position = (0.05 + 0.3 + 0.25, -0.037, 0.3585) = (0.6, -0.037, 0.3585).
    let p = numbers(&v["position"]);
    for (got, want) in p.iter().zip([0.6, -0.037, 0.3585]) {
        assert_close(*got, want, 1e-12, "position");
    }
    assert_eq!(numbers(&v["task_value"]), p);
    // Rotation Rx(-π/2): rows (1,0,0), (0,0,1), (0,-1,0); roll -π/2.
    let r = matrix(&v["rotation"]);
    let want = [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]];
    for (row, want) in r.iter().zip(want) {
        for (got, want) in row.iter().zip(want) {
            assert_close(*got, want, 1e-12, "rotation");
        }
    }
    let rpy = numbers(&v["rpy"]);
    for (got, want) in rpy.iter().zip([-std::f64::consts::FRAC_PI_2, 0.0, 0.0]) {
        assert_close(*got, want, 1e-12, "rpy");
    }
    assert_eq!(matrix(&v["jacobian"]).len(), 3);
    assert_eq!(matrix(&v["geometric_jacobian"]).len(), 6);
    assert!(
        v.get("hessian").is_none() && v.get("third").is_none(),
        "order 1 has no hessian: {v}"
    );
}

/// Central differences of `kin` positions, joint by joint.
fn finite_difference_jacobian(robot: &str, q: &[f64], key: &str, extra: &[&str]) -> Vec<Vec<f64>> {
    let h = 1e-6;
    let m = numbers(&kin(robot, q, extra)[key]).len();
    let mut jac = vec![vec![0.0; q.len()]; m];
    for j in 0..q.len() {
        let mut plus = q.to_vec();
        let mut minus = q.to_vec();
        plus[j] += h;
        minus[j] -= h;
        let p = numbers(&kin(robot, &plus, extra)[key]);
        let n = numbers(&kin(robot, &minus, extra)[key]);
        for i in 0..m {
            jac[i][j] = (p[i] - n[i]) / (2.0 * h);
        }
    }
    jac
}

#[test]
fn scorbot_jacobian_equals_finite_differences() {
    let q = [0.3, -0.6, 0.4];
    let v = kin("robots/scorbot.toml", &q, &[]);
    let jacobian = matrix(&v["jacobian"]);
    let fd = finite_difference_jacobian("robots/scorbot.toml", &q, "position", &[]);
    for (row, fd_row) in jacobian.iter().zip(&fd) {
        for (a, b) in row.iter().zip(fd_row) {
            assert_close(*a, *b, 1e-6, "jacobian vs finite differences");
        }
    }
    // The linear rows of the geometric Jacobian are the position Jacobian.
    for (row, g) in jacobian.iter().zip(matrix(&v["geometric_jacobian"])) {
        for (a, b) in row.iter().zip(g) {
            assert_close(*a, b, 1e-12, "geometric jacobian, linear rows");
        }
    }
}

#[test]
fn ur5_pose_jacobian_equals_finite_differences() {
    let q = [0.3, -1.1, 1.2, -0.4, 0.8, 0.5];
    let v = kin("robots/ur5.urdf", &q, &["--tip", "tool0"]);
    assert_eq!(v["task"], "pose");
    let task = numbers(&v["task_value"]);
    assert_eq!(task.len(), 6);
    assert_eq!(
        numbers(&v["rpy"]),
        task[3..].to_vec(),
        "pose robots report the task's rpy"
    );
    let fd = finite_difference_jacobian("robots/ur5.urdf", &q, "task_value", &["--tip", "tool0"]);
    for (row, fd_row) in matrix(&v["jacobian"]).iter().zip(&fd) {
        for (a, b) in row.iter().zip(fd_row) {
            assert_close(*a, *b, 1e-6, "ur5 jacobian vs finite differences");
        }
    }
}

#[test]
fn higher_orders_are_full_symmetric_tensors() {
    let q = [0.2, -0.4, 0.9];
    let v = kin("robots/scorbot.toml", &q, &["--order", "3"]);
    let hessian = v["hessian"].as_array().map(Vec::len);
    assert_eq!(hessian, Some(3));
    let h = |i: usize, j: usize, k: usize| v["hessian"][i][j][k].as_f64().unwrap_or(f64::NAN);
    let t = |i: usize, j: usize, k: usize, l: usize| {
        v["third"][i][j][k][l].as_f64().unwrap_or(f64::NAN)
    };
    // Finite differences of the Jacobian give the Hessian.
    let step = 1e-6;
    for k in 0..3 {
        let mut plus = q;
        let mut minus = q;
        plus[k] += step;
        minus[k] -= step;
        let jp = matrix(&kin("robots/scorbot.toml", &plus, &[])["jacobian"]);
        let jm = matrix(&kin("robots/scorbot.toml", &minus, &[])["jacobian"]);
        for i in 0..3 {
            for j in 0..3 {
                assert_close(
                    h(i, j, k),
                    (jp[i][j] - jm[i][j]) / (2.0 * step),
                    1e-6,
                    "hessian vs differences",
                );
            }
        }
    }
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..3 {
                assert_eq!(h(i, j, k), h(i, k, j));
                for l in 0..3 {
                    assert_eq!(t(i, j, k, l), t(i, l, j, k));
                    assert_eq!(t(i, j, k, l), t(i, k, j, l));
                }
            }
        }
    }
    let v0 = kin("robots/scorbot.toml", &q, &["--order", "0"]);
    assert!(
        v0.get("jacobian").is_none(),
        "order 0 has no jacobian: {v0}"
    );
    assert!(v0.get("geometric_jacobian").is_some());
}

#[test]
fn text_table_without_json() {
    let o = trajtui(&["kin", "robots/scorbot.toml", "--q", "0,0,0"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for needle in [
        "position",
        "0.600000",
        "-0.037000",
        "jacobian (3×3)",
        "geometric jacobian (6×3)",
    ] {
        assert!(text.contains(needle), "{needle:?} missing from\n{text}");
    }
}

#[test]
fn wrong_joint_count_is_a_usage_error_naming_the_joints() {
    let err = failing(&["kin", "robots/scorbot.toml", "--q", "0,0", "--json"], 2);
    assert!(
        err.contains("3 joints") && err.contains("expected 3 values"),
        "{err}"
    );
    assert!(err.contains("q1, q2, q3"), "{err}");
}

#[test]
fn a_bad_number_is_a_usage_error_naming_it() {
    let err = failing(
        &["kin", "robots/scorbot.toml", "--q", "0,zero,0", "--json"],
        2,
    );
    assert!(err.contains("`zero`") && err.contains("item 2"), "{err}");
    let err = failing(&["kin", "robots/scorbot.toml", "--q", "0,,0"], 2);
    assert!(err.contains("item 2 is empty"), "{err}");
    failing(&["kin", "robots/scorbot.toml", "--q", "0,inf,0"], 2);
    failing(
        &["kin", "robots/scorbot.toml", "--q", "0,0,0", "--order", "4"],
        2,
    );
    failing(
        &[
            "kin",
            "robots/scorbot.toml",
            "--q",
            "0,0,0",
            "--tip",
            "tool0",
        ],
        2,
    );
}

#[test]
fn an_unknown_tip_is_a_file_error_naming_the_tip() {
    let q = "0,0,0,0,0,0";
    let err = failing(
        &[
            "kin",
            "robots/ur5.urdf",
            "--q",
            q,
            "--tip",
            "no_such_link",
            "--json",
        ],
        1,
    );
    assert!(err.contains("no_such_link"), "{err}");
    assert!(err.contains("robots/ur5.urdf"), "{err}");
}

#[test]
fn missing_and_malformed_files_are_file_errors() {
    let err = failing(
        &["kin", "robots/no-such-robot.toml", "--q", "0", "--json"],
        1,
    );
    assert!(err.contains("robots/no-such-robot.toml"), "{err}");
    let dir = std::env::temp_dir().join(format!("trajtui-cli-{}", std::process::id()));
    assert!(std::fs::create_dir_all(&dir).is_ok());
    let bad = dir.join("bad.toml");
    assert!(std::fs::write(&bad, "name = \"bad\"\n[[joints]]\ntype = \"revolut\"\n").is_ok());
    let bad = bad.to_string_lossy().into_owned();
    let err = failing(&["kin", &bad, "--q", "0"], 1);
    assert!(
        err.contains("bad.toml:3:") && err.contains("revolut"),
        "{err}"
    );
    failing(&[&bad], 1);
    failing(&["robots/no-such-robot.toml"], 1);
}

/// The three numbers after `label` on its line of `text`.
fn numbers_after(text: &str, label: &str) -> Vec<f64> {
    let line = text
        .lines()
        .find(|l| l.starts_with(label))
        .unwrap_or_default();
    line[label.len().min(line.len())..]
        .split_whitespace()
        .filter_map(|s| s.parse().ok())
        .collect()
}

#[test]
fn the_session_prints_text_once_without_a_terminal() {
    let o = trajtui(&["robots/scorbot.toml"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    let robot =
        match RuntimeRobot::from_file(&root().join("robots/scorbot.toml"), &LoadOptions::default())
        {
            Ok(r) => r,
            Err(e) => panic!("{e}"),
        };
    // The tool where the motion starts: the Scorbot's default job, the pick and place, gives
    // its start_joints (not the middle of every joint's range: a singular pose).
    let job =
        match trajgen::io::job::Job::from_file(&root().join("robots/jobs/pick-and-place.toml")) {
            Ok(j) => j,
            Err(e) => panic!("{e}"),
        };
    let start = job.start_joints.unwrap_or_default();
    assert_eq!(start, [-2.0, -0.6, 1.2]);
    let mut pose = PoseData::new(robot.dof());
    robot.pose(&start, &mut pose);
    let shown = numbers_after(&text, "tool position");
    assert_eq!(shown.len(), 3, "{text}");
    for (got, want) in shown.iter().zip(pose.position()) {
        assert_close(*got, want, 1e-6, "tool position");
    }
    for needle in ["revolute", "jacobian", "smallest singular value"] {
        assert!(text.contains(needle), "{needle:?} missing from\n{text}");
    }
    for joint in &robot.description().joints {
        assert!(
            text.contains(&joint.name),
            "joint {} missing from\n{text}",
            joint.name
        );
    }
}

#[test]
fn a_job_file_shows_its_robot() {
    let dir = std::env::temp_dir().join(format!("trajtui-job-{}", std::process::id()));
    assert!(std::fs::create_dir_all(&dir).is_ok());
    let robot = root().join("robots/scorbot.toml");
    let job = dir.join("job.toml");
    let text = format!(
        "robot = {:?}\nplanner = \"lswb\"\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n\
         [[waypoints]]\nposition = [0.4, 0.2, 0.5]\n",
        robot.to_string_lossy()
    );
    assert!(std::fs::write(&job, text).is_ok());
    let o = trajtui(&[&job.to_string_lossy()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    // The robot, then the job and its plan's summary and verdict.
    assert!(out.contains("tool position"), "{out}");
    assert!(out.contains("planner lswb, 2 waypoints"), "{out}");
    assert!(
        out.contains("plan: lswb, duration ") && out.contains("feasible"),
        "{out}"
    );
}

/// Without a terminal the session exits as `trajtui plan` does: 1 (after the summary) for a job
/// whose plan fails or is infeasible; the tool is shown at the robot's `home` when the job
/// gives no start.
#[test]
fn the_session_without_a_terminal_exits_1_when_the_plan_fails() {
    let dir = std::env::temp_dir().join(format!("trajtui-failing-{}", std::process::id()));
    assert!(std::fs::create_dir_all(&dir).is_ok());
    let robot = root().join("robots/scorbot.toml");
    // Out of reach: the plan fails (the job itself is valid).
    let job = dir.join("unreachable.toml");
    let text = format!(
        "robot = {:?}\nplanner = \"lswb\"\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n\
         [[waypoints]]\nposition = [3.0, 0.2, 0.5]\n",
        robot.to_string_lossy()
    );
    assert!(std::fs::write(&job, text).is_ok());
    let o = trajtui(&[&job.to_string_lossy()]);
    let (out, err) = (stdout(&o), stderr(&o));
    assert_eq!(o.status.code(), Some(1), "{out}\n{err}");
    assert!(out.contains("plan failed: "), "{out}");
    assert!(
        err.starts_with("error: ") && !err.contains("panicked"),
        "{err}"
    );

    // A job that plans but not within a limit its sample rate can honour is refused too (a
    // rate of 1 Hz: refused up front, naming sample_rate).
    let job = dir.join("slow-rate.toml");
    let text = format!(
        "robot = {:?}\nplanner = \"lswb\"\nsample_rate = 1.0\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n\
         [[waypoints]]\nposition = [0.4, 0.2, 0.5]\n",
        robot.to_string_lossy()
    );
    assert!(std::fs::write(&job, text).is_ok());
    let o = trajtui(&[&job.to_string_lossy()]);
    let (out, err) = (stdout(&o), stderr(&o));
    assert_eq!(o.status.code(), Some(1), "{out}\n{err}");
    assert!(err.contains("sample_rate"), "{err}");

    // No start_joints: the tool at the robot file's home.
    let scorbot = match RuntimeRobot::from_file(&robot, &LoadOptions::default()) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let home = scorbot.home().unwrap_or_default().to_vec();
    assert_eq!(home, [0.0, -0.6, 1.2]);
    let job = dir.join("home.toml");
    let text = format!(
        "robot = {:?}\nplanner = \"lswb\"\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n\
         [[waypoints]]\nposition = [0.4, 0.2, 0.5]\n",
        robot.to_string_lossy()
    );
    assert!(std::fs::write(&job, text).is_ok());
    let o = trajtui(&[&job.to_string_lossy()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let mut pose = PoseData::new(scorbot.dof());
    scorbot.pose(&home, &mut pose);
    let shown = numbers_after(&stdout(&o), "tool position");
    assert_eq!(shown.len(), 3);
    for (got, want) in shown.iter().zip(pose.position()) {
        assert_close(*got, want, 1e-6, "tool position");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A job opened in the session is checked as `trajtui plan` checks it: a job that cannot be
/// planned is refused with its file, line and key (exit 1), not shown as if it were fine.
#[test]
fn an_invalid_job_file_is_refused_with_exit_1() {
    let dir = std::env::temp_dir().join(format!("trajtui-badjob-{}", std::process::id()));
    assert!(std::fs::create_dir_all(&dir).is_ok());
    let robot = root().join("robots/scorbot.toml");
    for (name, rest, words) in [
        (
            "no-waypoints.toml",
            "",
            "waypoints: planner = \"lswb\" needs at least 2",
        ),
        (
            "bad-blend.toml",
            "[[waypoints]]\nposition = [0.4, -0.1, 0.3]\nblend = -1\n[[waypoints]]\nposition = [0.4, 0.2, 0.5]\n",
            "bad-blend.toml:5: waypoints[0].blend: the blend radius must be",
        ),
        (
            "pose.toml",
            "[[waypoints]]\nposition = [0.4, -0.1, 0.3]\nrpy = [0, 0, 0]\n[[waypoints]]\nposition = [0.4, 0.2, 0.5]\n",
            "pose.toml:5: waypoints[0].rpy: the robot's task is a position only",
        ),
    ] {
        let job = dir.join(name);
        let text = format!(
            "robot = {:?}\nplanner = \"lswb\"\n{rest}",
            robot.to_string_lossy()
        );
        assert!(std::fs::write(&job, text).is_ok());
        let err = failing(&[&job.to_string_lossy()], 1);
        assert!(err.contains(words), "{name}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The edges of the f64 range: the three inputs give exact profiles (the tiny
/// distance used to come out 4× too long, the other two failed with an internal
/// root-solver message); a profile longer than f64::MAX seconds and an invalid value are
/// refusals, `error: ...` with exit code 1, naming the parameter; a missing limit or a
/// value that is not a number is a command-line error, exit code 2.
#[test]
fn ptp_at_the_edges_is_exact_or_a_refusal() {
    for (x, limit) in [("1e-162", "1"), ("5e-324", "1"), ("1e308", "1e308")] {
        let o = trajtui(&[
            "ptp", x, "--vmax", limit, "--amax", limit, "--jmax", limit, "--json",
        ]);
        assert!(o.status.success(), "{x}: {}", stderr(&o));
        let v: Value = match serde_json::from_slice(&o.stdout) {
            Ok(v) => v,
            Err(e) => panic!("{x}: not JSON ({e}): {}", stdout(&o)),
        };
        assert_eq!(v["case"], 13, "{x}");
        let tau: Vec<f64> = v["tau"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(Value::as_f64)
            .collect();
        // Rest to rest with neither vmax nor amax reached: x = 2·j·τ³ with τ = τ1 = τ3 =
        // τ5 = τ7 (τ³ itself underflows for the subnormal distance, so compare τ).
        let (x, j): (f64, f64) = match (x.parse(), limit.parse()) {
            (Ok(x), Ok(j)) => (x, j),
            _ => panic!("not numbers: {x} {limit}"),
        };
        assert_eq!(tau.len(), 7);
        let expected = x.cbrt() * 0.5f64.cbrt() / j.cbrt();
        assert!(
            ((tau[0] - expected) / expected).abs() < 1e-15,
            "{x:e}: tau {tau:?}"
        );
        let duration = v["duration"].as_f64().unwrap_or(f64::NAN);
        assert!(
            ((duration - 4.0 * tau[0]) / duration).abs() < 1e-15,
            "{x:e}: {duration}"
        );
    }
    for (args, needle) in [
        (
            &[
                "ptp", "1e308", "--vmax", "1e-308", "--amax", "1", "--jmax", "1",
            ][..],
            "`vmax`",
        ),
        (
            &["ptp", "-1", "--vmax", "1", "--amax", "1", "--jmax", "1"][..],
            "`distance`",
        ),
    ] {
        let err = failing(args, 1);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("converge"), "{err}");
    }
    for args in [
        &["ptp", "1", "--amax", "1", "--jmax", "1"][..],
        &["ptp", "1", "--vmax", "fast", "--amax", "1", "--jmax", "1"][..],
    ] {
        assert_eq!(trajtui(args).status.code(), Some(2), "{args:?}");
    }
}
