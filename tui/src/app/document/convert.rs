//! Numbers computed for the document: coordinate conversions, forward and inverse kinematics
//! of waypoints, default paths, and the job generated for a robot without one.

use std::fmt::Write as _;
use std::path::Path;

use trajgen::ik::{IkSettings, IkSolver, IkTarget};
use trajgen::io::job::{Job, PathGeometry, PathShape, PathSpec, Target, Waypoint};
use trajgen::path::{OrientationPoint, PathOrientation};
use trajgen::{Kinematics, TaskDerivatives, TaskKind};

/// A computed number rounded to 12 decimals (a conversion's rounding noise is not written
/// into the file); `-0` becomes `0`.
pub(super) fn tidy(v: f64) -> f64 {
    let rounded = format!("{v:.12}").parse::<f64>().unwrap_or(v);
    if rounded == 0.0 { 0.0 } else { rounded }
}

/// [`tidy`] on three numbers.
pub(super) fn tidy3(v: [f64; 3]) -> [f64; 3] {
    v.map(tidy)
}

/// The task value (`[x, y, z]`, and roll, pitch, yaw for a pose task) at `q`.
pub(super) fn task_value<K: Kinematics + ?Sized>(robot: &K, q: &[f64]) -> Vec<f64> {
    let mut d = TaskDerivatives::for_robot(robot, 0);
    robot.evaluate(q, &mut d);
    d.value().to_vec()
}

/// The tool point `[x, y, z]` and, for a pose robot, roll, pitch, yaw at `q`.
pub(super) fn tool_point<K: Kinematics + ?Sized>(
    robot: &K,
    q: &[f64],
) -> ([f64; 3], Option<[f64; 3]>) {
    let v = task_value(robot, q);
    let at = |i: usize| v.get(i).copied().unwrap_or(0.0);
    let position = [at(0), at(1), at(2)];
    let rpy = (robot.task() == TaskKind::Pose).then(|| [at(3), at(4), at(5)]);
    (position, rpy)
}

/// The robot's home: its `home`, else the middle of each joint's position range (0 without
/// one).
pub(super) fn home<K: Kinematics + ?Sized>(robot: &K) -> Vec<f64> {
    match robot.home() {
        Some(q) => q.to_vec(),
        None => robot
            .joint_limits()
            .iter()
            .map(|l| l.position.map_or(0.0, |[lo, hi]| 0.5 * (lo + hi)))
            .collect(),
    }
}

/// Where inverse kinematics starts for this job: `start_joints`, else the robot's home.
pub(super) fn start<K: Kinematics + ?Sized>(job: &Job, robot: &K) -> Vec<f64> {
    match &job.start_joints {
        Some(q) if q.len() == robot.dof() => q.clone(),
        _ => home(robot),
    }
}

/// `q` moved into the position limits.
pub(super) fn clamp<K: Kinematics + ?Sized>(robot: &K, q: &[f64]) -> Vec<f64> {
    q.iter()
        .zip(robot.joint_limits())
        .map(|(&v, l)| match l.position {
            Some([lo, hi]) => v.clamp(lo, hi),
            None => v,
        })
        .collect()
}

/// The tool point (and orientation) a waypoint asks for; joint targets by forward kinematics.
pub(super) fn waypoint_point<K: Kinematics + ?Sized>(
    w: &Waypoint,
    robot: &K,
) -> ([f64; 3], Option<[f64; 3]>) {
    match &w.target {
        Target::Joints(q) if q.len() == robot.dof() => tool_point(robot, q),
        Target::Joints(_) => ([0.0; 3], None),
        target => (target.cartesian().unwrap_or([0.0; 3]), w.rpy),
    }
}

/// Joint values for every waypoint of a Cartesian job, by inverse kinematics continued from
/// the job's start (each solve seeded with the previous solution, retried from the start).
/// The error names the waypoint.
pub(super) fn joints_of_waypoints<K: Kinematics + ?Sized>(
    job: &Job,
    robot: &K,
) -> Result<Vec<Vec<f64>>, String> {
    let mut ik = IkSolver::new(robot, IkSettings::default())
        .map_err(|e| format!("space: inverse kinematics cannot start: {e}"))?;
    let first = start(job, robot);
    let mut seed = first.clone();
    let mut out = Vec::with_capacity(job.waypoints.len());
    for (i, w) in job.waypoints.iter().enumerate() {
        if let Target::Joints(q) = &w.target {
            out.push(q.clone());
            continue;
        }
        let (p, rpy) = waypoint_point(w, robot);
        let target = match (robot.task(), rpy) {
            (TaskKind::Pose, Some(r)) => IkTarget::pose_rpy(p, r),
            _ => IkTarget::position(p),
        };
        let solved = ik
            .solve(&target, &seed)
            .or_else(|_| ik.solve(&target, &first));
        match solved {
            Ok(s) => {
                let q: Vec<f64> = clamp(robot, &s.q.iter().map(|&v| tidy(v)).collect::<Vec<_>>());
                seed = q.clone();
                out.push(q);
            }
            Err(e) => {
                return Err(format!(
                    "waypoints[{i}]: cannot convert to joints: inverse kinematics found no \
                     configuration for ({}): {}",
                    join(&p),
                    e.reason
                ));
            }
        }
    }
    Ok(out)
}

/// Numbers joined by ", ".
pub(super) fn join(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// A point of a path with its orientation (pose robots).
pub(super) type PathPoint = ([f64; 3], Option<[f64; 3]>);

/// The points of `spec` at the parameters `s`.
pub(super) fn path_points(spec: &PathSpec, s: &[f64]) -> Result<Vec<PathPoint>, String> {
    let path = spec
        .geometry
        .path()
        .map_err(|e| format!("path: the path cannot be built: {e}"))?;
    let orientation = spec
        .orientation
        .orientation()
        .map_err(|e| format!("path: the orientation cannot be built: {e}"))?;
    Ok(s.iter()
        .map(|&s| {
            let p = path.as_path().position(s);
            let rpy = orientation.as_ref().map(|o| {
                let mut out = OrientationPoint::default();
                o.eval(s, &mut out);
                out.rpy
            });
            (tidy3(p), rpy.map(tidy3))
        })
        .collect())
}

/// The start and end of a path, and its middle when they coincide (a full circle): waypoints
/// for a planner that needs at least two.
pub(super) fn path_ends(spec: &PathSpec) -> Result<Vec<PathPoint>, String> {
    let ends = path_points(spec, &[0.0, 1.0])?;
    let closed = match ends.as_slice() {
        [a, b] => distance(a.0, b.0) < 1e-9,
        _ => false,
    };
    if closed {
        path_points(spec, &[0.0, 0.5, 1.0])
    } else {
        Ok(ends)
    }
}

/// Euclidean distance.
pub(super) fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

/// `p + d`.
fn plus(p: [f64; 3], d: [f64; 3]) -> [f64; 3] {
    tidy3([p[0] + d[0], p[1] + d[1], p[2] + d[2]])
}

/// Size (m) of the shapes put in place of another: radii, offsets, rises.
pub(super) const SHAPE_SIZE: f64 = 0.05;

/// The default `[path]` of a job switched to pcm: a line from the first waypoint's tool point
/// to the second's, or a short line from the tool point at the start configuration, with the
/// orientation of those points for a pose robot.
pub(super) fn default_path<K: Kinematics + ?Sized>(
    job: &Job,
    robot: &K,
) -> (PathGeometry, PathOrientation) {
    let points: Vec<PathPoint> = job
        .waypoints
        .iter()
        .take(2)
        .map(|w| waypoint_point(w, robot))
        .collect();
    let (a, b) = match points.as_slice() {
        [a, b] if distance(a.0, b.0) > 1e-9 => (*a, *b),
        _ => {
            let (p, rpy) = tool_point(robot, &start(job, robot));
            let p = tidy3(p);
            let rpy = rpy.map(tidy3);
            ((p, rpy), (plus(p, [SHAPE_SIZE, 0.0, 0.0]), rpy))
        }
    };
    let orientation = match (robot.task(), a.1, b.1) {
        (TaskKind::Pose, Some(r0), Some(r1)) if r0 == r1 => PathOrientation::Fixed(r0),
        (TaskKind::Pose, Some(r0), Some(r1)) => PathOrientation::Turn { start: r0, end: r1 },
        (TaskKind::Pose, _, _) => {
            let (_, rpy) = tool_point(robot, &start(job, robot));
            PathOrientation::Fixed(rpy.map_or([0.0; 3], tidy3))
        }
        _ => PathOrientation::None,
    };
    (PathGeometry::line(tidy3(a.0), tidy3(b.0)), orientation)
}

/// The parameters of `shape` put in place of a path from `p0` to `p1`: sensible values
/// around the old start `p0` (the new circle and helix start there).
pub(super) fn shape_defaults(shape: PathShape, p0: [f64; 3], p1: [f64; 3]) -> PathGeometry {
    let r = SHAPE_SIZE;
    let p0 = tidy3(p0);
    match shape {
        PathShape::Line => {
            let end = if distance(p0, p1) > 1e-6 {
                tidy3(p1)
            } else {
                plus(p0, [r, 0.0, 0.0])
            };
            PathGeometry::line(p0, end)
        }
        PathShape::Circle => PathGeometry::circle(plus(p0, [-r, 0.0, 0.0]), r),
        PathShape::Helix => PathGeometry::helix(plus(p0, [-r, 0.0, 0.0]), r, r),
        PathShape::Spiral => PathGeometry::spiral(p0, 0.0, r),
        PathShape::Waypoints => {
            PathGeometry::waypoints(vec![p0, plus(p0, [r, 0.0, 0.0]), plus(p0, [r, r, 0.0])])
        }
    }
}

/// The Cartesian limits written into a generated job for a robot file that gives none
/// (illustrative: m/s, m/s², m/s³ on x, y, z; rad/s, rad/s², rad/s³ on roll, pitch, yaw).
fn illustrative_limits(task: TaskKind) -> [&'static str; 3] {
    match task {
        TaskKind::Position => ["0.25", "1.0", "10.0"],
        TaskKind::Pose => [
            "[0.25, 0.25, 0.25, 1.0, 1.0, 1.0]",
            "[1.0, 1.0, 1.0, 4.0, 4.0, 4.0]",
            "[10.0, 10.0, 10.0, 40.0, 40.0, 40.0]",
        ],
    }
}

/// Smallest over largest singular value of the task Jacobian at `q`.
fn condition<K: Kinematics + ?Sized>(robot: &K, q: &[f64]) -> f64 {
    let (n, m) = (robot.dof(), robot.task().dim());
    let mut d = TaskDerivatives::for_robot(robot, 1);
    robot.evaluate(q, &mut d);
    let jac = nalgebra::DMatrix::from_fn(m, n, |r, c| d.jacobian(r, c));
    let sv = jac.singular_values();
    let (lo, hi) = sv.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
        (lo.min(v), hi.max(v))
    });
    if hi > 0.0 && sv.len() == m.min(n) {
        lo / hi
    } else {
        0.0
    }
}

/// The robot's home, or (without one) the middle of the ranges, turned by ±0.5 rad where that
/// is singular (a stretched arm), so that inverse kinematics has a well-conditioned start.
fn generation_start<K: Kinematics + ?Sized>(robot: &K) -> Vec<f64> {
    let q0 = home(robot);
    if robot.home().is_some() {
        return q0;
    }
    let candidates = std::iter::once(q0.clone()).chain((1..16u32).map(|p| {
        let turned: Vec<f64> = q0
            .iter()
            .enumerate()
            .map(|(j, v)| v + if p >> (j % 8) & 1 == 1 { 0.5 } else { -0.5 })
            .collect();
        clamp(robot, &turned)
    }));
    for q in candidates {
        if condition(robot, &q) >= 1e-3 {
            return q;
        }
    }
    q0
}

/// A TOML basic string.
pub(super) fn quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", u32::from(c));
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A tidied number as a TOML float (`0.0`, `0.25`, `1e-7`).
fn toml_float(v: f64) -> String {
    format!("{:?}", tidy(v))
}

/// `[a, b, c]` of tidied numbers, as TOML floats.
fn array(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|&v| toml_float(v)).collect();
    format!("[{}]", items.join(", "))
}

/// The text of the job generated for a robot file without `default_job` (see
/// [`super::JobDocument::generated`]).
pub(super) fn generated_text<K: Kinematics + ?Sized>(robot_file: &Path, robot: &K) -> String {
    let q0 = generation_start(robot);
    let mut sweep: Vec<Vec<f64>> = Vec::new();
    for delta in [-0.2, 0.0, 0.2] {
        let mut q = q0.clone();
        if let Some(first) = q.first_mut() {
            *first += delta;
        }
        sweep.push(clamp(robot, &q));
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# A job generated for {} ({}):",
        robot.name(),
        robot_file.display()
    );
    let _ = writeln!(
        s,
        "# linear segments with blends through the tool points at the robot's home with its"
    );
    let _ = writeln!(s, "# first joint turned by -0.2, 0 and +0.2 (rad or m).");
    let _ = writeln!(s, "robot = {}", quoted(&robot_file_text(robot_file)));
    let _ = writeln!(s, "planner = \"lswb\"");
    let _ = writeln!(s, "space = \"cartesian\"");
    let _ = writeln!(s, "sample_rate = 2000.0");
    if robot.home().is_none() {
        let _ = writeln!(
            s,
            "start_joints = {}   # where inverse kinematics starts",
            array(&q0)
        );
    }
    if robot.cartesian_limits().is_none() {
        let [v, a, j] = illustrative_limits(robot.task());
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "# ILLUSTRATIVE process limits: the robot file gives none (m and rad, per second)."
        );
        let _ = writeln!(s, "[limits.cartesian]");
        let _ = writeln!(s, "velocity = {v}");
        let _ = writeln!(s, "acceleration = {a}");
        let _ = writeln!(s, "jerk = {j}");
        let _ = writeln!(s, "norm = false");
    }
    for (i, q) in sweep.iter().enumerate() {
        let (p, rpy) = tool_point(robot, q);
        let _ = writeln!(s);
        let _ = writeln!(s, "[[waypoints]]");
        let _ = writeln!(s, "position = {}", array(&p));
        if let Some(r) = rpy {
            let _ = writeln!(s, "rpy = {}", array(&r));
        }
        let blend = if i == 1 { 0.01 } else { 0.0 };
        let _ = writeln!(s, "blend = {}", toml_float(blend));
    }
    s
}

/// The smallest job any robot accepts: a short line at the tool point of its home, followed
/// by the pcm planner (the last resort of [`super::JobDocument::generated`]).
pub(super) fn fallback_text<K: Kinematics + ?Sized>(robot_file: &Path, robot: &K) -> String {
    let (p, rpy) = tool_point(robot, &home(robot));
    let p = if p.iter().all(|v| v.is_finite()) {
        p
    } else {
        [0.0; 3]
    };
    let mut s = String::new();
    let _ = writeln!(s, "robot = {}", quoted(&robot_file_text(robot_file)));
    let _ = writeln!(s, "planner = \"pcm\"");
    let _ = writeln!(s);
    let _ = writeln!(s, "[path]");
    let _ = writeln!(s, "shape = \"line\"");
    let _ = writeln!(s, "start = {}", array(&p));
    let _ = writeln!(s, "end = {}", array(&plus(p, [SHAPE_SIZE, 0.0, 0.0])));
    if let Some(r) = rpy {
        let r = if r.iter().all(|v| v.is_finite()) {
            r
        } else {
            [0.0; 3]
        };
        let _ = writeln!(s, "rpy = {}", array(&r));
    }
    s
}

/// The robot file as written into a job: as given (a name for an empty path).
fn robot_file_text(robot_file: &Path) -> String {
    let text = robot_file.to_string_lossy().replace('\\', "/");
    if text.trim().is_empty() {
        "robot.toml".to_string()
    } else {
        text
    }
}
