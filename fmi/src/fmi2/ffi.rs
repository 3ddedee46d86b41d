//! The FMI 2.0 C types (fmi2TypesPlatform.h, fmi2FunctionTypes.h), as Rust sees them.

use std::ffi::{c_char, c_int, c_uint, c_void};

use crate::status::Code;

pub type Component = *mut c_void;
pub type ComponentEnvironment = *mut c_void;
pub type FmuState = *mut c_void;
pub type ValueReference = c_uint;
pub type Real = f64;
pub type Integer = c_int;
pub type Boolean = c_int;
pub type Char = c_char;
pub type FmiString = *const c_char;
pub type Byte = c_char;

pub const TRUE: Boolean = 1;
pub const FALSE: Boolean = 0;

/// fmi2Status. `#[repr(C)]` enums are `int`-sized on every platform FMI targets.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

impl From<Code> for Status {
    fn from(code: Code) -> Self {
        match code {
            Code::Ok => Self::Ok,
            Code::Warning => Self::Warning,
            Code::Discard => Self::Discard,
            Code::Error => Self::Error,
            Code::Fatal => Self::Fatal,
        }
    }
}

/// fmi2Type.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmuType {
    ModelExchange = 0,
    CoSimulation = 1,
}

/// fmi2StatusKind, passed as a plain int so that an out-of-range value is no UB.
pub type StatusKind = c_int;
pub const DO_STEP_STATUS: StatusKind = 0;
pub const PENDING_STATUS: StatusKind = 1;
pub const LAST_SUCCESSFUL_TIME: StatusKind = 2;
pub const TERMINATED: StatusKind = 3;

/// fmi2CallbackLogger: variadic in C; the FMU never passes variadic arguments.
pub type Logger =
    unsafe extern "C" fn(ComponentEnvironment, FmiString, Status, FmiString, FmiString, ...);
pub type AllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
pub type FreeMemory = unsafe extern "C" fn(*mut c_void);
pub type StepFinished = unsafe extern "C" fn(ComponentEnvironment, Status);

/// fmi2CallbackFunctions. Every pointer may be NULL when a careless host passes it so.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct CallbackFunctions {
    pub logger: Option<Logger>,
    pub allocate_memory: Option<AllocateMemory>,
    pub free_memory: Option<FreeMemory>,
    pub step_finished: Option<StepFinished>,
    pub component_environment: ComponentEnvironment,
}

/// A logger written in Rust, which cannot define a variadic function.
pub type FixedLogger =
    unsafe extern "C" fn(ComponentEnvironment, FmiString, Status, FmiString, FmiString);

/// Callbacks for a Rust host (tests, tools): `logger` as the FMU's logger, no
/// memory functions.
pub fn callbacks_with(logger: FixedLogger, environment: ComponentEnvironment) -> CallbackFunctions {
    CallbackFunctions {
        // SAFETY: the same leading arguments; this layer never passes variadic ones,
        // and on x86-64 and aarch64 fixed arguments are passed alike to variadic and
        // non-variadic callees.
        logger: Some(unsafe { std::mem::transmute::<FixedLogger, Logger>(logger) }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: environment,
    }
}

/// A C string a host or an FMU passed, as text: NULL reads as empty, bytes that
/// are not UTF-8 lossily. For hosts' loggers.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string that lives for the call.
pub unsafe fn text(p: FmiString) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: non-NULL, and NUL-terminated by the caller's promise.
        unsafe { std::ffi::CStr::from_ptr(p) }
            .to_string_lossy()
            .into_owned()
    }
}

/// The C signatures of the FMI 2.0 functions (fmi2FunctionTypes.h' `…TYPE`
/// typedefs), for hosts that load an FMU's binary: each name is the function's
/// without `fmi2`. A host uses the default status type `S = c_int`, not
/// [`Status`], so that a misbehaving FMU's out-of-range status is no undefined
/// behaviour in the host; `export_fmi2!` checks each export that has a type
/// here (22 of its 34) against it with `S = Status` at compile time, so the two
/// sides cannot drift apart.
pub mod types {
    use std::ffi::c_int;

    use super::{
        Boolean, Byte, CallbackFunctions, Component, FmiString, FmuState, Integer, Real,
        ValueReference,
    };

    pub type Instantiate = unsafe extern "C" fn(
        FmiString,
        c_int,
        FmiString,
        FmiString,
        *const CallbackFunctions,
        Boolean,
        Boolean,
    ) -> Component;
    pub type FreeInstance = unsafe extern "C" fn(Component);
    pub type SetupExperiment<S = c_int> =
        unsafe extern "C" fn(Component, Boolean, Real, Real, Boolean, Real) -> S;
    /// EnterInitializationMode, ExitInitializationMode, Terminate, Reset.
    pub type Plain<S = c_int> = unsafe extern "C" fn(Component) -> S;
    pub type GetReal<S = c_int> =
        unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Real) -> S;
    pub type GetInteger<S = c_int> =
        unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Integer) -> S;
    pub type SetReal<S = c_int> =
        unsafe extern "C" fn(Component, *const ValueReference, usize, *const Real) -> S;
    /// SetInteger and SetBoolean (fmi2Boolean is an int).
    pub type SetInteger<S = c_int> =
        unsafe extern "C" fn(Component, *const ValueReference, usize, *const Integer) -> S;
    pub type SetString<S = c_int> =
        unsafe extern "C" fn(Component, *const ValueReference, usize, *const FmiString) -> S;
    pub type DoStep<S = c_int> = unsafe extern "C" fn(Component, Real, Real, Boolean) -> S;
    pub type GetFmuState<S = c_int> = unsafe extern "C" fn(Component, *mut FmuState) -> S;
    pub type SetFmuState<S = c_int> = unsafe extern "C" fn(Component, FmuState) -> S;
    pub type FreeFmuState<S = c_int> = unsafe extern "C" fn(Component, *mut FmuState) -> S;
    pub type SerializedFmuStateSize<S = c_int> =
        unsafe extern "C" fn(Component, FmuState, *mut usize) -> S;
    pub type SerializeFmuState<S = c_int> =
        unsafe extern "C" fn(Component, FmuState, *mut Byte, usize) -> S;
    pub type DeSerializeFmuState<S = c_int> =
        unsafe extern "C" fn(Component, *const Byte, usize, *mut FmuState) -> S;
}
