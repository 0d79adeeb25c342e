//! Linear segments with blends (thesis Chapter 4): the pick and place of Sec. 6.3 (Table 6.4)
//! and the multi waypoint experiment of Sec. 6.4 (Table 6.17) end to end through `plan()`, the
//! geometry of the blends (inside the spheres, NORMAL in its triangle, SPECIAL through the
//! waypoint), C² continuity across every join, every limit on dense samples of the exact
//! motion, the waypoint checks (4.40)–(4.43), the recalculation of Fig. 4.3, joint space,
//! pose robots, typed errors, and property tests over random waypoint sets.

use std::error::Error;
use std::path::{Path, PathBuf};

use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, RngSeed};
use trajgen::TaskKind;
use trajgen::check::{CheckOptions, check};
use trajgen::ik::IkSettings;
use trajgen::io::csv::SampleTable;
use trajgen::io::job::Job;
use trajgen::kinematics::description::CartesianLimits;
use trajgen::lswb::{
    Adjustment, BlendShape, CartesianLswb, KAPPA, Lswb, LswbError, LswbLimits, LswbOptions,
    LswbWaypoint, NORMAL_ACCELERATION_PEAK, NORMAL_JERK_PEAK, PieceKind, Poly, SPECIAL_HALT,
    SpeedLimit, Transition, check_waypoints, peak_acceleration, peak_jerk, plan_cartesian,
    speed_bound_acceleration, speed_bound_jerk, speed_bounds,
};
use trajgen::path::TaskPathPoint;
use trajgen::plan::{Motion, PlanOptions, cartesian_lswb, check_limits, plan};
use trajgen::trajectory::sample;
use trajgen::trajectory::{TaskMotion, Trajectory};

type TestResult = Result<(), Box<dyn Error>>;

/// Thesis results (Tables 6.5 and 6.18 as quoted in SPEC.md §6).
const THESIS_PICK_AND_PLACE_LSWB: f64 = 5.8325;
const THESIS_PICK_AND_PLACE_INDUSTRIAL: f64 = 4.0315;
const THESIS_MULTI_WAYPOINT_LSWB: f64 = 4.1460;

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

fn wp(p: &[f64], r: f64, t: Transition) -> LswbWaypoint {
    LswbWaypoint::new(p.to_vec(), r, t)
}

/// Table 6.4 (m), all NORMAL.
fn pick_and_place(transition: Transition) -> Vec<LswbWaypoint> {
    [
        ([-0.20, -0.4, 0.15], 0.0),
        ([-0.20, -0.4, 0.3585], 0.1),
        ([-0.25, 0.0, 0.3585], 0.1),
        ([0.05, 0.5, 0.3585], 0.1),
        ([0.05, 0.5, 0.15], 0.0),
    ]
    .iter()
    .map(|(p, r)| wp(p, *r, transition))
    .collect()
}

/// Table 6.17 in m (z = 0).
fn multi_waypoint(transition: Transition) -> Vec<LswbWaypoint> {
    [
        ([0.0, 0.0, 0.0], 0.0),
        ([0.0, 0.3, 0.0], 0.025),
        ([0.25, 0.3, 0.0], 0.025),
        ([0.3, 0.15, 0.0], 0.025),
        ([0.25, 0.0, 0.0], 0.025),
        ([0.0, 0.0, 0.0], 0.0),
    ]
    .iter()
    .map(|(p, r)| wp(p, *r, transition))
    .collect()
}

fn table_6_2(norm: bool) -> Result<LswbLimits, LswbError> {
    LswbLimits::new(&[0.37], &[0.89], &[4.45], norm, 3)
}

fn table_6_13() -> Result<LswbLimits, LswbError> {
    LswbLimits::new(&[0.45], &[2.5], &[25.0], false, 3)
}

/// The state of `m` at `t`: `[x, ẋ, ẍ, x⃛]`, each of `m.dim()` coordinates.
fn state(m: &Lswb, t: f64) -> [Vec<f64>; 4] {
    let d = m.dim();
    let (mut x, mut v, mut a, mut j) = (vec![0.0; d], vec![0.0; d], vec![0.0; d], vec![0.0; d]);
    m.eval(t, &mut x, &mut v, &mut a, &mut j);
    [x, v, a, j]
}

fn norm3(v: &[f64]) -> f64 {
    v[..3].iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Times covering every piece of `m`: `per_piece` + 1 evenly spread samples of each, its end
/// included.
fn piece_times(m: &Lswb, per_piece: usize) -> Vec<(usize, f64)> {
    let mut out = Vec::new();
    for (k, p) in m.pieces().iter().enumerate() {
        for i in 0..=per_piece {
            let t = p.start + p.duration * (i as f64 / per_piece as f64);
            out.push((k, t.min(m.duration())));
        }
    }
    out
}

/// Largest ratio of |ẋ|, |ẍ|, |x⃛| to `limits` over `times` (per axis, or the translational
/// magnitude with `norm`).
fn max_ratios(m: &Lswb, limits: &LswbLimits, times: &[(usize, f64)]) -> [f64; 3] {
    let lims = [limits.velocity(), limits.acceleration(), limits.jerk()];
    let nd = limits.norm_dims();
    let mut worst = [0.0f64; 3];
    for &(_, t) in times {
        let s = state(m, t);
        for order in 0..3 {
            let v = &s[order + 1];
            let lim = lims[order];
            if nd > 0 {
                worst[order] = worst[order].max(norm3(v) / lim[0]);
            }
            for k in nd..v.len() {
                worst[order] = worst[order].max(v[k].abs() / lim[k]);
            }
        }
    }
    worst
}

/// Continuity of position, velocity and acceleration across every join of `m`: the state just
/// before the join (δ = 1e-9 s earlier) against the state at it, within what the bounded
/// velocity, acceleration and jerk allow over δ (plus rounding).
fn assert_c2(m: &Lswb, limits: &LswbLimits) {
    let delta = 1e-9;
    let vmax = limits.velocity().iter().fold(0.0f64, |a, b| a.max(*b));
    let amax = limits.acceleration().iter().fold(0.0f64, |a, b| a.max(*b));
    let jmax = limits.jerk().iter().fold(0.0f64, |a, b| a.max(*b));
    let mut joins: Vec<f64> = m.pieces().iter().map(|p| p.start).collect();
    joins.push(m.duration());
    for &t in joins.iter().skip(1) {
        let before = state(m, t - delta);
        let at = state(m, t);
        for k in 0..m.dim() {
            let dx = (at[0][k] - before[0][k]).abs();
            let dv = (at[1][k] - before[1][k]).abs();
            let da = (at[2][k] - before[2][k]).abs();
            assert!(
                dx <= 4.0 * vmax * delta + 1e-12,
                "position jump {dx:e} at t = {t}"
            );
            assert!(
                dv <= 4.0 * amax * delta + 1e-11,
                "velocity jump {dv:e} at t = {t}"
            );
            assert!(
                da <= 4.0 * jmax * delta + 1e-9,
                "acceleration jump {da:e} at t = {t}"
            );
        }
    }
    // Inside the pieces: the velocity is the derivative of the position and the acceleration
    // that of the velocity (central differences with Taylor bounds).
    for (_, t) in piece_times(m, 7) {
        // A step well above the rounding of t.
        let h = 1e-5 * t.max(1.0);
        if t - h < 0.0 || t + h > m.duration() {
            continue;
        }
        let (lo, mid, hi) = (state(m, t - h), state(m, t), state(m, t + h));
        for k in 0..m.dim() {
            let d1 = (hi[0][k] - lo[0][k]) / (2.0 * h);
            let d2 = (hi[1][k] - lo[1][k]) / (2.0 * h);
            assert!(
                (d1 - mid[1][k]).abs() <= jmax * h * h + 1e-9,
                "velocity is not dx/dt at t = {t}: {d1} vs {}",
                mid[1][k]
            );
            assert!(
                (d2 - mid[2][k]).abs() <= 2.0 * jmax * h + 1e-8,
                "acceleration is not dv/dt at t = {t}: {d2} vs {}",
                mid[2][k]
            );
        }
    }
}

/// The waypoints and radii after the checks, by the caller's index.
fn radii_after_checks(input: &[LswbWaypoint], dim: usize) -> Result<Vec<f64>, LswbError> {
    let c = check_waypoints(input, dim, 3)?;
    let mut r = vec![0.0; input.len()];
    for w in &c.waypoints {
        r[w.index] = w.radius;
    }
    Ok(r)
}

/// Geometry: every blend inside its sphere (and NORMAL in its triangle, SPECIAL through its
/// waypoint), every segment on the straight line between its waypoints and outside the
/// spheres at its ends; all to `tol`.
fn assert_geometry(m: &Lswb, input: &[LswbWaypoint], tol: f64) -> Result<(), LswbError> {
    let radii = radii_after_checks(input, m.dim())?;
    let p = |i: usize| &input[i].point;
    let sub = |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x - y).collect() };
    let dot = |a: &[f64], b: &[f64]| a[..3].iter().zip(&b[..3]).map(|(x, y)| x * y).sum::<f64>();
    for (piece, span) in m.pieces().iter().enumerate() {
        let times: Vec<f64> = (0..=200)
            .map(|i| span.start + span.duration * (f64::from(i) / 200.0))
            .collect();
        match span.kind {
            PieceKind::Segment => {
                let seg = m
                    .segments()
                    .iter()
                    .find(|s| s.from == span.waypoint && s.duration > 0.0)
                    .ok_or(LswbError::TooFewWaypoints(piece))?;
                let (a, b) = (p(seg.from), p(seg.to));
                let d = sub(b, a);
                let len = dot(&d, &d).sqrt();
                for &t in &times {
                    let x = &state(m, t)[0];
                    let rel = sub(x, a);
                    let along = dot(&rel, &d) / len;
                    let off: Vec<f64> = rel
                        .iter()
                        .zip(&d)
                        .map(|(r, dd)| r - along * dd / len)
                        .collect();
                    assert!(
                        norm3(&off) <= tol,
                        "t = {t}: {:e} off the line {} -> {}",
                        norm3(&off),
                        seg.from + 1,
                        seg.to + 1
                    );
                    assert!(
                        along >= radii[seg.from] - tol && along <= len - radii[seg.to] + tol,
                        "t = {t}: inside a sphere while on segment {} -> {}",
                        seg.from + 1,
                        seg.to + 1
                    );
                }
            }
            PieceKind::Blend => {
                let b = m
                    .blends()
                    .iter()
                    .find(|b| b.waypoint == span.waypoint)
                    .ok_or(LswbError::TooFewWaypoints(piece))?;
                let w = b.waypoint;
                let seg_in = m
                    .segments()
                    .iter()
                    .find(|s| s.to == w)
                    .ok_or(LswbError::TooFewWaypoints(w))?;
                let seg_out = m
                    .segments()
                    .iter()
                    .find(|s| s.from == w)
                    .ok_or(LswbError::TooFewWaypoints(w))?;
                let unit = |a: &[f64], c: &[f64]| {
                    let d = sub(c, a);
                    let l = dot(&d, &d).sqrt();
                    d.iter().map(|x| x / l).collect::<Vec<f64>>()
                };
                let u1 = unit(p(seg_in.from), p(w));
                let u2 = unit(p(w), p(seg_out.to));
                for &t in &times {
                    let x = &state(m, t)[0];
                    let rel = sub(x, p(w));
                    assert!(
                        norm3(&rel) <= b.radius + tol,
                        "t = {t}: {} from waypoint {}, radius {}",
                        norm3(&rel),
                        w + 1,
                        b.radius
                    );
                    if b.halt == 0.5 {
                        // rel = −α u1 + β u2 with α, β ≥ 0 and α + β ≤ ε.
                        let (g11, g12, g22) = (dot(&u1, &u1), dot(&u1, &u2), dot(&u2, &u2));
                        let det = g11 * g22 - g12 * g12;
                        if det > 1e-12 {
                            let (r1, r2) = (dot(&rel, &u1), dot(&rel, &u2));
                            let alpha = -(g22 * r1 - g12 * r2) / det;
                            let beta = (g11 * r2 - g12 * r1) / det;
                            let fit: Vec<f64> = (0..3)
                                .map(|k| rel[k] + alpha * u1[k] - beta * u2[k])
                                .collect();
                            assert!(norm3(&fit) <= tol, "t = {t}: off the blend's plane");
                            assert!(
                                alpha >= -tol && beta >= -tol && alpha + beta <= b.radius + tol,
                                "t = {t}: NORMAL blend at waypoint {} leaves its triangle \
                                 ({alpha}, {beta})",
                                w + 1
                            );
                        }
                    }
                }
                let mid = state(m, span.start + 0.5 * span.duration);
                if b.halt != 0.5 {
                    let miss = norm3(&sub(&mid[0], p(w)));
                    assert!(miss <= tol, "SPECIAL misses waypoint {} by {miss:e}", w + 1);
                }
            }
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// The thesis cases through plan().
// ---------------------------------------------------------------------------------------------

/// Pick and place (Table 6.4, Table 6.2 limits per axis) through `plan()`: feasible on every
/// joint and Cartesian limit, faster than the thesis's LSwB; what bounds each piece is
/// printed.
#[test]
fn pick_and_place_beats_the_thesis_with_every_limit_held() -> TestResult {
    let (job, robot) = Job::load(&robots().join("jobs/pick-and-place.toml"))?;
    let planned = plan(&job, &robot, &PlanOptions::default())?;
    let r = &planned.report;
    eprintln!(
        "pick and place (Table 6.4): LSwB {:.4} s (thesis LSwB {THESIS_PICK_AND_PLACE_LSWB} s, \
         industrial {THESIS_PICK_AND_PLACE_INDUSTRIAL} s); {r}",
        planned.duration
    );
    assert!(r.feasible, "{r}");
    assert!(planned.duration < THESIS_PICK_AND_PLACE_LSWB);
    // What bounds the time: the motion the plan verified.
    let Motion::CartesianLswb(traj) = &planned.motion else {
        return Err("a Cartesian LSwB job planned as another motion".into());
    };
    let m = traj.motion().lswb();
    assert!((m.duration() - planned.duration).abs() < 1e-12);
    let (fitted, fit) = cartesian_lswb(&job, &robot)?;
    // The fit's own measurement found the joint peaks (segment 3 -> 4 turns the base fastest
    // between two measured instants): the verification did not have to slow the motion again.
    assert_eq!(
        fitted.duration().to_bits(),
        planned.duration.to_bits(),
        "fitted {} s, planned {} s",
        fitted.duration(),
        planned.duration
    );
    for b in m.blends() {
        eprintln!(
            "  blend at waypoint {}: speed {:.4} m/s set by {} (bounds: velocity {:.4}, \
             acceleration {:.4}, jerk {:.4}), {:.4} s",
            b.waypoint + 1,
            b.speed,
            b.limited_by.as_str(),
            b.bounds.velocity,
            b.bounds.acceleration,
            b.bounds.jerk,
            b.duration
        );
    }
    for s in m.segments() {
        eprintln!(
            "  segment {} -> {}: {:.4} m, {:.4} -> {:.4} m/s, peak {:.4} (r-limit {:.4}), case {}, \
             {:.4} s",
            s.from + 1,
            s.to + 1,
            s.travel,
            s.v0,
            s.ve,
            s.peak_velocity,
            s.limits.vmax,
            s.case,
            s.duration
        );
    }
    for s in &fit.slowed {
        eprintln!(
            "  slowed for the joint limits: {:?} at waypoint {}: time factor {:.4}, velocity \
             factor {:.4}",
            s.kind,
            s.waypoint + 1,
            s.time,
            s.velocity
        );
    }
    // Without the joint limits (the thesis's setting: Cartesian limits only).
    let cartesian_only = Lswb::plan(&pick_and_place(Transition::Normal), &table_6_2(false)?, 3)?;
    eprintln!(
        "  Cartesian limits only (as in the thesis): {:.4} s",
        cartesian_only.duration()
    );
    assert!(cartesian_only.duration() <= m.duration());
    // Events: on arrival at the pick and the place location.
    let times: Vec<f64> = planned.events.iter().map(|e| e.time).collect();
    assert_eq!(times.len(), 2);
    assert_eq!(times[0], 0.0);
    assert!((times[1] - planned.duration).abs() < 1e-12);
    Ok(())
}

/// Multi waypoint (Table 6.17 on the XY stage, Table 6.13 limits per axis) through `plan()`:
/// feasible, faster than the thesis's LSwB.
#[test]
fn multi_waypoint_beats_the_thesis_with_every_limit_held() -> TestResult {
    let (job, robot) = Job::load(&robots().join("jobs/multi-waypoint.toml"))?;
    let planned = plan(&job, &robot, &PlanOptions::default())?;
    let r = &planned.report;
    eprintln!(
        "multi waypoint (Table 6.17): LSwB {:.4} s (thesis LSwB {THESIS_MULTI_WAYPOINT_LSWB} s); {r}",
        planned.duration
    );
    assert!(r.feasible, "{r}");
    assert!(planned.duration < THESIS_MULTI_WAYPOINT_LSWB);
    let m = Lswb::plan(&multi_waypoint(Transition::Normal), &table_6_13()?, 3)?;
    for b in m.blends() {
        eprintln!(
            "  blend at waypoint {}: {:.4} m/s set by {}, {:.4} s",
            b.waypoint + 1,
            b.speed,
            b.limited_by.as_str(),
            b.duration
        );
    }
    eprintln!("  exact Cartesian plan: {:.4} s", m.duration());
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Geometry, continuity and limits of the exact motion.
// ---------------------------------------------------------------------------------------------

/// Both thesis cases, NORMAL and SPECIAL, per-axis and norm limits: inside the spheres, on
/// the lines, NORMAL in its triangle, SPECIAL through the waypoint (1e-9 m); C²; every limit on
/// dense samples.
#[test]
fn thesis_paths_stay_in_their_spheres_are_c2_and_hold_every_limit() -> TestResult {
    for (transition, kappa) in [
        (Transition::Normal, KAPPA),
        (Transition::Special, KAPPA),
        (Transition::Normal, 5.5),
        (Transition::Special, 5.0),
    ] {
        for (name, input, limits) in [
            (
                "pick and place",
                pick_and_place(transition),
                table_6_2(false)?,
            ),
            (
                "pick and place, norm",
                pick_and_place(transition),
                table_6_2(true)?,
            ),
            ("multi waypoint", multi_waypoint(transition), table_6_13()?),
        ] {
            let options = LswbOptions {
                kappa,
                ..LswbOptions::default()
            };
            let m = Lswb::plan_with(&input, &limits, 3, &options)?;
            assert_geometry(&m, &input, 1e-9)?;
            assert_c2(&m, &limits);
            let ratios = max_ratios(&m, &limits, &piece_times(&m, 2000));
            eprintln!(
                "{name} {transition:?} kappa {kappa}: {:.4} s, max ratios v {:.9} a {:.9} j {:.9}",
                m.duration(),
                ratios[0],
                ratios[1],
                ratios[2]
            );
            for r in ratios {
                assert!(r <= 1.0 + 1e-9, "{name} {transition:?}: ratio {r}");
            }
            // Time-optimal in the sense of the thesis: some limit is reached.
            assert!(ratios.iter().any(|&r| r > 1.0 - 1e-6), "{ratios:?}");
        }
    }
    Ok(())
}

/// Beyond the thesis: the acceleration compensation κ = 15/2 minimises the average squared
/// acceleration, not the time, and its end jerk bounds every pick-and-place blend. With
/// κ = 11/2 the same pick and place (same spheres, same limits, joint limits included) is
/// independently checked feasible and under 5 s.
#[test]
fn smaller_acceleration_compensation_brings_pick_and_place_under_five_seconds() -> TestResult {
    let (job, robot) = Job::load(&robots().join("jobs/pick-and-place.toml"))?;
    let limits = trajgen::plan::cartesian_limits(&job, &robot).ok_or("no Cartesian limits")?;
    let joint = job.effective_joint_limits(trajgen::Kinematics::joint_limits(&robot));
    let start = job.start_configuration(trajgen::Kinematics::joint_limits(&robot));
    let options = LswbOptions {
        kappa: 5.5,
        ..LswbOptions::default()
    };
    let (traj, fit) = plan_cartesian(
        &robot,
        &pick_and_place(Transition::Normal),
        &limits,
        &joint,
        &start,
        IkSettings::default(),
        &options,
    )?;
    let samples = sample(&traj, &robot, job.sample_rate)?;
    let report = check(
        &SampleTable::from_samples(&samples),
        &robot,
        &check_limits(&job, &robot),
        &CheckOptions::default(),
    );
    let m = traj.motion().lswb();
    eprintln!(
        "pick and place with kappa = 5.5: {:.4} s ({} fitting rounds); {report}",
        m.duration(),
        fit.rounds
    );
    for b in m.blends() {
        eprintln!(
            "  blend at waypoint {}: {:.4} m/s set by {}, {:.4} s",
            b.waypoint + 1,
            b.speed,
            b.limited_by.as_str(),
            b.duration
        );
    }
    assert!(report.feasible, "{report}");
    assert!(m.duration() < 5.0, "{}", m.duration());
    assert!(matches!(
        Lswb::plan_with(
            &pick_and_place(Transition::Normal),
            &table_6_2(false)?,
            3,
            &LswbOptions {
                kappa: 4.0,
                ..LswbOptions::default()
            }
        ),
        Err(LswbError::InvalidKappa(_))
    ));
    Ok(())
}

/// The closed forms of the thesis for NORMAL, (4.34)–(4.38), against the blend itself: the
/// peak acceleration and jerk magnitudes of the sampled blend equal (4.34) and (4.37); the
/// exact polynomial peaks equal the constants 5/4 and 15; per-axis bounds allow at least the
/// magnitude bounds (4.36), (4.38).
#[test]
fn normal_blend_peaks_match_the_thesis_closed_forms() -> TestResult {
    let shape = BlendShape::normal();
    assert_eq!(KAPPA, 7.5);
    // g = c2 for NORMAL: its exact peaks.
    let g = shape.weights(1);
    let g2 = g[2].max_abs_unit();
    let g3 = g[3].max_abs_unit();
    assert!((g2 - NORMAL_ACCELERATION_PEAK).abs() < 1e-14, "{g2}");
    assert!((g3 - NORMAL_JERK_PEAK).abs() < 1e-12, "{g3}");
    for deg in [20.0f64, 45.0, 90.0, 135.0, 170.0, 180.0] {
        let th = deg.to_radians();
        let u1 = [1.0, 0.0, 0.0];
        let u2 = [-th.cos(), th.sin(), 0.0]; // angle θ at the waypoint between the segments
        let cos_t = trajgen::lswb::cos_theta(&u1, &u2);
        assert!((cos_t - th.cos()).abs() < 1e-12);
        let (eps, v) = (0.1, 0.3);
        // Sample the blend at speed v: x(s) = p_a + (ε/h)(c1 u1 + c2 u2), 2τ = ε/(h v).
        let h = shape.halt();
        let tb = eps / (h * v);
        let (mut acc, mut jerk) = (0.0f64, 0.0f64);
        for i in 0..=20000 {
            let s = f64::from(i) / 20000.0;
            let w = shape.weights_at(s);
            let a: Vec<f64> = (0..3)
                .map(|k| (eps / h) * (w[2][0] * u1[k] + w[2][1] * u2[k]) / (tb * tb))
                .collect();
            let j: Vec<f64> = (0..3)
                .map(|k| (eps / h) * (w[3][0] * u1[k] + w[3][1] * u2[k]) / (tb * tb * tb))
                .collect();
            acc = acc.max(norm3(&a));
            jerk = jerk.max(norm3(&j));
        }
        let (a_thesis, j_thesis) = (peak_acceleration(v, eps, cos_t), peak_jerk(v, eps, cos_t));
        assert!(
            (acc - a_thesis).abs() <= 1e-6 * a_thesis + 1e-12,
            "{deg}°: {acc} vs {a_thesis}"
        );
        assert!(
            (jerk - j_thesis).abs() <= 1e-9 * j_thesis + 1e-12,
            "{deg}°: {jerk} vs {j_thesis}"
        );
        // Bounds: norm limits reproduce (4.36)/(4.38); per axis allow at least as much.
        let norm = table_6_2(true)?;
        let b = speed_bounds(&shape, eps, &u1, &u2, &norm);
        if !(179.0..=181.0).contains(&deg) {
            let (sa, sj) = (
                speed_bound_acceleration(0.89, eps, cos_t),
                speed_bound_jerk(4.45, eps, cos_t),
            );
            assert!((b.acceleration - sa).abs() <= 1e-12 * sa, "{deg}°");
            assert!((b.jerk - sj).abs() <= 1e-12 * sj, "{deg}°");
            let per_axis = speed_bounds(&shape, eps, &u1, &u2, &table_6_2(false)?);
            assert!(per_axis.acceleration >= sa * (1.0 - 1e-12));
            assert!(per_axis.jerk >= sj * (1.0 - 1e-12));
        }
    }
    Ok(())
}

/// The speed bounds on the blend itself, for both shapes and random directions: sampling the
/// blend densely at its bound gives peaks that reach the binding limit and exceed none.
#[test]
fn blend_speed_bounds_are_exact_on_the_sampled_blend() -> TestResult {
    let limits = LswbLimits::new(
        &[0.45, 0.3, 0.6],
        &[2.5, 1.0, 4.0],
        &[25.0, 10.0, 40.0],
        false,
        3,
    )?;
    let dirs = [
        ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.6, 0.8, 0.0], [-0.8, 0.0, 0.6]),
        ([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]),
        ([0.48, 0.6, 0.64], [0.64, -0.48, 0.6]),
        ([1.0, 0.0, 0.0], [0.999, 0.0447101778, 0.0]),
    ];
    for shape in [BlendShape::normal(), BlendShape::special()] {
        for (u1, u2) in dirs {
            let l2 = u2.iter().map(|x| x * x).sum::<f64>().sqrt();
            let u2: Vec<f64> = u2.iter().map(|x| x / l2).collect();
            let eps = 0.05;
            let b = speed_bounds(&shape, eps, &u1, &u2, &limits);
            let v = b.speed();
            let h = shape.halt();
            let tb = eps / (h * v);
            let mut worst = [0.0f64; 3];
            for i in 0..=40000 {
                let s = f64::from(i) / 40000.0;
                let w = shape.weights_at(s);
                for k in 0..3 {
                    for order in 1..=3 {
                        let val = (eps / h) * (w[order][0] * u1[k] + w[order][1] * u2[k])
                            / tb.powi(order as i32);
                        let lim =
                            [limits.velocity(), limits.acceleration(), limits.jerk()][order - 1][k];
                        worst[order - 1] = worst[order - 1].max(val.abs() / lim);
                    }
                }
            }
            let top = worst.iter().fold(0.0f64, |a, b| a.max(*b));
            assert!(top <= 1.0 + 1e-9, "{worst:?}");
            assert!(top >= 1.0 - 1e-6, "no limit reached: {worst:?}");
        }
    }
    Ok(())
}

/// SPECIAL: the halt parameter `½ − κ/32` makes the blend pass exactly through the waypoint,
/// and every blend shape stays within its sphere for any angle.
#[test]
fn special_passes_through_the_waypoint_for_any_angle() {
    assert!((SPECIAL_HALT - 17.0 / 64.0).abs() < 1e-16);
    let shape = BlendShape::special();
    for deg in [1.0f64, 30.0, 90.0, 150.0, 180.0] {
        let th = deg.to_radians();
        let (u1, u2) = ([1.0, 0.0], [th.cos(), th.sin()]);
        let h = shape.halt();
        let w = shape.weights_at(0.5);
        // x(½) − p₂ = (ε/h)(c1 u1 + c2 u2) − ε u1, with ε = 1.
        let miss: f64 = (0..2)
            .map(|k| ((w[0][0] * u1[k] + w[0][1] * u2[k]) / h - u1[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(miss < 1e-15, "{deg}°: {miss:e}");
        for s in 0..=1000 {
            let w = shape.weights_at(f64::from(s) / 1000.0);
            let d: f64 = (0..2)
                .map(|k| ((w[0][0] * u1[k] + w[0][1] * u2[k]) / h - u1[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(d <= 1.0 + 1e-12, "{deg}°: {d}");
        }
    }
    // The polynomial maximum is exact.
    let p = Poly::new(&[0.0, 4.0, -4.0]);
    assert!((p.max_abs_unit() - 1.0).abs() < 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Sec. 4.3: waypoint checks and the recalculation of Fig. 4.3.
// ---------------------------------------------------------------------------------------------

/// Coincident points (the larger radius goes), intersecting spheres shrunk in their ratio
/// (4.40)–(4.43), first and last point as stops, a sphere towards a stop: each reported.
#[test]
fn waypoint_checks_adjust_and_report() -> TestResult {
    let n = Transition::Normal;
    let input = [
        wp(&[0.0, 0.0, 0.0], 0.2, n),
        wp(&[1.0, 0.0, 0.0], 0.6, n),
        wp(&[1.0, 0.0, 0.0], 0.3, n),
        wp(&[1.0, 1.0, 0.0], 0.9, n),
        wp(&[2.0, 1.0, 0.0], 0.0, n),
    ];
    let c = check_waypoints(&input, 3, 3)?;
    for a in &c.adjustments {
        eprintln!("  {a}");
    }
    let kept: Vec<usize> = c.waypoints.iter().map(|w| w.index).collect();
    assert_eq!(kept, vec![0, 2, 3, 4]);
    assert_eq!(c.kept_as, vec![0, 1, 1, 2, 3]);
    // (4.40): 0.3 + 0.9 > 1 → ε* = 0.25, radii 0.25 and 0.75; then 0.75 towards the stop at
    // distance 1 is capped at 0.5.
    let r: Vec<f64> = c.waypoints.iter().map(|w| w.radius).collect();
    assert_eq!(r[0], 0.0);
    assert!(
        (r[1] - 0.25).abs() < 1e-15 && (r[2] - 0.5).abs() < 1e-15,
        "{r:?}"
    );
    assert!(
        c.adjustments
            .iter()
            .any(|a| matches!(a, Adjustment::EndpointStop { waypoint: 0, .. }))
    );
    assert!(c.adjustments.iter().any(|a| matches!(
        a,
        Adjustment::Coincident {
            dropped: 1,
            kept: 2,
            ..
        }
    )));
    assert!(c.adjustments.iter().any(|a| matches!(
        a,
        Adjustment::Intersecting {
            waypoint: 2,
            neighbour: 3,
            ..
        }
    )));
    assert!(c.adjustments.iter().any(|a| matches!(
        a,
        Adjustment::BeforeStop {
            waypoint: 3,
            stop: 4,
            ..
        }
    )));
    let message = c.adjustments[0].to_string();
    assert!(message.contains("waypoints[0]"), "{message}");
    // The motion through them is planned and passes the deleted waypoint with the kept one.
    let limits = table_6_13()?;
    let m = Lswb::plan(&input, &limits, 3)?;
    assert_eq!(m.arrival_times()[1], m.arrival_times()[2]);
    assert_geometry(&m, &input, 1e-9)?;
    assert_c2(&m, &limits);
    Ok(())
}

/// Touching spheres (zero-length segment between two blends) and a reversal (180°).
#[test]
fn touching_spheres_and_reversals_plan_and_stay_c2() -> TestResult {
    let n = Transition::Normal;
    let input = [
        wp(&[0.0, 0.0, 0.0], 0.0, n),
        wp(&[0.4, 0.0, 0.0], 0.1, n),
        wp(&[0.4, 0.2, 0.0], 0.1, n),
        wp(&[0.0, 0.2, 0.0], 0.05, Transition::Special),
        wp(&[0.4, 0.2, 0.0], 0.05, n),
        wp(&[0.4, 0.6, 0.0], 0.0, n),
    ];
    let limits = table_6_13()?;
    let m = Lswb::plan(&input, &limits, 3)?;
    assert!(
        m.segments().iter().any(|s| s.duration == 0.0),
        "no zero-length segment"
    );
    assert_geometry(&m, &input, 1e-9)?;
    assert_c2(&m, &limits);
    let r = max_ratios(&m, &limits, &piece_times(&m, 2000));
    assert!(r.iter().all(|&x| x <= 1.0 + 1e-9), "{r:?}");
    Ok(())
}

/// Fig. 4.3: a blend whose bound cannot be left in the short segment after it: the begin
/// velocity of that segment is redefined and the segment before recalculated.
#[test]
fn short_segment_redefines_the_begin_velocity_and_recalculates_the_previous_one() -> TestResult {
    let n = Transition::Normal;
    // A long straight approach, a gentle turn (high blend bound) and a short line to a stop.
    let input = [
        wp(&[0.0, 0.0, 0.0], 0.0, n),
        wp(&[1.0, 0.0, 0.0], 0.2, n),
        wp(&[1.25, 0.05, 0.0], 0.0, n),
    ];
    let limits = LswbLimits::new(&[1.0], &[2.0], &[20.0], false, 3)?;
    let m = Lswb::plan(&input, &limits, 3)?;
    let b = m.blends()[0];
    eprintln!(
        "blend bound {:?}, speed {} ({:?})",
        b.bounds, b.speed, b.limited_by
    );
    assert_eq!(b.limited_by, SpeedLimit::Decelerate);
    assert!(b.speed < b.bounds.speed());
    assert!(m.profile_computations() > m.segments().len());
    // The last segment decelerates from exactly the blend speed to rest within its length.
    let last = m.segments()[1];
    assert_eq!(last.v0, b.speed);
    assert!(matches!(last.case, 14..=17), "case {}", last.case);
    assert_c2(&m, &limits);
    Ok(())
}

/// Bad input is a typed error naming the waypoint (1-based in the message), never a panic.
#[test]
fn bad_input_is_a_typed_error() -> TestResult {
    let n = Transition::Normal;
    let limits = table_6_13()?;
    let cases: Vec<(Vec<LswbWaypoint>, &str)> = vec![
        (vec![wp(&[0.0, 0.0, 0.0], 0.0, n)], "at least 2"),
        (
            vec![
                wp(&[0.0, 0.0, 0.0], 0.0, n),
                wp(&[0.0, f64::NAN, 0.0], 0.0, n),
            ],
            "waypoints[1]",
        ),
        (
            vec![
                wp(&[0.0, 0.0, 0.0], 0.0, n),
                wp(&[1.0, 0.0, 0.0], -0.1, n),
                wp(&[1.0, 1.0, 0.0], 0.0, n),
            ],
            "waypoints[1]: blend radius",
        ),
        (
            vec![wp(&[0.0, 0.0], 0.0, n), wp(&[1.0, 0.0, 0.0], 0.0, n)],
            "waypoints[0]: 2 coordinates",
        ),
        (
            vec![wp(&[0.5, 0.5, 0.5], 0.0, n), wp(&[0.5, 0.5, 0.5], 0.2, n)],
            "coincide",
        ),
    ];
    for (input, want) in cases {
        match Lswb::plan(&input, &limits, 3) {
            Ok(_) => panic!("accepted: {input:?}"),
            Err(e) => assert!(e.to_string().contains(want), "{e} (want {want})"),
        }
    }
    match LswbLimits::new(&[0.45], &[-2.5], &[25.0], false, 3) {
        Ok(_) => panic!("negative acceleration limit accepted"),
        Err(e) => assert!(e.to_string().contains("acceleration"), "{e}"),
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Joint space and pose robots.
// ---------------------------------------------------------------------------------------------

/// Joint-space LSwB (Sec. 4.4) on the Scorbot through `plan()`: feasible, C², blends in joint
/// space inside their spheres.
#[test]
fn joint_space_lswb_through_plan_is_feasible() -> TestResult {
    let text = r#"
robot = "../scorbot.toml"
planner = "lswb"
space = "joint"

[[waypoints]]
joints = [0.0, -0.5, 1.0]

[[waypoints]]
joints = [0.6, -1.0, 1.4]
blend = 0.2

[[waypoints]]
joints = [1.2, -1.4, 1.8]
blend = 0.3
transition = "special"

[[waypoints]]
joints = [-0.4, -0.8, 0.9]
"#;
    let path = robots().join("jobs/inline-joint-lswb.toml");
    let job = Job::parse_str(text, &path)?;
    let robot = job.open_robot()?;
    job.validate(&robot)?;
    let planned = plan(&job, &robot, &PlanOptions::default())?;
    eprintln!(
        "joint-space LSwB: {:.4} s; {}",
        planned.duration, planned.report
    );
    assert!(planned.report.feasible, "{}", planned.report);
    let input: Vec<LswbWaypoint> = job
        .waypoints
        .iter()
        .map(|w| match &w.target {
            trajgen::io::job::Target::Joints(q) => wp(q, w.blend, w.transition),
            _ => wp(&[], 0.0, w.transition),
        })
        .collect();
    let limits = LswbLimits::from_joints(
        &job.effective_joint_limits(trajgen::Kinematics::joint_limits(&robot)),
    )?;
    let m = Lswb::plan(&input, &limits, 3)?;
    assert!((m.duration() - planned.duration).abs() < 1e-12);
    assert_geometry(&m, &input, 1e-9)?;
    assert_c2(&m, &limits);
    Ok(())
}

/// The unit quaternion `(w, x, y, z)` of a roll-pitch-yaw, its sign flipped to lie on the
/// side of `near` (the short way from it).
fn quaternion_near(rpy: &[f64], near: Option<&[f64]>) -> Vec<f64> {
    let q = nalgebra::UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]);
    let mut q = vec![q.w, q.i, q.j, q.k];
    if near.is_some_and(|p| p.iter().zip(&q).map(|(a, b)| a * b).sum::<f64>() < 0.0) {
        q.iter_mut().for_each(|v| *v = -*v);
    }
    q
}

/// A pose task: the orientation turns the short way with the position, as one LSwB in the
/// position and the quaternion of each waypoint (signs chosen for the short way). On every
/// segment the rotation is the normalised chord between the end quaternions at the fraction
/// of the position's progress (the geodesic); the seven coordinates are C² and hold their
/// limits (the quaternion's at half the smallest roll-pitch-yaw limit); the roll, pitch and
/// yaw handed over are those of the planned quaternion. One waypoint turns roll through ±π,
/// which the short way crosses without a jump.
#[test]
fn pose_task_turns_the_short_way_through_segments_and_blends() -> TestResult {
    let n = Transition::Normal;
    let input = [
        wp(&[0.4, 0.0, 0.3, 3.0, 0.0, 0.0], 0.0, n),
        wp(&[0.4, 0.3, 0.3, -3.0, 0.3, 0.2], 0.08, n),
        wp(&[0.1, 0.3, 0.4, 2.8, 0.3, 0.6], 0.08, Transition::Special),
        wp(&[0.1, 0.0, 0.2, 2.8, 0.0, 0.6], 0.0, n),
    ];
    let cart = CartesianLimits {
        velocity: Some(vec![0.5, 0.5, 0.5, 1.0, 1.0, 1.0]),
        acceleration: Some(vec![2.0, 2.0, 2.0, 3.0, 3.0, 3.0]),
        jerk: Some(vec![20.0, 20.0, 20.0, 10.0, 10.0, 10.0]),
        norm: false,
    };
    let motion = CartesianLswb::plan(TaskKind::Pose, &input, &cart)?;
    let m = motion.lswb();
    assert_eq!(m.dim(), 7);
    let mut quaternions: Vec<LswbWaypoint> = Vec::new();
    for w in &input {
        let near = quaternions.last().map(|p: &LswbWaypoint| &p.point[3..]);
        let mut point = w.point[..3].to_vec();
        point.extend(quaternion_near(&w.point[3..], near));
        quaternions.push(wp(&point, w.blend, w.transition));
    }
    let limits = LswbLimits::new(
        &[0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5],
        &[2.0, 2.0, 2.0, 1.5, 1.5, 1.5, 1.5],
        &[20.0, 20.0, 20.0, 5.0, 5.0, 5.0, 5.0],
        false,
        7,
    )?;
    assert_geometry(m, &quaternions, 1e-9)?;
    assert_c2(m, &limits);
    let r = max_ratios(m, &limits, &piece_times(m, 1000));
    assert!(r.iter().all(|&x| x <= 1.0 + 1e-9), "{r:?}");
    let unit = |q: &[f64]| {
        nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]))
    };
    let mut p = TaskPathPoint::new(TaskKind::Pose);
    let mut roll_step = 0.0f64;
    let mut last_roll: Option<f64> = None;
    for span in m.pieces().iter().filter(|p| p.kind == PieceKind::Segment) {
        let seg = m
            .segments()
            .iter()
            .find(|s| s.from == span.waypoint)
            .ok_or("segment")?;
        let (a, b) = (&quaternions[seg.from].point, &quaternions[seg.to].point);
        let len = norm3(&[b[0] - a[0], b[1] - a[1], b[2] - a[2]]);
        for i in 0..=50 {
            let t = span.start + span.duration * f64::from(i) / 50.0;
            let x = &state(m, t)[0];
            let f = norm3(&[x[0] - a[0], x[1] - a[1], x[2] - a[2]]) / len;
            let chord: Vec<f64> = (3..7).map(|k| a[k] + f * (b[k] - a[k])).collect();
            motion.eval(t, &mut p);
            let rpy = p.value();
            let handed = nalgebra::UnitQuaternion::from_euler_angles(rpy[3], rpy[4], rpy[5]);
            let off = handed.angle_to(&unit(&chord));
            assert!(off < 1e-9, "t = {t}: {off:e} rad off the geodesic");
        }
    }
    // Roll never jumps by 2π between dense samples other than by wrapping at ±π.
    for i in 0..=4000 {
        let t = m.duration() * f64::from(i) / 4000.0;
        motion.eval(t, &mut p);
        let roll = p.value()[3];
        if let Some(r0) = last_roll {
            let d = (roll - r0).abs();
            roll_step = roll_step.max(d.min((d - 2.0 * std::f64::consts::PI).abs()));
        }
        last_roll = Some(roll);
    }
    assert!(roll_step < 0.01, "roll moved {roll_step} between samples");
    // The TaskMotion interface hands the planned positions over unchanged.
    motion.eval(0.5 * m.duration(), &mut p);
    let s = state(m, 0.5 * m.duration());
    assert_eq!(&p.value()[..3], &s[0][..3]);
    assert_eq!(&p.d3()[..3], &s[3][..3]);
    Ok(())
}

/// A pose robot end to end: the UR5 through three blended Cartesian waypoints with changing
/// roll-pitch-yaw, mapped by IK within its joint limits, independently checked feasible.
#[test]
fn pose_robot_lswb_through_ik_is_feasible() -> TestResult {
    use trajgen::Kinematics;
    let robot = trajgen::RuntimeRobot::from_file(
        &robots().join("ur5.toml"),
        &trajgen::LoadOptions::default(),
    )?;
    let q0 = [0.3, -1.4, 1.6, -1.8, -1.5, 0.2];
    let mut td = trajgen::TaskDerivatives::for_robot(&robot, 0);
    robot.evaluate(&q0, &mut td);
    let x0 = td.value().to_vec();
    let offsets = [
        ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.0),
        ([0.12, -0.05, 0.06], [0.15, -0.1, 0.1], 0.04),
        ([0.05, -0.15, 0.12], [0.1, 0.05, 0.25], 0.05),
        ([-0.05, -0.1, 0.02], [0.0, 0.1, 0.1], 0.0),
    ];
    let input: Vec<LswbWaypoint> = offsets
        .iter()
        .enumerate()
        .map(|(i, (dp, dr, r))| {
            let p: Vec<f64> = (0..3)
                .map(|k| x0[k] + dp[k])
                .chain((0..3).map(|k| x0[3 + k] + dr[k]))
                .collect();
            let t = if i == 2 {
                Transition::Special
            } else {
                Transition::Normal
            };
            wp(&p, *r, t)
        })
        .collect();
    let limits = CartesianLimits {
        velocity: Some(vec![0.5, 0.5, 0.5, 1.0, 1.0, 1.0]),
        acceleration: Some(vec![2.0, 2.0, 2.0, 4.0, 4.0, 4.0]),
        jerk: Some(vec![20.0, 20.0, 20.0, 40.0, 40.0, 40.0]),
        norm: false,
    };
    let (traj, fit) = plan_cartesian(
        &robot,
        &input,
        &limits,
        robot.joint_limits(),
        &q0,
        IkSettings::default(),
        &LswbOptions::default(),
    )?;
    let samples = sample(&traj, &robot, 2000.0)?;
    let report = check(
        &SampleTable::from_samples(&samples),
        &robot,
        &trajgen::limits::Limits {
            cartesian: Some(limits.clone()),
            ..trajgen::limits::Limits::from_robot(&robot)
        },
        &CheckOptions::default(),
    );
    eprintln!(
        "UR5 pose LSwB: {:.4} s ({} fitting rounds); {report}",
        traj.motion().lswb().duration(),
        fit.rounds
    );
    assert!(report.feasible, "{report}");
    assert_eq!(traj.motion().lswb().blends().len(), 2);
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Property tests.
// ---------------------------------------------------------------------------------------------

/// How the next random waypoint relates to the previous ones.
#[derive(Debug, Clone, Copy)]
enum Step {
    Random([f64; 3]),
    Same,
    Reverse,
    Straight(f64),
}

fn step() -> impl Strategy<Value = Step> {
    prop_oneof![
        6 => prop::array::uniform3(-1.0f64..1.0).prop_map(Step::Random),
        1 => Just(Step::Same),
        1 => Just(Step::Reverse),
        1 => (0.05f64..1.0).prop_map(Step::Straight),
    ]
}

fn radius() -> impl Strategy<Value = f64> {
    prop_oneof![
        2 => Just(0.0),
        3 => 0.0f64..0.3,
        2 => 0.3f64..3.0,
        1 => 1e-14f64..1e-9,
    ]
}

fn build(steps: &[(Step, f64, bool)]) -> Vec<LswbWaypoint> {
    let mut pts: Vec<[f64; 3]> = Vec::new();
    for (s, _, _) in steps {
        let next = match (*s, pts.len()) {
            (Step::Random(p), _) => p,
            (_, 0) => [0.0, 0.0, 0.0],
            (Step::Same, n) => pts[n - 1],
            (Step::Reverse, 1) => [0.5, 0.5, 0.5],
            (Step::Reverse, n) => pts[n - 2],
            (Step::Straight(f), 1) => {
                let a = pts[0];
                [a[0] + f, a[1], a[2]]
            }
            (Step::Straight(f), n) => {
                let (a, b) = (pts[n - 2], pts[n - 1]);
                [
                    b[0] + f * (b[0] - a[0]),
                    b[1] + f * (b[1] - a[1]),
                    b[2] + f * (b[2] - a[2]),
                ]
            }
        };
        pts.push(next);
    }
    pts.iter()
        .zip(steps)
        .map(|(p, (_, r, special))| {
            let t = if *special {
                Transition::Special
            } else {
                Transition::Normal
            };
            wp(p, *r, t)
        })
        .collect()
}

fn all_coincide(input: &[LswbWaypoint]) -> bool {
    input.iter().all(|w| w.point == input[0].point)
}

/// Every waypoint on one point (five of them, stops and blends, both transitions): refused as
/// all coincident, counting all five — the fixed case the random test's refusal arm guards.
#[test]
fn all_coincident_waypoints_are_refused() -> TestResult {
    let limits = table_6_13()?;
    let p = [0.25, -0.5, 0.75];
    let input = vec![
        wp(&p, 0.0, Transition::Normal),
        wp(&p, 0.2, Transition::Special),
        wp(&p, 0.0, Transition::Normal),
        wp(&p, 1.5, Transition::Normal),
        wp(&p, 0.0, Transition::Special),
    ];
    assert!(all_coincide(&input));
    match Lswb::plan(&input, &limits, 3) {
        Err(LswbError::AllCoincident(n)) => assert_eq!(n, 5),
        Err(e) => panic!("wrong error for coincident waypoints: {e}"),
        Ok(m) => panic!("coincident waypoints planned: {} s", m.duration()),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 192,
        rng_seed: RngSeed::Fixed(0x15_b0),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Random waypoint sets (2–12 points, random radii, coincident and overlapping spheres,
    /// reversals, straight continuations), random limits: planning never panics, succeeds
    /// unless every point coincides, holds every limit, is C², and stays in the spheres and on
    /// the lines.
    #[test]
    fn random_waypoints_plan_within_limits_and_c2(
        steps in prop::collection::vec((step(), radius(), prop::bool::weighted(0.3)), 2..=12),
        vel in prop::array::uniform3(0.1f64..2.0),
        acc in prop::array::uniform3(0.2f64..10.0),
        jerk in prop::array::uniform3(1.0f64..100.0),
        norm in prop::bool::weighted(0.3),
        kappa in prop_oneof![2 => Just(KAPPA), 1 => 5.0f64..7.5],
    ) {
        let input = build(&steps);
        let options = LswbOptions { kappa, ..LswbOptions::default() };
        let limits = match LswbLimits::new(&vel, &acc, &jerk, norm, 3) {
            Ok(l) => l,
            Err(e) => return Err(TestCaseError::fail(e.to_string())),
        };
        let m = match Lswb::plan_with(&input, &limits, 3, &options) {
            Ok(m) => m,
            Err(LswbError::AllCoincident(_)) => {
                prop_assert!(all_coincide(&input), "distinct waypoints refused as coincident: {:?}", input);
                return Ok(());
            }
            Err(e) => return Err(TestCaseError::fail(format!("{e} for {input:?}"))),
        };
        prop_assert!(m.duration().is_finite() && m.duration() > 0.0);
        let r = max_ratios(&m, &limits, &piece_times(&m, 64));
        prop_assert!(r.iter().all(|&x| x <= 1.0 + 1e-9), "ratios {:?}", r);
        assert_c2(&m, &limits);
        if let Err(e) = assert_geometry(&m, &input, 1e-9) {
            return Err(TestCaseError::fail(e.to_string()));
        }
        // Ends at rest on the last waypoint.
        let end = state(&m, m.duration());
        let last = &input[input.len() - 1].point;
        prop_assert!(norm3(&[end[0][0] - last[0], end[0][1] - last[1], end[0][2] - last[2]]) < 1e-9);
    }
}
