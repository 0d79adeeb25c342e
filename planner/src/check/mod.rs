//! The independent checker: limits, consistency and continuity of a sampled trajectory, from the
//! samples alone.
//!
//! The checker knows nothing of the planner or of the robot's kinematics; it sees only the rows
//! of a [`SampleTable`] (the CSV of SPEC.md §4: `t, q.., qd.., qdd.., qddd.., x, y, z[, roll,
//! pitch, yaw]`) and the [`Limits`]. It reads the rows once, in order, through a window of the
//! last four: a [`Checker`] is fed one row at a time, and [`check`] feeds it every row of a
//! table, so both give the same report. Every bound below is therefore built from the one
//! stencil it judges — its own intervals, its own values, the limits — and never from a maximum
//! over the table, which a wrong value could raise. The steps, for every row:
//!
//! 1. **Layout**: limits for as many joints as the table has (and, if Cartesian limits list one
//!    value per axis, for as many task axes); each row as wide as the header.
//! 2. **Finite numbers and increasing time**. A row with a non-finite number, or a time not after
//!    the previous row's, is a violation and ends the *run* of rows the stencils difference; the
//!    next good row starts a new run.
//! 3. **Density** ([`ViolationKind::TooSparse`], a structural violation): a table of fewer than
//!    [`MIN_SAMPLES`] = 4 samples is refused (the task jerk is a third difference: four
//!    positions). So is every interval longer than [`RAMP_FRACTION`] = ¼ of the shortest
//!    acceleration ramp `amax / jmax` of any joint or checked task quantity with both limits —
//!    the time its jerk limit needs to take the acceleration from zero to its limit: between
//!    samples further apart a whole jerk phase of that ramp could come and go unseen by every
//!    bound below. The message names the interval, its time, its length and the longest allowed.
//! 4. **Joint limits**: `|qd|`, `|qdd|`, `|qddd|` of every sample over the joint's limit (its
//!    *ratio*; the columns are the motion's own derivatives, so no allowance); positions inside
//!    the joint range (to `ratio_tolerance · max(|lo|, |hi|, 1)`).
//! 5. **Continuity** of the acceleration on every interval: `|qdd₁ − qdd₀| ≤ J·h`.
//! 6. **Consistency** of the four joint columns on every interval (below).
//! 7. **Cartesian limits**: task velocity, acceleration and jerk by divided differences of the
//!    task positions (below).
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
//! `S₂` finds a position error of one sample above about `(√3/54)·J·h³` (`2·10⁻¹⁰` rad for
//! `J = 50` at 2 kHz).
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
//! bounds find a velocity error of one sample down to about `tol·J·h²/4` (`3·10⁻¹²` rad/s for
//! `J = 50` at 2 kHz).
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
//!   widened by `tol·B` of its level. This also absorbs absolute noise far below the jerk's own
//!   effect, such as a joint velocity from inverse kinematics where the joint is at rest.
//! * **Rounding** of the values and of the checker's own arithmetic: `64ε` times the sum of the
//!   magnitudes of the residual's terms, each value's magnitude taken as the larger of `|value|`
//!   and its column's limit (the range's larger bound for `q`, the velocity, acceleration, jerk
//!   limit for the derivatives): `64ε·(m(q₀) + m(q₁) + h(m(qd₀) + m(qd₁))/2 +
//!   h²(m(qdd₀) + m(qdd₁))/12)` for `S₂`, and likewise for the others. A producer computes values
//!   of that size, and e.g. an inverse-kinematics solution is off by about `ε` times them even
//!   where the value itself passes through zero. The interval `h = t₁ − t₀` is exact (Sterbenz)
//!   for `t₁ ≤ 2t₀` and off by at most `ε/2` relative otherwise, which this covers.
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
//! # Cartesian quantities
//!
//! The table holds task positions only, so velocity, acceleration and jerk are divided
//! differences on each stencil: velocity `(x₁ − x₀)/h` at interval midpoints, acceleration
//! `2·x[t₀, t₁, t₂]` at the middle sample, jerk `6·x[t₀, t₁, t₂, t₃]` at the midpoint of the
//! middle interval (orientation columns `roll`, `pitch`, `yaw` unwrapped first). `p!·x[t₀…tₚ]` is
//! the B-spline average `∫ B(s) x⁽ᵖ⁾(s) ds` (`B ≥ 0`, `∫ B = 1`) of the true derivative over the
//! stencil, for any spacing, so it never exceeds the true maximum there: a ratio above 1 is a
//! real violation up to rounding. To keep rounding from raising a ratio, the magnitude is
//! lowered by the stencil's own error bound before dividing by the limit. Each position is taken
//! to be off by `ρᵢ = 32ε·sᵢ + 2v̂·2ε|tᵢ|`: `sᵢ` is the largest distance of the tool point from
//! the origin, `‖(x, y, z)‖`, seen up to row `i`, for `x, y, z` (forward kinematics and
//! inverse-kinematics residuals are errors of the tool point, whatever one coordinate's size, and
//! a tool arriving at the origin still carries the rounding of the coordinates it came from),
//! `max(|θ|, π)` likewise for an angle, `|x|` likewise otherwise; `v̂` is the stencil's largest secant, doubled to bound the velocity at its samples,
//! times the time error. The error is propagated through the stencil's own differences:
//! `e_v = (ρ₀ + ρ₁)/h + ε|v|`, `e_a = 2(e_v + e_v')/(t₂ − t₀) + 2ε|a|`,
//! `e_j = 3(e_a + e_a')/(t₃ − t₀) + 2ε|j|` (`8ρ/h³` for even spacing), so a short interval raises
//! the allowance of the stencils that contain it and of no other. With `norm`, the first axis's
//! limits bound the Euclidean norm of the translational part (the first three task columns), its
//! allowance the norm of the three components' allowances; further axes are checked per
//! component.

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
pub use structure::{MIN_SAMPLES, RAMP_FRACTION};

use crate::io::csv::SampleTable;
use crate::limits::Limits;

/// Tolerances of the checker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckOptions {
    /// A ratio counts as a violation above `1 + ratio_tolerance` (default `1e-9`).
    pub ratio_tolerance: f64,
    /// Relative widening of the consistency and continuity bounds; the sampled-jerk bounds are
    /// widened by this fraction of the jerk-limited bound of their level (default `1e-6`).
    pub tolerance: f64,
    /// Check the derivative columns against differences of the position columns (default on).
    pub consistency: bool,
}

impl Default for CheckOptions {
    fn default() -> CheckOptions {
        CheckOptions {
            ratio_tolerance: 1e-9,
            tolerance: 1e-6,
            consistency: true,
        }
    }
}

/// Check `table` against `limits` (see the module documentation for what and how): a
/// [`Checker`] fed every row of the table.
pub fn check(table: &SampleTable, limits: &Limits, options: &CheckOptions) -> CheckReport {
    let names: Vec<&str> = table.header()[table.task_col(0)..]
        .iter()
        .map(String::as_str)
        .collect();
    let mut checker = Checker::new(table.dof(), &names, limits, options);
    for k in 0..table.len() {
        checker.push(table.row(k));
    }
    checker.finish()
}
