//! What a re-plan costs the interactive session, for `robots/jobs/multi-waypoint.toml`
//! (goal: under 5 ms for the whole of it):
//!
//! * `replan/multi-waypoint`: `trajgen::plan::plan`, `PlanView::from_plan` (decimated to the
//!   default 1200 points) and rendering the plots — the four profile charts, the path canvas,
//!   the margins and the status line ([`render_dashboard`]) — into a 120×40 `TestBackend`;
//! * `replan/multi-waypoint-motion`: what the session shows first after an edit, the motion
//!   before its verdict: `plan` up to its [`Preview`] (the plan is cancelled as the preview
//!   arrives, before the verification), `PlanView::from_preview` and the same plots (the
//!   verdict and the margins follow when the check ends: `replan/multi-waypoint`);
//! * `replan/multi-waypoint-preview`: the same with the job planned at the worker's preview
//!   rate of 250 Hz (`WorkerOptions::preview_rate`; the verdict still rests on at least 1000
//!   rows and four per phase);
//! * `plan/multi-waypoint`: `plan` alone, at the job's 2 kHz;
//! * `view/multi-waypoint`: `PlanView::from_plan` alone;
//! * `render/plots`: the rendering alone (`render/plots-300`: of a view of 300 points, to see
//!   what the decimation costs).

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use criterion::{Criterion, criterion_group, criterion_main};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use trajgen::io::job::Job;
use trajgen::plan::{PlanOptions, Preview, plan};
use trajtui::app::plot::render_dashboard;
use trajtui::app::worker::{DEFAULT_POINTS, PlanView, preview_rate};

fn terminal() -> Terminal<TestBackend> {
    match Terminal::new(TestBackend::new(120, 40)) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    }
}

fn draw(terminal: &mut Terminal<TestBackend>, view: &PlanView) {
    let cursor = Some(0.4 * view.duration);
    if let Err(e) = terminal.draw(|frame| {
        let area = frame.area();
        render_dashboard(view, cursor, None, None, area, frame.buffer_mut());
    }) {
        panic!("{e}");
    }
}

fn replan(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/jobs/multi-waypoint.toml");
    let (job, robot) = match Job::load(&path) {
        Ok(x) => x,
        Err(e) => panic!("{e}"),
    };
    let options = PlanOptions::default();
    let planned = match plan(&job, &robot, &options) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    };
    let view = PlanView::from_plan(&planned, &job, &robot, DEFAULT_POINTS);
    let mut term = terminal();
    let mut group = c.benchmark_group("replan");
    group.bench_function("multi-waypoint", |b| {
        b.iter(|| {
            let planned = match plan(&job, &robot, &options) {
                Ok(p) => p,
                Err(e) => panic!("{e}"),
            };
            let view = PlanView::from_plan(&planned, &job, &robot, DEFAULT_POINTS);
            draw(&mut term, &view);
            std::hint::black_box(view.duration)
        })
    });
    // What the session shows first: the motion before its verdict (the planner's preview,
    // taken here by cancelling the plan as soon as it arrives).
    group.bench_function("multi-waypoint-motion", |b| {
        b.iter(|| {
            let slot: Arc<Mutex<Option<Preview>>> = Arc::default();
            let cancel = Arc::new(AtomicBool::new(false));
            let (sink, stop) = (slot.clone(), cancel.clone());
            let options = PlanOptions {
                cancel: Some(cancel),
                preview: Some(Arc::new(move |p: Preview| {
                    if let Ok(mut s) = sink.lock() {
                        *s = Some(p);
                    }
                    stop.store(true, Ordering::Relaxed);
                })),
                preview_points: DEFAULT_POINTS,
                ..PlanOptions::default()
            };
            let _cancelled = plan(&job, &robot, &options);
            let Some(p) = slot.lock().ok().and_then(|mut s| s.take()) else {
                panic!("no preview");
            };
            let view = PlanView::from_preview(&p, &job, &robot);
            draw(&mut term, &view);
            std::hint::black_box(view.duration)
        })
    });
    let mut preview = job.clone();
    preview.sample_rate = preview_rate(&job, &robot, 250.0);
    group.bench_function("multi-waypoint-preview", |b| {
        b.iter(|| {
            let planned = match plan(&preview, &robot, &options) {
                Ok(p) => p,
                Err(e) => panic!("{e}"),
            };
            assert!(planned.report.feasible);
            let view = PlanView::from_plan(&planned, &preview, &robot, DEFAULT_POINTS);
            draw(&mut term, &view);
            std::hint::black_box(view.duration)
        })
    });
    group.finish();
    let mut group = c.benchmark_group("plan");
    group.bench_function("multi-waypoint", |b| {
        b.iter(|| match plan(&job, &robot, &options) {
            Ok(p) => std::hint::black_box(p.duration),
            Err(e) => panic!("{e}"),
        })
    });
    group.finish();
    let mut group = c.benchmark_group("view");
    group.bench_function("multi-waypoint", |b| {
        b.iter(|| {
            let v = PlanView::from_plan(&planned, &job, &robot, DEFAULT_POINTS);
            std::hint::black_box(v.series.len())
        })
    });
    group.finish();
    let mut group = c.benchmark_group("render");
    group.bench_function("plots", |b| b.iter(|| draw(&mut term, &view)));
    let coarse = PlanView::from_plan(&planned, &job, &robot, 300);
    group.bench_function("plots-300", |b| b.iter(|| draw(&mut term, &coarse)));
    group.finish();
}

criterion_group!(benches, replan);
criterion_main!(benches);
