//! What `trajtui ROBOT_OR_JOB` opens: a robot file, or the robot of a job file.
//!
//! Job files (SPEC §3) are not planned yet: a `.toml` with a top-level `robot = "PATH"` key is
//! taken as a job, and the session shows its robot (the path is relative to the job file; the
//! job's `tip` key chooses the URDF tool link) with a notice that planning arrives later.

use std::path::{Path, PathBuf};

use crate::error::Failure;

/// The notice shown for a job file.
pub const JOB_NOTICE: &str = "planning in the interactive session arrives later (plan headless with `trajtui plan JOB`); showing the robot";

/// The robot file to open and how.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Target {
    /// The robot file.
    pub robot: PathBuf,
    /// URDF tool link named by the job, if any.
    pub tip: Option<String>,
    /// A message for the user, if any.
    pub notice: Option<String>,
}

/// Decide what `path` names. A file that cannot be read or is not TOML is passed on as a robot
/// file, so that the robot loader reports the problem with its line.
pub fn resolve(path: &Path) -> Result<Target, Failure> {
    let robot_file = Target {
        robot: path.to_path_buf(),
        tip: None,
        notice: None,
    };
    let is_toml = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    if !is_toml {
        return Ok(robot_file);
    }
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(robot_file);
    };
    let Ok(table) = text.parse::<toml::Table>() else {
        return Ok(robot_file);
    };
    let Some(robot) = table.get("robot") else {
        return Ok(robot_file);
    };
    let Some(robot) = robot.as_str() else {
        return Err(Failure::File(format!(
            "{}: `robot` must be the path of the robot file (relative to the job file), as a string",
            path.display()
        )));
    };
    let tip = match table.get("tip") {
        None => None,
        Some(tip) => Some(
            tip.as_str()
                .ok_or_else(|| {
                    Failure::File(format!(
                        "{}: `tip` must be a link name, as a string",
                        path.display()
                    ))
                })?
                .to_string(),
        ),
    };
    let base = path.parent().unwrap_or(Path::new(""));
    Ok(Target {
        robot: base.join(robot),
        tip,
        notice: Some(JOB_NOTICE.to_string()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(name: &str, text: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("trajtui-target-{}", std::process::id()));
        let _ = std::fs::create_dir_all(&dir);
        let path = dir.join(name);
        assert!(std::fs::write(&path, text).is_ok());
        path
    }

    #[test]
    fn a_job_names_its_robot_relative_to_itself() {
        let job = write(
            "job.toml",
            "robot = \"../scorbot.toml\"\nplanner = \"lswb\"\ntip = \"tool0\"\n",
        );
        let Ok(t) = resolve(&job) else {
            panic!("job not resolved")
        };
        assert_eq!(
            t.robot,
            job.parent()
                .map(|p| p.join("../scorbot.toml"))
                .unwrap_or_default()
        );
        assert_eq!(t.tip.as_deref(), Some("tool0"));
        assert_eq!(t.notice.as_deref(), Some(JOB_NOTICE));
    }

    #[test]
    fn robot_files_and_unreadable_files_pass_through() {
        let robot = write(
            "robot.toml",
            "name = \"r\"\n[[joints]]\ntype = \"revolute\"\n",
        );
        assert_eq!(
            resolve(&robot),
            Ok(Target {
                robot: robot.clone(),
                tip: None,
                notice: None
            })
        );
        let broken = write("broken.toml", "name = \n");
        assert!(matches!(resolve(&broken), Ok(Target { notice: None, .. })));
        let missing = Path::new("no/such/file.toml");
        assert!(matches!(resolve(missing), Ok(Target { notice: None, .. })));
        let bad = write("bad-job.toml", "robot = 3\n");
        assert!(matches!(resolve(&bad), Err(Failure::File(m)) if m.contains("`robot`")));
    }
}
