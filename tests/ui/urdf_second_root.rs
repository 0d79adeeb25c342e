// Link "floating" is attached to nothing.
trajgen::robot!(pub struct TwoTrees from "../../../../tests/ui/robots/second_root.urdf");

fn main() {}
