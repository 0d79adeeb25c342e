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

#[cfg(test)]
mod tests {
    use super::Num;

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
