//! Linear segments with blends (LSwB), thesis Chapter 4: Sec. 4.2.2 (blends, (4.17)–(4.39)),
//! Sec. 4.3 (algorithm structure, (4.40)–(4.46), Fig. 4.3) and Sec. 4.4 (joint space).
//!
//! The user gives waypoints with blend sphere radii and a transition shape; the motion runs on
//! straight lines between them and, inside each sphere, on a blend that never leaves it:
//!
//! 1. **Check waypoints** ([`check_waypoints`]): first and last point and zero-radius points are
//!    stops; coincident points are merged (the larger radius goes); intersecting spheres are
//!    shrunk in their original ratio (4.40)–(4.43). Every change is an [`Adjustment`].
//! 2. **Determine ptp** ([`Segment`], [`plan_speeds`]): each line from the end of one blend to
//!    the start of the next is a time-optimal 1-D profile (Sec. 4.2.1) with begin and end
//!    velocity, its limits from the per-axis limits (4.44)–(4.46). When a segment cannot reach
//!    its velocities the begin or end velocity is redefined and, for the begin velocity, the
//!    previous segment recalculated (Fig. 4.3).
//! 3. **Determine blend** ([`BlendShape`], [`speed_bounds`]): the Lloyd–Hayward convex
//!    combination (4.33) with κ = 15/2, NORMAL (inside the triangle `p_a, p₂, p_b`) or SPECIAL
//!    (through the waypoint), its speed bounded by acceleration and jerk (4.34)–(4.39) — on the
//!    exact per-axis peaks of the blend polynomials, so that no limit is exceeded and no speed is
//!    given away.
//!
//! The result, [`Lswb`], is generic over the dimension: [`CartesianLswb`] carries a task vector
//! (position, or position and roll-pitch-yaw moving linearly with the position (4.3)) and is a
//! [`TaskMotion`](crate::trajectory::TaskMotion) for [`IkTrajectory`](crate::trajectory::IkTrajectory);
//! [`JointLswb`] is the joint-space form (Sec. 4.4) and a
//! [`Trajectory`](crate::trajectory::Trajectory). Position, velocity and acceleration are
//! continuous everywhere (pieces meet with equal velocity and zero acceleration), the jerk is
//! bounded, and evaluation is exact and allocation-free.
//!
//! Beyond the thesis: [`CartesianFit`] keeps a Cartesian LSwB within the robot's joint limits
//! too (slowing only the pieces that need it), and [`LswbOptions::kappa`] allows an acceleration
//! compensation below the thesis's `15/2` (any `κ ∈ [5, 15/2]` keeps the shapes' geometry; a
//! smaller one lowers the blends' end jerk, which bounds most blend speeds at `15/2`).
//!
//! ```
//! use trajgen::lswb::{Lswb, LswbLimits, LswbWaypoint, Transition};
//!
//! // A square corner in the plane, 0.1 m blend radius, per-axis limits.
//! let wps = [
//!     LswbWaypoint::new(vec![0.0, 0.0], 0.0, Transition::Normal),
//!     LswbWaypoint::new(vec![0.5, 0.0], 0.1, Transition::Normal),
//!     LswbWaypoint::new(vec![0.5, 0.5], 0.0, Transition::Normal),
//! ];
//! let limits = LswbLimits::new(&[0.45], &[2.5], &[25.0], false, 2)?;
//! let motion = Lswb::plan(&wps, &limits, 2)?;
//! let (mut x, mut v, mut a, mut j) = ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]);
//! motion.eval(motion.duration(), &mut x, &mut v, &mut a, &mut j);
//! assert!((x[0] - 0.5).abs() < 1e-12 && (x[1] - 0.5).abs() < 1e-12);
//! assert_eq!(motion.blends().len(), 1);
//! # Ok::<(), trajgen::lswb::LswbError>(())
//! ```

mod blend;
mod error;
mod fit;
mod limits;
mod motion;
mod segment;
mod waypoints;

pub use crate::numeric::poly::{MAX_DEGREE, Poly};
pub use blend::{
    BlendBounds, BlendShape, KAPPA, KAPPA_MIN, NORMAL_ACCELERATION_PEAK, NORMAL_JERK_PEAK,
    SPECIAL_HALT, SpeedLimit, alpha, beta, cos_theta, peak_acceleration, peak_jerk,
    speed_bound_acceleration, speed_bound_jerk, speed_bounds,
};
pub use error::LswbError;
pub use fit::{
    CartesianFit, FIT_ROUNDS, FIT_TARGET, FIT_TRIGGER, GRID_INTERVALS, JointFit, SLOWDOWN_SPAN,
    SlowedPiece, UNFITTABLE_RATIO, plan_cartesian,
};
pub use limits::LswbLimits;
pub use motion::{
    BlendReport, CartesianLswb, CartesianPiece, JointLswb, Lswb, LswbOptions, PieceKind, PieceSpan,
    SegmentReport, Slowdown,
};
pub use segment::{Segment, SpeedPlan, plan_speeds};
pub use waypoints::{
    Adjustment, COINCIDENT_TOLERANCE, CheckedWaypoint, CheckedWaypoints, LswbWaypoint,
    MIN_BLEND_SHARE, STOP_SHARE, Transition, check_waypoints,
};
