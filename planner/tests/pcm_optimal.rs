//! `[pcm] method = "optimal"` (issue 17, item 3): the jerk-limited time-optimal motion along
//! a path, against the reference optima of `docs/reference/jerk_optimum.py` (direct
//! transcription in time, CasADi + IPOPT, N = 400; `docs/reference/optima.jsonl` holds the
//! figures with the command that made them) and the 1-D optimum on a line. Every motion is
//! judged by the planner's independent check at the job's rate (`report.feasible`), rest
//! ends included.

use std::path::{Path, PathBuf};

use trajgen::RuntimeRobot;
use trajgen::io::job::{Job, JobErrorKind};
use trajgen::plan::{PlanOptions, plan};

type TestResult = Result<(), Box<dyn std::error::Error>>;

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

/// Joint limits far above what the process limits let the arm reach: the reference optima
/// of the task-space cases know no joint limits.
const FREE_JOINTS: &str =
    "[limits.joint]\nvelocity = 1000.0\nacceleration = 10000.0\njerk = 100000.0\n";

/// A pcm job on `robot` with `body`, written to `dir` and loaded.
fn job(
    dir: &tempfile::TempDir,
    name: &str,
    robot: &str,
    body: &str,
) -> Result<(Job, RuntimeRobot), Box<dyn std::error::Error>> {
    let path = dir.path().join(format!("{name}.toml"));
    let robot = robots()
        .join(robot)
        .display()
        .to_string()
        .replace('\\', "/");
    std::fs::write(
        &path,
        format!("robot = '{robot}'\nplanner = \"pcm\"\n{body}"),
    )?;
    Ok(Job::load(&path)?)
}

/// Plan, require a feasible motion made by the optimiser (or, with `either`, by the
/// constant-bounds method where that is as fast: on a line it is the optimum), and return its
/// duration.
fn optimal_duration(
    name: &str,
    job: &Job,
    robot: &RuntimeRobot,
    either: bool,
) -> Result<f64, String> {
    let p = plan(job, robot, &PlanOptions::default()).map_err(|e| format!("{name}: {e}"))?;
    if !p.report.feasible {
        return Err(format!("{name}: {}", p.report));
    }
    let pcm = p.pcm.as_ref().ok_or("no pcm report")?;
    if pcm.method != "optimal" && !(either && pcm.method == "constant-bounds") {
        return Err(format!("{name}: made by {} ({:?})", pcm.method, p.notes));
    }
    // The motion is never faster than the acceleration-limited optimum on the same knots.
    if p.duration < pcm.refined_duration {
        return Err(format!(
            "{name}: {} s below the acceleration-limited {} s",
            p.duration, pcm.refined_duration
        ));
    }
    Ok(p.duration)
}

/// `duration` within `tolerance` (relative) of `reference`.
fn near(name: &str, duration: f64, reference: f64, tolerance: f64) -> Result<(), String> {
    let rel = duration / reference - 1.0;
    eprintln!(
        "{name}: {duration:.6} s against {reference:.6} s ({:+.4} %)",
        100.0 * rel
    );
    if rel.abs() <= tolerance {
        Ok(())
    } else {
        Err(format!(
            "{name}: {duration} s is {:+.4} % from {reference} s (allowed ±{} %)",
            100.0 * rel,
            100.0 * tolerance
        ))
    }
}

const LINE: &str = "[path]\nshape = \"line\"\nstart = [0.4, -0.1, 0.3]\nend = [0.4, 0.2, 0.5]\n";

/// Thesis (6.2), Table 6.2 limits: the 1-D jerk-limited optimum (Ruckig: 1.5902037 s on the
/// magnitude, 1.4265 s per axis) within 0.1 %.
#[test]
fn the_line_is_the_one_dimensional_optimum() -> TestResult {
    let dir = tempfile::tempdir()?;
    for (norm, reference) in [(true, 1.590_203_7), (false, 1.426_549)] {
        let (j, r) = job(
            &dir,
            &format!("line-{norm}"),
            "scorbot.toml",
            &format!(
                "[limits.cartesian]\nvelocity = 0.37\nacceleration = 0.89\njerk = 4.45\n\
                 norm = {norm}\n{LINE}"
            ),
        )?;
        let d = optimal_duration("line", &j, &r, true)?;
        near(&format!("line, norm = {norm}"), d, reference, 1e-3)?;
    }
    Ok(())
}

/// The thesis's curved cases and two paths not tuned on, each within 1 % of its reference
/// optimum (`docs/reference/optima.jsonl`).
#[test]
fn curved_paths_are_within_one_percent_of_their_optimum() -> TestResult {
    let dir = tempfile::tempdir()?;
    let process = "[limits.cartesian]\nvelocity = 0.37\nacceleration = 0.89\njerk = 4.45\n";
    let helix = "[path]\nshape = \"helix\"\ncentre = [0.0, 0.0, 0.15]\nradius = 0.25\n\
                 normal = [0.0, 0.0, 1.0]\nstart_angle = 0.0\nturns = 1.0\nrise = 0.2085\n";
    let cases: Vec<(&str, &str, String, f64)> = vec![
        // Thesis (6.1), Table 6.2 per-axis process limits.
        (
            "helix",
            "scorbot.toml",
            format!("{process}{FREE_JOINTS}{helix}"),
            4.480_393,
        ),
        // The same helix under joint limits alone (elbow up).
        (
            "helix-joint",
            "scorbot.toml",
            format!("[limits.joint]\nvelocity = 1.0\nacceleration = 2.0\njerk = 10.0\n{helix}"),
            6.983_578,
        ),
        // Thesis (6.5) on the XY stage, Table 6.13 per axis: the bundled job.
        (
            "spiral",
            "xy-stage.toml",
            "[limits.cartesian]\nvelocity = 0.45\nacceleration = 2.5\njerk = 25.0\n[path]\n\
             shape = \"spiral\"\ncentre = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n\
             start_radius = 0.0\nend_radius = 0.05\nstart_angle = 0.0\nturns = 2.0\n"
                .to_string(),
            1.499_268,
        ),
        // Not tuned on: a circle of 0.1 m under magnitude limits (the optimum is the same in
        // any plane from any start) and a helix of 1.5 turns under other per-axis limits.
        (
            "circle-norm",
            "scorbot.toml",
            format!(
                "[limits.cartesian]\nvelocity = 0.3\nacceleration = 1.5\njerk = 12.0\nnorm = true\n\
                 {FREE_JOINTS}[path]\nshape = \"circle\"\ncentre = [0.3, 0.0, 0.3]\nradius = 0.1\n\
                 normal = [0.0, 0.0, 1.0]\nturns = 1.0\n"
            ),
            2.426_488,
        ),
        (
            "helix-other",
            "scorbot.toml",
            format!(
                "[limits.cartesian]\nvelocity = 0.3\nacceleration = 1.2\njerk = 6.0\n\
                 {FREE_JOINTS}[path]\nshape = \"helix\"\ncentre = [0.35, 0.0, 0.2]\nradius = 0.15\n\
                 normal = [0.0, 0.0, 1.0]\nstart_angle = 0.0\nturns = 1.5\nrise = 0.1\n"
            ),
            4.747_404,
        ),
    ];
    let mut failures = Vec::new();
    for (name, robot, body, reference) in cases {
        let (j, r) = job(&dir, name, robot, &body)?;
        // Under joint limits alone the constant bounds are as fast on this helix (6.9832 s
        // before the check, the optimiser 6.9993 s): either may make the motion.
        match optimal_duration(name, &j, &r, name == "helix-joint") {
            Ok(d) => {
                if let Err(e) = near(name, d, reference, 1e-2) {
                    failures.push(e);
                }
            }
            Err(e) => failures.push(e),
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
    Ok(())
}

/// The same job gives the same motion, bit for bit; `method = "constant-bounds"` is
/// today's motion (the bundled spiral: 2.455 s); an unknown method is refused at its key.
#[test]
fn the_method_is_chosen_by_its_key_and_deterministic() -> TestResult {
    let (job, robot) = Job::load(&robots().join("jobs/xy-stage-spiral.toml"))?;
    let keep = PlanOptions {
        keep_samples: usize::MAX,
        ..PlanOptions::default()
    };
    let (a, b) = (plan(&job, &robot, &keep)?, plan(&job, &robot, &keep)?);
    let (sa, sb) = (
        a.samples().ok_or("no samples")?,
        b.samples().ok_or("no samples")?,
    );
    assert_eq!(a.duration.to_bits(), b.duration.to_bits());
    assert_eq!(sa.len(), sb.len());
    for k in 0..sa.len() {
        assert!(
            sa.q(k)
                .iter()
                .zip(sb.q(k))
                .all(|(x, y)| x.to_bits() == y.to_bits()),
            "sample {k} differs"
        );
    }
    let mut bounds = job.clone();
    bounds.pcm.method = trajgen::io::job::PcmMethod::ConstantBounds;
    let p = plan(&bounds, &robot, &PlanOptions::default())?;
    assert_eq!(p.pcm.as_ref().map(|r| r.method), Some("constant-bounds"));
    assert!((p.duration - 2.4553).abs() < 1e-3, "{}", p.duration);
    assert!(
        a.duration < 0.62 * p.duration,
        "{} vs {}",
        a.duration,
        p.duration
    );

    let dir = tempfile::tempdir()?;
    let path = dir.path().join("bad.toml");
    let robot_file = robots()
        .join("xy-stage.toml")
        .display()
        .to_string()
        .replace('\\', "/");
    std::fs::write(
        &path,
        format!(
            "robot = '{robot_file}'\nplanner = \"pcm\"\n[pcm]\nmethod = \"fastest\"\n[path]\n\
             shape = \"line\"\nstart = [0.0, 0.0, 0.0]\nend = [0.1, 0.0, 0.0]\n"
        ),
    )?;
    let e = Job::load(&path).err().ok_or("accepted")?;
    assert_eq!(e.kind, JobErrorKind::Value, "{e}");
    assert_eq!(e.key, "pcm.method", "{e}");
    assert!(
        e.to_string().contains("\"optimal\", \"constant-bounds\""),
        "{e}"
    );
    Ok(())
}

/// A Scorbot spline through four points at knots 4, 7 and 200: the motion is never slower than
/// the constant-bounds one (on 8 intervals the optimiser's, slowed 8 % between its knots, is:
/// the constant bounds are taken), and on the default knots it is a quarter faster (1.805 s
/// against 2.447 s; a peak between samples found again after each slowing no longer sends it
/// back to the constant bounds).
#[test]
fn a_spline_is_never_slower_than_the_constant_bounds() -> TestResult {
    let dir = tempfile::tempdir()?;
    for knots in [4, 7, 200] {
        let body = format!(
            "[limits.cartesian]\nvelocity = 0.37\nacceleration = 0.89\njerk = 4.45\n[path]\n\
             shape = \"waypoints\"\n\
             points = [[0.45, -0.15, 0.25], [0.5, 0.0, 0.3], [0.42, 0.12, 0.35], [0.35, 0.2, 0.3]]\n\
             [pcm]\nknots = {knots}\n"
        );
        let (j, r) = job(&dir, &format!("spline-{knots}"), "scorbot.toml", &body)?;
        let p = plan(&j, &r, &PlanOptions::default())?;
        let mut cb = j.clone();
        cb.pcm.method = trajgen::io::job::PcmMethod::ConstantBounds;
        let q = plan(&cb, &r, &PlanOptions::default())?;
        assert!(
            p.report.feasible && q.report.feasible,
            "{} / {}",
            p.report,
            q.report
        );
        eprintln!(
            "spline, knots = {knots}: {} s against {} s",
            p.duration, q.duration
        );
        assert!(
            p.duration <= q.duration,
            "knots = {knots}: {} > {}",
            p.duration,
            q.duration
        );
        if knots == 200 {
            assert!(
                p.duration < 0.8 * q.duration,
                "{} vs {}",
                p.duration,
                q.duration
            );
        }
    }
    Ok(())
}

/// Progress: one `Optimising` report per convex program with the motion time reached, never
/// rising; a cancel raised during the optimiser ends the plan with "cancelled".
#[test]
fn the_optimiser_reports_its_programs_and_stops_when_cancelled() -> TestResult {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::{Arc, Mutex};
    use trajgen::plan::{PlanErrorKind, Progress, Stage};

    let (job, robot) = Job::load(&robots().join("jobs/xy-stage-spiral.toml"))?;
    let seen: Arc<Mutex<Vec<Progress>>> = Arc::new(Mutex::new(Vec::new()));
    let sink = seen.clone();
    let options = PlanOptions {
        progress: Some(Arc::new(move |p| {
            if let Ok(mut v) = sink.lock() {
                v.push(p);
            }
        })),
        ..PlanOptions::default()
    };
    plan(&job, &robot, &options)?;
    let best: Vec<f64> = seen
        .lock()
        .map_err(|e| e.to_string())?
        .iter()
        .filter(|p| p.stage == Stage::Optimising)
        .filter_map(|p| p.best)
        .collect();
    assert!(best.len() >= 2, "{best:?}");
    assert!(
        best.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-9)),
        "{best:?}"
    );

    let cancel = Arc::new(AtomicBool::new(false));
    let flag = cancel.clone();
    let options = PlanOptions {
        cancel: Some(cancel),
        progress: Some(Arc::new(move |p: Progress| {
            if p.stage == Stage::Optimising {
                flag.store(true, Ordering::Relaxed);
            }
        })),
        ..PlanOptions::default()
    };
    let e = plan(&job, &robot, &options).err().ok_or("not cancelled")?;
    assert_eq!(e.kind, PlanErrorKind::Cancelled, "{e}");
    assert!(e.to_string().contains("cancelled"), "{e}");
    Ok(())
}

/// Paths drawn at random (`docs/reference/random_cases.py`, seed 17: splines through five
/// points, helices, tilted circles under magnitude limits), each within 1 % of its own IPOPT
/// optimum (`docs/reference/random_cases.json`).
#[test]
fn random_paths_are_within_one_percent_of_their_optimum() -> TestResult {
    let data: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/reference/random_cases.json"),
    )?)?;
    let cases = data["cases"].as_array().ok_or("no cases")?;
    assert_eq!(cases.len(), 6, "two splines, two helices, two circles");
    let dir = tempfile::tempdir()?;
    let mut failures = Vec::new();
    for c in cases {
        let name = c["case"].as_str().ok_or("no case name")?;
        assert_eq!(c["status"], "solved", "{name}: the reference did not solve");
        let list = |v: &serde_json::Value| v.to_string();
        let [v, a, j] = [0, 1, 2].map(|i| c["limits"][i].as_f64().unwrap_or(f64::NAN));
        let path = match c["kind"].as_str() {
            Some("spline") => format!(
                "[path]\nshape = \"waypoints\"\npoints = {}\n",
                list(&c["points"])
            ),
            Some("helix") => format!(
                "[path]\nshape = \"helix\"\ncentre = {}\nradius = {}\nnormal = [0.0, 0.0, 1.0]\n\
                 start_angle = {}\nturns = {}\nrise = {}\n",
                list(&c["centre"]),
                c["radius"],
                c["start_angle"],
                c["turns"],
                c["rise"]
            ),
            Some("circle") => format!(
                "[path]\nshape = \"circle\"\ncentre = {}\nradius = {}\nnormal = {}\nturns = {}\n",
                list(&c["centre"]),
                c["radius"],
                list(&c["normal"]),
                c["turns"]
            ),
            other => return Err(format!("{name}: unknown kind {other:?}").into()),
        };
        let body = format!(
            "[limits.cartesian]\nvelocity = {v}\nacceleration = {a}\njerk = {j}\nnorm = {}\n\
             {FREE_JOINTS}{path}",
            c["norm"]
        );
        let (job, robot) = job(&dir, name, "scorbot.toml", &body)?;
        let reference = c["duration"].as_f64().ok_or("no duration")?;
        match optimal_duration(name, &job, &robot, false) {
            Ok(d) => {
                if let Err(e) = near(name, d, reference, 1e-2) {
                    failures.push(e);
                }
            }
            Err(e) => failures.push(e),
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
    Ok(())
}
