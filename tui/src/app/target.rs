//! What `trajtui ROBOT_OR_JOB` opens: a robot file, or the robot of a job file.
//!
//! A `.toml` with a top-level `robot = "PATH"` key is taken as a job (SPEC §3). It is read and
//! checked against its robot like `trajtui plan` does ([`Job::load`]): a job with any problem is
//! refused with its `file:line: key: message` (exit code 1). The session opens the job on its
//! robot (the path relative to the job file; the job's `tip` chooses the URDF tool link). A
//! robot file opens its `default_job` if it names one, else a small generated job.

use std::path::{Path, PathBuf};

use trajgen::io::job::Job;

use crate::error::Failure;

/// The robot file to open and how.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Target {
    /// The robot file.
    pub robot: PathBuf,
    /// URDF tool link named by the job, if any.
    pub tip: Option<String>,
    /// The job file to open, if a job was given.
    pub job: Option<PathBuf>,
    /// A message for the user, if any.
    pub notice: Option<String>,
}

/// Decide what `path` names. A file that cannot be read or is not TOML is passed on as a robot
/// file, so that the robot loader reports the problem with its line; a job is validated.
pub fn resolve(path: &Path) -> Result<Target, Failure> {
    let robot_file = Target {
        robot: path.to_path_buf(),
        tip: None,
        job: None,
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
    if !table.contains_key("robot") {
        return Ok(robot_file);
    }
    let (job, _) = Job::load(path).map_err(|e| Failure::File(e.to_string()))?;
    let robot = job
        .robot
        .ok_or_else(|| Failure::File(format!("{}: the job names no robot file", path.display())))?;
    Ok(Target {
        robot,
        tip: job.tip,
        job: Some(path.to_path_buf()),
        notice: None,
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

    fn robots() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
    }

    #[test]
    fn a_job_names_its_robot_relative_to_itself() {
        let job = robots().join("jobs/ur5-joint-ptp.toml");
        let Ok(t) = resolve(&job) else {
            panic!("job not resolved")
        };
        assert_eq!(
            t.robot,
            job.parent()
                .map(|p| p.join("../ur5.urdf"))
                .unwrap_or_default()
        );
        assert_eq!(t.tip.as_deref(), Some("tool0"));
        assert_eq!(t.job.as_deref(), Some(job.as_path()));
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
                job: None,
                notice: None
            })
        );
        let broken = write("broken.toml", "name = \n");
        assert!(matches!(resolve(&broken), Ok(Target { notice: None, .. })));
        let missing = Path::new("no/such/file.toml");
        assert!(matches!(resolve(missing), Ok(Target { notice: None, .. })));
        let bad = write("bad-job.toml", "robot = 3\n");
        assert!(
            matches!(resolve(&bad), Err(Failure::File(m)) if m.contains("bad-job.toml:1: robot: expected a string"))
        );
    }

    #[test]
    fn a_job_is_validated_before_its_robot_is_shown() {
        let scorbot = robots().join("scorbot.toml");
        let body =
            |rest: &str| format!("robot = {:?}\nplanner = \"ptp\"\n{rest}", scorbot.display());
        // No waypoints, a key with a typo, a joint target outside the robot's limits.
        for (name, text, words) in [
            (
                "no-waypoints.toml",
                body(""),
                "waypoints: planner = \"ptp\" needs at least 2",
            ),
            (
                "typo.toml",
                body("sample_rat = 100\n"),
                "typo.toml:3: sample_rat: unknown field `sample_rat`",
            ),
            (
                "outside.toml",
                body(
                    "space = \"joint\"\n[[waypoints]]\njoints = [0.0, 0.0, 0.0]\n\
                     [[waypoints]]\njoints = [0.0, 1.0, 0.0]\n",
                ),
                "outside.toml:7: waypoints[1].joints: joint 2 value 1 is outside",
            ),
        ] {
            let job = write(name, &text);
            match resolve(&job) {
                Err(Failure::File(m)) => assert!(m.contains(words), "{name}: {m}"),
                other => panic!("{name}: {other:?}"),
            }
        }
    }
}
