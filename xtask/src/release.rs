//! What names a release: the version from Cargo.toml, the commit and its time,
//! and the compiler. Every archive's entries carry the commit's time, so two
//! builds of one commit write the same bytes.

use std::process::Command;
use std::sync::OnceLock;

use crate::{Result, root};

/// The workspace's version (xtask takes it from `[workspace.package]`).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// 1980-01-01, the earliest time a zip entry can hold: archives built outside a
/// git checkout, without `SOURCE_DATE_EPOCH`.
const ZIP_EPOCH: i64 = 315_532_800;

/// The time every archive entry carries, in seconds since 1970: `SOURCE_DATE_EPOCH`
/// when set (the reproducible-builds convention), else the commit's time.
pub fn source_time() -> i64 {
    static TIME: OnceLock<i64> = OnceLock::new();
    *TIME.get_or_init(|| {
        std::env::var("SOURCE_DATE_EPOCH")
            .ok()
            .and_then(|s| s.trim().parse().ok())
            .or_else(|| git(&["log", "-1", "--format=%ct"]).ok()?.parse().ok())
            .unwrap_or(ZIP_EPOCH)
            .max(ZIP_EPOCH)
    })
}

/// `time` as a zip entry's modification time (UTC: zip stores no zone).
pub fn zip_time(time: i64) -> zip::DateTime {
    let t =
        time::OffsetDateTime::from_unix_timestamp(time).unwrap_or(time::OffsetDateTime::UNIX_EPOCH);
    zip::DateTime::from_date_and_time(
        t.year().clamp(1980, 2107) as u16,
        t.month() as u8,
        t.day(),
        t.hour(),
        t.minute(),
        t.second(),
    )
    .unwrap_or_default()
}

/// The commit a release is built from.
pub struct Commit {
    pub id: String,
    /// Whether the working tree differs from it (tracked files only).
    pub dirty: bool,
}

pub fn commit() -> Result<Commit> {
    Ok(Commit {
        id: git(&["rev-parse", "HEAD"])?,
        dirty: !git(&["status", "--porcelain", "--untracked-files=no"])?.is_empty(),
    })
}

/// `rustc --version` of the workspace's toolchain.
pub fn rustc() -> Result<String> {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    output(Command::new(rustc).arg("--version"))
}

fn git(args: &[&str]) -> Result<String> {
    output(Command::new("git").args(args).current_dir(root()))
}

/// A command's standard output, trimmed, or why it failed.
pub fn output(cmd: &mut Command) -> Result<String> {
    let shown = format!("{cmd:?}").replace('"', "");
    let out = cmd
        .output()
        .map_err(|e| format!("cannot start {shown}: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "{shown} failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_owned())
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_wheel_has_the_workspace_version() {
        let pyproject =
            std::fs::read_to_string(crate::root().join("python/pyproject.toml")).unwrap();
        let version = pyproject
            .lines()
            .find_map(|l| l.strip_prefix("version = \""))
            .and_then(|v| v.strip_suffix('"'));
        assert_eq!(
            version,
            Some(super::VERSION),
            "python/pyproject.toml's version must be Cargo.toml's"
        );
    }

    #[test]
    fn an_entry_time_is_the_commit_time_in_utc() {
        let t = super::zip_time(1_798_160_687); // 2026-12-25 01:04:47 UTC
        assert_eq!(
            (t.year(), t.month(), t.day(), t.hour(), t.minute()),
            (2026, 12, 25, 1, 4)
        );
    }
}
