// The robot file does not exist.
trajgen::robot!(pub struct Ghost from "robots/does_not_exist.toml");

fn main() {}
