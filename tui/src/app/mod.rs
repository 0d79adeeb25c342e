//! The interactive session: state, pure updates, and the view, driven by terminal events.
//!
//! When standard output is not a terminal (CI, pipes) the session prints its first screen as
//! text once and ends.

pub mod document;
pub mod history;
pub mod state;
pub mod summary;
pub mod target;
pub mod update;
pub mod view;

use std::io::{IsTerminal, Write};
use std::path::Path;

use trajgen::{Kinematics, RuntimeRobot};

use crate::cli::RobotArgs;
use crate::error::{Failure, written};
use crate::eval::Evaluation;
use crate::robot;
use state::{JointInfo, State};

/// Derivative order the session needs (the Jacobian).
const ORDER: usize = 1;

/// Run the session on a robot or job file.
pub fn run(path: &Path, args: &RobotArgs) -> Result<(), Failure> {
    let target = target::resolve(path)?;
    let args = RobotArgs {
        tip: args.tip.clone().or(target.tip.clone()),
        task: args.task,
    };
    let robot = robot::load(&target.robot, &args)?;
    let notice = target.notice.or_else(|| {
        robot
            .description()
            .default_job
            .as_ref()
            .map(|job| format!("default job {job}: {}", target::JOB_NOTICE))
    });
    let joints = robot::joints(&robot).iter().map(JointInfo::from).collect();
    let state = State::new(
        robot.name().to_string(),
        target.robot.display().to_string(),
        joints,
        notice,
    );
    let stdout = std::io::stdout();
    if stdout.is_terminal() {
        interactive(&robot, state)
    } else {
        let evaluation = Evaluation::new(&robot, &state.q, ORDER);
        let mut out = stdout.lock();
        let text = summary::summary(&state, &evaluation);
        written(out.write_all(text.as_bytes()).and_then(|()| out.flush()))
    }
}

/// The terminal session; the terminal is restored however it ends.
fn interactive(robot: &RuntimeRobot, state: State) -> Result<(), Failure> {
    let mut terminal = ratatui::try_init()
        .map_err(|e| Failure::File(format!("cannot start the terminal session: {e}")))?;
    let result = event_loop(&mut terminal, robot, state);
    ratatui::restore();
    result.map_err(|e| Failure::File(format!("terminal session failed: {e}")))
}

fn event_loop(
    terminal: &mut ratatui::DefaultTerminal,
    robot: &RuntimeRobot,
    mut state: State,
) -> std::io::Result<()> {
    let mut evaluation = Evaluation::new(robot, &state.q, ORDER);
    loop {
        terminal.draw(|frame| view::draw(frame, &state, &evaluation))?;
        let Some(action) = update::action_for(&crossterm::event::read()?) else {
            continue;
        };
        let before = state.q.clone();
        state = update::update(state, action);
        if state.quit {
            return Ok(());
        }
        if state.q != before {
            evaluation = Evaluation::new(robot, &state.q, ORDER);
        }
    }
}
