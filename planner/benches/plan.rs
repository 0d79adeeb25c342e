//! End to end: `trajgen::plan` on the bundled jobs and the 200-waypoint Scorbot circle
//! (`benches/jobs/scorbot-circle-200.toml`, written by `make_circle.py`), split into
//!
//! * `plan/JOB`: the whole call — planning, sampling on the job's grid (plus the extra rows of
//!   the verdict), and the independent check (what `compute_ms` of `trajtui plan` reports);
//! * `sample/JOB`: sampling the planned motion on the job's grid alone
//!   (`trajectory::sample`: q, q̇, q̈, q⃛ and the task position, on every core);
//! * `check/JOB`: the independent checker over those samples alone (one thread).
//!
//! Planning alone is `plan` less the other two (roughly: `plan` samples a few more rows).

use std::path::{Path, PathBuf};

use criterion::{Criterion, criterion_group, criterion_main};
use trajgen::check::{CheckOptions, check};
use trajgen::io::csv::SampleTable;
use trajgen::io::job::Job;
use trajgen::plan::{PlanOptions, check_limits, plan};
use trajgen::trajectory::sample;

fn jobs() -> Vec<(String, PathBuf)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out: Vec<(String, PathBuf)> = [
        "multi-waypoint",
        "pick-and-place",
        "scorbot-joint-ptp",
        "straight-line",
        "ur5-joint-ptp",
        "scorbot-helix",
        "scorbot-line-pcm",
        "xy-stage-spiral",
        "ur5-pose-line",
    ]
    .iter()
    .map(|n| (n.to_string(), root.join(format!("../robots/jobs/{n}.toml"))))
    .collect();
    out.push((
        "scorbot-circle-200".to_string(),
        root.join("benches/jobs/scorbot-circle-200.toml"),
    ));
    out
}

fn end_to_end(c: &mut Criterion) {
    for (name, path) in jobs() {
        let (job, robot) = match Job::load(&path) {
            Ok(x) => x,
            Err(e) => panic!("{e}"),
        };
        let options = PlanOptions::default();
        let planned = match plan(&job, &robot, &options) {
            Ok(p) => p,
            Err(e) => panic!("{name}: {e}"),
        };
        assert!(planned.report.feasible, "{name}: {}", planned.report);
        let mut group = c.benchmark_group(name.as_str());
        group.sample_size(if name.contains("circle") { 10 } else { 20 });
        group.bench_function("plan", |b| {
            b.iter(|| match plan(&job, &robot, &options) {
                Ok(p) => std::hint::black_box(p.duration),
                Err(e) => panic!("{e}"),
            })
        });
        group.bench_function("sample", |b| {
            b.iter(|| match sample(&planned.motion, &robot, job.sample_rate) {
                Ok(s) => std::hint::black_box(s.len()),
                Err(e) => panic!("{e}"),
            })
        });
        let samples = match sample(&planned.motion, &robot, job.sample_rate) {
            Ok(s) => s,
            Err(e) => panic!("{e}"),
        };
        let table = SampleTable::from_samples(&samples);
        let limits = check_limits(&job, &robot);
        group.bench_function("check", |b| {
            b.iter(|| {
                std::hint::black_box(check(&table, &robot, &limits, &CheckOptions::default()))
            })
        });
        group.finish();
    }
}

criterion_group!(benches, end_to_end);
criterion_main!(benches);
