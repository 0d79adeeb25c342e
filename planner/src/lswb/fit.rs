//! A Cartesian LSwB kept within the robot's joint limits (and, for pose robots, within the
//! limits on the roll-pitch-yaw rates its orientation axes state).
//!
//! The thesis's LSwB respects only the limits of the space it plans in (Sec. 4.4: "Only
//! constraints supplied in the domain of calculation are taken into account"). A Cartesian
//! motion at its process limits can still drive a joint past its own limits — near the base
//! axis of an arm a modest tool speed is a fast base rotation. [`CartesianFit`] therefore:
//!
//! 1. plans the Cartesian LSwB (Sec. 4.3) with the process limits;
//! 2. solves the joint-space geometry of every piece once, as a [`JointGrid`] of the piece's
//!    own parameter (a segment's distance, a blend's `σ`) by continuation across the pieces
//!    from the start configuration. A piece's geometry does not depend on its timing, so the
//!    rounds below need no inverse kinematics;
//! 3. measures each piece's peak joint and task ratios `ρ_v, ρ_a, ρ_j` (|value| / limit) from
//!    its grid and its time law ([`JointGrid::peak_ratios`]): a segment at eight instants per
//!    phase of its profile and four per knot interval of its duration, a blend at every knot
//!    (`σ = τ/T`, so exactly);
//! 4. slows every piece with a ratio above [`FIT_TRIGGER`] towards [`FIT_TARGET`] and plans
//!    again ([`Slowdown`]), until none is above, or [`FIT_ROUNDS`] rounds:
//!    * a blend by the speed factor `min(1/ρ_v, ρ_a^{-1/2}, ρ_j^{-1/3})` (exact: the blend at
//!      speed `f·v` is the same path `1/f` times slower, velocity × f, acceleration × f²,
//!      jerk × f³);
//!    * a segment too fast for a velocity by lowering its velocity limit (`1/ρ_v`), one with
//!      too much acceleration or jerk by the time scale `min(ρ_a^{-1/2}, ρ_j^{-1/3})` of its
//!      limits;
//! 5. maps the final plan to the joints ([`CartesianFit::trajectory`]). The planner's
//!    verification of that trajectory decides; a piece it finds over a limit (the grid
//!    interpolates between knots) is slowed further by [`CartesianFit::tighten`].
//!
//! Pieces within the limits keep their Cartesian-optimal timing, so the Cartesian limits stay
//! the active ones wherever the joints allow. A piece whose ratio is not finite (a singular
//! pose on it), still above [`UNFITTABLE_RATIO`] after the rounds, or slowed beyond
//! [`SLOWDOWN_SPAN`] times the joints' own move between its ends (derivatives without bound: a
//! stop on a singular pose) is an error naming its waypoint, never a motion of endless
//! duration.

use super::error::LswbError;
use super::motion::{CartesianLswb, LswbOptions, PieceKind, Slowdown};
use super::waypoints::LswbWaypoint;
use crate::ik::{IkSettings, JointGrid};
use crate::kinematics::description::CartesianLimits;
use crate::limits::Limits;
use crate::trajectory::IkTrajectory;
use crate::{JointLimits, Kinematics};

/// Ratio a slowed piece is brought to (a little below 1, so that the samples of a checker,
/// which fall elsewhere than the grid here, stay within the limits).
pub const FIT_TARGET: f64 = 1.0 - 1e-5;

/// Ratio above which a piece is slowed (the checker's own tolerance: a piece at its limit to
/// rounding is left as it is).
pub const FIT_TRIGGER: f64 = 1.0 + 1e-9;

/// Most planning rounds.
pub const FIT_ROUNDS: usize = 40;

/// Knot intervals of every piece's joint grid.
pub const GRID_INTERVALS: usize = 64;

/// Instants per profile phase at which a segment's ratios are measured.
const PER_PHASE: usize = 8;

/// A fit that ends with a ratio above this (rounds exhausted, or a ratio that slowing does not
/// bring down: an arm at or next to a singular pose) is refused rather than handed on.
pub const UNFITTABLE_RATIO: f64 = 1.0 + 1e-3;

/// A piece slowed to last longer than this many times the joints' own time-optimal move
/// between its ends ([`JointGrid::joint_move_time`]), plus one second, is refused: its joint
/// derivatives grow without bound (an arm stopping on, or passing next to, a singular pose),
/// and no finite slowdown is a motion anyone wants.
pub const SLOWDOWN_SPAN: f64 = 100.0;

/// A piece slowed for the joint (or orientation) limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlowedPiece {
    /// Blend or segment.
    pub kind: PieceKind,
    /// The blend's waypoint or the segment's first waypoint (0-based).
    pub waypoint: usize,
    /// Time-scale factor applied in the end (a blend's speed factor).
    pub time: f64,
    /// Extra factor on a segment's velocity limit (1 for a blend).
    pub velocity: f64,
}

/// How the Cartesian motion was fitted into the joint limits.
#[derive(Debug, Clone, PartialEq)]
pub struct JointFit {
    /// Planning rounds made (1: within the limits at the first attempt).
    pub rounds: usize,
    /// The factors of the final plan.
    pub slowdown: Slowdown,
    /// The pieces slowed.
    pub slowed: Vec<SlowedPiece>,
    /// Largest ratio measured on the grids in the final plan (velocity, acceleration or jerk,
    /// joints and task axes).
    pub max_ratio: f64,
}

/// A Cartesian LSwB being fitted into the joint limits (see the module docs).
#[derive(Debug)]
pub struct CartesianFit<'k, K: Kinematics + ?Sized> {
    kin: &'k K,
    waypoints: Vec<LswbWaypoint>,
    cartesian: CartesianLimits,
    limits: Limits,
    start: Vec<f64>,
    fixed: Vec<bool>,
    settings: IkSettings,
    options: LswbOptions,
    motion: CartesianLswb,
    grids: Vec<JointGrid>,
    rounds: usize,
    max_ratio: f64,
}

impl<'k, K: Kinematics + ?Sized> CartesianFit<'k, K> {
    /// Plan the Cartesian LSwB of `waypoints` with the process limits `cartesian` for `kin`
    /// and fit it into `limits` (joint limits, and Cartesian limits whose orientation axes the
    /// LSwB does not keep by itself); IK from `start` with `settings`, `fixed` joints held at
    /// their value in `start`; `options` as for [`CartesianLswb::plan_with`] (its slowdown is
    /// the starting point).
    ///
    /// # Errors
    /// [`LswbError`] from planning; [`LswbError::Geometry`] when a piece's inverse kinematics
    /// fails (out of reach, singular, a branch flip); [`LswbError::Unfittable`] when a piece
    /// cannot be brought within the limits (see the module docs).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        kin: &'k K,
        waypoints: &[LswbWaypoint],
        cartesian: &CartesianLimits,
        limits: &Limits,
        start: &[f64],
        fixed: &[bool],
        settings: IkSettings,
        options: &LswbOptions,
    ) -> Result<CartesianFit<'k, K>, LswbError> {
        let mut options = options.clone();
        let n = waypoints.len();
        for v in [
            &mut options.slowdown.blends,
            &mut options.slowdown.segments,
            &mut options.slowdown.speeds,
        ] {
            v.resize(n, 1.0);
        }
        let motion = CartesianLswb::plan_with(kin.task(), waypoints, cartesian, &options)?;
        let mut fit = CartesianFit {
            kin,
            waypoints: waypoints.to_vec(),
            cartesian: cartesian.clone(),
            limits: limits.clone(),
            start: start.to_vec(),
            fixed: fixed.to_vec(),
            settings,
            options,
            grids: Vec::new(),
            motion,
            rounds: 1,
            max_ratio: 0.0,
        };
        fit.grids = fit.solve_grids()?;
        fit.fit()?;
        Ok(fit)
    }

    /// The joint grid of every piece, by continuation across the pieces.
    fn solve_grids(&self) -> Result<Vec<JointGrid>, LswbError> {
        let spans = self.motion.lswb().pieces();
        let mut grids: Vec<JointGrid> = Vec::with_capacity(spans.len());
        for (k, span) in spans.iter().enumerate() {
            let piece = self.motion.piece(k);
            let start = grids.last().map_or(&self.start[..], |g| g.end());
            let grid = JointGrid::along(
                self.kin,
                &piece,
                piece.range(),
                GRID_INTERVALS,
                start,
                &self.fixed,
                self.settings,
            )
            .map_err(|error| LswbError::Geometry {
                kind: span.kind,
                waypoint: span.waypoint,
                error: Box::new(error),
            })?;
            grids.push(grid);
        }
        Ok(grids)
    }

    /// The peak ratios of every piece of the current plan.
    fn measure(&self) -> Vec<[f64; 3]> {
        let lswb = self.motion.lswb();
        lswb.pieces()
            .iter()
            .enumerate()
            .map(|(k, span)| {
                let grid = &self.grids[k];
                match span.kind {
                    PieceKind::Blend => {
                        // At the knots (σ = τ/T: the derivatives there are exact).
                        let times = grid.joints().iter().map(|p| p.s * span.duration);
                        grid.peak_ratios(&self.limits, times, |tau| lswb.piece_timing(k, tau))
                    }
                    PieceKind::Segment => {
                        // Eight instants per profile phase, and four per knot interval of the
                        // grid spread uniformly in time, so that a long phase (a cruise) still
                        // sees the geometry change along it.
                        let phases = lswb.piece_phase_times(k);
                        let uniform = 4 * GRID_INTERVALS;
                        let per_phase = phases.windows(2).flat_map(|w| {
                            (0..=PER_PHASE)
                                .map(move |i| w[0] + (w[1] - w[0]) * (i as f64 / PER_PHASE as f64))
                        });
                        let spread =
                            (0..=uniform).map(|i| span.duration * (i as f64 / uniform as f64));
                        grid.peak_ratios(&self.limits, per_phase.chain(spread), |tau| {
                            lswb.piece_timing(k, tau)
                        })
                    }
                }
            })
            .collect()
    }

    /// Slow the piece `k` (a span of the current plan) whose ratios are `r`; whether anything
    /// changed.
    fn slow(&mut self, k: usize, [rv, ra, rj]: [f64; 3]) -> Result<bool, LswbError> {
        let span = self.motion.lswb().pieces()[k];
        let by_velocity = (FIT_TARGET / rv).min(1.0);
        let by_time = (FIT_TARGET / ra)
            .sqrt()
            .min((FIT_TARGET / rj).cbrt())
            .min(1.0);
        let w = span.waypoint;
        let slowdown = &mut self.options.slowdown;
        let mut changed = false;
        let unfittable = LswbError::Unfittable {
            kind: span.kind,
            waypoint: w,
            ratio: rv.max(ra).max(rj),
        };
        if !(by_velocity.is_finite() && by_time.is_finite()) || by_velocity.min(by_time) <= 0.0 {
            return Err(unfittable);
        }
        let mut scale = |v: &mut Vec<f64>, f: f64| {
            if f < 1.0
                && let Some(slot) = v.get_mut(w)
            {
                *slot *= f;
                changed = true;
            }
        };
        match span.kind {
            PieceKind::Blend => scale(&mut slowdown.blends, by_velocity.min(by_time)),
            PieceKind::Segment => {
                scale(&mut slowdown.speeds, by_velocity);
                scale(&mut slowdown.segments, by_time);
            }
        }
        Ok(changed)
    }

    /// Plan again with the current slowdown.
    fn replan(&mut self) -> Result<(), LswbError> {
        self.motion = CartesianLswb::plan_with(
            self.kin.task(),
            &self.waypoints,
            &self.cartesian,
            &self.options,
        )?;
        self.rounds += 1;
        Ok(())
    }

    /// Steps 3 and 4 of the module docs.
    fn fit(&mut self) -> Result<(), LswbError> {
        loop {
            let ratios = self.measure();
            self.max_ratio = ratios.iter().flatten().fold(0.0f64, |a, &r| a.max(r));
            let mut changed = false;
            for (k, r) in ratios.iter().enumerate() {
                if r.iter().any(|&x| x > FIT_TRIGGER) {
                    changed |= self.slow(k, *r)?;
                }
            }
            self.refuse_endless()?;
            if !changed || self.rounds >= FIT_ROUNDS {
                if let Some((k, r)) = ratios
                    .iter()
                    .enumerate()
                    .map(|(k, r)| (k, r[0].max(r[1]).max(r[2])))
                    .find(|(_, r)| r.is_nan() || *r > UNFITTABLE_RATIO)
                {
                    let span = self.motion.lswb().pieces()[k];
                    return Err(LswbError::Unfittable {
                        kind: span.kind,
                        waypoint: span.waypoint,
                        ratio: r,
                    });
                }
                return Ok(());
            }
            self.replan()?;
        }
    }

    /// Refuse a piece slowed beyond [`SLOWDOWN_SPAN`] (see the module docs).
    fn refuse_endless(&self) -> Result<(), LswbError> {
        let lswb = self.motion.lswb();
        for (k, span) in lswb.pieces().iter().enumerate() {
            let slowed = match span.kind {
                PieceKind::Blend => self.options.slowdown.blend(span.waypoint) < 1.0,
                PieceKind::Segment => {
                    self.options.slowdown.segment(span.waypoint) < 1.0
                        || self.options.slowdown.speed(span.waypoint) < 1.0
                }
            };
            let Some(joint_time) = self.grids[k].joint_move_time(&self.limits.joint) else {
                continue;
            };
            if slowed && span.duration > SLOWDOWN_SPAN * joint_time + 1.0 {
                return Err(LswbError::Endless {
                    kind: span.kind,
                    waypoint: span.waypoint,
                    duration: span.duration,
                    joint_time,
                });
            }
        }
        Ok(())
    }

    /// Slow the piece that runs at time `t` of the current plan, where the verification found
    /// the ratios `ratios` (1 = at a limit) above [`FIT_TRIGGER`], and fit again; `false` if no
    /// piece runs at `t` or nothing needed slowing.
    ///
    /// # Errors
    /// As [`CartesianFit::new`].
    pub fn tighten(&mut self, t: f64, ratios: [f64; 3]) -> Result<bool, LswbError> {
        let spans = self.motion.lswb().pieces();
        let Some(k) = spans
            .iter()
            .position(|s| t >= s.start && t <= s.start + s.duration)
        else {
            return Ok(false);
        };
        // Below the target by the measured excess, plus a margin for what the grid missed.
        let margin = ratios.map(|r| if r > FIT_TRIGGER { r * (1.0 + 1e-4) } else { r });
        if !self.slow(k, margin)? {
            return Ok(false);
        }
        self.replan()?;
        self.fit()?;
        Ok(true)
    }

    /// The current plan.
    pub fn motion(&self) -> &CartesianLswb {
        &self.motion
    }

    /// The current plan mapped to the joints.
    ///
    /// # Errors
    /// [`LswbError::Ik`] when inverse kinematics fails along the motion.
    pub fn trajectory(&self) -> Result<IkTrajectory<'k, K, CartesianLswb>, LswbError> {
        IkTrajectory::with_fixed_joints(
            self.kin,
            self.motion.clone(),
            &self.start,
            self.settings,
            &self.fixed,
        )
        .map_err(|e| LswbError::Ik(Box::new(e)))
    }

    /// How the motion was fitted so far.
    pub fn report(&self) -> JointFit {
        let slowdown = self.options.slowdown.clone();
        let mut slowed = Vec::new();
        for waypoint in 0..self.waypoints.len() {
            let (b, f, g) = (
                slowdown.blend(waypoint),
                slowdown.segment(waypoint),
                slowdown.speed(waypoint),
            );
            if b < 1.0 {
                slowed.push(SlowedPiece {
                    kind: PieceKind::Blend,
                    waypoint,
                    time: b,
                    velocity: 1.0,
                });
            }
            if f < 1.0 || g < 1.0 {
                slowed.push(SlowedPiece {
                    kind: PieceKind::Segment,
                    waypoint,
                    time: f,
                    velocity: g,
                });
            }
        }
        JointFit {
            rounds: self.rounds,
            slowdown,
            slowed,
            max_ratio: self.max_ratio,
        }
    }
}

/// Plan the Cartesian LSwB of `waypoints` with the process limits `cartesian` for `kin` and
/// keep it within the joint limits `joint` ([`CartesianFit`] with no joint fixed); IK from
/// `start` with `settings`. Returns the joint trajectory and how it was fitted.
///
/// # Errors
/// As [`CartesianFit::new`]; [`LswbError::Ik`] when IK fails along the motion.
pub fn plan_cartesian<'k, K: Kinematics + ?Sized>(
    kin: &'k K,
    waypoints: &[LswbWaypoint],
    cartesian: &CartesianLimits,
    joint: &[JointLimits],
    start: &[f64],
    settings: IkSettings,
    options: &LswbOptions,
) -> Result<(IkTrajectory<'k, K, CartesianLswb>, JointFit), LswbError> {
    let limits = Limits {
        joint: joint.to_vec(),
        cartesian: None,
    };
    let fixed = vec![false; kin.dof()];
    let fit = CartesianFit::new(
        kin, waypoints, cartesian, &limits, start, &fixed, settings, options,
    )?;
    Ok((fit.trajectory()?, fit.report()))
}
