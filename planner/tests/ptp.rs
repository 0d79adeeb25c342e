//! Integration and property tests of the 1-D time-optimal point-to-point profile
//! (thesis Sec. 4.2.1, App. E–F): end conditions, limits, continuity, "one limit active",
//! the 17 cases of Figure E.1, the too-short error, and time-optimality against rsruckig.

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, RngSeed, TestCaseError};
use rsruckig::prelude::{InputParameter, Ruckig, ThrowErrorHandler, Trajectory, daov_stack};
use trajgen::ptp::{
    Profile, PtpError, PtpLimits, PtpProblem, classify, ramp_distance, time_optimal,
};

const REL: f64 = 1e-9;

/// Property-test bookkeeping: index 0 counts `TooShort`, 1..=17 the cases.
static OUTCOMES: [AtomicUsize; 18] = [const { AtomicUsize::new(0) }; 18];
static RUN: AtomicUsize = AtomicUsize::new(0);
/// Largest relative end-position error of a root-solved profile (cases 10–17), as f64 bits
/// (non-negative floats order like their bits).
static WORST_SHORT_END: AtomicU64 = AtomicU64::new(0);
const PROPTEST_CASES: u32 = 100_000;

/// Checks every property of an `Ok` profile; returns a description of the first failure.
fn check_profile(pb: &PtpProblem, p: &Profile) -> Result<(), String> {
    let PtpLimits { vmax, amax, jmax } = pb.limits;
    let x = pb.distance;
    let tau = p.tau();
    let t_end = p.duration();
    if !(t_end > 0.0 && t_end.is_finite()) {
        return Err(format!("bad duration {t_end}"));
    }
    if tau.iter().any(|&t| t.is_nan() || t < 0.0) {
        return Err(format!("negative tau {tau:?}"));
    }
    if tau[0] != tau[2] || tau[4] != tau[6] {
        return Err(format!("asymmetric ramp {tau:?}"));
    }
    if classify(&tau) != Some(p.case()) || !(1..=17).contains(&p.case()) {
        return Err(format!("case {} inconsistent with {tau:?}", p.case()));
    }
    let end = p.state_at(t_end);
    if (end.position - x).abs() > REL * x {
        return Err(format!("end position {} != {x}", end.position));
    }
    if (end.velocity - pb.ve).abs() > REL * vmax {
        return Err(format!("end velocity {} != {}", end.velocity, pb.ve));
    }
    if end.acceleration.abs() > REL * amax {
        return Err(format!("end acceleration {}", end.acceleration));
    }
    let start = p.state_at(0.0);
    if start.position != 0.0 || start.velocity != pb.v0 || start.acceleration != 0.0 {
        return Err(format!("start state {start:?}"));
    }
    let times = p.phase_start_times();
    let jerks = p.phase_jerks();
    for k in 0..7 {
        let b = p.boundary_state(k).ok_or("boundary")?;
        // Limits at the phase start and in the middle of the phase (the extrema of v and a
        // are at phase boundaries, the midpoints check the polynomial pieces too).
        let mid = p.state_at(times[k] + 0.5 * tau[k]);
        for s in [b, mid] {
            if s.velocity.abs() > vmax * (1.0 + REL) || s.velocity < -REL * vmax {
                return Err(format!(
                    "velocity {} beyond vmax {vmax} in phase {k}",
                    s.velocity
                ));
            }
            if s.acceleration.abs() > amax * (1.0 + REL) {
                return Err(format!(
                    "acceleration {} beyond {amax} in phase {k}",
                    s.acceleration
                ));
            }
        }
        // Phases shorter than the time resolution (t_k + τ_k == t_k) cannot be sampled.
        let t_mid = times[k] + 0.5 * tau[k];
        if tau[k] > 0.0 && t_mid > times[k] && t_mid < times[k + 1] {
            // Continuity of acceleration (C²) at the end of phase k: the left limit of
            // the phase polynomial equals the next boundary state.
            let next = p.boundary_state(k + 1).ok_or("boundary")?;
            let t_left = times[k + 1] - tau[k] * 1e-6;
            // The step actually taken, plus the time resolution at this instant: phase
            // start times are rounded sums of the τ's, so the pieces may meet up to a few
            // ulp(t) apart — a jump of at most jmax·ulp(t), well below jmax·dt of a sampler.
            let h = times[k + 1] - t_left + 4.0 * f64::EPSILON * times[k + 1];
            let left = p.state_at(t_left);
            if (left.acceleration - next.acceleration).abs() > jmax * h * 1.01 + REL * amax {
                return Err(format!("acceleration jump at end of phase {k}"));
            }
            if (left.velocity - next.velocity).abs() > amax * h * 1.01 + REL * vmax {
                return Err(format!("velocity jump at end of phase {k}"));
            }
            // One limit active: jerk in τ1,3,5,7; acceleration in τ2,6; velocity in τ4.
            let active = match k {
                1 | 5 => (mid.acceleration.abs() - amax).abs() <= REL * amax,
                3 => (mid.velocity - vmax).abs() <= REL * vmax,
                _ => jerks[k].abs() == jmax && mid.jerk.abs() == jmax,
            };
            if !active {
                return Err(format!("no limit active in phase {k}: {mid:?}"));
            }
        }
    }
    Ok(())
}

/// Checks the `TooShort` claim: the direct ramp is longer than `x`, and the reachable end
/// velocity lies between v0 and ve with a direct ramp covering exactly `x`.
fn check_too_short(pb: &PtpProblem, e: &PtpError) -> Result<(), String> {
    let PtpError::TooShort {
        distance,
        minimum,
        reachable_ve,
    } = *e
    else {
        return Err(format!("unexpected error {e}"));
    };
    let (a, j) = (pb.limits.amax, pb.limits.jmax);
    let direct = ramp_distance(pb.v0, pb.ve, a, j);
    if distance != pb.distance || minimum != direct || direct.is_nan() || direct <= pb.distance {
        return Err(format!("false claim: {e}, direct ramp {direct}"));
    }
    let (lo, hi) = (pb.v0.min(pb.ve), pb.v0.max(pb.ve));
    if !(lo..=hi).contains(&reachable_ve) {
        return Err(format!("reachable ve {reachable_ve} outside [{lo}, {hi}]"));
    }
    // Covers x to 1e-9, or (when the ramp distance is steeper than f64 can resolve in w)
    // covers at most x while the next float away from v0 covers more.
    let covered = ramp_distance(pb.v0, reachable_ve, a, j);
    let next = if pb.ve > pb.v0 {
        reachable_ve.next_up()
    } else {
        reachable_ve.next_down()
    };
    let covered_next = ramp_distance(pb.v0, next, a, j);
    let close = (covered - pb.distance).abs() <= REL * pb.distance;
    let best_float = covered <= pb.distance && covered_next > pb.distance;
    if !(close || best_float) {
        return Err(format!(
            "reachable ve {reachable_ve} covers {covered} (next float {covered_next}), not {distance}"
        ));
    }
    // And the reachable end velocity is accepted as a problem.
    let fixed = PtpProblem::new(pb.distance, pb.v0, reachable_ve, pb.limits);
    match time_optimal(&fixed) {
        Ok(p) => check_profile(&fixed, &p),
        Err(e) => Err(format!("reachable ve rejected: {e}")),
    }
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

fn fraction() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 1 => Just(1.0), 6 => 0.0..=1.0f64]
}

fn problem() -> impl Strategy<Value = PtpProblem> {
    (
        log_uniform(1e-4, 1e3),
        log_uniform(1e-2, 1e2),
        log_uniform(1e-1, 1e3),
        log_uniform(1e0, 1e4),
        fraction(),
        fraction(),
        prop_oneof![4 => Just(None), 1 => ((-14.0..0.0f64), any::<bool>()).prop_map(Some)],
    )
        .prop_map(|(x, vmax, amax, jmax, f0, fe, near)| {
            let (v0, ve) = (f0 * vmax, fe * vmax);
            // One in five: just above (or below) the direct-ramp distance, where the
            // short cases 10–17 and the too-short boundary live.
            let x = match near {
                Some((e, above)) if v0 != ve => {
                    let d = ramp_distance(v0, ve, amax, jmax);
                    let rel = 10f64.powf(e);
                    if above {
                        d * (1.0 + rel)
                    } else {
                        d * (1.0 - rel)
                    }
                }
                _ => x,
            };
            PtpProblem::new(x, v0, ve, PtpLimits::new(vmax, amax, jmax))
        })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: PROPTEST_CASES,
        failure_persistence: None,
        // A fixed seed: every run checks the same 100 000 problems (change the constant
        // to explore others).
        rng_seed: RngSeed::Fixed(0x7472_616a_6765_6e31),
        ..ProptestConfig::default()
    })]

    /// 100 000 random problems over many decades: every `Ok` profile reaches x with ve
    /// and zero acceleration, respects the limits, is C² and has one limit active at all
    /// times; every `TooShort` error is a true claim with a correct reachable ve.
    #[test]
    fn random_problems_satisfy_all_properties(pb in problem()) {
        let r = match time_optimal(&pb) {
            Ok(p) => {
                OUTCOMES[usize::from(p.case())].fetch_add(1, Ordering::Relaxed);
                if p.case() >= 10 {
                    let end = p.state_at(p.duration()).position;
                    let rel = ((end - pb.distance) / pb.distance).abs();
                    WORST_SHORT_END.fetch_max(rel.to_bits(), Ordering::Relaxed);
                }
                check_profile(&pb, &p)
            }
            Err(e) => {
                OUTCOMES[0].fetch_add(1, Ordering::Relaxed);
                check_too_short(&pb, &e)
            }
        };
        if RUN.fetch_add(1, Ordering::Relaxed) + 1 == PROPTEST_CASES as usize {
            let counts: Vec<usize> = OUTCOMES.iter().map(|c| c.load(Ordering::Relaxed)).collect();
            eprintln!("proptest: {PROPTEST_CASES} cases; TooShort {}, cases 1..=17 {:?}", counts[0], &counts[1..]);
            let worst = f64::from_bits(WORST_SHORT_END.load(Ordering::Relaxed));
            eprintln!("proptest: worst relative end-position error of cases 10-17: {worst:e}");
            // Every outcome is reached by the fixed seed (TooShort and each of the 17 cases),
            // and the short cases end on x: measured worst 9.9e-13 relative.
            prop_assert!(counts.iter().all(|&c| c > 0), "an outcome never reached: {:?}", counts);
            prop_assert!(worst <= 1e-11, "worst relative end-position error {:e}", worst);
        }
        if let Err(msg) = r {
            return Err(TestCaseError::fail(format!("{pb:?}: {msg}")));
        }
    }
}

fn solve(pb: &PtpProblem) -> Profile {
    match time_optimal(pb) {
        Ok(p) => {
            if let Err(msg) = check_profile(pb, &p) {
                panic!("{pb:?}: {msg}");
            }
            p
        }
        Err(e) => panic!("{pb:?}: {e}"),
    }
}

/// Thesis Fig. 4.1: τ2 > 0, τ6 = 0, τ4 > 0 — case 3 of Figure E.1.
#[test]
fn thesis_figure_4_1_is_case_3() {
    let pb = PtpProblem::new(1.0, 0.25, 1.5, PtpLimits::new(2.0, 10.0, 100.0));
    let p = solve(&pb);
    let tau = p.tau();
    assert!(tau[1] > 0.0 && tau[3] > 0.0 && tau[5] == 0.0, "{tau:?}");
    assert_eq!(p.case(), 3);
    assert_eq!(p.peak_velocity(), 2.0);
    // (4.6) and (4.10) by hand.
    assert!((tau[0] - 0.1).abs() < 1e-15);
    assert!((tau[1] - (1.75 / 10.0 - 0.1)).abs() < 1e-15);
    assert!((tau[4] - (0.5f64 / 100.0).sqrt()).abs() < 1e-15);
    assert!((ruckig_duration(&pb).unwrap_or(f64::NAN) - p.duration()).abs() < 1e-9);
}

/// Limits with A = amax²/jmax = 1 and vmax = 2.
const L: PtpLimits = PtpLimits::new(2.0, 10.0, 100.0);

/// A problem with τ4 = 0 whose peak velocity is `vp`.
fn with_peak(v0: f64, ve: f64, vp: f64) -> PtpProblem {
    let x = ramp_distance(v0, vp, L.amax, L.jmax) + ramp_distance(vp, ve, L.amax, L.jmax);
    PtpProblem::new(x, v0, ve, L)
}

/// A problem whose distance is exactly the direct ramp from v0 to ve.
fn direct(v0: f64, ve: f64) -> PtpProblem {
    PtpProblem::new(ramp_distance(v0, ve, L.amax, L.jmax), v0, ve, L)
}

/// Every case of Figure E.1, hand-made, with its expected number (and against Ruckig).
#[test]
fn all_seventeen_cases() {
    let cruise = |v0, ve| PtpProblem::new(50.0, v0, ve, L);
    let cases: [(u8, PtpProblem); 17] = [
        (1, cruise(0.0, 0.0)),
        (2, cruise(1.5, 1.5)),
        (3, PtpProblem::new(1.0, 0.25, 1.5, L)),
        (4, cruise(1.5, 0.0)),
        (5, cruise(0.0, 2.0)),
        (6, cruise(1.5, 2.0)),
        (7, cruise(2.0, 0.0)),
        (8, cruise(2.0, 1.5)),
        (9, cruise(2.0, 2.0)),
        (10, with_peak(0.0, 0.0, 1.5)),
        (11, with_peak(0.0, 1.2, 1.6)),
        (12, with_peak(1.2, 0.0, 1.6)),
        (13, with_peak(0.5, 0.5, 1.0)),
        (14, direct(0.5, 1.0)),
        (15, direct(0.0, 1.5)),
        (16, direct(1.0, 0.5)),
        (17, direct(1.5, 0.0)),
    ];
    let mut seen = [false; 17];
    for (expected, pb) in cases {
        let p = solve(&pb);
        assert_eq!(p.case(), expected, "{pb:?}: tau {:?}", p.tau());
        seen[usize::from(expected) - 1] = true;
        if (10..=13).contains(&expected) {
            // The root solve recovers the constructed peak velocity.
            assert!(p.tau()[3] == 0.0);
        }
        let tr = ruckig_duration(&pb).unwrap_or(f64::NAN);
        assert!(
            ((p.duration() - tr) / tr).abs() < 1e-10,
            "case {expected}: {} vs ruckig {tr}",
            p.duration()
        );
    }
    assert!(seen.iter().all(|&s| s));
}

#[test]
fn peak_velocity_recovered_by_root_solve() {
    for (v0, ve, vp) in [
        (0.0, 0.0, 1.5),
        (0.0, 1.2, 1.6),
        (1.2, 0.0, 1.6),
        (0.5, 0.5, 1.0),
    ] {
        let p = solve(&with_peak(v0, ve, vp));
        assert!(
            (p.peak_velocity() - vp).abs() < 1e-12,
            "{v0} {ve}: {}",
            p.peak_velocity()
        );
    }
}

#[test]
fn just_above_direct_ramp_is_still_a_direct_case() {
    let mut pb = direct(0.5, 1.0);
    pb.distance *= 1.0 + 1e-14;
    assert_eq!(solve(&pb).case(), 14);
    let mut pb = direct(1.5, 0.0);
    pb.distance *= 1.0 + 1e-14;
    assert_eq!(solve(&pb).case(), 17);
}

#[test]
fn too_short_reports_reachable_end_velocity() {
    for (v0, ve) in [(0.0, 2.0), (0.5, 1.0), (2.0, 0.0), (1.0, 0.5), (1.5, 0.2)] {
        let min = ramp_distance(v0, ve, L.amax, L.jmax);
        let pb = PtpProblem::new(0.5 * min, v0, ve, L);
        match time_optimal(&pb) {
            Err(e @ PtpError::TooShort { .. }) => {
                if let Err(msg) = check_too_short(&pb, &e) {
                    panic!("{pb:?}: {msg}");
                }
                let text = e.to_string();
                assert!(text.contains("too short"), "{text}");
            }
            other => panic!("{pb:?}: {other:?}"),
        }
    }
}

/// Regression: braking from vmax to rest with a tiny `amax²/jmax`, where the ramp distance
/// is nearly flat in the end velocity near 0. The reachable end velocity used to be
/// corrected one ulp at a time (about 10⁹ steps, seconds); it is now bisected (at most
/// a few hundred halvings).
#[test]
fn too_short_with_a_flat_ramp_distance() {
    let pb = PtpProblem::new(
        83.01378841613895,
        6.171751397721159,
        0.0,
        PtpLimits::new(6.171751397721159, 0.22942307164948147, 7856.421825427144),
    );
    match time_optimal(&pb) {
        Err(ref e @ PtpError::TooShort { .. }) => {
            if let Err(msg) = check_too_short(&pb, e) {
                panic!("{msg}");
            }
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn invalid_input_names_the_parameter() {
    let bad = |pb: PtpProblem, name: &str| match time_optimal(&pb) {
        Err(PtpError::InvalidParameter { name: n, .. }) => assert_eq!(n, name, "{pb:?}"),
        other => panic!("{pb:?}: {other:?}"),
    };
    bad(PtpProblem::new(0.0, 0.0, 0.0, L), "distance");
    bad(PtpProblem::new(-1.0, 0.0, 0.0, L), "distance");
    bad(PtpProblem::new(f64::NAN, 0.0, 0.0, L), "distance");
    bad(PtpProblem::new(f64::INFINITY, 0.0, 0.0, L), "distance");
    bad(PtpProblem::new(1.0, -0.1, 0.0, L), "v0");
    bad(PtpProblem::new(1.0, 2.5, 0.0, L), "v0");
    bad(PtpProblem::new(1.0, 0.0, f64::NAN, L), "ve");
    bad(PtpProblem::new(1.0, 0.0, 3.0, L), "ve");
    bad(
        PtpProblem::new(1.0, 0.0, 0.0, PtpLimits::new(0.0, 1.0, 1.0)),
        "vmax",
    );
    bad(
        PtpProblem::new(1.0, 0.0, 0.0, PtpLimits::new(1.0, f64::INFINITY, 1.0)),
        "amax",
    );
    bad(
        PtpProblem::new(1.0, 0.0, 0.0, PtpLimits::new(1.0, 1.0, -1.0)),
        "jmax",
    );
}

#[test]
fn evaluation_outside_the_profile_continues_at_constant_velocity() {
    let p = solve(&PtpProblem::new(1.0, 0.25, 1.5, L));
    let t = p.duration();
    let before = p.state_at(-0.5);
    assert_eq!(
        (before.position, before.velocity, before.acceleration),
        (-0.125, 0.25, 0.0)
    );
    let after = p.state_at(t + 2.0);
    assert!((after.position - (p.distance() + 3.0)).abs() < 1e-12);
    assert_eq!(
        (after.velocity, after.acceleration, after.jerk),
        (p.state_at(t).velocity, 0.0, 0.0)
    );
}

fn ruckig_duration(pb: &PtpProblem) -> Option<f64> {
    let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, 0.001);
    let mut input = InputParameter::new(None);
    input.current_position = daov_stack![0.0];
    input.current_velocity = daov_stack![pb.v0];
    input.current_acceleration = daov_stack![0.0];
    input.target_position = daov_stack![pb.distance];
    input.target_velocity = daov_stack![pb.ve];
    input.target_acceleration = daov_stack![0.0];
    input.max_velocity = daov_stack![pb.limits.vmax];
    input.max_acceleration = daov_stack![pb.limits.amax];
    input.max_jerk = daov_stack![pb.limits.jmax];
    let mut traj = Trajectory::new(None);
    otg.calculate(&input, &mut traj).ok()?;
    Some(traj.get_duration())
}

/// splitmix64: a small deterministic generator for the oracle comparison.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + self.next() * (hi.ln() - lo.ln())).exp()
    }
    fn fraction(&mut self) -> f64 {
        match self.next() {
            r if r < 0.1 => 0.0,
            r if r < 0.2 => 1.0,
            _ => self.next(),
        }
    }
}

/// Time-optimality: on 20 000 random problems with a profile, the duration equals
/// Ruckig's time-optimal duration of the same 1-D problem to 1e-10 relative.
#[test]
fn durations_match_ruckig() {
    let mut rng = Rng(0x5EED);
    let (mut compared, mut worst, mut worst_pb) = (0usize, 0.0f64, None);
    let mut hist = [0usize; 17];
    while compared < 20_000 {
        let vmax = rng.log_uniform(1e-2, 1e2);
        let limits = PtpLimits::new(vmax, rng.log_uniform(1e-1, 1e3), rng.log_uniform(1e0, 1e4));
        let (v0, ve) = (rng.fraction() * vmax, rng.fraction() * vmax);
        let mut x = rng.log_uniform(1e-4, 1e3);
        if v0 != ve && rng.next() < 0.2 {
            // Just above the direct ramp: the short cases 10–17.
            x = ramp_distance(v0, ve, limits.amax, limits.jmax)
                * (1.0 + rng.log_uniform(1e-14, 1.0));
        }
        let pb = PtpProblem::new(x, v0, ve, limits);
        let Ok(p) = time_optimal(&pb) else { continue };
        let Some(tr) = ruckig_duration(&pb) else {
            panic!("ruckig failed on {pb:?}, ours {}", p.duration());
        };
        hist[usize::from(p.case()) - 1] += 1;
        let rel = ((p.duration() - tr) / tr).abs();
        if rel > worst {
            worst = rel;
            worst_pb = Some((pb, p.duration(), tr, p.case()));
        }
        compared += 1;
    }
    eprintln!(
        "ruckig comparison: {compared} problems, max relative duration difference {worst:e} at {worst_pb:?}; cases 1..=17 {hist:?}"
    );
    // Measured worst 7.99e-12 over the 20 000 problems.
    assert!(worst <= 1e-10, "{worst_pb:?}");
}

/// Short moves with v0 = ve (rest to rest and equal cruise-in/out speeds) take the closed-form
/// cubic of (4.16); the end position is as exact as the root-solved cases (worst 5.3e-12
/// relative, at x = 3.7e-9 passing at half vmax, where the profile's own accumulation of
/// `vlo·τ` terms dominates; the Halley path gives the same).
#[test]
fn equal_end_velocities_short_moves_are_exact() {
    let mut worst = 0.0f64;
    for e in -8..=3 {
        for v in [0.0, 0.1, 0.5] {
            let limits = PtpLimits::new(2.0, 10.0f64.powi(e.max(-2)), 100.0);
            let x = 10f64.powi(e) * 0.37;
            let pb = PtpProblem::new(x, v * limits.vmax, v * limits.vmax, limits);
            let p = solve(&pb);
            if p.case() >= 10 {
                let end = p.state_at(p.duration());
                worst = worst.max(((end.position - x) / x).abs());
                if let Err(msg) = check_profile(&pb, &p) {
                    panic!("{pb:?}: {msg}");
                }
            }
        }
    }
    assert!(
        worst <= 1e-11,
        "worst relative end-position error {worst:e}"
    );
}

// ---------------------------------------------------------------------------------------
// The edges of the f64 range: every input gives an exact profile or a documented refusal.
// ---------------------------------------------------------------------------------------

/// "A few ulps": the end state of an `Ok` profile must match the problem to this many
/// units of roundoff, relative to the distance (position) or to the largest velocity or
/// acceleration of the profile (end velocity and acceleration).
const ULPS: f64 = 16.0 * f64::EPSILON;

/// The smallest subnormal: a result below the normal range is the nearest subnormal, so
/// comparisons there allow a few of these in absolute terms.
const TINY: f64 = 4.0 * f64::from_bits(1);

/// Tolerance of the direct ramp served for a distance just below it (`SHORT_TOLERANCE` of
/// `ptp::step1`): the only case where the end position may differ from `x` by more than
/// rounding.
const DIRECT_RAMP_TOLERANCE: f64 = 1e-12;

/// `error ≤ tolerance`, false for a NaN error.
fn within(error: f64, tolerance: f64) -> bool {
    error <= tolerance
}

/// [`check_profile`] at any magnitude: the end state exact to a few ulps, the start state
/// exact, the limits respected to rounding at every phase boundary and midpoint, every
/// number finite.
fn check_exact(pb: &PtpProblem, p: &Profile) -> Result<(), String> {
    let PtpLimits { vmax, amax, jmax } = pb.limits;
    let x = pb.distance;
    let tau = p.tau();
    let t_end = p.duration();
    if !(t_end > 0.0 && t_end.is_finite()) {
        return Err(format!("bad duration {t_end}"));
    }
    if tau.iter().any(|&t| !(t >= 0.0 && t.is_finite())) {
        return Err(format!("bad tau {tau:?}"));
    }
    if tau[0] != tau[2] || tau[4] != tau[6] {
        return Err(format!("asymmetric ramp {tau:?}"));
    }
    if classify(&tau) != Some(p.case()) {
        return Err(format!("case {} inconsistent with {tau:?}", p.case()));
    }
    if p.jerk() != jmax || p.phase_jerks().iter().any(|j| j.abs() != jmax && *j != 0.0) {
        return Err(format!("jerk {} is not jmax {jmax}", p.jerk()));
    }
    // The state at the start of phase 1 (not `state_at(0)`, which reports the first phase of
    // non-zero length: a jerk phase shorter than the smallest subnormal time rounds to 0).
    let states: Vec<_> = (0..=7).filter_map(|k| p.boundary_state(k)).collect();
    let start = states[0];
    if start.position != 0.0 || start.velocity != pb.v0 || start.acceleration != 0.0 {
        return Err(format!("start state {start:?}"));
    }
    let v_peak = states
        .iter()
        .fold(pb.v0.max(pb.ve), |m, s| m.max(s.velocity.abs()));
    let a_peak = states
        .iter()
        .fold(0.0f64, |m, s| m.max(s.acceleration.abs()));
    let end = p.state_at(t_end);
    let direct = ramp_distance(pb.v0, pb.ve, amax, jmax);
    let position_tol = if x < direct {
        DIRECT_RAMP_TOLERANCE * x
    } else {
        ULPS * x + TINY
    };
    if !within((end.position - x).abs(), position_tol) {
        return Err(format!(
            "end position {:e} != {x:e} (relative {:e})",
            end.position,
            (end.position - x) / x
        ));
    }
    if !within((end.velocity - pb.ve).abs(), ULPS * v_peak + TINY) {
        return Err(format!("end velocity {:e} != {:e}", end.velocity, pb.ve));
    }
    if !within(end.acceleration.abs(), ULPS * a_peak + TINY) {
        return Err(format!(
            "end acceleration {:e} (peak {a_peak:e})",
            end.acceleration
        ));
    }
    let times = p.phase_start_times();
    let mut last_position = 0.0f64;
    for k in 0..7 {
        let mid = p.state_at(times[k] + 0.5 * tau[k]);
        for s in [states[k], mid] {
            let finite = [s.position, s.velocity, s.acceleration, s.jerk]
                .iter()
                .all(|v| v.is_finite());
            if !finite {
                return Err(format!("non-finite state {s:?} in phase {k}"));
            }
            if s.velocity > vmax * (1.0 + ULPS) + TINY || s.velocity < -(ULPS * v_peak + TINY) {
                return Err(format!(
                    "velocity {:e} beyond [0, {vmax:e}] in phase {k}",
                    s.velocity
                ));
            }
            if s.acceleration.abs() > amax * (1.0 + ULPS) + TINY {
                return Err(format!(
                    "acceleration {:e} beyond {amax:e} in phase {k}",
                    s.acceleration
                ));
            }
        }
        // Positions never go back (velocities are ≥ 0), up to rounding.
        if states[k + 1].position < last_position - (ULPS * x + TINY) {
            return Err(format!("position decreases at the end of phase {k}"));
        }
        last_position = states[k + 1].position;
    }
    Ok(())
}

/// The problem in other units, `x' = x·2^length` and `t' = t·2^time`: velocities
/// ×2^(length − time), accelerations ×2^(length − 2·time), jerk ×2^(length − 3·time), and
/// the duration ×2^time. `None` when a scaled value would not be a normal float (the
/// scaling would then round).
fn rescaled(pb: &PtpProblem, length: i32, time: i32) -> Option<PtpProblem> {
    let scale = |v: f64, e: i32| {
        let r = v * 2f64.powi(e);
        (v == 0.0 || (r.is_normal() && r.abs() >= f64::MIN_POSITIVE)).then_some(r)
    };
    let PtpLimits { vmax, amax, jmax } = pb.limits;
    // Exponents beyond ±1023 do not fit one powi factor: scale in two steps.
    let s = |v: f64, e: i32| scale(v, e / 2).and_then(|h| scale(h, e - e / 2));
    Some(PtpProblem::new(
        s(pb.distance, length)?,
        s(pb.v0, length - time)?,
        s(pb.ve, length - time)?,
        PtpLimits::new(
            s(vmax, length - time)?,
            s(amax, length - 2 * time)?,
            s(jmax, length - 3 * time)?,
        ),
    ))
}

/// Checks a `NotRepresentable` refusal: the quantity it names is really out of range, by
/// solving the same problem in other units (distance and time rescaled by powers of two so
/// that the distance and the claimed duration are about 1), whose profile must exist and
/// have that duration and mean velocity and acceleration once converted back. Where the
/// other units would push a parameter out of the normal range, only the claim's
/// consistency is checked.
fn check_not_representable(pb: &PtpProblem, e: &PtpError) -> Result<(), String> {
    let PtpError::NotRepresentable {
        distance,
        name,
        value,
        quantity,
        log2,
        log2_duration,
    } = *e
    else {
        return Err(format!("unexpected error {e}"));
    };
    let PtpLimits { vmax, amax, jmax } = pb.limits;
    let named = match name {
        "vmax" => vmax,
        "amax" => amax,
        "jmax" => jmax,
        "v0" => pb.v0,
        "ve" => pb.ve,
        _ => return Err(format!("names no parameter: {e}")),
    };
    let text = e.to_string();
    if distance != pb.distance || value != named || !text.contains(name) || !text.contains(quantity)
    {
        return Err(format!("inconsistent refusal {e}"));
    }
    let out = match quantity {
        "duration (s)" => log2 == log2_duration && !(-1022.0..1024.0).contains(&log2),
        "velocity" | "acceleration" => log2 < -1022.0,
        _ => return Err(format!("unknown quantity: {e}")),
    };
    if !out {
        return Err(format!("the claimed {quantity} 2^{log2} is in range: {e}"));
    }
    let length = -(pb.distance.log2().round() as i32);
    let time = -(log2_duration.round() as i32);
    let Some(other) = rescaled(pb, length, time) else {
        return Ok(());
    };
    let p = match time_optimal(&other) {
        Ok(p) => p,
        Err(e2) => return Err(format!("in other units ({other:?}) still {e2}")),
    };
    check_exact(&other, &p)?;
    let t = p.duration().log2() - f64::from(time);
    if (t - log2_duration).abs() > 1e-9 {
        return Err(format!(
            "duration 2^{t} in other units, refusal says 2^{log2_duration}"
        ));
    }
    Ok(())
}

/// [`check_too_short`] at any magnitude.
fn check_too_short_exact(pb: &PtpProblem, e: &PtpError) -> Result<(), String> {
    let PtpError::TooShort {
        distance,
        minimum,
        reachable_ve,
    } = *e
    else {
        return Err(format!("unexpected error {e}"));
    };
    let (a, j) = (pb.limits.amax, pb.limits.jmax);
    let direct = ramp_distance(pb.v0, pb.ve, a, j);
    if distance != pb.distance
        || minimum != direct
        || direct.is_nan()
        || within(direct, pb.distance)
    {
        return Err(format!("false claim: {e}, direct ramp {direct:e}"));
    }
    let (lo, hi) = (pb.v0.min(pb.ve), pb.v0.max(pb.ve));
    if !(lo..=hi).contains(&reachable_ve) {
        return Err(format!(
            "reachable ve {reachable_ve:e} outside [{lo:e}, {hi:e}]"
        ));
    }
    let covered = ramp_distance(pb.v0, reachable_ve, a, j);
    let next = if pb.ve > pb.v0 {
        reachable_ve.next_up()
    } else {
        reachable_ve.next_down()
    };
    let covered_next = ramp_distance(pb.v0, next, a, j);
    let close = covered <= pb.distance && covered >= pb.distance * (1.0 - 1e-9);
    let best_float = covered <= pb.distance && covered_next > pb.distance;
    if !(close || best_float) {
        return Err(format!(
            "reachable ve {reachable_ve:e} covers {covered:e} (next float {covered_next:e}), not {distance:e}"
        ));
    }
    let fixed = PtpProblem::new(pb.distance, pb.v0, reachable_ve, pb.limits);
    match time_optimal(&fixed) {
        Ok(p) => check_exact(&fixed, &p),
        Err(e @ PtpError::NotRepresentable { .. }) => check_not_representable(&fixed, &e),
        Err(e) => Err(format!("reachable ve rejected: {e}")),
    }
}

/// The outcome of one problem at any magnitude: `Ok` and exact, or a refusal whose claim
/// holds; anything else (including `NoConvergence`) is a failure.
fn check_any(pb: &PtpProblem) -> Result<&'static str, String> {
    match time_optimal(pb) {
        Ok(p) => check_exact(pb, &p).map(|()| "ok"),
        Err(e @ PtpError::TooShort { .. }) => check_too_short_exact(pb, &e).map(|()| "too short"),
        Err(e @ PtpError::NotRepresentable { .. }) => {
            check_not_representable(pb, &e).map(|()| "not representable")
        }
        Err(PtpError::InvalidParameter { name, value, .. })
            if ["distance", "vmax", "amax"].contains(&name)
                && value > f64::MAX * (1.0 - 2f64.powi(-40)) =>
        {
            Ok("near f64::MAX")
        }
        Err(e) => Err(format!("{e}")),
    }
}

/// The issue's three inputs: a tiny distance used to come out 4× too long (the closed-form
/// cubic lost its radicand to underflow), the smallest subnormal distance and an all-1e308
/// problem failed with an internal "root solve did not converge".
#[test]
fn issue_inputs_at_the_edges_are_exact() {
    for (x, limit) in [(1e-162, 1.0), (5e-324, 1.0), (1e308, 1e308)] {
        let pb = PtpProblem::new(x, 0.0, 0.0, PtpLimits::new(limit, limit, limit));
        let p = match time_optimal(&pb) {
            Ok(p) => p,
            Err(e) => panic!("{pb:?}: {e}"),
        };
        if let Err(msg) = check_exact(&pb, &p) {
            panic!("{pb:?}: {msg}");
        }
        // Neither vmax nor amax is reached: four jerk phases of (x/(2j))^(1/3) each.
        assert_eq!(p.case(), 13, "{pb:?}: {:?}", p.tau());
        let tau = x.cbrt() * 0.5f64.cbrt() / limit.cbrt();
        assert!(
            ((p.tau()[0] - tau) / tau).abs() < 1e-15,
            "{pb:?}: tau {:?}, expected {tau:e}",
            p.tau()
        );
        let end = p.state_at(p.duration()).position;
        assert!(
            ((end - x) / x).abs() <= 4.0 * f64::EPSILON,
            "{pb:?}: end {end:e}"
        );
    }
}

/// Velocities and limits at the edges: passing at 1 m/s through 1e-300 m (where the
/// cubic's coefficients leave the f64 range), braking from 1e200 m/s, limits so large they
/// never bind, a subnormal-free cruise at 1e-300 m/s, and the all-1e308 problem moving at
/// vmax throughout.
#[test]
fn extreme_velocities_are_exact() {
    let cases = [
        PtpProblem::new(1e-300, 1.0, 1.0, PtpLimits::new(2.0, 1.0, 1.0)),
        PtpProblem::new(1e-300, 1.0, 1.0, PtpLimits::new(1.0, 1.0, 1.0)),
        PtpProblem::new(1e300, 1e200, 0.0, PtpLimits::new(1e200, 1e150, 1e90)),
        PtpProblem::new(1.0, 0.0, 0.0, PtpLimits::new(1e300, 1.0, 1.0)),
        PtpProblem::new(1.0, 0.0, 0.0, PtpLimits::new(1e300, 1e300, 1.0)),
        PtpProblem::new(1.0, 0.0, 0.0, PtpLimits::new(1e-300, 1.0, 1e300)),
        PtpProblem::new(1e-10, 0.0, 0.0, PtpLimits::new(1e300, 1e-300, 1e300)),
        PtpProblem::new(1e308, 1e308, 1e308, PtpLimits::new(1e308, 1e308, 1e308)),
    ];
    for pb in cases {
        match check_any(&pb) {
            Ok("ok") => {}
            other => panic!("{pb:?}: {other:?}"),
        }
    }
}

/// Profiles `f64` cannot hold are refused, naming the parameter: longer than `f64::MAX`
/// seconds (too small a vmax or amax for the distance), shorter than `2^-1022` s (passing
/// a tiny distance at a huge speed), or with a cruise at a subnormal vmax or a long
/// acceleration phase at a subnormal amax; a distance next to `f64::MAX` is refused up
/// front. Before, all failed with an internal
/// message or returned a profile of zero duration.
#[test]
fn unrepresentable_profiles_are_refused_with_the_parameter_named() {
    for (pb, name, quantity) in [
        (
            PtpProblem::new(1e308, 0.0, 0.0, PtpLimits::new(1e-308, 1.0, 1.0)),
            "vmax",
            "duration (s)",
        ),
        (
            PtpProblem::new(1e308, 0.0, 0.0, PtpLimits::new(1e308, 1e-310, 1e308)),
            "amax",
            "duration (s)",
        ),
        (
            PtpProblem::new(1e300, 0.0, 0.0, PtpLimits::new(1e300, 1e-320, 1e-300)),
            "amax",
            "duration (s)",
        ),
        (
            PtpProblem::new(1e-56, 1e295, 1e295, PtpLimits::new(1e295, 1.0, 1.0)),
            "v0",
            "duration (s)",
        ),
        (
            PtpProblem::new(1e-300, 0.0, 0.0, PtpLimits::new(1e-315, 1.0, 1.0)),
            "vmax",
            "velocity",
        ),
        (
            PtpProblem::new(1e-300, 0.0, 0.0, PtpLimits::new(1.0, 1e-315, 1.0)),
            "amax",
            "acceleration",
        ),
    ] {
        match time_optimal(&pb) {
            Err(
                e @ PtpError::NotRepresentable {
                    name: n,
                    quantity: q,
                    ..
                },
            ) => {
                assert_eq!((n, q), (name, quantity), "{pb:?}: {e}");
                if let Err(msg) = check_not_representable(&pb, &e) {
                    panic!("{pb:?}: {msg}");
                }
            }
            other => panic!("{pb:?}: {other:?}"),
        }
    }
    let pb = PtpProblem::new(f64::MAX, 0.0, 0.0, PtpLimits::new(1e308, 1e308, 1e308));
    match time_optimal(&pb) {
        Err(PtpError::InvalidParameter { name, reason, .. }) => {
            assert_eq!(name, "distance");
            assert!(reason.contains("f64::MAX"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
}

/// A magnitude log-uniform over all positive floats (subnormals included), or, one time in
/// four, within `2^±70`, around the bounds of the `f64` path.
fn any_magnitude() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => (-1074.0..1023.99f64).prop_map(f64::exp2),
        1 => (-70.0..70.0f64).prop_map(f64::exp2),
    ]
}

/// A velocity as a fraction of vmax: at rest, at vmax, anywhere, or within a log-uniform
/// distance of either end.
fn any_fraction() -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(0.0),
        1 => Just(1.0),
        2 => 0.0..=1.0f64,
        1 => (-1074.0..0.0f64).prop_map(f64::exp2),
        1 => (-60.0..0.0f64).prop_map(|e| 1.0 - f64::exp2(e)),
    ]
}

fn any_problem() -> impl Strategy<Value = PtpProblem> {
    (
        any_magnitude(),
        any_magnitude(),
        any_magnitude(),
        any_magnitude(),
        any_fraction(),
        any_fraction(),
        0..4u8,
        (-14.0..0.0f64, any::<bool>()),
    )
        .prop_map(|(x, vmax, amax, jmax, f0, fe, shape, (e, above))| {
            let v0 = f0 * vmax;
            // Equal end velocities (every joint move), or independent ones; with an
            // extreme ratio of distance to velocity most of the latter are too short.
            let ve = if shape == 0 { v0 } else { fe * vmax };
            let limits = PtpLimits::new(vmax, amax, jmax);
            // One in four: just above or below the direct ramp (cases 14–17 and the
            // too-short boundary), where that distance is a float.
            let direct = ramp_distance(v0, ve, amax, jmax);
            let near = direct
                * if above {
                    1.0 + 10f64.powf(e)
                } else {
                    1.0 - 10f64.powf(e)
                };
            let x = if shape == 3 && v0 != ve && near.is_finite() && near > 0.0 {
                near
            } else {
                x
            };
            PtpProblem::new(x, v0, ve, limits)
        })
}

static SCALE_RUN: AtomicUsize = AtomicUsize::new(0);
static SCALE_COMPARED: AtomicUsize = AtomicUsize::new(0);
const SCALE_CASES: u32 = 20_000;

static EDGE_OUTCOMES: [AtomicUsize; 5] = [const { AtomicUsize::new(0) }; 5];
static EDGE_RUN: AtomicUsize = AtomicUsize::new(0);
const EDGE_CASES: u32 = 20_000;

proptest! {
    #![proptest_config(ProptestConfig {
        cases: EDGE_CASES,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(0x6564_6765_735f_7074),
        ..ProptestConfig::default()
    })]

    /// 20 000 problems with distance and limits log-uniform over the whole f64 range and
    /// velocities as fractions of vmax: each is `Ok` and exact (end position to a few ulps,
    /// end velocity ve, limits respected, all finite), or `TooShort` with a true claim, or
    /// `NotRepresentable` confirmed by solving it in other units, or a distance or limit
    /// refused for being within 2^-40 of f64::MAX. Never `NoConvergence`.
    #[test]
    fn any_magnitude_is_exact_or_refused(pb in any_problem()) {
        let r = check_any(&pb);
        let slot = match r {
            Ok("ok") => 0,
            Ok("too short") => 1,
            Ok("not representable") => 2,
            Ok(_) => 3,
            Err(_) => 4,
        };
        EDGE_OUTCOMES[slot].fetch_add(1, Ordering::Relaxed);
        if EDGE_RUN.fetch_add(1, Ordering::Relaxed) + 1 == EDGE_CASES as usize {
            let c: Vec<usize> = EDGE_OUTCOMES.iter().map(|c| c.load(Ordering::Relaxed)).collect();
            eprintln!(
                "edges: {EDGE_CASES} cases; ok {}, too short {}, not representable {}, near f64::MAX {}",
                c[0], c[1], c[2], c[3]
            );
        }
        if let Err(msg) = r {
            return Err(TestCaseError::fail(format!("{pb:?}: {msg}")));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: SCALE_CASES,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(0x7363_616c_6564_7074),
        ..ProptestConfig::default()
    })]

    /// Scale invariance: an ordinary problem, with distance and time rescaled by even
    /// powers of two far outside the f64 path's range, has the same profile in the new
    /// units (τ scaled by the time unit, the same case, or the same refusal).
    #[test]
    fn rescaled_problems_have_the_rescaled_profile(
        pb in problem(),
        length in -480..480i32,
        time in -150..150i32,
    ) {
        let (length, time) = (2 * length, 2 * time);
        let scaled = rescaled(&pb, length, time);
        if SCALE_RUN.fetch_add(1, Ordering::Relaxed) + 1 == SCALE_CASES as usize {
            eprintln!(
                "rescaled: {SCALE_CASES} cases, {} compared",
                SCALE_COMPARED.load(Ordering::Relaxed) + usize::from(scaled.is_some())
            );
        }
        let Some(scaled) = scaled else {
            return Ok(());
        };
        SCALE_COMPARED.fetch_add(1, Ordering::Relaxed);
        match (time_optimal(&pb), time_optimal(&scaled)) {
            (Ok(p), Ok(q)) => {
                check_exact(&scaled, &q).map_err(|m| TestCaseError::fail(format!("{scaled:?}: {m}")))?;
                let unit = 2f64.powi(time / 2) * 2f64.powi(time - time / 2);
                let t = p.duration();
                for (a, b) in p.tau().iter().zip(q.tau()) {
                    prop_assert!((b / unit - a).abs() <= 1e-13 * t, "{pb:?} → {scaled:?}: {:?} vs {:?}", p.tau(), q.tau());
                }
                prop_assert_eq!(p.case(), q.case());
            }
            (Err(PtpError::TooShort { reachable_ve: w, .. }), Err(PtpError::TooShort { reachable_ve: ws, .. })) => {
                let unit = 2f64.powi((length - time) / 2) * 2f64.powi(length - time - (length - time) / 2);
                prop_assert!((ws / unit - w).abs() <= 1e-9 * pb.limits.vmax, "{pb:?}: {w} vs {ws}");
            }
            (a, b) => prop_assert!(false, "{pb:?} → {scaled:?}: {a:?} vs {b:?}"),
        }
    }
}

/// `ramp_distance` at any magnitude: exact where the distance is a float (it used to give
/// NaN for two velocities of 1e308, whose sum overflowed before the zero duration
/// multiplied it, and 10⁵ times too much where `Δv·jmax` and `amax²` both underflowed),
/// `+∞` where the distance exceeds `f64::MAX`.
#[test]
fn ramp_distance_at_any_magnitude() {
    assert_eq!(ramp_distance(1e308, 1e308, 1.0, 1.0), 0.0);
    // 1e308 → 1.5e308 at amax = jmax = 1e308: Δv = 5e307 is below amax²/jmax = 1e308, so
    // the ramp lasts 2√(Δv/j) = √2 at a mean velocity of 1.25e308 (its sum 2.5e308 is not
    // a float).
    let d = ramp_distance(1e308, 1.5e308, 1e308, 1e308);
    let expected = 1.25e308 * 2f64.sqrt();
    assert!((d / expected - 1.0).abs() < 4.0 * f64::EPSILON, "{d:e}");
    // A jerk-limited ramp (Δv = 1e-50 below amax²/jmax = 1e-40) whose test Δv·j ≥ amax²
    // underflowed on both sides and took the constant-acceleration branch: 2√(Δv/j)·mean.
    let (u, w, a, j) = (0.0, 1e-50, 1e-170, 1e-300);
    let d = ramp_distance(u, w, a, j);
    let expected = 0.5 * (u + w) * 2.0 * ((w - u) / j).sqrt();
    assert!(
        (d / expected - 1.0).abs() < 4.0 * f64::EPSILON,
        "{d:e} vs {expected:e}"
    );
    assert_eq!(ramp_distance(0.0, 1e300, 1e-300, 1.0), f64::INFINITY);
    // Ordinary values: the plain formula, bit for bit.
    let (u, w, a, j) = (0.25, 1.5, 10.0, 100.0);
    assert_eq!(
        ramp_distance(u, w, a, j),
        0.5 * (u + w) * (2.0 * (a / j) + ((w - u) / a - a / j))
    );
}
