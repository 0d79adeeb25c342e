// Joint 2 of the DH table is of type "revolut".
trajgen::robot!(pub struct Typo from "robots/unknown_joint_type.toml");

fn main() {}
