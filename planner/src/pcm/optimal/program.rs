//! The whole-grid second-order cone program of one iteration of [`super::optimal`]: every
//! knot's rows, the coupling between knots, the motion time as cones, the jerk rows
//! linearised at the last iterate.
//!
//! Variables, for knots `0..=M` (`M` intervals): `x_k = ṡ²`, `u_k = s̈` at every knot,
//! `r_k ≤ √x_k` from the start's last knot to the stop's first, `τ_p` the time of every piece
//! (the start, each interval between, the stop). The acceleration and jerk rows held are those
//! of [`Keep`]. Every constraint is
//! written as an affine expression `e(z)` that must lie in a cone (`= 0`, `≥ 0`, or a
//! second-order cone `e₀ ≥ ‖e₁…‖`), which is Clarabel's `s = b − A z ∈ K` with `A = −∇e`,
//! `b = e(0)`.

use ::clarabel::algebra::CscMatrix;
use ::clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

use crate::pcm::rows::KnotRows;

use crate::trajectory::knot_law::START_KAPPA;

/// An affine expression `c + Σ a_i z_i`.
#[derive(Debug, Clone, Default)]
struct Affine {
    c: f64,
    terms: Vec<(usize, f64)>,
}

impl Affine {
    fn constant(c: f64) -> Affine {
        Affine {
            c,
            terms: Vec::new(),
        }
    }

    fn var(i: usize, a: f64) -> Affine {
        Affine {
            c: 0.0,
            terms: vec![(i, a)],
        }
    }

    fn plus(mut self, i: usize, a: f64) -> Affine {
        if a != 0.0 {
            self.terms.push((i, a));
        }
        self
    }

    fn add(mut self, other: &Affine, scale: f64) -> Affine {
        self.c += scale * other.c;
        for &(i, a) in &other.terms {
            if a != 0.0 {
                self.terms.push((i, scale * a));
            }
        }
        self
    }

    fn scaled(mut self, scale: f64) -> Affine {
        self.c *= scale;
        for t in &mut self.terms {
            t.1 *= scale;
        }
        self
    }
}

/// Where each variable lives in `z`, and the rest ends: the jerk-limited start covers knots
/// `0..=start`, the stop knots `stop..=M`, `s̈` is linear in `s` between (see the module docs
/// of `trajectory::knot_law`).
#[derive(Debug, Clone, Copy)]
pub(super) struct Layout {
    /// Knots `M + 1`.
    pub knots: usize,
    /// The last knot of the start.
    pub start: usize,
    /// The first knot of the stop.
    pub stop: usize,
    /// The scale `X₀` of `x` and `u` (the largest `x̄`).
    pub scale: f64,
}

impl Layout {
    pub fn x(&self, k: usize) -> usize {
        k
    }
    pub fn u(&self, k: usize) -> usize {
        self.knots + k
    }
    /// `r_k ≤ √x_k` for `k` in `start..=stop`.
    fn r(&self, k: usize) -> usize {
        2 * self.knots + k - self.start
    }
    /// The time of piece `p`: 0 the start, `1..=stop − start` the linear intervals, then the
    /// stop.
    fn tau(&self, p: usize) -> usize {
        2 * self.knots + (self.stop - self.start + 1) + p
    }
    fn pieces(&self) -> usize {
        self.stop - self.start + 2
    }
    fn len(&self) -> usize {
        self.tau(self.pieces())
    }
}

/// The program being built.
#[derive(Debug, Default)]
struct Builder {
    zero: Vec<Affine>,
    nonneg: Vec<Affine>,
    socs: Vec<Vec<Affine>>,
}

/// The solution of one iteration.
#[derive(Debug, Clone)]
pub(super) struct Iterate {
    pub x: Vec<f64>,
    pub u: Vec<f64>,
    /// The program's objective, `Σ τ_k`.
    pub objective: f64,
}

/// Why an iteration gave no iterate.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum ProgramError {
    Setup(String),
    Status(SolverStatus),
}

/// `s⃛ / ṡ = du/ds` at knot `k` on its interval `i` (`k − 1` or `k`) as an affine expression:
/// `(2/9) x_k / σ²` in the start and stop (`σ` the distance from the rest end), the slope of
/// the linear `u` between.
fn kappa(l: &Layout, s: &[f64], k: usize, i: usize) -> Affine {
    if i < l.start {
        Affine::var(l.x(k), START_KAPPA / (s[k] * s[k]))
    } else if i >= l.stop {
        let sigma = 1.0 - s[k];
        Affine::var(l.x(k), START_KAPPA / (sigma * sigma))
    } else {
        let len = s[i + 1] - s[i];
        Affine::var(l.u(i + 1), 1.0 / len).plus(l.u(i), -1.0 / len)
    }
}

/// The largest path jerk `s⃛` the jerk rows at a rest end allow (`y⃛ = y_s s⃛` at rest).
pub(super) fn rest_jerk(end: &KnotRows) -> f64 {
    let mut j_max = f64::INFINITY;
    for row in &end.jerk {
        if row.s != 0.0 {
            j_max = j_max.min(row.limit / row.s.abs());
        }
    }
    for row in &end.jerk_cones {
        let n = row.s.iter().map(|v| v * v).sum::<f64>().sqrt();
        if n > 0.0 {
            j_max = j_max.min(row.limit / n);
        }
    }
    j_max
}

/// The largest `|s̈|` the acceleration rows at a rest end allow (`ÿ = y_s s̈` at rest), both
/// signs.
pub(super) fn rest_acceleration(end: &KnotRows) -> f64 {
    let mut a_max = f64::INFINITY;
    for row in &end.linear {
        if row.a != 0.0 {
            let (lo, hi) = (row.lo / row.a, row.hi / row.a);
            let (lo, hi) = if row.a > 0.0 { (lo, hi) } else { (hi, lo) };
            a_max = a_max.min(hi.abs()).min(lo.abs());
        }
    }
    for row in &end.cones {
        let n = row.a.iter().map(|v| v * v).sum::<f64>().sqrt();
        if n > 0.0 {
            a_max = a_max.min(row.limit / n);
        }
    }
    a_max
}

/// The largest `x` at distance `len` from a rest end that the jerk rows there allow: the
/// start `s = j t³/6` has `j = (2/9) x^{3/2}/len²` and joint (or axis) jerk `y_s j` at rest.
pub(super) fn rest_cap(end: &KnotRows, len: f64) -> f64 {
    (rest_jerk(end) * len * len / START_KAPPA).powf(2.0 / 3.0)
}

/// Which acceleration and jerk rows of each knot a program holds, in the order of
/// [`ratios`] (velocity bounds and the time's cones are always held).
pub(super) type Keep = Vec<Vec<bool>>;

/// Every row held.
pub(super) fn keep_all(rows: &[KnotRows]) -> Keep {
    rows.iter().map(|r| vec![true; row_count(r)]).collect()
}

/// The acceleration and jerk rows of a knot: linear, cones, then for each of the two
/// intervals next to it the jerk rows and the jerk cones.
pub(super) fn row_count(r: &KnotRows) -> usize {
    r.linear.len() + r.cones.len() + 2 * (r.jerk.len() + r.jerk_cones.len())
}

/// Each row's value over its limit at the motion `(x, u)` (the true rows, not their tangents;
/// 0 at the rest ends), in the order of [`Keep`].
pub(super) fn ratios(
    rows: &[KnotRows],
    (start, stop): (usize, usize),
    x: &[f64],
    u: &[f64],
) -> Vec<Vec<f64>> {
    let n = rows.len();
    let m = n - 1;
    let l = Layout {
        knots: n,
        start,
        stop,
        scale: 1.0,
    };
    let s: Vec<f64> = rows.iter().map(|r| r.s).collect();
    let value = |e: &Affine| {
        e.c + e
            .terms
            .iter()
            .map(|&(i, a)| a * if i < n { x[i] } else { u[i - n] })
            .sum::<f64>()
    };
    let norm = |v: [f64; 3]| v.iter().map(|c| c * c).sum::<f64>().sqrt();
    rows.iter()
        .enumerate()
        .map(|(k, row)| {
            let mut out = Vec::with_capacity(row_count(row));
            if k == 0 || k == m {
                out.resize(row_count(row), 0.0);
                return out;
            }
            let (xk, uk) = (x[k], u[k]);
            for r in &row.linear {
                let v = r.a * uk + r.b * xk;
                let up = if r.hi.is_finite() && r.hi > 0.0 {
                    v / r.hi
                } else {
                    0.0
                };
                let down = if r.lo.is_finite() && r.lo < 0.0 {
                    v / r.lo
                } else {
                    0.0
                };
                out.push(up.max(down));
            }
            for c in &row.cones {
                out.push(norm([0, 1, 2].map(|i| c.a[i] * uk + c.b[i] * xk)) / c.limit);
            }
            let speed = xk.max(0.0).sqrt();
            for side in [k - 1, k] {
                let kap = value(&kappa(&l, &s, k, side));
                for r in &row.jerk {
                    out.push((r.s * kap + r.ss3 * uk + r.sss * xk).abs() * speed / r.limit);
                }
                for r in &row.jerk_cones {
                    let v = [0, 1, 2].map(|i| r.s[i] * kap + r.ss3[i] * uk + r.sss[i] * xk);
                    out.push(norm(v) * speed / r.limit);
                }
            }
            out
        })
        .collect()
}

/// Build and solve the program with the jerk rows' right sides `J/√x` replaced by their
/// tangents at `xbar` (an inner approximation: `J/√x` is convex).
pub(super) fn solve(
    rows: &[KnotRows],
    xbar: &[f64],
    (start, stop): (usize, usize),
    keep: &Keep,
    settings: &DefaultSettings<f64>,
) -> Result<Iterate, ProgramError> {
    let n = rows.len();
    let m = n - 1;
    let top = xbar.iter().copied().fold(0.0, f64::max);
    let l = Layout {
        knots: n,
        start,
        stop,
        scale: if top > 0.0 && top.is_finite() {
            top
        } else {
            1.0
        },
    };
    let s: Vec<f64> = rows.iter().map(|r| r.s).collect();
    let mut b = Builder::default();

    // Rest at both ends.
    for k in [0, m] {
        b.zero.push(Affine::var(l.x(k), 1.0));
        b.zero.push(Affine::var(l.u(k), 1.0));
    }
    // The start and stop: x = x_end (σ/σ_end)^{4/3}, u = ±(2/3) x/σ.
    for k in 1..=start {
        if k < start {
            b.zero.push(
                Affine::var(l.x(k), 1.0).plus(l.x(start), -(s[k] / s[start]).powf(4.0 / 3.0)),
            );
        }
        b.zero
            .push(Affine::var(l.u(k), 1.0).plus(l.x(k), -2.0 / (3.0 * s[k])));
    }
    for k in stop..m {
        let sigma = 1.0 - s[k];
        if k > stop {
            b.zero.push(
                Affine::var(l.x(k), 1.0)
                    .plus(l.x(stop), -(sigma / (1.0 - s[stop])).powf(4.0 / 3.0)),
            );
        }
        b.zero
            .push(Affine::var(l.u(k), 1.0).plus(l.x(k), 2.0 / (3.0 * sigma)));
    }
    // Between them: x_{k+1} = x_k + (u_k + u_{k+1}) Δs.
    for k in start..stop {
        let len = s[k + 1] - s[k];
        b.zero.push(
            Affine::var(l.x(k + 1), 1.0)
                .plus(l.x(k), -1.0)
                .plus(l.u(k), -len)
                .plus(l.u(k + 1), -len),
        );
    }
    // The rest ends' jerk: a cap on x where the start and stop end.
    for (k, end, len) in [(start, &rows[0], s[start]), (stop, &rows[m], 1.0 - s[stop])] {
        let cap = rest_cap(end, len);
        if cap.is_finite() {
            b.nonneg
                .push(Affine::constant(1.0).plus(l.x(k), -1.0 / cap));
        }
    }
    for k in 1..m {
        let row = &rows[k];
        let xk = l.x(k);
        let uk = l.u(k);
        b.nonneg.push(Affine::var(xk, 1.0));
        if row.x_max.is_finite() {
            let scale = 1.0 / row.x_max.max(f64::MIN_POSITIVE);
            b.nonneg.push(Affine::constant(1.0).plus(xk, -scale));
        }
        // The rows this program holds, in the order of `ratios`.
        let mut held = keep[k].iter().copied();
        let mut next = || held.next().unwrap_or(true);
        // Acceleration rows: lo ≤ a u + b x ≤ hi.
        for r in &row.linear {
            let size = r.a.abs().max(r.b.abs());
            if !next() || size == 0.0 {
                continue;
            }
            let e = Affine::var(uk, r.a / size).plus(xk, r.b / size);
            if r.hi.is_finite() {
                b.nonneg.push(Affine::constant(r.hi / size).add(&e, -1.0));
            }
            if r.lo.is_finite() {
                b.nonneg.push(Affine::constant(-r.lo / size).add(&e, 1.0));
            }
        }
        for c in &row.cones {
            if !next() {
                continue;
            }
            let mut cone = vec![Affine::constant(1.0)];
            for i in 0..3 {
                cone.push(Affine::var(uk, c.a[i] / c.limit).plus(xk, c.b[i] / c.limit));
            }
            b.socs.push(cone);
        }
        // Jerk rows on both intervals next to the knot: |L| ≤ J/√x ≈ J/√x̄ (3/2 − x/(2x̄)).
        let xb = xbar[k];
        for side in [k - 1, k] {
            let kap = kappa(&l, &s, k, side);
            for r in &row.jerk {
                if !next() {
                    continue;
                }
                let alpha = 1.5 * r.limit / xb.sqrt();
                let beta = 0.5 * r.limit / (xb * xb.sqrt());
                let lin = Affine::default()
                    .add(&kap, r.s)
                    .plus(uk, r.ss3)
                    .plus(xk, r.sss);
                let tangent = Affine::constant(alpha).plus(xk, -beta);
                b.nonneg
                    .push(tangent.clone().add(&lin, -1.0).scaled(1.0 / alpha));
                b.nonneg.push(tangent.add(&lin, 1.0).scaled(1.0 / alpha));
            }
            for r in &row.jerk_cones {
                if !next() {
                    continue;
                }
                let alpha = 1.5 * r.limit / xb.sqrt();
                let beta = 0.5 * r.limit / (xb * xb.sqrt());
                let mut cone = vec![Affine::constant(1.0).plus(xk, -beta / alpha)];
                for i in 0..3 {
                    cone.push(
                        Affine::default()
                            .add(&kap, r.s[i] / alpha)
                            .plus(uk, r.ss3[i] / alpha)
                            .plus(xk, r.sss[i] / alpha),
                    );
                }
                b.socs.push(cone);
            }
        }
        // r_k² ≤ x_k: ‖(2r, x − 1)‖ ≤ x + 1.
        if k < start || k > stop {
            continue;
        }
        b.socs.push(vec![
            Affine::constant(1.0).plus(xk, 1.0),
            Affine::var(l.r(k), 2.0),
            Affine::constant(-1.0).plus(xk, 1.0),
        ]);
    }
    // The time of each piece: τ (r_k + r_{k+1}) ≥ 2Δs between, τ r ≥ 3σ for the start and
    // stop (`s = j t³/6` lasts `3 s/ṡ`), as ‖(2c, τ − w)‖ ≤ τ + w with c² the right side.
    for p in 0..l.pieces() {
        let (w, c2) = if p == 0 {
            (Affine::var(l.r(start), 1.0), 3.0 * s[start])
        } else if p == l.pieces() - 1 {
            (Affine::var(l.r(stop), 1.0), 3.0 * (1.0 - s[stop]))
        } else {
            let k = start + p - 1;
            (
                Affine::var(l.r(k), 1.0).plus(l.r(k + 1), 1.0),
                2.0 * (s[k + 1] - s[k]),
            )
        };
        let tau = Affine::var(l.tau(p), 1.0);
        b.socs.push(vec![
            tau.clone().add(&w, 1.0),
            Affine::constant(2.0 * c2.sqrt()),
            tau.add(&w, -1.0),
        ]);
    }
    run(&b, &l, settings)
}

/// Weight of the smoothing term of the objective (see [`smoothing`]), relative to the motion
/// time in the solver's units.
pub(super) const SMOOTHING: f64 = 1e-6;

/// `½ zᵀ P z = w Σ (u'_{k+1} − 2u'_k + u'_{k−1})²` over the linear pieces: where no limit
/// binds the path jerk, the program alone leaves `κ` free to zigzag from knot to knot (the
/// jerk reversing within a sample period, which a check at a low rate cannot tell from a
/// jerk that breaks no limit); this picks the smoothest of the motions as fast, at a cost
/// below 1e-5 of the time.
fn smoothing(l: &Layout) -> CscMatrix<f64> {
    let n = 2 * l.knots + (l.stop - l.start + 1) + l.pieces();
    let mut entries = std::collections::BTreeMap::new();
    for k in l.start + 1..l.stop {
        let d = [(l.u(k - 1), 1.0), (l.u(k), -2.0), (l.u(k + 1), 1.0)];
        for &(i, a) in &d {
            for &(j, b) in &d {
                if i <= j {
                    *entries.entry((j, i)).or_insert(0.0) += 2.0 * SMOOTHING * a * b;
                }
            }
        }
    }
    let (mut ri, mut ci, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    for ((col, row), v) in entries {
        ri.push(row);
        ci.push(col);
        vals.push(v);
    }
    CscMatrix::new_from_triplets(n, n, ri, ci, vals)
}

/// Assemble `A`, `b`, the cones, and solve.
fn run(b: &Builder, l: &Layout, settings: &DefaultSettings<f64>) -> Result<Iterate, ProgramError> {
    let nvar = l.len();
    let (mut ri, mut ci, mut vals, mut rhs) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut cones = Vec::new();
    let mut row = 0;
    // The variables the solver sees are scaled to about 1: x = X₀ x', u = X₀ u',
    // r = √X₀ r', τ = τ'/√X₀ (a path of 400 turns has x ≈ 1e-5, far below the cones' 1).
    let x0 = l.scale;
    let unit = |i: usize| {
        if i < 2 * l.knots {
            x0
        } else if i < l.tau(0) {
            x0.sqrt()
        } else {
            1.0 / x0.sqrt()
        }
    };
    let mut push = |e: &Affine, row: &mut usize| {
        for &(i, a) in &e.terms {
            ri.push(*row);
            ci.push(i);
            vals.push(-a * unit(i));
        }
        rhs.push(e.c);
        *row += 1;
    };
    for e in &b.zero {
        push(e, &mut row);
    }
    cones.push(SupportedConeT::ZeroConeT(b.zero.len()));
    for e in &b.nonneg {
        push(e, &mut row);
    }
    cones.push(SupportedConeT::NonnegativeConeT(b.nonneg.len()));
    for cone in &b.socs {
        for e in cone {
            push(e, &mut row);
        }
        cones.push(SupportedConeT::SecondOrderConeT(cone.len()));
    }
    let a = CscMatrix::new_from_triplets(row, nvar, ri, ci, vals);
    let p = smoothing(l);
    let mut q = vec![0.0; nvar];
    for p in 0..l.pieces() {
        q[l.tau(p)] = 1.0;
    }
    let mut solver = DefaultSolver::new(&p, &q, &a, &rhs, &cones, settings.clone())
        .map_err(|e| ProgramError::Setup(e.to_string()))?;
    solver.solve();
    if solver.solution.status != SolverStatus::Solved && !settings.iterative_refinement_enable {
        // Not solved without iterative refinement of the KKT solves: again, with it.
        let refined = DefaultSettings {
            iterative_refinement_enable: true,
            ..settings.clone()
        };
        solver = DefaultSolver::new(&p, &q, &a, &rhs, &cones, refined)
            .map_err(|e| ProgramError::Setup(e.to_string()))?;
        solver.solve();
    }
    let status = solver.solution.status;
    if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return Err(ProgramError::Status(status));
    }
    let z = &solver.solution.x;
    if z.iter().any(|v| !v.is_finite()) {
        return Err(ProgramError::Status(status));
    }
    let n = l.knots;
    let mut x: Vec<f64> = (0..n).map(|k| (x0 * z[l.x(k)]).max(0.0)).collect();
    let mut u: Vec<f64> = (0..n).map(|k| x0 * z[l.u(k)]).collect();
    // The ends are at rest exactly.
    x[0] = 0.0;
    x[n - 1] = 0.0;
    u[0] = 0.0;
    u[n - 1] = 0.0;
    Ok(Iterate {
        x,
        u,
        objective: (0..l.pieces()).map(|p| z[l.tau(p)]).sum::<f64>() / x0.sqrt(),
    })
}
