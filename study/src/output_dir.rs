//! An output directory that a command shares with others but replaces only its
//! own part of: `quadleg study` writes `results/`, `quadleg map` writes
//! `results/map/` inside it, and a user may keep notes beside both.
//!
//! A command's files live in a *generation*, a hidden directory of their own;
//! `OUT/.quadleg-<command>` is a symbolic link to the current one, and each of the
//! command's top-level entries is a fixed link through it:
//!
//! ```text
//! OUT/report.md         -> .quadleg-study/report.md
//! OUT/.quadleg-study    -> .quadleg-study.18c3…-4711       (the current generation)
//! OUT/.quadleg-study.18c3…-4711/{report.md, …, quadleg-output.json}
//! ```
//!
//! A run writes a new generation (`….partial` while it is written), then makes
//! it current by renaming one link over another, which POSIX makes atomic. A
//! command killed at any moment therefore leaves the previous output or the new
//! one, whole. It replaces an entry only where the entry is its own link; it
//! refuses, before any run, an `OUT` that is a file or that holds one of its entry
//! names written by someone else. The manifest `quadleg-output.json` in each
//! generation lists what it holds.

use std::fs;
use std::io::ErrorKind;
use std::os::unix::fs::symlink;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::Error;

/// The manifest's name inside a generation.
pub const MANIFEST: &str = "quadleg-output.json";

/// What a generation holds, written last into it.
#[derive(Debug, Serialize, Deserialize)]
pub struct Manifest {
    /// The command that wrote it: `study` or `map`.
    pub command: String,
    /// The program and version.
    pub generator: String,
    /// Its top-level entries, each linked from the output directory.
    pub entries: Vec<String>,
    /// Every file, by path relative to the generation, with its size in bytes.
    pub files: std::collections::BTreeMap<String, u64>,
}

/// One command's output being written into `out`. Files go into [`Output::dir`];
/// [`Output::commit`] makes them the current output. Dropped uncommitted, the
/// partial generation is removed and the previous output stays as it was.
pub struct Output {
    out: PathBuf,
    command: &'static str,
    id: String,
    staging: PathBuf,
    /// Held for the whole run, so two runs of one command into one directory
    /// cannot interleave.
    _lock: fs::File,
    committed: bool,
}

impl Output {
    /// Checks `out` for `command`'s `entries` and creates the staging generation.
    /// Refuses, having changed nothing, when `out` is not a directory or holds one
    /// of the entries written by someone else.
    pub fn begin(out: &Path, command: &'static str, entries: &[&str]) -> Result<Self, Error> {
        match fs::metadata(out) {
            Ok(m) if !m.is_dir() => {
                return Err(in_the_way(
                    out,
                    "is a file, not a directory; --out names the directory to write into. Nothing was run or changed."
                        .into(),
                ));
            }
            Ok(_) => check_entries(out, command, entries)?,
            Err(e) if e.kind() == ErrorKind::NotFound => {}
            Err(e) => return Err(Error::io("inspect the output directory", out)(e)),
        }
        fs::create_dir_all(out).map_err(Error::io("create the output directory", out))?;
        let lock_path = out.join(format!(".quadleg-{command}.lock"));
        let lock = fs::File::options()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&lock_path)
            .map_err(Error::io("create the lock file", &lock_path))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(fs::TryLockError::WouldBlock) => {
                return Err(in_the_way(
                    out,
                    format!(
                        "another `quadleg {command}` is writing here; wait for it or choose another --out"
                    ),
                ));
            }
            Err(fs::TryLockError::Error(e)) => {
                return Err(Error::io("lock", &lock_path)(e));
            }
        }
        // Checked again under the lock: the directory may have changed meanwhile.
        check_entries(out, command, entries)?;
        remove_stale(out, command)?;
        let id = generation_id();
        let staging = out.join(format!(".quadleg-{command}.{id}.partial"));
        fs::create_dir(&staging).map_err(Error::io("create the staging directory", &staging))?;
        Ok(Self {
            out: out.to_path_buf(),
            command,
            id,
            staging,
            _lock: lock,
            committed: false,
        })
    }

    /// Where this run's files go until [`Output::commit`].
    pub fn dir(&self) -> &Path {
        &self.staging
    }

    /// Writes the manifest and makes this run's files the current output, then
    /// removes the previous generation and any entry link it alone had.
    pub fn commit(mut self) -> Result<(), Error> {
        let manifest = self.manifest()?;
        let path = self.staging.join(MANIFEST);
        let text = serde_json::to_string_pretty(&manifest)? + "\n";
        fs::write(&path, text).map_err(Error::io("write", &path))?;

        let name = format!(".quadleg-{}.{}", self.command, self.id);
        let generation = self.out.join(&name);
        fs::rename(&self.staging, &generation).map_err(Error::io(
            "move the finished output into place at",
            &generation,
        ))?;
        self.committed = true;

        let current = self.out.join(current_name(self.command));
        let previous = fs::read_link(&current).ok();
        let previous_entries = previous
            .as_ref()
            .and_then(|p| read_manifest(&self.out.join(p)))
            .map(|m| m.entries)
            .unwrap_or_default();
        // Entry links first: until the current link moves they point at the
        // previous generation (or at nothing, on a first run).
        for entry in &manifest.entries {
            let link = self.out.join(entry);
            match fs::symlink_metadata(&link) {
                Ok(_) if is_own_link(&link, self.command, entry) => {}
                Ok(_) => {
                    return Err(in_the_way(
                        &self.out,
                        format!(
                            "`{entry}` appeared here while the command ran; the new output is kept in {name}"
                        ),
                    ));
                }
                Err(_) => symlink(entry_target(self.command, entry), &link)
                    .map_err(Error::io("link", &link))?,
            }
        }
        // The switch: one rename of a new link over the current one.
        let next = self.out.join(format!("{name}.link"));
        symlink(&name, &next).map_err(Error::io("link", &next))?;
        fs::rename(&next, &current).map_err(Error::io("switch the current output at", &current))?;

        for entry in previous_entries
            .iter()
            .filter(|e| !manifest.entries.contains(e))
        {
            let link = self.out.join(entry);
            if is_own_link(&link, self.command, entry) {
                fs::remove_file(&link).map_err(Error::io("remove the stale link", &link))?;
            }
        }
        if let Some(previous) = previous {
            let dir = self.out.join(previous);
            if is_generation(&dir, self.command) {
                fs::remove_dir_all(&dir).map_err(Error::io("remove the previous output", &dir))?;
            }
        }
        Ok(())
    }

    /// The manifest of what the staging directory holds now.
    fn manifest(&self) -> Result<Manifest, Error> {
        let mut entries = Vec::new();
        let mut files = std::collections::BTreeMap::new();
        for entry in read_dir_sorted(&self.staging)? {
            let name = entry.to_string_lossy().into_owned();
            list_files(&self.staging.join(&entry), &name, &mut files)?;
            entries.push(name);
        }
        Ok(Manifest {
            command: self.command.into(),
            generator: concat!("quadleg ", env!("CARGO_PKG_VERSION")).into(),
            entries,
            files,
        })
    }
}

impl Drop for Output {
    fn drop(&mut self) {
        if !self.committed {
            // Ours alone: the partial generation of a run that failed.
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

/// The manifest of the current output of `command` in `out`, if there is one.
pub fn current(out: &Path, command: &str) -> Option<Manifest> {
    read_manifest(&out.join(current_name(command)))
}

fn current_name(command: &str) -> String {
    format!(".quadleg-{command}")
}

fn entry_target(command: &str, entry: &str) -> PathBuf {
    Path::new(&current_name(command)).join(entry)
}

fn is_own_link(link: &Path, command: &str, entry: &str) -> bool {
    fs::read_link(link).is_ok_and(|t| t == entry_target(command, entry))
}

fn read_manifest(generation: &Path) -> Option<Manifest> {
    let text = fs::read_to_string(generation.join(MANIFEST)).ok()?;
    serde_json::from_str(&text).ok()
}

/// A finished generation of `command`'s: a real directory whose manifest says so.
fn is_generation(dir: &Path, command: &str) -> bool {
    fs::symlink_metadata(dir).is_ok_and(|m| m.is_dir())
        && read_manifest(dir).is_some_and(|m| m.command == command)
}

/// Refuses `out` when an entry name `command` writes is taken by something else.
fn check_entries(out: &Path, command: &str, entries: &[&str]) -> Result<(), Error> {
    let current = out.join(current_name(command));
    let mut taken = Vec::new();
    if fs::symlink_metadata(&current).is_ok_and(|m| !m.file_type().is_symlink()) {
        taken.push(format!("`{}` (not a link)", current_name(command)));
    }
    for entry in entries {
        let path = out.join(entry);
        if fs::symlink_metadata(&path).is_err() || is_own_link(&path, command, entry) {
            continue;
        }
        let owner = fs::read_link(&path).ok().and_then(|t| {
            let first = t.components().next()?.as_os_str().to_str()?.to_owned();
            first.strip_prefix(".quadleg-").map(str::to_owned)
        });
        taken.push(match owner {
            Some(other) => format!("`{entry}` (the `quadleg {other}` output's)"),
            None => format!("`{entry}`"),
        });
    }
    if taken.is_empty() {
        return Ok(());
    }
    Err(in_the_way(
        out,
        format!(
            "already holds {} that `quadleg {command}` did not write here, and it replaces only its own output. Nothing was run or changed: choose another --out, or move {} away.",
            taken.join(", "),
            if taken.len() == 1 { "it" } else { "them" }
        ),
    ))
}

/// Removes what killed runs of `command` left: partial generations, and finished
/// ones that are not current. The caller holds the lock, so none is in use.
fn remove_stale(out: &Path, command: &str) -> Result<(), Error> {
    let prefix = format!(".quadleg-{command}.");
    let current = fs::read_link(out.join(current_name(command))).ok();
    for name in read_dir_sorted(out)? {
        let Some(rest) = name.to_str().and_then(|n| n.strip_prefix(&prefix)) else {
            continue;
        };
        let path = out.join(&name);
        let stale = if rest.ends_with(".partial") {
            fs::symlink_metadata(&path).is_ok_and(|m| m.is_dir())
        } else if rest.ends_with(".link") {
            fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_symlink())
        } else {
            current.as_deref() != Some(Path::new(&name)) && is_generation(&path, command)
        };
        if stale {
            let removed = if rest.ends_with(".link") {
                fs::remove_file(&path)
            } else {
                fs::remove_dir_all(&path)
            };
            removed.map_err(Error::io("remove the leftover of a killed run at", &path))?;
        }
    }
    Ok(())
}

fn read_dir_sorted(dir: &Path) -> Result<Vec<std::ffi::OsString>, Error> {
    let mut names = fs::read_dir(dir)
        .map_err(Error::io("list", dir))?
        .map(|e| e.map(|e| e.file_name()))
        .collect::<Result<Vec<_>, _>>()
        .map_err(Error::io("list", dir))?;
    names.sort();
    Ok(names)
}

fn list_files(
    path: &Path,
    name: &str,
    files: &mut std::collections::BTreeMap<String, u64>,
) -> Result<(), Error> {
    let meta = fs::symlink_metadata(path).map_err(Error::io("inspect", path))?;
    if meta.is_dir() {
        for child in read_dir_sorted(path)? {
            let child_name = format!("{name}/{}", child.to_string_lossy());
            list_files(&path.join(&child), &child_name, files)?;
        }
    } else {
        files.insert(name.to_owned(), meta.len());
    }
    Ok(())
}

/// Unique per run: the time in nanoseconds and the process id.
fn generation_id() -> String {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    format!("{nanos:x}-{}", std::process::id())
}

fn in_the_way(out: &Path, reason: String) -> Error {
    Error::OutputInTheWay {
        out: out.to_path_buf(),
        reason,
    }
}
