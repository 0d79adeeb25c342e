//! Path jobs that fail only for real reasons (issue 16, items 5, 7, 8, 10 and 13): degenerate
//! or extreme numbers in a job are planned correctly where they can be, and refused otherwise
//! with an error that names the key concerned and the cause, never one that blames something
//! else (a gimbal lock, a singular arm, a missing limit) or names only the file.
//!
//! Every job is written inline to a temporary folder, its robot given by an absolute path.

use std::path::{Path, PathBuf};

use tempfile::TempDir;
use trajgen::io::job::{Job, JobError, JobErrorKind};
use trajgen::kinematics::description::ErrorKind;
use trajgen::plan::{PlanError, PlanErrorKind, PlanOptions, plan};
use trajgen::{LoadOptions, RuntimeRobot};

type TestResult = Result<(), Box<dyn std::error::Error>>;

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

/// The Table 6.2 limits (per axis) for the Scorbot jobs.
const SCORBOT_LIMITS: &str =
    "[limits.cartesian]\nvelocity = 0.37\nacceleration = 0.89\njerk = 4.45\n";

/// Illustrative UR5 pose limits (as `robots/jobs/ur5-pose-line.toml`).
const UR5_LIMITS: &str = "[limits.cartesian]\nvelocity = [0.25, 0.25, 0.25, 1.0, 1.0, 1.0]\n\
     acceleration = [1.0, 1.0, 1.0, 4.0, 4.0, 4.0]\njerk = [10.0, 10.0, 10.0, 40.0, 40.0, 40.0]\n";

/// The job file `name` in `dir`: `robot = '<robots>/robot'` and then `body`.
fn write_job(dir: &TempDir, name: &str, robot: &str, body: &str) -> std::io::Result<PathBuf> {
    let path = dir.path().join(format!("{name}.toml"));
    let robot = robots()
        .join(robot)
        .display()
        .to_string()
        .replace('\\', "/");
    std::fs::write(&path, format!("robot = '{robot}'\n{body}"))?;
    Ok(path)
}

/// A `pcm` job on the Scorbot with the Table 6.2 limits and the `[path]` lines `path`.
fn scorbot_path(dir: &TempDir, name: &str, path: &str) -> std::io::Result<PathBuf> {
    write_job(
        dir,
        name,
        "scorbot.toml",
        &format!("planner = \"pcm\"\n{SCORBOT_LIMITS}[path]\n{path}"),
    )
}

/// The error of loading a job that must be refused.
fn refused(path: &Path) -> Result<JobError, String> {
    match Job::load(path) {
        Ok((job, _)) => Err(format!("expected a refusal, got {job:?}")),
        Err(e) => Ok(e),
    }
}

/// The error of planning a job (read and validated) that must fail.
fn plan_failure(path: &Path) -> Result<PlanError, Box<dyn std::error::Error>> {
    let (job, robot) = Job::load(path)?;
    match plan(&job, &robot, &PlanOptions::default()) {
        Ok(p) => Err(format!(
            "expected a planning error, planned {:.4} s: {}",
            p.duration, p.report
        )
        .into()),
        Err(e) => Ok(e),
    }
}

/// `e` is at `key`, on the line of `key` in `path`'s text, and its message has every one of
/// `words` and none of `wrong` (the causes it must not blame).
fn assert_job_error(e: &JobError, path: &Path, key: &str, words: &[&str], wrong: &[&str]) {
    assert_eq!(e.key, key, "{e}");
    assert_eq!(e.file.as_deref(), Some(path), "{e}");
    assert!(e.line.is_some(), "no line: {e}");
    let text = e.to_string();
    let shown = format!("{}:{}: {key}: ", path.display(), e.line.unwrap_or(0));
    assert!(text.starts_with(&shown), "{text}");
    for w in words {
        assert!(text.contains(w), "{w:?} not in: {text}");
    }
    for w in wrong {
        assert!(!text.contains(w), "blames {w:?}: {text}");
    }
}

/// The circle asked for — centre `c`, unit normal `n`, radius `r` — holds every tool point
/// of the plan's samples (the task columns, from the joints through the kinematics) to
/// `tol` m: distance from the plane and from the circle in it.
fn assert_on_circle(samples: &trajgen::trajectory::Samples, c: [f64; 3], n: [f64; 3], r: f64) {
    let mut worst = [0.0f64; 2];
    for k in 0..samples.len() {
        let x = samples.x(k);
        let d = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
        let off_plane = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
        let radial = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - off_plane * off_plane).sqrt();
        worst[0] = worst[0].max(off_plane.abs());
        worst[1] = worst[1].max((radial - r).abs());
    }
    assert!(
        worst[0] < 1e-9 && worst[1] < 1e-9,
        "off the circle asked for: {:.3e} m from its plane, {:.3e} m from its radius",
        worst[0],
        worst[1]
    );
}

/// Item 5: a circle normal of `[1.5e308, 1.5e308, 0]`, whose length exceeds `f64::MAX`, is
/// the direction `[1, 1, 0]/√2`: normalised by its largest component first, the circle lies
/// in the vertical plane asked for (it was a line along x, 0.07 m off the circle), and the
/// plan is the one of `normal = [1, 1, 0]` bit for bit.
#[test]
fn a_huge_circle_normal_is_a_direction_and_the_circle_lies_where_asked() -> TestResult {
    let dir = TempDir::new()?;
    let (centre, radius) = ([0.4, 0.0, 0.3], 0.05);
    let circle = |normal: &str| {
        format!("shape = \"circle\"\ncentre = [0.4, 0.0, 0.3]\nradius = 0.05\nnormal = {normal}\n")
    };
    let huge = scorbot_path(&dir, "huge-normal", &circle("[1.5e308, 1.5e308, 0.0]"))?;
    let unit = scorbot_path(&dir, "unit-normal", &circle("[1.0, 1.0, 0.0]"))?;
    let (job, robot) = Job::load(&huge)?;
    let planned = plan(&job, &robot, &PlanOptions::default())?;
    assert!(planned.report.feasible, "{}", planned.report);
    let samples = planned.samples().ok_or("no samples kept")?;
    let n = [0.5f64.sqrt(), 0.5f64.sqrt(), 0.0];
    assert_on_circle(samples, centre, n, radius);
    // Not a line: the tool goes round, up and down by the radius in the vertical plane.
    let z: Vec<f64> = (0..samples.len()).map(|k| samples.x(k)[2]).collect();
    let (lo, hi) = z
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    assert!((hi - lo - 2.0 * radius).abs() < 1e-6, "z from {lo} to {hi}");

    let (job, robot) = Job::load(&unit)?;
    let same = plan(&job, &robot, &PlanOptions::default())?;
    let other = same.samples().ok_or("no samples kept")?;
    assert_eq!(samples.len(), other.len());
    for k in 0..samples.len() {
        assert!(
            samples
                .q(k)
                .iter()
                .zip(other.q(k))
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "sample {k} differs from normal = [1, 1, 0]"
        );
    }
    Ok(())
}

/// Item 5, "audit every vector key the same way": huge finite components in `[path]` and in
/// waypoints are refused at their key for what they are (too far for `f64` arithmetic, no
/// robot reaching them), where they overflowed into a wrong cause: a gimbal lock (a centre of
/// 1.7e308), a singular arm (a rise of 1.7e308), coinciding points (a chord or a line longer
/// than `f64::MAX`), a NaN velocity limit (a waypoint at 1e200 m).
#[test]
fn huge_vector_components_are_refused_at_their_key_for_what_they_are() -> TestResult {
    let dir = TempDir::new()?;
    let wrong = ["gimbal", "singular", "coincide", "NaN", "velocity limit"];
    let cases: [(&str, &str, &[&str]); 7] = [
        (
            "shape = \"circle\"\ncentre = [1.7e308, 0.0, 0.3]\nradius = 1e308\n",
            "path.centre",
            &["overflow f64", "beyond 1e150"],
        ),
        (
            "shape = \"circle\"\ncentre = [0.4, 0.0, 0.3]\nradius = 1e300\n",
            "path.radius",
            &["beyond 1e150"],
        ),
        (
            "shape = \"helix\"\ncentre = [0.4, 0.0, 0.3]\nradius = 0.05\nrise = 1.7e308\n",
            "path.rise",
            &["beyond 1e150"],
        ),
        (
            "shape = \"line\"\nstart = [-1.5e308, -1.5e308, 0.0]\nend = [0.0, 0.0, 0.0]\n",
            "path.end",
            &["too far apart"],
        ),
        (
            "shape = \"line\"\nstart = [-1e308, 0.0, 0.0]\nend = [1e308, 0.0, 0.0]\n",
            "path.end",
            &["too far apart"],
        ),
        (
            "shape = \"line\"\nstart = [1e200, 0.0, 0.0]\nend = [0.4, 0.0, 0.3]\n",
            "path.start",
            &["beyond 1e150"],
        ),
        (
            "shape = \"waypoints\"\npoints = [[0.4, 0.0, 0.3], [1.5e308, 1.5e308, 0.0]]\n",
            "path.points[1]",
            &["1.5e308", "beyond 1e150"],
        ),
    ];
    for (i, (body, key, words)) in cases.iter().enumerate() {
        let path = scorbot_path(&dir, &format!("huge-{i}"), body)?;
        let e = refused(&path)?;
        assert_eq!(e.kind, JobErrorKind::Value, "{e}");
        assert_job_error(&e, &path, key, words, &wrong);
    }
    // A waypoint of an LSwB job.
    let path = write_job(
        &dir,
        "huge-waypoint",
        "scorbot.toml",
        &format!(
            "planner = \"lswb\"\n{SCORBOT_LIMITS}[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n\
             [[waypoints]]\nposition = [1e200, 0.0, 0.0]\n"
        ),
    )?;
    let e = refused(&path)?;
    assert_job_error(
        &e,
        &path,
        "waypoints[1].position",
        &["beyond 1e150"],
        &wrong,
    );
    Ok(())
}

/// Item 7: `norm = true` limits the magnitude of the position with one value; a per-axis
/// vector with different x, y, z (`velocity = [0.37, 0.37, 0.01]`, where z ran at 0.205 m/s)
/// is refused naming the key, in a job file and in a robot file's default limits. A pose
/// job's `[v, v, v, roll, pitch, yaw]` (one value for the position) stays accepted.
#[test]
fn norm_with_a_per_axis_vector_is_refused_naming_the_key() -> TestResult {
    let dir = TempDir::new()?;
    let path = write_job(
        &dir,
        "norm-per-axis",
        "scorbot.toml",
        "planner = \"pcm\"\n[limits.cartesian]\nvelocity = [0.37, 0.37, 0.01]\n\
         acceleration = 0.89\njerk = 4.45\nnorm = true\n[path]\nshape = \"line\"\n\
         start = [0.4, -0.1, 0.3]\nend = [0.4, 0.2, 0.5]\n",
    )?;
    let e = refused(&path)?;
    assert_eq!((e.kind, e.line), (JobErrorKind::Value, Some(4)), "{e}");
    assert_job_error(
        &e,
        &path,
        "limits.cartesian.velocity",
        &["norm = true", "0.37, 0.37, 0.01", "norm = false"],
        &[],
    );
    // One value for x, y and z of a pose robot, with orientation axes of their own.
    let pose = write_job(
        &dir,
        "norm-pose",
        "ur5.toml",
        "planner = \"pcm\"\n[limits.cartesian]\nvelocity = [0.25, 0.25, 0.25, 1.0, 2.0, 1.0]\n\
         acceleration = 1.0\njerk = 10.0\nnorm = true\n[path]\nshape = \"line\"\n\
         start = [-0.4869, -0.13, 0.42]\nend = [-0.4869, -0.05, 0.42]\n\
         rpy = [3.14159, 0.0, 1.5708]\n",
    )?;
    Job::load(&pose)?;

    // The robot file's default Cartesian limits.
    let robot = dir.path().join("robot.toml");
    std::fs::write(
        &robot,
        "name = \"r\"\n[limits.cartesian]\nnorm = true\nvelocity = 0.3\n\
         jerk = [4.45, 1.0, 4.45]\n[[joints]]\ntype = \"revolute\"\na = 0.5\n",
    )?;
    let e = match RuntimeRobot::from_file(&robot, &LoadOptions::default()) {
        Ok(_) => return Err("a robot file with norm and a per-axis jerk was accepted".into()),
        Err(e) => e,
    };
    assert_eq!((e.kind, e.line), (ErrorKind::Value, Some(5)), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("`limits.cartesian.jerk`: norm = true") && text.contains("4.45, 1, 4.45"),
        "{text}"
    );
    Ok(())
}

/// Item 8: `hold_joints = []` on the 7-joint iiwa (a 6-coordinate pose task) held nothing, so
/// the joints were no function of the tool's path (the plan failed its check blaming the
/// limits). It is refused naming `hold_joints`; one name is accepted.
#[test]
fn holding_fewer_joints_than_the_redundancy_is_refused_naming_hold_joints() -> TestResult {
    let dir = TempDir::new()?;
    let body = |held: &str| {
        format!(
            "planner = \"lswb\"\nstart_joints = [0.0, 0.5, 0.0, -1.2, 0.0, 0.8, 0.0]\n\
             hold_joints = {held}\n[limits.cartesian]\nvelocity = [0.3, 0.3, 0.3, 0.8, 0.8, 0.8]\n\
             acceleration = [1.0, 1.0, 1.0, 2.0, 2.0, 2.0]\n\
             jerk = [10.0, 10.0, 10.0, 20.0, 20.0, 20.0]\n\
             [[waypoints]]\nposition = [0.673432, 0.0, 0.576103]\nrpy = [3.141593, 0.641593, 3.141593]\n\
             [[waypoints]]\nposition = [0.6, 0.15, 0.5]\nrpy = [3.0, 0.5, -3.0]\n"
        )
    };
    let path = write_job(&dir, "iiwa-none-held", "iiwa7.toml", &body("[]"))?;
    let e = refused(&path)?;
    assert_eq!((e.kind, e.line), (JobErrorKind::Count, Some(4)), "{e}");
    assert_job_error(
        &e,
        &path,
        "hold_joints",
        &["holding 0 joints", "hold exactly 1"],
        &[],
    );
    let two = write_job(
        &dir,
        "iiwa-two-held",
        "iiwa7.toml",
        &body("[\"a3\", \"a5\"]"),
    )?;
    assert_job_error(
        &refused(&two)?,
        &two,
        "hold_joints",
        &["hold exactly 1"],
        &[],
    );
    let one = write_job(&dir, "iiwa-one-held", "iiwa7.toml", &body("[\"a3\"]"))?;
    Job::load(&one)?;
    Ok(())
}

/// Item 10: `turns = 1e300` on a position robot (its derivatives overflowed: "gimbal lock")
/// and `turns = 1e-12` (a path of 3e-13 m: "give velocity limits", though they are given) are
/// refused at `path.turns`, for what they are.
#[test]
fn extreme_turns_are_refused_at_path_turns() -> TestResult {
    let dir = TempDir::new()?;
    let circle = |turns: &str| {
        format!("shape = \"circle\"\ncentre = [0.4, 0.0, 0.3]\nradius = 0.05\nturns = {turns}\n")
    };
    let wrong = ["gimbal", "velocity limits", "singular"];
    let path = scorbot_path(&dir, "turns-huge", &circle("1e300"))?;
    assert_job_error(
        &refused(&path)?,
        &path,
        "path.turns",
        &["1e300", "1e6"],
        &wrong,
    );
    let path = scorbot_path(&dir, "turns-tiny", &circle("1e-12"))?;
    assert_job_error(
        &refused(&path)?,
        &path,
        "path.turns",
        &["m long", "shorter than 1e-6 m"],
        &wrong,
    );
    Ok(())
}

/// Item 10: a line 1e-9 m long said "give velocity limits" though they are given: it is
/// refused at `path.end`, shorter than a micrometre. A longer line whose limits would still
/// cover it in under a microsecond names the velocity limit that allows it, not a missing one.
#[test]
fn a_line_too_short_for_its_limits_names_the_cause() -> TestResult {
    let dir = TempDir::new()?;
    let path = scorbot_path(
        &dir,
        "line-1nm",
        "shape = \"line\"\nstart = [0.4, -0.1, 0.3]\nend = [0.4, -0.099999999, 0.3]\n",
    )?;
    assert_job_error(
        &refused(&path)?,
        &path,
        "path.end",
        &["shorter than 1e-6 m"],
        &["velocity limits"],
    );
    let path = write_job(
        &dir,
        "line-fast",
        "scorbot.toml",
        // 8 kHz: its joint ramps of 1 ms need samples at 4 kHz or faster (the check's rule).
        "planner = \"pcm\"\nsample_rate = 8000.0\n[limits.cartesian]\nvelocity = 100.0\n\
         acceleration = 1e6\njerk = 1e9\n[limits.joint]\nvelocity = 1e6\nacceleration = 1e9\njerk = 1e12\n\
         [path]\nshape = \"line\"\nstart = [0.4, -0.1, 0.3]\nend = [0.4, -0.09999, 0.3]\n",
    )?;
    let e = plan_failure(&path)?;
    assert_eq!(
        (e.kind, e.key.as_str()),
        (PlanErrorKind::Limits, "path"),
        "{e}"
    );
    let text = e.to_string();
    assert!(
        text.contains("the velocity limit of") && text.contains("too short for these limits"),
        "{text}"
    );
    assert!(!text.contains("give velocity limits"), "{text}");
    Ok(())
}

/// Item 10: a constant `rpy = [0, π/2, 0]` on the UR5 said "the arm is singular"; it is gimbal
/// lock, refused at `path.rpy` (and at `rpy_start`, `rpy_end` and a waypoint's `rpy`). The
/// same tool orientation in other angles, `[-π/2, 0, π/2]`, plans.
#[test]
fn a_pitch_at_gimbal_lock_is_refused_as_such() -> TestResult {
    let dir = TempDir::new()?;
    let line = "shape = \"line\"\nstart = [-0.4869, -0.13, 0.42]\nend = [-0.4869, -0.05, 0.42]\n";
    let ur5 = |name: &str, orientation: &str| {
        write_job(
            &dir,
            name,
            "ur5.toml",
            &format!("planner = \"pcm\"\n{UR5_LIMITS}[path]\n{line}{orientation}"),
        )
    };
    let wrong = ["singular"];
    let path = ur5("gimbal-rpy", "rpy = [0.0, 1.5707963267948966, 0.0]\n")?;
    assert_job_error(
        &refused(&path)?,
        &path,
        "path.rpy",
        &["gimbal lock"],
        &wrong,
    );
    let path = ur5(
        "gimbal-end",
        "rpy_start = [0.0, 1.0, 0.0]\nrpy_end = [0.3, -1.5707963267948966, 0.0]\n",
    )?;
    assert_job_error(
        &refused(&path)?,
        &path,
        "path.rpy_end",
        &["gimbal lock"],
        &wrong,
    );
    let path = write_job(
        &dir,
        "gimbal-waypoint",
        "ur5.toml",
        &format!(
            "planner = \"lswb\"\n{UR5_LIMITS}[[waypoints]]\nposition = [-0.4869, -0.13, 0.42]\n\
             rpy = [3.14159, 0.0, 1.5708]\n[[waypoints]]\nposition = [-0.4869, -0.05, 0.42]\n\
             rpy = [0.0, 1.5707963267948966, 0.0]\n"
        ),
    )?;
    assert_job_error(
        &refused(&path)?,
        &path,
        "waypoints[1].rpy",
        &["gimbal lock"],
        &wrong,
    );
    let same_tool = ur5(
        "no-gimbal",
        "rpy = [-1.5707963267948966, 0.0, 1.5707963267948966]\n",
    )?;
    let (job, robot) = Job::load(&same_tool)?;
    let planned = plan(&job, &robot, &PlanOptions::default())?;
    assert!(planned.report.feasible, "{}", planned.report);
    Ok(())
}

/// Item 10: spline points 1e-11 m apart said "too close to a singular pose"; the spline turns
/// within that distance. Refused at the point, naming the distance.
#[test]
fn spline_points_a_hair_apart_are_refused_at_the_point() -> TestResult {
    let dir = TempDir::new()?;
    let path = scorbot_path(
        &dir,
        "points-close",
        "shape = \"waypoints\"\npoints = [\n  [0.4, -0.1, 0.3],\n  [0.4, -0.09999999999, 0.3],\n  \
         [0.4, 0.1, 0.4],\n]\n",
    )?;
    let e = refused(&path)?;
    assert_eq!(e.line, Some(11), "{e}");
    assert_job_error(
        &e,
        &path,
        "path.points[1]",
        &["points 0 and 1 are", "m apart", "merge them"],
        &["singular"],
    );
    Ok(())
}

/// Item 10: `velocity = 1e-9` gave an error naming only the file (the motion, 3e8 s long, had
/// too many samples). Every planner now names the limit the motion runs at, on its line.
#[test]
fn a_motion_too_long_to_sample_names_the_limit_that_sets_its_pace() -> TestResult {
    let dir = TempDir::new()?;
    let limits = "[limits.cartesian]\nvelocity = 1e-9\nacceleration = 0.89\njerk = 4.45\n";
    let waypoints = "[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n\
                     [[waypoints]]\nposition = [0.4, 0.2, 0.5]\n";
    let jobs = [
        (
            "slow-pcm",
            format!(
                "planner = \"pcm\"\n{limits}[path]\nshape = \"line\"\nstart = [0.4, -0.1, 0.3]\n\
                 end = [0.4, 0.2, 0.5]\n"
            ),
        ),
        (
            "slow-lswb",
            format!("planner = \"lswb\"\n{limits}{waypoints}"),
        ),
        (
            "slow-ptp",
            format!("planner = \"ptp\"\n{limits}{waypoints}"),
        ),
    ];
    for (name, body) in jobs {
        let path = write_job(&dir, name, "scorbot.toml", &body)?;
        let e = plan_failure(&path)?;
        assert_eq!(e.key, "limits.cartesian.velocity", "{name}: {e}");
        assert_eq!(e.line, Some(4), "{name}: {e}");
        let text = e.to_string();
        assert!(
            text.contains("samples") && text.contains("velocity limit of task axis"),
            "{name}: {text}"
        );
    }
    // A joint-space job at a joint velocity of 1e-9 rad/s.
    let path = write_job(
        &dir,
        "slow-joint",
        "scorbot.toml",
        "planner = \"ptp\"\nspace = \"joint\"\n[limits.joint]\nvelocity = 1e-9\n\
         [[waypoints]]\njoints = [0.0, 0.0, 0.0]\n[[waypoints]]\njoints = [0.5, 0.2, 0.1]\n",
    )?;
    let e = plan_failure(&path)?;
    assert_eq!(
        (e.key.as_str(), e.line),
        ("limits.joint.velocity", Some(5)),
        "{e}"
    );
    assert!(e.to_string().contains("velocity limit of joint 1"), "{e}");
    Ok(())
}

/// Item 13: a pcm job's `[[waypoints]]` do nothing, and say so in a note.
#[test]
fn waypoints_in_a_pcm_job_get_a_note() -> TestResult {
    let dir = TempDir::new()?;
    let path = scorbot_path(
        &dir,
        "pcm-waypoints",
        "shape = \"line\"\nstart = [0.4, -0.1, 0.3]\nend = [0.4, 0.2, 0.5]\n\
         [[waypoints]]\nposition = [0.4, -0.1, 0.3]\n[[waypoints]]\nposition = [0.4, 0.0, 0.3]\n",
    )?;
    let (job, robot) = Job::load(&path)?;
    let planned = plan(&job, &robot, &PlanOptions::default())?;
    assert!(planned.report.feasible, "{}", planned.report);
    assert!(
        planned
            .notes
            .iter()
            .any(|n| n.contains("[[waypoints]]") && n.contains("no effect")),
        "{:?}",
        planned.notes
    );
    // Without waypoints, no such note.
    let path = scorbot_path(
        &dir,
        "pcm-plain",
        "shape = \"line\"\nstart = [0.4, -0.1, 0.3]\nend = [0.4, 0.2, 0.5]\n",
    )?;
    let (job, robot) = Job::load(&path)?;
    let planned = plan(&job, &robot, &PlanOptions::default())?;
    assert!(
        !planned.notes.iter().any(|n| n.contains("[[waypoints]]")),
        "{:?}",
        planned.notes
    );
    Ok(())
}

/// Item 13: a path event at `at = 1.0` fires at the end of the motion exactly (it was timed
/// 1–3 µs before), on the last sample; `at = 0.0` at the start.
#[test]
fn a_path_event_at_the_end_fires_at_the_end() -> TestResult {
    for job in ["ur5-pose-line.toml", "scorbot-helix.toml"] {
        let dir = TempDir::new()?;
        let text = std::fs::read_to_string(robots().join("jobs").join(job))?
            .replace("robot = \"../", "robot = \"")
            .replace(
                "robot = \"",
                &format!(
                    "robot = \"{}/",
                    robots().display().to_string().replace('\\', "/")
                ),
            );
        let text = if text.contains("events") {
            text
        } else {
            text + "events = [{ name = \"start\", at = 0.0 }, { name = \"end\", at = 1.0 }]\n"
        };
        let path = dir.path().join(job);
        std::fs::write(&path, text)?;
        let (job, robot) = Job::load(&path)?;
        let planned = plan(&job, &robot, &PlanOptions::default())?;
        let last = planned.events.last().ok_or("no events")?;
        assert_eq!(last.at, Some(1.0));
        assert_eq!(last.time.to_bits(), planned.duration.to_bits(), "{last:?}");
        assert_eq!(last.sample + 1, planned.sample_count, "{last:?}");
        let first = planned.events.first().ok_or("no events")?;
        assert_eq!((first.at, first.time, first.sample), (Some(0.0), 0.0, 0));
    }
    Ok(())
}
