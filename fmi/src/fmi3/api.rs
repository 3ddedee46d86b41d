//! The FMI 3.0 functions, generic over the model. [`crate::export_fmi3!`] exposes
//! each under its C name; nothing here knows what the model computes. Each
//! function unpacks its C arguments and hands the work to [`crate::calls`] and
//! [`crate::values`], which the FMI 2.0 layer shares.

use std::ffi::c_char;

use super::ffi::*;
use super::functions::{self as f, Function};
use super::{Host, STANDARD, TIME, group};
use crate::calls::{self, Instantiation, StateFormat};
use crate::info::{LogCategory, ModelInfo};
use crate::instance::{CallResult, Core, Host as _, Logging, Snapshot, guard as layer_guard};
use crate::model::Model;
use crate::phase::Phase;
use crate::status::{Code, Error, Result};
use crate::values::{self, Base, array, array_mut, check_item, hand_out_strings};
use crate::variable::{Value, Variable};

/// The shared guard, spelling its outcome as an fmi3Status.
fn guard<M: Model>(
    c: Instance,
    function: &Function,
    body: impl FnOnce(&super::Instance<M>, &mut Core<M>) -> CallResult,
) -> Status {
    layer_guard::<M, Host>(c, function, body).into()
}

/// Why a function answers fmi3Error: the capability the description declares absent.
pub mod why {
    pub const MODEL_EXCHANGE: &str =
        "the FMU has no <ModelExchange> interface: it supports Co-Simulation only";
    pub const SCHEDULED_EXECUTION: &str =
        "the FMU has no <ScheduledExecution> interface: it supports Co-Simulation only";
    pub const EVENT_MODE: &str = "hasEventMode is false: the FMU has no Event Mode (no clocks, no events), so it goes from Initialization Mode straight to Step Mode";
    pub const DEPENDENCIES: &str = "providesPerElementDependencies is false: the dependencies are those of <ModelStructure> in modelDescription.xml";
    pub const DIRECTIONAL: &str = "providesDirectionalDerivatives is false";
    pub const ADJOINT: &str = "providesAdjointDerivatives is false";
    pub const CONFIGURATION: &str =
        "the FMU has no structural parameters, so there is nothing to configure";
    pub const CLOCKS: &str = "the FMU has no clocks";
    pub const OUTPUT_DERIVATIVES: &str = "maxOutputDerivativeOrder is 0";
}

/// An FMI 3.0 value type that reaches some of the model's variables.
pub trait Kind {
    /// The type's name in the functions and the description: `Float64`.
    const NAME: &'static str;
    /// What the C functions move.
    type C: Copy;
    /// What the model's variables hold.
    type Base: Base;
    /// Whether this type's functions read and write a variable with this value.
    fn reaches<M>(value: &Value<M>) -> bool;
    fn to_c(x: Self::Base) -> Self::C;
    fn from_c<M: Model>(x: Self::C, var: &Variable<M>) -> Result<Self::Base>;
    /// The value of `time`, for the one type that reaches it.
    fn time(_t: f64) -> Option<Self::C> {
        None
    }
}

pub struct Float64Kind;
pub struct Int32Kind;
pub struct Int64Kind;
pub struct BooleanKind;

impl Kind for Float64Kind {
    const NAME: &'static str = "Float64";
    type C = Float64;
    type Base = f64;
    fn reaches<M>(value: &Value<M>) -> bool {
        matches!(value, Value::Real(..))
    }
    fn to_c(x: f64) -> f64 {
        x
    }
    fn from_c<M: Model>(x: f64, _: &Variable<M>) -> Result<f64> {
        Ok(x)
    }
    fn time(t: f64) -> Option<f64> {
        Some(t)
    }
}

impl Kind for Int32Kind {
    const NAME: &'static str = "Int32";
    type C = Int32;
    type Base = i32;
    fn reaches<M>(value: &Value<M>) -> bool {
        matches!(value, Value::Integer(..))
    }
    fn to_c(x: i32) -> i32 {
        x
    }
    fn from_c<M: Model>(x: i32, _: &Variable<M>) -> Result<i32> {
        Ok(x)
    }
}

/// Enumerations, which FMI 3.0 reads and writes as Int64.
impl Kind for Int64Kind {
    const NAME: &'static str = "Int64";
    type C = Int64;
    type Base = i32;
    fn reaches<M>(value: &Value<M>) -> bool {
        matches!(value, Value::Enumeration(..))
    }
    fn to_c(x: i32) -> i64 {
        i64::from(x)
    }
    fn from_c<M: Model>(x: i64, var: &Variable<M>) -> Result<i32> {
        match (i32::try_from(x), &var.value) {
            (Ok(x), _) => Ok(x),
            // Too big for any item: say so as for any other non-item.
            (Err(_), Value::Enumeration(t, _)) => check_item(var, t, x).map(|()| 0),
            (Err(_), _) => Err(Error::error(format!(
                "`{}` = {x} is out of range",
                var.name
            ))),
        }
    }
}

impl Kind for BooleanKind {
    const NAME: &'static str = "Boolean";
    type C = Boolean;
    type Base = bool;
    fn reaches<M>(value: &Value<M>) -> bool {
        matches!(value, Value::Boolean(_))
    }
    fn to_c(x: bool) -> Boolean {
        Boolean::from(x)
    }
    fn from_c<M: Model>(x: Boolean, _: &Variable<M>) -> Result<bool> {
        Ok(x != FALSE)
    }
}

fn reaches_string<M>(value: &Value<M>) -> bool {
    matches!(value, Value::String(_))
}

/// How a variable of this value is read and written in FMI 3.0, for messages.
fn type_of<M>(value: &Value<M>) -> &'static str {
    match value {
        Value::Real(..) => "a Float64",
        Value::Integer(..) => "an Int32",
        Value::Enumeration(..) => "an Enumeration",
        Value::Boolean(_) => "a Boolean",
        Value::String(_) => "a String",
    }
}

/// Checks each of `vrs` against the variables that type `ty` reaches, and
/// returns how many values they hold. `time` is a Float64 that may be read only.
fn count<M: Model>(
    vrs: &[ValueReference],
    ty: &str,
    reaches: impl Fn(&Value<M>) -> bool,
    reading: bool,
) -> Result<usize> {
    let info = M::info();
    let mut n = 0;
    for &vr in vrs {
        if vr == TIME {
            if ty != "Float64" {
                return Err(Error::error(format!(
                    "value reference {vr} is `time`, a Float64 variable, not {ty}"
                )));
            }
            if !reading {
                return Err(Error::error(format!(
                    "value reference {vr} is `time`, the independent variable: only fmi3DoStep advances it"
                )));
            }
            n += 1;
            continue;
        }
        let g =
            group(info, vr).ok_or_else(|| Error::error(format!("unknown value reference {vr}")))?;
        let value = &info.variables[g.first].value;
        if !reaches(value) {
            let hint = if matches!(value, Value::Enumeration(..)) {
                "; enumerations are read and written with fmi3GetInt64 and fmi3SetInt64"
            } else {
                ""
            };
            return Err(Error::error(format!(
                "value reference {vr} is `{}`, {} variable, not {ty}{hint}",
                g.name(info),
                type_of(value)
            )));
        }
        n += g.len;
    }
    Ok(n)
}

/// Checks that `n_values`, the length the host passed, is what `vrs` hold.
fn check_n_values(n: usize, n_values: usize, vrs: &[ValueReference]) -> Result<()> {
    if n == n_values {
        return Ok(());
    }
    Err(Error::error(format!(
        "nValues = {n_values}, but the {} value references hold {n} values (an array counts each element)",
        vrs.len()
    )))
}

/// The table position of each value behind `vrs`, in order: an array's elements
/// one after another, and None for `time`. `vrs` must have passed [`count`].
fn positions<'a, M>(
    info: &'a ModelInfo<M>,
    vrs: &'a [ValueReference],
) -> impl Iterator<Item = Option<usize>> + Clone + 'a {
    vrs.iter().flat_map(move |&vr| {
        let (first, len, time) = match group(info, vr) {
            Some(g) if vr != TIME => (g.first, g.len, false),
            _ => (0, 1, true),
        };
        (first..first + len).map(move |i| (!time).then_some(i))
    })
}

/// The variable at a position: `time` is refused by [`count`] before any write.
fn at<M>(info: &'static ModelInfo<M>, position: Option<usize>) -> Result<&'static Variable<M>> {
    position
        .map(|i| &info.variables[i])
        .ok_or_else(|| Error::error("`time` cannot be set"))
}

/// # Safety
/// `vr` must point at `nvr` value references and `out` at `n_values` values.
pub unsafe fn get<M: Model, K: Kind>(
    c: Instance,
    function: &Function,
    vr: *const ValueReference,
    nvr: usize,
    out: *mut K::C,
    n_values: usize,
) -> Status {
    guard::<M>(c, function, |_, core| {
        // SAFETY: the host promises nvr value references.
        let vrs = unsafe { array(vr, nvr, "valueReferences") }?;
        check_n_values(count::<M>(vrs, K::NAME, K::reaches, true)?, n_values, vrs)?;
        // SAFETY: the host promises n_values values.
        let out = unsafe { array_mut(out, n_values, "values") }?;
        let info = M::info();
        for (position, slot) in positions(info, vrs).zip(out.iter_mut()) {
            *slot = match position {
                Some(i) => K::to_c(values::read(&mut core.snap.model, &info.variables[i])?),
                None => K::time(core.snap.time).ok_or("`time` is a Float64")?,
            };
        }
        Ok(Code::Ok)
    })
}

/// # Safety
/// `vr` must point at `nvr` value references and `input` at `n_values` values.
pub unsafe fn set<M: Model, K: Kind>(
    c: Instance,
    function: &Function,
    vr: *const ValueReference,
    nvr: usize,
    input: *const K::C,
    n_values: usize,
) -> Status {
    guard::<M>(c, function, |_, core| {
        // SAFETY: the host promises nvr value references.
        let vrs = unsafe { array(vr, nvr, "valueReferences") }?;
        check_n_values(count::<M>(vrs, K::NAME, K::reaches, false)?, n_values, vrs)?;
        // SAFETY: the host promises n_values values.
        let input = unsafe { array(input, n_values, "values") }?;
        let info = M::info();
        let targets = positions(info, vrs).zip(input).map(|(position, &x)| {
            let var = at(info, position)?;
            Ok((var, K::from_c(x, var)?))
        });
        values::write(core, &STANDARD, targets)?;
        Ok(Code::Ok)
    })
}

/// # Safety
/// `vr` must point at `nvr` value references and `values` at `n_values` string
/// pointers, which stay valid until the next call on this instance.
pub unsafe fn get_string<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    out: *mut FmiString,
    n_values: usize,
) -> Status {
    guard::<M>(c, &f::GET_STRING, |_, core| {
        // SAFETY: the host promises nvr value references.
        let vrs = unsafe { array(vr, nvr, "valueReferences") }?;
        check_n_values(
            count::<M>(vrs, "String", reaches_string, true)?,
            n_values,
            vrs,
        )?;
        // SAFETY: the host promises n_values values.
        let out = unsafe { array_mut(out, n_values, "values") }?;
        let info = M::info();
        let texts = positions(info, vrs)
            .map(|p| values::read(&mut core.snap.model, at(info, p)?))
            .collect::<Result<Vec<String>>>()?;
        hand_out_strings(core, texts, out);
        Ok(Code::Ok)
    })
}

/// # Safety
/// `vr` must point at `nvr` value references and `values` at `n_values` C strings.
pub unsafe fn set_string<M: Model>(
    c: Instance,
    vr: *const ValueReference,
    nvr: usize,
    input: *const FmiString,
    n_values: usize,
) -> Status {
    guard::<M>(c, &f::SET_STRING, |_, core| {
        // SAFETY: the host promises nvr value references.
        let vrs = unsafe { array(vr, nvr, "valueReferences") }?;
        check_n_values(
            count::<M>(vrs, "String", reaches_string, false)?,
            n_values,
            vrs,
        )?;
        // SAFETY: the host promises n_values C strings.
        let texts = unsafe { values::strings(input, n_values, "values") }?;
        let info = M::info();
        let targets = positions(info, vrs)
            .zip(&texts)
            .map(|(position, text)| Ok((at(info, position)?, text.clone())));
        values::write(core, &STANDARD, targets)?;
        Ok(Code::Ok)
    })
}

/// A typed getter or setter of a type no variable of this FMU has (Float32, the
/// small and unsigned integers, Binary, Clock): every value reference is unknown
/// or of another type, and none is fine. `n_values` is None for the Clock
/// functions, which have no such argument.
///
/// # Safety
/// `vr` must point at `nvr` value references.
pub unsafe fn absent<M: Model>(
    c: Instance,
    function: &Function,
    ty: &str,
    vr: *const ValueReference,
    nvr: usize,
    n_values: Option<usize>,
) -> Status {
    guard::<M>(c, function, |_, _| {
        // SAFETY: the host promises nvr value references.
        let vrs = unsafe { array(vr, nvr, "valueReferences") }?;
        let n = count::<M>(vrs, ty, |_| false, function.name.starts_with("fmi3Get"))?;
        if let Some(n_values) = n_values {
            check_n_values(n, n_values, vrs)?;
        }
        Ok(Code::Ok)
    })
}

pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// # Safety
/// Arguments as FMI 3.0 defines them for fmi3InstantiateCoSimulation; any pointer
/// may be NULL.
#[allow(clippy::too_many_arguments)] // the standard's signature
pub unsafe fn instantiate_co_simulation<M: Model>(
    name: FmiString,
    token: FmiString,
    _resource_path: FmiString,
    _visible: Boolean,
    logging_on: Boolean,
    event_mode_used: Boolean,
    _early_return_allowed: Boolean,
    _required_intermediate_variables: *const ValueReference,
    n_required_intermediate_variables: usize,
    environment: InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
    _intermediate_update: Option<IntermediateUpdateCallback>,
) -> Instance {
    let how = Instantiation {
        function: f::INSTANTIATE_CO_SIMULATION.name,
        token_argument: "instantiationToken",
        token_name: "instantiationToken",
        expected: &[super::instantiation_token(M::info())],
    };
    let check = || {
        if event_mode_used != FALSE {
            return Err(format!("eventModeUsed is true, but {}", why::EVENT_MODE));
        }
        if n_required_intermediate_variables > 0 {
            return Err(format!(
                "requiredIntermediateVariables names {n_required_intermediate_variables} variables, but providesIntermediateUpdate is false: no variable can be reached during a step"
            ));
        }
        // earlyReturnAllowed needs no check: the FMU never returns early.
        Ok(())
    };
    let host = Host::new(log_message, environment);
    // SAFETY: the host passes NULL or NUL-terminated strings.
    unsafe { calls::instantiate::<M, Host>(&how, name, token, host, logging_on != FALSE, check) }
}

/// The instantiation functions of the interfaces the FMU does not have: NULL, and
/// the reason on the host's callback.
pub fn refuse_instantiation(
    function: &Function,
    why: &str,
    environment: InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
) -> Instance {
    Host::new(log_message, environment).send(
        c"?",
        Code::Error,
        LogCategory::ERROR.name,
        &format!("{}: {why}; no instance created", function.name),
    );
    std::ptr::null_mut()
}

/// Frees an instance and every FMU state it still owns; anything else is ignored
/// with a message.
pub fn free_instance<M: Model>(c: Instance) {
    calls::free_instance::<M, Host>(c, f::FREE_INSTANCE.name);
}

/// # Safety
/// `categories` must point at `n` strings when `n > 0`.
pub unsafe fn set_debug_logging<M: Model>(
    c: Instance,
    on: Boolean,
    n: usize,
    categories: *const FmiString,
) -> Status {
    guard::<M>(c, &f::SET_DEBUG_LOGGING, |instance, core| {
        // SAFETY: the host promises n entries, each a C string.
        let (bits, unknown) =
            unsafe { calls::categories::<M>(array(categories, n, "categories")?) }?;
        // FMI 3.0: the call switches the named categories (none: all) on or off,
        // and leaves the others as they were.
        let named = if n == 0 { u64::MAX } else { bits };
        let now = if core.logging.debug {
            core.logging.categories
        } else {
            0
        };
        let categories = if on != FALSE {
            now | named
        } else {
            now & !named
        };
        let logging = Logging {
            debug: categories != 0,
            categories,
        };
        calls::set_logging(instance, core, &f::SET_DEBUG_LOGGING, logging, &unknown)
    })
}

/// Enters initialization mode with the experiment's tolerance and times: what
/// FMI 2.0 splits into fmi2SetupExperiment and fmi2EnterInitializationMode.
pub fn enter_initialization_mode<M: Model>(
    c: Instance,
    tolerance_defined: Boolean,
    tolerance: Float64,
    start: Float64,
    stop_defined: Boolean,
    stop: Float64,
) -> Status {
    guard::<M>(c, &f::ENTER_INITIALIZATION_MODE, |_, core| {
        calls::setup_experiment(
            core,
            (tolerance_defined != FALSE).then_some(tolerance),
            start,
            (stop_defined != FALSE).then_some(stop),
        )?;
        core.snap.state = Phase::InitializationMode;
        Ok(Code::Ok)
    })
}

pub fn exit_initialization_mode<M: Model>(c: Instance) -> Status {
    guard::<M>(c, &f::EXIT_INITIALIZATION_MODE, |instance, core| {
        calls::exit_initialization(instance, core, &f::EXIT_INITIALIZATION_MODE)
    })
}

pub fn terminate<M: Model>(c: Instance) -> Status {
    guard::<M>(c, &f::TERMINATE, |_, core| {
        core.snap.state = Phase::Terminated;
        Ok(Code::Ok)
    })
}

pub fn reset<M: Model>(c: Instance) -> Status {
    guard::<M>(c, &f::RESET, |_, core| {
        core.snap = Snapshot::fresh();
        Ok(Code::Ok)
    })
}

/// One communication step. The FMU has no events and never returns early, so
/// `eventHandlingNeeded`, `terminateSimulation` and `earlyReturn` are false and
/// `lastSuccessfulTime` is the time reached (the old time when the step failed).
///
/// # Safety
/// The four output pointers must each be NULL or point at one value.
#[allow(clippy::too_many_arguments)] // the standard's signature
pub unsafe fn do_step<M: Model>(
    c: Instance,
    point: Float64,
    step: Float64,
    _no_set_prior: Boolean,
    event_handling_needed: *mut Boolean,
    terminate_simulation: *mut Boolean,
    early_return: *mut Boolean,
    last_successful_time: *mut Float64,
) -> Status {
    guard::<M>(c, &f::DO_STEP, |instance, core| {
        for (flag, what) in [
            (event_handling_needed, "eventHandlingNeeded"),
            (terminate_simulation, "terminateSimulation"),
            (early_return, "earlyReturn"),
        ] {
            if flag.is_null() {
                return Err(Error::error(format!("`{what}` is NULL")));
            }
        }
        if last_successful_time.is_null() {
            return Err(Error::error("`lastSuccessfulTime` is NULL"));
        }
        let outcome = calls::do_step(instance, core, &f::DO_STEP, point, step);
        // SAFETY: each pointer is non-NULL, and the host passes a place for one value.
        unsafe {
            *event_handling_needed = FALSE;
            *terminate_simulation = FALSE;
            *early_return = FALSE;
            *last_successful_time = core.snap.time;
        }
        outcome
    })
}

/// How FMI 3.0 states are serialized: behind this magic and the instantiation token.
fn state_format<M: Model>() -> StateFormat<'static> {
    StateFormat {
        magic: *b"FMI3STv1",
        token: super::instantiation_token(M::info()),
        argument: "FMUState",
    }
}

calls::fmu_state_api! {
    instance: Instance,
    state: FmuState,
    byte: Byte,
    status: Status,
    host: Host,
    c_state: "fmi3FMUState",
    get: f::GET_FMU_STATE,
    set: f::SET_FMU_STATE,
    free: f::FREE_FMU_STATE,
    size: f::SERIALIZED_FMU_STATE_SIZE,
    serialize: f::SERIALIZE_FMU_STATE,
    deserialize: f::DESERIALIZE_FMU_STATE,
}

/// A function whose capability the description declares absent: log why, return
/// fmi3Error.
pub fn unsupported<M: Model>(c: Instance, function: &Function, why: &str) -> Status {
    calls::unsupported::<M, Host>(c, function, why).into()
}
