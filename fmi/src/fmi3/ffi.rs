//! The FMI 3.0 C types (fmi3PlatformTypes.h, fmi3FunctionTypes.h), as Rust sees them.
//!
//! `fmi3Boolean` and `fmi3Clock` are C `bool`. They travel as a byte here, read as
//! "not zero": a Rust `bool` that is neither 0 nor 1 would be undefined behaviour,
//! and a careless host may pass one.

use std::ffi::{c_char, c_int, c_void};

use crate::status::Code;

pub type Instance = *mut c_void;
pub type InstanceEnvironment = *mut c_void;
pub type FmuState = *mut c_void;
pub type ValueReference = u32;
pub type Float32 = f32;
pub type Float64 = f64;
pub type Int8 = i8;
pub type UInt8 = u8;
pub type Int16 = i16;
pub type UInt16 = u16;
pub type Int32 = i32;
pub type UInt32 = u32;
pub type Int64 = i64;
pub type UInt64 = u64;
/// C `bool`, as a byte.
pub type Boolean = u8;
pub type Char = c_char;
pub type FmiString = *const c_char;
pub type Byte = u8;
pub type Binary = *const Byte;
/// C `bool`, as a byte.
pub type Clock = u8;

pub const TRUE: Boolean = 1;
pub const FALSE: Boolean = 0;

/// fmi3Status. `#[repr(C)]` enums are `int`-sized on every platform FMI targets.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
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

/// fmi3DependencyKind, written by the FMU as a plain int.
pub type DependencyKind = c_int;
/// fmi3IntervalQualifier, written by the FMU as a plain int.
pub type IntervalQualifier = c_int;

/// fmi3LogMessageCallback: no instance name, no variadic arguments.
pub type LogMessageCallback =
    unsafe extern "C" fn(InstanceEnvironment, Status, FmiString, FmiString);
pub type ClockUpdateCallback = unsafe extern "C" fn(InstanceEnvironment);
pub type IntermediateUpdateCallback = unsafe extern "C" fn(
    InstanceEnvironment,
    Float64,
    Boolean,
    Boolean,
    Boolean,
    Boolean,
    *mut Boolean,
    *mut Float64,
);
pub type LockPreemptionCallback = unsafe extern "C" fn();
pub type UnlockPreemptionCallback = unsafe extern "C" fn();

/// The C types of the functions a host calls, declared once: `export_fmi3!`
/// checks each of its exports against its type at compile time, and hosts (the
/// test kit's FMI 3.0 checks, the tests) call through them. The status type is
/// a parameter: a host that must survive a garbage status reads a plain
/// `c_int`, the exports return [`Status`].
pub mod types {
    use std::ffi::{c_char, c_int};

    use super::{
        Boolean, Byte, Float64, FmiString, FmuState, Instance, InstanceEnvironment,
        IntermediateUpdateCallback, LogMessageCallback, ValueReference,
    };

    pub type GetVersion = unsafe extern "C" fn() -> *const c_char;
    pub type SetDebugLogging<S = c_int> =
        unsafe extern "C" fn(Instance, Boolean, usize, *const FmiString) -> S;
    pub type InstantiateCoSimulation = unsafe extern "C" fn(
        FmiString,
        FmiString,
        FmiString,
        Boolean,
        Boolean,
        Boolean,
        Boolean,
        *const ValueReference,
        usize,
        InstanceEnvironment,
        Option<LogMessageCallback>,
        Option<IntermediateUpdateCallback>,
    ) -> Instance;
    pub type FreeInstance = unsafe extern "C" fn(Instance);
    pub type EnterInitializationMode<S = c_int> =
        unsafe extern "C" fn(Instance, Boolean, Float64, Float64, Boolean, Float64) -> S;
    /// ExitInitializationMode, EnterEventMode, EnterStepMode, Terminate, Reset.
    pub type Plain<S = c_int> = unsafe extern "C" fn(Instance) -> S;
    /// fmi3GetFloat64, fmi3GetInt32 and every other typed getter, with `T` the
    /// value's C type.
    pub type GetValues<T, S = c_int> =
        unsafe extern "C" fn(Instance, *const ValueReference, usize, *mut T, usize) -> S;
    /// fmi3SetFloat64 and every other typed setter.
    pub type SetValues<T, S = c_int> =
        unsafe extern "C" fn(Instance, *const ValueReference, usize, *const T, usize) -> S;
    pub type DoStep<S = c_int> = unsafe extern "C" fn(
        Instance,
        Float64,
        Float64,
        Boolean,
        *mut Boolean,
        *mut Boolean,
        *mut Boolean,
        *mut Float64,
    ) -> S;
    pub type GetFmuState<S = c_int> = unsafe extern "C" fn(Instance, *mut FmuState) -> S;
    pub type SetFmuState<S = c_int> = unsafe extern "C" fn(Instance, FmuState) -> S;
    pub type FreeFmuState<S = c_int> = unsafe extern "C" fn(Instance, *mut FmuState) -> S;
    pub type SerializedFmuStateSize<S = c_int> =
        unsafe extern "C" fn(Instance, FmuState, *mut usize) -> S;
    pub type SerializeFmuState<S = c_int> =
        unsafe extern "C" fn(Instance, FmuState, *mut Byte, usize) -> S;
    pub type DeserializeFmuState<S = c_int> =
        unsafe extern "C" fn(Instance, *const Byte, usize, *mut FmuState) -> S;
}
