//! Arc length `L(s) = ∫₀ˢ ‖P_s‖ ds` by adaptive Gauss–Kronrod quadrature, and the
//! reparameterisation of a path by arc length.
//!
//! # Accuracy
//!
//! * Quadrature: adaptive 15-point Gauss–Kronrod (embedded 7-point Gauss for the error
//!   estimate), split at the path's [`breakpoints`](Path::breakpoints), each interval bisected
//!   until `|K15 − G7| ≤ 1e-13·L·(width share)`. Since `|K15 − G7|` estimates the *Gauss* error,
//!   the returned Kronrod value is far more accurate still; for the smooth speeds of the shapes
//!   here the relative error is at the level of rounding (≈1e-15, checked against the closed
//!   forms of circles, helices and Archimedean spirals in the tests).
//! * [`ArcLength`]: `s(σ)` solves `L(s) = σ·L` on the bracketing table interval by Newton's
//!   method (derivative `‖P_s‖`) with bisection whenever a step leaves the bracket (the shared
//!   safeguarded solve of `numeric::roots`), stopping when `|L(s) − σL| ≤ 8ε·L` or the step or
//!   bracket is at rounding level. So
//!   `s(σ)` is accurate to about `1e-15·L/‖P_s‖`, and `‖dQ/dσ‖ = L` holds to rounding by
//!   construction of the chain rule.

use super::error::PathError;
use super::vec3::{combine, dot, norm, scale};
use super::{Path, PathPoint};
use crate::numeric::roots::{HalleyTolerance, safeguarded_newton};
use std::cell::Cell;

/// Gauss–Kronrod 15-point abscissae on [−1, 1] (non-negative half, descending; QUADPACK qk15).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights for [`XGK`].
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// 7-point Gauss weights for `XGK[1], XGK[3], XGK[5], XGK[7]`.
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// Relative quadrature tolerance on the error estimate `|K15 − G7|`.
const REL_TOL: f64 = 1e-13;
/// Deepest bisection.
const MAX_DEPTH: u32 = 40;
/// Uniform intervals per smooth piece before adaptive refinement ([`ArcLength`] table).
const INITIAL_SPLIT: usize = 8;
/// Smallest accepted speed `‖P_s‖`, relative to the length, for [`ArcLength`].
const MIN_RELATIVE_SPEED: f64 = 1e-9;

/// The 15-point Kronrod and embedded 7-point Gauss estimates of `∫_a^b f`.
fn gk15(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut k = WGK[7] * fc;
    let mut g = WG[3] * fc;
    for j in 0..7 {
        let x = h * XGK[j];
        let pair = f(c - x) + f(c + x);
        k += WGK[j] * pair;
        if j % 2 == 1 {
            g += WG[j / 2] * pair;
        }
    }
    (k * h, g * h)
}

/// Adaptive bisection of `[a, b]` until the error estimate is within `tol`; every accepted
/// interval is reported to `sink(a, b, integral)` from left to right.
fn adaptive(
    f: &impl Fn(f64) -> f64,
    a: f64,
    b: f64,
    tol: f64,
    depth: u32,
    sink: &mut impl FnMut(f64, f64, f64),
) -> f64 {
    let (k, g) = gk15(f, a, b);
    let err = (k - g).abs();
    let m = 0.5 * (a + b);
    let too_small = !(a < m && m < b);
    if !err.is_finite()
        || err <= tol
        || err <= 64.0 * f64::EPSILON * k.abs()
        || too_small
        || depth >= MAX_DEPTH
    {
        sink(a, b, k);
        return k;
    }
    adaptive(f, a, m, 0.5 * tol, depth + 1, sink) + adaptive(f, m, b, 0.5 * tol, depth + 1, sink)
}

/// The speed `‖P_s(s)‖`.
fn speed<P: Path + ?Sized>(path: &P, s: f64) -> f64 {
    let mut pt = PathPoint::default();
    path.eval(s, &mut pt);
    norm(pt.ps)
}

/// Calls `each(a, b)` for the smooth pieces of `[s0, s1]` (`s0 < s1`), split at the path's
/// breakpoints.
fn pieces<P: Path + ?Sized>(path: &P, s0: f64, s1: f64, mut each: impl FnMut(f64, f64)) {
    let mut a = s0;
    for &t in path.breakpoints() {
        if t > a && t < s1 {
            each(a, t);
            a = t;
        }
    }
    each(a, s1);
}

/// Integrates the speed over `[s0, s1]` (`s0 < s1`), reporting accepted intervals.
fn integrate<P: Path + ?Sized>(
    path: &P,
    s0: f64,
    s1: f64,
    split: usize,
    f: &impl Fn(f64) -> f64,
    sink: &mut impl FnMut(f64, f64, f64),
) -> f64 {
    let mut estimate = 0.0;
    pieces(path, s0, s1, |a, b| estimate += gk15(f, a, b).0.abs());
    let tol = REL_TOL * estimate;
    let width = s1 - s0;
    let mut total = 0.0;
    pieces(path, s0, s1, |a, b| {
        let step = (b - a) / split as f64;
        for i in 0..split {
            let lo = a + step * i as f64;
            let hi = if i + 1 == split {
                b
            } else {
                a + step * (i + 1) as f64
            };
            total += adaptive(f, lo, hi, tol * (hi - lo) / width, 0, sink);
        }
    });
    total
}

/// Arc length `∫_{s0}^{s1} ‖P_s‖ ds` (negative if `s1 < s0`; NaN for non-finite bounds) by
/// adaptive Gauss–Kronrod quadrature (see the module docs for the accuracy).
///
/// This ignores closed forms; [`Path::length`] uses them where a shape has one.
pub fn arc_length<P: Path + ?Sized>(path: &P, s0: f64, s1: f64) -> f64 {
    if !(s0.is_finite() && s1.is_finite()) {
        return f64::NAN;
    }
    if s0 == s1 {
        return 0.0;
    }
    if s1 < s0 {
        return -arc_length(path, s1, s0);
    }
    let f = |s: f64| speed(path, s);
    integrate(path, s0, s1, 1, &f, &mut |_, _, _| {})
}

/// A path reparameterised by arc length: `Q(σ) = P(s(σ))` with `L(s(σ)) = σ·L`, `σ ∈ [0, 1]`,
/// so that `‖dQ/dσ‖ = L` everywhere.
///
/// With `v = ‖P_s‖`, `v_s = P_s·P_ss / v`, `v_ss = (‖P_ss‖² + P_s·P_sss − v_s²)/v`, the
/// derivatives of `s(σ)` are `s_σ = L/v`, `s_σσ = −L²v_s/v³`, `s_σσσ = −L³(v·v_ss − 3v_s²)/v⁵`,
/// and by the chain rule
/// `Q_σ = s_σP_s`, `Q_σσ = s_σ²P_ss + s_σσP_s`, `Q_σσσ = s_σ³P_sss + 3s_σs_σσP_ss + s_σσσP_s`.
///
/// `σ` outside `[0, 1]` is **clamped**: the inverse of `L(s)` is only defined on the path, so
/// below 0 (above 1) the wrapper returns `Q(0)` (`Q(1)`) with its derivatives there. NaN gives
/// NaN. Accuracy: see the module docs. Each evaluation costs a few Newton steps of 16 path
/// evaluations each, and no allocation.
#[derive(Debug, Clone, PartialEq)]
pub struct ArcLength<P> {
    path: P,
    length: f64,
    /// Table interval ends in `s` (`nodes[0] = 0`, last = 1).
    nodes: Vec<f64>,
    /// Arc length at each node.
    cumulative: Vec<f64>,
    /// The inner path's breakpoints, in σ.
    breaks: Vec<f64>,
}

impl<P: Path> ArcLength<P> {
    /// Tabulates the arc length of `path` over `[0, 1]`.
    ///
    /// Errors if the length is not positive and finite, or the path is not regular (its
    /// speed `‖P_s‖` drops below `1e-9·L` or is not finite at a quadrature node, an end or a
    /// breakpoint): there the arc-length derivatives would be unbounded.
    pub fn new(path: P) -> Result<ArcLength<P>, PathError> {
        let min_speed = Cell::new(f64::INFINITY);
        let all_finite = Cell::new(true);
        let f = |s: f64| {
            let v = speed(&path, s);
            if !v.is_finite() {
                all_finite.set(false);
            }
            min_speed.set(min_speed.get().min(v));
            v
        };
        let mut nodes = vec![0.0];
        let mut cumulative = vec![0.0];
        let mut acc = 0.0;
        integrate(&path, 0.0, 1.0, INITIAL_SPLIT, &f, &mut |_, b, i| {
            acc += i;
            nodes.push(b);
            cumulative.push(acc);
        });
        for s in [0.0, 1.0].iter().chain(path.breakpoints()) {
            f(*s);
        }
        let length = acc;
        if !all_finite.get() || !length.is_finite() || length <= 0.0 {
            return Err(PathError::Degenerate {
                what: "arc-length parameterisation".into(),
                reason: format!(
                    "the path's length must be positive and finite (got {length:e}; speed \
                     finite everywhere: {})",
                    all_finite.get()
                ),
            });
        }
        if min_speed.get() <= MIN_RELATIVE_SPEED * length {
            return Err(PathError::Degenerate {
                what: "arc-length parameterisation".into(),
                reason: format!(
                    "the path is not regular: its speed ‖P_s‖ drops to {:e} (length {length:e}), \
                     so s(σ) would have unbounded derivatives",
                    min_speed.get()
                ),
            });
        }
        if let Some(last) = nodes.last_mut() {
            *last = 1.0;
        }
        let breaks = path
            .breakpoints()
            .iter()
            .filter_map(|t| {
                nodes
                    .iter()
                    .position(|n| n == t)
                    .map(|i| cumulative[i] / length)
            })
            .collect();
        Ok(ArcLength {
            path,
            length,
            nodes,
            cumulative,
            breaks,
        })
    }

    /// The inner path `P`.
    pub fn path(&self) -> &P {
        &self.path
    }

    /// The inner path, unwrapped.
    pub fn into_inner(self) -> P {
        self.path
    }

    /// Number of quadrature intervals in the table.
    pub fn intervals(&self) -> usize {
        self.nodes.len() - 1
    }

    /// The fraction of arc length `σ(s) = L(s)/L` at the inner parameter `s` (clamped to
    /// `[0, 1]`).
    pub fn fraction_at(&self, s: f64) -> f64 {
        if s.is_nan() {
            return f64::NAN;
        }
        let s = s.clamp(0.0, 1.0);
        let k = self.interval_of_s(s);
        (self.cumulative[k] + self.partial(k, s)) / self.length
    }

    /// The inner parameter `s(σ)` with `L(s) = σ·L` (σ clamped to `[0, 1]`).
    pub fn parameter_at(&self, sigma: f64) -> f64 {
        if sigma.is_nan() {
            return f64::NAN;
        }
        let sigma = sigma.clamp(0.0, 1.0);
        if sigma == 0.0 {
            return 0.0;
        }
        if sigma == 1.0 {
            return 1.0;
        }
        let target = sigma * self.length;
        let last = self.nodes.len() - 2;
        let k = self.cumulative[1..=last].partition_point(|&c| c <= target);
        let (lo, hi) = (self.nodes[k], self.nodes[k + 1]);
        let (c0, c1) = (self.cumulative[k], self.cumulative[k + 1]);
        if target <= c0 {
            return lo;
        }
        let start = lo + (hi - lo) * ((target - c0) / (c1 - c0)).clamp(0.0, 1.0);
        let tol = HalleyTolerance {
            step_rtol: 0.0,
            predicted_rtol: 0.0,
            xtol: 2.0 * f64::EPSILON * hi.abs(),
            ftol: 8.0 * f64::EPSILON * self.length,
        };
        // L(s) − target rises from ≤ 0 at `lo` to ≥ 0 at `hi`: the bracket holds the root, so
        // the solve converges (bisection safeguard); `start` only answers an iteration cap.
        let root = safeguarded_newton(
            |s| (c0 + self.partial(k, s) - target, speed(&self.path, s)),
            lo,
            hi,
            true,
            start,
            tol,
        );
        root.unwrap_or(start)
    }

    /// `∫_{nodes[k]}^{s} ‖P_s‖` by one 15-point Kronrod rule (the table interval is resolved).
    fn partial(&self, k: usize, s: f64) -> f64 {
        let a = self.nodes[k];
        if s <= a {
            return 0.0;
        }
        let f = |x: f64| speed(&self.path, x);
        gk15(&f, a, s).0
    }

    /// The table interval holding `s ∈ [0, 1]`.
    fn interval_of_s(&self, s: f64) -> usize {
        let last = self.nodes.len() - 2;
        self.nodes[1..=last].partition_point(|&n| n <= s)
    }
}

impl<P: Path> Path for ArcLength<P> {
    fn eval(&self, sigma: f64, out: &mut PathPoint) {
        if sigma.is_nan() {
            *out = PathPoint {
                p: [f64::NAN; 3],
                ps: [f64::NAN; 3],
                pss: [f64::NAN; 3],
                psss: [f64::NAN; 3],
            };
            return;
        }
        let s = self.parameter_at(sigma);
        let mut p = PathPoint::default();
        self.path.eval(s, &mut p);
        let l = self.length;
        let v = norm(p.ps);
        let vs = dot(p.ps, p.pss) / v;
        let vss = (dot(p.pss, p.pss) + dot(p.ps, p.psss) - vs * vs) / v;
        let s1 = l / v;
        let s2 = -l * l * vs / (v * v * v);
        let s3 = -l * l * l * (v * vss - 3.0 * vs * vs) / (v * v * v * v * v);
        out.p = p.p;
        out.ps = scale(s1, p.ps);
        out.pss = combine(s1 * s1, p.pss, s2, p.ps);
        let t = combine(s1 * s1 * s1, p.psss, 3.0 * s1 * s2, p.pss);
        out.psss = combine(1.0, t, s3, p.ps);
    }

    /// The tabulated length `L` (the same curve as the inner path).
    fn length(&self) -> f64 {
        self.length
    }

    /// The inner path's breakpoints mapped to σ.
    fn breakpoints(&self) -> &[f64] {
        &self.breaks
    }
}
