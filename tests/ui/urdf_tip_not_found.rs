// The URDF has no link "flange"; the error points at the tip literal.
trajgen::robot!(pub struct Arm from "robots/good_chain.urdf", tip = "flange");

fn main() {}
