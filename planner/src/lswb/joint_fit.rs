//! A Cartesian LSwB kept within the robot's joint limits.
//!
//! The thesis's LSwB respects only the limits of the space it plans in (Sec. 4.4: "Only
//! constraints supplied in the domain of calculation are taken into account"). A Cartesian
//! motion at its process limits can still drive a joint past its own limits — near the base
//! axis of an arm a modest tool speed is a fast base rotation. [`plan_cartesian`] therefore
//! plans the Cartesian LSwB, maps it to the joints by inverse kinematics, measures the joint
//! velocity, acceleration and jerk ratios `ρ_v, ρ_a, ρ_j` piece by piece on a grid of
//! [`FIT_RATE`] Hz, and slows every piece with a ratio above [`FIT_TRIGGER`] towards
//! [`FIT_TARGET`], then plans again ([`Slowdown`]):
//!
//! * a blend by the speed factor `min(1/ρ_v, ρ_a^{-1/2}, ρ_j^{-1/3})` (exact: the blend at speed
//!   `f·v` is the same path `1/f` times slower, velocity × f, acceleration × f², jerk × f³);
//! * a segment too fast for a joint velocity by lowering its velocity limit (`1/ρ_v`), one with
//!   too much joint acceleration or jerk by the time scale `min(ρ_a^{-1/2}, ρ_j^{-1/3})` of its
//!   limits (the velocity-squared terms of the joint acceleration scale like the rest).
//!
//! Pieces within the joint limits keep their Cartesian-optimal timing, so the Cartesian limits
//! stay the active ones wherever the joints allow.

use super::error::LswbError;
use super::motion::{CartesianLswb, LswbOptions, PieceKind, Slowdown};
use super::waypoints::LswbWaypoint;
use crate::ik::IkSettings;
use crate::kinematics::description::CartesianLimits;
use crate::trajectory::IkTrajectory;
use crate::trajectory::{JointState, Trajectory};
use crate::{JointLimits, Kinematics};

/// Joint ratio a slowed piece is brought to (a little below 1, so that the samples of a checker,
/// which fall elsewhere than the grid here, and the rounding of IK stay within the limits).
pub const FIT_TARGET: f64 = 1.0 - 1e-5;

/// Joint ratio above which a piece is slowed.
pub const FIT_TRIGGER: f64 = 1.0 - 1e-6;

/// Rate of the grid the joint ratios are measured on, Hz (at least twice the usual 2 kHz).
pub const FIT_RATE: f64 = 4000.0;

/// Most planning rounds.
pub const FIT_ROUNDS: usize = 12;

/// A piece slowed for the joint limits.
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
    /// Planning rounds made (1: within the joint limits at the first attempt).
    pub rounds: usize,
    /// The factors of the final plan.
    pub slowdown: Slowdown,
    /// The pieces slowed.
    pub slowed: Vec<SlowedPiece>,
    /// Largest joint ratio on the grid of the final plan (velocity, acceleration or jerk).
    pub max_ratio: f64,
}

/// Largest joint velocity, acceleration and jerk ratios of `traj` on `[start, start + duration]`.
fn piece_ratios<T: Trajectory>(
    traj: &T,
    start: f64,
    duration: f64,
    limits: &[JointLimits],
    scratch: &mut T::Scratch,
    js: &mut JointState,
) -> [f64; 3] {
    let steps = ((duration * FIT_RATE).ceil() as usize).max(2);
    let mut worst = [0.0f64; 3];
    for i in 0..=steps {
        let t = start + duration * (i as f64 / steps as f64);
        if traj.joint_state(t, scratch, js).is_err() {
            // A failed evaluation is left to the verification of the samples.
            continue;
        }
        let joints = js.qd.len().min(js.qdd.len()).min(js.qddd.len());
        for (j, l) in limits.iter().enumerate().take(joints) {
            let values = [js.qd[j], js.qdd[j], js.qddd[j]];
            for (w, (v, lim)) in
                worst
                    .iter_mut()
                    .zip(values.iter().zip([l.velocity, l.acceleration, l.jerk]))
            {
                if let Some(lim) = lim
                    && lim > 0.0
                {
                    let r = v.abs() / lim;
                    // A NaN (failed evaluation) is left to the checker.
                    if r > *w {
                        *w = r;
                    }
                }
            }
        }
    }
    worst
}

/// Plan the Cartesian LSwB of `waypoints` with the process limits `cartesian` for `kin` and
/// keep it within the joint limits `joint` (see the module docs); IK from `start` with
/// `settings`; `options` as for [`CartesianLswb::plan_with`] (its slowdown is the starting
/// point). Returns the joint trajectory and how it was fitted.
///
/// If [`FIT_ROUNDS`] rounds do not bring every piece within [`FIT_TARGET`], the last plan is
/// returned with its [`JointFit::max_ratio`] (a checker then reports it).
///
/// # Errors
/// [`LswbError`] from planning, [`LswbError::Ik`] when IK fails along the motion.
pub fn plan_cartesian<'k, K: Kinematics + ?Sized>(
    kin: &'k K,
    waypoints: &[LswbWaypoint],
    cartesian: &CartesianLimits,
    joint: &[JointLimits],
    start: &[f64],
    settings: IkSettings,
    options: &LswbOptions,
) -> Result<(IkTrajectory<'k, K, CartesianLswb>, JointFit), LswbError> {
    let task = kin.task();
    let mut options = options.clone();
    let n = waypoints.len();
    for v in [
        &mut options.slowdown.blends,
        &mut options.slowdown.segments,
        &mut options.slowdown.speeds,
    ] {
        v.resize(n, 1.0);
    }
    let mut js = JointState::new(kin.dof());
    let mut rounds = 0;
    loop {
        rounds += 1;
        let motion = CartesianLswb::plan_with(task, waypoints, cartesian, &options)?;
        let spans = motion.lswb().pieces().to_vec();
        let traj = IkTrajectory::new(kin, motion, start, settings)
            .map_err(|e| LswbError::Ik(Box::new(e)))?;
        let mut max_ratio = 0.0f64;
        let mut changed = false;
        let mut scratch = traj.scratch();
        for span in &spans {
            let [rv, ra, rj] = piece_ratios(
                &traj,
                span.start,
                span.duration,
                joint,
                &mut scratch,
                &mut js,
            );
            max_ratio = max_ratio.max(rv).max(ra).max(rj);
            if rv.max(ra).max(rj) <= FIT_TRIGGER {
                continue;
            }
            let by_velocity = (FIT_TARGET / rv).min(1.0);
            let by_time = (FIT_TARGET / ra)
                .sqrt()
                .min((FIT_TARGET / rj).cbrt())
                .min(1.0);
            let w = span.waypoint;
            let slowdown = &mut options.slowdown;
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
        }
        if !changed || rounds >= FIT_ROUNDS {
            let slowdown = options.slowdown;
            let mut slowed = Vec::new();
            for waypoint in 0..waypoints.len() {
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
            return Ok((
                traj,
                JointFit {
                    rounds,
                    slowdown,
                    slowed,
                    max_ratio,
                },
            ));
        }
    }
}
