//! LSwB planning benchmark (thesis Chapter 4): the pick and place of Table 6.4 with the Table 6.2
//! limits per axis — waypoint checks, segment profiles, blend bounds, speed planning of Fig. 4.3
//! and the assembled motion — without sampling and without inverse kinematics; the same with
//! SPECIAL transitions (blend peaks by polynomial root isolation instead of closed forms), and
//! the multi waypoint experiment of Table 6.17.
//!
//! Run with `nice -n -19 taskset -c 1 cargo bench -p trajgen --bench lswb`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use trajgen::lswb::{Lswb, LswbLimits, LswbWaypoint, Transition};

fn waypoints(points: &[([f64; 3], f64)], transition: Transition) -> Vec<LswbWaypoint> {
    points
        .iter()
        .map(|(p, r)| LswbWaypoint::new(p.to_vec(), *r, transition))
        .collect()
}

/// Table 6.4.
const PICK_AND_PLACE: [([f64; 3], f64); 5] = [
    ([-0.20, -0.4, 0.15], 0.0),
    ([-0.20, -0.4, 0.3585], 0.1),
    ([-0.25, 0.0, 0.3585], 0.1),
    ([0.05, 0.5, 0.3585], 0.1),
    ([0.05, 0.5, 0.15], 0.0),
];

/// Table 6.17 in m.
const MULTI_WAYPOINT: [([f64; 3], f64); 6] = [
    ([0.0, 0.0, 0.0], 0.0),
    ([0.0, 0.3, 0.0], 0.025),
    ([0.25, 0.3, 0.0], 0.025),
    ([0.3, 0.15, 0.0], 0.025),
    ([0.25, 0.0, 0.0], 0.025),
    ([0.0, 0.0, 0.0], 0.0),
];

fn bench(c: &mut Criterion) {
    let (Ok(table_6_2), Ok(table_6_13)) = (
        LswbLimits::new(&[0.37], &[0.89], &[4.45], false, 3),
        LswbLimits::new(&[0.45], &[2.5], &[25.0], false, 3),
    ) else {
        panic!("limits rejected");
    };
    let mut group = c.benchmark_group("lswb_plan");
    group.measurement_time(Duration::from_secs(5));
    for (name, points, limits, transition) in [
        (
            "pick_and_place",
            &PICK_AND_PLACE[..],
            &table_6_2,
            Transition::Normal,
        ),
        (
            "pick_and_place_special",
            &PICK_AND_PLACE[..],
            &table_6_2,
            Transition::Special,
        ),
        (
            "multi_waypoint",
            &MULTI_WAYPOINT[..],
            &table_6_13,
            Transition::Normal,
        ),
    ] {
        let wps = waypoints(points, transition);
        group.bench_function(name, |b| {
            b.iter(|| match Lswb::plan(black_box(&wps), black_box(limits), 3) {
                Ok(m) => m.duration(),
                Err(e) => panic!("{e}"),
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
