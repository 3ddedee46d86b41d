//! The FMI 2.0 functions, generic over the model. `export_fmi2!` exposes each one
//! under its C name; nothing here knows what the model computes.

use std::ffi::{CStr, CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::slice;

use serde::{Deserialize, Serialize};

use super::description::{Causality, VarType, Variability, Variable};
use super::ffi::*;
use super::instance::{
    CallResult, Core, Instance, Snapshot, State, guard, is_live, log_raw, masks, register,
    unregister,
};
use super::model::Model;

/// `size` elements at `ptr`, or an error naming the argument when `ptr` is NULL.
///
/// # Safety
/// `ptr` must point at `n` valid elements when it is not NULL.
unsafe fn array<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(format!("`{what}` is NULL but {n} values were requested"))
    } else {
        // SAFETY: the caller promises n elements.
        Ok(unsafe { slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// As [`array`], for writing.
unsafe fn array_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(format!("`{what}` is NULL but {n} values were requested"))
    } else {
        // SAFETY: the caller promises n writable elements.
        Ok(unsafe { slice::from_raw_parts_mut(ptr, n) })
    }
}

/// # Safety
/// `s` must be NULL or a NUL-terminated string.
unsafe fn string<'a>(s: FmiString, what: &str) -> Result<&'a str, String> {
    if s.is_null() {
        return Err(format!("`{what}` is NULL"));
    }
    // SAFETY: non-NULL, and the host promises NUL termination.
    unsafe { CStr::from_ptr(s) }
        .to_str()
        .map_err(|_| format!("`{what}` is not valid UTF-8"))
}

fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Real",
        VarType::Integer | VarType::Enumeration(_) => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// The variable behind `vr`, checked to be of the base type the call is for.
fn lookup<M: Model>(vr: ValueReference, wanted: &'static str) -> Result<&'static Variable, String> {
    let var = M::info()
        .variable(vr)
        .ok_or_else(|| format!("unknown value reference {vr}"))?;
    if type_name(var.var_type) != wanted {
        return Err(format!(
            "value reference {vr} is `{}`, a {} variable, not {wanted}",
            var.name,
            type_name(var.var_type)
        ));
    }
    Ok(var)
}

/// Whether the host may set `var` now (FMI 2.0 §3.2.3 and §4.2.4).
fn settable(var: &Variable, state: State) -> Result<(), String> {
    let ok = match (var.causality, var.variability) {
        (Causality::Output, _) => false,
        (Causality::Parameter, Variability::Fixed) => {
            matches!(state, State::Instantiated | State::InitializationMode)
        }
        (Causality::Parameter, _) | (Causality::Input, _) => {
            matches!(
                state,
                State::Instantiated | State::InitializationMode | State::StepComplete
            )
        }
    };
    if ok {
        Ok(())
    } else if var.causality == Causality::Output {
        Err(format!("`{}` is an output and cannot be set", var.name))
    } else {
        Err(format!(
            "`{}` is a fixed parameter and cannot be set in the {state:?} state (only before fmi2ExitInitializationMode)",
            var.name
        ))
    }
}

/// Checks a Real against NaN, infinity and the declared range before the model sees it.
fn check_real(var: &Variable, value: f64) -> Result<(), String> {
    if !value.is_finite() {
        return Err(format!("`{}` = {value} is not a finite number", var.name));
    }
    if let Some(min) = var.min.filter(|m| value < *m) {
        return Err(format!(
            "`{}` = {value} is below its minimum {min}",
            var.name
        ));
    }
    if let Some(max) = var.max.filter(|m| value > *m) {
        return Err(format!(
            "`{}` = {value} is above its maximum {max}",
            var.name
        ));
    }
    Ok(())
}

pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// Arguments as FMI 2.0 defines them for fmi2Instantiate.
pub unsafe fn instantiate<M: Model>(
    name: FmiString,
    fmu_type: c_int_type,
    guid: FmiString,
    _resource_location: FmiString,
    functions: *const CallbackFunctions,
    _visible: Boolean,
    logging_on: Boolean,
) -> Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            eprintln!("quadleg FMU: fmi2Instantiate: `functions` is NULL; no instance created");
            return std::ptr::null_mut();
        }
        // SAFETY: non-NULL; the host passes a valid fmi2CallbackFunctions.
        let callbacks = unsafe { *functions };
        let Some(logger) = callbacks.logger else {
            eprintln!(
                "quadleg FMU: fmi2Instantiate: functions->logger is NULL; no instance created"
            );
            return std::ptr::null_mut();
        };
        let env = callbacks.component_environment;
        let fail = |name: &CStr, message: String| {
            // SAFETY: the host's own logger and environment.
            unsafe {
                log_raw(
                    logger,
                    env,
                    name,
                    Status::Error,
                    "logStatusError",
                    &format!("fmi2Instantiate: {message}"),
                )
            };
            std::ptr::null_mut()
        };
        // SAFETY: the host passes NULL or a NUL-terminated string.
        let name = match unsafe { string(name, "instanceName") } {
            Ok(n) if !n.is_empty() => CString::new(n).expect("came from a C string"),
            Ok(_) => return fail(c"?", "`instanceName` is empty".into()),
            Err(e) => return fail(c"?", e),
        };
        if fmu_type != FmuType::CoSimulation as c_int_type {
            return fail(
                &name,
                format!(
                    "fmuType {fmu_type} is not fmi2CoSimulation (1): this FMU supports co-simulation only"
                ),
            );
        }
        let expected = M::info().guid();
        // SAFETY: as above.
        match unsafe { string(guid, "fmuGUID") } {
            Ok(g) if g == expected => {}
            Ok(g) => {
                return fail(
                    &name,
                    format!(
                        "GUID {g} does not match this FMU's {expected}: the modelDescription.xml belongs to another build"
                    ),
                );
            }
            Err(e) => return fail(&name, e),
        }
        let instance = Box::new(Instance::<M>::new(name, logger, env, logging_on != FALSE));
        let ptr = Box::into_raw(instance);
        register(ptr as usize);
        ptr.cast::<c_void>()
    }));
    result.unwrap_or_else(|_| {
        eprintln!("quadleg FMU: fmi2Instantiate: internal error; no instance created");
        std::ptr::null_mut()
    })
}

/// fmi2Type travels as an int so that a bad value is an error, not undefined behaviour.
#[allow(non_camel_case_types)]
pub type c_int_type = std::ffi::c_int;

pub fn free_instance<M: Model>(c: Component) {
    if c.is_null() {
        return;
    }
    if unregister(c as usize) {
        // SAFETY: it was live, so it came from Box::into_raw in instantiate and is
        // freed exactly once, here.
        let _ = catch_unwind(AssertUnwindSafe(|| {
            drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) })
        }));
    } else {
        eprintln!(
            "quadleg FMU: fmi2FreeInstance called with a pointer that is not a live instance; ignored"
        );
    }
}

/// # Safety
/// `categories` must point at `n` strings when `n > 0`.
pub unsafe fn set_debug_logging<M: Model>(
    c: Component,
    on: Boolean,
    n: usize,
    categories: *const FmiString,
) -> Status {
    guard::<M>(c, "fmi2SetDebugLogging", masks::ANY, |instance, core| {
        // SAFETY: the host promises n entries.
        let names = unsafe { array(categories, n, "categories") }?;
        let declared = &M::info().log_categories;
        let mut bits = if n == 0 { u64::MAX } else { 0 };
        let mut unknown = Vec::new();
        for &p in names {
            // SAFETY: each entry is a C string.
            let name = unsafe { string(p, "categories[i]") }?;
            match declared.iter().position(|(c, _)| *c == name) {
                Some(i) => bits |= 1 << i,
                None => unknown.push(name.to_owned()),
            }
        }
        core.logging.debug = on != FALSE;
        core.logging.categories = bits;
        if unknown.is_empty() {
            Ok(Status::Ok)
        } else {
            let names: Vec<&str> = declared.iter().map(|(c, _)| *c).collect();
            instance.log(core.logging, Status::Warning, &format!("fmi2SetDebugLogging: unknown log categories {unknown:?} ignored; declared are {names:?}"));
            Ok(Status::Warning)
        }
    })
}

pub fn setup_experiment<M: Model>(
    c: Component,
    _tol_defined: Boolean,
    _tol: Real,
    start: Real,
    stop_defined: Boolean,
    stop: Real,
) -> Status {
    guard::<M>(c, "fmi2SetupExperiment", masks::INSTANTIATED, |_, core| {
        if !start.is_finite() {
            return Err(format!("startTime = {start} is not a finite number"));
        }
        let stop = (stop_defined != FALSE).then_some(stop);
        if let Some(stop) = stop {
            if !stop.is_finite() || stop < start {
                return Err(format!(
                    "stopTime = {stop} must be a finite number not before startTime = {start}"
                ));
            }
        }
        core.snap.model.setup_experiment(start, stop)?;
        core.snap.time = start;
        core.snap.stop_time = stop;
        Ok(Status::Ok)
    })
}

pub fn enter_initialization_mode<M: Model>(c: Component) -> Status {
    guard::<M>(
        c,
        "fmi2EnterInitializationMode",
        masks::INSTANTIATED,
        |_, core| {
            core.snap.state = State::InitializationMode;
            Ok(Status::Ok)
        },
    )
}

pub fn exit_initialization_mode<M: Model>(c: Component) -> Status {
    guard::<M>(
        c,
        "fmi2ExitInitializationMode",
        masks::EXIT_INIT,
        |_, core| {
            core.snap.model.exit_initialization()?;
            core.snap.state = State::StepComplete;
            Ok(Status::Ok)
        },
    )
}

pub fn terminate<M: Model>(c: Component) -> Status {
    guard::<M>(c, "fmi2Terminate", masks::TERMINATE, |_, core| {
        core.snap.state = State::Terminated;
        Ok(Status::Ok)
    })
}

pub fn reset<M: Model>(c: Component) -> Status {
    guard::<M>(c, "fmi2Reset", masks::ANY, |_, core| {
        core.snap = Snapshot {
            state: State::Instantiated,
            model: M::new(),
            time: 0.0,
            stop_time: None,
        };
        Ok(Status::Ok)
    })
}

/// The body shared by the four fmi2Get* functions.
fn get_values<M: Model, T>(
    core: &mut Core<M>,
    vrs: &[ValueReference],
    out: &mut [T],
    wanted: &'static str,
    mut read: impl FnMut(&mut Core<M>, &'static Variable) -> Result<T, String>,
) -> CallResult {
    for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
        let var = lookup::<M>(*vr, wanted)?;
        *slot = read(core, var).map_err(|e| format!("`{}`: {e}", var.name))?;
    }
    Ok(Status::Ok)
}

/// The body shared by the four fmi2Set* functions; nothing is set unless all are valid.
fn set_values<M: Model, T: Copy>(
    core: &mut Core<M>,
    vrs: &[ValueReference],
    values: &[T],
    wanted: &'static str,
    check: impl Fn(&Variable, T) -> Result<(), String>,
    mut write: impl FnMut(&mut M, &'static Variable, T) -> Result<(), String>,
) -> CallResult {
    let state = core.snap.state;
    let mut vars = Vec::with_capacity(vrs.len());
    for (vr, value) in vrs.iter().zip(values) {
        let var = lookup::<M>(*vr, wanted)?;
        settable(var, state)?;
        check(var, *value)?;
        vars.push(var);
    }
    // Apply to a copy, so that a value the model rejects leaves the instance unchanged.
    let mut model = core.snap.model.clone();
    for (var, value) in vars.into_iter().zip(values) {
        write(&mut model, var, *value).map_err(|e| format!("`{}`: {e}", var.name))?;
    }
    core.snap.model = model;
    Ok(Status::Ok)
}

macro_rules! get_set {
    ($get:ident, $set:ident, $cget:literal, $cset:literal, $fmi:ty, $wanted:literal,
     |$m:ident, $var:ident| $read:expr, |$wm:ident, $wvar:ident, $value:ident| $write:expr, $check:expr) => {
        /// # Safety
        /// `vr` and `value` must point at `nvr` elements.
        pub unsafe fn $get<M: Model>(
            c: Component,
            vr: *const ValueReference,
            nvr: usize,
            value: *mut $fmi,
        ) -> Status {
            guard::<M>(c, $cget, masks::GET, |_, core| {
                // SAFETY: the host promises nvr elements in each array.
                let (vrs, out) =
                    unsafe { (array(vr, nvr, "vr")?, array_mut(value, nvr, "value")?) };
                get_values(core, vrs, out, $wanted, |core, $var| {
                    let $m = &mut core.snap.model;
                    $read
                })
            })
        }

        /// # Safety
        /// `vr` and `value` must point at `nvr` elements.
        pub unsafe fn $set<M: Model>(
            c: Component,
            vr: *const ValueReference,
            nvr: usize,
            value: *const $fmi,
        ) -> Status {
            guard::<M>(c, $cset, masks::SET, |_, core| {
                // SAFETY: the host promises nvr elements in each array.
                let (vrs, values) = unsafe { (array(vr, nvr, "vr")?, array(value, nvr, "value")?) };
                set_values(core, vrs, values, $wanted, $check, |$wm, $wvar, $value| {
                    $write
                })
            })
        }
    };
}

get_set!(
    get_real,
    set_real,
    "fmi2GetReal",
    "fmi2SetReal",
    Real,
    "Real",
    |m, var| m.get_real(var),
    |m, var, v| m.set_real(var, v),
    check_real
);
get_set!(
    get_integer,
    set_integer,
    "fmi2GetInteger",
    "fmi2SetInteger",
    Integer,
    "Integer",
    |m, var| m.get_integer(var),
    |m, var, v| m.set_integer(var, v),
    |_, _| Ok(())
);
get_set!(
    get_boolean,
    set_boolean,
    "fmi2GetBoolean",
    "fmi2SetBoolean",
    Boolean,
    "Boolean",
    |m, var| m.get_boolean(var).map(Boolean::from),
    |m, var, v| m.set_boolean(var, v != FALSE),
    |_, _| Ok(())
);

/// # Safety
/// `vr` and `value` must point at `nvr` elements.
pub unsafe fn get_string<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *mut FmiString,
) -> Status {
    guard::<M>(c, "fmi2GetString", masks::GET, |_, core| {
        // SAFETY: the host promises nvr elements in each array.
        let (vrs, out) = unsafe { (array(vr, nvr, "vr")?, array_mut(value, nvr, "value")?) };
        core.strings.clear();
        let mut texts = Vec::with_capacity(nvr);
        for vr in vrs {
            let var = lookup::<M>(*vr, "String")?;
            let text = core
                .snap
                .model
                .get_string(var)
                .map_err(|e| format!("`{}`: {e}", var.name))?;
            texts.push(CString::new(text.replace('\0', " ")).expect("NULs replaced"));
        }
        core.strings = texts;
        for (slot, s) in out.iter_mut().zip(&core.strings) {
            *slot = s.as_ptr();
        }
        Ok(Status::Ok)
    })
}

/// # Safety
/// `vr` and `value` must point at `nvr` elements, each value a C string.
pub unsafe fn set_string<M: Model>(
    c: Component,
    vr: *const ValueReference,
    nvr: usize,
    value: *const FmiString,
) -> Status {
    guard::<M>(c, "fmi2SetString", masks::SET, |_, core| {
        // SAFETY: the host promises nvr elements in each array.
        let (vrs, ptrs) = unsafe { (array(vr, nvr, "vr")?, array(value, nvr, "value")?) };
        let mut texts = Vec::with_capacity(nvr);
        for p in ptrs {
            // SAFETY: each entry is a C string or NULL.
            texts.push(unsafe { string(*p, "value[i]") }?.to_owned());
        }
        let indices: Vec<usize> = (0..texts.len()).collect();
        set_values(
            core,
            vrs,
            &indices,
            "String",
            |_, _| Ok(()),
            |m, var, i| m.set_string(var, &texts[i]),
        )
    })
}

pub fn do_step<M: Model>(c: Component, point: Real, step: Real, _no_set_prior: Boolean) -> Status {
    guard::<M>(c, "fmi2DoStep", masks::DO_STEP, |_, core| {
        if !(step.is_finite() && step > 0.0) {
            return Err(format!(
                "communicationStepSize = {step} must be greater than zero"
            ));
        }
        let now = core.snap.time;
        let tolerance = 1e-9 * now.abs().max(1.0);
        if !point.is_finite() || (point - now).abs() > tolerance {
            return Err(format!(
                "currentCommunicationPoint = {point} does not continue from the last communication point {now}"
            ));
        }
        let end = now + step;
        if let Some(stop) = core.snap.stop_time {
            if end > stop + 1e-9 * stop.abs().max(1.0) {
                return Err(format!(
                    "a step to t = {end} s would pass the stop time {stop} s"
                ));
            }
        }
        core.snap.model.do_step(now, step)?;
        core.snap.time = end;
        Ok(Status::Ok)
    })
}

/// The header of a serialised FMU state: what it is, and which build wrote it.
#[derive(Serialize, Deserialize)]
struct SerializedState<S> {
    magic: [u8; 8],
    guid: String,
    snapshot: S,
}

const STATE_MAGIC: [u8; 8] = *b"QLFMUST1";

/// # Safety
/// `state` must be a valid pointer to an fmi2FMUstate.
pub unsafe fn get_fmu_state<M: Model>(c: Component, state: *mut FmuState) -> Status {
    guard::<M>(c, "fmi2GetFMUstate", masks::ANY, |_, core| {
        if state.is_null() {
            return Err("`FMUstate` is NULL".into());
        }
        // SAFETY: non-NULL, and the host passes a place for one pointer.
        let slot = unsafe { &mut *state };
        let snapshot = core.snap.clone();
        if !slot.is_null() && is_live(*slot as usize) {
            // Overwrite a state this instance handed out before, as FMI 2.0 allows.
            // SAFETY: live state pointers come from Box<Snapshot<M>>::into_raw.
            unsafe { *(*slot).cast::<Snapshot<M>>() = snapshot };
        } else {
            let ptr = Box::into_raw(Box::new(snapshot)).cast::<c_void>();
            register(ptr as usize);
            *slot = ptr;
        }
        Ok(Status::Ok)
    })
}

/// A live FMU state, or an error saying why not.
fn live_state<'a, M: Model>(state: FmuState) -> Result<&'a Snapshot<M>, String> {
    if state.is_null() {
        return Err("`FMUstate` is NULL".into());
    }
    if !is_live(state as usize) {
        return Err("`FMUstate` is not a live state of this FMU (freed, or never created)".into());
    }
    // SAFETY: live state pointers come from Box<Snapshot<M>>::into_raw.
    Ok(unsafe { &*state.cast::<Snapshot<M>>() })
}

pub fn set_fmu_state<M: Model>(c: Component, state: FmuState) -> Status {
    guard::<M>(c, "fmi2SetFMUstate", masks::ANY, |_, core| {
        core.snap = live_state::<M>(state)?.clone();
        core.snap.model.state_restored();
        Ok(Status::Ok)
    })
}

/// # Safety
/// `state` must be a valid pointer to an fmi2FMUstate.
pub unsafe fn free_fmu_state<M: Model>(c: Component, state: *mut FmuState) -> Status {
    guard::<M>(c, "fmi2FreeFMUstate", masks::ANY, |_, _| {
        if state.is_null() {
            return Err("`FMUstate` is NULL".into());
        }
        // SAFETY: non-NULL pointer to one fmi2FMUstate.
        let slot = unsafe { &mut *state };
        if slot.is_null() {
            return Ok(Status::Ok);
        }
        if !unregister(*slot as usize) {
            return Err("`*FMUstate` is not a live state of this FMU (freed twice?)".into());
        }
        // SAFETY: it was live, so it came from Box::into_raw and is freed once.
        drop(unsafe { Box::from_raw((*slot).cast::<Snapshot<M>>()) });
        *slot = std::ptr::null_mut();
        Ok(Status::Ok)
    })
}

fn serialize<M: Model>(snapshot: &Snapshot<M>) -> Result<Vec<u8>, String> {
    let state = SerializedState {
        magic: STATE_MAGIC,
        guid: M::info().guid(),
        snapshot,
    };
    postcard::to_stdvec(&state).map_err(|e| format!("cannot serialize the FMU state: {e}"))
}

/// # Safety
/// `size` must be a valid pointer to a size_t.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Component,
    state: FmuState,
    size: *mut usize,
) -> Status {
    guard::<M>(c, "fmi2SerializedFMUstateSize", masks::ANY, |_, _| {
        let bytes = serialize(live_state::<M>(state)?)?;
        if size.is_null() {
            return Err("`size` is NULL".into());
        }
        // SAFETY: non-NULL.
        unsafe { *size = bytes.len() };
        Ok(Status::Ok)
    })
}

/// # Safety
/// `out` must point at `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Component,
    state: FmuState,
    out: *mut Byte,
    size: usize,
) -> Status {
    guard::<M>(c, "fmi2SerializeFMUstate", masks::ANY, |_, _| {
        let bytes = serialize(live_state::<M>(state)?)?;
        if size < bytes.len() {
            return Err(format!(
                "the buffer has {size} bytes but the state needs {}",
                bytes.len()
            ));
        }
        // SAFETY: the host promises `size` bytes.
        let out = unsafe { array_mut(out.cast::<u8>(), bytes.len(), "serializedState") }?;
        out.copy_from_slice(&bytes);
        Ok(Status::Ok)
    })
}

/// # Safety
/// `bytes` must point at `size` bytes; `state` at one fmi2FMUstate.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Component,
    bytes: *const Byte,
    size: usize,
    state: *mut FmuState,
) -> Status {
    guard::<M>(c, "fmi2DeSerializeFMUstate", masks::ANY, |_, _| {
        // SAFETY: the host promises `size` bytes.
        let bytes = unsafe { array(bytes.cast::<u8>(), size, "serializedState") }?;
        if state.is_null() {
            return Err("`FMUstate` is NULL".into());
        }
        let parsed: SerializedState<Snapshot<M>> = postcard::from_bytes(bytes)
            .map_err(|e| format!("the serialized state is not one this FMU wrote ({e})"))?;
        if parsed.magic != STATE_MAGIC {
            return Err("the serialized state is not one this FMU wrote (bad header)".into());
        }
        let guid = M::info().guid();
        if parsed.guid != guid {
            return Err(format!(
                "the serialized state comes from FMU {} but this is {guid}",
                parsed.guid
            ));
        }
        let ptr = Box::into_raw(Box::new(parsed.snapshot)).cast::<c_void>();
        register(ptr as usize);
        // SAFETY: non-NULL pointer to one fmi2FMUstate.
        unsafe { *state = ptr };
        Ok(Status::Ok)
    })
}

/// A capability the FMU declares absent: log why, and return fmi2Error.
pub fn unsupported<M: Model>(
    c: Component,
    function: &'static str,
    mask: super::instance::Mask,
    why: &'static str,
) -> Status {
    guard::<M>(c, function, mask, |_, _| {
        Err(format!("not supported: {why}"))
    })
}

/// fmi2GetStatus and its typed siblings: this FMU is synchronous, so only the last
/// successful time and the terminated flag carry information.
pub fn status_query<M: Model>(
    c: Component,
    function: &'static str,
    kind: StatusKind,
    write: impl FnOnce(&Core<M>) -> Option<()>,
) -> Status {
    guard::<M>(c, function, masks::STATUS, |instance, core| {
        if write(core).is_some() {
            Ok(Status::Ok)
        } else {
            instance.log(
                core.logging,
                Status::Discard,
                &format!(
                    "{function}: status kind {kind} is not available from this synchronous FMU"
                ),
            );
            Ok(Status::Discard)
        }
    })
}
