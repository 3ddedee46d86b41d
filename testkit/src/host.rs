//! A Rust host for this FMU through its C ABI: the tests and benchmarks drive the
//! FMU through the exported `fmi2*` symbols, exactly as a C master would, instead
//! of calling the model directly.

use quadleg_fmi::fmi2::Describe as _;
use std::ffi::{CStr, CString, c_void};

use quadleg::model::LegController;
use quadleg_fmi::Model;
use quadleg_fmi::fmi2::ffi::{
    CallbackFunctions, Component, ComponentEnvironment, FmiString, Status, ValueReference,
    callbacks_with,
};

/// The FMU's C functions, as a C host declares them: linked from this library.
#[allow(clippy::too_many_arguments)]
pub mod abi {
    use std::ffi::c_char;

    use quadleg_fmi::fmi2::ffi::{
        CallbackFunctions, Component, FmiString, FmuState, Status, ValueReference,
    };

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
        pub fn fmi2SetDebugLogging(
            c: Component,
            on: i32,
            n: usize,
            cats: *const FmiString,
        ) -> Status;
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
        pub fn fmi2GetReal(
            c: Component,
            vr: *const ValueReference,
            n: usize,
            v: *mut f64,
        ) -> Status;
        pub fn fmi2GetInteger(
            c: Component,
            vr: *const ValueReference,
            n: usize,
            v: *mut i32,
        ) -> Status;
        pub fn fmi2GetBoolean(
            c: Component,
            vr: *const ValueReference,
            n: usize,
            v: *mut i32,
        ) -> Status;
        pub fn fmi2GetString(
            c: Component,
            vr: *const ValueReference,
            n: usize,
            v: *mut FmiString,
        ) -> Status;
        pub fn fmi2SetReal(
            c: Component,
            vr: *const ValueReference,
            n: usize,
            v: *const f64,
        ) -> Status;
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
    const _: () = {
        use quadleg_fmi::fmi2::ffi::types as t;
        let _: t::Instantiate = fmi2Instantiate;
        let _: t::FreeInstance = fmi2FreeInstance;
        let _: t::SetupExperiment<Status> = fmi2SetupExperiment;
        let _: t::Plain<Status> = fmi2EnterInitializationMode;
        let _: t::Plain<Status> = fmi2ExitInitializationMode;
        let _: t::Plain<Status> = fmi2Terminate;
        let _: t::Plain<Status> = fmi2Reset;
        let _: t::Plain<Status> = fmi2CancelStep;
        let _: t::GetReal<Status> = fmi2GetReal;
        let _: t::GetInteger<Status> = fmi2GetInteger;
        let _: t::GetInteger<Status> = fmi2GetBoolean;
        let _: t::SetReal<Status> = fmi2SetReal;
        let _: t::SetInteger<Status> = fmi2SetInteger;
        let _: t::SetInteger<Status> = fmi2SetBoolean;
        let _: t::SetString<Status> = fmi2SetString;
        let _: t::GetFmuState<Status> = fmi2GetFMUstate;
        let _: t::SetFmuState<Status> = fmi2SetFMUstate;
        let _: t::FreeFmuState<Status> = fmi2FreeFMUstate;
        let _: t::SerializedFmuStateSize<Status> = fmi2SerializedFMUstateSize;
        let _: t::SerializeFmuState<Status> = fmi2SerializeFMUstate;
        let _: t::DeSerializeFmuState<Status> = fmi2DeSerializeFMUstate;
    };
}

use abi::*;

unsafe extern "C" fn to_stderr(
    _: ComponentEnvironment,
    name: FmiString,
    status: Status,
    _: FmiString,
    message: FmiString,
) {
    // SAFETY: the FMU passes NUL-terminated strings.
    let text = |p: FmiString| unsafe { CStr::from_ptr(p) }.to_string_lossy();
    eprintln!("[{status:?}] {}: {}", text(name), text(message));
}

/// The callbacks a host passes: a logger that writes to stderr.
pub fn stderr_callbacks() -> CallbackFunctions {
    callbacks_with(to_stderr, std::ptr::null_mut::<c_void>())
}

/// The value reference of a variable, by name.
pub fn vr(name: &str) -> ValueReference {
    LegController::info()
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable `{name}`"))
        .value_reference
}

fn ok(status: Status, what: &str) -> Result<(), String> {
    if status <= Status::Warning {
        Ok(())
    } else {
        Err(format!("{what} returned {status:?}"))
    }
}

/// One instance, freed on drop.
pub struct Instance {
    c: Component,
    _callbacks: Box<CallbackFunctions>,
}

impl Instance {
    /// fmi2Instantiate and fmi2SetupExperiment (no stop time); in initialization mode.
    pub fn new(name: &str) -> Result<Self, String> {
        let callbacks = Box::new(stderr_callbacks());
        let name = CString::new(name).map_err(|e| e.to_string())?;
        let guid = CString::new(LegController::info().guid()).expect("no NUL in a GUID");
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                std::ptr::null(),
                &*callbacks,
                0,
                0,
            )
        };
        if c.is_null() {
            return Err("fmi2Instantiate returned NULL".into());
        }
        let this = Self {
            c,
            _callbacks: callbacks,
        };
        ok(
            // SAFETY: a live instance.
            unsafe { fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) },
            "fmi2SetupExperiment",
        )?;
        ok(
            // SAFETY: a live instance and arrays of the stated length.
            unsafe { fmi2EnterInitializationMode(c) },
            "fmi2EnterInitializationMode",
        )?;
        Ok(this)
    }

    pub fn set_real(&self, name: &str, value: f64) -> Result<(), String> {
        ok(
            // SAFETY: a live instance and arrays of the stated length.
            unsafe { fmi2SetReal(self.c, &vr(name), 1, &value) },
            "fmi2SetReal",
        )
    }
    pub fn set_integer(&self, name: &str, value: i32) -> Result<(), String> {
        ok(
            // SAFETY: a live instance and arrays of the stated length.
            unsafe { fmi2SetInteger(self.c, &vr(name), 1, &value) },
            "fmi2SetInteger",
        )
    }
    pub fn set_boolean(&self, name: &str, value: bool) -> Result<(), String> {
        ok(
            // SAFETY: a live instance and arrays of the stated length.
            unsafe { fmi2SetBoolean(self.c, &vr(name), 1, &i32::from(value)) },
            "fmi2SetBoolean",
        )
    }
    pub fn set_string(&self, name: &str, value: &str) -> Result<(), String> {
        let value = CString::new(value).map_err(|e| e.to_string())?;
        ok(
            // SAFETY: a live instance and arrays of the stated length.
            unsafe { fmi2SetString(self.c, &vr(name), 1, &value.as_ptr()) },
            "fmi2SetString",
        )
    }

    /// fmi2ExitInitializationMode.
    pub fn start(self) -> Result<Self, String> {
        self.start_status().map(|(this, _)| this)
    }

    /// fmi2ExitInitializationMode, with its status (OK or Warning).
    pub fn start_status(self) -> Result<(Self, Status), String> {
        // SAFETY: a live instance.
        let status = unsafe { fmi2ExitInitializationMode(self.c) };
        ok(status, "fmi2ExitInitializationMode")?;
        Ok((self, status))
    }

    #[inline]
    pub fn do_step(&self, t: f64, h: f64) -> Result<(), String> {
        // SAFETY: a live instance and arrays of the stated length.
        ok(unsafe { fmi2DoStep(self.c, t, h, 1) }, "fmi2DoStep")
    }

    /// Sets Reals by value reference.
    #[inline]
    pub fn set_reals(&self, vrs: &[ValueReference], values: &[f64]) -> Result<(), String> {
        assert_eq!(vrs.len(), values.len());
        ok(
            // SAFETY: a live instance and arrays of the stated length.
            unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) },
            "fmi2SetReal",
        )
    }

    /// Reads Reals by value reference into `out`.
    #[inline]
    pub fn get_reals(&self, vrs: &[ValueReference], out: &mut [f64]) -> Result<(), String> {
        assert_eq!(vrs.len(), out.len());
        ok(
            // SAFETY: a live instance and arrays of the stated length.
            unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) },
            "fmi2GetReal",
        )
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: created by fmi2Instantiate and freed once.
        unsafe { fmi2FreeInstance(self.c) };
    }
}
