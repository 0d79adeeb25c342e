//! Path jobs that fail only for real reasons (issue 16, items 6, 9 and 12): a valid path
//! plans at every allowed knot count; an orientation through pitch ±90° between knots is the
//! gimbal-lock error at once; a path through a singular pose is decided along the whole path,
//! wherever the knots fall.
//!
//! Jobs are written inline to a temporary folder, their robots named by absolute paths.
//! Plans are judged by `plan()` and its `report.feasible` (the planner's own verification of
//! every sample).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use trajgen::RuntimeRobot;
use trajgen::io::job::{Job, PlannerKind};
use trajgen::pcm::solver::AutoSolver;
use trajgen::pcm::{KnotRows, acceleration_limited, constant_bounds};
use trajgen::plan::{PlanErrorKind, PlanOptions, pcm_rows, plan};

type TestResult = Result<(), Box<dyn std::error::Error>>;

/// Named jobs with their robots.
type Paths = Vec<(String, Job, RuntimeRobot)>;

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

/// A `pcm` job with `body` after the robot and planner lines, written to `dir`, loaded.
fn job(
    dir: &Path,
    name: &str,
    robot: &str,
    body: &str,
) -> Result<(Job, RuntimeRobot), Box<dyn std::error::Error>> {
    let path = dir.join(format!("{name}.toml"));
    let robot = robots().join(robot);
    std::fs::write(
        &path,
        format!(
            "robot = '{}'\nplanner = \"pcm\"\n{body}",
            robot.display().to_string().replace('\\', "/")
        ),
    )?;
    Ok(Job::load(&path)?)
}

/// The Scorbot's process limits of thesis Table 6.2, per axis.
const SCORBOT_LIMITS: &str =
    "[limits.cartesian]\nvelocity = 0.37\nacceleration = 0.89\njerk = 4.45\n";

/// The UR5 limits of `robots/jobs/ur5-pose-line.toml`.
const UR5_LIMITS: &str = "[limits.cartesian]\nvelocity = [0.25, 0.25, 0.25, 1.0, 1.0, 1.0]\n\
    acceleration = [1.0, 1.0, 1.0, 4.0, 4.0, 4.0]\njerk = [10.0, 10.0, 10.0, 40.0, 40.0, 40.0]\n";

/// The paths of item 6 besides the bundled jobs: a Scorbot spline that turns back, the
/// A→B→A spline, a circle of 400 turns (XY stage, Table 6.13 limits).
fn issue_paths(dir: &Path) -> Result<Paths, Box<dyn std::error::Error>> {
    let cases = [
        (
            "turn-back",
            "scorbot.toml",
            format!(
                "{SCORBOT_LIMITS}[path]\nshape = \"waypoints\"\n\
                 points = [[0.4, 0.0, 0.3], [0.4, 0.1, 0.3], [0.4, 0.05, 0.3]]\n"
            ),
        ),
        (
            "a-b-a",
            "scorbot.toml",
            format!(
                "{SCORBOT_LIMITS}[path]\nshape = \"waypoints\"\n\
                 points = [[0.4, 0.0, 0.3], [0.4, 0.1, 0.3], [0.4, 0.0, 0.3]]\n"
            ),
        ),
        (
            "circle-400",
            "xy-stage.toml",
            "[limits.cartesian]\nvelocity = 0.45\nacceleration = 2.5\njerk = 25.0\n[path]\n\
             shape = \"circle\"\ncentre = [0.0, 0.0, 0.0]\nradius = 0.05\nturns = 400\n"
                .to_string(),
        ),
    ];
    cases
        .into_iter()
        .map(|(name, robot, body)| {
            let (j, r) = job(dir, name, robot, &body)?;
            Ok((name.to_string(), j, r))
        })
        .collect()
}

/// Every bundled job with `planner = "pcm"`.
fn bundled_pcm_jobs() -> Result<Paths, Box<dyn std::error::Error>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(robots().join("jobs"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    let mut jobs = Vec::new();
    for f in files {
        let (j, r) = Job::load(&f)?;
        if j.planner == PlannerKind::Pcm {
            let name = f
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            jobs.push((name, j, r));
        }
    }
    assert!(jobs.len() >= 4, "{} bundled pcm jobs", jobs.len());
    Ok(jobs)
}

/// Whether `(x, u)` satisfies the acceleration rows and cones of `r` to `tol` of each row's
/// scale, and `x ≤ x_max`.
fn admissible(r: &KnotRows, x: f64, u: f64, tol: f64) -> bool {
    x <= r.x_max * (1.0 + tol)
        && r.linear.iter().all(|l| {
            let v = l.a * u + l.b * x;
            let scale = (l.a * u).abs() + (l.b * x).abs() + l.lo.abs().min(l.hi.abs());
            v >= l.lo - tol * scale && v <= l.hi + tol * scale
        })
        && r.cones.iter().all(|c| {
            let n: f64 = (0..3)
                .map(|i| (c.a[i] * u + c.b[i] * x).powi(2))
                .sum::<f64>();
            n.sqrt() <= c.limit * (1.0 + tol)
        })
}

/// The motion stage of a `pcm` plan, as `plan()` runs it before sampling (module
/// `plan::pcm`): the grid and rows on `2N` intervals, the acceleration-limited motion on `N`
/// and `2N`, the constant-bounds motion. Checks what the issue is about: every stage finds
/// its motion, the acceleration-limited one moves on every interval (never at rest before
/// the end), holds its rows at every knot, and stays under the maximum velocity curve.
fn motion_stage(job: &Job, robot: &RuntimeRobot) -> Result<(), String> {
    let rows = pcm_rows(job, robot, &PlanOptions::default()).map_err(|e| e.to_string())?;
    let mut solver = AutoSolver::new();
    let never = || false;
    for grid in [rows.coarse(), rows.rows.clone()] {
        let a = acceleration_limited(&grid, &mut solver, &never).map_err(|e| e.to_string())?;
        if !(a.duration.is_finite() && a.duration > 0.0) {
            return Err(format!("duration {}", a.duration));
        }
        for (k, knot) in grid.iter().enumerate().take(grid.len() - 1) {
            let s = knot.s;
            if a.x[k] + a.x[k + 1] <= 0.0 {
                return Err(format!("at rest on the interval from s = {s}"));
            }
            if k > 0 && a.x[k] <= 0.0 {
                return Err(format!("stops at s = {s}"));
            }
            if a.x[k] > a.max_velocity[k] * (1.0 + 1e-9) {
                return Err(format!("over the maximum velocity curve at s = {s}"));
            }
            if !admissible(knot, a.x[k], a.u[k], 1e-6) {
                return Err(format!("over a limit at s = {s}"));
            }
        }
    }
    let bounds = constant_bounds(&rows.rows).map_err(|e| e.to_string())?;
    if !(bounds.duration().is_finite() && bounds.duration() > 0.0) {
        return Err(format!("constant bounds {bounds:?}"));
    }
    Ok(())
}

/// All paths of item 6: every bundled pcm job, then the issue's.
fn all_paths(dir: &Path) -> Result<Paths, Box<dyn std::error::Error>> {
    let mut paths = bundled_pcm_jobs()?;
    paths.extend(issue_paths(dir)?);
    Ok(paths)
}

/// The knot counts of item 6.
fn knot_counts() -> Vec<usize> {
    (4..=40).chain(999..=2000).collect()
}

/// [`motion_stage`] of every `(path, knots)` of `work`, on two threads (the CI machine's
/// cores): the failures, one line each.
fn motion_stages(paths: &[(String, Job, RuntimeRobot)], work: &[(usize, usize)]) -> Vec<String> {
    let next = AtomicUsize::new(0);
    let failures = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&(p, n)) = work.get(i) else { break };
                    let (name, job, robot) = &paths[p];
                    let mut job = job.clone();
                    job.pcm.knots = Some(n);
                    if let (Err(e), Ok(mut f)) = (motion_stage(&job, robot), failures.lock()) {
                        f.push(format!("{name} knots = {n}: {e}"));
                    }
                }
            });
        }
    });
    let mut failures = failures.into_inner().unwrap_or_else(|e| e.into_inner());
    failures.sort();
    failures
}

/// Item 6: every bundled pcm job and the paths of the issue (a spline that turns back, the
/// A→B→A spline, a circle of 400 turns) plan at the knot counts `N` of 4..=40 and 999..=2000.
///
/// What it runs. Planning and verifying all 7 × 1039 jobs is far too slow for the test
/// profile (opt-level 1: the 400-turn circle alone is a 356 s motion of 712 000 samples), and
/// so is the motion stage of all of them (about 6 minutes of CPU; that sweep is
/// `every_path_at_every_knot_count_exhaustive`, ignored here). So, on two threads:
///
/// * the planner's **motion stage** (`motion_stage`: the grid and rows on `2N` intervals, the
///   acceleration-limited motion on `N` and `2N`, the constant-bounds motion — everything
///   `plan()` does before the joint trajectory and its sampling) of **every path at every
///   `N` of 4..=40**, and of **every `N` of 999..=2000 on one path**, the seven taking turns
///   (path `p` at `N ≡ p mod 7`: each path at every seventh `N` of the range);
/// * the **full `plan()`**, asserted feasible (every sample within its limits), of every path
///   but the circle at every 104th `N` of the two ranges (10 counts each), and of the circle at
///   the count the issue reported (knots = 5).
///
/// Run it exhaustively with `cargo test --release -p trajgen --test pcm_knots -- --ignored`.
#[test]
fn every_valid_path_plans_at_every_knot_count() -> TestResult {
    let started = Instant::now();
    let dir = tempfile::tempdir()?;
    let paths = all_paths(dir.path())?;
    let work: Vec<(usize, usize)> = knot_counts()
        .into_iter()
        .flat_map(|n| {
            let count = paths.len();
            (0..count)
                .filter(move |p| n <= 40 || n % count == *p)
                .map(move |p| (p, n))
        })
        .collect();
    let failures = motion_stages(&paths, &work);
    assert!(
        failures.is_empty(),
        "{} failures: {failures:#?}",
        failures.len()
    );
    let stage = started.elapsed();
    let mut planned = 0;
    for (name, job, robot) in &paths {
        let strided: Vec<usize> = if name == "circle-400" {
            vec![5]
        } else {
            knot_counts().into_iter().step_by(104).collect()
        };
        for n in strided {
            let mut job = job.clone();
            job.pcm.knots = Some(n);
            let p = plan(&job, robot, &PlanOptions::default())
                .map_err(|e| format!("{name} knots = {n}: {e}"))?;
            assert!(p.report.feasible, "{name} knots = {n}: {}", p.report);
            planned += 1;
        }
    }
    eprintln!(
        "{} motion stages in {:.1} s, {planned} plans in {:.1} s",
        work.len(),
        stage.as_secs_f64(),
        (started.elapsed() - stage).as_secs_f64()
    );
    Ok(())
}

/// Item 6, exhaustively: the motion stage of every path at every knot count of 4..=40 and
/// 999..=2000 (7 × 1039 stages, on two threads; see `every_valid_path_plans_at_every_knot_count`
/// for the share the test suite runs).
#[test]
#[ignore = "minutes in the test profile; every_valid_path_plans_at_every_knot_count runs a share"]
fn every_path_at_every_knot_count_exhaustive() -> TestResult {
    let started = Instant::now();
    let dir = tempfile::tempdir()?;
    let paths = all_paths(dir.path())?;
    let work: Vec<(usize, usize)> = (0..paths.len())
        .flat_map(|p| knot_counts().into_iter().map(move |n| (p, n)))
        .collect();
    let failures = motion_stages(&paths, &work);
    assert!(
        failures.is_empty(),
        "{} failures: {failures:#?}",
        failures.len()
    );
    eprintln!(
        "{} motion stages in {:.1} s",
        work.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Item 6, the cases of the issue as they were reported, planned in full.
#[test]
fn the_reported_knot_counts_plan() -> TestResult {
    let dir = tempfile::tempdir()?;
    let paths = issue_paths(dir.path())?;
    let spiral = bundled_pcm_jobs()?
        .into_iter()
        .find(|(n, _, _)| n == "xy-stage-spiral")
        .ok_or("no spiral")?;
    let mut cases: Vec<(String, Job, RuntimeRobot, Vec<Option<usize>>)> =
        vec![(spiral.0, spiral.1, spiral.2, vec![Some(6)])];
    for (name, job, robot) in paths {
        let knots = match name.as_str() {
            "turn-back" => vec![None],
            "a-b-a" => vec![Some(6), Some(999), Some(2000)],
            _ => vec![Some(5)],
        };
        cases.push((name, job, robot, knots));
    }
    for (name, job, robot, counts) in cases {
        for knots in counts {
            let mut job = job.clone();
            job.pcm.knots = knots;
            let p = plan(&job, &robot, &PlanOptions::default())
                .map_err(|e| format!("{name} knots = {knots:?}: {e}"))?;
            assert!(p.report.feasible, "{name} knots = {knots:?}: {}", p.report);
            let pcm = p.pcm.as_ref().ok_or("no pcm report")?;
            assert!(pcm.acceleration_limited.duration.is_finite());
        }
    }
    Ok(())
}

/// Plan `job`, cancelled after `limit` (so that a plan that would run for minutes fails the
/// test in seconds).
fn plan_within(
    job: &Job,
    robot: &RuntimeRobot,
    limit: Duration,
) -> Result<trajgen::plan::PlanError, String> {
    let cancel = Arc::new(AtomicBool::new(false));
    let options = PlanOptions {
        cancel: Some(cancel.clone()),
        ..PlanOptions::default()
    };
    let done = Arc::new(AtomicBool::new(false));
    let watchdog = {
        let (cancel, done) = (cancel.clone(), done.clone());
        std::thread::spawn(move || {
            let started = Instant::now();
            while !done.load(Ordering::Relaxed) && started.elapsed() < limit {
                std::thread::sleep(Duration::from_millis(5));
            }
            cancel.store(true, Ordering::Relaxed);
        })
    };
    let result = plan(job, robot, &options);
    done.store(true, Ordering::Relaxed);
    let _ = watchdog.join();
    match result {
        Ok(p) => Err(format!("planned: {} s, {}", p.duration, p.report)),
        Err(e) => Ok(e),
    }
}

/// Item 9: a UR5 line whose orientation turns through pitch +90° between knots (rpy
/// `[0, 1.2708, 0]` to `[π, 1.4008, π]`: about the tool's y axis from pitch 1.2708 to
/// π − 1.4008 = 1.7408, through π/2 at s = (π/2 − 1.2708)/0.47) is the gimbal-lock error at
/// `path`, naming that s, within milliseconds of planning (the old planner ran for a minute,
/// then asked for 6·10¹⁰ samples), at every knot count.
#[test]
fn an_orientation_through_pitch_90_between_knots_is_gimbal_lock_at_once() -> TestResult {
    let dir = tempfile::tempdir()?;
    let pi = std::f64::consts::PI;
    let body = format!(
        "{UR5_LIMITS}[path]\nshape = \"line\"\nstart = [-0.5, -0.13, 0.40]\n\
         end = [-0.5, -0.05, 0.40]\nrpy_start = [0.0, 1.2708, 0.0]\nrpy_end = [{pi}, 1.4008, {pi}]\n"
    );
    let (base, robot) = job(dir.path(), "gimbal", "ur5.toml", &body)?;
    let s = (std::f64::consts::FRAC_PI_2 - 1.2708) / (pi - 1.4008 - 1.2708);
    for knots in [None, Some(4), Some(7), Some(999)] {
        let mut job = base.clone();
        job.pcm.knots = knots;
        let started = Instant::now();
        let e = plan_within(&job, &robot, Duration::from_secs(10))?;
        let took = started.elapsed();
        assert_eq!(e.kind, PlanErrorKind::Singular, "{e}");
        assert_eq!(e.key, "path", "{e}");
        assert!(e.message.contains("gimbal lock"), "{e}");
        assert!(e.message.contains(&format!("s = {s:.6}")), "{s:.6}: {e}");
        assert!(took < Duration::from_millis(500), "{took:?}: {e}");
    }
    Ok(())
}

/// The UR5 line of item 12: at its home orientation (tool down, rpy `[π, 0, π/2]`), along x
/// at y = −d4 = −0.10915 m and z = 0.7 m. With the tool straight down and joint 1 at 0, the
/// arm's reach in its plane is the tool's x, so at x = 0 — s = 0.375 — the wrist lies over the
/// axis of joint 1 (the shoulder singularity, `a2 c2 + a3 c23 + d5 s234 = 0`), and the line
/// crosses it with every joint moving smoothly (the arm swings over the top). `knots = 200`
/// puts a knot there (s = 150/400), `knots = 201` does not.
fn shoulder_line(
    dir: &Path,
    y: f64,
    knots: usize,
) -> Result<(Job, RuntimeRobot), Box<dyn std::error::Error>> {
    let pi = std::f64::consts::PI;
    let half = std::f64::consts::FRAC_PI_2;
    job(
        dir,
        &format!("shoulder-{knots}"),
        "ur5.toml",
        &format!(
            "{UR5_LIMITS}[path]\nshape = \"line\"\nstart = [-0.03, {y}, 0.7]\nend = [0.05, {y}, 0.7]\n\
             rpy = [{pi}, 0.0, {half}]\n[pcm]\nknots = {knots}\n"
        ),
    )
}

/// Item 12: the UR5 line through the shoulder singularity gets one behaviour whichever the
/// knots — refused at `path`, naming s = 0.375 and the Jacobian's smallest singular value —
/// whether a knot lands on the singular pose (knots 200, 8, 40) or none does (201, 7, 999).
/// (The old planner refused the first and planned the second through σ_min = 2e-5 without a
/// word.)
#[test]
fn a_path_through_a_singular_pose_is_refused_wherever_the_knots_fall() -> TestResult {
    let dir = tempfile::tempdir()?;
    for knots in [200, 201, 8, 7, 40, 999] {
        let (job, robot) = shoulder_line(dir.path(), -0.10915, knots)?;
        let e = match plan(&job, &robot, &PlanOptions::default()) {
            Ok(p) => {
                return Err(format!(
                    "knots = {knots}: planned ({} s, notes {:?})",
                    p.duration, p.notes
                )
                .into());
            }
            Err(e) => e,
        };
        assert_eq!(e.kind, PlanErrorKind::Singular, "knots = {knots}: {e}");
        assert_eq!(e.key, "path", "{e}");
        assert!(
            e.message.contains("s = 0.375000") && e.message.contains("singular value"),
            "knots = {knots}: {e}"
        );
    }
    Ok(())
}

/// Item 12, near a singular pose: the same line 0.1 µm further from the axis of joint 1
/// (y = −0.10915 − 1e-7) passes the shoulder singularity at s = 0.375 with the Jacobian's
/// smallest singular value 1.027e-4 (5.7e-5 of its largest): a note naming s and σ_min, the
/// same whichever the knots (the old planner said nothing).
#[test]
fn a_path_near_a_singular_pose_is_noted_wherever_the_knots_fall() -> TestResult {
    let dir = tempfile::tempdir()?;
    for knots in [200, 201, 8, 7] {
        let (job, robot) = shoulder_line(dir.path(), -0.10915 - 1e-7, knots)?;
        let rows = pcm_rows(&job, &robot, &PlanOptions::default())?;
        let note = rows
            .notes
            .iter()
            .find(|n| n.contains("near a singular pose"))
            .ok_or_else(|| format!("knots = {knots}: no note in {:?}", rows.notes))?;
        // The same s and σ_min (to the four digits written), wherever the knots are.
        assert!(
            note.contains("s = 0.375000") && note.contains("smallest singular value is 1.027e-4"),
            "knots = {knots}: {note}"
        );
    }
    Ok(())
}
