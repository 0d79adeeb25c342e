//! The independent checker on its own: local allowances (a one-sample error is caught whatever
//! the rest of the table looks like), task quantities from the joints at any sample rate, long
//! motions, sparse tables, and the streaming [`Checker`] against the table check. The first
//! checker tests (limits, continuity, consistency, structural problems) are in
//! `trajectory.rs`.

use std::path::Path;

use trajgen::check::{CheckOptions, CheckReport, Checker, ViolationKind, check, check_joints};
use trajgen::io::csv::{SampleTable, column_names};
use trajgen::io::job::Job;
use trajgen::limits::{CartesianLimits, JointLimits, Limits};
use trajgen::lswb::{JointLswb, LswbWaypoint, Transition};
use trajgen::plan::{PlanOptions, check_limits, plan};
use trajgen::trajectory::{DEFAULT_SAMPLE_RATE, JointRows, Trajectory, sample_times};
use trajgen::{Kinematics, LoadOptions, PoseData, RuntimeRobot, TaskDerivatives, TaskKind};

type TestResult = Result<(), Box<dyn std::error::Error>>;

/// One joint from rest at `q0` through phases of constant jerk `(duration, jerk)`, integrated
/// exactly (phase ends not on the sample grid); held after the last phase.
struct Phases {
    q0: f64,
    phases: Vec<(f64, f64)>,
}

impl Phases {
    /// A rest-to-rest profile with jerk ±`j` and acceleration ±`j/10`; two phases are 0.06 ms
    /// longer than a whole number of 2 kHz periods, so the last interval is a quarter period.
    fn rest_to_rest(j: f64) -> Phases {
        Phases {
            q0: 0.2,
            phases: vec![
                (0.1, j),
                (0.10006, 0.0),
                (0.1, -j),
                (0.3, 0.0),
                (0.1, -j),
                (0.10006, 0.0),
                (0.1, j),
            ],
        }
    }

    fn duration(&self) -> f64 {
        self.phases.iter().map(|p| p.0).sum()
    }

    /// `[q, qd, qdd, qddd]` at `t`.
    fn state(&self, t: f64) -> [f64; 4] {
        let (mut p, mut v, mut a) = (self.q0, 0.0, 0.0);
        let mut left = t.max(0.0);
        for &(d, j) in &self.phases {
            let h = left.min(d);
            p += h * (v + h * (a / 2.0 + h * j / 6.0));
            v += h * (a + h * j / 2.0);
            a += h * j;
            if left < d {
                return [p, v, a, j];
            }
            left -= h;
        }
        [p, v, a, 0.0]
    }

    /// The table `t, q1, qd1, qdd1, qddd1, x, y, z` at `times`, the task a straight line
    /// `x = 0.3 + 0.1 q`, `y = −0.2 + 0.05 q`, `z = 0.4`.
    fn table(&self, times: &[f64]) -> Result<SampleTable, String> {
        let mut data = Vec::with_capacity(times.len() * 8);
        for &t in times {
            let s = self.state(t);
            data.push(t);
            data.extend_from_slice(&s);
            data.extend_from_slice(&[0.3 + 0.1 * s[0], -0.2 + 0.05 * s[0], 0.4]);
        }
        SampleTable::new(column_names(1, &["x", "y", "z"]), data).ok_or("bad table".into())
    }
}

/// A one-joint "robot" whose tool runs along the line of the profiles' task:
/// `x = 0.3 + 0.1 q`, `y = −0.2 + 0.05 q`, `z = 0.4` (its task rates by the tensors of
/// `Kinematics::task_rates`' default).
struct LineRobot;

impl Kinematics for LineRobot {
    fn name(&self) -> &str {
        "line"
    }
    fn dof(&self) -> usize {
        1
    }
    fn task(&self) -> TaskKind {
        TaskKind::Position
    }
    fn joint_limits(&self) -> &[JointLimits] {
        &[JointLimits {
            position: None,
            velocity: None,
            acceleration: None,
            jerk: None,
        }]
    }
    fn joint_name(&self, _: usize) -> &str {
        "q1"
    }
    fn cartesian_limits(&self) -> Option<&CartesianLimits> {
        None
    }
    fn evaluate(&self, q: &[f64], out: &mut TaskDerivatives) {
        let order = out.order();
        let d = out.as_mut_slice();
        d.fill(0.0);
        d[..3].copy_from_slice(&[0.3 + 0.1 * q[0], -0.2 + 0.05 * q[0], 0.4]);
        if order >= 1 {
            d[3..6].copy_from_slice(&[0.1, 0.05, 0.0]);
        }
    }
    fn pose(&self, q: &[f64], out: &mut PoseData) {
        let d = out.as_mut_slice();
        d.fill(0.0);
        d[..3].copy_from_slice(&[0.3 + 0.1 * q[0], -0.2 + 0.05 * q[0], 0.4]);
        for i in 0..3 {
            d[3 + 4 * i] = 1.0;
        }
        d[12..15].copy_from_slice(&[0.1, 0.05, 0.0]);
    }
}

/// The joint limits of the profiles (acceleration `j/10` and jerk `j` exactly: the shortest
/// acceleration ramp is 0.1 s), and Cartesian limits with the jerk of `x` and `y` exactly at the
/// line's.
fn line_limits(j: f64) -> Limits {
    Limits {
        joint: vec![JointLimits {
            position: None,
            velocity: Some(1.0),
            acceleration: Some(0.1 * j),
            jerk: Some(j),
        }],
        cartesian: Some(CartesianLimits {
            velocity: Some(vec![1.0, 1.0, 1.0]),
            acceleration: Some(vec![1.0, 1.0, 1.0]),
            jerk: Some(vec![0.1 * j, 0.05 * j, 1.0]),
            norm: false,
        }),
    }
}

fn defaults() -> CheckOptions {
    CheckOptions::default()
}

fn has(report: &CheckReport, kind: ViolationKind, column: &str) -> bool {
    report
        .violations
        .iter()
        .any(|v| v.kind == kind && v.column == column)
}

/// The task columns are compared with the forward kinematics of the joint columns sample by
/// sample: an error of 1e-8 m in one sample of `x` is a task-column violation at that sample
/// (and nothing else), on a table whose last interval is a quarter period and on one whose
/// last interval is 1e-7 s; the Cartesian jerk, from the joints, is exactly at its limit.
#[test]
fn a_task_column_off_at_one_sample_is_caught_whatever_the_last_interval() -> TestResult {
    let j = 10.0;
    let profile = Phases::rest_to_rest(j);
    let limits = line_limits(j);
    let mut times = sample_times(profile.duration(), DEFAULT_SAMPLE_RATE)?;
    let n = times.len();
    let last = times[n - 1] - times[n - 2];
    assert!(last < 0.3 / DEFAULT_SAMPLE_RATE, "last interval {last}");
    let mut tiny = times.clone();
    tiny.push(times[n - 1] + 1e-7);
    for times in [&mut times, &mut tiny] {
        let mut table = profile.table(times)?;
        let clean = check(&table, &LineRobot, &limits, &defaults());
        assert!(clean.feasible, "{clean}\n{:#?}", clean.violations);
        let ratio = clean.max_ratio.cartesian_jerk.ok_or("no Cartesian jerk")?;
        assert!((ratio - 1.0).abs() < 1e-14, "{ratio}");

        let k = 100;
        *table.get_mut(k, table.task_col(0)) += 1e-8;
        let off = check(&table, &LineRobot, &limits, &defaults());
        assert_eq!(off.violations.len(), 1, "{:#?}", off.violations);
        let v = &off.violations[0];
        assert_eq!(
            (v.kind, v.column.as_str(), v.index, v.count),
            (ViolationKind::TaskColumn, "x", k, 1),
            "{v:?}"
        );
        assert!((v.value - 1e-8).abs() < 1e-15, "{v:?}");
    }
    Ok(())
}

/// A violation of 0.1 % is caught at 1 kHz, 10 kHz and 100 kHz, and the clean motion passes at
/// all three: a Cartesian or joint jerk 0.1 % over its limit (read from the joint columns), and
/// tables forged to hide it — the jerk column, the acceleration and jerk columns, or every
/// derivative column scaled by 0.999 so that every sampled value is within its limit — which
/// the consistency of the columns gives away.
#[test]
fn a_violation_of_a_tenth_of_a_percent_is_caught_at_every_rate() -> TestResult {
    let j = 10.0;
    let profile = Phases::rest_to_rest(j);
    let limits = line_limits(j);
    let scaled = |f: &dyn Fn(&mut Limits)| {
        let mut l = limits.clone();
        f(&mut l);
        l
    };
    let x_jerk = scaled(&|l| {
        if let Some(c) = &mut l.cartesian
            && let Some(jerk) = &mut c.jerk
        {
            jerk[0] *= 0.999;
        }
    });
    let joint_jerk = scaled(&|l| l.joint[0].jerk = Some(0.999 * j));
    // Both jerk limits at 0.999 of the motion's: the forged tables' columns are within them.
    let both = scaled(&|l| {
        l.joint[0].jerk = Some(0.999 * j);
        if let Some(c) = &mut l.cartesian
            && let Some(jerk) = &mut c.jerk
        {
            jerk[0] *= 0.999;
            jerk[1] *= 0.999;
        }
    });
    for rate in [1e3, 1e4, 1e5] {
        let times = sample_times(profile.duration(), rate)?;
        let table = profile.table(&times)?;
        let clean = check(&table, &LineRobot, &limits, &defaults());
        assert!(clean.feasible, "{rate} Hz: {clean}");

        let over = check(&table, &LineRobot, &x_jerk, &defaults());
        let v = over.worst_violation().ok_or("no violation")?;
        assert_eq!((v.kind, v.column.as_str()), (ViolationKind::Limit, "xddd"));
        assert!((v.severity - 1.0 / 0.999).abs() < 1e-12, "{rate} Hz: {v:?}");
        let over = check(&table, &LineRobot, &joint_jerk, &defaults());
        let v = over.worst_violation().ok_or("no violation")?;
        assert_eq!((v.kind, v.column.as_str()), (ViolationKind::Limit, "qddd1"));

        // Forged: the columns from `first` on scaled by 0.999; each is caught by the level that
        // integrates the scaled column into the one before it.
        for (first, column) in [(3, "qddd1"), (2, "qdd1"), (1, "qd1")] {
            let mut forged = table.clone();
            for k in 0..forged.len() {
                for c in first..=3 {
                    *forged.get_mut(k, 1 + c) *= 0.999;
                }
            }
            let report = check(&forged, &LineRobot, &both, &defaults());
            assert_eq!(report.max_ratio.joint_jerk, Some(1.0), "{rate} Hz");
            assert!(
                report
                    .max_ratio
                    .cartesian_jerk
                    .is_some_and(|r| r <= 1.0 + 1e-12),
                "{rate} Hz: {report}"
            );
            assert!(!report.feasible, "{rate} Hz, from column {first}: {report}");
            assert!(
                report.violations.iter().all(|v| matches!(
                    v.kind,
                    ViolationKind::Consistency | ViolationKind::Continuity
                )),
                "{rate} Hz: {:#?}",
                report.violations
            );
            assert!(
                has(&report, ViolationKind::Consistency, column),
                "{rate} Hz, from column {first}: {:#?}",
                report.violations
            );
        }
    }
    Ok(())
}

/// The task jerk comes from the joints, so its size does not matter: a tool jerking at 1e-6
/// m/s³ against a limit of 1e-7 at 2 kHz is a violation (ratio 10) — the differenced jerk's
/// rounding allowance (about 8·32ε·|x|/h³ ≈ 6e-4 m/s³) once swallowed it whole.
#[test]
fn a_tiny_task_jerk_over_a_tinier_limit_is_caught() -> TestResult {
    let j = 1e-5;
    let profile = Phases::rest_to_rest(j);
    let mut limits = line_limits(j);
    if let Some(c) = &mut limits.cartesian {
        c.jerk = Some(vec![1e-7, 1.0, 1.0]);
    }
    let times = sample_times(profile.duration(), DEFAULT_SAMPLE_RATE)?;
    let report = check(&profile.table(&times)?, &LineRobot, &limits, &defaults());
    assert!(!report.feasible);
    let v = report.worst_violation().ok_or("no violation")?;
    assert_eq!((v.kind, v.column.as_str()), (ViolationKind::Limit, "xddd"));
    assert!((v.severity - 10.0).abs() < 1e-9, "{v:?}");
    Ok(())
}

/// A wrong jerk sample raises that joint's jerk ratio, and nothing else: the consistency bounds
/// use the jerk limit, so a 1 % velocity error elsewhere on the same joint is still found.
#[test]
fn a_wrong_jerk_sample_does_not_widen_the_bounds_elsewhere() -> TestResult {
    let j = 10.0;
    let profile = Phases::rest_to_rest(j);
    let limits = line_limits(j);
    let times = sample_times(profile.duration(), DEFAULT_SAMPLE_RATE)?;
    let mut table = profile.table(&times)?;
    *table.get_mut(1000, table.qddd_col(0)) = 1e6;
    let col = table.qd_col(0);
    *table.get_mut(333, col) *= 1.01;
    let report = check(&table, &LineRobot, &limits, &defaults());
    assert!(has(&report, ViolationKind::Limit, "qddd1"), "{report}");
    let found = report
        .violations
        .iter()
        .find(|v| v.kind == ViolationKind::Consistency && v.column == "qd1")
        .ok_or_else(|| format!("{:#?}", report.violations))?;
    assert_eq!(found.index, 333, "{found:?}");
    Ok(())
}

/// A jerk pulse shorter than a sample period (here −j then +j for 0.2 ms each, wherever it
/// falls on the grid) breaks the sampled-jerk bound of at most one interval per sample and
/// holds the jerk-limited ones: a right motion, accepted.
#[test]
fn a_jerk_pulse_shorter_than_a_period_is_accepted() -> TestResult {
    let j = 10.0;
    let limits = line_limits(j);
    for offset in [0.0, 0.00007, 0.00019, 0.00031, 0.00044] {
        let profile = Phases {
            q0: 0.2,
            phases: vec![
                (0.1, j),
                (0.1 + offset, 0.0),
                (0.0002, -j),
                (0.0002, j),
                (0.1, 0.0),
                (0.1, -j),
            ],
        };
        let times = sample_times(profile.duration(), DEFAULT_SAMPLE_RATE)?;
        let report = check(&profile.table(&times)?, &LineRobot, &limits, &defaults());
        assert!(
            report.feasible,
            "offset {offset}: {report}\n{:#?}",
            report.violations
        );
    }
    Ok(())
}

/// Fewer than four samples, or samples further apart than a quarter of the shortest
/// acceleration ramp, cannot be judged: refused, saying how sparse.
#[test]
fn a_table_too_sparse_to_judge_is_refused() -> TestResult {
    let j = 10.0;
    let profile = Phases::rest_to_rest(j);
    let limits = line_limits(j);

    // A 0.23 ms piece sampled at its two ends: nothing to difference.
    let two = check(
        &profile.table(&[0.0, 0.00023])?,
        &LineRobot,
        &limits,
        &defaults(),
    );
    assert!(!two.feasible);
    let v = two.worst_violation().ok_or("no violation")?;
    assert_eq!(
        (v.kind, v.value, v.limit),
        (ViolationKind::TooSparse, 2.0, 4.0)
    );
    assert!(v.message.contains("2 sample(s)"), "{}", v.message);
    assert!(two.to_string().starts_with("infeasible"), "{two}");

    // 10 Hz where acceleration / jerk = 1 / 10 = 0.1 s: a quarter of it, 0.025 s, at most.
    let joint_only = Limits {
        cartesian: None,
        ..limits.clone()
    };
    let times: Vec<f64> = (0..=10).map(|k| k as f64 / 10.0).collect();
    let sparse = check(
        &profile.table(&times)?,
        &LineRobot,
        &joint_only,
        &defaults(),
    );
    assert!(!sparse.feasible);
    let v = sparse.worst_violation().ok_or("no violation")?;
    assert_eq!((v.kind, v.count), (ViolationKind::TooSparse, 10), "{v:?}");
    assert!((v.value - 0.1).abs() < 1e-15 && v.limit == 0.025, "{v:?}");
    assert!(
        v.message.contains("q1") && v.message.contains("0.025 s"),
        "{}",
        v.message
    );

    // The same at 2 kHz is dense enough.
    let times = sample_times(profile.duration(), DEFAULT_SAMPLE_RATE)?;
    let dense = check(
        &profile.table(&times)?,
        &LineRobot,
        &joint_only,
        &defaults(),
    );
    assert!(dense.feasible, "{dense}");
    Ok(())
}

struct Rng(u64);

impl Rng {
    /// Uniform in [0, 1) (xorshift64*).
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn robot(file: &str) -> Result<RuntimeRobot, Box<dyn std::error::Error>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../robots")
        .join(file);
    Ok(RuntimeRobot::from_file(&path, &LoadOptions::default())?)
}

/// The joint columns (no task) of `traj` at the 2 kHz grid times in `[from, to]` s.
fn joint_table<T: Trajectory>(traj: &T, from: f64, to: f64) -> Result<SampleTable, String> {
    let n = traj.dof();
    let rate = DEFAULT_SAMPLE_RATE;
    let times: Vec<f64> = ((from * rate).ceil() as u64..=(to * rate).floor() as u64)
        .map(|k| k as f64 / rate)
        .collect();
    let rows = times.len();
    let mut cols = [(); 4].map(|_| vec![0.0; rows * n]);
    let [q, qd, qdd, qddd] = &mut cols;
    traj.joint_states(
        &times,
        &mut traj.scratch(),
        &mut JointRows { q, qd, qdd, qddd },
    )
    .map_err(|e| e.to_string())?;
    let mut data = Vec::with_capacity(rows * (1 + 4 * n));
    for (k, t) in times.iter().enumerate() {
        data.push(*t);
        for c in &cols {
            data.extend_from_slice(&c[k * n..(k + 1) * n]);
        }
    }
    SampleTable::new(column_names(n, &[]), data).ok_or("bad table".into())
}

/// A joint-space LSwB through 10 000 random Scorbot waypoints (steps of up to 0.05 rad per
/// joint, inside the position ranges, random blends): 3967 s, 7.9 million samples at 2 kHz. At
/// t ≈ 2327.65 s a position residual sits at its Taylor bound (the jerk at its limit on both
/// sides) and the sample times' rounding, of order ε·t ≈ 5e-13 s, pushes it 1.2e-5 of the bound
/// over a tolerance that ignored t. The 20 s around it (40 000 samples, to keep the test short)
/// pass with every ratio ≤ 1 (to rounding); a 1e-7 relative error of one sample of `q`, and of
/// one of `qd`, is still found there.
#[test]
fn a_long_joint_lswb_passes_and_a_tiny_error_of_one_sample_is_still_found() -> TestResult {
    let scorbot = robot("scorbot.toml")?;
    let limits = Limits {
        cartesian: None,
        ..Limits::from_robot(&scorbot)
    };
    let ranges = [[-2.7, 2.7], [-2.2, 0.6], [-2.7, 2.7]];
    let (count, step) = (10_000, 0.05);
    let mut rng = Rng(0x1234_5678_9abc_def1);
    let mut q = [0.0, -0.8, 1.0];
    let mut waypoints = Vec::with_capacity(count);
    for i in 0..count {
        if i > 0 {
            for (q, [lo, hi]) in q.iter_mut().zip(ranges) {
                *q = (*q + step * (2.0 * rng.next() - 1.0)).clamp(lo, hi);
            }
        }
        let blend = if i == 0 || i + 1 == count {
            0.0
        } else {
            step * rng.next()
        };
        waypoints.push(LswbWaypoint::new(q.to_vec(), blend, Transition::Normal));
    }
    let traj = JointLswb::plan(&waypoints, &limits.joint)?;
    assert!(traj.duration() > 3900.0, "{}", traj.duration());
    let table = joint_table(&traj, 2317.0, 2337.0)?;
    let report = check_joints(&table, &limits, &defaults());
    assert!(report.feasible, "{report}\n{:#?}", report.violations);
    let r = report.max_ratio;
    for v in [r.joint_velocity, r.joint_acceleration, r.joint_jerk] {
        assert!(v.ok_or("no ratio")? <= 1.0 + 1e-12, "{r:?}");
    }

    // Joint 2 at a sample in a phase of constant jerk (the sampled jerk rules out a pulse
    // between samples there) with |q2| and |qd2| well away from 0.
    let j = 1;
    let k = (table.len() / 2..table.len() - 3)
        .find(|&k| {
            let jerk = |i: usize| table.get(i, table.qddd_col(j));
            (k - 2..=k + 2).all(|i| jerk(i) == jerk(k))
                && table.get(k, table.qd_col(j)).abs() > 0.05
                && table.get(k, table.q_col(j)).abs() > 0.1
        })
        .ok_or("no sample in a constant-jerk phase")?;
    for col in [table.q_col(j), table.qd_col(j)] {
        let mut nudged = table.clone();
        *nudged.get_mut(k, col) *= 1.0 + 1e-7;
        let report = check_joints(&nudged, &limits, &defaults());
        let v = report
            .worst_violation()
            .ok_or_else(|| format!("{} nudged at {k}: {report}", table.header()[col]))?;
        assert_eq!((v.kind, v.index), (ViolationKind::Consistency, k), "{v:?}");
        assert_eq!(report.violations.len(), 1, "{:#?}", report.violations);
    }
    Ok(())
}

/// Every bundled job: the streaming checker fed the samples row by row gives exactly the table
/// check's report, which is the one `plan` made, and it is feasible.
#[test]
fn streaming_check_equals_the_table_check_on_the_bundled_jobs() -> TestResult {
    let jobs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/jobs");
    for name in [
        "pick-and-place",
        "straight-line",
        "multi-waypoint",
        "scorbot-joint-ptp",
        "ur5-joint-ptp",
    ] {
        let job = Job::from_file(&jobs.join(format!("{name}.toml")))?;
        let robot = job.open_robot()?;
        job.validate(&robot)?;
        let planned = plan(&job, &robot, &PlanOptions::default())?;
        let s = planned.samples().ok_or("no samples kept")?;
        let limits = check_limits(&job, &robot);
        let table = SampleTable::from_samples(s);
        let from_table = check(&table, &robot, &limits, &defaults());
        let names: Vec<&str> = table.header()[table.task_col(0)..]
            .iter()
            .map(String::as_str)
            .collect();
        let mut checker = Checker::new(&robot, &names, &limits, &defaults());
        let mut row = Vec::with_capacity(table.width());
        for k in 0..s.len() {
            row.clear();
            row.push(s.t(k));
            for part in [s.q(k), s.qd(k), s.qdd(k), s.qddd(k), s.x(k)] {
                row.extend_from_slice(part);
            }
            checker.push(&row);
        }
        assert_eq!(checker.samples(), s.len());
        let streamed = checker.finish();
        assert_eq!(streamed, from_table, "{name}");
        // At 2 kHz every phase of these jobs spans at least five periods and every grid has
        // over 1000 rows, so the plan verified exactly the exported rows (measured: 11535,
        // 3182, 8090, 6135, 5955) and its report is this one, field by field.
        assert_eq!(planned.verified_rows, s.len(), "{name}");
        assert_eq!(planned.report, from_table, "{name}");
        assert!(planned.report.feasible, "{name}: {}", planned.report);
        assert!(streamed.feasible, "{name}: {streamed}");
    }
    Ok(())
}

/// Rows the stencils cannot use end a run: a row of the wrong width is a layout violation and a
/// NaN a non-finite one, and neither makes a consistency or continuity violation around it.
#[test]
fn bad_rows_end_a_run_without_false_alarms_around_them() -> TestResult {
    let j = 10.0;
    let profile = Phases::rest_to_rest(j);
    let limits = line_limits(j);
    let times = sample_times(profile.duration(), DEFAULT_SAMPLE_RATE)?;
    let table = profile.table(&times)?;
    let mut checker = Checker::new(&LineRobot, &["x", "y", "z"], &limits, &defaults());
    for k in 0..table.len() {
        match k {
            500 => checker.push(&table.row(k)[..5]),
            900 => {
                let mut row = table.row(k).to_vec();
                row[2] = f64::NAN;
                checker.push(&row);
            }
            _ => checker.push(table.row(k)),
        }
    }
    let report = checker.finish();
    let kinds: Vec<(ViolationKind, &str, usize)> = report
        .violations
        .iter()
        .map(|v| (v.kind, v.column.as_str(), v.index))
        .collect();
    assert_eq!(
        kinds,
        [
            (ViolationKind::Layout, "t", 500),
            (ViolationKind::NonFinite, "qd1", 900)
        ],
        "{:#?}",
        report.violations
    );
    assert_eq!(report.samples, table.len());
    Ok(())
}
