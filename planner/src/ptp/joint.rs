//! Point-to-point moves in joint space: every joint with its own limits, all joints arriving
//! together, and chains of such moves through joint waypoints (thesis Sec. 4.2.1).
//!
//! Each joint gets its time-optimal rest-to-rest profile; the slowest joint sets the duration
//! of the move and the others are stretched to it ([`Stretched`]), which lowers their
//! velocity, acceleration and jerk, so no joint exceeds a limit.

use std::fmt;

use super::{PtpError, PtpLimits, PtpProblem, Stretched, time_optimal};
use crate::trajectory::{
    JointRows, JointState, MotionError, Trajectory, joint_states_per_time, sort_phase_times,
};

/// Why a joint-space move could not be planned.
#[derive(Debug, Clone, PartialEq)]
pub struct JointMoveError {
    /// Index of the move (segment) in a chain, 0-based.
    pub segment: usize,
    /// Joint index, 0-based.
    pub joint: usize,
    /// The point-to-point error of that joint.
    pub error: PtpError,
}

impl fmt::Display for JointMoveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the move from waypoints[{}] to waypoints[{}], joint {}: {}",
            self.segment,
            self.segment + 1,
            self.joint + 1,
            self.error
        )
    }
}

impl std::error::Error for JointMoveError {}

/// One joint's motion within a move: `None` when the joint does not move, else the direction
/// (±1) and the stretched profile of the distance.
type Axis = Option<(f64, Stretched)>;

/// A synchronised rest-to-rest move of all joints from `start` to `goal`.
#[derive(Debug, Clone, PartialEq)]
pub struct JointMove {
    start: Vec<f64>,
    goal: Vec<f64>,
    axes: Vec<Axis>,
    duration: f64,
    /// Index of the joint whose time-optimal duration sets the move's duration.
    slowest: Option<usize>,
}

impl JointMove {
    /// Plan the move from `start` to `goal`, joint `i` within `limits[i]`.
    ///
    /// # Panics
    /// If the three slices differ in length.
    pub fn new(
        start: &[f64],
        goal: &[f64],
        limits: &[PtpLimits],
    ) -> Result<JointMove, JointMoveError> {
        assert!(
            start.len() == goal.len() && goal.len() == limits.len(),
            "one start, goal and limit per joint"
        );
        let mut profiles = Vec::with_capacity(start.len());
        for (joint, ((&a, &b), l)) in start.iter().zip(goal).zip(limits).enumerate() {
            let distance = (b - a).abs();
            if distance == 0.0 {
                profiles.push(None);
                continue;
            }
            let problem = PtpProblem::new(distance, 0.0, 0.0, *l);
            let profile = time_optimal(&problem).map_err(|error| JointMoveError {
                segment: 0,
                joint,
                error,
            })?;
            profiles.push(Some((if b > a { 1.0 } else { -1.0 }, profile)));
        }
        let (slowest, duration) = profiles
            .iter()
            .enumerate()
            .filter_map(|(j, p)| p.as_ref().map(|(_, p)| (j, p.duration())))
            .fold(
                (None, 0.0),
                |(bj, bd), (j, d)| if d > bd { (Some(j), d) } else { (bj, bd) },
            );
        let mut axes = Vec::with_capacity(profiles.len());
        for (joint, p) in profiles.into_iter().enumerate() {
            axes.push(match p {
                None => None,
                Some((sign, profile)) => {
                    let motion =
                        Stretched::new(profile, duration).map_err(|error| JointMoveError {
                            segment: 0,
                            joint,
                            error,
                        })?;
                    Some((sign, motion))
                }
            });
        }
        Ok(JointMove {
            start: start.to_vec(),
            goal: goal.to_vec(),
            axes,
            duration,
            slowest,
        })
    }

    /// Duration of the move: the slowest joint's time-optimal duration.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The joint that sets the duration (`None` when no joint moves).
    pub fn slowest_joint(&self) -> Option<usize> {
        self.slowest
    }

    /// Start configuration.
    pub fn start(&self) -> &[f64] {
        &self.start
    }

    /// Goal configuration.
    pub fn goal(&self) -> &[f64] {
        &self.goal
    }

    /// Time scale of joint `j`'s profile (1 for the slowest joint, 0 for a joint at rest).
    pub fn scale(&self, j: usize) -> f64 {
        self.axes[j]
            .as_ref()
            .map_or(0.0, |(_, motion)| motion.scale())
    }

    /// Position, velocity, acceleration and jerk of joint `j` at move time `t`, the phase
    /// search of its profile starting at `*phase` (see [`Stretched::state_from`]).
    fn axis_state(&self, j: usize, t: f64, phase: &mut usize) -> [f64; 4] {
        match &self.axes[j] {
            None => [self.start[j], 0.0, 0.0, 0.0],
            Some((sign, motion)) => {
                let s = motion.state_from(t, phase);
                let q = if t >= self.duration {
                    self.goal[j]
                } else {
                    self.start[j] + sign * s.position
                };
                [q, sign * s.velocity, sign * s.acceleration, sign * s.jerk]
            }
        }
    }

    /// Joint states at the non-decreasing move times `times[k] − t0` into rows
    /// `row0 + k` of `out`: per joint one walk over its phases, each value exactly what
    /// [`JointMove::state`] gives.
    fn states(&self, times: &[f64], t0: f64, row0: usize, out: &mut JointRows<'_>) {
        let n = self.start.len();
        for j in 0..n {
            let mut phase = 0;
            for (k, &tk) in times.iter().enumerate() {
                let r = (row0 + k) * n + j;
                [out.q[r], out.qd[r], out.qdd[r], out.qddd[r]] =
                    self.axis_state(j, tk - t0, &mut phase);
            }
        }
    }

    /// Write the joint state at move time `t` into `out`.
    fn state(&self, t: f64, out: &mut JointState) {
        for j in 0..self.start.len() {
            [out.q[j], out.qd[j], out.qdd[j], out.qddd[j]] = self.axis_state(j, t, &mut 0);
        }
    }
}

/// A chain of synchronised moves through joint waypoints, stopping at each.
#[derive(Debug, Clone, PartialEq)]
pub struct JointPath {
    moves: Vec<JointMove>,
    /// Start time of each move.
    starts: Vec<f64>,
    duration: f64,
}

impl JointPath {
    /// Plan moves through `waypoints` (at least two, each with one value per joint).
    ///
    /// # Panics
    /// If fewer than two waypoints are given or their lengths differ from `limits`.
    pub fn through(
        waypoints: &[Vec<f64>],
        limits: &[PtpLimits],
    ) -> Result<JointPath, JointMoveError> {
        assert!(waypoints.len() >= 2, "a joint path needs two waypoints");
        let mut moves = Vec::with_capacity(waypoints.len() - 1);
        let mut starts = Vec::with_capacity(waypoints.len() - 1);
        let mut t = 0.0;
        for (segment, pair) in waypoints.windows(2).enumerate() {
            let m = JointMove::new(&pair[0], &pair[1], limits)
                .map_err(|e| JointMoveError { segment, ..e })?;
            starts.push(t);
            t += m.duration();
            moves.push(m);
        }
        Ok(JointPath {
            moves,
            starts,
            duration: t,
        })
    }

    /// The moves, one per pair of consecutive waypoints.
    pub fn moves(&self) -> &[JointMove] {
        &self.moves
    }

    /// Arrival time at waypoint `k` (0 for the first).
    pub fn arrival_time(&self, k: usize) -> f64 {
        if k == 0 {
            0.0
        } else {
            self.starts[k - 1] + self.moves[k - 1].duration()
        }
    }
}

impl Trajectory for JointPath {
    type Scratch = ();

    fn duration(&self) -> f64 {
        self.duration
    }

    fn dof(&self) -> usize {
        self.moves[0].start.len()
    }

    fn scratch(&self) {}

    fn joint_state(&self, t: f64, _: &mut (), out: &mut JointState) -> Result<(), MotionError> {
        let t = if t.is_nan() { f64::NEG_INFINITY } else { t };
        // The last move whose start is at or before t (the first for t < 0 or NaN).
        let k = self.starts.partition_point(|&s| s <= t).saturating_sub(1);
        self.moves[k].state(t - self.starts[k], out);
        Ok(())
    }

    /// One pass over moves and phases for non-decreasing `times` (any other order, or a
    /// NaN, takes the per-time default), identical to [`JointPath::joint_state`] per time.
    fn joint_states(
        &self,
        times: &[f64],
        scratch: &mut (),
        out: &mut JointRows<'_>,
    ) -> Result<(), MotionError> {
        out.check(times.len(), self.dof());
        // `w[0] <= w[1]` is false for a NaN, so this also sends NaN times to the fallback.
        if !times.windows(2).all(|w| w[0] <= w[1]) || times.first().is_some_and(|t| t.is_nan()) {
            return joint_states_per_time(self, times, scratch, out);
        }
        // Move k serves starts[k] ≤ t < starts[k + 1] (the first also t < 0, the last
        // everything after), as the search in `joint_state` decides.
        let mut begin = 0;
        for (k, mv) in self.moves.iter().enumerate() {
            let end = match self.starts.get(k + 1) {
                Some(&next) => begin + times[begin..].partition_point(|&t| t < next),
                None => times.len(),
            };
            mv.states(&times[begin..end], self.starts[k], begin, out);
            begin = end;
        }
        Ok(())
    }

    /// Every joint's phase switches in every move (the stretched profiles' phase ends).
    fn phase_times(&self, out: &mut Vec<f64>) {
        let first = out.len();
        for (mv, &t0) in self.moves.iter().zip(&self.starts) {
            out.push(t0);
            for (_, motion) in mv.axes.iter().flatten() {
                out.extend(motion.phase_start_times().iter().map(|&t| t0 + t));
            }
        }
        out.push(self.duration);
        sort_phase_times(out, first);
    }
}
