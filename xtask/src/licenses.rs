//! The licences of the Rust crates each shipped artefact links, gathered by
//! cargo-about from the crates' own licence files and kept in
//! `licenses/<package>.md`: `cargo xtask generate` rewrites them, and every
//! archive carries the ones it links.
//!
//! The lists follow from Cargo.lock (which crates, at which versions, each package
//! links) and cargo-about's settings, so `licenses/inputs.sha256` records those
//! files' hash: `cargo xtask test` fails when it is not today's, without building
//! cargo-about, and `cargo xtask dist --check` regenerates every list and
//! compares.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use sha2::{Digest, Sha256};

use crate::{Result, root, run, target_dir};

/// cargo-about, pinned: installed from crates.io into `target/tools/`.
const ABOUT_VERSION: &str = "0.9.3";

/// Each shipped package, with its directory: the FMUs' libraries and the robot
/// bundle's four binaries.
pub const SHIPPED: [(&str, &str); 6] = [
    ("quadleg-fmu", "fmu"),
    ("quadleg-plant-fmu", "plant-fmu"),
    ("quadleg-study", "study"),
    ("quadleg-run", "run"),
    ("quadleg-plant", "plant"),
    ("quadleg-bridge", "bridge"),
];

/// The project's own licences, at the root and in every archive.
pub const OWN: [&str; 2] = ["LICENSE-MIT", "LICENSE-APACHE"];

/// `licenses/<package>.md`, the tracked third-party list of `package`.
pub fn tracked(package: &str) -> PathBuf {
    root().join("licenses").join(format!("{package}.md"))
}

/// The archive entries of the licences that cover `packages`: the project's own
/// two files and each package's third-party list, under `dir`.
pub fn entries(dir: &str, packages: &[&str]) -> Result<Vec<(String, Vec<u8>)>> {
    let mut out = Vec::new();
    for name in OWN {
        out.push((format!("{dir}{name}"), read(&root().join(name))?));
    }
    for package in packages {
        out.push((
            format!("{dir}THIRD-PARTY-{package}.md"),
            read(&tracked(package))?,
        ));
    }
    Ok(out)
}

fn read(path: &Path) -> Result<Vec<u8>> {
    fs::read(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// The third-party list of every shipped package, as cargo-about writes it now.
fn generated() -> Result<Vec<(String, String)>> {
    let about = install()?;
    let root = root();
    SHIPPED
        .iter()
        .map(|(package, dir)| {
            let out = target_dir(&root)
                .join("tools")
                .join(format!("{package}.md"));
            run(Command::new(&about)
                .args(["generate", "--locked", "--manifest-path"])
                .arg(root.join(dir).join("Cargo.toml"))
                .arg("-c")
                .arg(root.join("licenses/about.toml"))
                .arg(root.join("licenses/about.hbs"))
                .arg("-o")
                .arg(&out)
                .current_dir(&root))?;
            let text = fs::read_to_string(&out).map_err(|e| format!("{}: {e}", out.display()))?;
            Ok((package.to_string(), text))
        })
        .collect()
}

/// What the lists are made from, hashed: Cargo.lock and cargo-about's settings.
const INPUTS: [&str; 3] = ["Cargo.lock", "licenses/about.toml", "licenses/about.hbs"];

fn inputs_hash() -> Result<String> {
    let mut text = String::new();
    for name in INPUTS {
        let bytes = read(&root().join(name))?;
        let sum: String = Sha256::digest(&bytes)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        text.push_str(&format!("{sum}  {name}\n"));
    }
    Ok(text)
}

fn stamp() -> PathBuf {
    root().join("licenses/inputs.sha256")
}

/// Rewrites the tracked lists and their inputs' hash (`cargo xtask generate`).
pub fn refresh() -> Result {
    for (package, text) in generated()? {
        crate::refresh(&tracked(&package), &text)?;
    }
    crate::refresh(&stamp(), &inputs_hash()?)
}

/// Fails when Cargo.lock or cargo-about's settings changed since the lists were
/// generated.
pub fn check_inputs() -> Result {
    let now = inputs_hash()?;
    if fs::read_to_string(stamp()).ok().as_deref() == Some(now.as_str()) {
        return Ok(());
    }
    Err(format!(
        "the third-party licence lists in licenses/ were made from another Cargo.lock or about.toml (licenses/inputs.sha256 differs from:\n{now}); run `cargo xtask generate` and commit them"
    ))
}

/// Fails when a tracked list differs from what cargo-about gives for today's
/// Cargo.lock, naming the stale files.
pub fn check() -> Result {
    check_inputs()?;
    let stale: Vec<String> = generated()?
        .into_iter()
        .filter(|(package, text)| {
            fs::read_to_string(tracked(package)).ok().as_deref() != Some(text.as_str())
        })
        .map(|(package, _)| tracked(&package).display().to_string())
        .collect();
    if stale.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "the third-party licence lists are stale (the dependencies changed): {}; run `cargo xtask generate` and commit them",
            stale.join(", ")
        ))
    }
}

/// cargo-about, installed into `target/tools/` when missing or of another version.
fn install() -> Result<PathBuf> {
    crate::cargo_install(
        "tools",
        "cargo-about",
        ABOUT_VERSION,
        "cargo-about",
        |cmd| {
            cmd.args(["--features", "cli"]);
        },
    )
}
