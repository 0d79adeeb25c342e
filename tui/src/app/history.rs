//! Undo and redo for the edited job: the job file's text before each accepted edit.
//!
//! [`History`] holds whole texts, not edits: undoing restores the text exactly, byte for byte,
//! comments and all. An accepted edit pushes the text it replaced ([`History::record`]) and
//! clears the redo side; [`History::undo`] and [`History::redo`] swap the current text with
//! the top of one side. At most [`MAX_STEPS`] steps are kept (the oldest are dropped).

/// Most undo steps kept.
pub const MAX_STEPS: usize = 500;

/// The texts to go back and forward to.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct History {
    undo: Vec<String>,
    redo: Vec<String>,
}

impl History {
    /// An empty history.
    pub fn new() -> History {
        History::default()
    }

    /// An edit replaced `before`: it can be undone, and nothing can be redone any more.
    pub fn record(&mut self, before: String) {
        self.undo.push(before);
        if self.undo.len() > MAX_STEPS {
            let extra = self.undo.len() - MAX_STEPS;
            self.undo.drain(..extra);
        }
        self.redo.clear();
    }

    /// The text to go back to from `current` (which becomes redoable), if any.
    pub fn undo(&mut self, current: String) -> Option<String> {
        let previous = self.undo.pop()?;
        self.redo.push(current);
        Some(previous)
    }

    /// The text to go forward to from `current` (which becomes undoable again), if any.
    pub fn redo(&mut self, current: String) -> Option<String> {
        let next = self.redo.pop()?;
        self.undo.push(current);
        Some(next)
    }

    /// Take back an [`History::undo`] whose text cannot be used: `taken` (the text it gave)
    /// returns to the undo side, and the text it put on the redo side is dropped.
    pub fn cancel_undo(&mut self, taken: String) {
        self.redo.pop();
        self.undo.push(taken);
    }

    /// Take back a [`History::redo`] whose text cannot be used: `taken` (the text it gave)
    /// returns to the redo side, and the text it put on the undo side is dropped.
    pub fn cancel_redo(&mut self, taken: String) {
        self.undo.pop();
        self.redo.push(taken);
    }

    /// Whether there is something to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is something to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Rewrite every kept text with `f` (after the job moved to another folder, its robot path
    /// changes in every version).
    pub fn rewrite(&mut self, mut f: impl FnMut(&str) -> String) {
        for text in self.undo.iter_mut().chain(self.redo.iter_mut()) {
            *text = f(text);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undo_and_redo_swap_texts_and_a_new_edit_clears_redo() {
        let mut h = History::new();
        h.record("a".into());
        h.record("b".into());
        assert_eq!(h.undo("c".into()).as_deref(), Some("b"));
        assert_eq!(h.undo("b".into()).as_deref(), Some("a"));
        assert_eq!(h.undo("a".into()), None);
        assert_eq!(h.redo("a".into()).as_deref(), Some("b"));
        assert!(h.can_redo());
        h.record("b".into());
        assert!(!h.can_redo());
        assert_eq!(h.redo("x".into()), None);
        // An undo taken back leaves both sides as they were.
        let before = h.clone();
        if let Some(taken) = h.undo("c".into()) {
            h.cancel_undo(taken);
        }
        assert_eq!(h, before);
    }

    #[test]
    fn the_oldest_steps_are_dropped() {
        let mut h = History::new();
        for i in 0..MAX_STEPS + 10 {
            h.record(i.to_string());
        }
        let mut last = None;
        let mut current = "now".to_string();
        while let Some(t) = h.undo(current.clone()) {
            current = t.clone();
            last = Some(t);
        }
        assert_eq!(last.as_deref(), Some("10"));
    }
}
