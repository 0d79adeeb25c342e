//! The genetic algorithm of the thesis's global search (Sec. 5.4, after Sim et al. and
//! Goldberg): a population of real-coded candidates in `[0, 1]ⁿ`, seeded by the job's
//! `seed`, evolved by selection, crossover and mutation.
//!
//! One generation, in steps:
//!
//! 1. **Elites**: the two best candidates pass unchanged (the best never gets worse).
//! 2. **Reproduction**: parents drawn by tournaments of two (the fitter of two random
//!    candidates), into the mating pool.
//! 3. **Crossover**: the share `crossover` of the other children (thesis: 20 %) by single-point
//!    crossover of two parents, the point a random number between 1 and `n − 1` (thesis);
//! 4. **Mutation**: the rest are copies of one parent with every gene changed with probability
//!    `mutation` (thesis: 25 %) by a Gaussian step whose size shrinks linearly with the
//!    generations (from 0.2 of the gene's range), kept in `[0, 1]`.
//!
//! The search stops after `generations` generations (thesis: 40) or when the best fitness has
//! not improved for `stall` generations (thesis: 10). Every draw comes from one ChaCha8
//! stream seeded by the job's seed, in a fixed order: the same seed gives the same search, bit
//! for bit.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Settings of the genetic algorithm (the job's `[pcm]` keys of method `"thesis"`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneticSettings {
    /// Candidates per generation (thesis: 100).
    pub population: usize,
    /// The share of children made by crossover (thesis: 0.2).
    pub crossover: f64,
    /// The probability that a mutated child's gene changes (thesis: 0.25).
    pub mutation: f64,
    /// Most generations (thesis: 40).
    pub generations: usize,
    /// Stop after this many generations without improvement (thesis: 10).
    pub stall: usize,
    /// The random stream's seed (the job's `seed`).
    pub seed: u64,
}

/// Candidates that pass to the next generation unchanged.
const ELITES: usize = 2;

/// The mutation step at the first generation, as a share of a gene's range.
const MUTATION_STEP: f64 = 0.2;

/// What the genetic algorithm found.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneticResult {
    /// The best candidate.
    pub best: Vec<f64>,
    /// Its fitness.
    pub fitness: f64,
    /// Generations run (after the first population).
    pub generations: usize,
    /// Fitness evaluations.
    pub evaluations: usize,
    /// Whether `step` asked to stop.
    pub stopped: bool,
}

/// A standard normal draw (Box–Muller, from two uniform draws).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let a: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
    let b: f64 = rng.random();
    (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
}

/// The index of the fitter of two random candidates.
fn tournament(rng: &mut ChaCha8Rng, fitness: &[f64]) -> usize {
    let a = rng.random_range(0..fitness.len());
    let b = rng.random_range(0..fitness.len());
    if fitness[b] < fitness[a] { b } else { a }
}

/// Minimise `fitness` over `[0, 1]ⁿ` from `initial` candidates (the rest of the first
/// population drawn uniformly), see the module docs; `step(generation, best)` is told each
/// generation's best fitness and returns `false` to stop.
pub fn genetic(
    n: usize,
    initial: &[Vec<f64>],
    settings: &GeneticSettings,
    fitness: &mut dyn FnMut(&[f64]) -> f64,
    step: &mut dyn FnMut(usize, f64) -> bool,
) -> GeneticResult {
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let size = settings.population.max(ELITES + 2);
    let mut population: Vec<Vec<f64>> = initial.iter().take(size).cloned().collect();
    while population.len() < size {
        population.push((0..n).map(|_| rng.random::<f64>()).collect());
    }
    let mut scores: Vec<f64> = population.iter().map(|c| fitness(c)).collect();
    let mut evaluations = size;
    let order = |scores: &[f64]| {
        let mut idx: Vec<usize> = (0..scores.len()).collect();
        idx.sort_by(|&a, &b| scores[a].total_cmp(&scores[b]).then(a.cmp(&b)));
        idx
    };
    let mut best = order(&scores)[0];
    let (mut best_fit, mut best_gene) = (scores[best], population[best].clone());
    let mut stalled = 0;
    let mut generations = 0;
    let mut stopped = !step(0, best_fit);
    while !stopped && generations < settings.generations && stalled < settings.stall {
        generations += 1;
        let shrink = 1.0 - (generations - 1) as f64 / settings.generations.max(1) as f64;
        let sigma = MUTATION_STEP * shrink;
        let ranked = order(&scores);
        let mut next: Vec<Vec<f64>> = ranked
            .iter()
            .take(ELITES)
            .map(|&i| population[i].clone())
            .collect();
        let crossover_children =
            ((size - ELITES) as f64 * settings.crossover.clamp(0.0, 1.0)).round() as usize;
        for c in 0..size - ELITES {
            let a = tournament(&mut rng, &scores);
            let mut child = population[a].clone();
            if c < crossover_children && n > 1 {
                let b = tournament(&mut rng, &scores);
                let point = rng.random_range(1..n);
                child[point..].copy_from_slice(&population[b][point..]);
            } else {
                for gene in &mut child {
                    if rng.random::<f64>() < settings.mutation {
                        *gene = (*gene + sigma * normal(&mut rng)).clamp(0.0, 1.0);
                    }
                }
            }
            next.push(child);
        }
        population = next;
        // The elites keep their scores; the children are evaluated.
        let elite_scores: Vec<f64> = ranked.iter().take(ELITES).map(|&i| scores[i]).collect();
        scores = Vec::with_capacity(size);
        scores.extend(elite_scores);
        for child in &population[ELITES..] {
            scores.push(fitness(child));
        }
        evaluations += size - ELITES;
        best = order(&scores)[0];
        if scores[best] < best_fit {
            best_fit = scores[best];
            best_gene = population[best].clone();
            stalled = 0;
        } else {
            stalled += 1;
        }
        stopped = !step(generations, best_fit);
    }
    GeneticResult {
        best: best_gene,
        fitness: best_fit,
        generations,
        evaluations,
        stopped,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(seed: u64) -> GeneticSettings {
        GeneticSettings {
            population: 40,
            crossover: 0.2,
            mutation: 0.25,
            generations: 40,
            stall: 10,
            seed,
        }
    }

    #[test]
    fn it_finds_the_minimum_of_a_bowl_and_repeats_itself_for_a_seed() {
        let target = [0.3, 0.8, 0.5];
        let mut f = |c: &[f64]| {
            c.iter()
                .zip(&target)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
        };
        let run = |seed| genetic(3, &[], &settings(seed), &mut f.clone(), &mut |_, _| true);
        let a = run(7);
        assert!(a.fitness < 1e-3, "{}", a.fitness);
        let b = run(7);
        assert_eq!(a.best, b.best);
        assert_eq!(a.fitness.to_bits(), b.fitness.to_bits());
        let c = run(8);
        assert_ne!(a.best, c.best);
        let _ = &mut f;
    }

    #[test]
    fn it_stops_when_told_and_after_a_stall() {
        let mut flat = |_: &[f64]| 1.0;
        let r = genetic(2, &[], &settings(1), &mut flat, &mut |_, _| true);
        assert_eq!(
            r.generations, 10,
            "a flat fitness stalls from the first generation"
        );
        let r = genetic(2, &[], &settings(1), &mut flat, &mut |g, _| g < 3);
        assert!(r.stopped && r.generations == 3);
    }
}
