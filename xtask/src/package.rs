//! Packaging the FMUs: each model crate's cdylib, stripped, with the files its
//! generator writes, zipped as `target/fmu/<modelIdentifier>.fmu`.

use std::env;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::{Result, cargo, debian, refresh, run};

/// The most a shipped FMU library may weigh.
const MAX_SO_BYTES: usize = 4 * 1024 * 1024;

/// One FMU the workspace ships.
pub struct Spec {
    /// modelIdentifier: the binary's and the archive's name.
    pub identifier: &'static str,
    pub package: &'static str,
    /// The cdylib cargo builds, in target/release.
    pub library: &'static str,
    /// The binary that writes `modelDescription.xml`, `documentation/index.html`
    /// and any other generated file into `--out DIR`.
    pub generator: &'static str,
    /// Where the tracked copy of the model description lives.
    pub tracked_description: &'static str,
    /// Other generated files, tracked: (name in DIR, tracked path).
    pub tracked: &'static [(&'static str, &'static str)],
}

/// The controller first: `cargo xtask test` hands its path to the tests.
pub const FMUS: [Spec; 2] = [
    Spec {
        identifier: "QuadLegController",
        package: "quadleg-fmu",
        library: "libquadleg.so",
        generator: "quadleg-fmu-files",
        tracked_description: "modelDescription/modelDescription.xml",
        tracked: &[("parameters.md", "docs/parameters.md")],
    },
    Spec {
        identifier: "QuadLegPlant",
        package: "quadleg-plant-fmu",
        library: "libquadleg_plant_fmu.so",
        generator: "quadleg-plant-fmu-files",
        tracked_description: "modelDescription/QuadLegPlant.xml",
        tracked: &[],
    },
];

/// What packaging one FMU left behind, for the packages built from it.
pub struct Built {
    pub spec: &'static Spec,
    /// The stripped library, as shipped.
    pub library: PathBuf,
    pub description: String,
    /// `target/fmu/<identifier>.fmu`.
    pub fmu: PathBuf,
}

pub fn target_dir(root: &Path) -> PathBuf {
    env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from)
}

/// Builds every FMU's library and generator in one cargo call, then packages each.
pub fn build_all(root: &Path) -> Result<Vec<Built>> {
    // The FMUs and their file generators only: the study is another crate.
    let mut cmd = cargo();
    cmd.args(["build", "--release"]);
    for spec in &FMUS {
        cmd.args(["--package", spec.package, "--bin", spec.generator]);
    }
    cmd.arg("--lib");
    run(&mut cmd)?;
    debian(&[("strip", "binutils")])?;
    FMUS.iter().map(|spec| package(root, spec)).collect()
}

fn read(path: &Path) -> Result<Vec<u8>> {
    fs::read(path).map_err(|e| format!("{}: {e}", path.display()))
}

fn package(root: &Path, spec: &'static Spec) -> Result<Built> {
    let target = target_dir(root);
    let release = target.join("release");
    let staging = target.join("fmu").join("staging").join(spec.identifier);
    let _ = fs::remove_dir_all(&staging);
    run(Command::new(release.join(spec.generator))
        .arg("--out")
        .arg(&staging))?;

    // The shipped model description and the other generated files are tracked;
    // keep those copies current.
    let description =
        fs::read_to_string(staging.join("modelDescription.xml")).map_err(|e| e.to_string())?;
    refresh(&root.join(spec.tracked_description), &description)?;
    for (name, tracked) in spec.tracked {
        let text = fs::read_to_string(staging.join(name)).map_err(|e| e.to_string())?;
        refresh(&root.join(tracked), &text)?;
    }

    // Ship the library stripped: the debug sections are most of its size, and a
    // host needs only the dynamic symbol table.
    let built = release.join(spec.library);
    if !built.is_file() {
        return Err(format!(
            "the FMU library was not built: {}",
            built.display()
        ));
    }
    let library = staging.join(format!("{}.so", spec.identifier));
    run(Command::new("strip")
        .arg("--strip-all")
        .arg("-o")
        .arg(&library)
        .arg(&built))?;
    let so = read(&library)?;
    if so.len() > MAX_SO_BYTES {
        return Err(format!(
            "the stripped library of {} has {} bytes, more than the {MAX_SO_BYTES} it may ship with",
            spec.identifier,
            so.len()
        ));
    }
    let docs = read(&staging.join("documentation/index.html"))?;
    let fmu = target.join("fmu").join(format!("{}.fmu", spec.identifier));
    zip(
        &fmu,
        &[
            ("modelDescription.xml".into(), description.as_bytes()),
            (format!("binaries/linux64/{}.so", spec.identifier), &so),
            ("documentation/index.html".into(), &docs),
        ],
    )?;
    Ok(Built {
        spec,
        library,
        description,
        fmu,
    })
}

/// Writes a zip archive of `entries` to `out`, through a partial file so that a
/// failed run never leaves a half-written package where a script expects one.
pub fn zip(out: &Path, entries: &[(String, &[u8])]) -> Result {
    let partial = out.with_extension("partial");
    if let Some(dir) = out.parent() {
        fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let file = fs::File::create(&partial).map_err(|e| format!("{}: {e}", partial.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .map_err(|e| e.to_string())?;
        zip.write_all(bytes).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    fs::rename(&partial, out).map_err(|e| e.to_string())
}
