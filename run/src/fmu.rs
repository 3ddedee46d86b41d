//! Loading a co-simulation FMU: the parts the runner uses unpacked into a private
//! directory and written to disk before the loop starts,
//! `modelDescription.xml` read with the FMI layer's own description types (the
//! ones its generator writes), and the binary loaded through the layer's host
//! side (`quadleg_fmi::fmi2::host`), which the test kit's FMI host uses too.
//!
//! Why not the `fmi` crate: it generates its bindings with bindgen, which needs
//! libclang at build time, and the README's two commands must set up a fresh
//! machine without it.

use std::ffi::CString;
use std::path::Path;

use crate::error::FmuError;

use quadleg_fmi::fmi2::ffi::ValueReference;
use quadleg_fmi::fmi2::host::{CallError, Instance, Library, LoadError};
use quadleg_fmi::fmi2::xml::{Element, ScalarVariable};

/// A variable's base type, as far as setting it goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

/// One model variable, from the description.
#[derive(Clone, Debug)]
pub struct Variable {
    pub name: String,
    pub vr: ValueReference,
    pub kind: Kind,
    /// As the description spells it: `parameter`, `input`, `output`, …
    pub causality: String,
}

/// A loaded FMU: its description and its binary. Instances borrow it.
pub struct Fmu {
    pub guid: String,
    pub variables: Vec<Variable>,
    resources: CString,
    /// Dropped before `_dir`, which holds its file.
    library: Library,
    /// The unpacked archive (mode 0700, a random name), removed on drop.
    _dir: tempfile::TempDir,
}

fn kind(v: &ScalarVariable) -> Kind {
    match v.element {
        Element::Real { .. } => Kind::Real,
        Element::Integer { .. } => Kind::Integer,
        Element::Boolean { .. } => Kind::Boolean,
        Element::String { .. } => Kind::String,
        Element::Enumeration { .. } => Kind::Enumeration,
    }
}

impl From<LoadError> for FmuError {
    fn from(e: LoadError) -> Self {
        match e {
            LoadError::Library { path, detail } => FmuError::Library { path, detail },
            LoadError::MissingFunction {
                path,
                function,
                detail,
            } => FmuError::MissingFunction {
                path,
                function,
                detail,
            },
        }
    }
}

impl From<CallError> for FmuError {
    fn from(e: CallError) -> Self {
        FmuError::Call {
            call: e.call,
            status: e.status,
            why: e.why,
        }
    }
}

/// Whether the runner uses the entry at `rel`: the description, the binaries of
/// its platform's `folder`, and the resources the instance is pointed to.
/// Other platforms' binaries and the documentation stay in the archive.
fn used(rel: &Path, folder: &str) -> bool {
    rel == Path::new("modelDescription.xml")
        || rel.starts_with(Path::new("binaries").join(folder))
        || rel.starts_with("resources")
}

/// Unpacks the entries of `archive` the runner uses into `dir`, refusing any
/// entry that would land outside it. Each file is synced: its pages, left dirty,
/// would be written back during the loop by a kernel worker that a
/// non-preemptible kernel lets hold a loop's CPU (measured: 0.3–0.6 ms, then
/// missed deadlines; docs/realtime.md).
fn unpack(archive: &Path, dir: &Path, folder: &str) -> Result<(), FmuError> {
    let file = std::fs::File::open(archive).map_err(|source| FmuError::Open {
        path: archive.into(),
        source,
    })?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| FmuError::NotAnArchive {
        path: archive.into(),
        detail: e.to_string(),
    })?;
    let failed = |e: &dyn std::fmt::Display| FmuError::Unpack {
        path: archive.into(),
        detail: e.to_string(),
    };
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| failed(&e))?;
        let Some(rel) = entry.enclosed_name() else {
            return Err(FmuError::EntryEscapes {
                path: archive.into(),
                entry: entry
                    .name()
                    .map_or_else(|e| e.to_string(), |n| n.into_owned()),
            });
        };
        if !used(&rel, folder) {
            continue;
        }
        let path = dir.join(rel);
        if entry.is_dir() {
            std::fs::create_dir_all(&path).map_err(|e| failed(&e))?;
            continue;
        }
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| failed(&e))?;
        }
        let mut out = std::fs::File::create(&path).map_err(|e| failed(&e))?;
        std::io::copy(&mut entry, &mut out).map_err(|e| failed(&e))?;
        out.sync_all().map_err(|e| failed(&e))?;
    }
    Ok(())
}

impl Fmu {
    /// Unpacks and loads the co-simulation FMU at `archive`.
    pub fn load(archive: &Path) -> Result<Self, FmuError> {
        let dir = tempfile::Builder::new()
            .prefix("quadleg-run-")
            .tempdir()
            .map_err(|e| FmuError::Unpack {
                path: archive.into(),
                detail: format!("cannot make a directory to unpack it into: {e}"),
            })?;
        Self::load_into(archive, dir)
    }

    fn load_into(archive: &Path, tmp: tempfile::TempDir) -> Result<Self, FmuError> {
        let dir = tmp.path();
        // The binary of the platform this runner was built for.
        let platform = quadleg_fmi::Platform::current().ok_or(FmuError::UnknownPlatform)?;
        unpack(archive, dir, platform.fmi2_folder())?;
        let described = |detail: String| FmuError::Description {
            path: archive.into(),
            detail,
        };
        let xml = std::fs::read_to_string(dir.join("modelDescription.xml"))
            .map_err(|e| described(format!("cannot read it: {e}")))?;
        let md = quadleg_fmi::fmi2::xml::parse(&xml).map_err(described)?;
        // A description without <CoSimulation> reads with an empty identifier.
        let cs = &md.co_simulation;
        if cs.model_identifier.is_empty() {
            return Err(FmuError::NotCoSimulation {
                path: archive.into(),
            });
        }
        let so = dir.join(platform.binary(2, &cs.model_identifier));
        if !so.is_file() {
            return Err(FmuError::NoBinary {
                path: archive.into(),
                folder: platform.fmi2_folder(),
                target: platform.rust_target(),
            });
        }
        let library = Library::load(&so)?;
        let variables = md
            .model_variables
            .variables
            .iter()
            .map(|v| Variable {
                name: v.name.clone(),
                vr: v.value_reference,
                kind: kind(v),
                causality: v.causality.clone(),
            })
            .collect();
        let uri = format!("file://{}", dir.join("resources").display());
        let resources = CString::new(uri.clone()).map_err(|_| FmuError::Nul(uri))?;
        Ok(Self {
            guid: md.guid.clone(),
            variables,
            resources,
            library,
            _dir: tmp,
        })
    }

    pub fn variable(&self, name: &str) -> Result<&Variable, FmuError> {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| FmuError::NoVariable(name.to_owned()))
    }
}

/// One co-simulation instance, freed on drop: the host layer's instance, with
/// the runner's errors.
pub struct Slave<'a>(Instance<'a>);

impl<'a> Slave<'a> {
    pub fn new(fmu: &'a Fmu, name: &str) -> Result<Self, FmuError> {
        let nul = |s: &str| FmuError::Nul(s.to_owned());
        if name.contains('\0') {
            return Err(nul(name));
        }
        if fmu.guid.contains('\0') {
            return Err(nul(&fmu.guid));
        }
        Instance::new(&fmu.library, name, &fmu.guid, Some(&fmu.resources))
            .map(Slave)
            .map_err(|e| FmuError::Instantiate { why: e.why })
    }

    /// The instance's last logged messages, for an error.
    pub fn why(&self) -> String {
        self.0.why()
    }

    pub fn setup(&self, start: f64) -> Result<(), FmuError> {
        Ok(self.0.setup(start)?)
    }

    pub fn enter_init(&self) -> Result<(), FmuError> {
        Ok(self.0.enter_init()?)
    }

    pub fn exit_init(&self) -> Result<(), FmuError> {
        Ok(self.0.exit_init()?)
    }

    pub fn terminate(&self) -> Result<(), FmuError> {
        Ok(self.0.terminate()?)
    }

    pub fn get_reals(&self, vrs: &[ValueReference], out: &mut [f64]) -> Result<(), FmuError> {
        Ok(self.0.get_reals(vrs, out)?)
    }

    pub fn get_integer(&self, vr: ValueReference) -> Result<i32, FmuError> {
        Ok(self.0.get_integer(vr)?)
    }

    pub fn set_reals(&self, vrs: &[ValueReference], values: &[f64]) -> Result<(), FmuError> {
        Ok(self.0.set_reals(vrs, values)?)
    }

    pub fn set_integer(&self, vr: ValueReference, value: i32) -> Result<(), FmuError> {
        Ok(self.0.set_integer(vr, value)?)
    }

    pub fn set_boolean(&self, vr: ValueReference, value: bool) -> Result<(), FmuError> {
        Ok(self.0.set_boolean(vr, value)?)
    }

    pub fn set_string(&self, vr: ValueReference, value: &str) -> Result<(), FmuError> {
        if value.contains('\0') {
            return Err(FmuError::Nul(value.to_owned()));
        }
        Ok(self.0.set_string(vr, value)?)
    }

    pub fn do_step(&self, t: f64, h: f64) -> Result<(), FmuError> {
        self.0.do_step(t, h).map_err(|e| {
            FmuError::from(CallError {
                call: format!("fmi2DoStep at t = {t} s"),
                ..e
            })
        })
    }
}
