//! Jobs at the edges of what the planners can do: each either a valid motion within every
//! limit, checked on enough rows to judge it, or a clear error at the job key concerned —
//! never a motion over a limit, never NaN.

use std::path::{Path, PathBuf};

use trajgen::io::job::Job;
use trajgen::plan::{Plan, PlanError, PlanErrorKind, PlanOptions, plan};
use trajgen::{Kinematics, RuntimeRobot};

type TestResult = Result<(), Box<dyn std::error::Error>>;

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

/// A job file `name` in a fresh temporary folder, its robot given by an absolute path.
fn job(name: &str, robot: &str, body: &str) -> Result<PathBuf, std::io::Error> {
    let dir = std::env::temp_dir().join(format!("trajgen-hard-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let path = dir.join(format!("{name}.toml"));
    let robot = robots().join(robot);
    std::fs::write(
        &path,
        format!(
            "robot = '{}'\n{body}",
            robot.display().to_string().replace('\\', "/")
        ),
    )?;
    Ok(path)
}

fn plan_file(path: &Path) -> Result<(Job, RuntimeRobot), Box<dyn std::error::Error>> {
    Ok(Job::load(path)?)
}

/// Every ratio of the plan at most 1 (to the checker's tolerance), every sample finite.
fn assert_within_limits<K: Kinematics + ?Sized>(p: &Plan<'_, K>) {
    assert!(p.report.feasible, "{}", p.report);
    let r = p.report.max_ratio;
    for v in [
        r.joint_velocity,
        r.joint_acceleration,
        r.joint_jerk,
        r.cartesian_velocity,
        r.cartesian_acceleration,
        r.cartesian_jerk,
    ]
    .into_iter()
    .flatten()
    {
        assert!(v <= 1.0 + 1e-9, "ratio {v}: {}", p.report);
    }
    if let Some(s) = p.samples() {
        for k in 0..s.len() {
            for v in s
                .q(k)
                .iter()
                .chain(s.qd(k))
                .chain(s.qdd(k))
                .chain(s.qddd(k))
            {
                assert!(v.is_finite(), "sample {k} is not finite");
            }
        }
    }
}

fn failure<T: std::fmt::Debug>(r: Result<T, PlanError>) -> Result<PlanError, String> {
    match r {
        Err(e) => Ok(e),
        Ok(p) => Err(format!("expected an error, planned {p:?}")),
    }
}

/// A 0.36 m line with Cartesian limits of 1e12: the line alone would take 0.23 ms and drive the
/// joints at thousands of rad/s. Cartesian point-to-point slows it to keep the joint limits, and
/// the verdict rests on at least 1000 rows, not on the two samples of a 0.23 ms motion.
#[test]
fn cartesian_ptp_slows_a_line_to_keep_the_joint_limits() -> TestResult {
    let path = job(
        "fast-line",
        "scorbot.toml",
        "planner = \"ptp\"\n[limits.cartesian]\nvelocity = 1e12\nacceleration = 1e12\njerk = 1e12\n\
         [[waypoints]]\nposition = [0.4, -0.1, 0.3]\n[[waypoints]]\nposition = [0.4, 0.2, 0.5]\n",
    )?;
    let (job, robot) = plan_file(&path)?;
    let p = plan(&job, &robot, &PlanOptions::default())?;
    eprintln!("{:.4} s: {} ({:?})", p.duration, p.report, p.notes);
    assert_within_limits(&p);
    assert!(p.duration > 0.5, "{} s", p.duration);
    assert!(p.verified_rows >= 1000, "{} rows", p.verified_rows);
    let r = p.report.max_ratio;
    let joint = [r.joint_velocity, r.joint_acceleration, r.joint_jerk]
        .into_iter()
        .flatten()
        .fold(0.0f64, f64::max);
    assert!(joint > 0.99, "a joint limit is what binds: {r:?}");
    assert!(
        p.notes
            .iter()
            .any(|n| n.starts_with("the line from waypoints[0] is slowed")),
        "{:?}",
        p.notes
    );
    Ok(())
}

/// A 10 Hz sample rate: the export has a few dozen samples, the verdict still rests on at least
/// 1000 rows and four in every phase of the profiles.
#[test]
fn verdict_rests_on_enough_rows_whatever_the_sample_rate() -> TestResult {
    let (job, robot) = Job::load(&robots().join("jobs/scorbot-joint-ptp.toml"))?;
    let mut coarse = job.clone();
    coarse.sample_rate = 10.0;
    let p = plan(&coarse, &robot, &PlanOptions::default())?;
    assert!(p.sample_count < 40, "{} samples", p.sample_count);
    assert!(p.verified_rows >= 1000, "{} rows", p.verified_rows);
    let mut phases = Vec::new();
    trajgen::trajectory::Trajectory::phase_times(&p.motion, &mut phases);
    assert!(phases.len() > 10);
    assert_within_limits(&p);
    Ok(())
}

/// LSwB blending through the Scorbot's fully stretched point (q2 = q3 = 0): the joints race
/// there; every limit holds (q̇3 once came out at 1.5001 against 1.5).
#[test]
fn lswb_through_the_stretched_point_holds_every_limit() -> TestResult {
    let path = job(
        "stretch-through",
        "scorbot.toml",
        "planner = \"lswb\"\nstart_joints = [0.0, -0.3, 0.6]\n[limits.cartesian]\nvelocity = 0.37\n\
         acceleration = 0.89\njerk = 4.45\n[[waypoints]]\nposition = [0.45, -0.2, 0.3585]\n\
         [[waypoints]]\nposition = [0.6, -0.037, 0.3585]\nblend = 0.05\n[[waypoints]]\n\
         position = [0.45, 0.15, 0.3585]\n",
    )?;
    let (job, robot) = plan_file(&path)?;
    let p = plan(&job, &robot, &PlanOptions::default())?;
    eprintln!("{:.4} s: {}", p.duration, p.report);
    assert_within_limits(&p);
    Ok(())
}

/// A line that ends on the fully stretched point: the joint accelerations grow without bound as
/// the arm stops there, so no slowdown helps. A clear error at the waypoint, not a 272 s motion
/// with NaN samples.
#[test]
fn a_stop_on_the_stretched_point_is_a_clear_error() -> TestResult {
    for planner in ["lswb", "ptp"] {
        let path = job(
            &format!("stretch-end-{planner}"),
            "scorbot.toml",
            &format!(
                "planner = \"{planner}\"\nstart_joints = [0.0, -0.3, 0.6]\n[limits.cartesian]\n\
                 velocity = 0.37\nacceleration = 0.89\njerk = 4.45\n[[waypoints]]\n\
                 position = [0.45, -0.037, 0.3585]\n[[waypoints]]\nposition = [0.6, -0.037, 0.3585]\n"
            ),
        )?;
        let (job, robot) = plan_file(&path)?;
        let e = failure(plan(&job, &robot, &PlanOptions::default()))?;
        eprintln!("{planner}: {e}");
        assert_eq!(e.key, "waypoints[1].position", "{e}");
        assert_eq!(e.line, Some(11), "{e}");
        assert!(
            matches!(e.kind, PlanErrorKind::Limits | PlanErrorKind::Singular),
            "{e}"
        );
        assert!(e.message.contains("singular"), "{e}");
    }
    Ok(())
}
