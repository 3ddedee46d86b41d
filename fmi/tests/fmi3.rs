//! The FMI 3.0 layer on the toy model, through the C symbols `export_fmi3!` makes,
//! as a host calls them: the state machine, arrays and nValues, enumerations as
//! Int64, the types no variable has, value checks, FMU states and their
//! serialization, mixed-up pointers (FMI 2.0 handles included: this binary
//! exports both layers), unsupported functions, logging and the description.

mod toy;

use quadleg_fmi::fmi2::Describe as _;
use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use quadleg_fmi::fmi3::ffi::*;
use quadleg_fmi::fmi3::linked::*;
use quadleg_fmi::fmi3::{self, functions as f3};
use quadleg_fmi::{Model, fmi2};
use toy::Toy;

quadleg_fmi::export_fmi2!(Toy);
quadleg_fmi::export_fmi3!(Toy);

/// (environment, status, category, message) of every message.
static LOG: Mutex<Vec<(usize, Status, String, String)>> = Mutex::new(Vec::new());
static NEXT: AtomicUsize = AtomicUsize::new(1);

unsafe extern "C" fn logger(
    env: InstanceEnvironment,
    status: Status,
    category: FmiString,
    message: FmiString,
) {
    // SAFETY: the layer passes NUL-terminated strings.
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    LOG.lock()
        .unwrap()
        .push((env as usize, status, text(category), text(message)));
}

/// A host's instance: its handle and the environment its messages carry.
struct Fmu {
    c: Instance,
    env: usize,
}

impl Fmu {
    fn messages(&self) -> Vec<(Status, String)> {
        LOG.lock()
            .unwrap()
            .iter()
            .filter(|(e, ..)| *e == self.env)
            .map(|(_, s, _, m)| (*s, m.clone()))
            .collect()
    }

    fn last(&self) -> String {
        self.messages().pop().map(|(_, m)| m).unwrap_or_default()
    }

    fn get(&self, vrs: &[u32], n: usize) -> (Status, Vec<f64>) {
        let mut v = vec![f64::NAN; n];
        // SAFETY: arrays of the stated lengths.
        let s = unsafe { fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), n) };
        (s, v)
    }

    fn set(&self, vrs: &[u32], values: &[f64]) -> Status {
        // SAFETY: arrays of the stated lengths.
        unsafe {
            fmi3SetFloat64(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    fn step(&self, t: f64, h: f64) -> Status {
        let (mut event, mut terminate, mut early, mut last) = (9, 9, 9, f64::NAN);
        // SAFETY: a place for each output.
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
        if s <= Status::Discard {
            assert_eq!((event, terminate, early), (FALSE, FALSE, FALSE));
        }
        if s <= Status::Warning {
            assert!(
                (last - (t + h)).abs() < 1e-12,
                "lastSuccessfulTime is the time reached"
            );
        }
        s
    }

    fn start(&self) {
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(self.c, FALSE, 0.0, 0.0, TRUE, 1.0),
                Status::Ok
            );
            assert_eq!(fmi3ExitInitializationMode(self.c), Status::Ok);
        }
    }

    fn reset(&self) {
        // SAFETY: a live instance.
        assert_eq!(unsafe { fmi3Reset(self.c) }, Status::Ok);
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: ours to free; freeing twice is ignored by the layer.
        unsafe { fmi3FreeInstance(self.c) };
    }
}

fn token() -> CString {
    CString::new(fmi3::instantiation_token(Toy::info())).unwrap()
}

fn instantiate_with(logging_on: bool, event_mode: bool, required: &[u32]) -> (Instance, usize) {
    let env = NEXT.fetch_add(1, Ordering::Relaxed);
    let token = token();
    // SAFETY: valid strings and callback; `required` has the stated length.
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            c"toy".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            FALSE,
            u8::from(logging_on),
            u8::from(event_mode),
            FALSE,
            required.as_ptr(),
            required.len(),
            env as *mut c_void,
            Some(logger),
            None,
        )
    };
    (c, env)
}

fn instantiate() -> Fmu {
    let (c, env) = instantiate_with(false, false, &[]);
    assert!(!c.is_null());
    Fmu { c, env }
}

fn messages_of(env: usize) -> Vec<String> {
    LOG.lock()
        .unwrap()
        .iter()
        .filter(|(e, ..)| *e == env)
        .map(|(.., m)| m.clone())
        .collect()
}

#[test]
fn version_and_the_function_table() {
    // SAFETY: a static string.
    assert_eq!(unsafe { CStr::from_ptr(fmi3GetVersion()) }, c"3.0");
    let names: std::collections::HashSet<_> = f3::ALL.iter().map(|f| f.name).collect();
    assert_eq!(names.len(), 75);
    assert!(names.iter().all(|n| n.starts_with("fmi3")));
    use quadleg_fmi::Phase::{InitializationMode, Instantiated, Stepping, Terminated};
    assert!(f3::DO_STEP.mask.allows(Stepping) && !f3::DO_STEP.mask.allows(Instantiated));
    assert!(f3::GET_FLOAT64.mask.allows(Instantiated) && f3::GET_FLOAT64.mask.allows(Terminated));
    assert!(!f3::SET_FLOAT64.mask.allows(Terminated));
    assert!(f3::EXIT_INITIALIZATION_MODE.mask.allows(InitializationMode));
}

#[test]
fn the_state_machine_is_fmi3_co_simulation() {
    let fmu = instantiate();
    assert_eq!(fmu.step(0.0, 0.1), Status::Error);
    assert!(
        fmu.last()
            .contains("illegal call sequence: fmi3DoStep is not allowed in the Instantiated state"),
        "{}",
        fmu.last()
    );
    // After an error: reads, reset.
    assert_eq!(fmu.get(&[1], 1), (Status::Ok, vec![1.0]));
    assert_eq!(
        fmu.set(&[1], &[2.0]),
        Status::Error,
        "no sets after an error"
    );
    fmu.reset();
    // Start values can be read before initialization.
    assert_eq!(fmu.get(&[4], 3), (Status::Ok, vec![1.0, 2.0, 3.0]));
    fmu.start();
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmi3ExitInitializationMode(fmu.c) }, Status::Error);
    fmu.reset();
    fmu.start();
    for k in 0..10 {
        assert_eq!(fmu.step(f64::from(k) * 0.1, 0.1), Status::Ok, "step {k}");
    }
    assert_eq!(fmu.step(1.0, 0.1), Status::Error);
    assert!(fmu.last().contains("would pass the stop time 1 s"));
    fmu.reset();
    fmu.start();
    assert_eq!(fmu.step(0.0, 0.5), Status::Ok);
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmi3Terminate(fmu.c) }, Status::Ok);
    assert_eq!(fmu.get(&[2], 1), (Status::Ok, vec![0.5]), "final values");
    assert_eq!(fmu.set(&[1], &[2.0]), Status::Error);
    assert!(
        fmu.last()
            .contains("fmi3SetFloat64 is not allowed in the Terminated state")
    );
}

#[test]
fn enter_initialization_mode_takes_the_experiment() {
    let fmu = instantiate();
    for (tol_defined, tol, start, stop, expected) in [
        (TRUE, f64::NAN, 0.0, 1.0, "tolerance = NaN"),
        (FALSE, 0.0, f64::INFINITY, 1.0, "startTime = inf"),
        (
            FALSE,
            0.0,
            1.0,
            0.5,
            "stopTime = 0.5 must be a finite number not before",
        ),
    ] {
        // SAFETY: a live instance.
        let s = unsafe { fmi3EnterInitializationMode(fmu.c, tol_defined, tol, start, TRUE, stop) };
        assert_eq!(s, Status::Error);
        assert!(fmu.last().contains(expected), "{}", fmu.last());
        fmu.reset();
    }
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(
            fmi3EnterInitializationMode(fmu.c, TRUE, 1e-6, 2.0, FALSE, 0.0),
            Status::Ok
        );
        assert_eq!(fmi3ExitInitializationMode(fmu.c), Status::Ok);
    }
    assert_eq!(fmu.get(&[fmi3::TIME], 1), (Status::Ok, vec![2.0]), "time");
    assert_eq!(fmu.step(2.0, 0.25), Status::Ok);
    assert_eq!(fmu.get(&[fmi3::TIME, 2], 2), (Status::Ok, vec![2.25, 2.25]));
    assert_eq!(fmu.set(&[fmi3::TIME], &[0.0]), Status::Error);
    assert!(fmu.last().contains("`time`, the independent variable"));
}

#[test]
fn arrays_are_one_variable_and_n_values_counts_their_elements() {
    let fmu = instantiate();
    fmu.start();
    assert_eq!(fmu.step(0.0, 0.5), Status::Ok);
    // x, gain (3), y, yv (3): one call, 8 values.
    let (s, v) = fmu.get(&[1, 4, 2, 5], 8);
    assert_eq!(s, Status::Ok);
    assert_eq!(v, [1.0, 1.0, 2.0, 3.0, 0.5, 0.5, 1.0, 1.5]);
    for n in [1, 7, 9] {
        assert_eq!(fmu.get(&[1, 4, 2, 5], n).0, Status::Error, "{n}");
        assert!(
            fmu.last().contains(&format!(
                "nValues = {n}, but the 4 value references hold 8 values"
            )),
            "{}",
            fmu.last()
        );
        fmu.reset();
        fmu.start();
    }
    // A fixed array parameter is set before initialization ends, all or nothing.
    fmu.reset();
    assert_eq!(fmu.set(&[4], &[4.0, 5.0, 6.0]), Status::Ok);
    assert_eq!(fmu.set(&[4], &[7.0, f64::NAN, 8.0]), Status::Error);
    assert!(
        fmu.last()
            .contains("`gain[2]` = NaN is not a finite number")
    );
    fmu.reset();
    assert_eq!(fmu.set(&[4], &[7.0, 7.0, 11.0]), Status::Error);
    assert!(
        fmu.last()
            .contains("`gain[3]` = 11 is out of range: it must lie in [0, 10]"),
        "{}",
        fmu.last()
    );
    assert_eq!(
        fmu.get(&[4], 3),
        (Status::Ok, vec![1.0, 2.0, 3.0]),
        "nothing was set"
    );
    fmu.reset();
    fmu.start();
    assert_eq!(fmu.set(&[4], &[1.0, 1.0, 1.0]), Status::Error);
    assert!(fmu.last().contains(
        "`gain[1]` is a fixed parameter and cannot be set in the StepMode state (only before fmi3ExitInitializationMode)"
    ));
    fmu.reset();
    assert_eq!(fmu.set(&[5], &[1.0, 1.0, 1.0]), Status::Error);
    assert!(
        fmu.last()
            .contains("`yv[1]` is an output and cannot be set")
    );
}

#[test]
fn enumerations_are_int64_and_other_types_are_refused_by_name() {
    let fmu = instantiate();
    let mut mode = 0i64;
    // SAFETY: one-element arrays.
    unsafe {
        assert_eq!(fmi3GetInt64(fmu.c, &3, 1, &mut mode, 1), Status::Ok);
        assert_eq!(mode, 1);
        assert_eq!(fmi3SetInt64(fmu.c, &3, 1, &2, 1), Status::Ok);
        assert_eq!(fmi3GetInt64(fmu.c, &3, 1, &mut mode, 1), Status::Ok);
        assert_eq!(mode, 2);
        for bad in [3, 0, 1 << 40] {
            assert_eq!(fmi3SetInt64(fmu.c, &3, 1, &bad, 1), Status::Error);
            assert!(
                fmu.last().contains(&format!(
                    "`mode` = {bad} is not an item of Mode: slow = 1, fast = 2"
                )),
                "{}",
                fmu.last()
            );
            fmu.reset();
        }
        let mut i = 0i32;
        assert_eq!(fmi3GetInt32(fmu.c, &3, 1, &mut i, 1), Status::Error);
        assert!(fmu.last().contains(
            "value reference 3 is `mode`, an Enumeration variable, not Int32; enumerations are read and written with fmi3GetInt64 and fmi3SetInt64"
        ));
        fmu.reset();
        assert_eq!(
            fmi3SetInt32(fmu.c, &6, 1, &42, 1),
            Status::Ok,
            "count is an Int32"
        );
        assert_eq!(fmi3GetInt32(fmu.c, &6, 1, &mut i, 1), Status::Ok);
        assert_eq!(i, 42);
        assert_eq!(fmi3SetInt32(fmu.c, &6, 1, &101, 1), Status::Error);
        assert!(fmu.last().contains("`count` = 101 is out of range"));
        fmu.reset();
        assert_eq!(fmi3GetInt64(fmu.c, &6, 1, &mut mode, 1), Status::Error);
        assert!(fmu.last().contains("`count`, an Int32 variable, not Int64"));
        fmu.reset();
        // A C bool that is neither 0 nor 1 is true, not undefined behaviour.
        assert_eq!(fmi3SetBoolean(fmu.c, &7, 1, &2, 1), Status::Ok);
        let mut b = 9u8;
        assert_eq!(fmi3GetBoolean(fmu.c, &7, 1, &mut b, 1), Status::Ok);
        assert_eq!(b, TRUE);
        let text = c"hello";
        assert_eq!(fmi3SetString(fmu.c, &8, 1, &text.as_ptr(), 1), Status::Ok);
        let mut out: FmiString = std::ptr::null();
        assert_eq!(fmi3GetString(fmu.c, &8, 1, &mut out, 1), Status::Ok);
        assert_eq!(CStr::from_ptr(out), text);
        assert_eq!(fmi3SetString(fmu.c, &8, 1, &c"".as_ptr(), 1), Status::Error);
        // '#' is FMI 3.0's escape character: a literal one is doubled.
        assert!(
            fmu.last().contains("a label ## must not be empty"),
            "{}",
            fmu.last()
        );
    }
}

#[test]
fn types_no_variable_has_answer_ok_for_none_and_an_error_for_any() {
    let fmu = instantiate();
    let mut x = 0f32;
    // SAFETY: arrays of the stated lengths, or none.
    unsafe {
        assert_eq!(
            fmi3GetFloat32(fmu.c, std::ptr::null(), 0, std::ptr::null_mut(), 0),
            Status::Ok
        );
        assert_eq!(
            fmi3SetUInt16(fmu.c, std::ptr::null(), 0, std::ptr::null(), 0),
            Status::Ok
        );
        assert_eq!(
            fmi3GetClock(fmu.c, std::ptr::null(), 0, std::ptr::null_mut()),
            Status::Ok
        );
        assert_eq!(
            fmi3GetFloat32(fmu.c, std::ptr::null(), 0, &mut x, 1),
            Status::Error
        );
        assert!(
            fmu.last()
                .contains("nValues = 1, but the 0 value references hold 0 values")
        );
        fmu.reset();
        assert_eq!(fmi3GetFloat32(fmu.c, &1, 1, &mut x, 1), Status::Error);
        assert!(
            fmu.last().contains(
                "fmi3GetFloat32: value reference 1 is `x`, a Float64 variable, not Float32"
            ),
            "{}",
            fmu.last()
        );
        fmu.reset();
        assert_eq!(fmi3SetUInt16(fmu.c, &99, 1, &7, 1), Status::Error);
        assert!(fmu.last().contains("unknown value reference 99"));
        fmu.reset();
        let mut clock = 0u8;
        assert_eq!(fmi3GetClock(fmu.c, &2, 1, &mut clock), Status::Error);
        assert!(fmu.last().contains("`y`, a Float64 variable, not Clock"));
        fmu.reset();
        let (mut size, mut bin) = (0usize, std::ptr::null());
        assert_eq!(
            fmi3GetBinary(fmu.c, &8, 1, &mut size, &mut bin, 1),
            Status::Error
        );
        assert!(
            fmu.last()
                .contains("`label`, a String variable, not Binary")
        );
        fmu.reset();
        assert_eq!(
            fmi3GetFloat32(fmu.c, std::ptr::null(), 2, &mut x, 2),
            Status::Error
        );
        assert!(
            fmu.last()
                .contains("`valueReferences` is NULL but 2 values were requested")
        );
    }
}

#[test]
fn unsupported_functions_log_why() {
    let fmu = instantiate();
    fmu.start();
    // SAFETY: a live instance; the unsupported functions touch no other argument.
    unsafe {
        assert_eq!(fmi3EnterEventMode(fmu.c), Status::Error);
        assert!(
            fmu.last()
                .contains("fmi3EnterEventMode: not supported: hasEventMode is false")
        );
        fmu.reset();
        assert_eq!(fmi3EnterStepMode(fmu.c), Status::Error);
        assert!(fmu.last().contains("not supported: hasEventMode is false"));
        fmu.reset();
        let mut n = 7usize;
        assert_eq!(
            fmi3GetNumberOfContinuousStates(fmu.c, &mut n),
            Status::Error
        );
        assert!(fmu.last().contains("supports Co-Simulation only"));
        assert_eq!(n, 7, "nothing written");
        fmu.reset();
        let null = std::ptr::null_mut();
        assert_eq!(
            fmi3GetVariableDependencies(fmu.c, 2, null, null.cast(), null, null.cast(), 0),
            Status::Error
        );
        assert!(
            fmu.last()
                .contains("providesPerElementDependencies is false")
        );
    }
}

#[test]
fn instantiation_refuses_what_the_fmu_is_not() {
    let env = NEXT.fetch_add(1, Ordering::Relaxed) as *mut c_void;
    let token = token();
    // SAFETY: valid strings and callback.
    unsafe {
        let c = fmi3InstantiateModelExchange(
            c"me".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            FALSE,
            FALSE,
            env,
            Some(logger),
        );
        assert!(c.is_null());
        let c = fmi3InstantiateScheduledExecution(
            c"se".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            FALSE,
            FALSE,
            env,
            Some(logger),
            None,
            None,
            None,
        );
        assert!(c.is_null());
    }
    let said = messages_of(env as usize);
    assert!(
        said[0].contains("fmi3InstantiateModelExchange: the FMU has no <ModelExchange> interface")
    );
    assert!(
        said[1].contains("fmi3InstantiateScheduledExecution: the FMU has no <ScheduledExecution>")
    );

    let (c, env) = instantiate_with(false, true, &[]);
    assert!(c.is_null());
    assert!(messages_of(env)[0].contains("eventModeUsed is true, but hasEventMode is false"));
    let (c, env) = instantiate_with(false, false, &[1, 2]);
    assert!(c.is_null());
    assert!(messages_of(env)[0].contains("requiredIntermediateVariables names 2 variables"));
    let env = NEXT.fetch_add(1, Ordering::Relaxed);
    // SAFETY: valid strings and callback.
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            c"toy".as_ptr(),
            c"{wrong}".as_ptr(),
            std::ptr::null(),
            FALSE,
            FALSE,
            FALSE,
            FALSE,
            std::ptr::null(),
            0,
            env as *mut c_void,
            Some(logger),
            None,
        )
    };
    assert!(c.is_null());
    assert!(messages_of(env)[0].contains("instantiationToken {wrong} does not match this FMU's"));
    // FMI 3.0 allows a NULL callback: the instance works and logs nothing.
    // SAFETY: valid strings; no callback.
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            c"quiet".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            FALSE,
            TRUE,
            FALSE,
            FALSE,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            None,
            None,
        )
    };
    let quiet = Fmu { c, env: 0 };
    assert!(!quiet.c.is_null());
    assert_eq!(quiet.step(0.0, 0.1), Status::Error, "an error, silently");
}

#[test]
fn statuses_escalate_and_logging_follows_fmi3() {
    let fmu = instantiate();
    fmu.start();
    assert_eq!(fmu.set(&[1], &[5.0]), Status::Ok);
    assert_eq!(fmu.step(0.0, 0.1), Status::Warning);
    assert!(
        fmu.messages().iter().all(|(s, _)| *s >= Status::Error),
        "with loggingOn = false only errors are logged"
    );
    let categories = [c"logStatusWarning".as_ptr(), c"no#such".as_ptr()];
    // SAFETY: two C strings.
    let s = unsafe { fmi3SetDebugLogging(fmu.c, TRUE, 2, categories.as_ptr()) };
    assert_eq!(s, Status::Warning, "an unknown category");
    assert!(
        fmu.last()
            .contains("unknown log categories [\"no##such\"] ignored")
    );
    assert_eq!(fmu.step(0.1, 0.1), Status::Warning);
    assert_eq!(fmu.last(), "fmi3DoStep: x is five");
    // Off for warnings only: calls stay off, errors always on.
    // SAFETY: one C string.
    unsafe { fmi3SetDebugLogging(fmu.c, FALSE, 1, categories.as_ptr()) };
    let before = fmu.messages().len();
    assert_eq!(fmu.step(0.2, 0.1), Status::Warning);
    assert_eq!(fmu.messages().len(), before);

    assert_eq!(fmu.set(&[1], &[7.0]), Status::Ok);
    let now = fmu.get(&[fmi3::TIME], 1).1;
    assert_eq!(fmu.step(now[0], 0.1), Status::Discard);
    assert_eq!(
        fmu.get(&[fmi3::TIME], 1).1,
        now,
        "a discarded step did nothing"
    );
    assert_eq!(fmu.set(&[1], &[13.0]), Status::Ok);
    assert_eq!(fmu.step(now[0], 0.1), Status::Error);
    assert!(fmu.last().contains(
        "fmi3DoStep: internal error (unlucky x); the instance is in the error state until fmi3Reset"
    ));
    fmu.reset();
    fmu.start();
    assert_eq!(fmu.set(&[1], &[666.0]), Status::Ok);
    assert_eq!(fmu.step(0.0, 0.1), Status::Fatal);
    // SAFETY: a live (fatal) instance.
    assert_eq!(unsafe { fmi3Reset(fmu.c) }, Status::Error);
    assert!(
        fmu.last()
            .contains("fmi3Reset is not allowed in the Fatal state")
    );
}

#[test]
fn do_step_refuses_null_outputs() {
    let fmu = instantiate();
    fmu.start();
    let (mut flag, mut last) = (0u8, 0.0);
    // SAFETY: NULL where the layer must refuse it, places elsewhere.
    let s = unsafe {
        fmi3DoStep(
            fmu.c,
            0.0,
            0.1,
            TRUE,
            std::ptr::null_mut(),
            &mut flag,
            &mut flag,
            &mut last,
        )
    };
    assert_eq!(s, Status::Error);
    assert!(fmu.last().contains("`eventHandlingNeeded` is NULL"));
    fmu.reset();
    fmu.start();
    assert_eq!(fmu.get(&[fmi3::TIME], 1).1, [0.0], "no step was made");
}

#[test]
fn fmu_states_restore_and_serialize_bit_for_bit() {
    let fmu = instantiate();
    fmu.start();
    assert_eq!(fmu.step(0.0, 0.25), Status::Ok);
    let mut state: FmuState = std::ptr::null_mut();
    // SAFETY: live handles and buffers of the stated sizes throughout.
    unsafe {
        assert_eq!(fmi3GetFMUState(fmu.c, &mut state), Status::Ok);
        assert_eq!(fmu.step(0.25, 0.25), Status::Ok);
        let later = fmu.get(&[fmi3::TIME, 5], 4);
        assert_eq!(fmi3SetFMUState(fmu.c, state), Status::Ok);
        assert_eq!(fmu.get(&[fmi3::TIME, 5], 4).1, [0.25, 0.25, 0.5, 0.75]);
        assert_eq!(fmu.step(0.25, 0.25), Status::Ok, "time is restored too");
        assert_eq!(fmu.get(&[fmi3::TIME, 5], 4), later, "bit for bit");

        let mut size = 0;
        assert_eq!(
            fmi3SerializedFMUStateSize(fmu.c, state, &mut size),
            Status::Ok
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi3SerializeFMUState(fmu.c, state, bytes.as_mut_ptr(), size - 1),
            Status::Error
        );
        fmu.reset();
        assert_eq!(
            fmi3SerializeFMUState(fmu.c, state, bytes.as_mut_ptr(), size),
            Status::Ok
        );
        assert_eq!(&bytes[..8], b"FMI3STv1");

        let fresh = instantiate();
        let mut restored: FmuState = std::ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(fresh.c, bytes.as_ptr(), size, &mut restored),
            Status::Ok
        );
        assert_eq!(fmi3SetFMUState(fresh.c, restored), Status::Ok);
        assert_eq!(fresh.step(0.25, 0.25), Status::Ok);
        assert_eq!(
            fresh.get(&[fmi3::TIME, 5], 4),
            later,
            "deserialized, bit for bit"
        );

        // Bytes of the FMI 2.0 layer, or garbage, are not FMI 3.0 states.
        let c2 = fmi2_instance();
        let mut s2 = std::ptr::null_mut();
        assert_eq!(
            fmi2::api::get_fmu_state::<Toy>(c2, &mut s2),
            fmi2::ffi::Status::Ok
        );
        let mut size2 = 0;
        fmi2::api::serialized_fmu_state_size::<Toy>(c2, s2, &mut size2);
        let mut bytes2 = vec![0 as c_char; size2];
        fmi2::api::serialize_fmu_state::<Toy>(c2, s2, bytes2.as_mut_ptr(), size2);
        let mut none: FmuState = std::ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(fresh.c, bytes2.as_ptr().cast(), size2, &mut none),
            Status::Error
        );
        assert!(
            fresh.last().contains("not one this FMU wrote"),
            "{}",
            fresh.last()
        );
        assert!(none.is_null());
        fresh.reset();
        assert_eq!(
            fmi3SetFMUState(fresh.c, s2),
            Status::Error,
            "an FMI 2.0 state"
        );
        assert!(fresh.last().contains("not a live state of this FMU"));
        fmi2::api::free_instance::<Toy>(c2);

        assert_eq!(fmi3FreeFMUState(fmu.c, &mut state), Status::Ok);
        assert!(state.is_null());
        assert_eq!(
            fmi3FreeFMUState(fmu.c, &mut state),
            Status::Ok,
            "NULL: freed already"
        );
    }
}

fn fmi2_instance() -> fmi2::ffi::Component {
    unsafe extern "C" fn quiet(
        _: fmi2::ffi::ComponentEnvironment,
        _: fmi2::ffi::FmiString,
        _: fmi2::ffi::Status,
        _: fmi2::ffi::FmiString,
        _: fmi2::ffi::FmiString,
    ) {
    }
    let cb = fmi2::ffi::callbacks_with(quiet, std::ptr::null_mut());
    let guid = CString::new(Toy::info().guid()).unwrap();
    // SAFETY: valid strings and callbacks.
    let c = unsafe {
        fmi2::api::instantiate::<Toy>(
            c"two".as_ptr(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    c
}

#[test]
fn mixed_up_pointers_are_answered_not_followed() {
    let fmu = instantiate();
    fmu.start();
    let mut state: FmuState = std::ptr::null_mut();
    // SAFETY: live handles, mixed up on purpose: the layer must refuse them.
    unsafe {
        assert_eq!(fmi3GetFMUState(fmu.c, &mut state), Status::Ok);
        let as_instance = Fmu {
            c: state,
            env: fmu.env,
        };
        assert_eq!(as_instance.step(0.0, 0.1), Status::Error);
        std::mem::forget(as_instance);
        assert!(
            fmu.last()
                .contains("fmi3DoStep: the instance argument is an FMU state")
        );
        assert_eq!(fmi3SetFMUState(fmu.c, fmu.c), Status::Error);
        assert!(
            fmu.last()
                .contains("`FMUState` is an instance, not an FMU state")
        );
        fmu.reset();
        let mut slot = fmu.c;
        assert_eq!(fmi3FreeFMUState(fmu.c, &mut slot), Status::Error);
        assert_eq!(slot, fmu.c, "the host's variable is left alone");
        fmu.reset();
        assert_eq!(fmi3GetFMUState(fmu.c, &mut slot), Status::Error);
        assert_eq!(slot, fmu.c);
        fmu.reset();
        // FreeInstance of a state is ignored; both live on.
        fmi3FreeInstance(state);
        assert_eq!(fmi3SetFMUState(fmu.c, state), Status::Ok);

        // An FMI 2.0 instance of the same model in the same library is no FMI 3.0 one.
        let c2 = fmi2_instance();
        let other = Fmu { c: c2, env: 0 };
        assert_eq!(other.step(0.0, 0.1), Status::Error);
        std::mem::forget(other);
        assert_eq!(
            fmi2::api::enter_initialization_mode::<Toy>(c2),
            fmi2::ffi::Status::Ok
        );
        fmi3FreeInstance(c2);
        assert_eq!(
            fmi2::api::exit_initialization_mode::<Toy>(c2),
            fmi2::ffi::Status::Ok,
            "the FMI 2.0 instance was not freed by fmi3FreeInstance"
        );
        assert_eq!(
            fmi2::api::do_step::<Toy>(fmu.c, 0.0, 0.1, 1),
            fmi2::ffi::Status::Error
        );
        fmi2::api::free_instance::<Toy>(c2);
    }
    let dead = fmu.c;
    drop(fmu);
    let ghost = Fmu { c: dead, env: 0 };
    assert_eq!(ghost.step(0.0, 0.1), Status::Error, "use after free");
    assert_eq!(ghost.get(&[1], 1).0, Status::Error);
    std::mem::forget(ghost);
}

#[test]
fn the_description_declares_arrays_time_and_enumerations() {
    let xml = fmi3::model_description(Toy::info());
    let md = fmi3::xml::parse(&xml).unwrap();
    assert_eq!(md.fmi_version, "3.0");
    assert_eq!(
        md.instantiation_token,
        fmi3::instantiation_token(Toy::info())
    );
    assert_ne!(
        md.instantiation_token,
        Toy::info().guid(),
        "each standard its own"
    );
    let vars: Vec<_> = md
        .model_variables
        .variables
        .iter()
        .map(|v| v.attributes())
        .collect();
    let names: Vec<_> = vars
        .iter()
        .map(|a| (a.name, a.value_reference, a.len))
        .collect();
    assert_eq!(
        names,
        [
            ("time", 0, 1),
            ("x", 1, 1),
            ("y", 2, 1),
            ("mode", 3, 1),
            ("gain", 4, 3),
            ("yv", 5, 3),
            ("count", 6, 1),
            ("flag", 7, 1),
            ("label", 8, 1),
        ]
    );
    assert_eq!(vars[0].causality, "independent");
    let fmi3::xml::Variable::Float64(gain) = &md.model_variables.variables[4] else {
        panic!("gain is a Float64");
    };
    assert_eq!(gain.start, Some(vec![1.0, 2.0, 3.0]));
    assert_eq!(gain.description.as_deref(), Some("the gains"));
    assert!(xml.contains(r#"start="1 2 3""#) && xml.contains(r#"<Dimension start="3"/>"#));
    let fmi3::xml::Variable::Enumeration(mode) = &md.model_variables.variables[3] else {
        panic!("mode is an Enumeration");
    };
    assert_eq!(
        (mode.declared_type.as_deref(), &mode.start),
        (Some("Mode"), &Some(vec![1]))
    );
    assert!(xml.contains(r#"<Start value="toy"/>"#));
    let outputs: Vec<u32> = md
        .model_structure
        .outputs
        .iter()
        .map(|u| u.value_reference)
        .collect();
    assert_eq!(outputs, [2, 5]);
    assert_eq!(md.model_structure.initial_unknowns.len(), 2);
    assert!(md.unit_definitions.is_none(), "the XSD wants a unit if any");
    assert_eq!(
        fmi3::xml::to_string(&md),
        xml,
        "written again, the same text"
    );
    let page = fmi3::documentation(Toy::info());
    assert!(page.contains("Simulink") && page.contains("<code>gain</code></td><td>4</td>"));
}

/// A small seeded generator, so a failing sequence replays.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn real(&mut self) -> f64 {
        [
            0.0,
            0.1,
            0.25,
            1.0,
            5.0,
            7.0,
            11.0,
            -1.0,
            1e300,
            f64::NAN,
            f64::INFINITY,
        ][self.below(11)]
    }
}

/// Random calls with random arguments and handles (live, freed, states, NULL,
/// made up, FMI 2.0 ones) answer a status and never crash or hang. Buffers are
/// always as long as the host claims: the host's own promises are kept.
#[test]
fn random_call_sequences_are_answered() {
    for seed in 1..=20u64 {
        let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15));
        let mut live: Vec<Instance> = (0..3)
            .map(|_| instantiate_with(false, false, &[]).0)
            .collect();
        let mut states: Vec<FmuState> = Vec::new();
        let mut freed: Vec<Instance> = Vec::new();
        let two = fmi2_instance();
        let mut junk = 0u64;
        let made_up: Instance = (&mut junk as *mut u64).cast();
        for step in 0..400 {
            let handle = |rng: &mut Rng,
                          live: &[Instance],
                          states: &[FmuState],
                          freed: &[Instance]|
             -> Instance {
                match rng.below(6) {
                    0..=2 if !live.is_empty() => live[rng.below(live.len())],
                    3 if !states.is_empty() => states[rng.below(states.len())],
                    4 if !freed.is_empty() => freed[rng.below(freed.len())],
                    5 => two,
                    _ => [std::ptr::null_mut(), made_up][rng.below(2)],
                }
            };
            let c = handle(&mut rng, &live, &states, &freed);
            let vrs: Vec<u32> = (0..rng.below(4)).map(|_| rng.below(12) as u32).collect();
            let n = rng.below(12);
            let mut reals = [0.0f64; 16];
            for x in reals.iter_mut() {
                *x = rng.real();
            }
            let mut ints = [0i64; 16];
            for x in ints.iter_mut() {
                *x = rng.below(5) as i64 - 1;
            }
            // SAFETY: every buffer holds at least the count passed with it; the
            // handles are anything a careless host might pass, which the layer
            // must look up before touching.
            let status = unsafe {
                match rng.below(16) {
                    0 => fmi3EnterInitializationMode(
                        c,
                        rng.below(2) as u8,
                        rng.real(),
                        rng.real(),
                        rng.below(2) as u8,
                        rng.real(),
                    ),
                    1 => fmi3ExitInitializationMode(c),
                    2 | 3 => {
                        let (mut a, mut b, mut e, mut t) = (0, 0, 0, 0.0);
                        fmi3DoStep(
                            c,
                            rng.real(),
                            rng.real(),
                            TRUE,
                            &mut a,
                            &mut b,
                            &mut e,
                            &mut t,
                        )
                    }
                    4 => fmi3Terminate(c),
                    5 => fmi3Reset(c),
                    6 => fmi3GetFloat64(c, vrs.as_ptr(), vrs.len(), reals.as_mut_ptr(), n),
                    7 => fmi3SetFloat64(c, vrs.as_ptr(), vrs.len(), reals.as_ptr(), n),
                    8 => fmi3SetInt64(c, vrs.as_ptr(), vrs.len(), ints.as_ptr(), n),
                    9 => fmi3GetInt64(c, vrs.as_ptr(), vrs.len(), ints.as_mut_ptr(), n),
                    10 => {
                        let mut s: FmuState = handle(&mut rng, &live, &states, &freed);
                        let status = fmi3GetFMUState(c, &mut s);
                        if status == Status::Ok && !states.contains(&s) {
                            states.push(s);
                        }
                        status
                    }
                    11 => fmi3SetFMUState(c, handle(&mut rng, &live, &states, &freed)),
                    12 => {
                        let s = handle(&mut rng, &live, &states, &freed);
                        let mut size = 0;
                        let mut bytes = vec![0u8; 4096];
                        let status = fmi3SerializedFMUStateSize(c, s, &mut size);
                        if status == Status::Ok && size <= bytes.len() {
                            fmi3SerializeFMUState(c, s, bytes.as_mut_ptr(), size);
                            let mut back: FmuState = std::ptr::null_mut();
                            let target = handle(&mut rng, &live, &states, &freed);
                            if fmi3DeserializeFMUState(target, bytes.as_ptr(), size, &mut back)
                                == Status::Ok
                            {
                                states.push(back);
                            }
                        }
                        status
                    }
                    13 => fmi3EnterEventMode(c),
                    14 if !live.is_empty() && rng.below(4) == 0 => {
                        let i = rng.below(live.len());
                        let gone = live.swap_remove(i);
                        fmi3FreeInstance(gone);
                        // Its states went with it.
                        freed.push(gone);
                        freed.append(&mut states);
                        live.push(instantiate_with(false, false, &[]).0);
                        Status::Ok
                    }
                    _ => {
                        let mut s = handle(&mut rng, &live, &states, &freed);
                        let status = fmi3FreeFMUState(c, &mut s);
                        states.retain(|x| *x != s || status != Status::Ok);
                        status
                    }
                }
            };
            assert!(status <= Status::Fatal, "seed {seed}, step {step}");
            states.retain(|s| quadleg_fmi::handles::is_live(*s as usize));
        }
        for c in live {
            // SAFETY: ours to free.
            unsafe { fmi3FreeInstance(c) };
        }
        fmi2::api::free_instance::<Toy>(two);
    }
}

/// Arrays must be declared whole, in order, alike, and under names of their own:
/// a table that is not is a programming error caught when it is built.
#[test]
fn ill_declared_arrays_are_refused_when_the_table_is_built() {
    use quadleg_fmi::{Access, Causality, ModelInfo, RealAttributes, Value, Variable};
    let element = |name: &str, index: usize, unit: Option<&'static str>| {
        Variable::new(
            format!("{name}[{}]", index + 1),
            Causality::Parameter,
            "an element",
            Value::Real(
                RealAttributes {
                    unit,
                    ..RealAttributes::default()
                },
                Access::read_write(|m: &mut Toy| m.x, |m, v| m.x = v),
            ),
        )
        .element(name, index, 2, "an array")
    };
    let build = |variables: Vec<Variable<Toy>>| {
        let header = Toy::info().header.clone();
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            ModelInfo::new(header, variables);
        }))
        .map_err(|e| e.downcast_ref::<String>().cloned().unwrap_or_default())
    };
    assert!(build(vec![element("a", 0, None), element("a", 1, None)]).is_ok());
    let out_of_order = build(vec![element("a", 1, None), element("a", 0, None)]).unwrap_err();
    assert!(
        out_of_order.contains("must start with its element 0"),
        "{out_of_order}"
    );
    let unlike = build(vec![element("a", 0, None), element("a", 1, Some("m"))]).unwrap_err();
    assert!(
        unlike.contains("differ in causality, variability, type, unit or range"),
        "{unlike}"
    );
    let short = build(vec![element("a", 0, None)]).unwrap_err();
    assert!(short.contains("fewer than 2 elements"), "{short}");
    let twice = build(vec![
        element("a", 0, None),
        element("a", 1, None),
        element("a", 0, None),
        element("a", 1, None),
    ])
    .unwrap_err();
    assert!(twice.contains("two variables are named `a`"), "{twice}");
}
