//! The dynamics against an independent implementation: Pinocchio's `rnea` and `crba` on the
//! UR5 URDF and on `tests/data/twisted4.urdf` (unaligned axes, a prismatic joint, rotated
//! inertial frames, full inertia tensors, a massive link behind a fixed joint), 20 random
//! (q, q̇, q̈) each, from `tests/data/pinocchio_reference.py`.

use std::path::Path;

use serde_json::Value;
use trajgen_dynamics::RigidBodyModel;
use trajgen_kinematics::description::{LoadOptions, RobotDescription};

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default()
}

#[test]
fn rnea_and_crba_match_pinocchio_to_1e_9() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("dynamics/tests/data/pinocchio_reference.json"))
        .unwrap_or_default();
    let data: Value = serde_json::from_str(&text).unwrap_or(Value::Null);
    let robots = data["robots"].as_array().cloned().unwrap_or_default();
    assert_eq!(robots.len(), 2, "two reference robots");
    for robot in robots {
        let urdf = robot["urdf"].as_str().unwrap_or("");
        let desc = RobotDescription::from_file(&root.join(urdf), &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{e}"));
        let mut model = RigidBodyModel::new(&desc).unwrap_or_else(|e| panic!("{e}"));
        let g = numbers(&robot["gravity"]);
        model.gravity = nalgebra::Vector3::new(g[0], g[1], g[2]);
        let samples = robot["samples"].as_array().cloned().unwrap_or_default();
        assert_eq!(samples.len(), 20, "{urdf}");
        let n = model.dof();
        let mut worst = (0.0f64, 0.0f64);
        for s in &samples {
            let (q, v, a) = (numbers(&s["q"]), numbers(&s["v"]), numbers(&s["a"]));
            let tau = model.inverse_dynamics(&q, &v, &a);
            for (ours, theirs) in tau.iter().zip(numbers(&s["tau"])) {
                worst.0 = worst.0.max((ours - theirs).abs());
            }
            let m = model.mass_matrix(&q);
            let rows = s["mass_matrix"].as_array().cloned().unwrap_or_default();
            assert_eq!(rows.len(), n);
            for (i, row) in rows.iter().enumerate() {
                for (j, theirs) in numbers(row).into_iter().enumerate() {
                    worst.1 = worst.1.max((m[i * n + j] - theirs).abs());
                }
            }
        }
        eprintln!(
            "{urdf}: largest difference to Pinocchio: torque {:e}, mass matrix {:e}",
            worst.0, worst.1
        );
        assert!(
            worst.0 < 1e-9 && worst.1 < 1e-9,
            "{urdf}: largest torque difference {:e}, mass matrix {:e}",
            worst.0,
            worst.1
        );
    }
}
