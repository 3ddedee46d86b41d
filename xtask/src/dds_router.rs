//! `quadleg-dds-router` (ros2/dds-router): the zenoh router with Eclipse's
//! ROS 2 ↔ DDS gateway, `zenoh-plugin-ros2dds`, linked in, that
//! `tests/python/test_ros2.py` runs as the ROS 2 machine's router. Built on
//! first use into `target/dds-router/`, from its own lock, without
//! optimisation or debug info (about 4 minutes on 2 cores), and kept there.
//! It compiles CycloneDDS, so it needs cmake and libclang (for bindgen).

use std::path::{Path, PathBuf};

use crate::{Result, cargo, root, run, target_dir};

pub fn install() -> Result<PathBuf> {
    crate::debian(&[("cmake", "cmake")])?;
    if !has_libclang() {
        crate::apt_install(&["libclang-dev"])?;
    }
    let target = target_dir(&root()).join("dds-router");
    run(cargo()
        .args(["build", "--locked", "--manifest-path"])
        .arg(root().join("ros2/dds-router/Cargo.toml"))
        .arg("--target-dir")
        .arg(&target))?;
    Ok(target.join("debug").join("quadleg-dds-router"))
}

/// Whether bindgen will find a libclang: where `LIBCLANG_PATH` says, under an
/// LLVM version's directory (Debian's `libclang-dev`), or as libclang1's
/// `/usr/lib/<triplet>/libclang-<version>.so.<n>`.
fn has_libclang() -> bool {
    let named = |dir: &Path, versioned: bool| {
        dir.read_dir().is_ok_and(|entries| {
            entries.flatten().any(|e| {
                let name = e.file_name().to_string_lossy().into_owned();
                name == "libclang.so"
                    || (versioned && name.starts_with("libclang-") && name.contains(".so"))
            })
        })
    };
    if let Some(dir) = std::env::var_os("LIBCLANG_PATH") {
        return named(Path::new(&dir), true);
    }
    let Ok(dirs) = Path::new("/usr/lib").read_dir() else {
        return false;
    };
    dirs.flatten().any(|d| {
        let name = d.file_name().to_string_lossy().into_owned();
        (name.starts_with("llvm-") && named(&d.path().join("lib"), false))
            || (name.ends_with("-linux-gnu") && named(&d.path(), true))
    })
}
