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
pub use quadleg_fmi::fmi2::linked as abi;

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
