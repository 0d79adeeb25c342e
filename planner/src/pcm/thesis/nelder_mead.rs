//! The Nelder–Mead simplex method (Nelder and Mead 1965), the thesis's local search after the
//! genetic algorithm (Sec. 5.4): a direct search without gradients.
//!
//! The steps of one iteration over the simplex of `n + 1` points, sorted by fitness:
//! reflect the worst point through the centroid of the others (`α = 1`); if that is the best
//! yet, try the expansion (`γ = 2`); if it is worse than the second worst, contract toward the
//! better of the worst and the reflection (`ρ = 1/2`); if even that fails, shrink every point
//! toward the best (`σ = 1/2`). The first simplex steps 5 % of each coordinate (0.00025 where it
//! is 0), as MATLAB's `fminsearch` (the thesis's tool); the search stops when the points'
//! fitness and coordinates agree to the tolerances, or after the most evaluations.

/// Settings of [`nelder_mead`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NelderMeadSettings {
    /// Most fitness evaluations.
    pub max_evaluations: usize,
    /// Stop when the simplex's fitness spread is at most this (absolute, as `fminsearch`'s
    /// `TolFun`) ...
    pub tolerance: f64,
    /// ... and its points agree to this, coordinate by coordinate.
    pub step_tolerance: f64,
}

/// What the search found.
#[derive(Debug, Clone, PartialEq)]
pub struct NelderMeadResult {
    /// The best point.
    pub best: Vec<f64>,
    /// Its fitness.
    pub fitness: f64,
    /// Iterations.
    pub iterations: usize,
    /// Fitness evaluations.
    pub evaluations: usize,
    /// Whether `step` asked to stop.
    pub stopped: bool,
}

/// Minimise `fitness` from `start` (see the module docs); `step(iteration, best)` is told each
/// iteration's best fitness and returns `false` to stop.
pub fn nelder_mead(
    start: &[f64],
    settings: &NelderMeadSettings,
    fitness: &mut dyn FnMut(&[f64]) -> f64,
    step: &mut dyn FnMut(usize, f64) -> bool,
) -> NelderMeadResult {
    let n = start.len();
    let mut points: Vec<Vec<f64>> = vec![start.to_vec()];
    for i in 0..n {
        let mut p = start.to_vec();
        p[i] = if p[i] != 0.0 { 1.05 * p[i] } else { 0.00025 };
        points.push(p);
    }
    let mut values: Vec<f64> = points.iter().map(|p| fitness(p)).collect();
    let mut evaluations = n + 1;
    let mut iterations = 0;
    let mut stopped = false;
    let along = |from: &[f64], to: &[f64], t: f64| -> Vec<f64> {
        from.iter().zip(to).map(|(a, b)| a + t * (b - a)).collect()
    };
    loop {
        // Sort: best first (ties by position, so the order is the same every run).
        let mut idx: Vec<usize> = (0..=n).collect();
        idx.sort_by(|&a, &b| values[a].total_cmp(&values[b]).then(a.cmp(&b)));
        points = idx.iter().map(|&i| points[i].clone()).collect();
        values = idx.iter().map(|&i| values[i]).collect();
        let spread = values[n] - values[0];
        let size = points[1..]
            .iter()
            .flat_map(|p| p.iter().zip(&points[0]).map(|(a, b)| (a - b).abs()))
            .fold(0.0f64, f64::max);
        if (spread <= settings.tolerance && size <= settings.step_tolerance)
            || evaluations >= settings.max_evaluations
        {
            break;
        }
        iterations += 1;
        if !step(iterations, values[0]) {
            stopped = true;
            break;
        }
        let mut centroid = vec![0.0; n];
        for p in &points[..n] {
            for (c, v) in centroid.iter_mut().zip(p) {
                *c += v / n as f64;
            }
        }
        let reflected = along(&centroid, &points[n], -1.0);
        let fr = fitness(&reflected);
        evaluations += 1;
        if fr < values[0] {
            let expanded = along(&centroid, &points[n], -2.0);
            let fe = fitness(&expanded);
            evaluations += 1;
            if fe < fr {
                (points[n], values[n]) = (expanded, fe);
            } else {
                (points[n], values[n]) = (reflected, fr);
            }
        } else if fr < values[n - 1] {
            (points[n], values[n]) = (reflected, fr);
        } else {
            // Contract outside (toward the reflection) or inside (toward the worst).
            let (toward, bound) = if fr < values[n] {
                (reflected.clone(), fr)
            } else {
                (points[n].clone(), values[n])
            };
            let contracted = along(&centroid, &toward, 0.5);
            let fc = fitness(&contracted);
            evaluations += 1;
            if fc < bound {
                (points[n], values[n]) = (contracted, fc);
            } else {
                for i in 1..=n {
                    points[i] = along(&points[0], &points[i], 0.5);
                    values[i] = fitness(&points[i]);
                }
                evaluations += n;
            }
        }
    }
    NelderMeadResult {
        best: points[0].clone(),
        fitness: values[0],
        iterations,
        evaluations,
        stopped,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn it_finds_the_minimum_of_the_rosenbrock_valley() {
        let mut f = |p: &[f64]| (1.0 - p[0]).powi(2) + 100.0 * (p[1] - p[0] * p[0]).powi(2);
        let settings = NelderMeadSettings {
            max_evaluations: 2000,
            tolerance: 1e-12,
            step_tolerance: 1e-8,
        };
        let r = nelder_mead(&[-1.2, 1.0], &settings, &mut f, &mut |_, _| true);
        assert!(
            (r.best[0] - 1.0).abs() < 1e-4 && (r.best[1] - 1.0).abs() < 1e-4,
            "{:?}",
            r.best
        );
        let r = nelder_mead(&[-1.2, 1.0], &settings, &mut f, &mut |i, _| i < 5);
        assert!(r.stopped && r.iterations == 5);
    }
}
