//! Compile-time errors of `robot!`: every problem in a robot file is a compile error at the
//! macro call naming the file, the line and what is wrong.
//!
//! The cases live in `tests/ui/` (`*.rs` with their expected `*.stderr`; regenerate with
//! `TRYBUILD=overwrite`), the robot files they read in `tests/ui/robots/`.
//!
//! trybuild compiles each case as a binary of a generated crate in
//! `<target>/tests/trybuild/trajgen-integration/`, so that is the `CARGO_MANIFEST_DIR` the macro
//! resolves robot paths against. The cases therefore name their robot files as
//! `../../../../tests/ui/robots/…`, which leads back to this crate from the default target
//! directory `<workspace>/target`. With another target directory the paths cannot resolve, and
//! the test says so and does nothing rather than fail with misleading errors.

use std::path::{Path, PathBuf};
use std::process::Command;

/// What the ui cases write in front of their robot file names.
const UI_PREFIX: &str = "../../../../tests/ui/robots";

/// The target directory cargo (and so trybuild) uses for this workspace.
fn target_directory() -> Option<PathBuf> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let output = Command::new(cargo)
        .args(["metadata", "--no-deps", "--format-version=1"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()?;
    let metadata: serde_json::Value = serde_json::from_slice(&output.stdout).ok()?;
    metadata["target_directory"].as_str().map(PathBuf::from)
}

/// Whether `UI_PREFIX`, seen from trybuild's project directory, is this crate's `ui/robots`.
fn ui_paths_resolve() -> bool {
    let Some(target) = target_directory() else {
        return false;
    };
    let project = target
        .join("tests")
        .join("trybuild")
        .join(env!("CARGO_PKG_NAME"));
    let expected = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("ui")
        .join("robots");
    // Resolve `..` lexically: the project directory may not exist before the first run.
    let mut resolved = project;
    for part in Path::new(UI_PREFIX).components() {
        match part {
            std::path::Component::ParentDir => {
                resolved.pop();
            }
            other => resolved.push(other),
        }
    }
    match (resolved.canonicalize(), expected.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

#[test]
fn robot_macro_errors() {
    if !ui_paths_resolve() {
        eprintln!(
            "skipping the robot! ui tests: they expect the default target directory \
             <workspace>/target (the cases name robot files as {UI_PREFIX}/…)"
        );
        return;
    }
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/*.rs");
    t.pass("ui/pass/*.rs");
}
