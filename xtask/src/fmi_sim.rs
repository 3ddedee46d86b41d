//! `cargo xtask fmi-sim`: the controller FMU under a third, independent master,
//! rust-fmi's `fmi-sim`, against the study's numbers.
//!
//! Not part of `cargo xtask test`: fmi-sim builds its FMI bindings with bindgen,
//! which needs libclang (Debian's libclang-dev, 31 MB), and the build took 13.5
//! minutes at one job here (an estimated 6 to 8 at two), a third of CI's 30-minute
//! budget for one check. The binary is kept in `target/fmi-sim/`, so only the
//! first run pays.

use std::path::Path;
use std::process::Command;

use crate::target_dir;
use crate::{Result, cargo, root, run};

/// The version whose CLI and CSV `tests/python/fmisim_study.py` knows.
const VERSION: &str = "0.7.0";

fn libclang_installed() -> bool {
    Command::new("dpkg-query")
        .args(["-W", "-f=${Status}", "libclang-dev"])
        .output()
        .is_ok_and(|o| o.stdout.starts_with(b"install ok installed"))
}

pub fn check(python: &Path, fmu: &Path) -> Result {
    let root = root();
    let prefix = target_dir(&root).join("fmi-sim");
    let bin = prefix.join("bin").join("fmi-sim");
    if !bin.is_file() {
        if !libclang_installed() {
            eprintln!("xtask: installing libclang-dev for fmi-sim's bindgen");
            run(Command::new("apt-get").args(["update", "-qq"]))?;
            // Without --no-install-recommends apt also upgrades libc6 for the
            // i386 runtime of libclang-rt; nothing here needs that.
            run(Command::new("apt-get")
                .args([
                    "install",
                    "-y",
                    "-qq",
                    "--no-install-recommends",
                    "libclang-dev",
                ])
                .env("DEBIAN_FRONTEND", "noninteractive"))?;
        }
        run(cargo()
            .args([
                "install",
                "fmi-sim",
                "--locked",
                "--version",
                VERSION,
                "--root",
            ])
            .arg(&prefix))?;
    }
    run(cargo().args([
        "build",
        "--release",
        "--package",
        "quadleg-study",
        "--bin",
        "quadleg",
    ]))?;
    run(Command::new(python)
        .arg("tests/python/fmisim_study.py")
        .arg(&bin)
        .arg(fmu)
        .arg(target_dir(&root).join("release").join("quadleg"))
        .current_dir(&root))
}
