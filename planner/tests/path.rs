//! Cartesian paths: exact derivatives against finite differences, the thesis paths (6.1),
//! (6.2), (6.4), (6.5), splines, arc length, coordinates and input errors.

use proptest::prelude::*;
use std::f64::consts::{PI, TAU};
use trajgen::TaskKind;
use trajgen::path::{
    ArcLength, Circle, Helix, Line, Orientation, OrientationPoint, Path, PathError, PathPoint,
    Plane, Point, Spiral, Spline, SplineEnds, TaskPath, TaskPathPoint, arc_length,
    cartesian_to_cylindrical, cylindrical_to_cartesian, to_cartesian_all,
};

fn ok<T, E: std::fmt::Debug>(r: Result<T, E>) -> T {
    match r {
        Ok(v) => v,
        Err(e) => panic!("unexpected error: {e:?}"),
    }
}

fn err<T: std::fmt::Debug>(r: Result<T, PathError>) -> PathError {
    match r {
        Ok(v) => panic!("expected an error, got {v:?}"),
        Err(e) => e,
    }
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm(sub(a, b))
}

/// `[P, P_s, P_ss, P_sss]` at `s`.
fn levels(path: &dyn Path, s: f64) -> [[f64; 3]; 4] {
    let mut pt = PathPoint::default();
    path.eval(s, &mut pt);
    [pt.p, pt.ps, pt.pss, pt.psss]
}

/// Richardson-extrapolated central difference of every level at `s` (error O(h⁴)).
fn fd_levels(path: &dyn Path, s: f64, h: f64) -> [[f64; 3]; 3] {
    let central = |h: f64| {
        let (a, b) = (levels(path, s + h), levels(path, s - h));
        let mut d = [[0.0; 3]; 3];
        for (k, dk) in d.iter_mut().enumerate() {
            for (i, x) in dk.iter_mut().enumerate() {
                *x = (a[k][i] - b[k][i]) / (2.0 * h);
            }
        }
        d
    };
    let (d1, d2) = (central(h), central(0.5 * h));
    let mut r = [[0.0; 3]; 3];
    for k in 0..3 {
        for i in 0..3 {
            r[k][i] = (4.0 * d2[k][i] - d1[k][i]) / 3.0;
        }
    }
    r
}

/// Worst relative error of `P_s`, `P_ss`, `P_sss` against the finite differences of the level
/// below, over `samples` (skipping samples within `2h` of a breakpoint). The error of order
/// k is `|fd − exact| / max(|exact|, 1e-2·max_s |exact|)` (1 if the level is zero everywhere).
fn fd_worst(path: &dyn Path, samples: &[f64], h: f64) -> [f64; 3] {
    let breaks = path.breakpoints().to_vec();
    let samples: Vec<f64> = samples
        .iter()
        .copied()
        .filter(|s| breaks.iter().all(|b| (s - b).abs() > 2.0 * h))
        .collect();
    let mut scale = [0.0f64; 3];
    for &s in &samples {
        let l = levels(path, s);
        for k in 0..3 {
            scale[k] = scale[k].max(norm(l[k + 1]));
        }
    }
    let mut worst = [0.0f64; 3];
    for &s in &samples {
        let exact = levels(path, s);
        let fd = fd_levels(path, s, h);
        for k in 0..3 {
            let denom = if scale[k] == 0.0 {
                1.0
            } else {
                norm(exact[k + 1]).max(1e-2 * scale[k])
            };
            worst[k] = worst[k].max(dist(fd[k], exact[k + 1]) / denom);
        }
    }
    worst
}

fn samples(n: usize) -> Vec<f64> {
    // Irrational-ish offsets so no sample sits on a knot; includes the ends (FD straddles
    // them: every shape extrapolates analytically).
    let mut v: Vec<f64> = (0..n)
        .map(|i| (i as f64 + 0.5 * (2f64).sqrt() - 0.7) / (n as f64 - 1.0))
        .filter(|s| (0.0..=1.0).contains(s))
        .collect();
    v.extend([0.0, 1.0]);
    v
}

fn assert_fd(name: &str, path: &dyn Path, samples: &[f64], h: f64, tol: f64) {
    let w = fd_worst(path, samples, h);
    println!(
        "FD {name:<28} P_s {:.2e}  P_ss {:.2e}  P_sss {:.2e}",
        w[0], w[1], w[2]
    );
    for (k, e) in w.iter().enumerate() {
        assert!(
            *e <= tol,
            "{name}: order {} relative FD error {e:e} > {tol:e}",
            k + 1
        );
    }
}

fn tilted_plane() -> Plane {
    ok(Plane::from_normal([0.1, -0.2, 0.3], [0.3, -0.5, 0.8]))
}

fn test_spline(ends: SplineEnds) -> Spline {
    let pts = [
        [0.0, 0.0, 0.0],
        [0.1, 0.05, 0.02],
        [0.25, 0.0, 0.1],
        [0.3, -0.2, 0.12],
        [0.2, -0.3, 0.05],
        [0.05, -0.25, 0.0],
    ];
    ok(Spline::new(&pts, ends))
}

fn clamped() -> SplineEnds {
    SplineEnds::Clamped {
        start: [0.5, 0.5, 0.0],
        end: [-0.6, 0.1, -0.2],
    }
}

// ---------------------------------------------------------------- thesis paths, exactly

#[test]
fn helix_reproduces_thesis_6_1() {
    let preset = Helix::thesis_6_1();
    let built = ok(Helix::new(
        ok(Plane::from_normal([0.0, 0.0, 0.15], [0.0, 0.0, 1.0])),
        0.25,
        0.0,
        1.0,
        0.3585 - 0.15,
    ));
    let axis = ok(Helix::about_axis(
        [0.0, 0.0, 0.15],
        [0.0, 0.0, 2.0],
        0.25,
        1.0,
        0.3585 - 0.15,
    ));
    for s in [0.0, 0.1, 0.25, 1.0 / 3.0, 0.5, 0.77, 0.999, 1.0] {
        assert!(dist(axis.position(s), preset.position(s)) <= 1e-15);
        let want = [
            0.25 * (2.0 * PI * s).cos(),
            0.25 * (2.0 * PI * s).sin(),
            0.15 + (0.3585 - 0.15) * s,
        ];
        for h in [&preset, &built] {
            let pt = h.point(s);
            assert!(dist(pt.p, want) <= 1e-15, "s = {s}: {:?} vs {want:?}", pt.p);
            let w = 2.0 * PI;
            let ps = [
                -0.25 * w * (w * s).sin(),
                0.25 * w * (w * s).cos(),
                0.3585 - 0.15,
            ];
            assert!(dist(pt.ps, ps) <= 1e-14);
        }
    }
}

#[test]
fn line_reproduces_thesis_6_2_and_6_4() {
    let preset = Line::thesis_6_2();
    let built = ok(Line::new([0.4, -0.1, 0.3], [0.4, 0.2, 0.5]));
    let direct = ok(Line::with_direction([0.4, -0.1, 0.3], [0.0, 0.3, 0.2]));
    for s in [0.0, 0.2, 0.5, 0.6180339887, 0.9, 1.0] {
        let want = [0.4, 0.3 * s - 0.1, 0.2 * s + 0.3];
        for l in [&preset, &built, &direct] {
            let pt = l.point(s);
            assert!(dist(pt.p, want) <= 1e-15, "s = {s}: {:?} vs {want:?}", pt.p);
            assert!(dist(pt.ps, [0.0, 0.3, 0.2]) <= 1e-15);
            assert_eq!(pt.pss, [0.0; 3]);
            assert_eq!(pt.psss, [0.0; 3]);
        }
        let xy = Line::thesis_6_4().point(s);
        assert!(dist(xy.p, [0.2 * s, 0.1 * s, 0.0]) <= 1e-15);
    }
    assert!((preset.length() - 0.13f64.sqrt()).abs() <= 1e-15);
    assert!((Line::thesis_6_4().length() - 0.05f64.sqrt()).abs() <= 1e-15);
}

#[test]
fn spiral_reproduces_thesis_6_5() {
    let r = 0.05;
    let preset = Spiral::thesis_6_5();
    let built = ok(Spiral::new(ok(Plane::xy([0.0; 3])), 0.0, r, 0.0, 2.0));
    for s in [0.0, 0.1, 0.25, 0.3, 0.5, 0.875, 1.0] {
        let w = 4.0 * PI;
        let want = [r * s * (w * s).cos(), r * s * (w * s).sin(), 0.0];
        let ps = [
            r * (w * s).cos() - r * s * w * (w * s).sin(),
            r * (w * s).sin() + r * s * w * (w * s).cos(),
            0.0,
        ];
        for sp in [&preset, &built] {
            let pt = sp.point(s);
            assert!(dist(pt.p, want) <= 1e-15, "s = {s}: {:?} vs {want:?}", pt.p);
            assert!(dist(pt.ps, ps) <= 1e-14);
        }
    }
}

// ---------------------------------------------------------------- exact derivatives vs FD

#[test]
fn analytic_shapes_match_finite_differences() {
    let ss = samples(41);
    let h = 1e-3;
    let circle = ok(Circle::new(tilted_plane(), 0.3, 0.4, -4.0));
    let helix = ok(Helix::new(tilted_plane(), 0.2, -1.0, 2.5, -0.4));
    let spiral_out = ok(Spiral::new(tilted_plane(), 0.02, 0.3, 0.7, 3.0));
    let spiral_in = ok(Spiral::new(
        ok(Plane::xy([0.1, 0.2, 0.0])),
        0.3,
        0.05,
        0.0,
        -1.5,
    ));
    let full = ok(Circle::full([0.0, 0.0, 0.5], [1.0, 1.0, 0.0], 0.4));
    let shapes: [(&str, &dyn Path); 9] = [
        ("line (6.2)", &Line::thesis_6_2()),
        ("circle (tilted, -4 rad)", &circle),
        ("circle (full, normal x+y)", &full),
        ("helix (6.1)", &Helix::thesis_6_1()),
        ("helix (tilted, 2.5 turns)", &helix),
        ("spiral (6.5)", &Spiral::thesis_6_5()),
        ("spiral (out, tilted)", &spiral_out),
        ("spiral (in, clockwise)", &spiral_in),
        (
            "line (tilted)",
            &ok(Line::new([1.0, 2.0, -1.0], [0.5, 2.5, 0.0])),
        ),
    ];
    for (name, path) in shapes {
        assert_fd(name, path, &ss, h, 1e-6);
    }
}

#[test]
fn spline_matches_finite_differences() {
    let ss = samples(57);
    for (name, ends) in [
        ("spline natural", SplineEnds::Natural),
        ("spline not-a-knot", SplineEnds::NotAKnot),
        ("spline clamped", clamped()),
    ] {
        assert_fd(name, &test_spline(ends), &ss, 1e-4, 1e-6);
    }
}

#[test]
fn arc_length_wrapper_matches_finite_differences() {
    let ss = samples(31);
    let helix = ok(ArcLength::new(ok(Helix::new(
        tilted_plane(),
        0.2,
        0.3,
        1.25,
        0.5,
    ))));
    let spiral = ok(ArcLength::new(Spiral::thesis_6_5()));
    let spline = ok(ArcLength::new(test_spline(SplineEnds::NotAKnot)));
    let line = ok(ArcLength::new(Line::thesis_6_2()));
    let cases: [(&str, &dyn Path); 4] = [
        ("arc-length helix", &helix),
        ("arc-length spiral (6.5)", &spiral),
        ("arc-length spline", &spline),
        ("arc-length line", &line),
    ];
    // Interior samples only: the wrapper clamps σ to [0, 1].
    let inner: Vec<f64> = ss.iter().map(|s| 0.005 + 0.99 * s).collect();
    for (name, path) in cases {
        // The spiral (6.5) has curvature 2ω/k ≈ 500 m⁻¹ at its centre: features ~0.006 wide
        // in σ, so a step well below that.
        assert_fd(name, path, &inner, 1e-4, 1e-6);
    }
}

#[test]
fn orientation_and_task_path_match_finite_differences() {
    let o = ok(Orientation::linear([0.1, -0.2, 3.0], [PI, 0.3, -2.5]));
    let task = TaskPath::pose(ok(Helix::new(tilted_plane(), 0.2, 0.0, 1.5, 0.3)), o);
    let mut worst = [0.0f64; 3];
    let h = 1e-3;
    let eval = |s: f64| {
        let mut pt = TaskPathPoint::default();
        task.eval(s, &mut pt);
        pt
    };
    for s in samples(29) {
        let (c, a, b, a2, b2) = (
            eval(s),
            eval(s + h),
            eval(s - h),
            eval(s + h / 2.0),
            eval(s - h / 2.0),
        );
        assert_eq!(c.dim(), 6);
        for (k, w) in worst.iter_mut().enumerate() {
            let exact = c.derivative(k + 1);
            let scale = exact.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            for (i, e) in exact.iter().enumerate() {
                let d1 = (a.derivative(k)[i] - b.derivative(k)[i]) / (2.0 * h);
                let d2 = (a2.derivative(k)[i] - b2.derivative(k)[i]) / h;
                let fd = (4.0 * d2 - d1) / 3.0;
                *w = w.max((fd - e).abs() / scale);
            }
        }
    }
    println!(
        "FD task path (pose, m = 6): {:.2e} {:.2e} {:.2e}",
        worst[0], worst[1], worst[2]
    );
    assert!(worst.iter().all(|e| *e <= 1e-6), "{worst:?}");
}

// ---------------------------------------------------------------- splines

#[test]
fn spline_interpolates_and_is_c2() {
    let pts = [
        [0.0, 0.0, 0.0],
        [0.1, 0.05, 0.02],
        [0.25, 0.0, 0.1],
        [0.3, -0.2, 0.12],
        [0.2, -0.3, 0.05],
        [0.05, -0.25, 0.0],
    ];
    for ends in [SplineEnds::Natural, SplineEnds::NotAKnot, clamped()] {
        let sp = ok(Spline::new(&pts, ends));
        let knots = sp.knots().to_vec();
        assert_eq!(knots.len(), pts.len());
        assert_eq!((knots[0], knots[pts.len() - 1]), (0.0, 1.0));
        for (t, p) in knots.iter().zip(&pts) {
            assert!(dist(sp.position(*t), *p) <= 1e-12, "{ends:?}: misses {p:?}");
        }
        let (mut worst1, mut worst2) = (0.0f64, 0.0f64);
        for (i, &t) in knots.iter().enumerate().take(pts.len() - 1).skip(1) {
            let (mut left, mut right) = (PathPoint::default(), PathPoint::default());
            sp.eval_piece(i - 1, t, &mut left);
            sp.eval_piece(i, t, &mut right);
            assert!(dist(left.p, right.p) <= 1e-12);
            worst1 = worst1.max(dist(left.ps, right.ps));
            worst2 = worst2.max(dist(left.pss, right.pss));
            if ends == SplineEnds::NotAKnot && (i == 1 || i == pts.len() - 2) {
                assert!(dist(left.psss, right.psss) <= 1e-9 * norm(left.psss).max(1.0));
            }
        }
        println!("spline {ends:?}: knot jumps P_s {worst1:.1e}, P_ss {worst2:.1e}");
        assert!(worst1 <= 1e-9 && worst2 <= 1e-9);
        match ends {
            SplineEnds::Natural => {
                assert!(norm(sp.point(0.0).pss) <= 1e-12 && norm(sp.point(1.0).pss) <= 1e-12);
            }
            SplineEnds::Clamped { start, end } => {
                assert!(dist(sp.point(0.0).ps, start) <= 1e-12);
                assert!(dist(sp.point(1.0).ps, end) <= 1e-12);
            }
            SplineEnds::NotAKnot => {}
        }
    }
}

#[test]
fn spline_small_cases() {
    let two = ok(Spline::new(
        &[[0.0, 0.0, 0.0], [1.0, 2.0, 2.0]],
        SplineEnds::NotAKnot,
    ));
    let mid = two.point(0.3);
    assert!(dist(mid.p, [0.3, 0.6, 0.6]) <= 1e-15 && dist(mid.ps, [1.0, 2.0, 2.0]) <= 1e-14);
    assert!(norm(mid.pss) <= 1e-14 && two.breakpoints().is_empty());
    // Three points, not-a-knot: the parabola through them (zero third derivative).
    let three = ok(Spline::new(
        &[[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [2.0, 0.0, 0.0]],
        SplineEnds::NotAKnot,
    ));
    for s in [0.1, 0.4, 0.6, 0.9] {
        assert!(norm(three.point(s).psss) <= 1e-12);
    }
    assert!(dist(three.position(0.5), [1.0, 1.0, 0.0]) <= 1e-12);
    // Four points, not-a-knot: one cubic through all (third derivative constant).
    let four = ok(Spline::new(
        &[
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [2.0, 0.5, 1.0],
            [3.0, 2.0, 0.0],
        ],
        SplineEnds::NotAKnot,
    ));
    let d3 = four.point(0.05).psss;
    for s in [0.3, 0.5, 0.95] {
        assert!(dist(four.point(s).psss, d3) <= 1e-9 * norm(d3));
    }
    // Clamped with two points: the cubic Hermite segment.
    let hermite = ok(Spline::new(
        &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
        SplineEnds::Clamped {
            start: [0.0, 1.0, 0.0],
            end: [0.0, -1.0, 0.0],
        },
    ));
    assert!(dist(hermite.point(0.0).ps, [0.0, 1.0, 0.0]) <= 1e-14);
    assert!(dist(hermite.point(1.0).ps, [0.0, -1.0, 0.0]) <= 1e-14);
    assert!(dist(hermite.position(1.0), [1.0, 0.0, 0.0]) <= 1e-14);
}

#[test]
fn spline_extrapolates_end_cubics() {
    let sp = test_spline(SplineEnds::Natural);
    let mut out = PathPoint::default();
    sp.eval_piece(0, -0.1, &mut out);
    assert_eq!(sp.point(-0.1), out);
    sp.eval_piece(sp.pieces() - 1, 1.2, &mut out);
    assert_eq!(sp.point(1.2), out);
    assert_eq!(sp.piece_at(1.0), sp.pieces() - 1);
    let nan = sp.point(f64::NAN);
    assert!(nan.p[0].is_nan());
}

#[test]
fn spline_from_cylindrical_points() {
    let cyl = [
        Point::Cylindrical {
            r: 0.45,
            phi: -2.03,
            z: 0.15,
        },
        Point::Cartesian([0.1, 0.3, 0.2]),
        Point::Cylindrical {
            r: 0.3,
            phi: 1.0,
            z: 0.25,
        },
    ];
    let cart = ok(to_cartesian_all(&cyl));
    let a = ok(Spline::from_coords(&cyl, SplineEnds::Natural));
    let b = ok(Spline::new(&cart, SplineEnds::Natural));
    assert_eq!(a, b);
    assert!(
        dist(
            a.position(0.0),
            [0.45 * (-2.03f64).cos(), 0.45 * (-2.03f64).sin(), 0.15]
        ) <= 1e-15
    );
}

// ---------------------------------------------------------------- arc length

#[test]
fn arc_length_matches_closed_forms() {
    let circle = ok(Circle::new(tilted_plane(), 0.3, 0.4, -4.0));
    let helix = ok(Helix::new(tilted_plane(), 0.2, -1.0, 2.5, -0.4));
    let cases: [(&str, &dyn Path, f64); 5] = [
        ("circle", &circle, 0.3 * 4.0),
        (
            "helix (6.1)",
            &Helix::thesis_6_1(),
            (0.5 * PI).hypot(0.3585 - 0.15),
        ),
        ("helix tilted", &helix, (0.2 * 2.5 * TAU).hypot(0.4)),
        ("line (6.2)", &Line::thesis_6_2(), 0.13f64.sqrt()),
        (
            "spiral (6.5)",
            &Spiral::thesis_6_5(),
            spiral_length(0.0, 0.05, 4.0 * PI),
        ),
    ];
    for (name, path, exact) in cases {
        let closed = path.length();
        let quad = arc_length(path, 0.0, 1.0);
        let wrapped = ok(ArcLength::new(path)).length();
        println!(
            "length {name:<14} exact {exact:.15}  closed {:.1e}  quadrature {:.1e}  table {:.1e}",
            (closed - exact).abs() / exact,
            (quad - exact).abs() / exact,
            (wrapped - exact).abs() / exact
        );
        for got in [closed, quad, wrapped] {
            assert!(
                (got - exact).abs() <= 1e-10 * exact,
                "{name}: {got} vs {exact}"
            );
        }
    }
    // Partial and reversed integrals.
    let c = ok(Circle::new(ok(Plane::xy([0.0; 3])), 2.0, 0.0, PI));
    assert!((arc_length(&c, 0.25, 0.75) - PI).abs() <= 1e-12);
    assert!((arc_length(&c, 0.75, 0.25) + PI).abs() <= 1e-12);
    assert!(arc_length(&c, f64::NAN, 1.0).is_nan());
    // An outward spiral with both radii non-zero, against its closed form.
    let sp = ok(Spiral::new(tilted_plane(), 0.1, 0.4, 0.2, 3.0));
    let exact = spiral_length(0.1, 0.4, 3.0 * TAU);
    assert!((sp.length() - exact).abs() <= 1e-12 * exact);
}

/// Closed-form length of `ρ = ρ₀ + (ρ₁ − ρ₀)s`, `θ = ωs`: `∫ √(k² + ω²ρ²) dρ / k`.
fn spiral_length(r0: f64, r1: f64, w: f64) -> f64 {
    let k = r1 - r0;
    let f = |r: f64| {
        let q = (k * k + w * w * r * r).sqrt();
        0.5 * r * q + k * k / (2.0 * w) * (w * r / k).asinh()
    };
    (f(r1) - f(r0)) / k
}

#[test]
fn spline_length_matches_fine_polygon() {
    let sp = test_spline(SplineEnds::NotAKnot);
    let n = 200_000;
    let mut poly = 0.0;
    let mut prev = sp.position(0.0);
    for i in 1..=n {
        let p = sp.position(i as f64 / n as f64);
        poly += dist(p, prev);
        prev = p;
    }
    let l = sp.length();
    println!("spline length {l:.15}, polygon (2e5 chords) {poly:.15}");
    // The polygon is shorter by ≈ L·(κh)²/24 ~ 1e-11 relative.
    assert!(poly < l && (l - poly) <= 1e-10 * l);
}

/// Checks `‖Q_σ‖ = L`, `L(s(σ)) = σL` and equal chords along an arc-length wrapper.
fn unit_speed<P: Path>(name: &str, q: &ArcLength<P>) {
    let l = q.length();
    let inner = q.path();
    let s_of = |sigma: f64| q.parameter_at(sigma);
    let (mut speed_err, mut inverse_err) = (0.0f64, 0.0f64);
    let n = 2000;
    let mut prev = q.position(0.0);
    let mut chord_err = 0.0f64;
    for i in 0..=n {
        let sigma = i as f64 / n as f64;
        let pt = q.point(sigma);
        speed_err = speed_err.max((norm(pt.ps) - l).abs() / l);
        let s = s_of(sigma);
        inverse_err = inverse_err.max((arc_length(inner, 0.0, s) - sigma * l).abs() / l);
        assert!(dist(pt.p, inner.position(s)) == 0.0);
        if i > 0 {
            // Chord of a constant-speed curve over Δσ: LΔσ·(1 − (κLΔσ)²/24 + O(Δσ⁴)),
            // κ the curvature at the midpoint.
            let m = q.point(sigma - 0.5 / n as f64);
            let (a, b) = (m.ps, m.pss);
            let cross = [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ];
            let kappa = norm(cross) / (l * l * l);
            let step = l / n as f64;
            let want = step * (1.0 - (kappa * step).powi(2) / 24.0);
            chord_err = chord_err.max((dist(pt.p, prev) - want).abs() / step);
        }
        prev = pt.p;
    }
    println!(
        "arc-length {name:<7} | |Q_σ| − L | / L {speed_err:.1e},  |L(s(σ)) − σL| / L \
         {inverse_err:.1e},  chord spread {chord_err:.1e}"
    );
    assert!(speed_err <= 1e-8, "{name}: speed error {speed_err}");
    assert!(inverse_err <= 1e-12, "{name}: inverse error {inverse_err}");
    assert!(
        chord_err <= 1e-5,
        "{name}: chords not uniform ({chord_err})"
    );
}

#[test]
fn arc_length_parameterisation_has_constant_speed() {
    let helix = ok(ArcLength::new(ok(Helix::new(
        tilted_plane(),
        0.2,
        0.3,
        1.25,
        0.5,
    ))));
    let spiral = ok(ArcLength::new(Spiral::thesis_6_5()));
    let spline = ok(ArcLength::new(test_spline(SplineEnds::Natural)));
    unit_speed("helix", &helix);
    unit_speed("spiral", &spiral);
    unit_speed("spline", &spline);
    // σ(s(σ)) = σ and clamping outside [0, 1].
    for sigma in [0.0, 1e-9, 0.123, 0.5, 0.987654321, 1.0] {
        assert!((spline.fraction_at(spline.parameter_at(sigma)) - sigma).abs() <= 1e-13);
    }
    assert_eq!(spline.point(1.5), spline.point(1.0));
    assert_eq!(spline.point(-0.5), spline.point(0.0));
    assert_eq!(spline.position(1.0), spline.path().position(1.0));
    assert!(spline.point(f64::NAN).p[0].is_nan());
    // The spline knots map to σ breakpoints, strictly increasing inside (0, 1).
    let b = spline.breakpoints();
    assert_eq!(b.len(), spline.path().breakpoints().len());
    assert!(b.windows(2).all(|w| w[0] < w[1]) && b[0] > 0.0 && b[b.len() - 1] < 1.0);
}

// ---------------------------------------------------------------- orientation and task path

#[test]
fn orientation_follows_thesis_4_3() {
    let (a, b) = ([0.1, -0.2, 3.0], [PI, 0.3, -2.5]);
    let o = ok(Orientation::linear(a, b));
    let mut pt = OrientationPoint::default();
    for s in [0.0, 0.3, 0.5, 1.0] {
        o.eval(s, &mut pt);
        // (4.3): φ = φ_i + (φ_{i+1} − φ_i)/‖φ_{i+1} − φ_i‖ · r, with r = s·‖φ_{i+1} − φ_i‖.
        let d = sub(b, a);
        let len = norm(d);
        for i in 0..3 {
            assert!((pt.rpy[i] - (a[i] + d[i] / len * (s * len))).abs() <= 1e-15);
            assert_eq!(pt.d1[i], d[i]);
        }
        assert_eq!((pt.d2, pt.d3), ([0.0; 3], [0.0; 3]));
    }
    assert_eq!(o.end(), [b[0], b[1], -2.5]);
    let fixed = ok(Orientation::fixed([PI, 0.0, 0.0]));
    assert!(fixed.is_fixed() && !o.is_fixed());
    fixed.eval(0.7, &mut pt);
    assert_eq!(pt.rpy, [PI, 0.0, 0.0]);
    assert_eq!(pt.d1, [0.0; 3]);
}

#[test]
fn task_path_is_the_kinematics_task_vector() {
    let line = Line::thesis_6_2();
    let pos = TaskPath::position(line);
    let mut pt = TaskPathPoint::default();
    pos.eval(0.5, &mut pt);
    assert_eq!(
        (pos.kind(), pos.dim(), pt.dim()),
        (TaskKind::Position, 3, 3)
    );
    assert_eq!(pt.value(), &line.position(0.5)[..]);
    assert_eq!(pt.d1(), &[0.0, 0.3, 0.2][..]);
    assert!(pt.d2().iter().chain(pt.d3()).all(|x| *x == 0.0));
    assert!(pt.derivative(4).is_empty());

    let o = ok(Orientation::linear([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]));
    let pose = ok(TaskPath::for_task(
        TaskKind::Pose,
        Helix::thesis_6_1(),
        Some(o),
    ));
    pose.eval(0.25, &mut pt);
    assert_eq!((pose.dim(), pt.dim(), pt.value().len()), (6, 6, 6));
    let h = Helix::thesis_6_1().point(0.25);
    assert_eq!(&pt.value()[..3], &h.p[..]);
    assert_eq!(&pt.d3()[..3], &h.psss[..]);
    assert_eq!(&pt.value()[3..], &[0.0, 0.0, 0.25][..]);
    assert_eq!(&pt.d1()[3..], &[0.0, 0.0, 1.0][..]);
    assert_eq!(pt.dim(), TaskKind::Pose.dim());

    // XY stage: a position task; the spiral lies in z = 0 as its task vector (q1, q2, 0).
    let xy = TaskPath::position(Spiral::thesis_6_5());
    xy.eval(0.3, &mut pt);
    assert!(pt.dim() == 3 && pt.value()[2] == 0.0 && pt.d3()[2] == 0.0);

    // Trait objects.
    let boxed: Box<dyn Path> = Box::new(ok(Circle::full([0.0; 3], [0.0, 0.0, 1.0], 1.0)));
    assert!((boxed.length() - TAU).abs() <= 1e-15);
    let task = TaskPath::position(boxed);
    task.eval(0.25, &mut pt);
    assert!(
        dist(
            [pt.value()[0], pt.value()[1], pt.value()[2]],
            [0.0, 1.0, 0.0]
        ) <= 1e-15
    );

    let e = err(TaskPath::for_task(TaskKind::Pose, Line::thesis_6_2(), None));
    assert!(e.to_string().contains("orientation"), "{e}");
    let e = err(TaskPath::for_task(
        TaskKind::Position,
        Line::thesis_6_2(),
        Some(ok(Orientation::fixed([0.0; 3]))),
    ));
    assert!(e.to_string().contains("position only"), "{e}");
}

// ---------------------------------------------------------------- coordinates, planes

#[test]
fn cylindrical_to_cartesian_conversion() {
    let cases = [
        ((1.0, 0.0, 2.0), [1.0, 0.0, 2.0]),
        ((2.0, 0.5 * PI, -1.0), [0.0, 2.0, -1.0]),
        ((0.5, PI, 0.0), [-0.5, 0.0, 0.0]),
        (
            (3.0, -0.25 * PI, 0.1),
            [3.0 / 2f64.sqrt(), -3.0 / 2f64.sqrt(), 0.1],
        ),
        ((0.0, 1.234, 0.7), [0.0, 0.0, 0.7]),
    ];
    for ((r, phi, z), want) in cases {
        let got = ok(cylindrical_to_cartesian(r, phi, z));
        assert!(
            dist(got, want) <= 1e-15,
            "({r}, {phi}, {z}) → {got:?}, want {want:?}"
        );
        let back = cartesian_to_cylindrical(got);
        assert!((back.0 - r).abs() <= 1e-15 && (back.2 - z).abs() == 0.0);
        if r > 0.0 {
            assert!((back.1 - phi).abs() <= 1e-15);
        }
        let p = Point::Cylindrical { r, phi, z };
        assert_eq!(ok(p.to_cartesian()), got);
    }
    let e = err(cylindrical_to_cartesian(-1.0, 0.0, 0.0));
    assert!(
        matches!(&e, PathError::OutOfRange { what, .. } if what == "cylindrical r"),
        "{e}"
    );
    let e = err(cylindrical_to_cartesian(1.0, f64::NAN, 0.0));
    assert!(e.to_string().contains("cylindrical phi"), "{e}");
    let e = err(to_cartesian_all(&[
        Point::Cartesian([0.0; 3]),
        Point::Cylindrical {
            r: 1.0,
            phi: 0.0,
            z: f64::INFINITY,
        },
    ]));
    assert!(e.to_string().contains("point 1: cylindrical z"), "{e}");
}

#[test]
fn plane_frames_are_right_handed_orthonormal() {
    for n in [
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.0],
        [0.0, -2.0, 0.0],
        [0.3, -0.5, 0.8],
        [1.0, 1.0, 1.0],
    ] {
        let p = ok(Plane::from_normal([0.0; 3], n));
        let (u, v, w) = (p.u(), p.v(), p.normal());
        for (a, b) in [(u, v), (v, w), (w, u)] {
            let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            assert!(d.abs() <= 1e-15);
        }
        assert!((norm(u) - 1.0).abs() <= 1e-15 && (norm(v) - 1.0).abs() <= 1e-15);
        let cross = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        assert!(dist(cross, w) <= 1e-15);
        assert!(dist(w, [n[0] / norm(n), n[1] / norm(n), n[2] / norm(n)]) <= 1e-15);
    }
    let z = ok(Plane::from_normal([0.0; 3], [0.0, 0.0, 1.0]));
    assert_eq!((z.u(), z.v()), ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]));
    let x = ok(Plane::from_normal([0.0; 3], [1.0, 0.0, 0.0]));
    assert_eq!((x.u(), x.v()), ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0]));
    let axes = ok(Plane::from_axes(
        [1.0, 2.0, 3.0],
        [0.0, 2.0, 0.0],
        [0.0, 0.0, -3.0],
    ));
    assert_eq!(axes.normal(), [-1.0, 0.0, 0.0]);
    assert_eq!(axes.point(1.0, 1.0, 1.0), [0.0, 3.0, 2.0]);
    // A circle in that plane starts along u and turns towards v.
    let c = ok(Circle::new(axes, 0.5, 0.0, 0.5 * PI));
    assert!(dist(c.position(0.0), [1.0, 2.5, 3.0]) <= 1e-15);
    assert!(dist(c.position(1.0), [1.0, 2.0, 2.5]) <= 1e-15);
}

// ---------------------------------------------------------------- errors

#[test]
fn bad_inputs_give_typed_errors() {
    let xy = ok(Plane::xy([0.0; 3]));
    let checks: Vec<(PathError, &str)> = vec![
        (
            err(Circle::new(xy, 0.0, 0.0, 1.0)),
            "circle radius must be > 0",
        ),
        (
            err(Circle::new(xy, -1.0, 0.0, 1.0)),
            "circle radius must be > 0, got -1",
        ),
        (
            err(Circle::new(xy, 1.0, 0.0, 0.0)),
            "circle sweep angle must be non-zero",
        ),
        (
            err(Circle::new(xy, f64::NAN, 0.0, 1.0)),
            "circle radius must be finite",
        ),
        (err(Circle::full([0.0; 3], [0.0; 3], 1.0)), "plane normal"),
        (err(Line::new([1.0, 2.0, 3.0], [1.0, 2.0, 3.0])), "coincide"),
        (
            err(Line::new([0.0, f64::INFINITY, 0.0], [1.0; 3])),
            "line start y must be finite",
        ),
        (err(Line::with_direction([0.0; 3], [0.0; 3])), "line"),
        (
            err(Line::with_direction([1e308; 3], [1e308; 3])),
            "line end x must be finite",
        ),
        (
            err(Helix::about_axis([0.0; 3], [0.0; 3], 0.2, 1.0, 0.1)),
            "plane normal",
        ),
        (
            err(Plane::from_normal([0.0; 3], [1e-20, 0.0, 0.0])),
            "zero length",
        ),
        (
            err(Plane::from_axes(
                [0.0; 3],
                [1.0, 0.0, 0.0],
                [1.0, 1e-3, 0.0],
            )),
            "orthogonal",
        ),
        (
            err(Plane::from_axes([0.0; 3], [1.0, 0.0, 0.0], [0.0; 3])),
            "plane axis v",
        ),
        (err(Plane::xy([f64::NAN, 0.0, 0.0])), "plane origin x"),
        (
            err(Helix::new(xy, 0.2, 0.0, 0.0, 0.1)),
            "helix turns must be non-zero",
        ),
        (
            err(Helix::new(xy, 0.2, 0.0, 1.0, f64::NAN)),
            "helix rise must be finite",
        ),
        (err(Helix::new(xy, 0.2, 0.0, 1e308, 0.1)), "helix turns"),
        (err(Spiral::new(xy, 0.0, 0.0, 0.0, 2.0)), "both zero"),
        (
            err(Spiral::new(xy, -0.1, 0.2, 0.0, 2.0)),
            "spiral start radius must be >= 0",
        ),
        (
            err(Spiral::new(xy, 0.0, 0.2, 0.0, 0.0)),
            "spiral turns must be non-zero",
        ),
        (
            err(Spline::new(&[[0.0; 3]], SplineEnds::Natural)),
            "needs at least 2 points, got 1",
        ),
        (err(Spline::new(&[], SplineEnds::NotAKnot)), "got 0"),
        (
            err(Spline::new(
                &[[0.0; 3], [1.0; 3], [1.0; 3], [2.0; 3]],
                SplineEnds::Natural,
            )),
            "points 1 and 2 coincide",
        ),
        (
            err(Spline::new(
                &[[0.0; 3], [1.0, f64::NAN, 0.0]],
                SplineEnds::Natural,
            )),
            "spline point 1 y must be finite",
        ),
        (
            err(Spline::new(
                &[[0.0; 3], [1.0; 3]],
                SplineEnds::Clamped {
                    start: [f64::NAN; 3],
                    end: [0.0; 3],
                },
            )),
            "spline start tangent",
        ),
        (
            err(Orientation::linear([0.0; 3], [0.0, f64::NAN, 0.0])),
            "orientation end rpy y",
        ),
        (
            err(Orientation::fixed([f64::INFINITY, 0.0, 0.0])),
            "orientation rpy x",
        ),
    ];
    for (e, needle) in &checks {
        let msg = e.to_string();
        assert!(msg.contains(needle), "message {msg:?} lacks {needle:?}");
    }
    // The variants, by message.
    let variant = |needle: &str| match checks.iter().find(|(_, n)| *n == needle) {
        Some((e, _)) => e.clone(),
        None => panic!("no check {needle:?}"),
    };
    assert!(matches!(
        variant("circle radius must be > 0"),
        PathError::OutOfRange { .. }
    ));
    assert!(matches!(
        variant("circle radius must be finite"),
        PathError::NonFinite { .. }
    ));
    assert!(matches!(variant("coincide"), PathError::Degenerate { .. }));
    assert!(matches!(
        variant("needs at least 2 points, got 1"),
        PathError::TooFewPoints {
            need: 2,
            got: 1,
            ..
        }
    ));
}

/// `P(s) = s³·d`: its tangent vanishes at `s = 0`.
#[derive(Debug)]
struct Cusp;

impl Path for Cusp {
    fn eval(&self, s: f64, out: &mut PathPoint) {
        out.p = [s * s * s, 0.0, 0.0];
        out.ps = [3.0 * s * s, 0.0, 0.0];
        out.pss = [6.0 * s, 0.0, 0.0];
        out.psss = [6.0, 0.0, 0.0];
    }
}

/// A point that does not move.
#[derive(Debug)]
struct Still;

impl Path for Still {
    fn eval(&self, _s: f64, out: &mut PathPoint) {
        *out = PathPoint::default();
    }
}

#[test]
fn arc_length_of_irregular_paths_is_refused() {
    let e = err(ArcLength::new(Cusp));
    assert!(e.to_string().contains("not regular"), "{e}");
    let e = err(ArcLength::new(Still));
    assert!(e.to_string().contains("positive and finite"), "{e}");
    // The default length (quadrature) of the cusp is still fine: ∫ 3s² = 1.
    assert!((Cusp.length() - 1.0).abs() <= 1e-14);
}

/// Odd parameters give what the formulas give, never a made-up point: NaN in every position
/// coordinate for `s = NaN`, no finite coordinate for `s = ±∞`, and for a huge finite `s` the
/// analytic extrapolation (module docs), which may overflow to ±∞ but is never NaN.
#[test]
fn odd_parameters_give_nan_infinity_or_the_extrapolated_formula() {
    let spline = test_spline(SplineEnds::Natural);
    let shapes: [(&str, &dyn Path); 4] = [
        ("helix", &Helix::thesis_6_1()),
        ("spiral", &Spiral::thesis_6_5()),
        ("line", &Line::thesis_6_2()),
        ("spline", &spline),
    ];
    for (name, p) in shapes {
        let at_nan = p.point(f64::NAN).p;
        assert!(
            at_nan.iter().all(|c| c.is_nan()),
            "{name} at NaN: {at_nan:?}"
        );
        for s in [f64::INFINITY, -f64::INFINITY] {
            let at = p.point(s).p;
            assert!(at.iter().all(|c| !c.is_finite()), "{name} at {s}: {at:?}");
        }
        for s in [-1e300, 1e300] {
            let pt = p.point(s);
            let levels = [pt.p, pt.ps, pt.pss, pt.psss];
            assert!(
                levels.iter().flatten().all(|c| !c.is_nan()),
                "{name} at {s}: {pt:?}"
            );
        }
    }
    for s in [-1e300, 1e300] {
        // The line's formula P(s) = a + s·(b − a), exactly.
        let line = Line::thesis_6_2().point(s);
        assert_eq!(line.p, [0.4, -0.1 + s * 0.3, 0.3 + s * 0.2]);
        assert_eq!(line.ps, [0.0, 0.3, 0.2]);
        // The helix stays on its cylinder (radius 0.25 about the z axis) and rises linearly.
        let h = Helix::thesis_6_1().point(s).p;
        assert!(
            (h[0].hypot(h[1]) - 0.25).abs() <= 1e-15,
            "helix at {s}: {h:?}"
        );
        assert_eq!(h[2], 0.15 + (0.3585 - 0.15) * s);
        // The spiral's radius grows as 0.05·s, in its plane z = 0.
        let sp = Spiral::thesis_6_5().point(s).p;
        assert!(
            (sp[0].hypot(sp[1]) / (0.05 * s.abs()) - 1.0).abs() <= 1e-12,
            "{sp:?}"
        );
        assert_eq!(sp[2], 0.0);
        // The spline continues its end cubics (here overflowing to infinity).
        let piece = if s < 0.0 { 0 } else { spline.pieces() - 1 };
        let mut end = PathPoint::default();
        spline.eval_piece(piece, s, &mut end);
        assert_eq!(spline.point(s), end);
    }
    // Analytic extrapolation just outside [0, 1]: the helix formula holds beyond the ends.
    let h = Helix::thesis_6_1().point(1.25);
    assert!(dist(h.p, [0.0, 0.25, 0.15 + (0.3585 - 0.15) * 1.25]) <= 1e-15);
}

// ---------------------------------------------------------------- random shapes

fn direction() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-1.0..1.0f64).prop_filter("non-zero", |v| norm(*v) > 0.1)
}

proptest! {
    // Fixed seed and no failure files: the same cases on every run (shrunk failures are printed).
    #![proptest_config(ProptestConfig {
        cases: 48,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x7261_6a67),
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_helices_are_exact(
        centre in prop::array::uniform3(-1.0..1.0f64),
        axis in direction(),
        radius in 0.01..1.0f64,
        start in -PI..PI,
        turns in prop_oneof![-3.0..-0.1f64, 0.1..3.0f64],
        rise in -1.0..1.0f64,
    ) {
        let h = ok(Helix::new(ok(Plane::from_normal(centre, axis)), radius, start, turns, rise));
        let w = fd_worst(&h, &samples(13), 1e-3);
        prop_assert!(w.iter().all(|e| *e <= 1e-6), "{:?}", w);
        let quad = arc_length(&h, 0.0, 1.0);
        prop_assert!((quad - h.length()).abs() <= 1e-10 * h.length());
    }

    #[test]
    fn random_splines_interpolate_and_match_fd(
        pts in prop::collection::vec(prop::array::uniform3(-1.0..1.0f64), 2..9),
        kind in 0..3usize,
    ) {
        let ends = [SplineEnds::Natural, SplineEnds::NotAKnot, clamped()][kind];
        let Ok(sp) = Spline::new(&pts, ends) else {
            // Random consecutive points closer than 1e-12 are (rightly) refused.
            return Ok(());
        };
        for (t, p) in sp.knots().iter().zip(&pts) {
            prop_assert!(dist(sp.position(*t), *p) <= 1e-12);
        }
        let w = fd_worst(&sp, &samples(23), 1e-5);
        prop_assert!(w.iter().all(|e| *e <= 1e-5), "{:?}", w);
    }

    #[test]
    fn random_spirals_have_unit_speed_reparameterisation(
        r0 in 0.0..0.3f64,
        r1 in 0.01..0.3f64,
        turns in prop_oneof![-3.0..-0.2f64, 0.2..3.0f64],
        sigma in 0.0..1.0f64,
    ) {
        let sp = ok(Spiral::new(tilted_plane(), r0, r1, 0.1, turns));
        let q = ok(ArcLength::new(sp));
        let l = q.length();
        prop_assert!((norm(q.point(sigma).ps) - l).abs() <= 1e-10 * l);
        let s = q.parameter_at(sigma);
        prop_assert!((arc_length(q.path(), 0.0, s) - sigma * l).abs() <= 1e-12 * l);
    }
}
