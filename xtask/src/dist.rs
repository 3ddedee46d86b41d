//! `cargo xtask dist`: the release, in `dist/`, as docs/deploy.md describes it.
//!
//! - the FMUs (controller and plant, FMI 2.0 and 3.0) and the SSP, each with its
//!   three platforms, as `cargo xtask fmu` packages them;
//! - per Linux target, the robot bundle `quadleg-<version>-<target>.tar.gz`;
//! - the wheel `quadleg-<version>-py3-none-any.whl`, carrying the controller FMU;
//! - the project's licences, `manifest.json` and `SHA256SUMS` over every file.
//!
//! One commit gives the same bytes from any directory: binaries are stripped of
//! their debug sections (the only place a build's directory lands) and of the
//! linker's build id (a hash over those sections); every archive entry carries
//! the commit's time, in a fixed order, with fixed owners and modes.
//!
//! The new release is written beside the old one and swapped in with one
//! `renameat2(RENAME_EXCHANGE)`, so a killed run leaves the old `dist/` or the new
//! one, whole; a directory that is not a release is never touched.

use std::collections::BTreeMap;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use quadleg_fmi::Platform;
use serde_json::{Value, json};
use sha2::{Digest, Sha256};

use crate::package::Built;
use crate::release::{self, VERSION};
use crate::{Result, cargo, debian, licenses, root, run, target_dir};

/// The manifest's name, and the mark of a directory this command wrote.
pub const MANIFEST: &str = "manifest.json";
/// The manifest's `format`: a release directory of this layout.
const FORMAT: &str = "quadleg-dist/1";

/// The robot bundle's executables.
pub const BINARIES: [&str; 4] = ["quadleg", "quadleg-plant", "quadleg-run", "quadleg-bridge"];
/// Their packages, whose third-party licences the bundle carries.
const BINARY_PACKAGES: [&str; 4] = [
    "quadleg-study",
    "quadleg-plant",
    "quadleg-run",
    "quadleg-bridge",
];

/// The systemd units, tracked in `deploy/systemd/`.
pub const UNITS: [&str; 3] = [
    "quadleg-plant.service",
    "quadleg-run.service",
    "quadleg-bridge.service",
];

/// The zenoh configs the bundle carries, each a marked block of docs/telemetry.md.
const ZENOH_CONFIGS: [&str; 3] = ["router.json5", "robot.json5", "robot-tls.json5"];

/// setuptools, pinned, so that one commit gives one wheel.
const SETUPTOOLS: &str = "setuptools==80.9.0";

/// One file of the release: its path under the release (or an archive), its
/// bytes and whether it is executable.
struct File {
    path: String,
    bytes: Vec<u8>,
    executable: bool,
}

impl File {
    fn new(path: impl Into<String>, bytes: Vec<u8>) -> Self {
        Self {
            path: path.into(),
            bytes,
            executable: false,
        }
    }
}

/// Writes the release to `out` from the packaged FMUs `built` (every platform),
/// with a robot bundle for each of `robots`, and returns the manifest.
pub fn write(out: &Path, robots: &[Platform], built: &[Built]) -> Result<Value> {
    check_replaceable(out)?;
    let commit = release::commit()?;
    if commit.dirty {
        eprintln!(
            "xtask: warning: the working tree differs from {}; the manifest says so (\"dirty\": true)",
            commit.id
        );
    }
    let fmu_dir = target_dir(&root()).join("fmu");
    let mut files = Vec::new();
    let mut fmus = Vec::new();
    for (name, fmi) in [
        ("QuadLegController.fmu", 2),
        ("QuadLegPlant.fmu", 2),
        ("fmi3/QuadLegController.fmu", 3),
        ("fmi3/QuadLegPlant.fmu", 3),
        ("QuadLegSystem.ssp", 0),
    ] {
        files.push(File::new(name, read(&fmu_dir.join(name))?));
        if fmi != 0 {
            fmus.push(fmu_entry(name, fmi, built)?);
        }
    }
    let mut binaries = Vec::new();
    for &platform in robots {
        let (bundle, described) = robot_bundle(platform, &files)?;
        binaries.extend(described);
        files.push(bundle);
    }
    files.push(wheel(&files)?);
    for name in licenses::OWN {
        files.push(File::new(name, read(&root().join(name))?));
    }
    let manifest = json!({
        "format": FORMAT,
        "name": "quadleg",
        "version": VERSION,
        "commit": commit.id,
        "dirty": commit.dirty,
        "source_time": release::source_time(),
        "rustc": release::rustc()?,
        "binaries": binaries,
        "fmus": fmus,
        "ssp": "QuadLegSystem.ssp",
        "wheel": wheel_name(),
    });
    let mut text = serde_json::to_string_pretty(&manifest).map_err(|e| e.to_string())?;
    text.push('\n');
    files.push(File::new(MANIFEST, text.into_bytes()));
    files.sort_by(|a, b| a.path.cmp(&b.path));
    let sums: String = files
        .iter()
        .map(|f| format!("{}  {}\n", hex(&Sha256::digest(&f.bytes)), f.path))
        .collect();
    files.push(File::new("SHA256SUMS", sums.into_bytes()));
    replace(out, &files)?;
    eprintln!("xtask: wrote {} ({} files)", out.display(), files.len());
    Ok(manifest)
}

/// The manifest entry of a packaged FMU: its FMI version, GUID (FMI 3.0's
/// instantiation token) and platforms.
fn fmu_entry(name: &str, fmi: u8, built: &[Built]) -> Result<Value> {
    let identifier = Path::new(name)
        .file_stem()
        .and_then(|s| s.to_str())
        .expect("a file name");
    let b = built
        .iter()
        .find(|b| b.spec.identifier == identifier)
        .ok_or_else(|| format!("{identifier} was not packaged"))?;
    let (description, key) = match fmi {
        2 => (b.description.clone(), "guid"),
        _ => {
            let path = b.staging.join("fmi3/modelDescription.xml");
            (
                fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?,
                "instantiationToken",
            )
        }
    };
    let guid = attribute(&description, key)
        .ok_or_else(|| format!("{name}: the model description has no {key}"))?;
    let platforms: Vec<&str> = b
        .libraries
        .iter()
        .map(|(p, _)| match fmi {
            2 => p.fmi2_folder(),
            _ => p.fmi3_folder(),
        })
        .collect();
    Ok(json!({
        "file": name,
        "fmi": if fmi == 2 { "2.0" } else { "3.0" },
        "guid": guid,
        "platforms": platforms,
    }))
}

/// The value of the first `key="…"` in an XML text.
fn attribute<'a>(xml: &'a str, key: &str) -> Option<&'a str> {
    let start = xml.find(&format!(" {key}=\""))? + key.len() + 3;
    let len = xml[start..].find('"')?;
    Some(&xml[start..start + len])
}

/// `quadleg-<version>-<target>.tar.gz` and its binaries' manifest entries.
fn robot_bundle(platform: Platform, release_files: &[File]) -> Result<(File, Vec<Value>)> {
    let triple = platform.rust_target();
    let top = format!("quadleg-{VERSION}-{triple}");
    let name = format!("{top}.tar.gz");
    let built = build_binaries(platform)?;
    let mut files = Vec::new();
    let mut described = Vec::new();
    for (bin, path) in BINARIES.iter().zip(built) {
        let bytes = strip(platform, &path)?;
        described.push(json!({
            "file": name,
            "path": format!("bin/{bin}"),
            "target": triple,
            "glibc": highest_glibc(&bytes)?,
        }));
        files.push(File {
            path: format!("bin/{bin}"),
            bytes,
            executable: true,
        });
    }
    let share = "share/quadleg";
    for f in release_files.iter().filter(|f| f.path.ends_with(".fmu")) {
        files.push(File::new(format!("{share}/{}", f.path), f.bytes.clone()));
    }
    files.push(File::new(
        format!("{share}/quadleg_leg.urdf"),
        read(&root().join("urdf/quadleg_leg.urdf"))?,
    ));
    let telemetry = fs::read_to_string(root().join("docs/telemetry.md"))
        .map_err(|e| format!("docs/telemetry.md: {e}"))?;
    for config in ZENOH_CONFIGS {
        let text = example(&telemetry, config)
            .ok_or_else(|| format!("docs/telemetry.md has no example block `{config}`"))?;
        files.push(File::new(
            format!("{share}/zenoh/{config}"),
            text.into_bytes(),
        ));
    }
    for unit in UNITS {
        files.push(File::new(
            format!("{share}/systemd/{unit}"),
            read(&root().join("deploy/systemd").join(unit))?,
        ));
    }
    files.push(File::new("README.md", read(&root().join("README.md"))?));
    files.push(File::new(
        "deploy.md",
        read(&root().join("docs/deploy.md"))?,
    ));
    for (path, bytes) in licenses::entries("", &BINARY_PACKAGES)? {
        files.push(File::new(path, bytes));
    }
    Ok((File::new(name, tar_gz(&top, files)?), described))
}

/// The fenced block after `<!-- example: NAME -->` in a Markdown text.
fn example(markdown: &str, name: &str) -> Option<String> {
    let after = markdown
        .split(&format!("<!-- example: {name} -->"))
        .nth(1)?;
    let body = after.split_once("```")?.1.split_once('\n')?.1;
    Some(body.split("```").next()?.to_owned())
}

/// Builds the bundle's four binaries for `platform`, in [`BINARIES`]' order.
fn build_binaries(platform: Platform) -> Result<Vec<PathBuf>> {
    let dir = match platform {
        // The README's own build: one `--bin` per binary resolves the
        // workspace's features, so nothing it built is built again.
        Platform::X86_64Linux => {
            let mut cmd = cargo();
            cmd.args(["build", "--release"]);
            for bin in BINARIES {
                cmd.args(["--bin", bin]);
            }
            run(&mut cmd)?;
            target_dir(&root()).join("release")
        }
        Platform::Aarch64Linux => crate::platforms::robot_binaries()?,
        Platform::X86_64Windows => {
            return Err("the robot bundle is for Linux targets only".into());
        }
    };
    Ok(BINARIES.iter().map(|b| dir.join(b)).collect())
}

/// `path` stripped as shipped: no symbols, no debug sections and no build id.
fn strip(platform: Platform, path: &Path) -> Result<Vec<u8>> {
    let tool = crate::package::strip_for(platform)?;
    let out = target_dir(&root())
        .join("dist-staging")
        .join(platform.rust_target());
    fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let stripped = out.join(path.file_name().expect("a binary's name"));
    run(Command::new(tool)
        .args(["--strip-all", "--remove-section=.note.gnu.build-id", "-o"])
        .arg(&stripped)
        .arg(path)
        .env("SOURCE_DATE_EPOCH", release::source_time().to_string()))?;
    read(&stripped)
}

/// The newest `GLIBC_x.y` version an ELF binary asks for: the oldest glibc it runs on.
fn highest_glibc(elf: &[u8]) -> Result<String> {
    let tmp = target_dir(&root()).join("dist-staging").join("glibc-probe");
    fs::write(&tmp, elf).map_err(|e| format!("{}: {e}", tmp.display()))?;
    debian(&[("readelf", "binutils")])?;
    let listing = release::output(Command::new("readelf").args(["-V", "-W"]).arg(&tmp))?;
    let mut versions: Vec<Vec<u32>> = listing
        .split_whitespace()
        .filter_map(|w| w.strip_prefix("GLIBC_"))
        .filter_map(|v| v.split('.').map(|n| n.parse().ok()).collect())
        .collect();
    versions.sort();
    let newest = versions
        .last()
        .ok_or("the binary asks for no GLIBC_ version")?;
    Ok(newest
        .iter()
        .map(u32::to_string)
        .collect::<Vec<_>>()
        .join("."))
}

/// A gzip-compressed tar of `files` under the directory `top`, in path order,
/// with directory entries, owner root, modes 0755 and 0644, and the commit's time.
fn tar_gz(top: &str, mut files: Vec<File>) -> Result<Vec<u8>> {
    files.sort_by(|a, b| a.path.cmp(&b.path));
    let mut dirs: BTreeMap<String, ()> = BTreeMap::new();
    for f in &files {
        let mut p = Path::new(&f.path).parent();
        while let Some(d) = p.filter(|d| !d.as_os_str().is_empty()) {
            dirs.insert(d.display().to_string(), ());
            p = d.parent();
        }
    }
    let time = release::source_time() as u64;
    let header = |size: u64, mode: u32, kind: tar::EntryType| {
        let mut h = tar::Header::new_gnu();
        h.set_size(size);
        h.set_mode(mode);
        h.set_mtime(time);
        h.set_uid(0);
        h.set_gid(0);
        h.set_entry_type(kind);
        h
    };
    let gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    let mut tar = tar::Builder::new(gz);
    let err = |e: std::io::Error| e.to_string();
    let mut h = header(0, 0o755, tar::EntryType::Directory);
    tar.append_data(&mut h, format!("{top}/"), std::io::empty())
        .map_err(err)?;
    for d in dirs.keys() {
        let mut h = header(0, 0o755, tar::EntryType::Directory);
        tar.append_data(&mut h, format!("{top}/{d}/"), std::io::empty())
            .map_err(err)?;
    }
    for f in &files {
        let mode = if f.executable { 0o755 } else { 0o644 };
        let mut h = header(f.bytes.len() as u64, mode, tar::EntryType::Regular);
        tar.append_data(&mut h, format!("{top}/{}", f.path), f.bytes.as_slice())
            .map_err(err)?;
    }
    let gz = tar.into_inner().map_err(err)?;
    gz.finish().map_err(err)
}

fn wheel_name() -> String {
    format!("quadleg-{VERSION}-py3-none-any.whl")
}

/// The wheel, built by setuptools (pinned) from the tracked files of `python/`,
/// with the controller FMU, FMI 2.0 and 3.0, as package data.
fn wheel(release_files: &[File]) -> Result<File> {
    let staging = target_dir(&root()).join("dist-staging").join("wheel");
    let _ = fs::remove_dir_all(&staging);
    let src = staging.join("src");
    let tracked = release::output(
        Command::new("git")
            .args(["ls-files", "-z", "python"])
            .current_dir(root()),
    )?;
    for path in tracked.split('\0').filter(|p| !p.is_empty()) {
        let rel = Path::new(path)
            .strip_prefix("python")
            .expect("under python/");
        let to = src.join(rel);
        fs::create_dir_all(to.parent().expect("a parent")).map_err(|e| e.to_string())?;
        // Links (the licences) are copied as the files they name.
        fs::write(&to, read(&root().join(path))?).map_err(|e| format!("{}: {e}", to.display()))?;
    }
    for (from, to) in [
        ("QuadLegController.fmu", "fmi2"),
        ("fmi3/QuadLegController.fmu", "fmi3"),
    ] {
        let f = release_files
            .iter()
            .find(|f| f.path == from)
            .ok_or_else(|| format!("{from} is not in the release"))?;
        let dir = src.join("quadleg/fmu").join(to);
        fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
        fs::write(dir.join("QuadLegController.fmu"), &f.bytes).map_err(|e| e.to_string())?;
    }
    let python = wheel_venv()?;
    let out = staging.join("out");
    run(Command::new(&python)
        .args([
            "-m",
            "pip",
            "wheel",
            "--quiet",
            "--disable-pip-version-check",
            "--no-deps",
            "--no-build-isolation",
            "--wheel-dir",
        ])
        .arg(&out)
        .arg(&src)
        .env("SOURCE_DATE_EPOCH", release::source_time().to_string()))?;
    let name = wheel_name();
    Ok(File::new(name.clone(), read(&out.join(&name))?))
}

/// A venv with only pip and the pinned setuptools, for building the wheel.
fn wheel_venv() -> Result<PathBuf> {
    let venv = target_dir(&root()).join("tools").join("wheel-venv");
    let python = venv.join("bin").join("python");
    let stamp = venv.join("quadleg-setuptools.txt");
    if python.is_file() && fs::read_to_string(&stamp).ok().as_deref() == Some(SETUPTOOLS) {
        return Ok(python);
    }
    let system = std::env::var_os("QUADLEG_PYTHON").unwrap_or_else(|| "python3".into());
    run(Command::new(system).args(["-m", "venv"]).arg(&venv))?;
    run(crate::pip_install(&python).arg(SETUPTOOLS))?;
    fs::write(&stamp, SETUPTOOLS).map_err(|e| e.to_string())?;
    Ok(python)
}

fn read(path: &Path) -> Result<Vec<u8>> {
    fs::read(path).map_err(|e| format!("{}: {e}", path.display()))
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// `out` may be written: it is missing, or a release this command wrote.
fn check_replaceable(out: &Path) -> Result {
    match fs::symlink_metadata(out) {
        Err(_) => Ok(()),
        Ok(m) if m.is_dir() && is_release(out) => Ok(()),
        Ok(_) => Err(format!(
            "{} exists and is not a release that `cargo xtask dist` wrote (no {MANIFEST} of format {FORMAT}); move it away or pass --out DIR",
            out.display()
        )),
    }
}

fn is_release(dir: &Path) -> bool {
    fs::read_to_string(dir.join(MANIFEST))
        .ok()
        .and_then(|t| serde_json::from_str::<Value>(&t).ok())
        .is_some_and(|m| m["format"] == FORMAT)
}

/// Writes `files` into a new directory beside `out` and swaps it in.
fn replace(out: &Path, files: &[File]) -> Result {
    let parent = out.parent().filter(|p| !p.as_os_str().is_empty());
    let parent = parent.unwrap_or(Path::new("."));
    fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
    let name = out.file_name().ok_or("--out names no directory")?;
    let partial = parent.join(format!(".{}.partial", name.to_string_lossy()));
    // A partial directory is this command's own, left by a killed run.
    if partial.join(PARTIAL_MARK).is_file() {
        fs::remove_dir_all(&partial).map_err(|e| format!("{}: {e}", partial.display()))?;
    } else if partial.exists() {
        return Err(format!(
            "{} exists and is not this command's; move it away",
            partial.display()
        ));
    }
    fs::create_dir(&partial).map_err(|e| format!("{}: {e}", partial.display()))?;
    fs::write(partial.join(PARTIAL_MARK), b"").map_err(|e| e.to_string())?;
    for f in files {
        let path = partial.join(&f.path);
        fs::create_dir_all(path.parent().expect("a parent")).map_err(|e| e.to_string())?;
        let mut file = fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        file.write_all(&f.bytes)
            .and_then(|()| file.sync_all())
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    fs::remove_file(partial.join(PARTIAL_MARK)).map_err(|e| e.to_string())?;
    if out.exists() {
        exchange(&partial, out)?;
        // `partial` now holds the old release: the mark makes it this command's
        // to remove, even if this run dies before it has.
        fs::write(partial.join(PARTIAL_MARK), b"").map_err(|e| e.to_string())?;
        fs::remove_dir_all(&partial).map_err(|e| format!("{}: {e}", partial.display()))
    } else {
        fs::rename(&partial, out).map_err(|e| format!("{}: {e}", out.display()))
    }
}

/// Marks a directory beside the release as this command's scratch space.
const PARTIAL_MARK: &str = ".quadleg-dist-partial";

/// Swaps two directories in one step (Linux's `renameat2(RENAME_EXCHANGE)`).
fn exchange(a: &Path, b: &Path) -> Result {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| CString::new(p.as_os_str().as_bytes()).map_err(|e| e.to_string());
    let (ca, cb) = (c(a)?, c(b)?);
    // SAFETY: both are NUL-terminated paths that live across the call; AT_FDCWD
    // resolves them from the working directory, as a plain rename does.
    let rc = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            ca.as_ptr(),
            libc::AT_FDCWD,
            cb.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if rc == 0 {
        Ok(())
    } else {
        Err(format!(
            "cannot swap {} and {}: {}",
            a.display(),
            b.display(),
            std::io::Error::last_os_error()
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_example_block_is_the_fenced_text_after_its_mark() {
        let md = "x\n<!-- example: a.json5 -->\n```json5\n{ mode: \"peer\" }\n```\nmore\n";
        assert_eq!(
            example(md, "a.json5").as_deref(),
            Some("{ mode: \"peer\" }\n")
        );
        assert_eq!(example(md, "b.json5"), None);
    }

    #[test]
    fn an_attribute_is_read_by_its_whole_name() {
        let xml = r#"<fmiModelDescription fmiVersion="2.0" guid="{abc}" x_guid="no">"#;
        assert_eq!(attribute(xml, "guid"), Some("{abc}"));
        assert_eq!(attribute(xml, "instantiationToken"), None);
    }

    #[test]
    fn the_bundle_tar_is_the_same_bytes_whatever_order_its_files_come_in() {
        let files = || {
            vec![
                File::new("share/quadleg/a.txt", b"a".to_vec()),
                File {
                    path: "bin/x".into(),
                    bytes: b"x".to_vec(),
                    executable: true,
                },
            ]
        };
        let mut reversed = files();
        reversed.reverse();
        assert_eq!(
            tar_gz("t", files()).unwrap(),
            tar_gz("t", reversed).unwrap()
        );
    }

    #[test]
    fn a_directory_that_is_not_a_release_is_refused() {
        let dir = std::env::temp_dir().join(format!("quadleg-dist-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join("results.csv"), b"mine").unwrap();
        let err = check_replaceable(&dir).unwrap_err();
        assert!(err.contains("is not a release"), "{err}");
        fs::write(dir.join(MANIFEST), format!("{{\"format\": \"{FORMAT}\"}}")).unwrap();
        assert!(check_replaceable(&dir).is_ok());
        assert!(check_replaceable(&dir.join("missing")).is_ok());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_release_is_swapped_in_whole_and_the_old_one_removed() {
        let base = std::env::temp_dir().join(format!("quadleg-dist-swap-{}", std::process::id()));
        let out = base.join("dist");
        let one = |path: &str, text: &str| vec![File::new(path, text.as_bytes().to_vec())];
        replace(&out, &one("a.txt", "old")).unwrap();
        replace(&out, &one("b.txt", "new")).unwrap();
        assert!(!out.join("a.txt").exists());
        assert_eq!(fs::read_to_string(out.join("b.txt")).unwrap(), "new");
        let left: Vec<_> = fs::read_dir(&base)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left, ["dist"]);
        fs::remove_dir_all(&base).unwrap();
    }
}
