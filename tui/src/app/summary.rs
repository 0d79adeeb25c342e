//! The session as plain text, printed once when standard output is not a terminal.

use super::state::State;
use crate::eval::Evaluation;
use crate::text;

/// Joint table, joint vector, tool pose and Jacobian as text.
pub fn summary(state: &State, e: &Evaluation) -> String {
    let mut s = String::new();
    if let Some(notice) = &state.notice {
        s += &format!("{notice}\n");
    }
    s += &format!(
        "{} — {} ({} joints)\n\n",
        state.robot,
        state.source,
        state.joints.len()
    );
    let opt = |v: Option<f64>| v.map_or_else(|| "—".to_string(), text::short);
    let width = state
        .joints
        .iter()
        .map(|j| j.name.chars().count())
        .max()
        .unwrap_or(0)
        .max(5);
    s += &format!(
        "  {:width$}  {:9} {:>9} {:>9} {:>8} {:>8} {:>8} {:>11}\n",
        "joint", "kind", "lower", "upper", "vmax", "amax", "jmax", "value"
    );
    for (j, &q) in state.joints.iter().zip(&state.q) {
        let [lo, hi] = j
            .limits
            .position
            .map_or([None, None], |[lo, hi]| [Some(lo), Some(hi)]);
        s += &format!(
            "  {:width$}  {:9} {:>9} {:>9} {:>8} {:>8} {:>8} {}\n",
            j.name,
            j.kind_name(),
            opt(lo),
            opt(hi),
            opt(j.limits.velocity),
            opt(j.limits.acceleration),
            opt(j.limits.jerk),
            text::num(q)
        );
    }
    s += &format!("\ntool position  {}\n", text::row(&e.position));
    s += &format!("tool rpy       {}\n", text::row(&e.rpy));
    if let Some(j) = &e.jacobian {
        let names: Vec<String> = state.joints.iter().map(|j| j.name.clone()).collect();
        s += &format!(
            "\n{}",
            text::matrix("jacobian", &names, &text::task_labels(j.len()), j)
        );
        let sigma = e
            .min_singular_value()
            .map_or_else(|| "—".to_string(), text::general);
        s += &format!("smallest singular value {sigma}\n");
    }
    s
}
