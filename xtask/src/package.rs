//! Packaging the FMUs: each model crate's cdylib for every platform, stripped,
//! with the files its generator writes, zipped as
//! `target/fmu/<modelIdentifier>.fmu`.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use quadleg_fmi::Platform;

use crate::{Result, cargo, debian, refresh, run, target_dir};
use crate::{cross, licenses, release};

/// The most a shipped FMU library may weigh, per platform: Windows DLLs carry
/// the standard library's Windows code and come out larger.
fn max_library_bytes(platform: Platform) -> usize {
    match platform {
        Platform::X86_64Windows => 8 * 1024 * 1024,
        _ => 4 * 1024 * 1024,
    }
}

/// One FMU the workspace ships.
pub struct Spec {
    /// modelIdentifier: the binary's and the archive's name.
    pub identifier: &'static str,
    /// The cdylib's crate name: cargo writes `lib<name>.so` or `<name>.dll`.
    pub library: &'static str,
    /// Its package, whose third-party licences the archive carries.
    pub package: &'static str,
    /// The binary of `quadleg-gen` that writes `modelDescription.xml`,
    /// `documentation/index.html` and any other generated file into `--out DIR`.
    pub generator: &'static str,
    /// Where the tracked copy of the model description lives.
    pub tracked_description: &'static str,
    /// Other generated files, tracked: (name in DIR, tracked path).
    pub tracked: &'static [(&'static str, &'static str)],
}

/// The package of every generator binary.
const GENERATORS: &str = "quadleg-gen";

/// The controller first: `cargo xtask test` hands its path to the tests.
pub const FMUS: [Spec; 2] = [
    Spec {
        identifier: "QuadLegController",
        library: "quadleg",
        package: "quadleg-fmu",
        generator: "quadleg-fmu-files",
        tracked_description: "modelDescription/modelDescription.xml",
        tracked: &[("parameters.md", "docs/parameters.md")],
    },
    Spec {
        identifier: "QuadLegPlant",
        library: "quadleg_plant_fmu",
        package: "quadleg-plant-fmu",
        generator: "quadleg-plant-fmu-files",
        tracked_description: "modelDescription/QuadLegPlant.xml",
        tracked: &[],
    },
];

/// What packaging one FMU left behind, for the packages built from it.
pub struct Built {
    pub spec: &'static Spec,
    /// The stripped library of each platform, as shipped.
    pub libraries: Vec<(Platform, PathBuf)>,
    /// The FMI 2.0 description, with Enumerations.
    pub description: String,
    /// The same description in the integer-enumerations dialect, for the SSP.
    pub integer_description: String,
    /// Where the generator wrote its files.
    pub staging: PathBuf,
    /// `target/fmu/<identifier>.fmu`.
    pub fmu: PathBuf,
}

impl Built {
    /// The archive's entries for FMI version `fmi` (2 or 3) with `description`.
    pub fn entries(&self, fmi: u8, description: &[u8]) -> Result<Vec<(String, Vec<u8>)>> {
        let docs = match fmi {
            2 => self.staging.join("documentation/index.html"),
            _ => self.staging.join("fmi3/documentation/index.html"),
        };
        let mut entries = vec![
            ("modelDescription.xml".to_owned(), description.to_vec()),
            ("documentation/index.html".to_owned(), read(&docs)?),
        ];
        for (platform, library) in &self.libraries {
            entries.push((platform.binary(fmi, self.spec.identifier), read(library)?));
        }
        // FMI 3.0's place for licences (§2.5.1); FMI 2.0 leaves documentation/ free.
        entries.extend(licenses::entries(
            "documentation/licenses/",
            &[self.spec.package],
        )?);
        Ok(entries)
    }
}

/// The file cargo writes for a cdylib named `name` on `platform`.
fn library_file(platform: Platform, name: &str) -> String {
    match platform {
        Platform::X86_64Windows => format!("{name}.dll"),
        _ => format!("lib{name}.so"),
    }
}

/// Builds every FMU's library for each of `platforms` (one cargo call per
/// platform) and the generators, then packages each FMU.
pub fn build_all(root: &Path, platforms: &[Platform]) -> Result<Vec<Built>> {
    // The generators run here, so they are built for this machine with the
    // workspace's toolchain; the study is another crate.
    let mut cmd = cargo();
    cmd.args(["build", "--release", "--package", GENERATORS]);
    for spec in &FMUS {
        cmd.args(["--bin", spec.generator]);
    }
    run(&mut cmd)?;
    let mut built: Vec<Vec<(Platform, PathBuf)>> = FMUS.iter().map(|_| Vec::new()).collect();
    for &platform in platforms {
        let libraries = build_libraries(platform)?;
        for (slot, library) in built.iter_mut().zip(libraries) {
            slot.push((platform, library));
        }
    }
    FMUS.iter()
        .zip(built)
        .map(|(spec, libraries)| package(root, spec, libraries))
        .collect()
}

/// Builds both FMU libraries for `platform` and strips them into
/// `target/fmu/staging/<platform>/`: their paths, in [`FMUS`]' order.
fn build_libraries(platform: Platform) -> Result<Vec<PathBuf>> {
    cross::build(platform)?;
    let strip = strip_for(platform)?;
    let staging = target_dir(&crate::root())
        .join("fmu")
        .join("staging")
        .join(platform.rust_target());
    fs::create_dir_all(&staging).map_err(|e| format!("{}: {e}", staging.display()))?;
    FMUS.iter()
        .map(|spec| {
            let built = cross::release_dir(platform).join(library_file(platform, spec.library));
            if !built.is_file() {
                return Err(format!(
                    "the FMU library was not built: {}",
                    built.display()
                ));
            }
            // Ship the library stripped: the debug sections are most of its size,
            // and a host needs only the dynamic symbol (or export) table.
            let library = staging.join(format!(
                "{}.{}",
                spec.identifier,
                platform.library_extension()
            ));
            // binutils stamps a PE file it writes with the time, or with
            // SOURCE_DATE_EPOCH: the commit's, so one commit strips to one DLL.
            run(Command::new(strip)
                .arg("--strip-all")
                .arg("-o")
                .arg(&library)
                .arg(&built)
                .env("SOURCE_DATE_EPOCH", release::source_time().to_string()))?;
            let bytes = fs::metadata(&library).map_err(|e| e.to_string())?.len() as usize;
            let max = max_library_bytes(platform);
            if bytes > max {
                return Err(format!(
                    "the stripped {} library of {} has {bytes} bytes, more than the {max} it may ship with",
                    platform.rust_target(),
                    spec.identifier,
                ));
            }
            Ok(library)
        })
        .collect()
}

/// Each platform's binutils strip.
pub fn strip_for(platform: Platform) -> Result<&'static str> {
    let (strip, package) = match platform {
        Platform::X86_64Linux => ("strip", "binutils"),
        Platform::Aarch64Linux => ("aarch64-linux-gnu-strip", "binutils-aarch64-linux-gnu"),
        Platform::X86_64Windows => ("x86_64-w64-mingw32-strip", "binutils-mingw-w64-x86-64"),
    };
    debian(&[(strip, package)])?;
    Ok(strip)
}

fn read(path: &Path) -> Result<Vec<u8>> {
    fs::read(path).map_err(|e| format!("{}: {e}", path.display()))
}

fn package(root: &Path, spec: &'static Spec, libraries: Vec<(Platform, PathBuf)>) -> Result<Built> {
    let target = target_dir(root);
    let staging = target.join("fmu").join("staging").join(spec.identifier);
    let _ = fs::remove_dir_all(&staging);
    run(Command::new(target.join("release").join(spec.generator))
        .arg("--out")
        .arg(&staging))?;

    // The shipped model description and the other generated files are tracked;
    // keep those copies current.
    let text = |name: &str| {
        let path = staging.join(name);
        fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))
    };
    let description = text("modelDescription.xml")?;
    refresh(&root.join(spec.tracked_description), &description)?;
    let integer_description = text("integer-enumerations/modelDescription.xml")?;
    refresh(
        &root.join(integer_tracked(spec.tracked_description)),
        &integer_description,
    )?;
    for (name, tracked) in spec.tracked {
        refresh(&root.join(tracked), &text(name)?)?;
    }
    let built = Built {
        spec,
        libraries,
        description,
        integer_description,
        staging,
        fmu: target.join("fmu").join(format!("{}.fmu", spec.identifier)),
    };
    zip(&built.fmu, &built.entries(2, built.description.as_bytes())?)?;
    Ok(built)
}

/// The tracked copy of a description in the integer-enumerations dialect: the
/// same file name, under `modelDescription/integer-enumerations/`.
fn integer_tracked(standard: &str) -> PathBuf {
    let name = Path::new(standard).file_name().expect("a file name");
    Path::new("modelDescription")
        .join("integer-enumerations")
        .join(name)
}

/// Writes a zip archive of `entries` to `out`, through a partial file so that a
/// failed run never leaves a half-written package where a script expects one.
pub fn zip(out: &Path, entries: &[(String, Vec<u8>)]) -> Result {
    let partial = out.with_extension("partial");
    if let Some(dir) = out.parent() {
        fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    fs::write(&partial, zip_bytes(entries)?).map_err(|e| format!("{}: {e}", partial.display()))?;
    fs::rename(&partial, out).map_err(|e| e.to_string())
}

/// A zip archive of `entries`, in memory: an FMU inside an SSP.
pub fn zip_bytes(entries: &[(String, Vec<u8>)]) -> Result<Vec<u8>> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    // Every entry carries the commit's time, so one commit gives one archive.
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(release::zip_time(release::source_time()));
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .map_err(|e| e.to_string())?;
        zip.write_all(bytes).map_err(|e| e.to_string())?;
    }
    Ok(zip.finish().map_err(|e| e.to_string())?.into_inner())
}
