//! Branch selection (the start of a Cartesian motion and the branch it runs on): a job without
//! `start_joints` starts from the robot's `home`, else from a non-singular default; where the
//! branch continued from the start leaves a joint's range, the nearest branch of the first
//! waypoint that holds the whole task is taken, with a note; where none does, the error names
//! the joint, the waypoint and where.

use std::path::{Path, PathBuf};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trajgen::io::job::Job;
use trajgen::plan::{PlanErrorKind, PlanOptions, plan};

type TestResult = Result<(), Box<dyn std::error::Error>>;

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

/// A Cartesian LSwB job on `robot` through `points`, with the Table 6.2 limits and `extra`
/// lines, written to a fresh temporary file and loaded.
fn lswb_job(
    name: &str,
    robot: &str,
    extra: &str,
    points: &[[f64; 3]],
) -> Result<(Job, trajgen::RuntimeRobot), Box<dyn std::error::Error>> {
    let dir = std::env::temp_dir().join(format!("trajgen-branches-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let path = dir.join(format!("{name}.toml"));
    let mut text = format!(
        "robot = '{}'\nplanner = \"lswb\"\n{extra}\n[limits.cartesian]\nvelocity = 0.37\n\
         acceleration = 0.89\njerk = 4.45\n",
        robots().join(robot).display()
    );
    for (k, p) in points.iter().enumerate() {
        let blend = if k == 0 || k + 1 == points.len() {
            0.0
        } else {
            0.02
        };
        text.push_str(&format!(
            "[[waypoints]]\nposition = [{}, {}, {}]\nblend = {blend}\n",
            p[0], p[1], p[2]
        ));
    }
    std::fs::write(&path, text)?;
    Ok(Job::load(&path)?)
}

/// Random Scorbot LSwB jobs inside the workspace, without `start_joints`: from the robot
/// file's `home` (scorbot.toml) and from the default start (scorbot.urdf has no home; every
/// joint at 0 is the elbow singularity, which the default avoids) every one plans and holds
/// its limits. (With every joint at 0 as the start, these jobs used to fail.)
#[test]
fn random_jobs_plan_without_start_joints() -> TestResult {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    for trial in 0..12 {
        let points: Vec<[f64; 3]> = (0..3)
            .map(|_| {
                let (r, a, z) = (
                    rng.random_range(0.3..0.5),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(0.25..0.55),
                );
                [r * f64::cos(a), r * f64::sin(a), z]
            })
            .collect();
        for robot in ["scorbot.toml", "scorbot.urdf"] {
            let (job, kin) = lswb_job(&format!("random-{trial}"), robot, "", &points)?;
            let p = match plan(&job, &kin, &PlanOptions::default()) {
                Ok(p) => p,
                Err(e) => panic!("{robot}, trial {trial} {points:?}: {e}"),
            };
            assert!(
                p.report.feasible,
                "{robot}, trial {trial} {points:?}: {}",
                p.report
            );
        }
    }
    Ok(())
}

/// A start on the elbow-down side whose continued branch would drive the shoulder past its
/// range (q2 at 0.80 against 0.6) at the first waypoint: the plan runs on the nearest branch of
/// that waypoint that holds the whole task, says so, and holds every limit.
#[test]
fn a_branch_that_leaves_a_joint_range_gives_way_to_the_nearest_that_holds() -> TestResult {
    let (job, robot) = lswb_job(
        "switch",
        "scorbot.toml",
        "start_joints = [-0.665, 0.067, -0.32]",
        &[[-0.2391, -0.4303, 0.2357], [-0.3074, 0.2714, 0.3158]],
    )?;
    let p = plan(&job, &robot, &PlanOptions::default())?;
    eprintln!("{:?}", p.notes);
    assert!(p.report.feasible, "{}", p.report);
    let note = p
        .notes
        .iter()
        .find(|n| n.starts_with("the branch continued from the start configuration"))
        .ok_or_else(|| format!("no branch note: {:?}", p.notes))?;
    assert!(note.contains("joint 2 outside its limits"), "{note}");
    assert!(note.contains("of waypoints[0]"), "{note}");
    let samples = p.samples().ok_or("samples")?;
    let q0 = samples.q(0);
    assert!(q0[1] <= 0.6 && q0[1] >= -2.2, "{q0:?}");
    Ok(())
}

/// No branch holds the task (a point high over the base needs the shoulder past −2.2 rad on
/// every branch): the error names the joint, the waypoint's key and line.
#[test]
fn no_branch_that_holds_is_an_error_naming_joint_and_waypoint() -> TestResult {
    let (job, robot) = lswb_job(
        "none",
        "scorbot.toml",
        "",
        &[[0.05, 0.05, 0.75], [0.0, 0.45, 0.3]],
    )?;
    let e = match plan(&job, &robot, &PlanOptions::default()) {
        Err(e) => e,
        Ok(p) => panic!("planned {:.3} s: {}", p.duration, p.report),
    };
    eprintln!("{e}");
    assert_eq!(e.kind, PlanErrorKind::JointRange, "{e}");
    assert_eq!(e.key, "waypoints[0].position", "{e}");
    assert!(e.line.is_some(), "{e}");
    assert!(e.message.contains("joint 2 outside its limits"), "{e}");
    assert!(e.message.contains("path parameter s = 0"), "{e}");
    Ok(())
}
