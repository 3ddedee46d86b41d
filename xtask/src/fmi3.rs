//! Packaging the FMI 3.0 FMUs: the same stripped library as the FMI 2.0 FMU (one
//! cdylib exports both layers' symbols), with the FMI 3.0 files the model's
//! generator writes under `fmi3/`, zipped as `target/fmu/fmi3/<modelIdentifier>.fmu`.

use std::fs;
use std::path::{Path, PathBuf};

use crate::package::{Built, target_dir, zip};
use crate::{Result, refresh};

/// Where FMI 3.0 libraries go in the archive (FMI 3.0 §2.5.1.1: `<arch>-<sys>`).
const PLATFORM: &str = "x86_64-linux";

/// Packages the FMI 3.0 FMU of every built FMU whose generator wrote FMI 3.0
/// files, keeping each tracked description (`modelDescription/fmi3/`) current.
pub fn write(root: &Path, built: &[Built]) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for b in built {
        let staging = b.library.parent().expect("the library is staged");
        let fmi3 = staging.join("fmi3");
        if !fmi3.is_dir() {
            continue;
        }
        let read = |name: &str| {
            let path = fmi3.join(name);
            fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))
        };
        let description = read("modelDescription.xml")?;
        let text = String::from_utf8(description.clone()).map_err(|e| e.to_string())?;
        refresh(&root.join(tracked(b.spec.tracked_description)), &text)?;
        let so = fs::read(&b.library).map_err(|e| format!("{}: {e}", b.library.display()))?;
        let out = target_dir(root)
            .join("fmu")
            .join("fmi3")
            .join(format!("{}.fmu", b.spec.identifier));
        zip(
            &out,
            &[
                ("modelDescription.xml".into(), &description),
                (format!("binaries/{PLATFORM}/{}.so", b.spec.identifier), &so),
                (
                    "documentation/index.html".into(),
                    &read("documentation/index.html")?,
                ),
            ],
        )?;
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
