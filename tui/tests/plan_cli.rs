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
        assert!(r <= 1.0, "{key} = {r}");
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
