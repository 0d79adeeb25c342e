// `tool` is not an option (`tip` is).
trajgen::robot!(pub struct Arm from "robots/good_chain.urdf", tool = "tool");

fn main() {}
