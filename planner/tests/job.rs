//! Job files: the examples load, every error names file, line and key, and no input panics.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trajgen::io::job::{
    EventAt, Job, JobError, JobErrorKind, PathShape, PlannerKind, Space, Target, Transition,
};
use trajgen::{Kinematics, LoadOptions, RuntimeRobot};

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

fn scorbot() -> String {
    robots().join("scorbot.toml").display().to_string()
}

fn ur5() -> String {
    robots().join("ur5.urdf").display().to_string()
}

/// A temporary folder, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new() -> std::io::Result<TempDir> {
        static COUNT: AtomicUsize = AtomicUsize::new(0);
        let n = COUNT.fetch_add(1, Ordering::SeqCst);
        let dir = std::env::temp_dir().join(format!("trajgen-job-test-{}-{n}", std::process::id()));
        std::fs::create_dir_all(&dir)?;
        Ok(TempDir(dir))
    }

    fn write(&self, name: &str, text: &str) -> std::io::Result<PathBuf> {
        let path = self.0.join(name);
        std::fs::write(&path, text)?;
        Ok(path)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Write `text` as a job and load it (with its robot); return the error.
fn load_err(text: &str) -> (JobError, PathBuf) {
    let Ok(dir) = TempDir::new() else {
        panic!("cannot create a temporary folder")
    };
    let Ok(path) = dir.write("bad.toml", text) else {
        panic!("cannot write a temporary job")
    };
    (error_of(Job::load(&path)), path)
}

/// The error of `result`; panics (failing the test) if there is none.
#[track_caller]
fn error_of<T>(result: Result<T, JobError>) -> JobError {
    match result {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

type TestResult = Result<(), Box<dyn std::error::Error>>;

#[track_caller]
fn expect(text: &str, kind: JobErrorKind, line: Option<usize>, key: &str, words: &str) {
    let (err, path) = load_err(text);
    assert_eq!(err.file, path, "{err}");
    assert_eq!(err.kind, kind, "{err}");
    assert_eq!(err.line, line, "{err}");
    assert_eq!(err.key, key, "{err}");
    assert!(
        err.message.contains(words),
        "message {:?} lacks {words:?}",
        err.message
    );
}

fn scorbot_joint_job(body: &str) -> String {
    format!(
        "robot = '{}'\nplanner = \"ptp\"\nspace = \"joint\"\n{body}",
        scorbot()
    )
}

const TWO_JOINT_WAYPOINTS: &str =
    "[[waypoints]]\njoints = [0.0, -0.5, 1.0]\n[[waypoints]]\njoints = [0.5, -1.0, 1.5]\n";

// ---------------------------------------------------------------- the examples

#[test]
fn ur5_example_loads() -> TestResult {
    let (job, robot) = Job::load(&robots().join("jobs/ur5-joint-ptp.toml"))?;
    assert_eq!(job.planner, PlannerKind::Ptp);
    assert_eq!(job.space, Space::Joint);
    assert_eq!(job.tip.as_deref(), Some("tool0"));
    assert_eq!(robot.dof(), 6);
    assert_eq!(job.waypoints.len(), 4);
    assert!(job.robot.ends_with("ur5.urdf"));
    let limits = job.effective_joint_limits(robot.joint_limits());
    assert_eq!(limits[0].velocity, Some(3.15));
    assert_eq!(limits[5].velocity, Some(3.2));
    assert!(
        limits
            .iter()
            .all(|l| l.acceleration == Some(5.0) && l.jerk == Some(50.0))
    );
    let events: Vec<_> = job
        .events()
        .map(|(i, e)| (i, e.name.as_str(), e.at))
        .collect();
    assert_eq!(
        events,
        [
            (0, "approach", EventAt::Fraction(0.5)),
            (2, "gripper_close", EventAt::Arrival)
        ]
    );
    assert_eq!(job.sample_rate, 2000.0);
    assert_eq!(job.seed, 0);
    Ok(())
}

#[test]
fn scorbot_joint_example_loads() -> TestResult {
    let (job, robot) = Job::load(&robots().join("jobs/scorbot-joint-ptp.toml"))?;
    assert_eq!(robot.dof(), 3);
    assert_eq!(job.waypoints.len(), 4);
    assert!(matches!(&job.waypoints[2].target, Target::Joints(q) if q == &[1.2, -1.4, 1.8]));
    assert_eq!(job.waypoints[2].events[0].name, "gripper_close");
    assert_eq!(job.joint, Default::default());
    let limits = job.effective_joint_limits(robot.joint_limits());
    assert!(limits.iter().all(|l| l.velocity == Some(1.5)));
    Ok(())
}

#[test]
fn straight_line_example_loads() -> TestResult {
    let (job, robot) = Job::load(&robots().join("jobs/straight-line.toml"))?;
    assert_eq!(robot.task(), trajgen::TaskKind::Position);
    assert_eq!(job.space, Space::Cartesian);
    let c = job.cartesian.as_ref().ok_or("no cartesian limits")?;
    assert!(c.norm);
    assert_eq!(c.velocity, Some(vec![0.37]));
    assert_eq!(c.acceleration, Some(vec![0.89]));
    assert_eq!(c.jerk, Some(vec![4.45]));
    let ends: Vec<_> = job.waypoints.iter().map(|w| w.target.cartesian()).collect();
    assert_eq!(ends, [Some([0.4, -0.1, 0.3]), Some([0.4, 0.2, 0.5])]);
    assert!(
        job.waypoints
            .iter()
            .all(|w| w.blend == 0.0 && w.transition == Transition::Normal)
    );
    Ok(())
}

#[test]
fn every_key_is_read() -> TestResult {
    let text = format!(
        r#"robot = '{}'
planner = "lswb"
space = "cartesian"
sample_rate = 1000
seed = 7
[limits.cartesian]
velocity = [0.3, 0.3, 0.2]
acceleration = 1
jerk = 5.0
norm = true
[limits.joint]
velocity = 1.0
acceleration = [2.0, 2.0, 2.5]
[[waypoints]]
position = [0.4, -0.1, 0.3]
blend = 0.02
transition = "special"
events = [{{ name = "laser_on" }}, {{ name = "valve", fraction = 0.25 }}]
[[waypoints]]
cylindrical = [0.5, 1.5707963267948966, 0.2]
"#,
        scorbot()
    );
    let job = Job::parse_str(&text, Path::new("/jobs/all.toml"))?;
    assert_eq!(job.planner, PlannerKind::Lswb);
    assert_eq!(job.sample_rate, 1000.0);
    assert_eq!(job.seed, 7);
    let c = job.cartesian.as_ref().ok_or("no cartesian limits")?;
    assert_eq!(c.velocity, Some(vec![0.3, 0.3, 0.2]));
    assert_eq!(c.acceleration, Some(vec![1.0]));
    assert_eq!(job.joint.velocity, Some(vec![1.0]));
    assert_eq!(job.joint.jerk, None);
    let w = &job.waypoints[0];
    assert_eq!(
        (w.blend, w.transition, w.line),
        (0.02, Transition::Special, 14)
    );
    assert_eq!(w.events[1].at, EventAt::Fraction(0.25));
    assert_eq!(w.events[1].line, 18);
    let p = job.waypoints[1].target.cartesian().ok_or("not cartesian")?;
    assert!(p[0].abs() < 1e-15 && (p[1] - 0.5).abs() < 1e-15 && p[2] == 0.2);
    assert_eq!(job.line("limits.joint.acceleration"), Some(13));
    assert_eq!(job.line("waypoints[1].cylindrical"), Some(20));
    let robot = RuntimeRobot::from_file(&job.robot, &LoadOptions::default())?;
    job.validate(&robot)?;
    Ok(())
}

#[test]
fn relative_robot_path_is_resolved_against_the_job() -> TestResult {
    let job = Job::parse_str(
        &format!("robot = \"../scorbot.toml\"\nplanner = \"ptp\"\n{TWO_JOINT_WAYPOINTS}"),
        Path::new("/a/jobs/x.toml"),
    );
    // joints in a cartesian job: still an error, but the path logic is tested below
    assert!(job.is_err());
    let job = Job::parse_str(
        "robot = \"../scorbot.toml\"\nplanner = \"pcm\"\n[path]\nshape = \"helix\"\nradius = 0.25\n",
        Path::new("/a/jobs/x.toml"),
    )?;
    assert_eq!(job.robot, Path::new("/a/jobs/../scorbot.toml"));
    let path = job.path.ok_or("no path")?;
    assert_eq!(path.shape, PathShape::Helix);
    assert_eq!(path.line, 3);
    assert_eq!(
        path.params.get("radius").and_then(|v| v.as_float()),
        Some(0.25)
    );
    assert!(path.params.get("shape").is_none());
    Ok(())
}

// ---------------------------------------------------------------- errors

#[test]
fn display_is_file_line_key_message() {
    let (err, path) = load_err(&scorbot_joint_job("sample_rate = -5.0\n"));
    assert_eq!(
        err.to_string(),
        format!(
            "{}:4: sample_rate: the sample rate (Hz) must be a positive finite number, got -5",
            path.display()
        )
    );
}

#[test]
fn malformed_toml() {
    expect(
        "robot = 'x.toml'\nplanner = \"ptp\nspace = \"joint\"\n",
        JobErrorKind::Syntax,
        Some(2),
        "",
        "malformed TOML",
    );
    expect(
        "robot = 'x.toml'\nrobot = 'y.toml'\n",
        JobErrorKind::Syntax,
        Some(2),
        "",
        "malformed TOML",
    );
}

#[test]
fn not_utf8() -> TestResult {
    let dir = TempDir::new()?;
    let path = dir.0.join("bin.toml");
    std::fs::write(&path, b"robot = 'x'\nplanner = \"\xff\xfe\"\n")?;
    let err = Job::from_file(&path).err().ok_or("expected an error")?;
    assert_eq!(
        (err.kind, err.line),
        (JobErrorKind::Syntax, Some(2)),
        "{err}"
    );
    Ok(())
}

#[test]
fn missing_job_file() -> TestResult {
    let err = Job::from_file(Path::new("/nonexistent/job.toml"))
        .err()
        .ok_or("expected an error")?;
    assert_eq!(err.kind, JobErrorKind::Io);
    assert!(
        err.to_string().starts_with("/nonexistent/job.toml: "),
        "{err}"
    );
    Ok(())
}

#[test]
fn unknown_keys() {
    expect(
        &scorbot_joint_job(&format!("colour = \"red\"\n{TWO_JOINT_WAYPOINTS}")),
        JobErrorKind::Unknown,
        Some(4),
        "colour",
        "unknown field `colour`",
    );
    expect(
        &scorbot_joint_job(
            "[[waypoints]]\njoints = [0.0, 0.0, 0.0]\n[[waypoints]]\njoint = [0.0, 0.0, 0.0]\n",
        ),
        JobErrorKind::Unknown,
        Some(7),
        "waypoints[1].joint",
        "unknown field `joint`",
    );
    expect(
        &scorbot_joint_job(&format!(
            "{TWO_JOINT_WAYPOINTS}events = [{{ name = \"a\" }}, {{ nam = \"b\" }}]\n"
        )),
        JobErrorKind::Unknown,
        Some(8),
        "waypoints[1].events[1].nam",
        "unknown field `nam`",
    );
    expect(
        &scorbot_joint_job(&format!(
            "[limits.joint]\nspeed = 1.0\n{TWO_JOINT_WAYPOINTS}"
        )),
        JobErrorKind::Unknown,
        Some(5),
        "limits.joint.speed",
        "unknown field `speed`",
    );
    expect(
        &scorbot_joint_job(&format!("{TWO_JOINT_WAYPOINTS}[path]\nshape = \"line\"\n")),
        JobErrorKind::Unknown,
        Some(8),
        "path",
        "pcm",
    );
}

#[test]
fn wrong_types() {
    expect(
        &scorbot_joint_job(&format!("sample_rate = \"fast\"\n{TWO_JOINT_WAYPOINTS}")),
        JobErrorKind::Type,
        Some(4),
        "sample_rate",
        "expected a number",
    );
    expect(
        &scorbot_joint_job("[[waypoints]]\njoints = [0.0, \"x\", 1.0]\n"),
        JobErrorKind::Type,
        Some(5),
        "waypoints[0].joints[1]",
        "expected a number",
    );
    expect(
        &scorbot_joint_job(&format!(
            "[limits.joint]\nvelocity = \"1\"\n{TWO_JOINT_WAYPOINTS}"
        )),
        JobErrorKind::Type,
        Some(5),
        "limits.joint.velocity",
        "found string",
    );
    expect(
        &scorbot_joint_job(&format!(
            "[limits.joint]\njerk = [1.0, true, 1.0]\n{TWO_JOINT_WAYPOINTS}"
        )),
        JobErrorKind::Type,
        Some(5),
        "limits.joint.jerk[1]",
        "found boolean",
    );
    expect(
        &scorbot_joint_job(&format!("seed = -1\n{TWO_JOINT_WAYPOINTS}")),
        JobErrorKind::Value,
        Some(4),
        "seed",
        "integer >= 0",
    );
    expect(
        &scorbot_joint_job("waypoints = 3\n"),
        JobErrorKind::Type,
        Some(4),
        "waypoints",
        "expected an array",
    );
}

#[test]
fn missing_required_keys() {
    expect(
        &format!("planner = \"ptp\"\n{TWO_JOINT_WAYPOINTS}"),
        JobErrorKind::Missing,
        None,
        "robot",
        "robot",
    );
    expect(
        &format!(
            "robot = '{}'\nspace = \"joint\"\n{TWO_JOINT_WAYPOINTS}",
            scorbot()
        ),
        JobErrorKind::Missing,
        None,
        "planner",
        "\"ptp\" | \"lswb\" | \"pcm\"",
    );
    expect(
        &scorbot_joint_job(&format!(
            "{TWO_JOINT_WAYPOINTS}events = [{{ fraction = 0.5 }}]\n"
        )),
        JobErrorKind::Missing,
        Some(8),
        "waypoints[1].events[0].name",
        "name",
    );
    expect(
        &scorbot_joint_job("[[waypoints]]\nblend = 0.1\n[[waypoints]]\njoints = [0.0, 0.0, 0.0]\n"),
        JobErrorKind::Missing,
        Some(4),
        "waypoints[0]",
        "no target",
    );
    expect(
        &format!("robot = '{}'\nplanner = \"pcm\"\n", scorbot()),
        JobErrorKind::Missing,
        None,
        "path",
        "[path]",
    );
    expect(
        &format!(
            "robot = '{}'\nplanner = \"pcm\"\n[path]\nradius = 1.0\n",
            scorbot()
        ),
        JobErrorKind::Missing,
        Some(3),
        "path.shape",
        "helix",
    );
    expect(
        &scorbot_joint_job(""),
        JobErrorKind::Missing,
        None,
        "waypoints",
        "at least 2",
    );
    expect(
        &scorbot_joint_job("[[waypoints]]\njoints = [0.0, 0.0, 0.0]\n"),
        JobErrorKind::Count,
        Some(4),
        "waypoints",
        "at least 2",
    );
}

#[test]
fn unknown_names_list_the_allowed_ones() {
    expect(
        &format!("robot = '{}'\nplanner = \"rrt\"\n", scorbot()),
        JobErrorKind::Value,
        Some(2),
        "planner",
        "\"rrt\" (expected one of \"ptp\", \"lswb\", \"pcm\")",
    );
    expect(
        &format!(
            "robot = '{}'\nplanner = \"ptp\"\nspace = \"task\"\n",
            scorbot()
        ),
        JobErrorKind::Value,
        Some(3),
        "space",
        "\"cartesian\", \"joint\"",
    );
    expect(
        &scorbot_joint_job(&format!("{TWO_JOINT_WAYPOINTS}transition = \"smooth\"\n")),
        JobErrorKind::Value,
        Some(8),
        "waypoints[1].transition",
        "\"normal\", \"special\"",
    );
    expect(
        &format!(
            "robot = '{}'\nplanner = \"pcm\"\n[path]\nshape = \"zigzag\"\n",
            scorbot()
        ),
        JobErrorKind::Value,
        Some(3),
        "path.shape",
        "\"line\", \"circle\", \"helix\", \"spiral\", \"waypoints\"",
    );
}

#[test]
fn bad_limits() {
    for (value, key, words) in [
        ("nan", "limits.joint.velocity", "got NaN"),
        ("inf", "limits.joint.velocity", "got inf"),
        ("0.0", "limits.joint.velocity", "positive"),
        ("-1", "limits.joint.velocity", "got -1"),
        ("[1.0, -2.0, 1.0]", "limits.joint.velocity[1]", "got -2"),
        ("[1.0, nan, 1.0]", "limits.joint.velocity[1]", "got NaN"),
    ] {
        expect(
            &scorbot_joint_job(&format!(
                "[limits.joint]\nvelocity = {value}\n{TWO_JOINT_WAYPOINTS}"
            )),
            JobErrorKind::Value,
            Some(5),
            key,
            words,
        );
    }
    expect(
        &format!(
            "robot = '{}'\nplanner = \"ptp\"\n[limits.cartesian]\njerk = -4.45\n",
            scorbot()
        ),
        JobErrorKind::Value,
        Some(4),
        "limits.cartesian.jerk",
        "positive",
    );
    expect(
        &scorbot_joint_job(&format!("sample_rate = 0.0\n{TWO_JOINT_WAYPOINTS}")),
        JobErrorKind::Value,
        Some(4),
        "sample_rate",
        "positive",
    );
}

#[test]
fn bad_waypoint_values() {
    expect(
        &scorbot_joint_job(&format!("{TWO_JOINT_WAYPOINTS}blend = -0.01\n")),
        JobErrorKind::Value,
        Some(8),
        "waypoints[1].blend",
        ">= 0",
    );
    expect(
        &scorbot_joint_job(&format!(
            "[[waypoints]]\njoints = [0.0, 0.0, 0.0]\nevents = [{{ name = \"v\", fraction = 1.5 }}]\n{TWO_JOINT_WAYPOINTS}"
        )),
        JobErrorKind::Value,
        Some(6),
        "waypoints[0].events[0].fraction",
        "[0, 1]",
    );
    expect(
        &scorbot_joint_job(&format!(
            "{TWO_JOINT_WAYPOINTS}events = [{{ name = \"v\", fraction = 0.5 }}]\n"
        )),
        JobErrorKind::Value,
        Some(8),
        "waypoints[1].events[0].fraction",
        "last waypoint",
    );
    expect(
        &scorbot_joint_job(&format!(
            "{TWO_JOINT_WAYPOINTS}events = [{{ name = \"  \" }}]\n"
        )),
        JobErrorKind::Value,
        Some(8),
        "waypoints[1].events[0].name",
        "empty",
    );
    expect(
        &scorbot_joint_job(
            "[[waypoints]]\njoints = [0.0, nan, 0.0]\n[[waypoints]]\njoints = [0.0, 0.0, 0.0]\n",
        ),
        JobErrorKind::Value,
        Some(5),
        "waypoints[0].joints[1]",
        "finite",
    );
    expect(
        &format!(
            "robot = '{}'\nplanner = \"ptp\"\n[[waypoints]]\nposition = [0.4, 0.1]\n",
            scorbot()
        ),
        JobErrorKind::Count,
        Some(4),
        "waypoints[0].position",
        "[x, y, z]",
    );
    expect(
        &format!(
            "robot = '{}'\nplanner = \"ptp\"\n[[waypoints]]\nposition = [0.4, 0.1, 0.3]\njoints = [0.0, 0.0, 0.0]\n",
            scorbot()
        ),
        JobErrorKind::Value,
        Some(3),
        "waypoints[0]",
        "only one of",
    );
}

#[test]
fn targets_must_match_the_space() {
    expect(
        &format!(
            "robot = '{}'\nplanner = \"ptp\"\n{TWO_JOINT_WAYPOINTS}",
            scorbot()
        ),
        JobErrorKind::Value,
        Some(4),
        "waypoints[0].joints",
        "space = \"joint\"",
    );
    expect(
        &scorbot_joint_job(
            "[[waypoints]]\nposition = [0.4, 0.1, 0.3]\n[[waypoints]]\njoints = [0.0, 0.0, 0.0]\n",
        ),
        JobErrorKind::Value,
        Some(5),
        "waypoints[0].position",
        "joints = [...]",
    );
    expect(
        &scorbot_joint_job(&format!("{TWO_JOINT_WAYPOINTS}rpy = [0.0, 0.0, 0.0]\n")),
        JobErrorKind::Value,
        Some(8),
        "waypoints[1].rpy",
        "joint-space",
    );
    expect(
        &format!(
            "robot = '{}'\nplanner = \"pcm\"\nspace = \"joint\"\n[path]\nshape = \"line\"\n",
            scorbot()
        ),
        JobErrorKind::Value,
        Some(3),
        "space",
        "cartesian",
    );
}

// ---------------------------------------------------------------- against the robot

#[test]
fn wrong_number_of_values() {
    expect(
        &scorbot_joint_job(
            "[[waypoints]]\njoints = [0.0, 0.0]\n[[waypoints]]\njoints = [0.1, 0.0]\n",
        ),
        JobErrorKind::Count,
        Some(5),
        "waypoints[0].joints",
        "the robot has 3 joints",
    );
    expect(
        &scorbot_joint_job(
            "[[waypoints]]\njoints = [0.0, 0.0, 0.0]\n[[waypoints]]\njoints = [0.1, 0.0]\n",
        ),
        JobErrorKind::Count,
        Some(7),
        "waypoints[1].joints",
        "waypoints[0] has 3",
    );
    expect(
        &scorbot_joint_job(&format!(
            "[limits.joint]\njerk = [1.0, 2.0]\n{TWO_JOINT_WAYPOINTS}"
        )),
        JobErrorKind::Count,
        Some(5),
        "limits.joint.jerk",
        "the robot has 3 joints",
    );
    expect(
        &format!(
            "robot = '{}'\nplanner = \"ptp\"\n[limits.cartesian]\nvelocity = [0.3, 0.3]\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n[[waypoints]]\nposition = [0.4, 0.2, 0.5]\n",
            scorbot()
        ),
        JobErrorKind::Count,
        Some(4),
        "limits.cartesian.velocity",
        "a position task has 3 axes",
    );
}

#[test]
fn rpy_only_for_pose_robots() {
    expect(
        &format!(
            "robot = '{}'\nplanner = \"ptp\"\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\nrpy = [0.0, 0.0, 0.0]\n[[waypoints]]\nposition = [0.4, 0.2, 0.5]\n",
            scorbot()
        ),
        JobErrorKind::Value,
        Some(5),
        "waypoints[0].rpy",
        "pose robots",
    );
    expect(
        &format!(
            "robot = '{}'\nplanner = \"ptp\"\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\nrpy = [0.0, 0.0, 0.0]\n[[waypoints]]\nposition = [0.4, 0.2, 0.5]\n",
            ur5()
        ),
        JobErrorKind::Missing,
        Some(6),
        "waypoints[1]",
        "rpy",
    );
}

#[test]
fn joint_waypoints_inside_position_limits() {
    expect(
        &scorbot_joint_job(
            "[[waypoints]]\njoints = [0.0, 0.0, 0.0]\n[[waypoints]]\njoints = [0.0, 1.0, 0.0]\n",
        ),
        JobErrorKind::Value,
        Some(7),
        "waypoints[1].joints",
        "joint 2 value 1 is outside its position limits [-2.2, 0.6]",
    );
}

#[test]
fn joint_space_needs_every_joint_limit() -> TestResult {
    // The UR5 URDF gives velocities only.
    let job = |limits: &str| {
        format!(
            "robot = '{}'\nplanner = \"ptp\"\nspace = \"joint\"\n{limits}[[waypoints]]\njoints = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n[[waypoints]]\njoints = [0.1, 0.0, 0.0, 0.0, 0.0, 0.0]\n",
            ur5()
        )
    };
    expect(
        &job(""),
        JobErrorKind::Missing,
        None,
        "limits.joint.acceleration[0]",
        "joint 1 has no positive acceleration limit",
    );
    expect(
        &job("[limits.joint]\nacceleration = 5.0\n"),
        JobErrorKind::Missing,
        None,
        "limits.joint.jerk[0]",
        "joint 1 has no positive jerk limit",
    );
    let dir = TempDir::new()?;
    let ok = dir.write(
        "ok.toml",
        &job("[limits.joint]\nacceleration = 5.0\njerk = 50\n"),
    )?;
    Job::load(&ok)?;
    Ok(())
}

#[test]
fn missing_or_bad_robot_file() -> TestResult {
    let dir = TempDir::new()?;
    let path = dir.write(
        "job.toml",
        &format!("# a job\nrobot = \"no-such-robot.toml\"\nplanner = \"ptp\"\nspace = \"joint\"\n{TWO_JOINT_WAYPOINTS}"),
    )?;
    let err = Job::load(&path).err().ok_or("expected an error")?;
    assert_eq!(
        (err.kind, err.line, err.key.as_str()),
        (JobErrorKind::Robot, Some(2), "robot"),
        "{err}"
    );
    assert!(err.message.contains("no-such-robot.toml"), "{err}");
    assert!(err.message.contains("cannot read the robot file"), "{err}");
    assert!(err.robot_error.is_some());
    assert!(std::error::Error::source(&err).is_some());

    dir.write(
        "broken.toml",
        "name = \"x\"\n[[joints]]\ntype = \"screw\"\n",
    )?;
    let path = dir.write(
        "job2.toml",
        &format!(
            "robot = \"broken.toml\"\nplanner = \"ptp\"\nspace = \"joint\"\n{TWO_JOINT_WAYPOINTS}"
        ),
    )?;
    let err = Job::load(&path).err().ok_or("expected an error")?;
    assert_eq!(
        (err.kind, err.line),
        (JobErrorKind::Robot, Some(1)),
        "{err}"
    );
    assert!(err.message.contains("broken.toml:3:"), "{err}");
    assert!(err.message.contains("screw"), "{err}");

    let path = dir.write(
        "job3.toml",
        &format!("robot = '{}'\ntip = \"tool0\"\nplanner = \"ptp\"\nspace = \"joint\"\n{TWO_JOINT_WAYPOINTS}", scorbot()),
    )?;
    let err = Job::load(&path).err().ok_or("expected an error")?;
    assert_eq!(
        (err.kind, err.line, err.key.as_str()),
        (JobErrorKind::Value, Some(2), "tip"),
        "{err}"
    );

    let path = dir.write(
        "job4.toml",
        &format!("robot = '{}'\ntip = \"no_link\"\nplanner = \"ptp\"\nspace = \"joint\"\n[[waypoints]]\njoints = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n[[waypoints]]\njoints = [0.1, 0.0, 0.0, 0.0, 0.0, 0.0]\n", ur5()),
    )?;
    let err = Job::load(&path).err().ok_or("expected an error")?;
    assert_eq!(
        (err.kind, err.line, err.key.as_str()),
        (JobErrorKind::Robot, Some(1), "robot"),
        "{err}"
    );
    Ok(())
}

// ---------------------------------------------------------------- no input panics

#[test]
fn fuzzed_jobs_never_panic() -> TestResult {
    let base = std::fs::read_to_string(robots().join("jobs/ur5-joint-ptp.toml"))?
        + "[limits.cartesian]\nvelocity = [0.3, 0.3, 0.3, 1.0, 1.0, 1.0]\nnorm = true\n"
        + "[[waypoints]]\njoints = [0.1, 0.0, 0.0, 0.0, 0.0, 0.0]\nblend = 0.1\ntransition = \"special\"\n";
    let robot = RuntimeRobot::from_file(&robots().join("ur5.urdf"), &LoadOptions::default())?;
    let path = robots().join("jobs/fuzz.toml");
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed);
    let alphabet = b"[]{}=,.\"'#\n 0123456789-+eE_abcnrtuxyz";
    let (mut ok, mut err) = (0, 0);
    for _ in 0..2000 {
        let mut bytes = base.as_bytes().to_vec();
        for _ in 0..rng.random_range(1..=4) {
            if bytes.is_empty() {
                break;
            }
            let at = rng.random_range(0..bytes.len());
            match rng.random_range(0..5) {
                0 => bytes[at] ^= 1 << rng.random_range(0..8),
                1 => bytes[at] = alphabet[rng.random_range(0..alphabet.len())],
                2 => {
                    bytes.remove(at);
                }
                3 => bytes.insert(at, alphabet[rng.random_range(0..alphabet.len())]),
                _ => bytes.truncate(at),
            }
        }
        let text = String::from_utf8_lossy(&bytes);
        match Job::parse_str(&text, &path) {
            Ok(job) => {
                ok += 1;
                let _ = job.validate(&robot);
            }
            Err(e) => {
                err += 1;
                assert!(!e.message.is_empty());
                let _ = e.to_string();
            }
        }
    }
    assert!(ok > 0 && err > 0, "ok {ok}, err {err}");
    Ok(())
}
