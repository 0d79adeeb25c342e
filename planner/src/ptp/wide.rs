//! A float with the significand of `f64` and an unbounded exponent, for point-to-point
//! problems whose magnitudes leave the range where `f64` arithmetic is safe.
//!
//! The method: a value is `m·2^e` with `1 ≤ |m| < 2` held in an `f64` and `e` in an `i64`.
//! Every operation rounds the `f64` significand exactly as `f64` arithmetic would and keeps
//! the power of two apart, so a computation in [`Wide`] rounds like the same computation in
//! `f64` on a copy of the problem scaled into the normal range — except that no single
//! scale has to fit every quantity: each value carries its own. This is the "rescale
//! distance and time by exact powers of two" of the 1-D problem's scale invariance, done per
//! value, so a jerk of 10³⁰⁰ and a duration of 10⁻¹⁰⁰ (whose cube is not an `f64`) can
//! meet in one formula. Only the conversion of a result back to `f64` ([`Real::to_f64`])
//! rounds again, and only when that result is itself subnormal or beyond `f64::MAX`.
//!
//! Speed is not a goal: [`super::time_optimal`] uses `f64` whenever every input lies in a
//! range where `f64` cannot overflow or underflow (module [`super::step1`]).

use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::numeric::cubic::CubeRoot;
use crate::numeric::roots::Real;

/// `m·2^e`: zero and non-finite values have `e = 0`; otherwise `1 ≤ |m| < 2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Wide {
    m: f64,
    e: i64,
}

/// `2^k` for `k ∈ [−1074, 1023]` (subnormal for `k < −1022`), exactly.
fn pow2(k: i64) -> f64 {
    debug_assert!((-1074..=1023).contains(&k));
    if k >= -1022 {
        f64::from_bits(((k + 1023) as u64) << 52)
    } else {
        f64::from_bits(1u64 << (k + 1074))
    }
}

impl Wide {
    /// `m·2^e` for any `f64` `m`, normalised (exact).
    fn new(m: f64, e: i64) -> Wide {
        if m == 0.0 || !m.is_finite() {
            return Wide { m, e: 0 };
        }
        let bits = m.to_bits();
        let biased = ((bits >> 52) & 0x7ff) as i64;
        if biased == 0 {
            // Subnormal: scale into the normal range first (exact).
            return Wide::new(m * pow2(64), e - 64);
        }
        let mantissa = f64::from_bits((bits & !(0x7ff << 52)) | (1023 << 52));
        Wide {
            m: mantissa,
            e: e + biased - 1023,
        }
    }

    fn is_nan(self) -> bool {
        self.m.is_nan()
    }

    /// `log2 |self|` (for messages: the size of a value beyond `f64`).
    pub(crate) fn log2(self) -> f64 {
        self.m.abs().log2() + self.e as f64
    }
}

impl Add for Wide {
    type Output = Wide;
    fn add(self, o: Wide) -> Wide {
        if self.m == 0.0 {
            return o;
        }
        if o.m == 0.0 {
            return self;
        }
        if !self.m.is_finite() || !o.m.is_finite() {
            return Wide::new(self.m + o.m, 0);
        }
        let (big, small) = if self.e >= o.e { (self, o) } else { (o, self) };
        let d = big.e - small.e;
        if d > 60 {
            // |small| < 2^(big.e − 59), far below half an ulp of big (2^(big.e − 54) even
            // when big is a power of two): the rounded sum is big.
            return big;
        }
        // small.m·2^−d is exact, and the f64 sum rounds once, like the f64 sum of the
        // two values.
        Wide::new(big.m + small.m * pow2(-d), big.e)
    }
}

impl Sub for Wide {
    type Output = Wide;
    fn sub(self, o: Wide) -> Wide {
        self + (-o)
    }
}

impl Mul for Wide {
    type Output = Wide;
    fn mul(self, o: Wide) -> Wide {
        Wide::new(self.m * o.m, self.e + o.e)
    }
}

impl Div for Wide {
    type Output = Wide;
    fn div(self, o: Wide) -> Wide {
        Wide::new(self.m / o.m, self.e - o.e)
    }
}

impl Neg for Wide {
    type Output = Wide;
    fn neg(self) -> Wide {
        Wide {
            m: -self.m,
            e: self.e,
        }
    }
}

macro_rules! with_f64 {
    ($($tr:ident $f:ident),*) => {$(
        impl $tr<f64> for Wide {
            type Output = Wide;
            fn $f(self, o: f64) -> Wide {
                self.$f(Wide::from_f64(o))
            }
        }
    )*};
}
with_f64!(Add add, Sub sub, Mul mul, Div div);

impl PartialOrd for Wide {
    fn partial_cmp(&self, o: &Wide) -> Option<Ordering> {
        let (a, b) = (*self, *o);
        if a.is_nan() || b.is_nan() {
            return None;
        }
        if a.m == 0.0
            || b.m == 0.0
            || !a.m.is_finite()
            || !b.m.is_finite()
            || (a.m > 0.0) != (b.m > 0.0)
        {
            // A zero, an infinity or opposite signs: the significands order the values.
            return a.m.partial_cmp(&b.m);
        }
        let magnitude = a.e.cmp(&b.e).then(a.m.abs().partial_cmp(&b.m.abs())?);
        Some(if a.m > 0.0 {
            magnitude
        } else {
            magnitude.reverse()
        })
    }
}

impl PartialEq<f64> for Wide {
    fn eq(&self, o: &f64) -> bool {
        *self == Wide::from_f64(*o)
    }
}

impl PartialOrd<f64> for Wide {
    fn partial_cmp(&self, o: &f64) -> Option<Ordering> {
        self.partial_cmp(&Wide::from_f64(*o))
    }
}

impl Real for Wide {
    const ZERO: Wide = Wide { m: 0.0, e: 0 };
    const ONE: Wide = Wide { m: 1.0, e: 0 };
    const NAN: Wide = Wide { m: f64::NAN, e: 0 };

    fn from_f64(x: f64) -> Wide {
        Wide::new(x, 0)
    }

    fn to_f64(self) -> f64 {
        let Wide { m, e } = self;
        if m == 0.0 || !m.is_finite() {
            m
        } else if e > 1023 {
            m.signum() * f64::INFINITY
        } else if e >= -1022 {
            m * pow2(e)
        } else if e < -1100 {
            // Below half the smallest subnormal (2^−1075): rounds to zero.
            m.signum() * 0.0
        } else {
            // m·2^(e+1074) is exact and normal; the product with the subnormal 2^−1074
            // rounds once, to the nearest subnormal.
            m * pow2(e + 1074) * pow2(-1074)
        }
    }

    fn sqrt(self) -> Wide {
        if self.m <= 0.0 || !self.m.is_finite() {
            return Wide::new(self.m.sqrt(), 0);
        }
        // An even exponent halves exactly; an odd one moves a factor 2 into the significand.
        let odd = self.e.rem_euclid(2);
        Wide::new((self.m * (1 + odd) as f64).sqrt(), (self.e - odd) / 2)
    }

    fn abs(self) -> Wide {
        Wide {
            m: self.m.abs(),
            e: self.e,
        }
    }

    fn min(self, o: Wide) -> Wide {
        if self.is_nan() || o < self { o } else { self }
    }

    fn max(self, o: Wide) -> Wide {
        if self.is_nan() || o > self { o } else { self }
    }

    fn clamp(self, lo: Wide, hi: Wide) -> Wide {
        if self < lo {
            lo
        } else if self > hi {
            hi
        } else {
            self
        }
    }

    fn is_finite(self) -> bool {
        self.m.is_finite()
    }
}

impl CubeRoot for Wide {
    /// `∛(m·2^r)·2^q` with `e = 3q + r`: the platform `cbrt` on a value in `[1, 8)`.
    fn cbrt_positive(self) -> Wide {
        if self.m == 0.0 || !self.m.is_finite() {
            return Wide::new(self.m.cbrt(), 0);
        }
        if self.m < 0.0 {
            return -(-self).cbrt_positive();
        }
        let r = self.e.rem_euclid(3);
        Wide::new((self.m * pow2(r)).cbrt(), (self.e - r) / 3)
    }

    /// Exact to rounding (no shortcut needed here).
    fn two_thirds_power_guess(self) -> Option<Wide> {
        if self.m <= 0.0 || !self.m.is_finite() {
            return None;
        }
        let c = self.cbrt_positive();
        Some(c * c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(x: f64) -> Wide {
        Wide::from_f64(x)
    }

    /// Values over the normal range, with both signs and awkward significands.
    fn samples() -> Vec<f64> {
        let mut v = Vec::new();
        for e in (-300..300).step_by(37) {
            for m in [
                1.0,
                1.0 + f64::EPSILON,
                1.5,
                1.999_999_999_999_999_8,
                1.234_567_89,
            ] {
                let x = m * 2f64.powi(e);
                v.push(x);
                v.push(-x);
            }
        }
        v
    }

    #[test]
    fn arithmetic_rounds_like_f64_in_the_normal_range() {
        let xs = samples();
        for &a in &xs {
            assert_eq!(w(a).to_f64(), a);
            assert_eq!(w(a.abs()).sqrt().to_f64(), a.abs().sqrt(), "sqrt {a:e}");
            for &b in &xs {
                assert_eq!((w(a) + w(b)).to_f64(), a + b, "{a:e} + {b:e}");
                assert_eq!((w(a) - w(b)).to_f64(), a - b, "{a:e} - {b:e}");
                assert_eq!((w(a) * w(b)).to_f64(), a * b, "{a:e} * {b:e}");
                assert_eq!((w(a) / w(b)).to_f64(), a / b, "{a:e} / {b:e}");
                assert_eq!(w(a).partial_cmp(&w(b)), a.partial_cmp(&b), "{a:e} <> {b:e}");
            }
        }
    }

    #[test]
    fn no_overflow_or_underflow_between_the_ends() {
        let big = w(1e300) * w(1e300) * w(1e300);
        assert!(big.is_finite() && big > w(f64::MAX));
        assert_eq!((big / w(1e300) / w(1e300)).to_f64(), 1e300);
        let tiny = w(f64::from_bits(1)) * w(1e-300);
        assert!(tiny > 0.0 && (tiny / w(1e-300)).to_f64() == f64::from_bits(1));
        assert_eq!(big.to_f64(), f64::INFINITY);
        assert_eq!((-big).to_f64(), f64::NEG_INFINITY);
        assert_eq!(tiny.to_f64(), 0.0);
        // The square root of an odd power of two, and a huge sum.
        assert_eq!((w(2.0) * big * big).sqrt() / big, w(2f64.sqrt()));
        assert_eq!(big + w(1.0), big);
    }

    #[test]
    fn conversion_to_subnormals_rounds_once() {
        for bits in [1u64, 2, 3, 1000, (1u64 << 52) - 1, 1u64 << 52] {
            let x = f64::from_bits(bits);
            assert_eq!(w(x).to_f64(), x);
            // A product into (or near) the subnormal range rounds once, as in f64.
            for y in [1.0 + 2f64.powi(-20), 0.75, 0.3, 1.0 / 3.0] {
                assert_eq!((w(x) * w(y)).to_f64(), x * y, "{x:e} * {y}");
            }
            // Also when the wide value comes from far below the f64 range.
            let scaled = w(x) * w(2f64.powi(-600)) * w(0.3) * w(2f64.powi(600));
            assert_eq!(scaled.to_f64(), x * 0.3);
        }
        // Exactly half the smallest subnormal rounds to even (zero); a bit more rounds up.
        let half = w(f64::from_bits(1)) * w(0.5);
        assert_eq!(half.to_f64(), 0.0);
        assert_eq!((half * w(1.0 + f64::EPSILON)).to_f64(), f64::from_bits(1));
    }

    #[test]
    fn cube_roots_and_ordering_with_zero_and_infinity() {
        let x = w(27.0) * w(2f64.powi(600)) * w(2f64.powi(600)) * w(2f64.powi(600));
        let r = x.cbrt_positive() / w(2f64.powi(600));
        assert_eq!(r.to_f64(), 3.0);
        assert!(w(0.0) < w(1e-300) * w(1e-300));
        assert!(-(w(1e300) * w(1e300)) < w(0.0));
        assert!(w(f64::INFINITY) > w(1e300) * w(1e300));
        assert!(w(f64::NAN).partial_cmp(&w(1.0)).is_none());
        assert_eq!(w(1.0).max(Wide::NAN), w(1.0));
        assert!(Wide::NAN.clamp(w(0.0), w(1.0)).is_nan());
    }
}
