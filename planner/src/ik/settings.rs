//! [`IkSettings`]: the tolerances and step controls of the Newton iteration.

/// Settings of the inverse-kinematics iteration (thesis Sec. 3.3.2, Fig. 3.3).
///
/// A plain struct: start from [`IkSettings::default`] and change what you need.
///
/// ```
/// use trajgen::ik::IkSettings;
///
/// let settings = IkSettings { task_tolerance: 1e-4, ..IkSettings::default() };
/// assert_eq!(settings.max_iterations, 100);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSettings {
    /// A configuration is a solution when its task error is at most this (default `1e-10`).
    ///
    /// The task error is the Euclidean norm of `[p_target − p(q); ω]`, position error in metres
    /// and, for pose targets, the rotation vector `ω = log(R_target · R(q)ᵀ)` in radians.
    pub task_tolerance: f64,
    /// The thesis's step test `|Δq| ≤ ε` (default `1e-14`, ∞-norm): a Newton step this short
    /// while the task error is still above [`task_tolerance`](Self::task_tolerance) means the
    /// iteration has stalled; the solve then ends with an error saying why.
    pub step_tolerance: f64,
    /// Most Newton iterations per solve (default `100`).
    pub max_iterations: usize,
    /// Longest step per iteration, per joint (∞-norm, rad or m; default `0.5`): a longer
    /// Newton step is scaled down as a whole, keeping its direction.
    pub max_step: f64,
    /// Damping threshold `σ₀` (default `0.1`; the Jacobian's units: m/rad for position rows,
    /// 1 for orientation rows). A singular value `σ` of the Jacobian gets the gain
    /// `σ / (σ² + λ_σ²)` with `λ_σ² = λ²σ₀²/(σ² + σ₀²)` instead of the pseudo-inverse gain
    /// `1/σ` (thesis App. B): damped least squares well below `σ₀`, the plain pseudo-inverse
    /// well above it. `0` disables the damping.
    pub damping_threshold: f64,
    /// Damping factor `c` (default `0.3`): `λ = c·‖e‖`, the damping of a zero singular value,
    /// proportional to the task error (Levenberg–Marquardt with `μ = c²‖F‖²`). It bounds every
    /// gain by `1/(2λ)`, so steps stay bounded at and near singular poses, and vanishes as the
    /// error converges, keeping Newton's quadratic convergence. `0` disables the damping.
    pub damping: f64,
    /// Redundant arms (n > m): gain `k` of the null-space pull `k·(I − J⁺J)(q_seed − q)` toward
    /// the seed (default `0.5`; `0` disables it). The pull is never longer than the task step
    /// times the fraction by which the last step reduced the task error, so it fades as the
    /// error converges (not slowing the final Newton iterations) and when the iteration stalls.
    pub null_space_gain: f64,
    /// The solve has stalled when the task error falls by less than this fraction over ten
    /// iterations (default `1e-3`): the iteration is creeping toward a stationary point, which
    /// for a reachable target it would have left long before.
    pub progress_tolerance: f64,
    /// Most halvings of a step that does not reduce the task error (default `30`).
    pub line_search_steps: usize,
    /// When a solve fails, the target counts as out of reach if the residual is this nearly
    /// orthogonal to the range of the Jacobian: `‖Jᵀe‖ ≤ tol · ‖J‖_F · ‖e‖` (default `1e-3`; the
    /// iteration approaches such a stationary point only linearly, so it may end at the
    /// iteration limit before a tighter test would hold).
    pub stationarity_tolerance: f64,
    /// Longest move that leaves a stationary point which is not a minimum (default `0.5`, rad
    /// or m; `0` disables it). Where the Newton step vanishes above the tolerance — an arm
    /// exactly stretched or a wrist exactly singular, with the target inside the workspace —
    /// moves along the right singular vectors of the smallest singular values are tried, of
    /// this length and 15 successive halvings, and the one reducing the task error most is
    /// taken. If none does, the point is a local minimum and the solve ends.
    pub saddle_escape: f64,
    /// Compute every step by the singular value decomposition (default `false`). When `false`,
    /// steps are computed by Cholesky solves of the Gram matrix `JJᵀ` (or `JᵀJ`), which give the
    /// same step (the damped gains are a rational function of `σ²`) at a fraction of the
    /// cost, and the SVD only where those solves would be ill conditioned.
    pub always_svd: bool,
}

impl Default for IkSettings {
    fn default() -> IkSettings {
        IkSettings {
            task_tolerance: 1e-10,
            step_tolerance: 1e-14,
            max_iterations: 100,
            max_step: 0.5,
            damping_threshold: 0.1,
            damping: 0.3,
            null_space_gain: 0.5,
            progress_tolerance: 1e-3,
            line_search_steps: 30,
            stationarity_tolerance: 1e-3,
            saddle_escape: 0.5,
            always_svd: false,
        }
    }
}

impl IkSettings {
    /// The first setting that is out of its domain, as `(name, requirement)`.
    pub(crate) fn invalid(&self) -> Option<(&'static str, &'static str)> {
        let positive = |x: f64| x.is_finite() && x > 0.0;
        let non_negative = |x: f64| x.is_finite() && x >= 0.0;
        if !positive(self.task_tolerance) {
            Some(("task_tolerance", "must be finite and > 0"))
        } else if !non_negative(self.step_tolerance) {
            Some(("step_tolerance", "must be finite and ≥ 0"))
        } else if self.max_iterations == 0 {
            Some(("max_iterations", "must be ≥ 1"))
        } else if !positive(self.max_step) {
            Some(("max_step", "must be finite and > 0"))
        } else if !non_negative(self.damping_threshold) {
            Some(("damping_threshold", "must be finite and ≥ 0"))
        } else if !non_negative(self.damping) {
            Some(("damping", "must be finite and ≥ 0"))
        } else if !non_negative(self.null_space_gain) {
            Some(("null_space_gain", "must be finite and ≥ 0"))
        } else if !non_negative(self.progress_tolerance) {
            Some(("progress_tolerance", "must be finite and ≥ 0"))
        } else if !non_negative(self.saddle_escape) {
            Some(("saddle_escape", "must be finite and ≥ 0"))
        } else if !positive(self.stationarity_tolerance) {
            Some(("stationarity_tolerance", "must be finite and > 0"))
        } else {
            None
        }
    }
}
