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

use std::fmt;

use crate::Kinematics;
use crate::ik::{GridError, IkSettings, JointGrid};
use crate::kinematics::description::CartesianLimits;
use crate::limits::Limits;
use crate::lswb::SLOWDOWN_SPAN;
use crate::path::{Line, Orientation, OrientationPoint, PathError, TaskPath};
use crate::ptp::{Profile, PtpError, PtpLimits, PtpProblem, time_optimal};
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

/// Why a Cartesian point-to-point motion could not be planned. Waypoints are named by their
/// 0-based index, `waypoints[k]`, in messages; segment `k` is the line from waypoint `k` to
/// `k + 1` ([`CartesianPtpError::describe`] names them by another list's indices).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum CartesianPtpError {
    /// A Cartesian limit the line needs is not given.
    MissingLimit {
        /// `"velocity"`, `"acceleration"` or `"jerk"`.
        what: &'static str,
    },
    /// Two consecutive waypoints have the same position (and, for a pose task, the same
    /// orientation).
    ZeroLength {
        /// Segment index, 0-based.
        segment: usize,
    },
    /// A pose robot's waypoint has no roll-pitch-yaw.
    MissingOrientation {
        /// Waypoint index, 0-based.
        waypoint: usize,
    },
    /// Fewer than two waypoints.
    TooFewWaypoints(usize),
    /// The line could not be built.
    Path {
        /// Segment index, 0-based.
        segment: usize,
        /// The path error.
        error: PathError,
    },
    /// The 1-D profile failed.
    Ptp {
        /// Segment index, 0-based.
        segment: usize,
        /// The profile error.
        error: PtpError,
    },
    /// The joint-space geometry of the line could not be solved (a target out of reach, a
    /// singular pose, a branch flip).
    Geometry {
        /// Segment index, 0-based.
        segment: usize,
        /// Why, at which path parameter `s` of the line.
        error: Box<GridError>,
    },
    /// Slowing cannot bring the line within the joint (or orientation) limits: a ratio that is
    /// not finite, or one slowing does not bring down (a singular pose on the line).
    Unfittable {
        /// Segment index, 0-based.
        segment: usize,
        /// The largest ratio left.
        ratio: f64,
    },
    /// The line would have to be slowed without end to keep the joint limits (see
    /// [`SLOWDOWN_SPAN`]): an arm stopping on a singular pose.
    Endless {
        /// Segment index, 0-based.
        segment: usize,
        /// The duration the slowed line would have, s.
        duration: f64,
        /// The joints' own time-optimal move between its ends, s.
        joint_time: f64,
    },
    /// Inverse kinematics along the line failed.
    Ik {
        /// Segment index, 0-based.
        segment: usize,
        /// The error, naming the time into the segment and the target.
        error: Box<MotionError>,
    },
}

impl CartesianPtpError {
    /// The segment (line) the error is on, if one.
    pub fn segment(&self) -> Option<usize> {
        match self {
            CartesianPtpError::ZeroLength { segment }
            | CartesianPtpError::Path { segment, .. }
            | CartesianPtpError::Ptp { segment, .. }
            | CartesianPtpError::Geometry { segment, .. }
            | CartesianPtpError::Unfittable { segment, .. }
            | CartesianPtpError::Endless { segment, .. }
            | CartesianPtpError::Ik { segment, .. } => Some(*segment),
            _ => None,
        }
    }

    /// The message, naming the error's line as running from `waypoints[from]` to
    /// `waypoints[to]` (its `Display` uses `from = segment`, `to = segment + 1`).
    pub fn describe(&self, from: usize, to: usize) -> String {
        let line = format!("the line from waypoints[{from}] to waypoints[{to}]");
        match self {
            CartesianPtpError::MissingLimit { what } => format!(
                "Cartesian point-to-point needs a Cartesian {what} limit ([limits.cartesian] {what})"
            ),
            CartesianPtpError::ZeroLength { .. } => format!(
                "waypoints[{from}] and waypoints[{to}] are the same target: a zero-length line \
                 (remove one of them)"
            ),
            CartesianPtpError::MissingOrientation { waypoint } => {
                format!("waypoints[{waypoint}] has no rpy, but the robot's task is a pose")
            }
            CartesianPtpError::TooFewWaypoints(n) => {
                format!("a point-to-point motion needs at least 2 waypoints, got {n}")
            }
            CartesianPtpError::Path { error, .. } => format!("{line}: {error}"),
            CartesianPtpError::Ptp { error, .. } => format!("{line}: {error}"),
            CartesianPtpError::Geometry { error, .. } => format!("{line}: {error}"),
            CartesianPtpError::Ik { error, .. } => format!("{line}: {error}"),
            CartesianPtpError::Unfittable { ratio, .. } => format!(
                "{line} cannot keep the joint limits by slowing down (a ratio of {ratio:.3e} \
                 remains): the arm is at or next to a singular pose on it; move the waypoints \
                 away from it"
            ),
            CartesianPtpError::Endless {
                duration,
                joint_time,
                ..
            } => format!(
                "{line} would have to last {duration:.3e} s to keep the joint limits (the joints \
                 alone move between its ends in {joint_time:.3} s): its joint accelerations grow \
                 without bound, the arm stops on or passes next to a singular pose; move the \
                 waypoints away from it"
            ),
        }
    }
}

impl fmt::Display for CartesianPtpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let k = self.segment().unwrap_or(0);
        f.write_str(&self.describe(k, k + 1))
    }
}

impl std::error::Error for CartesianPtpError {}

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

/// Ratio a slowed line is brought to (as LSwB's [`FIT_TARGET`](crate::lswb::FIT_TARGET)).
const FIT_TARGET: f64 = 1.0 - 1e-5;

/// Ratio above which a line is slowed.
const FIT_TRIGGER: f64 = 1.0 + 1e-9;

/// Most fitting rounds per line.
const FIT_ROUNDS: usize = 40;

/// Knot intervals of every line's joint grid.
const GRID_INTERVALS: usize = 64;

/// A line that ends a fit with a ratio above this is refused.
const UNFITTABLE_RATIO: f64 = 1.0 + 1e-3;

/// How one line is timed: its path and length, the limits of `r` from the Cartesian limits
/// (4.46), the factors it is slowed by, its joint grid and its profile.
#[derive(Debug, Clone)]
struct LinePlan {
    path: TaskPath<Line>,
    length: f64,
    base: PtpLimits,
    /// Time-scale factor `f` (velocity × f, acceleration × f², jerk × f³).
    time: f64,
    /// Extra factor on the velocity limit.
    speed: f64,
    grid: JointGrid,
    profile: Profile,
}

impl LinePlan {
    /// The profile for the current factors.
    fn profile(&self) -> Result<Profile, PtpError> {
        let (f, g) = (self.time, self.speed);
        let limits = PtpLimits::new(
            self.base.vmax * f * g,
            self.base.amax * f * f,
            self.base.jmax * f * f * f,
        );
        time_optimal(&PtpProblem::new(self.length, 0.0, 0.0, limits))
    }

    /// Peak ratios of the line on its grid: eight instants per profile phase and four per
    /// knot interval of its duration.
    fn ratios(&self, limits: &Limits) -> [f64; 3] {
        let p = &self.profile;
        let phases = p.phase_start_times();
        let per_phase = phases
            .windows(2)
            .flat_map(|w| (0..=8).map(move |i| w[0] + (w[1] - w[0]) * (i as f64 / 8.0)));
        let uniform = 4 * GRID_INTERVALS;
        let spread = (0..=uniform).map(|i| p.duration() * (i as f64 / uniform as f64));
        let l = self.length;
        self.grid.peak_ratios(limits, per_phase.chain(spread), |t| {
            let st = p.state_at(t);
            [
                st.position / l,
                st.velocity / l,
                st.acceleration / l,
                st.jerk / l,
            ]
        })
    }

    /// Slow the line for the ratios `r` (velocity by `1/ρ_v`, time by
    /// `min(ρ_a^{-1/2}, ρ_j^{-1/3})`); whether anything changed.
    fn slow(&mut self, [rv, ra, rj]: [f64; 3]) -> bool {
        let by_velocity = (FIT_TARGET / rv).min(1.0);
        let by_time = (FIT_TARGET / ra)
            .sqrt()
            .min((FIT_TARGET / rj).cbrt())
            .min(1.0);
        let mut changed = false;
        if by_velocity < 1.0 {
            self.speed *= by_velocity;
            changed = true;
        }
        if by_time < 1.0 {
            self.time *= by_time;
            changed = true;
        }
        changed
    }

    /// Slow the line until its ratios are within [`FIT_TRIGGER`] (or the rounds end); the
    /// largest ratio left.
    fn fit(&mut self, limits: &Limits, segment: usize) -> Result<f64, CartesianPtpError> {
        for _ in 0..FIT_ROUNDS {
            let r = self.ratios(limits);
            let worst = r[0].max(r[1]).max(r[2]);
            let unfittable = CartesianPtpError::Unfittable {
                segment,
                ratio: worst,
            };
            if !worst.is_finite() {
                return Err(unfittable);
            }
            if worst <= FIT_TRIGGER || !self.slow(r) {
                return Ok(worst);
            }
            if !(self.time > 0.0 && self.speed > 0.0) {
                return Err(unfittable);
            }
            self.profile = self
                .profile()
                .map_err(|error| CartesianPtpError::Ptp { segment, error })?;
            // A slowdown without end (a stop on a singular pose): see `lswb::SLOWDOWN_SPAN`.
            if let Some(joint_time) = self.grid.joint_move_time(&limits.joint)
                && self.profile.duration() > SLOWDOWN_SPAN * joint_time + 1.0
            {
                return Err(CartesianPtpError::Endless {
                    segment,
                    duration: self.profile.duration(),
                    joint_time,
                });
            }
        }
        let r = self.ratios(limits);
        let worst = r[0].max(r[1]).max(r[2]);
        if worst.is_nan() || worst > UNFITTABLE_RATIO {
            return Err(CartesianPtpError::Unfittable {
                segment,
                ratio: worst,
            });
        }
        Ok(worst)
    }
}

/// A line slowed to keep the joint (or orientation) limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlowedLine {
    /// The line's first waypoint (0-based).
    pub segment: usize,
    /// Time-scale factor applied.
    pub time: f64,
    /// Extra factor on the velocity limit.
    pub velocity: f64,
}

/// Straight lines through Cartesian waypoints, stopping at each (see the module docs).
#[derive(Debug)]
pub struct CartesianPtp<'k, K: Kinematics + ?Sized> {
    kin: &'k K,
    settings: IkSettings,
    limits: Limits,
    fixed: Vec<bool>,
    lines: Vec<LinePlan>,
    segments: Vec<LineMotion<'k, K>>,
    /// Start time of each segment.
    starts: Vec<f64>,
    duration: f64,
}

impl<'k, K: Kinematics + ?Sized> CartesianPtp<'k, K> {
    /// Plan the lines through `waypoints` for `kin` with the Cartesian `limits` (expanded to the
    /// task dimension), kept within the joint limits of the robot file; IK starting from
    /// `start` (which picks the arm's branch). See [`CartesianPtp::within`].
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
        let within = Limits {
            joint: kin.joint_limits().to_vec(),
            cartesian: None,
        };
        let fixed = vec![false; kin.dof()];
        CartesianPtp::within(kin, waypoints, limits, &within, start, &fixed, settings)
    }

    /// Plan the lines through `waypoints` with the Cartesian limits `cartesian` (4.46), then
    /// slow every line whose joints (or limited task axes, `limits`) would exceed a limit:
    /// each line's joint-space geometry is solved once as a [`JointGrid`] (continuation from
    /// `start`, `fixed` joints held, branch guard), its peak ratios measured from the grid and
    /// its profile, and its limits of `r` scaled (velocity by `1/ρ_v`, time by
    /// `min(ρ_a^{-1/2}, ρ_j^{-1/3})`) until they hold; then each line is mapped to the joints.
    ///
    /// # Errors
    /// [`CartesianPtpError`] naming the segment (and path parameter) that failed;
    /// [`CartesianPtpError::Unfittable`] when slowing cannot bring a line within the limits
    /// (a singular pose on it).
    #[allow(clippy::too_many_arguments)]
    pub fn within(
        kin: &'k K,
        waypoints: &[CartesianWaypoint],
        cartesian: &CartesianLimits,
        limits: &Limits,
        start: &[f64],
        fixed: &[bool],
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
        let mut lines: Vec<LinePlan> = Vec::with_capacity(waypoints.len() - 1);
        for segment in 0..waypoints.len() - 1 {
            let (a, b) = (waypoints[segment], waypoints[segment + 1]);
            let mut delta = vec![0.0; m];
            for (d, (pb, pa)) in delta.iter_mut().zip(b.position.iter().zip(&a.position)) {
                *d = pb - pa;
            }
            let mut length = delta.iter().map(|d| d * d).sum::<f64>().sqrt();
            let orientation = match (rpy(segment)?, rpy(segment + 1)?) {
                (Some(ra), Some(rb)) => {
                    let o = Orientation::geodesic(ra, rb)
                        .map_err(|error| CartesianPtpError::Path { segment, error })?;
                    // The largest rate of each angle along the line sets its share of (4.46)
                    // (the geodesic turns at a constant rate; its angles' rates vary); the fit
                    // below keeps the true rates within their limits.
                    let mut point = OrientationPoint::default();
                    for i in 0..=8 {
                        o.eval(i as f64 / 8.0, &mut point);
                        for (d, r) in delta[3..].iter_mut().zip(point.d1) {
                            if r.is_finite() {
                                *d = d.max(r.abs());
                            }
                        }
                    }
                    Some(o)
                }
                _ => None,
            };
            // A pure change of orientation: the tool turns in place and `r` is the angle turned.
            let turn = orientation.map_or(0.0, |o| o.angle());
            let line = if length == 0.0 && turn > 0.0 {
                length = turn;
                Line::standing(a.position)
            } else if length == 0.0 {
                return Err(CartesianPtpError::ZeroLength { segment });
            } else {
                Line::new(a.position, b.position)
            }
            .map_err(|error| CartesianPtpError::Path { segment, error })?;
            let path = TaskPath::for_task(task, line, orientation)
                .map_err(|error| CartesianPtpError::Path { segment, error })?;
            let base = line_limits(&delta, length, cartesian)?;
            let from = lines.last().map_or(start, |l| l.grid.end());
            let grid = JointGrid::along(
                kin,
                &path,
                (0.0, 1.0),
                GRID_INTERVALS,
                from,
                fixed,
                settings,
            )
            .map_err(|error| CartesianPtpError::Geometry {
                segment,
                error: Box::new(error),
            })?;
            let profile = time_optimal(&PtpProblem::new(length, 0.0, 0.0, base))
                .map_err(|error| CartesianPtpError::Ptp { segment, error })?;
            let mut plan = LinePlan {
                path,
                length,
                base,
                time: 1.0,
                speed: 1.0,
                grid,
                profile,
            };
            plan.fit(limits, segment)?;
            lines.push(plan);
        }
        let mut ptp = CartesianPtp {
            kin,
            settings,
            limits: limits.clone(),
            fixed: fixed.to_vec(),
            lines,
            segments: Vec::new(),
            starts: Vec::new(),
            duration: 0.0,
        };
        for segment in 0..ptp.lines.len() {
            let motion = ptp.line_motion(segment)?;
            ptp.segments.push(motion);
        }
        ptp.retime();
        Ok(ptp)
    }

    /// The joint trajectory of line `segment` with its current profile.
    fn line_motion(&self, segment: usize) -> Result<LineMotion<'k, K>, CartesianPtpError> {
        let line = &self.lines[segment];
        let law = ProfileLaw::new(line.profile.clone(), line.length);
        let start = &line.grid.joint(0).q;
        IkTrajectory::with_fixed_joints(
            self.kin,
            PathAlong::new(line.path.clone(), law),
            start,
            self.settings,
            &self.fixed,
        )
        .map_err(|error| CartesianPtpError::Ik {
            segment,
            error: Box::new(error),
        })
    }

    /// Start times and duration from the segments.
    fn retime(&mut self) {
        self.starts.clear();
        let mut t = 0.0;
        for s in &self.segments {
            self.starts.push(t);
            t += s.duration();
        }
        self.duration = t;
    }

    /// Slow the line that runs at time `t`, where the verification found the ratios `ratios`
    /// (1 = at a limit), fit it again and map it to the joints; `false` if no line runs at `t`
    /// or nothing needed slowing.
    ///
    /// # Errors
    /// As [`CartesianPtp::within`].
    pub fn tighten(&mut self, t: f64, ratios: [f64; 3]) -> Result<bool, CartesianPtpError> {
        let Some(segment) = (0..self.segments.len())
            .rev()
            .find(|&k| self.starts[k] <= t)
        else {
            return Ok(false);
        };
        let margin = ratios.map(|r| if r > FIT_TRIGGER { r * (1.0 + 1e-4) } else { r });
        let limits = self.limits.clone();
        let line = &mut self.lines[segment];
        if !line.slow(margin) {
            return Ok(false);
        }
        line.profile = line
            .profile()
            .map_err(|error| CartesianPtpError::Ptp { segment, error })?;
        line.fit(&limits, segment)?;
        self.segments[segment] = self.line_motion(segment)?;
        self.retime();
        Ok(true)
    }

    /// The lines slowed to keep the joint (or orientation) limits.
    pub fn slowed(&self) -> Vec<SlowedLine> {
        self.lines
            .iter()
            .enumerate()
            .filter(|(_, l)| l.time < 1.0 || l.speed < 1.0)
            .map(|(segment, l)| SlowedLine {
                segment,
                time: l.time,
                velocity: l.speed,
            })
            .collect()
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
