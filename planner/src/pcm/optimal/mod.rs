//! The jerk-limited time-optimal motion along the path by sequential convex programming in
//! `x = ṡ²` over the whole grid (`[pcm] method = "optimal"`), each iteration one Clarabel
//! second-order cone program.
//!
//! The method, in steps:
//!
//! 1. **Model** (the law of [`KnotLaw`]): `x_k`, `u_k = s̈` at every
//!    knot; `s̈` linear in `s` between interior knots, so `x_{k+1} = x_k + (u_k + u_{k+1}) Δs_k`
//!    and `s⃛ = κ_k ṡ` with `κ_k = (u_{k+1} − u_k)/Δs_k`; the first and last interval the
//!    jerk-limited start and stop `s = j t³/6` (`u₁ = (2/3) x₁/s₁`, `κ₀ = (2/9) x₁/s₁²`), which
//!    an s-grid with `s̈` linear cannot show (it never leaves rest).
//! 2. **Objective**: the motion time `Σ τ_k`, `τ_k (√x_k + √x_{k+1}) ≥ 2Δs_k` inside and
//!    `τ √x ≥ 3Δs` at the ends (the start's exact time), as rotated cones with `r_k ≤ √x_k`.
//! 3. **Constraints at every knot**: the velocity bound on `x`, the acceleration rows (linear,
//!    cones on a magnitude) in `(x, u)`, and the jerk rows
//!    `|y_s κ + 3 y_ss u + y_sss x| ≤ J/√x` on both intervals next to the knot (thesis (5.37)
//!    divided by `ṡ`), their right side replaced by its tangent at the last iterate `x̄`,
//!    `J/√x̄ (3/2 − x/(2x̄))`. `J/√x` is convex, so the tangent lies below it: every iterate
//!    satisfies the true rows, the last iterate is feasible for the next program and the
//!    motion time never increases. At the rest ends the jerk is `y_s j`: a cap on `x` at the
//!    knot next to each end.
//! 4. **Iterate** from the acceleration-limited optimum (any `x̄ > 0` inside will do) until the
//!    time improves by less than [`OptimalSettings::tolerance`].
//!
//! The rows hold at the knots; between them the planner's independent check decides, and a
//! motion over a limit there is slowed by time scaling. The speed of the method comes from
//! solving one sparse program per iteration over the whole grid (Clarabel's sparse LDLᵀ), a
//! handful of iterations in all.

mod program;

use ::clarabel::solver::DefaultSettings;
use thiserror::Error;

use super::rows::KnotRows;
use crate::trajectory::{KnotLaw, KnotLawError, TimeLaw};

/// The name of the method in reports.
pub const OPTIMAL: &str = "optimal";

/// Settings of [`optimal`].
#[derive(Debug, Clone, PartialEq)]
pub struct OptimalSettings {
    /// Most iterations (convex programs).
    pub max_iterations: usize,
    /// Stop when an iteration improves the motion time by less than this share of it. The
    /// improvements shrink fast (the spiral: 1.5e-2, 6.4e-4, 2.1e-6 of the time), so what a
    /// stop leaves is far below this share: 1e-3 stops the spiral after its third program,
    /// 2e-6 s from where a fourth would have gone.
    pub tolerance: f64,
    /// Clarabel's relative and absolute gap and feasibility tolerances (1e-7: the motion
    /// times of the test paths agree with those at 1e-9 to 2e-10 s, two interior-point
    /// iterations fewer a program).
    pub solver_tolerance: f64,
}

impl Default for OptimalSettings {
    fn default() -> OptimalSettings {
        OptimalSettings {
            max_iterations: 30,
            tolerance: 1e-3,
            solver_tolerance: 1e-7,
        }
    }
}

/// The jerk-limited motion of [`optimal`].
#[derive(Debug, Clone, PartialEq)]
pub struct Optimal {
    /// The knots' path parameters.
    pub s: Vec<f64>,
    /// `x_k = ṡ²` at every knot.
    pub x: Vec<f64>,
    /// `u_k = s̈` at every knot.
    pub u: Vec<f64>,
    /// The time law through them.
    pub law: KnotLaw,
    /// The motion time of each iteration's program (its objective), s.
    pub objectives: Vec<f64>,
}

impl Optimal {
    /// The motion's duration (of its law), s.
    pub fn duration(&self) -> f64 {
        self.law.duration()
    }

    /// Iterations run.
    pub fn iterations(&self) -> usize {
        self.objectives.len()
    }
}

/// Why no jerk-limited motion was found.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum OptimalError {
    /// Fewer than 4 knots, or a seed of another length.
    #[error("the optimiser needs at least 4 knots and one seed value per knot ({knots}, {seed})")]
    Shape {
        /// Knots.
        knots: usize,
        /// Seed values.
        seed: usize,
    },
    /// The seed is not positive at an interior knot.
    #[error("the seed speed is not positive at s = {s}")]
    Seed {
        /// The knot.
        s: f64,
    },
    /// The first program could not be solved.
    #[error("the convex program of the first iteration failed: {0}")]
    Solver(String),
    /// The motion found does not make a time law.
    #[error("the optimised motion is not a motion: {0}")]
    Law(#[from] KnotLawError),
    /// Planning was cancelled.
    #[error("planning was cancelled")]
    Cancelled,
}

/// The jerk-limited time-optimal motion over `rows` (see the module docs), from the speeds
/// `seed` (`x` at every knot, positive inside: the acceleration-limited optimum); `cancelled`
/// is asked before each program, `progress` told each program's number and motion time.
///
/// # Errors
/// [`OptimalError`].
pub fn optimal(
    rows: &[KnotRows],
    seed: &[f64],
    settings: &OptimalSettings,
    cancelled: &dyn Fn() -> bool,
    progress: &dyn Fn(usize, f64),
) -> Result<Optimal, OptimalError> {
    let n = rows.len();
    if n < 5 || seed.len() != n {
        return Err(OptimalError::Shape {
            knots: n,
            seed: seed.len(),
        });
    }
    let m = n - 1;
    let s: Vec<f64> = rows.iter().map(|r| r.s).collect();
    let (start, stop) = rest_pieces(rows);
    let mut xbar = seed.to_vec();
    // In the start and stop, the seed no faster than the jerk-limited start allows.
    for k in 1..m {
        let sigma = if k <= start {
            s[k]
        } else if k >= stop {
            1.0 - s[k]
        } else {
            continue;
        };
        let end = if k <= start { &rows[0] } else { &rows[m] };
        let cap = program::rest_cap(end, sigma);
        if cap.is_finite() {
            xbar[k] = xbar[k].min(cap);
        }
    }
    for k in 1..m {
        if !(xbar[k] > 0.0 && xbar[k].is_finite()) {
            return Err(OptimalError::Seed { s: rows[k].s });
        }
    }
    let clarabel = DefaultSettings {
        verbose: false,
        max_iter: 200,
        tol_gap_abs: settings.solver_tolerance,
        tol_gap_rel: settings.solver_tolerance,
        tol_feas: settings.solver_tolerance,
        // Without iterative refinement of the KKT solves (37 % of the instructions of a
        // helix plan, and the motion times equal to 1e-12); a program it does not solve is
        // solved again with it (`program::solve`).
        iterative_refinement_enable: false,
        ..DefaultSettings::default()
    };
    // Each program holds the rows near their limit at the last iterate — the first one at
    // the seed, with `u = x'/2` by central differences — and any its solution breaks,
    // solved again.
    let seed_u: Vec<f64> = (0..n)
        .map(|k| {
            if k == 0 || k == m {
                0.0
            } else {
                (xbar[k + 1] - xbar[k - 1]) / (2.0 * (s[k + 1] - s[k - 1]))
            }
        })
        .collect();
    let mut keep = near_active(rows, &program::ratios(rows, (start, stop), &xbar, &seed_u));
    let mut best: Option<program::Iterate> = None;
    let mut objectives = Vec::new();
    for _ in 0..settings.max_iterations {
        if cancelled() {
            return Err(OptimalError::Cancelled);
        }
        let it = match solve_held(rows, &xbar, (start, stop), &mut keep, &clarabel) {
            Ok(it) => it,
            Err(e) if best.is_none() => return Err(OptimalError::Solver(format!("{e:?}"))),
            // A later program that fails leaves the last iterate, which is feasible.
            Err(_) => break,
        };
        keep = near_active(rows, &program::ratios(rows, (start, stop), &it.x, &it.u));
        let previous = best.as_ref().map(|b| b.objective);
        objectives.push(it.objective);
        progress(objectives.len(), it.objective);
        if previous.is_some_and(|p| it.objective > p) {
            break; // no progress beyond the solver's tolerance
        }
        let done = previous.is_some_and(|p| p - it.objective <= settings.tolerance * p);
        // Interior speeds stay positive for the next tangent.
        let top = it.x.iter().copied().fold(0.0, f64::max);
        for (xb, &x) in xbar.iter_mut().zip(&it.x).take(m).skip(1) {
            *xb = x.max(1e-12 * top);
        }
        best = Some(it);
        if done {
            break;
        }
    }
    let best = best.ok_or_else(|| OptimalError::Solver("no iteration ran".into()))?;
    // The law's knots: the start and stop are one piece each.
    let keep: Vec<usize> = std::iter::once(0)
        .chain(start..=stop)
        .chain(std::iter::once(m))
        .collect();
    let pick = |v: &[f64]| keep.iter().map(|&k| v[k]).collect::<Vec<f64>>();
    let law = KnotLaw::new(&pick(&s), &pick(&best.x), &pick(&best.u))?;
    Ok(Optimal {
        s,
        x: best.x,
        u: best.u,
        law,
        objectives,
    })
}

/// The share of the first jerk phase the start (and the stop) covers (0.5 made the line
/// 0.04 % slower and changed nothing else measured).
const START_SHARE: f64 = 1.0;

/// A path's coupling terms (`3 y_ss ṡ s̈ + y_sss ṡ³` of a jerk row) may reach this share of
/// the row's limit inside the start or stop, where the path jerk is taken constant.
const COUPLING: f64 = 0.1;

/// The last knot of the start and the first of the stop: where a jerk-limited 1-D motion at
/// each rest end's limits ends its first jerk phase (`s̈` reaching the acceleration limit, or
/// `ṡ` the velocity limit, by `s = j t³/6`), or sooner where the path's curvature terms
/// outgrow [`COUPLING`] of the jerk term at that motion; at least one interval and at most a
/// quarter of the path each.
fn rest_pieces(rows: &[KnotRows]) -> (usize, usize) {
    let m = rows.len() - 1;
    let quarter = (m / 4).max(1);
    // How far the start (`toward_end = false`) or the stop reaches from its rest end.
    let reach = |toward_end: bool| {
        let end = if toward_end { &rows[m] } else { &rows[0] };
        let j = program::rest_jerk(end);
        let a = program::rest_acceleration(end);
        let phase = START_SHARE
            * (a * a * a / (6.0 * j * j)).min(end.x_max.sqrt().powf(1.5) / (6.0 * j.sqrt()));
        let mut last = 1;
        for i in 1..=quarter {
            let row = if toward_end { &rows[m - i] } else { &rows[i] };
            let sigma = if toward_end { 1.0 - row.s } else { row.s };
            if sigma.is_nan() || sigma > phase {
                break;
            }
            let t = (6.0 * sigma / j).cbrt();
            let (sd, sdd) = (0.5 * j * t * t, j * t);
            let coupled = row
                .jerk
                .iter()
                .any(|r| (r.ss3 * sd * sdd + r.sss * sd * sd * sd).abs() > COUPLING * r.limit)
                || row.jerk_cones.iter().any(|r| {
                    let norm = |v: [f64; 3]| v.iter().map(|c| c * c).sum::<f64>().sqrt();
                    let c = [0, 1, 2].map(|i| r.ss3[i] * sd * sdd + r.sss[i] * sd * sd * sd);
                    norm(c) > COUPLING * r.limit
                });
            if coupled {
                break;
            }
            last = i;
        }
        last
    };
    let start = reach(false);
    let stop = m - reach(true);
    (start, stop.max(start + 1))
}

/// A row's share of its limit from which the next program holds it ([`near_active`]).
const NEAR_ACTIVE: f64 = 0.5;

/// Most times one iteration's program is solved again with the rows its solution broke.
const MAX_RESOLVES: usize = 4;

/// Whether every knot has the same rows (the same limits in the same order): then a row is
/// held or left out at every knot alike.
fn uniform(ratios: &[Vec<f64>]) -> bool {
    ratios.windows(2).all(|w| w[0].len() == w[1].len())
}

/// A row near its limit at a knot ([`near_active`]) is held at the knots this many either
/// side too: the next program moves the motion along the path a little (10 holds the helix's
/// program at 6 100 rows instead of 9 200, with the same motion to 2e-9 of its time; 3
/// costs more programs solved again than it saves).
const HOLD_WINDOW: usize = 10;

/// The rows at or above [`NEAR_ACTIVE`] of their limit at a knot, held there and at the
/// [`HOLD_WINDOW`] knots either side; every row where the knots' rows differ.
fn near_active(rows: &[KnotRows], ratios: &[Vec<f64>]) -> program::Keep {
    if !uniform(ratios) {
        return program::keep_all(rows);
    }
    let width = ratios.first().map_or(0, Vec::len);
    let mut held: Vec<bool> = (0..width)
        .map(|i| ratios.iter().any(|r| r[i].is_nan() || r[i] >= NEAR_ACTIVE))
        .collect();
    // A row whose ratio equals an earlier held row's at every knot is the same limit twice
    // (the XY stage's joint and task axes): one is held (the check after the solve catches a
    // row that only looked the same).
    for i in 0..width {
        if held[i]
            && (0..i).any(|e| held[e] && ratios.iter().all(|r| r[e].to_bits() == r[i].to_bits()))
        {
            held[i] = false;
        }
    }
    let near = |r: f64| r.is_nan() || r >= NEAR_ACTIVE;
    let n = ratios.len();
    (0..n)
        .map(|k| {
            let window = k.saturating_sub(HOLD_WINDOW)..=(k + HOLD_WINDOW).min(n - 1);
            (0..width)
                .map(|i| held[i] && window.clone().any(|j| near(ratios[j][i])))
                .collect()
        })
        .collect()
}

/// [`program::solve`] with the rows of `keep`; where its solution breaks a row left out, that
/// row is added to `keep` and the program solved again (at most [`MAX_RESOLVES`] times, then
/// with every row).
fn solve_held(
    rows: &[KnotRows],
    xbar: &[f64],
    pieces: (usize, usize),
    keep: &mut program::Keep,
    settings: &DefaultSettings<f64>,
) -> Result<program::Iterate, program::ProgramError> {
    for _ in 0..MAX_RESOLVES {
        let it = program::solve(rows, xbar, pieces, keep, settings)?;
        let ratios = program::ratios(rows, pieces, &it.x, &it.u);
        // A row the solution breaks at a knot is held there and within the window.
        let width = keep.first().map_or(0, Vec::len);
        let n = keep.len();
        let mut broken = false;
        for i in 0..width {
            let breaks: Vec<usize> = (0..n)
                .filter(|&k| {
                    !keep[k][i]
                        && ratios[k]
                            .get(i)
                            .is_some_and(|&v| v.is_nan() || v > 1.0 + 1e-9)
                })
                .collect();
            for (k, held) in keep.iter_mut().enumerate() {
                if breaks.iter().any(|&b| b.abs_diff(k) <= HOLD_WINDOW) {
                    held[i] = true;
                }
            }
            broken |= !breaks.is_empty();
        }
        if !broken {
            return Ok(it);
        }
    }
    *keep = program::keep_all(rows);
    program::solve(rows, xbar, pieces, keep, settings)
}
