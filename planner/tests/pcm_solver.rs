//! The per-knot solvers of path-constrained motion: Seidel's exact 2-D LP against Clarabel on
//! random programs of the shape reachability analysis produces (plain, thin and badly scaled),
//! against vertex enumeration and a dense grid as brute force, infeasible programs, the
//! degenerate cases (vacuous and impossible rows, both-sided and parallel rows, point ranges,
//! axis and general objectives, ties), cones against a scan and closed forms, and the errors.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trajgen::pcm::solver::{
    AutoSolver, ClarabelSettings, ClarabelSolver, EllipseSolver, KnotLp, KnotOptimum, KnotSolver,
    Seidel, SolverError,
};
use trajgen::pcm::{ConeRow, KnotRows, LinearRow, RowSource};

type TestResult = Result<(), Box<dyn std::error::Error>>;

const INF: f64 = f64::INFINITY;
/// Agreement between the solvers, relative to `max(1, |value|)`.
const AGREE: f64 = 1e-9;
/// The axis objectives reachability asks for.
const AXES: [[f64; 2]; 4] = [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]];

fn row(a: f64, b: f64, lo: f64, hi: f64) -> LinearRow {
    LinearRow {
        a,
        b,
        lo,
        hi,
        source: RowSource::Joint(0),
    }
}

fn cone(a: [f64; 3], b: [f64; 3], limit: f64) -> ConeRow {
    ConeRow {
        a,
        b,
        limit,
        source: RowSource::TaskNorm,
    }
}

fn knot(linear: Vec<LinearRow>) -> KnotRows {
    KnotRows {
        linear,
        ..KnotRows::new(0.5)
    }
}

fn lp<'a>(
    rows: &'a KnotRows,
    extra: &'a [LinearRow],
    x_range: (f64, f64),
    u_range: (f64, f64),
    objective: [f64; 2],
) -> KnotLp<'a> {
    KnotLp {
        rows,
        extra,
        x_range,
        u_range,
        objective,
    }
}

/// The largest violation at `(x, u)` of every constraint of `lp`, each relative to its scale
/// `|a|·U + |b|·X + |bound|` (cones: relative to `max(1, limit)`).
fn violation(lp: &KnotLp<'_>, x: f64, u: f64) -> f64 {
    let xs = lp.x_range.0.abs().max(lp.x_range.1.abs());
    let us = lp.u_range.0.abs().max(lp.u_range.1.abs());
    let mut worst: f64 = 0.0;
    let mut side = |value: f64, bound: f64, scale: f64| {
        if bound.is_finite() {
            worst = worst.max((value - bound) / (scale + bound.abs()).max(1e-300));
        }
    };
    side(x, lp.x_range.1.min(lp.rows.x_max), xs);
    side(-x, -lp.x_range.0, xs);
    side(u, lp.u_range.1, us);
    side(-u, -lp.u_range.0, us);
    for r in lp.rows.linear.iter().chain(lp.extra) {
        let v = r.a * u + r.b * x;
        let scale = r.a.abs() * us + r.b.abs() * xs;
        side(v, r.hi, scale);
        side(-v, -r.lo, scale);
    }
    for c in &lp.rows.cones {
        let v = [0, 1, 2].map(|k| c.a[k] * u + c.b[k] * x);
        let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        worst = worst.max((norm - c.limit) / c.limit.max(1.0));
    }
    worst
}

/// Exactly feasible (no tolerance), for the grid scans.
fn exactly_feasible(lp: &KnotLp<'_>, x: f64, u: f64) -> bool {
    violation(lp, x, u) <= 0.0
}

fn some(solver: &mut dyn KnotSolver, lp: &KnotLp<'_>) -> Result<KnotOptimum, String> {
    match solver.solve(lp) {
        Ok(Some(opt)) => Ok(opt),
        other => Err(format!(
            "{}: expected an optimum of {lp:?}, got {other:?}",
            solver.name()
        )),
    }
}

fn rel_diff(a: f64, b: f64) -> f64 {
    (a - b).abs() / 1f64.max(a.abs()).max(b.abs())
}

/// A random feasible program of the reachability shape: joint rows `lo ≤ a·u + b·x ≤ hi`
/// (symmetric limits, or an interval, sometimes one-sided), each holding at a random point
/// of the box, and the extra row `lo ≤ x + 2Δ·u ≤ hi` around the same point.
fn random_program(
    rng: &mut ChaCha8Rng,
    shape: Shape,
) -> (KnotRows, Vec<LinearRow>, (f64, f64), (f64, f64)) {
    let width = |rng: &mut ChaCha8Rng, w: f64| {
        if shape == Shape::Thin {
            w * 10f64.powf(rng.random_range(-8.0..0.0))
        } else {
            rng.random_range(0.0..w)
        }
    };
    let (sx, su, sr) = if shape == Shape::Scaled {
        let mut e = || 10f64.powf(rng.random_range(-3.0..3.0));
        (e(), e(), e())
    } else {
        (1.0, 1.0, 1.0)
    };
    let xmax = sx * rng.random_range(0.5..20.0);
    let umax = su * rng.random_range(1.0..50.0);
    let (px, pu) = (rng.random_range(0.0..xmax), rng.random_range(-umax..umax));
    let n = rng.random_range(2..=20);
    let mut linear = Vec::with_capacity(n);
    for _ in 0..n {
        let a = sr / su * rng.random_range(-1.0..1.0);
        let b = sr / sx * rng.random_range(-2.0..2.0);
        let v: f64 = a * pu + b * px;
        if rng.random_bool(0.5) {
            let limit = v.abs() + sr * width(rng, 5.0);
            linear.push(row(a, b, -limit, limit));
        } else {
            let lo = if rng.random_bool(0.2) {
                -INF
            } else {
                v - sr * width(rng, 5.0)
            };
            let hi = if rng.random_bool(0.2) {
                INF
            } else {
                v + sr * width(rng, 5.0)
            };
            linear.push(row(a, b, lo, hi));
        }
    }
    let mut rows = knot(linear);
    rows.x_max = if rng.random_bool(0.5) {
        rng.random_range(px..2.0 * xmax + 1.0)
    } else {
        INF
    };
    let delta = rng.random_range(0.001..0.1) * sx / su;
    let v = px + 2.0 * delta * pu;
    let extra = vec![row(
        2.0 * delta,
        1.0,
        v - sx * width(rng, 1.0),
        v + sx * width(rng, 1.0),
    )];
    (rows, extra, (0.0, xmax), (-umax, umax))
}

/// How [`random_program`] draws.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Shape {
    /// Boxes and rows of order one.
    Plain,
    /// Widths log-uniform down to 1e-8: the feasible set is a sliver and many rows are nearly
    /// active at once.
    Thin,
    /// The box's sides and the rows scaled by independent powers of ten in `[1e-3, 1e3]`.
    Scaled,
}

/// Seidel and Clarabel agree on the objective and both optima are feasible; `worst` keeps the
/// largest difference and violations seen.
fn compare(lp: &KnotLp<'_>, worst: &mut (f64, f64, f64)) -> Result<KnotOptimum, String> {
    let s = some(&mut Seidel::new(), lp)?;
    let c = some(&mut ClarabelSolver::default(), lp)?;
    let (vs, vc) = (lp.value(&s), lp.value(&c));
    let diff = rel_diff(vs, vc);
    let vio_s = violation(lp, s.x, s.u);
    let vio_c = violation(lp, c.x, c.u);
    worst.0 = worst.0.max(diff);
    worst.1 = worst.1.max(vio_s);
    worst.2 = worst.2.max(vio_c);
    if diff > AGREE {
        return Err(format!(
            "objective {:?}: seidel {s:?} = {vs}, clarabel {c:?} = {vc} (diff {diff:e}) on {lp:?}",
            lp.objective
        ));
    }
    if vio_s > 1e-11 {
        return Err(format!(
            "seidel's {s:?} violates a row by {vio_s:e} in {lp:?}"
        ));
    }
    if vio_c > 1e-9 {
        return Err(format!(
            "clarabel's {c:?} violates a row by {vio_c:e} in {lp:?}"
        ));
    }
    Ok(s)
}

#[test]
fn random_feasible_programs_agree() -> TestResult {
    let mut rng = ChaCha8Rng::seed_from_u64(20_240_501);
    let mut worst = (0.0, 0.0, 0.0);
    for _ in 0..150 {
        let (rows, extra, xr, ur) = random_program(&mut rng, Shape::Plain);
        for objective in AXES {
            compare(&lp(&rows, &extra, xr, ur, objective), &mut worst)?;
        }
        let objective = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
        compare(&lp(&rows, &extra, xr, ur, objective), &mut worst)?;
    }
    eprintln!(
        "worst relative objective difference {:e}, worst violation seidel {:e}, clarabel {:e}",
        worst.0, worst.1, worst.2
    );
    Ok(())
}

#[test]
fn thin_and_scaled_random_programs_agree() -> TestResult {
    for (shape, seed) in [(Shape::Thin, 31_337), (Shape::Scaled, 2_718)] {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut worst = (0.0, 0.0, 0.0);
        for _ in 0..300 {
            let (rows, extra, xr, ur) = random_program(&mut rng, shape);
            for objective in AXES {
                compare(&lp(&rows, &extra, xr, ur, objective), &mut worst)?;
            }
        }
        eprintln!(
            "{shape:?}: worst relative objective difference {:e}, worst violation seidel {:e}, \
             clarabel {:e}",
            worst.0, worst.1, worst.2
        );
    }
    Ok(())
}

/// The exact optimum by brute force: every intersection of two boundary lines (box sides and
/// row sides), kept when it violates nothing by more than `1e-12` of the row's scale
/// (see [`violation`]).
fn enumerate_vertices(p: &KnotLp<'_>) -> Option<f64> {
    let mut lines: Vec<([f64; 2], f64)> = vec![
        ([1.0, 0.0], p.x_range.1.min(p.rows.x_max)),
        ([1.0, 0.0], p.x_range.0),
        ([0.0, 1.0], p.u_range.1),
        ([0.0, 1.0], p.u_range.0),
    ];
    for r in p.rows.linear.iter().chain(p.extra) {
        for bound in [r.lo, r.hi] {
            if bound.is_finite() {
                lines.push(([r.b, r.a], bound));
            }
        }
    }
    let mut best: Option<f64> = None;
    for (i, &(n, d)) in lines.iter().enumerate() {
        for &(m, e) in &lines[i + 1..] {
            let det = n[0] * m[1] - n[1] * m[0];
            if det.abs() <= 1e-14 * n[0].hypot(n[1]) * m[0].hypot(m[1]) {
                continue;
            }
            let (x, u) = ((d * m[1] - e * n[1]) / det, (n[0] * e - m[0] * d) / det);
            if violation(p, x, u) <= 1e-12 {
                let v = p.objective[0] * x + p.objective[1] * u;
                best = Some(best.map_or(v, |b: f64| b.max(v)));
            }
        }
    }
    best
}

#[test]
fn seidel_matches_vertex_enumeration() -> TestResult {
    let mut worst: f64 = 0.0;
    for (shape, seed) in [(Shape::Plain, 1), (Shape::Thin, 2), (Shape::Scaled, 3)] {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for _ in 0..100 {
            let (rows, extra, xr, ur) = random_program(&mut rng, shape);
            for objective in AXES.into_iter().chain([[0.3, -0.9]]) {
                let p = lp(&rows, &extra, xr, ur, objective);
                let opt = some(&mut Seidel::new(), &p)?;
                let exact = enumerate_vertices(&p).ok_or("no vertex")?;
                let d = rel_diff(p.value(&opt), exact);
                worst = worst.max(d);
                assert!(d <= AGREE, "seidel {opt:?} vs vertices {exact} on {p:?}");
            }
        }
    }
    eprintln!("seidel against vertex enumeration: worst relative difference {worst:e}");
    Ok(())
}

#[test]
fn no_grid_point_beats_seidel() -> TestResult {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut seen = 0;
    for _ in 0..4 {
        let (rows, extra, xr, ur) = random_program(&mut rng, Shape::Plain);
        for objective in AXES.into_iter().chain([[0.6, -0.8]]) {
            let p = lp(&rows, &extra, xr, ur, objective);
            let opt = some(&mut Seidel::new(), &p)?;
            seen += scan(&p, &opt, 300, 1e-12);
        }
    }
    assert!(seen > 1000, "the grids saw {seen} feasible points");
    Ok(())
}

#[test]
fn infeasible_programs_are_none() -> TestResult {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let check = |p: &KnotLp<'_>| -> TestResult {
        assert_eq!(Seidel::new().solve(p)?, None, "seidel on {p:?}");
        assert_eq!(
            ClarabelSolver::default().solve(p)?,
            None,
            "clarabel on {p:?}"
        );
        assert_eq!(AutoSolver::new().solve(p)?, None, "auto on {p:?}");
        Ok(())
    };
    for _ in 0..40 {
        let (mut rows, extra, xr, ur) = random_program(&mut rng, Shape::Plain);
        // A row whose lower bound lies past its largest value over the box.
        let (a, b): (f64, f64) = (rng.random_range(-1.0..1.0), rng.random_range(-2.0..2.0));
        let top = a.abs() * ur.1 + b.max(0.0) * xr.1.min(rows.x_max);
        let gap = rng.random_range(0.01..1.0) * (top.abs() + 1.0);
        rows.linear.push(row(a, b, top + gap, INF));
        for objective in AXES {
            check(&lp(&rows, &extra, xr, ur, objective))?;
        }
    }
    // Rows that clash with each other, not with the box: u ≥ 1.5 − x and u ≤ x − 1.5 with
    // x ≤ 1; the extra row against a knot row; an empty x-range; a row with lo > hi.
    let rows = knot(vec![row(1.0, 1.0, 1.5, INF), row(1.0, -1.0, -INF, -1.5)]);
    for objective in AXES {
        check(&lp(&rows, &[], (0.0, 1.0), (-10.0, 10.0), objective))?;
    }
    let rows = knot(vec![row(0.0, 1.0, -INF, 2.0)]);
    let extra = [row(0.2, 1.0, 4.0, 5.0)];
    check(&lp(&rows, &extra, (0.0, 10.0), (-1.0, 1.0), [1.0, 0.0]))?;
    let mut rows = knot(vec![]);
    rows.x_max = 1.0;
    check(&lp(&rows, &[], (2.0, 3.0), (-1.0, 1.0), [1.0, 0.0]))?;
    let rows = knot(vec![row(1.0, 1.0, 1.0, 0.5)]);
    check(&lp(&rows, &[], (0.0, 3.0), (-1.0, 1.0), [1.0, 0.0]))?;
    Ok(())
}

/// Both solvers give `expected` (objective value), Seidel's point is feasible.
fn both(p: &KnotLp<'_>, expected: f64) -> TestResult {
    for solver in [
        &mut Seidel::new() as &mut dyn KnotSolver,
        &mut ClarabelSolver::default(),
    ] {
        let opt = some(solver, p)?;
        let value = p.value(&opt);
        assert!(
            rel_diff(value, expected) <= AGREE,
            "{}: {opt:?} = {value}, expected {expected} on {p:?}",
            solver.name()
        );
        assert!(
            violation(p, opt.x, opt.u) <= 1e-9,
            "{}: {opt:?} infeasible on {p:?}",
            solver.name()
        );
    }
    Ok(())
}

#[test]
fn degenerate_rows() -> TestResult {
    let xr = (0.0, 4.0);
    let ur = (-3.0, 3.0);
    // A zero row that admits 0 is vacuous, whatever its sides.
    for r in [
        row(0.0, 0.0, -1.0, 1.0),
        row(0.0, 0.0, 0.0, 0.0),
        row(0.0, 0.0, -INF, 0.0),
        row(1e-300, 0.0, -1.0, 2.0),
    ] {
        let rows = knot(vec![r, row(1.0, 1.0, -INF, 5.0)]);
        both(&lp(&rows, &[], xr, ur, [1.0, 0.0]), 4.0)?;
        both(&lp(&rows, &[], xr, ur, [0.0, 1.0]), 3.0)?;
    }
    // One that does not admit 0 is infeasible.
    for r in [
        row(0.0, 0.0, 1e-3, INF),
        row(0.0, 0.0, -INF, -1.0),
        row(1e-300, 0.0, 1.0, 2.0),
    ] {
        let rows = knot(vec![r]);
        let p = lp(&rows, &[], xr, ur, [1.0, 0.0]);
        assert_eq!(Seidel::new().solve(&p)?, None, "{r:?}");
        assert_eq!(ClarabelSolver::default().solve(&p)?, None, "{r:?}");
    }
    Ok(())
}

#[test]
fn both_sided_parallel_and_equality_rows() -> TestResult {
    let xr = (0.0, 10.0);
    let ur = (-5.0, 5.0);
    // 1 ≤ u + x ≤ 2 and its multiples, and a looser parallel row: max x = 2 + 5 = 7.
    let rows = knot(vec![
        row(1.0, 1.0, 1.0, 2.0),
        row(2.0, 2.0, 2.0, 4.0),
        row(-3.0, -3.0, -9.0, -3.0),
        row(0.1, 0.1, -INF, 0.3),
    ]);
    both(&lp(&rows, &[], xr, ur, [1.0, 0.0]), 7.0)?;
    both(&lp(&rows, &[], xr, ur, [-1.0, 0.0]), 0.0)?;
    both(&lp(&rows, &[], xr, ur, [0.0, 1.0]), 2.0)?;
    both(&lp(&rows, &[], xr, ur, [0.0, -1.0]), 5.0)?;
    // General objective along the band: max x + u = 2 (a tie along the whole edge).
    both(&lp(&rows, &[], xr, ur, [1.0, 1.0]), 2.0)?;
    // An equality row: x + 2Δ·u = 1 with Δ = 0.05, and |u| ≤ 5: x ∈ [0.5, 1.5].
    let rows = knot(vec![]);
    let extra = [row(0.1, 1.0, 1.0, 1.0)];
    both(&lp(&rows, &extra, xr, ur, [1.0, 0.0]), 1.5)?;
    both(&lp(&rows, &extra, xr, ur, [-1.0, 0.0]), -0.5)?;
    both(&lp(&rows, &extra, xr, ur, [0.0, 1.0]), 5.0)?;
    // Three lines through the vertex (1, 1): x ≤ 1, u ≤ 1, x + u ≤ 2; max x + u = 2.
    let rows = knot(vec![
        row(0.0, 1.0, -INF, 1.0),
        row(1.0, 0.0, -INF, 1.0),
        row(1.0, 1.0, -INF, 2.0),
        row(1.0, -1.0, -INF, 0.0),
    ]);
    both(&lp(&rows, &[], xr, ur, [1.0, 1.0]), 2.0)?;
    both(&lp(&rows, &[], xr, ur, [1.0, 0.0]), 1.0)?;
    both(&lp(&rows, &[], xr, ur, [0.3, 0.7]), 1.0)?;
    Ok(())
}

#[test]
fn point_ranges() -> TestResult {
    // x fixed at 2: rows −3 ≤ u + 0.5x ≤ 3, u − x ≤ 1 give u ∈ [−4, 2] (and u ∈ [−5, 5]).
    let rows = knot(vec![row(1.0, 0.5, -3.0, 3.0), row(1.0, -1.0, -INF, 1.0)]);
    let p = |objective| lp(&rows, &[], (2.0, 2.0), (-5.0, 5.0), objective);
    both(&p([0.0, 1.0]), 2.0)?;
    both(&p([0.0, -1.0]), 4.0)?;
    both(&p([1.0, 0.0]), 2.0)?;
    both(&p([-1.0, 0.0]), -2.0)?;
    both(&p([0.5, -0.25]), 2.0)?;
    // x fixed by x_max equal to the range's lower end.
    let mut capped = rows.clone();
    capped.x_max = 2.0;
    both(&lp(&capped, &[], (2.0, 9.0), (-5.0, 5.0), [0.0, 1.0]), 2.0)?;
    // u fixed at 1: u + 0.5x ≤ 3 gives x ≤ 4, u − x ≤ 1 gives x ≥ 0.
    let pu = |objective| lp(&rows, &[], (0.0, 10.0), (1.0, 1.0), objective);
    both(&pu([1.0, 0.0]), 4.0)?;
    both(&pu([-1.0, 0.0]), 0.0)?;
    both(&pu([0.0, 1.0]), 1.0)?;
    // Both fixed: feasible or not.
    both(&lp(&rows, &[], (2.0, 2.0), (1.0, 1.0), [1.0, 1.0]), 3.0)?;
    let p = lp(&rows, &[], (2.0, 2.0), (4.0, 4.0), [1.0, 0.0]);
    assert_eq!(Seidel::new().solve(&p)?, None);
    assert_eq!(ClarabelSolver::default().solve(&p)?, None);
    // x fixed with a row that does not involve u and fails.
    let rows = knot(vec![row(0.0, 1.0, -INF, 1.0)]);
    let p = lp(&rows, &[], (2.0, 2.0), (-1.0, 1.0), [0.0, 1.0]);
    assert_eq!(Seidel::new().solve(&p)?, None);
    assert_eq!(ClarabelSolver::default().solve(&p)?, None);
    Ok(())
}

#[test]
fn objectives_and_ties() -> TestResult {
    // The square |u| ≤ 1, 0 ≤ x ≤ 1 cut by x + u ≤ 1.5.
    let rows = knot(vec![row(1.0, 1.0, -INF, 1.5)]);
    let p = |objective| lp(&rows, &[], (0.0, 1.0), (-1.0, 1.0), objective);
    both(&p([1.0, 0.0]), 1.0)?; // a tie along x = 1, u ∈ [−1, 0.5]
    both(&p([0.0, 1.0]), 1.0)?; // a tie along u = 1, x ∈ [0, 0.5]
    both(&p([-1.0, 0.0]), 0.0)?;
    both(&p([0.0, -1.0]), 1.0)?;
    both(&p([1.0, 1.0]), 1.5)?; // a tie along the cut
    both(&p([2.0, 1.0]), 2.5)?; // the vertex (1, 0.5)
    both(&p([-0.5, 2.0]), 2.0)?; // the corner (0, 1)
    // The zero objective: any feasible point.
    for solver in [
        &mut Seidel::new() as &mut dyn KnotSolver,
        &mut ClarabelSolver::default(),
    ] {
        let opt = some(solver, &p([0.0, 0.0]))?;
        assert!(violation(&p([0.0, 0.0]), opt.x, opt.u) <= 1e-9, "{opt:?}");
    }
    // Seidel's tie point lies on the active constraints exactly.
    let opt = some(&mut Seidel::new(), &p([1.0, 1.0]))?;
    assert!((opt.x + opt.u - 1.5).abs() <= 1e-15, "{opt:?}");
    Ok(())
}

#[test]
fn seidel_vertices_are_exact() -> TestResult {
    // Lines through (0.3, −0.7) with awkward coefficients: the vertex comes from a 2×2 solve,
    // so it matches the exact intersection to rounding.
    let (x0, u0) = (0.3, -0.7);
    let rows = knot(vec![
        row(0.7, 1.3, -INF, 0.7 * u0 + 1.3 * x0),
        row(-0.2, 0.9, -INF, -0.2 * u0 + 0.9 * x0),
    ]);
    let p = lp(&rows, &[], (0.0, 1.0), (-1.0, 1.0), [1.0, 0.0]);
    let opt = some(&mut Seidel::new(), &p)?;
    assert!(
        (opt.x - x0).abs() <= 1e-14 && (opt.u - u0).abs() <= 1e-14,
        "{opt:?}"
    );
    Ok(())
}

/// Scan a `(n + 1)²` grid over the box for exactly feasible points: none may beat the
/// optimum `opt` by more than `slack` relative to `max(1, |value|)` (exactly feasible points
/// cannot beat the true optimum, so this is stricter than "by the grid's resolution"), and
/// `opt` must be feasible within 1e-9. Returns how many grid points were feasible.
fn scan(p: &KnotLp<'_>, opt: &KnotOptimum, n: usize, slack: f64) -> usize {
    let (xr, ur) = ((p.x_range.0, p.x_range.1.min(p.rows.x_max)), p.u_range);
    let (dx, du) = ((xr.1 - xr.0) / n as f64, (ur.1 - ur.0) / n as f64);
    let best = p.value(opt);
    let mut grid_best = f64::NEG_INFINITY;
    let mut feasible = 0;
    for i in 0..=n {
        for j in 0..=n {
            let (x, u) = (xr.0 + i as f64 * dx, ur.0 + j as f64 * du);
            if exactly_feasible(p, x, u) {
                feasible += 1;
                grid_best = grid_best.max(p.objective[0] * x + p.objective[1] * u);
            }
        }
    }
    assert!(
        grid_best <= best + slack * best.abs().max(1.0),
        "grid {grid_best} beats {best} on {p:?}"
    );
    let v = violation(p, opt.x, opt.u);
    assert!(v <= 1e-9, "{opt:?} violates by {v:e} on {p:?}");
    feasible
}

fn random3(rng: &mut ChaCha8Rng, r: f64) -> [f64; 3] {
    [0, 1, 2].map(|_| rng.random_range(-r..r))
}

#[test]
fn cones_against_a_scan() -> TestResult {
    let mut rng = ChaCha8Rng::seed_from_u64(4242);
    let mut clarabel = ClarabelSolver::default();
    let mut auto = AutoSolver::new();
    let mut unpolished = ClarabelSolver::new(ClarabelSettings {
        polish: false,
        ..ClarabelSettings::default()
    });
    let mut ellipse = EllipseSolver::new();
    let mut worst: (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut worst_closed: f64 = 0.0;
    let mut seen = 0;
    for trial in 0..30 {
        let mut rows = knot(vec![]);
        rows.cones.push(cone(
            random3(&mut rng, 1.0),
            random3(&mut rng, 2.0),
            rng.random_range(1.0..10.0),
        ));
        for _ in 0..(trial % 3) {
            rows.cones.push(cone(
                random3(&mut rng, 1.0),
                random3(&mut rng, 2.0),
                rng.random_range(1.0..10.0),
            ));
        }
        for _ in 0..rng.random_range(0..4) {
            let limit = rng.random_range(1.0..10.0);
            rows.linear.push(row(
                rng.random_range(-1.0..1.0),
                rng.random_range(-2.0..2.0),
                -limit,
                limit,
            ));
        }
        let delta = 0.05;
        let extra = [row(2.0 * delta, 1.0, -INF, rng.random_range(1.0..10.0))];
        let (xr, ur) = ((0.0, 10.0), (-20.0, 20.0));
        for objective in AXES.into_iter().chain([[0.8, 0.6]]) {
            let p = lp(&rows, &extra, xr, ur, objective);
            let opt = some(&mut clarabel, &p)?;
            seen += scan(&p, &opt, 200, 1e-9);
            if rows.cones.len() == 1 {
                // One cone: the closed form, the same optimum, and what auto picks.
                let closed = some(&mut ellipse, &p)?;
                seen += scan(&p, &closed, 200, 1e-9);
                let d = rel_diff(p.value(&closed), p.value(&opt));
                worst_closed = worst_closed.max(d);
                assert!(
                    d <= AGREE,
                    "ellipse {closed:?} vs clarabel {opt:?} on {p:?}"
                );
                assert_eq!(auto.solve(&p)?, Some(closed), "auto is the ellipse solver");
            } else {
                assert_eq!(
                    auto.solve(&p)?,
                    Some(opt),
                    "auto is clarabel at a knot with more cones"
                );
            }
            // The polish moves the point onto its active constraints without losing objective.
            let raw = some(&mut unpolished, &p)?;
            let d = rel_diff(p.value(&raw), p.value(&opt));
            worst.0 = worst.0.max(d);
            worst.1 = worst.1.max(violation(&p, opt.x, opt.u));
            worst.2 = worst.2.max(violation(&p, raw.x, raw.u));
            assert!(d <= AGREE, "polished {opt:?} vs raw {raw:?} on {p:?}");
        }
    }
    assert!(seen > 1000, "the grids saw {seen} feasible points");
    eprintln!(
        "cones: worst polished-raw difference {:e}, violation polished {:e}, raw {:e}; \
         ellipse-clarabel {worst_closed:e}",
        worst.0, worst.1, worst.2
    );
    Ok(())
}

#[test]
fn cones_against_closed_forms() -> TestResult {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut clarabel = ClarabelSolver::default();
    let mut worst: f64 = 0.0;
    for _ in 0..20 {
        let a = random3(&mut rng, 1.0);
        let na = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        let limit = rng.random_range(1.0..10.0);
        // b = 0: |u|·‖a‖ ≤ A, so max u = A/‖a‖ (the box is wide enough) and max x = X.
        let mut rows = knot(vec![]);
        rows.cones.push(cone(a, [0.0; 3], limit));
        let ur = (-1e3, 1e3);
        for (objective, expected) in [
            ([0.0, 1.0], limit / na),
            ([0.0, -1.0], limit / na),
            ([1.0, 0.0], 5.0),
        ] {
            let p = lp(&rows, &[], (0.0, 5.0), ur, objective);
            let opt = some(&mut clarabel, &p)?;
            let d = rel_diff(p.value(&opt), expected);
            worst = worst.max(d);
            assert!(d <= AGREE, "{opt:?} vs {expected} on {p:?}");
            assert!(violation(&p, opt.x, opt.u) <= 1e-9, "{opt:?} on {p:?}");
        }
        // General b, u free: max x = A/‖b⊥‖ with b⊥ the part of b orthogonal to a, reached at
        // u = −x (a·b)/‖a‖².
        let b = random3(&mut rng, 2.0);
        let ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let bp = [0, 1, 2].map(|k| b[k] - ab / (na * na) * a[k]);
        let nbp = (bp[0] * bp[0] + bp[1] * bp[1] + bp[2] * bp[2]).sqrt();
        let mut rows = knot(vec![]);
        rows.cones.push(cone(a, b, limit));
        let expected = limit / nbp;
        let p = lp(&rows, &[], (0.0, 2.0 * expected), (-1e4, 1e4), [1.0, 0.0]);
        let opt = some(&mut clarabel, &p)?;
        let d = rel_diff(opt.x, expected);
        worst = worst.max(d);
        assert!(d <= AGREE, "{opt:?} vs {expected} on {p:?}");
        assert!(violation(&p, opt.x, opt.u) <= 1e-9, "{opt:?} on {p:?}");
        let u_star = -opt.x * ab / (na * na);
        assert!(rel_diff(opt.u, u_star) <= 1e-6, "{opt:?} vs u = {u_star}");
    }
    eprintln!("worst relative difference from the closed forms {worst:e}");
    Ok(())
}

#[test]
fn seidel_refuses_cones_and_auto_picks() -> TestResult {
    let mut rows = knot(vec![row(1.0, 0.0, -1.0, 1.0)]);
    let p = lp(&rows, &[], (0.0, 1.0), (-2.0, 2.0), [0.0, 1.0]);
    let mut auto = AutoSolver::new();
    assert_eq!(auto.name(), "auto");
    assert_eq!(auto.solve(&p)?, Seidel::new().solve(&p)?);
    rows.cones.push(cone([1.0, 0.0, 0.0], [0.0; 3], 0.5));
    let p = lp(&rows, &[], (0.0, 1.0), (-2.0, 2.0), [0.0, 1.0]);
    let err = Seidel::new().solve(&p);
    assert!(
        matches!(
            err,
            Err(SolverError::ConesUnsupported {
                solver: "seidel",
                cones: 1,
                ..
            })
        ),
        "{err:?}"
    );
    let opt = some(&mut auto, &p)?;
    assert!(rel_diff(opt.u, 0.5) <= AGREE, "{opt:?}");
    Ok(())
}

#[test]
fn non_finite_inputs_are_errors() {
    let rows = knot(vec![row(f64::NAN, 1.0, -1.0, 1.0)]);
    let bad_rows = lp(&rows, &[], (0.0, 1.0), (-1.0, 1.0), [1.0, 0.0]);
    let fine = knot(vec![]);
    let bad_range = lp(&fine, &[], (0.0, INF), (-1.0, 1.0), [1.0, 0.0]);
    let bad_objective = lp(&fine, &[], (0.0, 1.0), (-1.0, 1.0), [f64::NAN, 0.0]);
    let nan_bound = [row(1.0, 1.0, f64::NAN, 1.0)];
    let bad_bound = lp(&fine, &nan_bound, (0.0, 1.0), (-1.0, 1.0), [1.0, 0.0]);
    for p in [bad_rows, bad_range, bad_objective, bad_bound] {
        for solver in [
            &mut Seidel::new() as &mut dyn KnotSolver,
            &mut ClarabelSolver::default(),
        ] {
            let r = solver.solve(&p);
            assert!(matches!(r, Err(SolverError::NonFinite { .. })), "{r:?}");
        }
    }
}

#[test]
fn seidel_reuses_its_scratch() -> TestResult {
    // The same solver over many programs of different sizes gives what a fresh one gives.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut reused = Seidel::with_capacity(24);
    for _ in 0..50 {
        let (rows, extra, xr, ur) = random_program(&mut rng, Shape::Plain);
        let p = lp(&rows, &extra, xr, ur, [1.0, 0.0]);
        assert_eq!(reused.solve(&p)?, Seidel::new().solve(&p)?);
    }
    Ok(())
}
