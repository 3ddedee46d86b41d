//! The `fmi2*` functions of a model that `export_fmi2!` exports into the same
//! binary, declared once for the hosts that link the model (the test kit's
//! FMI 2.0 host, the hostile-host tests) rather than load it. Nothing calls them
//! unless it links such a model.

#![allow(clippy::too_many_arguments)]

use std::ffi::c_char;

use super::ffi::{CallbackFunctions, Component, FmiString, FmuState, Status, ValueReference};

unsafe extern "C" {
    pub fn fmi2Instantiate(
        name: FmiString,
        kind: i32,
        guid: FmiString,
        res: FmiString,
        cb: *const CallbackFunctions,
        visible: i32,
        logging: i32,
    ) -> Component;
    pub fn fmi2FreeInstance(c: Component);
    pub fn fmi2SetDebugLogging(c: Component, on: i32, n: usize, cats: *const FmiString) -> Status;
    pub fn fmi2SetupExperiment(
        c: Component,
        td: i32,
        tol: f64,
        t0: f64,
        sd: i32,
        t1: f64,
    ) -> Status;
    pub fn fmi2EnterInitializationMode(c: Component) -> Status;
    pub fn fmi2ExitInitializationMode(c: Component) -> Status;
    pub fn fmi2Terminate(c: Component) -> Status;
    pub fn fmi2Reset(c: Component) -> Status;
    pub fn fmi2GetReal(c: Component, vr: *const ValueReference, n: usize, v: *mut f64) -> Status;
    pub fn fmi2GetInteger(c: Component, vr: *const ValueReference, n: usize, v: *mut i32)
    -> Status;
    pub fn fmi2GetBoolean(c: Component, vr: *const ValueReference, n: usize, v: *mut i32)
    -> Status;
    pub fn fmi2GetString(
        c: Component,
        vr: *const ValueReference,
        n: usize,
        v: *mut FmiString,
    ) -> Status;
    pub fn fmi2SetReal(c: Component, vr: *const ValueReference, n: usize, v: *const f64) -> Status;
    pub fn fmi2SetInteger(
        c: Component,
        vr: *const ValueReference,
        n: usize,
        v: *const i32,
    ) -> Status;
    pub fn fmi2SetBoolean(
        c: Component,
        vr: *const ValueReference,
        n: usize,
        v: *const i32,
    ) -> Status;
    pub fn fmi2SetString(
        c: Component,
        vr: *const ValueReference,
        n: usize,
        v: *const FmiString,
    ) -> Status;
    pub fn fmi2GetFMUstate(c: Component, s: *mut FmuState) -> Status;
    pub fn fmi2SetFMUstate(c: Component, s: FmuState) -> Status;
    pub fn fmi2FreeFMUstate(c: Component, s: *mut FmuState) -> Status;
    pub fn fmi2SerializedFMUstateSize(c: Component, s: FmuState, size: *mut usize) -> Status;
    pub fn fmi2SerializeFMUstate(
        c: Component,
        s: FmuState,
        out: *mut c_char,
        size: usize,
    ) -> Status;
    pub fn fmi2DeSerializeFMUstate(
        c: Component,
        bytes: *const c_char,
        size: usize,
        s: *mut FmuState,
    ) -> Status;
    pub fn fmi2DoStep(c: Component, t: f64, h: f64, no_prior: i32) -> Status;
    pub fn fmi2CancelStep(c: Component) -> Status;
    pub fn fmi2GetStatus(c: Component, kind: i32, v: *mut Status) -> Status;
    pub fn fmi2GetRealStatus(c: Component, kind: i32, v: *mut f64) -> Status;
    pub fn fmi2GetBooleanStatus(c: Component, kind: i32, v: *mut i32) -> Status;
    pub fn fmi2GetDirectionalDerivative(
        c: Component,
        u: *const ValueReference,
        nu: usize,
        z: *const ValueReference,
        nz: usize,
        dz: *const f64,
        du: *mut f64,
    ) -> Status;
}

// The declarations above are the C functions as `ffi::types` has them: a
// copy that goes stale fails to compile here.
crate::__fmi2_check_types!();
