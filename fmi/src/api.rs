//! The FMI 2.0 functions, generic over the model. [`crate::export_fmi2!`] exposes
//! each under its C name; nothing here knows what the model computes.

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::slice;

use serde::{Deserialize, Serialize};

use crate::ffi::*;
use crate::functions::{self as f, Function};
use crate::handles::{self, Kind};
use crate::instance::{CallResult, Core, Instance, Lookup, Snapshot, guard, log_raw, lookup};
use crate::model::Model;
use crate::state::State;
use crate::status::{Error, Log};
use crate::variable::{Access, BaseType, Number, Value, Variable};

/// `n` elements at `ptr`, or an error naming the argument when `ptr` is NULL.
///
/// # Safety
/// `ptr` must point at `n` valid elements when it is not NULL.
unsafe fn array<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], Error> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(Error::error(format!(
            "`{what}` is NULL but {n} values were requested"
        )))
    } else {
        // SAFETY: the caller promises n elements.
        Ok(unsafe { slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// As [`array`], for writing.
unsafe fn array_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Error> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(Error::error(format!(
            "`{what}` is NULL but {n} values were requested"
        )))
    } else {
        // SAFETY: the caller promises n writable elements.
        Ok(unsafe { slice::from_raw_parts_mut(ptr, n) })
    }
}

/// # Safety
/// `s` must be NULL or a NUL-terminated string.
unsafe fn string<'a>(s: FmiString, what: &str) -> Result<&'a str, Error> {
    if s.is_null() {
        return Err(Error::error(format!("`{what}` is NULL")));
    }
    // SAFETY: non-NULL, and the host promises NUL termination.
    unsafe { CStr::from_ptr(s) }
        .to_str()
        .map_err(|_| Error::error(format!("`{what}` is not valid UTF-8")))
}

/// A Rust value type the C functions move, tied to the variables that hold it.
trait Base: Sized + 'static {
    const TYPE: BaseType;
    fn access<M>(value: &Value<M>) -> Option<&Access<M, Self>>;
    /// The layer's own check of a value against its declaration.
    fn check<M: Model>(var: &Variable<M>, value: &Self) -> Result<(), Error>;
}

impl Base for f64 {
    const TYPE: BaseType = BaseType::Real;
    fn access<M>(value: &Value<M>) -> Option<&Access<M, Self>> {
        match value {
            Value::Real(_, a) => Some(a),
            _ => None,
        }
    }
    fn check<M: Model>(var: &Variable<M>, &x: &Self) -> Result<(), Error> {
        let Value::Real(attrs, _) = &var.value else {
            return Ok(()); // not a Real: find() refused it before any check
        };
        if !x.is_finite() {
            return Err(Error::error(format!(
                "`{}` = {x} is not a finite number",
                var.name
            )));
        }
        if !attrs.range.contains(x) {
            return Err(Error::error(format!(
                "`{}` = {} is out of range: it must lie in {}",
                var.name,
                Number(x),
                attrs.range
            )));
        }
        Ok(())
    }
}

impl Base for i32 {
    const TYPE: BaseType = BaseType::Integer;
    fn access<M>(value: &Value<M>) -> Option<&Access<M, Self>> {
        match value {
            Value::Integer(_, a) | Value::Enumeration(_, a) => Some(a),
            _ => None,
        }
    }
    fn check<M: Model>(var: &Variable<M>, &x: &Self) -> Result<(), Error> {
        match &var.value {
            Value::Integer(range, _) if !range.contains(f64::from(x)) => {
                Err(Error::error(format!(
                    "`{}` = {x} is out of range: it must lie in {range}",
                    var.name
                )))
            }
            Value::Enumeration(t, _) => {
                let ty = M::info().enum_type(t).expect("checked by ModelInfo::new");
                if ty.items.iter().any(|(_, v, _)| *v == x) {
                    Ok(())
                } else {
                    Err(Error::error(format!(
                        "`{}` = {x} is not an item of {t}: {}",
                        var.name,
                        ty.listing()
                    )))
                }
            }
            _ => Ok(()),
        }
    }
}

impl Base for bool {
    const TYPE: BaseType = BaseType::Boolean;
    fn access<M>(value: &Value<M>) -> Option<&Access<M, Self>> {
        match value {
            Value::Boolean(a) => Some(a),
            _ => None,
        }
    }
    fn check<M: Model>(_: &Variable<M>, _: &Self) -> Result<(), Error> {
        Ok(())
    }
}

impl Base for String {
    const TYPE: BaseType = BaseType::String;
    fn access<M>(value: &Value<M>) -> Option<&Access<M, Self>> {
        match value {
            Value::String(a) => Some(a),
            _ => None,
        }
    }
    fn check<M: Model>(_: &Variable<M>, _: &Self) -> Result<(), Error> {
        Ok(())
    }
}

/// The variable behind `vr` and its accessor, checked to hold a `T`.
fn find<M: Model, T: Base>(
    vr: ValueReference,
) -> Result<(&'static Variable<M>, &'static Access<M, T>), Error> {
    let var = M::info()
        .variable(vr)
        .ok_or_else(|| Error::error(format!("unknown value reference {vr}")))?;
    let access = T::access(&var.value).ok_or_else(|| {
        Error::error(format!(
            "value reference {vr} is `{}`, a {} variable, not {}",
            var.name,
            var.value.base_type(),
            T::TYPE
        ))
    })?;
    Ok((var, access))
}

/// Reads each of `vrs` into `out`, converted for C.
fn get_values<M: Model, T: Base, C>(
    core: &mut Core<M>,
    vrs: &[ValueReference],
    out: &mut [C],
    to_c: impl Fn(T) -> C,
) -> CallResult {
    for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
        let (var, access) = find::<M, T>(vr)?;
        let value =
            (access.get)(&mut core.snap.model).map_err(|e| e.context(format!("`{}`", var.name)))?;
        *slot = to_c(value);
    }
    Ok(Status::Ok)
}

/// Sets each of `vrs` to `value(i)`. Every value is checked before any is set, so
/// a rejected call leaves the instance as it was. Nothing is allocated: the second
/// pass looks each variable up again, which is an index.
fn set_values<M: Model, T: Base>(
    core: &mut Core<M>,
    vrs: &[ValueReference],
    value: impl Fn(usize) -> T,
) -> CallResult {
    let state = core.snap.state;
    for (i, &vr) in vrs.iter().enumerate() {
        let (var, access) = find::<M, T>(vr)?;
        var.check_settable(state)?;
        let v = value(i);
        T::check(var, &v)?;
        if let Some(check) = &access.check {
            check(&v).map_err(|e| Error::error(format!("`{}`: {e}", var.name)))?;
        }
    }
    for (i, &vr) in vrs.iter().enumerate() {
        let (_, access) = find::<M, T>(vr)?;
        let set = access
            .set
            .as_ref()
            .expect("settable variables have setters");
        set(&mut core.snap.model, value(i));
    }
    core.snap.model.values_changed();
    Ok(Status::Ok)
}

pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// fmi2Type travels as an int so that a bad value is an error, not undefined behaviour.
pub type FmuTypeArg = c_int;

/// # Safety
/// Arguments as FMI 2.0 defines them for fmi2Instantiate; any pointer may be NULL.
pub unsafe fn instantiate<M: Model>(
    name: FmiString,
    fmu_type: FmuTypeArg,
    guid: FmiString,
    _resource_location: FmiString,
    functions: *const CallbackFunctions,
    _visible: Boolean,
    logging_on: Boolean,
) -> Component {
    let who = M::info().header.model_identifier;
    let result = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            eprintln!("{who}: fmi2Instantiate: `functions` is NULL; no instance created");
            return std::ptr::null_mut();
        }
        // SAFETY: non-NULL; the host passes a valid fmi2CallbackFunctions.
        let callbacks = unsafe { *functions };
        let Some(logger) = callbacks.logger else {
            eprintln!("{who}: fmi2Instantiate: functions->logger is NULL; no instance created");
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
                    crate::LogCategory::ERROR.name,
                    &format!("fmi2Instantiate: {message}"),
                )
            };
            std::ptr::null_mut()
        };
        // SAFETY: the host passes NULL or a NUL-terminated string.
        let name = match unsafe { string(name, "instanceName") } {
            Ok(n) if !n.is_empty() => CString::new(n).expect("came from a C string"),
            Ok(_) => return fail(c"?", "`instanceName` is empty".into()),
            Err(e) => return fail(c"?", e.message),
        };
        if fmu_type != FmuType::CoSimulation as FmuTypeArg {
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
            Err(e) => return fail(&name, e.message),
        }
        let instance = Box::new(Instance::<M>::new(name, logger, env, logging_on != FALSE));
        let ptr = Box::into_raw(instance);
        handles::register::<M>(ptr as usize, Kind::Instance);
        ptr.cast::<c_void>()
    }));
    result.unwrap_or_else(|_| {
        eprintln!("{who}: fmi2Instantiate: internal error; no instance created");
        std::ptr::null_mut()
    })
}

/// Frees an instance and every FMU state it still owns. Anything that is not a live
/// instance is ignored with a message: fmi2FreeInstance has no status to return.
pub fn free_instance<M: Model>(c: Component) {
    if c.is_null() {
        return;
    }
    match lookup::<M>(c) {
        Lookup::Live(_) => {
            handles::unregister::<M>(c as usize, Kind::Instance);
            let states = handles::unregister_states_of::<M>(c as usize);
            let _ = catch_unwind(AssertUnwindSafe(|| {
                for s in states {
                    // SAFETY: registered states come from Box<Snapshot<M>>::into_raw and
                    // were just unregistered, so each is freed once, here.
                    drop(unsafe { Box::from_raw(s as *mut Snapshot<M>) });
                }
                // SAFETY: it was a live instance from Box::into_raw in instantiate, now
                // unregistered, so it is freed exactly once, here.
                drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) });
            }));
        }
        _ => crate::instance::report_bad_instance::<M>(c, "fmi2FreeInstance (ignored)"),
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
    guard::<M>(c, &f::SET_DEBUG_LOGGING, |instance, core| {
        // SAFETY: the host promises n entries.
        let names = unsafe { array(categories, n, "categories") }?;
        let declared = &M::info().header.log_categories;
        let mut bits = if n == 0 { u64::MAX } else { 0 };
        let mut unknown = Vec::new();
        for &p in names {
            // SAFETY: each entry is a C string.
            let name = unsafe { string(p, "categories[i]") }?;
            match declared.iter().position(|c| c.name == name) {
                Some(i) if i < 64 => bits |= 1 << i,
                _ => unknown.push(name.to_owned()),
            }
        }
        core.logging.debug = on != FALSE;
        core.logging.categories = bits;
        if unknown.is_empty() {
            Ok(Status::Ok)
        } else {
            let names: Vec<&str> = declared.iter().map(|c| c.name).collect();
            instance.log(
                core.logging,
                Status::Warning,
                &format!(
                    "fmi2SetDebugLogging: unknown log categories {unknown:?} ignored; declared are {names:?}"
                ),
            );
            Ok(Status::Warning)
        }
    })
}

pub fn setup_experiment<M: Model>(
    c: Component,
    tol_defined: Boolean,
    tol: Real,
    start: Real,
    stop_defined: Boolean,
    stop: Real,
) -> Status {
    guard::<M>(c, &f::SETUP_EXPERIMENT, |_, core| {
        // FMI 2.0 says the tolerance is ignored unless defined; a defined one must be
        // a number the FMU could use.
        if tol_defined != FALSE && !(tol.is_finite() && tol >= 0.0) {
            return Err(Error::error(format!(
                "tolerance = {tol} must be a finite number not below zero"
            )));
        }
        if !start.is_finite() {
            return Err(Error::error(format!(
                "startTime = {start} is not a finite number"
            )));
        }
        let stop = (stop_defined != FALSE).then_some(stop);
        if let Some(stop) = stop {
            if !stop.is_finite() || stop < start {
                return Err(Error::error(format!(
                    "stopTime = {stop} must be a finite number not before startTime = {start}"
                )));
            }
        }
        core.snap.model.setup_experiment(start, stop)?;
        core.snap.time = start;
        core.snap.stop_time = stop;
        Ok(Status::Ok)
    })
}

pub fn enter_initialization_mode<M: Model>(c: Component) -> Status {
    guard::<M>(c, &f::ENTER_INITIALIZATION_MODE, |_, core| {
        core.snap.state = State::InitializationMode;
        Ok(Status::Ok)
    })
}

/// Logs the warnings a model raised and returns the call's status.
fn warnings<M: Model>(
    instance: &Instance<M>,
    core: &Core<M>,
    function: &Function,
    log: Log,
) -> Status {
    if log.warnings.is_empty() {
        return Status::Ok;
    }
    for w in &log.warnings {
        instance.log(
            core.logging,
            Status::Warning,
            &format!("{}: {w}", function.name),
        );
    }
    Status::Warning
}

pub fn exit_initialization_mode<M: Model>(c: Component) -> Status {
    guard::<M>(c, &f::EXIT_INITIALIZATION_MODE, |instance, core| {
        let mut log = Log::default();
        core.snap.model.exit_initialization(&mut log)?;
        core.snap.state = State::StepComplete;
        Ok(warnings(instance, core, &f::EXIT_INITIALIZATION_MODE, log))
    })
}

pub fn terminate<M: Model>(c: Component) -> Status {
    guard::<M>(c, &f::TERMINATE, |_, core| {
        core.snap.state = State::Terminated;
        Ok(Status::Ok)
    })
}

pub fn reset<M: Model>(c: Component) -> Status {
    guard::<M>(c, &f::RESET, |_, core| {
        core.snap = Snapshot::fresh();
        Ok(Status::Ok)
    })
}

/// # Safety
/// `vr` and `value` must point at `n` elements.
pub unsafe fn get_real<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *mut Real,
) -> Status {
    guard::<M>(c, &f::GET_REAL, |_, core| {
        // SAFETY: the host promises n elements in each array.
        let (vrs, out) = unsafe { (array(vr, n, "vr")?, array_mut(value, n, "value")?) };
        get_values::<M, f64, Real>(core, vrs, out, |x| x)
    })
}

/// # Safety
/// `vr` and `value` must point at `n` elements.
pub unsafe fn get_integer<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *mut Integer,
) -> Status {
    guard::<M>(c, &f::GET_INTEGER, |_, core| {
        // SAFETY: the host promises n elements in each array.
        let (vrs, out) = unsafe { (array(vr, n, "vr")?, array_mut(value, n, "value")?) };
        get_values::<M, i32, Integer>(core, vrs, out, |x| x)
    })
}

/// # Safety
/// `vr` and `value` must point at `n` elements.
pub unsafe fn get_boolean<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *mut Boolean,
) -> Status {
    guard::<M>(c, &f::GET_BOOLEAN, |_, core| {
        // SAFETY: the host promises n elements in each array.
        let (vrs, out) = unsafe { (array(vr, n, "vr")?, array_mut(value, n, "value")?) };
        get_values::<M, bool, Boolean>(core, vrs, out, Boolean::from)
    })
}

/// # Safety
/// `vr` and `value` must point at `n` elements. The strings stay valid until the
/// next call on this instance.
pub unsafe fn get_string<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *mut FmiString,
) -> Status {
    guard::<M>(c, &f::GET_STRING, |_, core| {
        // SAFETY: the host promises n elements in each array.
        let (vrs, out) = unsafe { (array(vr, n, "vr")?, array_mut(value, n, "value")?) };
        let mut texts = vec![String::new(); n];
        get_values::<M, String, String>(core, vrs, &mut texts, |s| s)?;
        core.strings = texts
            .into_iter()
            .map(|t| CString::new(t.replace('\0', " ")).expect("NULs replaced"))
            .collect();
        for (slot, s) in out.iter_mut().zip(&core.strings) {
            *slot = s.as_ptr();
        }
        Ok(Status::Ok)
    })
}

/// # Safety
/// `vr` and `value` must point at `n` elements.
pub unsafe fn set_real<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const Real,
) -> Status {
    guard::<M>(c, &f::SET_REAL, |_, core| {
        // SAFETY: the host promises n elements in each array.
        let (vrs, values) = unsafe { (array(vr, n, "vr")?, array(value, n, "value")?) };
        set_values::<M, f64>(core, vrs, |i| values[i])
    })
}

/// # Safety
/// `vr` and `value` must point at `n` elements.
pub unsafe fn set_integer<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const Integer,
) -> Status {
    guard::<M>(c, &f::SET_INTEGER, |_, core| {
        // SAFETY: the host promises n elements in each array.
        let (vrs, values) = unsafe { (array(vr, n, "vr")?, array(value, n, "value")?) };
        set_values::<M, i32>(core, vrs, |i| values[i])
    })
}

/// # Safety
/// `vr` and `value` must point at `n` elements.
pub unsafe fn set_boolean<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const Boolean,
) -> Status {
    guard::<M>(c, &f::SET_BOOLEAN, |_, core| {
        // SAFETY: the host promises n elements in each array.
        let (vrs, values) = unsafe { (array(vr, n, "vr")?, array(value, n, "value")?) };
        set_values::<M, bool>(core, vrs, |i| values[i] != FALSE)
    })
}

/// # Safety
/// `vr` and `value` must point at `n` elements, each value a C string.
pub unsafe fn set_string<M: Model>(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const FmiString,
) -> Status {
    guard::<M>(c, &f::SET_STRING, |_, core| {
        // SAFETY: the host promises n elements in each array.
        let (vrs, ptrs) = unsafe { (array(vr, n, "vr")?, array(value, n, "value")?) };
        let mut texts = Vec::with_capacity(n);
        for &p in ptrs {
            // SAFETY: each entry is a C string or NULL.
            texts.push(unsafe { string(p, "value[i]") }?.to_owned());
        }
        set_values::<M, String>(core, vrs, |i| texts[i].clone())
    })
}

pub fn do_step<M: Model>(c: Component, point: Real, step: Real, _no_set_prior: Boolean) -> Status {
    guard::<M>(c, &f::DO_STEP, |instance, core| {
        if !(step.is_finite() && step > 0.0) {
            return Err(Error::error(format!(
                "communicationStepSize = {} must be greater than zero",
                Number(step)
            )));
        }
        let now = core.snap.time;
        let tolerance = 1e-9 * now.abs().max(1.0);
        if !point.is_finite() || (point - now).abs() > tolerance {
            return Err(Error::error(format!(
                "currentCommunicationPoint = {} does not continue from the last communication point {}",
                Number(point),
                Number(now)
            )));
        }
        let end = now + step;
        if let Some(stop) = core.snap.stop_time {
            if end > stop + 1e-9 * stop.abs().max(1.0) {
                return Err(Error::error(format!(
                    "a step to t = {} s would pass the stop time {} s",
                    Number(end),
                    Number(stop)
                )));
            }
        }
        let mut log = Log::default();
        core.snap.model.do_step(now, step, &mut log)?;
        core.snap.time = end;
        Ok(warnings(instance, core, &f::DO_STEP, log))
    })
}

/// The header of a serialised FMU state: what it is, and which build wrote it.
#[derive(Serialize, Deserialize)]
struct SerializedState<S> {
    magic: [u8; 8],
    guid: String,
    snapshot: S,
}

const STATE_MAGIC: [u8; 8] = *b"FMI2STv1";

fn require_states<M: Model>(serialize: bool) -> Result<(), Error> {
    let caps = M::info().header.capabilities;
    if !caps.can_get_and_set_fmu_state || (serialize && !caps.can_serialize_fmu_state) {
        return Err(Error::error(
            "not supported: this FMU's model description declares no FMU-state support",
        ));
    }
    Ok(())
}

/// A live FMU state of model `M`, or an error saying what `s` is instead.
fn live_state<'a, M: Model>(s: FmuState, what: &str) -> Result<&'a mut Snapshot<M>, Error> {
    match handles::kind_of::<M>(s as usize) {
        // SAFETY: live state addresses come from Box<Snapshot<M>>::into_raw and are
        // unregistered before that box is freed. FMI forbids overlapping calls that
        // share a state, so the exclusive borrow is not aliased.
        Some(Kind::State { .. }) => Ok(unsafe { &mut *s.cast::<Snapshot<M>>() }),
        Some(Kind::Instance) => Err(Error::error(format!(
            "`{what}` is an instance, not an FMU state (mixed-up pointers?); nothing was done"
        ))),
        None if s.is_null() => Err(Error::error(format!("`{what}` is NULL"))),
        None => Err(Error::error(format!(
            "`{what}` is not a live state of this FMU (freed, or never created)"
        ))),
    }
}

/// Registers a new state owned by `owner`.
fn new_state<M: Model>(owner: Component, snapshot: Snapshot<M>) -> FmuState {
    let ptr = Box::into_raw(Box::new(snapshot)).cast::<c_void>();
    handles::register::<M>(
        ptr as usize,
        Kind::State {
            owner: owner as usize,
        },
    );
    ptr
}

/// # Safety
/// `state` must be NULL or point at one fmi2FMUstate.
pub unsafe fn get_fmu_state<M: Model>(c: Component, state: *mut FmuState) -> Status {
    guard::<M>(c, &f::GET_FMU_STATE, |_, core| {
        require_states::<M>(false)?;
        if state.is_null() {
            return Err(Error::error("`FMUstate` is NULL"));
        }
        // SAFETY: non-NULL, and the host passes a place for one pointer.
        let slot = unsafe { &mut *state };
        match handles::kind_of::<M>(*slot as usize) {
            // Overwrite a state handed out before, as FMI 2.0 allows.
            Some(Kind::State { .. }) => *live_state::<M>(*slot, "*FMUstate")? = core.snap.clone(),
            Some(Kind::Instance) => {
                return Err(Error::error(
                    "`*FMUstate` is an instance, not an FMU state or NULL (mixed-up pointers?); nothing was done",
                ));
            }
            // NULL, or an uninitialised variable: a new state either way.
            None => *slot = new_state(c, core.snap.clone()),
        }
        Ok(Status::Ok)
    })
}

pub fn set_fmu_state<M: Model>(c: Component, state: FmuState) -> Status {
    guard::<M>(c, &f::SET_FMU_STATE, |_, core| {
        require_states::<M>(false)?;
        core.snap = live_state::<M>(state, "FMUstate")?.clone();
        core.snap.model.state_restored();
        Ok(Status::Ok)
    })
}

/// # Safety
/// `state` must be NULL or point at one fmi2FMUstate.
pub unsafe fn free_fmu_state<M: Model>(c: Component, state: *mut FmuState) -> Status {
    guard::<M>(c, &f::FREE_FMU_STATE, |_, _| {
        if state.is_null() {
            return Err(Error::error("`FMUstate` is NULL"));
        }
        // SAFETY: non-NULL pointer to one fmi2FMUstate.
        let slot = unsafe { &mut *state };
        if slot.is_null() {
            return Ok(Status::Ok);
        }
        // live_state says what *slot is when it is no live state.
        live_state::<M>(*slot, "*FMUstate")?;
        let unregistered = handles::kind_of::<M>(*slot as usize)
            .is_some_and(|kind| handles::unregister::<M>(*slot as usize, kind));
        if !unregistered {
            return Err(Error::error("`*FMUstate` is not a live state of this FMU"));
        }
        // SAFETY: it was a live state from Box::into_raw, now unregistered, so it is
        // freed exactly once, here.
        drop(unsafe { Box::from_raw((*slot).cast::<Snapshot<M>>()) });
        *slot = std::ptr::null_mut();
        Ok(Status::Ok)
    })
}

fn serialize<M: Model>(snapshot: &Snapshot<M>) -> Result<Vec<u8>, Error> {
    let state = SerializedState {
        magic: STATE_MAGIC,
        guid: M::info().guid().to_owned(),
        snapshot,
    };
    postcard::to_stdvec(&state)
        .map_err(|e| Error::error(format!("cannot serialize the FMU state: {e}")))
}

/// # Safety
/// `size` must be NULL or point at one size_t.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Component,
    state: FmuState,
    size: *mut usize,
) -> Status {
    guard::<M>(c, &f::SERIALIZED_FMU_STATE_SIZE, |_, _| {
        require_states::<M>(true)?;
        let bytes = serialize(live_state::<M>(state, "FMUstate")?)?;
        if size.is_null() {
            return Err(Error::error("`size` is NULL"));
        }
        // SAFETY: non-NULL pointer to one size_t.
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
    guard::<M>(c, &f::SERIALIZE_FMU_STATE, |_, _| {
        require_states::<M>(true)?;
        let bytes = serialize(live_state::<M>(state, "FMUstate")?)?;
        if size < bytes.len() {
            return Err(Error::error(format!(
                "the buffer has {size} bytes but the state needs {}",
                bytes.len()
            )));
        }
        // SAFETY: the host promises `size` >= bytes.len() writable bytes.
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
    guard::<M>(c, &f::DE_SERIALIZE_FMU_STATE, |_, _| {
        require_states::<M>(true)?;
        // SAFETY: the host promises `size` bytes.
        let bytes = unsafe { array(bytes.cast::<u8>(), size, "serializedState") }?;
        if state.is_null() {
            return Err(Error::error("`FMUstate` is NULL"));
        }
        let parsed: SerializedState<Snapshot<M>> = postcard::from_bytes(bytes).map_err(|e| {
            Error::error(format!(
                "the serialized state is not one this FMU wrote ({e})"
            ))
        })?;
        if parsed.magic != STATE_MAGIC {
            return Err(Error::error(
                "the serialized state is not one this FMU wrote (bad header)",
            ));
        }
        let guid = M::info().guid();
        if parsed.guid != guid {
            return Err(Error::error(format!(
                "the serialized state comes from FMU {} but this is {guid}",
                parsed.guid
            )));
        }
        let ptr = new_state(c, parsed.snapshot);
        // SAFETY: non-NULL pointer to one fmi2FMUstate.
        unsafe { *state = ptr };
        Ok(Status::Ok)
    })
}

/// A function whose capability the layer declares absent: log why, return fmi2Error.
pub fn unsupported<M: Model>(c: Component, function: &Function, why: &'static str) -> Status {
    guard::<M>(c, function, |_, _| {
        Err(Error::error(format!("not supported: {why}")))
    })
}

/// fmi2GetStatus and its typed siblings. A synchronous slave has only the last
/// successful time and the terminated flag to tell; anything else is Discard.
pub fn status_query<M: Model>(
    c: Component,
    function: &Function,
    kind: StatusKind,
    write: impl FnOnce(&Core<M>) -> Option<()>,
) -> Status {
    guard::<M>(c, function, |_, core| {
        write(core).map(|()| Status::Ok).ok_or_else(|| {
            Error::discard(format!(
                "status kind {kind} is not available from this synchronous FMU"
            ))
        })
    })
}
