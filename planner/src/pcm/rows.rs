//! The limits of one knot in path coordinates, as plain data (thesis (5.9)–(5.46)).
//!
//! With `x = ṡ²` and `u = s̈`, every limited coordinate `y(s)` (a joint, or a task axis) moves
//! by the exact chain rule
//!
//! * `ẏ = y_s ṡ`
//! * `ÿ = y_s u + y_ss x`
//! * `y⃛ = y_s s⃛ + 3 y_ss ṡ s̈ + y_sss ṡ³`
//!
//! so a velocity limit bounds `x` alone, an acceleration limit is a linear row in `(x, u)` (a
//! second-order cone on a magnitude), and a jerk limit is not convex in `(x, u)`: its
//! coefficients are kept as they are for the jerk-limited optimiser.

/// What a row limits: which coordinate, which derivative.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RowSource {
    /// Joint `j` (0-based).
    Joint(usize),
    /// Task axis `i` (0-based: x, y, z, then roll, pitch, yaw).
    TaskAxis(usize),
    /// The magnitude of the task position (x, y, z).
    TaskNorm,
    /// The next knot's controllable set (reachability analysis), not a limit of the job.
    NextKnot,
}

/// `lo ≤ a·u + b·x ≤ hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearRow {
    /// Coefficient of `u = s̈`.
    pub a: f64,
    /// Coefficient of `x = ṡ²`.
    pub b: f64,
    /// Lower bound (may be `-∞`).
    pub lo: f64,
    /// Upper bound (may be `+∞`).
    pub hi: f64,
    /// The limit it comes from.
    pub source: RowSource,
}

/// `‖a·u + b·x‖₂ ≤ limit` (a magnitude limit on the task position's acceleration).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConeRow {
    /// Coefficients of `u` (`P_s`).
    pub a: [f64; 3],
    /// Coefficients of `x` (`P_ss`).
    pub b: [f64; 3],
    /// The limit (> 0).
    pub limit: f64,
    /// The limit it comes from.
    pub source: RowSource,
}

/// A jerk limit on one coordinate: `|y_s s⃛ + 3 y_ss ṡ s̈ + y_sss ṡ³| ≤ limit`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JerkRow {
    /// `y_s`, the coefficient of `s⃛`.
    pub s: f64,
    /// `3 y_ss`, the coefficient of `ṡ s̈`.
    pub ss3: f64,
    /// `y_sss`, the coefficient of `ṡ³`.
    pub sss: f64,
    /// The limit (> 0).
    pub limit: f64,
    /// The limit it comes from.
    pub source: RowSource,
}

/// A jerk limit on the task position's magnitude:
/// `‖P_s s⃛ + 3 P_ss ṡ s̈ + P_sss ṡ³‖ ≤ limit`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JerkConeRow {
    /// `P_s`.
    pub s: [f64; 3],
    /// `3 P_ss`.
    pub ss3: [f64; 3],
    /// `P_sss`.
    pub sss: [f64; 3],
    /// The limit (> 0).
    pub limit: f64,
    /// The limit it comes from.
    pub source: RowSource,
}

/// Every limit at one knot, in path coordinates.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct KnotRows {
    /// The knot's path parameter.
    pub s: f64,
    /// The velocity rows folded into one bound: `x ≤ x_max` (`+∞` when nothing bounds it).
    pub x_max: f64,
    /// Which velocity limit gives `x_max` (`None` when nothing bounds it).
    pub x_max_source: Option<RowSource>,
    /// The acceleration rows that are linear in `(x, u)`.
    pub linear: Vec<LinearRow>,
    /// The acceleration rows that are cones (magnitude limits).
    pub cones: Vec<ConeRow>,
    /// The jerk rows per coordinate.
    pub jerk: Vec<JerkRow>,
    /// The jerk rows on a magnitude.
    pub jerk_cones: Vec<JerkConeRow>,
}

impl KnotRows {
    /// No limits at `s` yet.
    pub fn new(s: f64) -> KnotRows {
        KnotRows {
            s,
            x_max: f64::INFINITY,
            ..KnotRows::default()
        }
    }
}
