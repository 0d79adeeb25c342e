//! Joint-space point-to-point jobs end to end: synchronised moves, sampling, the independent
//! check, CSV round trip and event times.

use std::path::{Path, PathBuf};

use trajgen::Kinematics;
use trajgen::check::{CheckOptions, check};
use trajgen::io::csv::{read_csv, write_csv_file};
use trajgen::io::job::Job;
use trajgen::plan::{PlanOptions, check_limits, plan};
use trajgen::ptp::{JointMove, PtpLimits, PtpProblem, time_optimal};
use trajgen::trajectory::{JointState, Trajectory};

fn job_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../robots/jobs")
        .join(name)
}

#[test]
fn slowest_joint_sets_the_duration_and_others_stay_within_their_limits()
-> Result<(), Box<dyn std::error::Error>> {
    let limits = [
        PtpLimits::new(1.0, 2.0, 10.0),
        PtpLimits::new(3.0, 5.0, 50.0),
        PtpLimits::new(0.5, 1.0, 5.0),
    ];
    let (start, goal) = ([0.0, 1.0, -0.2], [1.5, -2.0, -0.2]);
    let m = JointMove::new(&start, &goal, &limits)?;
    let expected = [0usize, 1]
        .iter()
        .map(|&j| {
            time_optimal(&PtpProblem::new(
                (goal[j] - start[j]).abs(),
                0.0,
                0.0,
                limits[j],
            ))
            .map(|p| p.duration())
        })
        .collect::<Result<Vec<f64>, _>>()?;
    assert_eq!(m.duration(), expected[0].max(expected[1]));
    assert_eq!(m.scale(2), 0.0, "a joint that does not move");
    let path = trajgen::ptp::JointPath::through(&[start.to_vec(), goal.to_vec()], &limits)?;
    let mut s = JointState::new(3);
    let n = 4000;
    for k in 0..=n {
        let t = path.duration() * k as f64 / n as f64;
        path.state(t, &mut s)?;
        for (j, l) in limits.iter().enumerate() {
            assert!(
                s.qd[j].abs() <= l.vmax * (1.0 + 1e-9),
                "joint {j} velocity at {t}"
            );
            assert!(
                s.qdd[j].abs() <= l.amax * (1.0 + 1e-9),
                "joint {j} acceleration at {t}"
            );
            assert!(
                s.qddd[j].abs() <= l.jmax * (1.0 + 1e-9),
                "joint {j} jerk at {t}"
            );
        }
    }
    path.state(path.duration(), &mut s)?;
    assert_eq!(s.q, goal.to_vec());
    assert!(s.qd.iter().chain(&s.qdd).all(|&x| x.abs() < 1e-12));
    Ok(())
}

#[test]
fn ur5_joint_job_is_feasible_and_its_csv_passes_the_check() -> Result<(), Box<dyn std::error::Error>>
{
    let (job, robot) = Job::load(&job_path("ur5-joint-ptp.toml"))?;
    job.validate(&robot)?;
    let plan = plan(&job, &robot, &PlanOptions::default())?;
    assert!(plan.report.feasible, "{}", plan.report);
    let r = &plan.report.max_ratio;
    for ratio in [r.joint_velocity, r.joint_acceleration, r.joint_jerk]
        .into_iter()
        .flatten()
    {
        assert!(ratio <= 1.0 + 1e-9, "ratio {ratio}");
    }
    // The slowest joint of every move reaches its velocity or acceleration limit on the
    // samples of that move: the move is time-optimal.
    let traj = trajgen::plan::joint_path(&job, &robot)?;
    let samples = plan.samples().ok_or("no samples kept")?;
    let limits = check_limits(&job, &robot);
    let mut starts = vec![0.0];
    for m in traj.moves() {
        starts.push(starts[starts.len() - 1] + m.duration());
    }
    assert_eq!(traj.moves().len(), 3);
    // README and docs/benchmarks.md: "2.977 s, 5,955 samples at 2 kHz".
    assert_eq!(
        format!("{:.3}", plan.duration),
        "2.977",
        "{} s",
        plan.duration
    );
    assert_eq!(samples.len(), 5955);
    for (m, w) in starts.windows(2).enumerate() {
        let mut best = 0.0f64;
        for k in (0..samples.len()).filter(|&k| samples.t(k) >= w[0] && samples.t(k) <= w[1]) {
            for (j, l) in limits.joint.iter().enumerate() {
                let (v, a) = (
                    l.velocity.ok_or("no velocity limit")?,
                    l.acceleration.ok_or("no acceleration limit")?,
                );
                best = best
                    .max((samples.qd(k)[j] / v).abs())
                    .max((samples.qdd(k)[j] / a).abs());
            }
        }
        eprintln!("move {m}: highest velocity or acceleration ratio {best}");
        assert!(
            best >= 1.0 - 1e-6,
            "move {m}: no joint reaches a limit ({best})"
        );
    }
    let dir = std::env::temp_dir().join(format!("trajgen-plan-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let file = dir.join("ur5.csv");
    write_csv_file(plan.samples().ok_or("no samples kept")?, &file)?;
    let table = read_csv(&file)?;
    let again = check(
        &table,
        &robot,
        &check_limits(&job, &robot),
        &CheckOptions::default(),
    );
    std::fs::remove_dir_all(&dir)?;
    assert!(again.feasible, "{again}");
    assert_eq!(again.max_ratio, plan.report.max_ratio);
    // Events: half-way through segment 1 (by time) and arrival at waypoint 3 (the end of the
    // second move), each on the first sample at or after its time.
    assert_eq!(plan.events.len(), 2);
    let times = samples.times();
    for (name, want) in [("approach", 0.5 * starts[1]), ("gripper_close", starts[2])] {
        let e = plan
            .events
            .iter()
            .find(|e| e.name == name)
            .ok_or_else(|| format!("no event {name}"))?;
        assert!(
            (e.time - want).abs() <= 1e-12,
            "{name} at {} s, want {want} s",
            e.time
        );
        assert!(
            times[e.sample] >= e.time - 1e-12 && (e.sample == 0 || times[e.sample - 1] < e.time),
            "{name}: sample {}",
            e.sample
        );
    }
    assert_eq!(robot.dof(), 6);
    Ok(())
}

/// The phase-walking batch evaluation of a joint path equals per-time evaluation bit for
/// bit: on the 2 kHz grid, on a grid reaching past both ends, on times that go back (the
/// per-time fallback) and with a NaN.
#[test]
fn batch_joint_states_equal_per_time_evaluation() -> Result<(), Box<dyn std::error::Error>> {
    use trajgen::trajectory::JointRows;
    let (job, robot) = Job::load(&job_path("ur5-joint-ptp.toml"))?;
    let traj = trajgen::plan::joint_path(&job, &robot)?;
    let n = traj.dof();
    let mut grid = trajgen::trajectory::sample_times(traj.duration(), 2000.0)?;
    let mut wide: Vec<f64> = (-50..=6100).map(|k| f64::from(k) * 5e-4).collect();
    wide.extend(traj.moves().iter().scan(0.0, |t, m| {
        *t += m.duration();
        Some(*t)
    }));
    wide.sort_by(f64::total_cmp);
    let back = vec![1.0, 0.5, 2.5, 0.1, 3.0, -1.0];
    let nan = vec![0.2, f64::NAN, 0.4];
    grid.push(traj.duration());
    for times in [grid, wide, back, nan] {
        let len = times.len() * n;
        let (mut q, mut qd, mut qdd, mut qddd) = (
            vec![0.0; len],
            vec![0.0; len],
            vec![0.0; len],
            vec![0.0; len],
        );
        traj.joint_states(
            &times,
            &mut (),
            &mut JointRows {
                q: &mut q,
                qd: &mut qd,
                qdd: &mut qdd,
                qddd: &mut qddd,
            },
        )?;
        let mut js = JointState::new(n);
        for (k, &t) in times.iter().enumerate() {
            traj.state(t, &mut js)?;
            let r = k * n..(k + 1) * n;
            for (batch, single) in [
                (&q, &js.q),
                (&qd, &js.qd),
                (&qdd, &js.qdd),
                (&qddd, &js.qddd),
            ] {
                let same = batch[r.clone()]
                    .iter()
                    .zip(single.iter())
                    .all(|(a, b)| a.to_bits() == b.to_bits());
                assert!(same, "t = {t}: {:?} vs {:?}", &batch[r.clone()], single);
            }
        }
    }
    Ok(())
}

/// The preview callback sees every bundled job's motion once, before its verification: at the
/// instants asked for, equal to the verified motion there when the verification changed
/// nothing, with the same events; its planning time is part of the plan's.
#[test]
fn the_preview_is_the_motion_before_its_verdict() -> Result<(), Box<dyn std::error::Error>> {
    use std::sync::{Arc, Mutex};
    use trajgen::plan::Preview;
    use trajgen::trajectory::sample_at;
    let mut unchanged = 0;
    for name in [
        "multi-waypoint.toml",
        "pick-and-place.toml",
        "scorbot-joint-ptp.toml",
        "straight-line.toml",
        "scorbot-helix.toml",
        "ur5-pose-line.toml",
    ] {
        let (job, robot) = Job::load(&job_path(name))?;
        let seen: Arc<Mutex<Vec<Preview>>> = Arc::default();
        let sink = seen.clone();
        let options = PlanOptions {
            preview: Some(Arc::new(move |p| {
                if let Ok(mut v) = sink.lock() {
                    v.push(p);
                }
            })),
            preview_points: 300,
            ..PlanOptions::default()
        };
        let planned = plan(&job, &robot, &options)?;
        let previews = seen.lock().map_err(|e| e.to_string())?;
        assert_eq!(previews.len(), 1, "{name}: one preview");
        let p = &previews[0];
        assert_eq!(p.planner, planned.planner);
        assert_eq!(p.samples.len(), 300, "{name}");
        assert_eq!(p.samples.t(0), 0.0);
        assert_eq!(p.samples.t(299), p.duration);
        assert!(p.planning_ms <= planned.timings.planning_ms, "{name}");
        assert!(planned.report.feasible, "{name}");
        if p.duration.to_bits() == planned.duration.to_bits() {
            let again = sample_at(&planned.motion, &robot, p.samples.times().to_vec())?;
            assert_eq!(
                again, p.samples,
                "{name}: the preview is the motion verified"
            );
            let times = |e: &[trajgen::plan::EventTime]| -> Vec<(String, f64)> {
                e.iter().map(|e| (e.name.clone(), e.time)).collect()
            };
            assert_eq!(times(&p.events), times(&planned.events), "{name}");
            unchanged += 1;
        }
    }
    assert!(
        unchanged >= 5,
        "{unchanged} motions the verification left as they were"
    );
    Ok(())
}
