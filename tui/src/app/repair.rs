//! A job file with errors, opened to be fixed in the session: its text line by line, the
//! error of the job reader, and the file it is saved to.
//!
//! Method:
//! 1. at start-up a job file that reads as text but not as a valid job ([`Repair::diagnose`])
//!    is opened as its lines, the error in the notes overlay and the selection on the line the
//!    error names;
//! 2. every line edited (or added, deleted) reads the whole text again as the job file
//!    ([`JobDocument::from_text`]): while it is still not a job the new error replaces the old;
//!    once it is, the session edits that job as any other (the text, not yet saved, is its
//!    unsaved change);
//! 3. `s` saves the text as it is (atomically), errors and all, so a fix can be finished later.

use std::path::{Path, PathBuf};

use trajgen::RuntimeRobot;
use trajgen::io::job::Job;

use super::document::JobDocument;

/// A job file being fixed.
#[derive(Debug, Clone, PartialEq)]
pub struct Repair {
    /// The job file.
    pub path: PathBuf,
    /// Its text, line by line (without line ends).
    pub lines: Vec<String>,
    /// What the job reader says is wrong (file, line, key and message).
    pub error: String,
    /// The text the file had when read or last saved.
    pub saved: String,
}

impl Repair {
    /// The repair of the job file at `path`, when it reads as UTF-8 text that is not a valid
    /// job for `robot`: the text, the job reader's error and the 0-based line it names;
    /// `None` when the file is a valid job, or cannot be read as text (then there is nothing
    /// to edit: the error stands).
    pub fn diagnose(path: &Path, robot: &RuntimeRobot) -> Option<(Repair, Option<usize>)> {
        let text = std::fs::read_to_string(path).ok()?;
        let error = match Job::parse_str(&text, path).and_then(|j| j.validate(robot)) {
            Ok(()) => return None,
            Err(e) => e,
        };
        let line = error.line.map(|l| l.saturating_sub(1));
        let repair = Repair {
            path: path.to_path_buf(),
            lines: text.lines().map(str::to_string).collect(),
            error: error.to_string(),
            saved: text,
        };
        Some((repair, line))
    }

    /// The text: the lines, each ended by a line feed.
    pub fn text(&self) -> String {
        let mut text = self.lines.join("\n");
        text.push('\n');
        text
    }

    /// Whether the text differs from the file's.
    pub fn is_dirty(&self) -> bool {
        self.text() != self.saved
    }

    /// Line `i` set to `text` (a line after the last is added), then the whole text read as
    /// the job: the document once it is one, else `None` with the new error kept.
    pub fn set_line(&mut self, i: usize, text: &str, robot: &RuntimeRobot) -> Option<JobDocument> {
        let text = text.replace(['\n', '\r'], " ");
        match self.lines.get_mut(i) {
            Some(line) => *line = text,
            None => self.lines.push(text),
        }
        self.read(robot)
    }

    /// An empty line after line `i` (first when there are none); its index.
    pub fn add_line(&mut self, i: usize) -> usize {
        let at = (i + 1).min(self.lines.len());
        self.lines.insert(at, String::new());
        at
    }

    /// Line `i` deleted; then the text read as in [`Repair::set_line`].
    pub fn delete_line(&mut self, i: usize, robot: &RuntimeRobot) -> Option<JobDocument> {
        if i < self.lines.len() {
            self.lines.remove(i);
        }
        self.read(robot)
    }

    /// The text read as the job file: the document when it is a valid job (unsaved: the file
    /// still holds the old text), else `None` with the error updated.
    fn read(&mut self, robot: &RuntimeRobot) -> Option<JobDocument> {
        match JobDocument::from_text(&self.path, &self.text(), &self.saved, robot) {
            Ok(doc) => Some(doc),
            Err(e) => {
                self.error = e;
                None
            }
        }
    }

    /// Save the text as it is to the job file.
    ///
    /// # Errors
    /// The file cannot be written.
    pub fn save(&mut self) -> Result<(), String> {
        let text = self.text();
        super::document::write_atomic(&self.path, &text)?;
        self.saved = text;
        Ok(())
    }
}
