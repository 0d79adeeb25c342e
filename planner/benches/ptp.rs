//! 1-D point-to-point benchmark: [`trajgen::ptp::time_optimal`] beside rsruckig's
//! `calculate` on the same problems, in the same run.
//!
//! Problems: the thesis Fig. 4.1 example (case 3, closed form), a long move with a cruise
//! phase (case 1), a short move between different velocities whose peak velocity needs the
//! root solve (case 13, the slowest path), a short rest-to-rest move (case 13 too, where the
//! root's starting bound is already exact) and a short move solved by the quadratic (4.13)
//! (case 10).
//!
//! Run with `cargo bench -p trajgen --bench ptp`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rsruckig::prelude::*;
use trajgen::ptp::{PtpLimits, PtpProblem, time_optimal};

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

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = bench_ptp
}
criterion_main!(benches);
