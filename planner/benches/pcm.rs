//! The acceleration-limited estimate (reachability analysis) of the path-constrained planner on the thesis helix (6.1)
//! with the Table 6.2 process limits per axis and joint limits out of reach — the setup of
//! `tests/data/pcm/toppra_reference.py --time`, which times TOPP-RA's
//! `TOPPRA(...)` + `compute_trajectory(0, 0)` on the same problem:
//!
//! * `pcm_reach/N`: the rows of every knot (`Constraints::rows`) plus the reachability passes
//!   (maximum velocity curve, controllable sets, forward pass) with Seidel, on `N` knot
//!   intervals (TOPP-RA's `gridpoints = N + 1`); the grid (inverse kinematics, derivatives) is
//!   built in setup, as TOPP-RA's spline is;
//! * `pcm_grid/N`: building that grid (continuation IK and the exact derivatives at every knot);
//! * `pcm_reach_cone/{ellipse,clarabel}`: the same passes for the helix with the limits on the
//!   magnitude (`norm = true`: a second-order cone at every knot) on 200 intervals, with the
//!   closed-form one-cone solver and with Clarabel;
//! * `pcm_thesis_margin/{rebuild,update}`: the margin program of method `"thesis"` at one
//!   knot of that helix (Clarabel, 4 variables, the knot's rows), built and solved for every
//!   candidate against built once and updated in place (`update_A`, `update_q`) and solved;
//! * `pcm_thesis/scorbot-helix`: the bundled helix job planned end to end with
//!   `method = "thesis"` (grid, bound, GA + Nelder–Mead, sampling, check).

use std::path::Path;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use trajgen::ik::{IkSettings, JointGrid};
use trajgen::io::job::Job;
use trajgen::pcm::solver::{ClarabelSolver, EllipseSolver, Seidel};
use trajgen::pcm::thesis::margin::KnotMargin;
use trajgen::pcm::{Constraints, acceleration_limited};
use trajgen::{Kinematics, RuntimeRobot};

const JOB: &str = r#"robot = "ROBOT"
planner = "pcm"
[limits.cartesian]
velocity = 0.37
acceleration = 0.89
jerk = 4.45
norm = false
[limits.joint]
velocity = [100.0, 100.0, 100.0]
acceleration = [1000.0, 1000.0, 1000.0]
jerk = [10000.0, 10000.0, 10000.0]
[path]
shape = "helix"
centre = [0.0, 0.0, 0.15]
radius = 0.25
rise = 0.2085
"#;

fn helix() -> (Job, RuntimeRobot) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let robot = root.join("../robots/scorbot.toml");
    let text = JOB.replace("ROBOT", &robot.display().to_string().replace('\\', "/"));
    let job = match Job::parse_str(&text, &root.join("benches/helix.toml")) {
        Ok(j) => j,
        Err(e) => panic!("{e}"),
    };
    let robot = match job.open_robot() {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    if let Err(e) = job.validate(&robot) {
        panic!("{e}");
    }
    (job, robot)
}

fn grid(job: &Job, robot: &RuntimeRobot, intervals: usize) -> JointGrid {
    let path = match job.task_path(robot.task()) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    };
    let start = robot.home().map(<[f64]>::to_vec).unwrap_or_default();
    let fixed = vec![false; robot.dof()];
    match JointGrid::along(
        robot,
        &path,
        (0.0, 1.0),
        intervals,
        &start,
        &fixed,
        IkSettings::default(),
    ) {
        Ok(g) => g,
        Err(e) => panic!("{e}"),
    }
}

fn reach(c: &mut Criterion) {
    let (job, robot) = helix();
    let constraints = Constraints::from_limits(&job.limits(&robot), robot.task().dim());
    let never = || false;
    let mut group = c.benchmark_group("pcm_reach");
    for n in [100, 500, 1000, 2000, 4000] {
        let g = grid(&job, &robot, n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &g, |b, g| {
            let mut solver = Seidel::default();
            b.iter(|| {
                let rows = constraints.rows(g);
                match acceleration_limited(&rows, &mut solver, &never) {
                    Ok(a) => std::hint::black_box(a.duration),
                    Err(e) => panic!("{e}"),
                }
            })
        });
    }
    group.finish();
    let mut group = c.benchmark_group("pcm_reach_cone");
    let mut norm = job.clone();
    if let Some(c) = norm.cartesian.as_mut() {
        c.norm = true;
    }
    let cones = Constraints::from_limits(&norm.limits(&robot), robot.task().dim());
    let rows = cones.rows(&grid(&norm, &robot, 200));
    assert!(rows.iter().all(|r| r.cones.len() == 1), "one cone per knot");
    group.bench_function("ellipse", |b| {
        let mut solver = EllipseSolver::default();
        b.iter(|| match acceleration_limited(&rows, &mut solver, &never) {
            Ok(a) => std::hint::black_box(a.duration),
            Err(e) => panic!("{e}"),
        })
    });
    group.sample_size(10);
    group.bench_function("clarabel", |b| {
        let mut solver = ClarabelSolver::default();
        b.iter(|| match acceleration_limited(&rows, &mut solver, &never) {
            Ok(a) => std::hint::black_box(a.duration),
            Err(e) => panic!("{e}"),
        })
    });
    group.finish();
    let mut group = c.benchmark_group("pcm_grid");
    group.sample_size(20);
    for n in [500, 2000] {
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            b.iter(|| std::hint::black_box(grid(&job, &robot, n).len()))
        });
    }
    group.finish();
}

fn thesis(c: &mut Criterion) {
    let (job, robot) = helix();
    let g = grid(&job, &robot, 200);
    let rows = Constraints::from_limits(&job.limits(&robot), robot.task().dim()).rows(&g);
    let knot = &rows[70];
    let mut group = c.benchmark_group("pcm_thesis_margin");
    // A candidate outside the knot's set (over the velocity and jerk limits), varied a little
    // per call as the search's candidates are.
    let mut i = 0u32;
    let mut candidate = move || {
        i = i.wrapping_add(1);
        let w = 1.0 + 1e-3 * f64::from(i % 7);
        (0.09 * w, 0.1 * w, [5.0 * w, -3.0 * w])
    };
    group.bench_function("rebuild", |b| {
        b.iter(|| {
            let (x, u, j) = candidate();
            KnotMargin::new(knot, 0.057).and_then(|mut m| m.margin(x, u, j))
        });
    });
    let mut margin = match KnotMargin::new(knot, 0.057) {
        Some(m) => m,
        None => panic!("no margin program"),
    };
    group.bench_function("update", |b| {
        b.iter(|| {
            let (x, u, j) = candidate();
            margin.margin(x, u, j)
        });
    });
    group.finish();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (mut job, robot) = match Job::load(&root.join("../robots/jobs/scorbot-helix.toml")) {
        Ok(j) => j,
        Err(e) => panic!("{e}"),
    };
    job.pcm.method = trajgen::io::job::PcmMethod::Thesis;
    let mut group = c.benchmark_group("pcm_thesis");
    group.sample_size(10);
    group.bench_function("scorbot-helix", |b| {
        b.iter(|| {
            trajgen::plan::plan(&job, &robot, &trajgen::plan::PlanOptions::default())
                .map(|p| p.duration)
        });
    });
    group.finish();
}

criterion_group!(benches, reach, thesis);
criterion_main!(benches);
