//! Tests of the edited job document on the bundled robots and jobs, copied to a temporary
//! folder.

use std::path::{Path, PathBuf};

use tempfile::TempDir;
use trajgen::io::job::{EventAt, Job, PathGeometry, PlannerKind, Space, Target};
use trajgen::{Kinematics, LoadOptions, RuntimeRobot};

use super::fields::{FROM_ROBOT, MISSING};
use super::*;

/// The bundled robots (`robots/*`) and jobs (`robots/jobs/*`), copied to a fresh folder.
fn bundle() -> TempDir {
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots");
    let dir = match tempfile::tempdir() {
        Ok(d) => d,
        Err(e) => panic!("{e}"),
    };
    let jobs = dir.path().join("jobs");
    assert!(std::fs::create_dir_all(&jobs).is_ok());
    for (from, to) in [
        (source.clone(), dir.path().to_path_buf()),
        (source.join("jobs"), jobs),
    ] {
        let entries = match std::fs::read_dir(&from) {
            Ok(e) => e,
            Err(e) => panic!("{}: {e}", from.display()),
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_file() {
                let copied = std::fs::copy(&path, to.join(entry.file_name()));
                assert!(copied.is_ok(), "{}", path.display());
            }
        }
    }
    dir
}

fn robot_file(path: &Path, tip: Option<&str>) -> RuntimeRobot {
    let options = LoadOptions {
        tip: tip.map(str::to_string),
        task: None,
    };
    match RuntimeRobot::from_file(path, &options) {
        Ok(r) => r,
        Err(e) => panic!("{}: {e}", path.display()),
    }
}

/// A bundled job opened as a document, with its robot.
fn open(dir: &TempDir, job: &str) -> (JobDocument, RuntimeRobot, PathBuf) {
    let path = dir.path().join("jobs").join(job);
    let parsed = match Job::from_file(&path) {
        Ok(j) => j,
        Err(e) => panic!("{e}"),
    };
    let robot = match parsed.open_robot() {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    match JobDocument::open(&path, &robot) {
        Ok(doc) => (doc, robot, path),
        Err(e) => panic!("{e}"),
    }
}

fn ok<T>(result: Result<T, String>) -> T {
    match result {
        Ok(v) => v,
        Err(e) => panic!("{e}"),
    }
}

fn read(path: &Path) -> String {
    match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => panic!("{}: {e}", path.display()),
    }
}

fn position(doc: &JobDocument, i: usize) -> [f64; 3] {
    match doc.job().waypoints.get(i).map(|w| &w.target) {
        Some(Target::Position(p)) => *p,
        other => panic!("waypoint {i}: {other:?}"),
    }
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

const JOBS: [&str; 9] = [
    "multi-waypoint.toml",
    "pick-and-place.toml",
    "scorbot-helix.toml",
    "scorbot-joint-ptp.toml",
    "scorbot-line-pcm.toml",
    "straight-line.toml",
    "ur5-joint-ptp.toml",
    "ur5-pose-line.toml",
    "xy-stage-spiral.toml",
];

#[test]
fn every_bundled_job_opens_unchanged_with_a_field_for_every_column() {
    let dir = bundle();
    for name in JOBS {
        let (doc, robot, path) = open(&dir, name);
        assert_eq!(doc.text(), read(&path), "{name}");
        assert!(!doc.is_dirty(), "{name}");
        assert_eq!(doc.path(), Some(path.as_path()));
        let header = doc.waypoint_header(&robot);
        for row in doc.waypoint_rows(&robot) {
            assert_eq!(row.len() + 1, header.len(), "{name}: {header:?}");
        }
        let planner = doc.planner_fields(&robot);
        assert_eq!(
            planner.iter().any(|f| f.cell == Cell::Knots),
            doc.job().planner == PlannerKind::Pcm,
            "{name}"
        );
        assert_eq!(
            doc.path_fields().is_empty(),
            doc.job().planner != PlannerKind::Pcm,
            "{name}"
        );
        assert!(!doc.limit_fields(&robot).is_empty());
    }
}

#[test]
fn a_file_with_crlf_line_ends_and_a_byte_order_mark_keeps_them() {
    let dir = bundle();
    let path = dir.path().join("jobs/straight-line.toml");
    let crlf = format!("\u{feff}{}", read(&path).replace('\n', "\r\n"));
    assert!(std::fs::write(&path, &crlf).is_ok());
    let (mut doc, robot, _) = open(&dir, "straight-line.toml");
    assert_eq!(doc.text(), crlf);
    assert!(!doc.is_dirty());
    ok(doc.set(&Cell::SampleRate, "1000", &robot));
    ok(doc.add_waypoint(Some(1), &robot).map(|_| ()));
    let text = doc.text();
    assert_eq!(text.matches('\n').count(), text.matches("\r\n").count());
    assert!(text.contains("sample_rate = 1000.0\r\n"));
    assert!(doc.undo(&robot) && doc.undo(&robot));
    assert_eq!(doc.text(), crlf);
}

#[test]
fn a_blend_edit_changes_that_line_only_and_the_job() {
    let dir = bundle();
    let (mut doc, robot, _) = open(&dir, "pick-and-place.toml");
    let before = doc.text();
    ok(doc.set(&Cell::Blend { waypoint: 1 }, "0.05", &robot));
    assert_eq!(doc.job().waypoints[1].blend, 0.05);
    assert!(doc.is_dirty());
    let after = doc.text();
    let changed: Vec<(&str, &str)> = before
        .lines()
        .zip(after.lines())
        .filter(|(a, b)| a != b)
        .collect();
    assert_eq!(changed, vec![("blend = 0.1", "blend = 0.05")]);
    assert_eq!(before.lines().count(), doc.text().lines().count());
    // The same number again changes nothing (no undo step); 1e-3 notation is a number.
    ok(doc.set(&Cell::Blend { waypoint: 1 }, " 0.050 ", &robot));
    ok(doc.set(&Cell::Blend { waypoint: 2 }, "1e-3", &robot));
    assert_eq!(doc.job().waypoints[2].blend, 0.001);
    assert!(doc.undo(&robot) && doc.undo(&robot));
    assert_eq!(doc.text(), before);
    assert!(!doc.is_dirty());
    assert!(!doc.undo(&robot));
}

#[test]
fn a_refused_edit_keeps_the_text_byte_for_byte_and_says_why() {
    let dir = bundle();
    let (mut doc, robot, _) = open(&dir, "pick-and-place.toml");
    let before = doc.text();
    let err = doc.set(&Cell::Blend { waypoint: 1 }, "-0.1", &robot);
    assert_eq!(
        err,
        Err(
            "waypoints[1].blend: the blend radius must be a finite number >= 0 (m), got -0.1"
                .to_string()
        )
    );
    assert_eq!(doc.text(), before);
    assert_eq!(doc.job().waypoints[1].blend, 0.1);
    assert!(!doc.is_dirty() && !doc.can_undo());
    for (cell, text, words) in [
        (
            Cell::Blend { waypoint: 1 },
            "fast",
            "waypoints[1].blend: expected a number, got \"fast\"",
        ),
        (
            Cell::SampleRate,
            "inf",
            "sample_rate: must be a finite number",
        ),
        (
            Cell::SampleRate,
            "-5",
            "sample_rate: the sample rate (Hz) must be a positive",
        ),
        (
            Cell::Planner,
            "rrt",
            "planner: unknown value \"rrt\" (expected one of \"ptp\"",
        ),
        (
            Cell::Coordinate {
                waypoint: 0,
                axis: 3,
            },
            "1",
            "waypoints[0].position[3]: the waypoint has no such coordinate",
        ),
        (
            Cell::Blend { waypoint: 9 },
            "0.1",
            "waypoints[9]: no such waypoint (the job has 5)",
        ),
        (
            Cell::Events { waypoint: 4 },
            "late@0.5",
            "waypoints[4].events[0].fraction: this is the last waypoint",
        ),
        (
            Cell::Rpy {
                waypoint: 0,
                axis: 0,
            },
            "0.1",
            "waypoints[0].rpy: the robot's task is a position only",
        ),
        (Cell::Space, "polar", "space: unknown value"),
        (
            Cell::CartesianLimit {
                order: 0,
                axis: None,
            },
            "0.3, 0.3",
            "limits.cartesian.velocity: 2 values, but a position task has 3 axes",
        ),
        (
            Cell::JointLimit { order: 2, joint: 0 },
            "0",
            "limits.joint.jerk[0]: limits must be positive finite numbers, got 0",
        ),
        (
            Cell::Knots,
            "300",
            "pcm: [pcm] is for planner = \"pcm\" only",
        ),
        (
            Cell::PathShape,
            "circle",
            "path.shape: the job has no [path]",
        ),
    ] {
        match doc.set(&cell, text, &robot) {
            Err(m) => assert!(m.starts_with(words), "{cell:?}: {m}"),
            Ok(()) => panic!("{cell:?} = {text} accepted"),
        }
        assert_eq!(doc.text(), before, "{cell:?}");
    }
}

#[test]
fn undo_and_redo_restore_the_text_exactly() {
    let dir = bundle();
    let (mut doc, robot, _) = open(&dir, "pick-and-place.toml");
    let mut texts = vec![doc.text()];
    ok(doc.set(
        &Cell::Coordinate {
            waypoint: 2,
            axis: 1,
        },
        "0.05",
        &robot,
    ));
    texts.push(doc.text());
    ok(doc.set(&Cell::Transition { waypoint: 2 }, "special", &robot));
    texts.push(doc.text());
    ok(doc.add_waypoint(Some(2), &robot).map(|_| ()));
    texts.push(doc.text());
    ok(doc.set(&Cell::Planner, "pcm", &robot));
    texts.push(doc.text());
    for expected in texts.iter().rev().skip(1) {
        assert!(doc.undo(&robot));
        assert_eq!(&doc.text(), expected);
    }
    assert!(!doc.undo(&robot));
    for expected in texts.iter().skip(1) {
        assert!(doc.redo(&robot));
        assert_eq!(&doc.text(), expected);
    }
    assert!(!doc.redo(&robot));
    assert_eq!(doc.job().planner, PlannerKind::Pcm);
    // A new edit after an undo clears the redo side.
    assert!(doc.undo(&robot));
    ok(doc.set(&Cell::SampleRate, "1000", &robot));
    assert!(!doc.can_redo() && !doc.redo(&robot));
}

#[test]
fn save_keeps_comments_writes_atomically_and_reads_back_as_the_same_job() {
    let dir = bundle();
    let (mut doc, robot, path) = open(&dir, "pick-and-place.toml");
    let original = read(&path);
    ok(doc.set(&Cell::Blend { waypoint: 2 }, "0.08", &robot));
    ok(doc.set(&Cell::JointLimit { order: 0, joint: 1 }, "1.2", &robot));
    ok(doc.add_waypoint(Some(4), &robot).map(|_| ()));
    let listing = |dir: &Path| -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .map(|r| {
                r.flatten()
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default();
        names.sort();
        names
    };
    let files = listing(&dir.path().join("jobs"));
    assert_eq!(ok(doc.save()), path);
    assert!(!doc.is_dirty());
    assert_eq!(
        listing(&dir.path().join("jobs")),
        files,
        "a file was left behind"
    );
    let saved = read(&path);
    assert_eq!(saved, doc.text());
    let comments = |t: &str| -> Vec<String> {
        t.lines()
            .filter_map(|l| l.find('#').map(|i| l[i..].to_string()))
            .collect()
    };
    assert_eq!(comments(&saved), comments(&original));
    assert!(
        saved.contains("[limits.joint]\nvelocity = [1.5, 1.2, 1.5]\n"),
        "{saved}"
    );
    let reread = match Job::from_file(&path) {
        Ok(j) => j,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(&reread, doc.job());
    // The joint limits table sits before the waypoints, after the Cartesian limits.
    let at = |s: &str| saved.find(s).unwrap_or(usize::MAX);
    assert!(at("[limits.cartesian]") < at("[limits.joint]"));
    assert!(at("[limits.joint]") < at("[[waypoints]]"));
}

#[test]
fn pcm_and_back_adds_and_removes_the_path() {
    let dir = bundle();
    let (mut doc, robot, _) = open(&dir, "pick-and-place.toml");
    let before = doc.text();
    ok(doc.set(&Cell::Planner, "pcm", &robot));
    let job = doc.job();
    assert_eq!(job.planner, PlannerKind::Pcm);
    match job.path.as_ref().map(|p| &p.geometry) {
        Some(PathGeometry::Line { start, end }) => {
            assert_eq!(*start, [-0.2, -0.4, 0.15]);
            assert_eq!(*end, [-0.2, -0.4, 0.3585]);
        }
        other => panic!("{other:?}"),
    }
    assert!(doc.text().contains("[path]\nshape = \"line\""));
    ok(doc.set(&Cell::Knots, "300", &robot));
    assert_eq!(doc.job().pcm.knots, Some(300));
    // The method: a choice, written under [pcm], refused by name otherwise.
    assert_eq!(doc.job().pcm.method, trajgen::io::job::PcmMethod::Optimal);
    ok(doc.set(&Cell::PcmMethod, "constant-bounds", &robot));
    assert_eq!(
        doc.job().pcm.method,
        trajgen::io::job::PcmMethod::ConstantBounds
    );
    assert!(
        doc.text().contains("method = \"constant-bounds\""),
        "{}",
        doc.text()
    );
    ok(doc.set(&Cell::PcmMethod, "thesis", &robot));
    assert_eq!(doc.job().pcm.method, trajgen::io::job::PcmMethod::Thesis);
    assert!(doc.set(&Cell::PcmMethod, "fastest", &robot).is_err());
    ok(doc.set(&Cell::PcmMethod, "optimal", &robot));
    assert_eq!(doc.job().pcm.method, trajgen::io::job::PcmMethod::Optimal);
    ok(doc.set(&Cell::Planner, "lswb", &robot));
    assert_eq!(doc.text(), before);
    assert!(doc.undo(&robot));
    assert_eq!(doc.job().pcm.knots, Some(300));

    // A pcm job without waypoints gets the path's ends as waypoints.
    let (mut doc, robot, _) = open(&dir, "scorbot-helix.toml");
    ok(doc.set(&Cell::Planner, "ptp", &robot));
    assert_eq!(doc.job().path, None);
    assert_eq!(doc.job().waypoints.len(), 2);
    assert!(close(&position(&doc, 0), &[0.25, 0.0, 0.15], 1e-12));
    assert!(close(&position(&doc, 1), &[0.25, 0.0, 0.3585], 1e-12));
    assert!(!doc.text().contains("[path]"));
    assert!(doc.undo(&robot));
    assert_eq!(doc.job().planner, PlannerKind::Pcm);

    // A pose robot's path carries the waypoints' orientation; a joint job refuses pcm.
    let (mut doc, robot, _) = open(&dir, "scorbot-joint-ptp.toml");
    let err = doc.set(&Cell::Planner, "pcm", &robot);
    assert!(
        matches!(&err, Err(m) if m.starts_with("space: the pcm planner follows a Cartesian path")),
        "{err:?}"
    );
}

#[test]
fn path_shape_and_keys_are_edited_in_place() {
    let dir = bundle();
    let (mut doc, robot, _) = open(&dir, "scorbot-line-pcm.toml");
    ok(doc.set(&Cell::PathShape, "circle", &robot));
    match doc.job().path.as_ref().map(|p| &p.geometry) {
        Some(PathGeometry::Circle { centre, radius, .. }) => {
            assert!(close(centre, &[0.35, -0.1, 0.3], 1e-12), "{centre:?}");
            assert_eq!(*radius, 0.05);
        }
        other => panic!("{other:?}"),
    }
    let text = doc.text();
    assert!(
        !text.contains("start =") && !text.contains("end ="),
        "{text}"
    );
    let fields = doc.path_fields();
    let value = |label: &str| {
        fields
            .iter()
            .find(|f| f.label == label)
            .map(|f| f.value.clone())
            .unwrap_or_default()
    };
    assert_eq!(value("turns"), "(default) 1");
    assert_eq!(value("normal z"), "(default) 1");
    assert_eq!(value("centre x"), "0.35");
    let key = |k: &str, index| Cell::PathKey {
        key: k.to_string(),
        index,
    };
    ok(doc.set(&key("turns", None), "0.5", &robot));
    ok(doc.set(&key("normal", Some(0)), "0.1", &robot));
    ok(doc.set(&key("centre", None), "0.3, 0, 0.3", &robot));
    ok(doc.set(&key("events", None), "on@0, off@1", &robot));
    match doc.job().path.as_ref() {
        Some(spec) => {
            assert_eq!(spec.events.len(), 2);
            assert_eq!(spec.events[1].at, 1.0);
            match &spec.geometry {
                PathGeometry::Circle {
                    centre,
                    normal,
                    turns,
                    ..
                } => {
                    assert_eq!(
                        (*centre, *normal, *turns),
                        ([0.3, 0.0, 0.3], [0.1, 0.0, 1.0], 0.5)
                    );
                }
                other => panic!("{other:?}"),
            }
        }
        None => panic!("no path"),
    }
    let err = doc.set(&key("events", None), "on", &robot);
    assert!(
        matches!(&err, Err(m) if m.starts_with("path.events[0]: a path event needs @at")),
        "{err:?}"
    );
    let err = doc.set(&key("radius", None), "-1", &robot);
    assert!(
        matches!(&err, Err(m) if m.starts_with("path.radius: the radius must be")),
        "{err:?}"
    );
    ok(doc.set(&key("turns", None), "", &robot));
    assert!(!doc.text().contains("turns"));
    // A spline through points: edit, append and delete a point.
    ok(doc.set(&Cell::PathShape, "waypoints", &robot));
    ok(doc.set(&key("points", Some(3)), "0.4, 0.1, 0.35", &robot));
    ok(doc.set(&key("points", Some(1)), "", &robot));
    match doc.job().path.as_ref().map(|p| &p.geometry) {
        Some(PathGeometry::Waypoints { points }) => {
            assert_eq!(points.len(), 3);
            assert_eq!(points[2], [0.4, 0.1, 0.35]);
        }
        other => panic!("{other:?}"),
    }
    for shape in ["helix", "spiral", "line"] {
        ok(doc.set(&Cell::PathShape, shape, &robot));
        assert_eq!(
            doc.job().path.as_ref().map(|p| p.shape().as_str()),
            Some(shape)
        );
    }
    // The pose robot's orientation switches between constant and turning.
    let (mut doc, robot, _) = open(&dir, "ur5-pose-line.toml");
    let roll = match doc.job().path.as_ref().map(|p| p.orientation) {
        Some(trajgen::path::PathOrientation::Turn { start, .. }) => start[0],
        other => panic!("{other:?}"),
    };
    ok(doc.set(&key("rpy", Some(2)), "1.6", &robot));
    assert_eq!(
        doc.job().path.as_ref().map(|p| p.orientation),
        Some(trajgen::path::PathOrientation::Fixed([roll, 0.0, 1.6]))
    );
    ok(doc.set(&key("rpy_end", Some(1)), "0.1", &robot));
    assert_eq!(
        doc.job().path.as_ref().map(|p| p.orientation),
        Some(trajgen::path::PathOrientation::Turn {
            start: [roll, 0.0, 1.6],
            end: [roll, 0.1, 1.6]
        })
    );
}

#[test]
fn coordinates_convert_both_ways() {
    let dir = bundle();
    let (mut doc, robot, _) = open(&dir, "pick-and-place.toml");
    let before = doc.text();
    let p = position(&doc, 1);
    ok(doc.set(&Cell::Coordinates { waypoint: 1 }, "cylindrical", &robot));
    match doc.job().waypoints[1].target {
        Target::Cylindrical { r, phi, z } => {
            assert!(close(
                &[r, phi, z],
                &[p[0].hypot(p[1]), p[1].atan2(p[0]), p[2]],
                1e-11
            ));
        }
        ref other => panic!("{other:?}"),
    }
    assert_eq!(doc.waypoint_header(&robot)[2], "x|r");
    ok(doc.set(&Cell::Coordinates { waypoint: 1 }, "position", &robot));
    assert!(close(&position(&doc, 1), &p, 1e-11));
    let err = doc.set(&Cell::Coordinates { waypoint: 1 }, "joints", &robot);
    assert!(
        matches!(&err, Err(m) if m.contains("need space = \"joint\"")),
        "{err:?}"
    );

    // Cartesian → joint space by inverse kinematics, and back by forward kinematics.
    let targets: Vec<[f64; 3]> = (0..5).map(|i| position(&doc, i)).collect();
    ok(doc.set(&Cell::Space, "joint", &robot));
    assert_eq!(doc.job().space, Space::Joint);
    for (i, w) in doc.job().waypoints.iter().enumerate() {
        let Target::Joints(q) = &w.target else {
            panic!("{w:?}")
        };
        let (tool, _) = convert::tool_point(&robot, q);
        assert!(close(&tool, &targets[i], 1e-6), "{i}: {tool:?}");
    }
    assert_eq!(doc.waypoint_header(&robot)[2..5], ["q1", "q2", "q3"]);
    ok(doc.set(&Cell::Space, "cartesian", &robot));
    for (i, target) in targets.iter().enumerate() {
        assert!(close(&position(&doc, i), target, 1e-6), "{i}");
    }
    // The comments stay where they were.
    assert!(
        doc.text()
            .contains("[[waypoints]]        # pick location\nposition =")
    );
    assert!(doc.undo(&robot) && doc.undo(&robot));
    assert!(doc.undo(&robot) && doc.undo(&robot));
    assert_eq!(doc.text(), before);

    // A target out of reach is named.
    ok(doc.set(
        &Cell::Coordinate {
            waypoint: 3,
            axis: 0,
        },
        "3.0",
        &robot,
    ));
    let err = doc.set(&Cell::Space, "joint", &robot);
    assert!(
        matches!(&err, Err(m) if m.starts_with("waypoints[3]: cannot convert to joints")),
        "{err:?}"
    );

    // A pose robot keeps its orientation through joint space.
    let (mut doc, robot, _) = open(&dir, "ur5-joint-ptp.toml");
    let joints: Vec<Vec<f64>> = doc
        .job()
        .waypoints
        .iter()
        .filter_map(|w| match &w.target {
            Target::Joints(q) => Some(q.clone()),
            _ => None,
        })
        .collect();
    ok(doc.set(&Cell::Space, "cartesian", &robot));
    assert!(doc.job().waypoints.iter().all(|w| w.rpy.is_some()));
    assert_eq!(doc.waypoint_header(&robot)[5..8], ["roll", "pitch", "yaw"]);
    ok(doc.set(&Cell::Space, "joint", &robot));
    for (w, q0) in doc.job().waypoints.iter().zip(&joints) {
        let Target::Joints(q) = &w.target else {
            panic!("{w:?}")
        };
        let a = convert::task_value(&robot, q);
        let b = convert::task_value(&robot, q0);
        assert!(close(&a[..3], &b[..3], 1e-6), "{a:?} {b:?}");
    }
}

#[test]
fn waypoints_are_added_deleted_duplicated_and_moved() {
    let dir = bundle();
    let (mut doc, robot, _) = open(&dir, "pick-and-place.toml");
    let first = position(&doc, 0);
    assert_eq!(ok(doc.add_waypoint(Some(1), &robot)), 2);
    assert_eq!(doc.job().waypoints.len(), 6);
    let p1 = position(&doc, 1);
    assert!(close(
        &position(&doc, 2),
        &[p1[0] + 0.02, p1[1], p1[2]],
        1e-12
    ));
    assert_eq!(doc.job().waypoints[2].blend, 0.1);
    assert_eq!(ok(doc.add_waypoint(None, &robot)), 0);
    assert!(close(
        &position(&doc, 0),
        &[first[0] + 0.02, first[1], first[2]],
        1e-12
    ));
    assert!(doc.job().waypoints[0].events.is_empty());
    ok(doc.delete_waypoint(0, &robot));
    // Duplicate the pick location: the copy has its events, the comment stays with the first.
    assert_eq!(ok(doc.duplicate_waypoint(0, &robot)), 1);
    assert_eq!(doc.job().waypoints[1].target, doc.job().waypoints[0].target);
    assert_eq!(doc.job().waypoints[1].events.len(), 1);
    assert_eq!(doc.text().matches("# pick location").count(), 1);
    ok(doc.delete_waypoint(1, &robot));
    // Move the pick location down twice: its comment goes with it.
    assert_eq!(ok(doc.move_waypoint(0, false, &robot)), 1);
    assert_eq!(ok(doc.move_waypoint(1, false, &robot)), 2);
    assert_eq!(position(&doc, 2), first);
    let text = doc.text();
    let pick = text.find("# pick location").unwrap_or(0);
    assert!(text[pick..].starts_with("# pick location\nposition = [-0.20, -0.40, 0.15]"));
    assert_eq!(ok(doc.move_waypoint(2, true, &robot)), 1);
    assert!(doc.move_waypoint(0, true, &robot).is_err());
    assert!(doc.move_waypoint(5, false, &robot).is_err());
    // Down to two, then the planner refuses one.
    while doc.job().waypoints.len() > 2 {
        ok(doc.delete_waypoint(0, &robot));
    }
    let err = doc.delete_waypoint(0, &robot);
    assert!(
        matches!(&err, Err(m) if m.starts_with("waypoints: planner = \"lswb\" needs at least 2")),
        "{err:?}"
    );
    assert!(doc.add_waypoint(Some(7), &robot).is_err());

    // Joint waypoints move their first joint; a pcm job without waypoints starts at home.
    let (mut doc, robot, _) = open(&dir, "scorbot-joint-ptp.toml");
    assert_eq!(ok(doc.add_waypoint(Some(3), &robot)), 4);
    assert_eq!(
        doc.job().waypoints[4].target,
        Target::Joints(vec![-0.35, -0.8, 0.9])
    );
    let (mut doc, robot, _) = open(&dir, "scorbot-helix.toml");
    assert_eq!(ok(doc.add_waypoint(None, &robot)), 0);
    let (home, _) = convert::tool_point(&robot, &[0.0, -0.6, 1.2]);
    assert!(close(&position(&doc, 0), &home, 1e-9));
    let text = doc.text();
    assert!(
        text.find("[[waypoints]]").unwrap_or(usize::MAX) < text.find("[path]").unwrap_or(0),
        "{text}"
    );
}

#[test]
fn events_are_edited_as_text() {
    let dir = bundle();
    let (mut doc, robot, _) = open(&dir, "pick-and-place.toml");
    let rows = doc.waypoint_rows(&robot);
    let events = rows[0].last().map(|f| f.value.clone()).unwrap_or_default();
    assert_eq!(events, "gripper_close");
    ok(doc.set(
        &Cell::Events { waypoint: 1 },
        "approach@0.5, \"a, b\"",
        &robot,
    ));
    let e = &doc.job().waypoints[1].events;
    assert_eq!(e.len(), 2);
    assert_eq!(
        (e[0].name.as_str(), e[0].at),
        ("approach", EventAt::Fraction(0.5))
    );
    assert_eq!((e[1].name.as_str(), e[1].at), ("a, b", EventAt::Arrival));
    assert!(
        doc.text()
            .contains("events = [{ name = \"approach\", fraction = 0.5 }, { name = \"a, b\" }]")
    );
    let rows = doc.waypoint_rows(&robot);
    assert_eq!(
        rows[1].last().map(|f| f.value.as_str()),
        Some("approach@0.5, \"a, b\"")
    );
    ok(doc.set(&Cell::Events { waypoint: 1 }, "", &robot));
    assert!(doc.job().waypoints[1].events.is_empty());
    let err = doc.set(&Cell::Events { waypoint: 1 }, "x@2", &robot);
    assert!(
        matches!(&err, Err(m) if m.starts_with("waypoints[1].events[0].fraction: the fraction of the segment must be in [0, 1]")),
        "{err:?}"
    );
    let err = doc.set(&Cell::Events { waypoint: 1 }, ", x", &robot);
    assert!(
        matches!(&err, Err(m) if m.starts_with("waypoints[1].events[0].name: the event name is empty")),
        "{err:?}"
    );
}

#[test]
fn limits_are_shown_with_their_source_and_edited() {
    let dir = bundle();
    // A URDF robot has no acceleration or jerk limits: marked missing.
    let urdf = dir.path().join("ur5.urdf");
    let robot = robot_file(&urdf, None);
    let doc = JobDocument::generated(&urdf, &robot).unwrap_or_else(|e| panic!("{e}"));
    let fields = doc.limit_fields(&robot);
    let joint = |order: usize| -> Vec<&Field> {
        fields
            .iter()
            .filter(|f| matches!(f.cell, Cell::JointLimit { order: o, .. } if o == order))
            .collect()
    };
    assert_eq!(joint(0).len(), 6);
    assert!(
        joint(0)
            .iter()
            .all(|f| f.value.starts_with(FROM_ROBOT) && f.note.is_none())
    );
    for order in [1, 2] {
        assert!(
            joint(order)
                .iter()
                .all(|f| f.value == "—"
                    && f.note.as_deref().is_some_and(|n| n.starts_with("missing")))
        );
    }
    // Joint space needs them: the job gives them.
    let (mut doc, robot, _) = open(&dir, "ur5-joint-ptp.toml");
    let fields = doc.limit_fields(&robot);
    assert!(fields.iter().all(|f| f.note.is_none()), "{fields:?}");
    ok(doc.set(&Cell::JointLimit { order: 1, joint: 2 }, "4", &robot));
    assert_eq!(
        doc.job().joint.acceleration,
        Some(vec![5.0, 5.0, 4.0, 5.0, 5.0, 5.0])
    );
    assert!(
        doc.text()
            .contains("acceleration = [5.0, 5.0, 4.0, 5.0, 5.0, 5.0]   # rad/s^2, every joint")
    );
    // Removing the override is refused: the URDF gives no acceleration.
    let err = doc.set(&Cell::JointLimit { order: 1, joint: 2 }, "", &robot);
    assert!(
        matches!(&err, Err(m) if m.contains("gives joint 3 no acceleration limit")),
        "{err:?}"
    );
    ok(doc.set(&Cell::JointLimit { order: 0, joint: 0 }, "2", &robot));
    assert_eq!(
        doc.job().joint.velocity,
        Some(vec![2.0, 3.15, 3.15, 3.2, 3.2, 3.2])
    );
    ok(doc.set(&Cell::JointLimit { order: 0, joint: 0 }, "", &robot));
    assert_eq!(doc.job().joint.velocity, None);
    assert!(!doc.text().contains("velocity"));

    // A Cartesian job without [limits.cartesian] shows the robot's, and an edit copies them.
    let scorbot = dir.path().join("scorbot.toml");
    let robot = robot_file(&scorbot, None);
    let mut doc = JobDocument::generated(&scorbot, &robot).unwrap_or_else(|e| panic!("{e}"));
    let fields = doc.limit_fields(&robot);
    assert_eq!(fields[0].value, "(robot) 0.37");
    assert_eq!(fields[3].value, "(robot) false");
    ok(doc.set(
        &Cell::CartesianLimit {
            order: 0,
            axis: Some(1),
        },
        "0.2",
        &robot,
    ));
    let c = doc.job().cartesian.clone();
    assert_eq!(
        c.as_ref().and_then(|c| c.velocity.clone()),
        Some(vec![0.37, 0.2, 0.37])
    );
    assert_eq!(c.as_ref().and_then(|c| c.jerk.clone()), Some(vec![4.45]));
    ok(doc.set(
        &Cell::CartesianLimit {
            order: 0,
            axis: None,
        },
        "0.3",
        &robot,
    ));
    ok(doc.set(&Cell::Norm, "true", &robot));
    let c = doc.job().cartesian.clone();
    assert_eq!(
        c.as_ref().map(|c| (c.velocity.clone(), c.norm)),
        Some((Some(vec![0.3]), true))
    );
    let text = doc.text();
    assert!(
        text.find("[limits.cartesian]").unwrap_or(usize::MAX)
            < text.find("[[waypoints]]").unwrap_or(0)
    );
    // Without any Cartesian limits a Cartesian planner misses them.
    ok(doc.set(
        &Cell::CartesianLimit {
            order: 2,
            axis: None,
        },
        "",
        &robot,
    ));
    let fields = doc.limit_fields(&robot);
    assert_eq!(fields[2].note.as_deref(), Some(MISSING));
}

#[test]
fn generated_jobs_validate_for_every_bundled_robot_and_plan() {
    let dir = bundle();
    for name in [
        "scorbot.toml",
        "planar2r.toml",
        "xy-stage.toml",
        "ur5.urdf",
        "ur5.toml",
        "iiwa7.toml",
        "scorbot.urdf",
    ] {
        let file = dir.path().join(name);
        let robot = robot_file(&file, None);
        let doc = JobDocument::generated(&file, &robot).unwrap_or_else(|e| panic!("{e}"));
        let job = doc.job();
        assert_eq!(
            (job.planner, job.space),
            (PlannerKind::Lswb, Space::Cartesian),
            "{name}"
        );
        assert_eq!(job.waypoints.len(), 3, "{name}");
        assert_eq!(job.waypoints[1].blend, 0.01, "{name}");
        assert!(job.validate(&robot).is_ok(), "{name}");
        assert_eq!(doc.path(), None);
        assert!(!doc.is_dirty());
        assert!(doc.clone().save().is_err());
        if matches!(name, "scorbot.toml" | "ur5.toml" | "ur5.urdf") {
            let planned = trajgen::plan::plan(job, &robot, &Default::default());
            match planned {
                Ok(p) => assert!(p.report.feasible, "{name}: {}", p.report),
                Err(e) => panic!("{name}: {e}\n{}", doc.text()),
            }
        }
        // The last resort any robot accepts.
        let fallback = convert::fallback_text(&file, &robot);
        let checked = Job::parse_str(&fallback, Path::new(UNSAVED_NAME))
            .and_then(|j| j.validate(&robot).map(|()| j));
        assert!(checked.is_ok(), "{name}: {checked:?}");
    }
}

#[test]
fn save_as_rewrites_the_robot_path_and_refuses_what_is_no_job_file() {
    let dir = bundle();
    let scorbot = dir.path().join("scorbot.toml");
    let robot = robot_file(&scorbot, None);
    let mut doc = JobDocument::generated(&scorbot, &robot).unwrap_or_else(|e| panic!("{e}"));
    ok(doc.set(&Cell::Blend { waypoint: 1 }, "0.02", &robot));
    for (target, words) in [
        (scorbot.clone(), "is the robot file"),
        (dir.path().join("jobs"), "is a directory"),
        (dir.path().join("no/such/folder/job.toml"), "cannot save in"),
    ] {
        let err = doc.save_as(&target, &scorbot);
        assert!(matches!(&err, Err(m) if m.contains(words)), "{err:?}");
    }
    #[cfg(unix)]
    {
        let link = dir.path().join("link.toml");
        assert!(
            std::os::unix::fs::symlink(dir.path().join("jobs/straight-line.toml"), &link).is_ok()
        );
        let err = doc.save_as(&link, &scorbot);
        assert!(
            matches!(&err, Err(m) if m.contains("symbolic link")),
            "{err:?}"
        );
    }
    let target = dir.path().join("jobs/new.toml");
    ok(doc.save_as(&target, &scorbot));
    assert_eq!(doc.path(), Some(target.as_path()));
    assert!(!doc.is_dirty());
    let text = read(&target);
    assert!(text.contains("robot = \"../scorbot.toml\"\n"), "{text}");
    let (job, _) = match Job::load(&target) {
        Ok(j) => j,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(&job, doc.job());
    // Undo there keeps the new robot path.
    assert!(doc.undo(&robot));
    assert!(doc.text().contains("robot = \"../scorbot.toml\"\n"));
    assert_eq!(doc.job().waypoints[1].blend, 0.01);
    assert!(doc.is_dirty());
    assert_eq!(ok(doc.save()), target);
    let reopened = ok(JobDocument::open(&target, &robot));
    assert_eq!(reopened.text(), doc.text());
}

#[test]
fn the_robot_files_name_their_default_jobs() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots");
    for (robot, job) in [
        ("scorbot.toml", "jobs/pick-and-place.toml"),
        ("xy-stage.toml", "jobs/multi-waypoint.toml"),
        ("ur5.toml", "jobs/ur5-pose-line.toml"),
    ] {
        let file = root.join(robot);
        let r = robot_file(&file, None);
        assert_eq!(r.description().default_job.as_deref(), Some(job));
        let job_file = root.join(job);
        let doc = ok(JobDocument::open(&job_file, &r));
        let named = doc
            .job()
            .robot
            .as_ref()
            .and_then(|p| std::fs::canonicalize(p).ok());
        assert_eq!(named, std::fs::canonicalize(&file).ok(), "{robot}");
        assert!(r.dof() > 0);
    }
}

#[test]
fn seed_start_joints_and_held_joints_are_cells_of_the_planner_panel() {
    let dir = bundle();
    let (mut doc, robot, _) = open(&dir, "pick-and-place.toml");
    let cells: Vec<Cell> = doc
        .planner_fields(&robot)
        .into_iter()
        .map(|f| f.cell)
        .collect();
    assert!(cells.contains(&Cell::Seed) && cells.contains(&Cell::StartJoints));
    // The Scorbot is not redundant: nothing to hold.
    assert!(!cells.contains(&Cell::HoldJoints), "{cells:?}");
    let before = doc.text();
    ok(doc.set(&Cell::Seed, "7", &robot));
    assert_eq!(doc.job().seed, 7);
    assert!(doc.text().contains("seed = 7\n"), "{}", doc.text());
    assert_eq!(
        doc.set(&Cell::Seed, "-1", &robot),
        Err("seed: a whole number >= 0, got \"-1\"".to_string())
    );
    ok(doc.set(&Cell::Seed, "", &robot));
    assert_eq!(doc.job().seed, 0);
    assert_eq!(doc.text(), before);
    // Where inverse kinematics starts: the job's, then the robot's home once removed.
    ok(doc.set(&Cell::StartJoints, "-2.0, -0.5, 1.2", &robot));
    assert_eq!(doc.job().start_joints, Some(vec![-2.0, -0.5, 1.2]));
    let refused = doc.set(&Cell::StartJoints, "-2.0, -0.5", &robot);
    assert!(
        refused
            .as_ref()
            .is_err_and(|e| e.starts_with("start_joints")),
        "{refused:?}"
    );
    assert_eq!(doc.job().start_joints, Some(vec![-2.0, -0.5, 1.2]));
    ok(doc.set(&Cell::StartJoints, "", &robot));
    assert_eq!(doc.job().start_joints, None);
    let start = doc
        .planner_fields(&robot)
        .into_iter()
        .find(|f| f.cell == Cell::StartJoints)
        .map(|f| f.value);
    assert!(
        start.as_deref().is_some_and(|v| v.starts_with(FROM_ROBOT)),
        "{start:?}"
    );
    // A redundant arm (7 joints, a 6-axis pose task) holds joints by name.
    let file = dir.path().join("iiwa7.toml");
    let iiwa = robot_file(&file, None);
    let mut doc = JobDocument::generated(&file, &iiwa).unwrap_or_else(|e| panic!("{e}"));
    let held = doc
        .planner_fields(&iiwa)
        .into_iter()
        .find(|f| f.cell == Cell::HoldJoints);
    assert!(
        held.is_some_and(|f| f.note.is_some()),
        "the planner's choice, noted"
    );
    ok(doc.set(&Cell::HoldJoints, "a3", &iiwa));
    assert_eq!(doc.job().hold_joints, Some(vec!["a3".to_string()]));
    let refused = doc.set(&Cell::HoldJoints, "elbow", &iiwa);
    assert!(
        refused
            .as_ref()
            .is_err_and(|e| e.starts_with("hold_joints")),
        "{refused:?}"
    );
    ok(doc.set(&Cell::HoldJoints, "", &iiwa));
    assert_eq!(doc.job().hold_joints, None);
}

#[test]
fn a_shape_chosen_again_gets_its_parameters_back() {
    let dir = bundle();
    let (mut doc, robot, _) = open(&dir, "scorbot-helix.toml");
    let helix = doc.job().path.as_ref().map(|p| p.geometry.clone());
    ok(doc.set(&Cell::PathShape, "line", &robot));
    ok(doc.set(
        &Cell::PathKey {
            key: "end".to_string(),
            index: None,
        },
        "0.3, 0.1, 0.3",
        &robot,
    ));
    ok(doc.set(&Cell::PathShape, "circle", &robot));
    ok(doc.set(&Cell::PathShape, "helix", &robot));
    assert_eq!(doc.job().path.as_ref().map(|p| p.geometry.clone()), helix);
    assert!(doc.text().contains("# the base axis"), "{}", doc.text());
    // The line comes back with the end it was given.
    ok(doc.set(&Cell::PathShape, "line", &robot));
    match doc.job().path.as_ref().map(|p| &p.geometry) {
        Some(PathGeometry::Line { end, .. }) => assert_eq!(*end, [0.3, 0.1, 0.3]),
        other => panic!("{other:?}"),
    }
}

#[test]
fn inline_waypoints_become_tables_at_the_first_waypoint_edit() {
    let dir = bundle();
    let path = dir.path().join("jobs/inline.toml");
    let text = "# a job written by a script\nrobot = \"../scorbot.toml\"\nplanner = \"lswb\"\n\
                start_joints = [-2.0, -0.6, 1.2]\nwaypoints = [\n  { position = [-0.2, -0.4, 0.15] },\n  \
                { position = [-0.2, -0.4, 0.3], blend = 0.0 },\n]\n\n[limits.cartesian]  # Table 6.2\n\
                velocity = 0.37\nacceleration = 0.89\njerk = 4.45\n";
    assert!(std::fs::write(&path, text).is_ok());
    let (mut doc, robot, _) = open(&dir, "inline.toml");
    let before = doc.job().waypoints.clone();
    ok(doc.set(&Cell::Blend { waypoint: 1 }, "0.01", &robot));
    let after = doc.text();
    assert!(after.contains("[[waypoints]]"), "{after}");
    assert!(!after.contains("waypoints = ["), "{after}");
    assert!(after.contains("# a job written by a script") && after.contains("# Table 6.2"));
    assert_eq!(doc.job().waypoints.len(), 2);
    assert_eq!(doc.job().waypoints[0].target, before[0].target);
    assert_eq!(doc.job().waypoints[1].blend, 0.01);
    // Duplicate and delete work on the tables too; undo gives the inline text back.
    ok(doc.duplicate_waypoint(0, &robot).map(|_| ()));
    assert_eq!(doc.job().waypoints.len(), 3);
    assert!(doc.undo(&robot) && doc.undo(&robot));
    assert_eq!(doc.text(), text);
}
