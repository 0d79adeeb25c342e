//! CSV export and import of sampled trajectories (SPEC.md §4).
//!
//! Columns: `t`, `q1..qn`, `qd1..qdn`, `qdd1..qddn`, `qddd1..qdddn`, then the task coordinates
//! `x, y, z` and, for pose tasks, `roll, pitch, yaw`. One header row, SI units, radians.
//! Numbers are written in the shortest form that reads back to the same `f64` bit for bit
//! ([`format_f64`]), so a reader can difference them. Text fields (event names) are quoted
//! where CSV needs it (the `csv` crate's rules).
//!
//! # Writing
//!
//! [`CsvWriter`] streams rows into a temporary file next to the target: [`CsvWriter::create`]
//! writes the header, [`CsvWriter::write_row`] appends one row at a time (nothing is held in
//! memory), [`CsvWriter::commit`] flushes, syncs and renames it over the target. Dropped without
//! a commit (an error, a panic), it removes the temporary file and leaves the target untouched,
//! so the target is always either the complete new file or what it was before.
//! [`CsvWriter::finish`] stops one step earlier, with a [`PreparedFile`]; [`commit_all`]
//! renames several prepared files into place as one result (a trajectory and its events): all
//! of them, or — if a rename fails — none, the earlier ones restored.
//!
//! Targets are refused when they are not regular files ([`check_target`]): a symbolic link
//! (the rename would replace the link, not the file it points to), a FIFO, a device, a
//! directory.
//!
//! ```
//! use trajgen::io::csv::{CsvReader, CsvWriter};
//!
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("table.csv");
//! let mut w = CsvWriter::create(&path, &["t", "q1", "qd1", "qdd1", "qddd1"])?;
//! for k in 0..3 {
//!     w.write_row(&[0.001 * k as f64, 0.5, 0.0, 0.0, 1e-20])?;
//! }
//! w.commit()?;
//!
//! let mut r = CsvReader::open(&path)?;
//! assert_eq!(r.dof(), 1);
//! let rows: Vec<_> = r.by_ref().collect::<Result<_, _>>()?;
//! assert_eq!((rows[2].line, rows[2].values[0], rows[2].values[4]), (4, 0.002, 1e-20));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::fmt::Write as _;
use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use tempfile::{Builder, NamedTempFile};
use thiserror::Error;

use crate::TaskKind;
use crate::trajectory::Samples;

/// Errors of CSV reading and writing; each names the file, and the line and column where they
/// apply (1-based; `column` counts characters, `field` counts comma-separated fields).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum CsvError {
    /// The file could not be written (nothing was left at the path).
    #[error("{}: cannot write: {source}", path.display())]
    Write {
        /// Target path.
        path: PathBuf,
        /// The I/O error.
        source: io::Error,
    },
    /// The target is not a regular file (or not a file name at all); nothing was written.
    #[error("{}: refusing to write: {reason}", path.display())]
    Target {
        /// Target path.
        path: PathBuf,
        /// What the target is and why that is refused.
        reason: String,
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
    /// A row has the wrong number of fields (read, or given to a writer).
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
        /// Character column (1-based; exact for unquoted fields, which is what numbers are).
        column: usize,
        /// Field number (1-based).
        field: usize,
        /// Column name from the header.
        name: String,
        /// The text found.
        text: String,
    },
}

fn write_error(path: &Path, source: io::Error) -> CsvError {
    CsvError::Write {
        path: path.to_path_buf(),
        source,
    }
}

/// A `csv` crate error as an I/O error (the writer only fails on I/O).
fn csv_io(e: csv::Error) -> io::Error {
    e.into()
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
    let header = column_names(samples.dof(), task_column_names(samples.task()));
    let mut rows = RowWriter::new(csv::Writer::from_writer(w), header.len());
    rows.record(&header).map_err(csv_io)?;
    let mut row = Vec::with_capacity(header.len());
    for k in 0..samples.len() {
        sample_row(samples, k, &mut row);
        rows.numbers(&row).map_err(csv_io)?;
    }
    rows.csv.flush()
}

/// Row `k` of `samples` in column order (into `row`, cleared first).
fn sample_row(samples: &Samples, k: usize, row: &mut Vec<f64>) {
    row.clear();
    row.push(samples.t(k));
    for part in [
        samples.q(k),
        samples.qd(k),
        samples.qdd(k),
        samples.qddd(k),
        samples.x(k),
    ] {
        row.extend_from_slice(part);
    }
}

/// Write `samples` as CSV to `path`, atomically (see the module documentation).
pub fn write_csv_file(samples: &Samples, path: &Path) -> Result<(), CsvError> {
    let mut w = CsvWriter::for_samples(path, samples.dof(), samples.task())?;
    w.write_samples(samples)?;
    w.commit()
}

/// Write a file atomically: `content` writes into a temporary file next to `path`, which is
/// flushed, synced and renamed to `path`. On any error (including one `content` returns) the
/// temporary file is removed and the error names `path`; `path` itself is never left partial.
/// A target that is not a regular file is refused ([`check_target`]).
pub fn write_atomic<F>(path: &Path, content: F) -> Result<(), CsvError>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let mut temp = temp_file(path)?;
    let mut w = io::BufWriter::new(temp.as_file_mut());
    content(&mut w)
        .and_then(|()| w.flush())
        .map_err(|e| write_error(path, e))?;
    drop(w);
    PreparedFile::new(path, temp)?.commit()
}

/// What a path is, if it is not something a file may be written over.
fn refusal(path: &Path) -> Result<Option<String>, CsvError> {
    if path.file_name().is_none() {
        return Ok(Some("not a file name".to_string()));
    }
    let meta = match fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(write_error(path, e)),
    };
    let kind = meta.file_type();
    if kind.is_symlink() {
        let to = fs::read_link(path).map_or_else(|_| "?".to_string(), |p| p.display().to_string());
        return Ok(Some(format!(
            "it is a symbolic link (to {to}); the file would replace the link, not what it points \
             to: give the real path"
        )));
    }
    if kind.is_file() {
        return Ok(None);
    }
    let what = if kind.is_dir() {
        "a directory"
    } else {
        special_kind(&kind)
    };
    Ok(Some(format!(
        "it is {what}, not a regular file (the file is written to a temporary file and renamed \
         into place, which would replace it)"
    )))
}

#[cfg(unix)]
fn special_kind(kind: &fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if kind.is_fifo() {
        "a FIFO (named pipe)"
    } else if kind.is_char_device() {
        "a character device"
    } else if kind.is_block_device() {
        "a block device"
    } else if kind.is_socket() {
        "a socket"
    } else {
        "a special file"
    }
}

#[cfg(not(unix))]
fn special_kind(_kind: &fs::FileType) -> &'static str {
    "a special file"
}

/// Refuse a target that is not a regular file or a new name: a symbolic link (writing would
/// replace the link, not the file it points to), a FIFO, a device, a socket, a directory, or a
/// path without a file name. A missing target is fine.
pub fn check_target(path: &Path) -> Result<(), CsvError> {
    match refusal(path)? {
        None => Ok(()),
        Some(reason) => Err(CsvError::Target {
            path: path.to_path_buf(),
            reason,
        }),
    }
}

/// The folder a target lives in (`.` for a bare file name).
fn folder(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// A new temporary file `.NAME.XXXXXX.tmp` next to `path` (checked with [`check_target`]),
/// created with the permissions of a new file (0666 less the umask), or of the file it is to
/// replace (a file made private stays so), removed when dropped.
fn temp_file(path: &Path) -> Result<NamedTempFile, CsvError> {
    check_target(path)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let prefix = format!(".{name}.");
    let mut builder = Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(fs::Permissions::from_mode(0o666));
    }
    let temp = builder
        .tempfile_in(folder(path))
        .map_err(|e| write_error(path, e))?;
    if let Ok(meta) = fs::metadata(path)
        && meta.is_file()
    {
        fs::set_permissions(temp.path(), meta.permissions()).map_err(|e| write_error(path, e))?;
    }
    Ok(temp)
}

/// A complete file written next to its target, flushed and synced, not yet renamed into place
/// ([`CsvWriter::finish`]). Dropping it removes the temporary file; the target stays untouched.
#[derive(Debug)]
pub struct PreparedFile {
    target: PathBuf,
    temp: NamedTempFile,
}

impl PreparedFile {
    /// Sync `temp` and keep it for `target`.
    fn new(target: &Path, temp: NamedTempFile) -> Result<PreparedFile, CsvError> {
        temp.as_file()
            .sync_all()
            .map_err(|e| write_error(target, e))?;
        Ok(PreparedFile {
            target: target.to_path_buf(),
            temp,
        })
    }

    /// The path it will be renamed to.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Rename it over its target (checked again with [`check_target`] first).
    pub fn commit(self) -> Result<(), CsvError> {
        commit_all(vec![self])
    }
}

/// Rename `files` over their targets as one result: every target is checked first
/// ([`check_target`]), then each file is renamed in order, the target it replaces kept aside
/// (a hard link, or a copy where links are not possible) until all are in place. If a rename
/// fails, the files already renamed are undone — each earlier target gets its previous content
/// back, or is removed if it did not exist — and the error names the target that failed. On
/// success the previous contents are dropped and the folders synced.
pub fn commit_all(files: Vec<PreparedFile>) -> Result<(), CsvError> {
    commit_with(files, |temp, target| {
        temp.persist(target).map(|_| ()).map_err(|e| e.error)
    })
}

/// [`commit_all`] with the rename as a parameter (tests inject failures here).
fn commit_with<F>(files: Vec<PreparedFile>, mut rename: F) -> Result<(), CsvError>
where
    F: FnMut(NamedTempFile, &Path) -> io::Result<()>,
{
    for f in &files {
        check_target(&f.target)?;
    }
    let mut done: Vec<(PathBuf, Option<NamedTempFile<()>>)> = Vec::with_capacity(files.len());
    for f in files {
        let PreparedFile { target, temp } = f;
        let backup = match backup(&target) {
            Ok(b) => b,
            Err(e) => {
                let e = undo(done, e);
                return Err(write_error(&target, e));
            }
        };
        match rename(temp, &target) {
            Ok(()) => done.push((target, backup)),
            Err(e) => {
                let e = undo(done, e);
                return Err(write_error(&target, e));
            }
        }
    }
    let mut synced = Vec::new();
    for (target, _) in &done {
        let dir = folder(target);
        if !synced.contains(&dir) {
            // Make the renames durable where the platform allows; failure here loses nothing.
            if let Ok(d) = File::open(dir) {
                let _ = d.sync_all();
            }
            synced.push(dir);
        }
    }
    Ok(())
}

/// The present content of `target` kept aside (`.NAME.XXXXXX.old`, removed when dropped), or
/// `None` if there is no target yet.
fn backup(target: &Path) -> io::Result<Option<NamedTempFile<()>>> {
    match fs::symlink_metadata(target) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e),
        Ok(_) => {}
    }
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let prefix = format!(".{name}.");
    Builder::new()
        .prefix(&prefix)
        .suffix(".old")
        .make_in(folder(target), |p| match fs::hard_link(target, p) {
            Err(e) if e.kind() != io::ErrorKind::AlreadyExists => copy_new(target, p),
            other => other,
        })
        .map(Some)
}

/// Copy `from` to the new file `to` (fails if `to` exists).
fn copy_new(from: &Path, to: &Path) -> io::Result<()> {
    let mut src = File::open(from)?;
    let mut dst = OpenOptions::new().write(true).create_new(true).open(to)?;
    io::copy(&mut src, &mut dst)?;
    dst.sync_all()
}

/// Undo the renames in `done` (last first) after `error`; the error, extended if some target
/// could not be restored.
fn undo(done: Vec<(PathBuf, Option<NamedTempFile<()>>)>, error: io::Error) -> io::Error {
    let mut failed = Vec::new();
    for (target, backup) in done.into_iter().rev() {
        let restored = match backup {
            Some(b) => b.persist(&target).map_err(|e| e.error),
            None => fs::remove_file(&target),
        };
        if let Err(e) = restored {
            failed.push(format!("{}: {e}", target.display()));
        }
    }
    if failed.is_empty() {
        error
    } else {
        io::Error::new(
            error.kind(),
            format!(
                "{error}; restoring the files written before failed too ({})",
                failed.join("; ")
            ),
        )
    }
}

/// Formats rows for the `csv` crate: numbers in [`format_f64`] form, text quoted as needed.
struct RowWriter<W: Write> {
    csv: csv::Writer<W>,
    width: usize,
    buf: String,
}

impl<W: Write> RowWriter<W> {
    fn new(csv: csv::Writer<W>, width: usize) -> RowWriter<W> {
        RowWriter {
            csv,
            width,
            buf: String::new(),
        }
    }

    fn numbers(&mut self, row: &[f64]) -> csv::Result<()> {
        for &v in row {
            self.buf.clear();
            format_f64(&mut self.buf, v);
            self.csv.write_field(&self.buf)?;
        }
        self.csv.write_record(None::<&[u8]>)
    }

    fn record<I, T>(&mut self, fields: I) -> csv::Result<()>
    where
        I: IntoIterator<Item = T>,
        T: AsRef<[u8]>,
    {
        self.csv.write_record(fields)
    }
}

/// A CSV file written row by row into a temporary file next to its target, and renamed into
/// place by [`CsvWriter::commit`] (see the module documentation). Dropped without a commit, it
/// leaves the target untouched.
pub struct CsvWriter {
    target: PathBuf,
    rows: RowWriter<io::BufWriter<NamedTempFile>>,
    /// Rows written, the header included.
    written: usize,
}

impl std::fmt::Debug for CsvWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CsvWriter")
            .field("target", &self.target)
            .field("width", &self.rows.width)
            .field("rows", &self.written)
            .finish_non_exhaustive()
    }
}

impl CsvWriter {
    /// Start a CSV for `target` with the header `header` (refused if `target` is not a regular
    /// file or a new name, [`check_target`]).
    pub fn create<S: AsRef<str>>(target: &Path, header: &[S]) -> Result<CsvWriter, CsvError> {
        let temp = temp_file(target)?;
        let csv = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(io::BufWriter::new(temp));
        let mut w = CsvWriter {
            target: target.to_path_buf(),
            rows: RowWriter::new(csv, header.len()),
            written: 0,
        };
        let names = header.iter().map(|h| h.as_ref().as_bytes());
        w.rows.record(names).map_err(|e| w.error(e))?;
        w.written = 1;
        Ok(w)
    }

    /// Start a trajectory CSV (the SPEC.md §4 header for `dof` joints and `task`).
    pub fn for_samples(target: &Path, dof: usize, task: TaskKind) -> Result<CsvWriter, CsvError> {
        CsvWriter::create(target, &column_names(dof, task_column_names(task)))
    }

    fn error(&self, e: csv::Error) -> CsvError {
        write_error(&self.target, csv_io(e))
    }

    fn check_width(&self, found: usize) -> Result<(), CsvError> {
        if found == self.rows.width {
            Ok(())
        } else {
            Err(CsvError::FieldCount {
                path: self.target.clone(),
                line: self.written + 1,
                found,
                expected: self.rows.width,
            })
        }
    }

    /// Append one row of numbers (one per header column), in [`format_f64`] form.
    pub fn write_row(&mut self, row: &[f64]) -> Result<(), CsvError> {
        self.check_width(row.len())?;
        self.rows.numbers(row).map_err(|e| self.error(e))?;
        self.written += 1;
        Ok(())
    }

    /// Append one row of text fields (one per header column), quoted where CSV needs it (a
    /// comma, a quote, a line break).
    pub fn write_record<I, T>(&mut self, fields: I) -> Result<(), CsvError>
    where
        I: IntoIterator<Item = T>,
        T: AsRef<[u8]>,
    {
        let fields: Vec<T> = fields.into_iter().collect();
        self.check_width(fields.len())?;
        self.rows.record(fields).map_err(|e| self.error(e))?;
        self.written += 1;
        Ok(())
    }

    /// Append every sample of `samples` (whose joints and task must match the header).
    pub fn write_samples(&mut self, samples: &Samples) -> Result<(), CsvError> {
        let mut row = Vec::with_capacity(self.rows.width);
        for k in 0..samples.len() {
            sample_row(samples, k, &mut row);
            self.write_row(&row)?;
        }
        Ok(())
    }

    /// Data rows written so far (the header not counted).
    pub fn rows(&self) -> usize {
        self.written.saturating_sub(1)
    }

    /// The target path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Flush and sync the temporary file, ready to be renamed into place (alone with
    /// [`PreparedFile::commit`], or with others by [`commit_all`]).
    pub fn finish(self) -> Result<PreparedFile, CsvError> {
        let CsvWriter { target, rows, .. } = self;
        let buffered = rows
            .csv
            .into_inner()
            .map_err(|e| write_error(&target, e.into_error()))?;
        let temp = buffered
            .into_inner()
            .map_err(|e| write_error(&target, e.into_error()))?;
        PreparedFile::new(&target, temp)
    }

    /// Flush, sync and rename the file over its target.
    pub fn commit(self) -> Result<(), CsvError> {
        self.finish()?.commit()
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

    /// Rows `range`, back to back (row-major).
    pub fn rows(&self, range: std::ops::Range<usize>) -> &[f64] {
        let w = self.width();
        &self.data[range.start * w..range.end * w]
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

/// One data row of a CSV: its values and its 1-based line.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvRow {
    /// Line of the row in the file.
    pub line: usize,
    /// One value per column.
    pub values: Vec<f64>,
}

/// CSV records from a byte stream, each with the line it starts on: `csv-core` (the `csv`
/// crate's parser) splits fields, handles quotes and joins quoted line breaks; lines are counted
/// here, as the `csv` crate's record positions are not exact after blank lines and `\r\n`
/// ends. Lines of spaces only are skipped; `\r` before `\n` stays in the last field (trimmed
/// by the callers).
struct Records<R> {
    input: R,
    parser: csv_core::Reader,
    /// The physical line being parsed.
    line: Vec<u8>,
    /// Lines read so far.
    lines: usize,
    /// Unescaped field bytes of the record and their end positions.
    fields: Vec<u8>,
    ends: Vec<usize>,
    /// Fields of the record.
    count: usize,
}

impl<R: io::BufRead> Records<R> {
    fn new(input: R) -> Records<R> {
        Records {
            input,
            parser: csv_core::ReaderBuilder::new()
                .terminator(csv_core::Terminator::Any(b'\n'))
                .build(),
            line: Vec::new(),
            lines: 0,
            fields: vec![0; 256],
            ends: vec![0; 16],
            count: 0,
        }
    }

    /// Read the next physical line into `self.line`; `false` at the end of the input.
    fn read_line(&mut self) -> io::Result<bool> {
        self.line.clear();
        let more = self.input.read_until(b'\n', &mut self.line)? > 0;
        if more {
            self.lines += 1;
        }
        Ok(more)
    }

    /// Parse the next record that is not blank; the line it starts on, or `None` at the end.
    fn next_record(&mut self) -> io::Result<Option<usize>> {
        loop {
            if !self.read_line()? {
                return Ok(None);
            }
            if !self.line.iter().all(u8::is_ascii_whitespace) {
                break;
            }
        }
        let start = self.lines;
        let (mut at, mut nout, mut nend) = (0, 0, 0);
        loop {
            let (result, nin, out, end) = self.parser.read_record(
                &self.line[at..],
                &mut self.fields[nout..],
                &mut self.ends[nend..],
            );
            at += nin;
            nout += out;
            nend += end;
            match result {
                csv_core::ReadRecordResult::Record | csv_core::ReadRecordResult::End => break,
                csv_core::ReadRecordResult::OutputFull => {
                    let len = 2 * self.fields.len();
                    self.fields.resize(len, 0);
                }
                csv_core::ReadRecordResult::OutputEndsFull => {
                    let len = 2 * self.ends.len();
                    self.ends.resize(len, 0);
                }
                csv_core::ReadRecordResult::InputEmpty => {
                    // A quoted field goes on on the next line (at the end of the input the
                    // empty line tells the parser to finish the record).
                    self.read_line()?;
                    at = 0;
                }
            }
        }
        self.count = nend;
        Ok(Some(start))
    }

    /// The fields of the record just read.
    fn record(&self) -> impl Iterator<Item = &[u8]> {
        (0..self.count).map(|i| {
            let from = if i == 0 { 0 } else { self.ends[i - 1] };
            &self.fields[from..self.ends[i]]
        })
    }
}

/// A field's text (lossy for bytes that are not UTF-8) without surrounding spaces.
fn field_text(field: &[u8]) -> String {
    String::from_utf8_lossy(field).trim().to_string()
}

/// 1-based character column of field `i` of a record (exact for unquoted fields).
fn column_of<'f>(record: impl Iterator<Item = &'f [u8]>, i: usize) -> usize {
    1 + record
        .take(i)
        .map(|f| String::from_utf8_lossy(f).chars().count() + 1)
        .sum::<usize>()
}

/// A CSV of samples read row by row (SPEC.md §4 header, validated on open), without holding
/// the rows in memory: [`CsvReader::read_row`] fills a buffer, or iterate for [`CsvRow`]s.
///
/// Blank lines are skipped; `\r\n` line ends are accepted; fields may carry surrounding spaces
/// and quotes. Line numbers are exact. After an error the iterator ends.
pub struct CsvReader {
    path: PathBuf,
    records: Records<io::BufReader<File>>,
    header: Vec<String>,
    dof: usize,
    failed: bool,
}

impl std::fmt::Debug for CsvReader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CsvReader")
            .field("path", &self.path)
            .field("header", &self.header)
            .finish_non_exhaustive()
    }
}

impl CsvReader {
    /// Open a CSV and read its header, which must be `t, q1..qn, qd1..qdn, qdd1..qddn,
    /// qddd1..qdddn` followed by any number of distinct task coordinate names.
    pub fn open(path: &Path) -> Result<CsvReader, CsvError> {
        let file = File::open(path).map_err(|source| CsvError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let mut reader = CsvReader {
            path: path.to_path_buf(),
            records: Records::new(io::BufReader::new(file)),
            header: Vec::new(),
            dof: 0,
            failed: false,
        };
        let Some(line) = reader.next_record()? else {
            return Err(CsvError::Empty {
                path: path.to_path_buf(),
            });
        };
        let header: Vec<String> = reader.records.record().map(field_text).collect();
        reader.dof = validate_header(&header).map_err(|(i, found, expected)| CsvError::Header {
            path: path.to_path_buf(),
            line,
            column: column_of(reader.records.record(), i),
            field: i + 1,
            found,
            expected,
        })?;
        reader.header = header;
        Ok(reader)
    }

    fn next_record(&mut self) -> Result<Option<usize>, CsvError> {
        self.records.next_record().map_err(|source| CsvError::Read {
            path: self.path.clone(),
            source,
        })
    }

    /// The column names.
    pub fn header(&self) -> &[String] {
        &self.header
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.header.len()
    }

    /// Read the next row into `row` (cleared first); its line, or `None` at the end of the
    /// file.
    pub fn read_row(&mut self, row: &mut Vec<f64>) -> Result<Option<usize>, CsvError> {
        row.clear();
        let Some(line) = self.next_record()? else {
            return Ok(None);
        };
        let records = &self.records;
        if records.count != self.header.len() {
            return Err(CsvError::FieldCount {
                path: self.path.clone(),
                line,
                found: records.count,
                expected: self.header.len(),
            });
        }
        for (i, field) in records.record().enumerate() {
            let value = std::str::from_utf8(field)
                .ok()
                .and_then(|text| text.trim().parse::<f64>().ok());
            match value {
                Some(v) => row.push(v),
                None => {
                    return Err(CsvError::Number {
                        path: self.path.clone(),
                        line,
                        column: column_of(records.record(), i),
                        field: i + 1,
                        name: self.header[i].clone(),
                        text: field_text(field),
                    });
                }
            }
        }
        Ok(Some(line))
    }
}

impl Iterator for CsvReader {
    type Item = Result<CsvRow, CsvError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        let mut values = Vec::with_capacity(self.header.len());
        match self.read_row(&mut values) {
            Ok(Some(line)) => Some(Ok(CsvRow { line, values })),
            Ok(None) => None,
            Err(e) => {
                self.failed = true;
                Some(Err(e))
            }
        }
    }
}

/// Read a CSV written by [`write_csv`] (or by anyone following SPEC.md §4) into memory; see
/// [`CsvReader`] for the format and [`CsvReader::read_row`] to stream it instead.
pub fn read_csv(path: &Path) -> Result<SampleTable, CsvError> {
    let mut reader = CsvReader::open(path)?;
    let mut data = Vec::new();
    let mut row = Vec::with_capacity(reader.width());
    while reader.read_row(&mut row)?.is_some() {
        data.extend_from_slice(&row);
    }
    Ok(SampleTable {
        header: reader.header,
        dof: reader.dof,
        data,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    type TestResult = Result<(), Box<dyn std::error::Error>>;

    /// A file written over keeps its permissions (the session saves job files with this
    /// writer: a job made private stays private); a new file gets 0666 less the umask.
    #[cfg(unix)]
    #[test]
    fn a_file_written_over_keeps_its_permissions() -> TestResult {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir()?;
        let path = dir.path().join("job.toml");
        write_atomic(&path, |w| w.write_all(b"a = 1\n"))?;
        fs::set_permissions(&path, fs::Permissions::from_mode(0o600))?;
        write_atomic(&path, |w| w.write_all(b"a = 2\n"))?;
        assert_eq!(fs::metadata(&path)?.permissions().mode() & 0o777, 0o600);
        assert_eq!(fs::read_to_string(&path)?, "a = 2\n");
        fs::set_permissions(&path, fs::Permissions::from_mode(0o640))?;
        write_atomic(&path, |w| w.write_all(b"a = 3\n"))?;
        assert_eq!(fs::metadata(&path)?.permissions().mode() & 0o777, 0o640);
        Ok(())
    }

    /// The names in `dir`, sorted.
    fn entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    const HEADER: [&str; 6] = ["t", "q1", "qd1", "qdd1", "qddd1", "x"];

    #[test]
    fn a_streamed_file_appears_only_on_commit() -> TestResult {
        let dir = tempfile::tempdir()?;
        let target = dir.path().join("traj.csv");
        fs::write(&target, "old")?;
        let mut w = CsvWriter::create(&target, &HEADER)?;
        w.write_row(&[0.0, 1.0, -0.0, 1e-20, 2.5e16, 0.1])?;
        assert_eq!(w.rows(), 1);
        drop(w);
        assert_eq!(fs::read_to_string(&target)?, "old");
        assert_eq!(entries(dir.path()), ["traj.csv"]);

        let mut w = CsvWriter::create(&target, &HEADER)?;
        for k in 0..3 {
            w.write_row(&[k as f64 * 0.5, 1.0, -0.0, 1e-20, 2.5e16, f64::NAN])?;
        }
        w.commit()?;
        assert_eq!(
            fs::read_to_string(&target)?,
            "t,q1,qd1,qdd1,qddd1,x\n0,1,-0,1e-20,2.5e16,NaN\n0.5,1,-0,1e-20,2.5e16,NaN\n\
             1,1,-0,1e-20,2.5e16,NaN\n"
        );
        assert_eq!(entries(dir.path()), ["traj.csv"]);
        Ok(())
    }

    #[test]
    fn a_row_of_the_wrong_width_is_refused() -> TestResult {
        let dir = tempfile::tempdir()?;
        let target = dir.path().join("t.csv");
        let mut w = CsvWriter::create(&target, &HEADER)?;
        w.write_row(&[0.0; 6])?;
        let e = w.write_row(&[0.0; 5]).err().ok_or("expected an error")?;
        assert!(
            matches!(
                e,
                CsvError::FieldCount {
                    line: 3,
                    found: 5,
                    expected: 6,
                    ..
                }
            ),
            "{e:?}"
        );
        let e = w.write_record(["a"]).err().ok_or("expected an error")?;
        assert!(matches!(e, CsvError::FieldCount { found: 1, .. }), "{e:?}");
        Ok(())
    }

    #[test]
    fn text_fields_are_quoted_and_read_back() -> TestResult {
        let dir = tempfile::tempdir()?;
        let target = dir.path().join("events.csv");
        let names = ["plain", "valve, \"A\"", "two\nlines"];
        let mut w = CsvWriter::create(&target, &["name", "sample"])?;
        for (k, name) in names.iter().enumerate() {
            w.write_record([name.to_string(), k.to_string()])?;
        }
        w.commit()?;
        let text = fs::read_to_string(&target)?;
        assert!(text.contains("\n\"valve, \"\"A\"\"\",1\n"), "{text}");
        let mut r = csv::Reader::from_path(&target)?;
        let back: Vec<String> = r
            .records()
            .map(|rec| rec.map(|rec| rec[0].to_string()))
            .collect::<Result<_, _>>()?;
        assert_eq!(back, names);
        Ok(())
    }

    /// Two prepared files over an old pair; `fail` makes the rename of file `fail` fail.
    fn commit_pair(dir: &Path, old: bool, fail: Option<usize>) -> Result<(), CsvError> {
        let (a, b) = (dir.join("a.csv"), dir.join("a.events.csv"));
        if old {
            let _ = fs::write(&a, "old a");
            let _ = fs::write(&b, "old b");
        }
        let mut wa = CsvWriter::create(&a, &["x"])?;
        wa.write_row(&[1.0])?;
        let mut wb = CsvWriter::create(&b, &["name"])?;
        wb.write_record(["e"])?;
        let files = vec![wa.finish()?, wb.finish()?];
        let mut n = 0;
        commit_with(files, |temp, target| {
            n += 1;
            if Some(n) == fail {
                return Err(io::Error::other("injected rename failure"));
            }
            temp.persist(target).map(|_| ()).map_err(|e| e.error)
        })
    }

    #[test]
    fn prepared_files_are_committed_all_or_none() -> TestResult {
        let dir = tempfile::tempdir()?;
        let (a, b) = (dir.path().join("a.csv"), dir.path().join("a.events.csv"));
        // The second rename fails: the first file gets its old content back.
        let e = commit_pair(dir.path(), true, Some(2))
            .err()
            .ok_or("expected an error")?;
        assert!(e.to_string().contains("a.events.csv") && e.to_string().contains("injected"));
        assert_eq!(fs::read_to_string(&a)?, "old a");
        assert_eq!(fs::read_to_string(&b)?, "old b");
        assert_eq!(entries(dir.path()), ["a.csv", "a.events.csv"]);
        // The first fails: nothing changes.
        assert!(commit_pair(dir.path(), true, Some(1)).is_err());
        assert_eq!(fs::read_to_string(&a)?, "old a");
        assert_eq!(entries(dir.path()), ["a.csv", "a.events.csv"]);
        // Without an old pair, a failed second rename removes the first file again.
        fs::remove_file(&a)?;
        fs::remove_file(&b)?;
        assert!(commit_pair(dir.path(), false, Some(2)).is_err());
        assert!(entries(dir.path()).is_empty(), "{:?}", entries(dir.path()));
        // Success: both new, no backups left.
        commit_pair(dir.path(), true, None)?;
        assert_eq!(fs::read_to_string(&a)?, "x\n1\n");
        assert_eq!(fs::read_to_string(&b)?, "name\ne\n");
        assert_eq!(entries(dir.path()), ["a.csv", "a.events.csv"]);
        Ok(())
    }

    #[cfg(unix)]
    #[test]
    fn targets_that_are_not_regular_files_are_refused() -> TestResult {
        let dir = tempfile::tempdir()?;
        let real = dir.path().join("real.csv");
        fs::write(&real, "keep")?;
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink(&real, &link)?;
        let fifo = dir.path().join("fifo.csv");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status()?;
        assert!(made.success());
        let sub = dir.path().join("sub");
        fs::create_dir(&sub)?;
        for (path, words) in [
            (link.as_path(), "symbolic link"),
            (fifo.as_path(), "FIFO"),
            (sub.as_path(), "directory"),
            (Path::new("/dev/null"), "character device"),
            (Path::new("/"), "not a file name"),
        ] {
            let e = CsvWriter::create(path, &HEADER)
                .err()
                .ok_or("expected an error")?;
            assert!(
                matches!(&e, CsvError::Target { reason, .. } if reason.contains(words)),
                "{}: {e}",
                path.display()
            );
            assert!(e.to_string().contains("refusing to write"), "{e}");
        }
        // Nothing was replaced, nothing left behind.
        assert!(fs::symlink_metadata(&link)?.file_type().is_symlink());
        assert_eq!(fs::read_to_string(&real)?, "keep");
        assert_eq!(
            entries(dir.path()),
            ["fifo.csv", "link.csv", "real.csv", "sub"]
        );
        // A target that turned into a link after its file was prepared is refused at commit.
        let late = dir.path().join("late.csv");
        let w = CsvWriter::create(&late, &HEADER)?;
        std::os::unix::fs::symlink(&real, &late)?;
        assert!(matches!(w.commit(), Err(CsvError::Target { .. })));
        assert_eq!(fs::read_to_string(&real)?, "keep");
        Ok(())
    }

    #[test]
    fn the_reader_streams_rows_with_their_lines() -> TestResult {
        let dir = tempfile::tempdir()?;
        let path = dir.path().join("in.csv");
        fs::write(
            &path,
            "\n  \nt, q1,qd1,qdd1,qddd1\r\n0,1,2,3,4\r\n\n 0.5 ,\"1\",2,3,4\n1,1,2,x,4\n2,1,2,3,4\n",
        )?;
        let mut r = CsvReader::open(&path)?;
        assert_eq!((r.dof(), r.width()), (1, 5));
        assert_eq!(r.header()[1], "q1");
        let mut row = Vec::new();
        assert_eq!(r.read_row(&mut row)?, Some(4));
        assert_eq!(row, [0.0, 1.0, 2.0, 3.0, 4.0]);
        let rows: Vec<_> = r.collect();
        assert_eq!(rows.len(), 2, "the iterator ends after the error: {rows:?}");
        assert!(matches!(&rows[0], Ok(CsvRow { line: 6, values }) if values[0] == 0.5));
        assert!(
            matches!(&rows[1], Err(CsvError::Number { line: 7, column: 7, field: 4, name, text, .. })
                if name == "qdd1" && text == "x"),
            "{rows:?}"
        );
        // A quoted line break inside a field: the lines after it are still counted exactly.
        fs::write(
            &path,
            "\u{feff}t,q1,qd1,qdd1,qddd1,\"x\ny\"\n0,1,2,3,4,5\n1,1,2,3,4,z\n",
        )?;
        let mut r = CsvReader::open(&path)?;
        assert_eq!(
            r.header()[0],
            "t",
            "a byte order mark is not part of the name"
        );
        assert_eq!(r.header()[5], "x\ny");
        assert_eq!(r.read_row(&mut row)?, Some(3));
        assert!(matches!(
            r.read_row(&mut row),
            Err(CsvError::Number {
                line: 4,
                field: 6,
                ..
            })
        ));
        Ok(())
    }
}
