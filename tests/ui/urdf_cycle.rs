// Links "a" and "b" are each other's child.
trajgen::robot!(pub struct Loop from "../../../../tests/ui/robots/cycle.urdf");

fn main() {}
