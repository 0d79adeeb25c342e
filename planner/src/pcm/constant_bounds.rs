//! A first jerk-limited motion along the path, simple and always valid: the 1-D time-optimal
//! rest-to-rest profile of `s` from 0 to 1 under **constant** bounds `ṡ ≤ V`, `|s̈| ≤ A`,
//! `|s⃛| ≤ J` (the thesis's point-to-point profile, Sec. 4.1, in the path parameter).
//!
//! In steps:
//!
//! 1. **Coupling bounds.** While `0 ≤ ṡ ≤ V`, `|s̈| ≤ A`, `|s⃛| ≤ J`, every row of every knot
//!    holds if
//!    * velocity: `V² ≤ x_max`;
//!    * acceleration: `|y_s| A + |y_ss| V² ≤ a` (a cone: `‖P_s‖ A + ‖P_ss‖ V² ≤ a`, by the
//!      triangle inequality);
//!    * jerk: `|y_s| J + 3|y_ss| V A + |y_sss| V³ ≤ j` (the same on a magnitude),
//!
//!    the coupling terms bounded by their largest values. A row with bounds `lo < 0 < hi`
//!    that are not symmetric uses `min(hi, −lo)`.
//! 2. **The largest V**: where `A` and `J` go to zero, `V` is bounded by every knot's
//!    `x_max`, `a/|y_ss|` and `j/|y_sss|`; no positive `V` is [`BoundsError::NoSpeed`]
//!    naming the knot.
//! 3. **Choose V and A** (then `J` is the largest the jerk rows allow) to minimise the
//!    profile's duration: a 20 × 20 scan of `V = α V_max`, `A = β A_max(V)` over `α, β ∈ (0, 1)`,
//!    then a pattern search with halving steps from the best point.
//! 4. Between the knots the limits are checked on the sampled motion by the planner, which
//!    scales the bounds down ([`ConstantBounds::slowed`]) until the checker accepts it.

use thiserror::Error;

use super::rows::{KnotRows, RowSource};
use crate::ptp::{Profile, PtpLimits, PtpProblem, time_optimal};

/// Why no constant-bounds motion exists.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum BoundsError {
    /// The limits at `s` allow no positive path speed.
    #[error("the limits allow no positive path speed at s = {s}")]
    NoSpeed {
        /// The knot's path parameter.
        s: f64,
    },
    /// No jerk row bounds `s⃛` (the job has no jerk limit that the path moves).
    #[error("no jerk limit bounds the motion along the path: give jerk limits")]
    NoJerkLimit,
    /// No row bounds `s̈` (the job has no acceleration limit that the path moves).
    #[error("no acceleration limit bounds the motion along the path: give acceleration limits")]
    NoAccelerationLimit,
    /// The 1-D profile could not be built.
    #[error("the profile along the path failed: {0}")]
    Profile(String),
}

/// The constant bounds and the profile they give.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstantBounds {
    /// `V`, the bound on `ṡ` (1/s).
    pub velocity: f64,
    /// `A`, the bound on `|s̈|` (1/s²).
    pub acceleration: f64,
    /// `J`, the bound on `|s⃛|` (1/s³).
    pub jerk: f64,
    /// The time-optimal rest-to-rest profile of `s` from 0 to 1 under them.
    pub profile: Profile,
    /// The knot (its `s`) whose rows give the largest `V` (step 2): where the path is hardest.
    pub speed_set_at: f64,
    /// The limit that sets the largest `V` there, with its derivative order (1 velocity,
    /// 2 acceleration, 3 jerk).
    pub speed_set_by: Option<(RowSource, u8)>,
}

impl ConstantBounds {
    /// The motion's duration, s.
    pub fn duration(&self) -> f64 {
        self.profile.duration()
    }

    /// The same path travelled slower by the time factor `lambda > 1`: `V/λ`, `A/λ²`, `J/λ³`
    /// (every velocity, acceleration and jerk along the path scales by `1/λ`, `1/λ²`, `1/λ³`).
    ///
    /// # Errors
    /// [`BoundsError::Profile`] when the profile cannot be built.
    pub fn slowed(&self, lambda: f64) -> Result<ConstantBounds, BoundsError> {
        let (v, a, j) = (
            self.velocity / lambda,
            self.acceleration / (lambda * lambda),
            self.jerk / (lambda * lambda * lambda),
        );
        Ok(ConstantBounds {
            velocity: v,
            acceleration: a,
            jerk: j,
            profile: profile(v, a, j).map_err(BoundsError::Profile)?,
            speed_set_at: self.speed_set_at,
            speed_set_by: self.speed_set_by,
        })
    }
}

/// The rest-to-rest profile of `s` from 0 to 1.
fn profile(v: f64, a: f64, j: f64) -> Result<Profile, String> {
    time_optimal(&PtpProblem::new(1.0, 0.0, 0.0, PtpLimits::new(v, a, j)))
        .map_err(|e| e.to_string())
}

/// The rows of all knots folded into the few numbers the bounds need (step 1).
struct Coupling {
    /// `(|a|, |b|, limit)` of every acceleration row and cone (norms for cones).
    acceleration: Vec<[f64; 3]>,
    /// `(|y_s|, |3 y_ss|, |y_sss|, limit)` of every jerk row and jerk cone.
    jerk: Vec<[f64; 4]>,
    /// `(limit, |3 y_ss|, |y_sss|) / |y_s|` of those with `y_s ≠ 0` (the ones that bound `J`;
    /// divided once here, as the search of step 3 evaluates `J_max` some 500 times).
    jerk_per_s: Vec<[f64; 3]>,
    /// The largest `V` (step 2), where it is smallest, and the limit (with its derivative
    /// order) that sets it there.
    v_max: f64,
    v_max_s: f64,
    v_max_source: Option<(RowSource, u8)>,
}

fn norm(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

impl Coupling {
    fn new(rows: &[KnotRows]) -> Coupling {
        let mut c = Coupling {
            acceleration: Vec::new(),
            jerk: Vec::new(),
            jerk_per_s: Vec::new(),
            v_max: f64::INFINITY,
            v_max_s: rows.first().map_or(0.0, |r| r.s),
            v_max_source: None,
        };
        for r in rows {
            // The knot's largest V and the limit that sets it.
            let mut v = r.x_max.max(0.0).sqrt();
            let mut source = r.x_max_source.map(|s| (s, 1));
            let mut tighten = |bound: f64, s: RowSource, order: u8| {
                if bound < v {
                    v = bound;
                    source = Some((s, order));
                }
            };
            for row in &r.linear {
                let limit = row.hi.min(-row.lo).max(0.0);
                c.acceleration.push([row.a.abs(), row.b.abs(), limit]);
                if row.b != 0.0 {
                    tighten((limit / row.b.abs()).sqrt(), row.source, 2);
                }
            }
            for cone in &r.cones {
                let (a, b) = (norm(&cone.a), norm(&cone.b));
                c.acceleration.push([a, b, cone.limit.max(0.0)]);
                if b > 0.0 {
                    tighten((cone.limit.max(0.0) / b).sqrt(), cone.source, 2);
                }
            }
            for row in &r.jerk {
                let limit = row.limit.max(0.0);
                c.jerk
                    .push([row.s.abs(), row.ss3.abs(), row.sss.abs(), limit]);
                if row.sss != 0.0 {
                    tighten((limit / row.sss.abs()).cbrt(), row.source, 3);
                }
            }
            for cone in &r.jerk_cones {
                let (s1, s2, s3) = (norm(&cone.s), norm(&cone.ss3), norm(&cone.sss));
                let limit = cone.limit.max(0.0);
                c.jerk.push([s1, s2, s3, limit]);
                if s3 > 0.0 {
                    tighten((limit / s3).cbrt(), cone.source, 3);
                }
            }
            if v < c.v_max {
                c.v_max = v;
                c.v_max_s = r.s;
                c.v_max_source = source;
            }
        }
        c.jerk_per_s = c
            .jerk
            .iter()
            .filter(|r| r[0] > 0.0)
            .map(|&[s, ss3, sss, limit]| [limit / s, ss3 / s, sss / s])
            .collect();
        c
    }

    /// The largest `A` at speed bound `v`: every acceleration row, and every jerk row's
    /// coupling term `3|y_ss| v A` below its limit.
    fn a_max(&self, v: f64) -> f64 {
        let mut a = f64::INFINITY;
        for &[ca, cb, limit] in &self.acceleration {
            if ca > 0.0 {
                a = a.min((limit - cb * v * v) / ca);
            }
        }
        for &[_, ss3, sss, limit] in &self.jerk {
            if ss3 > 0.0 && v > 0.0 {
                a = a.min((limit - sss * v * v * v) / (ss3 * v));
            }
        }
        a
    }

    /// The largest `J` at bounds `v`, `a`.
    fn j_max(&self, v: f64, a: f64) -> f64 {
        let (va, v3) = (v * a, v * v * v);
        self.jerk_per_s
            .iter()
            .fold(f64::INFINITY, |j, &[limit, ss3, sss]| {
                j.min(limit - ss3 * va - sss * v3)
            })
    }

    /// The bounds at the fractions `(α, β)` (step 3), or `None` where they are not all
    /// positive and finite; `a_max` is [`Coupling::a_max`] at `V = α V_max`.
    fn bounds(&self, alpha: f64, a_max: f64, beta: f64) -> Option<(f64, f64, f64)> {
        let v = alpha * self.v_max;
        let a = beta * a_max;
        let j = self.j_max(v, a);
        let ok = |x: f64| x.is_finite() && x > 0.0;
        (ok(v) && ok(a) && ok(j)).then_some((v, a, j))
    }

    /// The profile's duration at `(α, β)`, `+∞` where there is none.
    fn duration(&self, alpha: f64, a_max: f64, beta: f64) -> f64 {
        self.bounds(alpha, a_max, beta)
            .and_then(|(v, a, j)| profile(v, a, j).ok())
            .map_or(f64::INFINITY, |p| p.duration())
    }

    /// [`Coupling::a_max`] at `V = α V_max`.
    fn a_max_at(&self, alpha: f64) -> f64 {
        self.a_max(alpha * self.v_max)
    }
}

/// Points of the first scan per axis (step 3).
const SCAN: usize = 20;

/// Halvings of the pattern search's step (step 3).
const REFINE: usize = 24;

/// The constant bounds with the shortest profile (see the module docs).
///
/// # Errors
/// [`BoundsError`]: no positive speed (naming the knot), no acceleration or jerk limit that
/// bounds the path's motion.
pub fn constant_bounds(rows: &[KnotRows]) -> Result<ConstantBounds, BoundsError> {
    let c = Coupling::new(rows);
    if !(c.v_max.is_finite() && c.v_max > 0.0) {
        if c.v_max.is_infinite() {
            return Err(BoundsError::NoAccelerationLimit);
        }
        return Err(BoundsError::NoSpeed { s: c.v_max_s });
    }
    if !c.a_max(0.0).is_finite() {
        return Err(BoundsError::NoAccelerationLimit);
    }
    if !c.j_max(0.0, 0.0).is_finite() {
        return Err(BoundsError::NoJerkLimit);
    }
    // `A_max(V)` depends on `α` alone: once per `α` (the rows are many, the profiles cheap).
    let mut best = (f64::INFINITY, 0.5, 0.5);
    for i in 1..=SCAN {
        let alpha = i as f64 / (SCAN + 1) as f64;
        let a_max = c.a_max_at(alpha);
        for k in 1..=SCAN {
            let beta = k as f64 / (SCAN + 1) as f64;
            let t = c.duration(alpha, a_max, beta);
            if t < best.0 {
                best = (t, alpha, beta);
            }
        }
    }
    if !best.0.is_finite() {
        return Err(BoundsError::NoSpeed { s: c.v_max_s });
    }
    let mut step = 0.5 / (SCAN + 1) as f64;
    let mut best_a_max = c.a_max_at(best.1);
    for _ in 0..REFINE {
        let mut moved = false;
        for (da, db) in [(step, 0.0), (-step, 0.0), (0.0, step), (0.0, -step)] {
            let (alpha, beta) = (best.1 + da, best.2 + db);
            if !(alpha > 0.0 && alpha < 1.0 && beta > 0.0 && beta < 1.0) {
                continue;
            }
            let a_max = if da == 0.0 {
                best_a_max
            } else {
                c.a_max_at(alpha)
            };
            let t = c.duration(alpha, a_max, beta);
            if t < best.0 {
                best = (t, alpha, beta);
                best_a_max = a_max;
                moved = true;
            }
        }
        if !moved {
            step *= 0.5;
        }
    }
    let Some((v, a, j)) = c.bounds(best.1, best_a_max, best.2) else {
        return Err(BoundsError::NoSpeed { s: c.v_max_s });
    };
    Ok(ConstantBounds {
        velocity: v,
        acceleration: a,
        jerk: j,
        profile: profile(v, a, j).map_err(BoundsError::Profile)?,
        speed_set_at: c.v_max_s,
        speed_set_by: c.v_max_source,
    })
}
