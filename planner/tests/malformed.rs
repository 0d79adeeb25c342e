//! Malformed jobs handed to `plan` directly (issue 20, item 1): a job built in code, or one
//! whose public fields were changed after its checks, is refused with an error at its key —
//! never a panic, never a plan.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use proptest::prelude::*;
use trajgen::RuntimeRobot;
use trajgen::io::job::{Job, Target};
use trajgen::plan::{PlanError, PlanOptions, plan};

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

fn load(job: &str) -> (Job, RuntimeRobot) {
    match Job::load(&robots().join("jobs").join(job)) {
        Ok(pair) => pair,
        Err(e) => panic!("{e}"),
    }
}

/// Plan, turning a panic into a test failure that names it.
fn plan_no_panic(job: &Job, robot: &RuntimeRobot) -> Result<(), PlanError> {
    match catch_unwind(AssertUnwindSafe(|| {
        plan(job, robot, &PlanOptions::default())
    })) {
        Ok(r) => r.map(|_| ()),
        Err(p) => {
            let what = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            panic!("plan panicked: {what}")
        }
    }
}

/// The two cases of the issue: three joint values per waypoint on the six-joint UR5 (it
/// panicked in `ptp/joint.rs`), and a NaN blend set on a checked job's public field (it
/// planned).
#[test]
fn fields_changed_after_the_checks_are_refused_at_their_key() {
    let (mut job, robot) = load("ur5-joint-ptp.toml");
    job.waypoints[1].target = Target::Joints(vec![0.1, 0.2, 0.3]);
    let e = plan_no_panic(&job, &robot).err();
    assert_eq!(
        e.as_ref().map(|e| e.key.as_str()),
        Some("waypoints[1].joints"),
        "{e:?}"
    );
    let (mut job, robot) = load("multi-waypoint.toml");
    job.waypoints[1].blend = f64::NAN;
    let e = plan_no_panic(&job, &robot).err();
    assert_eq!(
        e.as_ref().map(|e| e.key.as_str()),
        Some("waypoints[1].blend"),
        "{e:?}"
    );
}

/// A value a job field may be set to by a library user.
fn bad_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(-1.0),
        Just(0.0),
        Just(1e300),
        Just(-1e-300),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Any one field of a bundled job set to a bad value, or a waypoint given the wrong
    /// number of joints: `plan` returns (an error, or a plan the checker accepted), never panics.
    #[test]
    fn no_field_a_user_sets_makes_plan_panic(
        which in 0usize..9,
        field in 0usize..8,
        value in bad_value(),
        joints in 0usize..9,
    ) {
        let jobs = [
            "multi-waypoint.toml", "pick-and-place.toml", "scorbot-helix.toml",
            "scorbot-joint-ptp.toml", "scorbot-line-pcm.toml", "straight-line.toml",
            "ur5-joint-ptp.toml", "ur5-pose-line.toml", "xy-stage-spiral.toml",
        ];
        let (mut job, robot) = load(jobs[which]);
        let last = job.waypoints.len().saturating_sub(1);
        match field {
            0 => job.sample_rate = value,
            1 => if let Some(w) = job.waypoints.get_mut(last) { w.blend = value },
            2 => job.joint.velocity = Some(vec![value]),
            3 => job.joint.jerk = Some(vec![value; joints]),
            4 => if let Some(c) = job.cartesian.as_mut() { c.acceleration = Some(vec![value]) },
            5 => job.start_joints = Some(vec![value; joints]),
            6 => if let Some(w) = job.waypoints.first_mut() {
                w.target = Target::Joints(vec![value; joints]);
            },
            _ => if let Some(w) = job.waypoints.get_mut(last) { w.rpy = Some([value, 0.0, value]) },
        }
        // An error, or a plan (the value was harmless: a blend of 0, a rate the checks
        // took); a panic fails the test inside.
        let _ = plan_no_panic(&job, &robot);
    }
}
