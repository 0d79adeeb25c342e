//! Compile-time errors of `robot!`: every problem in a robot file is a compile error at the
//! macro call naming the file, the line and what is wrong.
//!
//! The cases live in `tests/ui/` (`*.rs` with their expected `*.stderr`; regenerate with
//! `TRYBUILD=overwrite`), the robot files they read in `tests/ui/robots/`.
//!
//! trybuild compiles each case as a binary of a crate it generates in its project directory
//! `<target>/tests/trybuild/trajgen-integration/`, so that is the `CARGO_MANIFEST_DIR` the macro
//! resolves robot paths against — wherever the target directory is. Before trybuild runs, the
//! test therefore copies `tests/ui/robots/` to `robots/` of that project directory, and the
//! cases name their files `robots/…`: the same source, and the same messages, under any target
//! directory (`CARGO_TARGET_DIR`, `build.target-dir`).
//!
//! The project directory is found as trybuild finds it: the target directory `cargo metadata`
//! reports, then `tests/trybuild/<package>`. Should a later trybuild put its project elsewhere,
//! no case finds its robot file and the test fails (it cannot pass by reading nothing).
//!
//! The alternative of absolute robot paths does not give stable expectations: trybuild
//! replaces this crate's directory by `$DIR` in the messages, but the `^^^` under the path
//! literal keeps the literal's length, which then depends on where the checkout is.

use std::error::Error;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The folder of the ui cases' robot files, in this crate.
fn source_robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("ui")
        .join("robots")
}

/// trybuild's project directory for this crate: `<target>/tests/trybuild/<package>/`, with
/// the target directory that `cargo metadata` reports (what trybuild itself runs).
fn trybuild_project() -> Result<PathBuf, Box<dyn Error>> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let output = Command::new(cargo)
        .args(["metadata", "--no-deps", "--format-version=1"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()?;
    if !output.status.success() {
        return Err(format!(
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&output.stderr)
        )
        .into());
    }
    let metadata: serde_json::Value = serde_json::from_slice(&output.stdout)?;
    let target = metadata["target_directory"]
        .as_str()
        .ok_or("cargo metadata gives no target_directory")?;
    Ok(Path::new(target)
        .join("tests")
        .join("trybuild")
        .join(env!("CARGO_PKG_NAME")))
}

/// Make `to` hold exactly the files of `from` (a flat folder): each file whose content differs
/// is replaced (written aside, then renamed, so a concurrent run never reads half a file), and
/// files `from` no longer has are removed, so no case can pass on a stale copy (another run's
/// `*.tmp` files are left to it). Unchanged files
/// are left alone (their times too: the cases' dependency on them does not change).
fn mirror_files(from: &Path, to: &Path) -> Result<(), Box<dyn Error>> {
    fs::create_dir_all(to)?;
    let mut names = Vec::new();
    for entry in fs::read_dir(from)? {
        let entry = entry?;
        if !entry.file_type()?.is_file() {
            return Err(format!("{}: expected only files", entry.path().display()).into());
        }
        let name = entry.file_name();
        let content = fs::read(entry.path())?;
        let target = to.join(&name);
        if fs::read(&target).ok().as_deref() != Some(content.as_slice()) {
            let mut aside = name.clone();
            aside.push(format!(".{}.tmp", std::process::id()));
            let aside = to.join(aside);
            fs::write(&aside, &content)?;
            fs::rename(&aside, &target)?;
        }
        names.push(name);
    }
    if names.is_empty() {
        return Err(format!("{}: no robot files", from.display()).into());
    }
    for entry in fs::read_dir(to)? {
        let entry = entry?;
        let name = entry.file_name();
        let aside = name.to_string_lossy().ends_with(".tmp");
        if !names.contains(&name) && !aside && entry.file_type()?.is_file() {
            fs::remove_file(entry.path())?;
        }
    }
    Ok(())
}

#[test]
fn robot_macro_errors() -> Result<(), Box<dyn Error>> {
    let project = trybuild_project()?;
    mirror_files(&source_robots(), &project.join("robots"))?;
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/*.rs");
    t.pass("ui/pass/*.rs");
    // trybuild runs the cases when `t` is dropped, and panics if any fails.
    drop(t);
    Ok(())
}
