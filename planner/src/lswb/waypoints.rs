//! The waypoint checks of thesis Sec. 4.3 ("Check waypoints" in Fig. 4.3) and the report of
//! every adjustment they make.
//!
//! In order:
//!
//! 1. The first and the last waypoint (pick and place location) and every waypoint with a zero
//!    radius are stops: the velocity there is zero. A radius at the first or last waypoint is
//!    set to 0 ([`Adjustment::EndpointStop`]); a radius too small to blend with
//!    ([`COINCIDENT_TOLERANCE`]) is set to 0 as well ([`Adjustment::NegligibleRadius`]).
//! 2. Two consecutive waypoints that lie on each other: the one with the larger blend radius is
//!    deleted ([`Adjustment::Coincident`]). The first and the last waypoint are never deleted in
//!    favour of an intermediate one; on equal radii the later one goes.
//! 3. Blend spheres of consecutive waypoints that intersect, `‖pᵢ₊₁ − pᵢ‖ < εᵢ + εᵢ₊₁` (4.40),
//!    are shrunk in their original ratio `ε* = εᵢ/(εᵢ₊₁ + εᵢ)` (4.41):
//!    `εᵢ,new = ε*‖pᵢ₊₁ − pᵢ‖` (4.42), `εᵢ₊₁,new = (1 − ε*)‖pᵢ₊₁ − pᵢ‖` (4.43)
//!    ([`Adjustment::Intersecting`]). Spheres may touch: the linear segment between them then has
//!    zero length and the two blends follow each other directly.
//! 4. Beyond the thesis: with a stop as neighbour, (4.41) would give the whole line to the
//!    blend, which would then have to end at rest on the stop — a blend cannot (its speed is
//!    positive). A blend sphere therefore takes at most [`STOP_SHARE`] of the line to a
//!    neighbouring stop ([`Adjustment::BeforeStop`]), so the segment there can decelerate.
//!    And a sphere that (4.42)/(4.43) shrank below [`MIN_BLEND_SHARE`] of its shorter line
//!    becomes a stop ([`Adjustment::NegligibleRadius`]): such a blend could only be passed at a
//!    crawl (its speed bound vanishes with the radius), and a larger blend touching it would
//!    have to crawl as well.
//!
//! Distances and radii are measured in the first `sphere_dims` coordinates (the position for a
//! Cartesian task, every joint in joint space); waypoints coincide when all coordinates agree
//! (a pose robot may turn on the spot: such a segment has zero positional length, so (4.42)
//! shrinks the spheres at both its ends to 0 and it is travelled between two stops).

use std::fmt;

use crate::numeric::Short;

use super::error::LswbError;

/// Two waypoints closer than this (relative to `max(1, largest |coordinate|)`) coincide, and a
/// blend radius below it counts as zero.
pub const COINCIDENT_TOLERANCE: f64 = 1e-12;

/// The largest share of the line to a neighbouring stop a blend sphere may take (step 4 of the
/// module docs; not in the thesis).
pub const STOP_SHARE: f64 = 0.5;

/// A blend radius below this share of the shorter of its two lines is made a stop (step 4 of
/// the module docs; not in the thesis).
pub const MIN_BLEND_SHARE: f64 = 1e-6;

/// How a blended waypoint is passed (Sec. 4.3): the shape of its blend.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Transition {
    /// NORMAL: the blend stays inside the triangle of the corner.
    Normal,
    /// SPECIAL: the blend passes through the waypoint itself.
    Special,
}

/// A waypoint as the planner takes it: a point of the motion's space (task vector or joint
/// vector), a blend radius and the transition shape (thesis Sec. 4.3).
#[derive(Debug, Clone, PartialEq)]
pub struct LswbWaypoint {
    /// Coordinates (m and rad for a task vector; rad or m per joint in joint space).
    pub point: Vec<f64>,
    /// Blend sphere radius `ε` (in the units of the first `sphere_dims` coordinates); 0 = stop.
    pub blend: f64,
    /// NORMAL or SPECIAL transition shape (Sec. 4.3).
    pub transition: Transition,
}

impl LswbWaypoint {
    /// A waypoint from its parts.
    pub fn new(point: Vec<f64>, blend: f64, transition: Transition) -> LswbWaypoint {
        LswbWaypoint {
            point,
            blend,
            transition,
        }
    }
}

/// One change the waypoint checks of Sec. 4.3 made. Indices are 0-based into the caller's
/// waypoint list; `Display` numbers waypoints from 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Adjustment {
    /// The first or last waypoint is a stop: its radius was set to 0 (Sec. 4.3).
    EndpointStop {
        /// Waypoint, 0-based.
        waypoint: usize,
        /// The radius given.
        radius: f64,
    },
    /// A radius below [`COINCIDENT_TOLERANCE`], or below [`MIN_BLEND_SHARE`] of its shorter line
    /// after shrinking, was set to 0 (a stop).
    NegligibleRadius {
        /// Waypoint, 0-based.
        waypoint: usize,
        /// The radius given.
        radius: f64,
    },
    /// Two consecutive waypoints lie on each other; the one with the larger radius was deleted
    /// (Sec. 4.3).
    Coincident {
        /// The deleted waypoint, 0-based.
        dropped: usize,
        /// The waypoint kept in its place, 0-based.
        kept: usize,
        /// Radius of the deleted waypoint.
        radius: f64,
    },
    /// Intersecting blend spheres (4.40): this waypoint's radius was shrunk by (4.42)/(4.43).
    Intersecting {
        /// Waypoint, 0-based.
        waypoint: usize,
        /// The neighbour whose sphere it intersected, 0-based.
        neighbour: usize,
        /// Radius before.
        from: f64,
        /// Radius after.
        to: f64,
    },
    /// The sphere reached too far towards a neighbouring stop: shrunk to [`STOP_SHARE`] of the
    /// line to it.
    BeforeStop {
        /// Waypoint, 0-based.
        waypoint: usize,
        /// The stop, 0-based.
        stop: usize,
        /// Radius before.
        from: f64,
        /// Radius after.
        to: f64,
    },
}

impl Adjustment {
    /// The same adjustment with every waypoint index `i` replaced by `map(i)` (the indices of a
    /// longer list the waypoints were taken from).
    pub fn remapped(self, map: impl Fn(usize) -> usize) -> Adjustment {
        match self {
            Adjustment::EndpointStop { waypoint, radius } => Adjustment::EndpointStop {
                waypoint: map(waypoint),
                radius,
            },
            Adjustment::NegligibleRadius { waypoint, radius } => Adjustment::NegligibleRadius {
                waypoint: map(waypoint),
                radius,
            },
            Adjustment::Coincident {
                dropped,
                kept,
                radius,
            } => Adjustment::Coincident {
                dropped: map(dropped),
                kept: map(kept),
                radius,
            },
            Adjustment::Intersecting {
                waypoint,
                neighbour,
                from,
                to,
            } => Adjustment::Intersecting {
                waypoint: map(waypoint),
                neighbour: map(neighbour),
                from,
                to,
            },
            Adjustment::BeforeStop {
                waypoint,
                stop,
                from,
                to,
            } => Adjustment::BeforeStop {
                waypoint: map(waypoint),
                stop: map(stop),
                from,
                to,
            },
        }
    }
}

impl fmt::Display for Adjustment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Radii in notes to six significant digits (float noise is no information).
        match *self {
            Adjustment::EndpointStop { waypoint, radius } => write!(
                f,
                "waypoints[{waypoint}]: blend radius {} ignored, the first and last waypoints are stops",
                Short(radius)
            ),
            Adjustment::NegligibleRadius { waypoint, radius } => write!(
                f,
                "waypoints[{waypoint}]: blend radius {radius:e} is negligible, the waypoint is a stop"
            ),
            Adjustment::Coincident {
                dropped,
                kept,
                radius,
            } => write!(
                f,
                "waypoints[{dropped}] (blend radius {}) lies on waypoints[{kept}] and was merged into it",
                Short(radius)
            ),
            Adjustment::Intersecting {
                waypoint,
                neighbour,
                from,
                to,
            } => write!(
                f,
                "waypoints[{waypoint}]: blend sphere intersects the one of waypoints[{neighbour}], radius {} -> {} (4.40)-(4.43)",
                Short(from),
                Short(to)
            ),
            Adjustment::BeforeStop {
                waypoint,
                stop,
                from,
                to,
            } => write!(
                f,
                "waypoints[{waypoint}]: blend sphere reaches towards the stop at waypoints[{stop}], radius {} -> {}",
                Short(from),
                Short(to)
            ),
        }
    }
}

/// A waypoint that passed the checks.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedWaypoint {
    /// Its index in the caller's list, 0-based.
    pub index: usize,
    /// Coordinates.
    pub point: Vec<f64>,
    /// Blend radius after the checks (0 = stop).
    pub radius: f64,
    /// Transition shape.
    pub transition: Transition,
}

/// The result of [`check_waypoints`].
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedWaypoints {
    /// The waypoints kept, in order (at least 2; the first and last with radius 0).
    pub waypoints: Vec<CheckedWaypoint>,
    /// For every input waypoint, the index in `waypoints` of the one it became (itself, or the
    /// coincident waypoint kept in its place).
    pub kept_as: Vec<usize>,
    /// Every adjustment, in the order made.
    pub adjustments: Vec<Adjustment>,
}

/// Euclidean norm of `a[..n] − b[..n]`.
pub(super) fn distance(a: &[f64], b: &[f64], n: usize) -> f64 {
    a[..n]
        .iter()
        .zip(&b[..n])
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// The checks of Sec. 4.3 on `input` (see the module docs): every point must have `dim`
/// coordinates; distances and radii use the first `sphere_dims` of them.
///
/// # Errors
/// [`LswbError`] for fewer than 2 waypoints, a wrong dimension, a coordinate that is not finite,
/// a radius that is negative or not finite, or waypoints that all coincide.
pub fn check_waypoints(
    input: &[LswbWaypoint],
    dim: usize,
    sphere_dims: usize,
) -> Result<CheckedWaypoints, LswbError> {
    let n = input.len();
    if n < 2 {
        return Err(LswbError::TooFewWaypoints(n));
    }
    let sphere_dims = sphere_dims.min(dim);
    let mut scale = 1.0f64;
    for (i, w) in input.iter().enumerate() {
        if w.point.len() != dim {
            return Err(LswbError::Dimension {
                waypoint: i,
                expected: dim,
                got: w.point.len(),
            });
        }
        for (axis, &value) in w.point.iter().enumerate() {
            if !value.is_finite() {
                return Err(LswbError::NonFinite {
                    waypoint: i,
                    axis,
                    value,
                });
            }
            scale = scale.max(value.abs());
        }
        if !w.blend.is_finite() || w.blend < 0.0 {
            return Err(LswbError::InvalidRadius {
                waypoint: i,
                radius: w.blend,
            });
        }
    }
    let tol = COINCIDENT_TOLERANCE * scale;
    let mut adjustments = Vec::new();

    // 1. Stops: the first and last waypoint, and negligible radii.
    let radius_of = |i: usize, adjustments: &mut Vec<Adjustment>| -> f64 {
        let r = input[i].blend;
        if (i == 0 || i == n - 1) && r > 0.0 {
            adjustments.push(Adjustment::EndpointStop {
                waypoint: i,
                radius: r,
            });
            0.0
        } else if r > 0.0 && r <= tol {
            adjustments.push(Adjustment::NegligibleRadius {
                waypoint: i,
                radius: r,
            });
            0.0
        } else {
            r
        }
    };

    // 2. Coincident waypoints. `merged[i]` is the input waypoint `i` became.
    let mut kept: Vec<CheckedWaypoint> = Vec::with_capacity(n);
    let mut merged: Vec<usize> = (0..n).collect();
    for (i, w) in input.iter().enumerate() {
        let radius = radius_of(i, &mut adjustments);
        let mut candidate = CheckedWaypoint {
            index: i,
            point: w.point.clone(),
            radius,
            transition: w.transition,
        };
        let mut keep_candidate = true;
        while let Some(last) = kept.last() {
            if distance(&last.point, &candidate.point, dim) > tol {
                break;
            }
            let endpoint = |k: usize| k == 0 || k == n - 1;
            let drop_last = if endpoint(last.index) {
                false
            } else if endpoint(candidate.index) {
                true
            } else {
                last.radius > candidate.radius
            };
            if drop_last {
                let Some(last) = kept.pop() else { break };
                adjustments.push(Adjustment::Coincident {
                    dropped: last.index,
                    kept: candidate.index,
                    radius: last.radius,
                });
                merged[last.index] = candidate.index;
            } else {
                adjustments.push(Adjustment::Coincident {
                    dropped: candidate.index,
                    kept: last.index,
                    radius: candidate.radius,
                });
                merged[candidate.index] = last.index;
                keep_candidate = false;
                break;
            }
        }
        if keep_candidate {
            // A dropped endpoint never happens; an intermediate waypoint kept in place of the
            // last one would still be the last: make it a stop.
            if i == n - 1 {
                candidate.radius = 0.0;
            }
            kept.push(candidate);
        } else if i == n - 1
            && let Some(last) = kept.last_mut()
            && last.radius > 0.0
        {
            // The last waypoint was merged into an intermediate one (impossible by the rule
            // above, kept for safety): the motion must still end at rest.
            last.radius = 0.0;
        }
    }
    if kept.len() < 2 {
        return Err(LswbError::AllCoincident(n));
    }

    // 3./4. Intersecting spheres (4.40)–(4.43), and spheres reaching towards a stop. Radii only
    // shrink, so repeated passes settle; a pass that changes nothing ends the loop.
    for _pass in 0..=2 * kept.len() {
        let mut changed = false;
        for k in 1..kept.len() - 1 {
            let r = kept[k].radius;
            let line = distance(&kept[k - 1].point, &kept[k].point, sphere_dims).min(distance(
                &kept[k].point,
                &kept[k + 1].point,
                sphere_dims,
            ));
            if r > 0.0 && r < MIN_BLEND_SHARE * line {
                adjustments.push(Adjustment::NegligibleRadius {
                    waypoint: kept[k].index,
                    radius: r,
                });
                kept[k].radius = 0.0;
                changed = true;
            }
        }
        for k in 0..kept.len() - 1 {
            let d = distance(&kept[k].point, &kept[k + 1].point, sphere_dims);
            let (ra, rb) = (kept[k].radius, kept[k + 1].radius);
            let (na, nb) = if ra == 0.0 || rb == 0.0 {
                let cap = STOP_SHARE * d;
                (ra.min(cap), rb.min(cap))
            } else if d < ra + rb {
                // (4.41)–(4.43).
                let share = ra / (rb + ra);
                (share * d, (1.0 - share) * d)
            } else {
                (ra, rb)
            };
            let stop_case = ra == 0.0 || rb == 0.0;
            for (idx, old, new, other) in [(k, ra, na, k + 1), (k + 1, rb, nb, k)] {
                if new < old {
                    changed = true;
                    let (waypoint, neighbour) = (kept[idx].index, kept[other].index);
                    adjustments.push(if stop_case {
                        Adjustment::BeforeStop {
                            waypoint,
                            stop: neighbour,
                            from: old,
                            to: new,
                        }
                    } else {
                        Adjustment::Intersecting {
                            waypoint,
                            neighbour,
                            from: old,
                            to: new,
                        }
                    });
                    kept[idx].radius = if new <= tol { 0.0 } else { new };
                }
            }
        }
        if !changed {
            break;
        }
    }

    // Map every input waypoint to its index among the kept ones.
    let mut position = vec![usize::MAX; n];
    for (k, w) in kept.iter().enumerate() {
        position[w.index] = k;
    }
    let kept_as = (0..n)
        .map(|i| {
            let mut r = i;
            // Follow merges (each points to a waypoint kept at the time; chains are short).
            for _ in 0..n {
                if position[r] != usize::MAX {
                    break;
                }
                r = merged[r];
            }
            position[r].min(kept.len() - 1)
        })
        .collect();
    Ok(CheckedWaypoints {
        waypoints: kept,
        kept_as,
        adjustments,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wp(p: [f64; 3], r: f64) -> LswbWaypoint {
        LswbWaypoint::new(p.to_vec(), r, Transition::Normal)
    }

    #[test]
    fn coincident_and_intersecting() {
        let input = [
            wp([0.0, 0.0, 0.0], 0.3),
            wp([1.0, 0.0, 0.0], 0.6),
            wp([1.0, 0.0, 0.0], 0.2),
            wp([1.0, 1.0, 0.0], 0.6),
            wp([2.0, 1.0, 0.0], 0.0),
        ];
        let c = match check_waypoints(&input, 3, 3) {
            Ok(c) => c,
            Err(e) => panic!("{e}"),
        };
        let idx: Vec<usize> = c.waypoints.iter().map(|w| w.index).collect();
        assert_eq!(idx, vec![0, 2, 3, 4]);
        assert_eq!(c.kept_as, vec![0, 1, 1, 2, 3]);
        assert_eq!(c.waypoints[0].radius, 0.0);
        // 2 (0.2) and 3 (0.6) at distance 1: no intersection; 3 is next to the stop 4 at
        // distance 1: at most 0.5.
        assert_eq!(c.waypoints[1].radius, 0.2);
        assert_eq!(c.waypoints[2].radius, 0.5);
        assert!(matches!(
            c.adjustments[0],
            Adjustment::EndpointStop { waypoint: 0, .. }
        ));
        assert!(c.adjustments.iter().any(|a| matches!(
            a,
            Adjustment::Coincident {
                dropped: 1,
                kept: 2,
                ..
            }
        )));
    }
}
