//! The durations README.md states for the example jobs, pinned to 1 ms.
//!
//! Each test plans a job of `robots/jobs/` as `trajtui plan` does and compares its duration with
//! the figure the README gives right after the job's name (as in "`robots/jobs/x.toml`
//! (Table 6.4, Scorbot): 5.767 s"), read from the README itself, so the two cannot drift apart:
//! a change that makes a job slower (or faster) fails here until the README says so. A figure
//! the README no longer gives fails too.

use std::error::Error;
use std::path::{Path, PathBuf};

use trajgen::io::job::Job;
use trajgen::plan::{PlanOptions, plan};

/// How far a planned duration may be from the README's figure, s.
const TOLERANCE: f64 = 1e-3;

/// Characters after a job's name within which its figure must follow.
const WINDOW: usize = 80;

fn repository() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The first `<digits>.<digits> s` in `text` (a number followed by the unit `s` as a word).
fn first_seconds(text: &str) -> Option<f64> {
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        if !bytes[i].is_ascii_digit() {
            i += 1;
            continue;
        }
        let start = i;
        while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.') {
            i += 1;
        }
        // Part of a word or a longer token (`x1.5`, `v1.2.3`): not a figure.
        if start > 0 && (bytes[start - 1].is_ascii_alphanumeric() || bytes[start - 1] == b'.') {
            continue;
        }
        let number = &text[start..i];
        let unit = text[i..].strip_prefix(" s");
        let word_ends = unit.is_some_and(|rest| {
            rest.chars()
                .next()
                .is_none_or(|c| !c.is_alphanumeric() && c != '_')
        });
        if word_ends
            && number.contains('.')
            && let Ok(value) = number.trim_end_matches('.').parse()
        {
            return Some(value);
        }
    }
    None
}

/// The duration README.md gives for `job` (a path such as `robots/jobs/straight-line.toml`):
/// the first `N.NNN s` within [`WINDOW`] characters after each mention of `` `job` ``, line
/// breaks read as spaces. Mentions without a figure are skipped; several figures must agree.
fn readme_figure(readme: &str, job: &str) -> Result<f64, String> {
    let text = readme.split_whitespace().collect::<Vec<_>>().join(" ");
    let mention = format!("`{job}`");
    let mut figures = Vec::new();
    for (at, _) in text.match_indices(&mention) {
        let after = &text[at + mention.len()..];
        let end = after
            .char_indices()
            .nth(WINDOW)
            .map_or(after.len(), |(i, _)| i);
        if let Some(value) = first_seconds(&after[..end]) {
            figures.push(value);
        }
    }
    match figures.as_slice() {
        [] => Err(format!(
            "README.md gives no duration for {mention} (expected \"{mention} ...: N.NNN s\" \
             within {WINDOW} characters of the name)"
        )),
        [first, rest @ ..] if rest.iter().all(|v| v == first) => Ok(*first),
        _ => Err(format!(
            "README.md gives different durations for {mention}: {figures:?}"
        )),
    }
}

/// Plan `robots/jobs/<name>` and compare its duration with the README's figure.
fn pinned(name: &str) -> Result<(), Box<dyn Error>> {
    let job_key = format!("robots/jobs/{name}");
    let readme = std::fs::read_to_string(repository().join("README.md"))?;
    let figure = readme_figure(&readme, &job_key)?;
    let (job, robot) = Job::load(&repository().join(&job_key))?;
    let planned = plan(&job, &robot, &PlanOptions::default())?;
    assert!(
        planned.report.feasible,
        "{job_key}: infeasible: {}",
        planned.report
    );
    let off = planned.duration - figure;
    assert!(
        off.abs() <= TOLERANCE,
        "{job_key}: planned {:.6} s, README.md says {figure} s ({off:+.6} s; the pin is \
         {TOLERANCE} s): if the change is an improvement, update the README's figure",
        planned.duration
    );
    Ok(())
}

#[test]
fn pick_and_place_takes_what_the_readme_says() -> Result<(), Box<dyn Error>> {
    pinned("pick-and-place.toml")
}

#[test]
fn multi_waypoint_takes_what_the_readme_says() -> Result<(), Box<dyn Error>> {
    pinned("multi-waypoint.toml")
}

#[test]
fn straight_line_takes_what_the_readme_says() -> Result<(), Box<dyn Error>> {
    pinned("straight-line.toml")
}

#[test]
fn readme_figures_are_read_after_the_job_name() {
    let readme = "see `robots/jobs/a.toml` (Table 6.4, Scorbot):\n  5.767 s (thesis 5.8 s); \
                  `robots/jobs/b.toml` is the line (6.2): 1.5902 s.\n`robots/jobs/a.toml` again";
    assert_eq!(readme_figure(readme, "robots/jobs/a.toml"), Ok(5.767));
    assert_eq!(readme_figure(readme, "robots/jobs/b.toml"), Ok(1.5902));
    assert!(readme_figure(readme, "robots/jobs/c.toml").is_err());
    let disagree = "`robots/jobs/a.toml`: 1.5 s, and `robots/jobs/a.toml`: 1.6 s";
    assert!(readme_figure(disagree, "robots/jobs/a.toml").is_err());
    assert_eq!(first_seconds("6.2 samples, 12 s, 3.25 s"), Some(3.25));
    assert_eq!(first_seconds("x1.5 s"), None);
}
