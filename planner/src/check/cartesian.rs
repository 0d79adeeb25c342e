//! Task axes: velocity, acceleration and jerk derived from the task positions by divided
//! differences on each stencil, with a rounding allowance of that stencil alone; per component
//! or as the norm of the translational part.

use super::CheckOptions;
use super::peak::PeakTracker;
use super::report::AxisReport;
use super::rounding::{EPS, TASK_ROUNDING, jitter};
use super::violations::Violations;
use super::window::{SPAN, Window};
use crate::limits::{CartesianLimits, cartesian_axis};

/// What a task coordinate is, for its rounding scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Coordinate {
    /// `x`, `y` or `z`: scale the distance of the tool point from the origin.
    Translation,
    /// `roll`, `pitch` or `yaw` (unwrapped): scale `max(|angle|, π)`.
    Angle,
    /// Anything else: scale its own magnitude.
    Other,
}

/// Peaks of one task axis or of the translational norm.
#[derive(Debug, Clone)]
struct Axis {
    name: String,
    velocity: PeakTracker,
    acceleration: PeakTracker,
    jerk: PeakTracker,
}

impl Axis {
    fn new(name: &str, limits: &CartesianLimits, i: usize) -> Axis {
        let l = cartesian_axis(limits, i);
        Axis {
            name: name.to_string(),
            velocity: PeakTracker::new(format!("{name}d"), l.velocity),
            acceleration: PeakTracker::new(format!("{name}dd"), l.acceleration),
            jerk: PeakTracker::new(format!("{name}ddd"), l.jerk),
        }
    }

    fn tracker(&mut self, order: usize) -> &mut PeakTracker {
        match order {
            1 => &mut self.velocity,
            2 => &mut self.acceleration,
            _ => &mut self.jerk,
        }
    }
}

/// A derived quantity on one stencil: the divided-difference value and its rounding allowance.
#[derive(Debug, Clone, Copy)]
struct Derived {
    value: f64,
    allowance: f64,
}

/// The newest rows of one coordinate, as its stencils read them (see
/// [`Task::stencil_rows`]): oldest first, `len` of them.
#[derive(Debug, Clone, Copy)]
struct StencilRows {
    t: [f64; SPAN],
    round: [f64; SPAN],
    /// The secant from the row before (row 0's is not used).
    secant: [f64; SPAN],
    len: usize,
}

impl StencilRows {
    /// The order-`order` divided difference over the last `order + 1` rows, times `order!`,
    /// with its rounding allowance.
    fn derive(&self, order: usize) -> Derived {
        let off = self.len - 1 - order;
        let t = |r: usize| self.t[off + r];
        let v = |r: usize| self.secant[off + 1 + r];
        let vmax = (0..order).fold(0.0_f64, |a, r| a.max(v(r).abs()));
        // Error of each position: its rounding, and the time jitter times the velocity (twice
        // the stencil's largest secant).
        let mut rho = [0.0; SPAN];
        for (r, rho) in rho.iter_mut().enumerate().take(order + 1) {
            *rho = self.round[off + r] + 2.0 * vmax * jitter(t(r));
        }
        let mut ev = [0.0; 3];
        for r in 0..order {
            ev[r] = (rho[r] + rho[r + 1]) / (t(r + 1) - t(r)) + EPS * v(r).abs();
        }
        if order == 1 {
            return Derived {
                value: v(0),
                allowance: ev[0],
            };
        }
        let mut a = [0.0; 2];
        let mut ea = [0.0; 2];
        for r in 0..order - 1 {
            let span = t(r + 2) - t(r);
            a[r] = 2.0 * (v(r + 1) - v(r)) / span;
            ea[r] = 2.0 * (ev[r] + ev[r + 1]) / span + 2.0 * EPS * a[r].abs();
        }
        if order == 2 {
            return Derived {
                value: a[0],
                allowance: ea[0],
            };
        }
        let span = t(3) - t(0);
        let j = 3.0 * (a[1] - a[0]) / span;
        Derived {
            value: j,
            allowance: 3.0 * (ea[0] + ea[1]) / span + 2.0 * EPS * j.abs(),
        }
    }
}

/// The task-axis checks.
#[derive(Debug, Clone)]
pub(super) struct Task {
    /// Width of a row (the per-row task quantities are stored after it).
    width: usize,
    /// Column of the first task coordinate in a row.
    first_col: usize,
    kinds: Vec<Coordinate>,
    /// Positions in the task of `x`, `y`, `z`, if all three are there.
    xyz: Option<[usize; 3]>,
    /// The norm of the translational part (the first three coordinates, `x, y, z`) is limited,
    /// with the first axis's limits.
    norm: Option<Axis>,
    /// Per-component axes (all, or those after `x, y, z` with a norm).
    axes: Vec<(usize, Axis)>,
    /// Offset (whole turns) and last unwrapped value of each angle coordinate.
    unwrapped: Vec<Option<(f64, f64)>>,
    /// Time and task coordinates of the row before the newest (scratch).
    prev: Vec<f64>,
    /// The largest distance of the tool point from the origin (or |coordinate|) seen so far,
    /// per coordinate: the scale of the arithmetic a coordinate came out of.
    seen: Vec<f64>,
}

impl Task {
    /// The checks of task coordinates `names`, the last columns of rows `width` wide, under
    /// `limits`.
    pub(super) fn new(width: usize, names: &[&str], limits: &CartesianLimits) -> Task {
        let first_col = width - names.len();
        let m = names.len();
        let kinds = names
            .iter()
            .map(|n| match *n {
                "x" | "y" | "z" => Coordinate::Translation,
                "roll" | "pitch" | "yaw" => Coordinate::Angle,
                _ => Coordinate::Other,
            })
            .collect();
        let pos = |c: &str| names.iter().position(|n| *n == c);
        let xyz = match (pos("x"), pos("y"), pos("z")) {
            (Some(x), Some(y), Some(z)) => Some([x, y, z]),
            _ => None,
        };
        let with_norm = limits.norm && m >= 3;
        let norm = with_norm.then(|| Axis::new("|xyz|", limits, 0));
        let first = if with_norm { 3 } else { 0 };
        let axes = (first..m)
            .map(|i| (i, Axis::new(names[i], limits, i)))
            .collect();
        Task {
            width,
            first_col,
            kinds,
            xyz,
            norm,
            axes,
            unwrapped: vec![None; m],
            prev: Vec::with_capacity(m + 1),
            seen: vec![0.0; m],
        }
    }

    /// Take in the newest row of the window: unwrap its angle coordinates (each keeps an
    /// offset, a whole number of turns, changed whenever a step would exceed π), then append
    /// to the stored row the rounding error of each coordinate (`32ε` times its scale) and the
    /// secant of each coordinate from the row before (0 for the first row of a run).
    pub(super) fn enter(&mut self, w: &mut Window) {
        let m = self.kinds.len();
        let n = w.len();
        self.prev.clear();
        if n >= 2 {
            let p = w.row(n - 2);
            self.prev.push(p[0]);
            self.prev
                .extend_from_slice(&p[self.first_col..self.first_col + m]);
        }
        let Some(row) = w.newest_mut() else { return };
        let tau = std::f64::consts::TAU;
        let c = self.first_col;
        for (i, kind) in self.kinds.iter().enumerate() {
            if *kind != Coordinate::Angle {
                continue;
            }
            let raw = row[c + i];
            let state = &mut self.unwrapped[i];
            let value = match state {
                Some((offset, prev)) => {
                    let d = raw + *offset - *prev;
                    if d.abs() > std::f64::consts::PI {
                        *offset -= tau * (d / tau).round();
                    }
                    raw + *offset
                }
                None => raw,
            };
            let offset = state.map_or(0.0, |s| s.0);
            *state = Some((offset, value));
            row[c + i] = value;
        }
        let radius = self.xyz.map(|[a, b, d]| {
            (row[c + a] * row[c + a] + row[c + b] * row[c + b] + row[c + d] * row[c + d]).sqrt()
        });
        for i in 0..m {
            let x = row[c + i];
            let scale = match (self.kinds[i], radius) {
                (Coordinate::Translation, Some(r)) => r,
                (Coordinate::Angle, _) => x.abs().max(std::f64::consts::PI),
                _ => x.abs(),
            };
            // A coordinate near 0 still carries the rounding of the larger numbers it was
            // computed from (a tool arriving at the origin: start + u·r): the scale is the
            // largest seen so far, never the table's derivatives.
            self.seen[i] = self.seen[i].max(scale);
            row.push(TASK_ROUNDING * EPS * self.seen[i]);
        }
        let t = row[0];
        for i in 0..m {
            let secant = match self.prev.split_first() {
                Some((t0, x0)) => (row[c + i] - x0[i]) / (t - t0),
                None => 0.0,
            };
            row.push(secant);
        }
    }

    /// The newest rows of coordinate `i` (at most [`SPAN`] of them, oldest first): times,
    /// roundings and secants, each read once for every stencil that ends at the newest row.
    fn stencil_rows(&self, w: &Window, i: usize) -> StencilRows {
        let m = self.kinds.len();
        let (round_col, secant_col) = (self.width + i, self.width + m + i);
        let len = w.len().min(SPAN);
        let first = w.len() - len;
        let mut rows = StencilRows {
            t: [0.0; SPAN],
            round: [0.0; SPAN],
            secant: [0.0; SPAN],
            len,
        };
        for r in 0..len {
            let row = w.row(first + r);
            rows.t[r] = row[0];
            rows.round[r] = row[round_col];
            rows.secant[r] = row[secant_col];
        }
        rows
    }

    /// The stencils that end at the newest row of the window: velocity on the last interval,
    /// acceleration at the row before, jerk on the interval before that.
    pub(super) fn newest(&mut self, w: &Window) {
        let n = w.len();
        if n < 2 {
            return;
        }
        // (order, sample index and time it is reported at)
        let mut stencils = [(0, 0, 0.0); 3];
        let mut count = 0;
        for order in 1..=3.min(n - 1) {
            let f = n - 1 - order;
            let (index, time) = match order {
                1 => (w.index(f), 0.5 * (w.t(f) + w.t(f + 1))),
                2 => (w.index(f + 1), w.t(f + 1)),
                _ => (w.index(f + 1), 0.5 * (w.t(f + 1) + w.t(f + 2))),
            };
            stencils[count] = (order, index, time);
            count += 1;
        }
        let stencils = &stencils[..count];
        if self.norm.is_some() {
            let rows = [0, 1, 2].map(|i| self.stencil_rows(w, i));
            for &(order, index, time) in stencils {
                let d = rows.each_ref().map(|r| r.derive(order));
                let value = d.iter().map(|d| d.value * d.value).sum::<f64>().sqrt();
                let allowance = d
                    .iter()
                    .map(|d| d.allowance * d.allowance)
                    .sum::<f64>()
                    .sqrt();
                if let Some(axis) = &mut self.norm {
                    axis.tracker(order).offer(index, time, value, allowance);
                }
            }
        }
        for k in 0..self.axes.len() {
            let rows = self.stencil_rows(w, self.axes[k].0);
            for &(order, index, time) in stencils {
                let d = rows.derive(order);
                self.axes[k]
                    .1
                    .tracker(order)
                    .offer(index, time, d.value, d.allowance);
            }
        }
    }

    /// The axis reports, with a limit violation for each peak above its limit.
    pub(super) fn finish(self, viol: &mut Violations, o: &CheckOptions) -> Vec<AxisReport> {
        let axes = self
            .norm
            .into_iter()
            .chain(self.axes.into_iter().map(|(_, a)| a));
        axes.map(|a| {
            let rep = AxisReport {
                name: a.name,
                velocity: a.velocity.finish(),
                acceleration: a.acceleration.finish(),
                jerk: a.jerk.finish(),
            };
            viol.limit(&rep.velocity, "Cartesian velocity", o);
            viol.limit(&rep.acceleration, "Cartesian acceleration", o);
            viol.limit(&rep.jerk, "Cartesian jerk", o);
            rep
        })
        .collect()
    }
}
