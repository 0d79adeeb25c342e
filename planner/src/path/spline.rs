//! Cubic spline through points, C², parameterised by normalised chord length.

use super::coords::{Point, to_cartesian_all};
use super::error::{PathError, finite3};
use super::vec3::{V3, add, max_abs, norm, scale, sub};
use super::{Path, PathPoint};

/// Shortest accepted chord between consecutive points, relative to the size of their
/// coordinates (or 1 m, whichever is larger).
const MIN_RELATIVE_CHORD: f64 = 1e-12;

/// The chord `‖b − a‖` between consecutive points; `inf` where it (or a component of
/// `b − a`) exceeds `f64::MAX`.
pub(crate) fn chord(a: V3, b: V3) -> f64 {
    let d = sub(b, a);
    if d.iter().all(|c| c.is_finite()) {
        norm(d)
    } else {
        f64::INFINITY
    }
}

/// Whether the consecutive points `a` and `b` coincide for [`Spline::new`]: their (finite)
/// chord is at most 1e-12 times the size of their coordinates (or 1e-12 m). A chord too long
/// for `f64` is not a coincidence ([`chord`] is `inf` there).
pub(crate) fn chord_too_short(a: V3, b: V3) -> bool {
    let size = max_abs(a).max(max_abs(b)).max(1.0);
    chord(a, b) <= MIN_RELATIVE_CHORD * size
}

/// The end conditions of a [`Spline`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SplineEnds {
    /// Zero second derivative at both ends.
    Natural,
    /// Third derivative continuous across the second and the second-to-last knot, i.e. the
    /// first two and the last two pieces are one cubic each. With three points this is the
    /// parabola through them, with two the straight line.
    NotAKnot,
    /// Given first derivatives `dP/ds` at `s = 0` and `s = 1` (with respect to the normalised
    /// chord-length parameter, so a tangent of the chord-polygon's length has unit speed on
    /// average).
    Clamped {
        /// `P_s(0)`.
        start: [f64; 3],
        /// `P_s(1)`.
        end: [f64; 3],
    },
}

/// Interpolating cubic spline `P(s)` through points `p₀ … p_{N−1}` (`N ≥ 2`).
///
/// The knots are the normalised cumulative chord lengths `t_i = Σ_{j<i} ‖p_{j+1} − p_j‖ / Σ`,
/// so `t₀ = 0`, `t_{N−1} = 1` and `P(t_i) = p_i`. Each piece is a cubic polynomial in
/// `u = s − t_i` with coefficients computed once in the constructor; `P_s`, `P_ss`, `P_sss`
/// are its exact derivatives, so `P`, `P_s` and `P_ss` are continuous and `P_sss` is piecewise
/// constant (it jumps at the interior knots, which [`Path::breakpoints`] returns).
///
/// Outside `[0, 1]` the first and last cubic pieces are extrapolated analytically.
#[derive(Debug, Clone, PartialEq)]
pub struct Spline {
    /// `t₀ … t_{N−1}`.
    knots: Vec<f64>,
    /// Per piece: `[c₀, c₁, c₂, c₃]`, `P = c₀ + c₁u + c₂u² + c₃u³`.
    coeffs: Vec<[V3; 4]>,
    ends: SplineEnds,
}

impl Spline {
    /// The spline through Cartesian `points` with the given end conditions.
    ///
    /// Errors on fewer than 2 points, non-finite coordinates (naming the point), and
    /// coincident consecutive points or points too far apart for `f64` (naming both).
    pub fn new(points: &[[f64; 3]], ends: SplineEnds) -> Result<Spline, PathError> {
        if points.len() < 2 {
            return Err(PathError::TooFewPoints {
                what: "cubic spline",
                need: 2,
                got: points.len(),
            });
        }
        for (i, p) in points.iter().enumerate() {
            finite3(&format!("spline point {i}"), *p)?;
        }
        if let SplineEnds::Clamped { start, end } = ends {
            finite3("spline start tangent", start)?;
            finite3("spline end tangent", end)?;
        }
        let n = points.len();
        let mut chords = Vec::with_capacity(n - 1);
        for i in 0..n - 1 {
            let c = chord(points[i], points[i + 1]);
            if c.is_infinite() {
                return Err(PathError::Degenerate {
                    what: "cubic spline".into(),
                    reason: format!(
                        "points {i} and {} are too far apart: their chord exceeds the largest \
                         f64",
                        i + 1
                    ),
                });
            }
            if chord_too_short(points[i], points[i + 1]) {
                return Err(PathError::Degenerate {
                    what: "cubic spline".into(),
                    reason: format!(
                        "points {i} and {} coincide ({:?}, chord {c:e}): consecutive points \
                         must be distinct",
                        i + 1,
                        points[i]
                    ),
                });
            }
            chords.push(c);
        }
        let total: f64 = chords.iter().sum();
        if !total.is_finite() {
            return Err(PathError::Degenerate {
                what: "cubic spline".into(),
                reason: "the total chord length overflows".into(),
            });
        }
        let mut knots = Vec::with_capacity(n);
        let mut acc = 0.0;
        knots.push(0.0);
        for c in &chords[..n - 2] {
            acc += c;
            knots.push(acc / total);
        }
        knots.push(1.0);
        for i in 0..n - 1 {
            if knots[i + 1] <= knots[i] {
                return Err(PathError::Degenerate {
                    what: "cubic spline".into(),
                    reason: format!(
                        "the chord from point {i} to {} is too short relative to the whole \
                         polygon to give distinct knots",
                        i + 1
                    ),
                });
            }
        }
        let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
        let m = second_derivatives(points, &h, ends);
        let coeffs = (0..n - 1)
            .map(|i| {
                let (y0, y1, m0, m1, hi) = (points[i], points[i + 1], m[i], m[i + 1], h[i]);
                let slope = scale(1.0 / hi, sub(y1, y0));
                let c1 = sub(slope, scale(hi / 6.0, add(scale(2.0, m0), m1)));
                [y0, c1, scale(0.5, m0), scale(1.0 / (6.0 * hi), sub(m1, m0))]
            })
            .collect();
        Ok(Spline {
            knots,
            coeffs,
            ends,
        })
    }

    /// The spline through points given in Cartesian or cylindrical coordinates, converted to
    /// Cartesian once (thesis Sec. 3.3.1).
    pub fn from_coords(points: &[Point], ends: SplineEnds) -> Result<Spline, PathError> {
        Spline::new(&to_cartesian_all(points)?, ends)
    }

    /// The knots `t₀ = 0 < t₁ < … < t_{N−1} = 1`.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// Number of cubic pieces (`N − 1`).
    pub fn pieces(&self) -> usize {
        self.coeffs.len()
    }

    /// The end conditions.
    pub fn ends(&self) -> SplineEnds {
        self.ends
    }

    /// Evaluates the cubic of piece `piece` (clamped to `0..pieces()`) at `s`, whichever piece
    /// `s` lies in: e.g. both neighbours at a knot, to see the continuity there.
    pub fn eval_piece(&self, piece: usize, s: f64, out: &mut PathPoint) {
        let i = piece.min(self.coeffs.len() - 1);
        let [c0, c1, c2, c3] = self.coeffs[i];
        let u = s - self.knots[i];
        for k in 0..3 {
            out.p[k] = c0[k] + u * (c1[k] + u * (c2[k] + u * c3[k]));
            out.ps[k] = c1[k] + u * (2.0 * c2[k] + 3.0 * u * c3[k]);
            out.pss[k] = 2.0 * c2[k] + 6.0 * u * c3[k];
            out.psss[k] = 6.0 * c3[k];
        }
    }

    /// The piece holding `s`: `i` with `t_i ≤ s < t_{i+1}`; the first piece below 0, the last
    /// at and above 1.
    pub fn piece_at(&self, s: f64) -> usize {
        let interior = &self.knots[1..self.knots.len() - 1];
        interior.partition_point(|&t| t <= s)
    }
}

impl Path for Spline {
    fn eval(&self, s: f64, out: &mut PathPoint) {
        self.eval_piece(self.piece_at(s), s, out);
    }

    /// The interior knots `t₁ … t_{N−2}`, where `P_sss` jumps.
    fn breakpoints(&self) -> &[f64] {
        &self.knots[1..self.knots.len() - 1]
    }
}

/// Knot second derivatives `M_i` (per coordinate) of the interpolating cubic spline with knot
/// spacings `h`, from the usual tridiagonal system
/// `h_{i−1}M_{i−1} + 2(h_{i−1} + h_i)M_i + h_iM_{i+1} = 6(δ_i − δ_{i−1})`, `δ_i = (y_{i+1} − y_i)/h_i`,
/// closed by the end conditions.
fn second_derivatives(y: &[V3], h: &[f64], ends: SplineEnds) -> Vec<V3> {
    let n = y.len();
    let delta: Vec<V3> = (0..n - 1)
        .map(|i| scale(1.0 / h[i], sub(y[i + 1], y[i])))
        .collect();
    if n == 2 && !matches!(ends, SplineEnds::Clamped { .. }) {
        return vec![[0.0; 3]; 2];
    }
    if n == 3 && ends == SplineEnds::NotAKnot {
        // The parabola through three points: one constant second derivative.
        let m = scale(2.0 / (h[0] + h[1]), sub(delta[1], delta[0]));
        return vec![m; 3];
    }
    // Tridiagonal system: sub[i]·M_{i−1} + diag[i]·M_i + sup[i]·M_{i+1} = rhs[i].
    let mut sub_d = vec![0.0; n];
    let mut diag = vec![1.0; n];
    let mut sup = vec![0.0; n];
    let mut rhs = vec![[0.0; 3]; n];
    for i in 1..n - 1 {
        sub_d[i] = h[i - 1];
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        sup[i] = h[i];
        rhs[i] = scale(6.0, sub(delta[i], delta[i - 1]));
    }
    match ends {
        SplineEnds::Natural => {}
        SplineEnds::Clamped { start, end } => {
            let (h0, hl) = (h[0], h[n - 2]);
            diag[0] = 2.0 * h0;
            sup[0] = h0;
            rhs[0] = scale(6.0, sub(delta[0], start));
            sub_d[n - 1] = hl;
            diag[n - 1] = 2.0 * hl;
            rhs[n - 1] = scale(6.0, sub(end, delta[n - 2]));
        }
        SplineEnds::NotAKnot => {
            // n ≥ 4: eliminate M₀ = ((h₀+h₁)M₁ − h₀M₂)/h₁ from row 1 and
            // M_{n−1} = ((g+h)M_{n−2} − hM_{n−3})/g (g = h_{n−3}, h = h_{n−2}) from row n−2;
            // rows 0 and n−1 stay the identity with zero right-hand side.
            let (h0, h1) = (h[0], h[1]);
            diag[1] += h0 * (h0 + h1) / h1;
            sup[1] -= h0 * h0 / h1;
            sub_d[1] = 0.0;
            let (g, hl) = (h[n - 3], h[n - 2]);
            diag[n - 2] += hl * (g + hl) / g;
            sub_d[n - 2] -= hl * hl / g;
            sup[n - 2] = 0.0;
        }
    }
    let mut m = thomas(&sub_d, &diag, &sup, &mut rhs);
    if ends == SplineEnds::NotAKnot {
        let (h0, h1) = (h[0], h[1]);
        m[0] = scale(1.0 / h1, sub(scale(h0 + h1, m[1]), scale(h0, m[2])));
        let (g, hl) = (h[n - 3], h[n - 2]);
        m[n - 1] = scale(1.0 / g, sub(scale(g + hl, m[n - 2]), scale(hl, m[n - 3])));
    }
    m
}

/// Solves a diagonally dominant tridiagonal system (Thomas algorithm); `rhs` is overwritten.
fn thomas(sub_d: &[f64], diag: &[f64], sup: &[f64], rhs: &mut [V3]) -> Vec<V3> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut beta = diag[0];
    c[0] = sup[0] / beta;
    rhs[0] = scale(1.0 / beta, rhs[0]);
    for i in 1..n {
        beta = diag[i] - sub_d[i] * c[i - 1];
        c[i] = sup[i] / beta;
        rhs[i] = scale(1.0 / beta, sub(rhs[i], scale(sub_d[i], rhs[i - 1])));
    }
    let mut x = rhs.to_vec();
    for i in (0..n - 1).rev() {
        x[i] = sub(x[i], scale(c[i], x[i + 1]));
    }
    x
}
