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
            ((p.duration() - tr) / tr).abs() < 1e-6,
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
/// Ruckig's time-optimal duration of the same 1-D problem to 1e-6 relative.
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
    assert!(worst <= 1e-6, "{worst_pb:?}");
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
