//! Running each platform's binaries here: the FMI host cross-built for each
//! platform (run under qemu-user and Wine by `tests/python/test_platforms.py`),
//! the FMU crates' own tests for aarch64 under qemu, and the robot computer's
//! binaries for aarch64.

use std::fs;
use std::path::PathBuf;
use std::process::Command;

use quadleg_fmi::Platform;

use crate::cross::{self, Toolchain};
use crate::{Result, debian, root, run};

/// What `test_platforms.py` needs to run one platform's FMI host (and, for
/// Windows, the plant process beside it).
pub struct Host {
    pub platform: Platform,
    /// The command before the host's path: empty, qemu-user or Wine.
    pub runner: Vec<String>,
    pub host: PathBuf,
}

/// The FMI host for every platform but this one, as the FMUs' build for that
/// platform left it (this machine's is `target/release/quadleg-fmi-host`).
pub fn hosts() -> Result<Vec<Host>> {
    let mut hosts = vec![Host {
        platform: Platform::X86_64Linux,
        runner: Vec::new(),
        host: crate::target_dir(&root()).join("release/quadleg-fmi-host"),
    }];
    for platform in [Platform::Aarch64Linux, Platform::X86_64Windows] {
        let exe = match platform {
            Platform::X86_64Windows => "quadleg-fmi-host.exe",
            _ => "quadleg-fmi-host",
        };
        let host = cross::release_dir(platform).join(exe);
        if !host.is_file() {
            return Err(format!(
                "{} is missing: `cargo xtask fmu` builds it",
                host.display()
            ));
        }
        if platform == Platform::X86_64Windows {
            wine_stand_in(&host)?;
        }
        hosts.push(Host {
            platform,
            runner: cross::runner(platform)?,
            host,
        });
    }
    Ok(hosts)
}

/// Wine 8 has no bcryptprimitives.dll, whose ProcessPrng Rust's standard library
/// imports: a stand-in beside the host lets Wine load it (and the FMU's DLL).
fn wine_stand_in(host: &std::path::Path) -> Result {
    debian(&[("x86_64-w64-mingw32-gcc", "gcc-mingw-w64-x86-64")])?;
    let dll = host.with_file_name("bcryptprimitives.dll");
    run(Command::new("x86_64-w64-mingw32-gcc")
        .args(["-shared", "-O2", "-o"])
        .arg(&dll)
        .arg(root().join("testkit/wine/bcryptprimitives.c")))
}

/// The environment Wine runs the tests in: its own prefix under target/, no
/// Mono or Gecko installers, no debug chatter.
pub fn wine_env() -> Vec<(&'static str, String)> {
    vec![
        (
            "WINEPREFIX",
            cross::dir().join("wineprefix").display().to_string(),
        ),
        ("WINEDLLOVERRIDES", "mscoree,mshtml=".into()),
        ("WINEDEBUG", "-all".into()),
    ]
}

/// Runs the FMU crates' own tests, hostile-host cases included, built for
/// aarch64 with the FMUs (one cargo call: nothing is built again) and run under
/// qemu-user, each from its package's directory as `cargo test` does. A case that
/// runs in a child process starts the test binary again through the same runner
/// (`QUADLEG_TEST_RUNNER`).
pub fn aarch64_tests() -> Result {
    let runner = cross::runner(Platform::Aarch64Linux)?;
    let tests: Vec<cross::Executable> = cross::build(Platform::Aarch64Linux)?
        .into_iter()
        .filter(|e| e.test && ["quadleg-fmu", "quadleg-plant-fmu"].contains(&e.package.as_str()))
        .collect();
    if tests.len() < 5 {
        return Err(format!(
            "expected the FMU crates' 5 test binaries and more for aarch64, found {}",
            tests.len()
        ));
    }
    for t in tests {
        run(Command::new(&runner[0])
            .args(&runner[1..])
            .arg(&t.path)
            .current_dir(&t.manifest_dir)
            .env("QUADLEG_TEST_RUNNER", runner.join(" ")))?;
    }
    Ok(())
}

/// `cargo xtask cross`: the robot computer's binaries for aarch64, `quadleg`,
/// `quadleg-plant`, `quadleg-run` and `quadleg-bridge` (zenoh: the longest build,
/// so not part of `test`, which runs the plant and runner that the FMUs' aarch64
/// build makes). Returns their directory.
pub fn robot_binaries() -> Result<PathBuf> {
    let toolchain = Toolchain::get(Platform::Aarch64Linux)?;
    let mut cmd = toolchain.cargo("build")?;
    cmd.args([
        "--package",
        "quadleg-study",
        "--bin",
        "quadleg",
        "--package",
        "quadleg-plant",
        "--bin",
        "quadleg-plant",
        "--package",
        "quadleg-run",
        "--bin",
        "quadleg-run",
        "--package",
        "quadleg-bridge",
        "--bin",
        "quadleg-bridge",
    ]);
    run(&mut cmd)?;
    let dir = cross::release_dir(Platform::Aarch64Linux);
    for bin in crate::dist::BINARIES {
        let path = dir.join(bin);
        let size = fs::metadata(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        eprintln!("xtask: built {} ({} bytes)", path.display(), size.len());
    }
    Ok(dir)
}

/// The hosts, as the JSON that `test_platforms.py` reads from
/// `QUADLEG_PLATFORMS`: each platform's runner, host and environment, and where
/// the aarch64 robot binaries are.
pub fn describe(hosts: &[Host], robot: &std::path::Path) -> String {
    let hosts: serde_json::Map<String, serde_json::Value> = hosts
        .iter()
        .map(|h| {
            let env: serde_json::Map<String, serde_json::Value> =
                if h.platform == Platform::X86_64Windows {
                    wine_env()
                        .into_iter()
                        .map(|(k, v)| (k.to_owned(), v.into()))
                        .collect()
                } else {
                    serde_json::Map::new()
                };
            (
                h.platform.fmi3_folder().to_owned(),
                serde_json::json!({"runner": h.runner, "host": h.host, "env": env}),
            )
        })
        .collect();
    let windows = cross::release_dir(Platform::X86_64Windows);
    serde_json::json!({
        "hosts": hosts,
        "aarch64_bin": robot,
        "windows_plant": windows.join("quadleg-plant.exe"),
        "wineserver": "/usr/lib/wine/wineserver64",
    })
    .to_string()
}
