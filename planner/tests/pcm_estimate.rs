//! Issue 17, item 6: the acceleration-limited figure of a `pcm` plan is an estimate, not a
//! bound. It is the optimum of the problem discretised on the knots (README, `pcm`; module
//! `trajgen::pcm::reachability`): reported on `N` and `2N` knot intervals, on few knots it can
//! exceed the duration of a motion the checker accepts, and at the default 200 knots it moves
//! by less than 1e-3 from `N` to `2N` and lies below the motion.
//!
//! Jobs are written inline to a temporary folder, their robots named by absolute paths; each is
//! planned at 4, 8, 20 and 200 knot intervals.

use std::path::{Path, PathBuf};

use trajgen::RuntimeRobot;
use trajgen::io::job::Job;
use trajgen::pcm::acceleration_limited;
use trajgen::pcm::solver::AutoSolver;
use trajgen::plan::{PlanOptions, pcm_rows, plan};

type TestResult = Result<(), Box<dyn std::error::Error>>;

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

/// The knot counts every case is planned at.
const KNOTS: [usize; 4] = [4, 8, 20, 200];

/// A job of `body` (the robot line first, by an absolute path) with `[pcm] knots = n`, written
/// to a fresh temporary folder and loaded.
fn job(
    name: &str,
    robot: &str,
    body: &str,
    n: usize,
) -> Result<(Job, RuntimeRobot), Box<dyn std::error::Error>> {
    let dir = std::env::temp_dir().join(format!(
        "trajgen-pcm-estimate-{name}-{n}-{}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir)?;
    let path = dir.join(format!("{name}.toml"));
    let robot = robots().join(robot);
    std::fs::write(
        &path,
        format!(
            "robot = '{}'\n{body}\n[pcm]\nknots = {n}\n",
            robot.display().to_string().replace('\\', "/")
        ),
    )?;
    let loaded = Job::load(&path)?;
    let _ = std::fs::remove_dir_all(&dir);
    Ok(loaded)
}

/// The bundled helix job (`robots/jobs/scorbot-helix.toml`) without its robot line.
fn helix_body() -> Result<String, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(robots().join("jobs/scorbot-helix.toml"))?;
    Ok(text
        .lines()
        .filter(|l| !l.starts_with("robot ="))
        .collect::<Vec<_>>()
        .join("\n"))
}

/// A Scorbot spline through four points, the robot's own limits (joints and Table 6.2).
const SPLINE: &str = "planner = \"pcm\"\nsample_rate = 2000.0\n[path]\nshape = \"waypoints\"\n\
    points = [[0.45, -0.15, 0.25], [0.5, 0.0, 0.3], [0.42, 0.12, 0.35], [0.35, 0.2, 0.3]]\n";

/// What one plan reports.
#[derive(Debug, Clone, Copy)]
struct Figures {
    /// The checker-accepted motion's duration, s.
    motion: f64,
    /// The acceleration-limited estimate on `N` intervals, s.
    estimate: f64,
    /// The same on `2N`, s.
    refined: f64,
}

/// Plan `job` and check that its figures are the discretised optima on `N` and `2N` knot
/// intervals of its own rows (what the README says the numbers are).
fn figures(name: &str, job: &Job, robot: &RuntimeRobot, n: usize) -> Result<Figures, String> {
    let p = plan(job, robot, &PlanOptions::default()).map_err(|e| format!("{name} {n}: {e}"))?;
    if !p.report.feasible {
        return Err(format!("{name} {n}: {}", p.report));
    }
    let pcm = p.pcm.as_ref().ok_or("no pcm report")?;
    assert_eq!(pcm.knots, n, "{name}");
    let rows = pcm_rows(job, robot, &PlanOptions::default()).map_err(|e| e.to_string())?;
    let never = || false;
    let mut solver = AutoSolver::new();
    let coarse = acceleration_limited(&rows.coarse(), &mut solver, &never)
        .map_err(|e| e.to_string())?
        .duration;
    let fine = acceleration_limited(&rows.rows, &mut solver, &never)
        .map_err(|e| e.to_string())?
        .duration;
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b;
    assert!(
        same(pcm.acceleration_limited.duration, coarse),
        "{name} {n}: reported {} s, the optimum on N intervals {coarse} s",
        pcm.acceleration_limited.duration
    );
    assert!(
        same(pcm.refined_duration, fine),
        "{name} {n}: reported {} s on 2N, the optimum there {fine} s",
        pcm.refined_duration
    );
    Ok(Figures {
        motion: p.duration,
        estimate: pcm.acceleration_limited.duration,
        refined: pcm.refined_duration,
    })
}

/// One case at one knot count: `(name, knots, figures)`.
type Case = (&'static str, usize, Figures);

/// Every case at every knot count.
fn all_figures() -> Result<Vec<Case>, Box<dyn std::error::Error>> {
    let helix = helix_body()?;
    let mut out = Vec::new();
    for n in KNOTS {
        for (name, body) in [("helix", helix.as_str()), ("spline", SPLINE)] {
            let (job, robot) = job(name, "scorbot.toml", body, n)?;
            out.push((name, n, figures(name, &job, &robot, n)?));
        }
    }
    Ok(out)
}

#[test]
fn the_acceleration_limited_figure_is_an_estimate_that_settles_at_the_default_knots() -> TestResult
{
    let all = all_figures()?;
    for (name, n, f) in &all {
        let change = (f.refined - f.estimate) / f.estimate;
        eprintln!(
            "{name:6} N = {n:3}: motion {:.6} s, estimate {:.6} s, on 2N {:.6} s ({change:+.2e})",
            f.motion, f.estimate, f.refined
        );
        assert!(f.estimate > 0.0 && f.refined > 0.0, "{name} {n}: {f:?}");
        if *n == 200 {
            // The README: at the default 200 knots the change from N to 2N is below 1e-3 and
            // the estimate lies below the motion.
            assert!(change.abs() < 1e-3, "{name}: change {change:e}");
            assert!(
                f.estimate < f.motion && f.refined < f.motion,
                "{name}: {f:?}"
            );
        }
    }
    // The README: not a bound. The helix on 4 knot intervals estimates 6.368 s for a motion the
    // checker accepts at 5.065 s.
    let (_, _, helix_4) = all
        .iter()
        .find(|(name, n, _)| *name == "helix" && *n == 4)
        .ok_or("no helix at 4 knots")?;
    assert!(
        helix_4.estimate > 1.2 * helix_4.motion,
        "helix, 4 knots: {helix_4:?}"
    );
    assert!((helix_4.estimate - 6.368).abs() < 1e-3, "{helix_4:?}");
    Ok(())
}
