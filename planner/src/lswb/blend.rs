//! The Lloyd–Hayward blend between two linear segments, thesis Sec. 4.2.2, (4.17)–(4.39).
//!
//! Around a waypoint `p₂` with radius `ε` the blend runs from `p_a = p₂ − ε u₁` to
//! `p_b = p₂ + ε u₂` (4.17), `u₁`, `u₂` the directions of the incoming and outgoing segment,
//! in the non-dimensional time `s = (t − t₁)/(2τ) ∈ [0, 1]` (4.19). With the virtual lines
//! `x₁(s) = b₁ + m₁ s` (4.20) and `x₂(s) = b₂ + m₂ s` (4.21), `α(s) = 6s⁵ − 15s⁴ + 10s³`
//! (4.23), `β(s) = s⁶ − 3s⁵ + 3s⁴ − s³` (4.29, k = 1), `v_d = m₂ − m₁` and the acceleration
//! compensation `κ = 15/2` (4.31), the blend with start and halt parameters `s_s`, `s_h` is
//! (4.33)
//!
//! `x(s) = x₁(s) + α(x₁(s_h) − x₁(s)) + α(x₂(s) − x₂(s_s)) − κβ v_d + (x₁(½) − x₁(s_h))`.
//!
//! The blend is symmetric (equal begin and end speed `v`, Sec. 4.2.2), which forces
//! `s_s = 1 − s_h`; the boundary conditions (4.18) (position `p_a`/`p_b`, velocity `v u₁`/`v u₂`,
//! zero acceleration at both ends) then give `m₁ = (ε/s_h) u₁`, `m₂ = (ε/s_h) u₂`, and with
//! `h = s_h`:
//!
//! `x(s) = p_a + (ε/h)·(c₁(s) u₁ + c₂(s) u₂)`,
//! `c₁(s) = s + α(s)(h − s) + κβ(s)`, `c₂(s) = α(s)(s − 1 + h) − κβ(s)`,
//!
//! travelled in the blend time `2τ = ε/(h v)`. So `ẋ = v·G'(s)`, `ẍ = v²(h/ε)·G''(s)`,
//! `x⃛ = v³(h/ε)²·G'''(s)` with `G = c₁ u₁ + c₂ u₂`: each component is a fixed polynomial in
//! `s` times a power of the speed.
//!
//! * **NORMAL** (`s_s = s_h = ½`, the blend (4.32)): `c₁ = s − g`, `c₂ = g` with
//!   `g(s) = α(s)(s − ½) − κβ(s)`, increasing from 0 to ½ with `g' ∈ [0, 1]`, `g'' ∈ [0, 5/4]`,
//!   `|g'''| ≤ 15` (at the ends). The path lies in the triangle `p_a, p₂, p_b` (coefficients of
//!   `u₂` between 0 and those of `u₁`, which stay at most ε), and the acceleration `g''·(u₂ − u₁)`
//!   and jerk point along `u₂ − u₁`, so (4.34) and (4.37) are the exact magnitudes:
//!   `a = 5v²/(4ε)·cos(θ/2)`, `j = 15v³/(2ε²)·cos(θ/2)` with `cos θ = −u₁·u₂` (4.35).
//! * **SPECIAL** (`s_h = ½ − κ/32 = 17/64`, `s_s = 47/64`): the halt parameter for which
//!   `x(½) = p₂`, i.e. `c₂(½) = ½(h − ½) + κ/64 = 0`: the blend passes exactly through the
//!   waypoint (leaving the triangle slightly on the far side of `p₂`), still inside the sphere.
//!
//! **Speed bound** (4.34)–(4.39). The blend speed `v` (the end velocity of the segment before,
//! the begin velocity of the one after) must keep every limit inside the blend. Rather than the
//! magnitude bounds (4.36)/(4.38), which are exact only for NORMAL with a norm limit, the peaks
//! `P_n = max_s |G⁽ⁿ⁾_k(s)|` of each limited component (or of the translational magnitude) are
//! computed exactly from the polynomials ([`crate::numeric::poly`]; closed form for NORMAL), and
//!
//! `v ≤ v_max,k / P₁`, `v ≤ √(a_max,k ε / (h P₂))`, `v ≤ ∛(j_max,k ε² / (h² P₃))`,
//!
//! the smallest over the axes ([`BlendBounds`]). Per-axis limits allow more speed than the
//! magnitude bound: `|u₂,k − u₁,k| ≤ |u₂ − u₁|`.

use super::limits::LswbLimits;
use super::waypoints::Transition;
use crate::numeric::poly::Poly;

/// Acceleration compensation `κ`: the Lloyd–Hayward optimum `15/2` of the average squared
/// acceleration (4.30)–(4.32), the thesis's value and the default.
pub const KAPPA: f64 = 7.5;

/// Smallest acceleration compensation accepted: below `5`, `g'` turns negative at the blend's
/// ends and the NORMAL blend would leave its triangle.
pub const KAPPA_MIN: f64 = 5.0;

/// Halt parameter `s_h` of the SPECIAL shape, `½ − κ/32 = 17/64`: the blend passes through the
/// waypoint at `s = ½` (see the module docs).
pub const SPECIAL_HALT: f64 = 0.5 - KAPPA / 32.0;

/// Peak of `g''` on `[0, 1]` for NORMAL (at `s = (3 ∓ √3)/6`): the `5/4` of (4.34).
pub const NORMAL_ACCELERATION_PEAK: f64 = 1.25;

/// Peak of `|g'''|` on `[0, 1]` for NORMAL (at both ends): the `15` of (4.37).
pub const NORMAL_JERK_PEAK: f64 = 15.0;

/// `α(s) = 6s⁵ − 15s⁴ + 10s³`, thesis (4.23).
pub fn alpha(s: f64) -> f64 {
    s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
}

/// `β(s) = s⁶ − 3s⁵ + 3s⁴ − s³ = s³(s − 1)³`, thesis (4.29) with `k = 1`.
pub fn beta(s: f64) -> f64 {
    let t = s * (s - 1.0);
    t * t * t
}

/// `cos θ = −(p₂ − p_a)·(p_b − p₂)/ε² = −u₁·u₂`, thesis (4.35) (`θ` the angle at the waypoint
/// between the two segments: π for a straight pass, 0 for a reversal).
pub fn cos_theta(u1: &[f64], u2: &[f64]) -> f64 {
    -u1.iter().zip(u2).map(|(a, b)| a * b).sum::<f64>()
}

/// Peak acceleration magnitude of a NORMAL blend at speed `speed`, thesis (4.34).
pub fn peak_acceleration(speed: f64, radius: f64, cos_theta: f64) -> f64 {
    5.0 * speed * speed / (4.0 * radius) * ((1.0 + cos_theta) / 2.0).max(0.0).sqrt()
}

/// Blend speed at which a NORMAL blend reaches the acceleration magnitude `amax`, thesis (4.36).
pub fn speed_bound_acceleration(amax: f64, radius: f64, cos_theta: f64) -> f64 {
    (4.0 * amax * radius / (5.0 * ((1.0 + cos_theta) / 2.0).max(0.0).sqrt())).sqrt()
}

/// Peak jerk magnitude of a NORMAL blend at speed `speed`, thesis (4.37) (at its start and end).
pub fn peak_jerk(speed: f64, radius: f64, cos_theta: f64) -> f64 {
    15.0 * speed.powi(3) / (2.0 * radius * radius) * ((1.0 + cos_theta) / 2.0).max(0.0).sqrt()
}

/// Blend speed at which a NORMAL blend reaches the jerk magnitude `jmax`, thesis (4.38)
/// (`cos(θ/2) = √((1 + cos θ)/2)`).
pub fn speed_bound_jerk(jmax: f64, radius: f64, cos_theta: f64) -> f64 {
    (2.0 * jmax * radius * radius / (15.0 * ((1.0 + cos_theta) / 2.0).max(0.0).sqrt())).cbrt()
}

/// The transition shape, by its start and halt parameters `s_s = 1 − s_h` and `s_h` of (4.33)
/// (Sec. 4.3: NORMAL or SPECIAL) and the acceleration compensation `κ` (4.32).
///
/// `κ = 15/2` (the thesis) minimises the average squared acceleration (4.30), but puts a jerk of
/// `15` (in `g'''`) at both ends of the blend, so the blend speed is mostly bounded by the jerk
/// limit (4.38). Any `κ ∈ [5, 15/2]` keeps NORMAL inside its triangle and SPECIAL through the
/// waypoint (with `s_h = ½ − κ/32`), and a smaller `κ` trades end jerk (`6κ − 30`) for
/// acceleration: e.g. `κ = 11/2` lowers the jerk peak to about 4.8 at 1.35 times the peak
/// acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendShape {
    halt: f64,
    kappa: f64,
    /// `c₁, c₂` and their first three derivatives in `s`.
    weights: [[Poly; 4]; 2],
}

impl BlendShape {
    /// The shape with halt parameter `s_h = halt` (in `(0, 1)`; `s_s = 1 − s_h`) and the
    /// thesis's `κ = 15/2`.
    pub fn with_halt(halt: f64) -> BlendShape {
        BlendShape::with(halt, KAPPA)
    }

    /// The shape with halt parameter `s_h = halt` and acceleration compensation `kappa`: the
    /// weights `c₁`, `c₂` of the module docs from (4.23), (4.29), (4.33).
    pub fn with(halt: f64, kappa: f64) -> BlendShape {
        let h = halt;
        // α = 10s³ − 15s⁴ + 6s⁵; s·α = 10s⁴ − 15s⁵ + 6s⁶; β = −s³ + 3s⁴ − 3s⁵ + s⁶.
        let alpha = [0.0, 0.0, 0.0, 10.0, -15.0, 6.0, 0.0];
        let s_alpha = [0.0, 0.0, 0.0, 0.0, 10.0, -15.0, 6.0];
        let beta = [0.0, 0.0, 0.0, -1.0, 3.0, -3.0, 1.0];
        let mut c1 = [0.0; 7];
        let mut c2 = [0.0; 7];
        for i in 0..7 {
            let s = if i == 1 { 1.0 } else { 0.0 };
            c1[i] = s + h * alpha[i] - s_alpha[i] + kappa * beta[i];
            c2[i] = s_alpha[i] - (1.0 - h) * alpha[i] - kappa * beta[i];
        }
        let chain = |c: &[f64]| {
            let p0 = Poly::new(c);
            let p1 = p0.derivative();
            let p2 = p1.derivative();
            let p3 = p2.derivative();
            [p0, p1, p2, p3]
        };
        BlendShape {
            halt,
            kappa,
            weights: [chain(&c1), chain(&c2)],
        }
    }

    /// NORMAL: `s_s = s_h = ½`, inside the triangle `p_a, p₂, p_b` (the blend (4.32)).
    pub fn normal() -> BlendShape {
        BlendShape::with_halt(0.5)
    }

    /// SPECIAL: `s_h = 17/64`, `s_s = 47/64`, through the waypoint ([`SPECIAL_HALT`]).
    pub fn special() -> BlendShape {
        BlendShape::with_halt(SPECIAL_HALT)
    }

    /// The shape of a transition type (Sec. 4.3) with the thesis's `κ`.
    pub fn of(transition: Transition) -> BlendShape {
        BlendShape::of_with(transition, KAPPA)
    }

    /// The shape of a transition type with acceleration compensation `kappa`: NORMAL
    /// `s_h = ½`, SPECIAL `s_h = ½ − κ/32` (through the waypoint).
    pub fn of_with(transition: Transition, kappa: f64) -> BlendShape {
        match transition {
            Transition::Normal => BlendShape::with(0.5, kappa),
            Transition::Special => BlendShape::with(0.5 - kappa / 32.0, kappa),
        }
    }

    /// Acceleration compensation `κ`.
    pub fn kappa(&self) -> f64 {
        self.kappa
    }

    /// Halt parameter `s_h`.
    pub fn halt(&self) -> f64 {
        self.halt
    }

    /// Start parameter `s_s = 1 − s_h`.
    pub fn start(&self) -> f64 {
        1.0 - self.halt
    }

    /// Whether this is the NORMAL shape (`s_h = ½`).
    pub fn is_normal(&self) -> bool {
        self.halt == 0.5
    }

    /// NORMAL with the thesis's `κ`, whose peaks are the closed forms (4.34), (4.37).
    fn closed_form(&self) -> bool {
        self.halt == 0.5 && self.kappa == KAPPA
    }

    /// The weight polynomials: `weights(0)` = `[c₁, c₁', c₁'', c₁''']`, `weights(1)` for `c₂`.
    pub fn weights(&self, which: usize) -> &[Poly; 4] {
        &self.weights[which.min(1)]
    }

    /// `c₁⁽ⁿ⁾(s)` and `c₂⁽ⁿ⁾(s)` for `n = 0..=3`.
    #[inline]
    pub fn weights_at(&self, s: f64) -> [[f64; 2]; 4] {
        let [a, b] = &self.weights;
        [
            [a[0].eval(s), b[0].eval(s)],
            [a[1].eval(s), b[1].eval(s)],
            [a[2].eval(s), b[2].eval(s)],
            [a[3].eval(s), b[3].eval(s)],
        ]
    }

    /// `max_s |(c₁⁽ⁿ⁾ a + c₂⁽ⁿ⁾ b)(s)|` for one component with direction entries `a = u₁,k`,
    /// `b = u₂,k`, derivative order `n = 1..=3`.
    pub fn component_peak(&self, order: usize, a: f64, b: f64) -> f64 {
        let order = order.clamp(1, 3);
        if self.closed_form() {
            // G⁽ⁿ⁾ = u₁ δₙ₁ + g⁽ⁿ⁾ (u₂ − u₁): affine in g⁽ⁿ⁾, whose range is known.
            return match order {
                1 => a.abs().max(b.abs()),
                2 => NORMAL_ACCELERATION_PEAK * (b - a).abs(),
                _ => NORMAL_JERK_PEAK * (b - a).abs(),
            };
        }
        Poly::combine(a, &self.weights[0][order], b, &self.weights[1][order]).max_abs_unit()
    }

    /// `max_s ‖c₁⁽ⁿ⁾ a + c₂⁽ⁿ⁾ b‖` for vectors `a = u₁[..m]`, `b = u₂[..m]` (the magnitude of the
    /// translational part), order `n = 1..=3`.
    pub fn magnitude_peak(&self, order: usize, a: &[f64], b: &[f64]) -> f64 {
        let order = order.clamp(1, 3);
        let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>();
        let (aa, ab, bb) = (dot(a, a), dot(a, b), dot(b, b));
        if self.closed_form() {
            let diff = (aa - 2.0 * ab + bb).max(0.0).sqrt();
            return match order {
                1 => aa.max(bb).sqrt(),
                2 => NORMAL_ACCELERATION_PEAK * diff,
                _ => NORMAL_JERK_PEAK * diff,
            };
        }
        let (p, q) = (&self.weights[0][order], &self.weights[1][order]);
        // ‖c₁ a + c₂ b‖² = c₁²|a|² + 2c₁c₂ a·b + c₂²|b|².
        let pp = p.mul(p);
        let pq = p.mul(q);
        let qq = q.mul(q);
        let sq = Poly::combine(1.0, &Poly::combine(aa, &pp, 2.0 * ab, &pq), bb, &qq);
        sq.max_unit().max(0.0).sqrt()
    }
}

/// Upper bounds on the blend speed from each kind of limit, thesis (4.34)–(4.39) evaluated on
/// the exact peaks of the blend (see the module docs). `f64::INFINITY` where a kind does not
/// bound it (e.g. no acceleration on a straight pass).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendBounds {
    /// From the velocity limits (the speed inside the blend).
    pub velocity: f64,
    /// From the acceleration limits ((4.36), exact per axis).
    pub acceleration: f64,
    /// From the jerk limits ((4.38), exact per axis).
    pub jerk: f64,
}

impl BlendBounds {
    /// `min` of the three, (4.39).
    pub fn speed(&self) -> f64 {
        self.velocity.min(self.acceleration).min(self.jerk)
    }

    /// Which limit gives [`BlendBounds::speed`].
    pub fn binding(&self) -> SpeedLimit {
        let s = self.speed();
        if s == self.jerk {
            SpeedLimit::Jerk
        } else if s == self.acceleration {
            SpeedLimit::Acceleration
        } else {
            SpeedLimit::Velocity
        }
    }
}

/// What set a blend's speed (for the report of which limit is active where).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpeedLimit {
    /// The velocity limit inside the blend.
    Velocity,
    /// The acceleration limit inside the blend (4.36).
    Acceleration,
    /// The jerk limit inside the blend (4.38).
    Jerk,
    /// The segment before is too short to accelerate to the blend's bound (Fig. 4.3: end
    /// velocity redefined).
    Accelerate,
    /// The segment after is too short to decelerate from the blend's bound (Fig. 4.3: begin
    /// velocity redefined, previous segment recalculated).
    Decelerate,
    /// Slowed down below its own bound for limits of another space (the joint limits of a
    /// Cartesian motion, [`Slowdown`](super::Slowdown)).
    Slowed,
}

impl SpeedLimit {
    /// A short name for reports.
    pub fn as_str(self) -> &'static str {
        match self {
            SpeedLimit::Velocity => "velocity",
            SpeedLimit::Acceleration => "acceleration",
            SpeedLimit::Jerk => "jerk",
            SpeedLimit::Accelerate => "accelerate (segment before too short)",
            SpeedLimit::Decelerate => "decelerate (segment after too short)",
            SpeedLimit::Slowed => "slowed for joint limits",
        }
    }
}

/// The speed bounds of a blend of `shape` and radius `radius` between the directions `u1` and
/// `u2` (length `limits.dim()`; unit length in the sphere's coordinates), thesis (4.34)–(4.39)
/// on the exact peaks (see the module docs). Axes past the shorter of the two directions or of
/// the limits are ignored.
pub fn speed_bounds(
    shape: &BlendShape,
    radius: f64,
    u1: &[f64],
    u2: &[f64],
    limits: &LswbLimits,
) -> BlendBounds {
    let h = shape.halt();
    let nd = limits.norm_dims().min(u1.len());
    let lims = [limits.velocity(), limits.acceleration(), limits.jerk()];
    let mut out = [f64::INFINITY; 3];
    for (n, (bound, lim)) in out.iter_mut().zip(lims).enumerate() {
        let order = n + 1;
        let from_peak = |peak: f64, limit: f64| -> f64 {
            if peak.is_nan() || peak <= 0.0 || !limit.is_finite() {
                return f64::INFINITY;
            }
            match order {
                1 => limit / peak,
                2 => (limit * radius / (h * peak)).sqrt(),
                _ => (limit * radius * radius / (h * h * peak)).cbrt(),
            }
        };
        if nd > 0
            && let Some(&l) = lim.first()
            && u2.len() >= nd
        {
            let peak = shape.magnitude_peak(order, &u1[..nd], &u2[..nd]);
            *bound = bound.min(from_peak(peak, l));
        }
        for (k, (&a, &b)) in u1.iter().zip(u2).enumerate().skip(nd) {
            if let Some(&l) = lim.get(k) {
                *bound = bound.min(from_peak(shape.component_peak(order, a, b), l));
            }
        }
    }
    BlendBounds {
        velocity: out[0],
        acceleration: out[1],
        jerk: out[2],
    }
}
