//! Path-constrained motion, part 1: the rows in path coordinates against finite differences,
//! the acceleration-limited optimum against TOPP-RA and the closed form, the per-knot solvers
//! against each other and a dense scan, the jerk-limited motion within its limits, and clear
//! failures.
//!
//! TOPP-RA's figures come from `tests/data/pcm/toppra_reference.py` (committed with its output
//! `toppra.json`).

use std::path::{Path, PathBuf};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trajgen::io::job::Job;
use trajgen::pcm::solver::{ClarabelSolver, EllipseSolver, KnotLp, KnotSolver, Seidel};
use trajgen::pcm::{KnotRows, RowSource, acceleration_limited, reachability};
use trajgen::plan::{PlanErrorKind, PlanOptions, pcm_rows, plan};
use trajgen::trajectory::{IkTrajectory, JointState, PathAlong, PathTime, TimeLaw, Trajectory};
use trajgen::{Kinematics, RuntimeRobot, TaskDerivatives};

type TestResult = Result<(), Box<dyn std::error::Error>>;

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

/// A job file in a fresh temporary folder (`body` after the robot line, the robot by an
/// absolute path), loaded and validated.
fn job(
    name: &str,
    robot: &str,
    body: &str,
) -> Result<(Job, RuntimeRobot), Box<dyn std::error::Error>> {
    let dir = std::env::temp_dir().join(format!("trajgen-pcm-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let path = dir.join(format!("{name}.toml"));
    let robot = robots().join(robot);
    std::fs::write(
        &path,
        format!(
            "robot = '{}'\nplanner = \"pcm\"\n{body}",
            robot.display().to_string().replace('\\', "/")
        ),
    )?;
    Ok(Job::load(&path)?)
}

fn bundled(name: &str) -> Result<(Job, RuntimeRobot), Box<dyn std::error::Error>> {
    Ok(Job::load(&robots().join("jobs").join(name))?)
}

const HELIX: &str =
    "[path]\nshape = \"helix\"\ncentre = [0.0, 0.0, 0.15]\nradius = 0.25\nrise = 0.2085\n";
const LINE: &str = "[path]\nshape = \"line\"\nstart = [0.4, -0.1, 0.3]\nend = [0.4, 0.2, 0.5]\n";
const JOINTS_OUT_OF_REACH: &str = "[limits.joint]\nvelocity = [100.0, 100.0, 100.0]\nacceleration = [1000.0, 1000.0, 1000.0]\njerk = [10000.0, 10000.0, 10000.0]\n";
const TASK_OUT_OF_REACH: &str =
    "[limits.cartesian]\nvelocity = 100.0\nacceleration = 1000.0\njerk = 10000.0\n";

/// The acceleration-limited duration of a job (the estimate on its `N` knot intervals).
fn estimate(job: &Job, robot: &RuntimeRobot) -> Result<f64, Box<dyn std::error::Error>> {
    let p = plan(job, robot, &PlanOptions::default())?;
    assert!(p.report.feasible, "{}", p.report);
    let pcm = p.pcm.as_ref().ok_or("no pcm report")?;
    // On the default 200 knots the estimate lies below the jerk-limited motion (README; on
    // few knots it need not: `tests/pcm_estimate.rs`).
    assert!(p.duration >= pcm.acceleration_limited.duration);
    Ok(pcm.acceleration_limited.duration)
}

fn toppra(case: &str) -> Result<f64, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/pcm/toppra.json"),
    )?;
    let v: serde_json::Value = serde_json::from_str(&text)?;
    v["cases"][case]["durations"]["4001"]
        .as_f64()
        .ok_or_else(|| format!("no TOPP-RA figure for {case}").into())
}

#[test]
fn acceleration_limited_duration_equals_toppra() -> TestResult {
    let cases = [
        (
            "helix",
            4.265216180,
            5e-4,
            job(
                "helix-task",
                "scorbot.toml",
                &format!(
                    "[limits.cartesian]\nvelocity = 0.37\nacceleration = 0.89\njerk = 4.45\nnorm = false\n{JOINTS_OUT_OF_REACH}{HELIX}"
                ),
            )?,
        ),
        (
            "spiral",
            1.308286531,
            5e-4,
            bundled("xy-stage-spiral.toml")?,
        ),
        (
            "helix-joint",
            6.783270385,
            1e-4,
            job(
                "helix-joint",
                "scorbot.toml",
                &format!(
                    "{TASK_OUT_OF_REACH}[limits.joint]\nvelocity = [1.0, 1.0, 1.0]\nacceleration = [2.0, 2.0, 2.0]\njerk = [10.0, 10.0, 10.0]\n{HELIX}"
                ),
            )?,
        ),
    ];
    // Measured: −1.577e-4 (helix), −1.609e-4 (spiral), +9.57e-6 (helix, joint limits); each
    // case's tolerance a few to ten times its figure, and our estimate pinned to 1e-6.
    for (case, pinned, tol, (job, robot)) in &cases {
        let ours = estimate(job, robot)?;
        let theirs = toppra(case)?;
        let rel = (ours - theirs) / theirs;
        assert!(
            rel.abs() < *tol,
            "{case}: ours {ours} s, TOPP-RA {theirs} s ({rel:e}, tolerance {tol:e})"
        );
        assert!(
            ((ours - pinned) / pinned).abs() < 1e-6,
            "{case}: estimate {ours:.9} s, pinned {pinned} s"
        );
    }
    Ok(())
}

#[test]
fn the_line_equals_the_closed_form_acceleration_limited_profile() -> TestResult {
    // P_s = (0, 0.3, 0.2): per axis y binds (D = 0.3), on the magnitude D = |P_s|.
    for (norm, distance) in [(false, 0.3), (true, 0.13f64.sqrt())] {
        let (job, robot) = job(
            &format!("line-{norm}"),
            "scorbot.toml",
            &format!(
                "[limits.cartesian]\nvelocity = 0.37\nacceleration = 0.89\njerk = 4.45\nnorm = {norm}\n{JOINTS_OUT_OF_REACH}[pcm]\nknots = 2000\n{LINE}"
            ),
        )?;
        let (v, a) = (0.37, 0.89);
        assert!(v * v / a < distance, "the profile reaches its speed limit");
        let exact = distance / v + v / a;
        let ours = estimate(&job, &robot)?;
        assert!(
            ((ours - exact) / exact).abs() < 1e-6,
            "norm = {norm}: {ours} s against {exact} s"
        );
    }
    Ok(())
}

/// Every bundled PCM job, and the rows of its `N`-interval problem.
/// A job's name and its rows.
type NamedRows = (&'static str, Vec<KnotRows>);

fn bundled_rows() -> Result<Vec<NamedRows>, Box<dyn std::error::Error>> {
    let mut out = Vec::new();
    for name in [
        "scorbot-helix.toml",
        "scorbot-line-pcm.toml",
        "xy-stage-spiral.toml",
        "ur5-pose-line.toml",
    ] {
        let (job, robot) = bundled(name)?;
        let rows = pcm_rows(&job, &robot, &PlanOptions::default())?;
        out.push((name, rows.coarse()));
    }
    Ok(out)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// The closed-form solvers (Seidel at knots of linear rows, the ellipse solver at knots with a
/// magnitude cone) against Clarabel on every knot program of every bundled pcm job: the
/// maximum velocity curve, both ends of the controllable sets and the forward pass.
#[test]
fn closed_form_solvers_and_clarabel_agree_on_every_knot_of_the_bundled_jobs() -> TestResult {
    let never = || false;
    let mut compared = 0;
    let mut with_cones = 0;
    for (name, rows) in bundled_rows()? {
        let cones = rows.iter().map(|r| r.cones.len()).max().unwrap_or(0);
        assert!(cones <= 1, "{name}: {cones} cones at a knot");
        let fast = || -> Box<dyn KnotSolver> {
            if cones == 0 {
                Box::new(Seidel::default())
            } else {
                Box::new(EllipseSolver::default())
            }
        };
        let mvc_s = reachability::max_velocity_curve(&rows, fast().as_mut())?;
        let mvc_c = reachability::max_velocity_curve(&rows, &mut ClarabelSolver::default())?;
        let sets_s = reachability::controllable_sets(&rows, &mvc_s, fast().as_mut(), &never)?;
        let sets_c =
            reachability::controllable_sets(&rows, &mvc_s, &mut ClarabelSolver::default(), &never)?;
        for k in 0..rows.len() {
            assert!(
                close(mvc_s[k], mvc_c[k]),
                "{name} knot {k}: {} vs {}",
                mvc_s[k],
                mvc_c[k]
            );
            for e in 0..2 {
                assert!(
                    close(sets_s[k][e], sets_c[k][e]),
                    "{name} knot {k}: set {:?} vs {:?}",
                    sets_s[k],
                    sets_c[k]
                );
            }
        }
        let (x, _) = reachability::forward_pass(&rows, &sets_s, fast().as_mut(), &never)?;
        let (xc, _) =
            reachability::forward_pass(&rows, &sets_s, &mut ClarabelSolver::default(), &never)?;
        for k in 0..rows.len() {
            assert!(
                close(x[k], xc[k]),
                "{name} knot {k}: forward {} vs {}",
                x[k],
                xc[k]
            );
        }
        compared += 1;
        with_cones += usize::from(cones > 0);
    }
    assert!(
        compared >= 4 && with_cones >= 1,
        "compared {compared} jobs, {with_cones} with cones"
    );
    Ok(())
}

/// Whether `(x, u)` satisfies every acceleration row and cone of `r` (and `x ≤ x_max`).
fn admissible(r: &KnotRows, x: f64, u: f64) -> bool {
    let eps = 1e-12;
    x <= r.x_max * (1.0 + eps)
        && r.linear.iter().all(|l| {
            let v = l.a * u + l.b * x;
            v >= l.lo - eps * l.lo.abs() && v <= l.hi + eps * l.hi.abs()
        })
        && r.cones.iter().all(|c| {
            let n: f64 = (0..3)
                .map(|i| (c.a[i] * u + c.b[i] * x).powi(2))
                .sum::<f64>();
            n.sqrt() <= c.limit * (1.0 + eps)
        })
}

#[test]
fn magnitude_limits_maximum_velocity_is_confirmed_by_a_dense_scan() -> TestResult {
    // The line on the magnitude (bundled) and the helix on the magnitude: cones at every knot.
    let (helix, robot) = job(
        "helix-norm",
        "scorbot.toml",
        &format!(
            "[limits.cartesian]\nvelocity = 0.37\nacceleration = 0.89\njerk = 4.45\nnorm = true\n{HELIX}"
        ),
    )?;
    let mut cases = vec![(
        "helix-norm",
        pcm_rows(&helix, &robot, &PlanOptions::default())?.coarse(),
    )];
    cases.extend(
        bundled_rows()?
            .into_iter()
            .filter(|(n, _)| *n == "scorbot-line-pcm.toml"),
    );
    for (name, rows) in cases {
        assert!(rows.iter().all(|r| !r.cones.is_empty()), "{name}: cones");
        let mvc = reachability::max_velocity_curve(&rows, &mut ClarabelSolver::default())?;
        for k in (0..rows.len()).step_by(rows.len() / 7) {
            let r = &rows[k];
            let top = mvc[k];
            // The reported maximum is admissible (some u holds it).
            let steps = 2000;
            let u_span = 50.0 * top.max(1.0);
            let at_top = (0..=steps)
                .map(|i| -u_span + 2.0 * u_span * i as f64 / steps as f64)
                .any(|u| admissible(r, top * (1.0 - 1e-6), u));
            assert!(at_top, "{name} knot {k}: x = {top} not admissible");
            // No admissible point above it, on a dense grid in (x, u).
            for xi in 1..=200 {
                let x = top * (1.0 + 1e-4 * xi as f64);
                for ui in 0..=steps {
                    let u = -u_span + 2.0 * u_span * ui as f64 / steps as f64;
                    assert!(
                        !admissible(r, x, u),
                        "{name} knot {k}: ({x}, {u}) beats {top}"
                    );
                }
            }
        }
    }
    Ok(())
}

/// A smooth random law `s(t) = τ − c₁ sin(2πτ)/(2π) − c₂ sin(4πτ)/(4π)`, `τ = t/T`, rising
/// from 0 to 1 (|c₁| + |c₂| < 1).
#[derive(Debug, Clone, Copy)]
struct WavyLaw {
    duration: f64,
    c: [f64; 2],
}

impl TimeLaw for WavyLaw {
    fn duration(&self) -> f64 {
        self.duration
    }

    fn at(&self, t: f64) -> PathTime {
        let tau = (t / self.duration).clamp(0.0, 1.0);
        let w = 2.0 * std::f64::consts::PI;
        let (c1, c2) = (self.c[0], self.c[1]);
        let d = self.duration;
        PathTime {
            s: tau - c1 * (w * tau).sin() / w - c2 * (2.0 * w * tau).sin() / (2.0 * w),
            sd: (1.0 - c1 * (w * tau).cos() - c2 * (2.0 * w * tau).cos()) / d,
            sdd: (c1 * w * (w * tau).sin() + 2.0 * c2 * w * (2.0 * w * tau).sin()) / (d * d),
            sddd: (c1 * w * w * (w * tau).cos() + 4.0 * c2 * w * w * (2.0 * w * tau).cos())
                / (d * d * d),
        }
    }

    fn phase_times(&self, out: &mut Vec<f64>) {
        out.extend([0.0, self.duration]);
    }
}

/// `[v, a, j]` of one coordinate from its row coefficients `(y_s, y_ss, y_sss)` and the law.
fn path_forms([ys, yss, ysss]: [f64; 3], p: PathTime) -> [f64; 3] {
    [
        ys * p.sd,
        ys * p.sdd + yss * p.sd * p.sd,
        ys * p.sddd + 3.0 * yss * p.sd * p.sdd + ysss * p.sd.powi(3),
    ]
}

/// `[v, a, j]` of `f` at `t` by central differences (errors `O(h⁴)`, `O(h⁶)`, `O(h⁶)`).
fn differences(f: &mut dyn FnMut(f64) -> f64, t: f64, h: f64) -> [f64; 3] {
    let mut y = |k: i32| f(t + f64::from(k) * h);
    let v = (-y(2) + 8.0 * y(1) - 8.0 * y(-1) + y(-2)) / (12.0 * h);
    let a = (2.0 * y(3) - 27.0 * y(2) + 270.0 * y(1) - 490.0 * y(0) + 270.0 * y(-1) - 27.0 * y(-2)
        + 2.0 * y(-3))
        / (180.0 * h * h);
    let j =
        (-y(3) + 8.0 * y(2) - 13.0 * y(1) + 13.0 * y(-1) - 8.0 * y(-2) + y(-3)) / (8.0 * h.powi(3));
    [v, a, j]
}

#[test]
fn path_coordinate_forms_equal_finite_differences_of_the_sampled_motion() -> TestResult {
    let spline = "[path]\nshape = \"waypoints\"\npoints = [[0.45, -0.15, 0.25], [0.5, 0.0, 0.3], [0.42, 0.12, 0.35], [0.35, 0.2, 0.3]]\n";
    let cases = [
        ("helix", job("fd-helix", "scorbot.toml", HELIX)?),
        ("spline", job("fd-spline", "scorbot.toml", spline)?),
        ("ur5-pose", bundled("ur5-pose-line.toml")?),
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for (name, (job, robot)) in &cases {
        let rows = pcm_rows(job, robot, &PlanOptions::default())?;
        let law = WavyLaw {
            duration: rng.random_range(2.0..6.0),
            c: [rng.random_range(-0.4..0.4), rng.random_range(-0.3..0.3)],
        };
        let start = rows.grid.joint(0).q.clone();
        let traj = IkTrajectory::with_fixed_joints(
            robot,
            PathAlong::new(rows.path.clone(), law),
            &start,
            Default::default(),
            &rows.fixed,
        )?;
        let mut scratch = traj.scratch();
        let mut state = JointState::new(robot.dof());
        let mut task = TaskDerivatives::for_robot(robot, 0);
        let h = 6e-3 * law.duration / 4.0;
        let mut checked = 0;
        for k in (8..rows.rows.len() - 8).step_by(37) {
            let r = &rows.rows[k];
            // The time the law passes this knot (it rises: bisection).
            let (mut lo, mut hi) = (0.0, law.duration);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if law.at(mid).s < r.s {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let t = 0.5 * (lo + hi);
            let p = law.at(t);
            // What is compared: per derivative order and kind (joints, task axes), the
            // largest value at this instant.
            let mut scale = [[1e-6f64; 3]; 2];
            for jr in &r.jerk {
                let kind = usize::from(matches!(jr.source, RowSource::TaskAxis(_)));
                let forms = path_forms([jr.s, jr.ss3 / 3.0, jr.sss], p);
                for order in 0..3 {
                    scale[kind][order] = scale[kind][order].max(forms[order].abs());
                }
            }
            // Coefficients per coordinate from the jerk rows; acceleration rows must agree.
            for jr in &r.jerk {
                let kind = usize::from(matches!(jr.source, RowSource::TaskAxis(_)));
                let mut coeffs = [jr.s, jr.ss3 / 3.0, jr.sss];
                // The acceleration row's coefficients are the same derivatives.
                if let Some(l) = r.linear.iter().find(|l| l.source == jr.source) {
                    assert_eq!(l.a, jr.s, "{name}: rows disagree");
                    assert!((l.b - coeffs[1]).abs() <= 1e-15 * l.b.abs(), "{name}");
                    coeffs[1] = l.b;
                }
                let forms = path_forms(coeffs, p);
                let mut coordinate = |tt: f64| -> f64 {
                    let _ = traj.joint_state(tt, &mut scratch, &mut state);
                    match jr.source {
                        RowSource::Joint(j) => state.q[j],
                        RowSource::TaskAxis(i) => {
                            robot.evaluate(&state.q, &mut task);
                            task.value()[i]
                        }
                        _ => f64::NAN,
                    }
                };
                let fd = differences(&mut coordinate, t, h);
                for order in 0..3 {
                    let rel = (forms[order] - fd[order]).abs() / scale[kind][order];
                    assert!(
                        rel < 1e-6,
                        "{name} s = {} {:?} order {}: forms {} vs differences {} ({rel:e})",
                        r.s,
                        jr.source,
                        order + 1,
                        forms[order],
                        fd[order]
                    );
                }
                checked += 1;
            }
        }
        assert!(checked > 20, "{name}: {checked} coordinates checked");
    }
    Ok(())
}

#[test]
fn every_bundled_pcm_job_plans_within_its_limits_and_deterministically() -> TestResult {
    for name in [
        "scorbot-helix.toml",
        "scorbot-line-pcm.toml",
        "xy-stage-spiral.toml",
        "ur5-pose-line.toml",
    ] {
        let (job, robot) = bundled(name)?;
        let a = plan(&job, &robot, &PlanOptions::default())?;
        assert!(a.report.feasible, "{name}: {}", a.report);
        assert!(a.verified_rows >= 1000);
        let r = a.report.max_ratio;
        for ratio in [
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
            assert!(ratio <= 1.0 + 1e-6, "{name}: ratio {ratio}");
        }
        let pcm = a.pcm.as_ref().ok_or("no pcm report")?;
        let change = (pcm.refined_duration - pcm.acceleration_limited.duration).abs()
            / pcm.acceleration_limited.duration;
        assert!(
            change < 1e-3,
            "{name}: N to 2N changes the estimate by {change:e}"
        );
        let b = plan(&job, &robot, &PlanOptions::default())?;
        let (sa, sb) = (a.samples().ok_or("samples")?, b.samples().ok_or("samples")?);
        assert_eq!(sa.len(), sb.len());
        let (mut ra, mut rb) = (Vec::new(), Vec::new());
        for k in 0..sa.len() {
            sa.row_into(k, &mut ra);
            sb.row_into(k, &mut rb);
            assert!(
                ra.iter().zip(&rb).all(|(x, y)| x.to_bits() == y.to_bits()),
                "{name}: sample {k} differs"
            );
        }
    }
    Ok(())
}

#[test]
fn a_path_partly_out_of_reach_names_s_and_the_point() -> TestResult {
    // The Scorbot reaches about 0.6 m from its shoulder: a line out to 1 m leaves its reach.
    let (job, robot) = job(
        "out-of-reach",
        "scorbot.toml",
        "[path]\nshape = \"line\"\nstart = [0.4, 0.0, 0.3]\nend = [1.0, 0.0, 0.3]\n",
    )?;
    let Err(e) = plan(&job, &robot, &PlanOptions::default()) else {
        return Err("planned a path out of reach".into());
    };
    assert_eq!(e.kind, PlanErrorKind::Unreachable, "{e}");
    assert_eq!(e.key, "path");
    assert!(
        e.message.contains("s = 0.") && e.message.contains("tool point ["),
        "{e}"
    );
    Ok(())
}

/// The first plan error of a job, or a failure if it planned.
fn refused(
    job: &Job,
    robot: &RuntimeRobot,
) -> Result<trajgen::plan::PlanError, Box<dyn std::error::Error>> {
    match plan(job, robot, &PlanOptions::default()) {
        Ok(p) => Err(format!("planned ({} s, {})", p.duration, p.report).into()),
        Err(e) => Ok(e),
    }
}

#[test]
fn lines_at_the_inner_and_outer_edges_of_reach_plan_slowly_or_name_s() -> TestResult {
    // Inner edge: the tool never comes closer than d2 = 0.037 m to the base axis; a line
    // tangent to that cylinder (x = -0.037 along y, z = 0.3) would need the elbow folded past
    // its range: an error naming the joint, s and the point.
    let (inner, robot) = job(
        "edge-inner",
        "scorbot.toml",
        "[path]\nshape = \"line\"\nstart = [-0.037, -0.3, 0.3]\nend = [-0.037, 0.3, 0.3]\n",
    )?;
    let e = refused(&inner, &robot)?;
    assert_eq!(e.kind, PlanErrorKind::JointRange, "{e}");
    assert!(
        e.message.contains("joint 3") && e.message.contains("s = 0."),
        "{e}"
    );
    assert!(e.message.contains("tool point [-0.0370, "), "{e}");
    // Outer edge: a radial line ending 10 µm short of the stretched arm is a valid motion,
    // slow because its constant bounds hold next to the singular pose (noted, naming where).
    let (short, robot) = job(
        "edge-short",
        "scorbot.toml",
        "[path]\nshape = \"line\"\nstart = [0.4, -0.037, 0.3585]\nend = [0.59999, -0.037, 0.3585]\n",
    )?;
    let p = plan(&short, &robot, &PlanOptions::default())?;
    assert!(p.report.feasible, "{}", p.report);
    let estimate = p
        .pcm
        .as_ref()
        .ok_or("no pcm report")?
        .acceleration_limited
        .duration;
    assert!(
        estimate < 2.0 && p.duration > 10.0 * estimate,
        "{} vs {estimate}",
        p.duration
    );
    assert!(
        p.notes
            .iter()
            .any(|n| n.contains("hardest") && n.contains("s = 1.000000")),
        "{:?}",
        p.notes
    );
    // Ending exactly at the stretched arm: refused, naming the limit, s and the point.
    let (touch, robot) = job(
        "edge-touch",
        "scorbot.toml",
        "[path]\nshape = \"line\"\nstart = [0.4, -0.037, 0.3585]\nend = [0.6, -0.037, 0.3585]\n",
    )?;
    let e = refused(&touch, &robot)?;
    assert_eq!(e.key, "path", "{e}");
    assert!(
        e.message.contains("s = 1.000000") && e.message.contains("[0.6000, -0.0370, 0.3585]"),
        "{e}"
    );
    Ok(())
}

#[test]
fn limits_that_leave_no_motion_name_the_limit_and_where() -> TestResult {
    let planar = |name: &str, path: &str| {
        job(
            name,
            "planar2r.toml",
            &format!(
                "[limits.cartesian]\nvelocity = 1.0\nacceleration = 2.0\njerk = 10.0\n[path]\nshape = \"line\"\n{path}"
            ),
        )
    };
    // Through the folded pose (the origin): singular there, named.
    let (through, robot) = planar(
        "through-origin",
        "start = [0.5, 0.0, 0.0]\nend = [-0.5, 0.0, 0.0]\n",
    )?;
    let e = refused(&through, &robot)?;
    assert_eq!(e.kind, PlanErrorKind::Singular, "{e}");
    assert!(e.message.contains("s = 0.500000"), "{e}");
    // Out to the stretched arm: the joint limits leave no motion there, named.
    let (stretched, robot) = planar(
        "stretched",
        "start = [1.0, 0.0, 0.0]\nend = [2.0, 0.0, 0.0]\n",
    )?;
    let e = refused(&stretched, &robot)?;
    assert_eq!(e.kind, PlanErrorKind::Limits, "{e}");
    assert!(
        e.message.contains("limit of joint") && e.message.contains("s = 1.000000"),
        "{e}"
    );
    Ok(())
}

#[test]
fn the_acceleration_limited_motion_holds_the_rows_at_every_knot() -> TestResult {
    // The forward pass's (x, u) is admissible at every knot and x stays under the curve.
    let (job, robot) = bundled("scorbot-helix.toml")?;
    let rows = pcm_rows(&job, &robot, &PlanOptions::default())?.coarse();
    let never = || false;
    let a = acceleration_limited(&rows, &mut Seidel::default(), &never)?;
    for (k, r) in rows.iter().enumerate().take(rows.len() - 1) {
        assert!(a.x[k] <= a.max_velocity[k] * (1.0 + 1e-12));
        assert!(admissible(r, a.x[k], a.u[k]), "knot {k}");
        let lp = KnotLp {
            rows: r,
            extra: &[],
            x_range: (a.x[k], a.x[k]),
            u_range: (a.u[k] - 1e-9, a.u[k] + 1e-9),
            objective: [0.0, 1.0],
        };
        assert!(Seidel::default().solve(&lp)?.is_some());
    }
    Ok(())
}

#[test]
fn progress_is_reported_and_cancel_stops_a_pcm_plan() -> TestResult {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::{Arc, Mutex};
    let (job, robot) = bundled("scorbot-helix.toml")?;
    // Progress: planning from 0 to 1, then verifying, never backwards within a stage.
    let seen = Arc::new(Mutex::new(Vec::new()));
    let log = seen.clone();
    let options = PlanOptions {
        progress: Some(Arc::new(move |p| {
            if let Ok(mut v) = log.lock() {
                v.push((p.stage, p.fraction));
            }
        })),
        ..PlanOptions::default()
    };
    plan(&job, &robot, &options)?;
    let seen = seen.lock().map_err(|_| "poisoned")?.clone();
    let planning: Vec<f64> = seen
        .iter()
        .filter(|(s, _)| *s == trajgen::plan::Stage::Planning)
        .map(|(_, f)| *f)
        .collect();
    assert!(planning.len() >= 4, "{seen:?}");
    assert!(planning.windows(2).all(|w| w[0] <= w[1]), "{seen:?}");
    assert_eq!(planning.last(), Some(&1.0));
    assert!(
        seen.iter()
            .any(|(s, _)| *s == trajgen::plan::Stage::Verifying)
    );
    // Cancel: set once the planner reports its first step past the grid.
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = cancel.clone();
    let options = PlanOptions {
        cancel: Some(cancel),
        progress: Some(Arc::new(move |p| {
            if p.fraction > 0.0 {
                flag.store(true, Ordering::Relaxed);
            }
        })),
        ..PlanOptions::default()
    };
    let Err(e) = plan(&job, &robot, &options) else {
        return Err("a cancelled plan finished".into());
    };
    assert_eq!(e.kind, PlanErrorKind::Cancelled, "{e}");
    Ok(())
}
