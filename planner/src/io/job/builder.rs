//! [`JobBuilder`]: a [`Job`] built in code, checked like a job file.

use std::collections::BTreeMap;
use std::path::PathBuf;

use super::{
    CartesianLimits, Job, JobError, JointLimitOverrides, PathSpec, PcmOptions, PlannerKind, Space,
    Waypoint,
};

/// Builds a [`Job`] in code; start with [`Job::builder`], end with [`JobBuilder::build`].
///
/// Every setter takes the value a job file's key takes and defaults as the file does: Cartesian
/// space, 2000 Hz, seed 0, no limits (the robot file's apply), no waypoints. See the
/// [module documentation](super) for an example.
#[derive(Debug, Clone)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct JobBuilder {
    job: Job,
}

impl JobBuilder {
    /// A builder for `planner` with the defaults of a job file.
    pub(super) fn new(planner: PlannerKind) -> JobBuilder {
        JobBuilder {
            job: Job {
                file: None,
                robot: None,
                tip: None,
                planner,
                space: Space::Cartesian,
                sample_rate: 2000.0,
                seed: 0,
                start_joints: None,
                hold_joints: None,
                cartesian: None,
                joint: JointLimitOverrides::default(),
                waypoints: Vec::new(),
                path: None,
                pcm: PcmOptions::default(),
                lines: BTreeMap::new(),
            },
        }
    }

    /// `robot = "..."`: the robot file, for [`Job::open_robot`] (a path as given, not resolved
    /// against anything). Not needed when the robot is passed to the planner directly.
    pub fn robot(mut self, path: impl Into<PathBuf>) -> JobBuilder {
        self.job.robot = Some(path.into());
        self
    }

    /// `tip = "..."`: the URDF tool link to load the robot file with.
    pub fn tip(mut self, link: impl Into<String>) -> JobBuilder {
        self.job.tip = Some(link.into());
        self
    }

    /// `space = ...`: where the waypoints live.
    pub fn space(mut self, space: Space) -> JobBuilder {
        self.job.space = space;
        self
    }

    /// `sample_rate = ...` (Hz, > 0).
    pub fn sample_rate(mut self, hz: f64) -> JobBuilder {
        self.job.sample_rate = hz;
        self
    }

    /// `seed = ...` for planners with randomness.
    pub fn seed(mut self, seed: u64) -> JobBuilder {
        self.job.seed = seed;
        self
    }

    /// `start_joints = [...]`: where inverse kinematics starts in a Cartesian job.
    pub fn start_joints(mut self, q: impl Into<Vec<f64>>) -> JobBuilder {
        self.job.start_joints = Some(q.into());
        self
    }

    /// `hold_joints = [...]`: the joints (by name) a redundant arm holds at their start value
    /// in a Cartesian job.
    pub fn hold_joints<S: Into<String>>(
        mut self,
        names: impl IntoIterator<Item = S>,
    ) -> JobBuilder {
        self.job.hold_joints = Some(names.into_iter().map(Into::into).collect());
        self
    }

    /// `[limits.cartesian]`: process limits (a one-element list applies to every task axis).
    pub fn cartesian_limits(mut self, limits: CartesianLimits) -> JobBuilder {
        self.job.cartesian = Some(limits);
        self
    }

    /// `[limits.joint]`: actuator limits overriding the robot's.
    pub fn joint_limits(mut self, limits: JointLimitOverrides) -> JobBuilder {
        self.job.joint = limits;
        self
    }

    /// One more `[[waypoints]]` entry.
    pub fn waypoint(mut self, waypoint: Waypoint) -> JobBuilder {
        self.job.waypoints.push(waypoint);
        self
    }

    /// More waypoints, in order.
    pub fn waypoints(mut self, waypoints: impl IntoIterator<Item = Waypoint>) -> JobBuilder {
        self.job.waypoints.extend(waypoints);
        self
    }

    /// `[pcm] knots`: the number of knot intervals of the path-constrained planner.
    pub fn pcm_knots(mut self, knots: usize) -> JobBuilder {
        self.job.pcm.knots = Some(knots);
        self
    }

    /// `[path]`: the path a `planner = "pcm"` job follows ([`PathSpec::new`] with its geometry,
    /// then [`PathSpec::rpy`] or [`PathSpec::rpy_turn`] for pose robots and [`PathSpec::event`]).
    pub fn path(mut self, path: PathSpec) -> JobBuilder {
        self.job.path = Some(path);
        self
    }

    /// The job, checked as a job file is (everything that needs no robot; [`Job::validate`]
    /// checks it against a robot). Errors name the key (`waypoints[1].blend`) without a file
    /// or line.
    pub fn build(self) -> Result<Job, JobError> {
        self.job.check()?;
        Ok(self.job)
    }
}
