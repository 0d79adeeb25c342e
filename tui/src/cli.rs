//! Command-line definitions (clap derive).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use trajgen::TaskKind;

/// trajtui: time-optimal trajectory generation for industrial robots, interactive and headless.
///
/// Without a sub-command, `trajtui ROBOT_OR_JOB` opens the interactive session on a robot file
/// (DH table `.toml` or `.urdf`) or a job file. When standard output is not a terminal it prints
/// the same information once as text instead.
#[derive(Debug, Parser)]
#[command(
    name = "trajtui",
    version,
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true
)]
pub struct Cli {
    /// Robot file (DH `.toml`, `.urdf`) or job file (`.toml` with a `robot = "..."` key).
    #[arg(value_name = "ROBOT_OR_JOB", required = true)]
    pub target: Option<PathBuf>,

    /// Robot options of the interactive session.
    #[command(flatten)]
    pub robot: RobotArgs,

    /// A headless sub-command.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Headless sub-commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Evaluate the kinematics of a robot at one joint vector.
    Kin(KinArgs),
    /// Plan a job headless: sample, check, write the CSV, print the summary.
    Plan(PlanArgs),
    /// One time-optimal 1-D point-to-point profile (thesis Sec. 4.2.1).
    Ptp(PtpArgs),
    /// Check a sampled trajectory (CSV) against a robot's (or a job's) limits.
    Check(CheckArgs),
}

/// Arguments of `trajtui plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// Job file (TOML).
    #[arg(value_name = "JOB")]
    pub job: PathBuf,

    /// Write the samples to this CSV file (written atomically; events go to `FILE.events.csv`).
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Print one JSON summary object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `trajtui ptp`.
#[derive(Debug, Args)]
pub struct PtpArgs {
    /// Distance to travel (> 0).
    #[arg(value_name = "DISTANCE", allow_hyphen_values = true)]
    pub distance: f64,
    /// Velocity limit.
    #[arg(long)]
    pub vmax: f64,
    /// Acceleration limit.
    #[arg(long)]
    pub amax: f64,
    /// Jerk limit.
    #[arg(long)]
    pub jmax: f64,
    /// Begin velocity, in [0, vmax].
    #[arg(long, default_value_t = 0.0)]
    pub v0: f64,
    /// End velocity, in [0, vmax].
    #[arg(long, default_value_t = 0.0)]
    pub ve: f64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `trajtui check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Robot file (DH `.toml` or `.urdf`).
    #[arg(value_name = "ROBOT")]
    pub robot_file: PathBuf,
    /// The sampled trajectory (CSV as `trajtui plan -o` writes it).
    #[arg(value_name = "CSV")]
    pub csv: PathBuf,
    /// Check against this job's limits (its joint overrides and Cartesian limits) instead of
    /// the robot file's.
    #[arg(long, value_name = "JOB")]
    pub job: Option<PathBuf>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// How the robot file is read.
    #[command(flatten)]
    pub robot: RobotArgs,
}

/// Options that choose how a robot file is read.
#[derive(Debug, Clone, Default, Args)]
pub struct RobotArgs {
    /// URDF robots: the tool link (default: the single leaf link).
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,

    /// Override the task of the robot file (URDF default: pose for six or more joints).
    #[arg(long, value_enum)]
    pub task: Option<TaskArg>,
}

/// Arguments of `trajtui kin`.
#[derive(Debug, Args)]
pub struct KinArgs {
    /// Robot file (DH `.toml` or `.urdf`).
    #[arg(value_name = "ROBOT")]
    pub robot_file: PathBuf,

    /// Joint values, comma separated (rad for revolute, m for prismatic joints).
    #[arg(long, value_name = "q1,q2,...", allow_hyphen_values = true)]
    pub q: String,

    /// Highest derivative order: 0 value, 1 Jacobian, 2 Hessian, 3 third derivatives.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(0..=3))]
    pub order: u8,

    /// Print one JSON object instead of a text table.
    #[arg(long)]
    pub json: bool,

    /// How the robot file is read.
    #[command(flatten)]
    pub robot: RobotArgs,
}

/// The task vector on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TaskArg {
    /// Tool position [x, y, z].
    Position,
    /// Tool position and roll, pitch, yaw.
    Pose,
}

impl From<TaskArg> for TaskKind {
    fn from(task: TaskArg) -> TaskKind {
        match task {
            TaskArg::Position => TaskKind::Position,
            TaskArg::Pose => TaskKind::Pose,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn definitions_are_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn negative_joint_values_need_no_equals_sign() {
        let cli = Cli::try_parse_from(["trajtui", "kin", "r.toml", "--q", "-0.5,1", "--json"]);
        let Ok(Cli {
            command: Some(Command::Kin(kin)),
            ..
        }) = cli
        else {
            panic!("kin did not parse: {cli:?}");
        };
        assert_eq!(kin.q, "-0.5,1");
        assert!(kin.json);
        assert_eq!(kin.order, 1);
    }

    #[test]
    fn session_takes_a_path() {
        let cli = Cli::try_parse_from(["trajtui", "robots/scorbot.toml"]);
        assert!(matches!(
            cli,
            Ok(Cli {
                target: Some(_),
                command: None,
                ..
            })
        ));
        assert!(Cli::try_parse_from(["trajtui"]).is_err());
    }
}
