// The task is "position" or "pose".
trajgen::robot!(pub struct Arm from "robots/good_3r.toml", task = "orientation");

fn main() {}
