//! CSV export and import of sampled trajectories (SPEC.md §4).
//!
//! Columns: `t`, `q1..qn`, `qd1..qdn`, `qdd1..qddn`, `qddd1..qdddn`, then the task coordinates
//! `x, y, z` and, for pose tasks, `roll, pitch, yaw`. One header row, SI units, radians.
//! Numbers are written in the shortest form that reads back to the same `f64` bit for bit
//! ([`format_f64`]), so a reader can difference them.
//!
//! Files are written atomically ([`write_atomic`]): a temporary file in the target's directory is
//! written, flushed and synced, then renamed over the target; on any error it is removed, so the
//! target is either the complete new file or untouched.

use std::fmt::Write as _;
use std::fs::{self, File, OpenOptions};
use std::io::{self, BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use thiserror::Error;

use crate::TaskKind;
use crate::trajectory::Samples;

/// Errors of CSV reading and writing; each names the file, and the line and column where they
/// apply (1-based; `column` counts characters, `field` counts comma-separated fields).
#[derive(Debug, Error)]
pub enum CsvError {
    /// The file could not be written (nothing was left at the path).
    #[error("{}: cannot write: {source}", path.display())]
    Write {
        /// Target path.
        path: PathBuf,
        /// The I/O error.
        source: io::Error,
    },
    /// The file could not be opened or read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// File path.
        path: PathBuf,
        /// The I/O error.
        source: io::Error,
    },
    /// The file has no header row.
    #[error("{}:1: empty file, expected a header row starting with `t`", path.display())]
    Empty {
        /// File path.
        path: PathBuf,
    },
    /// The header does not have the SPEC.md §4 layout.
    #[error("{}:{line}:{column}: header field {field} is `{found}`, expected {expected}", path.display())]
    Header {
        /// File path.
        path: PathBuf,
        /// Line of the header (1-based; 1 unless blank lines precede it).
        line: usize,
        /// Character column (1-based).
        column: usize,
        /// Field number (1-based).
        field: usize,
        /// What the header has there.
        found: String,
        /// What was expected.
        expected: String,
    },
    /// A data row has the wrong number of fields.
    #[error("{}:{line}: {found} fields, the header has {expected}", path.display())]
    FieldCount {
        /// File path.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Fields found.
        found: usize,
        /// Fields of the header.
        expected: usize,
    },
    /// A field is not a number.
    #[error(
        "{}:{line}:{column}: field {field} (`{name}`) is `{text}`, not a number",
        path.display()
    )]
    Number {
        /// File path.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Character column (1-based).
        column: usize,
        /// Field number (1-based).
        field: usize,
        /// Column name from the header.
        name: String,
        /// The text found.
        text: String,
    },
}

/// Names of the task coordinates: `x, y, z`, then `roll, pitch, yaw` for pose tasks.
pub fn task_column_names(task: TaskKind) -> &'static [&'static str] {
    match task {
        TaskKind::Position => &["x", "y", "z"],
        TaskKind::Pose => &["x", "y", "z", "roll", "pitch", "yaw"],
    }
}

/// The SPEC.md §4 header for `dof` joints and the given task coordinate names.
pub fn column_names(dof: usize, task_names: &[&str]) -> Vec<String> {
    let mut names = vec!["t".to_string()];
    for prefix in ["q", "qd", "qdd", "qddd"] {
        names.extend((1..=dof).map(|j| format!("{prefix}{j}")));
    }
    names.extend(task_names.iter().map(|s| s.to_string()));
    names
}

/// Append `x` to `out` in a form that parses back to the same bits (shortest round trip).
///
/// Plain decimal for magnitudes in `[1e-5, 1e16)` and zero (`-0` keeps its sign), scientific
/// (`1.5e-20`) otherwise; non-finite values as `NaN`, `inf`, `-inf` (which Rust parses back).
pub fn format_f64(out: &mut String, x: f64) {
    let a = x.abs();
    // Writing to a String cannot fail.
    let _ = if x == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&a) {
        write!(out, "{x}")
    } else {
        write!(out, "{x:e}")
    };
}

/// Write `samples` as CSV to `w` (header and one row per sample).
pub fn write_csv<W: Write + ?Sized>(samples: &Samples, w: &mut W) -> io::Result<()> {
    write_csv_header(samples.dof(), samples.task(), w)?;
    write_csv_rows(samples, w)
}

/// Write the header row for `dof` joints and a `task` robot.
pub fn write_csv_header<W: Write + ?Sized>(
    dof: usize,
    task: TaskKind,
    w: &mut W,
) -> io::Result<()> {
    let header = column_names(dof, task_column_names(task));
    let mut line = header.join(",");
    line.push('\n');
    w.write_all(line.as_bytes())
}

/// Write one row per sample (no header), to stream a long trajectory block by block.
pub fn write_csv_rows<W: Write + ?Sized>(samples: &Samples, w: &mut W) -> io::Result<()> {
    let mut line = String::new();
    for k in 0..samples.len() {
        line.clear();
        format_f64(&mut line, samples.t(k));
        let parts = [
            samples.q(k),
            samples.qd(k),
            samples.qdd(k),
            samples.qddd(k),
            samples.x(k),
        ];
        for part in parts {
            for &v in part {
                line.push(',');
                format_f64(&mut line, v);
            }
        }
        line.push('\n');
        w.write_all(line.as_bytes())?;
    }
    Ok(())
}

/// Write `samples` as CSV to `path`, atomically (see the module documentation).
pub fn write_csv_file(samples: &Samples, path: &Path) -> Result<(), CsvError> {
    write_atomic(path, |w| write_csv(samples, w))
}

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Write a file atomically: `content` writes into a temporary file next to `path`, which is
/// flushed, synced and renamed to `path`. On any error (including one `content` returns) the
/// temporary file is removed and the error names `path`; `path` itself is never left partial.
pub fn write_atomic<F>(path: &Path, content: F) -> Result<(), CsvError>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let err = |source: io::Error| CsvError::Write {
        path: path.to_path_buf(),
        source,
    };
    let file_name = path.file_name().ok_or_else(|| {
        err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a file name",
        ))
    })?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let (tmp, file) = create_temp(&dir, &file_name.to_string_lossy()).map_err(err)?;
    let result = (|| {
        let mut w = BufWriter::new(file);
        content(&mut w)?;
        w.flush()?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        fs::rename(&tmp, path)
    })();
    match result {
        Ok(()) => {
            // Make the rename durable where the platform allows; failure here loses nothing.
            if let Ok(d) = File::open(&dir) {
                let _ = d.sync_all();
            }
            Ok(())
        }
        Err(e) => {
            let _ = fs::remove_file(&tmp);
            Err(err(e))
        }
    }
}

/// Create a new, uniquely named temporary file `.NAME.tmp-PID-N` in `dir`.
fn create_temp(dir: &Path, name: &str) -> io::Result<(PathBuf, File)> {
    let pid = std::process::id();
    loop {
        let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(".{name}.tmp-{pid}-{n}"));
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && n < u64::MAX => continue,
            Err(e) => return Err(e),
        }
    }
}

/// A table of samples as read from a CSV: the validated SPEC.md §4 header and rows of `f64`.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleTable {
    header: Vec<String>,
    dof: usize,
    data: Vec<f64>,
}

/// Why a header does not have the SPEC.md §4 layout: (field index 0-based, found, expected).
fn validate_header(header: &[String]) -> Result<usize, (usize, String, String)> {
    let found = |i: usize| header.get(i).cloned().unwrap_or_default();
    if header.first().map(String::as_str) != Some("t") {
        return Err((0, found(0), "`t`".into()));
    }
    let is_q = |s: &str| {
        s.strip_prefix('q')
            .is_some_and(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
    };
    let dof = header[1..].iter().take_while(|s| is_q(s)).count();
    if dof == 0 {
        return Err((1, found(1), "`q1`".into()));
    }
    let expected = column_names(dof, &[]);
    for (i, e) in expected.iter().enumerate() {
        if header.get(i) != Some(e) {
            return Err((i, found(i), format!("`{e}` (a table of {dof} joints)")));
        }
    }
    for (i, name) in header.iter().enumerate().skip(expected.len()) {
        let dup = header[..i].contains(name);
        if name.is_empty() || dup {
            return Err((i, name.clone(), "a distinct task coordinate name".into()));
        }
    }
    Ok(dof)
}

impl SampleTable {
    /// A table from a header and row-major data; `None` if the header does not have the
    /// SPEC.md §4 layout or the data is not a whole number of rows.
    pub fn new(header: Vec<String>, data: Vec<f64>) -> Option<SampleTable> {
        let dof = validate_header(&header).ok()?;
        if !data.len().is_multiple_of(header.len()) {
            return None;
        }
        Some(SampleTable { header, dof, data })
    }

    /// The table of `samples`, exactly as [`write_csv`] followed by [`read_csv`] gives it.
    pub fn from_samples(samples: &Samples) -> SampleTable {
        let header = column_names(samples.dof(), task_column_names(samples.task()));
        let width = header.len();
        let mut data = Vec::with_capacity(width * samples.len());
        for k in 0..samples.len() {
            data.push(samples.t(k));
            data.extend_from_slice(samples.q(k));
            data.extend_from_slice(samples.qd(k));
            data.extend_from_slice(samples.qdd(k));
            data.extend_from_slice(samples.qddd(k));
            data.extend_from_slice(samples.x(k));
        }
        SampleTable {
            header,
            dof: samples.dof(),
            data,
        }
    }

    /// Column names.
    pub fn header(&self) -> &[String] {
        &self.header
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.header.len()
    }

    /// Number of rows (samples).
    pub fn len(&self) -> usize {
        self.data.len() / self.header.len()
    }

    /// `true` if the table has no rows.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Number of task coordinates (columns after the joint columns).
    pub fn task_dim(&self) -> usize {
        self.header.len() - 1 - 4 * self.dof
    }

    /// Index of the column named `name`.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// Row `k`.
    pub fn row(&self, k: usize) -> &[f64] {
        let w = self.width();
        &self.data[k * w..(k + 1) * w]
    }

    /// Value of row `k`, column `col`.
    pub fn get(&self, k: usize, col: usize) -> f64 {
        self.data[k * self.width() + col]
    }

    /// Mutable value of row `k`, column `col` (e.g. to build test cases).
    pub fn get_mut(&mut self, k: usize, col: usize) -> &mut f64 {
        let w = self.width();
        &mut self.data[k * w + col]
    }

    /// Column `col` as a vector.
    pub fn column(&self, col: usize) -> Vec<f64> {
        (0..self.len()).map(|k| self.get(k, col)).collect()
    }

    /// Column index of `t`.
    pub fn t_col(&self) -> usize {
        0
    }

    /// Column index of `q{j+1}` (`j` 0-based).
    pub fn q_col(&self, j: usize) -> usize {
        1 + j
    }

    /// Column index of `qd{j+1}`.
    pub fn qd_col(&self, j: usize) -> usize {
        1 + self.dof + j
    }

    /// Column index of `qdd{j+1}`.
    pub fn qdd_col(&self, j: usize) -> usize {
        1 + 2 * self.dof + j
    }

    /// Column index of `qddd{j+1}`.
    pub fn qddd_col(&self, j: usize) -> usize {
        1 + 3 * self.dof + j
    }

    /// Column index of task coordinate `i` (0-based).
    pub fn task_col(&self, i: usize) -> usize {
        1 + 4 * self.dof + i
    }
}

/// Read a CSV written by [`write_csv`] (or by anyone following SPEC.md §4).
///
/// The header must be `t, q1..qn, qd1..qdn, qdd1..qddn, qddd1..qdddn` followed by any number of
/// distinct task coordinate names. Blank lines are skipped; `\r\n` line ends are accepted;
/// fields may carry surrounding spaces.
pub fn read_csv(path: &Path) -> Result<SampleTable, CsvError> {
    let read_err = |source| CsvError::Read {
        path: path.to_path_buf(),
        source,
    };
    let file = File::open(path).map_err(read_err)?;
    let mut lines = (1..).zip(BufReader::new(file).lines());
    let (header_line_no, header_line) = loop {
        match lines.next() {
            None => {
                return Err(CsvError::Empty {
                    path: path.to_path_buf(),
                });
            }
            Some((no, line)) => {
                let line = line.map_err(read_err)?;
                if !line.trim().is_empty() {
                    break (no, line);
                }
            }
        }
    };
    let header: Vec<String> = header_line
        .trim_end_matches('\r')
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let dof = validate_header(&header).map_err(|(i, found, expected)| {
        let column = 1 + header[..i]
            .iter()
            .map(|s| s.chars().count() + 1)
            .sum::<usize>();
        CsvError::Header {
            path: path.to_path_buf(),
            line: header_line_no,
            column,
            field: i + 1,
            found,
            expected,
        }
    })?;
    let width = header.len();
    let mut data = Vec::new();
    for (line_no, line) in lines {
        let line = line.map_err(read_err)?;
        let line = line.trim_end_matches('\r');
        if line.trim().is_empty() {
            continue;
        }
        let start = data.len();
        let mut column = 1;
        for (i, field) in line.split(',').enumerate() {
            if i >= width {
                return Err(CsvError::FieldCount {
                    path: path.to_path_buf(),
                    line: line_no,
                    found: line.split(',').count(),
                    expected: width,
                });
            }
            let text = field.trim();
            match text.parse::<f64>() {
                Ok(v) => data.push(v),
                Err(_) => {
                    return Err(CsvError::Number {
                        path: path.to_path_buf(),
                        line: line_no,
                        column,
                        field: i + 1,
                        name: header[i].clone(),
                        text: text.to_string(),
                    });
                }
            }
            column += field.chars().count() + 1;
        }
        if data.len() - start != width {
            return Err(CsvError::FieldCount {
                path: path.to_path_buf(),
                line: line_no,
                found: data.len() - start,
                expected: width,
            });
        }
    }
    Ok(SampleTable { header, dof, data })
}
