//! Cartesian point-to-point: straight lines between waypoints, each travelled from rest to
//! rest by the time-optimal 1-D profile of its length and mapped to joints by inverse
//! kinematics (thesis Sec. 4.2.1, (4.1)–(4.3), (4.44)–(4.46)).
//!
//! On the line from `pᵢ` to `pᵢ₊₁` (length `L`) the tool is at `p(t) = pᵢ + (pᵢ₊₁ − pᵢ)·r(t)/L`
//! (4.1) with `r(0) = 0`, `r(T) = L` (4.2); for pose robots the roll-pitch-yaw angles move by the
//! same fraction, `φ(t) = φᵢ + (φᵢ₊₁ − φᵢ)·r(t)/L` (4.3). Every task axis then moves with
//! `ẋ_k = Δ_k/L · ṙ` (4.44), so the limits of `r` are the tightest of the axes' limits scaled by
//! `L/|Δ_k|` (4.46); with `norm = true` the translational magnitude `|ṗ| = ṙ` is bounded by the
//! first axis's limit directly (and orientation axes stay per axis).

use thiserror::Error;

use crate::Kinematics;
use crate::ik::IkSettings;
use crate::kinematics::description::CartesianLimits;
use crate::path::{Line, Orientation, PathError, TaskPath};
use crate::ptp::{PtpError, PtpLimits, PtpProblem, time_optimal};
use crate::trajectory::ProfileLaw;
use crate::trajectory::{IkScratch, JointState, Trajectory, sort_phase_times};
use crate::trajectory::{IkTrajectory, MotionError, PathAlong};

/// A Cartesian waypoint: a position, and roll-pitch-yaw for pose robots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianWaypoint {
    /// Position (m).
    pub position: [f64; 3],
    /// Roll, pitch, yaw (rad); required for pose robots, ignored otherwise.
    pub rpy: Option<[f64; 3]>,
}

/// Why a Cartesian point-to-point motion could not be planned. Segments and waypoints are
/// named by their 0-based index, `waypoints[k]`, in messages (segment `k` runs from waypoint `k`
/// to `k + 1`).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CartesianPtpError {
    /// A Cartesian limit the line needs is not given.
    #[error("Cartesian point-to-point needs a Cartesian {what} limit ([limits.cartesian] {what})")]
    MissingLimit {
        /// `"velocity"`, `"acceleration"` or `"jerk"`.
        what: &'static str,
    },
    /// Two consecutive waypoints have the same position.
    #[error(
        "waypoints[{}] and waypoints[{}] have the same position: a zero-length line (remove one of them)",
        .segment,
        .segment + 1
    )]
    ZeroLength {
        /// Segment index, 0-based.
        segment: usize,
    },
    /// A pose robot's waypoint has no roll-pitch-yaw.
    #[error("waypoints[{waypoint}] has no rpy, but the robot's task is a pose")]
    MissingOrientation {
        /// Waypoint index, 0-based.
        waypoint: usize,
    },
    /// Fewer than two waypoints.
    #[error("a point-to-point motion needs at least 2 waypoints, got {0}")]
    TooFewWaypoints(usize),
    /// The line could not be built.
    #[error("the line from waypoints[{}] to waypoints[{}]: {error}", .segment, .segment + 1)]
    Path {
        /// Segment index, 0-based.
        segment: usize,
        /// The path error.
        error: PathError,
    },
    /// The 1-D profile failed.
    #[error("the line from waypoints[{}] to waypoints[{}]: {error}", .segment, .segment + 1)]
    Ptp {
        /// Segment index, 0-based.
        segment: usize,
        /// The profile error.
        error: PtpError,
    },
    /// Inverse kinematics along the line failed.
    #[error("the line from waypoints[{}] to waypoints[{}]: {error}", .segment, .segment + 1)]
    Ik {
        /// Segment index, 0-based.
        segment: usize,
        /// The error, naming the time into the segment and the target.
        error: Box<MotionError>,
    },
}

/// Limits of `r` on a line whose task vector changes by `delta` over the length `length`,
/// thesis (4.46): per axis `lim_k·L/|Δ_k|`, the smallest over the axes that move; with
/// `norm`, `limits[0]` bounds the translational magnitude, which moves at `ṙ` itself.
///
/// # Errors
/// [`CartesianPtpError::MissingLimit`] when a quantity has no limit.
pub fn line_limits(
    delta: &[f64],
    length: f64,
    limits: &CartesianLimits,
) -> Result<PtpLimits, CartesianPtpError> {
    let bound = |values: &Option<Vec<f64>>, what| -> Result<f64, CartesianPtpError> {
        let v = values
            .as_ref()
            .ok_or(CartesianPtpError::MissingLimit { what })?;
        let mut r_max = f64::INFINITY;
        for (k, &d) in delta.iter().enumerate() {
            let lim = v.get(k).copied().unwrap_or(f64::NAN);
            if limits.norm && k < 3 {
                continue;
            }
            if d != 0.0 && lim.is_finite() {
                r_max = r_max.min(lim * length / d.abs());
            }
        }
        if limits.norm {
            let translational = delta[..3].iter().map(|d| d * d).sum::<f64>().sqrt();
            if let Some(&lim) = v.first()
                && translational > 0.0
            {
                r_max = r_max.min(lim * length / translational);
            }
        }
        if r_max.is_finite() && r_max > 0.0 {
            Ok(r_max)
        } else {
            Err(CartesianPtpError::MissingLimit { what })
        }
    };
    Ok(PtpLimits::new(
        bound(&limits.velocity, "velocity")?,
        bound(&limits.acceleration, "acceleration")?,
        bound(&limits.jerk, "jerk")?,
    ))
}

/// One line of a [`CartesianPtp`].
pub type LineMotion<'k, K> = IkTrajectory<'k, K, PathAlong<Line, ProfileLaw>>;

/// Straight lines through Cartesian waypoints, stopping at each (see the module docs).
#[derive(Debug)]
pub struct CartesianPtp<'k, K: Kinematics + ?Sized> {
    segments: Vec<LineMotion<'k, K>>,
    /// Start time of each segment.
    starts: Vec<f64>,
    duration: f64,
}

impl<'k, K: Kinematics + ?Sized> CartesianPtp<'k, K> {
    /// Plan the lines through `waypoints` for `kin` with the Cartesian `limits` (expanded to the
    /// task dimension), IK starting from `start` (which picks the arm's branch).
    ///
    /// # Errors
    /// [`CartesianPtpError`] naming the segment (and path parameter) that failed.
    pub fn through(
        kin: &'k K,
        waypoints: &[CartesianWaypoint],
        limits: &CartesianLimits,
        start: &[f64],
        settings: IkSettings,
    ) -> Result<CartesianPtp<'k, K>, CartesianPtpError> {
        if waypoints.len() < 2 {
            return Err(CartesianPtpError::TooFewWaypoints(waypoints.len()));
        }
        let task = kin.task();
        let m = task.dim();
        let rpy = |k: usize| -> Result<Option<[f64; 3]>, CartesianPtpError> {
            match (task, waypoints[k].rpy) {
                (crate::TaskKind::Pose, None) => {
                    Err(CartesianPtpError::MissingOrientation { waypoint: k })
                }
                (crate::TaskKind::Pose, r) => Ok(r),
                (crate::TaskKind::Position, _) => Ok(None),
            }
        };
        let mut segments = Vec::with_capacity(waypoints.len() - 1);
        let mut starts = Vec::with_capacity(waypoints.len() - 1);
        let mut q = start.to_vec();
        let mut t = 0.0;
        for segment in 0..waypoints.len() - 1 {
            let (a, b) = (waypoints[segment], waypoints[segment + 1]);
            let mut delta = vec![0.0; m];
            for (d, (pb, pa)) in delta.iter_mut().zip(b.position.iter().zip(&a.position)) {
                *d = pb - pa;
            }
            let length = delta.iter().map(|d| d * d).sum::<f64>().sqrt();
            if length == 0.0 {
                return Err(CartesianPtpError::ZeroLength { segment });
            }
            let line = Line::new(a.position, b.position)
                .map_err(|error| CartesianPtpError::Path { segment, error })?;
            let orientation = match (rpy(segment)?, rpy(segment + 1)?) {
                (Some(ra), Some(rb)) => {
                    for (d, (b, a)) in delta[3..].iter_mut().zip(rb.iter().zip(&ra)) {
                        *d = b - a;
                    }
                    Some(
                        Orientation::linear(ra, rb)
                            .map_err(|error| CartesianPtpError::Path { segment, error })?,
                    )
                }
                _ => None,
            };
            let path = TaskPath::for_task(task, line, orientation)
                .map_err(|error| CartesianPtpError::Path { segment, error })?;
            let r_limits = line_limits(&delta, length, limits)?;
            let profile = time_optimal(&PtpProblem::new(length, 0.0, 0.0, r_limits))
                .map_err(|error| CartesianPtpError::Ptp { segment, error })?;
            let law = ProfileLaw::new(profile, length);
            let motion = IkTrajectory::new(kin, PathAlong::new(path, law), &q, settings).map_err(
                |error| CartesianPtpError::Ik {
                    segment,
                    error: Box::new(error),
                },
            )?;
            q.copy_from_slice(motion.end_configuration());
            starts.push(t);
            t += motion.duration();
            segments.push(motion);
        }
        Ok(CartesianPtp {
            segments,
            starts,
            duration: t,
        })
    }

    /// The lines, one per pair of consecutive waypoints.
    pub fn segments(&self) -> &[LineMotion<'k, K>] {
        &self.segments
    }

    /// Arrival time at waypoint `k` (0 for the first).
    pub fn arrival_time(&self, k: usize) -> f64 {
        if k == 0 {
            0.0
        } else {
            self.starts[k - 1] + self.segments[k - 1].duration()
        }
    }
}

impl<'k, K: Kinematics + ?Sized> Trajectory for CartesianPtp<'k, K> {
    /// One scratch serves every line: they share the robot and the IK settings.
    type Scratch = IkScratch<'k, K>;

    fn duration(&self) -> f64 {
        self.duration
    }

    fn dof(&self) -> usize {
        self.segments[0].dof()
    }

    fn scratch(&self) -> IkScratch<'k, K> {
        self.segments[0].scratch()
    }

    fn joint_state(
        &self,
        t: f64,
        scratch: &mut IkScratch<'k, K>,
        out: &mut JointState,
    ) -> Result<(), MotionError> {
        let t = if t.is_nan() { f64::NEG_INFINITY } else { t };
        let k = self.starts.partition_point(|&s| s <= t).saturating_sub(1);
        self.segments[k]
            .joint_state(t - self.starts[k], scratch, out)
            .map_err(|e| e.shifted(self.starts[k]))
    }

    fn phase_times(&self, out: &mut Vec<f64>) {
        let base = out.len();
        for (segment, &t0) in self.segments.iter().zip(&self.starts) {
            let first = out.len();
            segment.phase_times(out);
            for t in &mut out[first..] {
                *t += t0;
            }
        }
        sort_phase_times(out, base);
    }
}
