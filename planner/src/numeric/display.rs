//! Numbers in messages.

/// A number in a message: every digit needed to read it back, in exponent form outside
/// 1e-4 ≤ |v| < 1e9 (`1e308`, `1.4210854715202004e-14`) instead of hundreds of zeros.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Num(pub(crate) f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v == 0.0 || !v.is_finite() || (1e-4..1e9).contains(&v.abs()) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

/// A number in a note, to six significant digits (a shrunk blend radius of
/// `0.009999999999999995` reads `0.01`), in the form of [`Num`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Short(pub(crate) f64);

impl std::fmt::Display for Short {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v == 0.0 || !v.is_finite() {
            return write!(f, "{}", Num(v));
        }
        let rounded: f64 = format!("{v:.5e}").parse().unwrap_or(v);
        write!(f, "{}", Num(rounded))
    }
}

#[cfg(test)]
mod tests {
    use super::{Num, Short};

    #[test]
    fn short_numbers_have_six_significant_digits() {
        assert_eq!(Short(0.009999999999999995).to_string(), "0.01");
        assert_eq!(Short(0.123456789).to_string(), "0.123457");
        assert_eq!(Short(1e20).to_string(), "1e20");
        assert_eq!(Short(-2.5e-7).to_string(), "-2.5e-7");
        assert_eq!(Short(0.0).to_string(), "0");
    }

    #[test]
    fn numbers_in_messages_are_short_and_exact() {
        assert_eq!(Num(1e308).to_string(), "1e308");
        assert_eq!(Num(-1.25e-7).to_string(), "-1.25e-7");
        assert_eq!(Num(0.025).to_string(), "0.025");
        assert_eq!(Num(123456789.5).to_string(), "123456789.5");
        assert_eq!(Num(0.0).to_string(), "0");
        assert_eq!(Num(f64::INFINITY).to_string(), "inf");
        let x = 1.4210854715202004e-14;
        assert_eq!(Num(x).to_string().parse::<f64>(), Ok(x));
    }
}
