//! Issue 16, the referee: the plans the checker used to misjudge at high sample rates, each
//! planned again and judged by limits measured here through the derivative tensors (not the
//! checker's Taylor route).

use std::path::{Path, PathBuf};

use trajgen::Kinematics;
use trajgen::check::{CheckOptions, ViolationKind, check};
use trajgen::io::csv::SampleTable;
use trajgen::io::job::Job;
use trajgen::plan::{PlanOptions, check_limits, plan};
use trajgen::trajectory::task_derivatives;

type TestResult = Result<(), Box<dyn std::error::Error>>;

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

/// A job file in a fresh directory: `robot` (a file of `robots/`) and the rest of the text.
fn job(dir: &tempfile::TempDir, name: &str, robot: &str, rest: &str) -> Result<Job, String> {
    let path = dir.path().join(format!("{name}.toml"));
    let robot = robots().join(robot);
    let text = format!("robot = {:?}\n{rest}", robot.to_string_lossy());
    std::fs::write(&path, text).map_err(|e| e.to_string())?;
    Job::from_file(&path).map_err(|e| e.to_string())
}

fn keep_all() -> PlanOptions {
    PlanOptions {
        keep_samples: usize::MAX,
        ..PlanOptions::default()
    }
}

/// The largest |task velocity|, |acceleration|, |jerk| per axis over the samples, through the
/// tensors.
fn task_peaks(samples: &trajgen::trajectory::Samples, robot: &impl Kinematics) -> Vec<[f64; 3]> {
    let rates = task_derivatives(samples, robot);
    let mut peaks = vec![[0.0f64; 3]; samples.task_dim()];
    for k in 0..samples.len() {
        for (i, p) in peaks.iter_mut().enumerate() {
            p[0] = p[0].max(rates.xd(k)[i].abs());
            p[1] = p[1].max(rates.xdd(k)[i].abs());
            p[2] = p[2].max(rates.xddd(k)[i].abs());
        }
    }
    peaks
}

const UR5_HELIX: &str = "planner = \"pcm\"\nspace = \"cartesian\"\nsample_rate = RATE\n\
    [limits.cartesian]\nvelocity = [0.25, 0.25, 0.25, 1.0, 1.0, 1.0]\n\
    acceleration = [1.0, 1.0, 1.0, 4.0, 4.0, 4.0]\njerk = [10.0, 10.0, 10.0, 40.0, 40.0, 40.0]\n\
    norm = false\n[path]\nshape = \"helix\"\ncentre = [-0.4869, -0.10915, 0.40]\nradius = 0.05\n\
    rise = 0.05\nturns = 2\nrpy_start = [3.141592653589793, 0.0, 1.5707963267948966]\n\
    rpy_end = [3.141592653589793, 0.3, 2.5]\n[pcm]\nknots = 4\n";

/// Item 1: the UR5 helix on four knots, whose tool y-jerk came out 1.071 × its limit when
/// planned at 100 kHz (the differenced jerk's rounding allowance hid it): at 50 kHz it is now
/// slowed exactly as at 2 kHz, and every task peak, measured through the tensors, is within
/// its limit.
#[test]
fn the_ur5_helix_at_50_khz_keeps_its_cartesian_jerk() -> TestResult {
    let dir = tempfile::tempdir()?;
    let slow = job(
        &dir,
        "slow",
        "ur5.toml",
        &UR5_HELIX.replace("RATE", "2000.0"),
    )?;
    let fast = job(
        &dir,
        "fast",
        "ur5.toml",
        &UR5_HELIX.replace("RATE", "50000.0"),
    )?;
    let robot = fast.open_robot()?;
    fast.validate(&robot)?;
    let at_2k = plan(&slow, &robot, &PlanOptions::default())?;
    let at_50k = plan(&fast, &robot, &keep_all())?;
    assert!(at_2k.report.feasible, "{}", at_2k.report);
    assert!(at_50k.report.feasible, "{}", at_50k.report);
    // Slowed (the motion found over its jerk limit between the knots is stretched): 3.3402 s at
    // both rates, not the 3.2618 s once reported feasible.
    assert!(
        (at_50k.duration - at_2k.duration).abs() < 1e-3 * at_2k.duration,
        "{} s at 50 kHz, {} s at 2 kHz",
        at_50k.duration,
        at_2k.duration
    );
    assert!(at_50k.duration > 3.3, "{}", at_50k.duration);
    let samples = at_50k.samples().ok_or("no samples")?;
    let limits = check_limits(&fast, &robot);
    let cart = limits.cartesian.as_ref().ok_or("no Cartesian limits")?;
    for (i, p) in task_peaks(samples, &robot).iter().enumerate() {
        for (o, limit) in [&cart.velocity, &cart.acceleration, &cart.jerk]
            .iter()
            .enumerate()
        {
            let limit = limit.as_ref().ok_or("missing limit")?[i];
            assert!(
                p[o] <= limit * (1.0 + 1e-9),
                "axis {i} order {}: {} over {limit}",
                o + 1,
                p[o]
            );
        }
    }
    Ok(())
}

/// Item 1: the bundled straight line sampled at 100 kHz, judged against a job whose Cartesian
/// jerk limit is 2.0 m/s³ (the line's is 4.45): infeasible, the ratio 4.45 / 2.
#[test]
fn the_line_at_100_khz_is_judged_against_a_lower_jerk_limit() -> TestResult {
    let (mut job, robot) = Job::load(&robots().join("jobs/straight-line.toml"))?;
    job.sample_rate = 100_000.0;
    let planned = plan(&job, &robot, &keep_all())?;
    assert!(planned.report.feasible, "{}", planned.report);
    let table = SampleTable::from_samples(planned.samples().ok_or("no samples")?);
    let mut limits = check_limits(&job, &robot);
    let cart = limits.cartesian.as_mut().ok_or("no Cartesian limits")?;
    cart.jerk = Some(vec![2.0]);
    let report = check(&table, &robot, &limits, &CheckOptions::default());
    assert!(!report.feasible);
    let ratio = report.max_ratio.cartesian_jerk.ok_or("no ratio")?;
    assert!((ratio - 4.45 / 2.0).abs() < 1e-6, "{ratio}");
    let v = report.worst_violation().ok_or("no violation")?;
    assert_eq!(v.kind, ViolationKind::Limit);
    assert!(v.column.ends_with("ddd"), "{v:?}");
    Ok(())
}

/// Item 2: a Scorbot quarter circle near the edge of the workspace, whose joint columns (from
/// inverse kinematics near a singular pose) carry a noise of 1e-13 relative: at 100 kHz it was
/// refused by a consistency residual of 1.1e-13 against a tolerance of 4.7e-14. Feasible now,
/// at the duration it has at 2 kHz.
#[test]
fn the_scorbot_circle_at_100_khz_is_feasible() -> TestResult {
    let dir = tempfile::tempdir()?;
    let text = |rate: &str| {
        format!(
            "planner = \"pcm\"\nspace = \"cartesian\"\nsample_rate = {rate}\n\
             [limits.cartesian]\nvelocity = 0.37\nacceleration = 0.89\njerk = 4.45\n\
             [path]\nshape = \"circle\"\ncentre = [0.15, -0.037, 0.3585]\nradius = 0.449\n\
             normal = [0.0, 1.0, 0.0]\nstart_angle = -0.8836\nturns = 0.25\n"
        )
    };
    let fast = job(&dir, "fast", "scorbot.toml", &text("100000.0"))?;
    let slow = job(&dir, "slow", "scorbot.toml", &text("2000.0"))?;
    let robot = fast.open_robot()?;
    fast.validate(&robot)?;
    let at_100k = plan(&fast, &robot, &PlanOptions::default())?;
    assert!(at_100k.report.feasible, "{}", at_100k.report);
    let at_2k = plan(&slow, &robot, &PlanOptions::default())?;
    assert!(at_2k.report.feasible, "{}", at_2k.report);
    assert!(
        (at_100k.duration - at_2k.duration).abs() < 1e-6,
        "{} vs {}",
        at_100k.duration,
        at_2k.duration
    );
    Ok(())
}

/// Item 4: the bundled helix at `sample_rate = 1.0` was planned "feasible" (its verification
/// ran on a denser grid) and written, then refused by `trajtui check`. Refused up front now,
/// at `sample_rate`, with the rate that works.
#[test]
fn a_rate_the_check_cannot_judge_is_refused_before_planning() -> TestResult {
    let (mut job, robot) = Job::load(&robots().join("jobs/scorbot-helix.toml"))?;
    job.sample_rate = 1.0;
    let e = plan(&job, &robot, &PlanOptions::default())
        .err()
        .ok_or("planned at 1 Hz")?;
    assert_eq!(e.key, "sample_rate", "{e}");
    let text = e.to_string();
    assert!(text.contains("scorbot-helix.toml:"), "{text}");
    assert!(text.contains("sample at 40 Hz or faster"), "{text}");
    job.sample_rate = 40.0;
    let p = plan(&job, &robot, &PlanOptions::default())?;
    assert!(p.report.feasible, "{}", p.report);
    Ok(())
}

/// The other end: a rate at which the motion does not fit a plan (1e300 Hz, and 1e8 Hz:
/// 1.59e8 samples of the bundled line) is the rate's fault, not a limit's, while the motion
/// fits at a rate the check accepts: refused at `sample_rate`, with the rates that work and
/// numbers a reader can take in (`1e300`, not three hundred digits).
#[test]
fn a_rate_too_fast_to_sample_is_refused_at_sample_rate() -> TestResult {
    let (mut job, robot) = Job::load(&robots().join("jobs/straight-line.toml"))?;
    for rate in [1e300, 1e8] {
        job.sample_rate = rate;
        let e = plan(&job, &robot, &PlanOptions::default())
            .err()
            .ok_or("planned")?;
        assert_eq!(e.key, "sample_rate", "{e}");
        let text = e.to_string();
        assert!(
            text.contains("Hz or slower (and at 40 Hz or faster"),
            "{text}"
        );
        assert!(text.len() < 400 && !text.contains("00000000000"), "{text}");
    }
    Ok(())
}
