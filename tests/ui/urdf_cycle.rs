// Links "a" and "b" are each other's child.
trajgen::robot!(pub struct Loop from "robots/cycle.urdf");

fn main() {}
