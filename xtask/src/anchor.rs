//! The anchor of the kernel's benchmark (docs/performance.md, "The batched
//! kernel"): commit 4bc3941, the model before the portable math and the
//! batch, built in a git worktree of its own under target/, so that
//! `bench_kernel.py` times it beside this tree in one run.

use std::path::PathBuf;
use std::process::Command;

use super::{BUILD_QUADLEG, Result, root, run};

/// The commit the kernel's goals are measured against.
pub const COMMIT: &str = "4bc3941";

/// The anchor's `quadleg` and its host-only controller FMU, built on first use.
pub fn build() -> Result<(PathBuf, PathBuf)> {
    let dir = root().join("target/anchor-4bc3941");
    if !dir.join(".git").exists() {
        // A worktree this command makes, in the build directory, at a fixed commit.
        run(Command::new("git")
            .args(["worktree", "add", "--detach"])
            .arg(&dir)
            .arg(COMMIT)
            .current_dir(root()))?;
    }
    let cargo = || {
        let mut c = Command::new("cargo");
        c.current_dir(&dir).env_remove("CARGO_TARGET_DIR");
        c
    };
    run(cargo().args(BUILD_QUADLEG))?;
    run(cargo().args(["xtask", "fmu", "--host-only"]))?;
    Ok((
        dir.join("target/release/quadleg"),
        dir.join("target/fmu/QuadLegController.fmu"),
    ))
}
