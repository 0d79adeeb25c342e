//! Continuation along a sequence of targets: each solve is seeded with the previous solution,
//! so the solution follows one branch (thesis Sec. 3.3.2, App. C).

use crate::Kinematics;

use super::error::{IkError, IkFailure};
use super::settings::IkSettings;
use super::solver::{IkSolver, IkStats};
use super::target::IkTarget;

/// Solves a sequence of targets one after the other, each from the last solution.
///
/// Dense targets along a path keep every Newton solve inside the basin of the branch it started
/// on (steps are also capped by [`IkSettings::max_step`]), so the configuration changes
/// continuously and never jumps to another elbow or wrist solution.
///
/// ```
/// use trajgen::ik::{IkContinuation, IkSettings, IkTarget};
///
/// trajgen::robot!(struct Planar2R from "../robots/planar2r.toml");
///
/// let mut path = IkContinuation::new(&Planar2R, IkSettings::default(), &[1.0, 1.0])?;
/// for k in 0..=10 {
///     let s = k as f64 / 10.0;
///     let q = path.solve_next(&IkTarget::position([1.0 + 0.5 * s, 0.5, 0.0]))?;
///     assert!(q[1] > 0.0); // elbow stays on the side it started on
/// }
/// assert_eq!(path.solved(), 11);
/// # Ok::<(), trajgen::ik::IkError>(())
/// ```
#[derive(Debug)]
pub struct IkContinuation<'k, K: Kinematics + ?Sized> {
    solver: IkSolver<'k, K>,
    q: Vec<f64>,
    next: Vec<f64>,
    solved: usize,
    last: Option<IkStats>,
}

impl<'k, K: Kinematics + ?Sized> IkContinuation<'k, K> {
    /// Start at configuration `start` (the seed of the first target).
    pub fn new(
        kin: &'k K,
        settings: IkSettings,
        start: &[f64],
    ) -> Result<IkContinuation<'k, K>, IkError> {
        let solver = IkSolver::new(kin, settings)?;
        let n = kin.dof();
        if start.len() != n {
            return Err(IkError::invalid(
                0,
                IkFailure::DimensionMismatch {
                    expected: n,
                    got: start.len(),
                },
            ));
        }
        if start.iter().any(|x| !x.is_finite()) {
            return Err(IkError::invalid(
                0,
                IkFailure::InvalidSeed("a joint value is not finite"),
            ));
        }
        Ok(IkContinuation {
            solver,
            q: start.to_vec(),
            next: vec![0.0; n],
            solved: 0,
            last: None,
        })
    }

    /// Solve the next target from the current configuration. On success the solution becomes
    /// the current configuration; on failure nothing changes, and the error names the target
    /// by its position in the sequence ([`solved`](Self::solved)).
    pub fn solve_next(&mut self, target: &IkTarget) -> Result<&[f64], IkError> {
        let stats = self
            .solver
            .solve_indexed(target, &self.q, &mut self.next, self.solved)?;
        std::mem::swap(&mut self.q, &mut self.next);
        self.solved += 1;
        self.last = Some(stats);
        Ok(&self.q)
    }

    /// The current configuration: the last solution, or the start.
    pub fn configuration(&self) -> &[f64] {
        &self.q
    }

    /// How many targets have been solved.
    pub fn solved(&self) -> usize {
        self.solved
    }

    /// Statistics of the last successful solve.
    pub fn last_stats(&self) -> Option<IkStats> {
        self.last
    }

    /// The solver underneath (for single solves with the same scratch).
    pub fn solver(&mut self) -> &mut IkSolver<'k, K> {
        &mut self.solver
    }
}

/// Solve `targets` in order by continuation from `start`: one configuration per target.
///
/// The first failure ends the solve; its [`IkError::target`] is the index into `targets`.
pub fn solve_path<K: Kinematics + ?Sized>(
    kin: &K,
    settings: IkSettings,
    targets: &[IkTarget],
    start: &[f64],
) -> Result<Vec<Vec<f64>>, IkError> {
    let mut path = IkContinuation::new(kin, settings, start)?;
    targets
        .iter()
        .map(|target| path.solve_next(target).map(<[f64]>::to_vec))
        .collect()
}
