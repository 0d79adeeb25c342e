//! Joint-space path derivatives and Cartesian point-to-point (issue: IK, paths, Cartesian
//! PTP): derivatives along the thesis helix (6.1) against finite differences of the IK
//! solution, the straight line (6.2) against the 1-D optimum, and the errors for targets the
//! arm cannot reach.

use std::path::{Path as FsPath, PathBuf};

use trajgen::ik::{IkSettings, IkSolver, IkTarget};
use trajgen::ik::{JointPathPoint, solve_along};
use trajgen::io::job::Job;
use trajgen::path::{Helix, TaskPath};
use trajgen::plan::{PlanError, PlanErrorKind, PlanOptions, plan};
use trajgen::ptp::{CartesianPtp, CartesianWaypoint};
use trajgen::ptp::{PtpLimits, PtpProblem, time_optimal};
use trajgen::trajectory::{JointState, Trajectory};
use trajgen::{Kinematics, LoadOptions, PoseData, RuntimeRobot};

type TestResult = Result<(), Box<dyn std::error::Error>>;

fn robots() -> PathBuf {
    FsPath::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

fn scorbot() -> Result<RuntimeRobot, Box<dyn std::error::Error>> {
    Ok(RuntimeRobot::from_file(
        &robots().join("scorbot.toml"),
        &LoadOptions::default(),
    )?)
}

/// An elbow-up configuration reaching `p`, from a fixed guess.
fn elbow_up(robot: &RuntimeRobot, p: [f64; 3]) -> Result<Vec<f64>, Box<dyn std::error::Error>> {
    let mut ik = IkSolver::new(robot, IkSettings::default())?;
    Ok(ik.solve(&IkTarget::position(p), &[0.0, -0.6, 1.2])?.q)
}

fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-12);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Along the helix (6.1): q_s, q_ss, q_sss from the tensors match central differences of
/// the IK solution (q) and of the derivative below, at 40 interior points.
#[test]
fn helix_joint_derivatives_match_finite_differences_of_ik() -> TestResult {
    let robot = scorbot()?;
    let path = TaskPath::position(Helix::thesis_6_1());
    let start = elbow_up(&robot, [0.25, 0.0, 0.15])?;
    let tight = IkSettings {
        task_tolerance: 1e-14,
        ..IkSettings::default()
    };
    // Dense continuation grid first (keeps the branch), then each probe by continuation
    // from the nearest dense point.
    let dense: Vec<f64> = (0..=400).map(|k| f64::from(k) / 400.0).collect();
    let along = solve_along(&robot, &path, &dense, &start, tight)?;
    // Central differences of the derivative below (step h), and the second and third
    // differences of q itself (step 10h: the third difference divides the IK error of
    // ~1e-14 by 2h³).
    let h = 1e-4;
    let (mut w1, mut w2, mut w3) = (0.0f64, 0.0f64, 0.0f64);
    let (mut w2q, mut w3q) = (0.0f64, 0.0f64);
    for probe in 1..40usize {
        let s = probe as f64 / 40.0;
        let seed = &along[probe * 10].q;
        let grid = [s - h, s, s + h];
        let pts: Vec<JointPathPoint> = solve_along(&robot, &path, &grid, seed, tight)?;
        let c = &pts[1];
        let fd = |f: &dyn Fn(&JointPathPoint) -> &Vec<f64>| -> Vec<f64> {
            (0..3)
                .map(|j| (f(&pts[2])[j] - f(&pts[0])[j]) / (2.0 * h))
                .collect()
        };
        w1 = w1.max(rel_err(&c.qs, &fd(&|p| &p.q)));
        w2 = w2.max(rel_err(&c.qss, &fd(&|p| &p.qs)));
        w3 = w3.max(rel_err(&c.qsss, &fd(&|p| &p.qss)));
        let g = 10.0 * h;
        let wide = [s - 2.0 * g, s - g, s, s + g, s + 2.0 * g];
        let q: Vec<JointPathPoint> = solve_along(&robot, &path, &wide, seed, tight)?;
        let q2: Vec<f64> = (0..3)
            .map(|j| (q[3].q[j] - 2.0 * q[2].q[j] + q[1].q[j]) / (g * g))
            .collect();
        w2q = w2q.max(rel_err(&c.qss, &q2));
        let q3: Vec<f64> = (0..3)
            .map(|j| {
                (q[4].q[j] - 2.0 * q[3].q[j] + 2.0 * q[1].q[j] - q[0].q[j]) / (2.0 * g * g * g)
            })
            .collect();
        w3q = w3q.max(rel_err(&c.qsss, &q3));
    }
    eprintln!("helix (6.1): differences of q alone: q_ss {w2q:.2e}, q_sss {w3q:.2e}");
    w2 = w2.max(w2q);
    w3 = w3.max(w3q);
    eprintln!("helix (6.1): worst relative FD errors q_s {w1:.2e}, q_ss {w2:.2e}, q_sss {w3:.2e}");
    // Measured 6.13e-10, 6.17e-7, 5.70e-6: about ten times that.
    assert!(w1 <= 1e-8, "q_s {w1:e}");
    assert!(w2 <= 1e-5, "q_ss {w2:e}");
    assert!(w3 <= 1e-4, "q_sss {w3:e}");
    Ok(())
}

/// The straight line (6.2) with the Table 6.2 limits on the magnitude: the duration is the
/// 1-D optimum of the line's length, the sampled tool stays on the line, every limit holds.
#[test]
fn straight_line_is_the_one_dimensional_optimum_and_stays_on_the_line() -> TestResult {
    let job_file = robots().join("jobs/straight-line.toml");
    let (job, robot) = Job::load(&job_file)?;
    let planned = plan(&job, &robot, &PlanOptions::default())?;
    let (a, b) = ([0.4, -0.1, 0.3], [0.4, 0.2, 0.5]);
    let length = (0.3f64 * 0.3 + 0.2 * 0.2).sqrt();
    let optimum = time_optimal(&PtpProblem::new(
        length,
        0.0,
        0.0,
        PtpLimits::new(0.37, 0.89, 4.45),
    ))?
    .duration();
    eprintln!(
        "line (6.2): duration {} s, 1-D optimum {optimum} s, thesis LSwB 1.5895 s",
        planned.duration
    );
    assert!(((planned.duration - optimum) / optimum).abs() <= 1e-6);
    assert!((planned.duration - 1.590).abs() < 5e-4);
    assert!(planned.report.feasible, "{}", planned.report);
    // Distance of every sampled tool position from the line through a and b.
    let s = planned.samples().ok_or("no samples kept")?;
    let dir = [0.0, 0.3 / length, 0.2 / length];
    let mut worst = 0.0f64;
    for k in 0..s.len() {
        let x = s.x(k);
        let d = [x[0] - a[0], x[1] - a[1], x[2] - a[2]];
        let along = d[0] * dir[0] + d[1] * dir[1] + d[2] * dir[2];
        let off = [
            d[0] - along * dir[0],
            d[1] - along * dir[1],
            d[2] - along * dir[2],
        ];
        worst = worst.max((off[0] * off[0] + off[1] * off[1] + off[2] * off[2]).sqrt());
        assert!(
            (-1e-12..=length + 1e-12).contains(&along),
            "sample {k} beyond the ends"
        );
    }
    eprintln!("line (6.2): worst distance from the line {worst:.2e} m");
    assert!(worst <= 1e-9, "{worst:e} m off the line");
    let last = s.x(s.len() - 1);
    assert!(
        (0..3).all(|i| (last[i] - b[i]).abs() <= 1e-12),
        "ends at {last:?}"
    );
    Ok(())
}

/// The time derivatives of a line motion are consistent with its positions (chain rule of
/// the path derivatives and the time law) and the motion starts and ends at rest.
#[test]
fn line_motion_derivatives_are_consistent() -> TestResult {
    let robot = scorbot()?;
    let (a, b) = ([0.4, -0.1, 0.3], [0.4, 0.2, 0.5]);
    let limits = trajgen::kinematics::description::CartesianLimits {
        velocity: Some(vec![0.37]),
        acceleration: Some(vec![0.89]),
        jerk: Some(vec![4.45]),
        norm: true,
    };
    let start = elbow_up(&robot, a)?;
    let wps = [
        CartesianWaypoint {
            position: a,
            rpy: None,
        },
        CartesianWaypoint {
            position: b,
            rpy: None,
        },
    ];
    let motion = CartesianPtp::through(&robot, &wps, &limits, &start, IkSettings::default())?;
    let n = motion.dof();
    let h = 1e-5;
    let (mut js, mut lo, mut hi) = (JointState::new(n), JointState::new(n), JointState::new(n));
    let mut worst = [0.0f64; 3];
    for k in 1..100 {
        // Inside phases, away from the jerk switches.
        let t = motion.duration() * (f64::from(k) + 0.37) / 100.0;
        motion.state(t, &mut js)?;
        motion.state(t - h, &mut lo)?;
        motion.state(t + h, &mut hi)?;
        for j in 0..n {
            let d1 = (hi.q[j] - lo.q[j]) / (2.0 * h) - js.qd[j];
            let d2 = (hi.qd[j] - lo.qd[j]) / (2.0 * h) - js.qdd[j];
            let d3 = (hi.qdd[j] - lo.qdd[j]) / (2.0 * h) - js.qddd[j];
            worst[0] = worst[0].max(d1.abs());
            worst[1] = worst[1].max(d2.abs());
            worst[2] = worst[2].max(d3.abs());
        }
    }
    eprintln!("line motion: worst |FD - derivative| {worst:?}");
    // Measured 3.3e-10, 1.4e-9, 8.0e-9 (the central differences' own error): about ten
    // times that.
    assert!(
        worst[0] < 5e-9 && worst[1] < 2e-8 && worst[2] < 1e-7,
        "{worst:?}"
    );
    motion.state(0.0, &mut js)?;
    assert!(js.qd.iter().chain(&js.qdd).all(|v| v.abs() < 1e-12));
    motion.state(motion.duration(), &mut js)?;
    assert!(js.qd.iter().chain(&js.qdd).all(|v| v.abs() < 1e-12));
    // Evaluation depends on t alone: the same t gives the same bits after other evaluations.
    motion.state(0.8, &mut lo)?;
    motion.state(0.1, &mut js)?;
    motion.state(0.8, &mut hi)?;
    assert!(
        lo.q.iter()
            .zip(&hi.q)
            .all(|(x, y)| x.to_bits() == y.to_bits())
    );
    Ok(())
}

fn waypoint_job(dir: &FsPath, name: &str, points: &[[f64; 3]]) -> Result<PathBuf, std::io::Error> {
    let mut text = String::from(
        "robot = \"ROBOT\"\nplanner = \"ptp\"\nspace = \"cartesian\"\n\n[limits.cartesian]\nvelocity = 0.37\nacceleration = 0.89\njerk = 4.45\nnorm = true\n",
    )
    .replace("ROBOT", &robots().join("scorbot.toml").display().to_string());
    for p in points {
        text.push_str(&format!(
            "\n[[waypoints]]\nposition = [{}, {}, {}]\n",
            p[0], p[1], p[2]
        ));
    }
    let path = dir.join(name);
    std::fs::write(&path, text)?;
    Ok(path)
}

/// The planning error of a plan that must fail.
fn plan_failure<T: std::fmt::Debug>(
    r: Result<T, PlanError>,
) -> Result<PlanError, Box<dyn std::error::Error>> {
    match r {
        Err(e) => Ok(e),
        other => Err(format!("expected a planning error, got {other:?}").into()),
    }
}

fn temp_dir(name: &str) -> Result<PathBuf, std::io::Error> {
    let dir = std::env::temp_dir().join(format!("trajgen-cartesian-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    Ok(dir)
}

/// A target outside the workspace and a line through an unreachable region are clear errors at
/// the job key of the waypoint the failing line runs to; a zero-length line (a repeated
/// waypoint) is merged with a note, as every planner does.
#[test]
fn unreachable_targets_are_clear_errors_and_repeated_waypoints_merge() -> TestResult {
    let dir = temp_dir("errors")?;
    // Outside the workspace (reach ≈ 0.6 m from the shoulder).
    let far = waypoint_job(&dir, "far.toml", &[[0.4, -0.1, 0.3], [1.5, 0.0, 0.3]])?;
    let (job, robot) = Job::load(&far)?;
    let e = plan_failure(plan(&job, &robot, &PlanOptions::default()))?;
    eprintln!("outside the workspace: {e}");
    assert_eq!(e.kind, PlanErrorKind::Unreachable);
    assert_eq!(e.key, "waypoints[1].position");
    assert!(e.line.is_some(), "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("the line from waypoints[0] to waypoints[1]")
            && msg.contains("at path parameter s = 0.17")
            && msg.contains("out of reach")
            && msg.contains("tool target [0.59"),
        "{msg}"
    );
    // Through the hole around the shoulder (the elbow cannot fold closer than 0.13 m): both
    // ends reachable, the middle of the line not.
    let through = waypoint_job(
        &dir,
        "through.toml",
        &[[0.45, 0.0, 0.3], [0.45, 0.0, 0.3585], [-0.45, 0.0, 0.3585]],
    )?;
    let (job, robot) = Job::load(&through)?;
    let e = plan_failure(plan(&job, &robot, &PlanOptions::default()))?;
    eprintln!("unreachable region: {e}");
    // Reachable only with the elbow past its range, on every branch the planner tries.
    assert_eq!(e.kind, PlanErrorKind::JointRange);
    assert_eq!(e.key, "waypoints[2].position", "{e}");
    assert!(e.to_string().contains("from waypoints[1]"), "{e}");
    // Zero length: merged, with a note.
    let zero = waypoint_job(
        &dir,
        "zero.toml",
        &[[0.4, -0.1, 0.3], [0.4, 0.1, 0.3], [0.4, 0.1, 0.3]],
    )?;
    let (job, robot) = Job::load(&zero)?;
    let planned = plan(&job, &robot, &PlanOptions::default())?;
    assert!(planned.report.feasible, "{}", planned.report);
    assert!(
        planned
            .notes
            .iter()
            .any(|n| n == "waypoints[2] is the same target as waypoints[1] and was merged into it"),
        "{:?}",
        planned.notes
    );
    std::fs::remove_dir_all(&dir)?;
    Ok(())
}

/// The UR5 (pose task): a Cartesian line with a change of orientation keeps the tool on the
/// line and its rotation on the geodesic between the end rotations (the short way), checked
/// against nalgebra's quaternion slerp.
#[test]
fn pose_robot_line_follows_position_and_orientation() -> TestResult {
    let robot = RuntimeRobot::from_file(&robots().join("ur5.toml"), &LoadOptions::default())?;
    let q0 = [0.3, -1.4, 1.6, -1.8, -1.5, 0.2];
    let mut pose = PoseData::new(robot.dof());
    robot.pose(&q0, &mut pose);
    let mut td = trajgen::TaskDerivatives::for_robot(&robot, 0);
    robot.evaluate(&q0, &mut td);
    let x0 = td.value().to_vec();
    let a = [x0[0], x0[1], x0[2]];
    let b = [x0[0] + 0.1, x0[1] - 0.05, x0[2] + 0.08];
    let ra = [x0[3], x0[4], x0[5]];
    let rb = [x0[3] + 0.2, x0[4] - 0.1, x0[5] + 0.15];
    let limits = trajgen::kinematics::description::CartesianLimits {
        velocity: Some(vec![0.5, 0.5, 0.5, 1.0, 1.0, 1.0]),
        acceleration: Some(vec![2.0, 2.0, 2.0, 4.0, 4.0, 4.0]),
        jerk: Some(vec![20.0, 20.0, 20.0, 40.0, 40.0, 40.0]),
        norm: false,
    };
    let wps = [
        CartesianWaypoint {
            position: a,
            rpy: Some(ra),
        },
        CartesianWaypoint {
            position: b,
            rpy: Some(rb),
        },
    ];
    let motion = CartesianPtp::through(&robot, &wps, &limits, &q0, IkSettings::default())?;
    let quat = |rpy: [f64; 3]| nalgebra::UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]);
    let (qa, qb) = (quat(ra), quat(rb));
    let mut js = JointState::new(robot.dof());
    let mut worst = 0.0f64;
    for k in 0..=200 {
        let t = motion.duration() * f64::from(k) / 200.0;
        motion.state(t, &mut js)?;
        robot.evaluate(&js.q, &mut td);
        let x = td.value();
        // Fraction along the line from the x coordinate, then every coordinate must agree.
        let f = (x[0] - a[0]) / (b[0] - a[0]);
        for i in 0..3 {
            worst = worst.max((x[i] - (a[i] + f * (b[i] - a[i]))).abs());
        }
        let expected = qa.slerp(&qb, f);
        worst = worst.max(quat([x[3], x[4], x[5]]).angle_to(&expected));
    }
    eprintln!("UR5 pose line: worst deviation from the interpolated pose {worst:.2e}");
    assert!(worst < 1e-9, "{worst:e}");
    Ok(())
}
