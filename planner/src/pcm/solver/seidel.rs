//! Seidel's incremental algorithm for the two-variable LP, exact and allocation-free.
//!
//! The method, as TOPP-RA's default `seidel` solver wrapper uses it (this is a fresh
//! implementation of the same idea):
//!
//! 1. Check the numbers and fold the box: `x ∈ [x_range.0, min(x_range.1, x_max)]`,
//!    `u ∈ [u_range.0, u_range.1]`. The box is finite, so every program is bounded.
//! 2. Turn each linear row `lo ≤ a·u + b·x ≤ hi` into at most two half-planes
//!    `n·(x, u) ≤ d` (an infinite side is dropped). A degenerate row, whose variable part
//!    over the box is negligible (see [`FEASIBILITY_TOL`]), is vacuous when its bound admits
//!    0 and makes the program infeasible otherwise.
//! 3. If `x` (or `u`) is fixed by its range, the program is a 1-D LP in the other variable:
//!    intersect the intervals each half-plane gives and take the end the objective prefers.
//! 4. Otherwise start at the box corner the objective prefers (the optimum of the box alone)
//!    and add the half-planes one by one, in order. While the current optimum satisfies the
//!    new half-plane (within tolerance) it stays optimal. When it does not, the new optimum
//!    lies on the half-plane's boundary line (the segment from any feasible optimum to the old
//!    one crosses it), so solve the 1-D LP on that line against the box and every earlier
//!    half-plane: each gives a bound on the line's parameter, parallel ones are either
//!    satisfied along the whole line or make the program infeasible, and an empty interval
//!    means infeasible.
//! 5. The new optimum is the end of the interval the objective prefers; it is recomputed as
//!    the intersection of the two lines that define it by a 2×2 solve (Cramer's rule, relative
//!    to the box centre), never iterated, so it lies on its active constraints to rounding.
//!
//! Ties (an objective parallel to an edge, or the zero objective) are broken towards the
//! lower end of the line's parameter: any optimum is a true optimum. The deterministic order
//! makes the worst case quadratic in the number of rows, which is harmless at a knot's few
//! dozen rows.
//!
//! A tolerance of [`FEASIBILITY_TOL`] relative to each row's scale over the box decides
//! whether a point satisfies a half-plane and whether an interval that came out empty by
//! rounding only (three lines through one vertex, a box of zero width) is really empty; two
//! lines count as parallel when the sine of their angle is at most [`PARALLEL_TOL`].
//!
//! [`FEASIBILITY_TOL`]: super::FEASIBILITY_TOL

use super::{CheckedBox, Half, KnotLp, KnotOptimum, KnotSolver, SolverError, check_lp, row_halves};

/// Two lines count as parallel when `|n_i × n_j| ≤ PARALLEL_TOL · |n_i|·|n_j|`.
///
/// A half-plane parallel to the line it is checked on bounds nothing along it; it is tested
/// once, at the point of the line nearest the box centre, with its feasibility tolerance.
pub const PARALLEL_TOL: f64 = 1e-13;

/// The closed-form two-variable LP solver (linear rows only).
///
/// It keeps its half-planes in a scratch vector that grows to the largest knot it has seen
/// and is reused: once it is large enough (see [`Seidel::with_capacity`]) a solve allocates
/// nothing.
#[derive(Debug, Clone, Default)]
pub struct Seidel {
    halves: Vec<Half>,
}

impl Seidel {
    /// A solver with an empty scratch.
    pub fn new() -> Seidel {
        Seidel::default()
    }

    /// A solver whose scratch already has room for `rows` two-sided linear rows besides the
    /// box, so that no solve with at most that many rows (knot and extra rows together)
    /// allocates.
    pub fn with_capacity(rows: usize) -> Seidel {
        Seidel {
            halves: Vec::with_capacity(2 * rows + 4),
        }
    }
}

impl KnotSolver for Seidel {
    fn name(&self) -> &'static str {
        "seidel"
    }

    fn solve(&mut self, lp: &KnotLp<'_>) -> Result<Option<KnotOptimum>, SolverError> {
        if !lp.rows.cones.is_empty() {
            return Err(SolverError::ConesUnsupported {
                solver: "seidel",
                s: lp.rows.s,
                cones: lp.rows.cones.len(),
            });
        }
        let Some(bx) = program_halves(lp, &mut self.halves)? else {
            return Ok(None);
        };
        let z = solve_halves(&self.halves, &bx, lp.objective);
        Ok(z.map(|[x, u]| KnotOptimum { x, u }))
    }
}

/// Steps 1 and 2: check the program and fold its box, then its box sides and linear rows as
/// half-planes into `halves` (cleared first); `Ok(None)` when the box is empty or a degenerate
/// row makes the program infeasible.
pub(super) fn program_halves(
    lp: &KnotLp<'_>,
    halves: &mut Vec<Half>,
) -> Result<Option<CheckedBox>, SolverError> {
    let Some(bx) = check_lp(lp)? else {
        return Ok(None);
    };
    halves.clear();
    box_halves(&bx, halves);
    Ok(row_halves(lp, &bx, halves).then_some(bx))
}

/// The four sides of the box as half-planes (the first four of every half-plane list here).
pub(super) fn box_halves(bx: &CheckedBox, halves: &mut Vec<Half>) {
    let sides = [
        ([1.0, 0.0], bx.x.1),
        ([-1.0, 0.0], -bx.x.0),
        ([0.0, 1.0], bx.u.1),
        ([0.0, -1.0], -bx.u.0),
    ];
    for (n, d) in sides {
        halves.push(Half {
            n,
            d,
            tol: bx.tol(n, d),
        });
    }
}

/// Steps 3–5 over `halves` (the box sides first, as [`box_halves`] gives them): the optimum
/// of `c·z`, or `None` when the half-planes leave nothing.
pub(super) fn solve_halves(halves: &[Half], bx: &CheckedBox, c: [f64; 2]) -> Option<[f64; 2]> {
    if bx.x.0 == bx.x.1 {
        fixed(halves, bx, c, 0)
    } else if bx.u.0 == bx.u.1 {
        fixed(halves, bx, c, 1)
    } else {
        incremental(halves, bx, c)
    }
}

/// A bound on a 1-D parameter and the half-plane that gives it.
#[derive(Debug, Clone, Copy)]
struct End {
    value: f64,
    /// The half-plane's index (`usize::MAX` for none).
    index: usize,
    /// How fast the half-plane's residual grows past this end, per unit of the parameter.
    rate: f64,
    tol: f64,
}

/// Pick the end of `[lo, hi]` the objective slope `slope` prefers, or, when the interval came
/// out empty, an end whose violation of the other end's half-plane is within its tolerance.
fn pick(lo: End, hi: End, slope: f64) -> Option<End> {
    if lo.value <= hi.value {
        return Some(if slope > 0.0 { hi } else { lo });
    }
    let gap = lo.value - hi.value;
    if hi.rate * gap <= hi.tol {
        Some(lo)
    } else if lo.rate * gap <= lo.tol {
        Some(hi)
    } else {
        None
    }
}

/// Step 3: the variable `k` is fixed by its range; a 1-D LP in the other one.
fn fixed(halves: &[Half], bx: &CheckedBox, c: [f64; 2], k: usize) -> Option<[f64; 2]> {
    let f = 1 - k;
    let w = if k == 0 { bx.x.0 } else { bx.u.0 };
    let range = if f == 0 { bx.x } else { bx.u };
    let side = |n: [f64; 2], d: f64, value: f64| End {
        value,
        index: usize::MAX,
        rate: 1.0,
        tol: bx.tol(n, d),
    };
    let mut unit = [0.0, 0.0];
    unit[f] = 1.0;
    let mut lo = side([-unit[0], -unit[1]], -range.0, range.0);
    let mut hi = side(unit, range.1, range.1);
    // The box sides are halves[0..4]; the rows follow.
    for (index, h) in halves.iter().enumerate().skip(4) {
        let g = h.n[f];
        let r = h.d - h.n[k] * w;
        if g.abs() * bx.scale[f] <= h.tol {
            if r < -h.tol {
                return None;
            }
            continue;
        }
        let end = End {
            value: r / g,
            index,
            rate: g.abs(),
            tol: h.tol,
        };
        if g > 0.0 {
            if end.value < hi.value {
                hi = end;
            }
        } else if end.value > lo.value {
            lo = end;
        }
    }
    let end = pick(lo, hi, c[f])?;
    let mut z = [0.0, 0.0];
    z[k] = w;
    z[f] = end.value;
    Some(z)
}

/// Step 4: Seidel's incremental LP over the box and the rows, in order.
fn incremental(halves: &[Half], bx: &CheckedBox, c: [f64; 2]) -> Option<[f64; 2]> {
    let centre = [0.5 * (bx.x.0 + bx.x.1), 0.5 * (bx.u.0 + bx.u.1)];
    let mut z = [
        if c[0] > 0.0 { bx.x.1 } else { bx.x.0 },
        if c[1] > 0.0 { bx.u.1 } else { bx.u.0 },
    ];
    for i in 4..halves.len() {
        let h = halves[i];
        if h.residual(z) > h.tol {
            z = on_line(halves, i, centre, c)?;
        }
    }
    Some(z)
}

/// The 1-D LP on the boundary line of `halves[i]` against `halves[..i]` (step 4), and the
/// vertex it ends at (step 5).
fn on_line(halves: &[Half], i: usize, centre: [f64; 2], c: [f64; 2]) -> Option<[f64; 2]> {
    let hi_ = halves[i];
    let n = hi_.n;
    let nn = n[0] * n[0] + n[1] * n[1];
    let norm = nn.sqrt();
    // Shifted to the box centre: the line is n·w = di, w = z − centre.
    let di = hi_.d - (n[0] * centre[0] + n[1] * centre[1]);
    // Its point nearest the centre and its direction t = (−n_u, n_x).
    let w0 = [di * n[0] / nn, di * n[1] / nn];
    let t = [-n[1], n[0]];
    let none = End {
        value: 0.0,
        index: usize::MAX,
        rate: 0.0,
        tol: 0.0,
    };
    let mut lo = End {
        value: f64::NEG_INFINITY,
        ..none
    };
    let mut hi = End {
        value: f64::INFINITY,
        ..none
    };
    for (j, h) in halves[..i].iter().enumerate() {
        let den = h.n[0] * t[0] + h.n[1] * t[1];
        let dj = h.d - (h.n[0] * centre[0] + h.n[1] * centre[1]);
        let num = dj - (h.n[0] * w0[0] + h.n[1] * w0[1]);
        let hn = (h.n[0] * h.n[0] + h.n[1] * h.n[1]).sqrt();
        if den.abs() <= PARALLEL_TOL * norm * hn {
            if num < -h.tol {
                return None;
            }
            continue;
        }
        let end = End {
            value: num / den,
            index: j,
            rate: den.abs(),
            tol: h.tol,
        };
        if den > 0.0 {
            if end.value < hi.value {
                hi = end;
            }
        } else if end.value > lo.value {
            lo = end;
        }
    }
    // The box sides (always among halves[..i]) bound every direction, so both ends exist.
    if lo.index == usize::MAX || hi.index == usize::MAX {
        return None;
    }
    let slope = c[0] * t[0] + c[1] * t[1];
    let end = pick(lo, hi, slope)?;
    let hj = halves[end.index];
    let dj = hj.d - (hj.n[0] * centre[0] + hj.n[1] * centre[1]);
    // Cramer's rule on [n; n_j] w = [di; dj].
    let det = n[0] * hj.n[1] - n[1] * hj.n[0];
    let w = [
        (di * hj.n[1] - dj * n[1]) / det,
        (n[0] * dj - hj.n[0] * di) / det,
    ];
    Some([centre[0] + w[0], centre[1] + w[1]])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pcm::rows::{KnotRows, LinearRow, RowSource};

    fn row(a: f64, b: f64, lo: f64, hi: f64) -> LinearRow {
        LinearRow {
            a,
            b,
            lo,
            hi,
            source: RowSource::Joint(0),
        }
    }

    #[test]
    fn triangle() {
        // u ≤ 1 − x, u ≥ x − 1, x ∈ [0, 2], u ∈ [−5, 5]: max x is the vertex (1, 0).
        let mut rows = KnotRows::new(0.0);
        rows.linear.push(row(1.0, 1.0, f64::NEG_INFINITY, 1.0));
        rows.linear.push(row(1.0, -1.0, -1.0, f64::INFINITY));
        let lp = KnotLp {
            rows: &rows,
            extra: &[],
            x_range: (0.0, 2.0),
            u_range: (-5.0, 5.0),
            objective: [1.0, 0.0],
        };
        let opt = Seidel::new().solve(&lp);
        assert_eq!(opt, Ok(Some(KnotOptimum { x: 1.0, u: 0.0 })));
    }
}
