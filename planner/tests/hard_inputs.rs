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

/// A 10 Hz sample rate puts the samples 0.1 s apart, four times what the check of the exported
/// samples accepts (a quarter of the Scorbot's shortest acceleration ramp, 0.1 s): refused up
/// front, naming `sample_rate` and the slowest rate that works. At that rate, 40 Hz, the
/// export has a few hundred samples and the verdict still rests on at least 1000 rows and four
/// in every phase of the profiles.
#[test]
fn verdict_rests_on_enough_rows_whatever_the_sample_rate() -> TestResult {
    let (job, robot) = Job::load(&robots().join("jobs/scorbot-joint-ptp.toml"))?;
    let mut coarse = job.clone();
    coarse.sample_rate = 10.0;
    let e = plan(&coarse, &robot, &PlanOptions::default())
        .err()
        .ok_or("10 Hz was planned")?;
    assert_eq!(e.key, "sample_rate", "{e}");
    assert!(
        e.to_string().contains("0.025 s") && e.to_string().contains("sample at 40 Hz"),
        "{e}"
    );
    coarse.sample_rate = 40.0;
    let p = plan(&coarse, &robot, &PlanOptions::default())?;
    assert!(p.report.feasible, "{}", p.report);
    assert!(p.sample_count < 400, "{} samples", p.sample_count);
    assert!(p.verified_rows >= 1000, "{} rows", p.verified_rows);
    let mut phases = Vec::new();
    trajgen::trajectory::Trajectory::phase_times(&p.motion, &mut phases);
    // Four verified rows in every phase: `plan::verify`'s unit test
    // `every_phase_has_four_rows_at_a_coarse_sample_rate` counts them on this job and rate.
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

/// The samples of a plan, or a test failure.
fn samples<'a, K: Kinematics + ?Sized>(
    p: &'a Plan<'_, K>,
) -> Result<&'a trajgen::trajectory::Samples, String> {
    p.samples().ok_or_else(|| "no samples kept".to_string())
}

/// The joint that stays at its start value through the whole motion, if exactly one does.
fn held_joint(s: &trajgen::trajectory::Samples) -> Vec<usize> {
    let n = s.q(0).len();
    (0..n)
        .filter(|&j| (0..s.len()).all(|k| s.q(k)[j] == s.q(0)[j] && s.qd(k)[j] == 0.0))
        .collect()
}

/// The redundant iiwa (7 joints, pose task): Cartesian LSwB and Cartesian PTP through roll
/// ±π. One joint is held at its start value (an extended task), so q is a function of the
/// tool's path alone and q̇, q̈, q⃛ are its exact derivatives: the checker's derivative
/// consistency (finite differences of q against q̇, q̈, q⃛ at every sample) passes, and every
/// limit holds. Rolls near ±π turn the short way: no joint moves by anything like 2π.
#[test]
fn redundant_arm_motions_are_consistent_derivatives_of_one_joint_path() -> TestResult {
    for planner in ["lswb", "ptp"] {
        let path = job(
            &format!("iiwa-{planner}"),
            "iiwa7.toml",
            &format!(
                "planner = \"{planner}\"\nstart_joints = [0.0, 0.5, 0.0, -1.2, 0.0, 0.8, 0.0]\n\
                 [limits.cartesian]\nvelocity = [0.3, 0.3, 0.3, 0.8, 0.8, 0.8]\n\
                 acceleration = [1.0, 1.0, 1.0, 2.0, 2.0, 2.0]\njerk = [10.0, 10.0, 10.0, 20.0, 20.0, 20.0]\n\
                 [[waypoints]]\nposition = [0.673432, 0.0, 0.576103]\nrpy = [3.141593, 0.641593, 3.141593]\n\
                 [[waypoints]]\nposition = [0.6, 0.15, 0.5]\nrpy = [3.0, 0.5, -3.0]\nblend = 0.05\n\
                 [[waypoints]]\nposition = [0.55, -0.1, 0.65]\nrpy = [-3.1, 0.7, 3.1]\n"
            ),
        )?;
        let (job, robot) = plan_file(&path)?;
        let p = plan(&job, &robot, &PlanOptions::default())?;
        eprintln!(
            "iiwa {planner}: {:.4} s: {} ({:?})",
            p.duration, p.report, p.notes
        );
        assert_within_limits(&p);
        let s = samples(&p)?;
        assert_eq!(held_joint(s).len(), 1, "{planner}: one joint held");
        assert!(
            p.notes.iter().any(|n| n.contains("it holds")),
            "{planner}: {:?}",
            p.notes
        );
        let mut largest = 0.0f64;
        for k in 1..s.len() {
            for (a, b) in s.q(k).iter().zip(s.q(k - 1)) {
                largest = largest.max((a - b).abs());
            }
        }
        assert!(largest < 0.05, "{planner}: a joint stepped {largest} rad");
        // The same job with the held joint named: the motion holds that one.
        let mut asked = job.clone();
        asked.hold_joints = Some(vec!["a3".to_string()]);
        let p = plan(&asked, &robot, &PlanOptions::default())?;
        assert_within_limits(&p);
        assert_eq!(held_joint(samples(&p)?), vec![2], "{planner}");
        assert!(
            p.notes.iter().any(|n| n.contains("(hold_joints)")),
            "{:?}",
            p.notes
        );
    }
    Ok(())
}

/// Roll from −3.14159 to 3.1 is 0.04 rad the short way: a quick motion with no 2π swing of a
/// joint (it used to take 12.8 s the long way round with joint 4 jumping by 2π).
#[test]
fn roll_across_pi_turns_the_short_way() -> TestResult {
    let q0 = [0.3, -1.4, 1.6, -1.8, -1.5, 0.2];
    let robot = RuntimeRobot::from_file(&robots().join("ur5.toml"), &Default::default())?;
    let mut td = trajgen::TaskDerivatives::for_robot(&robot, 0);
    robot.evaluate(&q0, &mut td);
    let x = td.value().to_vec();
    // The figures: −3.14159 is the roll as a user types it, not π.
    #[allow(clippy::approx_constant)]
    let roll = [-3.14159, 3.1];
    for planner in ["ptp", "lswb"] {
        let path = job(
            &format!("roll-{planner}"),
            "ur5.toml",
            &format!(
                "planner = \"{planner}\"\nstart_joints = {q0:?}\n[limits.cartesian]\n\
                 velocity = [0.3, 0.3, 0.3, 0.5, 0.5, 0.5]\nacceleration = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n\
                 jerk = [10.0, 10.0, 10.0, 10.0, 10.0, 10.0]\n\
                 [[waypoints]]\nposition = [{}, {}, {}]\nrpy = [{}, {}, {}]\n\
                 [[waypoints]]\nposition = [{}, {}, {}]\nrpy = [{}, {}, {}]\n",
                x[0],
                x[1],
                x[2],
                roll[0],
                x[4],
                x[5],
                x[0],
                x[1] + 0.02,
                x[2],
                roll[1],
                x[4],
                x[5]
            ),
        )?;
        let (job, robot) = plan_file(&path)?;
        let p = plan(&job, &robot, &PlanOptions::default())?;
        eprintln!(
            "roll across pi, {planner}: {:.4} s: {}",
            p.duration, p.report
        );
        assert_within_limits(&p);
        assert!(p.duration < 2.0, "{planner}: {} s", p.duration);
        let s = samples(&p)?;
        let (first, last) = (s.q(0), s.q(s.len() - 1));
        for (j, (a, b)) in first.iter().zip(last).enumerate() {
            assert!((a - b).abs() < 0.5, "{planner}: joint {j} moved {a} -> {b}");
        }
    }
    Ok(())
}

/// A pose move to or through pitch = π/2 (gimbal lock): the roll and yaw rates the job limits
/// are unbounded there, so the job is a clear error naming where — refused when it reads a
/// waypoint's `rpy` at π/2, failed by both planners with the key `waypoints[1].rpy` when the
/// move passes π/2 between waypoints (pitch 1.2 to π − 1.2) — never a motion, NaN samples or
/// `null` ratios for limits that are set.
#[test]
fn pitch_at_gimbal_lock_is_an_error_naming_where() -> TestResult {
    let robot = RuntimeRobot::from_file(&robots().join("ur5.toml"), &Default::default())?;
    let q0 = [0.3, -1.4, 1.6, -1.8, -1.5, 0.2];
    let mut td = trajgen::TaskDerivatives::for_robot(&robot, 0);
    robot.evaluate(&q0, &mut td);
    let x = td.value().to_vec();
    for planner in ["ptp", "lswb"] {
        for end_pitch in [std::f64::consts::FRAC_PI_2, std::f64::consts::PI - 1.2] {
            let path = job(
                &format!("gimbal-{planner}"),
                "ur5.toml",
                &format!(
                    "planner = \"{planner}\"\nstart_joints = {q0:?}\n[limits.cartesian]\n\
                     velocity = [0.3, 0.3, 0.3, 0.5, 0.5, 0.5]\nacceleration = 1.0\njerk = 10.0\n\
                     [[waypoints]]\nposition = [{}, {}, {}]\nrpy = [{}, 1.2, {}]\n\
                     [[waypoints]]\nposition = [{}, {}, {}]\nrpy = [{}, {}, {}]\n",
                    x[0], x[1], x[2], x[3], x[5], x[0], x[1], x[2], x[3], end_pitch, x[5]
                ),
            )?;
            let (job, robot) = match plan_file(&path) {
                Ok(loaded) => loaded,
                Err(e) => {
                    eprintln!("gimbal lock, {planner}, pitch {end_pitch}: refused: {e}");
                    let e = e.downcast::<trajgen::io::job::JobError>()?;
                    assert_eq!(end_pitch, std::f64::consts::FRAC_PI_2, "{e}");
                    assert_eq!(e.key, "waypoints[1].rpy", "{e}");
                    assert!(e.message.contains("gimbal"), "{e}");
                    continue;
                }
            };
            // Only the move through the lock loads; both planners fail it at the waypoint.
            assert_ne!(end_pitch, std::f64::consts::FRAC_PI_2, "{planner}: loaded");
            let e = plan(&job, &robot, &PlanOptions::default())
                .err()
                .ok_or_else(|| format!("{planner}: a move through pitch π/2 was planned"))?;
            eprintln!("gimbal lock, {planner}, pitch {end_pitch}: {e}");
            assert_eq!(e.key, "waypoints[1].rpy", "{e}");
            assert!(e.message.contains("gimbal"), "{e}");
        }
    }
    Ok(())
}
