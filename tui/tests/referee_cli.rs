//! Issue 16, the referee, as a user meets it on the command line: `trajtui check` judges the
//! Cartesian limits from the joint columns (a CSV without task columns included, and a task
//! column that disagrees with the joints is caught), `trajtui plan` refuses a rate its check
//! cannot judge and writes nothing, and no message says "infeasible" twice.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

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

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// `csv` with the columns named in `drop` left out.
fn without_columns(csv: &str, drop: &[&str]) -> String {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| !drop.contains(&header[i]))
        .collect();
    let pick = |line: &str| {
        let fields: Vec<&str> = line.split(',').collect();
        keep.iter()
            .map(|&i| fields.get(i).copied().unwrap_or(""))
            .collect::<Vec<_>>()
            .join(",")
    };
    let mut out = pick(&header.join(","));
    out.push('\n');
    for line in lines {
        out.push_str(&pick(line));
        out.push('\n');
    }
    out
}

/// Item 3: the bundled line's CSV with its x, y, z columns removed, checked against a job
/// whose Cartesian jerk limit is 2.0 m/s³ (the line jerks at 4.45 = 2.2 ×): exit 1 naming the
/// Cartesian jerk, as with the columns. And a task column moved by 1 µm at one sample is a
/// task-column violation of that sample.
#[test]
fn check_judges_cartesian_limits_from_the_joints_with_or_without_task_columns() {
    let dir = match tempfile::tempdir() {
        Ok(d) => d,
        Err(e) => panic!("{e}"),
    };
    let csv = dir.path().join("line.csv");
    let csv_arg = csv.to_string_lossy().into_owned();
    let o = trajtui(&["plan", "robots/jobs/straight-line.toml", "-o", &csv_arg]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let job = match std::fs::read_to_string(root().join("robots/jobs/straight-line.toml")) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    let robot = root().join("robots/scorbot.toml");
    let strict = dir.path().join("strict.toml");
    let strict_text = job.replace("jerk = 4.45", "jerk = 2.0").replace(
        "\"../scorbot.toml\"",
        &format!("{:?}", robot.to_string_lossy()),
    );
    assert!(strict_text.contains("jerk = 2.0"), "{strict_text}");
    if let Err(e) = std::fs::write(&strict, strict_text) {
        panic!("{e}");
    }
    let strict_arg = strict.to_string_lossy().into_owned();
    let full = match std::fs::read_to_string(&csv) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    let bare = dir.path().join("bare.csv");
    if let Err(e) = std::fs::write(&bare, without_columns(&full, &["x", "y", "z"])) {
        panic!("{e}");
    }
    for file in [&csv, &bare] {
        let f = file.to_string_lossy().into_owned();
        let o = trajtui(&["check", "robots/scorbot.toml", &f, "--job", &strict_arg]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{f}: {err}");
        assert!(err.contains("Cartesian jerk"), "{f}: {err}");
        assert!(err.contains("ratio 2.22"), "{f}: {err}");
        // Against its own job the file passes.
        let o = trajtui(&[
            "check",
            "robots/scorbot.toml",
            &f,
            "--job",
            "robots/jobs/straight-line.toml",
        ]);
        assert!(o.status.success(), "{f}: {}", text(&o.stderr));
    }

    // One sample's y moved by 1 µm.
    let mut lines: Vec<String> = full.lines().map(str::to_string).collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    let y = header.iter().position(|h| *h == "y").unwrap_or(usize::MAX);
    let mut fields: Vec<String> = lines[500].split(',').map(str::to_string).collect();
    let moved = fields[y].parse::<f64>().unwrap_or(f64::NAN) + 1e-6;
    fields[y] = format!("{moved}");
    lines[500] = fields.join(",");
    let off = dir.path().join("off.csv");
    if let Err(e) = std::fs::write(&off, lines.join("\n") + "\n") {
        panic!("{e}");
    }
    let o = trajtui(&[
        "check",
        "robots/scorbot.toml",
        &off.to_string_lossy(),
        "--job",
        "robots/jobs/straight-line.toml",
    ]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("sample 499") && err.contains("forward kinematics"),
        "{err}"
    );
}

/// Item 4 and the doubled word: at 1 Hz the helix is refused before planning, naming
/// `sample_rate` and the rate that works, and nothing is written; an infeasible verdict says
/// "infeasible" once.
#[test]
fn plan_refuses_a_rate_its_check_cannot_judge_and_says_infeasible_once() {
    let dir = match tempfile::tempdir() {
        Ok(d) => d,
        Err(e) => panic!("{e}"),
    };
    let robot = root().join("robots/scorbot.toml");
    let job = match std::fs::read_to_string(root().join("robots/jobs/scorbot-helix.toml")) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    let job = job.replace(
        "\"../scorbot.toml\"",
        &format!("{:?}", robot.to_string_lossy()),
    );
    let slow = dir.path().join("slow.toml");
    if let Err(e) = std::fs::write(
        &slow,
        job.replace("sample_rate = 2000.0", "sample_rate = 1.0"),
    ) {
        panic!("{e}");
    }
    let csv = dir.path().join("helix.csv");
    let o = trajtui(&[
        "plan",
        &slow.to_string_lossy(),
        "-o",
        &csv.to_string_lossy(),
    ]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("slow.toml:") && err.contains("sample_rate: 1 Hz"),
        "{err}"
    );
    assert!(err.contains("sample at 40 Hz or faster"), "{err}");
    assert!(!csv.exists());

    // Infeasible: the line's CSV against the strict job, and the plan of a job whose check
    // fails (a Cartesian jerk limit the planner cannot see: none here, so through check).
    let line = dir.path().join("line.csv");
    let o = trajtui(&[
        "plan",
        "robots/jobs/straight-line.toml",
        "-o",
        &line.to_string_lossy(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let strict = dir.path().join("strict.toml");
    let strict_text = match std::fs::read_to_string(root().join("robots/jobs/straight-line.toml")) {
        Ok(t) => t.replace("jerk = 4.45", "jerk = 2.0").replace(
            "\"../scorbot.toml\"",
            &format!("{:?}", robot.to_string_lossy()),
        ),
        Err(e) => panic!("{e}"),
    };
    if let Err(e) = std::fs::write(&strict, strict_text) {
        panic!("{e}");
    }
    let o = trajtui(&[
        "check",
        "robots/scorbot.toml",
        &line.to_string_lossy(),
        "--job",
        &strict.to_string_lossy(),
    ]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.matches("infeasible").count(), 1, "{err}");
    assert!(!err.contains("INFEASIBLE"), "{err}");
}
