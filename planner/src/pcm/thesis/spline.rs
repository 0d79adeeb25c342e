//! The directional cubic spline of `ṡ(s)` (thesis (5.56), Fig. 5.2): a C² cubic spline
//! through the points `(s_i, ṡ_i)` with its slope `dṡ/ds` given at both ends (a *clamped* or
//! *directional* spline, not a natural one, whose second derivative would be 0 there).
//!
//! The steps: the slopes `m_i` at the interior points from the C² conditions (a tridiagonal
//! system, solved by the Thomas algorithm), then each interval a cubic Hermite piece.

/// A clamped cubic spline `y(s)` through increasing points.
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionalSpline {
    /// The points' abscissae, increasing.
    s: Vec<f64>,
    /// The values there.
    y: Vec<f64>,
    /// The slopes there (the two end slopes as given).
    m: Vec<f64>,
}

impl DirectionalSpline {
    /// The spline through `(s_i, y_i)` with slope `start` at the first point and `end` at the
    /// last (thesis (5.56): `Q = [(dṡ/ds)₀, ṡ₁ … ṡ_p, (dṡ/ds)_f]` with the end values given).
    /// `None` when there are fewer than two points, the lengths differ or `s` does not
    /// increase.
    pub fn new(s: &[f64], y: &[f64], start: f64, end: f64) -> Option<DirectionalSpline> {
        let n = s.len();
        if n < 2
            || y.len() != n
            || s.windows(2)
                .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            return None;
        }
        let mut m = vec![0.0; n];
        m[0] = start;
        m[n - 1] = end;
        if n > 2 {
            // (1/h₀) m₀ + 2(1/h₀ + 1/h₁) m₁ + (1/h₁) m₂ = 3(δ₀/h₀ + δ₁/h₁), for each interior
            // point; the end slopes known.
            let k = n - 2;
            let (mut diag, mut upper, mut rhs) = (vec![0.0; k], vec![0.0; k], vec![0.0; k]);
            let mut lower = vec![0.0; k];
            for i in 1..n - 1 {
                let (h0, h1) = (s[i] - s[i - 1], s[i + 1] - s[i]);
                let (d0, d1) = ((y[i] - y[i - 1]) / h0, (y[i + 1] - y[i]) / h1);
                let r = i - 1;
                lower[r] = 1.0 / h0;
                diag[r] = 2.0 * (1.0 / h0 + 1.0 / h1);
                upper[r] = 1.0 / h1;
                rhs[r] = 3.0 * (d0 / h0 + d1 / h1);
            }
            rhs[0] -= lower[0] * start;
            rhs[k - 1] -= upper[k - 1] * end;
            // Thomas algorithm (diagonally dominant: stable without pivoting).
            for r in 1..k {
                let w = lower[r] / diag[r - 1];
                diag[r] -= w * upper[r - 1];
                rhs[r] -= w * rhs[r - 1];
            }
            m[k] = rhs[k - 1] / diag[k - 1];
            for r in (0..k - 1).rev() {
                m[r + 1] = (rhs[r] - upper[r] * m[r + 2]) / diag[r];
            }
        }
        Some(DirectionalSpline {
            s: s.to_vec(),
            y: y.to_vec(),
            m,
        })
    }

    /// `(y, dy/ds)` at `at` (clamped to the spline's range).
    pub fn eval(&self, at: f64) -> (f64, f64) {
        let n = self.s.len();
        let at = at.clamp(self.s[0], self.s[n - 1]);
        let i = self.s.partition_point(|&v| v <= at).clamp(1, n - 1) - 1;
        let h = self.s[i + 1] - self.s[i];
        let t = (at - self.s[i]) / h;
        let (y0, y1, m0, m1) = (self.y[i], self.y[i + 1], self.m[i] * h, self.m[i + 1] * h);
        // Cubic Hermite basis on [0, 1].
        let (t2, t3) = (t * t, t * t * t);
        let value = (2.0 * t3 - 3.0 * t2 + 1.0) * y0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * y1
            + (t3 - t2) * m1;
        let slope = ((6.0 * t2 - 6.0 * t) * y0
            + (3.0 * t2 - 4.0 * t + 1.0) * m0
            + (-6.0 * t2 + 6.0 * t) * y1
            + (3.0 * t2 - 2.0 * t) * m1)
            / h;
        (value, slope)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cubic_is_reproduced_exactly_with_its_end_slopes() -> Result<(), String> {
        // y = 1 + 2s − 3s² + s³ is its own clamped spline on any points.
        let f = |s: f64| {
            (
                1.0 + 2.0 * s - 3.0 * s * s + s * s * s,
                2.0 - 6.0 * s + 3.0 * s * s,
            )
        };
        let s = [0.0, 0.2, 0.45, 0.7, 1.0];
        let y: Vec<f64> = s.iter().map(|&v| f(v).0).collect();
        let spline = DirectionalSpline::new(&s, &y, f(0.0).1, f(1.0).1).ok_or("spline")?;
        for i in 0..=50 {
            let v = i as f64 / 50.0;
            let ((a, da), (b, db)) = (spline.eval(v), f(v));
            assert!((a - b).abs() < 1e-12 && (da - db).abs() < 1e-11, "at {v}");
        }
        Ok(())
    }

    #[test]
    fn the_end_slopes_are_the_given_ones_and_the_points_are_met() -> Result<(), String> {
        let s = [0.0, 0.3, 0.6, 1.0];
        let y = [0.0, 2.0, 1.5, 0.0];
        let spline = DirectionalSpline::new(&s, &y, 7.0, -4.0).ok_or("spline")?;
        assert!((spline.eval(0.0).1 - 7.0).abs() < 1e-12);
        assert!((spline.eval(1.0).1 + 4.0).abs() < 1e-12);
        for (a, b) in s.iter().zip(&y) {
            assert!((spline.eval(*a).0 - b).abs() < 1e-12);
        }
        assert!(DirectionalSpline::new(&[0.0, 0.0], &[1.0, 1.0], 0.0, 0.0).is_none());
        Ok(())
    }
}
