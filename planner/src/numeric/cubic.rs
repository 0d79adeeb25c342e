//! The real root of the depressed cubic `s³ + p·s = q` (`p ≥ 0`, `q > 0`) by Cardano's
//! formula, fast: exactly (to rounding) for the closed-form rest-to-rest peak (4.16); and a
//! one-division estimate for the start of the peak-velocity root solve (module
//! `ptp::peak`).
//!
//! The root uses the cancellation-free form of Cardano's root
//! `s = q / (r² + p/3 + k²)`, `r³ = q/2 + √(q²/4 + p³/27)`, `k = p/(3r)`
//! (since `s = r − k` and `(r − k)(r² + rk + k²) = r³ − k³ = q`); the usual `r − p/(3r)`
//! loses all digits when `p³ ≫ q²`. The cube roots avoid the platform `cbrt` (correctly
//! rounded and several times slower): a first guess from the exponent bits, then a few
//! iterations.
//!
//! Both functions are generic over the scalar type ([`CubeRoot`]: `f64`, or the wide-exponent
//! float of `ptp::wide`, which supplies its own cube root and `q^(2/3)`).

use super::roots::Real;

/// A [`Real`] with the two powers the cubic needs.
pub(crate) trait CubeRoot: Real {
    /// Cube root of `self > 0` to a few ulps.
    fn cbrt_positive(self) -> Self;
    /// `self^(2/3)` within 4.8 % (`self > 0`), or `None` where no cheap estimate exists.
    fn two_thirds_power_guess(self) -> Option<Self>;
}

impl CubeRoot for f64 {
    #[inline(always)]
    fn cbrt_positive(self) -> f64 {
        cbrt_positive(self)
    }
    /// From the exponent bits; `None` when `self` is subnormal, huge or not finite.
    #[inline(always)]
    fn two_thirds_power_guess(self) -> Option<f64> {
        if !(f64::MIN_POSITIVE..=1e300).contains(&self) {
            return None;
        }
        Some(f64::from_bits((self.to_bits() / 3) * 2 + TWO_THIRDS_MAGIC))
    }
}

/// The root of `s³ + p·s = q` accurate to a few ulps (`p ≥ 0`, `q > 0`; 0 if the data
/// overflow).
pub(crate) fn depressed_cubic_root<R: CubeRoot>(p: R, q: R) -> R {
    let r = cardano_radicand(p, q).cbrt_positive();
    let k = p / (r * 3.0);
    finite_or_zero(q / (r * r + p / 3.0 + k * k))
}

/// A rough estimate of the root of `s³ + p·s = q` (`p ≥ 0`, `q > 0`), within about
/// −30 %/+5 % of it, in one division: `q/(q^(2/3) + p)` with `q^(2/3)` from the exponent
/// bits (within 4.8 %). With the exact `q^(2/3)` this is a lower bound of the root (the
/// root `s` satisfies `s = q/(s² + p)` and `s ≤ q^(1/3)`), exact for `p = 0` and for
/// `p ≫ q^(2/3)`, and at worst 27 % low (at `p ≈ q^(2/3)`). `None` when `q` is subnormal,
/// huge or not finite (in `f64`).
pub(crate) fn depressed_cubic_guess<R: CubeRoot>(p: R, q: R) -> Option<R> {
    let q23 = q.two_thirds_power_guess()?;
    Some(q / (q23 + p))
}

/// The exponent-bit first guess of `q^(2/3)` is `(bits(q)/3)·2 + TWO_THIRDS_MAGIC`:
/// relative error ≤ 4.8 % for every normal `q` (the guess is exactly periodic over three
/// binades; the constant minimises the worst error).
const TWO_THIRDS_MAGIC: u64 = 0x154f_c72c_0000_0000;

/// `q/2 + √(q²/4 + p³/27)`, the cube of Cardano's `r`.
#[inline]
fn cardano_radicand<R: Real>(p: R, q: R) -> R {
    q * 0.5 + (q * 0.25 * q + p * p * p / 27.0).sqrt()
}

#[inline]
fn finite_or_zero<R: Real>(s: R) -> R {
    if s.is_finite() { s } else { R::ZERO }
}

/// Halley steps of [`cbrt_positive`]: the first guess is within about 6 %, and each step
/// cubes the relative error (times 2/3): about 1e-4, 2e-12, then rounding.
const CBRT_STEPS: usize = 3;

/// Cube root of `w > 0` to a few ulps: an initial guess from the exponent bits and
/// [`CBRT_STEPS`] Halley steps. Subnormal, huge or non-finite `w` take [`f64::cbrt`].
fn cbrt_positive(w: f64) -> f64 {
    if !(f64::MIN_POSITIVE..=1e300).contains(&w) {
        return w.cbrt();
    }
    let mut r = f64::from_bits(w.to_bits() / 3 + 0x2a9f_7893_782d_a1ce);
    for _ in 0..CBRT_STEPS {
        let r3 = r * r * r;
        r *= (r3 + 2.0 * w) / (2.0 * r3 + w);
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(p, q)` over many decades, including `p = 0` and `p³ ≫ q²`.
    fn cases() -> impl Iterator<Item = (f64, f64)> {
        (-40..40).flat_map(|ep| {
            (-40..40).flat_map(move |eq| {
                (0..7).map(move |m| {
                    let p = if ep == -40 {
                        0.0
                    } else {
                        (1.0 + m as f64 / 7.0) * 10f64.powi(ep)
                    };
                    (p, (1.0 + m as f64 / 5.0) * 10f64.powi(eq))
                })
            })
        })
    }

    /// The root by bisection on the monotone cubic, to the last bit.
    fn exact_root(p: f64, q: f64) -> f64 {
        let (mut lo, mut hi) = (0.0f64, q.cbrt().min(if p > 0.0 { q / p } else { f64::MAX }));
        loop {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                return hi;
            }
            if mid * mid * mid + p * mid < q {
                lo = mid;
            } else {
                hi = mid;
            }
        }
    }

    #[test]
    fn cube_root_is_accurate_over_all_magnitudes() {
        let mut worst = 0.0f64;
        for e in -300..300 {
            for m in 0..64 {
                let w = (1.0 + m as f64 / 64.0) * 10f64.powi(e);
                let exact = w.cbrt();
                worst = worst.max(((cbrt_positive(w) - exact) / exact).abs());
            }
        }
        assert!(worst < 8.0 * f64::EPSILON, "worst relative error {worst:e}");
    }

    #[test]
    fn root_is_accurate_without_cancellation() {
        let mut worst = 0.0f64;
        for (p, q) in cases() {
            let exact = exact_root(p, q);
            worst = worst.max(((depressed_cubic_root(p, q) - exact) / exact).abs());
        }
        assert!(
            worst < 16.0 * f64::EPSILON,
            "worst relative error {worst:e}"
        );
    }

    #[test]
    fn guess_is_close_to_the_root() {
        let (mut lowest, mut highest) = (f64::INFINITY, 0.0f64);
        for (p, q) in cases() {
            let Some(guess) = depressed_cubic_guess(p, q) else {
                continue;
            };
            let ratio = guess / exact_root(p, q);
            lowest = lowest.min(ratio);
            highest = highest.max(ratio);
        }
        assert!(lowest > 0.69 && highest < 1.05, "{lowest} {highest}");
        let exponent_bits = (1.0 + 2.0 * f64::EPSILON) * f64::MIN_POSITIVE;
        assert!(depressed_cubic_guess(1.0, exponent_bits).is_some());
        assert!(depressed_cubic_guess(1.0, 1e-310).is_none());
        assert!(depressed_cubic_guess(1.0, f64::INFINITY).is_none());
    }
}
