//! The checker's verdict does not depend on the sample rate: every bundled job planned at
//! 100 Hz, 2 kHz, 20 kHz and 100 kHz, its samples checked against limits set from their own
//! measured peaks — each class of limit (joint velocity, acceleration, jerk; Cartesian
//! velocity, acceleration, jerk) at 0.999 of its peak ratio (infeasible, the violation in that
//! class) and at 1.001 (feasible), and every class at 1.001 at once (feasible).
//!
//! The peaks are measured here, independently of the checker: the joint columns' largest
//! magnitudes, and the task velocity, acceleration and jerk through the derivative tensors
//! (`task_derivatives`), while the checker carries the joints' Taylor coefficients through the
//! forward kinematics. A rate the checker cannot judge (samples further apart than a quarter
//! of the shortest acceleration ramp of the job's limits) must be refused by `plan` up front,
//! naming `sample_rate`.
//!
//! Scaling one class by its peak ratio (≤ 1) never shortens an acceleration ramp `a / j` of
//! the density rule, except the acceleration classes, which shorten it by their ratio.
//! Velocity limits do not enter it, and jerk limits scaled down lengthen it.

use std::path::Path;

use rayon::prelude::*;
use trajgen::check::{CheckOptions, CheckReport, ViolationKind, check, shortest_ramp};
use trajgen::io::csv::{SampleTable, task_column_names};
use trajgen::io::job::Job;
use trajgen::limits::{CartesianLimits, Limits, expand_cartesian};
use trajgen::plan::{PlanErrorKind, PlanOptions, check_limits, plan};
use trajgen::trajectory::{Samples, task_derivatives};
use trajgen::{Kinematics, RuntimeRobot};

type TestResult = Result<(), Box<dyn std::error::Error>>;

const RATES: [f64; 4] = [100.0, 2_000.0, 20_000.0, 100_000.0];

/// The six classes of limits, in `max_ratio` order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Class {
    JointVelocity,
    JointAcceleration,
    JointJerk,
    CartesianVelocity,
    CartesianAcceleration,
    CartesianJerk,
}

const CLASSES: [Class; 6] = [
    Class::JointVelocity,
    Class::JointAcceleration,
    Class::JointJerk,
    Class::CartesianVelocity,
    Class::CartesianAcceleration,
    Class::CartesianJerk,
];

impl Class {
    /// Derivative order 1..=3.
    fn order(self) -> usize {
        match self {
            Class::JointVelocity | Class::CartesianVelocity => 1,
            Class::JointAcceleration | Class::CartesianAcceleration => 2,
            Class::JointJerk | Class::CartesianJerk => 3,
        }
    }

    fn joint(self) -> bool {
        matches!(
            self,
            Class::JointVelocity | Class::JointAcceleration | Class::JointJerk
        )
    }

    /// Whether a checker column (`qdd2`, `yddd`, `|xyz|d`) belongs to the class.
    fn owns(self, column: &str) -> bool {
        let joint = column.starts_with('q');
        let order = column
            .trim_end_matches(|c: char| c.is_ascii_digit())
            .chars()
            .rev()
            .take_while(|&c| c == 'd')
            .count();
        joint == self.joint() && order == self.order()
    }
}

/// Largest |value| of each joint's velocity, acceleration and jerk, and of each task axis's
/// (or, with `norm`, of the translation's magnitude and of the further axes), by the tensors.
struct Peaks {
    joint: Vec<[f64; 3]>,
    /// Per Cartesian limit axis (the norm first with `norm`, then the further components; else
    /// every component).
    task: Vec<[f64; 3]>,
}

fn peaks(samples: &Samples, robot: &RuntimeRobot, norm: bool) -> Peaks {
    let (n, m) = (samples.dof(), samples.task_dim());
    let mut joint = vec![[0.0f64; 3]; n];
    for k in 0..samples.len() {
        for (j, p) in joint.iter_mut().enumerate() {
            for (o, v) in [samples.qd(k)[j], samples.qdd(k)[j], samples.qddd(k)[j]]
                .into_iter()
                .enumerate()
            {
                p[o] = p[o].max(v.abs());
            }
        }
    }
    let rates = task_derivatives(samples, robot);
    let axes = if norm { 1 + m - 3 } else { m };
    let mut task = vec![[0.0f64; 3]; axes];
    for k in 0..samples.len() {
        let by_order = [rates.xd(k), rates.xdd(k), rates.xddd(k)];
        for (o, d) in by_order.iter().enumerate() {
            if norm {
                let mag = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                task[0][o] = task[0][o].max(mag);
                for i in 3..m {
                    task[1 + i - 3][o] = task[1 + i - 3][o].max(d[i].abs());
                }
            } else {
                for i in 0..m {
                    task[i][o] = task[i][o].max(d[i].abs());
                }
            }
        }
    }
    Peaks { joint, task }
}

/// The limit of `class` on its quantity `i` (joint, or Cartesian limit axis as in [`Peaks`]).
fn limit_mut(limits: &mut Limits, class: Class, i: usize) -> Option<&mut f64> {
    let o = class.order();
    if class.joint() {
        let l = limits.joint.get_mut(i)?;
        return match o {
            1 => l.velocity.as_mut(),
            2 => l.acceleration.as_mut(),
            _ => l.jerk.as_mut(),
        };
    }
    let c = limits.cartesian.as_mut()?;
    // With norm the axes are: the norm (limit entry 0), then components 3.. (entries 3..).
    let entry = if c.norm && i > 0 { i + 2 } else { i };
    let v = match o {
        1 => c.velocity.as_mut(),
        2 => c.acceleration.as_mut(),
        _ => c.jerk.as_mut(),
    }?;
    v.get_mut(entry)
}

/// Every (class, quantity) that has a limit, with its peak and limit.
fn limited(limits: &Limits, p: &Peaks) -> Vec<(Class, usize, f64, f64)> {
    let mut out = Vec::new();
    let mut l = limits.clone();
    for class in CLASSES {
        let count = if class.joint() {
            p.joint.len()
        } else {
            p.task.len()
        };
        for i in 0..count {
            let peak = if class.joint() {
                p.joint[i][class.order() - 1]
            } else {
                p.task[i][class.order() - 1]
            };
            if let Some(limit) = limit_mut(&mut l, class, i) {
                out.push((class, i, peak, *limit));
            }
        }
    }
    out
}

/// `limits` with the limits of the classes in `factors` multiplied by their factor.
fn scaled(limits: &Limits, factors: &[(Class, f64)], count: &dyn Fn(Class) -> usize) -> Limits {
    let mut l = limits.clone();
    for &(class, f) in factors {
        for i in 0..count(class) {
            if let Some(v) = limit_mut(&mut l, class, i) {
                *v *= f;
            }
        }
        // With a norm the first three entries are the norm's one value.
        if !class.joint()
            && let Some(c) = l.cartesian.as_mut()
            && c.norm
        {
            let v = match class.order() {
                1 => c.velocity.as_mut(),
                2 => c.acceleration.as_mut(),
                _ => c.jerk.as_mut(),
            };
            if let Some(v) = v
                && v.len() >= 3
            {
                let first = v[0];
                v[1] = first;
                v[2] = first;
            }
        }
    }
    l
}

fn judge(table: &SampleTable, robot: &RuntimeRobot, limits: &Limits) -> CheckReport {
    check(table, robot, limits, &CheckOptions::default())
}

#[test]
fn the_verdict_at_every_rate_follows_the_limits_not_the_rate() -> TestResult {
    let jobs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/jobs");
    let mut names: Vec<_> = std::fs::read_dir(&jobs)?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 9, "{names:?}");
    let mut cases = 0;
    for path in &names {
        let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("?");
        let base = Job::from_file(path)?;
        let robot = base.open_robot()?;
        base.validate(&robot)?;
        for rate in RATES {
            let mut job = base.clone();
            job.sample_rate = rate;
            let job_limits = check_limits(&job, &robot);
            let ramp = shortest_ramp(robot.dof(), task_column_names(robot.task()), &job_limits);
            let options = PlanOptions {
                keep_samples: usize::MAX,
                ..PlanOptions::default()
            };
            let planned = match plan(&job, &robot, &options) {
                Ok(p) => p,
                Err(e) if e.kind == PlanErrorKind::Invalid && e.key == "sample_rate" => {
                    let longest = ramp.map_or(f64::INFINITY, |r| r.longest_interval());
                    assert!(1.0 / rate > longest, "{name} at {rate} Hz: {e}");
                    eprintln!("{name} at {rate} Hz: refused ({longest} s at most between samples)");
                    cases += 1;
                    continue;
                }
                Err(e) => return Err(format!("{name} at {rate} Hz: {e}").into()),
            };
            assert!(
                planned.report.feasible,
                "{name} at {rate} Hz: {}",
                planned.report
            );
            let samples = planned.samples().ok_or("no samples kept")?;
            let table = SampleTable::from_samples(samples);
            let dim = robot.task().dim();
            let limits = Limits {
                cartesian: job_limits
                    .cartesian
                    .as_ref()
                    .map(|c: &CartesianLimits| expand_cartesian(c, dim)),
                ..job_limits.clone()
            };
            let norm = limits.cartesian.as_ref().is_some_and(|c| c.norm);
            let p = peaks(samples, &robot, norm);
            let count = |c: Class| {
                if c.joint() {
                    p.joint.len()
                } else {
                    p.task.len()
                }
            };
            let all = limited(&limits, &p);
            // The peak ratio of each class (quantities whose peak is at least 1e-6 of their
            // limit: a limit a motion does not use cannot be scaled to its peak).
            let ratio = |class: Class| {
                all.iter()
                    .filter(|(c, ..)| *c == class)
                    .map(|&(_, _, peak, limit)| peak / limit)
                    .fold(0.0f64, f64::max)
            };
            let classes: Vec<(Class, f64)> = CLASSES
                .iter()
                .map(|&c| (c, ratio(c)))
                .filter(|&(_, r)| r > 1e-6)
                .collect();
            let verdicts: Vec<Result<(), String>> = classes
                .par_iter()
                .map(|&(class, r)| {
                    let low = judge(
                        &table,
                        &robot,
                        &scaled(&limits, &[(class, 0.999 * r)], &count),
                    );
                    // The class's limit is broken; nothing else is, but where a jerk limit
                    // below the motion's makes the continuity and consistency bounds (built on
                    // the jerk limit) break too.
                    let ok = !low.feasible
                        && low
                            .violations
                            .iter()
                            .any(|v| v.kind == ViolationKind::Limit && class.owns(&v.column))
                        && low.violations.iter().all(|v| {
                            v.kind == ViolationKind::Limit
                                || (class == Class::JointJerk
                                    && matches!(
                                        v.kind,
                                        ViolationKind::Continuity | ViolationKind::Consistency
                                    ))
                        });
                    if !ok {
                        return Err(format!(
                            "{name} at {rate} Hz, {class:?} at 0.999 of its peak ratio {r}: {low}; {:#?}",
                            low.violations
                        ));
                    }
                    let high = judge(
                        &table,
                        &robot,
                        &scaled(&limits, &[(class, 1.001 * r)], &count),
                    );
                    if !high.feasible {
                        return Err(format!(
                            "{name} at {rate} Hz, {class:?} at 1.001 of its peak ratio {r}: {high}"
                        ));
                    }
                    Ok(())
                })
                .collect();
            for v in verdicts {
                v?;
            }
            eprintln!(
                "{name} at {rate} Hz: {} samples, peak ratios {:?}",
                table.len(),
                classes
                    .iter()
                    .map(|(c, r)| format!("{c:?} {r:.6}"))
                    .collect::<Vec<_>>()
            );
            let every: Vec<(Class, f64)> = classes.iter().map(|&(c, r)| (c, 1.001 * r)).collect();
            let high = judge(&table, &robot, &scaled(&limits, &every, &count));
            assert!(
                high.feasible,
                "{name} at {rate} Hz, every class at 1.001 of its peak ratio: {high}"
            );
            cases += 1;
        }
    }
    assert_eq!(cases, names.len() * RATES.len());
    Ok(())
}
