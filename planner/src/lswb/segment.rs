//! Linear segments as 1-D point-to-point profiles with begin and end velocities, thesis
//! (4.1)–(4.3) and (4.44)–(4.46), and the speed planning of Fig. 4.3.
//!
//! Segment `i` joins kept waypoints `pᵢ` and `pᵢ₊₁` along `u = (pᵢ₊₁ − pᵢ)/L` (4.1). It starts
//! where the blend at `pᵢ` ends (`pᵢ + εᵢ u`, or `pᵢ` at a stop) and ends where the blend at
//! `pᵢ₊₁` starts, a distance `D = L − εᵢ − εᵢ₊₁` travelled by the time-optimal profile `r(t)` of
//! Sec. 4.2.1 with the limits of `r` from the per-axis limits, (4.44)–(4.46)
//! ([`LswbLimits::segment`]). `L` is the length in the sphere coordinates (the position), or, for a
//! segment that only turns the tool on the spot, the length of the whole coordinate change.
//!
//! **Speeds (Fig. 4.3).** The speed at a stop (first, last, zero radius) is 0; at a blend it
//! starts at the blend's bound (4.39) (which also respects both segments' `ṙ_max`). Segments
//! are then computed in order. When one cannot reach its velocities
//! ([`PtpError::TooShort`]):
//!
//! * end velocity above the begin velocity: the end velocity is redefined to the reachable one
//!   (`reachable_ve`), and the next blend runs at that speed;
//! * end velocity below the begin velocity: the begin velocity is redefined to the highest from
//!   which the end velocity is reachable (the `reachable_ve` of the reversed problem — the ramp
//!   distance is symmetric in its two velocities), and the previous segment, whose end velocity
//!   it is, is recalculated (`i = i − 1`).
//!
//! Speeds only ever decrease, each redefinition makes the segment that caused it feasible, so
//! the loop ends with every segment feasible; the result is the largest feasible speed at every
//! blend. A zero-length segment (touching spheres) needs equal speeds at its two ends.

use super::blend::SpeedLimit;
use super::error::LswbError;
use super::limits::LswbLimits;
use crate::ptp::{Profile, PtpError, PtpLimits, PtpProblem, time_optimal};

/// The straight line between two kept waypoints.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Waypoint it starts at (index into the caller's list).
    pub from: usize,
    /// Waypoint it ends at.
    pub to: usize,
    /// Unit direction `u = Δ/L` (4.1) (unit in the sphere coordinates).
    pub direction: Vec<f64>,
    /// `L`, the waypoints' distance (4.2).
    pub length: f64,
    /// Distance travelled by the profile: `L − εᵢ − εᵢ₊₁` (0 for touching spheres).
    pub travel: f64,
    /// Limits of `r` (4.46).
    pub limits: PtpLimits,
}

impl Segment {
    /// The segment from `a` to `b` (waypoints `from`, `to`) with blend radii `ra`, `rb` at its
    /// ends; lengths in the first `sphere_dims` coordinates.
    ///
    /// # Errors
    /// [`LswbError::InvalidLimit`] if no limit bounds the motion along it.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        from: usize,
        to: usize,
        a: &[f64],
        b: &[f64],
        ra: f64,
        rb: f64,
        sphere_dims: usize,
        limits: &LswbLimits,
    ) -> Result<Segment, LswbError> {
        let delta: Vec<f64> = b.iter().zip(a).map(|(x, y)| x - y).collect();
        let norm = |v: &[f64]| v.iter().map(|d| d * d).sum::<f64>().sqrt();
        let positional = norm(&delta[..sphere_dims.min(delta.len())]);
        let length = if positional > 0.0 {
            positional
        } else {
            norm(&delta)
        };
        let direction: Vec<f64> = delta.iter().map(|d| d / length).collect();
        let mut travel = length - ra - rb;
        if travel <= 4.0 * f64::EPSILON * length {
            travel = 0.0;
        }
        let limits = limits.segment(&delta, length)?;
        Ok(Segment {
            from,
            to,
            direction,
            length,
            travel,
            limits,
        })
    }
}

/// The outcome of the speed planning of Fig. 4.3.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedPlan {
    /// Speed at every kept waypoint (0 at stops).
    pub speeds: Vec<f64>,
    /// What set each speed (`None` at stops).
    pub limited_by: Vec<Option<SpeedLimit>>,
    /// The profile of every segment (`None` for a zero-length one).
    pub profiles: Vec<Option<Profile>>,
    /// How many segment profiles were computed in all (recalculations included).
    pub computations: usize,
}

/// Largest number of segment computations before the loop is declared stuck (speeds only
/// decrease and each redefinition fixes its segment, so `n²` plus slack is never reached).
fn computation_budget(segments: usize) -> usize {
    4 * segments * segments + 64
}

/// The speeds and profiles of Fig. 4.3 (see the module docs). `bounds[k]` is the speed bound at
/// kept waypoint `k` (0 at stops, the blend bound (4.39) elsewhere) with what set it; there is
/// one more bound than segments.
///
/// # Errors
/// [`LswbError::Dimension`] unless there is one more bound than segments;
/// [`LswbError::Segment`] if a profile fails for another reason than a too short distance,
/// [`LswbError::NoConvergence`] if the loop does not settle (never expected).
pub fn plan_speeds(
    segments: &[Segment],
    bounds: &[(f64, Option<SpeedLimit>)],
) -> Result<SpeedPlan, LswbError> {
    let n = segments.len();
    if bounds.len() != n + 1 {
        return Err(LswbError::Dimension {
            waypoint: 0,
            expected: n + 1,
            got: bounds.len(),
        });
    }
    let mut speeds: Vec<f64> = bounds.iter().map(|b| b.0).collect();
    let mut limited_by: Vec<Option<SpeedLimit>> = bounds.iter().map(|b| b.1).collect();
    let mut profiles: Vec<Option<Profile>> = vec![None; n];
    // Every speed within the r-limits of both segments it joins.
    for (i, seg) in segments.iter().enumerate() {
        for k in [i, i + 1] {
            if speeds[k] > seg.limits.vmax {
                // The blend bound already holds the segment's velocity limit up to rounding;
                // relabel only a real cut.
                if speeds[k] > seg.limits.vmax * (1.0 + 1e-12) {
                    limited_by[k] = Some(SpeedLimit::Velocity);
                }
                speeds[k] = seg.limits.vmax;
            }
        }
    }
    let budget = computation_budget(n);
    let mut computations = 0;
    let mut i = 0;
    while i < n {
        computations += 1;
        if computations > budget {
            return Err(LswbError::NoConvergence(computations));
        }
        let seg = &segments[i];
        let (vs, ve) = (speeds[i], speeds[i + 1]);
        let fail = |error: PtpError| LswbError::Segment {
            from: seg.from,
            to: seg.to,
            error,
        };
        if seg.travel == 0.0 {
            if ve > vs {
                speeds[i + 1] = vs;
                limited_by[i + 1] = Some(SpeedLimit::Accelerate);
            } else if vs > ve {
                if i == 0 {
                    return Err(LswbError::NoConvergence(computations));
                }
                speeds[i] = ve;
                limited_by[i] = Some(SpeedLimit::Decelerate);
                i -= 1;
                continue;
            }
            profiles[i] = None;
            i += 1;
            continue;
        }
        match time_optimal(&PtpProblem::new(seg.travel, vs, ve, seg.limits)) {
            Ok(profile) => {
                profiles[i] = Some(profile);
                i += 1;
            }
            Err(PtpError::TooShort { reachable_ve, .. }) if ve > vs => {
                // Not enough distance to accelerate: redefine the end velocity.
                speeds[i + 1] = reachable_ve;
                limited_by[i + 1] = Some(SpeedLimit::Accelerate);
            }
            Err(PtpError::TooShort { .. }) => {
                // Not enough distance to decelerate: redefine the begin velocity (the reversed
                // problem's reachable end velocity) and recalculate the previous segment.
                let reversed = time_optimal(&PtpProblem::new(seg.travel, ve, vs, seg.limits));
                let w = match reversed {
                    Err(PtpError::TooShort { reachable_ve, .. }) => reachable_ve,
                    // The reversed problem fits after all (rounding at the boundary): keep vs.
                    Ok(_) => vs,
                    Err(e) => return Err(fail(e)),
                };
                if w >= vs || i == 0 {
                    // No progress possible (never expected): report instead of looping.
                    return Err(fail(PtpError::NoConvergence {
                        what: "begin velocity redefinition",
                    }));
                }
                speeds[i] = w;
                limited_by[i] = Some(SpeedLimit::Decelerate);
                i -= 1;
            }
            Err(e) => return Err(fail(e)),
        }
    }
    Ok(SpeedPlan {
        speeds,
        limited_by,
        profiles,
        computations,
    })
}
