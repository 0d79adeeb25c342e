//! 1-D point-to-point benchmark: [`trajgen::ptp::time_optimal`] beside rsruckig's
//! `calculate` on the same problems, in the same run.
//!
//! Problems: the thesis Fig. 4.1 example (case 3, closed form), a long move with a cruise
//! phase (case 1), a short move between different velocities whose peak velocity needs the
//! root solve (case 13, the slowest path), a short rest-to-rest move (case 13 too, where the
//! root's starting bound is already exact) and a short move solved by the quadratic (4.13)
//! (case 10).
//!
//! A second group times two fixed random mixes (4096 problems each, seeded): `all`, over
//! many decades of distance, velocities and limits (every case), and `short`, distances
//! between the direct ramp and the cruise threshold (the root-solved cases 10–17). Each
//! iteration solves the whole mix; the time per problem is the reported time / 4096.
//!
//! Run with `cargo bench -p trajgen --bench ptp`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rsruckig::prelude::*;
use trajgen::ptp::{PtpLimits, PtpProblem, ramp_distance, time_optimal};

/// Problems per random mix.
const MIX: usize = 4096;

fn problems() -> Vec<(&'static str, PtpProblem)> {
    vec![
        (
            "fig4_1",
            PtpProblem::new(1.0, 0.25, 1.5, PtpLimits::new(2.0, 10.0, 100.0)),
        ),
        (
            "long_cruise",
            PtpProblem::new(50.0, 0.0, 0.0, PtpLimits::new(2.0, 10.0, 100.0)),
        ),
        (
            "short_newton",
            PtpProblem::new(0.05, 0.1, 0.3, PtpLimits::new(2.0, 10.0, 100.0)),
        ),
        (
            "short_rest_to_rest",
            PtpProblem::new(0.05, 0.0, 0.0, PtpLimits::new(2.0, 10.0, 100.0)),
        ),
        (
            "short_quadratic",
            PtpProblem::new(0.5, 0.0, 0.2, PtpLimits::new(5.0, 2.0, 100.0)),
        ),
    ]
}

fn ruckig_input(p: &PtpProblem) -> InputParameter<1> {
    let mut input = InputParameter::new(None);
    input.current_position = daov_stack![0.0];
    input.current_velocity = daov_stack![p.v0];
    input.current_acceleration = daov_stack![0.0];
    input.target_position = daov_stack![p.distance];
    input.target_velocity = daov_stack![p.ve];
    input.target_acceleration = daov_stack![0.0];
    input.max_velocity = daov_stack![p.limits.vmax];
    input.max_acceleration = daov_stack![p.limits.amax];
    input.max_jerk = daov_stack![p.limits.jmax];
    input
}

fn bench_ptp(c: &mut Criterion) {
    let mut group = c.benchmark_group("ptp_1d");
    for (name, problem) in problems() {
        let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, 0.001);
        let input = ruckig_input(&problem);
        let mut traj = Trajectory::new(None);
        // Setup check: both succeed and agree on the duration.
        let ours = time_optimal(&problem).map(|p| (p.duration(), p.case()));
        let theirs = otg
            .calculate(&input, &mut traj)
            .map(|_| traj.get_duration());
        match (ours, theirs) {
            (Ok((t, case)), Ok(tr)) => {
                assert!(
                    ((t - tr) / tr).abs() < 1e-6,
                    "{name}: duration {t} vs ruckig {tr}"
                );
                eprintln!("{name}: case {case}, duration {t}");
            }
            other => panic!("{name}: {other:?}"),
        }
        group.bench_with_input(BenchmarkId::new("trajgen", name), &problem, |b, p| {
            b.iter(|| time_optimal(black_box(p)).map(|p| p.duration()))
        });
        group.bench_with_input(BenchmarkId::new("rsruckig", name), &input, |b, inp| {
            b.iter(|| {
                let r = otg.calculate(black_box(inp), &mut traj).is_ok();
                black_box(traj.get_duration());
                r
            })
        });
    }
    group.finish();
}

/// A random mix of `MIX` problems that both planners solve (no `TooShort`), with
/// durations that agree; `short` keeps the distance below the cruise threshold.
fn mix(seed: u64, short: bool) -> Vec<PtpProblem> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let log_uniform = |rng: &mut ChaCha8Rng, lo: f64, hi: f64| -> f64 {
        (lo.ln() + rng.random::<f64>() * (hi.ln() - lo.ln())).exp()
    };
    let mut out = Vec::with_capacity(MIX);
    let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, 0.001);
    let mut traj = Trajectory::new(None);
    while out.len() < MIX {
        let vmax = log_uniform(&mut rng, 1e-2, 1e2);
        let amax = log_uniform(&mut rng, 1e-1, 1e3);
        let jmax = log_uniform(&mut rng, 1e0, 1e4);
        // At rest, at vmax (cases 5–9 and 14–17), or anywhere between.
        let fraction = |rng: &mut ChaCha8Rng| match rng.random::<f64>() {
            r if r < 0.15 => 0.0,
            r if r < 0.3 => 1.0,
            _ => rng.random::<f64>(),
        };
        let (v0, ve) = (fraction(&mut rng) * vmax, fraction(&mut rng) * vmax);
        let x = if short {
            let lo = ramp_distance(v0, ve, amax, jmax);
            let hi = ramp_distance(v0, vmax, amax, jmax) + ramp_distance(vmax, ve, amax, jmax);
            lo + log_uniform(&mut rng, 1e-6, 1.0) * (hi - lo)
        } else {
            log_uniform(&mut rng, 1e-4, 1e3)
        };
        let problem = PtpProblem::new(x, v0, ve, PtpLimits::new(vmax, amax, jmax));
        let Ok(profile) = time_optimal(&problem) else {
            continue;
        };
        let input = ruckig_input(&problem);
        if otg.calculate(&input, &mut traj).is_ok()
            && ((profile.duration() - traj.get_duration()) / traj.get_duration()).abs() < 1e-6
        {
            out.push(problem);
        }
    }
    out
}

fn bench_mix(c: &mut Criterion) {
    let mut group = c.benchmark_group("ptp_1d_mix");
    for (name, seed, short) in [("all", 1, false), ("short", 2, true)] {
        let problems = mix(seed, short);
        let inputs: Vec<InputParameter<1>> = problems.iter().map(ruckig_input).collect();
        let mut cases = [0usize; 18];
        for p in &problems {
            if let Ok(profile) = time_optimal(p) {
                cases[usize::from(profile.case())] += 1;
            }
        }
        eprintln!("mix {name}: {MIX} problems, cases 1..=17 {:?}", &cases[1..]);
        group.bench_function(BenchmarkId::new("trajgen", name), |b| {
            b.iter(|| {
                let mut total = 0.0;
                for p in &problems {
                    if let Ok(profile) = time_optimal(black_box(p)) {
                        total += profile.duration();
                    }
                }
                total
            })
        });
        let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, 0.001);
        let mut traj = Trajectory::new(None);
        group.bench_function(BenchmarkId::new("rsruckig", name), |b| {
            b.iter(|| {
                let mut total = 0.0;
                for input in &inputs {
                    if otg.calculate(black_box(input), &mut traj).is_ok() {
                        total += traj.get_duration();
                    }
                }
                total
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = bench_ptp, bench_mix
}
criterion_main!(benches);
