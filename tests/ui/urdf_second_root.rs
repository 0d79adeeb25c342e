// Link "floating" is attached to nothing.
trajgen::robot!(pub struct TwoTrees from "robots/second_root.urdf");

fn main() {}
