//! Job files: the examples load, every error names file, line and key, and no input panics.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trajgen::io::job::{
    CartesianLimits, Event, EventAt, Job, JobError, JobErrorKind, JointLimitOverrides,
    PathGeometry, PathShape, PathSpec, PlannerKind, Space, Target, Transition, Waypoint,
};
use trajgen::plan::plan;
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
    assert_eq!(err.file.as_deref(), Some(path.as_path()), "{err}");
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
    assert!(job.robot.as_ref().is_some_and(|r| r.ends_with("ur5.urdf")));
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
velocity = [0.3, 0.3, 0.3]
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
    assert_eq!(c.velocity, Some(vec![0.3, 0.3, 0.3]));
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
    let robot = RuntimeRobot::from_file(
        job.robot.as_deref().ok_or("no robot")?,
        &LoadOptions::default(),
    )?;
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
        "robot = \"../scorbot.toml\"\nplanner = \"pcm\"\n[path]\nshape = \"helix\"\ncentre = [0.0, 0.0, 0.15]\nradius = 0.25\nrise = 0.2\n",
        Path::new("/a/jobs/x.toml"),
    )?;
    assert_eq!(
        job.robot.as_deref(),
        Some(Path::new("/a/jobs/../scorbot.toml"))
    );
    let path = job.path.ok_or("no path")?;
    assert_eq!(path.shape(), PathShape::Helix);
    assert_eq!(path.line, 3);
    assert_eq!(
        path.geometry,
        PathGeometry::helix([0.0, 0.0, 0.15], 0.25, 0.2)
    );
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
            "robot = '{}'\nplanner = \"pcm\"\nspace = \"joint\"\n[path]\nshape = \"line\"\nstart = [0.4, -0.1, 0.3]\nend = [0.4, 0.2, 0.5]\n",
            scorbot()
        ),
        JobErrorKind::Value,
        Some(3),
        "space",
        "cartesian",
    );
}

#[test]
fn error_kinds_keys_and_lines_come_from_the_tree() {
    // An element of a multi-line array: the element's own line, not the array's.
    expect(
        &scorbot_joint_job(&format!(
            "[limits.joint]\nvelocity = [\n  1.0,\n  -2.0,\n  1.0,\n]\n{TWO_JOINT_WAYPOINTS}"
        )),
        JobErrorKind::Value,
        Some(7),
        "limits.joint.velocity[1]",
        "got -2",
    );
    expect(
        &scorbot_joint_job("[[waypoints]]\njoints = [\n  0.0,\n  \"x\",\n]\n"),
        JobErrorKind::Type,
        Some(7),
        "waypoints[0].joints[1]",
        "expected a number, found string",
    );
    // A value where a table belongs: the format's words, no internal type names.
    for (body, key, line) in [
        ("waypoints = [1, 2]\n", "waypoints[0]", 4),
        ("limits = { cartesian = 0.3 }\n", "limits.cartesian", 4),
        (
            "[[waypoints]]\njoints = [0.0, 0.0, 0.0]\nevents = [\"laser_on\"]\n",
            "waypoints[0].events[0]",
            6,
        ),
    ] {
        let (err, _) = load_err(&scorbot_joint_job(body));
        assert_eq!(
            (err.kind, err.key.as_str(), err.line),
            (JobErrorKind::Type, key, Some(line)),
            "{err}"
        );
        assert!(err.message.starts_with("expected a table, found "), "{err}");
    }
    // An unknown key lists the keys its table has.
    expect(
        &scorbot_joint_job(&format!(
            "{TWO_JOINT_WAYPOINTS}events = [{{ name = \"a\", at = 0.5 }}]\n"
        )),
        JobErrorKind::Unknown,
        Some(8),
        "waypoints[1].events[0].at",
        "unknown field `at`, expected one of `name`, `fraction`",
    );
    // A float literal too large for an f64 is refused, not read as infinity.
    expect(
        &scorbot_joint_job(&format!("sample_rate = 1e400\n{TWO_JOINT_WAYPOINTS}")),
        JobErrorKind::Value,
        Some(4),
        "sample_rate",
        "too large",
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

// ---------------------------------------------------------------- jobs built in code

/// `job` without what only a file has (its path, the robot path, line numbers).
fn without_file(job: &Job) -> Job {
    let mut b = Job::builder(job.planner)
        .space(job.space)
        .sample_rate(job.sample_rate)
        .seed(job.seed)
        .joint_limits(job.joint.clone())
        .waypoints(job.waypoints.iter().map(|w| {
            Waypoint {
                line: 0,
                events: w
                    .events
                    .iter()
                    .map(|e| Event {
                        line: 0,
                        ..e.clone()
                    })
                    .collect(),
                ..w.clone()
            }
        }));
    if let Some(tip) = &job.tip {
        b = b.tip(tip);
    }
    if let Some(q) = &job.start_joints {
        b = b.start_joints(q.clone());
    }
    if let Some(c) = &job.cartesian {
        b = b.cartesian_limits(c.clone());
    }
    if let Some(p) = &job.path {
        b = b.path(PathSpec {
            line: 0,
            events: p
                .events
                .iter()
                .map(|e| trajgen::io::job::PathEvent {
                    line: 0,
                    ..e.clone()
                })
                .collect(),
            ..p.clone()
        });
    }
    match b.build() {
        Ok(job) => job,
        Err(e) => panic!("{e}"),
    }
}

#[test]
#[allow(clippy::approx_constant)] // 1.5708: the job file's own rounded value
fn a_built_job_equals_its_file_and_plans_the_same() -> TestResult {
    let (file_job, robot) = Job::load(&robots().join("jobs/ur5-joint-ptp.toml"))?;
    let built = Job::builder(PlannerKind::Ptp)
        .space(Space::Joint)
        .tip("tool0")
        .sample_rate(2000.0)
        .joint_limits(JointLimitOverrides {
            velocity: None,
            acceleration: Some(vec![5.0]),
            jerk: Some(vec![50.0]),
        })
        .waypoint(
            Waypoint::joints([0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0])
                .event(Event::at_fraction("approach", 0.5)),
        )
        .waypoint(Waypoint::joints([0.8, -1.2, 1.2, -1.6, -1.5708, 0.5]))
        .waypoint(
            Waypoint::joints([1.2, -0.9, 0.6, -1.2, -1.2, 1.0])
                .event(Event::arrival("gripper_close")),
        )
        .waypoint(Waypoint::joints([-0.5, -1.8, 1.9, -1.7, -1.5708, -0.3]))
        .build()?;
    assert_eq!(built, without_file(&file_job));
    assert_eq!(
        (built.file.as_deref(), built.robot.as_deref()),
        (None, None)
    );
    assert_eq!(built.line("waypoints[1].joints"), None);
    assert_eq!(file_job.line("waypoints[1].joints"), Some(19));
    // Its robot is passed directly: checked and planned exactly as the file.
    built.validate(&robot)?;
    let options = trajgen::plan::PlanOptions::default();
    let (a, b) = (
        plan(&built, &robot, &options)?,
        plan(&file_job, &robot, &options)?,
    );
    assert_eq!((a.duration, a.sample_count), (b.duration, b.sample_count));
    assert_eq!(a.events, b.events);
    // Without a robot path there is nothing to open.
    let err = built.open_robot().err().ok_or("expected an error")?;
    assert_eq!(
        (err.kind, err.key.as_str(), err.file, err.line),
        (JobErrorKind::Missing, "robot", None, None)
    );
    // With one it loads like a file's.
    let named = Job::builder(PlannerKind::Ptp)
        .robot(robots().join("ur5.urdf"))
        .tip("tool0")
        .space(Space::Joint)
        .joint_limits(built.joint.clone())
        .waypoints(built.waypoints.clone())
        .build()?;
    assert_eq!(named.open_robot()?.dof(), 6);
    Ok(())
}

#[test]
fn every_builder_setter_matches_its_key() -> TestResult {
    let text = format!(
        r#"robot = '{}'
planner = "lswb"
sample_rate = 500
seed = 3
start_joints = [0.1, -0.5, 1.0]
[limits.cartesian]
velocity = [0.3, 0.3, 0.3]
acceleration = 1.0
jerk = 5.0
norm = true
[[waypoints]]
position = [0.4, -0.1, 0.3]
blend = 0.02
transition = "special"
events = [{{ name = "laser_on" }}, {{ name = "valve", fraction = 0.25 }}]
[[waypoints]]
cylindrical = [0.5, 1.5, 0.2]
"#,
        scorbot()
    );
    let file_job = Job::parse_str(&text, Path::new("/jobs/all.toml"))?;
    let built = Job::builder(PlannerKind::Lswb)
        .sample_rate(500.0)
        .seed(3)
        .start_joints([0.1, -0.5, 1.0])
        .cartesian_limits(CartesianLimits {
            velocity: Some(vec![0.3, 0.3, 0.3]),
            acceleration: Some(vec![1.0]),
            jerk: Some(vec![5.0]),
            norm: true,
        })
        .waypoint(
            Waypoint::position([0.4, -0.1, 0.3])
                .blend(0.02)
                .transition(Transition::Special)
                .event(Event::arrival("laser_on"))
                .event(Event::at_fraction("valve", 0.25)),
        )
        .waypoint(Waypoint::cylindrical(0.5, 1.5, 0.2))
        .build()?;
    assert_eq!(built, without_file(&file_job));
    let pose = Job::builder(PlannerKind::Ptp)
        .waypoint(Waypoint::position([0.4, -0.1, 0.3]).rpy([3.1, 0.0, 0.0]))
        .waypoint(Waypoint::new(Target::Position([0.4, 0.1, 0.3])).rpy([3.1, 0.0, 0.2]))
        .build()?;
    assert_eq!(pose.waypoints[1].rpy, Some([3.1, 0.0, 0.2]));
    let pcm = Job::builder(PlannerKind::Pcm)
        .path(PathSpec::new(PathGeometry::helix(
            [0.0, 0.0, 0.15],
            0.25,
            0.2,
        )))
        .build()?;
    assert_eq!(
        pcm.path.map(|p| (p.shape(), p.line)),
        Some((PathShape::Helix, 0))
    );
    Ok(())
}

#[test]
fn a_built_job_is_checked_like_a_file() {
    let wp = |x: f64| Waypoint::position([0.4, x, 0.3]);
    let two = || Job::builder(PlannerKind::Lswb).waypoint(wp(-0.1));
    let joint = || Job::builder(PlannerKind::Ptp).space(Space::Joint);
    // Each mistake built in code, and the same mistake in a file (after the robot and planner
    // lines): the same kind, key and message; the file's error has its file and line.
    let cases: Vec<(Result<Job, JobError>, &str, &str)> = vec![
        (
            two().waypoint(wp(0.1).blend(-0.1)).build(),
            "planner = \"lswb\"\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n[[waypoints]]\nposition = [0.4, 0.1, 0.3]\nblend = -0.1\n",
            "waypoints[1].blend",
        ),
        (
            two().sample_rate(0.0).waypoint(wp(0.1)).build(),
            "planner = \"lswb\"\nsample_rate = 0.0\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n[[waypoints]]\nposition = [0.4, 0.1, 0.3]\n",
            "sample_rate",
        ),
        (
            two()
                .waypoint(wp(0.1).event(Event::at_fraction("v", 0.5)))
                .build(),
            "planner = \"lswb\"\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n[[waypoints]]\nposition = [0.4, 0.1, 0.3]\nevents = [{ name = \"v\", fraction = 0.5 }]\n",
            "waypoints[1].events[0].fraction",
        ),
        (
            two().waypoint(wp(f64::NAN)).build(),
            "planner = \"lswb\"\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n[[waypoints]]\nposition = [0.4, nan, 0.3]\n",
            "waypoints[1].position[1]",
        ),
        (
            two().waypoint(wp(0.1).event(Event::arrival(" "))).build(),
            "planner = \"lswb\"\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n[[waypoints]]\nposition = [0.4, 0.1, 0.3]\nevents = [{ name = \" \" }]\n",
            "waypoints[1].events[0].name",
        ),
        (
            two()
                .joint_limits(JointLimitOverrides {
                    velocity: Some(vec![1.0, -2.0, 1.0]),
                    ..Default::default()
                })
                .waypoint(wp(0.1))
                .build(),
            "planner = \"lswb\"\n[limits.joint]\nvelocity = [1.0, -2.0, 1.0]\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n[[waypoints]]\nposition = [0.4, 0.1, 0.3]\n",
            "limits.joint.velocity[1]",
        ),
        (
            two()
                .cartesian_limits(CartesianLimits {
                    jerk: Some(vec![]),
                    ..Default::default()
                })
                .waypoint(wp(0.1))
                .build(),
            "planner = \"lswb\"\n[limits.cartesian]\njerk = []\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n[[waypoints]]\nposition = [0.4, 0.1, 0.3]\n",
            "limits.cartesian.jerk",
        ),
        (
            joint()
                .waypoint(Waypoint::joints([0.0, 0.0, 0.0]))
                .waypoint(wp(0.1))
                .build(),
            "planner = \"ptp\"\nspace = \"joint\"\n[[waypoints]]\njoints = [0.0, 0.0, 0.0]\n[[waypoints]]\nposition = [0.4, 0.1, 0.3]\n",
            "waypoints[1].position",
        ),
        (
            joint()
                .waypoint(Waypoint::joints([0.0, 0.0, 0.0]))
                .waypoint(Waypoint::joints([0.0, 0.0]))
                .build(),
            "planner = \"ptp\"\nspace = \"joint\"\n[[waypoints]]\njoints = [0.0, 0.0, 0.0]\n[[waypoints]]\njoints = [0.0, 0.0]\n",
            "waypoints[1].joints",
        ),
        (
            joint().waypoint(Waypoint::joints(Vec::new())).build(),
            "planner = \"ptp\"\nspace = \"joint\"\n[[waypoints]]\njoints = []\n",
            "waypoints[0].joints",
        ),
        (
            Job::builder(PlannerKind::Ptp).waypoint(wp(0.1)).build(),
            "planner = \"ptp\"\n[[waypoints]]\nposition = [0.4, 0.1, 0.3]\n",
            "waypoints",
        ),
        (
            Job::builder(PlannerKind::Pcm).build(),
            "planner = \"pcm\"\n",
            "path",
        ),
        (
            Job::builder(PlannerKind::Pcm)
                .space(Space::Joint)
                .path(PathSpec::new(PathGeometry::line(
                    [0.4, -0.1, 0.3],
                    [0.4, 0.2, 0.5],
                )))
                .build(),
            "planner = \"pcm\"\nspace = \"joint\"\n[path]\nshape = \"line\"\nstart = [0.4, -0.1, 0.3]\nend = [0.4, 0.2, 0.5]\n",
            "space",
        ),
        (
            two()
                .waypoint(wp(0.1))
                .path(PathSpec::new(PathGeometry::line(
                    [0.4, -0.1, 0.3],
                    [0.4, 0.2, 0.5],
                )))
                .build(),
            "planner = \"lswb\"\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n[[waypoints]]\nposition = [0.4, 0.1, 0.3]\n[path]\nshape = \"line\"\n",
            "path",
        ),
        (
            two().tip("").waypoint(wp(0.1)).build(),
            "tip = \"\"\nplanner = \"lswb\"\n[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n[[waypoints]]\nposition = [0.4, 0.1, 0.3]\n",
            "tip",
        ),
    ];
    for (built, body, key) in cases {
        let built = error_of(built);
        let path = Path::new("/jobs/job.toml");
        let file = error_of(Job::parse_str(&format!("robot = 'r.toml'\n{body}"), path));
        assert_eq!(
            (built.kind, built.key.as_str(), built.message.as_str()),
            (file.kind, key, file.message.as_str()),
            "{key}: built {built} / file {file}"
        );
        assert_eq!(file.key, key, "{file}");
        assert_eq!((built.file.as_deref(), built.line), (None, None), "{built}");
        assert_eq!(file.file.as_deref(), Some(path), "{file}");
        assert!(file.line.is_some() || key == "path", "{file}");
        assert_eq!(built.to_string(), format!("{key}: {}", built.message));
    }
}

// ---------------------------------------------------------------- fuzzed input

/// The value at a dotted key (`waypoints[1].events[0].name`) of a TOML table, if it has one.
fn value_at<'t>(table: &'t toml::Table, key: &str) -> Option<&'t toml::Value> {
    let mut parts = key.split('.');
    let first = parts.next()?;
    let (name, indices) = split_indices(first)?;
    let mut value = table.get(name)?;
    value = index(value, &indices)?;
    for part in parts {
        let (name, indices) = split_indices(part)?;
        value = index(value.as_table()?.get(name)?, &indices)?;
    }
    Some(value)
}

fn split_indices(part: &str) -> Option<(&str, Vec<usize>)> {
    let (name, rest) = part.split_once('[').map_or((part, ""), |(n, r)| (n, r));
    let indices = rest
        .split('[')
        .filter(|s| !s.is_empty())
        .map(|s| s.trim_end_matches(']').parse().ok())
        .collect::<Option<Vec<usize>>>()?;
    Some((name, indices))
}

fn index<'t>(mut value: &'t toml::Value, indices: &[usize]) -> Option<&'t toml::Value> {
    for &i in indices {
        value = value.as_array()?.get(i)?;
    }
    Some(value)
}

/// A TOML number as `f64`.
fn number(v: &toml::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// Numbers of an array, or a single number as a one-element list.
fn numbers(v: &toml::Value) -> Option<Vec<f64>> {
    match v {
        toml::Value::Array(items) => items.iter().map(number).collect(),
        other => number(other).map(|x| vec![x]),
    }
}

/// `job` holds exactly what the TOML `text` says (read independently, by toml's own
/// deserialiser), with the documented defaults where it says nothing.
fn assert_job_says(job: &Job, text: &str, path: &Path) {
    let t: toml::Table = match text.parse() {
        Ok(t) => t,
        Err(e) => panic!("a job was read from invalid TOML ({e}):\n{text}"),
    };
    let known = [
        "robot",
        "tip",
        "planner",
        "space",
        "sample_rate",
        "seed",
        "start_joints",
        "limits",
        "waypoints",
        "path",
    ];
    assert!(t.keys().all(|k| known.contains(&k.as_str())), "{text}");
    let s = |k: &str| t.get(k).and_then(toml::Value::as_str);
    let robot = s("robot").map(|r| path.parent().map(|p| p.join(r)));
    assert_eq!(robot, Some(job.robot.clone()), "{text}");
    assert_eq!(s("tip"), job.tip.as_deref(), "{text}");
    assert_eq!(s("planner"), Some(job.planner.as_str()), "{text}");
    let space = Space::ALL
        .iter()
        .find(|(_, sp)| *sp == job.space)
        .map(|(n, _)| *n);
    assert_eq!(s("space").or(Some("cartesian")), space, "{text}");
    let rate = t.get("sample_rate").map_or(Some(2000.0), number);
    assert_eq!(rate, Some(job.sample_rate), "{text}");
    let seed = t.get("seed").map_or(Some(0), toml::Value::as_integer);
    assert_eq!(seed, i64::try_from(job.seed).ok(), "{text}");
    assert_eq!(
        t.get("start_joints").map(numbers),
        job.start_joints.clone().map(Some),
        "{text}"
    );
    let limits = |kind: &str, key: &str| value_at(&t, &format!("limits.{kind}.{key}")).map(numbers);
    let joint = &job.joint;
    for (key, got) in [
        ("velocity", &joint.velocity),
        ("acceleration", &joint.acceleration),
        ("jerk", &joint.jerk),
    ] {
        assert_eq!(limits("joint", key), got.clone().map(Some), "{key}: {text}");
    }
    match &job.cartesian {
        None => assert!(value_at(&t, "limits.cartesian").is_none(), "{text}"),
        Some(c) => {
            for (key, got) in [
                ("velocity", &c.velocity),
                ("acceleration", &c.acceleration),
                ("jerk", &c.jerk),
            ] {
                assert_eq!(limits("cartesian", key), got.clone().map(Some), "{text}");
            }
            let norm = value_at(&t, "limits.cartesian.norm").map_or(Some(false), |v| v.as_bool());
            assert_eq!(norm, Some(c.norm), "{text}");
        }
    }
    let listed = t.get("waypoints").and_then(toml::Value::as_array);
    assert_eq!(listed.map_or(0, Vec::len), job.waypoints.len(), "{text}");
    for (w, v) in job.waypoints.iter().zip(listed.into_iter().flatten()) {
        let get = |k: &str| v.get(k);
        let target = match &w.target {
            Target::Position(p) => get("position").and_then(numbers) == Some(p.to_vec()),
            Target::Cylindrical { r, phi, z } => {
                get("cylindrical").and_then(numbers) == Some(vec![*r, *phi, *z])
            }
            Target::Joints(q) => get("joints").and_then(numbers).as_ref() == Some(q),
        };
        assert!(target, "{:?} vs {v}: {text}", w.target);
        assert_eq!(
            get("rpy").map(numbers),
            w.rpy.map(|r| Some(r.to_vec())),
            "{text}"
        );
        assert_eq!(
            get("blend").map_or(Some(0.0), number),
            Some(w.blend),
            "{text}"
        );
        let transition = TRANSITION_NAMES
            .iter()
            .find(|(_, t)| *t == w.transition)
            .map(|(n, _)| *n);
        assert_eq!(
            get("transition").map_or(Some("normal"), |t| t.as_str()),
            transition,
            "{text}"
        );
        let events = get("events").and_then(toml::Value::as_array);
        assert_eq!(events.map_or(0, Vec::len), w.events.len(), "{text}");
        for (e, ev) in w.events.iter().zip(events.into_iter().flatten()) {
            assert_eq!(
                ev.get("name").and_then(toml::Value::as_str),
                Some(e.name.as_str())
            );
            let at = ev.get("fraction").map(|f| number(f).map(EventAt::Fraction));
            assert_eq!(at.unwrap_or(Some(EventAt::Arrival)), Some(e.at), "{text}");
        }
    }
    match (&job.path, t.get("path").and_then(toml::Value::as_table)) {
        (None, None) => {}
        (Some(p), Some(table)) => {
            let name = table.get("shape").and_then(toml::Value::as_str);
            assert_eq!(name, Some(p.shape().as_str()), "{text}");
        }
        (p, table) => panic!("path {p:?} vs {table:?}: {text}"),
    }
}

const TRANSITION_NAMES: [(&str, Transition); 2] = [
    ("normal", Transition::Normal),
    ("special", Transition::Special),
];

/// `e` names the file, a key (unless the TOML itself is malformed) and a line wherever the
/// text has the key; `table` is the text read by toml's own deserialiser, if it is valid TOML.
fn assert_error_is_placed(e: &JobError, text: &str, path: &Path, table: Option<&toml::Table>) {
    assert_eq!(e.file.as_deref(), Some(path), "{e}");
    assert!(!e.message.is_empty(), "{e}");
    let lines = text.split('\n').count();
    assert!(
        e.line.is_none_or(|l| (1..=lines).contains(&l)),
        "{e}: line of {lines}"
    );
    match table {
        None => assert!(e.line.is_some(), "invalid TOML without a line: {e}\n{text}"),
        Some(table) => {
            assert_ne!(
                e.kind,
                JobErrorKind::Syntax,
                "valid TOML called malformed: {e}"
            );
            assert!(!e.key.is_empty(), "no key: {e}\n{text}");
            if value_at(table, &e.key).is_some() {
                assert!(e.line.is_some(), "the text has {} but no line: {e}", e.key);
            }
        }
    }
}

#[test]
fn fuzzed_jobs_are_read_as_written_or_refused_with_file_key_and_line() -> TestResult {
    let base = std::fs::read_to_string(robots().join("jobs/ur5-joint-ptp.toml"))?
        + "[limits.cartesian]\nvelocity = [0.3, 0.3, 0.3, 1.0, 1.0, 1.0]\nnorm = true\n"
        + "[[waypoints]]\njoints = [0.1, 0.0, 0.0, 0.0, 0.0, 0.0]\nblend = 0.1\ntransition = \"special\"\n";
    let robot = RuntimeRobot::from_file(&robots().join("ur5.urdf"), &LoadOptions::default())?;
    let path = robots().join("jobs/fuzz.toml");
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed);
    let alphabet = b"[]{}=,.\"'#\n 0123456789-+eE_abcnrtuxyz";
    let (mut ok, mut valid) = (0, 0);
    let mut kinds = std::collections::BTreeSet::new();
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
        let table = text.parse::<toml::Table>().ok();
        match Job::parse_str(&text, &path) {
            Ok(job) => {
                ok += 1;
                assert_job_says(&job, &text, &path);
                if let Err(e) = job.validate(&robot) {
                    kinds.insert(format!("{:?} (validate)", e.kind));
                    assert_error_is_placed(&e, &text, &path, table.as_ref());
                } else {
                    valid += 1;
                }
            }
            Err(e) => {
                kinds.insert(format!("{:?}", e.kind));
                assert_error_is_placed(&e, &text, &path, table.as_ref());
            }
        }
    }
    // The mutations reach every stage: valid jobs, and errors of every kind of the reader.
    assert!(ok > 0 && valid > 0, "ok {ok}, valid {valid}");
    for kind in ["Syntax", "Unknown", "Missing", "Value", "Count"] {
        assert!(kinds.contains(kind), "no {kind} error among {kinds:?}");
    }
    Ok(())
}
