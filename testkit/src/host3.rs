//! The FMI 3.0 counterpart of [`crate::host`]: the controller FMU driven through
//! its exported `fmi3*` symbols, as a C master does. The symbols are declared
//! once, in `quadleg_fmi::fmi3::linked`, and checked there against
//! `quadleg_fmi::fmi3::ffi::types`.

use std::ffi::{CStr, CString};

use quadleg::model::LegController;
use quadleg_fmi::Model;
use quadleg_fmi::fmi3::ffi::{
    FALSE, FmiString, FmuState, Instance as Handle, InstanceEnvironment, Status, TRUE,
    ValueReference,
};
use quadleg_fmi::fmi3::{self, instantiation_token};

/// The FMU's C functions, as a C host declares them: linked from this library.
pub use quadleg_fmi::fmi3::linked as abi;

use abi::*;

unsafe extern "C" fn to_stderr(_: InstanceEnvironment, status: Status, _: FmiString, m: FmiString) {
    // SAFETY: the FMU passes a NUL-terminated message.
    let message = unsafe { CStr::from_ptr(m) };
    eprintln!("fmi3 {status:?}: {}", message.to_string_lossy());
}

/// The FMI 3.0 value reference of a variable or array, by name.
pub fn vr(name: &str) -> ValueReference {
    let info = LegController::info();
    let index = info
        .groups()
        .iter()
        .position(|g| g.name(info) == name)
        .unwrap_or_else(|| panic!("no FMI 3.0 variable `{name}`"));
    fmi3::value_reference(index)
}

fn ok(status: Status, what: &str) -> Result<(), String> {
    if status == Status::Ok || status == Status::Warning {
        Ok(())
    } else {
        Err(format!("{what} returned {status:?}"))
    }
}

/// One co-simulation instance, freed on drop.
pub struct Instance3 {
    c: Handle,
}

impl Instance3 {
    /// fmi3InstantiateCoSimulation: no event mode, no early return.
    pub fn new(name: &str) -> Result<Self, String> {
        let name = CString::new(name).map_err(|e| e.to_string())?;
        let token =
            CString::new(instantiation_token(LegController::info())).expect("no NUL in a token");
        // SAFETY: valid strings and callback, no required intermediate variables.
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                FALSE,
                FALSE,
                FALSE,
                FALSE,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                Some(to_stderr),
                None,
            )
        };
        if c.is_null() {
            return Err("fmi3InstantiateCoSimulation returned NULL".into());
        }
        Ok(Self { c })
    }

    /// The handle, for a test that calls a function this host does not wrap.
    pub fn handle(&self) -> Handle {
        self.c
    }

    pub fn set_int64(&self, name: &str, value: i64) -> Result<(), String> {
        // SAFETY: a live instance; one value reference, one value.
        let s = unsafe { fmi3SetInt64(self.c, &vr(name), 1, &value, 1) };
        ok(s, "fmi3SetInt64")
    }

    /// fmi3EnterInitializationMode (start 0, stop `stop`) and
    /// fmi3ExitInitializationMode.
    pub fn initialize(&self, stop: f64) -> Result<(), String> {
        // SAFETY: a live instance.
        let s = unsafe { fmi3EnterInitializationMode(self.c, FALSE, 0.0, 0.0, TRUE, stop) };
        ok(s, "fmi3EnterInitializationMode")?;
        // SAFETY: a live instance.
        let s = unsafe { fmi3ExitInitializationMode(self.c) };
        ok(s, "fmi3ExitInitializationMode")
    }

    /// fmi3DoStep; an event, a termination or an early return is an error here,
    /// since this FMU asks for none.
    pub fn do_step(&self, t: f64, h: f64) -> Result<(), String> {
        let (mut event, mut terminate, mut early, mut last) = (TRUE, TRUE, TRUE, 0.0);
        // SAFETY: a live instance and a place for each output.
        let s = unsafe {
            fmi3DoStep(
                self.c,
                t,
                h,
                TRUE,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        ok(s, "fmi3DoStep")?;
        if (event, terminate, early) != (FALSE, FALSE, FALSE) {
            return Err(format!(
                "fmi3DoStep at t = {t}: event {event}, terminate {terminate}, early return {early}"
            ));
        }
        Ok(())
    }

    /// fmi3GetFloat64 of the variables `names`, `n` values in all (arrays whole).
    pub fn get_float64(&self, names: &[&str], n: usize) -> Result<Vec<f64>, String> {
        let vrs: Vec<ValueReference> = names.iter().map(|name| vr(name)).collect();
        let mut out = vec![f64::NAN; n];
        // SAFETY: a live instance and arrays of the stated lengths.
        let s = unsafe { fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n) };
        ok(s, "fmi3GetFloat64").map(|()| out)
    }

    /// fmi3GetFMUState: a new state of this instance.
    pub fn get_state(&self) -> Result<State3, String> {
        let mut state = std::ptr::null_mut();
        // SAFETY: a live instance and a place for the state.
        let s = unsafe { fmi3GetFMUState(self.c, &mut state) };
        ok(s, "fmi3GetFMUState").map(|()| State3(state))
    }

    pub fn set_state(&self, state: &State3) -> Result<(), String> {
        // SAFETY: a live instance and a state that fmi3GetFMUState handed out
        // (only `get_state` makes a State3).
        let s = unsafe { fmi3SetFMUState(self.c, state.0) };
        ok(s, "fmi3SetFMUState")
    }

    pub fn free_state(&self, state: State3) -> Result<(), String> {
        let mut handle = state.0;
        // SAFETY: a live instance and a state it handed out, freed once (the
        // State3 is consumed).
        let s = unsafe { fmi3FreeFMUState(self.c, &mut handle) };
        ok(s, "fmi3FreeFMUState")
    }
}

/// An FMU state that [`Instance3::get_state`] handed out.
pub struct State3(FmuState);

impl Drop for Instance3 {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once.
        unsafe { fmi3FreeInstance(self.c) };
    }
}
