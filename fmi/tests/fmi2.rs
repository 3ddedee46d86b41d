//! The FMI 2.0 layer on a toy model that knows nothing of legs: the state machine,
//! argument checks, handles, status escalation, panic safety and FMU states.

mod toy;

use quadleg_fmi::fmi2::Describe as _;
use std::ffi::{CStr, CString, c_char};
use std::sync::Mutex;

use quadleg_fmi::Model;
use quadleg_fmi::fmi2::api;
use quadleg_fmi::fmi2::ffi::{
    CallbackFunctions, Component, ComponentEnvironment, FmiString, Status,
};
use toy::Toy;

static LOG: Mutex<Vec<(String, Status, String)>> = Mutex::new(Vec::new());

unsafe extern "C" fn logger(
    _: ComponentEnvironment,
    name: FmiString,
    status: Status,
    _category: FmiString,
    message: FmiString,
) {
    // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    LOG.lock()
        .unwrap()
        .push((text(name), status, text(message)));
}

fn callbacks() -> CallbackFunctions {
    quadleg_fmi::fmi2::ffi::callbacks_with(logger, std::ptr::null_mut())
}

fn instantiate(name: &str) -> Component {
    let name = CString::new(name).unwrap();
    let guid = CString::new(Toy::info().guid()).unwrap();
    let cb = callbacks();
    // SAFETY: valid strings and callbacks.
    unsafe { api::instantiate::<Toy>(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0) }
}

fn instantiate_with(guid: &CStr) -> Component {
    let cb = callbacks();
    // SAFETY: valid strings and callbacks.
    unsafe {
        api::instantiate::<Toy>(
            c"dialect".as_ptr(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        )
    }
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
    // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
    let s = unsafe { api::get_real::<Toy>(c, &vr, 1, &mut v) };
    (s, v)
}

fn set(c: Component, vr: u32, value: f64) -> Status {
    // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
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
        // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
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
        // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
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
        // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
        unsafe { api::set_real::<Toy>(c, &vr, 1, &bad) },
        Status::Error
    );
    // A message with '%' in it: the model's own error text goes through the same path.
    let text = quadleg_fmi::fmi2::printf_safe("100% of %s");
    assert_eq!(text.to_str().unwrap(), "100%% of %%s");
    api::free_instance::<Toy>(c);
}

#[test]
fn fmu_states_restore_and_serialize() {
    let c = initialized("states");
    assert_eq!(api::do_step::<Toy>(c, 0.0, 0.25, 1), Status::Ok);
    let mut state = std::ptr::null_mut();
    assert_eq!(
        // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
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
        // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
        unsafe { api::serialized_fmu_state_size::<Toy>(c, state, &mut size) },
        Status::Ok
    );
    let mut bytes = vec![0 as c_char; size];
    assert_eq!(
        // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
        unsafe { api::serialize_fmu_state::<Toy>(c, state, bytes.as_mut_ptr(), size) },
        Status::Ok
    );
    let fresh = instantiate("states-fresh");
    let mut restored = std::ptr::null_mut();
    assert_eq!(
        // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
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
        // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
        unsafe { api::deserialize_fmu_state::<Toy>(fresh, junk.as_ptr(), junk.len(), &mut none) },
        Status::Error
    );
    assert_eq!(api::reset::<Toy>(fresh), Status::Ok);
    assert_eq!(
        // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
        unsafe { api::free_fmu_state::<Toy>(c, &mut state) },
        Status::Ok
    );
    assert!(state.is_null());
    let mut dead = restored;
    assert_eq!(
        // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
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

#[test]
fn instances_and_states_are_never_confused() {
    let c = initialized("mixups");
    let mut state = std::ptr::null_mut();
    assert_eq!(
        // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
        unsafe { api::get_fmu_state::<Toy>(c, &mut state) },
        Status::Ok
    );
    // A state where an instance belongs: an error on the owner's logger.
    assert_eq!(api::do_step::<Toy>(state, 0.0, 0.1, 1), Status::Error);
    assert!(last_message("mixups").contains("fmi2DoStep: the instance argument is an FMU state"));
    // An instance where a state belongs.
    assert_eq!(api::set_fmu_state::<Toy>(c, c), Status::Error);
    assert!(last_message("mixups").contains("is an instance, not an FMU state"));
    assert_eq!(api::reset::<Toy>(c), Status::Ok);
    let mut c2 = c;
    assert_eq!(
        // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
        unsafe { api::free_fmu_state::<Toy>(c, &mut c2) },
        Status::Error
    );
    assert_eq!(c2, c, "the host's instance variable is left alone");
    assert_eq!(api::reset::<Toy>(c), Status::Ok);
    let mut slot = c;
    assert_eq!(
        // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
        unsafe { api::get_fmu_state::<Toy>(c, &mut slot) },
        Status::Error,
        "*FMUstate is an instance"
    );
    assert_eq!(slot, c);
    assert_eq!(api::reset::<Toy>(c), Status::Ok);
    // FreeInstance of a state is ignored; the instance and the state live on.
    api::free_instance::<Toy>(state);
    assert!(last_message("mixups").contains("fmi2FreeInstance (ignored)"));
    assert_eq!(api::set_fmu_state::<Toy>(c, state), Status::Ok);
    assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), Status::Ok);
    // Freeing the instance frees its states: afterwards both are dead handles.
    api::free_instance::<Toy>(c);
    assert_eq!(api::do_step::<Toy>(state, 0.0, 0.1, 1), Status::Error);
    assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), Status::Error);
}

#[test]
fn statuses_escalate_in_one_place() {
    let c = initialized("escalate");
    assert_eq!(set(c, 1, 5.0), Status::Ok);
    assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), Status::Warning);
    let (status, m) = messages_for("escalate").pop().unwrap();
    assert_eq!(status, Status::Warning);
    assert_eq!(m, "fmi2DoStep: x is five");

    assert_eq!(set(c, 1, 7.0), Status::Ok);
    assert_eq!(api::do_step::<Toy>(c, 0.1, 0.1, 1), Status::Discard);
    assert!(last_message("escalate").contains("seven is not a step"));
    assert_eq!(
        get(c, 2),
        (Status::Ok, 7.0 * 0.1),
        "a discarded step did nothing"
    );
    assert_eq!(set(c, 1, 1.0), Status::Ok, "and left the instance usable");
    assert_eq!(api::do_step::<Toy>(c, 0.1, 0.1, 1), Status::Ok);

    assert_eq!(set(c, 1, 666.0), Status::Ok);
    assert_eq!(api::do_step::<Toy>(c, 0.2, 0.1, 1), Status::Fatal);
    assert_eq!(
        get(c, 1).0,
        Status::Error,
        "after Fatal nothing but FreeInstance"
    );
    assert_eq!(api::reset::<Toy>(c), Status::Error);
    assert!(last_message("escalate").contains("not allowed in the Fatal state"));
    api::free_instance::<Toy>(c);
}

#[test]
fn ranges_enumerations_and_tolerances_are_checked_by_the_layer() {
    let c = instantiate("ranges");
    assert_eq!(set(c, 1, 1000.0), Status::Error, "an open upper bound");
    assert!(
        last_message("ranges").contains("`x` = 1000 is out of range: it must lie in (-∞, 1000)")
    );
    assert_eq!(api::reset::<Toy>(c), Status::Ok);
    let vr = 3u32;
    for bad in [0, 3, -1] {
        assert_eq!(
            // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
            unsafe { api::set_integer::<Toy>(c, &vr, 1, &bad) },
            Status::Error
        );
        assert!(last_message("ranges").contains(&format!(
            "`mode` = {bad} is not an item of Mode: slow = 1, fast = 2"
        )));
        assert_eq!(api::reset::<Toy>(c), Status::Ok);
    }
    assert_eq!(
        // SAFETY: a live instance and one-element arrays.
        unsafe { api::set_integer::<Toy>(c, &vr, 1, &2) },
        Status::Ok
    );
    // Nothing is set unless every value is valid.
    let vrs = [1u32, 1];
    let values = [3.0, f64::NAN];
    assert_eq!(
        // SAFETY: live handles and arrays of the stated length, or a bad handle the layer must refuse.
        unsafe { api::set_real::<Toy>(c, vrs.as_ptr(), 2, values.as_ptr()) },
        Status::Error
    );
    assert_eq!(api::reset::<Toy>(c), Status::Ok);
    for tol in [f64::NAN, -1e-6, f64::INFINITY] {
        assert_eq!(
            api::setup_experiment::<Toy>(c, 1, tol, 0.0, 0, 0.0),
            Status::Error,
            "{tol}"
        );
        assert!(last_message("ranges").contains("tolerance"));
        assert_eq!(api::reset::<Toy>(c), Status::Ok);
    }
    assert_eq!(
        api::setup_experiment::<Toy>(c, 0, f64::NAN, 0.0, 0, 0.0),
        Status::Ok,
        "an undefined tolerance is ignored, as FMI 2.0 says"
    );
    api::free_instance::<Toy>(c);
}

#[test]
fn the_description_is_typed_and_reads_back() {
    let xml = Toy::info().xml();
    let md = quadleg_fmi::fmi2::xml::parse(&xml).unwrap();
    assert_eq!(md.guid, Toy::info().guid());
    assert_eq!(
        md.model_variables.variables.len(),
        12,
        "every element a scalar"
    );
    assert_eq!(md.model_variables.variables[3].name, "gain[1]");
    assert_eq!(
        md.model_variables.variables[2].element,
        quadleg_fmi::fmi2::xml::Element::Enumeration {
            declared_type: "Mode".into(),
            start: Some(1)
        },
        "an enumeration is an Enumeration of its declared type, as FMI 2.0 says"
    );
    let items = &md.type_definitions.as_ref().expect("an enumeration").types[0]
        .enumeration
        .items;
    assert_eq!(items.len(), 2);
    assert_eq!((items[1].name.as_str(), items[1].value), ("fast", 2));
    assert_eq!(md.model_structure.outputs.unknowns[0].index, 2);
    // Written again from what was read, it is the same text.
    assert_eq!(quadleg_fmi::fmi2::xml::to_string(&md), xml);
}

#[test]
fn the_integer_dialect_writes_enumerations_as_integers_and_both_guids_instantiate() {
    use quadleg_fmi::fmi2::{Dialect, accepted_guids, guid_in, xml};
    let info = Toy::info();
    let text = xml::write_in(info, Dialect::IntegerEnumerations);
    let md = xml::parse(&text).unwrap();
    assert_eq!(md.guid, guid_in(info, Dialect::IntegerEnumerations));
    assert_ne!(md.guid, info.guid(), "another description, another GUID");
    assert_eq!(
        md.model_variables.variables[2].element,
        xml::Element::Integer {
            min: Some(1),
            max: Some(2),
            start: Some(1)
        },
        "for masters that drop Enumeration variables (libcosim)"
    );
    assert!(
        md.model_variables.variables[2]
            .description
            .contains("Mode: slow = 1, fast = 2"),
        "{}",
        md.model_variables.variables[2].description
    );
    // Apart from the enumeration, the two descriptions are the same variables.
    let standard = xml::parse(&info.xml()).unwrap();
    for (a, b) in standard
        .model_variables
        .variables
        .iter()
        .zip(&md.model_variables.variables)
    {
        assert_eq!(
            (&a.name, a.value_reference, &a.causality),
            (&b.name, b.value_reference, &b.causality)
        );
    }
    for guid in accepted_guids(info) {
        let guid = std::ffi::CString::new(guid).unwrap();
        let c = instantiate_with(&guid);
        assert!(!c.is_null(), "{guid:?} instantiates");
        api::free_instance::<Toy>(c);
    }
}

#[test]
fn the_function_table_names_every_function_once() {
    let names: std::collections::HashSet<_> = quadleg_fmi::fmi2::functions::ALL
        .iter()
        .map(|f| f.name)
        .collect();
    assert_eq!(names.len(), 34);
    assert!(
        quadleg_fmi::fmi2::functions::DO_STEP
            .mask
            .allows(quadleg_fmi::Phase::Stepping)
    );
    assert!(
        !quadleg_fmi::fmi2::functions::DO_STEP
            .mask
            .allows(quadleg_fmi::Phase::Fatal)
    );
}
