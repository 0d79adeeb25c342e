//! The independent checker: limits, consistency and continuity of a sampled trajectory, from the
//! samples and the robot's kinematics alone.
//!
//! The checker knows nothing of the planner; it sees only the rows of a [`SampleTable`] (the
//! CSV of SPEC.md §4: `t, q.., qd.., qdd.., qddd..[, x, y, z[, roll, pitch, yaw]]`), the
//! robot's [`Kinematics`] and the [`Limits`]. It reads the rows once, in order, through a window
//! of the last four: a [`Checker`] is fed one row at a time (or a block of rows, whose task
//! quantities are evaluated on every core), and [`check`] feeds it every row of a table, so
//! both give the same report. Every bound below is built from the one stencil it judges — its
//! own intervals, its own values, the limits — and never from a maximum over the table, which a
//! wrong value could raise. The steps, for every row:
//!
//! 1. **Layout**: limits for as many joints as the table has (and, if Cartesian limits list one
//!    value per axis, for as many task axes as the robot has; with `norm = true`, one value for
//!    `x, y, z`); task columns that are none, or the first of the robot's task coordinates in
//!    order; each row as wide as the header.
//! 2. **Finite numbers and increasing time**. A row with a non-finite number, or a time not after
//!    the previous row's, is a violation and ends the *run* of rows the stencils difference; the
//!    next good row starts a new run.
//! 3. **Density** ([`ViolationKind::TooSparse`], a structural violation): a table of fewer than
//!    [`MIN_SAMPLES`] = 4 samples is refused. So is every interval longer than
//!    [`RAMP_FRACTION`] = ¼ of the shortest acceleration ramp `amax / jmax` of any joint or
//!    checked task quantity with both limits ([`shortest_ramp`]) — the time its jerk limit
//!    needs to take the acceleration from zero to its limit: between samples further apart a
//!    whole jerk phase of that ramp could come and go unseen by every bound below. The message
//!    names the interval, its time, its length and the longest allowed; the planner refuses a
//!    `sample_rate` that would give such intervals before it plans.
//! 4. **Joint limits**: `|qd|`, `|qdd|`, `|qddd|` of every sample over the joint's limit (its
//!    *ratio*; the columns are the motion's own derivatives, so no allowance); positions inside
//!    the joint range (to `ratio_tolerance · max(|lo|, |hi|, 1)`).
//! 5. **Continuity** of the acceleration on every interval: `|qdd₁ − qdd₀| ≤ J·h`.
//! 6. **Consistency** of the four joint columns on every interval (below): the derivative
//!    columns are the derivatives of the positions, so the task quantities computed from them
//!    are the motion's.
//! 7. **Cartesian limits**: the task velocity, acceleration and jerk of every sample from its
//!    joint columns through the robot's kinematics ([`Kinematics::task_rates`]: the joints'
//!    Taylor coefficients carried through the forward kinematics, `ẋ = J q̇`,
//!    `ẍ = J q̈ + H(q̇, q̇)`, `x⃛ = J q⃛ + 3H(q̈, q̇) + T(q̇, q̇, q̇)` to rounding) — exact at any
//!    sample rate, so no allowance; per task axis, or with `norm` the Euclidean norm of the
//!    translational part against the first axis's limits (further axes per component). A rate
//!    that is not finite at a finite joint state (a pose task at pitch ±90°) is a non-finite
//!    violation of that axis.
//! 8. **Task columns**, where the table has them: each equal to the forward kinematics of the
//!    row's joint columns, to [`CheckOptions::task_tolerance`] plus `32ε` times the largest
//!    distance of the tool point from the origin seen so far (angles modulo 2π, scale π)
//!    ([`ViolationKind::TaskColumn`]). A table without them is checked all the same: the
//!    Cartesian limits never rest on them.
//!
//! The report is [`CheckReport::feasible`] when no ratio exceeds `1 + ratio_tolerance` and
//! nothing else is violated.
//!
//! # Notation
//!
//! An interval runs from sample 0 to sample 1 (`t₀ < t₁`, `h = t₁ − t₀`); `q₀, qd₀, qdd₀, j₀` are
//! a joint's four columns at its start, `q₁ … j₁` at its end, `Δj = j₁ − j₀`. `J` is the joint's
//! jerk limit; a joint without one uses the largest `|qddd|` of the window (the interval's two
//! samples and their neighbours): it is taken to jerk no harder between samples than the nearby
//! samples show. `tol` is [`CheckOptions::tolerance`], `ε = 2⁻⁵²`.
//!
//! # Consistency
//!
//! On an interval the columns are tied to the jerk `j(s)` between the samples by Taylor's theorem
//! with integral remainder (`s` from `t₀`): `qdd₁ − qdd₀ = ∫ j`, `qd₁ − qd₀ − h·qdd₀ =
//! ∫ (h − s) j`, `q₁ − q₀ − h·qd₀ − h²qdd₀/2 = ∫ (h − s)²/2 · j`. Four residuals combine these so
//! that a constant jerk drops out of each exactly (a linear one out of all but `S₁`); written
//! with the changes `dj(σ)` of the jerk at the times `σ` of the interval (its steps, or `j'dσ`),
//! each is `∫ K(σ) dj(σ)` for a kernel `K`:
//!
//! * `S₂ = Δq − h(qd₀ + qd₁)/2 + h²(qdd₁ − qdd₀)/12`, `K₂(σ) = u(2u − h)(u − h)/12` with
//!   `u = h − σ` (a cubic with zeros at `0, h/2, h` and extremes `±(√3/216)·h³`);
//! * `S₁ = Δqd − h(qdd₀ + qdd₁)/2 = ∫ (h/2 − s) j(s) ds`;
//! * `T₁ = S₁ + h²(j₁ − j₀)/12`, `K₁(σ) = σ²/2 − hσ/2 + h²/12 ∈ [−h²/24, h²/12]`;
//! * `T₀ = Δqdd − h(j₀ + j₁)/2`, `K₀(σ) = h/2 − σ ∈ [−h/2, h/2]`.
//!
//! **Jerk-limited (sound) bounds.** For any jerk with `|j| ≤ J` on the interval:
//! `|S₂| = |∫ j K₂'| ≤ J·TV(K₂) = (√3/54)·J·h³` (by parts, `K₂(0) = K₂(h) = 0`),
//! `|S₁| ≤ J·∫|h/2 − s| = J·h²/4`, and `|Δqdd| ≤ J·h` (the continuity check). A bang-bang jerk
//! attains each, so they are sharp; they use no sampled jerk, so a wrong jerk column cannot widen
//! them. No motion whose jerk stays within `J` breaks them, whatever it does between the samples.
//! `S₂` finds a position error of one sample above about `(√3/54)·J·h³ + tol·V·h` (`7·10⁻¹⁰`
//! rad for `J = 50`, `V = 1` at 2 kHz; see *Allowances*).
//!
//! **Sampled-jerk (monotone) bounds.** A velocity error small against `J·h²/4` fits some jerk
//! pulse between the samples, so no jerk-limited bound can see it; the sampled jerk can. If the
//! jerk is *monotone* between two samples (constant, switching once, switching several times in
//! one sense, or smooth without an extremum), `dj` has one sign and totals `Δj`, so
//! `T₁ ∈ Δj·[−h²/24, h²/12]` and `T₀ ∈ Δj·[−h/2, h/2]` (the secant of `qdd` lies between `j₀` and
//! `j₁`). A smooth jerk with an extremum between the samples overshoots its end values by an
//! excursion `e`; its steps then total `|Δj| + 2e`, which widens each range by
//! `e·(max K − min K)`: `e·h²/8` for `T₁`, `e·h` for `T₀`. `e` is estimated from the sampled
//! jerk's curvature at the interval's ends: the deviation `d` of the jerk at a sample from the
//! line through its two neighbours (intervals `h₁`, `h₂`) gives `e = 2d·h²/(h₁h₂)`, eight times
//! the excursion of the parabola through the three samples. The model fails only for a jerk that
//! goes up and down within one interval (a jerk phase shorter than `h` between phases of the other
//! sense), so a sample is reported only when **both** intervals next to it break their
//! sampled-jerk bound: a lone short pulse is accepted (the sound bounds still hold it), and only
//! a sample whose two intervals both hold such a pulse can be reported falsely — in practice a
//! motion whose jerk phases are all shorter than a period: a rest-to-rest move of less than a
//! few `J·h³` (`J·h³ = 6·10⁻⁹` rad for `J = 50` at 2 kHz), a velocity change of less than a few
//! `J·h²` (`1.25·10⁻⁵` rad/s); sample such a motion faster. The first and last sample of a run
//! have one interval and are judged by the sound bounds alone. Where the jerk is constant, these
//! bounds find a velocity error of one sample down to about `tol·A·h` (`10⁻⁹` rad/s for
//! `A = 2` at 2 kHz).
//!
//! `S₂` is reported on the `qd` column, `S₁` and `T₁` on `qdd`, `T₀` on `qddd` (the derivative
//! column checked against the integral of the ones after it). A sample whose two intervals both
//! break the same bound is reported once, with the better of the two; an interval that breaks a
//! sound bound alone is reported at its last sample. The severity of a sound-bound violation is
//! mismatch / allowed; that of a sampled-jerk violation is its mismatch over the mismatch the
//! sound bound of its level allows (below 1: a jerk pulse between the samples could have made
//! it, the sampled jerk says none did).
//!
//! # Allowances
//!
//! Each bound is widened by what separates a right table from exact arithmetic, term by term:
//!
//! * **Relative tolerance**: a sound bound `B` becomes `B·(1 + tol)`; a sampled-jerk range is
//!   widened by `tol·B` of its level.
//! * **The producer's noise**, rate by rate: every residual may also be `tol` times the scale
//!   of the derivative it implies, per unit time — `tol·V·h` for the position residual `S₂`
//!   (a velocity mismatch of `tol·V`), `tol·A·h` for `S₁` and `T₁` (an acceleration mismatch of
//!   `tol·A`), and `tol·J·h` for `T₀` and the continuity, with `V`, `A`, `J` the larger of the
//!   column's limit and its values at the interval's ends. The Taylor bounds shrink as `h³` and
//!   `h²`; values from inverse kinematics carry an error of `κ(J)·ε` relative (1e-13 near a
//!   singular pose) whatever the rate, which at 100 kHz is above them. A mismatch of `tol` =
//!   1e-6 of a limit hides no violation of 0.1 %: a derivative column scaled by 0.999 is found
//!   at any rate (`tests/check.rs`).
//! * **Rounding** of the values and of the checker's own arithmetic: `64ε` times the sum of the
//!   magnitudes of the residual's terms, each value's magnitude taken as the larger of `|value|`
//!   and its column's limit (the range's larger bound for `q`, the velocity, acceleration, jerk
//!   limit for the derivatives): `64ε·(m(q₀) + m(q₁) + h(m(qd₀) + m(qd₁))/2 +
//!   h²(m(qdd₀) + m(qdd₁))/12)` for `S₂`, and likewise for the others. The interval
//!   `h = t₁ − t₀` is exact (Sterbenz) for `t₁ ≤ 2t₀` and off by at most `ε/2` relative
//!   otherwise, which this covers.
//! * **Time**: a value sampled at `t` is the motion at a time within `δ = 2ε|t|` of `t` (a
//!   producer evaluates a piece at `t − t_start`, and the start times it accumulated are rounded
//!   to a few units in the last place of `t`; the interval then has a relative error `δ/h`, far
//!   above `ε` on long motions). Each value moves by at most the next derivative times `δ`, so
//!   each residual by its coefficients times those: `δ₀(|qd₀| + h|qdd₀|/2 + h²|j₀|/12) + δ₁(…)`
//!   for `S₂`, `δ₀(|qdd₀| + h|j₀|/2) + δ₁(…)` for `S₁` and `T₁`, `δ₀|j₀| + δ₁|j₁|` for the
//!   continuity and `T₀`. A jerk switch within `δ` of a sample may be sampled on either side;
//!   moving a switch (of at most `2J`) by `δ` moves `T₁` by at most `J·h·δ` (`|K₁'| ≤ h/2`) and
//!   `T₀` by `2J·δ`, added with `δ = δ₀ + δ₁`.
//!

mod cartesian;
mod checker;
mod joint;
mod peak;
mod report;
mod rounding;
mod structure;
mod violations;
mod window;

pub use checker::Checker;
pub use report::{
    AxisReport, CheckReport, MaxRatio, Peak, PerQuantity, Violation, ViolationKind, WorstSamples,
};
pub use structure::{MIN_SAMPLES, RAMP_FRACTION, Ramp, shortest_ramp};

use crate::Kinematics;
use crate::io::csv::SampleTable;
use crate::limits::Limits;

/// Tolerances of the checker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckOptions {
    /// A ratio counts as a violation above `1 + ratio_tolerance` (default `1e-9`).
    pub ratio_tolerance: f64,
    /// Relative widening of the consistency and continuity bounds, and the mismatch between
    /// the columns accepted on every interval as a fraction of a limit: a residual whose
    /// mismatch per unit time is below `tolerance` times the limit of the derivative it
    /// implies (velocity for the position level, acceleration for the velocity level, jerk
    /// for the acceleration level) is accepted (default `1e-6`; see the module documentation).
    pub tolerance: f64,
    /// Largest difference between a task column and the forward kinematics of the joint
    /// columns, m or rad (default `1e-9`), besides the rounding of the numbers compared.
    pub task_tolerance: f64,
    /// Check the derivative columns against differences of the position columns (default on).
    pub consistency: bool,
}

impl Default for CheckOptions {
    fn default() -> CheckOptions {
        CheckOptions {
            ratio_tolerance: 1e-9,
            tolerance: 1e-6,
            task_tolerance: 1e-9,
            consistency: true,
        }
    }
}

/// Rows [`check`] hands the checker at a time.
const ROWS_PER_BLOCK: usize = 1 << 15;

/// The task columns of `table` (everything after the joint columns).
fn task_columns(table: &SampleTable) -> Vec<&str> {
    table.header()[table.task_col(0)..]
        .iter()
        .map(String::as_str)
        .collect()
}

/// Check `table` of `robot` against `limits` (see the module documentation for what and
/// how): a [`Checker`] fed every row of the table, block by block.
pub fn check<K: Kinematics + ?Sized>(
    table: &SampleTable,
    robot: &K,
    limits: &Limits,
    options: &CheckOptions,
) -> CheckReport {
    let names = task_columns(table);
    let mut checker = Checker::new(robot, &names, limits, options);
    let mut start = 0;
    while start < table.len() {
        let end = (start + ROWS_PER_BLOCK).min(table.len());
        checker.push_rows(table.rows(start..end));
        start = end;
    }
    checker.finish()
}

/// Check the joint columns of `table` against the joint limits of `limits`, without a robot
/// ([`Checker::joints_only`]: a table with task columns, or Cartesian limits, is a layout
/// violation).
pub fn check_joints(table: &SampleTable, limits: &Limits, options: &CheckOptions) -> CheckReport {
    let mut checker = Checker::joints_only(table.dof(), limits, options);
    for k in 0..table.len() {
        checker.push(table.row(k));
    }
    checker.finish()
}
