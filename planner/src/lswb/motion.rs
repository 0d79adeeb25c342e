//! The assembled, time-parameterised LSwB motion (thesis Sec. 4.3, Fig. 4.3): segments and
//! blends in time order, evaluated exactly at any time; and its Cartesian ([`CartesianLswb`], a
//! [`TaskMotion`]) and joint-space ([`JointLswb`], a [`Trajectory`]) forms.

use super::blend::{BlendBounds, BlendShape, KAPPA, KAPPA_MIN, SpeedLimit, speed_bounds};
use super::error::LswbError;
use super::limits::LswbLimits;
use super::segment::{Segment, plan_speeds};
use super::waypoints::{Adjustment, LswbWaypoint, check_waypoints};
use crate::ik::TaskCurve;
use crate::kinematics::description::CartesianLimits;
use crate::path::TaskPathPoint;
use crate::path::orientation::{quaternion_of_rpy, rpy_of_quaternion};
use crate::ptp::{Profile, PtpLimits};
use crate::trajectory::TaskMotion;
use crate::trajectory::{JointState, MotionError, Trajectory, sort_phase_times};
use crate::{JointLimits, TaskKind};
use trajgen_kinematics::Jet;

/// What a piece of the motion is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PieceKind {
    /// A linear segment (4.1) travelled by its 1-D profile.
    Segment,
    /// A blend (4.33) around a waypoint.
    Blend,
}

/// Where a piece lies in time (for reports and for checking the joins).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PieceSpan {
    /// Segment or blend.
    pub kind: PieceKind,
    /// Start time, s.
    pub start: f64,
    /// Duration, s.
    pub duration: f64,
    /// The blend's waypoint, or the segment's first waypoint (0-based, caller's list).
    pub waypoint: usize,
}

/// One blend of the planned motion: geometry, speed and what bounds it (Sec. 4.2.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendReport {
    /// Waypoint (0-based, caller's list).
    pub waypoint: usize,
    /// Radius after the checks.
    pub radius: f64,
    /// Halt parameter `s_h` of the shape (½ NORMAL, 17/64 SPECIAL).
    pub halt: f64,
    /// `cos θ` (4.35).
    pub cos_theta: f64,
    /// The bounds (4.36), (4.38), velocity, on the exact peaks.
    pub bounds: BlendBounds,
    /// Speed planned, (4.39) after the recalculations of Fig. 4.3.
    pub speed: f64,
    /// What set the speed.
    pub limited_by: SpeedLimit,
    /// Start time, s.
    pub start: f64,
    /// Blend time `2τ = ε/(s_h·v)`, s.
    pub duration: f64,
}

/// One linear segment of the planned motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentReport {
    /// First waypoint (0-based, caller's list).
    pub from: usize,
    /// Last waypoint.
    pub to: usize,
    /// Distance travelled by the profile (`L − εᵢ − εᵢ₊₁`).
    pub travel: f64,
    /// Limits of `r` (4.46).
    pub limits: PtpLimits,
    /// Begin velocity.
    pub v0: f64,
    /// End velocity.
    pub ve: f64,
    /// Peak velocity of the profile.
    pub peak_velocity: f64,
    /// Case 1..=17 of the profile (Fig. E.1); 0 for a zero-length segment.
    pub case: u8,
    /// Start time, s.
    pub start: f64,
    /// Duration, s.
    pub duration: f64,
}

#[derive(Debug, Clone, PartialEq)]
struct LinePiece {
    start: Vec<f64>,
    direction: Vec<f64>,
    profile: Profile,
}

#[derive(Debug, Clone, PartialEq)]
struct BlendPiece {
    start: Vec<f64>,
    /// `(ε/s_h)·u₁` and `(ε/s_h)·u₂`.
    m1: Vec<f64>,
    m2: Vec<f64>,
    duration: f64,
    shape: BlendShape,
}

impl BlendPiece {
    /// Position at the end (`s = 1`), by the same arithmetic as [`Lswb::eval`].
    fn end(&self) -> Vec<f64> {
        let w = self.shape.weights_at(1.0);
        self.start
            .iter()
            .zip(self.m1.iter().zip(&self.m2))
            .map(|(p, (a, b))| p + (w[0][0] * a + w[0][1] * b))
            .collect()
    }
}

/// A piece in time order: an index into the lines or the blends.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Piece {
    Line(usize),
    Blend(usize),
}

/// Slow-down factors `f ∈ (0, 1]` for individual pieces of an LSwB motion, indexed by the
/// caller's waypoints:
///
/// * a blend's speed bound is multiplied by `blends[i]` (the blend is then the same path
///   traversed `1/f` times slower: velocity × f, acceleration × f², jerk × f³);
/// * a segment's limits of `r` become `(f·g·v, f²·a, f³·j)` with the time scale
///   `f = segments[i]` and the extra velocity factor `g = speeds[i]`.
///
/// Factors of waypoints that are not kept or not given (the default has none), and factors
/// outside `(0, 1)`, have no effect.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Slowdown {
    /// Speed factor of the blend at each waypoint.
    pub blends: Vec<f64>,
    /// Time-scale factor of the segment that starts at each waypoint.
    pub segments: Vec<f64>,
    /// Velocity-limit factor of the segment that starts at each waypoint.
    pub speeds: Vec<f64>,
}

impl Slowdown {
    /// No slowdown for `n` waypoints (every factor 1).
    pub fn none(n: usize) -> Slowdown {
        Slowdown {
            blends: vec![1.0; n],
            segments: vec![1.0; n],
            speeds: vec![1.0; n],
        }
    }

    /// Factor of the blend at waypoint `i` (1 when not given or not in `(0, 1)`).
    pub fn blend(&self, i: usize) -> f64 {
        Self::factor(self.blends.get(i))
    }

    /// Time-scale factor of the segment starting at waypoint `i`.
    pub fn segment(&self, i: usize) -> f64 {
        Self::factor(self.segments.get(i))
    }

    /// Velocity-limit factor of the segment starting at waypoint `i`.
    pub fn speed(&self, i: usize) -> f64 {
        Self::factor(self.speeds.get(i))
    }

    /// Whether no factor has an effect.
    pub fn is_none(&self) -> bool {
        [&self.blends, &self.segments, &self.speeds]
            .iter()
            .all(|v| v.iter().all(|f| Self::factor(Some(f)) == 1.0))
    }

    fn factor(f: Option<&f64>) -> f64 {
        match f {
            Some(&f) if f > 0.0 && f < 1.0 => f,
            _ => 1.0,
        }
    }
}

/// Options of the LSwB planner beyond the thesis's defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct LswbOptions {
    /// Acceleration compensation `κ` of every blend, in `[5, 15/2]` (default [`KAPPA`] = 15/2,
    /// the thesis; see [`BlendShape`] for what a smaller one buys).
    pub kappa: f64,
    /// Pieces to slow down (default: none).
    pub slowdown: Slowdown,
}

impl Default for LswbOptions {
    fn default() -> LswbOptions {
        LswbOptions {
            kappa: KAPPA,
            slowdown: Slowdown::default(),
        }
    }
}

/// A planned linear-segments-with-blends motion in a space of dimension `d` (task axes or
/// joints), thesis Sec. 4.3: the checked waypoints, segments by 1-D profiles and blends by
/// (4.33), all evaluated exactly. Position, velocity and acceleration are continuous (the
/// pieces meet with equal velocity and zero acceleration); the jerk is bounded.
#[derive(Debug, Clone, PartialEq)]
pub struct Lswb {
    dim: usize,
    pieces: Vec<Piece>,
    lines: Vec<LinePiece>,
    blend_pieces: Vec<BlendPiece>,
    spans: Vec<PieceSpan>,
    starts: Vec<f64>,
    duration: f64,
    first: Vec<f64>,
    last: Vec<f64>,
    arrivals: Vec<f64>,
    adjustments: Vec<Adjustment>,
    blends: Vec<BlendReport>,
    segments: Vec<SegmentReport>,
    computations: usize,
}

impl Lswb {
    /// Plan through `waypoints` (each of dimension `limits.dim()`) with `limits`; distances and
    /// blend spheres use the first `sphere_dims` coordinates (3 for a Cartesian task, all for
    /// joints). The steps of Fig. 4.3: [`check_waypoints`], the segments and their `r`-limits
    /// (4.44)–(4.46), the blend bounds (4.34)–(4.39), the speeds with recalculation
    /// ([`plan_speeds`]), then the pieces in time order.
    ///
    /// # Errors
    /// [`LswbError`] naming the waypoint or segment concerned.
    pub fn plan(
        waypoints: &[LswbWaypoint],
        limits: &LswbLimits,
        sphere_dims: usize,
    ) -> Result<Lswb, LswbError> {
        Lswb::plan_with(waypoints, limits, sphere_dims, &LswbOptions::default())
    }

    /// [`Lswb::plan`] with [`LswbOptions`]: another acceleration compensation `κ`, and pieces
    /// slowed down by [`Slowdown`] factors (used to respect the limits of another space, such as
    /// the joint limits of a Cartesian motion).
    ///
    /// # Errors
    /// As [`Lswb::plan`]; [`LswbError::InvalidKappa`] for `κ` outside `[5, 15/2]`.
    pub fn plan_with(
        waypoints: &[LswbWaypoint],
        limits: &LswbLimits,
        sphere_dims: usize,
        options: &LswbOptions,
    ) -> Result<Lswb, LswbError> {
        let kappa = options.kappa;
        if !(KAPPA_MIN..=KAPPA).contains(&kappa) {
            return Err(LswbError::InvalidKappa(kappa));
        }
        let slowdown = &options.slowdown;
        let dim = limits.dim();
        let sphere_dims = sphere_dims.clamp(1, dim.max(1));
        let checked = check_waypoints(waypoints, dim, sphere_dims)?;
        let kept = &checked.waypoints;
        let m = kept.len();
        let mut segments = Vec::with_capacity(m - 1);
        for k in 0..m - 1 {
            let (a, b) = (&kept[k], &kept[k + 1]);
            let mut seg = Segment::new(
                a.index,
                b.index,
                &a.point,
                &b.point,
                a.radius,
                b.radius,
                sphere_dims,
                limits,
            )?;
            let (f, g) = (slowdown.segment(a.index), slowdown.speed(a.index));
            if f < 1.0 || g < 1.0 {
                // Time scaling by f (velocity × f, acceleration × f², jerk × f³), velocity × g.
                seg.limits = PtpLimits::new(
                    seg.limits.vmax * f * g,
                    seg.limits.amax * f * f,
                    seg.limits.jmax * f * f * f,
                );
            }
            segments.push(seg);
        }
        let mut shapes: Vec<Option<(BlendShape, BlendBounds)>> = Vec::with_capacity(m);
        let mut bounds = Vec::with_capacity(m);
        for (k, w) in kept.iter().enumerate() {
            if k == 0 || k == m - 1 || w.radius == 0.0 {
                shapes.push(None);
                bounds.push((0.0, None));
                continue;
            }
            let shape = BlendShape::of_with(w.transition, kappa);
            let b = speed_bounds(
                &shape,
                w.radius,
                &segments[k - 1].direction,
                &segments[k].direction,
                limits,
            );
            shapes.push(Some((shape, b)));
            let f = slowdown.blend(w.index);
            if f < 1.0 {
                bounds.push((b.speed() * f, Some(SpeedLimit::Slowed)));
            } else {
                bounds.push((b.speed(), Some(b.binding())));
            }
        }
        let plan = plan_speeds(&segments, &bounds)?;

        let mut pieces = Vec::with_capacity(2 * m);
        let mut lines = Vec::with_capacity(m);
        let mut blend_pieces = Vec::with_capacity(m);
        let mut spans = Vec::with_capacity(2 * m);
        let mut starts = Vec::with_capacity(2 * m);
        let mut blends = Vec::new();
        let mut segment_reports = Vec::with_capacity(m - 1);
        let mut kept_arrival = vec![0.0; m];
        let mut cursor = kept[0].point.clone();
        let mut t = 0.0;
        for k in 0..m - 1 {
            if let Some((shape, b)) = shapes[k] {
                let (v, r) = (plan.speeds[k], kept[k].radius);
                if !(v > 0.0 && v.is_finite()) {
                    return Err(LswbError::BlendSpeed {
                        waypoint: kept[k].index,
                        speed: v,
                    });
                }
                let h = shape.halt();
                let duration = r / (h * v);
                let scale = r / h;
                let piece = BlendPiece {
                    start: cursor.clone(),
                    m1: segments[k - 1]
                        .direction
                        .iter()
                        .map(|u| scale * u)
                        .collect(),
                    m2: segments[k].direction.iter().map(|u| scale * u).collect(),
                    duration,
                    shape,
                };
                cursor = piece.end();
                blends.push(BlendReport {
                    waypoint: kept[k].index,
                    radius: r,
                    halt: h,
                    cos_theta: super::blend::cos_theta(
                        &segments[k - 1].direction[..sphere_dims],
                        &segments[k].direction[..sphere_dims],
                    ),
                    bounds: b,
                    speed: v,
                    limited_by: plan.limited_by[k].unwrap_or(b.binding()),
                    start: t,
                    duration,
                });
                spans.push(PieceSpan {
                    kind: PieceKind::Blend,
                    start: t,
                    duration,
                    waypoint: kept[k].index,
                });
                starts.push(t);
                pieces.push(Piece::Blend(blend_pieces.len()));
                blend_pieces.push(piece);
                kept_arrival[k] = t + 0.5 * duration;
                t += duration;
            } else {
                kept_arrival[k] = t;
            }
            let seg = &segments[k];
            let (duration, case, peak) = match &plan.profiles[k] {
                Some(profile) => {
                    let piece = LinePiece {
                        start: cursor.clone(),
                        direction: seg.direction.clone(),
                        profile: profile.clone(),
                    };
                    let d = profile.distance();
                    for (c, (s, u)) in cursor
                        .iter_mut()
                        .zip(piece.start.iter().zip(&piece.direction))
                    {
                        *c = s + u * d;
                    }
                    spans.push(PieceSpan {
                        kind: PieceKind::Segment,
                        start: t,
                        duration: profile.duration(),
                        waypoint: seg.from,
                    });
                    starts.push(t);
                    pieces.push(Piece::Line(lines.len()));
                    lines.push(piece);
                    (profile.duration(), profile.case(), profile.peak_velocity())
                }
                None => (0.0, 0, plan.speeds[k]),
            };
            segment_reports.push(SegmentReport {
                from: seg.from,
                to: seg.to,
                travel: seg.travel,
                limits: seg.limits,
                v0: plan.speeds[k],
                ve: plan.speeds[k + 1],
                peak_velocity: peak,
                case,
                start: t,
                duration,
            });
            t += duration;
        }
        kept_arrival[m - 1] = t;
        let arrivals = checked.kept_as.iter().map(|&k| kept_arrival[k]).collect();
        Ok(Lswb {
            dim,
            pieces,
            lines,
            blend_pieces,
            spans,
            starts,
            duration: t,
            first: kept[0].point.clone(),
            last: cursor,
            arrivals,
            adjustments: checked.adjustments,
            blends,
            segments: segment_reports,
            computations: plan.computations,
        })
    }

    /// Number of coordinates.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Total duration, s.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Time at which the motion passes each of the caller's waypoints: at a stop when it
    /// arrives, at a blend its middle (`s = ½`: the waypoint itself for SPECIAL, the closest
    /// point for NORMAL); a deleted waypoint has the time of the one kept in its place.
    pub fn arrival_times(&self) -> &[f64] {
        &self.arrivals
    }

    /// Every adjustment of the waypoint checks (Sec. 4.3), in the order made.
    pub fn adjustments(&self) -> &[Adjustment] {
        &self.adjustments
    }

    /// The blends, in time order.
    pub fn blends(&self) -> &[BlendReport] {
        &self.blends
    }

    /// The segments, in order (zero-length ones included, with zero duration).
    pub fn segments(&self) -> &[SegmentReport] {
        &self.segments
    }

    /// The pieces (segments of positive length and blends) in time order.
    pub fn pieces(&self) -> &[PieceSpan] {
        &self.spans
    }

    /// The parameter range of piece `k` (in time order, as [`Lswb::pieces`]) seen as a curve of
    /// its own: a segment's distance `r ∈ [0, travel]` along its line, a blend's `σ ∈ [0, 1]`
    /// (its time over its duration). The geometry of a piece does not depend on its timing.
    pub fn piece_range(&self, k: usize) -> (f64, f64) {
        match self.pieces.get(k) {
            Some(Piece::Line(i)) => (0.0, self.lines[*i].profile.distance()),
            _ => (0.0, 1.0),
        }
    }

    /// Coordinates of piece `k` at its parameter `u` and their first three `u`-derivatives
    /// into the four slices (as [`Lswb::eval`] for time).
    pub fn piece_eval(
        &self,
        k: usize,
        u: f64,
        x: &mut [f64],
        xu: &mut [f64],
        xuu: &mut [f64],
        xuuu: &mut [f64],
    ) {
        match self.pieces.get(k) {
            Some(Piece::Line(i)) => {
                let p = &self.lines[*i];
                for (i, (s, d)) in p.start.iter().zip(&p.direction).enumerate() {
                    if let Some(o) = x.get_mut(i) {
                        *o = s + d * u;
                    }
                    if let Some(o) = xu.get_mut(i) {
                        *o = *d;
                    }
                }
                xuu.fill(0.0);
                xuuu.fill(0.0);
            }
            Some(Piece::Blend(i)) => {
                let b = &self.blend_pieces[*i];
                let w = b.shape.weights_at(u.clamp(0.0, 1.0));
                for (i, (p, (a, c))) in b.start.iter().zip(b.m1.iter().zip(&b.m2)).enumerate() {
                    for (order, out) in [&mut *x, &mut *xu, &mut *xuu, &mut *xuuu]
                        .into_iter()
                        .enumerate()
                    {
                        if let Some(o) = out.get_mut(i) {
                            let v = w[order][0] * a + w[order][1] * c;
                            *o = if order == 0 { p + v } else { v };
                        }
                    }
                }
            }
            None => {}
        }
    }

    /// The time law of piece `k` at `tau` seconds into it: `[u, u̇, ü, u⃛]` of its parameter (a
    /// segment's profile; a blend's `σ = τ/T`).
    pub fn piece_timing(&self, k: usize, tau: f64) -> [f64; 4] {
        match self.pieces.get(k) {
            Some(Piece::Line(i)) => {
                let st = self.lines[*i].profile.state_at(tau);
                [st.position, st.velocity, st.acceleration, st.jerk]
            }
            Some(Piece::Blend(i)) => {
                let d = self.blend_pieces[*i].duration;
                [(tau / d).clamp(0.0, 1.0), 1.0 / d, 0.0, 0.0]
            }
            None => [0.0; 4],
        }
    }

    /// Times into piece `k` where its time law changes phase (a segment's profile phases; a
    /// blend has one), from 0 to its duration.
    pub fn piece_phase_times(&self, k: usize) -> Vec<f64> {
        match self.pieces.get(k) {
            Some(Piece::Line(i)) => self.lines[*i].profile.phase_start_times().to_vec(),
            Some(Piece::Blend(i)) => vec![0.0, self.blend_pieces[*i].duration],
            None => Vec::new(),
        }
    }

    /// Appends the times where the motion changes phase: every piece's start and end and the
    /// phase switches of every segment's profile (see [`Trajectory::phase_times`]).
    pub fn phase_times(&self, out: &mut Vec<f64>) {
        let first = out.len();
        for (piece, &t0) in self.pieces.iter().zip(&self.starts) {
            out.push(t0);
            if let Piece::Line(i) = *piece
                && let Some(line) = self.lines.get(i)
            {
                out.extend(line.profile.phase_start_times().iter().map(|&t| t0 + t));
            }
        }
        out.push(self.duration);
        sort_phase_times(out, first);
    }

    /// How many segment profiles the speed planning computed (recalculations of Fig. 4.3
    /// included).
    pub fn profile_computations(&self) -> usize {
        self.computations
    }

    /// Position and its first three time derivatives at `t` into the four slices (each of
    /// length [`Lswb::dim`]; shorter slices get the leading coordinates). Before the start
    /// (and for NaN) the first waypoint, after the end the last, at rest. Allocates nothing.
    pub fn eval(&self, t: f64, x: &mut [f64], xd: &mut [f64], xdd: &mut [f64], xddd: &mut [f64]) {
        let rest = |p: &[f64], x: &mut [f64], xd: &mut [f64], xdd: &mut [f64], xddd: &mut [f64]| {
            for (o, v) in x.iter_mut().zip(p) {
                *o = *v;
            }
            for v in [xd, xdd, xddd] {
                v.fill(0.0);
            }
        };
        if t.is_nan() || t < 0.0 || self.pieces.is_empty() {
            rest(&self.first, x, xd, xdd, xddd);
            return;
        }
        if t >= self.duration {
            rest(&self.last, x, xd, xdd, xddd);
            return;
        }
        let k = self
            .starts
            .partition_point(|&s| s <= t)
            .saturating_sub(1)
            .min(self.pieces.len() - 1);
        let tau = t - self.starts[k];
        match self.pieces[k] {
            Piece::Line(i) => {
                let Some(p) = self.lines.get(i) else { return };
                let st = p.profile.state_at(tau);
                for (i, (s, u)) in p.start.iter().zip(&p.direction).enumerate() {
                    if let Some(o) = x.get_mut(i) {
                        *o = s + u * st.position;
                    }
                    if let Some(o) = xd.get_mut(i) {
                        *o = u * st.velocity;
                    }
                    if let Some(o) = xdd.get_mut(i) {
                        *o = u * st.acceleration;
                    }
                    if let Some(o) = xddd.get_mut(i) {
                        *o = u * st.jerk;
                    }
                }
            }
            Piece::Blend(i) => {
                let Some(b) = self.blend_pieces.get(i) else {
                    return;
                };
                let s = (tau / b.duration).clamp(0.0, 1.0);
                let w = b.shape.weights_at(s);
                let inv = 1.0 / b.duration;
                let scale = [1.0, inv, inv * inv, inv * inv * inv];
                for (i, (p, (a, c))) in b.start.iter().zip(b.m1.iter().zip(&b.m2)).enumerate() {
                    if let Some(o) = x.get_mut(i) {
                        *o = p + (w[0][0] * a + w[0][1] * c);
                    }
                    if let Some(o) = xd.get_mut(i) {
                        *o = (w[1][0] * a + w[1][1] * c) * scale[1];
                    }
                    if let Some(o) = xdd.get_mut(i) {
                        *o = (w[2][0] * a + w[2][1] * c) * scale[2];
                    }
                    if let Some(o) = xddd.get_mut(i) {
                        *o = (w[3][0] * a + w[3][1] * c) * scale[3];
                    }
                }
            }
        }
    }
}

/// A Cartesian LSwB: the [`Lswb`] of a robot's task vector (position, or position and
/// roll-pitch-yaw carried linearly through segments and blends, (4.3)), with the blend spheres
/// in the position. A [`TaskMotion`], mapped to the joints by
/// [`IkTrajectory`](crate::trajectory::IkTrajectory).
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianLswb {
    task: TaskKind,
    lswb: Lswb,
}

impl CartesianLswb {
    /// Plan through `waypoints` (task vectors of `task`'s dimension) with the Cartesian
    /// `limits` (per axis, or the position's magnitude with `norm`, (4.45)).
    ///
    /// # Errors
    /// [`LswbError`] naming the waypoint, segment or limit concerned.
    pub fn plan(
        task: TaskKind,
        waypoints: &[LswbWaypoint],
        limits: &CartesianLimits,
    ) -> Result<CartesianLswb, LswbError> {
        CartesianLswb::plan_with(task, waypoints, limits, &LswbOptions::default())
    }

    /// [`CartesianLswb::plan`] with [`LswbOptions`] ([`Lswb::plan_with`]).
    ///
    /// For a pose task the orientation is planned as the unit quaternion of each waypoint's
    /// roll-pitch-yaw, its sign chosen so that consecutive waypoints turn the short way
    /// (`q_k·q_{k−1} ≥ 0`): the segments and blends carry the quaternion's four coordinates with
    /// the position (the seven coordinates are one LSwB), and the task's roll, pitch and yaw are
    /// those of the rotation of the (normalised) quaternion at every instant. Their limits enter
    /// the plan as half the smallest roll-pitch-yaw limit per quaternion coordinate (a rotation
    /// at `|ω|` moves the unit quaternion at `|ω|/2`); [`CartesianFit`](super::CartesianFit)
    /// then keeps the rates of the angles themselves within their limits.
    ///
    /// # Errors
    /// As [`Lswb::plan_with`].
    pub fn plan_with(
        task: TaskKind,
        waypoints: &[LswbWaypoint],
        limits: &CartesianLimits,
        options: &LswbOptions,
    ) -> Result<CartesianLswb, LswbError> {
        let limits = LswbLimits::from_cartesian(limits, task.dim())?;
        if task == TaskKind::Position {
            return Ok(CartesianLswb {
                task,
                lswb: Lswb::plan_with(waypoints, &limits, 3, options)?,
            });
        }
        let mut quaternions: Vec<LswbWaypoint> = Vec::with_capacity(waypoints.len());
        let mut last: Option<[f64; 4]> = None;
        for (k, w) in waypoints.iter().enumerate() {
            if w.point.len() != 6 {
                return Err(LswbError::Dimension {
                    waypoint: k,
                    expected: 6,
                    got: w.point.len(),
                });
            }
            let mut q = quaternion_of_rpy([w.point[3], w.point[4], w.point[5]]);
            if let Some(p) = last
                && p.iter().zip(&q).map(|(a, b)| a * b).sum::<f64>() < 0.0
            {
                q = q.map(|v| -v);
            }
            last = Some(q);
            let mut point = w.point[..3].to_vec();
            point.extend_from_slice(&q);
            quaternions.push(LswbWaypoint::new(point, w.blend, w.transition));
        }
        let quarter = |v: &[f64]| {
            let mut out = v[..3].to_vec();
            let least = v[3..].iter().fold(f64::INFINITY, |a, &b| a.min(b));
            out.extend([0.5 * least; 4]);
            out
        };
        let limits = LswbLimits::new(
            &quarter(limits.velocity()),
            &quarter(limits.acceleration()),
            &quarter(limits.jerk()),
            limits.norm(),
            COORDS,
        )?;
        Ok(CartesianLswb {
            task,
            lswb: Lswb::plan_with(&quaternions, &limits, 3, options)?,
        })
    }

    /// The planned motion (for a pose task in position and quaternion coordinates, see
    /// [`CartesianLswb::plan_with`]).
    pub fn lswb(&self) -> &Lswb {
        &self.lswb
    }
}

/// Coordinates of a Cartesian LSwB at most: the position and a quaternion.
const COORDS: usize = 7;

impl CartesianLswb {
    /// Piece `k` (in time order, as [`Lswb::pieces`]) as a task curve of its own parameter
    /// (see [`Lswb::piece_range`]).
    pub fn piece(&self, k: usize) -> CartesianPiece<'_> {
        CartesianPiece { motion: self, k }
    }

    /// The task point of the coordinates `coords` (value and three derivatives, with respect
    /// to time or to a piece's parameter alike): the position as it is, and for a pose task the
    /// roll, pitch and yaw of the quaternion's rotation (NaN rates at gimbal lock).
    fn task_point(&self, coords: &[[f64; COORDS]; 4], out: &mut TaskPathPoint) {
        out.set_kind(self.task);
        for (order, row) in coords.iter().enumerate() {
            out.derivative_mut(order)[..3].copy_from_slice(&row[..3]);
        }
        if self.task == TaskKind::Position {
            return;
        }
        let q: [Jet; 4] = std::array::from_fn(|i| {
            Jet::from_derivatives(
                coords[0][3 + i],
                coords[1][3 + i],
                coords[2][3 + i],
                coords[3][3 + i],
            )
        });
        match rpy_of_quaternion(q) {
            Some(angles) => {
                for (i, a) in angles.iter().enumerate() {
                    for (order, v) in a.derivatives().into_iter().enumerate() {
                        out.derivative_mut(order)[3 + i] = v;
                    }
                }
            }
            None => {
                let [w, x, y, z] = q.map(|j| j.value());
                let rpy = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    w, x, y, z,
                ))
                .euler_angles();
                let rpy = [rpy.0, rpy.1, rpy.2];
                out.derivative_mut(0)[3..].copy_from_slice(&rpy);
                for order in 1..4 {
                    out.derivative_mut(order)[3..].fill(f64::NAN);
                }
            }
        }
    }
}

impl TaskMotion for CartesianLswb {
    fn task(&self) -> TaskKind {
        self.task
    }

    fn phase_times(&self, out: &mut Vec<f64>) {
        self.lswb.phase_times(out);
    }

    fn duration(&self) -> f64 {
        self.lswb.duration()
    }

    fn eval(&self, t: f64, out: &mut TaskPathPoint) {
        let mut buf = [[0.0; COORDS]; 4];
        let [x, xd, xdd, xddd] = &mut buf;
        self.lswb.eval(t, x, xd, xdd, xddd);
        self.task_point(&buf, out);
    }
}

/// One piece of a [`CartesianLswb`] as a task curve of its own parameter: the geometry limit
/// fitting works on (it does not change when the piece is slowed down).
#[derive(Debug, Clone, Copy)]
pub struct CartesianPiece<'a> {
    motion: &'a CartesianLswb,
    k: usize,
}

impl CartesianPiece<'_> {
    /// The parameter range (see [`Lswb::piece_range`]).
    pub fn range(&self) -> (f64, f64) {
        self.motion.lswb.piece_range(self.k)
    }
}

impl TaskCurve for CartesianPiece<'_> {
    fn task(&self) -> TaskKind {
        self.motion.task
    }

    fn eval(&self, u: f64, out: &mut TaskPathPoint) {
        let mut buf = [[0.0; COORDS]; 4];
        let [x, xu, xuu, xuuu] = &mut buf;
        self.motion.lswb.piece_eval(self.k, u, x, xu, xuu, xuuu);
        self.motion.task_point(&buf, out);
    }
}

/// A joint-space LSwB (Sec. 4.4): waypoints, segments and blends in joint space with the joint
/// limits per axis; the blend spheres are in joint coordinates. A [`Trajectory`] directly.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLswb {
    lswb: Lswb,
}

impl JointLswb {
    /// Plan through joint-space `waypoints` with per-joint `limits` (velocity, acceleration and
    /// jerk each required).
    ///
    /// # Errors
    /// [`LswbError`] naming the waypoint, segment or joint concerned.
    pub fn plan(
        waypoints: &[LswbWaypoint],
        limits: &[JointLimits],
    ) -> Result<JointLswb, LswbError> {
        JointLswb::plan_with(waypoints, limits, &LswbOptions::default())
    }

    /// [`JointLswb::plan`] with [`LswbOptions`] ([`Lswb::plan_with`]).
    ///
    /// # Errors
    /// As [`Lswb::plan_with`].
    pub fn plan_with(
        waypoints: &[LswbWaypoint],
        limits: &[JointLimits],
        options: &LswbOptions,
    ) -> Result<JointLswb, LswbError> {
        let limits = LswbLimits::from_joints(limits)?;
        let n = limits.dim();
        Ok(JointLswb {
            lswb: Lswb::plan_with(waypoints, &limits, n, options)?,
        })
    }

    /// The planned motion.
    pub fn lswb(&self) -> &Lswb {
        &self.lswb
    }
}

impl Trajectory for JointLswb {
    type Scratch = ();

    fn duration(&self) -> f64 {
        self.lswb.duration()
    }

    fn dof(&self) -> usize {
        self.lswb.dim()
    }

    fn scratch(&self) {}

    fn joint_state(&self, t: f64, _: &mut (), out: &mut JointState) -> Result<(), MotionError> {
        self.lswb
            .eval(t, &mut out.q, &mut out.qd, &mut out.qdd, &mut out.qddd);
        Ok(())
    }

    fn phase_times(&self, out: &mut Vec<f64>) {
        self.lswb.phase_times(out);
    }
}
