//! Packaging the FMI 3.0 FMUs: the same stripped libraries as the FMI 2.0 FMU
//! (one cdylib exports both layers' symbols), under FMI 3.0's platform tuples,
//! with the FMI 3.0 files the model's generator writes under `fmi3/`, zipped as
//! `target/fmu/fmi3/<modelIdentifier>.fmu`.

use std::fs;
use std::path::{Path, PathBuf};

use crate::package::{Built, zip};
use crate::target_dir;
use crate::{Result, refresh};

/// Packages the FMI 3.0 FMU of every built FMU whose generator wrote FMI 3.0
/// files, keeping each tracked description (`modelDescription/fmi3/`) current.
pub fn write(root: &Path, built: &[Built]) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for b in built {
        let path = b.staging.join("fmi3").join("modelDescription.xml");
        if !path.is_file() {
            continue;
        }
        let text = fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        refresh(&root.join(tracked(b.spec.tracked_description)), &text)?;
        let out = target_dir(root)
            .join("fmu")
            .join("fmi3")
            .join(format!("{}.fmu", b.spec.identifier));
        zip(&out, &b.entries(3, text.as_bytes())?)?;
        eprintln!("xtask: wrote {}", out.display());
        written.push(out);
    }
    Ok(written)
}

/// The tracked FMI 3.0 copy of an FMI 2.0 description: the same file name, under
/// `modelDescription/fmi3/`.
fn tracked(fmi2: &str) -> PathBuf {
    let name = Path::new(fmi2).file_name().expect("a file name");
    Path::new("modelDescription").join("fmi3").join(name)
}
