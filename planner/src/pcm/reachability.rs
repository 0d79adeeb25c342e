//! The acceleration-limited time-optimal motion along the path (jerk unbounded), by
//! reachability analysis on the knots (Pham and Pham's TOPP-RA; the thesis's Sec. 5.4 finds
//! the same optimum by integrating switching curves).
//!
//! With `x = ṡ²` at knot `k` and `u = s̈` constant on the interval to knot `k + 1`,
//! `x_{k+1} = x_k + 2Δ_k u_k` exactly. The limits at knot `k` ([`KnotRows`]) hold for
//! `(x_k, u_k)`. In steps:
//!
//! 1. **Maximum velocity curve**: per knot, the largest `x` for which some `u` satisfies the
//!    rows (one small program per knot; the thesis's (5.32) takes `s̈ = 0`, which lies below
//!    it where an acceleration row couples `x` and `u`).
//! 2. **Controllable sets**, backward: `K_N = {0}` (the path ends at rest); `K_k` is the set
//!    of `x_k` from which some admissible `u_k` reaches `K_{k+1}`: two programs per knot
//!    (largest and smallest `x`) with the extra row `lo_{k+1} ≤ x + 2Δ_k u ≤ hi_{k+1}`.
//!    Each set is then **cut where its states stop paying** (`set_top`): the greedy pass
//!    of step 3 is optimal because a higher `x_k` never reaches a lower `x_{k+1}` — true in
//!    continuous time, not always on the knots. The best landing from `x_k`,
//!    `y(x_k) = max x_k + 2Δ_k u_k`, is concave in `x_k` (the admissible `(x, u)` are
//!    convex); where an acceleration row's coupling term `y_ss x` outgrows `y_s u` over an
//!    interval (`|y_ss / y_s| > 1/(2Δ_k)`: few knots on a curved path, a path turning back
//!    with `y_s ≈ 0`), `y` falls again towards the top of `K_k`, down to the state whose
//!    only admissible `u_k` stops at knot `k + 1`. A pass riding those tops stops at a knot,
//!    and stops for good at the last ones (`x_{N−1} = x_N = 0`: an interval at rest, an
//!    endless motion). So `K_k` ends at the largest `x_k` whose landing is the best of the
//!    set's: on the set cut there `y` is nondecreasing, the pass's `x_k` bounds every other
//!    motion's from above knot by knot (by induction), its duration is the least, and it
//!    never comes to rest before the end (`y > 0` on the whole set, by concavity, for limits
//!    that admit `x = u = 0`). Where every row has `2Δ_k y_ss / y_s ≤ 1`, `y` rises up to the
//!    top and nothing is cut (no program needed); else up to three more programs decide it.
//! 3. **Forward pass**: from `x_0 = 0`, the largest admissible `u_k` that stays in
//!    `K_{k+1}` (a program in `u` alone, `x` fixed), then `x_{k+1} = x_k + 2Δ_k u_k`. At a
//!    set's end that program can come out empty by rounding alone (the top of `K_k` is a
//!    vertex where one `u` is admissible, found by a 2-D program at another scale): then the
//!    largest admissible `x ≤ x_k` and its `u` are taken, within 1e-5 of `x_k`.
//! 4. **Duration** `Σ 2Δ_k / (√x_k + √x_{k+1})`, exact for constant `u` per interval.
//!
//! **What the duration is: an estimate, not a bound.** It is the optimum of the discretised
//! problem — the time-optimal control problem of thesis Sec. 5.3 ((5.47)–(5.53), cost (5.49))
//! with the jerk unbounded, its limits (5.9)–(5.46) imposed at the knots only and `s̈`
//! constant on each interval. The continuous acceleration-limited optimum is a lower bound on
//! every jerk-limited motion (the jerk limits only remove motions), and this duration tends to
//! it as the knots are refined, but on a given grid it can lie on either side of it: the rows
//! between the knots are not imposed (which makes it smaller), and the motion must keep one
//! `s̈` over a whole interval and meet the rows of knot `k` with that `s̈` at `x_k` (which
//! makes it larger). On few knots the second wins by far: the helix of
//! `robots/jobs/scorbot-helix.toml` with `knots = 4` gives 6.368 s for a motion that the
//! checker accepts at 5.065 s. Relaxations that would make it a guaranteed bound (each
//! interval's rows widened by the states its `s̈` can reach, the duration of an interval by
//! the fastest speed envelope its ends allow) were measured: at the default 200 knots they
//! come out 3–5 % below this estimate on the spiral (`xy-stage-spiral.toml`), 1–2 % on a
//! Scorbot spline and 0.2 % on the helix, where the estimate itself moves by at most 5e-4
//! from `N` to `2N`;
//! and a guaranteed bound would also need bounds on the path's derivatives between the knots,
//! which the grid does not give. So [`plan`] reports it as an estimate with its change from
//! `N` to `2N` knot intervals, the measure of its discretisation error.
//!
//! [`plan`]: crate::plan::plan

use thiserror::Error;

use super::rows::{KnotRows, LinearRow, RowSource};
use super::solver::{KnotLp, KnotOptimum, KnotSolver, SolverError};

/// The cap on `x = ṡ²` where no velocity row bounds it; a maximum velocity curve that reaches
/// it is [`ReachError::Unbounded`].
pub const X_CAP: f64 = 1e12;

/// Why the acceleration-limited motion could not be found.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ReachError {
    /// Nothing bounds the path speed at `s` (no velocity limit and no acceleration row that
    /// bounds `x`).
    #[error("nothing bounds the path speed at s = {s}: give velocity limits")]
    Unbounded {
        /// The knot's path parameter.
        s: f64,
    },
    /// The limits force the path to stop at `s` (the maximum velocity curve is zero there, on
    /// an interval), so it cannot be followed in finite time.
    #[error("the limits allow no motion at s = {s} (the path would have to stop there)")]
    Stop {
        /// The knot's path parameter.
        s: f64,
    },
    /// No admissible motion reaches rest at the end from `s` (not expected with the
    /// symmetric limits of a job: `x = u = 0` is always admissible).
    #[error("no admissible motion from s = {s} comes to rest at the end of the path")]
    Uncontrollable {
        /// The knot's path parameter.
        s: f64,
    },
    /// A per-knot solver failed.
    #[error("the per-knot solver failed at s = {s}: {error}")]
    Solver {
        /// The knot's path parameter.
        s: f64,
        /// The solver's error.
        error: SolverError,
    },
    /// Fewer than two knots.
    #[error("reachability needs at least 2 knots, got {0}")]
    TooFewKnots(usize),
    /// Planning was cancelled.
    #[error("cancelled")]
    Cancelled,
}

/// The acceleration-limited time-optimal motion on the knots, with the curves it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct AccelerationLimited {
    /// The knots' path parameters.
    pub s: Vec<f64>,
    /// `x_k = ṡ²` of the motion at every knot.
    pub x: Vec<f64>,
    /// `u_k = s̈` on every interval (one fewer than knots).
    pub u: Vec<f64>,
    /// The controllable sets `[lo_k, hi_k]` of `x` per knot.
    pub controllable: Vec<[f64; 2]>,
    /// The maximum velocity curve: per knot the largest admissible `x`.
    pub max_velocity: Vec<f64>,
    /// Per knot, the limit that gives `max_velocity` when it is a velocity row (`None` when
    /// an acceleration row couples the speed there).
    pub velocity_source: Vec<Option<RowSource>>,
    /// The motion's duration, s: an estimate of the continuous acceleration-limited optimum,
    /// not a bound (see the module docs).
    pub duration: f64,
}

/// A finite box for `u` at a knot whose `x` stays in `[0, x_hi]` and whose next knot's set
/// ends at `next_hi`: no admissible `u` leaves it (`x + 2Δu` must land in `[0, next_hi]`).
fn u_box(x_hi: f64, next_hi: f64, delta: f64) -> (f64, f64) {
    let u = (x_hi + next_hi) / (2.0 * delta) * 1.01 + 1.0;
    (-u, u)
}

/// Step 1: the maximum velocity curve (see the module docs).
///
/// # Errors
/// [`ReachError::Unbounded`] where nothing bounds `x`, [`ReachError::Solver`].
pub fn max_velocity_curve(
    rows: &[KnotRows],
    solver: &mut dyn KnotSolver,
) -> Result<Vec<f64>, ReachError> {
    let delta = min_spacing(rows)?;
    rows.iter()
        .map(|r| {
            let cap = r.x_max.min(X_CAP);
            // Without the next knot's set, `u` is bounded by the rows alone; the box only
            // keeps the program finite (a change of the whole speed range in a thousandth of
            // the smallest interval).
            let u = 1e3 * cap.max(1.0) / delta;
            let lp = KnotLp {
                rows: r,
                extra: &[],
                x_range: (0.0, cap),
                u_range: (-u, u),
                objective: [1.0, 0.0],
            };
            let x = solve(solver, &lp, r.s)?
                .map(|o| o.x.clamp(0.0, cap))
                .ok_or(ReachError::Uncontrollable { s: r.s })?;
            if x >= X_CAP * (1.0 - 1e-9) {
                return Err(ReachError::Unbounded { s: r.s });
            }
            Ok(x)
        })
        .collect()
}

/// The smallest knot interval (and the check that there are at least two knots).
fn min_spacing(rows: &[KnotRows]) -> Result<f64, ReachError> {
    if rows.len() < 2 {
        return Err(ReachError::TooFewKnots(rows.len()));
    }
    Ok(rows
        .windows(2)
        .map(|w| w[1].s - w[0].s)
        .fold(f64::INFINITY, f64::min))
}

fn solve(
    solver: &mut dyn KnotSolver,
    lp: &KnotLp<'_>,
    s: f64,
) -> Result<Option<super::solver::KnotOptimum>, ReachError> {
    solver
        .solve(lp)
        .map_err(|error| ReachError::Solver { s, error })
}

/// Step 2: the controllable sets, backward from rest at the end (see the module docs).
///
/// # Errors
/// [`ReachError::Uncontrollable`] (not expected for symmetric limits), [`ReachError::Solver`].
pub fn controllable_sets(
    rows: &[KnotRows],
    max_velocity: &[f64],
    solver: &mut dyn KnotSolver,
    cancelled: &dyn Fn() -> bool,
) -> Result<Vec<[f64; 2]>, ReachError> {
    let n = rows.len();
    min_spacing(rows)?;
    let mut sets = vec![[0.0, 0.0]; n];
    for k in (0..n - 1).rev() {
        if cancelled() {
            return Err(ReachError::Cancelled);
        }
        let delta = rows[k + 1].s - rows[k].s;
        let [lo, hi] = sets[k + 1];
        let extra = [LinearRow {
            a: 2.0 * delta,
            b: 1.0,
            lo,
            hi,
            source: RowSource::NextKnot,
        }];
        let mut lp = KnotLp {
            rows: &rows[k],
            extra: &extra,
            x_range: (0.0, max_velocity[k]),
            u_range: u_box(max_velocity[k], hi, delta),
            objective: [1.0, 0.0],
        };
        let s = rows[k].s;
        let mut top = solve(solver, &lp, s)?.ok_or(ReachError::Uncontrollable { s })?;
        lp.objective = [-1.0, 0.0];
        let bottom = solve(solver, &lp, s)?.ok_or(ReachError::Uncontrollable { s })?;
        if top.x < BOX_SHARE * max_velocity[k] {
            // The box is far larger than the set (at a cusp of the path, where y_s ≈ 0 lets
            // the maximum velocity curve soar): its vertex is found to the rounding of the
            // box. Once more in a box of the set's size, to the set's own.
            let x_hi = (2.0 * top.x + BOX_SHARE * max_velocity[k]).min(max_velocity[k]);
            lp.x_range = (0.0, x_hi);
            lp.u_range = u_box(x_hi, hi, delta);
            lp.objective = [1.0, 0.0];
            if let Some(again) = solve(solver, &lp, s)? {
                top = again;
            }
        }
        let hi = set_top(&mut lp, top, max_velocity[k], [lo, hi], delta, solver)?;
        sets[k] = [bottom.x.clamp(0.0, hi), hi];
    }
    Ok(sets)
}

/// A set whose top is below this share of its box (the maximum velocity curve) is solved
/// again in a box of its own size ([`controllable_sets`]).
const BOX_SHARE: f64 = 1e-6;

/// How far below `x_k` (relative) the forward pass takes the largest admissible state when
/// the program at `x_k` came out empty by rounding. The set's top is a vertex its program
/// finds to the rounding of its box, which can be [`BOX_SHARE`]⁻¹ times the set (and whose
/// lines can be near parallel at a cusp of the path: there 1e-7 of the top was seen).
const ROUNDING_DROP: f64 = 1e-5;

/// Relative tolerance of [`set_top`] on landings (the sets' ends come from programs solved to
/// rounding, [`FEASIBILITY_TOL`](super::solver::FEASIBILITY_TOL), relative to scales that can
/// be far larger than the landing).
const LANDING_TOL: f64 = 1e-9;

/// The top of `K_k` cut where its states stop paying (step 2 of the module docs): the
/// largest `x` of the set (`vertex`, the optimum of its program, `x` at most `max_velocity`)
/// when the best landing from it is the best of all; else the largest `x` whose landing is.
///
/// `lp` is the set's program at knot `k` (its rows, the next knot's row with the set
/// `[lo, hi]` of knot `k + 1`, its box); its objective and `x` range are changed.
fn set_top(
    lp: &mut KnotLp<'_>,
    vertex: KnotOptimum,
    max_velocity: f64,
    [lo, hi]: [f64; 2],
    delta: f64,
    solver: &mut dyn KnotSolver,
) -> Result<f64, ReachError> {
    let s = lp.rows.s;
    let top = vertex.x.clamp(0.0, max_velocity);
    // The best landing is `min(x + 2Δ U_r(x), hi)` over the rows' upper bounds `U_r` on `u`,
    // of slope `−b/a`: nondecreasing in `x` — nothing to cut — when `2Δ b/a ≤ 1` for every
    // row (the usual case; no program needed). A cone `‖a u + b x‖ ≤ l` whose `b` is
    // parallel to `a` (a straight path: `b = 0`) bounds `u` along a line of slope
    // `−(a·b)/|a|²`; another's bound on `u` falls ever faster near its top.
    let steady = |a: f64, b: f64| a == 0.0 || 2.0 * delta * b / a <= 1.0;
    let cone_steady = |c: &super::rows::ConeRow| {
        let dot = |p: &[f64; 3], q: &[f64; 3]| p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
        let (aa, ab, bb) = (dot(&c.a, &c.a), dot(&c.a, &c.b), dot(&c.b, &c.b));
        aa == 0.0 || (aa * bb - ab * ab <= 1e-12 * aa * bb && steady(aa, ab))
    };
    if lp.rows.linear.iter().all(|r| steady(r.a, r.b)) && lp.rows.cones.iter().all(cone_steady) {
        return Ok(top);
    }
    let tol = LANDING_TOL * hi.max(top).max(f64::MIN_POSITIVE);
    if vertex.x + 2.0 * delta * vertex.u >= hi - tol {
        // The top's own vertex lands at the top of the next set (the usual case).
        return Ok(top);
    }
    // The best landing from the top: the largest u there (x fixed), or where that program is
    // empty by rounding (the top is a vertex), the vertex's own.
    let x_range = lp.x_range;
    lp.x_range = (top, top);
    lp.objective = [0.0, 1.0];
    let from_top = solve(solver, lp, s)?.map_or(vertex.x + 2.0 * delta * vertex.u, |o| {
        top + 2.0 * delta * o.u
    });
    lp.x_range = x_range;
    if from_top >= hi - tol {
        // It lands at the top of the next set: no state lands higher.
        return Ok(top);
    }
    // The best landing of all.
    lp.objective = [1.0, 2.0 * delta];
    let Some(best) = solve(solver, lp, s)? else {
        return Ok(top);
    };
    let best_landing = best.x + 2.0 * delta * best.u;
    if from_top >= best_landing - tol {
        return Ok(top);
    }
    // The largest x that still lands there.
    let extra = [LinearRow {
        a: 2.0 * delta,
        b: 1.0,
        lo: (best_landing - tol).max(lo),
        hi,
        source: RowSource::NextKnot,
    }];
    let cut = KnotLp {
        rows: lp.rows,
        extra: &extra,
        x_range: lp.x_range,
        u_range: lp.u_range,
        objective: [1.0, 0.0],
    };
    let x = solve(solver, &cut, s)?.map_or(best.x, |o| o.x.max(best.x));
    Ok(x.clamp(0.0, top))
}

/// Step 3: the forward pass from rest (see the module docs): `(x, u)`.
///
/// # Errors
/// [`ReachError::Uncontrollable`] where no admissible `u` keeps the motion controllable (a
/// rounding failure of the sets), [`ReachError::Solver`].
pub fn forward_pass(
    rows: &[KnotRows],
    sets: &[[f64; 2]],
    solver: &mut dyn KnotSolver,
    cancelled: &dyn Fn() -> bool,
) -> Result<(Vec<f64>, Vec<f64>), ReachError> {
    let n = rows.len();
    min_spacing(rows)?;
    let mut x = vec![0.0f64; n];
    let mut u = vec![0.0; n - 1];
    for k in 0..n - 1 {
        if cancelled() {
            return Err(ReachError::Cancelled);
        }
        let delta = rows[k + 1].s - rows[k].s;
        let [lo, hi] = sets[k + 1];
        let xk = x[k].clamp(sets[k][0], sets[k][1]);
        x[k] = xk;
        let extra = [LinearRow {
            a: 2.0 * delta,
            b: 1.0,
            lo,
            hi,
            source: RowSource::NextKnot,
        }];
        let mut lp = KnotLp {
            rows: &rows[k],
            extra: &extra,
            x_range: (xk, xk),
            u_range: u_box(xk, hi, delta),
            objective: [0.0, 1.0],
        };
        let s = rows[k].s;
        let (xk, uk) = match solve(solver, &lp, s)? {
            Some(best) => (xk, best.u),
            None => {
                // Empty by rounding at the set's end: the largest admissible x below, if it
                // is x_k to rounding (of the set's program, whose box can be far larger).
                lp.x_range = (sets[k][0].min(xk), xk);
                lp.objective = [1.0, 0.0];
                match solve(solver, &lp, s)? {
                    Some(o) if o.x >= xk * (1.0 - ROUNDING_DROP) => (o.x.min(xk), o.u),
                    _ => return Err(ReachError::Uncontrollable { s }),
                }
            }
        };
        if xk < x[k] && k > 0 {
            x[k] = xk;
            u[k - 1] = (xk - x[k - 1]) / (2.0 * (rows[k].s - rows[k - 1].s));
        }
        // Rounding of the sets' ends: land inside the next set.
        let next = (xk + 2.0 * delta * uk).clamp(lo, hi);
        u[k] = (next - xk) / (2.0 * delta);
        x[k + 1] = next;
    }
    Ok((x, u))
}

/// Step 4: the duration of the motion `x` on the knots of `rows`.
///
/// # Errors
/// [`ReachError::Stop`] on an interval where `x` is zero at both ends.
pub fn duration(rows: &[KnotRows], x: &[f64]) -> Result<f64, ReachError> {
    let mut t = 0.0;
    for k in 0..rows.len().saturating_sub(1) {
        let speed = x[k].max(0.0).sqrt() + x[k + 1].max(0.0).sqrt();
        if speed <= 0.0 {
            return Err(ReachError::Stop { s: rows[k].s });
        }
        t += 2.0 * (rows[k + 1].s - rows[k].s) / speed;
    }
    Ok(t)
}

/// Steps 1–4: the acceleration-limited time-optimal motion on the knots of `rows`.
///
/// # Errors
/// [`ReachError`] naming the knot.
pub fn acceleration_limited(
    rows: &[KnotRows],
    solver: &mut dyn KnotSolver,
    cancelled: &dyn Fn() -> bool,
) -> Result<AccelerationLimited, ReachError> {
    let max_velocity = max_velocity_curve(rows, solver)?;
    // A stop forced inside the path (the curve at zero on an interval) cannot be followed.
    for k in 1..rows.len().saturating_sub(1) {
        if max_velocity[k] <= 0.0 && (max_velocity[k - 1] <= 0.0 || max_velocity[k + 1] <= 0.0) {
            return Err(ReachError::Stop { s: rows[k].s });
        }
    }
    let controllable = controllable_sets(rows, &max_velocity, solver, cancelled)?;
    let (x, u) = forward_pass(rows, &controllable, solver, cancelled)?;
    let duration = duration(rows, &x)?;
    let velocity_source = rows
        .iter()
        .zip(&max_velocity)
        .map(|(r, &m)| {
            r.x_max_source
                .filter(|_| r.x_max.is_finite() && m >= r.x_max * (1.0 - 1e-9))
        })
        .collect();
    Ok(AccelerationLimited {
        s: rows.iter().map(|r| r.s).collect(),
        x,
        u,
        controllable,
        max_velocity,
        velocity_source,
        duration,
    })
}
