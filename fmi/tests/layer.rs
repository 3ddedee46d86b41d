//! The generic FMI layer on a toy model that knows nothing of legs: the state
//! machine, argument checks, panic safety and FMU states.

use std::ffi::{CStr, CString, c_char};
use std::sync::{Mutex, OnceLock};

use quadleg::fmi2::api;
use quadleg::fmi2::description::{Causality, ModelInfo, Start, VarType, Variability, Variable};
use quadleg::fmi2::ffi::{
    CallbackFunctions, Component, ComponentEnvironment, FmiString, Logger, Status,
};
use quadleg::fmi2::{Model, ModelResult};
use serde::{Deserialize, Serialize};

/// y = x · t; stepping with x = 13 panics, as a bug inside a model would.
#[derive(Clone, Serialize, Deserialize)]
struct Toy {
    x: f64,
    t: f64,
}

fn var(name: &str, vr: u32, causality: Causality) -> Variable {
    Variable {
        name: name.into(),
        value_reference: vr,
        var_type: VarType::Real,
        causality,
        variability: if causality == Causality::Parameter {
            Variability::Tunable
        } else {
            Variability::Continuous
        },
        start: (causality == Causality::Parameter).then_some(Start::Real(1.0)),
        unit: None,
        display_unit: None,
        min: None,
        max: None,
        description: name.into(),
    }
}

impl Model for Toy {
    fn info() -> &'static ModelInfo {
        static INFO: OnceLock<ModelInfo> = OnceLock::new();
        INFO.get_or_init(|| ModelInfo {
            model_name: "Toy",
            model_identifier: "Toy",
            description: "y = x t",
            version: "1",
            generation_tool: "test".into(),
            log_categories: vec![
                ("logStatusError", ""),
                ("logStatusWarning", ""),
                ("logCalls", ""),
            ],
            units: vec![],
            enums: vec![],
            default_experiment: (0.0, 1.0, 0.1),
            variables: vec![
                var("x", 1, Causality::Parameter),
                var("y", 2, Causality::Output),
            ],
        })
    }
    fn new() -> Self {
        Self { x: 1.0, t: 0.0 }
    }
    fn setup_experiment(&mut self, start: f64, _stop: Option<f64>) -> ModelResult {
        self.t = start;
        Ok(())
    }
    fn exit_initialization(&mut self) -> ModelResult {
        Ok(())
    }
    fn do_step(&mut self, _time: f64, step: f64) -> ModelResult {
        assert!(self.x != 13.0, "unlucky x");
        self.t += step;
        Ok(())
    }
    fn get_real(&mut self, var: &Variable) -> ModelResult<f64> {
        Ok(if var.value_reference == 1 {
            self.x
        } else {
            self.x * self.t
        })
    }
    fn set_real(&mut self, _var: &Variable, value: f64) -> ModelResult {
        if value < 0.0 {
            return Err("x must not be negative".into());
        }
        self.x = value;
        Ok(())
    }
    fn get_integer(&mut self, _: &Variable) -> ModelResult<i32> {
        unreachable!()
    }
    fn get_boolean(&mut self, _: &Variable) -> ModelResult<bool> {
        unreachable!()
    }
    fn get_string(&mut self, _: &Variable) -> ModelResult<String> {
        unreachable!()
    }
    fn set_integer(&mut self, _: &Variable, _: i32) -> ModelResult {
        unreachable!()
    }
    fn set_boolean(&mut self, _: &Variable, _: bool) -> ModelResult {
        unreachable!()
    }
    fn set_string(&mut self, _: &Variable, _: &str) -> ModelResult {
        unreachable!()
    }
}

static LOG: Mutex<Vec<(String, Status, String)>> = Mutex::new(Vec::new());

unsafe extern "C" fn logger(
    _: ComponentEnvironment,
    name: FmiString,
    status: Status,
    _category: FmiString,
    message: FmiString,
) {
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    LOG.lock()
        .unwrap()
        .push((text(name), status, text(message)));
}

fn callbacks() -> CallbackFunctions {
    CallbackFunctions {
        // SAFETY: the same leading arguments; x86-64 and aarch64 pass them alike
        // whether or not the callee is variadic, and the FMU passes no varargs.
        logger: Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(ComponentEnvironment, FmiString, Status, FmiString, FmiString),
                Logger,
            >(logger)
        }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    }
}

fn instantiate(name: &str) -> Component {
    let name = CString::new(name).unwrap();
    let guid = CString::new(Toy::info().guid()).unwrap();
    let cb = callbacks();
    unsafe { api::instantiate::<Toy>(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0) }
}

fn messages_for(name: &str) -> Vec<(Status, String)> {
    LOG.lock()
        .unwrap()
        .iter()
        .filter(|(n, _, _)| n == name)
        .map(|(_, s, m)| (*s, m.clone()))
        .collect()
}

fn last_message(name: &str) -> String {
    messages_for(name)
        .last()
        .map(|(_, m)| m.clone())
        .unwrap_or_default()
}

fn initialized(name: &str) -> Component {
    let c = instantiate(name);
    assert!(!c.is_null());
    assert_eq!(
        api::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 1, 1.0),
        Status::Ok
    );
    assert_eq!(api::enter_initialization_mode::<Toy>(c), Status::Ok);
    assert_eq!(api::exit_initialization_mode::<Toy>(c), Status::Ok);
    c
}

fn get(c: Component, vr: u32) -> (Status, f64) {
    let mut v = f64::NAN;
    let s = unsafe { api::get_real::<Toy>(c, &vr, 1, &mut v) };
    (s, v)
}

fn set(c: Component, vr: u32, value: f64) -> Status {
    unsafe { api::set_real::<Toy>(c, &vr, 1, &value) }
}

#[test]
fn a_panic_in_the_model_becomes_a_logged_error_and_reset_recovers() {
    let c = initialized("panicky");
    assert_eq!(set(c, 1, 13.0), Status::Ok, "x is tunable");
    assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), Status::Error);
    let m = last_message("panicky");
    assert!(
        m.contains("fmi2DoStep: internal error (unlucky x)") && m.contains("error state"),
        "{m}"
    );
    // The instance is unusable until reset, but reads still work.
    assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), Status::Error);
    assert!(
        last_message("panicky")
            .contains("illegal call sequence: fmi2DoStep is not allowed in the Error state")
    );
    assert_eq!(get(c, 1), (Status::Ok, 13.0));
    assert_eq!(api::reset::<Toy>(c), Status::Ok);
    assert_eq!(api::enter_initialization_mode::<Toy>(c), Status::Ok);
    assert_eq!(api::exit_initialization_mode::<Toy>(c), Status::Ok);
    assert_eq!(get(c, 1), (Status::Ok, 1.0), "reset restores start values");
    assert_eq!(api::do_step::<Toy>(c, 0.0, 0.5, 1), Status::Ok);
    assert_eq!(get(c, 2), (Status::Ok, 0.5));
    api::free_instance::<Toy>(c);
}

#[test]
fn illegal_call_sequences_are_refused_and_named() {
    let c = instantiate("sequence");
    assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), Status::Error);
    assert!(
        last_message("sequence")
            .contains("illegal call sequence: fmi2DoStep is not allowed in the Instantiated state")
    );
    assert_eq!(api::reset::<Toy>(c), Status::Ok);
    assert_eq!(api::exit_initialization_mode::<Toy>(c), Status::Error);
    api::free_instance::<Toy>(c);

    let c = initialized("sequence2");
    assert_eq!(
        api::enter_initialization_mode::<Toy>(c),
        Status::Error,
        "no second initialization"
    );
    assert_eq!(api::reset::<Toy>(c), Status::Ok);
    api::free_instance::<Toy>(c);

    let c = initialized("terminated");
    assert_eq!(api::terminate::<Toy>(c), Status::Ok);
    assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), Status::Error);
    assert_eq!(get(c, 1).0, Status::Ok, "reads are allowed after an error");
    api::free_instance::<Toy>(c);
}

#[test]
fn do_step_checks_its_arguments_and_the_stop_time() {
    let c = initialized("steps");
    for (point, h, expected) in [
        (
            0.0,
            0.0,
            "communicationStepSize = 0 must be greater than zero",
        ),
        (0.0, -0.1, "must be greater than zero"),
        (0.0, f64::NAN, "must be greater than zero"),
        (
            0.2,
            0.1,
            "currentCommunicationPoint = 0.2 does not continue from the last communication point 0",
        ),
        (0.0, 1.5, "would pass the stop time 1 s"),
    ] {
        assert_eq!(
            api::do_step::<Toy>(c, point, h, 1),
            Status::Error,
            "{point} {h}"
        );
        let m = last_message("steps");
        assert!(m.contains(expected), "{m}");
        assert_eq!(api::reset::<Toy>(c), Status::Ok);
        assert_eq!(
            api::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 1, 1.0),
            Status::Ok
        );
        assert_eq!(api::enter_initialization_mode::<Toy>(c), Status::Ok);
        assert_eq!(api::exit_initialization_mode::<Toy>(c), Status::Ok);
    }
    // Steps that reach the stop time exactly, after rounding, are fine.
    for i in 0..10 {
        assert_eq!(
            api::do_step::<Toy>(c, f64::from(i) * 0.1, 0.1, 1),
            Status::Ok,
            "step {i}"
        );
    }
    api::free_instance::<Toy>(c);
}

#[test]
fn bad_pointers_and_values_are_errors_not_crashes() {
    assert_eq!(
        api::do_step::<Toy>(std::ptr::null_mut(), 0.0, 0.1, 1),
        Status::Error
    );
    let mut junk = 0u64;
    let fake = (&mut junk as *mut u64).cast();
    assert_eq!(
        api::do_step::<Toy>(fake, 0.0, 0.1, 1),
        Status::Error,
        "a pointer that is no instance"
    );
    let c = initialized("pointers");
    let mut v = 0.0;
    assert_eq!(
        unsafe { api::get_real::<Toy>(c, std::ptr::null(), 1, &mut v) },
        Status::Error
    );
    assert!(last_message("pointers").contains("`vr` is NULL"));
    api::free_instance::<Toy>(c);
    api::free_instance::<Toy>(c); // twice: ignored, no double free
    assert_eq!(
        api::do_step::<Toy>(c, 0.0, 0.1, 1),
        Status::Error,
        "use after free"
    );

    let c = initialized("values");
    assert_eq!(set(c, 1, f64::NAN), Status::Error);
    assert!(last_message("values").contains("`x` = NaN is not a finite number"));
    assert_eq!(api::reset::<Toy>(c), Status::Ok);
    assert_eq!(set(c, 1, -1.0), Status::Error);
    assert!(last_message("values").contains("fmi2SetReal: `x`: x must not be negative"));
    assert_eq!(api::reset::<Toy>(c), Status::Ok);
    assert_eq!(set(c, 2, 1.0), Status::Error);
    assert!(last_message("values").contains("`y` is an output and cannot be set"));
    assert_eq!(api::reset::<Toy>(c), Status::Ok);
    assert_eq!(set(c, 99, 1.0), Status::Error);
    assert!(last_message("values").contains("unknown value reference 99"));
    api::free_instance::<Toy>(c);
}

#[test]
fn instantiate_refuses_bad_arguments() {
    let guid = CString::new(Toy::info().guid()).unwrap();
    let cb = callbacks();
    let no_logger = CallbackFunctions { logger: None, ..cb };
    let name = c"bad";
    let cases: [(FmiString, i32, FmiString, *const CallbackFunctions, &str); 5] = [
        (
            name.as_ptr(),
            1,
            c"{wrong}".as_ptr(),
            &cb,
            "GUID {wrong} does not match",
        ),
        (
            c"".as_ptr(),
            1,
            guid.as_ptr(),
            &cb,
            "`instanceName` is empty",
        ),
        (name.as_ptr(), 0, guid.as_ptr(), &cb, "co-simulation only"),
        (name.as_ptr(), 1, guid.as_ptr(), &no_logger, ""),
        (name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), ""),
    ];
    for (n, kind, g, functions, message) in cases {
        let c = unsafe { api::instantiate::<Toy>(n, kind, g, std::ptr::null(), functions, 0, 0) };
        assert!(c.is_null(), "{message}");
        if !message.is_empty() {
            let log = LOG.lock().unwrap();
            assert!(
                log.iter()
                    .any(|(_, s, m)| *s == Status::Error && m.contains(message)),
                "{message}"
            );
        }
    }
}

#[test]
fn messages_are_printf_safe() {
    let c = initialized("percent");
    let vr = 1u32;
    let bad = f64::INFINITY;
    assert_eq!(
        unsafe { api::set_real::<Toy>(c, &vr, 1, &bad) },
        Status::Error
    );
    // A message with '%' in it: the model's own error text goes through the same path.
    let text = quadleg::fmi2::instance::printf_safe("100% of %s");
    assert_eq!(text.to_str().unwrap(), "100%% of %%s");
    api::free_instance::<Toy>(c);
}

#[test]
fn fmu_states_restore_and_serialize() {
    let c = initialized("states");
    assert_eq!(api::do_step::<Toy>(c, 0.0, 0.25, 1), Status::Ok);
    let mut state = std::ptr::null_mut();
    assert_eq!(
        unsafe { api::get_fmu_state::<Toy>(c, &mut state) },
        Status::Ok
    );
    assert_eq!(api::do_step::<Toy>(c, 0.25, 0.25, 1), Status::Ok);
    assert_eq!(get(c, 2).1, 0.5);
    assert_eq!(api::set_fmu_state::<Toy>(c, state), Status::Ok);
    assert_eq!(get(c, 2).1, 0.25);
    assert_eq!(
        api::do_step::<Toy>(c, 0.25, 0.25, 1),
        Status::Ok,
        "time is restored too"
    );

    let mut size = 0usize;
    assert_eq!(
        unsafe { api::serialized_fmu_state_size::<Toy>(c, state, &mut size) },
        Status::Ok
    );
    let mut bytes = vec![0 as c_char; size];
    assert_eq!(
        unsafe { api::serialize_fmu_state::<Toy>(c, state, bytes.as_mut_ptr(), size) },
        Status::Ok
    );
    let fresh = instantiate("states-fresh");
    let mut restored = std::ptr::null_mut();
    assert_eq!(
        unsafe { api::deserialize_fmu_state::<Toy>(fresh, bytes.as_ptr(), size, &mut restored) },
        Status::Ok
    );
    assert_eq!(api::set_fmu_state::<Toy>(fresh, restored), Status::Ok);
    assert_eq!(get(fresh, 2).1, 0.25);
    assert_eq!(api::do_step::<Toy>(fresh, 0.25, 0.25, 1), Status::Ok);

    // Garbage bytes and dead states are errors.
    let junk = [7 as c_char; 16];
    let mut none = std::ptr::null_mut();
    assert_eq!(
        unsafe { api::deserialize_fmu_state::<Toy>(fresh, junk.as_ptr(), junk.len(), &mut none) },
        Status::Error
    );
    assert_eq!(api::reset::<Toy>(fresh), Status::Ok);
    assert_eq!(
        unsafe { api::free_fmu_state::<Toy>(c, &mut state) },
        Status::Ok
    );
    assert!(state.is_null());
    let mut dead = restored;
    assert_eq!(
        unsafe { api::free_fmu_state::<Toy>(fresh, &mut restored) },
        Status::Ok
    );
    assert_eq!(
        api::set_fmu_state::<Toy>(fresh, dead),
        Status::Error,
        "a freed state"
    );
    assert!(last_message("states-fresh").contains("not a live state"));
    dead = std::ptr::null_mut();
    let _ = dead;
    api::free_instance::<Toy>(c);
    api::free_instance::<Toy>(fresh);
}
