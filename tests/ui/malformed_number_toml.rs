// `d = 0.3.5` in a DH table.
trajgen::robot!(pub struct BadNumber from "robots/malformed_number.toml");

fn main() {}
