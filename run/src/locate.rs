//! Where `quadleg-run` looks for the controller FMU when no `--fmu` is given, in
//! order: an installed bundle's `<prefix>/share/quadleg/` beside the binary's
//! `<prefix>/bin/`, a workspace build's `target/fmu/` beside `target/<profile>/`,
//! then `target/fmu/` under the working directory.

use std::path::{Path, PathBuf};

/// The controller FMU's file name, as `cargo xtask fmu` packages it.
pub const FMU_NAME: &str = "QuadLegController.fmu";

/// The places to look, in order, for a binary at `exe`.
pub fn candidates(exe: Option<&Path>) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Some(prefix) = exe.and_then(Path::parent).and_then(Path::parent) {
        out.push(prefix.join("share").join("quadleg").join(FMU_NAME));
        out.push(prefix.join("fmu").join(FMU_NAME));
    }
    out.push(Path::new("target").join("fmu").join(FMU_NAME));
    out
}

/// The first candidate that is a file, or every place looked.
pub fn find(exe: Option<&Path>) -> Result<PathBuf, Vec<PathBuf>> {
    let all = candidates(exe);
    all.iter().find(|p| p.is_file()).cloned().ok_or(all)
}

/// Where this process's binary would find its FMU.
pub fn default_fmu() -> Result<PathBuf, Vec<PathBuf>> {
    let exe = std::env::current_exe().ok();
    find(exe.as_deref())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_installed_bundle_comes_first_then_the_workspace_build() {
        let c = candidates(Some(Path::new("/opt/quadleg/bin/quadleg-run")));
        assert_eq!(
            c,
            [
                PathBuf::from("/opt/quadleg/share/quadleg/QuadLegController.fmu"),
                PathBuf::from("/opt/quadleg/fmu/QuadLegController.fmu"),
                PathBuf::from("target/fmu/QuadLegController.fmu"),
            ]
        );
        assert_eq!(
            candidates(None),
            [PathBuf::from("target/fmu/QuadLegController.fmu")]
        );
    }

    #[test]
    fn the_first_that_exists_is_taken() {
        let root = std::env::temp_dir().join(format!("quadleg-locate-{}", std::process::id()));
        let share = root.join("share/quadleg");
        std::fs::create_dir_all(&share).unwrap();
        std::fs::create_dir_all(root.join("fmu")).unwrap();
        let exe = root.join("bin/quadleg-run");
        assert!(find(Some(&exe)).is_err_and(|looked| looked.len() == 3));
        std::fs::write(root.join("fmu").join(FMU_NAME), b"x").unwrap();
        assert_eq!(find(Some(&exe)).unwrap(), root.join("fmu").join(FMU_NAME));
        std::fs::write(share.join(FMU_NAME), b"x").unwrap();
        assert_eq!(find(Some(&exe)).unwrap(), share.join(FMU_NAME));
        std::fs::remove_dir_all(&root).unwrap();
    }
}
