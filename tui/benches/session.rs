//! The interactive session's own costs:
//!
//! * `frame/ROBOT`: one whole frame (`screen::draw`: the panel table, the plot, the margins, the
//!   status and key lines) into a 120×40 `TestBackend`, the plan delivered (goal: under 5 ms);
//! * `startup/FILE`: what `trajtui FILE` does before its first frame — resolve the file, read the
//!   robot, open the job (read, parse, validate) or generate one, and draw that first frame
//!   (the first plan then runs on the worker; goal: under 200 ms for every bundled robot and job).

use std::path::{Path, PathBuf};

use criterion::{Criterion, criterion_group, criterion_main};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use trajgen::plan::{PlanOptions, plan};
use trajtui::app::screen;
use trajtui::app::session::Session;
use trajtui::app::worker::{DEFAULT_POINTS, PlanView};
use trajtui::cli::RobotArgs;
use trajtui::eval::Evaluation;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

/// What `trajtui FILE` builds before its first frame.
fn start(file: &Path) -> (Session, trajgen::RuntimeRobot) {
    match trajtui::app::open(file, &RobotArgs::default()) {
        Ok(x) => x,
        Err(e) => panic!("{e}"),
    }
}

fn draw(terminal: &mut Terminal<TestBackend>, s: &Session, robot: &trajgen::RuntimeRobot) {
    let evaluation = Evaluation::new(robot, &s.jog.q, 1);
    if let Err(e) = terminal.draw(|f| screen::draw(f, s, robot, &evaluation)) {
        panic!("{e}");
    }
}

fn terminal() -> Terminal<TestBackend> {
    match Terminal::new(TestBackend::new(120, 40)) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    }
}

fn session(c: &mut Criterion) {
    let mut group = c.benchmark_group("frame");
    for name in ["scorbot.toml", "xy-stage.toml", "ur5.toml"] {
        let (mut s, robot) = start(&root().join(name));
        let job = s.document.job().clone();
        let planned = match plan(&job, &robot, &PlanOptions::default()) {
            Ok(p) => p,
            Err(e) => panic!("{name}: {e}"),
        };
        s.view = Some(PlanView::from_plan(&planned, &job, &robot, DEFAULT_POINTS));
        s.cursor = 0.4 * planned.duration;
        let mut term = terminal();
        group.bench_function(name, |b| b.iter(|| draw(&mut term, &s, &robot)));
    }
    group.finish();
    let mut group = c.benchmark_group("startup");
    group.sample_size(20);
    let files = [
        "scorbot.toml",
        "scorbot.urdf",
        "xy-stage.toml",
        "ur5.toml",
        "ur5.urdf",
        "planar2r.toml",
        "iiwa7.toml",
        "jobs/pick-and-place.toml",
        "jobs/multi-waypoint.toml",
        "jobs/scorbot-helix.toml",
        "jobs/ur5-joint-ptp.toml",
        "jobs/ur5-pose-line.toml",
        "jobs/xy-stage-spiral.toml",
    ];
    for name in files {
        let file = root().join(name);
        let mut term = terminal();
        group.bench_function(name, |b| {
            b.iter(|| {
                let (s, robot) = start(&file);
                draw(&mut term, &s, &robot);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, session);
criterion_main!(benches);
