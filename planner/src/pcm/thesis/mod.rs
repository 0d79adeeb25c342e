//! The thesis's path-constrained method (van Dijk 2006, Sec. 5.4, Figs. 5.1–5.2;
//! `[pcm] method = "thesis"`): a directional cubic spline of `ṡ(s)` through points at the
//! switching points of the limit curve, its parameters found by a genetic algorithm and then
//! the Nelder–Mead method, the fitness the motion time.
//!
//! The method, in steps:
//!
//! 1. **Knots** ([`switching`]): the spline's intermediate points `s₁ … s_p` at the switching
//!    points of the limit curve, where the slope difference `κ(s) = dṡ/ds − dg/ds` changes
//!    sign (thesis (5.57)); where there are fewer than [`MIN_POINTS`] (a line, the helix),
//!    more midway in the widest gaps.
//! 2. **Candidates** ([`spline`]): `Q = [(dṡ/ds)₀, ṡ₁ … ṡ_p, (dṡ/ds)_f]` (thesis (5.56)),
//!    coded as genes in `[0, 1]`: `ṡ_i` as a share of the limit curve `g(s_i)`, the end slopes
//!    as shares of three times the secant slope from rest to the first (last) point. The
//!    directional cubic spline through `(0, 0), (s_i, ṡ_i), (1, 0)` with those end slopes.
//! 3. **Fitness** ([`candidate`], [`margin`]): the spline made a motion on the grid (the law of
//!    [`KnotLaw`], with the jerk-limited start and stop at the rest ends), checked between the
//!    spline's knots on the grid by the closed-form rows and at each spline knot by a Clarabel
//!    quadratic program giving its margin. A feasible candidate's fitness is its motion time;
//!    an infeasible one's [`PENALTY`] plus how far off it is (the rows' excess over their
//!    limits and the knots' margins), where the thesis gives every infeasible candidate
//!    `10⁹⁹` (5.58): the search then learns from infeasible candidates which way feasibility
//!    lies (a random first population on these paths is almost all infeasible).
//! 4. **Global search** ([`genetic`]): population 100, crossover 20 %, mutation 25 %, at most
//!    40 generations, stop after 10 without improvement (thesis Sec. 5.4), seeded by the job.
//! 5. **Local search** ([`nelder_mead`]) from the genetic algorithm's best, restarted from
//!    its own best while a run still gains (at most [`RESTARTS`] times).
//! 6. **Motion**: the best candidate's [`KnotLaw`].
//!
//! Where this departs from the thesis (see `docs/pcm.md`): the motion time is that of the
//! [`KnotLaw`] through the grid (`s̈` linear in `s` between knots, so `s⃛ = κ ṡ`), not the sum
//! of (5.59)–(5.60)'s constant-pseudo-jerk pieces: (5.59) carries `s̈` from point to point by
//! `s̈_{i+1} = 2Δṡ/t − s̈_i`, whose error alternates in sign and never decays, so its time is
//! not that of a motion with bounded jerk. The first piece of both is the same constant-jerk
//! start from rest, `s = j t³/6`, lasting `3 s/ṡ`.

pub mod candidate;
pub mod genetic;
pub mod margin;
pub mod nelder_mead;
pub mod spline;
pub mod switching;

use std::time::Instant;

use thiserror::Error;

use self::candidate::{GridMotion, excess, grid_motion};
use self::genetic::{GeneticSettings, genetic};
use self::margin::KnotMargin;
use self::nelder_mead::{NelderMeadSettings, nelder_mead};
use self::spline::DirectionalSpline;
use super::rows::KnotRows;
use crate::trajectory::{KnotLaw, KnotLawError, TimeLaw};

/// The name of the method in reports.
pub const THESIS: &str = "thesis";

/// The fitness of an infeasible candidate is this (s, above any motion's time) plus how far
/// off it is (the sum of the rows' shares over their limits and the knots' margins).
pub const PENALTY: f64 = 1e6;

/// The fitness of a candidate whose speed falls to zero or below is this plus [`PENALTY`]
/// times how far below (a motion that stops inside the path is worse than any that exceeds a
/// limit, whose excess stays far below this).
pub const STOPS: f64 = 1e12;

/// The fewest intermediate points of the spline: where the limit curve has fewer switching
/// points (the helix's curve is flat but for the velocity limit's shallow dips: none), points
/// are added midway in the widest gaps. With 2 (the thesis's Fig. 5.2) the helix took 8.36 s,
/// with 4 6.62 s, 6 5.84 s, 8 5.64 s, 12 5.81 s (the search no longer finds its optimum).
pub const MIN_POINTS: usize = 8;

/// Most restarts of the Nelder–Mead method from its own best.
pub const RESTARTS: usize = 3;

/// A row's share over its limit from which it counts as exceeded (rounding).
pub const EXCESS: f64 = 1e-9;

/// Settings of [`thesis`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThesisSettings {
    /// The genetic algorithm's (the job's `[pcm]` keys and `seed`).
    pub genetic: GeneticSettings,
    /// The Nelder–Mead method's (its `max_evaluations` per variable).
    pub nelder_mead: NelderMeadSettings,
}

impl ThesisSettings {
    /// The thesis's settings (population 100, crossover 0.2, mutation 0.25, 40 generations,
    /// stall 10) with `seed`; Nelder–Mead as MATLAB's `fminsearch` (`TolFun = TolX = 1e-4`,
    /// at most 200 evaluations per variable: `max_evaluations` is per variable).
    pub fn new(seed: u64) -> ThesisSettings {
        ThesisSettings {
            genetic: GeneticSettings {
                population: 100,
                crossover: 0.2,
                mutation: 0.25,
                generations: 40,
                stall: 10,
                seed,
            },
            nelder_mead: NelderMeadSettings {
                max_evaluations: 200,
                tolerance: 1e-4,
                step_tolerance: 1e-4,
            },
        }
    }
}

/// The search phase a progress report comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// The genetic algorithm: one report per generation.
    Genetic,
    /// The Nelder–Mead method: one report per iteration.
    NelderMead,
}

/// What the method did (`pcm.thesis` of `plan --json`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ThesisSummary {
    /// The spline's intermediate points `s₁ … s_p`.
    pub knots: Vec<f64>,
    /// How many of them are switching points of the limit curve (the rest: the line's two).
    pub switching_points: usize,
    /// Generations of the genetic algorithm.
    pub generations: usize,
    /// Fitness evaluations of the genetic algorithm.
    pub genetic_evaluations: usize,
    /// The motion time after the genetic algorithm, s (`null`: no feasible candidate).
    pub genetic_duration: Option<f64>,
    /// Nelder–Mead iterations.
    pub nelder_mead_iterations: usize,
    /// Nelder–Mead fitness evaluations.
    pub nelder_mead_evaluations: usize,
    /// Every fitness evaluation.
    pub evaluations: usize,
    /// Margin programs solved (Clarabel: at each spline knot of each candidate that exceeds a
    /// row there).
    pub margin_programs: usize,
    /// Margin programs Clarabel did not solve (the closed-form rows decided alone).
    pub margin_failures: usize,
    /// The motion's duration before any slowing, s.
    pub duration: f64,
    /// Wall time of the genetic algorithm, ms.
    pub genetic_ms: f64,
    /// Wall time of the Nelder–Mead method, ms.
    pub nelder_mead_ms: f64,
}

/// The motion of [`thesis`].
#[derive(Debug, Clone, PartialEq)]
pub struct Thesis {
    /// The best candidate's motion.
    pub law: KnotLaw,
    /// The genes of the best candidate (step 2 of the module docs).
    pub genes: Vec<f64>,
    /// What the search did.
    pub summary: ThesisSummary,
}

/// Why the method found no motion.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ThesisError {
    /// Fewer than 8 knots, or a limit curve of another length.
    #[error(
        "the thesis method needs at least 8 knots and the limit curve at each ({knots}, {curve})"
    )]
    Shape {
        /// Knots.
        knots: usize,
        /// Limit curve values.
        curve: usize,
    },
    /// The limit curve is not positive and finite at an interior knot.
    #[error("the limit curve is not positive and finite at s = {s}")]
    Curve {
        /// The knot.
        s: f64,
    },
    /// Settings out of range.
    #[error("{0}")]
    Settings(String),
    /// No candidate held every row.
    #[error(
        "no candidate of the genetic algorithm and the Nelder-Mead method holds every limit \
         (the best is off by {violation:.3e})"
    )]
    Infeasible {
        /// The best candidate's violation.
        violation: f64,
    },
    /// The best candidate does not make a time law.
    #[error("the best candidate is not a motion: {0}")]
    Law(#[from] KnotLawError),
    /// Planning was cancelled.
    #[error("planning was cancelled")]
    Cancelled,
}

/// Check the settings' ranges (the job reader names the keys; this guards code-built ones).
fn check_settings(settings: &ThesisSettings) -> Result<(), ThesisError> {
    let g = &settings.genetic;
    let bad = |what: &str| Err(ThesisError::Settings(what.to_string()));
    if g.population < 4 {
        return bad("the population must hold at least 4 candidates");
    }
    if !(0.0..=1.0).contains(&g.crossover) || !(0.0..=1.0).contains(&g.mutation) {
        return bad("the crossover and mutation rates must lie in [0, 1]");
    }
    if g.generations == 0 || g.stall == 0 {
        return bad("generations and stall must be at least 1");
    }
    Ok(())
}

/// The search's state: the grid, the spline knots, their margin programs.
struct Search<'a> {
    rows: &'a [KnotRows],
    s: Vec<f64>,
    /// Indices of the spline's intermediate points into `rows`.
    points: Vec<usize>,
    /// `g(s_i)` at them.
    curve: Vec<f64>,
    /// The end slopes' scales.
    slope_scale: [f64; 2],
    /// One margin program per spline knot (the rest ends and the intermediate points).
    margins: Vec<(usize, Option<KnotMargin>)>,
    programs: usize,
    failures: usize,
    evaluations: usize,
}

/// A candidate's motion and its fitness.
struct Scored {
    fitness: f64,
    motion: Option<GridMotion>,
}

impl Search<'_> {
    /// The spline of `genes` (step 2).
    fn spline(&self, genes: &[f64]) -> Option<DirectionalSpline> {
        let p = self.points.len();
        let mut at = Vec::with_capacity(p + 2);
        let mut y = Vec::with_capacity(p + 2);
        at.push(0.0);
        y.push(0.0);
        for (i, &k) in self.points.iter().enumerate() {
            at.push(self.s[k]);
            y.push(genes[i + 1] * self.curve[i]);
        }
        at.push(1.0);
        y.push(0.0);
        let start = genes[0] * self.slope_scale[0];
        let end = -genes[p + 1] * self.slope_scale[1];
        DirectionalSpline::new(&at, &y, start, end)
    }

    /// The fitness of `genes` (step 3).
    fn score(&mut self, genes: &[f64]) -> Scored {
        self.evaluations += 1;
        let off = |v: f64| Scored {
            fitness: PENALTY + v,
            motion: None,
        };
        if genes.iter().any(|g| !g.is_finite()) {
            return off(2.0 * STOPS);
        }
        let Some(spline) = self.spline(genes) else {
            return off(2.0 * STOPS);
        };
        let motion = match grid_motion(&self.s, &spline) {
            Ok(m) => m,
            Err(below) => return off(STOPS + PENALTY * below),
        };
        let (mut violation, _) = excess(self.rows, &motion);
        // At a spline knot outside its set, the margin program measures how far; inside, the
        // margin is 0 (the rows at the candidate are the program's own), and the
        // interior-point solution's offset from a point on the boundary (x = 0 at rest, about
        // 1e-5) is not counted as one.
        for (k, program) in &mut self.margins {
            let Some(program) = program else { continue };
            let k = *k;
            let mut outside = false;
            candidate::for_each_ratio(&self.rows[k], &motion, k, |r| {
                outside |= r > 1.0 + EXCESS || r.is_nan();
            });
            if !outside {
                continue;
            }
            self.programs += 1;
            match program.margin(motion.x[k], motion.u[k], [motion.left[k], motion.right[k]]) {
                Some(m) => violation += m,
                None => self.failures += 1,
            }
        }
        if violation > 0.0 {
            return off(violation);
        }
        match KnotLaw::new(&self.s, &motion.x, &motion.u) {
            Ok(law) => Scored {
                fitness: law.duration(),
                motion: Some(motion),
            },
            Err(_) => off(1.0),
        }
    }
}

/// The thesis's method on the grid `rows` with the limit curve `max_x` (`x` per knot, the
/// acceleration-limited maximum velocity curve): see the module docs. `cancelled` is asked
/// each generation and iteration, `progress` told the phase, its fraction done and the best
/// motion time so far (`None` while no candidate is feasible).
///
/// # Errors
/// [`ThesisError`].
pub fn thesis(
    rows: &[KnotRows],
    max_x: &[f64],
    settings: &ThesisSettings,
    cancelled: &dyn Fn() -> bool,
    progress: &dyn Fn(Phase, f64, Option<f64>),
) -> Result<Thesis, ThesisError> {
    let n = rows.len();
    if n < 9 || max_x.len() != n {
        return Err(ThesisError::Shape {
            knots: n,
            curve: max_x.len(),
        });
    }
    check_settings(settings)?;
    let m = n - 1;
    for k in 1..m {
        if !(max_x[k] > 0.0 && max_x[k].is_finite()) {
            return Err(ThesisError::Curve { s: rows[k].s });
        }
    }
    let s: Vec<f64> = rows.iter().map(|r| r.s).collect();
    // Step 1: the switching points, none closer than 1/40 of the knots to each other or to a
    // rest end (the start and stop need room).
    let gap = (m / 40).max(2);
    let mut points = switching::switching_points(rows, max_x, gap, gap);
    let switching_points = points.len();
    switching::fill_widest_gaps(&mut points, m, MIN_POINTS);
    let curve: Vec<f64> = points.iter().map(|&k| max_x[k].sqrt()).collect();
    let first = points[0];
    let last = points[points.len() - 1];
    let slope_scale = [
        3.0 * curve[0] / s[first],
        3.0 * curve[curve.len() - 1] / (1.0 - s[last]),
    ];
    let mut knots_checked = vec![0];
    knots_checked.extend(points.iter().copied());
    knots_checked.push(m);
    let margins = knots_checked
        .iter()
        .map(|&k| {
            let scale = if k == 0 || k == m {
                max_x[1].max(max_x[m - 1])
            } else {
                max_x[k]
            };
            (k, KnotMargin::new(&rows[k], scale))
        })
        .collect();
    let mut search = Search {
        rows,
        s,
        points,
        curve,
        slope_scale,
        margins,
        programs: 0,
        failures: 0,
        evaluations: 0,
    };
    let genes = search.points.len() + 2;
    let best_time = std::cell::Cell::new(None::<f64>);
    let note = |f: f64| {
        if f < PENALTY && best_time.get().is_none_or(|b| f < b) {
            best_time.set(Some(f));
        }
    };

    // Step 4.
    let started = Instant::now();
    let total = settings.genetic.generations as f64;
    let ga = {
        let mut fitness = |g: &[f64]| {
            let f = search.score(g).fitness;
            note(f);
            f
        };
        let mut step = |generation: usize, _best: f64| {
            progress(Phase::Genetic, generation as f64 / total, best_time.get());
            !cancelled()
        };
        genetic(genes, &[], &settings.genetic, &mut fitness, &mut step)
    };
    let genetic_ms = started.elapsed().as_secs_f64() * 1e3;
    if ga.stopped {
        return Err(ThesisError::Cancelled);
    }
    let genetic_evaluations = search.evaluations;
    let genetic_duration = (ga.fitness < PENALTY).then_some(ga.fitness);

    // Step 5.
    let started = Instant::now();
    let mut nelder_mead_settings = settings.nelder_mead;
    nelder_mead_settings.max_evaluations *= genes;
    let most = (nelder_mead_settings.max_evaluations * (RESTARTS + 1)) as f64;
    let nm = {
        let evaluations = std::cell::Cell::new(0usize);
        let mut fitness = |g: &[f64]| {
            evaluations.set(evaluations.get() + 1);
            let f = search.score(g).fitness;
            note(f);
            f
        };
        let mut step = |_iteration: usize, _best: f64| {
            progress(
                Phase::NelderMead,
                evaluations.get() as f64 / most,
                best_time.get(),
            );
            !cancelled()
        };
        // Restarted from its own best while a run still gains (a collapsed simplex stalls
        // short of the minimum: `fminsearch`'s usual remedy), at most RESTARTS times.
        let mut run = nelder_mead(&ga.best, &nelder_mead_settings, &mut fitness, &mut step);
        for _ in 0..RESTARTS {
            if run.stopped {
                break;
            }
            let again = nelder_mead(&run.best, &nelder_mead_settings, &mut fitness, &mut step);
            let gained = run.fitness - again.fitness > nelder_mead_settings.tolerance;
            let (iterations, evaluations) = (run.iterations, run.evaluations);
            if again.fitness <= run.fitness {
                run = again;
            }
            run.iterations += iterations;
            run.evaluations += evaluations;
            if !gained {
                break;
            }
        }
        run
    };
    let nelder_mead_ms = started.elapsed().as_secs_f64() * 1e3;
    if nm.stopped {
        return Err(ThesisError::Cancelled);
    }
    let (genes, fitness) = if nm.fitness <= ga.fitness {
        (nm.best, nm.fitness)
    } else {
        (ga.best, ga.fitness)
    };
    // Step 6.
    let scored = search.score(&genes);
    let motion = match scored.motion {
        Some(motion) if fitness < PENALTY => motion,
        _ => {
            return Err(ThesisError::Infeasible {
                violation: scored.fitness - PENALTY,
            });
        }
    };
    let law = KnotLaw::new(&search.s, &motion.x, &motion.u)?;
    let summary = ThesisSummary {
        knots: search.points.iter().map(|&k| search.s[k]).collect(),
        switching_points,
        generations: ga.generations,
        genetic_evaluations,
        genetic_duration,
        nelder_mead_iterations: nm.iterations,
        nelder_mead_evaluations: nm.evaluations,
        evaluations: search.evaluations,
        margin_programs: search.programs,
        margin_failures: search.failures,
        duration: law.duration(),
        genetic_ms,
        nelder_mead_ms,
    };
    Ok(Thesis {
        law,
        genes,
        summary,
    })
}
