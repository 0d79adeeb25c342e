//! Building the dynamic model: the DH `[dynamics]` table against the same robot in URDF, and
//! the refusals of bad or missing mass data.

use std::path::Path;

use trajgen_dynamics::{DynamicsError, RigidBodyModel};
use trajgen_kinematics::description::{LoadOptions, RobotDescription};

fn robots() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

fn load(text: &str, name: &str) -> RobotDescription {
    RobotDescription::from_str_with_format(text, Path::new(name), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The Scorbot of `scorbot.toml` (DH frames, its `[dynamics]` centres of mass in DH frame i)
/// written as URDF (link frames before the DH constant part, as `robots/scorbot.urdf` is
/// built): the two models must agree, which checks where the DH reader puts each link.
#[test]
fn dh_dynamics_table_equals_the_same_robot_in_urdf() {
    let text = std::fs::read_to_string(robots().join("scorbot.toml")).unwrap_or_default();
    let mut dh = load(&text, "scorbot.toml");
    dh.drives.clear(); // URDF has no rotor inertia
    let dh_model = RigidBodyModel::new(&dh).unwrap_or_else(|e| panic!("{e}"));
    // DH constants of Table 6.3: (a, d, alpha); the inertial of link i sits at
    // Tz(d_i) Tx(a_i) Rx(alpha_i) * com_i in URDF link frame i, its axes turned by alpha_i.
    let dh_rows = [
        (0.05, 0.3585, -std::f64::consts::FRAC_PI_2),
        (0.3, -0.037, 0.0),
        (0.25, 0.0, 0.0),
    ];
    let mut links = String::new();
    for (i, ((a, d, alpha), inertial)) in dh_rows.iter().zip(&dh.inertials).enumerate() {
        let c = inertial.origin.translation;
        let (s, co) = alpha.sin_cos();
        let xyz = [a + c[0], co * c[1] - s * c[2], d + s * c[1] + co * c[2]];
        let t = inertial.inertia;
        links += &format!(
            "<link name=\"link{}\"><inertial><origin xyz=\"{} {} {}\" rpy=\"{alpha} 0 0\"/>\
             <mass value=\"{}\"/><inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" \
             izz=\"{}\"/></inertial></link>\n",
            i + 1,
            xyz[0],
            xyz[1],
            xyz[2],
            inertial.mass,
            t[0],
            t[1],
            t[2],
            t[3],
            t[4],
            t[5]
        );
    }
    let urdf = format!(
        "<robot name=\"s\"><link name=\"base\"/>{links}<link name=\"tool\"/>\
         <joint name=\"q1\" type=\"revolute\"><parent link=\"base\"/><child link=\"link1\"/>\
         <axis xyz=\"0 0 1\"/></joint>\
         <joint name=\"q2\" type=\"revolute\"><parent link=\"link1\"/><child link=\"link2\"/>\
         <origin xyz=\"0.05 0 0.3585\" rpy=\"-1.5707963267948966 0 0\"/><axis xyz=\"0 0 1\"/></joint>\
         <joint name=\"q3\" type=\"revolute\"><parent link=\"link2\"/><child link=\"link3\"/>\
         <origin xyz=\"0.3 0 -0.037\"/><axis xyz=\"0 0 1\"/></joint>\
         <joint name=\"t\" type=\"fixed\"><parent link=\"link3\"/><child link=\"tool\"/>\
         <origin xyz=\"0.25 0 0\"/></joint></robot>"
    );
    let mut urdf_model =
        RigidBodyModel::new(&load(&urdf, "s.urdf")).unwrap_or_else(|e| panic!("{e}"));
    urdf_model.gravity = dh_model.gravity;
    for (q, qd, qdd) in [
        ([0.3, -0.7, 1.1], [0.5, -1.0, 0.7], [2.0, 1.0, -3.0]),
        ([-2.0, 0.4, -0.3], [-0.2, 0.3, 1.5], [-1.0, 4.0, 0.5]),
    ] {
        let (a, b) = (
            dh_model.inverse_dynamics(&q, &qd, &qdd),
            urdf_model.inverse_dynamics(&q, &qd, &qdd),
        );
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-12, "torques {a:?} vs {b:?}");
        }
        let (a, b) = (dh_model.mass_matrix(&q), urdf_model.mass_matrix(&q));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-12, "mass matrices {a:?} vs {b:?}");
        }
    }
    // The drives add G^2 J_m = 100^2 * 2e-5 to each diagonal entry.
    let with_rotor =
        RigidBodyModel::new(&load(&text, "scorbot.toml")).unwrap_or_else(|e| panic!("{e}"));
    let q = [0.1, -0.5, 1.0];
    let (m, m0) = (with_rotor.mass_matrix(&q), dh_model.mass_matrix(&q));
    for i in 0..3 {
        assert!((m[i * 3 + i] - m0[i * 3 + i] - 0.2).abs() < 1e-12);
    }
}

#[test]
fn scorbot_gravity_torque_is_plausible() {
    let text = std::fs::read_to_string(robots().join("scorbot.toml")).unwrap_or_default();
    let model = RigidBodyModel::new(&load(&text, "scorbot.toml")).unwrap_or_else(|e| panic!("{e}"));
    // Arm stretched horizontally (q = 0): shoulder holds 1.2*g*0.15 + 0.8*g*(0.3 + 0.15).
    let tau = model.inverse_dynamics(&[0.0; 3], &[0.0; 3], &[0.0; 3]);
    let g = 9.81;
    assert!((tau[0]).abs() < 1e-12);
    assert!(
        (tau[1].abs() - (1.2 * g * 0.15 + 0.8 * g * 0.45)).abs() < 1e-9,
        "{tau:?}"
    );
    assert!((tau[2].abs() - 0.8 * g * 0.15).abs() < 1e-9, "{tau:?}");
}

const PLANAR: &str = "name = \"p\"\n[[joints]]\ntype = \"revolute\"\na = 0.3\n[[joints]]\ntype = \"revolute\"\na = 0.2\n";

fn error(text: &str) -> String {
    match RobotDescription::from_str_with_format(text, Path::new("p.toml"), &LoadOptions::default())
    {
        Err(e) => e.to_string(),
        Ok(desc) => match RigidBodyModel::new(&desc) {
            Err(e) => e.to_string(),
            Ok(_) => String::new(),
        },
    }
}

fn with_links(links: &str) -> String {
    format!("{PLANAR}[dynamics]\n{links}")
}

const LINK: &str = "[[dynamics.links]]\nmass = 1.0\ninertia = [0.01, 0.0, 0.0, 0.01, 0.0, 0.01]\n";

#[test]
fn bad_or_missing_mass_data_is_refused_naming_the_key_or_link() {
    assert_eq!(error(&with_links(&LINK.repeat(2))), "");
    // No mass data at all: planning loads the file, the dynamics name the link.
    let missing = error(PLANAR);
    assert!(
        missing.starts_with("p.toml: link \"q1\" (moved by joint \"q1\") has no inertial data"),
        "{missing}"
    );
    let negative = error(&with_links(&format!(
        "{LINK}{}",
        LINK.replace("mass = 1.0", "mass = -1.0")
    )));
    assert!(
        negative.starts_with("p.toml: `dynamics.links[1]` (line 12): the mass must be a positive"),
        "{negative}"
    );
    let nan = error(&with_links(
        &LINK.replace("mass = 1.0", "mass = nan").repeat(2),
    ));
    assert!(
        nan.contains("`dynamics.links[0].mass` must be a finite number"),
        "{nan}"
    );
    let not_pd = error(&with_links(&format!(
        "{LINK}{}",
        LINK.replace(
            "[0.01, 0.0, 0.0, 0.01, 0.0, 0.01]",
            "[0.01, 0.02, 0.0, 0.01, 0.0, 0.01]"
        )
    )));
    assert!(
        not_pd.contains("`dynamics.links[1]`") && not_pd.contains("not positive definite"),
        "{not_pd}"
    );
    let count = error(&with_links(LINK));
    assert!(
        count.contains("`dynamics.links` has 1 entries, but the robot has 2 joints"),
        "{count}"
    );
    let unknown = error(&with_links(&format!("{LINK}{LINK}colour = 1\n")));
    assert!(unknown.contains("unknown field `colour`"), "{unknown}");
    let short = error(&with_links(&LINK.replace(", 0.01]", "]").repeat(2)));
    assert!(
        short.contains("`dynamics.links[0].inertia` must hold 6 finite numbers"),
        "{short}"
    );
    // URDF: a moving link without <inertial> is named.
    let urdf = "<robot name=\"u\"><link name=\"b\"/><link name=\"arm\"/>\
        <joint name=\"j\" type=\"revolute\"><parent link=\"b\"/><child link=\"arm\"/><axis xyz=\"0 0 1\"/></joint></robot>";
    let desc = load(urdf, "u.urdf");
    assert!(
        matches!(RigidBodyModel::new(&desc), Err(DynamicsError::NoInertial { ref link, .. }) if link == "arm")
    );
    let bad_urdf = urdf.replace(
        "<link name=\"arm\"/>",
        "<link name=\"arm\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"-1\"/></inertial></link>",
    );
    let bad = RigidBodyModel::new(&load(&bad_urdf, "u.urdf"))
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(
        bad.starts_with("u.urdf: link \"arm\" <inertial> (line 1): the inertia tensor"),
        "{bad}"
    );
}

/// Forward dynamics inverts inverse dynamics: FD(q, q̇, ID(q, q̇, q̈)) = q̈, on the UR5 (the
/// fixed-size solve) and on a ten-joint chain (the general one).
#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    let ur5 = std::fs::read_to_string(robots().join("ur5.urdf")).unwrap_or_default();
    let mut snake = String::from("name = \"snake\"\n");
    for i in 0..10 {
        let kind = if i % 4 == 3 { "prismatic" } else { "revolute" };
        snake += &format!(
            "[[joints]]\ntype = \"{kind}\"\na = 0.1\nalpha = {}\n",
            0.3 + 0.2 * i as f64
        );
    }
    snake += "[dynamics]\n";
    for i in 0..10 {
        snake += &format!(
            "[[dynamics.links]]\nmass = {}\ncom = [-0.05, 0.01, 0.02]\n\
             inertia = [0.002, 0.0001, 0.0, 0.003, 0.0002, 0.0025]\n",
            1.0 + 0.1 * i as f64
        );
    }
    for (text, name) in [(ur5.as_str(), "ur5.urdf"), (snake.as_str(), "snake.toml")] {
        let model = RigidBodyModel::new(&load(text, name)).unwrap_or_else(|e| panic!("{e}"));
        let n = model.dof();
        let q: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 0.7).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.1 * i as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|i| (i as f64).sin() * 3.0).collect();
        let tau = model.inverse_dynamics(&q, &qd, &qdd);
        let back = model
            .forward_dynamics(&q, &qd, &tau)
            .unwrap_or_else(|e| panic!("{e}"));
        for (a, b) in back.iter().zip(&qdd) {
            assert!((a - b).abs() < 1e-9, "{name}: {back:?} vs {qdd:?}");
        }
    }
}
