//! Where a Cartesian motion starts, which joints a redundant arm holds, and the branches tried
//! when the one continued from the start cannot hold the task inside the joint ranges.
//!
//! * **Start.** `start_joints` of the job, else the robot file's `home`, else the first of a
//!   fixed list of configurations ([`default_start`]) whose task Jacobian is not singular: every
//!   joint at 0 moved into its range, then that configuration with the joints turned by
//!   ±0.5 rad in a fixed pattern. Inverse kinematics of the first waypoint starts there and picks
//!   the arm's branch (elbow up or down, wrist flipped or not).
//! * **Redundancy** (n > m). `hold_joints` of the job, else the n − m joints chosen greedily so
//!   that the Jacobian at the start without their columns is best conditioned. They are held at
//!   their start value (an extended task), so the joints are a function of the tool's path alone.
//! * **Branches** ([`branch_seeds`]). When the branch continued from the start cannot reach the
//!   task inside the joint ranges (a target reachable only past a joint limit, or a branch flip),
//!   the planner solves the first waypoint from a fixed set of seeds (the start, and 64 points
//!   of the Halton sequence in the joint ranges, unlimited joints in [−π, π]), keeps the distinct
//!   solutions, and plans from each in order of distance to the start: the first that holds the
//!   whole task is taken, with a note. If none does, the first failure is reported (it names the
//!   joint, the waypoint and where along the motion).

use crate::ik::{IkSettings, IkSolver, IkTarget};
use crate::io::job::Job;
use crate::{Kinematics, TaskDerivatives};

/// A start configuration is singular below this condition of its Jacobian (smallest over
/// largest singular value).
const START_CONDITION: f64 = 1e-3;

/// Seeds of the branch search beyond the start.
pub const BRANCH_SEEDS: usize = 64;

/// Two solutions of the first waypoint closer than this in every joint (rad or m) are one
/// branch.
const SAME_BRANCH: f64 = 1e-3;

/// The condition (smallest over largest singular value) of the task Jacobian of `robot` at `q`,
/// the columns of `fixed` joints left out.
pub(crate) fn condition<K: Kinematics + ?Sized>(robot: &K, q: &[f64], fixed: &[bool]) -> f64 {
    let (n, m) = (robot.dof(), robot.task().dim());
    let mut d = TaskDerivatives::for_robot(robot, 1);
    robot.evaluate(q, &mut d);
    let free: Vec<usize> = (0..n).filter(|&j| !fixed[j]).collect();
    let jac = nalgebra::DMatrix::from_fn(m, free.len(), |r, c| d.jacobian(r, free[c]));
    let sv = jac.singular_values();
    let (lo, hi) = sv.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
        (lo.min(v), hi.max(v))
    });
    if hi > 0.0 && sv.len() == m.min(free.len()) {
        lo / hi
    } else {
        0.0
    }
}

/// The first of the fixed list of candidates (see the module docs) that is not singular, or
/// the first candidate if all are.
pub(crate) fn default_start<K: Kinematics + ?Sized>(job: &Job, robot: &K) -> Vec<f64> {
    let limits = robot.joint_limits();
    let zero = job.start_configuration(limits);
    let none = vec![false; robot.dof()];
    let clamp = |q: Vec<f64>| -> Vec<f64> {
        q.iter()
            .zip(limits)
            .map(|(&v, l)| match l.position {
                Some([lo, hi]) => v.clamp(lo, hi),
                None => v,
            })
            .collect()
    };
    // Turns of ±0.5 rad: the sign of joint j in pattern p is bit j of p (joints past 8
    // repeat), p = 1..16.
    let candidates = std::iter::once(zero.clone()).chain((1..16u32).map(|p| {
        clamp(
            zero.iter()
                .enumerate()
                .map(|(j, v)| v + if p >> (j % 8) & 1 == 1 { 0.5 } else { -0.5 })
                .collect(),
        )
    }));
    for q in candidates {
        if condition(robot, &q, &none) >= START_CONDITION {
            return q;
        }
    }
    zero
}

/// The joints a redundant arm holds (see the module docs): the job's `hold_joints` (already
/// checked against the robot), else the greedy choice at `start`. `None` in the second place
/// when nothing is held, else the sentence for the plan's notes.
pub(crate) fn held_joints<K: Kinematics + ?Sized>(
    job: &Job,
    robot: &K,
    start: &[f64],
) -> (Vec<bool>, Option<String>) {
    let (n, m) = (robot.dof(), robot.task().dim());
    let mut fixed = vec![false; n];
    if let Some(names) = &job.hold_joints {
        for name in names {
            if let Some(j) = (0..n).find(|&j| robot.joint_name(j) == name) {
                fixed[j] = true;
            }
        }
    } else {
        for _ in m..n {
            let best = (0..n)
                .filter(|&j| !fixed[j])
                .map(|j| {
                    let mut trial = fixed.clone();
                    trial[j] = true;
                    (j, condition(robot, start, &trial))
                })
                .fold(None, |best: Option<(usize, f64)>, (j, c)| match best {
                    Some((_, bc)) if bc >= c => best,
                    _ => Some((j, c)),
                });
            if let Some((j, _)) = best {
                fixed[j] = true;
            }
        }
    }
    let held: Vec<String> = (0..n)
        .filter(|&j| fixed[j])
        .map(|j| format!("{} at {}", robot.joint_name(j), start[j]))
        .collect();
    let note = (!held.is_empty()).then(|| {
        let chosen = if job.hold_joints.is_some() {
            "as the job asks (hold_joints)"
        } else {
            "chosen where the arm is best conditioned at the start; set hold_joints to choose"
        };
        format!(
            "the arm has {n} joints for a {m}-coordinate task: it holds {} (its start value, \
             rad or m) so that the joints follow the tool's path alone ({chosen})",
            held.join(", ")
        )
    });
    (fixed, note)
}

/// The `k`-th point (from 1) of the Halton sequence in base `b`, in `[0, 1)`.
fn halton(mut k: u32, b: u32) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while k > 0 {
        f /= f64::from(b);
        r += f * f64::from(k % b);
        k /= b;
    }
    r
}

/// The distinct solutions of the first waypoint `target` from the start and the
/// [`BRANCH_SEEDS`] Halton seeds (see the module docs), nearest to `start` first, `start`'s own
/// branch (if it solves) left out.
pub(crate) fn branch_seeds<K: Kinematics + ?Sized>(
    robot: &K,
    target: &IkTarget,
    start: &[f64],
    fixed: &[bool],
) -> Vec<Vec<f64>> {
    const PRIMES: [u32; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
    let Ok(mut ik) = IkSolver::new(robot, IkSettings::default()) else {
        return Vec::new();
    };
    ik.fix_joints(fixed);
    let limits = robot.joint_limits();
    let n = robot.dof();
    let own = ik.solve(target, start).ok().map(|s| s.q);
    let mut found: Vec<Vec<f64>> = Vec::new();
    for k in 1..=BRANCH_SEEDS as u32 {
        let seed: Vec<f64> = (0..n)
            .map(|j| {
                if fixed[j] {
                    return start[j];
                }
                let (lo, hi) = match limits.get(j).and_then(|l| l.position) {
                    Some([lo, hi]) => (lo, hi),
                    None => (-std::f64::consts::PI, std::f64::consts::PI),
                };
                lo + (hi - lo) * halton(k, PRIMES[j % PRIMES.len()])
            })
            .collect();
        let Ok(solution) = ik.solve(target, &seed) else {
            continue;
        };
        let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < SAME_BRANCH);
        if own.as_deref().is_some_and(|o| same(o, &solution.q))
            || found.iter().any(|f| same(f, &solution.q))
        {
            continue;
        }
        found.push(solution.q);
    }
    let distance = |q: &[f64]| {
        q.iter()
            .zip(start)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
    };
    found.sort_by(|a, b| distance(a).total_cmp(&distance(b)));
    found
}
