//! The FMI 2.0 functions, generic over the model. [`crate::export_fmi2!`] exposes
//! each under its C name; nothing here knows what the model computes. Each
//! function unpacks its C arguments and hands the work to [`crate::calls`] and
//! [`crate::values`], which the FMI 3.0 layer shares.

use super::Describe as _;
use std::ffi::{c_char, c_int};

use super::Host;
use super::ffi::*;
use super::functions::{self as f, Function};
use crate::calls::{self, Instantiation, StateFormat};
use crate::instance::{CallResult, Core, Logging, guard as layer_guard};
use crate::model::Model;
use crate::phase::Phase;
use crate::status::{Code, Error};
use crate::values::{self, Base, array, array_mut, hand_out_strings};
use crate::variable::Variable;

/// The shared guard, spelling its outcome as an fmi2Status.
fn guard<M: Model>(
    c: Component,
    function: &Function,
    body: impl FnOnce(&super::Instance<M>, &mut Core<M>) -> CallResult,
) -> Status {
    layer_guard::<M, Host>(c, function, body).into()
}

/// The variable behind `vr`, checked to hold a `T`.
fn find<M: Model, T: Base>(vr: ValueReference) -> Result<&'static Variable<M>, Error> {
    let var = M::info()
        .variable(vr)
        .ok_or_else(|| Error::error(format!("unknown value reference {vr}")))?;
    T::access(&var.value).ok_or_else(|| {
        Error::error(format!(
            "value reference {vr} is `{}`, a {} variable, not {}",
            var.name,
            var.value.base_type(),
            T::TYPE
        ))
    })?;
    Ok(var)
}

/// Reads each of `vrs` into `out`, converted for C.
fn get_values<M: Model, T: Base, C>(
    core: &mut Core<M>,
    vrs: &[ValueReference],
    out: &mut [C],
    to_c: impl Fn(T) -> C,
) -> CallResult {
    for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
        *slot = to_c(values::read(&mut core.snap.model, find::<M, T>(vr)?)?);
    }
    Ok(Code::Ok)
}

/// Sets each of `vrs` to `value(i)`, all or nothing.
fn set_values<M: Model, T: Base>(
    core: &mut Core<M>,
    vrs: &[ValueReference],
    value: impl Fn(usize) -> T + Clone,
) -> CallResult {
    let targets = vrs
        .iter()
        .enumerate()
        .map(move |(i, &vr)| Ok((find::<M, T>(vr)?, value(i))));
    values::write(core, &super::STANDARD, targets)?;
    Ok(Code::Ok)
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
    let how = Instantiation {
        function: f::INSTANTIATE.name,
        token_argument: "fmuGUID",
        token_name: "GUID",
        expected: &super::accepted_guids(M::info()),
    };
    let check = || {
        if fmu_type == FmuType::CoSimulation as FmuTypeArg {
            Ok(())
        } else {
            Err(format!(
                "fmuType {fmu_type} is not fmi2CoSimulation (1): this FMU supports co-simulation only"
            ))
        }
    };
    let host = Host::new(logger, callbacks.component_environment);
    // SAFETY: the host passes NULL or NUL-terminated strings.
    unsafe { calls::instantiate::<M, Host>(&how, name, guid, host, logging_on != FALSE, check) }
}

/// Frees an instance and every FMU state it still owns. Anything that is not a live
/// instance is ignored with a message: fmi2FreeInstance has no status to return.
pub fn free_instance<M: Model>(c: Component) {
    calls::free_instance::<M, Host>(c, f::FREE_INSTANCE.name);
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
        // SAFETY: the host promises n entries, each a C string.
        let (bits, unknown) =
            unsafe { calls::categories::<M>(array(categories, n, "categories")?) }?;
        // FMI 2.0: the call names the categories that are on from now on; none
        // names them all.
        let logging = Logging {
            debug: on != FALSE,
            categories: if n == 0 { u64::MAX } else { bits },
        };
        calls::set_logging(instance, core, &f::SET_DEBUG_LOGGING, logging, &unknown)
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
        // FMI 2.0 says the tolerance is ignored unless defined.
        let tolerance = (tol_defined != FALSE).then_some(tol);
        calls::setup_experiment(
            core,
            tolerance,
            start,
            (stop_defined != FALSE).then_some(stop),
        )?;
        Ok(Code::Ok)
    })
}

pub fn enter_initialization_mode<M: Model>(c: Component) -> Status {
    guard::<M>(c, &f::ENTER_INITIALIZATION_MODE, |_, core| {
        core.snap.state = Phase::InitializationMode;
        Ok(Code::Ok)
    })
}

pub fn exit_initialization_mode<M: Model>(c: Component) -> Status {
    guard::<M>(c, &f::EXIT_INITIALIZATION_MODE, |instance, core| {
        calls::exit_initialization(instance, core, &f::EXIT_INITIALIZATION_MODE)
    })
}

pub fn terminate<M: Model>(c: Component) -> Status {
    guard::<M>(c, &f::TERMINATE, |_, core| {
        core.snap.state = Phase::Terminated;
        Ok(Code::Ok)
    })
}

pub fn reset<M: Model>(c: Component) -> Status {
    guard::<M>(c, &f::RESET, |_, core| {
        core.snap = crate::instance::Snapshot::fresh();
        Ok(Code::Ok)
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
        hand_out_strings(core, texts, out);
        Ok(Code::Ok)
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
        // SAFETY: the host promises n elements in each array, each a C string.
        let (vrs, texts) = unsafe { (array(vr, n, "vr")?, values::strings(value, n, "value")?) };
        set_values::<M, String>(core, vrs, |i| texts[i].clone())
    })
}

pub fn do_step<M: Model>(c: Component, point: Real, step: Real, _no_set_prior: Boolean) -> Status {
    guard::<M>(c, &f::DO_STEP, |instance, core| {
        calls::do_step(instance, core, &f::DO_STEP, point, step)
    })
}

/// How FMI 2.0 states are serialized: behind this magic and the GUID.
fn state_format<M: Model>() -> StateFormat<'static> {
    StateFormat {
        magic: *b"FMI2STv1",
        token: M::info().guid(),
        argument: "FMUstate",
    }
}

calls::fmu_state_api! {
    instance: Component,
    state: FmuState,
    byte: Byte,
    status: Status,
    host: Host,
    c_state: "fmi2FMUstate",
    get: f::GET_FMU_STATE,
    set: f::SET_FMU_STATE,
    free: f::FREE_FMU_STATE,
    size: f::SERIALIZED_FMU_STATE_SIZE,
    serialize: f::SERIALIZE_FMU_STATE,
    deserialize: f::DE_SERIALIZE_FMU_STATE,
}

/// A function whose capability the layer declares absent: log why, return fmi2Error.
pub fn unsupported<M: Model>(c: Component, function: &Function, why: &'static str) -> Status {
    calls::unsupported::<M, Host>(c, function, why).into()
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
        write(core).map(|()| Code::Ok).ok_or_else(|| {
            Error::discard(format!(
                "status kind {kind} is not available from this synchronous FMU"
            ))
        })
    })
}
