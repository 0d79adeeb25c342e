//! The interactive session: state ([`session`], [`state`] for the jog view), updates from key
//! events ([`input`], [`update`]), and the view ([`screen`], [`view`], [`plot`]), driven by
//! terminal events; plans run on a [`worker`] thread; [`names`] shortens joint names for
//! columns.
//!
//! `trajtui ROBOT_OR_JOB` opens a job file, a robot file's `default_job`, or a small job
//! generated for the robot. When standard output is not a terminal (CI, pipes) the session
//! prints its information once as text (the robot, the tool at home, the plan's summary and
//! verdict) and ends.

pub mod document;
pub mod history;
pub mod input;
pub mod names;
pub mod plot;
pub mod repair;
pub mod screen;
pub mod session;
pub mod state;
pub mod summary;
pub mod target;
pub mod teach;
pub mod update;
pub mod view;
pub mod worker;

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use trajgen::io::job::{Job, Space, Target};
use trajgen::plan::{PlanOptions, plan};
use trajgen::{Kinematics, RuntimeRobot};

use crate::cli::RobotArgs;
use crate::error::{Failure, written};
use crate::eval::Evaluation;
use crate::robot;
use document::JobDocument;
use session::Session;
use state::{JointInfo, State};
use worker::Worker;

/// Derivative order the session needs (the Jacobian).
const ORDER: usize = 1;

/// How often the event loop redraws without input (the progress of a running plan), ms.
const TICK_MS: u64 = 50;

/// How often the event loop looks for a plan's outcome while one runs, ms (it redraws only
/// when one arrives, on input, or every [`TICK_MS`]): a plan is on screen within this of its
/// end.
const BUSY_TICK_MS: u64 = 1;

/// The job file a robot file names as its `default_job`, resolved against the robot file.
fn default_job(robot_file: &Path, robot: &RuntimeRobot) -> Option<PathBuf> {
    let job = robot.description().default_job.as_ref()?;
    let folder = robot_file.parent().unwrap_or(Path::new("."));
    Some(folder.join(job))
}

/// The session on `path` (a robot or a job file) for `robot` read from `robot_file`. A job
/// file that reads as text but not as a valid job opens to be fixed ([`repair`]): its lines,
/// its error in the notes overlay.
pub fn open_session(
    target: Option<&Path>,
    robot_file: &Path,
    robot: &RuntimeRobot,
) -> Result<Session, Failure> {
    let job = target
        .map(Path::to_path_buf)
        .or_else(|| default_job(robot_file, robot));
    let mut broken = None;
    let document = match &job {
        Some(job) => match JobDocument::open(job, robot) {
            Ok(doc) => doc,
            Err(e) => match repair::Repair::diagnose(job, robot) {
                // A stand-in while the file is fixed (never shown, planned or saved).
                Some(fix) => {
                    broken = Some(fix);
                    JobDocument::generated(robot_file, robot).map_err(|_| Failure::File(e))?
                }
                None => return Err(Failure::File(e)),
            },
        },
        None => JobDocument::generated(robot_file, robot).map_err(Failure::File)?,
    };
    let joints = robot::joints(robot).iter().map(JointInfo::from).collect();
    let mut jog = State::new(
        robot.name().to_string(),
        robot_file.display().to_string(),
        joints,
        None,
    );
    if let Some(start) = start_configuration(document.job(), robot) {
        jog.home.clone_from(&start);
        jog.q = start;
    }
    let mut session = Session::new(
        robot.name().to_string(),
        robot_file.to_path_buf(),
        document,
        jog,
    );
    if job.is_none() {
        session.say(
            "a job generated for this robot (it names no default_job): s saves it",
            false,
        );
    }
    if let Some((fix, line)) = broken {
        session.say(
            "the job file has errors: fix its lines here (n: the error, s saves)",
            true,
        );
        session.fix(fix, line);
    }
    Ok(session)
}

/// What `trajtui PATH` opens (a robot or job file, see [`target::resolve`]): the session and
/// the robot it works on.
///
/// # Errors
/// An unreadable or invalid robot or job file, with its file, line and key.
pub fn open(path: &Path, args: &RobotArgs) -> Result<(Session, RuntimeRobot), Failure> {
    let target = target::resolve(path)?;
    let args = RobotArgs {
        tip: args.tip.clone().or(target.tip.clone()),
        task: args.task,
    };
    let robot = robot::load(&target.robot, &args)?;
    let session = open_session(target.job.as_deref(), &target.robot, &robot)?;
    Ok((session, robot))
}

/// Where the job's motion starts, for the jog view: the job's `start_joints`, the first
/// waypoint of a joint-space job, or the robot file's `home` (each used only with one value per
/// joint); `None` when none of them is given.
pub fn start_configuration(job: &Job, robot: &RuntimeRobot) -> Option<Vec<f64>> {
    let n = robot.dof();
    let first_joints = || match job.waypoints.first().map(|w| &w.target) {
        Some(Target::Joints(q)) if job.space == Space::Joint => Some(q.clone()),
        _ => None,
    };
    job.start_joints
        .clone()
        .or_else(first_joints)
        .or_else(|| robot.home().map(<[f64]>::to_vec))
        .filter(|q| q.len() == n && q.iter().all(|v| v.is_finite()))
}

/// Run the session on a robot or job file. Without a terminal: the summary once, and the exit
/// code of `trajtui plan` (a failed or infeasible plan is a [`Failure::File`], exit 1).
pub fn run(path: &Path, args: &RobotArgs) -> Result<(), Failure> {
    let (session, robot) = open(path, args)?;
    let stdout = std::io::stdout();
    if let Some(fix) = session.repair.as_ref().filter(|_| !stdout.is_terminal()) {
        // Without a terminal there is no fixing: the error, as before.
        return Err(Failure::File(fix.error.clone()));
    }
    if stdout.is_terminal() {
        interactive(robot, session)
    } else {
        let (text, verdict) = headless(&session, &robot);
        let mut out = stdout.lock();
        written(out.write_all(text.as_bytes()).and_then(|()| out.flush()))?;
        verdict.map_err(Failure::File)
    }
}

/// The screen's information as text: the robot and the tool at the jog view's joints (the
/// job's start), then the job and its plan's summary and verdict; and the verdict: `Err` with
/// the reason when the plan failed or is infeasible.
pub fn headless(session: &Session, robot: &RuntimeRobot) -> (String, Result<(), String>) {
    let evaluation = Evaluation::new(robot, &session.jog.q, ORDER);
    let mut text = summary::summary(&session.jog, &evaluation);
    let job = session.document.job();
    let file = session.document.path().map_or_else(
        || "(generated, not saved)".to_string(),
        |p| p.display().to_string(),
    );
    text += &format!(
        "\njob {file}: planner {}, {} waypoints\n",
        job.planner.as_str(),
        job.waypoints.len()
    );
    if let Some(m) = &session.message {
        text += &format!("{}\n", m.text);
    }
    let file = session
        .document
        .path()
        .map_or_else(|| "the job".to_string(), |p| p.display().to_string());
    let verdict;
    match plan(job, robot, &PlanOptions::default()) {
        Ok(p) => {
            verdict = if p.report.feasible {
                Ok(())
            } else {
                Err(format!("{file}: the trajectory is {}", p.report))
            };
            text += &format!(
                "plan: {}, duration {:.6} s, {} samples, {}\n",
                p.planner.as_str(),
                p.duration,
                p.sample_count,
                if p.report.feasible {
                    "feasible".to_string()
                } else {
                    p.report.to_string()
                }
            );
            if let Some(pcm) = &p.pcm {
                text += &format!(
                    "acceleration-limited estimate {:.6} s\n",
                    pcm.acceleration_limited.duration
                );
            }
            for n in &p.notes {
                text += &format!("note: {n}\n");
            }
        }
        Err(e) => {
            text += &format!("plan failed: {e}\n");
            verdict = Err(e.to_string());
        }
    }
    (text, verdict)
}

/// The terminal session; the terminal is restored however it ends (ratatui's panic hook
/// restores it on a panic; Ctrl-C arrives as a key in raw mode; SIGTERM and SIGHUP end the
/// loop as `q` does, within a tick).
fn interactive(robot: RuntimeRobot, session: Session) -> Result<(), Failure> {
    let robot = Arc::new(robot);
    let stop = Arc::new(std::sync::atomic::AtomicBool::new(false));
    #[cfg(unix)]
    for signal in [signal_hook::consts::SIGTERM, signal_hook::consts::SIGHUP] {
        signal_hook::flag::register(signal, Arc::clone(&stop))
            .map_err(|e| Failure::File(format!("cannot watch for termination signals: {e}")))?;
    }
    let mut terminal = ratatui::try_init()
        .map_err(|e| Failure::File(format!("cannot start the terminal session: {e}")))?;
    let result = event_loop(&mut terminal, &robot, session, &stop);
    ratatui::restore();
    result.map_err(|e| Failure::File(format!("terminal session failed: {e}")))
}

fn event_loop(
    terminal: &mut ratatui::DefaultTerminal,
    robot: &Arc<RuntimeRobot>,
    mut session: Session,
    stop: &std::sync::atomic::AtomicBool,
) -> std::io::Result<()> {
    let mut worker = Worker::spawn(robot.clone());
    let mut evaluation = Evaluation::new(robot.as_ref(), &session.jog.q, ORDER);
    let mut latest = 0;
    let mut drawn: Option<std::time::Instant> = None;
    let mut changed = true;
    loop {
        if stop.load(std::sync::atomic::Ordering::Relaxed) {
            return Ok(());
        }
        if session.replan {
            session.replan = false;
            latest = worker.submit(session.document.job().clone());
        }
        // Busy is read before the poll: a plan that ends between the two is taken at the next
        // look, 1 ms later, not after an idle tick.
        let busy = worker.busy();
        if let Some(outcome) = worker.poll()
            && outcome.generation == latest
        {
            session.deliver(outcome.result);
            changed = true;
        }
        session.progress = if busy { worker.progress() } else { None };
        let due = drawn.is_none_or(|t| t.elapsed() >= Duration::from_millis(TICK_MS));
        if changed || due {
            terminal.draw(|frame| screen::draw(frame, &session, robot, &evaluation))?;
            drawn = Some(std::time::Instant::now());
            changed = false;
        }
        let wait = if busy { BUSY_TICK_MS } else { TICK_MS };
        if !crossterm::event::poll(Duration::from_millis(wait))? {
            continue;
        }
        changed = true;
        let event = crossterm::event::read()?;
        let before = session.jog.q.clone();
        input::handle_event(&mut session, &event, robot);
        if session.quit {
            return Ok(());
        }
        if session.jog.q != before {
            evaluation = Evaluation::new(robot.as_ref(), &session.jog.q, ORDER);
        }
    }
}
