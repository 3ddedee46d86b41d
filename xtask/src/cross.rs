//! Building for every platform the FMUs carry, from this x86-64 Linux machine.
//!
//! Each platform gets one cargo call per command, in its own target directory
//! under `target/`, so a second run rebuilds nothing:
//!
//! - **x86-64 Linux** (the host): the workspace's toolchain, linked by zig through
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
    crate::package::target_dir(&root()).join("cross")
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
            cmd.arg(subcommand).arg("--target").arg(triple).env(
                "CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER",
                "x86_64-w64-mingw32-gcc",
            );
            cmd
        } else {
            // cargo-zigbuild runs cargo ($CARGO) with zig as the linker, for the
            // glibc version named after the triple.
            let mut cmd = Command::new(dir().join("bin").join("cargo-zigbuild"));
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

    /// The command that runs one of this platform's executables here: directly,
    /// under qemu-user, or under Wine.
    pub fn runner(&self) -> Result<Vec<String>> {
        runner(self.platform)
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

/// Installs cargo-zigbuild (crates.io) and zig (PyPI) under `target/cross/` once.
fn zigbuild() -> Result {
    let bin = dir().join("bin").join("cargo-zigbuild");
    if !bin.is_file() {
        run(
            Command::new(env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
                .args([
                    "install",
                    "--locked",
                    "--quiet",
                    "cargo-zigbuild",
                    "--version",
                ])
                .arg(ZIGBUILD_VERSION)
                .arg("--root")
                .arg(dir()),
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
