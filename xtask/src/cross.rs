//! Building for every platform the FMUs carry, from this x86-64 Linux machine.
//!
//! Each platform gets one cargo call per command, in its own target directory
//! under `target/`, so a second run rebuilds nothing:
//!
//! - **x86-64 Linux** (the FMU libraries of this machine): the workspace's
//!   toolchain, linked by zig through
//!   `cargo-zigbuild` against glibc 2.28, so that the library loads on RHEL 8,
//!   Ubuntu 20.04 and JetPack 5 as well as on this Debian 12.
//! - **aarch64 Linux**: rustup's `aarch64-unknown-linux-gnu` target when it is
//!   installed; otherwise Debian's `rustc-web` with its standard library's source
//!   (`rust-web-src`), built with `-Zbuild-std` (no rustup target can be
//!   downloaded here). Linked by zig against glibc 2.28 either way.
//! - **x86-64 Windows**: rustup's `x86_64-pc-windows-gnu` target, or Debian's
//!   `rustc-web` with `-Zbuild-std`; linked by `x86_64-w64-mingw32-gcc`.
//!
//! What each route needs is in docs/fmu.md. A missing tool is installed when
//! Debian or crates.io or PyPI has it, and is otherwise an error that names it:
//! an FMU is never packaged with fewer platforms than asked for.

use std::env;
use std::path::{Path, PathBuf};
use std::process::Command;

use quadleg_fmi::Platform;

use crate::{Result, debian, root, run};

/// The oldest glibc the Linux binaries load on.
pub const GLIBC: &str = "2.28";

/// cargo-zigbuild and the zig it drives, pinned: both come from registries this
/// machine reaches (crates.io, PyPI).
const ZIGBUILD_VERSION: &str = "0.25.0";
const ZIGLANG_VERSION: &str = "0.14.1";

/// Debian's toolchain for targets rustup does not have: the compiler, cargo and
/// the standard library's source for `-Zbuild-std`.
const DEBIAN_RUST: [(&str, &str); 3] = [
    ("/usr/bin/rustc", "rustc-web"),
    ("/usr/bin/cargo", "cargo-web"),
    (
        "/usr/lib/rustlib/src/rust/library/std/Cargo.toml",
        "rust-web-src",
    ),
];

/// How one platform is built.
pub struct Toolchain {
    pub platform: Platform,
    route: Route,
}

enum Route {
    /// The workspace's own toolchain has the target's standard library.
    Rustup,
    /// Debian's rustc-web, building the standard library from source.
    Debian,
}

/// `target/cross/`: the tools this module installs, and the cross builds.
pub fn dir() -> PathBuf {
    crate::target_dir(&root()).join("cross")
}

/// Where `platform`'s build puts its artifacts: `<dir>/<triple>/release/`.
pub fn release_dir(platform: Platform) -> PathBuf {
    dir()
        .join("target")
        .join(platform.rust_target())
        .join("release")
}

impl Toolchain {
    /// The toolchain for `platform`, installing what is missing.
    pub fn get(platform: Platform) -> Result<Self> {
        let triple = platform.rust_target();
        let route = if platform == Platform::X86_64Linux || rustup_has(triple) {
            Route::Rustup
        } else {
            let missing = missing_debian_rust(|p| Path::new(p).exists());
            if !missing.is_empty() {
                eprintln!(
                    "xtask: rustup has no {triple} target here; installing Debian's {missing:?}"
                );
                crate::apt_install(&missing).map_err(|e| no_toolchain(triple, &missing, &e))?;
            }
            Route::Debian
        };
        match platform {
            Platform::X86_64Linux | Platform::Aarch64Linux => {
                zigbuild()?;
            }
            Platform::X86_64Windows => {
                debian(&[("x86_64-w64-mingw32-gcc", "gcc-mingw-w64-x86-64")])?;
            }
        }
        if platform == Platform::Aarch64Linux {
            // The C library the emulator runs the binaries against.
            if !Path::new("/usr/aarch64-linux-gnu/lib").is_dir() {
                crate::apt_install(&["libc6-dev-arm64-cross"])?;
            }
        }
        Ok(Self { platform, route })
    }

    /// `cargo <subcommand>` for this platform, in its own target directory, with
    /// `--release` and the target set.
    pub fn cargo(&self, subcommand: &str) -> Result<Command> {
        let triple = self.platform.rust_target();
        let debian = matches!(self.route, Route::Debian);
        let cargo = if debian {
            "/usr/bin/cargo".into()
        } else {
            env::var_os("CARGO").unwrap_or_else(|| "cargo".into())
        };
        let mut cmd = if self.platform == Platform::X86_64Windows {
            let mut cmd = Command::new(&cargo);
            cmd.arg(subcommand)
                .arg("--target")
                .arg(triple)
                .env(
                    "CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER",
                    "x86_64-w64-mingw32-gcc",
                )
                // GNU ld stamps a PE file with the time it was linked (the COFF
                // header and the export table): without it, one commit links to
                // the same DLL from any clone (`cargo xtask dist --check`). The
                // strip that follows stamps the header again, with
                // SOURCE_DATE_EPOCH (package.rs).
                .env(
                    "CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUSTFLAGS",
                    "-C link-arg=-Wl,--no-insert-timestamp",
                );
            cmd
        } else {
            // cargo-zigbuild runs cargo ($CARGO) with zig as the linker, for the
            // glibc version named after the triple.
            let mut cmd = Command::new(zigbuild_path());
            cmd.arg(match subcommand {
                "build" => "zigbuild",
                other => other,
            });
            cmd.arg("--target")
                .arg(format!("{triple}.{GLIBC}"))
                .env("CARGO", &cargo)
                .env("CARGO_ZIGBUILD_ZIG_PATH", zig_path());
            cmd
        };
        cmd.current_dir(root())
            .arg("--release")
            .env("CARGO_TARGET_DIR", dir().join("target"));
        if debian {
            // Debian's compiler, and its standard library built from source for
            // the target: a nightly feature, allowed on a stable compiler by
            // RUSTC_BOOTSTRAP.
            cmd.env("RUSTC", "/usr/bin/rustc")
                .env("RUSTDOC", "/usr/bin/rustdoc")
                .env_remove("RUSTUP_TOOLCHAIN")
                .env("RUSTC_BOOTSTRAP", "1")
                .arg("-Zbuild-std=std,panic_unwind");
        }
        Ok(cmd)
    }
}

/// What is built for `platform`, all in one cargo call so that its dependencies
/// are resolved, and built, once: the FMU libraries everywhere; for aarch64 also
/// the FMU crates' tests, the FMI host and the robot binaries; for Windows the
/// FMI host and the lock-step plant process (for shm mode). `cargo xtask fmu` and
/// `cargo xtask test` make the same call, so both ship the same libraries.
fn selection(platform: Platform) -> &'static [&'static str] {
    match platform {
        Platform::X86_64Linux => &["-p", "quadleg-fmu", "-p", "quadleg-plant-fmu", "--lib"],
        Platform::Aarch64Linux => &[
            "-p",
            "quadleg-fmu",
            "-p",
            "quadleg-plant-fmu",
            "-p",
            "quadleg-testkit",
            "-p",
            "quadleg-plant",
            "-p",
            "quadleg-run",
            "--lib",
            "--tests",
            "--bin",
            "quadleg-fmi-host",
            "--bin",
            "quadleg-plant",
            "--bin",
            "quadleg-run",
        ],
        Platform::X86_64Windows => &[
            "-p",
            "quadleg-fmu",
            "-p",
            "quadleg-plant-fmu",
            "-p",
            "quadleg-testkit",
            "-p",
            "quadleg-plant",
            "--lib",
            "--bin",
            "quadleg-fmi-host",
            "--bin",
            "quadleg-plant",
        ],
    }
}

/// One executable cargo built: its package and whether it is a test harness.
pub struct Executable {
    pub package: String,
    pub test: bool,
    pub path: PathBuf,
    /// The package's directory, where cargo runs its tests.
    pub manifest_dir: PathBuf,
}

/// Builds everything for `platform` (see [`selection`]); the executables it
/// built or found fresh.
pub fn build(platform: Platform) -> Result<Vec<Executable>> {
    let toolchain = Toolchain::get(platform)?;
    let mut cmd = toolchain.cargo("build")?;
    cmd.args(selection(platform))
        .arg("--message-format=json-render-diagnostics")
        .stdout(std::process::Stdio::piped())
        // Progress and compiler messages reach the terminal as they come.
        .stderr(std::process::Stdio::inherit());
    let shown = format!("{cmd:?}").replace('"', "");
    eprintln!("xtask: $ {shown}");
    let out = cmd
        .output()
        .map_err(|e| format!("cannot start {shown}: {e}"))?;
    if !out.status.success() {
        return Err(format!("{shown} failed ({})", out.status));
    }
    let mut found = Vec::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let Ok(m) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        let (Some("compiler-artifact"), Some(exe)) =
            (m["reason"].as_str(), m["executable"].as_str())
        else {
            continue;
        };
        let manifest = PathBuf::from(m["manifest_path"].as_str().unwrap_or_default());
        found.push(Executable {
            package: package_name(m["package_id"].as_str().unwrap_or_default()),
            test: m["profile"]["test"].as_bool().unwrap_or(false),
            path: PathBuf::from(exe),
            manifest_dir: manifest.parent().map(Path::to_path_buf).unwrap_or_default(),
        });
    }
    Ok(found)
}

/// The package name in a cargo package id (`path+file:///…/fmu#quadleg-fmu@0.1.0`
/// or `…/fmu#0.1.0` when the name is the directory's).
fn package_name(id: &str) -> String {
    let tail = id.rsplit('#').next().unwrap_or(id);
    match tail.split_once('@') {
        Some((name, _)) => name.to_owned(),
        None => id
            .split('#')
            .next()
            .and_then(|p| p.rsplit('/').next())
            .unwrap_or(id)
            .to_owned(),
    }
}

/// How an executable of `platform` is run on this machine.
pub fn runner(platform: Platform) -> Result<Vec<String>> {
    Ok(match platform {
        Platform::X86_64Linux => Vec::new(),
        Platform::Aarch64Linux => {
            debian(&[("qemu-aarch64", "qemu-user")])?;
            vec![
                "qemu-aarch64".into(),
                "-L".into(),
                "/usr/aarch64-linux-gnu".into(),
            ]
        }
        Platform::X86_64Windows => {
            if !Path::new(WINE).is_file() {
                crate::apt_install(&["wine64"])?;
            }
            vec![WINE.into()]
        }
    })
}

/// Debian's wine64 loader (the `wine` wrapper is another package).
pub const WINE: &str = "/usr/lib/wine/wine64";

/// The Debian packages of the toolchain that are not installed, by whether
/// `exists` finds each one's file.
fn missing_debian_rust(exists: impl Fn(&str) -> bool) -> Vec<&'static str> {
    DEBIAN_RUST
        .iter()
        .filter(|(path, _)| !exists(path))
        .map(|(_, package)| *package)
        .collect()
}

/// Why there is no toolchain for `triple`, naming what would give one.
fn no_toolchain(triple: &str, packages: &[&str], why: &str) -> String {
    format!(
        "no toolchain for {triple}: rustup has no `{triple}` target (`rustup target add {triple}` \
         installs one where rustup can download), and Debian's {} could not be installed ({why}). \
         `cargo xtask fmu --host-only` packages this machine's binary alone",
        packages.join(", ")
    )
}

fn rustup_has(triple: &str) -> bool {
    Command::new("rustup")
        .args(["target", "list", "--installed"])
        .current_dir(root())
        .output()
        .is_ok_and(|o| {
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .any(|l| l == triple)
        })
}

/// zig, from PyPI's `ziglang` wheel in a virtual environment of its own.
fn zig_path() -> PathBuf {
    dir().join("zig").join("zig")
}

/// cargo-zigbuild, where `cargo install` puts it: `$CARGO_HOME/bin`.
fn zigbuild_path() -> PathBuf {
    let home = env::var_os("CARGO_HOME").map_or_else(
        || PathBuf::from(env::var_os("HOME").unwrap_or_default()).join(".cargo"),
        PathBuf::from,
    );
    home.join("bin").join("cargo-zigbuild")
}

/// Installs cargo-zigbuild (crates.io, into cargo's own bin directory, as any
/// `cargo install`) and zig (PyPI, under `target/cross/`) when missing or not the
/// pinned version.
fn zigbuild() -> Result {
    let bin = zigbuild_path();
    let installed = Command::new(&bin)
        .arg("--version")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).contains(ZIGBUILD_VERSION));
    if !installed {
        run(
            Command::new(env::var_os("CARGO").unwrap_or_else(|| "cargo".into())).args([
                "install",
                "--locked",
                "--quiet",
                "cargo-zigbuild",
                "--version",
                ZIGBUILD_VERSION,
            ]),
        )?;
    }
    let zig = zig_path();
    if !zig.is_file() {
        let venv = dir().join("zig-venv");
        run(Command::new("python3").args(["-m", "venv"]).arg(&venv))?;
        run(Command::new(venv.join("bin").join("pip"))
            .args(["install", "--quiet", "--disable-pip-version-check"])
            .arg(format!("ziglang=={ZIGLANG_VERSION}")))?;
        // A stable path to the wheel's zig binary.
        let found = glob_zig(&venv).ok_or("the ziglang wheel holds no zig binary")?;
        std::fs::create_dir_all(zig.parent().expect("has a parent")).map_err(|e| e.to_string())?;
        std::os::unix::fs::symlink(found, &zig).map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn glob_zig(venv: &Path) -> Option<PathBuf> {
    let lib = venv.join("lib");
    for python in std::fs::read_dir(&lib).ok()?.flatten() {
        let zig = python.path().join("site-packages/ziglang/zig");
        if zig.is_file() {
            return Some(zig);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn package_ids_name_their_package() {
        assert_eq!(
            package_name("path+file:///work/main/fmu#quadleg-fmu@0.1.0"),
            "quadleg-fmu"
        );
        assert_eq!(
            package_name("path+file:///work/main/testkit#0.1.0"),
            "testkit"
        );
    }

    #[test]
    fn a_missing_toolchain_names_every_package_and_the_way_out() {
        let missing = missing_debian_rust(|_| false);
        assert_eq!(missing, ["rustc-web", "cargo-web", "rust-web-src"]);
        assert!(missing_debian_rust(|_| true).is_empty());
        let e = no_toolchain("aarch64-unknown-linux-gnu", &missing, "apt-get failed");
        for word in [
            "rustc-web",
            "cargo-web",
            "rust-web-src",
            "rustup target add aarch64-unknown-linux-gnu",
            "--host-only",
            "apt-get failed",
        ] {
            assert!(e.contains(word), "{word} in {e}");
        }
    }
}
