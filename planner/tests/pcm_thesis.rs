//! `[pcm] method = "thesis"` (issue 17, item 2): the thesis's GA + Nelder–Mead on its own
//! cases, against the thesis's figures (Sec. 6.3 case 2, the helix: 7.816 s; Sec. 6.4
//! experiment 3, the spiral: 2.386 s). Every motion is judged by the planner's independent
//! check at the job's rate (`report.feasible`), rest ends included; the jerk at `t = 0` and
//! `t = T` is read off the law.

use std::path::{Path, PathBuf};

use trajgen::RuntimeRobot;
use trajgen::io::job::{Job, JobErrorKind, PcmMethod};
use trajgen::plan::{Motion, PcmLaw, PlanOptions, plan};
use trajgen::trajectory::TimeLaw;

type TestResult = Result<(), Box<dyn std::error::Error>>;

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

/// A bundled job with `method = "thesis"`.
fn bundled(name: &str) -> Result<(Job, RuntimeRobot), Box<dyn std::error::Error>> {
    let (mut job, robot) = Job::load(&robots().join(format!("jobs/{name}.toml")))?;
    job.pcm.method = PcmMethod::Thesis;
    Ok((job, robot))
}

/// Plan `job` and require a feasible motion made by the thesis method whose path jerk at both
/// rest ends is finite and positive (the jerk-limited start and stop); its duration.
fn thesis_duration(name: &str, job: &Job, robot: &RuntimeRobot) -> Result<f64, String> {
    let p = plan(job, robot, &PlanOptions::default()).map_err(|e| format!("{name}: {e}"))?;
    if !p.report.feasible {
        return Err(format!("{name}: {}", p.report));
    }
    let pcm = p.pcm.as_ref().ok_or("no pcm report")?;
    if pcm.method != "thesis" {
        return Err(format!("{name}: made by {} ({:?})", pcm.method, p.notes));
    }
    let summary = pcm.thesis.as_ref().ok_or("no thesis summary")?;
    // Never faster than the acceleration-limited estimate on the same knots.
    if p.duration < pcm.refined_duration {
        return Err(format!(
            "{name}: {} s below the acceleration-limited {} s",
            p.duration, pcm.refined_duration
        ));
    }
    let Motion::Pcm(trajectory) = &p.motion else {
        return Err(format!("{name}: not a path-constrained motion"));
    };
    let law = trajectory.motion().law();
    if !matches!(law, PcmLaw::Knots(_)) {
        return Err(format!("{name}: not the law through knots"));
    }
    let d = law.duration();
    for t in [1e-9 * d, d * (1.0 - 1e-9)] {
        let at = law.at(t);
        if !(at.sddd.is_finite() && at.sddd > 0.0 && at.sd < 1e-3) {
            return Err(format!("{name}: at the rest end t = {t}: {at:?}"));
        }
    }
    eprintln!(
        "{name}: {:.6} s ({} spline points, {} switching; {} generations, {} evaluations, \
         GA {:.6} s, {} margin programs)",
        p.duration,
        summary.knots.len(),
        summary.switching_points,
        summary.generations,
        summary.evaluations,
        summary.genetic_duration.unwrap_or(f64::NAN),
        summary.margin_programs
    );
    Ok(p.duration)
}

/// The thesis's figures beaten on its helix and spiral (Sec. 6.3 case 2: 7.816 s; Sec. 6.4
/// experiment 3: 2.386 s), the check passed, the jerk bounded at the rest ends.
#[test]
fn the_thesis_method_beats_the_thesis_figures() -> TestResult {
    for (name, figure) in [("scorbot-helix", 7.816), ("xy-stage-spiral", 2.386)] {
        let (job, robot) = bundled(name)?;
        let d = thesis_duration(name, &job, &robot)?;
        assert!(d < figure, "{name}: {d} s, the thesis {figure} s");
    }
    Ok(())
}

/// The same job and seed give the same motion bit for bit; another seed another search.
#[test]
fn the_search_is_seeded_by_the_job() -> TestResult {
    let (mut job, robot) = bundled("scorbot-helix")?;
    job.pcm.thesis.population = 20;
    job.pcm.thesis.generations = 6;
    let keep = PlanOptions {
        keep_samples: usize::MAX,
        ..PlanOptions::default()
    };
    let (a, b) = (plan(&job, &robot, &keep)?, plan(&job, &robot, &keep)?);
    let (sa, sb) = (
        a.samples().ok_or("no samples")?,
        b.samples().ok_or("no samples")?,
    );
    assert_eq!(a.duration.to_bits(), b.duration.to_bits());
    assert_eq!(sa.len(), sb.len());
    for k in 0..sa.len() {
        assert!(
            sa.q(k)
                .iter()
                .zip(sb.q(k))
                .all(|(x, y)| x.to_bits() == y.to_bits()),
            "sample {k} differs"
        );
    }
    let evaluations = |p: &trajgen::plan::Plan<'_, RuntimeRobot>| {
        p.pcm
            .as_ref()
            .and_then(|r| r.thesis.as_ref())
            .map(|t| (t.evaluations, t.duration.to_bits()))
    };
    assert_eq!(evaluations(&a), evaluations(&b));
    job.seed = 1;
    let c = plan(&job, &robot, &keep)?;
    assert!(c.report.feasible);
    assert_ne!(
        evaluations(&a),
        evaluations(&c),
        "seed 1 searched as seed 0"
    );
    Ok(())
}

/// Each thesis key checked and named; refused under another method.
#[test]
fn bad_thesis_keys_are_refused_at_their_key() -> TestResult {
    let dir = tempfile::tempdir()?;
    let robot_file = robots()
        .join("xy-stage.toml")
        .display()
        .to_string()
        .replace('\\', "/");
    let cases = [
        (
            "method = \"thesis\"\npopulation = 2",
            "pcm.population",
            JobErrorKind::Value,
        ),
        (
            "method = \"thesis\"\ncrossover = 1.5",
            "pcm.crossover",
            JobErrorKind::Value,
        ),
        (
            "method = \"thesis\"\nmutation = -0.1",
            "pcm.mutation",
            JobErrorKind::Value,
        ),
        (
            "method = \"thesis\"\ngenerations = 0",
            "pcm.generations",
            JobErrorKind::Value,
        ),
        (
            "method = \"thesis\"\nstall = 0",
            "pcm.stall",
            JobErrorKind::Value,
        ),
        ("mutation = 0.3", "pcm.mutation", JobErrorKind::Unknown),
        (
            "method = \"optimal\"\npopulation = 50",
            "pcm.population",
            JobErrorKind::Unknown,
        ),
    ];
    for (i, (keys, key, kind)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("bad{i}.toml"));
        std::fs::write(
            &path,
            format!(
                "robot = '{robot_file}'\nplanner = \"pcm\"\n[pcm]\n{keys}\n[path]\n\
                 shape = \"line\"\nstart = [0.0, 0.0, 0.0]\nend = [0.1, 0.0, 0.0]\n"
            ),
        )?;
        let e = Job::load(&path).err().ok_or(format!("accepted: {keys}"))?;
        assert_eq!(e.kind, *kind, "{keys}: {e}");
        assert_eq!(e.key, *key, "{keys}: {e}");
        assert!(e.to_string().contains(&key[4..]), "{e}");
    }
    // The good keys are read.
    let path = dir.path().join("good.toml");
    std::fs::write(
        &path,
        format!(
            "robot = '{robot_file}'\nplanner = \"pcm\"\n[pcm]\nmethod = \"thesis\"\n\
             population = 30\ncrossover = 0.5\nmutation = 0.1\ngenerations = 7\nstall = 3\n\
             [path]\nshape = \"line\"\nstart = [0.0, 0.0, 0.0]\nend = [0.1, 0.0, 0.0]\n"
        ),
    )?;
    let (job, _) = Job::load(&path)?;
    let t = job.pcm.thesis;
    assert_eq!(
        (
            t.population,
            t.crossover,
            t.mutation,
            t.generations,
            t.stall
        ),
        (30, 0.5, 0.1, 7, 3)
    );
    Ok(())
}

/// The search reports each generation with the best time so far, and a cancel set during the
/// genetic algorithm ends the plan there with "cancelled".
#[test]
fn the_search_reports_progress_and_is_cancelled_promptly() -> TestResult {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::{Arc, Mutex};
    use trajgen::plan::{PlanErrorKind, Progress, Stage};
    let (job, robot) = bundled("scorbot-helix")?;
    let seen: Arc<Mutex<Vec<Progress>>> = Arc::default();
    let cancel = Arc::new(AtomicBool::new(false));
    let (flag, log) = (cancel.clone(), seen.clone());
    let options = PlanOptions {
        cancel: Some(cancel),
        progress: Some(Arc::new(move |p: Progress| {
            if let Ok(mut v) = log.lock() {
                v.push(p);
            }
            // Cancel in the third generation.
            if p.stage == Stage::Genetic && p.fraction >= 2.0 / 40.0 {
                flag.store(true, Ordering::Relaxed);
            }
        })),
        ..PlanOptions::default()
    };
    let e = plan(&job, &robot, &options).err().ok_or("not cancelled")?;
    assert_eq!(e.kind, PlanErrorKind::Cancelled, "{e}");
    assert!(e.to_string().contains("cancelled"), "{e}");
    let seen = seen.lock().map_err(|e| e.to_string())?;
    let genetic: Vec<&Progress> = seen.iter().filter(|p| p.stage == Stage::Genetic).collect();
    // Cancelled at the first report after the flag: generation 2, nothing after it.
    assert_eq!(genetic.len(), 3, "{genetic:?}");
    assert!(!seen.iter().any(|p| p.stage == Stage::NelderMead));
    Ok(())
}
