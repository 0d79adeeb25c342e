//! A motion too long to sample, refused at the limit that sets its pace.
//!
//! A plan samples at most [`MAX_SAMPLES`] rows on the job's grid. A motion longer than that —
//! a limit orders of magnitude below the task's scale: `velocity = 1e-9` m/s over 0.36 m takes
//! 3.6e8 s — is refused before its verification, at the key of the limit it runs at. The
//! motion is evaluated at [`PACE_INSTANTS`] instants spread over its duration (joint
//! derivatives from the trajectory, task derivatives from them through the kinematics, as the
//! checker takes them), and every limited joint's and task axis's velocity, acceleration and
//! jerk is compared with its limit (with `norm`, the magnitude of the position's). The limit
//! reached (ratio at least [`AT_LIMIT`]) at the most instants sets the pace; on a tie the one
//! met first in the order joints, then task axes, each by velocity, acceleration, jerk (the
//! result depends on the motion alone).

use super::error::{PlanError, PlanErrorKind};
use crate::Kinematics;
use crate::check::shortest_ramp;
use crate::io::job::Job;
use crate::limits::{Limits, cartesian_axis};
use crate::numeric::Num;
use crate::trajectory::{
    MAX_SAMPLES, SampleError, SampleGrid, Trajectory, sample_at, task_derivatives,
};

/// Instants at which a motion too long to sample is evaluated to find its pace.
const PACE_INSTANTS: usize = 1001;

/// The ratio `|value| / limit` from which a limit counts as reached.
const AT_LIMIT: f64 = 0.99;

/// The derivative orders, with their job keys.
const ORDERS: [&str; 3] = ["velocity", "acceleration", "jerk"];

/// Task axis names, in the order of the task vector.
const AXES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];

/// What a limit bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Bounded {
    /// Joint `j` (0-based).
    Joint(usize),
    /// Task axis `i`.
    TaskAxis(usize),
    /// The magnitude of the position (`norm = true`).
    TaskNorm,
}

/// One limit and how often the motion reaches it.
#[derive(Debug, Clone, Copy)]
struct Reached {
    bounded: Bounded,
    /// 0 velocity, 1 acceleration, 2 jerk.
    order: usize,
    limit: f64,
    instants: usize,
}

/// Refuse a motion with more than [`MAX_SAMPLES`] samples on the job's grid at the key of
/// the limit that sets its pace (see the module docs); `Ok` for any other motion (other
/// sampling problems are the verification's to report).
pub(super) fn check_sample_count<T, K>(
    job: &Job,
    motion: &T,
    robot: &K,
    limits: &Limits,
) -> Result<(), PlanError>
where
    T: Trajectory + Sync + ?Sized,
    K: Kinematics + ?Sized,
{
    let duration = motion.duration();
    let rate = job.sample_rate;
    let samples = match SampleGrid::new(duration, rate) {
        Err(SampleError::TooManySamples { samples, .. }) => samples,
        _ => return Ok(()),
    };
    let head = format!(
        "the motion takes {} s under its limits: at sample_rate = {} Hz that is {} samples, \
         more than the {MAX_SAMPLES} a plan holds",
        Num(duration),
        Num(rate),
        Num(samples)
    );
    // The slowest rate the check accepts (a quarter of the shortest ramp between samples):
    // where the motion fits the plan at some rate from it up, the rate asked is the cause.
    let names = crate::io::csv::task_column_names(robot.task());
    let slowest =
        shortest_ramp(robot.dof(), names, limits).map_or(0.0, |r| 1.0 / r.longest_interval());
    let fastest = MAX_SAMPLES.saturating_sub(2) as f64 / duration;
    if slowest <= fastest {
        return Err(PlanError::new(
            PlanErrorKind::Sampling,
            format!(
                "{head}: sample at {} Hz or slower{}",
                Num(fastest.floor()),
                if slowest > 0.0 {
                    format!(
                        " (and at {} Hz or faster, for the check)",
                        Num(slowest.ceil())
                    )
                } else {
                    String::new()
                }
            ),
        )
        .at_key("sample_rate"));
    }
    let error = match pace(motion, robot, limits) {
        Some(r) => {
            let order = ORDERS[r.order];
            let (key, what, given) = match r.bounded {
                Bounded::Joint(j) => (
                    format!("limits.joint.{order}"),
                    format!("joint {} ({})", j + 1, robot.joint_name(j)),
                    joint_limit_given(job, r.order),
                ),
                Bounded::TaskAxis(i) => (
                    format!("limits.cartesian.{order}"),
                    format!("task axis {}", AXES.get(i).copied().unwrap_or("?")),
                    job.cartesian.is_some(),
                ),
                Bounded::TaskNorm => (
                    format!("limits.cartesian.{order}"),
                    "the magnitude of the tool's position".to_string(),
                    job.cartesian.is_some(),
                ),
            };
            let source = if given { "" } else { " (the robot file's)" };
            PlanError::new(
                PlanErrorKind::Sampling,
                format!(
                    "{head}; it runs at the {order} limit of {what}, {}{source}, {:.0} % of \
                     the time: raise that limit",
                    Num(r.limit),
                    100.0 * r.instants as f64 / PACE_INSTANTS as f64
                ),
            )
            .at_key(key)
        }
        None => PlanError::new(
            PlanErrorKind::Sampling,
            format!("{head}: lower sample_rate, or raise the limits"),
        )
        .at_key("sample_rate"),
    };
    Err(error)
}

/// Whether the job itself gives the joint limit of derivative order `order`.
fn joint_limit_given(job: &Job, order: usize) -> bool {
    [
        &job.joint.velocity,
        &job.joint.acceleration,
        &job.joint.jerk,
    ][order]
        .is_some()
}

/// The limit the motion reaches at the most instants (see the module docs), if it reaches any.
fn pace<T, K>(motion: &T, robot: &K, limits: &Limits) -> Option<Reached>
where
    T: Trajectory + Sync + ?Sized,
    K: Kinematics + ?Sized,
{
    let duration = motion.duration();
    let times = (0..PACE_INSTANTS)
        .map(|k| duration * (k as f64 + 0.5) / PACE_INSTANTS as f64)
        .collect();
    let samples = sample_at(motion, robot, times).ok()?;
    let task = task_derivatives(&samples, robot);
    let (n, m) = (samples.dof(), samples.task_dim());
    let mut reached: Vec<Reached> = Vec::new();
    let mut offer =
        |bounded: Bounded, order: usize, limit: Option<f64>, value: &dyn Fn(usize) -> f64| {
            let Some(limit) = limit.filter(|l| l.is_finite() && *l > 0.0) else {
                return;
            };
            let instants = (0..samples.len())
                .filter(|&k| value(k).abs() >= AT_LIMIT * limit)
                .count();
            reached.push(Reached {
                bounded,
                order,
                limit,
                instants,
            });
        };
    for j in 0..n {
        let l = limits.joint_axis(j).as_array();
        offer(Bounded::Joint(j), 0, l[0], &|k| samples.qd(k)[j]);
        offer(Bounded::Joint(j), 1, l[1], &|k| samples.qdd(k)[j]);
        offer(Bounded::Joint(j), 2, l[2], &|k| samples.qddd(k)[j]);
    }
    if let Some(c) = &limits.cartesian {
        let first = if c.norm && m >= 3 {
            let l = cartesian_axis(c, 0).as_array();
            let magnitude = |v: &[f64]| v[0].hypot(v[1]).hypot(v[2]);
            offer(Bounded::TaskNorm, 0, l[0], &|k| magnitude(task.xd(k)));
            offer(Bounded::TaskNorm, 1, l[1], &|k| magnitude(task.xdd(k)));
            offer(Bounded::TaskNorm, 2, l[2], &|k| magnitude(task.xddd(k)));
            3
        } else {
            0
        };
        for i in first..m {
            let l = cartesian_axis(c, i).as_array();
            offer(Bounded::TaskAxis(i), 0, l[0], &|k| task.xd(k)[i]);
            offer(Bounded::TaskAxis(i), 1, l[1], &|k| task.xdd(k)[i]);
            offer(Bounded::TaskAxis(i), 2, l[2], &|k| task.xddd(k)[i]);
        }
    }
    reached
        .into_iter()
        .filter(|r| r.instants > 0)
        .fold(None, |best: Option<Reached>, r| match best {
            Some(b) if b.instants >= r.instants => Some(b),
            _ => Some(r),
        })
}
