//! The geometry the conic solvers share: a cone row as an ellipse (or a strip) in `(x, u)`,
//! and the points two constraints determine — two lines, a line and an ellipse, an ellipse
//! alone (the objective's maximiser over it), two ellipses.

use super::{CheckedBox, FEASIBILITY_TOL, Half};
use crate::pcm::rows::ConeRow;

/// A cone row `‖M z‖ ≤ limit` with `M = [b a]` (3×2, columns for `x` and `u`).
#[derive(Debug, Clone, Copy)]
pub(super) struct Ellipse {
    m: [[f64; 2]; 3],
    /// The limit.
    pub limit: f64,
    /// The feasibility tolerance: `FEASIBILITY_TOL` times the row's scale over the box.
    pub tol: f64,
}

impl Ellipse {
    pub(super) fn new(cone: &ConeRow, bx: &CheckedBox) -> Ellipse {
        let m = [0, 1, 2].map(|k| [cone.b[k], cone.a[k]]);
        let spread: f64 = m
            .iter()
            .map(|r| r[0].abs() * bx.scale[0] + r[1].abs() * bx.scale[1])
            .sum();
        Ellipse {
            m,
            limit: cone.limit,
            tol: FEASIBILITY_TOL * (cone.limit + spread),
        }
    }

    pub(super) fn apply(&self, z: [f64; 2]) -> [f64; 3] {
        self.m.map(|r| r[0] * z[0] + r[1] * z[1])
    }

    pub(super) fn norm(&self, z: [f64; 2]) -> f64 {
        let v = self.apply(z);
        (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
    }

    /// `MᵀM`.
    pub(super) fn gram(&self) -> [[f64; 2]; 2] {
        let mut g = [[0.0; 2]; 2];
        for r in &self.m {
            for i in 0..2 {
                for j in 0..2 {
                    g[i][j] += r[i] * r[j];
                }
            }
        }
        g
    }

    /// When `MᵀM` has rank one (`a ∥ b`, or `b = 0`), the cone is the strip `|r·z| ≤ limit`
    /// with `r rᵀ = MᵀM`: its two boundary lines.
    pub(super) fn strip(&self, bx: &CheckedBox) -> Option<[Half; 2]> {
        let g = self.gram();
        let det = g[0][0] * g[1][1] - g[0][1] * g[1][0];
        let trace = g[0][0] + g[1][1];
        if trace <= 0.0 || det > 1e-12 * trace * trace {
            return None;
        }
        let i = if g[0][0] >= g[1][1] { 0 } else { 1 };
        let root = g[i][i].sqrt();
        let r = [g[i][0] / root, g[i][1] / root];
        let m = [-r[0], -r[1]];
        Some([
            Half {
                n: r,
                d: self.limit,
                tol: bx.tol(r, self.limit),
            },
            Half {
                n: m,
                d: self.limit,
                tol: bx.tol(m, self.limit),
            },
        ])
    }

    /// `‖M z‖² − limit²` and its gradient `2 MᵀM z`.
    pub(super) fn level(&self, z: [f64; 2]) -> (f64, [f64; 2]) {
        let v = self.apply(z);
        let g = self.gram();
        (
            v[0] * v[0] + v[1] * v[1] + v[2] * v[2] - self.limit * self.limit,
            [
                2.0 * (g[0][0] * z[0] + g[0][1] * z[1]),
                2.0 * (g[1][0] * z[0] + g[1][1] * z[1]),
            ],
        )
    }
}

/// The intersection of two boundary lines (a 2×2 solve), unless they are parallel.
pub(super) fn vertex(hj: &Half, hk: &Half) -> Option<[f64; 2]> {
    let det = hj.n[0] * hk.n[1] - hj.n[1] * hk.n[0];
    let nj = hj.n[0].hypot(hj.n[1]);
    let nk = hk.n[0].hypot(hk.n[1]);
    if det.abs() <= super::seidel::PARALLEL_TOL * nj * nk {
        return None;
    }
    Some([
        (hj.d * hk.n[1] - hk.d * hj.n[1]) / det,
        (hj.n[0] * hk.d - hk.n[0] * hj.d) / det,
    ])
}

/// The two points where a boundary line meets a cone's boundary: along the line
/// `z = z₀ + s·t`, `‖M z‖² = limit²` is a quadratic in `s`.
pub(super) fn line_meets_cone(h: &Half, e: &Ellipse) -> [Option<[f64; 2]>; 2] {
    let nn = h.n[0] * h.n[0] + h.n[1] * h.n[1];
    let z0 = [h.d * h.n[0] / nn, h.d * h.n[1] / nn];
    let t = [-h.n[1], h.n[0]];
    let (m0, mt) = (e.apply(z0), e.apply(t));
    let dot = |p: [f64; 3], q: [f64; 3]| p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
    let (alpha, beta, gamma) = (dot(mt, mt), dot(m0, mt), dot(m0, m0) - e.limit * e.limit);
    let disc = beta * beta - alpha * gamma;
    if alpha <= 0.0 || disc < 0.0 {
        return [None, None];
    }
    // The root of larger magnitude first, the other from the product of the roots.
    let q = -(beta + beta.signum() * disc.sqrt());
    let s1 = q / alpha;
    let s2 = if q != 0.0 { gamma / q } else { s1 };
    [s1, s2].map(|s| Some([z0[0] + s * t[0], z0[1] + s * t[1]]))
}

/// The maximum of `c·z` over `‖M z‖ ≤ limit` alone: `z = limit·w/‖M w‖`, `w = (MᵀM)⁻¹ c`
/// (when `MᵀM` is well conditioned and `c ≠ 0`).
pub(super) fn cone_alone(e: &Ellipse, c: [f64; 2]) -> Option<[f64; 2]> {
    let g = e.gram();
    let det = g[0][0] * g[1][1] - g[0][1] * g[1][0];
    let trace = g[0][0] + g[1][1];
    if det <= 1e-12 * trace * trace || c == [0.0, 0.0] {
        return None;
    }
    let w = [
        (g[1][1] * c[0] - g[0][1] * c[1]) / det,
        (g[0][0] * c[1] - g[1][0] * c[0]) / det,
    ];
    let n = e.norm(w);
    (n > 0.0).then(|| [e.limit * w[0] / n, e.limit * w[1] / n])
}

/// Where two cone boundaries meet near `z`: Newton's method on
/// `(‖M₁ z‖² − l₁², ‖M₂ z‖² − l₂²) = 0` from `z`, a few steps.
pub(super) fn cones_meet(e: &Ellipse, f: &Ellipse, z: [f64; 2]) -> Option<[f64; 2]> {
    let mut p = z;
    for _ in 0..8 {
        let (ge, de) = e.level(p);
        let (gf, df) = f.level(p);
        let det = de[0] * df[1] - de[1] * df[0];
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let step = [
            (ge * df[1] - gf * de[1]) / det,
            (de[0] * gf - df[0] * ge) / det,
        ];
        p = [p[0] - step[0], p[1] - step[1]];
        let small = |v: f64, l: f64| v.abs() <= 4.0 * f64::EPSILON * l * l;
        if small(ge, e.limit) && small(gf, f.limit) {
            return Some(p);
        }
    }
    let (ge, _) = e.level(p);
    let (gf, _) = f.level(p);
    let close = |v: f64, l: f64| v.abs() <= 1e-12 * l * l;
    (close(ge, e.limit) && close(gf, f.limit)).then_some(p)
}
