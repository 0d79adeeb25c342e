//! The planning worker (generations, cancellation, errors, progress) and the views it builds
//! (series, margins, waypoints, path-constrained curves).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use trajgen::RuntimeRobot;
use trajgen::io::job::{Job, Target};
use trajgen::plan::{Plan, PlanOptions, plan};
use trajtui::app::worker::{
    DEFAULT_POINTS, Outcome, PlanView, Worker, WorkerOptions, preview_rate,
};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn load(rel: &str) -> (Job, RuntimeRobot) {
    match Job::load(&root().join(rel)) {
        Ok(x) => x,
        Err(e) => panic!("{rel}: {e}"),
    }
}

/// The next outcome with a verdict (previews of the motion before its check are skipped).
fn outcome(worker: &mut Worker) -> Outcome {
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        match worker.wait(left) {
            Some(o) if matches!(&o.result, Ok(v) if !v.checked) => continue,
            Some(o) => return o,
            None => panic!("no outcome within 120 s"),
        }
    }
}

#[test]
fn the_motion_comes_before_its_verdict() {
    // A joint-space motion (never slowed after its check), with enough rows to verify at
    // 50 kHz that the preview is taken long before the verdict exists.
    let (job, robot) = load("robots/jobs/scorbot-joint-ptp.toml");
    let mut worker = Worker::spawn(Arc::new(robot));
    let mut long = job.clone();
    long.sample_rate = 50_000.0;
    let generation = worker.submit(long);
    let first = match worker.wait(Duration::from_secs(120)) {
        Some(o) => o,
        None => panic!("no outcome within 120 s"),
    };
    assert_eq!(first.generation, generation);
    let preview = view_of(first);
    assert!(!preview.checked && !preview.feasible && preview.margins.is_empty());
    assert_eq!(preview.series.t.len(), DEFAULT_POINTS);
    let last = view_of(outcome(&mut worker));
    assert!(last.checked && last.feasible && !last.margins.is_empty());
    assert_eq!(last.duration.to_bits(), preview.duration.to_bits());
    // The same motion (the plots of the verdict take the verified grid's samples, the
    // preview's are evenly spaced instants): the same start and end.
    let ends = |v: &PlanView| -> Vec<[(f64, f64); 2]> {
        v.series.q.iter().map(|q| [q[0], q[q.len() - 1]]).collect()
    };
    assert_eq!(ends(&last), ends(&preview));
    assert_eq!(last.events, preview.events);
}

fn view_of(outcome: Outcome) -> PlanView {
    match outcome.result {
        Ok(v) => v,
        Err(e) => panic!("generation {}: {e}", outcome.generation),
    }
}

fn planned<'k>(
    job: &Job,
    robot: &'k RuntimeRobot,
    options: &PlanOptions,
) -> Plan<'k, RuntimeRobot> {
    match plan(job, robot, options) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    }
}

/// `multi-waypoint.toml` with the Cartesian velocity limit `v` (a distinct duration per `v`).
fn multi_waypoint(v: f64) -> (Job, RuntimeRobot) {
    let (mut job, robot) = load("robots/jobs/multi-waypoint.toml");
    if let Some(c) = job.cartesian.as_mut() {
        c.velocity = Some(vec![v]);
    }
    (job, robot)
}

#[test]
fn of_five_quick_submits_only_the_last_generation_comes_back() {
    let (_, robot) = multi_waypoint(0.45);
    let mut worker = Worker::spawn(Arc::new(robot));
    let speeds = [0.45, 0.4, 0.35, 0.3, 0.25];
    let mut generations = Vec::new();
    for (k, &v) in speeds.iter().enumerate() {
        let (mut job, _) = multi_waypoint(v);
        if k < 4 {
            // Long plans (200k samples), so none of the first four can end before the next
            // submit, however the test thread is scheduled.
            job.sample_rate = 50_000.0;
        }
        generations.push(worker.submit(job));
    }
    assert_eq!(generations, [1, 2, 3, 4, 5]);
    assert_eq!(worker.generation(), 5);
    let first = outcome(&mut worker);
    assert_eq!(
        first.generation, 5,
        "only the newest generation is returned"
    );
    let view = view_of(first);
    // The view is the plan of the fifth job.
    let (job, robot) = multi_waypoint(0.25);
    let direct = planned(&job, &robot, &PlanOptions::default());
    assert!((view.duration - direct.duration).abs() < 1e-12);
    let (slowest, _) = multi_waypoint(0.45);
    let other = planned(&slowest, &robot, &PlanOptions::default());
    assert!((view.duration - other.duration).abs() > 1e-3);
    // Nothing older arrives later.
    assert!(worker.wait(Duration::from_millis(300)).is_none());
    assert!(worker.poll().is_none());
    assert!(!worker.busy());
    assert!(worker.progress().is_none());
    assert!(worker.running().is_none());
}

#[test]
fn a_newer_submit_cancels_a_long_plan() {
    let (mut circle, robot) = load("planner/benches/jobs/scorbot-circle-200.toml");
    // 200 waypoints at 10 kHz: about a third of a million rows to verify after the planning
    // stage, so a cancellation at the end of that stage saves most of the plan.
    circle.sample_rate = 10_000.0;
    let (short, _) = load("robots/jobs/scorbot-joint-ptp.toml");
    let mut worker = Worker::spawn(Arc::new(robot));
    // The robot's tapes are built by the first plan.
    worker.submit(short.clone());
    assert!(view_of(outcome(&mut worker)).feasible);
    let started = Instant::now();
    worker.submit(circle.clone());
    assert!(view_of(outcome(&mut worker)).feasible);
    let full = started.elapsed();
    // The circle again, replaced by the short job once it runs.
    let long = worker.submit(circle);
    let started = Instant::now();
    while worker.running() != Some(long) && started.elapsed() < Duration::from_secs(10) {
        std::thread::yield_now();
    }
    assert_eq!(worker.running(), Some(long));
    let submitted = Instant::now();
    let generation = worker.submit(short);
    let o = outcome(&mut worker);
    let waited = submitted.elapsed();
    assert_eq!(o.generation, generation);
    let view = view_of(o);
    assert_eq!(view.planner, "ptp");
    // The circle stops at its next cancellation point (the end of its planning stage, before
    // its verification): long before it would have ended.
    eprintln!("full plan of the circle {full:?}; the newer job's outcome after {waited:?}");
    assert!(
        waited.as_secs_f64() < 0.5 * full.as_secs_f64(),
        "the newer job waited {waited:?}, the whole circle takes {full:?}"
    );
    assert!(worker.poll().is_none());
}

#[test]
fn dropping_a_busy_worker_cancels_and_joins() {
    let (circle, robot) = load("planner/benches/jobs/scorbot-circle-200.toml");
    let mut worker = Worker::spawn(Arc::new(robot));
    let long = worker.submit(circle);
    let started = Instant::now();
    while worker.running() != Some(long) && started.elapsed() < Duration::from_secs(10) {
        std::thread::yield_now();
    }
    let dropping = Instant::now();
    drop(worker);
    eprintln!("dropped a busy worker in {:?}", dropping.elapsed());
}

#[test]
fn an_invalid_job_comes_back_as_its_error_naming_the_key() {
    let (mut job, robot) = load("robots/jobs/scorbot-joint-ptp.toml");
    let mut worker = Worker::spawn(Arc::new(robot));
    // A joint waypoint of two values for a five-joint arm: refused by the job's check.
    job.waypoints[1].target = Target::Joints(vec![0.0, 0.0]);
    let generation = worker.submit(job);
    let o = outcome(&mut worker);
    assert_eq!(o.generation, generation);
    let Err(message) = o.result else {
        panic!("an invalid job was planned")
    };
    assert!(message.contains("waypoints[1].joints"), "{message}");
    assert!(message.contains("scorbot-joint-ptp.toml:"), "{message}");

    // A target out of reach: refused by the planner, at the waypoint.
    let (mut job, _) = load("robots/jobs/pick-and-place.toml");
    job.waypoints[1].target = Target::Position([5.0, 0.0, 0.3]);
    worker.submit(job);
    let Err(message) = outcome(&mut worker).result else {
        panic!("an unreachable job was planned")
    };
    assert!(message.contains("waypoints[1]"), "{message}");
    assert!(message.contains("pick-and-place.toml:"), "{message}");
}

#[test]
fn progress_is_reported_while_busy() {
    let (circle, robot) = load("planner/benches/jobs/scorbot-circle-200.toml");
    let mut worker = Worker::spawn(Arc::new(robot));
    assert!(!worker.busy());
    assert!(worker.progress().is_none());
    worker.submit(circle);
    let mut seen = Vec::new();
    while worker.busy() {
        match worker.progress() {
            Some(p) => seen.push(p),
            // The plan may end between the two calls.
            None => assert!(!worker.busy()),
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(!seen.is_empty());
    assert!(
        seen.iter().all(|p| (0.0..=1.0).contains(&p.fraction)),
        "{seen:?}"
    );
    assert!(
        seen.iter()
            .any(|p| p.stage == trajgen::plan::Stage::Verifying),
        "{seen:?}"
    );
    assert!(view_of(outcome(&mut worker)).feasible);
    assert!(worker.progress().is_none());
}

#[test]
fn a_preview_rate_plans_below_the_job_rate_and_says_so() {
    let (job, robot) = load("robots/jobs/multi-waypoint.toml");
    // 2.5 m/s² / 25 m/s³: ramps of 0.1 s, the checker wants intervals of at most 25 ms.
    assert!((preview_rate(&job, &robot, 250.0) - 250.0).abs() < 1e-12);
    assert!((preview_rate(&job, &robot, 10.0) - 80.0).abs() < 1e-9);
    assert!((preview_rate(&job, &robot, 1e6) - job.sample_rate).abs() < 1e-12);
    let mut worker = Worker::with_options(
        Arc::new(robot),
        WorkerOptions {
            points: 300,
            preview_rate: Some(250.0),
        },
    );
    worker.submit(job.clone());
    let view = view_of(outcome(&mut worker));
    assert_eq!(view.preview, Some(250.0));
    assert!(view.feasible, "{}", view.verdict);
    assert!(view.series.len() <= 300);
    let (_, robot) = load("robots/jobs/multi-waypoint.toml");
    let direct = planned(&job, &robot, &PlanOptions::default());
    assert!((view.duration - direct.duration).abs() < 1e-9);
}

/// The series of `view` hold `len` samples each, from 0 to the duration.
fn check_series(view: &PlanView, points: usize) {
    let s = &view.series;
    assert!(!s.is_empty());
    assert!(s.len() <= points, "{} > {points}", s.len());
    assert_eq!(s.t[0], 0.0);
    assert_eq!(s.t[s.len() - 1], view.duration);
    assert!(s.t.windows(2).all(|w| w[0] < w[1]));
    let n = view.joint_names.len();
    for quantity in [&s.q, &s.qd, &s.qdd, &s.qddd] {
        assert_eq!(quantity.len(), n);
        for joint in quantity {
            assert_eq!(joint.len(), s.len());
            assert!(joint.iter().zip(&s.t).all(|(p, &t)| p.0 == t));
        }
    }
    assert_eq!(s.speed.len(), s.len());
    assert_eq!(s.xyz.len(), s.len());
    assert!(s.speed.iter().all(|p| p.1.is_finite() && p.1 >= 0.0));
    // The gaps are even: no gap more than a grid period off the mean.
    let mean = view.duration / (s.len() - 1) as f64;
    assert!(
        s.t.windows(2)
            .all(|w| (w[1] - w[0] - mean).abs() <= mean * 0.5 + 1e-3)
    );
}

/// The largest `Some` of `f` over `margins`.
fn largest(values: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    values
        .flatten()
        .fold(None, |m, v| Some(m.map_or(v, |m: f64| m.max(v))))
}

/// The margins repeat the report's maxima.
fn check_margins(view: &PlanView, plan: &Plan<'_, RuntimeRobot>) {
    let n = view.joint_names.len();
    let (joints, axes) = view.margins.split_at(n);
    let r = &plan.report.max_ratio;
    let expected = [
        (joints, 0, r.joint_velocity),
        (joints, 1, r.joint_acceleration),
        (joints, 2, r.joint_jerk),
        (axes, 0, r.cartesian_velocity),
        (axes, 1, r.cartesian_acceleration),
        (axes, 2, r.cartesian_jerk),
    ];
    for (margins, order, want) in expected {
        let got = largest(margins.iter().map(|m| m.ratio[order]));
        assert_eq!(got, want, "order {order}");
    }
    for m in &view.margins {
        assert!(!m.violated, "{m:?}");
        if let Some(b) = m.binding {
            let top = largest(m.ratio.iter().copied());
            assert_eq!(m.ratio[b], top);
            assert!(
                m.worst_time
                    .is_some_and(|t| (0.0..=view.duration).contains(&t))
            );
        }
    }
}

#[test]
fn views_of_the_bundled_jobs() {
    for (rel, waypoints) in [
        ("robots/jobs/multi-waypoint.toml", 6),
        ("robots/jobs/pick-and-place.toml", 5),
        ("robots/jobs/scorbot-joint-ptp.toml", 0),
        ("robots/jobs/scorbot-helix.toml", 0),
    ] {
        let (job, robot) = load(rel);
        let plan = planned(&job, &robot, &PlanOptions::default());
        let view = PlanView::from_plan(&plan, &job, &robot, DEFAULT_POINTS);
        check_series(&view, DEFAULT_POINTS);
        assert_eq!(
            view.series.len(),
            DEFAULT_POINTS.min(plan.sample_count),
            "{rel}"
        );
        check_margins(&view, &plan);
        assert!(view.feasible);
        assert_eq!(view.verdict, "feasible");
        assert_eq!(view.duration, plan.duration);
        assert_eq!(view.joint_limits.len(), robot_dof(&robot));
        assert_eq!(view.waypoints.len(), job.waypoints.len());
        assert_eq!(view.blends.len(), job.waypoints.len());
        if waypoints > 0 {
            assert_eq!(view.waypoints.len(), waypoints);
            // Cartesian waypoints are the tool's path: it passes the first and the last.
            let first = view.series.xyz[0];
            let last = view.series.xyz[view.series.len() - 1];
            let near = |a: [f64; 3], b: [f64; 3]| (0..3).all(|i| (a[i] - b[i]).abs() < 1e-6);
            assert!(near(first, view.waypoints[0]), "{rel}: {first:?}");
            assert!(near(last, view.waypoints[waypoints - 1]), "{rel}: {last:?}");
        }
        assert_eq!(view.events.len(), plan.events.len());
        assert_eq!(view.pcm.is_some(), plan.pcm.is_some());
    }
}

fn robot_dof(robot: &RuntimeRobot) -> usize {
    use trajgen::Kinematics;
    robot.dof()
}

#[test]
fn joint_waypoints_are_shown_through_forward_kinematics() {
    let (job, robot) = load("robots/jobs/scorbot-joint-ptp.toml");
    let plan = planned(&job, &robot, &PlanOptions::default());
    let view = PlanView::from_plan(&plan, &job, &robot, 200);
    assert_eq!(view.waypoints.len(), job.waypoints.len());
    assert!(view.waypoints.len() >= 2);
    // Joint point-to-point stops at every waypoint: the first and last tool points match.
    let s = &view.series;
    for (k, w) in [
        (0, view.waypoints[0]),
        (s.len() - 1, view.waypoints[view.waypoints.len() - 1]),
    ] {
        assert!(
            (0..3).all(|i| (s.xyz[k][i] - w[i]).abs() < 1e-9),
            "{:?} {w:?}",
            s.xyz[k]
        );
    }
}

#[test]
fn the_helix_has_its_path_speed_curves() {
    let (job, robot) = load("robots/jobs/scorbot-helix.toml");
    let plan = planned(&job, &robot, &PlanOptions::default());
    let view = PlanView::from_plan(&plan, &job, &robot, DEFAULT_POINTS);
    let Some(p) = &view.pcm else {
        panic!("no curves for a pcm plan")
    };
    let report = plan.pcm.as_ref().map(|r| r.acceleration_limited.duration);
    assert_eq!(Some(p.estimate), report);
    assert!(
        p.estimate > 4.6 && p.estimate < view.duration,
        "{} {}",
        p.estimate,
        view.duration
    );
    assert_eq!(p.s.len(), p.max_velocity.len());
    assert_eq!(p.s.len(), p.limited.len());
    assert!(p.s.len() > 100);
    for ((s, mvc), limited) in p.s.iter().zip(&p.max_velocity).zip(&p.limited) {
        assert_eq!(*s, mvc.0);
        assert_eq!(*s, limited.0);
        assert!(
            mvc.1 >= limited.1 * (1.0 - 1e-9) - 1e-12,
            "s {s}: {} < {}",
            mvc.1,
            limited.1
        );
    }
    // The motion's s(t) at the series' times: from 0 to 1, never back.
    assert_eq!(p.motion.len(), view.series.len());
    assert!(p.motion[0].0.abs() < 1e-12);
    assert!((p.motion[p.motion.len() - 1].0 - 1.0).abs() < 1e-9);
    assert!(p.motion.windows(2).all(|w| w[1].0 >= w[0].0));
    assert!(p.motion.iter().all(|m| m.1 >= -1e-12));
    // Its peak path speed is under the maximum velocity curve's peak.
    let peak = p.motion.iter().map(|m| m.1).fold(0.0f64, f64::max);
    let mvc_peak = p.max_velocity.iter().map(|m| m.1).fold(0.0f64, f64::max);
    assert!(peak > 0.0 && peak <= mvc_peak);
}

#[test]
fn a_motion_whose_samples_were_not_kept_is_sampled_for_the_view() {
    let (job, robot) = load("robots/jobs/pick-and-place.toml");
    let options = PlanOptions {
        keep_samples: 0,
        ..PlanOptions::default()
    };
    let plan = planned(&job, &robot, &options);
    assert!(plan.samples().is_none());
    let view = PlanView::from_plan(&plan, &job, &robot, 500);
    check_series(&view, 500);
    assert_eq!(view.series.len(), 500);
    // The same motion as from the kept samples, at nearby times.
    let kept = planned(&job, &robot, &PlanOptions::default());
    let other = PlanView::from_plan(&kept, &job, &robot, 500);
    assert_eq!(other.series.len(), 500);
    for k in [0, 250, 499] {
        let (a, b) = (view.series.xyz[k], other.series.xyz[k]);
        assert!(
            (0..3).all(|i| (a[i] - b[i]).abs() < 1e-3),
            "{k}: {a:?} {b:?}"
        );
    }
}

#[test]
fn the_cursor_finds_the_nearest_sample_and_describes_it() {
    let (job, robot) = load("robots/jobs/multi-waypoint.toml");
    let plan = planned(&job, &robot, &PlanOptions::default());
    let view = PlanView::from_plan(&plan, &job, &robot, 101);
    let t = &view.series.t;
    assert_eq!(view.index_at(-1.0), 0);
    assert_eq!(view.index_at(f64::NAN), 0);
    assert_eq!(view.index_at(1e9), t.len() - 1);
    for k in [0, 1, 50, t.len() - 1] {
        assert_eq!(view.index_at(t[k]), k);
    }
    let between = 0.5 * (t[10] + t[11]);
    assert!([10, 11].contains(&view.index_at(between)));
    assert_eq!(view.index_at(t[10] + 0.1 * (t[11] - t[10])), 10);
    let text = view.state_text(t[50]);
    assert!(
        text[0].starts_with(&format!("t {:.4} s", t[50])),
        "{text:?}"
    );
    // The time, the titles, their units, one row per joint, the tool point and its speed.
    assert_eq!(text.len(), 3 + view.joint_names.len() + 2, "{text:?}");
    assert!(
        text[2].ends_with("m/s³")
            && text[3..3 + view.joint_names.len()]
                .iter()
                .all(|l| !l.ends_with(" m")),
        "each unit under its column, none after a row: {text:?}"
    );
    assert!(text.iter().any(|l| l.starts_with("speed ")));
    assert_eq!(PlanView::default().state_text(1.0), ["no samples"]);
    assert_eq!(PlanView::default().index_at(1.0), 0);
}

/// Issue 18, item 7: the margins name the joints as the robot does (shortened apart, as the
/// legend and the waypoint header do), and a ratio of 0 (an axis that does not move) binds
/// nothing.
#[test]
fn margins_use_the_robots_joint_names_and_a_zero_ratio_binds_nothing() {
    use trajgen::check::{AxisReport, Peak};
    use trajtui::app::worker::Margin;
    let (job, robot) = load("robots/jobs/ur5-joint-ptp.toml");
    let p = match plan(&job, &robot, &PlanOptions::default()) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    };
    let view = PlanView::from_plan(&p, &job, &robot, 400);
    let names: Vec<&str> = view.margins.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(
        &names[..6],
        [
            "sho_pan", "sh_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"
        ]
    );
    assert_eq!(view.joint_names, names[..6]);
    let peak = |ratio: f64| Peak {
        column: "qd1".into(),
        index: 0,
        time: 0.0,
        value: 0.0,
        limit: 1.0,
        ratio,
    };
    let still = AxisReport {
        name: "q1".into(),
        velocity: Some(peak(0.0)),
        acceleration: Some(peak(1e-7)),
        jerk: None,
    };
    let m = Margin::from_axis(&still, 1e-6);
    assert_eq!(m.binding, None, "{m:?}");
    assert_eq!(m.worst_time, None);
    let moving = AxisReport {
        acceleration: Some(peak(0.5)),
        ..still
    };
    assert_eq!(Margin::from_axis(&moving, 1e-6).binding, Some(1));
}
