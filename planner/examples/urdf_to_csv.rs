//! A URDF read at run time, a joint-space point-to-point job built in code, its samples written
//! to CSV and the CSV checked independently against the job's limits.
//!
//! ```sh
//! cargo run --release -p trajgen --example urdf_to_csv -- [OUTPUT.csv]
//! ```
//!
//! Reads `robots/ur5.urdf` (tool link `tool0`), plans a move through three joint waypoints,
//! writes the samples to `OUTPUT.csv` (default: `trajgen-ur5-ptp.csv` in the temporary
//! folder), reads the file back and prints the checker's verdict; exits with an error if the
//! plan or the file is infeasible.

use std::error::Error;
use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};

use trajgen::check::{CheckOptions, check};
use trajgen::io::csv::{CsvWriter, read_csv};
use trajgen::io::job::{Job, JointLimitOverrides, PlannerKind, Space, Waypoint};
use trajgen::plan::{PlanOptions, check_limits};
use trajgen::{Kinematics, LoadOptions, RuntimeRobot};

/// The robot file, found from this crate's folder so the example runs from any directory.
const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/ur5.urdf");

fn main() -> Result<(), Box<dyn Error>> {
    let output = std::env::args_os().nth(1).map_or_else(
        || std::env::temp_dir().join("trajgen-ur5-ptp.csv"),
        PathBuf::from,
    );

    // Read at run time: the kinematics is evaluated from a tape built when the file is opened.
    let robot = RuntimeRobot::from_file(
        Path::new(URDF),
        &LoadOptions {
            tip: Some("tool0".into()),
            task: None,
        },
    )?;

    // The URDF gives velocity limits only; acceleration and jerk, for every joint, come here.
    let job = Job::builder(PlannerKind::Ptp)
        .space(Space::Joint)
        .joint_limits(JointLimitOverrides {
            velocity: None,
            acceleration: Some(vec![5.0]),
            jerk: Some(vec![50.0]),
        })
        .waypoint(Waypoint::joints([
            0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0,
        ]))
        .waypoint(Waypoint::joints([0.8, -1.2, 1.2, -1.6, -FRAC_PI_2, 0.5]))
        .waypoint(Waypoint::joints([-0.5, -1.8, 1.9, -1.7, -FRAC_PI_2, -0.3]))
        .build()?;
    job.validate(&robot)?;

    let planned = trajgen::plan(&job, &robot, &PlanOptions::default())?;
    println!(
        "robot: {} ({} joints), duration {:.4} s, {} samples",
        robot.name(),
        robot.dof(),
        planned.duration,
        planned.sample_count
    );
    println!("plan check: {}", planned.report);
    if !planned.report.feasible {
        return Err("the plan is infeasible".into());
    }

    // Stream the samples into a temporary file next to the target, renamed over it at the end.
    let mut writer = CsvWriter::for_samples(&output, robot.dof(), robot.task())?;
    planned.for_each_block(|block| writer.write_samples(block).map_err(Box::<dyn Error>::from))?;
    let rows = writer.rows();
    writer.commit()?;
    println!("wrote {rows} samples to {}", output.display());

    // The file alone, judged against the job's limits by the independent checker (the task
    // quantities from its joint columns through the robot's kinematics).
    let table = read_csv(&output)?;
    let report = check(
        &table,
        &robot,
        &check_limits(&job, &robot),
        &CheckOptions::default(),
    );
    println!("csv check: {report}");
    if !report.feasible {
        return Err(format!("{}: infeasible", output.display()).into());
    }
    Ok(())
}
