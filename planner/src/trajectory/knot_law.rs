//! A time law `s(t)` through knots `(s_k, x_k = ṡ², u_k = s̈)`: the motion of the
//! jerk-limited optimiser ([`crate::pcm::optimal`](mod@crate::pcm::optimal)), exact between
//! its knots.
//!
//! The pieces, in steps:
//!
//! 1. **Between interior knots** `s̈` is linear in `s`: `u(s) = u_k + κ_k (s − s_k)` with
//!    `κ_k = (u_{k+1} − u_k)/Δs_k`, so `x(s) = x_k + 2u_k σ + κ_k σ²` (`σ = s − s_k`) and
//!    `x_{k+1} = x_k + (u_k + u_{k+1}) Δs_k`. In time that is the linear equation
//!    `σ̈ = u_k + κ_k σ`, solved in closed form:
//!    `σ(t) = √x_k · S(t) + u_k · C(t)` with `S = sinh(√κ t)/√κ`, `C = (cosh(√κ t) − 1)/κ`
//!    (their circular forms for `κ < 0`, their series near `κ t² = 0`). `ṡ`, `s̈` are
//!    continuous at every knot, `s⃛ = κ_k ṡ` is bounded.
//! 2. **From rest and to rest** a law with `s̈` linear in `s` never leaves rest (`ṡ ∝ s` takes
//!    an infinite time). The first interval is the jerk-limited start `s = j t³/6`: there
//!    `x = C s^{4/3}`, `s̈ = (2/3) x/s` at its end, `j = (2/9) x₁^{3/2}/s₁²` and it lasts
//!    `3 s₁/√x₁`; the last interval is its mirror image in time. The optimiser imposes
//!    `u₁ = (2/3) x₁/s₁` (and the same at the end), so `s̈` is continuous there too.
//! 3. **Each interval's duration** is the root of `σ(τ) = Δs_k` (Newton's method on a
//!    function with `σ̇ = √x > 0`), found once; evaluating the law at `t` is a search for the
//!    interval and the closed form, with no root finding.
//!
//! [`KnotLaw::slowed`] is the time scaling `s(t/λ)` (every derivative of order `n` divided by
//! `λⁿ`), the slowing that any motion along a path admits.

use thiserror::Error;

use super::time_law::{PathTime, TimeLaw};

/// Why knots do not make a law.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum KnotLawError {
    /// Fewer than three knots, or slices of different lengths.
    #[error("a knot law needs at least 3 knots with one x and one u each (got {knots}, {x}, {u})")]
    Shape {
        /// Number of knots.
        knots: usize,
        /// Number of `x` values.
        x: usize,
        /// Number of `u` values.
        u: usize,
    },
    /// The knots do not run from 0 to 1 in increasing order, or a value is not finite.
    #[error("the knots must increase from s = 0 to s = 1 with finite x and u (knot {index})")]
    Knots {
        /// The offending knot.
        index: usize,
    },
    /// The speed reached at a knot is not the knot's `x` (the knots' `x` and `u` do not obey
    /// `x_{k+1} = x_k + (u_k + u_{k+1}) Δs`).
    #[error("at s = {s} the law reaches ṡ² = {reached}, not the knot's {x}")]
    Speed {
        /// The knot.
        s: f64,
        /// Its `x`.
        x: f64,
        /// The `ṡ²` the law reaches there.
        reached: f64,
    },
    /// The path speed is not positive at an interior knot, or falls to zero between two.
    #[error("the path speed comes to rest between s = {from} and s = {to}")]
    Rest {
        /// Start of the interval.
        from: f64,
        /// Its end.
        to: f64,
    },
}

/// One interval of the law.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Piece {
    /// `s = s₀ + j t³/6` from rest (the first interval).
    Start { j: f64 },
    /// `σ̈ = u + κ σ` from `σ̇ = v` (an interior interval).
    Linear { v: f64, u: f64, kappa: f64 },
    /// `s = 1 − j (τ − t)³/6`, to rest at the end of the interval (the last one).
    Stop { j: f64 },
}

/// A time law through knots (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct KnotLaw {
    /// Knot parameters.
    s: Vec<f64>,
    /// Time at every knot (unscaled), `t[0] = 0`.
    t: Vec<f64>,
    /// Interval `k` from knot `k` to `k + 1`.
    pieces: Vec<Piece>,
    /// The time scale λ ≥ 1 of [`KnotLaw::slowed`].
    scale: f64,
}

/// `2/9`: the start `s = j t³/6` has `s⃛/ṡ = (2/9) x/s²` and `j = (2/9) x^{3/2}/s²` (module
/// docs); the optimiser's start and stop rows use it too.
pub(crate) const START_KAPPA: f64 = 2.0 / 9.0;

/// The largest relative difference between the `ṡ²` a piece ends at and the next knot's `x`
/// (the optimiser's equalities hold to its solver tolerance, 1e-9).
const AGREEMENT: f64 = 1e-6;

/// `z` below which the series of [`s_c`] are used.
const SERIES: f64 = 1e-3;

/// `(S, C)` at `t` for `κ`: `S = sinh(√κ t)/√κ`, `C = (cosh(√κ t) − 1)/κ`, and their circular
/// forms for `κ < 0`; series in `z = κ t²` for small `|z|` (entire functions of `z`).
fn s_c(kappa: f64, t: f64) -> (f64, f64) {
    let z = kappa * t * t;
    if z.abs() < SERIES {
        // S = t Σ zⁿ/(2n+1)!, C = t² Σ zⁿ/(2n+2)!: six terms reach 1e-21 at |z| = 1e-3.
        let (mut s, mut c, mut term_s, mut term_c) = (1.0, 0.5, 1.0, 0.5);
        for n in 1..6u32 {
            let n = f64::from(n);
            term_s *= z / ((2.0 * n) * (2.0 * n + 1.0));
            term_c *= z / ((2.0 * n + 1.0) * (2.0 * n + 2.0));
            s += term_s;
            c += term_c;
        }
        (t * s, t * t * c)
    } else if kappa > 0.0 {
        let w = kappa.sqrt();
        let a = w * t;
        // cosh a − 1 = 2 sinh²(a/2), without cancellation.
        let half = (0.5 * a).sinh();
        (a.sinh() / w, 2.0 * half * half / kappa)
    } else {
        let w = (-kappa).sqrt();
        let a = w * t;
        let half = (0.5 * a).sin();
        (a.sin() / w, -2.0 * half * half / kappa)
    }
}

impl Piece {
    /// `(σ, σ̇, σ̈, σ⃛)` at time `t` into the piece of duration `tau` and length `len`.
    fn at(&self, t: f64, tau: f64, len: f64) -> [f64; 4] {
        match *self {
            Piece::Start { j } => [j * t * t * t / 6.0, 0.5 * j * t * t, j * t, j],
            Piece::Linear { v, u, kappa } => {
                let (s, c) = s_c(kappa, t);
                let sigma = v * s + u * c;
                // Ṡ = 1 + κC, Ċ = S.
                let rate = v * (1.0 + kappa * c) + u * s;
                [sigma, rate, u + kappa * sigma, kappa * rate]
            }
            Piece::Stop { j } => {
                let r = tau - t;
                [len - j * r * r * r / 6.0, 0.5 * j * r * r, -j * r, j]
            }
        }
    }
}

impl KnotLaw {
    /// The law through knots `s` (from 0 to 1, increasing), with `x_k = ṡ²` and `u_k = s̈`
    /// at each; `x` and `u` at the first and last knot are taken as 0 (rest), the first and
    /// last interval are the jerk-limited start and stop of the module docs (their `u` at the
    /// inner knot is what the optimiser imposed; the start's `j` is set by `x₁` alone).
    ///
    /// # Errors
    /// [`KnotLawError`] for knots of the wrong shape, and where the speed comes to rest
    /// before the end.
    pub fn new(s: &[f64], x: &[f64], u: &[f64]) -> Result<KnotLaw, KnotLawError> {
        let n = s.len();
        if n < 3 || x.len() != n || u.len() != n {
            return Err(KnotLawError::Shape {
                knots: n,
                x: x.len(),
                u: u.len(),
            });
        }
        for k in 0..n {
            let ordered = if k == 0 { s[0] == 0.0 } else { s[k] > s[k - 1] };
            if !(ordered && x[k].is_finite() && u[k].is_finite()) || (k == n - 1 && s[k] != 1.0) {
                return Err(KnotLawError::Knots { index: k });
            }
        }
        let rest = |k: usize| KnotLawError::Rest {
            from: s[k],
            to: s[k + 1],
        };
        let mut t = Vec::with_capacity(n);
        let mut pieces = Vec::with_capacity(n - 1);
        t.push(0.0);
        // The speed each piece starts from is the speed the one before ends at, so ṡ is
        // continuous by construction; it must agree with the knot's x (to [`AGREEMENT`]).
        let mut v = 0.0f64;
        for k in 0..n - 1 {
            let len = s[k + 1] - s[k];
            let (piece, tau) = if k == 0 {
                // The start reaches x₁ over `len`.
                if x[1].is_nan() || x[1] <= 0.0 {
                    return Err(rest(k));
                }
                v = x[1].sqrt();
                let j = START_KAPPA * x[1] * v / (len * len);
                (Piece::Start { j }, 3.0 * len / v)
            } else if k == n - 2 {
                // The stop from the speed reached.
                if v.is_nan() || v <= 0.0 {
                    return Err(rest(k));
                }
                let j = START_KAPPA * v * v * v / (len * len);
                (Piece::Stop { j }, 3.0 * len / v)
            } else {
                let kappa = (u[k + 1] - u[k]) / len;
                let xa = v * v;
                // x(σ) = xa + 2uσ + κσ² must stay positive over the interval.
                let inner_min = if kappa > 0.0 {
                    let at = -u[k] / kappa;
                    (at > 0.0 && at < len).then(|| xa - u[k] * u[k] / kappa)
                } else {
                    None
                };
                let xb = xa + (u[k] + u[k + 1]) * len;
                if !(xa > 0.0 && xb > 0.0 && inner_min.is_none_or(|m| m > 0.0)) {
                    return Err(rest(k));
                }
                let piece = Piece::Linear { v, u: u[k], kappa };
                let tau = interval_time(&piece, len, xa, xb).ok_or_else(|| rest(k))?;
                v = piece.at(tau, tau, len)[1];
                if (v * v - x[k + 1]).abs() > AGREEMENT * x[k + 1] {
                    return Err(KnotLawError::Speed {
                        s: s[k + 1],
                        x: x[k + 1],
                        reached: v * v,
                    });
                }
                (piece, tau)
            };
            pieces.push(piece);
            t.push(t[k] + tau);
        }
        Ok(KnotLaw {
            s: s.to_vec(),
            t,
            pieces,
            scale: 1.0,
        })
    }

    /// The law slowed by the time factor `lambda ≥ 1`: `s(t/λ)`.
    pub fn slowed(&self, lambda: f64) -> KnotLaw {
        KnotLaw {
            scale: self.scale * lambda,
            ..self.clone()
        }
    }

    /// The time factor of all slowings so far (1: none).
    pub fn time_scale(&self) -> f64 {
        self.scale
    }

    /// Knot times of the unslowed law, s.
    pub fn knot_times(&self) -> &[f64] {
        &self.t
    }
}

/// The time `τ` with `σ(τ) = len` on an interior piece from speed² `xa` to `xb`: Newton's
/// method from the trapezoid estimate, kept in a bracket (σ increases with t).
fn interval_time(piece: &Piece, len: f64, xa: f64, xb: f64) -> Option<f64> {
    let guess = 2.0 * len / (xa.sqrt() + xb.sqrt());
    let (mut lo, mut hi) = (0.0, f64::INFINITY);
    let mut tau = guess;
    for _ in 0..100 {
        let [sigma, rate, ..] = piece.at(tau, tau, len);
        if !(sigma.is_finite() && rate.is_finite()) {
            hi = tau;
            tau = 0.5 * (lo + hi);
            continue;
        }
        let f = sigma - len;
        if f.abs() <= 4.0 * f64::EPSILON * len {
            return Some(tau);
        }
        if f > 0.0 {
            hi = hi.min(tau);
        } else {
            lo = lo.max(tau);
        }
        let mut next = if rate > 0.0 { tau - f / rate } else { f64::NAN };
        if !(next > lo && next < hi) {
            next = if hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                2.0 * tau
            };
        }
        if next == tau {
            return Some(tau);
        }
        tau = next;
    }
    None
}

impl TimeLaw for KnotLaw {
    fn duration(&self) -> f64 {
        self.t[self.t.len() - 1] * self.scale
    }

    fn at(&self, t: f64) -> PathTime {
        let last = self.t.len() - 1;
        let t = t / self.scale;
        if t.is_nan() || t <= 0.0 {
            return PathTime {
                s: 0.0,
                sd: 0.0,
                sdd: 0.0,
                sddd: 0.0,
            };
        }
        if t >= self.t[last] {
            return PathTime {
                s: 1.0,
                sd: 0.0,
                sdd: 0.0,
                sddd: 0.0,
            };
        }
        let k = self.t.partition_point(|&tk| tk <= t).clamp(1, last) - 1;
        let tau = self.t[k + 1] - self.t[k];
        let len = self.s[k + 1] - self.s[k];
        let [sigma, sd, sdd, sddd] = self.pieces[k].at(t - self.t[k], tau, len);
        let l = self.scale;
        PathTime {
            s: (self.s[k] + sigma).clamp(self.s[k], self.s[k + 1]),
            sd: sd / l,
            sdd: sdd / (l * l),
            sddd: sddd / (l * l * l),
        }
    }

    fn phase_times(&self, out: &mut Vec<f64>) {
        out.extend(self.t.iter().map(|t| t * self.scale));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A law through the knots of `x(s)`, `u = x'/2`, from a smooth profile with rest ends.
    fn law(n: usize) -> Result<(KnotLaw, Vec<f64>), KnotLawError> {
        let s: Vec<f64> = (0..=n).map(|k| k as f64 / n as f64).collect();
        // x = (s(1−s))^{4/3}·c is what a jerk-limited motion looks like near rest.
        let c = 4.0;
        let x: Vec<f64> = s
            .iter()
            .map(|&s| c * (s * (1.0 - s)).powf(4.0 / 3.0))
            .collect();
        let mut u: Vec<f64> = s
            .iter()
            .map(|&s| {
                let g = s * (1.0 - s);
                0.5 * c * 4.0 / 3.0 * g.powf(1.0 / 3.0) * (1.0 - 2.0 * s)
            })
            .collect();
        u[0] = 0.0;
        u[n] = 0.0;
        // The optimiser's end conditions: u at the inner knots from x there.
        u[1] = 2.0 / 3.0 * x[1] / s[1];
        u[n - 1] = -2.0 / 3.0 * x[n - 1] / (1.0 - s[n - 1]);
        // Interior knots obey x_{k+1} = x_k + (u_k + u_{k+1}) Δs: rebuild x from u.
        let mut x2 = x.clone();
        for k in 1..n - 1 {
            x2[k + 1] = x2[k] + (u[k] + u[k + 1]) * (s[k + 1] - s[k]);
        }
        Ok((KnotLaw::new(&s, &x2, &u)?, x2))
    }

    #[test]
    fn the_law_is_continuous_and_its_derivatives_agree_with_differences() -> Result<(), KnotLawError>
    {
        let (law, x) = law(50)?;
        let d = law.duration();
        assert!(d.is_finite() && d > 0.0);
        // At every knot: ṡ² = x_k, and s, ṡ, s̈ continuous across it.
        for (k, &tk) in law.knot_times().iter().enumerate().skip(1).take(48) {
            let (a, b) = (law.at(tk * (1.0 - 1e-13)), law.at(tk * (1.0 + 1e-13)));
            assert!((a.s - b.s).abs() < 1e-12, "s jumps at knot {k}");
            assert!((a.sd - b.sd).abs() < 1e-9, "ṡ jumps at knot {k}");
            assert!(
                (a.sdd - b.sdd).abs() < 1e-8,
                "s̈ jumps at knot {k}: {} {}",
                a.sdd,
                b.sdd
            );
            assert!(
                (a.sd * a.sd - x[k]).abs() < 1e-9 * x[k].max(1.0),
                "x at knot {k}"
            );
        }
        // Central differences of s, ṡ, s̈ match ṡ, s̈, s⃛ inside the pieces.
        let h = 1e-6;
        for i in 1..200 {
            let t = d * (i as f64 + 0.37) / 200.0;
            let (m, c, p) = (law.at(t - h), law.at(t), law.at(t + h));
            assert!(((p.s - m.s) / (2.0 * h) - c.sd).abs() < 1e-6, "ṡ at {t}");
            assert!(((p.sd - m.sd) / (2.0 * h) - c.sdd).abs() < 1e-5, "s̈ at {t}");
            assert!(
                ((p.sdd - m.sdd) / (2.0 * h) - c.sddd).abs() < 1e-3,
                "s⃛ at {t}"
            );
        }
        // Rest at both ends, jerk finite there.
        let (a, b) = (law.at(0.0), law.at(d));
        assert_eq!((a.s, a.sd, b.s, b.sd), (0.0, 0.0, 1.0, 0.0));
        assert!(law.at(1e-9).sddd.is_finite() && law.at(d - 1e-9).sddd.is_finite());
        Ok(())
    }

    #[test]
    fn slowing_scales_time_and_every_derivative() -> Result<(), KnotLawError> {
        let (law, _) = law(20)?;
        let slow = law.slowed(1.25);
        assert!((slow.duration() - 1.25 * law.duration()).abs() < 1e-12);
        let t = 0.3 * law.duration();
        let (a, b) = (law.at(t), slow.at(1.25 * t));
        assert!((a.s - b.s).abs() < 1e-15);
        assert!((b.sd * 1.25 - a.sd).abs() < 1e-12);
        assert!((b.sddd * 1.25f64.powi(3) - a.sddd).abs() < 1e-9);
        Ok(())
    }

    #[test]
    fn series_and_closed_forms_agree_where_they_meet() {
        for kappa in [-3.0f64, 3.0] {
            // Just inside the series' range, against the closed form at the same t.
            let t = (SERIES / 3.0).sqrt() * (1.0 - 1e-12);
            let (s, c) = s_c(kappa, t);
            let a = kappa.abs().sqrt() * t;
            let (s_exact, c_exact) = if kappa > 0.0 {
                (a.sinh() / a * t, (a.cosh() - 1.0) / kappa)
            } else {
                (a.sin() / a * t, (a.cos() - 1.0) / kappa)
            };
            assert!((s - s_exact).abs() < 1e-15 * t, "{s} {s_exact}");
            assert!((c - c_exact).abs() < 1e-12 * t * t, "{c} {c_exact}");
        }
    }

    #[test]
    fn a_speed_that_falls_to_rest_inside_is_refused() {
        let s = [0.0, 0.25, 0.5, 0.75, 1.0];
        let x = [0.0, 1.0, 0.0, 1.0, 0.0];
        let u = [0.0, -2.0, -2.0, -2.0, 0.0];
        assert!(matches!(
            KnotLaw::new(&s, &x, &u),
            Err(KnotLawError::Rest { .. })
        ));
    }
}
