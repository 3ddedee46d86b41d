//! Loading a co-simulation FMU: the archive unpacked into a private directory,
//! `modelDescription.xml` read with `fmi-schema`, the binary opened with
//! `libloading`, and every function the runner calls resolved once, typed with the
//! generic layer's FMI C types.
//!
//! Why not the `fmi` crate: it generates its bindings with bindgen, which needs
//! libclang at build time, and the README's two commands must set up a fresh
//! machine without it.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::ffi::{CString, c_char, c_int, c_void};
use std::path::Path;

use crate::error::FmuError;

use fmi_schema::fmi2::{Causality, Fmi2ModelDescription, ScalarVariable, ScalarVariableElement};
use quadleg_fmi::fmi2::ffi::{
    CallbackFunctions, Component, ComponentEnvironment, FmiString, ValueReference, callbacks_with,
    types,
};

/// The FMI functions the runner calls, resolved from the FMU's binary.
struct Functions {
    instantiate: types::Instantiate,
    free: types::FreeInstance,
    setup: types::SetupExperiment,
    enter_init: types::Plain,
    exit_init: types::Plain,
    terminate: types::Plain,
    get_real: types::GetReal,
    get_integer: types::GetInteger,
    set_real: types::SetReal,
    set_integer: types::SetInteger,
    set_boolean: types::SetInteger,
    set_string: types::SetString,
    do_step: types::DoStep,
}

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
    pub causality: Causality,
}

/// A loaded FMU: its description and its binary. Instances borrow it.
pub struct Fmu {
    pub guid: String,
    pub variables: Vec<Variable>,
    resources: CString,
    functions: Functions,
    /// Kept loaded while the functions above are in use; dropped before `_dir`.
    _library: libloading::Library,
    /// The unpacked archive (mode 0700, a random name), removed on drop.
    _dir: tempfile::TempDir,
}

fn kind(v: &ScalarVariable) -> Kind {
    match v.elem {
        ScalarVariableElement::Real(_) => Kind::Real,
        ScalarVariableElement::Integer(_) => Kind::Integer,
        ScalarVariableElement::Boolean(_) => Kind::Boolean,
        ScalarVariableElement::String => Kind::String,
        ScalarVariableElement::Enumeration => Kind::Enumeration,
    }
}

/// Unpacks `archive` into `dir`, refusing entries that would land outside it.
fn unpack(archive: &Path, dir: &Path) -> Result<(), FmuError> {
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
        unpack(archive, dir)?;
        let described = |detail: String| FmuError::Description {
            path: archive.into(),
            detail,
        };
        let xml = std::fs::read_to_string(dir.join("modelDescription.xml"))
            .map_err(|e| described(format!("cannot read it: {e}")))?;
        let md: Fmi2ModelDescription =
            fmi_schema::deserialize(&xml).map_err(|e| described(e.to_string()))?;
        let cs = md
            .co_simulation
            .as_ref()
            .ok_or_else(|| FmuError::NotCoSimulation {
                path: archive.into(),
            })?;
        // The binary of the platform this runner was built for.
        let platform = quadleg_fmi::Platform::current().ok_or(FmuError::UnknownPlatform)?;
        let so = dir.join(platform.binary(2, &cs.model_identifier));
        if !so.is_file() {
            return Err(FmuError::NoBinary {
                path: archive.into(),
                folder: platform.fmi2_folder(),
                target: platform.rust_target(),
            });
        }
        // SAFETY: loading a library runs its initialisers; an FMU is trusted code
        // the user chose to run, as in every FMI master.
        let library = unsafe { libloading::Library::new(&so) }.map_err(|e| FmuError::Library {
            path: so.clone(),
            detail: e.to_string(),
        })?;
        let functions = resolve(&library, &so)?;
        let variables = md
            .get_model_variables()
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
            functions,
            _library: library,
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

fn resolve(lib: &libloading::Library, so: &Path) -> Result<Functions, FmuError> {
    fn get<T: Copy>(
        lib: &libloading::Library,
        so: &Path,
        name: &'static str,
    ) -> Result<T, FmuError> {
        // SAFETY: each name is an FMI 2.0 function whose C signature is the type it
        // is read as (FMI 2.0 §2.1, fmi2FunctionTypes.h).
        unsafe { lib.get::<T>(name.as_bytes()) }
            .map(|s| *s)
            .map_err(|e| FmuError::MissingFunction {
                path: so.into(),
                function: name,
                detail: e.to_string(),
            })
    }
    Ok(Functions {
        instantiate: get(lib, so, "fmi2Instantiate")?,
        free: get(lib, so, "fmi2FreeInstance")?,
        setup: get(lib, so, "fmi2SetupExperiment")?,
        enter_init: get(lib, so, "fmi2EnterInitializationMode")?,
        exit_init: get(lib, so, "fmi2ExitInitializationMode")?,
        terminate: get(lib, so, "fmi2Terminate")?,
        get_real: get(lib, so, "fmi2GetReal")?,
        get_integer: get(lib, so, "fmi2GetInteger")?,
        set_real: get(lib, so, "fmi2SetReal")?,
        set_integer: get(lib, so, "fmi2SetInteger")?,
        set_boolean: get(lib, so, "fmi2SetBoolean")?,
        set_string: get(lib, so, "fmi2SetString")?,
        do_step: get(lib, so, "fmi2DoStep")?,
    })
}

/// The last messages an instance logged, for the error that names why a call failed.
#[derive(Default)]
struct Messages(RefCell<VecDeque<String>>);

/// How many of an instance's messages are kept.
const KEPT_MESSAGES: usize = 8;

/// The FMU's logger. The status is taken as an `int`, so a value outside FMI's
/// range from a third-party FMU is a word in the message, not undefined behaviour.
/// Variadic arguments are not read: a message's `%` directives print as written.
unsafe extern "C" fn log_message(
    env: ComponentEnvironment,
    _name: FmiString,
    status: c_int,
    category: FmiString,
    message: FmiString,
) {
    // SAFETY: the FMU passes NULL or NUL-terminated strings, valid for the call.
    let text = |p: FmiString| unsafe { quadleg_fmi::fmi2::ffi::text(p) };
    // SAFETY: `env` is the `Messages` of the instance, which outlives it (see
    // `Slave::new`); the runner calls each instance from one thread.
    let messages = unsafe { &*(env as *const Messages) };
    let mut m = messages.0.borrow_mut();
    if m.len() == KEPT_MESSAGES {
        m.pop_front();
    }
    m.push_back(format!(
        "[{}] {}: {}",
        status_name(status),
        text(category),
        text(message)
    ));
}

/// An fmi2Status as FMI names it; any other value is named as invalid.
fn status_name(status: c_int) -> &'static str {
    match status {
        0 => "OK",
        1 => "Warning",
        2 => "Discard",
        3 => "Error",
        4 => "Fatal",
        5 => "Pending",
        _ => "an invalid status",
    }
}

/// One co-simulation instance, freed on drop.
pub struct Slave<'a> {
    fmu: &'a Fmu,
    c: Component,
    messages: Box<Messages>,
    _callbacks: Box<CallbackFunctions>,
}

impl<'a> Slave<'a> {
    pub fn new(fmu: &'a Fmu, name: &str) -> Result<Self, FmuError> {
        let messages = Box::<Messages>::default();
        let env = &*messages as *const Messages as *mut c_void;
        // SAFETY: `Status` is a `#[repr(C)]` int-sized enum, so a logger taking a
        // `c_int` in its place has the same ABI as the generic layer's `FixedLogger`.
        let logger = unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(ComponentEnvironment, FmiString, c_int, FmiString, FmiString),
                quadleg_fmi::fmi2::ffi::FixedLogger,
            >(log_message)
        };
        let mut callbacks = callbacks_with(logger, env);
        // Memory functions, which FMI 2.0 requires of a host.
        callbacks.allocate_memory = Some(calloc);
        callbacks.free_memory = Some(free);
        let callbacks = Box::new(callbacks);
        let nul = |s: &str| FmuError::Nul(s.to_owned());
        let cname = CString::new(name).map_err(|_| nul(name))?;
        let guid = CString::new(fmu.guid.as_str()).map_err(|_| nul(&fmu.guid))?;
        // SAFETY: valid strings; callbacks and messages are boxed and outlive the
        // instance (freed in Drop before they are).
        let c = unsafe {
            (fmu.functions.instantiate)(
                cname.as_ptr(),
                1,
                guid.as_ptr(),
                fmu.resources.as_ptr(),
                &*callbacks,
                0,
                0,
            )
        };
        let slave = Self {
            fmu,
            c,
            messages,
            _callbacks: callbacks,
        };
        if c.is_null() {
            return Err(FmuError::Instantiate { why: slave.why() });
        }
        Ok(slave)
    }

    /// The instance's last logged messages, for an error.
    pub fn why(&self) -> String {
        let m = self.messages.0.borrow();
        if m.is_empty() {
            String::new()
        } else {
            format!(": {}", Vec::from(m.clone()).join("; "))
        }
    }

    fn check(&self, status: c_int, call: &str) -> Result<(), FmuError> {
        // FMI 2.0: 0 OK, 1 Warning; anything else (Discard, Error, Fatal, Pending,
        // or a value no FMU should return) is a failure.
        if status == 0 || status == 1 {
            Ok(())
        } else {
            Err(FmuError::Call {
                call: call.to_owned(),
                status: status_name(status),
                why: self.why(),
            })
        }
    }

    pub fn setup(&self, start: f64) -> Result<(), FmuError> {
        // SAFETY: a live instance of this FMU.
        let s = unsafe { (self.fmu.functions.setup)(self.c, 0, 0.0, start, 0, 0.0) };
        self.check(s, "fmi2SetupExperiment")
    }

    pub fn enter_init(&self) -> Result<(), FmuError> {
        // SAFETY: a live instance of this FMU.
        let s = unsafe { (self.fmu.functions.enter_init)(self.c) };
        self.check(s, "fmi2EnterInitializationMode")
    }

    pub fn exit_init(&self) -> Result<(), FmuError> {
        // SAFETY: a live instance of this FMU.
        let s = unsafe { (self.fmu.functions.exit_init)(self.c) };
        self.check(s, "fmi2ExitInitializationMode")
    }

    pub fn terminate(&self) -> Result<(), FmuError> {
        // SAFETY: a live instance of this FMU.
        let s = unsafe { (self.fmu.functions.terminate)(self.c) };
        self.check(s, "fmi2Terminate")
    }

    pub fn get_reals(&self, vrs: &[ValueReference], out: &mut [f64]) -> Result<(), FmuError> {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: arrays of vrs.len() elements each.
        let s = unsafe {
            (self.fmu.functions.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        self.check(s, "fmi2GetReal")
    }

    pub fn get_integer(&self, vr: ValueReference) -> Result<i32, FmuError> {
        let mut v: c_int = 0;
        // SAFETY: one value reference and one out-value.
        let s = unsafe { (self.fmu.functions.get_integer)(self.c, &vr, 1, &mut v) };
        self.check(s, "fmi2GetInteger").map(|()| v)
    }

    pub fn set_reals(&self, vrs: &[ValueReference], values: &[f64]) -> Result<(), FmuError> {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of vrs.len() elements each.
        let s = unsafe {
            (self.fmu.functions.set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check(s, "fmi2SetReal")
    }

    pub fn set_integer(&self, vr: ValueReference, value: i32) -> Result<(), FmuError> {
        // SAFETY: one value reference and one value.
        let s = unsafe { (self.fmu.functions.set_integer)(self.c, &vr, 1, &value) };
        self.check(s, "fmi2SetInteger")
    }

    pub fn set_boolean(&self, vr: ValueReference, value: bool) -> Result<(), FmuError> {
        let v = c_int::from(value);
        // SAFETY: one value reference and one value.
        let s = unsafe { (self.fmu.functions.set_boolean)(self.c, &vr, 1, &v) };
        self.check(s, "fmi2SetBoolean")
    }

    pub fn set_string(&self, vr: ValueReference, value: &str) -> Result<(), FmuError> {
        let v = CString::new(value).map_err(|_| FmuError::Nul(value.to_owned()))?;
        let p: *const c_char = v.as_ptr();
        // SAFETY: one value reference and one NUL-terminated string.
        let s = unsafe { (self.fmu.functions.set_string)(self.c, &vr, 1, &p) };
        self.check(s, "fmi2SetString")
    }

    pub fn do_step(&self, t: f64, h: f64) -> Result<(), FmuError> {
        // SAFETY: a live instance of this FMU.
        let s = unsafe { (self.fmu.functions.do_step)(self.c, t, h, 1) };
        self.check(s, &format!("fmi2DoStep at t = {t} s"))
    }
}

impl Drop for Slave<'_> {
    fn drop(&mut self) {
        if !self.c.is_null() {
            // SAFETY: a live instance, freed once; its callbacks are still alive.
            unsafe { (self.fmu.functions.free)(self.c) };
        }
    }
}

unsafe extern "C" fn calloc(n: usize, size: usize) -> *mut c_void {
    // SAFETY: libc's calloc, as FMI's allocateMemory asks.
    unsafe { libc::calloc(n, size) }
}

unsafe extern "C" fn free(p: *mut c_void) {
    // SAFETY: libc's free of a block from `calloc` above (or NULL).
    unsafe { libc::free(p) }
}
