//! One joint: its peaks against its limits, its position range, and on every interval the
//! continuity of its acceleration and the consistency of its four columns (see the module
//! documentation for each bound).

use super::CheckOptions;
use super::peak::{PeakTracker, valid_limit};
use super::report::{AxisReport, ViolationKind};
use super::rounding::{jitter, rounding};
use super::violations::{Found, Violations};
use super::window::Window;
use crate::limits::JointLimits;
use crate::numeric::Num;

/// √3 / 54: the sound bound of the position residual is this times `J·h³`.
const POSITION_KERNEL: f64 = 0.032_075_014_954_979_22;

/// The three consistency levels, each reported on the derivative column it checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Level {
    /// `q` against `qd`, `qdd` (reported on `qd`).
    Position = 0,
    /// `qd` against `qdd`, `qddd` (reported on `qdd`).
    Velocity = 1,
    /// `qdd` against `qddd` (reported on `qddd`).
    Acceleration = 2,
}

/// A residual outside its allowed range on one interval.
#[derive(Debug, Clone, Copy)]
struct Miss {
    /// How far outside (for the sampled-jerk bounds: beyond the monotone-jerk range).
    value: f64,
    /// The allowance it exceeds.
    limit: f64,
    /// How bad (see [`super::report::Violation::severity`]).
    severity: f64,
    /// The residual itself.
    residual: f64,
}

/// What one interval gave at one level.
#[derive(Debug, Clone, Copy)]
struct Outcome {
    /// First sample of the interval and its time.
    a: (usize, f64),
    /// Last sample and its time.
    b: (usize, f64),
    /// The jerk bound used, rad/s³ (or m/s³).
    jerk: f64,
    /// Outside the jerk-limited (sound) bound.
    sound: Option<Miss>,
    /// Outside the sampled-jerk (monotone) bound.
    tight: Option<Miss>,
}

/// The previous interval of a level, waiting for the next to judge the sample between them.
#[derive(Debug, Clone, Copy, Default)]
struct Pairing {
    prev: Option<Outcome>,
    /// The previous interval's sound miss was already reported with the one before it.
    prev_paired: bool,
}

/// The checks of one joint.
#[derive(Debug, Clone)]
pub(super) struct Joint {
    /// Column names `q, qd, qdd, qddd` of the joint.
    names: [String; 4],
    /// Column indices of the same.
    cols: [usize; 4],
    limits: JointLimits,
    /// Rounding scale of each column: its limit (the range's larger bound for `q`), 0 if none.
    scales: [f64; 4],
    velocity: PeakTracker,
    acceleration: PeakTracker,
    jerk: PeakTracker,
    levels: [Pairing; 3],
}

/// Distance of `x` outside `[lo, hi]` (0 inside).
fn outside(x: f64, lo: f64, hi: f64) -> f64 {
    (x - x.clamp(lo, hi)).abs()
}

/// `[min, max]` of `a` and `b`.
fn span(a: f64, b: f64) -> (f64, f64) {
    (a.min(b), a.max(b))
}

/// The values of one joint on one interval and around it.
struct Stencil {
    h: f64,
    ta: f64,
    tb: f64,
    q: [f64; 2],
    qd: [f64; 2],
    qdd: [f64; 2],
    qddd: [f64; 2],
    /// Rounding magnitudes of the four columns at the two ends: `max(|value|, its limit)`.
    mag: [[f64; 2]; 4],
    /// Time jitter of the two ends, s.
    jit: [f64; 2],
    /// Jerk excursion between the samples beyond monotone, estimated from the sampled jerk's
    /// curvature at the ends.
    excursion: f64,
    /// Largest |qddd| of the window, and of each side's trend extrapolated across the interval
    /// (the jerk bound of a joint without a jerk limit).
    local_jerk: f64,
}

impl Joint {
    /// Joint `j` (0-based) of a `dof`-joint table under `limits`.
    pub(super) fn new(j: usize, dof: usize, limits: JointLimits) -> Joint {
        let n = j + 1;
        let names = [
            format!("q{n}"),
            format!("qd{n}"),
            format!("qdd{n}"),
            format!("qddd{n}"),
        ];
        let cols = [1 + j, 1 + dof + j, 1 + 2 * dof + j, 1 + 3 * dof + j];
        let scale = |l: Option<f64>| valid_limit(l).unwrap_or(0.0);
        let range = limits
            .position
            .map_or(0.0, |[lo, hi]| lo.abs().max(hi.abs()));
        let scales = [
            if range.is_finite() { range } else { 0.0 },
            scale(limits.velocity),
            scale(limits.acceleration),
            scale(limits.jerk),
        ];
        Joint {
            scales,
            velocity: PeakTracker::new(names[1].clone(), limits.velocity),
            acceleration: PeakTracker::new(names[2].clone(), limits.acceleration),
            jerk: PeakTracker::new(names[3].clone(), limits.jerk),
            names,
            cols,
            limits,
            levels: [Pairing::default(); 3],
        }
    }

    /// Peaks and position range on row `k` (every row, good or not).
    pub(super) fn row(&mut self, k: usize, row: &[f64], viol: &mut Violations, o: &CheckOptions) {
        let t = row[0];
        self.velocity.offer(k, t, row[self.cols[1]], 0.0);
        self.acceleration.offer(k, t, row[self.cols[2]], 0.0);
        self.jerk.offer(k, t, row[self.cols[3]], 0.0);
        let Some([lo, hi]) = self.limits.position else {
            return;
        };
        let v = row[self.cols[0]];
        let slack = o.ratio_tolerance * lo.abs().max(hi.abs()).max(1.0);
        if v < lo - slack || v > hi + slack {
            let out = if v < lo { lo - v } else { v - hi };
            let name = &self.names[0];
            viol.add(
                Found {
                    kind: ViolationKind::PositionRange,
                    column: name,
                    index: k,
                    time: t,
                    value: v,
                    limit: if v < lo { lo } else { hi },
                    severity: 1.0 + out / (hi - lo).abs().max(f64::MIN_POSITIVE),
                },
                || {
                    let (t, v, lo, hi) = (Num(t), Num(v), Num(lo), Num(hi));
                    format!(
                        "sample {k} (t = {t} s): {name} = {v} is outside its range [{lo}, {hi}]"
                    )
                },
            );
        }
    }

    /// The interval from window row `a` to `a + 1`, with the rows next to it where the window
    /// holds them.
    fn stencil(&self, w: &Window, a: usize) -> Stencil {
        let b = a + 1;
        let [cq, cqd, cqdd, cqddd] = self.cols;
        let pair = |col: usize| [w.get(a, col), w.get(b, col)];
        let (ta, tb) = (w.t(a), w.t(b));
        let h = tb - ta;
        // Deviation of the sampled jerk at window row i from the line through its neighbours,
        // turned into an excursion estimate over an interval of length h: for a parabola
        // j = c·s²/2 the deviation is c·h₁h₂/2 and the excursion c·h²/8, so 2·dev·h²/(h₁h₂)
        // is eight times a parabola's excursion.
        let excursion_at = |i: usize| {
            let (t0, t1, t2) = (w.t(i - 1), w.t(i), w.t(i + 1));
            let (h1, h2) = (t1 - t0, t2 - t1);
            let (j0, j1, j2) = (w.get(i - 1, cqddd), w.get(i, cqddd), w.get(i + 1, cqddd));
            let dev = (j1 - (h2 * j0 + h1 * j2) / (h1 + h2)).abs();
            2.0 * dev * h * h / (h1 * h2)
        };
        let mut excursion: f64 = 0.0;
        if a >= 1 {
            excursion = excursion.max(excursion_at(a));
        }
        if b + 1 < w.len() {
            excursion = excursion.max(excursion_at(b));
        }
        let first = a.saturating_sub(1);
        let last = (b + 1).min(w.len() - 1);
        // The interval may hold a phase switch: the jerk on it then runs from one end's value
        // on towards the other side's limit, which no sample holds. The linear extrapolation
        // of each side's trend (rows a−1, a forward; b + 1, b backward) to the far end bounds
        // it to second order.
        let extrapolated = |near: usize, far: usize| {
            let (jn, jf) = (w.get(near, cqddd), w.get(far, cqddd));
            let slope = (jn - jf) / (w.t(near) - w.t(far));
            (jn + slope * (if near == a { h } else { -h })).abs()
        };
        let mut local_jerk = (first..=last)
            .map(|i| w.get(i, cqddd).abs())
            .fold(0.0, f64::max);
        if a >= 1 {
            local_jerk = local_jerk.max(extrapolated(a, a - 1));
        }
        if b + 1 < w.len() {
            local_jerk = local_jerk.max(extrapolated(b, b + 1));
        }
        let mut mag = [[0.0; 2]; 4];
        for (m, (col, scale)) in mag.iter_mut().zip(self.cols.into_iter().zip(self.scales)) {
            *m = pair(col).map(|v| v.abs().max(scale));
        }
        Stencil {
            h,
            ta,
            tb,
            mag,
            q: pair(cq),
            qd: pair(cqd),
            qdd: pair(cqdd),
            qddd: pair(cqddd),
            jit: [jitter(ta), jitter(tb)],
            excursion,
            local_jerk,
        }
    }

    /// Check the interval from window row `a` to `a + 1`: continuity, and (with
    /// `options.consistency`) the three consistency levels, judging the sample before it once
    /// both of that sample's intervals are known.
    pub(super) fn interval(
        &mut self,
        w: &Window,
        a: usize,
        viol: &mut Violations,
        o: &CheckOptions,
    ) {
        let s = self.stencil(w, a);
        let (ia, ib) = (w.index(a), w.index(a + 1));
        let jerk = valid_limit(self.limits.jerk).unwrap_or(s.local_jerk);
        let tol = o.tolerance;
        let Stencil {
            h,
            q,
            qd,
            qdd,
            qddd,
            mag,
            jit,
            excursion,
            ..
        } = s;
        let [d0, d1] = jit;
        let dj = qddd[1] - qddd[0];
        // Sums of the rounding magnitudes of each column over the two ends.
        let [mq, mqd, mqdd, mqddd] = mag.map(|m| m[0] + m[1]);
        // The mismatch accepted per unit time, a fraction `tol` of the scale of the derivative
        // a residual implies (a position residual over h is a velocity, a velocity residual
        // over h an acceleration): what keeps the producer's own noise — inverse kinematics
        // near a singular pose carries κ·ε relative — from being judged at high rates, where
        // the Taylor bounds shrink as h² and h³.
        let [_, vscale, ascale, _] = mag.map(|m| m[0].max(m[1]));
        let floor2 = tol * vscale * h;
        let floor1 = tol * ascale * h;
        let outcome = |sound: Option<Miss>, tight: Option<Miss>| Outcome {
            a: (ia, s.ta),
            b: (ib, s.tb),
            jerk,
            sound,
            tight,
        };

        // Continuity of the acceleration: |Δqdd| = |∫ jerk| ≤ J·h.
        let bound0 = jerk * h;
        let allowed0 =
            bound0 * (1.0 + tol) + rounding(mqdd) + d0 * qddd[0].abs() + d1 * qddd[1].abs();
        let jump = qdd[1] - qdd[0];
        if jump.abs() > allowed0 {
            let name = &self.names[2];
            let (a0, a1, tb) = (qdd[0], qdd[1], s.tb);
            viol.add(
                Found {
                    kind: ViolationKind::Continuity,
                    column: name,
                    index: ib,
                    time: tb,
                    value: jump.abs(),
                    limit: allowed0,
                    severity: jump.abs() / allowed0.max(f64::MIN_POSITIVE),
                },
                || {
                    format!(
                        "sample {ib} (t = {tb} s): {name} jumps from {a0} to {a1}, more than the jerk allows over {h} s ({allowed0})"
                    )
                },
            );
        }
        if !o.consistency {
            return;
        }

        // Position: S₂ = Δq − h(qd₀ + qd₁)/2 + h²(qdd₁ − qdd₀)/12, |S₂| ≤ (√3/54)·J·h³.
        let s2 = (q[1] - q[0]) - h * (qd[0] + qd[1]) / 2.0 + h * h * (qdd[1] - qdd[0]) / 12.0;
        let bound2 = POSITION_KERNEL * jerk * h * h * h;
        let allowed2 = bound2 * (1.0 + tol)
            + floor2
            + rounding(mq + h * mqd / 2.0 + h * h * mqdd / 12.0)
            + d0 * (qd[0].abs() + h * qdd[0].abs() / 2.0 + h * h * qddd[0].abs() / 12.0)
            + d1 * (qd[1].abs() + h * qdd[1].abs() / 2.0 + h * h * qddd[1].abs() / 12.0);
        let sound2 = (s2.abs() > allowed2).then(|| Miss {
            value: s2.abs(),
            limit: allowed2,
            severity: s2.abs() / allowed2.max(f64::MIN_POSITIVE),
            residual: s2,
        });
        self.judge(Level::Position, outcome(sound2, None), viol);

        // Velocity: S₁ = Δqd − h(qdd₀ + qdd₁)/2, |S₁| ≤ J·h²/4; with the sampled jerk
        // T₁ = S₁ + h²(qddd₁ − qddd₀)/12 ∈ Δj·[−h²/24, h²/12] for a monotone jerk.
        let s1 = (qd[1] - qd[0]) - h * (qdd[0] + qdd[1]) / 2.0;
        let bound1 = jerk * h * h / 4.0;
        let round1 = rounding(mqd + h * mqdd / 2.0);
        let jit1 = d0 * (qdd[0].abs() + h * qddd[0].abs() / 2.0)
            + d1 * (qdd[1].abs() + h * qddd[1].abs() / 2.0);
        let allowed1 = bound1 * (1.0 + tol) + floor1 + round1 + jit1;
        let sound1 = (s1.abs() > allowed1).then(|| Miss {
            value: s1.abs(),
            limit: allowed1,
            severity: s1.abs() / allowed1.max(f64::MIN_POSITIVE),
            residual: s1,
        });
        let t1 = s1 + h * h * dj / 12.0;
        let (lo1, hi1) = span(-dj * h * h / 24.0, dj * h * h / 12.0);
        let slack1 = tol * bound1
            + floor1
            + round1
            + rounding(h * h * mqddd / 12.0)
            + jit1
            + jerk * h * (d0 + d1)
            + excursion * h * h / 8.0;
        let miss1 = outside(t1, lo1, hi1);
        let tight1 = (miss1 > slack1).then(|| Miss {
            value: miss1,
            limit: slack1,
            severity: miss1 / allowed1.max(f64::MIN_POSITIVE),
            residual: t1,
        });
        self.judge(Level::Velocity, outcome(sound1, tight1), viol);

        // Acceleration with the sampled jerk: T₀ = Δqdd − h(qddd₀ + qddd₁)/2 ∈ Δj·[−h/2, h/2]
        // for a monotone jerk (the secant of qdd lies between the two jerks).
        let t0 = jump - h * (qddd[0] + qddd[1]) / 2.0;
        let (lo0, hi0) = span(-dj * h / 2.0, dj * h / 2.0);
        let slack0 = tol * bound0
            + rounding(mqdd + h * mqddd / 2.0)
            + d0 * qddd[0].abs()
            + d1 * qddd[1].abs()
            + 2.0 * jerk * (d0 + d1)
            + excursion * h;
        let miss0 = outside(t0, lo0, hi0);
        let tight0 = (miss0 > slack0).then(|| Miss {
            value: miss0,
            limit: slack0,
            severity: miss0 / allowed0.max(f64::MIN_POSITIVE),
            residual: t0,
        });
        self.judge(Level::Acceleration, outcome(None, tight0), viol);
    }

    /// Judge the sample between the previous interval of `level` and `cur`: reported when both
    /// miss the sound bound, or both miss the sampled-jerk bound; a previous interval that
    /// missed the sound bound alone is reported at its last sample.
    fn judge(&mut self, level: Level, cur: Outcome, viol: &mut Violations) {
        let pairing = self.levels[level as usize];
        let mut cur_paired = false;
        if let Some(prev) = pairing.prev {
            match (prev.sound, cur.sound) {
                (Some(l), Some(r)) => {
                    let m = if l.severity <= r.severity { l } else { r };
                    self.report_sample(level, cur.a, &prev, &cur, m, true, viol);
                    cur_paired = true;
                }
                (Some(l), None) if !pairing.prev_paired => {
                    self.report_interval(level, &prev, l, viol);
                }
                _ => {}
            }
            if let (Some(l), Some(r)) = (prev.tight, cur.tight) {
                let m = if l.severity <= r.severity { l } else { r };
                self.report_sample(level, cur.a, &prev, &cur, m, false, viol);
            }
        }
        self.levels[level as usize] = Pairing {
            prev: Some(cur),
            prev_paired: cur_paired,
        };
    }

    /// The run of good rows ended: report a last interval that missed the sound bound alone.
    pub(super) fn end_run(&mut self, viol: &mut Violations) {
        for level in [Level::Position, Level::Velocity, Level::Acceleration] {
            let pairing = std::mem::take(&mut self.levels[level as usize]);
            if let Some(prev) = pairing.prev
                && let Some(m) = prev.sound
                && !pairing.prev_paired
            {
                self.report_interval(level, &prev, m, viol);
            }
        }
    }

    /// What a level compares, for messages: (checked column, columns it is integrated from).
    fn what(&self, level: Level) -> (&str, String) {
        let [q, qd, qdd, qddd] = &self.names;
        match level {
            Level::Position => (q, format!("{qd} and {qdd}")),
            Level::Velocity => (qd, format!("{qdd} and {qddd}")),
            Level::Acceleration => (qdd, qddd.clone()),
        }
    }

    /// Report sample `at`, whose intervals (`prev`, `cur`) both missed (`sound`: the
    /// jerk-limited bound; else the sampled-jerk bound); `m` is the better of the two.
    #[allow(clippy::too_many_arguments)]
    fn report_sample(
        &self,
        level: Level,
        at: (usize, f64),
        prev: &Outcome,
        cur: &Outcome,
        m: Miss,
        sound: bool,
        viol: &mut Violations,
    ) {
        let column = &self.names[level as usize + 1];
        let (index, time) = at;
        let (checked, from) = self.what(level);
        let (ta, tb) = (prev.a.1, cur.b.1);
        let jerk = cur.jerk.max(prev.jerk);
        viol.add(
            Found {
                kind: ViolationKind::Consistency,
                column,
                index,
                time,
                value: m.value,
                limit: m.limit,
                severity: m.severity,
            },
            || {
                let Miss { value, limit, residual, .. } = m;
                let (value, limit, residual) = (Num(value), Num(limit), Num(residual));
                let (time, ta, tb, jerk) = (Num(time), Num(ta), Num(tb), Num(jerk));
                if sound {
                    format!(
                        "sample {index} (t = {time} s): {checked} does not integrate {from} on either interval next to it ({ta} s to {tb} s): residual {residual}, mismatch {value} > tolerance {limit}; no motion with |jerk| <= {jerk} fits"
                    )
                } else {
                    format!(
                        "sample {index} (t = {time} s): {checked} does not integrate {from} on either interval next to it ({ta} s to {tb} s) as the sampled jerk allows: residual {residual}, {value} beyond a monotone jerk between the samples > tolerance {limit} (only a jerk reversing within a period on both sides would explain it)"
                    )
                }
            },
        );
    }

    /// Report interval `o` that missed the jerk-limited bound alone, at its last sample.
    fn report_interval(&self, level: Level, o: &Outcome, m: Miss, viol: &mut Violations) {
        let column = &self.names[level as usize + 1];
        let (checked, from) = self.what(level);
        let ((ia, ta), (ib, tb)) = (o.a, o.b);
        let jerk = o.jerk;
        viol.add(
            Found {
                kind: ViolationKind::Consistency,
                column,
                index: ib,
                time: tb,
                value: m.value,
                limit: m.limit,
                severity: m.severity,
            },
            || {
                let Miss { value, limit, residual, .. } = m;
                let (value, limit, residual) = (Num(value), Num(limit), Num(residual));
                let (ta, tb, jerk) = (Num(ta), Num(tb), Num(jerk));
                format!(
                    "samples {ia} to {ib} (t = {ta} s to {tb} s): {checked} does not integrate {from}: residual {residual}, mismatch {value} > tolerance {limit}; no motion with |jerk| <= {jerk} fits"
                )
            },
        );
    }

    /// The joint's peaks.
    pub(super) fn finish(self) -> AxisReport {
        let [name, ..] = self.names;
        AxisReport {
            name,
            velocity: self.velocity.finish(),
            acceleration: self.acceleration.finish(),
            jerk: self.jerk.finish(),
        }
    }
}
