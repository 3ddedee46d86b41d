//! The host's side of FMI 2.0: loading a co-simulation FMU's binary, its function
//! table resolved once and typed with [`super::ffi::types`], a logger that keeps
//! each instance's last messages, and calls whose status becomes a [`CallError`]
//! naming the call and what the FMU logged.
//!
//! `quadleg-run` and the test kit's `quadleg-fmi-host` both load FMUs through it;
//! the hostile-host cases call [`Functions`]' raw pointers with wrong arguments on
//! purpose. Behind the `host` feature, so the FMUs themselves never link
//! libloading.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::{Path, PathBuf};

use super::ffi::{
    CallbackFunctions, Component, ComponentEnvironment, FixedLogger, FmiString, ValueReference,
    callbacks_with, types,
};

/// Every FMI 2.0 co-simulation function a host here calls, from the binary.
pub struct Functions {
    pub instantiate: types::Instantiate,
    pub free: types::FreeInstance,
    pub setup: types::SetupExperiment,
    pub enter_init: types::Plain,
    pub exit_init: types::Plain,
    pub terminate: types::Plain,
    pub reset: types::Plain,
    pub get_real: types::GetReal,
    pub get_integer: types::GetInteger,
    pub set_real: types::SetReal,
    pub set_integer: types::SetInteger,
    pub set_boolean: types::SetInteger,
    pub set_string: types::SetString,
    pub do_step: types::DoStep,
    pub get_state: types::GetFmuState,
    pub set_state: types::SetFmuState,
    pub free_state: types::FreeFmuState,
    pub state_size: types::SerializedFmuStateSize,
    pub serialize: types::SerializeFmuState,
    pub deserialize: types::DeSerializeFmuState,
}

/// Why a binary could not be used.
#[derive(Debug, PartialEq, Eq)]
pub enum LoadError {
    Library {
        path: PathBuf,
        detail: String,
    },
    MissingFunction {
        path: PathBuf,
        function: &'static str,
        detail: String,
    },
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::Library { path, detail } => {
                write!(
                    f,
                    "cannot load the FMU's binary {}: {detail}",
                    path.display()
                )
            }
            LoadError::MissingFunction {
                path,
                function,
                detail,
            } => write!(
                f,
                "the FMU's binary {} has no {function}: {detail}",
                path.display()
            ),
        }
    }
}

impl std::error::Error for LoadError {}

/// A loaded binary and its functions, which live as long as it does.
pub struct Library {
    pub functions: Functions,
    pub path: PathBuf,
    /// Kept loaded while `functions` are in use.
    _library: libloading::Library,
}

impl Library {
    /// Loads the shared library at `binary` and resolves every function.
    pub fn load(binary: &Path) -> Result<Self, LoadError> {
        // SAFETY: loading a library runs its initialisers; an FMU is code the user
        // chose to run, as in every FMI master.
        let library =
            unsafe { libloading::Library::new(binary) }.map_err(|e| LoadError::Library {
                path: binary.into(),
                detail: e.to_string(),
            })?;
        let functions = Functions {
            instantiate: resolve(&library, binary, "fmi2Instantiate")?,
            free: resolve(&library, binary, "fmi2FreeInstance")?,
            setup: resolve(&library, binary, "fmi2SetupExperiment")?,
            enter_init: resolve(&library, binary, "fmi2EnterInitializationMode")?,
            exit_init: resolve(&library, binary, "fmi2ExitInitializationMode")?,
            terminate: resolve(&library, binary, "fmi2Terminate")?,
            reset: resolve(&library, binary, "fmi2Reset")?,
            get_real: resolve(&library, binary, "fmi2GetReal")?,
            get_integer: resolve(&library, binary, "fmi2GetInteger")?,
            set_real: resolve(&library, binary, "fmi2SetReal")?,
            set_integer: resolve(&library, binary, "fmi2SetInteger")?,
            set_boolean: resolve(&library, binary, "fmi2SetBoolean")?,
            set_string: resolve(&library, binary, "fmi2SetString")?,
            do_step: resolve(&library, binary, "fmi2DoStep")?,
            get_state: resolve(&library, binary, "fmi2GetFMUstate")?,
            set_state: resolve(&library, binary, "fmi2SetFMUstate")?,
            free_state: resolve(&library, binary, "fmi2FreeFMUstate")?,
            state_size: resolve(&library, binary, "fmi2SerializedFMUstateSize")?,
            serialize: resolve(&library, binary, "fmi2SerializeFMUstate")?,
            deserialize: resolve(&library, binary, "fmi2DeSerializeFMUstate")?,
        };
        Ok(Self {
            functions,
            path: binary.into(),
            _library: library,
        })
    }
}

/// One function of `library`, typed `T`.
fn resolve<T: Copy>(
    library: &libloading::Library,
    path: &Path,
    name: &'static str,
) -> Result<T, LoadError> {
    // SAFETY: each name is an FMI 2.0 function whose C signature is the type it is
    // read as (FMI 2.0 §2.1, fmi2FunctionTypes.h; `super::ffi::types`).
    unsafe { library.get::<T>(name.as_bytes()) }
        .map(|s| *s)
        .map_err(|e| LoadError::MissingFunction {
            path: path.into(),
            function: name,
            detail: e.to_string(),
        })
}

/// An fmi2Status as FMI names it; any other value is named as invalid.
pub fn status_name(status: c_int) -> &'static str {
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

/// A call that did not return OK or Warning.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CallError {
    pub call: String,
    pub status: &'static str,
    /// What the instance logged last, `: `-prefixed, or empty.
    pub why: String,
}

impl std::fmt::Display for CallError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} returned {}{}", self.call, self.status, self.why)
    }
}

impl std::error::Error for CallError {}

/// The last messages FMU instances logged through [`Log::callbacks`].
pub struct Log {
    messages: RefCell<VecDeque<String>>,
    keep: usize,
}

impl Log {
    /// A log that keeps the last `keep` messages.
    pub fn new(keep: usize) -> Box<Self> {
        Box::new(Self {
            messages: RefCell::new(VecDeque::new()),
            keep,
        })
    }

    /// Callbacks whose logger writes here, with libc's memory functions (FMI 2.0
    /// requires them of a host). The log must outlive every instance given them.
    pub fn callbacks(&self) -> CallbackFunctions {
        let env = self as *const Log as *mut c_void;
        // SAFETY: `Status` is a `#[repr(C)]` int-sized enum, so a logger taking a
        // `c_int` in its place has the same ABI as the layer's `FixedLogger`.
        let logger = unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(ComponentEnvironment, FmiString, c_int, FmiString, FmiString),
                FixedLogger,
            >(log_message)
        };
        let mut callbacks = callbacks_with(logger, env);
        callbacks.allocate_memory = Some(calloc);
        callbacks.free_memory = Some(free);
        callbacks
    }

    /// Takes every message kept so far.
    pub fn take(&self) -> Vec<String> {
        self.messages.borrow_mut().drain(..).collect()
    }

    /// The kept messages, `: `-prefixed and joined, or empty: the end of an error.
    pub fn why(&self) -> String {
        let m = self.messages.borrow();
        if m.is_empty() {
            String::new()
        } else {
            format!(": {}", Vec::from(m.clone()).join("; "))
        }
    }

    fn push(&self, line: String) {
        let mut m = self.messages.borrow_mut();
        if m.len() == self.keep {
            m.pop_front();
        }
        m.push_back(line);
    }
}

/// The logger. The status is taken as an `int`, so a value outside FMI's range
/// from a third-party FMU is a word in the message, not undefined behaviour.
/// Variadic arguments are not read: a message's `%` directives print as written.
unsafe extern "C" fn log_message(
    env: ComponentEnvironment,
    _name: FmiString,
    status: c_int,
    category: FmiString,
    message: FmiString,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: the FMU passes NULL or NUL-terminated strings, valid for the call.
    let text = |p: FmiString| unsafe { super::ffi::text(p) };
    // SAFETY: `env` is the `Log` whose callbacks the instance was given, which
    // outlives it; a log is used from the thread that calls its instances.
    let log = unsafe { &*(env as *const Log) };
    log.push(format!(
        "[{}] {}: {}",
        status_name(status),
        text(category),
        text(message)
    ));
}

unsafe extern "C" fn calloc(n: usize, size: usize) -> *mut c_void {
    // SAFETY: libc's calloc, as FMI's allocateMemory asks.
    unsafe { libc::calloc(n, size) }
}

unsafe extern "C" fn free(p: *mut c_void) {
    // SAFETY: libc's free of a block from `calloc` above (or NULL).
    unsafe { libc::free(p) }
}

/// One co-simulation instance of a [`Library`], with its own log; freed on drop.
pub struct Instance<'a> {
    library: &'a Library,
    c: Component,
    log: Box<Log>,
    _callbacks: Box<CallbackFunctions>,
}

/// How many of an instance's messages are kept for its errors.
const KEPT_MESSAGES: usize = 8;

impl<'a> Instance<'a> {
    /// fmi2Instantiate as a co-simulation slave; `resources` is the FMU's
    /// `resources/` URI, if any.
    pub fn new(
        library: &'a Library,
        name: &str,
        guid: &str,
        resources: Option<&CStr>,
    ) -> Result<Self, CallError> {
        let failed = |what: &str| CallError {
            call: "fmi2Instantiate".into(),
            status: "refused",
            why: format!(": {what} holds a NUL byte"),
        };
        let cname = CString::new(name).map_err(|_| failed("the instance name"))?;
        let cguid = CString::new(guid).map_err(|_| failed("the GUID"))?;
        let log = Log::new(KEPT_MESSAGES);
        let callbacks = Box::new(log.callbacks());
        // SAFETY: valid strings; the callbacks and the log are boxed and outlive
        // the instance (freed in Drop before they are).
        let c = unsafe {
            (library.functions.instantiate)(
                cname.as_ptr(),
                1,
                cguid.as_ptr(),
                resources.map_or(std::ptr::null(), CStr::as_ptr),
                &*callbacks,
                0,
                0,
            )
        };
        let this = Self {
            library,
            c,
            log,
            _callbacks: callbacks,
        };
        if c.is_null() {
            return Err(CallError {
                call: "fmi2Instantiate".into(),
                status: "NULL",
                why: this.why(),
            });
        }
        Ok(this)
    }

    /// The C handle, for calls this type does not wrap.
    pub fn component(&self) -> Component {
        self.c
    }

    pub fn functions(&self) -> &Functions {
        &self.library.functions
    }

    /// The instance's last logged messages, for an error.
    pub fn why(&self) -> String {
        self.log.why()
    }

    /// OK or Warning is success; Discard, Error, Fatal, Pending or a value no FMU
    /// should return is a [`CallError`] naming `call`.
    pub fn check(&self, status: c_int, call: impl Into<String>) -> Result<(), CallError> {
        if status == 0 || status == 1 {
            Ok(())
        } else {
            Err(CallError {
                call: call.into(),
                status: status_name(status),
                why: self.why(),
            })
        }
    }

    /// fmi2SetupExperiment with no tolerance and no stop time.
    pub fn setup(&self, start: f64) -> Result<(), CallError> {
        // SAFETY: a live instance of this library.
        let s = unsafe { (self.functions().setup)(self.c, 0, 0.0, start, 0, 0.0) };
        self.check(s, "fmi2SetupExperiment")
    }

    pub fn enter_init(&self) -> Result<(), CallError> {
        // SAFETY: a live instance of this library.
        let s = unsafe { (self.functions().enter_init)(self.c) };
        self.check(s, "fmi2EnterInitializationMode")
    }

    pub fn exit_init(&self) -> Result<(), CallError> {
        // SAFETY: a live instance of this library.
        let s = unsafe { (self.functions().exit_init)(self.c) };
        self.check(s, "fmi2ExitInitializationMode")
    }

    pub fn terminate(&self) -> Result<(), CallError> {
        // SAFETY: a live instance of this library.
        let s = unsafe { (self.functions().terminate)(self.c) };
        self.check(s, "fmi2Terminate")
    }

    pub fn get_reals(&self, vrs: &[ValueReference], out: &mut [f64]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: arrays of vrs.len() elements each.
        let s = unsafe {
            (self.functions().get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        self.check(s, "fmi2GetReal")
    }

    pub fn get_integer(&self, vr: ValueReference) -> Result<i32, CallError> {
        let mut v: c_int = 0;
        // SAFETY: one value reference and one out-value.
        let s = unsafe { (self.functions().get_integer)(self.c, &vr, 1, &mut v) };
        self.check(s, "fmi2GetInteger").map(|()| v)
    }

    pub fn set_reals(&self, vrs: &[ValueReference], values: &[f64]) -> Result<(), CallError> {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of vrs.len() elements each.
        let s = unsafe {
            (self.functions().set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check(s, "fmi2SetReal")
    }

    pub fn set_integer(&self, vr: ValueReference, value: i32) -> Result<(), CallError> {
        // SAFETY: one value reference and one value.
        let s = unsafe { (self.functions().set_integer)(self.c, &vr, 1, &value) };
        self.check(s, "fmi2SetInteger")
    }

    pub fn set_boolean(&self, vr: ValueReference, value: bool) -> Result<(), CallError> {
        let v = c_int::from(value);
        // SAFETY: one value reference and one value.
        let s = unsafe { (self.functions().set_boolean)(self.c, &vr, 1, &v) };
        self.check(s, "fmi2SetBoolean")
    }

    pub fn set_string(&self, vr: ValueReference, value: &str) -> Result<(), CallError> {
        let v = CString::new(value).map_err(|_| CallError {
            call: "fmi2SetString".into(),
            status: "refused",
            why: format!(": {value:?} holds a NUL byte"),
        })?;
        let p: *const c_char = v.as_ptr();
        // SAFETY: one value reference and one NUL-terminated string.
        let s = unsafe { (self.functions().set_string)(self.c, &vr, 1, &p) };
        self.check(s, "fmi2SetString")
    }

    pub fn do_step(&self, t: f64, h: f64) -> Result<(), CallError> {
        // SAFETY: a live instance of this library.
        let s = unsafe { (self.functions().do_step)(self.c, t, h, 1) };
        self.check(s, "fmi2DoStep")
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once; its callbacks are still alive.
        unsafe { (self.functions().free)(self.c) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_binary_is_named() {
        let path = Path::new("/nonexistent/QuadLegController.so");
        match Library::load(path) {
            Err(LoadError::Library { path: p, .. }) => assert_eq!(p, path),
            Err(e) => panic!("{e}"),
            Ok(_) => panic!("loaded a missing file"),
        }
    }

    #[test]
    fn a_library_without_fmi_functions_names_the_first_it_lacks() {
        // libc is a shared library with no fmi2 symbols on every Linux.
        let libc = if cfg!(target_os = "linux") {
            "libc.so.6"
        } else {
            return;
        };
        match Library::load(Path::new(libc)) {
            Err(LoadError::MissingFunction { function, .. }) => {
                assert_eq!(function, "fmi2Instantiate")
            }
            Err(e) => panic!("{e}"),
            Ok(_) => panic!("libc is no FMU"),
        }
    }

    #[test]
    fn statuses_are_named_and_an_invalid_one_is_said_to_be() {
        assert_eq!(status_name(3), "Error");
        assert_eq!(status_name(17), "an invalid status");
    }

    #[test]
    fn a_log_keeps_its_last_messages() {
        let log = Log::new(2);
        for m in ["a", "b", "c"] {
            log.push(m.into());
        }
        assert_eq!(log.why(), ": b; c");
        assert_eq!(log.take(), ["b", "c"]);
        assert_eq!(log.why(), "");
    }
}
