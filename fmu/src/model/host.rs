//! A Rust host for this FMU through its C ABI: the tests and benchmarks drive the
//! FMU through the exported `fmi2*` symbols, exactly as a C master would, instead
//! of calling the model directly.

use std::ffi::{CStr, CString, c_void};

use super::LegController;
use quadleg_fmi::Model;
use quadleg_fmi::ffi::{
    CallbackFunctions, Component, ComponentEnvironment, FmiString, Logger, Status, ValueReference,
};

unsafe extern "C" {
    fn fmi2Instantiate(
        name: FmiString,
        kind: i32,
        guid: FmiString,
        res: FmiString,
        cb: *const CallbackFunctions,
        visible: i32,
        logging: i32,
    ) -> Component;
    fn fmi2FreeInstance(c: Component);
    fn fmi2SetupExperiment(
        c: Component,
        tol_defined: i32,
        tol: f64,
        start: f64,
        stop_defined: i32,
        stop: f64,
    ) -> Status;
    fn fmi2EnterInitializationMode(c: Component) -> Status;
    fn fmi2ExitInitializationMode(c: Component) -> Status;
    fn fmi2DoStep(c: Component, t: f64, h: f64, no_prior: i32) -> Status;
    fn fmi2GetReal(c: Component, vr: *const ValueReference, n: usize, v: *mut f64) -> Status;
    fn fmi2SetReal(c: Component, vr: *const ValueReference, n: usize, v: *const f64) -> Status;
    fn fmi2SetInteger(c: Component, vr: *const ValueReference, n: usize, v: *const i32) -> Status;
    fn fmi2SetBoolean(c: Component, vr: *const ValueReference, n: usize, v: *const i32) -> Status;
    fn fmi2SetString(
        c: Component,
        vr: *const ValueReference,
        n: usize,
        v: *const FmiString,
    ) -> Status;
}

unsafe extern "C" fn to_stderr(
    _: ComponentEnvironment,
    name: FmiString,
    _: Status,
    _: FmiString,
    message: FmiString,
) {
    // SAFETY: the FMU passes NUL-terminated strings.
    let text = |p: FmiString| unsafe { CStr::from_ptr(p) }.to_string_lossy();
    eprintln!("{}: {}", text(name), text(message));
}

/// The callbacks a host passes: a logger that writes to stderr.
pub fn stderr_callbacks() -> CallbackFunctions {
    CallbackFunctions {
        // SAFETY: the same leading arguments; the FMU never passes variadic ones,
        // and x86-64 and aarch64 pass fixed arguments alike to variadic callees.
        logger: Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(ComponentEnvironment, FmiString, Status, FmiString, FmiString),
                Logger,
            >(to_stderr)
        }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut::<c_void>(),
    }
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
        ok(
            // SAFETY: a live instance and arrays of the stated length.
            unsafe { fmi2ExitInitializationMode(self.c) },
            "fmi2ExitInitializationMode",
        )?;
        Ok(self)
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
