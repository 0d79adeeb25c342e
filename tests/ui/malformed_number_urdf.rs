// `xyz="0 0 abc"` in a URDF origin.
trajgen::robot!(pub struct BadNumber from "robots/malformed_number.urdf");

fn main() {}
