//! The pick and place of the thesis (Table 6.4) on the Scorbot ER VII, as a Rust program: the
//! robot compiled in with `robot!`, a Cartesian LSwB job built in code, planned and verified.
//!
//! ```sh
//! cargo run --release -p trajgen --example scorbot_lswb
//! ```
//!
//! Prints the duration, the verdict of the independent check and the planner's notes; exits
//! with an error if the plan is infeasible.

use std::error::Error;

use trajgen::io::job::{CartesianLimits, Job, PlannerKind, Waypoint};
use trajgen::plan::PlanOptions;

// The robot file is read at compile time, relative to this crate's manifest (`planner/`).
trajgen::robot!(struct Scorbot from "../robots/scorbot.toml");

fn main() -> Result<(), Box<dyn Error>> {
    // Table 6.4: pick, up to shoulder height, round the back of the base, down to place; the
    // three points in between blended within 0.1 m. Process limits of Table 6.2, per axis.
    let job = Job::builder(PlannerKind::Lswb)
        .cartesian_limits(CartesianLimits {
            velocity: Some(vec![0.37]),
            acceleration: Some(vec![0.89]),
            jerk: Some(vec![4.45]),
            norm: false,
        })
        // Elbow up, near the pick location: inverse kinematics continues this branch.
        .start_joints([-2.0, -0.6, 1.2])
        .waypoint(Waypoint::position([-0.20, -0.40, 0.15]))
        .waypoint(Waypoint::position([-0.20, -0.40, 0.3585]).blend(0.1))
        .waypoint(Waypoint::position([-0.25, 0.0, 0.3585]).blend(0.1))
        .waypoint(Waypoint::position([0.05, 0.50, 0.3585]).blend(0.1))
        .waypoint(Waypoint::position([0.05, 0.50, 0.15]))
        .build()?;
    job.validate(&Scorbot)?;

    let planned = trajgen::plan(&job, &Scorbot, &PlanOptions::default())?;
    println!("robot: {} ({} joints)", Scorbot::NAME, Scorbot::DOF);
    println!(
        "duration: {:.4} s (thesis: 5.8325 s), {} samples at {} Hz, planned in {:.0} ms",
        planned.duration, planned.sample_count, planned.sample_rate, planned.compute_ms
    );
    println!("check: {}", planned.report);
    for note in &planned.notes {
        println!("note: {note}");
    }
    if !planned.report.feasible {
        return Err("the plan is infeasible".into());
    }
    Ok(())
}
