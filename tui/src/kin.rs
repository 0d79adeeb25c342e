//! `trajtui kin`: evaluate the kinematics of a robot at one joint vector.

use std::io::Write;

use serde::Serialize;
use trajgen::{Kinematics, RuntimeRobot};

use crate::cli::KinArgs;
use crate::error::{Failure, written};
use crate::eval::Evaluation;
use crate::robot;
use crate::text;

/// The JSON object `trajtui kin --json` prints.
#[derive(Debug, Serialize)]
struct KinOutput<'a> {
    name: &'a str,
    dof: usize,
    task: &'static str,
    order: usize,
    q: &'a [f64],
    #[serde(flatten)]
    evaluation: &'a Evaluation,
}

/// Run `trajtui kin`, writing to `out`.
pub fn run(args: &KinArgs, out: &mut impl Write) -> Result<(), Failure> {
    let robot = robot::load(&args.robot_file, &args.robot)?;
    let q = robot::parse_q(&args.q, &robot)?;
    let order = usize::from(args.order);
    let evaluation = Evaluation::new(&robot, &q, order);
    if args.json {
        let output = KinOutput {
            name: robot.name(),
            dof: robot.dof(),
            task: robot.task().as_str(),
            order,
            q: &q,
            evaluation: &evaluation,
        };
        let json = serde_json::to_string(&output)
            .map_err(|e| Failure::File(format!("cannot write JSON: {e}")))?;
        written(writeln!(out, "{json}").and_then(|()| out.flush()))?;
    } else {
        let text = report(&robot, &q, order, &evaluation);
        written(out.write_all(text.as_bytes()).and_then(|()| out.flush()))?;
    }
    Ok(())
}

/// The readable text table of `trajtui kin` without `--json`.
pub fn report(robot: &RuntimeRobot, q: &[f64], order: usize, e: &Evaluation) -> String {
    let m = robot.task().dim();
    let joints: Vec<String> = robot::joints(robot)
        .iter()
        .map(|j| j.name.clone())
        .collect();
    let task = text::task_labels(m);
    let mut s = format!(
        "{} — {} joints, {} task, derivatives up to order {order}\n\n",
        robot.name(),
        robot.dof(),
        robot.task().as_str()
    );
    s += &text::matrix("joint values", &joints, &["q".to_string()], &[q.to_vec()]);
    s += &format!("\nposition    {}\n", text::row(&e.position));
    s += &format!("rpy         {}\n", text::row(&e.rpy));
    s += &format!("task value  {}\n\n", text::row(&e.task_value));
    let axes = ["x", "y", "z"].map(String::from);
    let rotation: Vec<Vec<f64>> = e.rotation.iter().map(|r| r.to_vec()).collect();
    s += &text::matrix(
        "rotation (rows; columns are the tool axes)",
        &axes,
        &axes,
        &rotation,
    );
    if let Some(j) = &e.jacobian {
        s += &format!(
            "\n{}",
            text::matrix(
                &format!("jacobian ({m}×{})", robot.dof()),
                &joints,
                &task,
                j
            )
        );
        if let Some(sigma) = e.min_singular_value() {
            s += &format!("  smallest singular value {}\n", text::general(sigma));
        }
    }
    s += &format!(
        "\n{}",
        text::matrix(
            &format!("geometric jacobian (6×{})", robot.dof()),
            &joints,
            &text::twist_labels(),
            &e.geometric_jacobian
        )
    );
    if let Some(h) = &e.hessian {
        for (label, rows) in task.iter().zip(h) {
            s += &format!(
                "\n{}",
                text::matrix(&format!("hessian of {label}"), &joints, &joints, rows)
            );
        }
    }
    if let Some(t) = &e.third {
        for (label, blocks) in task.iter().zip(t) {
            for (name, rows) in joints.iter().zip(blocks) {
                s += &format!(
                    "\n{}",
                    text::matrix(
                        &format!("third derivative of {label}, first index {name}"),
                        &joints,
                        &joints,
                        rows
                    )
                );
            }
        }
    }
    s
}
