// Derivatives are generated up to order 3.
trajgen::robot!(pub struct Arm from "robots/good_3r.toml", max_order = 4);

fn main() {}
