//! Print the size of every generated function of a robot file.
use std::path::Path;
use trajgen_kinematics::RobotDescription;
use trajgen_kinematics::description::LoadOptions;
use trajgen_kinematics::model::SymbolicModel;
use trajgen_kinematics::schedule::Program;

fn main() {
    for arg in std::env::args().skip(1) {
        let t0 = std::time::Instant::now();
        let desc = match RobotDescription::from_file(Path::new(&arg), &LoadOptions::default()) {
            Ok(d) => d,
            Err(e) => {
                eprintln!("{e}");
                continue;
            }
        };
        let mut m = SymbolicModel::new(&desc);
        for order in 0..=3 {
            let outs = m.derivative_outputs(order);
            let p = Program::schedule(&m.graph, m.dof, &outs);
            println!(
                "{arg} order {order}: {} outputs, {} ops, graph {} nodes",
                outs.len(),
                p.op_count(),
                m.graph.len()
            );
        }
        let outs = m.pose_outputs();
        let p = Program::schedule(&m.graph, m.dof, &outs);
        println!(
            "{arg} pose: {} outputs, {} ops; {:?}",
            outs.len(),
            p.op_count(),
            t0.elapsed()
        );
    }
}
