//! Events → new state: pure functions, tested without a terminal.

use crossterm::event::{Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use super::state::{STEPS, State};

/// What the user asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Select the joint above (wrapping around).
    SelectPrevious,
    /// Select the joint below (wrapping around).
    SelectNext,
    /// Move the selected joint down by one step.
    Decrease,
    /// Move the selected joint up by one step.
    Increase,
    /// Use the next smaller step size.
    SmallerStep,
    /// Use the next larger step size.
    LargerStep,
    /// Put every joint back at its start value.
    Reset,
    /// Expand or collapse the key help.
    ToggleHelp,
    /// End the session.
    Quit,
}

/// The action of a terminal event, if it has one (key presses only; releases and repeats of
/// other events are ignored).
pub fn action_for(event: &Event) -> Option<Action> {
    match event {
        Event::Key(key) if key.kind != KeyEventKind::Release => action_for_key(key),
        _ => None,
    }
}

/// The action of a key.
pub fn action_for_key(key: &KeyEvent) -> Option<Action> {
    if key.modifiers.contains(KeyModifiers::CONTROL) {
        return matches!(key.code, KeyCode::Char('c')).then_some(Action::Quit);
    }
    Some(match key.code {
        KeyCode::Up | KeyCode::Char('k') => Action::SelectPrevious,
        KeyCode::Down | KeyCode::Char('j') => Action::SelectNext,
        KeyCode::Left | KeyCode::Char('h') => Action::Decrease,
        KeyCode::Right | KeyCode::Char('l') => Action::Increase,
        KeyCode::Char('[') => Action::SmallerStep,
        KeyCode::Char(']') => Action::LargerStep,
        KeyCode::Char('r') => Action::Reset,
        KeyCode::Char('?') => Action::ToggleHelp,
        KeyCode::Char('q') | KeyCode::Esc => Action::Quit,
        _ => return None,
    })
}

/// The state after `action`.
pub fn update(mut state: State, action: Action) -> State {
    let n = state.joints.len();
    match action {
        Action::SelectPrevious if n > 0 => state.selected = (state.selected + n - 1) % n,
        Action::SelectNext if n > 0 => state.selected = (state.selected + 1) % n,
        Action::Decrease | Action::Increase => {
            let step = if action == Action::Increase {
                state.step_size()
            } else {
                -state.step_size()
            };
            if let (Some(joint), Some(q)) = (
                state.joints.get(state.selected),
                state.q.get_mut(state.selected),
            ) {
                *q = joint.clamp(*q + step);
            }
        }
        Action::SmallerStep => state.step = state.step.saturating_sub(1),
        Action::LargerStep => state.step = (state.step + 1).min(STEPS.len() - 1),
        Action::Reset => state.q.clone_from(&state.home),
        Action::ToggleHelp => state.help = !state.help,
        Action::Quit => state.quit = true,
        Action::SelectPrevious | Action::SelectNext => {}
    }
    state
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::state::{DEFAULT_STEP, JointInfo};
    use crossterm::event::KeyEventState;
    use trajgen::JointLimits;
    use trajgen::kinematics::description::JointKind;

    fn state() -> State {
        let joint = |name: &str, position| JointInfo {
            name: name.into(),
            kind: JointKind::Revolute,
            limits: JointLimits {
                position,
                ..JointLimits::default()
            },
        };
        State::new(
            "test".into(),
            "test.toml".into(),
            vec![
                joint("a", Some([-1.0, 1.0])),
                joint("b", None),
                joint("c", Some([0.0, 0.12])),
            ],
            None,
        )
    }

    fn key(code: KeyCode) -> Event {
        Event::Key(KeyEvent::new(code, KeyModifiers::NONE))
    }

    /// Apply the actions of `keys` in order.
    fn press(mut s: State, keys: &[KeyCode]) -> State {
        for &code in keys {
            if let Some(action) = action_for(&key(code)) {
                s = update(s, action);
            }
        }
        s
    }

    #[test]
    fn up_and_down_select_joints_and_wrap() {
        let s = press(state(), &[KeyCode::Down]);
        assert_eq!(s.selected, 1);
        let s = press(s, &[KeyCode::Down, KeyCode::Down]);
        assert_eq!(s.selected, 0);
        let s = press(s, &[KeyCode::Up]);
        assert_eq!(s.selected, 2);
    }

    #[test]
    fn left_and_right_move_the_selected_joint_by_the_step() {
        let s = press(
            state(),
            &[
                KeyCode::Down,
                KeyCode::Right,
                KeyCode::Right,
                KeyCode::Left,
                KeyCode::Left,
                KeyCode::Left,
            ],
        );
        assert_eq!(s.q[0], 0.0);
        assert!((s.q[1] + 0.05).abs() < 1e-15, "{:?}", s.q);
        assert_eq!(s.q[2], 0.06);
    }

    #[test]
    fn joints_stay_inside_their_position_limits() {
        let s = press(
            state(),
            &[KeyCode::Up, KeyCode::Right, KeyCode::Right, KeyCode::Right],
        );
        assert_eq!(s.q[2], 0.12);
        let s = press(s, &[KeyCode::Left; 10]);
        assert_eq!(s.q[2], 0.0);
    }

    #[test]
    fn brackets_change_the_step_within_the_list() {
        let s = press(state(), &[KeyCode::Char(']')]);
        assert_eq!(s.step, DEFAULT_STEP + 1);
        let s = press(s, &[KeyCode::Char(']'); 20]);
        assert_eq!(s.step, STEPS.len() - 1);
        let s = press(s, &[KeyCode::Char('['); 20]);
        assert_eq!(s.step, 0);
        let s = press(s, &[KeyCode::Down, KeyCode::Right]);
        assert_eq!(s.q[1], STEPS[0]);
    }

    #[test]
    fn reset_help_and_quit() {
        let s = press(
            state(),
            &[KeyCode::Down, KeyCode::Right, KeyCode::Char('?')],
        );
        assert!(s.help && !s.quit);
        let s = press(s, &[KeyCode::Char('r'), KeyCode::Char('?')]);
        assert_eq!(s.q, state().q);
        assert!(!s.help);
        assert!(press(s.clone(), &[KeyCode::Char('q')]).quit);
        assert!(press(s, &[KeyCode::Esc]).quit);
    }

    #[test]
    fn control_c_quits_and_other_input_is_ignored() {
        let ctrl_c = Event::Key(KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL));
        assert_eq!(action_for(&ctrl_c), Some(Action::Quit));
        let ctrl_r = Event::Key(KeyEvent::new(KeyCode::Char('r'), KeyModifiers::CONTROL));
        assert_eq!(action_for(&ctrl_r), None);
        assert_eq!(action_for(&key(KeyCode::Char('x'))), None);
        assert_eq!(action_for(&Event::Resize(80, 24)), None);
        let release = Event::Key(KeyEvent::new_with_kind_and_state(
            KeyCode::Char('q'),
            KeyModifiers::NONE,
            KeyEventKind::Release,
            KeyEventState::NONE,
        ));
        assert_eq!(action_for(&release), None);
    }

    #[test]
    fn a_robot_without_joints_does_not_panic() {
        let s = State::new("empty".into(), "e.toml".into(), Vec::new(), None);
        let s = [
            Action::SelectNext,
            Action::SelectPrevious,
            Action::Increase,
            Action::Reset,
        ]
        .into_iter()
        .fold(s, update);
        assert_eq!(s.selected, 0);
    }
}
