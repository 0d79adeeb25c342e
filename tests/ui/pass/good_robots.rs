// A good DH table and a good URDF compile, and the generated types work.
use trajgen::{Kinematics, TaskKind};

trajgen::robot!(pub struct Good3R from "robots/good_3r.toml");
trajgen::robot!(pub struct GoodChain from "robots/good_chain.urdf", tip = "tool", task = "position", max_order = 1);

fn main() {
    assert_eq!(Good3R::NAME, "Good 3R");
    assert_eq!(Good3R::DOF, 3);
    assert_eq!(Good3R::TASK, TaskKind::Position);
    // Stretched out along x at q = 0: a2 + a3 = 0.7 m, at height d1 = 0.3 m.
    let p = Good3R::task_value(&[0.0, 0.0, 0.0]);
    assert!((p[0] - 0.7).abs() < 1e-12 && p[1].abs() < 1e-12 && (p[2] - 0.3).abs() < 1e-12);

    let arm = GoodChain;
    assert_eq!(arm.dof(), 2);
    assert_eq!(GoodChain::MAX_ORDER, 1);
    assert_eq!(arm.joint_limits()[0].position, Some([-3.0, 3.0]));
    // The elbow origin is 0.4 m along x of the upper link, which the shoulder lifts 0.3 m.
    let p = GoodChain::task_value(&[0.0, 0.0]);
    assert!((p[0] - 0.4).abs() < 1e-12 && p[1].abs() < 1e-12 && (p[2] - 0.3).abs() < 1e-12);
}
