//! `[path]` in job files: each shape parses and builds with the ends of its closed form, every
//! mistake names file, line and key, pose robots take an orientation, and the bundled PCM jobs
//! load, validate and are reachable.

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};

use trajgen::ik::{IkSettings, solve_along};
use trajgen::io::job::{
    Job, JobError, JobErrorKind, PathEvent, PathGeometry, PathOrientation, PathShape, PathSpec,
    PlannerKind,
};
use trajgen::path::{Helix, Line, Path as _, Spiral, TaskPathPoint, task_path};
use trajgen::{Kinematics, LoadOptions, RuntimeRobot, TaskKind};

type TestResult = Result<(), Box<dyn std::error::Error>>;

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

fn robot(name: &str) -> Result<RuntimeRobot, Box<dyn std::error::Error>> {
    Ok(RuntimeRobot::from_file(
        &robots().join(name),
        &LoadOptions::default(),
    )?)
}

/// Where the jobs of these tests claim to live (never read: the text is given).
const FILE: &str = "/jobs/path.toml";

/// A pcm job on the Scorbot (robot and planner on lines 1–2, `[path]` on line 3) with `body`
/// after `[path]`.
fn scorbot_path(body: &str) -> String {
    format!("robot = \"../scorbot.toml\"\nplanner = \"pcm\"\n[path]\n{body}")
}

fn parse(text: &str) -> Result<Job, JobError> {
    Job::parse_str(text, Path::new(FILE))
}

#[track_caller]
fn close(a: [f64; 3], b: [f64; 3], tol: f64) {
    let d = (0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max);
    assert!(d <= tol, "{a:?} vs {b:?} (difference {d:e})");
}

/// The start and end points of the position path of a parsed job.
fn ends(job: &Job) -> Result<([f64; 3], [f64; 3]), Box<dyn std::error::Error>> {
    let path = job.task_path(TaskKind::Position)?;
    Ok((path.path().position(0.0), path.path().position(1.0)))
}

// ---------------------------------------------------------------- shapes

#[test]
fn a_line_runs_from_start_to_end() -> TestResult {
    let job = parse(&scorbot_path(
        "shape = \"line\"\nstart = [0.4, -0.1, 0.3]\nend = [0.4, 0.2, 0.5]\n",
    ))?;
    let spec = job.path.as_ref().ok_or("no path")?;
    assert_eq!(spec.shape(), PathShape::Line);
    assert_eq!(spec.orientation, PathOrientation::None);
    let (a, b) = ends(&job)?;
    close(a, [0.4, -0.1, 0.3], 0.0);
    close(b, [0.4, 0.2, 0.5], 1e-16);
    let path = job.task_path(TaskKind::Position)?;
    assert!((path.path().length() - 0.13f64.sqrt()).abs() < 1e-15);
    Ok(())
}

#[test]
fn a_circle_starts_at_its_start_angle_on_the_planes_u_axis() -> TestResult {
    // Defaults: normal +z, start angle 0 (on +x), one turn: from centre + [r, 0, 0] back there.
    let job = parse(&scorbot_path(
        "shape = \"circle\"\ncentre = [0.3, 0.1, 0.2]\nradius = 0.05\n",
    ))?;
    let spec = job.path.as_ref().ok_or("no path")?;
    assert_eq!(
        spec.geometry,
        PathGeometry::Circle {
            centre: [0.3, 0.1, 0.2],
            radius: 0.05,
            normal: [0.0, 0.0, 1.0],
            start_angle: 0.0,
            turns: 1.0,
        }
    );
    let (a, b) = ends(&job)?;
    close(a, [0.35, 0.1, 0.2], 1e-16);
    close(b, [0.35, 0.1, 0.2], 1e-15);
    let path = job.task_path(TaskKind::Position)?;
    close(path.path().position(0.25), [0.3, 0.15, 0.2], 1e-15);
    assert!((path.path().length() - 0.1 * PI).abs() < 1e-15);

    // A quarter turn clockwise from angle π/2, in the plane with normal +x: there
    // `Plane::from_normal` gives u = +y, v = +z, so the start is centre + r·z and a clockwise
    // quarter turn (turns = −0.25) ends at centre + r·y.
    let job = parse(&scorbot_path(&format!(
        "shape = \"circle\"\ncentre = [0.3, 0.1, 0.2]\nradius = 0.05\nnormal = [2.0, 0.0, 0.0]\n\
         start_angle = {FRAC_PI_2}\nturns = -0.25\n"
    )))?;
    let (a, b) = ends(&job)?;
    close(a, [0.3, 0.1, 0.25], 1e-15);
    close(b, [0.3, 0.15, 0.2], 1e-15);
    Ok(())
}

#[test]
fn a_helix_rises_by_rise_along_its_normal() -> TestResult {
    let job = parse(&scorbot_path(
        "shape = \"helix\"\ncentre = [0.0, 0.0, 0.15]\nradius = 0.25\nrise = 0.2085\nturns = 2.5\n",
    ))?;
    let (a, b) = ends(&job)?;
    close(a, [0.25, 0.0, 0.15], 1e-16);
    // 2.5 turns end on the opposite side, 0.2085 m higher.
    close(b, [-0.25, 0.0, 0.3585], 1e-15);
    let path = job.task_path(TaskKind::Position)?;
    let want = (5.0 * PI * 0.25f64).hypot(0.2085);
    assert!((path.path().length() - want).abs() < 1e-14);
    // Along a tilted axis the rise is along the unit normal.
    let job = parse(&scorbot_path(
        "shape = \"helix\"\ncentre = [0.3, 0.0, 0.2]\nradius = 0.02\nnormal = [0.0, 3.0, 4.0]\n\
         rise = 0.1\n",
    ))?;
    let (a, b) = ends(&job)?;
    close(
        [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
        [0.0, 0.06, 0.08],
        1e-15,
    );
    Ok(())
}

#[test]
fn a_spiral_goes_from_its_start_radius_to_its_end_radius() -> TestResult {
    let job = parse(&scorbot_path(
        "shape = \"spiral\"\ncentre = [0.4, 0.0, 0.3]\nstart_radius = 0.01\nend_radius = 0.06\n\
         start_angle = 1.0\nturns = -3.0\n",
    ))?;
    let spec = job.path.as_ref().ok_or("no path")?;
    assert_eq!(spec.shape(), PathShape::Spiral);
    let (a, b) = ends(&job)?;
    let (s, c) = 1.0f64.sin_cos();
    close(a, [0.4 + 0.01 * c, 0.01 * s, 0.3], 1e-16);
    close(b, [0.4 + 0.06 * c, 0.06 * s, 0.3], 1e-15);
    let path = job.task_path(TaskKind::Position)?;
    let mid = path.path().position(0.5);
    let r = (mid[0] - 0.4).hypot(mid[1]);
    assert!((r - 0.035).abs() < 1e-15, "{r}");
    Ok(())
}

#[test]
fn a_waypoints_path_passes_its_points_in_order() -> TestResult {
    let job = parse(&scorbot_path(
        "shape = \"waypoints\"\npoints = [\n  [0.4, -0.1, 0.3],\n  [0.45, 0.0, 0.35],\n  \
         [0.4, 0.1, 0.3],\n]\n",
    ))?;
    let (a, b) = ends(&job)?;
    close(a, [0.4, -0.1, 0.3], 0.0);
    close(b, [0.4, 0.1, 0.3], 1e-15);
    // The middle point at its chord-length knot (both chords are equally long).
    let path = job.task_path(TaskKind::Position)?;
    close(path.path().position(0.5), [0.45, 0.0, 0.35], 1e-15);
    // Natural ends: no curvature at s = 0 and s = 1.
    close(path.path().point(0.0).pss, [0.0; 3], 1e-12);
    assert_eq!(job.line("path.points[2]"), Some(8));
    Ok(())
}

#[test]
fn events_are_read_with_their_fraction_of_the_length() -> TestResult {
    let job = parse(&scorbot_path(
        "shape = \"line\"\nstart = [0.4, -0.1, 0.3]\nend = [0.4, 0.2, 0.5]\nevents = [\n  \
         { name = \"laser_on\", at = 0.0 },\n  { name = \"valve\", at = 0.5 },\n]\n",
    ))?;
    let spec = job.path.as_ref().ok_or("no path")?;
    let got: Vec<(&str, f64, usize)> = spec
        .events
        .iter()
        .map(|e| (e.name.as_str(), e.at, e.line))
        .collect();
    // Each element of the multi-line array on its own line (the array opens on line 7).
    assert_eq!(got, [("laser_on", 0.0, 8), ("valve", 0.5, 9)]);
    // Fraction of the length to path parameter: the identity on a line, the arc-length
    // inverse on a spiral.
    let path = job.task_path(TaskKind::Position)?;
    assert_eq!(path.path().parameter_at_fraction(0.5)?, 0.5);
    let spiral = PathGeometry::spiral([0.0; 3], 0.0, 0.05).path()?;
    let s = spiral.parameter_at_fraction(0.5)?;
    let covered = trajgen::path::arc_length(&spiral, 0.0, s) / spiral.length();
    assert!((covered - 0.5).abs() < 1e-12 && s > 0.5, "{s} {covered}");
    Ok(())
}

// ---------------------------------------------------------------- pose robots

#[test]
fn a_pose_robot_path_turns_from_rpy_start_to_rpy_end() -> TestResult {
    let ur5 = robot("ur5.toml")?;
    let text = "robot = \"../ur5.toml\"\nplanner = \"pcm\"\n[path]\nshape = \"line\"\n\
                start = [0.4, 0.1, 0.4]\nend = [0.4, 0.2, 0.4]\nrpy_start = [3.1, 0.0, 0.0]\n\
                rpy_end = [-3.1, 0.0, 0.3]\n";
    let job = parse(text)?;
    job.validate(&ur5)?;
    let spec = job.path.as_ref().ok_or("no path")?;
    assert_eq!(
        spec.orientation,
        PathOrientation::Turn {
            start: [3.1, 0.0, 0.0],
            end: [-3.1, 0.0, 0.3]
        }
    );
    let path = job.task_path(ur5.task())?;
    assert_eq!(path.dim(), 6);
    let mut p = TaskPathPoint::new(TaskKind::Pose);
    path.eval(0.0, &mut p);
    assert_eq!(p.value(), &[0.4, 0.1, 0.4, 3.1, 0.0, 0.0]);
    path.eval(1.0, &mut p);
    close(
        [p.value()[0], p.value()[1], p.value()[2]],
        [0.4, 0.2, 0.4],
        1e-16,
    );
    // The end rotation is the one given (roll −3.1 the short way from 3.1: 0.08 rad, not 6.2).
    let o = path.orientation().ok_or("no orientation")?;
    assert!(o.angle() < 0.35, "{}", o.angle());
    let rpy = [p.value()[3], p.value()[4], p.value()[5]];
    let wrap = |d: f64| d - 2.0 * PI * (d / (2.0 * PI)).round();
    for (a, b) in rpy.iter().zip([-3.1, 0.0, 0.3]) {
        assert!(wrap(a - b).abs() < 1e-12, "{rpy:?}");
    }
    // A constant orientation.
    let fixed = parse(&text.replace(
        "rpy_start = [3.1, 0.0, 0.0]\nrpy_end = [-3.1, 0.0, 0.3]\n",
        "rpy = [3.1, 0.0, 0.0]\n",
    ))?;
    fixed.validate(&ur5)?;
    let path = fixed.task_path(ur5.task())?;
    assert!(path.orientation().is_some_and(|o| o.is_fixed()));
    Ok(())
}

// ---------------------------------------------------------------- errors

/// `result` is an error of `kind` at `key`, rendered `FILE:line: key: ...words...`.
#[track_caller]
fn expect<T: std::fmt::Debug>(
    result: Result<T, JobError>,
    kind: JobErrorKind,
    line: usize,
    key: &str,
    words: &str,
) {
    let err = match result {
        Ok(v) => panic!("expected an error at {key}, got {v:?}"),
        Err(e) => e,
    };
    let text = err.to_string();
    let head = format!("{FILE}:{line}: {key}: ");
    assert!(
        text.starts_with(&head),
        "`{text}` does not start with `{head}`"
    );
    assert!(text.contains(words), "`{text}` does not say `{words}`");
    assert_eq!(err.kind, kind, "{text}");
}

const LINE: &str = "shape = \"line\"\nstart = [0.4, -0.1, 0.3]\nend = [0.4, 0.2, 0.5]\n";
const HELIX: &str = "shape = \"helix\"\ncentre = [0.0, 0.0, 0.15]\nradius = 0.25\nrise = 0.2\n";

#[test]
fn missing_keys_name_the_key_at_the_path_table() {
    let cases = [
        (
            "shape = \"line\"\nend = [0.4, 0.2, 0.5]\n",
            "path.start",
            "start = [x, y, z]",
        ),
        (
            "shape = \"circle\"\ncentre = [0.0, 0.0, 0.15]\n",
            "path.radius",
            "radius",
        ),
        (
            "shape = \"helix\"\ncentre = [0.0, 0.0, 0.15]\nradius = 0.25\n",
            "path.rise",
            "rise",
        ),
        (
            "shape = \"circle\"\nradius = 0.25\n",
            "path.centre",
            "centre = [x, y, z]",
        ),
        (
            "shape = \"spiral\"\ncentre = [0.0, 0.0, 0.0]\nend_radius = 0.05\n",
            "path.start_radius",
            "start_radius",
        ),
        (
            "shape = \"waypoints\"\n",
            "path.points",
            "at least 2 points",
        ),
        (
            &format!("{LINE}rpy_start = [0.0, 0.0, 0.0]\n"),
            "path.rpy_end",
            "rpy_end",
        ),
        (
            &format!("{LINE}rpy_end = [0.0, 0.0, 0.0]\n"),
            "path.rpy_start",
            "rpy_start",
        ),
    ];
    for (body, key, words) in cases {
        expect(
            parse(&scorbot_path(body)),
            JobErrorKind::Missing,
            3,
            key,
            words,
        );
    }
    // An event's missing keys: at the event's own line.
    expect(
        parse(&scorbot_path(&format!(
            "{LINE}events = [{{ name = \"x\" }}]\n"
        ))),
        JobErrorKind::Missing,
        7,
        "path.events[0].at",
        "fraction of the path's length",
    );
    expect(
        parse(&scorbot_path(&format!(
            "{LINE}events = [\n  {{ at = 0.5 }},\n]\n"
        ))),
        JobErrorKind::Missing,
        8,
        "path.events[0].name",
        "needs a name",
    );
    // The shape itself, and the table for pcm.
    expect(
        parse(&scorbot_path("radius = 0.25\n")),
        JobErrorKind::Missing,
        3,
        "path.shape",
        "helix",
    );
}

#[test]
fn wrong_types_and_lengths_name_the_key_and_its_line() {
    let cases = [
        (
            format!("{LINE}events = 3\n"),
            JobErrorKind::Type,
            7,
            "path.events",
            "an array",
        ),
        (
            "shape = \"circle\"\ncentre = [0.0, 0.0, 0.15]\nradius = \"big\"\n".into(),
            JobErrorKind::Type,
            6,
            "path.radius",
            "a number",
        ),
        (
            "shape = \"helix\"\ncentre = [0.0, \"y\", 0.15]\nradius = 0.25\nrise = 0.2\n".into(),
            JobErrorKind::Type,
            5,
            "path.centre[1]",
            "a number",
        ),
        (
            "shape = \"helix\"\ncentre = [0.0, 0.15]\nradius = 0.25\nrise = 0.2\n".into(),
            JobErrorKind::Count,
            5,
            "path.centre",
            "got 2 values",
        ),
        (
            format!("{HELIX}normal = [0.0, 0.0, 1.0, 0.0]\n"),
            JobErrorKind::Count,
            8,
            "path.normal",
            "got 4 values",
        ),
        (
            "shape = \"waypoints\"\npoints = [\n  [0.4, -0.1, 0.3],\n  [0.45, 0.0],\n]\n".into(),
            JobErrorKind::Count,
            7,
            "path.points[1]",
            "[x, y, z], got 2 values",
        ),
        (
            "shape = \"waypoints\"\npoints = [0.4, -0.1, 0.3]\n".into(),
            JobErrorKind::Type,
            5,
            "path.points[0]",
            "an array",
        ),
        (
            format!("{LINE}rpy = [0.0, 0.0]\n"),
            JobErrorKind::Count,
            7,
            "path.rpy",
            "[roll, pitch, yaw]",
        ),
        (
            format!("{LINE}events = [{{ name = 3, at = 0.0 }}]\n"),
            JobErrorKind::Type,
            7,
            "path.events[0].name",
            "a string",
        ),
        (
            format!("{LINE}events = [{{ name = \"x\", at = \"start\" }}]\n"),
            JobErrorKind::Type,
            7,
            "path.events[0].at",
            "a number",
        ),
        (
            "shape = 3\n".into(),
            JobErrorKind::Type,
            3,
            "path.shape",
            "a string",
        ),
    ];
    for (body, kind, line, key, words) in cases {
        expect(parse(&scorbot_path(&body)), kind, line, key, words);
    }
}

#[test]
fn bad_values_name_the_key_and_its_line() {
    let cases: Vec<(String, usize, &str, &str)> = vec![
        (HELIX.replace("0.15]", "nan]"), 5, "path.centre[2]", "finite"),
        (HELIX.replace("radius = 0.25", "radius = 0.0"), 6, "path.radius", "> 0"),
        (HELIX.replace("radius = 0.25", "radius = -0.1"), 6, "path.radius", "> 0"),
        (HELIX.replace("rise = 0.2", "rise = inf"), 7, "path.rise", "finite"),
        (format!("{HELIX}normal = [0.0, 0.0, 0.0]\n"), 8, "path.normal", "non-zero"),
        (format!("{HELIX}turns = 0\n"), 8, "path.turns", "non-zero"),
        (format!("{HELIX}turns = nan\n"), 8, "path.turns", "finite"),
        (format!("{HELIX}start_angle = -inf\n"), 8, "path.start_angle", "finite"),
        (format!("{HELIX}turns = 1e308\n"), 8, "path.turns", "more than the 1e6"),
        ("shape = \"circle\"\ncentre = [0.0, 0.0, 0.15]\nradius = 0.2\nturns = 1e308\n".into(), 7, "path.turns", "more than the 1e6"),
        (
            "shape = \"spiral\"\ncentre = [0.0, 0.0, 0.0]\nstart_radius = -0.01\nend_radius = 0.05\n".into(),
            6,
            "path.start_radius",
            ">= 0",
        ),
        (
            "shape = \"spiral\"\ncentre = [0.0, 0.0, 0.0]\nstart_radius = 0.0\nend_radius = 0\n".into(),
            7,
            "path.end_radius",
            "both 0",
        ),
        ("shape = \"line\"\nstart = [0.4, -0.1, 0.3]\nend = [0.4, -0.1, 0.3]\n".into(), 6, "path.end", "coincide"),
        (
            "shape = \"waypoints\"\npoints = [\n  [0.4, -0.1, 0.3],\n  [0.45, 0.0, 0.35],\n  [0.45, 0.0, 0.35],\n]\n".into(),
            8,
            "path.points[2]",
            "points 1 and 2 coincide",
        ),
        (
            "shape = \"waypoints\"\npoints = [\n  [0.4, -0.1, 0.3],\n  [0.45, nan, 0.35],\n]\n".into(),
            7,
            "path.points[1][1]",
            "finite",
        ),
        (format!("{LINE}rpy = [0.0, nan, 0.0]\n"), 7, "path.rpy[1]", "finite"),
        (format!("{LINE}rpy = [0.0, 0.0, 0.0]\nrpy_start = [0.0, 0.0, 0.0]\n"), 7, "path.rpy", "not both"),
        (format!("{LINE}events = [{{ name = \"x\", at = 1.5 }}]\n"), 7, "path.events[0].at", "[0, 1], got 1.5"),
        (format!("{LINE}events = [{{ name = \"x\", at = -0.1 }}]\n"), 7, "path.events[0].at", "[0, 1]"),
        (format!("{LINE}events = [{{ name = \"x\", at = nan }}]\n"), 7, "path.events[0].at", "[0, 1]"),
        (format!("{LINE}events = [{{ name = \" \", at = 0.5 }}]\n"), 7, "path.events[0].name", "empty"),
        ("shape = \"zigzag\"\n".into(), 3, "path.shape", "\"line\", \"circle\", \"helix\", \"spiral\", \"waypoints\""),
    ];
    for (body, line, key, words) in cases {
        expect(
            parse(&scorbot_path(&body)),
            JobErrorKind::Value,
            line,
            key,
            words,
        );
    }
    expect(
        parse(&scorbot_path(
            "shape = \"waypoints\"\npoints = [[0.4, -0.1, 0.3]]\n",
        )),
        JobErrorKind::Count,
        5,
        "path.points",
        "at least 2 points, got 1",
    );
}

#[test]
fn unknown_keys_and_keys_of_another_shape_are_named_with_the_accepted_ones() {
    expect(
        parse(&scorbot_path(&format!("{HELIX}radius_mm = 250\n"))),
        JobErrorKind::Unknown,
        8,
        "path.radius_mm",
        "unknown field `radius_mm`, expected one of `shape`, `centre`, `radius`, `normal`, \
         `start_angle`, `turns`, `rise`, `rpy`, `rpy_start`, `rpy_end`, `events`",
    );
    expect(
        parse(&scorbot_path(
            "shape = \"circle\"\ncentre = [0.0, 0.0, 0.15]\nradius = 0.25\nrise = 0.2\n",
        )),
        JobErrorKind::Unknown,
        7,
        "path.rise",
        "`rise` is not a key of shape = \"circle\" (it is for shape = \"helix\"); this shape takes \
         `shape`, `centre`, `radius`, `normal`, `start_angle`, `turns`, `rpy`",
    );
    expect(
        parse(&scorbot_path(&format!("{LINE}radius = 0.1\n"))),
        JobErrorKind::Unknown,
        7,
        "path.radius",
        "(it is for shape = \"circle\" | \"helix\")",
    );
    expect(
        parse(&scorbot_path(&format!(
            "{LINE}points = [[0.0, 0.0, 0.0]]\n"
        ))),
        JobErrorKind::Unknown,
        7,
        "path.points",
        "\"waypoints\"",
    );
    expect(
        parse(&scorbot_path(&format!(
            "{LINE}events = [{{ name = \"x\", fraction = 0.5 }}]\n"
        ))),
        JobErrorKind::Unknown,
        7,
        "path.events[0].fraction",
        "expected one of `name`, `at`",
    );
}

#[test]
fn path_is_required_for_pcm_and_refused_for_the_others() {
    let err = parse("robot = \"../scorbot.toml\"\nplanner = \"pcm\"\n");
    match err {
        Err(e) => {
            assert_eq!(
                (e.kind, e.key.as_str()),
                (JobErrorKind::Missing, "path"),
                "{e}"
            );
            assert!(e.to_string().contains("[path]"), "{e}");
        }
        Ok(job) => panic!("accepted {job:?}"),
    }
    for planner in ["ptp", "lswb"] {
        let text = format!(
            "robot = \"../scorbot.toml\"\nplanner = \"{planner}\"\n[[waypoints]]\n\
             position = [0.4, -0.1, 0.3]\n[[waypoints]]\nposition = [0.4, 0.1, 0.3]\n[path]\n\
             shape = \"helix\"\n"
        );
        expect(
            parse(&text),
            JobErrorKind::Unknown,
            7,
            "path",
            "for planner = \"pcm\" only",
        );
    }
    // Waypoints are optional with pcm, and checked as ever when given.
    let with_waypoints = scorbot_path(LINE).replace(
        "[path]\n",
        "[[waypoints]]\nposition = [0.4, -0.1, 0.3]\n[path]\n",
    );
    assert!(parse(&with_waypoints).is_ok());
    expect(
        parse(&with_waypoints.replace("0.3]\n[path]", "0.3]\nblend = -1.0\n[path]")),
        JobErrorKind::Value,
        5,
        "waypoints[0].blend",
        ">= 0",
    );
}

#[test]
fn orientation_is_required_for_pose_robots_and_refused_for_position_robots() -> TestResult {
    let (scorbot, ur5) = (robot("scorbot.toml")?, robot("ur5.toml")?);
    let pose_job = |body: &str| {
        parse(&format!(
            "robot = \"../ur5.toml\"\nplanner = \"pcm\"\n[path]\n{LINE}{body}"
        ))
    };
    expect(
        pose_job("")?.validate(&ur5),
        JobErrorKind::Missing,
        3,
        "path",
        "rpy = [roll, pitch, yaw] (constant) or rpy_start and rpy_end",
    );
    expect(
        parse(&scorbot_path(&format!("{LINE}rpy = [3.1, 0.0, 0.0]\n")))?.validate(&scorbot),
        JobErrorKind::Value,
        7,
        "path.rpy",
        "position only",
    );
    expect(
        parse(&scorbot_path(&format!(
            "{LINE}rpy_start = [3.1, 0.0, 0.0]\nrpy_end = [3.1, 0.0, 0.2]\n"
        )))?
        .validate(&scorbot),
        JobErrorKind::Value,
        7,
        "path.rpy_start",
        "position only",
    );
    // The task path refuses the mismatch too (for jobs not validated first).
    let unvalidated = pose_job("")?;
    assert!(unvalidated.task_path(TaskKind::Pose).is_err());
    assert!(unvalidated.task_path(TaskKind::Position).is_ok());
    Ok(())
}

// ---------------------------------------------------------------- jobs built in code

#[test]
fn a_built_path_equals_its_file_and_is_checked_the_same() -> TestResult {
    let text = "robot = \"../ur5.toml\"\nplanner = \"pcm\"\n[path]\nshape = \"circle\"\n\
         centre = [0.4, 0.1, 0.4]\nradius = 0.05\nnormal = [1.0, 0.0, 0.0]\nturns = 0.5\n\
         rpy_start = [3.1, 0.0, 0.0]\nrpy_end = [3.1, 0.0, 0.5]\n\
         events = [{ name = \"laser_on\", at = 0.25 }]\n";
    let file = parse(text)?;
    let spec = PathSpec::new(PathGeometry::Circle {
        centre: [0.4, 0.1, 0.4],
        radius: 0.05,
        normal: [1.0, 0.0, 0.0],
        start_angle: 0.0,
        turns: 0.5,
    })
    .rpy_turn([3.1, 0.0, 0.0], [3.1, 0.0, 0.5])
    .event(PathEvent::new("laser_on", 0.25));
    let built = Job::builder(PlannerKind::Pcm).path(spec.clone()).build()?;
    let from_file = file.path.clone().ok_or("no path")?;
    assert_eq!(from_file.line, 3);
    assert_eq!(from_file.events[0].line, 11);
    assert_eq!(
        PathSpec {
            line: 0,
            events: vec![PathEvent {
                line: 0,
                ..from_file.events[0].clone()
            }],
            ..from_file
        },
        spec
    );
    let ur5 = robot("ur5.toml")?;
    built.validate(&ur5)?;
    let (a, b) = (built.task_path(ur5.task())?, file.task_path(ur5.task())?);
    assert_eq!(a, b);
    // A constant orientation in code.
    let fixed = Job::builder(PlannerKind::Pcm)
        .path(
            PathSpec::new(PathGeometry::line([0.4, 0.1, 0.4], [0.4, 0.2, 0.4]))
                .rpy([3.1, 0.0, 0.0]),
        )
        .build()?;
    fixed.validate(&ur5)?;

    // The same mistakes built in code: the same kind, key and message, without file and line.
    let cases: Vec<(PathSpec, &str, &str)> = vec![
        (
            PathSpec::new(PathGeometry::circle([0.0, 0.0, 0.15], -0.1)),
            "shape = \"circle\"\ncentre = [0.0, 0.0, 0.15]\nradius = -0.1\n",
            "path.radius",
        ),
        (
            PathSpec::new(PathGeometry::waypoints([[0.4, 0.0, 0.3]])),
            "shape = \"waypoints\"\npoints = [[0.4, 0.0, 0.3]]\n",
            "path.points",
        ),
        (
            PathSpec::new(PathGeometry::spiral([0.0; 3], 0.0, 0.05))
                .event(PathEvent::new("x", 2.0)),
            "shape = \"spiral\"\ncentre = [0.0, 0.0, 0.0]\nstart_radius = 0.0\nend_radius = 0.05\nevents = [{ name = \"x\", at = 2.0 }]\n",
            "path.events[0].at",
        ),
        (
            PathSpec::new(PathGeometry::Helix {
                centre: [0.0; 3],
                radius: 0.1,
                normal: [0.0; 3],
                start_angle: 0.0,
                turns: 1.0,
                rise: 0.1,
            }),
            "shape = \"helix\"\ncentre = [0.0, 0.0, 0.0]\nradius = 0.1\nnormal = [0.0, 0.0, 0.0]\nrise = 0.1\n",
            "path.normal",
        ),
    ];
    for (spec, body, key) in cases {
        let built = match Job::builder(PlannerKind::Pcm).path(spec).build() {
            Ok(job) => panic!("accepted {job:?}"),
            Err(e) => e,
        };
        let file = match parse(&scorbot_path(body)) {
            Ok(job) => panic!("accepted {job:?}"),
            Err(e) => e,
        };
        assert_eq!(
            (
                built.kind,
                built.key.as_str(),
                built.message.as_str(),
                built.line
            ),
            (file.kind, key, file.message.as_str(), None),
            "built {built} / file {file}"
        );
        assert!(file.line.is_some(), "{file}");
    }
    Ok(())
}

// ---------------------------------------------------------------- bundled jobs

/// Every bundled job with `planner = "pcm"`.
const PCM_JOBS: [&str; 4] = [
    "scorbot-helix.toml",
    "scorbot-line-pcm.toml",
    "xy-stage-spiral.toml",
    "ur5-pose-line.toml",
];

#[test]
fn bundled_pcm_jobs_load_validate_and_are_reachable() -> TestResult {
    for name in PCM_JOBS {
        let (job, robot) = Job::load(&robots().join("jobs").join(name))?;
        assert_eq!(job.planner, PlannerKind::Pcm, "{name}");
        let path = job.task_path(robot.task())?;
        // The whole path is reachable by continuation IK from where the job starts.
        let start = job
            .start_joints
            .clone()
            .or_else(|| robot.home().map(<[f64]>::to_vec))
            .unwrap_or_else(|| job.start_configuration(robot.joint_limits()));
        let grid: Vec<f64> = (0..=200).map(|k| k as f64 / 200.0).collect();
        let joints = solve_along(&robot, &path, &grid, &start, IkSettings::default())
            .map_err(|e| format!("{name}: {e}"))?;
        assert_eq!(joints.len(), grid.len());
        for j in &joints {
            for (q, l) in j.q.iter().zip(robot.joint_limits()) {
                if let Some([lo, hi]) = l.position {
                    assert!((lo..=hi).contains(q), "{name}: s = {}: q = {:?}", j.s, j.q);
                }
            }
        }
    }
    Ok(())
}

#[test]
fn bundled_pcm_jobs_are_the_thesis_paths() -> TestResult {
    let load = |name: &str| Job::from_file(&robots().join("jobs").join(name));
    let at = [0.0, 0.1, 0.37, 0.5, 0.8, 1.0];
    let helix = load("scorbot-helix.toml")?.task_path(TaskKind::Position)?;
    let line = load("scorbot-line-pcm.toml")?.task_path(TaskKind::Position)?;
    let spiral = load("xy-stage-spiral.toml")?.task_path(TaskKind::Position)?;
    for s in at {
        let (a, b) = (helix.path().point(s), Helix::thesis_6_1().point(s));
        for (x, y) in [(a.p, b.p), (a.ps, b.ps), (a.pss, b.pss), (a.psss, b.psss)] {
            close(x, y, 1e-12);
        }
        close(
            line.path().position(s),
            Line::thesis_6_2().position(s),
            1e-15,
        );
        let (a, b) = (spiral.path().point(s), Spiral::thesis_6_5().point(s));
        for (x, y) in [(a.p, b.p), (a.ps, b.ps), (a.pss, b.pss), (a.psss, b.psss)] {
            close(x, y, 1e-12);
        }
    }
    // The limits of Table 6.2 and Table 6.13.
    let limits = |name: &str| -> Result<_, Box<dyn std::error::Error>> {
        let c = load(name)?.cartesian.ok_or("no limits")?;
        Ok((c.velocity, c.acceleration, c.jerk))
    };
    let table_6_2 = (Some(vec![0.37]), Some(vec![0.89]), Some(vec![4.45]));
    assert_eq!(limits("scorbot-helix.toml")?, table_6_2);
    assert_eq!(limits("scorbot-line-pcm.toml")?, table_6_2);
    assert_eq!(
        limits("xy-stage-spiral.toml")?,
        (Some(vec![0.45]), Some(vec![2.5]), Some(vec![25.0]))
    );
    // The UR5 line: a few centimetres long, turning its tool.
    let ur5 = load("ur5-pose-line.toml")?;
    let spec = ur5.path.as_ref().ok_or("no path")?;
    assert!(matches!(spec.orientation, PathOrientation::Turn { .. }));
    let len = ur5.task_path(TaskKind::Pose)?.path().length();
    assert!((0.02..=0.2).contains(&len), "{len}");
    // Built from the same numbers in code.
    let direct = task_path(
        &PathGeometry::helix([0.0, 0.0, 0.15], 0.25, 0.2085),
        &PathOrientation::None,
        TaskKind::Position,
    )?;
    assert_eq!(&direct, &helix);
    Ok(())
}
