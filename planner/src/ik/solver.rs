//! [`IkSolver`]: Newton's method with a damped SVD pseudo-inverse (thesis Sec. 3.3.2).

use crate::{Kinematics, PoseData};

use super::error::{IkError, IkFailure};
use super::pseudo_inverse::{Damping, Method, PseudoInverse, RightSingular};
use super::settings::IkSettings;
use super::target::{IkTarget, rotation_log};

/// Lengths tried per direction when leaving a saddle point (halving each time).
const ESCAPE_LENGTHS: usize = 16;

/// Task errors below this (times `1 + |p_target|`) are rounding noise of the forward kinematics.
const ROUNDING_ERROR: f64 = 100.0 * f64::EPSILON;

/// Iterations over which the task error must fall by [`IkSettings::progress_tolerance`].
const PROGRESS_WINDOW: usize = 10;

/// What one solve cost, returned with every solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkStats {
    /// Task error of the returned configuration (≤ the tolerance).
    pub task_error: f64,
    /// Newton iterations (each one Jacobian factorisation).
    pub iterations: usize,
    /// Longest step taken, ∞-norm (never more than [`IkSettings::max_step`]).
    pub largest_step: f64,
    /// Steps computed by the SVD (the others by Cholesky solves of the Gram matrix).
    pub svd_steps: usize,
    /// Saddle points left (see [`IkSettings::saddle_escape`]).
    pub saddle_escapes: usize,
}

/// A solved target: the joint configuration and what it cost.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint values, within the position limits, whose task error is within the tolerance.
    pub q: Vec<f64>,
    /// Iterations, task error and step statistics.
    pub stats: IkStats,
}

/// Inverse kinematics of one robot: the immutable kinematics and settings, and the scratch
/// memory every iteration works in (allocated once, in [`IkSolver::new`]).
///
/// Each solve runs Newton's method on `F(q) = x_target − x(q) = 0` (thesis (3.1)–(3.5)) with a
/// damped pseudo-inverse step (App. B), a step-length limit, a backtracking line search that
/// only accepts steps reducing the task error, joint position limits (steps are projected onto
/// them: a joint at a limit that the step pushes further is held and the step recomputed
/// without it), and for redundant arms a null-space pull toward the seed. Orientation errors
/// are rotation vectors `log(R_target·R(q)ᵀ)`, used with the geometric Jacobian of
/// [`Kinematics::pose`], so roll-pitch-yaw wrap-around and gimbal lock never enter.
///
/// ```
/// use trajgen::ik::{IkSettings, IkSolver, IkTarget};
///
/// trajgen::robot!(struct Planar2R from "../robots/planar2r.toml");
///
/// let mut ik = IkSolver::new(&Planar2R, IkSettings::default())?;
/// let solution = ik.solve(&IkTarget::position([1.0, 1.0, 0.0]), &[1.0, 1.0])?;
/// let p = Planar2R::task_value(&[solution.q[0], solution.q[1]]);
/// assert!((p[0] - 1.0).abs() < 1e-10 && (p[1] - 1.0).abs() < 1e-10);
/// # Ok::<(), trajgen::ik::IkError>(())
/// ```
#[derive(Debug)]
pub struct IkSolver<'k, K: Kinematics + ?Sized> {
    kin: &'k K,
    settings: IkSettings,
    work: Workspace,
}

/// Scratch data of the solver: nothing here is allocated after construction.
#[derive(Debug, Clone)]
struct Workspace {
    n: usize,
    /// Position limits, ∓∞ where the robot file gives none.
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// Current iterate, its pose and its task error vector.
    q: Vec<f64>,
    pose: PoseData,
    e: [f64; 6],
    /// Line-search trial point.
    trial_q: Vec<f64>,
    trial_pose: PoseData,
    trial_e: [f64; 6],
    /// The seed (reference of the null-space pull).
    seed: Vec<f64>,
    /// Jacobian with held joints' columns zeroed (m×n, row-major).
    jac: Vec<f64>,
    step: Vec<f64>,
    pull: Vec<f64>,
    null: Vec<f64>,
    held: Vec<bool>,
    /// Joints fixed at their seed value for every solve ([`IkSolver::fix_joints`]).
    fixed: Vec<bool>,
    /// The constrained iterate, kept while the limits are diagnosed.
    saved: Vec<f64>,
    pinv: PseudoInverse,
    /// All right singular vectors, for leaving saddle points.
    directions: RightSingular,
}

/// How a run of the iteration ended.
#[derive(Debug, Clone, Copy, PartialEq)]
enum End {
    Converged,
    /// Step below the step tolerance, or no step length reduced the error.
    Stalled,
    /// The task error stopped falling (a stationary point approached slowly).
    Plateau,
    /// Iteration limit.
    Exhausted,
}

/// One run of the iteration.
#[derive(Debug, Clone, Copy)]
struct Run {
    end: End,
    error: f64,
    iterations: usize,
    largest_step: f64,
    svd_steps: usize,
    escapes: usize,
}

impl Run {
    /// `next` after `self`: `next`'s end and error, the counts of both.
    fn then(&self, next: &Run) -> Run {
        Run {
            end: next.end,
            error: next.error,
            iterations: self.iterations + next.iterations,
            largest_step: self.largest_step.max(next.largest_step),
            svd_steps: self.svd_steps + next.svd_steps,
            escapes: self.escapes + next.escapes,
        }
    }
}

impl<'k, K: Kinematics + ?Sized> IkSolver<'k, K> {
    /// A solver for `kin` with `settings`; checks the settings and the joint limits.
    pub fn new(kin: &'k K, settings: IkSettings) -> Result<IkSolver<'k, K>, IkError> {
        if let Some((name, requirement)) = settings.invalid() {
            return Err(IkError::invalid(
                0,
                IkFailure::InvalidSettings { name, requirement },
            ));
        }
        for (joint, limits) in kin.joint_limits().iter().enumerate().take(kin.dof()) {
            if let Some([lo, hi]) = limits.position
                && (lo.is_nan() || hi.is_nan() || lo > hi)
            {
                return Err(IkError::invalid(0, IkFailure::InvalidLimits { joint }));
            }
        }
        Ok(IkSolver::with_checked_settings(kin, settings))
    }

    /// [`IkSolver::new`] for settings and joint limits that [`IkSolver::new`] has accepted
    /// before (a trajectory's per-thread solvers): nothing left to fail.
    pub(crate) fn with_checked_settings(kin: &'k K, settings: IkSettings) -> IkSolver<'k, K> {
        let n = kin.dof();
        let mut lower = vec![f64::NEG_INFINITY; n];
        let mut upper = vec![f64::INFINITY; n];
        for (joint, limits) in kin.joint_limits().iter().enumerate().take(n) {
            if let Some([lo, hi]) = limits.position {
                lower[joint] = lo;
                upper[joint] = hi;
            }
        }
        let work = Workspace {
            n,
            lower,
            upper,
            q: vec![0.0; n],
            pose: PoseData::new(n),
            e: [0.0; 6],
            trial_q: vec![0.0; n],
            trial_pose: PoseData::new(n),
            trial_e: [0.0; 6],
            seed: vec![0.0; n],
            jac: vec![0.0; 6 * n],
            step: vec![0.0; n],
            pull: vec![0.0; n],
            null: vec![0.0; n],
            held: vec![false; n],
            fixed: vec![false; n],
            saved: vec![0.0; n],
            pinv: PseudoInverse::new(n).warm_start(),
            directions: RightSingular::new(n),
        };
        IkSolver {
            kin,
            settings,
            work,
        }
    }

    /// Fix the joints whose entry of `fixed` is `true` at their seed value in every later solve
    /// (the other joints solve the task alone). A redundant arm (n > m) with n − m joints fixed
    /// is solved as a square system: its solution is then locally unique, so it depends on the
    /// target alone, not on the seed's null-space component (the extended task of a
    /// redundancy resolution, thesis App. B).
    ///
    /// # Panics
    /// If `fixed` does not have one entry per joint.
    pub fn fix_joints(&mut self, fixed: &[bool]) {
        assert_eq!(fixed.len(), self.work.n, "one entry per joint");
        self.work.fixed.copy_from_slice(fixed);
    }

    /// Which joints are fixed at their seed value ([`IkSolver::fix_joints`]).
    pub fn fixed_joints(&self) -> &[bool] {
        &self.work.fixed
    }

    /// The kinematics solved for.
    pub fn kinematics(&self) -> &'k K {
        self.kin
    }

    /// The settings.
    pub fn settings(&self) -> &IkSettings {
        &self.settings
    }

    /// Solve `target` from `seed` (clamped into the joint limits first).
    pub fn solve(&mut self, target: &IkTarget, seed: &[f64]) -> Result<IkSolution, IkError> {
        let mut q = vec![0.0; self.work.n];
        let stats = self.solve_indexed(target, seed, &mut q, 0)?;
        Ok(IkSolution { q, stats })
    }

    /// Solve `target` from `seed` into `q` (no allocation unless the solve fails).
    pub fn solve_into(
        &mut self,
        target: &IkTarget,
        seed: &[f64],
        q: &mut [f64],
    ) -> Result<IkStats, IkError> {
        self.solve_indexed(target, seed, q, 0)
    }

    /// The task error of `q` for `target` (the metric of [`IkSettings::task_tolerance`]).
    pub fn task_error(&mut self, target: &IkTarget, q: &[f64]) -> Result<f64, IkError> {
        let n = self.work.n;
        if q.len() != n {
            return Err(IkError::invalid(
                0,
                IkFailure::DimensionMismatch {
                    expected: n,
                    got: q.len(),
                },
            ));
        }
        target
            .check()
            .map_err(|reason| IkError::invalid(0, reason))?;
        let w = &mut self.work;
        self.kin.pose(q, &mut w.trial_pose);
        Ok(task_residual(target, &w.trial_pose, &mut w.trial_e))
    }

    /// [`solve_into`](Self::solve_into), naming the target `index` in errors.
    pub(crate) fn solve_indexed(
        &mut self,
        target: &IkTarget,
        seed: &[f64],
        q_out: &mut [f64],
        index: usize,
    ) -> Result<IkStats, IkError> {
        let n = self.work.n;
        for len in [seed.len(), q_out.len()] {
            if len != n {
                return Err(IkError::invalid(
                    index,
                    IkFailure::DimensionMismatch {
                        expected: n,
                        got: len,
                    },
                ));
            }
        }
        if seed.iter().any(|x| !x.is_finite()) {
            return Err(IkError::invalid(
                index,
                IkFailure::InvalidSeed("a joint value is not finite"),
            ));
        }
        target
            .check()
            .map_err(|reason| IkError::invalid(index, reason))?;
        {
            let w = &mut self.work;
            for (i, &v) in seed.iter().enumerate() {
                let s = v.max(w.lower[i]).min(w.upper[i]);
                w.seed[i] = s;
                w.q[i] = s;
            }
        }
        let budget = self.settings.max_iterations;
        let first = self.run(target, true, budget);
        if first.end == End::Converged {
            q_out.copy_from_slice(&self.work.q);
            return Ok(stats(&first));
        }
        let fail = |reason, run: &Run, closest: &[f64]| IkError {
            target: index,
            reason,
            task_error: run.error,
            iterations: run.iterations,
            closest: closest.to_vec(),
        };
        let w = &self.work;
        let at_limit = (0..n).any(|i| w.q[i] <= w.lower[i] || w.q[i] >= w.upper[i]);
        if !at_limit {
            let reason = self.classify(target, &first, true);
            return Err(fail(reason, &first, &self.work.q));
        }
        // Stalled against the limits: do the limits block it? Run on without them.
        self.work.saved.copy_from_slice(&self.work.q);
        let free = self.run(target, false, budget);
        let mut total = first.then(&free);
        if free.end == End::Converged {
            let Some((joint, value)) = self.work.worst_violation() else {
                // Converged without leaving the limits: a genuine solution.
                q_out.copy_from_slice(&self.work.q);
                return Ok(stats(&total));
            };
            // A revolute joint is 2π-periodic: the same pose may lie within the limits a turn
            // away. Wrap, then polish within the limits (this also verifies the pose).
            if self.work.wrap_into_limits() {
                let polish = self.run(target, true, budget);
                total = total.then(&polish);
                if polish.end == End::Converged {
                    q_out.copy_from_slice(&self.work.q);
                    return Ok(stats(&total));
                }
            }
            let blocked = Run {
                error: first.error,
                ..total
            };
            return Err(fail(
                IkFailure::JointLimit { joint, value },
                &blocked,
                &self.work.saved,
            ));
        }
        // Not reachable even without the limits. Out of reach if that run ended at a
        // stationary point; otherwise classify the constrained stall (projected gradient).
        let reason = match self.classify(target, &free, false) {
            IkFailure::OutOfReach => IkFailure::OutOfReach,
            _ => {
                let w = &mut self.work;
                w.q.copy_from_slice(&w.saved);
                self.kin.pose(&w.q, &mut w.pose);
                task_residual(target, &w.pose, &mut w.e);
                self.classify(target, &first, true)
            }
        };
        let stalled = Run {
            error: first.error,
            ..total
        };
        Err(fail(reason, &stalled, &self.work.saved))
    }

    /// Why `run` (which ended at the current iterate) failed: out of reach if the task error
    /// stopped falling, or if the residual is orthogonal to the directions the tool can move in,
    /// `‖P Jᵀe‖ ≤ tol·‖J‖_F·‖e‖`; no convergence otherwise. `Jᵀe` is the steepest-descent
    /// direction of the task error; with `limits`, `P` drops the joints held at a limit that it
    /// pushes against.
    fn classify(&self, target: &IkTarget, run: &Run, limits: bool) -> IkFailure {
        if run.end == End::Plateau {
            return IkFailure::OutOfReach;
        }
        let w = &self.work;
        let (m, n) = (target.task_dim(), w.n);
        let jac = &w.pose.as_slice()[12..12 + m * n];
        let e = &w.e[..m];
        let frob = jac.iter().map(|x| x * x).sum::<f64>().sqrt();
        let norm_e = e.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut grad2 = 0.0;
        for c in 0..n {
            let g: f64 = (0..m).map(|r| jac[r * n + c] * e[r]).sum();
            let blocked =
                limits && ((w.q[c] <= w.lower[c] && g < 0.0) || (w.q[c] >= w.upper[c] && g > 0.0));
            if !blocked {
                grad2 += g * g;
            }
        }
        if grad2.sqrt() <= self.settings.stationarity_tolerance * frob * norm_e {
            IkFailure::OutOfReach
        } else {
            IkFailure::NoConvergence
        }
    }

    /// Newton iterations from `work.q` (thesis (3.4)–(3.5)), within the limits if `limits`.
    ///
    /// Each iteration: the damped pseudo-inverse step with the null-space pull (see
    /// [`Workspace::newton_step`]), scaled to the step-length limit, then a backtracking line
    /// search that accepts the first length reducing the task error. A step below the step
    /// tolerance, or one no length of which reduces the error, is a stall; so is a task error
    /// that falls by less than [`IkSettings::progress_tolerance`] (relative) over
    /// `PROGRESS_WINDOW` iterations. At a stall, a saddle escape is tried first.
    fn run(&mut self, target: &IkTarget, limits: bool, budget: usize) -> Run {
        let settings = self.settings;
        let kin = self.kin;
        let w = &mut self.work;
        let (m, n) = (target.task_dim(), w.n);
        w.pinv.forget();
        kin.pose(&w.q, &mut w.pose);
        let mut error = task_residual(target, &w.pose, &mut w.e);
        let mut pull_share = 1.0f64;
        let mut window_error = error;
        let mut run = Run {
            end: End::Exhausted,
            error,
            iterations: 0,
            largest_step: 0.0,
            svd_steps: 0,
            escapes: 0,
        };
        loop {
            run.error = error;
            if error <= settings.task_tolerance {
                run.end = End::Converged;
                return run;
            }
            if !error.is_finite() || run.iterations >= budget {
                run.end = End::Exhausted;
                return run;
            }
            if run.iterations > 0 && run.iterations.is_multiple_of(PROGRESS_WINDOW) {
                if window_error - error < settings.progress_tolerance * error {
                    run.end = End::Plateau;
                    return run;
                }
                window_error = error;
            }
            run.iterations += 1;
            // Damping proportional to the task error (Levenberg–Marquardt).
            let damping = Damping {
                threshold: settings.damping_threshold,
                lambda2: (settings.damping * error).powi(2),
                always_svd: settings.always_svd,
            };
            if w.newton_step(m, damping, &settings, limits, pull_share) == Method::Svd {
                run.svd_steps += 1;
            }
            // Step-length limit: scale the whole step (∞-norm).
            let mut longest = w.step.iter().fold(0.0f64, |a, s| a.max(s.abs()));
            if longest > settings.max_step {
                let scale = settings.max_step / longest;
                w.step.iter_mut().for_each(|s| *s *= scale);
                longest = settings.max_step;
            }
            let mut accepted = false;
            if longest > settings.step_tolerance {
                run.largest_step = run.largest_step.max(longest);
                // Backtracking: accept the first step length that reduces the task error.
                let mut t = 1.0;
                for _ in 0..=settings.line_search_steps {
                    for i in 0..n {
                        let v = w.q[i] + t * w.step[i];
                        w.trial_q[i] = if limits {
                            v.max(w.lower[i]).min(w.upper[i])
                        } else {
                            v
                        };
                    }
                    kin.pose(&w.trial_q, &mut w.trial_pose);
                    let trial = task_residual(target, &w.trial_pose, &mut w.trial_e);
                    if trial < error {
                        // The pull may be as long as the task step while the error drops fast,
                        // and fades as it stalls (then it would only stand in the way).
                        pull_share = 1.0 - trial / error;
                        w.accept_trial();
                        error = trial;
                        accepted = true;
                        break;
                    }
                    t *= 0.5;
                }
            }
            if !accepted {
                match w.escape(kin, target, limits, &settings, error) {
                    Some(lower) => {
                        error = lower;
                        run.escapes += 1;
                    }
                    None => {
                        run.end = End::Stalled;
                        return run;
                    }
                }
            }
        }
    }
}

impl Workspace {
    /// Make the line-search trial point the current iterate.
    fn accept_trial(&mut self) {
        std::mem::swap(&mut self.q, &mut self.trial_q);
        std::mem::swap(&mut self.pose, &mut self.trial_pose);
        std::mem::swap(&mut self.e, &mut self.trial_e);
    }

    /// The joint furthest outside its limits (in joint units) and its value, if any is.
    fn worst_violation(&self) -> Option<(usize, f64)> {
        let mut worst: Option<(usize, f64)> = None;
        for i in 0..self.n {
            let v = self.q[i];
            let excess = (self.lower[i] - v).max(v - self.upper[i]);
            if excess > 0.0
                && worst.is_none_or(|(j, _)| {
                    excess > (self.lower[j] - self.q[j]).max(self.q[j] - self.upper[j])
                })
            {
                worst = Some((i, v));
            }
        }
        worst
    }

    /// Move every joint outside its limits by whole turns (±2πk, k ≤ 3) into them, to the value
    /// nearest the seed; `false` if some joint cannot be.
    fn wrap_into_limits(&mut self) -> bool {
        use std::f64::consts::TAU;
        for i in 0..self.n {
            let v = self.q[i];
            if v >= self.lower[i] && v <= self.upper[i] {
                continue;
            }
            let mut best: Option<f64> = None;
            for k in -3i32..=3 {
                let x = v + f64::from(k) * TAU;
                let inside = x >= self.lower[i] && x <= self.upper[i];
                if inside
                    && best.is_none_or(|b| (x - self.seed[i]).abs() < (b - self.seed[i]).abs())
                {
                    best = Some(x);
                }
            }
            match best {
                Some(x) => self.q[i] = x,
                None => return false,
            }
        }
        true
    }

    /// Leave a stationary point that is not a minimum (e.g. an arm stretched exactly, or a wrist
    /// exactly singular, with the target inside the workspace), where the Newton step vanishes
    /// because the residual is orthogonal to the range of `J`: try moves along the right
    /// singular vectors of the smallest singular values (below the damping threshold, at least
    /// the smallest one), which change the task only to second order, of lengths
    /// `±saddle_escape·2⁻ᵏ`, `k < 16`, and take the move that reduces the task error most.
    /// Returns the new error, or `None` if no move reduces it (or the error is at the rounding
    /// level, where a stall is no saddle point).
    fn escape<K: Kinematics + ?Sized>(
        &mut self,
        kin: &K,
        target: &IkTarget,
        limits: bool,
        settings: &IkSettings,
        error: f64,
    ) -> Option<f64> {
        let size = settings.saddle_escape;
        if size.is_nan() || size <= 0.0 {
            return None;
        }
        // At the rounding level of the forward kinematics a stall is not a saddle point.
        let p = target.target_position();
        let scale = 1.0 + (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        if error <= ROUNDING_ERROR * scale {
            return None;
        }
        let (m, n) = (target.task_dim(), self.n);
        // Fixed joints do not move: their columns are left out of the directions.
        self.jac[..m * n].copy_from_slice(&self.pose.as_slice()[12..12 + m * n]);
        for (c, _) in self.fixed.iter().enumerate().filter(|(_, f)| **f) {
            for r in 0..m {
                self.jac[r * n + c] = 0.0;
            }
        }
        self.directions.compute(&self.jac[..m * n], m);
        let mut best: Option<(usize, f64, f64)> = None;
        for rank in 0..n {
            let (sigma, _) = self.directions.smallest(rank);
            if rank > 0 && sigma >= settings.damping_threshold {
                break;
            }
            let mut length = size;
            for _ in 0..ESCAPE_LENGTHS {
                for sign in [1.0, -1.0] {
                    self.escape_point(rank, sign * length, limits);
                    kin.pose(&self.trial_q, &mut self.trial_pose);
                    let trial = task_residual(target, &self.trial_pose, &mut self.trial_e);
                    if trial < best.map_or(error, |b| b.2) {
                        best = Some((rank, sign * length, trial));
                    }
                }
                length *= 0.5;
            }
        }
        let (rank, delta, lower) = best?;
        self.escape_point(rank, delta, limits);
        kin.pose(&self.trial_q, &mut self.trial_pose);
        task_residual(target, &self.trial_pose, &mut self.trial_e);
        self.accept_trial();
        Some(lower)
    }

    /// `trial_q = q + delta·v` for the `rank`-th smallest right singular vector `v`, clamped
    /// into the limits.
    fn escape_point(&mut self, rank: usize, delta: f64, limits: bool) {
        let (_, v) = self.directions.smallest(rank);
        for (i, &vi) in v.iter().enumerate() {
            let x = if self.fixed[i] {
                self.q[i]
            } else {
                self.q[i] + delta * vi
            };
            self.trial_q[i] = if limits {
                x.max(self.lower[i]).min(self.upper[i])
            } else {
                x
            };
        }
    }

    /// The Newton step (3.5) `Δq = J⁺e` into `step`, with the damped pseudo-inverse, the
    /// null-space pull toward the seed, and joints held at limits the step pushes against.
    fn newton_step(
        &mut self,
        m: usize,
        damping: Damping,
        settings: &IkSettings,
        limits: bool,
        pull_share: f64,
    ) -> Method {
        let n = self.n;
        self.held.copy_from_slice(&self.fixed);
        let mut method = Method::Cholesky;
        // Each pass holds at least one more joint; at most n + 1 passes.
        for _pass in 0..=n {
            let geometric = &self.pose.as_slice()[12..12 + m * n];
            self.jac[..m * n].copy_from_slice(geometric);
            for (c, &held) in self.held.iter().enumerate() {
                if held {
                    for r in 0..m {
                        self.jac[r * n + c] = 0.0;
                    }
                }
            }
            let jac = &self.jac[..m * n];
            self.pinv.factor(jac, m, n, damping);
            if self.pinv.method() == Method::Svd {
                method = Method::Svd;
            }
            self.pinv.apply(jac, &self.e[..m], &mut self.step);
            // Redundant arms: null-space pull toward the seed, no longer than `pull_share` of the
            // task step.
            let free = self.fixed.iter().filter(|f| !**f).count();
            if settings.null_space_gain > 0.0 && pull_share > 0.0 && free > m {
                for i in 0..n {
                    self.pull[i] = if self.held[i] {
                        0.0
                    } else {
                        settings.null_space_gain * (self.seed[i] - self.q[i])
                    };
                }
                self.pinv.project_null(jac, &self.pull, &mut self.null);
                let task = pull_share * norm(&self.step);
                let null = norm(&self.null);
                if null > 0.0 {
                    let scale = if null > task { task / null } else { 1.0 };
                    for (s, z) in self.step.iter_mut().zip(&self.null) {
                        *s += scale * z;
                    }
                }
            }
            if !limits {
                break;
            }
            let mut newly = false;
            for i in 0..n {
                let s = self.step[i];
                let pushes = (self.q[i] <= self.lower[i] && s < 0.0)
                    || (self.q[i] >= self.upper[i] && s > 0.0);
                if pushes && !self.held[i] {
                    self.held[i] = true;
                    newly = true;
                }
            }
            if !newly {
                break;
            }
        }
        for i in 0..n {
            if self.held[i] {
                self.step[i] = 0.0;
            }
        }
        method
    }
}

fn stats(run: &Run) -> IkStats {
    IkStats {
        task_error: run.error,
        iterations: run.iterations,
        largest_step: run.largest_step,
        svd_steps: run.svd_steps,
        saddle_escapes: run.escapes,
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The residual `F = [p_target − p; log(R_target·Rᵀ)]` into `e` (3 or 6 entries) and its norm:
/// the task error.
pub(crate) fn task_residual(target: &IkTarget, pose: &PoseData, e: &mut [f64; 6]) -> f64 {
    let p = pose.position();
    let pt = target.target_position();
    for k in 0..3 {
        e[k] = pt[k] - p[k];
    }
    let mut sum = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    if let IkTarget::Pose { rotation: rt, .. } = target {
        let r = pose.rotation();
        // E = R_target · Rᵀ.
        let mut big_e = [[0.0; 3]; 3];
        for (i, row) in big_e.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = rt[i][0] * r[j][0] + rt[i][1] * r[j][1] + rt[i][2] * r[j][2];
            }
        }
        let w = rotation_log(&big_e);
        e[3..6].copy_from_slice(&w);
        sum += w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    }
    sum.sqrt()
}
