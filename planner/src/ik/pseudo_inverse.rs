//! The damped pseudo-inverse of the task Jacobian (thesis App. B), without allocation.
//!
//! The step is defined by the singular value decomposition `J = U Σ Vᵀ` (B.1) and the
//! pseudo-inverse `J⁺ = V Σ⁺ Uᵀ` (B.3), damped at small singular values only (damped least
//! squares whose damping fades out above a threshold `σ₀`):
//!
//! ```text
//! Δq = Σᵢ g(σᵢ) vᵢ uᵢᵀ e,   g(σ) = σ / (σ² + λ_σ²),   λ_σ² = λ² · σ₀² / (σ² + σ₀²),
//! ```
//!
//! so `λ_σ → λ` for `σ ≪ σ₀` (damped least squares: every gain at most `1/(2λ)`, steps stay
//! bounded at and near singular poses, a zero singular value gets the gain zero as in App. B),
//! and `λ_σ → λσ₀/σ → 0` for `σ ≫ σ₀` (the plain pseudo-inverse gain `1/σ`: minimum-norm steps
//! for redundant arms, least squares when `m > n`). With `λ = 0` or `σ₀ = 0` it is the
//! undamped pseudo-inverse of App. B.
//!
//! Computed in one of two ways, with the same result:
//!
//! * **Cholesky.** `g` is a rational function of `σ²`, so the step is a matrix function of the
//!   Gram matrix `G = JJᵀ`: `Δq = Jᵀ (G² + σ₀²G + λ²σ₀² I)⁻¹ (G + σ₀² I) e` (or the same with
//!   `G = JᵀJ` acting on `Jᵀe` when `m > n`), solved by Cholesky factorisations (in partial
//!   fractions: two shifted Gram matrices `G + aI`, `G + bI`). When the
//!   damping cannot change any gain by more than 1e-12 relative — judged from the Cholesky
//!   factor `L` of `G` itself, `σ²_min ≥ 1/trace(G⁻¹) = 1/‖L⁻¹‖²_F` — it is the plain
//!   `Jᵀ G⁻¹ e`. Used whenever the matrix solved is well conditioned (condition number at most
//!   1e10), which is almost always.
//! * **SVD** by one-sided (Hestenes) Jacobi rotations on the rows of `J` (or its columns when
//!   `m > n`), on fixed-size scratch: accurate for small singular values. Used when the
//!   Cholesky solve would be too ill conditioned (exactly singular poses with a tiny residual),
//!   and always on request.
//!
//! Both decompositions are hand-written rather than nalgebra's (0.35), for the reasons and
//! figures in [`jacobi`] and [`Factor`] (`docs/benchmarks.md`, inverse kinematics): nalgebra's
//! `SVD` returns wrong decompositions of some rank-deficient Jacobians, the very ones this
//! fallback is for, and its `Cholesky` makes the whole UR5 solve about 12 % more work.

/// Most Jacobi sweeps (convergence is quadratic; 6×6 takes about five from cold).
const MAX_SWEEPS: usize = 30;

/// Largest number of task coordinates (a pose task).
const MAX_TASK: usize = 6;

/// Largest condition number of a Gram matrix solved by Cholesky (relative accuracy of the
/// solve about 1e-16 · 1e10 = 1e-6, plenty for a Newton step).
const MAX_GRAM_CONDITION: f64 = 1e10;

/// Which decomposition produced the last factorisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Method {
    /// Cholesky factor of the Gram matrix `JJᵀ` (rows) or `JᵀJ` (columns), undamped.
    Cholesky,
    /// Cholesky factors of shifted Gram matrices (the damped step as a function of `G`).
    DampedCholesky,
    /// Singular value decomposition by Jacobi rotations.
    Svd,
}

/// Damping parameters of one step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Damping {
    /// Threshold `σ₀`: singular values well below it are damped, well above it not.
    pub threshold: f64,
    /// `λ²`, the damping of a zero singular value.
    pub lambda2: f64,
    /// Compute the step by the SVD even when a Cholesky solve would do.
    pub always_svd: bool,
}

impl Damping {
    /// Whether any damping applies (`λ > 0` and `σ₀ > 0`).
    fn is_active(&self) -> bool {
        self.lambda2 > 0.0 && self.threshold > 0.0
    }

    /// `λ_σ² = λ²σ₀²/(σ² + σ₀²)` at `σ² = s2`.
    fn at(&self, s2: f64) -> f64 {
        if self.is_active() {
            let t2 = self.threshold * self.threshold;
            self.lambda2 * t2 / (s2 + t2)
        } else {
            0.0
        }
    }

    /// `g(σ)/σ = (σ² + σ₀²)/(σ⁴ + σ₀²σ² + λ²σ₀²)` at `σ² = s2 > 0`.
    fn coefficient(&self, s2: f64) -> f64 {
        1.0 / (s2 + self.at(s2))
    }
}

/// Cholesky factorisation `A = L D Lᵀ` (`L` unit lower triangular, `D` diagonal; the
/// square-root-free form) of a `k`×`k` (`k` ≤ 6) symmetric positive definite matrix, and on request
/// `trace(A⁻¹)`.
///
/// The loops run over the dimension `k` factorised (the matrix was padded to 6 with the
/// identity and every loop ran to 6, so that it unrolled: the padded terms are exact zeros, so
/// the results are the same bit for bit, and a 3-joint arm's factorisation is about an eighth
/// of the work: sampling the bundled 2- and 3-joint IK trajectories 8–15 % faster, the
/// 6-joint UR5's as before; `benches/plan.rs`).
///
/// Hand-written rather than nalgebra's `Cholesky` (on a `Matrix6`, same padding), which is
/// correct but costs more: counted by callgrind on the UR5 benchmark
/// (`ik_solve/ur5/generated`), a factorisation takes 432 instructions with nalgebra's against
/// 207 here, and a whole solve 28,050 against 24,970 (+12 %); see `docs/benchmarks.md`
/// (inverse kinematics) for the times.
#[derive(Debug, Clone)]
struct Factor {
    /// `L` below the diagonal (the diagonal is 1).
    l: [[f64; MAX_TASK]; MAX_TASK],
    /// `1/Dᵢ`.
    inv_d: [f64; MAX_TASK],
    /// The dimension factorised.
    k: usize,
}

impl Factor {
    fn new() -> Factor {
        Factor {
            l: [[0.0; MAX_TASK]; MAX_TASK],
            inv_d: [0.0; MAX_TASK],
            k: 0,
        }
    }

    /// Factorise `A + shift·I` (lower triangle of `a`, first `k` dimensions); `false` if it is
    /// not positive definite.
    // Triangular index arithmetic over two rows of `l` at once reads best as index loops.
    #[allow(clippy::needless_range_loop)]
    fn factor(&mut self, a: &[[f64; MAX_TASK]; MAX_TASK], k: usize, shift: f64) -> bool {
        let k = k.min(MAX_TASK);
        self.k = k;
        let l = &mut self.l;
        // Work row by row: l[i][j] holds (L D)[i][j] until row i is finished.
        let mut d = [0.0; MAX_TASK];
        for i in 0..k {
            l[i][..i].copy_from_slice(&a[i][..i]);
            d[i] = a[i][i] + shift;
        }
        for i in 0..k {
            for j in 0..i {
                // (L D)[i][j] = A[i][j] − Σ_{p<j} (L D)[i][p] L[j][p].
                let mut s = l[i][j];
                for p in 0..j {
                    s -= l[i][p] * l[j][p];
                }
                l[i][j] = s;
            }
            // D[i] = A[i][i] − Σ_{p<i} (L D)[i][p] L[i][p], then L[i][p] = (L D)[i][p] / D[p].
            let mut di = d[i];
            for p in 0..i {
                let ld = l[i][p];
                let lip = ld * self.inv_d[p];
                di -= ld * lip;
                l[i][p] = lip;
            }
            if di.is_nan() || di <= 0.0 {
                return false;
            }
            d[i] = di;
            self.inv_d[i] = 1.0 / di;
        }
        true
    }

    /// `trace(A⁻¹) = Σᵢ Σⱼ (L⁻¹)ᵢⱼ² / Dᵢ` over the first `k` dimensions.
    fn trace_inverse(&self, k: usize) -> f64 {
        let l = &self.l;
        let mut trace = 0.0;
        for j in 0..k {
            // Column j of the unit lower triangular L⁻¹.
            let mut col = [0.0; MAX_TASK];
            col[j] = 1.0;
            trace += self.inv_d[j];
            for i in j + 1..k {
                let mut s = 0.0;
                for p in j..i {
                    s -= l[i][p] * col[p];
                }
                col[i] = s;
                trace += s * s * self.inv_d[i];
            }
        }
        trace
    }

    /// `y = A⁻¹ x` (zero beyond `k` in, zero beyond `k` out): `L t = x`, `Lᵀ y = D⁻¹ t`.
    fn solve(&self, x: &[f64; MAX_TASK], y: &mut [f64; MAX_TASK]) {
        let (l, k) = (&self.l, self.k);
        let mut t = [0.0; MAX_TASK];
        for i in 0..k {
            let mut s = x[i];
            for j in 0..i {
                s -= l[i][j] * t[j];
            }
            t[i] = s;
        }
        y[k..].fill(0.0);
        for i in (0..k).rev() {
            let mut s = t[i] * self.inv_d[i];
            for j in i + 1..k {
                s -= l[j][i] * y[j];
            }
            y[i] = s;
        }
    }
}

/// What the Cholesky factorisation of the undamped Gram matrix showed.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Undamped {
    /// Not factorised yet for this Jacobian.
    Unknown,
    /// Not positive definite: `J` is rank deficient.
    Singular,
    /// Positive definite, with `trace(G⁻¹)`; `usable` if its condition number is at most
    /// `MAX_GRAM_CONDITION` (bounded by `max diag(G) · trace(G⁻¹)`).
    Regular { trace_inverse: f64, usable: bool },
}

/// Scratch of the pseudo-inverse: fixed-size Gram matrix, its Cholesky factors, and the
/// rotated vectors of the SVD (allocated once, for `n` joints).
#[derive(Debug, Clone)]
pub(crate) struct PseudoInverse {
    /// Which decomposition the step uses.
    method: Method,
    /// `m`, `n` of the factorised Jacobian.
    m: usize,
    n: usize,
    /// Gram dimension `k = min(m, n)`; `true` when `G = JJᵀ` (m ≤ n).
    k: usize,
    rows: bool,
    /// The damping of the last factorisation.
    damping: Damping,
    /// Gram matrix (lower triangle, k×k of 6×6).
    gram: [[f64; MAX_TASK]; MAX_TASK],
    /// Cholesky factor of `G` (computed when needed), and what it showed.
    undamped: Factor,
    undamped_state: Undamped,
    /// The damped step's factors: `G + aI` and `G + bI` with the weights `(α, β)` in `split`,
    /// or `G² + σ₀²G + λ²σ₀² I` alone when `split` is `None` (see `factor_damped`).
    damped: Factor,
    damped_b: Factor,
    split: Option<(f64, f64)>,
    /// SVD: `k` rotated vectors of length `len` (`σᵢ vᵢᵀ` for rows, `σᵢ uᵢᵀ` for columns).
    vecs: Vec<f64>,
    len: usize,
    /// SVD: the accumulated rotation `W` (k×k, row-major): `W·A = vecs`.
    rot: [f64; MAX_TASK * MAX_TASK],
    /// SVD: singular values `σᵢ = ‖vecsᵢ‖`.
    sigma: [f64; MAX_TASK],
    /// SVD: the coefficient `g(σᵢ)/σᵢ = 1/(σᵢ² + λ_σ²)` of each vector.
    coef: [f64; MAX_TASK],
    /// SVD: rank tolerance.
    rank_tol: f64,
    /// Whether the SVD fields hold the factorised Jacobian.
    svd_valid: bool,
    /// `(k, len, rows)` of the rotation `rot` holds from the last SVD, to warm-start the next.
    warm: Option<(usize, usize, bool)>,
    /// Whether an SVD may start from the last one's rotation (off unless asked for: then each
    /// factorisation depends on its Jacobian only).
    warm_start: bool,
}

impl PseudoInverse {
    /// Scratch for Jacobians of up to 6 rows and `n` columns.
    pub(crate) fn new(n: usize) -> PseudoInverse {
        PseudoInverse {
            method: Method::Svd,
            m: 0,
            n: 0,
            k: 0,
            rows: true,
            damping: Damping {
                threshold: 0.0,
                lambda2: 0.0,
                always_svd: false,
            },
            gram: [[0.0; MAX_TASK]; MAX_TASK],
            undamped: Factor::new(),
            undamped_state: Undamped::Unknown,
            damped: Factor::new(),
            damped_b: Factor::new(),
            split: None,
            vecs: vec![0.0; MAX_TASK * n.max(MAX_TASK)],
            len: 0,
            rot: [0.0; MAX_TASK * MAX_TASK],
            sigma: [0.0; MAX_TASK],
            coef: [0.0; MAX_TASK],
            rank_tol: 0.0,
            svd_valid: false,
            warm: None,
            warm_start: false,
        }
    }

    /// Let each SVD start from the rotation of the previous one (Newton iterations, whose
    /// Jacobians change little); [`forget`](Self::forget) starts the next one cold again.
    pub(crate) fn warm_start(mut self) -> PseudoInverse {
        self.warm_start = true;
        self
    }

    /// Start the next SVD cold (each IK solve does, so that its result depends on its input
    /// only).
    pub(crate) fn forget(&mut self) {
        self.warm = None;
    }

    /// Whether the factorised Jacobian has full rank `min(m, n)` (its Gram matrix is well
    /// conditioned); if not, it has a null space even when `m ≥ n`.
    pub(crate) fn full_rank(&mut self) -> bool {
        matches!(self.undamped(), Undamped::Regular { usable: true, .. })
    }

    /// The undamped Cholesky factorisation of `G`, computed on first use per Jacobian.
    fn undamped(&mut self) -> Undamped {
        if self.undamped_state == Undamped::Unknown {
            let k = self.k;
            self.undamped_state = if k > 0 && self.undamped.factor(&self.gram, k, 0.0) {
                let trace_inverse = self.undamped.trace_inverse(k);
                let max_diag = (0..k).fold(0.0f64, |a, i| a.max(self.gram[i][i]));
                Undamped::Regular {
                    trace_inverse,
                    usable: max_diag * trace_inverse <= MAX_GRAM_CONDITION,
                }
            } else {
                Undamped::Singular
            };
        }
        self.undamped_state
    }

    /// The decomposition the last [`factor`](Self::factor) used for the step.
    pub(crate) fn method(&self) -> Method {
        self.method
    }

    /// Factorise the m×n Jacobian `jac` (row-major, m ≤ 6) for the damped step.
    pub(crate) fn factor(&mut self, jac: &[f64], m: usize, n: usize, damping: Damping) {
        debug_assert!(m <= MAX_TASK && jac.len() >= m * n);
        self.m = m;
        self.n = n;
        self.rows = m <= n;
        self.k = m.min(n);
        self.damping = damping;
        self.svd_valid = false;
        self.undamped_state = Undamped::Unknown;
        self.gram(jac);
        if damping.always_svd {
            self.svd(jac);
            self.method = Method::Svd;
            return;
        }
        let k = self.k;
        let trace: f64 = (0..k).map(|i| self.gram[i][i]).sum();
        let t2 = damping.threshold * damping.threshold;
        // Damping that changes no gain by more than 1e-12 relative is no damping: with
        // σ_min² ≥ s² = 1/trace(G⁻¹), that is λ²σ₀² ≤ 1e-12·s²(s² + σ₀²). As s² ≤ trace(G), it
        // cannot hold while λ is larger; then G is factorised only if the damped solve needs it.
        if !damping.is_active() || damping.lambda2 * t2 <= 1e-12 * trace * (trace + t2) {
            let negligible = match self.undamped() {
                Undamped::Regular { trace_inverse, .. } => {
                    let s2 = 1.0 / trace_inverse;
                    damping.at(s2) <= 1e-12 * s2
                }
                _ => !damping.is_active(),
            };
            if negligible {
                self.method = if self.full_rank() {
                    Method::Cholesky
                } else {
                    self.svd(jac);
                    Method::Svd
                };
                return;
            }
        }
        let known = |state: Undamped| match state {
            Undamped::Regular { trace_inverse, .. } => 1.0 / trace_inverse,
            _ => 0.0,
        };
        if self.factor_damped(damping, known(self.undamped_state)) {
            self.method = Method::DampedCholesky;
            return;
        }
        if self.undamped_state == Undamped::Unknown {
            // A lower bound on σ_min may show the damped solve well conditioned after all.
            let s2 = known(self.undamped());
            if s2 > 0.0 && self.factor_damped(damping, s2) {
                self.method = Method::DampedCholesky;
                return;
            }
        }
        self.svd(jac);
        self.method = Method::Svd;
    }

    /// Factorise the damped step `f(G) = (G + σ₀²I)(G² + σ₀²G + λ²σ₀²I)⁻¹`; `false` if the
    /// solves would be too ill conditioned.
    ///
    /// For `λ² ≤ 3σ₀²/16` the quadratic has the real roots `−a`, `−b` (`a + b = σ₀²`,
    /// `ab = λ²σ₀²`) and `f(G) = α(G + aI)⁻¹ + β(G + bI)⁻¹` with `α = −b/(a − b)`,
    /// `β = a/(a − b)`: two shifted Gram matrices, each as well conditioned as damped least
    /// squares with `λ² ≈ b`. Otherwise the quadratic itself is factorised (its smallest
    /// eigenvalue is then at least `λ²σ₀²`, large).
    ///
    /// `s2 ≤ λ_min(G)` (zero if unknown) and `λ_max(G) ≤ trace(G)` bound the condition numbers.
    fn factor_damped(&mut self, damping: Damping, s2: f64) -> bool {
        let k = self.k;
        let t2 = damping.threshold * damping.threshold;
        let l2 = damping.lambda2;
        let trace: f64 = (0..k).map(|i| self.gram[i][i]).sum();
        if l2 <= 3.0 * t2 / 16.0 {
            let root = (t2 * t2 - 4.0 * l2 * t2).sqrt();
            let a = 0.5 * (t2 + root);
            let b = l2 * t2 / a;
            self.split = Some((-b / root, a / root));
            (trace + b) <= MAX_GRAM_CONDITION * (s2 + b)
                && self.damped.factor(&self.gram, k, a)
                && self.damped_b.factor(&self.gram, k, b)
        } else {
            self.split = None;
            let g = &self.gram;
            let sym = |i: usize, j: usize| if j <= i { g[i][j] } else { g[j][i] };
            let mut quad = [[0.0; MAX_TASK]; MAX_TASK];
            for i in 0..k {
                for j in 0..=i {
                    let gg: f64 = (0..k).map(|p| sym(i, p) * sym(p, j)).sum();
                    quad[i][j] = gg + t2 * g[i][j] + if i == j { l2 * t2 } else { 0.0 };
                }
            }
            let floor = s2 * s2 + t2 * s2 + l2 * t2;
            (trace * trace + t2 * trace + l2 * t2) <= MAX_GRAM_CONDITION * floor
                && self.damped.factor(&quad, k, 0.0)
        }
    }

    /// The Gram matrix `JJᵀ` (m ≤ n) or `JᵀJ`, lower triangle.
    fn gram(&mut self, jac: &[f64]) {
        let (m, n, k) = (self.m, self.n, self.k);
        match (self.rows, n) {
            (true, 6) => gram_rows::<6>(jac, m, &mut self.gram),
            (true, 7) => gram_rows::<7>(jac, m, &mut self.gram),
            _ => {
                for i in 0..k {
                    for j in 0..=i {
                        self.gram[i][j] = if self.rows {
                            let (a, b) = (&jac[i * n..i * n + n], &jac[j * n..j * n + n]);
                            a.iter().zip(b).map(|(x, y)| x * y).sum()
                        } else {
                            (0..m).map(|r| jac[r * n + i] * jac[r * n + j]).sum()
                        };
                    }
                }
            }
        }
    }

    /// One-sided Jacobi SVD of `J` (rows when m ≤ n, columns otherwise) and the damped gains.
    fn svd(&mut self, jac: &[f64]) {
        let (m, n, k) = (self.m, self.n, self.k);
        let len = if self.rows { n } else { m };
        self.len = len;
        let a = &mut self.vecs[..k * len];
        // The vectors: rows of J (m ≤ n) or its columns.
        let entry = |i: usize, c: usize| {
            if self.rows {
                jac[i * n + c]
            } else {
                jac[c * n + i]
            }
        };
        let w = &mut self.rot[..k * k];
        if self.warm_start && self.warm == Some((k, len, self.rows)) {
            // Warm start from the last rotation: J changes little between Newton iterations, so
            // W_last·J is nearly orthogonal already.
            for i in 0..k {
                for c in 0..len {
                    a[i * len + c] = (0..k).map(|p| w[i * k + p] * entry(p, c)).sum();
                }
            }
        } else {
            for i in 0..k {
                for c in 0..len {
                    a[i * len + c] = entry(i, c);
                }
                for j in 0..k {
                    w[i * k + j] = if i == j { 1.0 } else { 0.0 };
                }
            }
        }
        jacobi(a, k, len, w);
        self.warm = Some((k, len, self.rows));
        let mut sigma_max: f64 = 0.0;
        for i in 0..k {
            let row = &a[i * len..i * len + len];
            let s = row.iter().map(|x| x * x).sum::<f64>().sqrt();
            self.sigma[i] = s;
            sigma_max = sigma_max.max(s);
        }
        self.rank_tol = sigma_max * f64::EPSILON * (m.max(n) as f64) * 4.0;
        for i in 0..k {
            let s = self.sigma[i];
            self.coef[i] = if s > self.rank_tol {
                self.damping.coefficient(s * s)
            } else {
                0.0
            };
        }
        self.svd_valid = true;
    }

    /// The damped pseudo-inverse step `Δq = J⁺ e` (n) of the factorised `jac`.
    pub(crate) fn apply(&mut self, jac: &[f64], e: &[f64], step: &mut [f64]) {
        let (m, n, k) = (self.m, self.n, self.k);
        let step = &mut step[..n];
        step.fill(0.0);
        let damped = match self.method {
            Method::Cholesky => false,
            Method::DampedCholesky => true,
            Method::Svd => {
                self.apply_svd(e, step);
                return;
            }
        };
        // x = e (rows) or Jᵀe (columns).
        let mut x = [0.0; MAX_TASK];
        if self.rows {
            x[..m].copy_from_slice(&e[..m]);
        } else {
            for (c, xc) in x.iter_mut().enumerate().take(k) {
                *xc = (0..m).map(|r| jac[r * n + c] * e[r]).sum();
            }
        }
        let mut y = [0.0; MAX_TASK];
        if !damped {
            self.undamped.solve(&x, &mut y);
        } else if let Some((alpha, beta)) = self.split {
            // y = α (G + aI)⁻¹ x + β (G + bI)⁻¹ x.
            let mut yb = [0.0; MAX_TASK];
            self.damped.solve(&x, &mut y);
            self.damped_b.solve(&x, &mut yb);
            for (v, w) in y.iter_mut().zip(yb) {
                *v = alpha * *v + beta * w;
            }
        } else {
            // y = (G² + σ₀²G + λ²σ₀²I)⁻¹ (G + σ₀²I) x.
            let t2 = self.damping.threshold * self.damping.threshold;
            let g = &self.gram;
            let mut gx = [0.0; MAX_TASK];
            for (i, v) in gx.iter_mut().enumerate().take(k) {
                let row: f64 = (0..k)
                    .map(|j| if j <= i { g[i][j] } else { g[j][i] } * x[j])
                    .sum();
                *v = row + t2 * x[i];
            }
            self.damped.solve(&gx, &mut y);
        }
        if self.rows {
            // Δq = Jᵀ y.
            for r in 0..m {
                let row = &jac[r * n..r * n + n];
                for (s, &j) in step.iter_mut().zip(row) {
                    *s += j * y[r];
                }
            }
        } else {
            step.copy_from_slice(&y[..n]);
        }
    }

    /// [`apply`](Self::apply) with the SVD.
    fn apply_svd(&self, e: &[f64], step: &mut [f64]) {
        let (m, n, k) = (self.m, self.n, self.k);
        if self.rows {
            // Δq = Σ coefᵢ (uᵢ·e) σᵢvᵢ, uᵢ = row i of W.
            for i in 0..k {
                let ue: f64 = (0..m).map(|r| self.rot[i * k + r] * e[r]).sum();
                let f = self.coef[i] * ue;
                if f != 0.0 {
                    let v = &self.vecs[i * n..i * n + n];
                    for (s, &x) in step.iter_mut().zip(v) {
                        *s += f * x;
                    }
                }
            }
        } else {
            // Δq = Σ coefᵢ (σᵢuᵢ·e) vᵢ, vᵢ = row i of W.
            for i in 0..k {
                let ue: f64 = (0..m).map(|r| self.vecs[i * m + r] * e[r]).sum();
                let f = self.coef[i] * ue;
                for (c, s) in step.iter_mut().enumerate() {
                    *s += f * self.rot[i * k + c];
                }
            }
        }
    }

    /// The null-space projection `(I − J⁺J) z` (n) of the factorised `jac`, with the exact
    /// (undamped) projector: by the Cholesky factor of `G` when it is usable, else by the SVD.
    pub(crate) fn project_null(&mut self, jac: &[f64], z: &[f64], out: &mut [f64]) {
        let (m, n, k) = (self.m, self.n, self.k);
        let out = &mut out[..n];
        if self.full_rank() {
            if !self.rows {
                // Full column rank: the null space is {0}.
                out.fill(0.0);
                return;
            }
            // z − Jᵀ G⁻¹ J z.
            let mut jz = [0.0; MAX_TASK];
            for (r, v) in jz.iter_mut().enumerate().take(m) {
                let row = &jac[r * n..r * n + n];
                *v = row.iter().zip(z).map(|(a, b)| a * b).sum();
            }
            let mut y = [0.0; MAX_TASK];
            self.undamped.solve(&jz, &mut y);
            out.copy_from_slice(&z[..n]);
            for r in 0..m {
                let row = &jac[r * n..r * n + n];
                for (o, &j) in out.iter_mut().zip(row) {
                    *o -= j * y[r];
                }
            }
            return;
        }
        if !self.svd_valid {
            self.svd(jac);
        }
        if self.rows {
            // z − Σ_{σᵢ > tol} vᵢ vᵢᵀ z, with σᵢvᵢ stored.
            out.copy_from_slice(&z[..n]);
            for i in 0..k {
                let s = self.sigma[i];
                if s > self.rank_tol {
                    let v = &self.vecs[i * n..i * n + n];
                    let f = v.iter().zip(z).map(|(a, b)| a * b).sum::<f64>() / (s * s);
                    for (o, &x) in out.iter_mut().zip(v) {
                        *o -= f * x;
                    }
                }
            }
        } else {
            // Σ_{σᵢ ≤ tol} vᵢ vᵢᵀ z, vᵢ = row i of W.
            out.fill(0.0);
            for i in 0..k {
                if self.sigma[i] <= self.rank_tol {
                    let v = &self.rot[i * k..i * k + k];
                    let f: f64 = v.iter().zip(z).map(|(a, b)| a * b).sum();
                    for (o, &x) in out.iter_mut().zip(v) {
                        *o += f * x;
                    }
                }
            }
        }
    }
}

/// `JJᵀ` (lower triangle) of an `m×N` Jacobian, with the row length fixed so the dot products
/// unroll.
fn gram_rows<const N: usize>(jac: &[f64], m: usize, g: &mut [[f64; MAX_TASK]; MAX_TASK]) {
    let mut rows = [[0.0; N]; MAX_TASK];
    for (i, row) in rows.iter_mut().enumerate().take(m) {
        row.copy_from_slice(&jac[i * N..(i + 1) * N]);
    }
    for i in 0..m {
        for j in 0..=i {
            g[i][j] = rows[i].iter().zip(&rows[j]).map(|(a, b)| a * b).sum();
        }
    }
}

/// One-sided (Hestenes) Jacobi: rotate the `k` vectors of length `len` in `a` (row-major)
/// pairwise until they are mutually orthogonal, accumulating the rotations in `w` (k×k), so
/// that `a_final = g · a_initial` and `w_final = g · w_initial` with `g` orthogonal.
///
/// The common shapes (six rows of six or seven, three rows of three) run on fixed-size arrays,
/// which the compiler unrolls; the arithmetic is the same for every shape.
///
/// Hand-written rather than nalgebra's `SVD` (0.35, Golub–Kahan bidiagonalisation and
/// implicit-shift QR), which with singular vectors requested returns wrong decompositions of
/// some matrices, more often of rank-deficient ones (open upstream: dimforge/nalgebra#1172).
/// Over 6000 pseudo-random Jacobians per shape (full rank, one row or column repeated, one a
/// combination of others; test `jacobi_svd_reconstructs_full_rank_and_rank_deficient_jacobians`),
/// nalgebra's `U Σ Vᵀ` misses `J` by more than 1e-12 for 6 (6×6), 13 (6×7), 31 (3×3) up to
/// 246 (3×7) of them, by as much as 0.46; this one stays within 3.7e-15 on all of them. It is
/// also less work: the UR5 solve with every step by the SVD (`generated_svd_only`) counts
/// 79,600 instructions with this one (warm-started) and 97,500 with nalgebra's (+23 %).
fn jacobi(a: &mut [f64], k: usize, len: usize, w: &mut [f64]) {
    match (k, len) {
        (6, 6) => jacobi_fixed::<6, 6>(a, w),
        (6, 7) => jacobi_fixed::<6, 7>(a, w),
        (3, 3) => jacobi_fixed::<3, 3>(a, w),
        _ => jacobi_any(a, k, len, w),
    }
}

/// [`jacobi`] on `K` vectors of length `L` copied into fixed-size arrays.
fn jacobi_fixed<const K: usize, const L: usize>(a: &mut [f64], w: &mut [f64]) {
    let mut fa = [[0.0; L]; K];
    let mut fw = [[0.0; K]; K];
    for i in 0..K {
        fa[i].copy_from_slice(&a[i * L..(i + 1) * L]);
        fw[i].copy_from_slice(&w[i * K..(i + 1) * K]);
    }
    let tol = tolerance(L);
    let total: f64 = fa.iter().flatten().map(|x| x * x).sum();
    let floor = total * (tol * tol);
    for _sweep in 0..MAX_SWEEPS {
        let mut rotated = false;
        for p in 0..K {
            for q in p + 1..K {
                let (head, tail) = fa.split_at_mut(q);
                let (x, y) = (&mut head[p], &mut tail[0]);
                let Some((cs, sn)) = rotation(x, y, tol, floor) else {
                    continue;
                };
                rotated = true;
                rotate(x, y, cs, sn);
                let (head, tail) = fw.split_at_mut(q);
                rotate(&mut head[p], &mut tail[0], cs, sn);
            }
        }
        if !rotated {
            break;
        }
    }
    for i in 0..K {
        a[i * L..(i + 1) * L].copy_from_slice(&fa[i]);
        w[i * K..(i + 1) * K].copy_from_slice(&fw[i]);
    }
}

/// [`jacobi`] on slices of any shape.
fn jacobi_any(a: &mut [f64], k: usize, len: usize, w: &mut [f64]) {
    let tol = tolerance(len);
    let total: f64 = a[..k * len].iter().map(|x| x * x).sum();
    let floor = total * (tol * tol);
    for _sweep in 0..MAX_SWEEPS {
        let mut rotated = false;
        for p in 0..k {
            for q in p + 1..k {
                let (head, tail) = a.split_at_mut(q * len);
                let (x, y) = (&mut head[p * len..p * len + len], &mut tail[..len]);
                let Some((cs, sn)) = rotation(x, y, tol, floor) else {
                    continue;
                };
                rotated = true;
                rotate(x, y, cs, sn);
                let (head, tail) = w.split_at_mut(q * k);
                rotate(&mut head[p * k..p * k + k], &mut tail[..k], cs, sn);
            }
        }
        if !rotated {
            break;
        }
    }
}

/// Orthogonality tolerance: a dot product of `len` terms is accurate to about len·ε.
fn tolerance(len: usize) -> f64 {
    len.max(1) as f64 * f64::EPSILON
}

/// The rotation `(cos, sin)` that makes `x` and `y` orthogonal, or `None` if they already are
/// (to `tol`), or one of them is below rounding of the whole matrix (`‖·‖² ≤ floor`: its dot
/// products are noise and rotating it would never meet `tol`).
#[inline(always)]
fn rotation(x: &[f64], y: &[f64], tol: f64, floor: f64) -> Option<(f64, f64)> {
    let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        alpha += a * a;
        beta += b * b;
        gamma += a * b;
    }
    if alpha <= floor || beta <= floor || gamma.abs() <= tol * (alpha * beta).sqrt() {
        return None;
    }
    // The smaller root t of t² + 2ζt − 1 = 0.
    let zeta = (beta - alpha) / (2.0 * gamma);
    let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
    let cs = 1.0 / (1.0 + t * t).sqrt();
    Some((cs, cs * t))
}

/// `(x, y) ← (c·x − s·y, s·x + c·y)`.
#[inline(always)]
fn rotate(x: &mut [f64], y: &mut [f64], cs: f64, sn: f64) {
    for (a, b) in x.iter_mut().zip(y.iter_mut()) {
        let (u, v) = (*a, *b);
        *a = cs * u - sn * v;
        *b = sn * u + cs * v;
    }
}

/// All right singular vectors of an m×n Jacobian (null-space directions included), from the
/// Jacobi SVD of its columns; scratch allocated once for `n` joints.
#[derive(Debug, Clone)]
pub(crate) struct RightSingular {
    n: usize,
    /// Rotated columns `σᵢuᵢᵀ` (n vectors of length m).
    vecs: Vec<f64>,
    /// `V` by rows (n×n): row i is `vᵢ`.
    rot: Vec<f64>,
    sigma: Vec<f64>,
    /// Indices by increasing singular value.
    order: Vec<usize>,
}

impl RightSingular {
    /// Scratch for Jacobians of up to 6 rows and `n` columns.
    pub(crate) fn new(n: usize) -> RightSingular {
        RightSingular {
            n,
            vecs: vec![0.0; MAX_TASK * n],
            rot: vec![0.0; n * n],
            sigma: vec![0.0; n],
            order: (0..n).collect(),
        }
    }

    /// Decompose the m×n `jac` (row-major).
    pub(crate) fn compute(&mut self, jac: &[f64], m: usize) {
        let n = self.n;
        let a = &mut self.vecs[..n * m];
        for i in 0..n {
            for r in 0..m {
                a[i * m + r] = jac[r * n + i];
            }
            for j in 0..n {
                self.rot[i * n + j] = if i == j { 1.0 } else { 0.0 };
            }
        }
        jacobi(a, n, m, &mut self.rot);
        for i in 0..n {
            self.sigma[i] = a[i * m..i * m + m]
                .iter()
                .map(|x| x * x)
                .sum::<f64>()
                .sqrt();
        }
        let sigma = &self.sigma;
        self.order.iter_mut().enumerate().for_each(|(i, o)| *o = i);
        self.order
            .sort_unstable_by(|&a, &b| sigma[a].total_cmp(&sigma[b]).then(a.cmp(&b)));
    }

    /// The `rank`-th smallest singular value and its unit right singular vector.
    pub(crate) fn smallest(&self, rank: usize) -> (f64, &[f64]) {
        let i = self.order[rank];
        (self.sigma[i], &self.rot[i * self.n..(i + 1) * self.n])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic pseudo-random matrix entries in [-1, 1).
    fn entries(seed: u64, len: usize) -> Vec<f64> {
        let mut s = seed | 1;
        (0..len)
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    fn matvec(jac: &[f64], m: usize, n: usize, x: &[f64]) -> Vec<f64> {
        (0..m)
            .map(|r| (0..n).map(|c| jac[r * n + c] * x[c]).sum())
            .collect()
    }

    fn run(jac: &[f64], m: usize, n: usize, e: &[f64], z: &[f64], damping: Damping) -> Run {
        let mut pinv = PseudoInverse::new(n);
        pinv.factor(jac, m, n, damping);
        let mut step = vec![0.0; n];
        let mut null = vec![0.0; n];
        pinv.apply(jac, e, &mut step);
        pinv.project_null(jac, z, &mut null);
        Run {
            method: pinv.method(),
            step,
            null,
        }
    }

    struct Run {
        method: Method,
        step: Vec<f64>,
        null: Vec<f64>,
    }

    fn assert_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= tol, "{what}: {a:?} vs {b:?}");
        }
    }

    #[test]
    fn cholesky_and_svd_give_the_same_step() {
        for (m, n) in [(6, 6), (6, 7), (3, 3), (3, 2), (3, 7), (6, 4), (6, 9)] {
            for seed in 1..20u64 {
                let mut jac = entries(seed * 31 + n as u64, m * n);
                // Some near-singular ones (two rows, or columns, nearly parallel): the damped path.
                let near_singular = seed % 4 == 0;
                if near_singular {
                    for c in 0..n {
                        jac[c] = jac[n + c] + 1e-3 * jac[2 * n + c];
                    }
                }
                let e = entries(seed * 7 + 3, m);
                let z = entries(seed * 11 + 5, n);
                for (threshold, lambda2) in [(0.0, 0.0), (0.05, 1e-2), (10.0, 0.3)] {
                    let damping = Damping {
                        threshold,
                        lambda2,
                        always_svd: false,
                    };
                    let fast = run(&jac, m, n, &e, &z, damping);
                    let svd = run(
                        &jac,
                        m,
                        n,
                        &e,
                        &z,
                        Damping {
                            always_svd: true,
                            ..damping
                        },
                    );
                    assert_eq!(svd.method, Method::Svd);
                    let what = format!("{m}x{n} seed {seed} {threshold} ({:?})", fast.method);
                    assert_close(&fast.step, &svd.step, 1e-8, &what);
                    assert_close(&fast.null, &svd.null, 1e-8, &what);
                    if threshold == 0.0 && m <= n && !near_singular {
                        // Full row rank, undamped: J Δq = e and J (null) = 0.
                        assert_close(&matvec(&jac, m, n, &svd.step), &e, 1e-8, &what);
                        assert_close(&matvec(&jac, m, n, &svd.null), &vec![0.0; m], 1e-8, &what);
                    }
                }
            }
        }
    }

    #[test]
    fn rank_deficient_jacobians_by_the_svd() {
        // Two equal rows (m ≤ n) or columns (m > n): the Gram matrix is singular, so the
        // undamped step and the null-space projection come from the SVD.
        for (m, n) in [(6, 6), (6, 7), (3, 3), (3, 7), (6, 9), (3, 2), (6, 4)] {
            for seed in 1..6u64 {
                let mut jac = entries(seed * 17 + n as u64, m * n);
                if m <= n {
                    let (row0, row1) = jac.split_at_mut(n);
                    row0.copy_from_slice(&row1[..n]);
                } else {
                    for r in 0..m {
                        jac[r * n] = jac[r * n + 1];
                    }
                }
                let e = entries(seed * 7 + 3, m);
                let z = entries(seed * 11 + 5, n);
                let what = format!("{m}x{n} seed {seed}");
                let exact = Damping {
                    threshold: 0.0,
                    lambda2: 0.0,
                    always_svd: false,
                };
                let svd = run(&jac, m, n, &e, &z, exact);
                assert_eq!(svd.method, Method::Svd, "{what}");
                // The null projection: J·null = 0, and z − null is orthogonal to it.
                assert_close(&matvec(&jac, m, n, &svd.null), &vec![0.0; m], 1e-12, &what);
                let rest: f64 = z.iter().zip(&svd.null).map(|(a, b)| (a - b) * b).sum();
                assert!(rest.abs() < 1e-12, "{what}: {rest}");
                if m <= n {
                    // Same as the full-rank Jacobian without the repeated row, by Cholesky (e
                    // split evenly between the two equal rows).
                    let mut e_reduced = e[1..].to_vec();
                    e_reduced[0] = 0.5 * (e[0] + e[1]);
                    let reduced = run(&jac[n..], m - 1, n, &e_reduced, &z, exact);
                    assert_eq!(reduced.method, Method::Cholesky, "{what}");
                    assert_close(&svd.null, &reduced.null, 1e-10, &what);
                    // The minimum-norm least-squares step.
                    assert_close(&svd.step, &reduced.step, 1e-10, &what);
                } else {
                    // The null space is spanned by e₀ − e₁.
                    let d = 0.5 * (z[0] - z[1]);
                    let mut want = vec![0.0; n];
                    want[0] = d;
                    want[1] = -d;
                    assert_close(&svd.null, &want, 1e-12, &what);
                }
                // Damped: Cholesky of the shifted Gram matrices and the SVD agree.
                let damped = Damping {
                    threshold: 0.05,
                    lambda2: 1e-2,
                    always_svd: false,
                };
                let fast = run(&jac, m, n, &e, &z, damped);
                let svd = run(
                    &jac,
                    m,
                    n,
                    &e,
                    &z,
                    Damping {
                        always_svd: true,
                        ..damped
                    },
                );
                assert_eq!(fast.method, Method::DampedCholesky, "{what}");
                assert_close(&fast.step, &svd.step, 1e-8, &what);
            }
        }
    }

    #[test]
    fn singular_jacobians_get_bounded_damped_steps() {
        // Rank-1 2×2 Jacobian plus a tiny perturbation: the damped step stays bounded.
        for eps in [0.0, 1e-12, 1e-6, 1e-3] {
            let jac = [1.0, 1.0, 1.0, 1.0 + eps];
            let damping = Damping {
                threshold: 1e-2,
                lambda2: 1e-2,
                always_svd: false,
            };
            let r = run(&jac, 2, 2, &[1.0, -1.0], &[0.0, 0.0], damping);
            let norm = (r.step[0] * r.step[0] + r.step[1] * r.step[1]).sqrt();
            // Every gain σ/(σ² + λ_u²) ≤ 1/(2 λ_u), λ_u ≥ λ·(1 − …) ≈ 0.1.
            assert!(norm < 6.0, "eps {eps}: step {:?} by {:?}", r.step, r.method);
        }
    }

    #[test]
    fn right_singular_vectors_span_the_null_space() {
        let (m, n) = (6, 7);
        let jac = entries(99, m * n);
        let mut rs = RightSingular::new(n);
        rs.compute(&jac, m);
        let (sigma, v) = rs.smallest(0);
        assert!(sigma < 1e-12, "{sigma}");
        let jv = matvec(&jac, m, n, v);
        assert_close(&jv, &[0.0; 6], 1e-12, "J v_null");
        let norm: f64 = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-12);
    }

    #[test]
    fn right_singular_vectors_of_every_shape() {
        // Fixed-size path (padded up to 12×7) and DMatrix path (n > 7); full rank and with two
        // equal columns.
        for (m, n) in [
            (6, 6),
            (6, 7),
            (3, 3),
            (3, 2),
            (3, 7),
            (6, 4),
            (2, 2),
            (6, 9),
            (3, 8),
        ] {
            for seed in 1..7u64 {
                let mut jac = entries(seed * 13 + n as u64, m * n);
                let duplicate = seed % 2 == 0;
                if duplicate {
                    for r in 0..m {
                        jac[r * n] = jac[r * n + 1];
                    }
                }
                let rank = m.min(n - usize::from(duplicate));
                let mut rs = RightSingular::new(n);
                rs.compute(&jac, m);
                let what = format!("{m}x{n} seed {seed}");
                let mut previous = 0.0;
                for i in 0..n {
                    let (sigma, v) = rs.smallest(i);
                    assert!(sigma >= previous, "{what}: not ascending");
                    previous = sigma;
                    if i < n - rank {
                        assert!(sigma < 1e-12, "{what}: σ{i} = {sigma} should be zero");
                    } else {
                        assert!(sigma > 1e-3, "{what}: σ{i} = {sigma}");
                    }
                    // ‖J v‖ = σ, and the vectors are orthonormal.
                    let jv = matvec(&jac, m, n, v);
                    let norm = jv.iter().map(|x| x * x).sum::<f64>().sqrt();
                    assert!(
                        (norm - sigma).abs() < 1e-12,
                        "{what}: ‖Jv{i}‖ {norm} vs {sigma}"
                    );
                    for j in 0..=i {
                        let dot: f64 = v.iter().zip(rs.smallest(j).1).map(|(a, b)| a * b).sum();
                        let want = if i == j { 1.0 } else { 0.0 };
                        assert!((dot - want).abs() < 1e-12, "{what}: v{i}·v{j} = {dot}");
                    }
                }
            }
        }
    }

    /// Largest entry of `U Σ Vᵀ − J` of the Jacobi SVD of `jac` (the `rows` case: `W·J =
    /// vecs`, so `J = Wᵀ·vecs`; the columns case the same with `Jᵀ`).
    fn jacobi_reconstruction_error(jac: &[f64], m: usize, n: usize) -> f64 {
        let mut pinv = PseudoInverse::new(n);
        let damping = Damping {
            threshold: 0.0,
            lambda2: 0.0,
            always_svd: true,
        };
        pinv.factor(jac, m, n, damping);
        let (k, len) = (pinv.k, pinv.len);
        let mut worst = 0.0f64;
        for i in 0..k {
            for c in 0..len {
                let a: f64 = (0..k)
                    .map(|p| pinv.rot[p * k + i] * pinv.vecs[p * len + c])
                    .sum();
                let want = if pinv.rows {
                    jac[i * n + c]
                } else {
                    jac[c * n + i]
                };
                worst = worst.max((a - want).abs());
            }
        }
        worst
    }

    /// Largest entry of `U Σ Vᵀ − J` of nalgebra's SVD of `jac`.
    fn nalgebra_reconstruction_error(jac: &[f64], m: usize, n: usize) -> f64 {
        let a = nalgebra::DMatrix::from_row_slice(m, n, jac);
        let svd = nalgebra::SVD::new(a.clone(), true, true);
        match (svd.u, svd.v_t) {
            (Some(u), Some(v_t)) => {
                let sigma = nalgebra::DMatrix::from_diagonal(&svd.singular_values);
                (u * sigma * v_t - a).abs().max()
            }
            _ => f64::INFINITY,
        }
    }

    /// The SVD fallback is there for (nearly) rank-deficient Jacobians. Over 2000 pseudo-random
    /// Jacobians per shape, full rank, with one row (or column) repeated, and with one a
    /// combination of two others, the Jacobi SVD reconstructs every one to 1e-14. For the
    /// record it also counts how many nalgebra's SVD (0.35, `SVD::new`) misses by more than
    /// 1e-12 (dimforge/nalgebra#1172): run with `--nocapture`.
    #[test]
    fn jacobi_svd_reconstructs_full_rank_and_rank_deficient_jacobians() {
        let trials = 2000u64;
        for (m, n) in [
            (6, 6),
            (6, 7),
            (3, 3),
            (3, 7),
            (6, 9),
            (3, 2),
            (6, 4),
            (3, 6),
        ] {
            let (mut ours, mut missed, mut theirs) = (0.0f64, 0, 0.0f64);
            for seed in 0..trials {
                let full = entries(seed * 7919 + 13, m * n);
                let (mut repeated, mut combined) = (full.clone(), full.clone());
                if m <= n {
                    for c in 0..n {
                        repeated[c] = full[n + c];
                        combined[c] = 0.5 * full[n + c] - 0.25 * full[2 * n + c];
                    }
                } else {
                    for r in 0..m {
                        repeated[r * n] = full[r * n + 1];
                        combined[r * n] = 0.5 * full[r * n + 1];
                    }
                }
                for jac in [&full, &repeated, &combined] {
                    ours = ours.max(jacobi_reconstruction_error(jac, m, n));
                    let e = nalgebra_reconstruction_error(jac, m, n);
                    theirs = theirs.max(e);
                    missed += usize::from(e > 1e-12);
                }
            }
            eprintln!(
                "{m}x{n}: {} Jacobians, Jacobi SVD off by at most {ours:.1e}; nalgebra's SVD off \
                 by more than 1e-12 for {missed}, at most {theirs:.1e}",
                3 * trials
            );
            assert!(ours < 1e-14, "{m}x{n}: {ours}");
        }
    }
}
