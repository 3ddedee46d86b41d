//! The `fmi3*` functions of a model that `export_fmi3!` exports into the same
//! binary, declared once for the hosts that link the model (the test kit's
//! FMI 3.0 host, the layer's own tests) rather than load it. Nothing calls
//! them unless it links such a model.

#![allow(clippy::too_many_arguments)]

use std::ffi::c_char;

use super::ffi::*;

unsafe extern "C" {
    pub fn fmi3GetVersion() -> *const c_char;
    pub fn fmi3SetDebugLogging(
        c: Instance,
        on: Boolean,
        n: usize,
        cats: *const FmiString,
    ) -> Status;
    pub fn fmi3InstantiateModelExchange(
        name: FmiString,
        token: FmiString,
        resources: FmiString,
        visible: Boolean,
        logging_on: Boolean,
        env: InstanceEnvironment,
        log: Option<LogMessageCallback>,
    ) -> Instance;
    pub fn fmi3InstantiateCoSimulation(
        name: FmiString,
        token: FmiString,
        resources: FmiString,
        visible: Boolean,
        logging_on: Boolean,
        event_mode_used: Boolean,
        early_return_allowed: Boolean,
        required: *const ValueReference,
        n_required: usize,
        env: InstanceEnvironment,
        log: Option<LogMessageCallback>,
        intermediate: Option<IntermediateUpdateCallback>,
    ) -> Instance;
    pub fn fmi3InstantiateScheduledExecution(
        name: FmiString,
        token: FmiString,
        resources: FmiString,
        visible: Boolean,
        logging_on: Boolean,
        env: InstanceEnvironment,
        log: Option<LogMessageCallback>,
        clock_update: Option<ClockUpdateCallback>,
        lock: Option<LockPreemptionCallback>,
        unlock: Option<UnlockPreemptionCallback>,
    ) -> Instance;
    pub fn fmi3FreeInstance(c: Instance);
    pub fn fmi3EnterInitializationMode(
        c: Instance,
        tol_defined: Boolean,
        tol: f64,
        start: f64,
        stop_defined: Boolean,
        stop: f64,
    ) -> Status;
    pub fn fmi3ExitInitializationMode(c: Instance) -> Status;
    pub fn fmi3EnterEventMode(c: Instance) -> Status;
    pub fn fmi3Terminate(c: Instance) -> Status;
    pub fn fmi3Reset(c: Instance) -> Status;
    pub fn fmi3GetFloat64(c: Instance, vr: *const u32, nvr: usize, v: *mut f64, n: usize)
    -> Status;
    pub fn fmi3SetFloat64(
        c: Instance,
        vr: *const u32,
        nvr: usize,
        v: *const f64,
        n: usize,
    ) -> Status;
    pub fn fmi3GetFloat32(c: Instance, vr: *const u32, nvr: usize, v: *mut f32, n: usize)
    -> Status;
    pub fn fmi3SetUInt16(
        c: Instance,
        vr: *const u32,
        nvr: usize,
        v: *const u16,
        n: usize,
    ) -> Status;
    pub fn fmi3GetInt32(c: Instance, vr: *const u32, nvr: usize, v: *mut i32, n: usize) -> Status;
    pub fn fmi3SetInt32(c: Instance, vr: *const u32, nvr: usize, v: *const i32, n: usize)
    -> Status;
    pub fn fmi3GetInt64(c: Instance, vr: *const u32, nvr: usize, v: *mut i64, n: usize) -> Status;
    pub fn fmi3SetInt64(c: Instance, vr: *const u32, nvr: usize, v: *const i64, n: usize)
    -> Status;
    pub fn fmi3GetBoolean(c: Instance, vr: *const u32, nvr: usize, v: *mut u8, n: usize) -> Status;
    pub fn fmi3SetBoolean(
        c: Instance,
        vr: *const u32,
        nvr: usize,
        v: *const u8,
        n: usize,
    ) -> Status;
    pub fn fmi3GetString(
        c: Instance,
        vr: *const u32,
        nvr: usize,
        v: *mut FmiString,
        n: usize,
    ) -> Status;
    pub fn fmi3SetString(
        c: Instance,
        vr: *const u32,
        nvr: usize,
        v: *const FmiString,
        n: usize,
    ) -> Status;
    pub fn fmi3GetBinary(
        c: Instance,
        vr: *const u32,
        nvr: usize,
        sizes: *mut usize,
        v: *mut Binary,
        n: usize,
    ) -> Status;
    pub fn fmi3GetClock(c: Instance, vr: *const u32, nvr: usize, v: *mut u8) -> Status;
    pub fn fmi3GetFMUState(c: Instance, s: *mut FmuState) -> Status;
    pub fn fmi3SetFMUState(c: Instance, s: FmuState) -> Status;
    pub fn fmi3FreeFMUState(c: Instance, s: *mut FmuState) -> Status;
    pub fn fmi3SerializedFMUStateSize(c: Instance, s: FmuState, size: *mut usize) -> Status;
    pub fn fmi3SerializeFMUState(c: Instance, s: FmuState, out: *mut u8, size: usize) -> Status;
    pub fn fmi3DeserializeFMUState(
        c: Instance,
        b: *const u8,
        size: usize,
        s: *mut FmuState,
    ) -> Status;
    pub fn fmi3GetVariableDependencies(
        c: Instance,
        dependent: u32,
        element_indices: *mut usize,
        independents: *mut u32,
        independent_indices: *mut usize,
        kinds: *mut DependencyKind,
        n: usize,
    ) -> Status;
    pub fn fmi3GetNumberOfContinuousStates(c: Instance, n: *mut usize) -> Status;
    pub fn fmi3EnterStepMode(c: Instance) -> Status;
    pub fn fmi3DoStep(
        c: Instance,
        t: f64,
        h: f64,
        no_prior: Boolean,
        event: *mut Boolean,
        terminate: *mut Boolean,
        early: *mut Boolean,
        last: *mut f64,
    ) -> Status;
}

// Each declaration is the C function as `ffi::types` has it: one that goes
// stale fails to compile here (those without a type in `ffi::types`, the
// instantiations this layer refuses and the absent functions, are not checked).
crate::__fmi3_check_types!();
const _: () = {
    use super::ffi::types as t;
    let _: t::GetValues<f64, Status> = fmi3GetFloat64;
    let _: t::SetValues<f64, Status> = fmi3SetFloat64;
    let _: t::GetValues<f32, Status> = fmi3GetFloat32;
    let _: t::SetValues<u16, Status> = fmi3SetUInt16;
    let _: t::GetValues<i32, Status> = fmi3GetInt32;
    let _: t::SetValues<i32, Status> = fmi3SetInt32;
    let _: t::GetValues<i64, Status> = fmi3GetInt64;
    let _: t::SetValues<i64, Status> = fmi3SetInt64;
    let _: t::GetValues<Boolean, Status> = fmi3GetBoolean;
    let _: t::SetValues<Boolean, Status> = fmi3SetBoolean;
};
