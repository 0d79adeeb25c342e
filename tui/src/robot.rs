//! Opening robot files and reading joint vectors from the command line.

use std::path::Path;

use trajgen::kinematics::description::Joint;
use trajgen::{Kinematics, LoadOptions, RuntimeRobot};

use crate::cli::RobotArgs;
use crate::error::Failure;

/// Whether `path` names a DH table (a `.toml` robot file), which has no links to choose a tip from.
fn is_dh_table(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
}

/// Open a robot file with the options of the command line.
///
/// `--tip` on a DH table is a usage error (it has no links); every problem of the file itself
/// is a file error carrying the loader's `file:line: message`.
pub fn load(path: &Path, args: &RobotArgs) -> Result<RuntimeRobot, Failure> {
    if let Some(tip) = &args.tip
        && is_dh_table(path)
    {
        return Err(Failure::Usage(format!(
            "--tip {tip}: {} is a DH table, which has no links; --tip names the tool link of a URDF robot",
            path.display()
        )));
    }
    let options = LoadOptions {
        tip: args.tip.clone(),
        task: args.task.map(Into::into),
    };
    RuntimeRobot::from_file(path, &options).map_err(|e| Failure::File(e.to_string()))
}

/// The joints of a robot as read from its file.
pub fn joints(robot: &RuntimeRobot) -> &[Joint] {
    &robot.description().joints
}

/// Parse `--q`: one finite number per joint, comma separated.
pub fn parse_q(text: &str, robot: &RuntimeRobot) -> Result<Vec<f64>, Failure> {
    let mut q = Vec::new();
    for (i, item) in text.split(',').enumerate() {
        let item = item.trim();
        let value = item
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                let what = if item.is_empty() {
                    "empty".to_string()
                } else {
                    format!("`{item}`: not a finite number")
                };
                Failure::Usage(format!(
                    "--q item {} is {what} (expected numbers separated by commas)",
                    i + 1
                ))
            })?;
        q.push(value);
    }
    let names: Vec<&str> = joints(robot).iter().map(|j| j.name.as_str()).collect();
    if q.len() != robot.dof() {
        return Err(Failure::Usage(format!(
            "--q has {} value{}, but {} has {} joint{}: {} (expected {} values)",
            q.len(),
            if q.len() == 1 { "" } else { "s" },
            robot.name(),
            robot.dof(),
            if robot.dof() == 1 { "" } else { "s" },
            names.join(", "),
            robot.dof()
        )));
    }
    Ok(q)
}
