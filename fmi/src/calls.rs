//! What the calls of both standards do alike, written once: creating and freeing
//! an instance, debug logging, the experiment's times, a communication step, FMU
//! states and their serialization, and refusing what the FMU does not support.
//! Each layer unpacks its C arguments, calls these inside its guard, and spells
//! the outcome as its standard's status.

use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

use serde::{Deserialize, Serialize};

use crate::handles::{self, Kind};
use crate::info::LogCategory;
use crate::instance::{
    CallResult, Core, Handle, Host, Instance, Logging, Lookup, Snapshot, guard, lookup,
    report_bad_instance,
};
use crate::model::Model;
use crate::phase::{Function, Phase};
use crate::status::{Code, Error, Log, Result};
use crate::values::{array, array_mut, string};
use crate::variable::Number;

/// How a standard names the instantiation arguments and the token it checks.
pub struct Instantiation<'a> {
    /// `fmi2Instantiate`, `fmi3InstantiateCoSimulation`.
    pub function: &'a str,
    /// The argument that carries the token: `fmuGUID`, `instantiationToken`.
    pub token_argument: &'a str,
    /// What the messages call it: `GUID`, `instantiationToken`.
    pub token_name: &'a str,
    /// The tokens this build accepts, its own first: one per form of its
    /// description (FMI 2.0 has two, see `fmi2::Dialect`).
    pub expected: &'a [&'a str],
}

/// Creates and registers an instance, or logs why not through `host` and returns
/// NULL. `check` is the standard's own argument check, run once the instance has
/// a name and before the token is compared.
///
/// # Safety
/// `name` and `token` must be NULL or NUL-terminated strings.
pub unsafe fn instantiate<M: Model, H: Host>(
    how: &Instantiation,
    name: *const c_char,
    token: *const c_char,
    host: H,
    debug: bool,
    check: impl FnOnce() -> Result<(), String>,
) -> Handle {
    let who = M::info().header.model_identifier;
    let result = catch_unwind(AssertUnwindSafe(|| {
        let fail = |name: &CStr, message: String| {
            host.send(
                name,
                Code::Error,
                LogCategory::ERROR.name,
                &format!("{}: {message}", how.function),
            );
            std::ptr::null_mut()
        };
        // SAFETY: the host passes NULL or a NUL-terminated string.
        let name = match unsafe { string(name, "instanceName") } {
            Ok(n) if !n.is_empty() => CString::new(n).expect("came from a C string"),
            Ok(_) => return fail(c"?", "`instanceName` is empty".into()),
            Err(e) => return fail(c"?", e.message),
        };
        if let Err(message) = check() {
            return fail(&name, message);
        }
        // SAFETY: as above.
        match unsafe { string(token, how.token_argument) } {
            Ok(g) if how.expected.contains(&g) => {}
            Ok(g) => {
                return fail(
                    &name,
                    format!(
                        "{} {g} does not match this FMU's {}: the modelDescription.xml belongs to another build",
                        how.token_name, how.expected[0]
                    ),
                );
            }
            Err(e) => return fail(&name, e.message),
        }
        let ptr = Box::into_raw(Box::new(Instance::<M, H>::new(name, host, debug)));
        handles::register::<Instance<M, H>>(ptr as usize, Kind::Instance);
        ptr.cast()
    }));
    result.unwrap_or_else(|_| {
        eprintln!(
            "{who}: {}: internal error; no instance created",
            how.function
        );
        std::ptr::null_mut()
    })
}

/// Frees an instance and every FMU state it still owns. Anything that is not a live
/// instance is ignored with a message: freeing has no status to return.
pub fn free_instance<M: Model, H: Host>(c: Handle, function: &str) {
    if c.is_null() {
        return;
    }
    match lookup::<M, H>(c) {
        Lookup::Live(_) => {
            handles::unregister::<Instance<M, H>>(c as usize, Kind::Instance);
            let states = handles::unregister_states_of::<Instance<M, H>>(c as usize);
            let _ = catch_unwind(AssertUnwindSafe(|| {
                for s in states {
                    // SAFETY: registered states come from Box<Snapshot<M>>::into_raw and
                    // were just unregistered, so each is freed once, here.
                    drop(unsafe { Box::from_raw(s as *mut Snapshot<M>) });
                }
                // SAFETY: it was a live instance from Box::into_raw in instantiate, now
                // unregistered, so it is freed exactly once, here.
                drop(unsafe { Box::from_raw(c.cast::<Instance<M, H>>()) });
            }));
        }
        _ => report_bad_instance::<M, H>(c, &format!("{function} (ignored)")),
    }
}

/// The log categories `names` stand for, one bit each in declaration order, and
/// those the description does not declare.
///
/// # Safety
/// Each entry of `names` must be NULL or a NUL-terminated string.
pub unsafe fn categories<M: Model>(names: &[*const c_char]) -> Result<(u64, Vec<String>)> {
    let declared = &M::info().header.log_categories;
    let mut bits = 0;
    let mut unknown = Vec::new();
    for &p in names {
        // SAFETY: as the caller promises.
        let name = unsafe { string(p, "categories[i]") }?;
        match declared.iter().position(|c| c.name == name) {
            Some(i) if i < 64 => bits |= 1 << i,
            _ => unknown.push(name.to_owned()),
        }
    }
    Ok((bits, unknown))
}

/// Applies the logging a standard computed, warning about unknown categories.
pub fn set_logging<M: Model, H: Host>(
    instance: &Instance<M, H>,
    core: &mut Core<M>,
    function: &Function,
    logging: Logging,
    unknown: &[String],
) -> CallResult {
    core.logging = logging;
    if unknown.is_empty() {
        return Ok(Code::Ok);
    }
    let names: Vec<&str> = M::info()
        .header
        .log_categories
        .iter()
        .map(|c| c.name)
        .collect();
    instance.log(
        core.logging,
        Code::Warning,
        &format!(
            "{}: unknown log categories {unknown:?} ignored; declared are {names:?}",
            function.name
        ),
    );
    Ok(Code::Warning)
}

/// The experiment's tolerance and times, checked and handed to the model.
pub fn setup_experiment<M: Model>(
    core: &mut Core<M>,
    tolerance: Option<f64>,
    start: f64,
    stop: Option<f64>,
) -> Result<()> {
    // An undefined tolerance is ignored; a defined one must be a number the FMU
    // could use.
    if let Some(tol) = tolerance
        && !(tol.is_finite() && tol >= 0.0)
    {
        return Err(Error::error(format!(
            "tolerance = {tol} must be a finite number not below zero"
        )));
    }
    if !start.is_finite() {
        return Err(Error::error(format!(
            "startTime = {start} is not a finite number"
        )));
    }
    if let Some(stop) = stop
        && (!stop.is_finite() || stop < start)
    {
        return Err(Error::error(format!(
            "stopTime = {stop} must be a finite number not before startTime = {start}"
        )));
    }
    core.snap.model.setup_experiment(start, stop)?;
    core.snap.time = start;
    core.snap.stop_time = stop;
    Ok(())
}

/// Logs the warnings a model raised and returns the call's status.
pub fn warnings<M: Model, H: Host>(
    instance: &Instance<M, H>,
    core: &Core<M>,
    function: &Function,
    log: Log,
) -> Code {
    if log.warnings.is_empty() {
        return Code::Ok;
    }
    for w in &log.warnings {
        instance.log(
            core.logging,
            Code::Warning,
            &format!("{}: {w}", function.name),
        );
    }
    Code::Warning
}

/// Leaves initialization mode: the model builds its run.
pub fn exit_initialization<M: Model, H: Host>(
    instance: &Instance<M, H>,
    core: &mut Core<M>,
    function: &Function,
) -> CallResult {
    let mut log = Log::default();
    core.snap.model.exit_initialization(&mut log)?;
    core.snap.state = Phase::Stepping;
    Ok(warnings(instance, core, function, log))
}

/// One communication step from `point` by `step`: checked to be positive, to
/// continue from the last communication point and to stay within the stop time,
/// then the model's.
pub fn do_step<M: Model, H: Host>(
    instance: &Instance<M, H>,
    core: &mut Core<M>,
    function: &Function,
    point: f64,
    step: f64,
) -> CallResult {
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
    if let Some(stop) = core.snap.stop_time
        && end > stop + 1e-9 * stop.abs().max(1.0)
    {
        return Err(Error::error(format!(
            "a step to t = {} s would pass the stop time {} s",
            Number(end),
            Number(stop)
        )));
    }
    let mut log = Log::default();
    core.snap.model.do_step(now, step, &mut log)?;
    core.snap.time = end;
    Ok(warnings(instance, core, function, log))
}

/// A function whose capability the description declares absent: log why, fail.
pub fn unsupported<M: Model, H: Host>(c: Handle, function: &Function, why: &str) -> Code {
    guard::<M, H>(c, function, |_, _| {
        Err(Error::error(format!("not supported: {why}")))
    })
}

/// How a standard frames serialized FMU states: a magic header, and the token of
/// the build that wrote them.
pub struct StateFormat<'a> {
    pub magic: [u8; 8],
    pub token: &'a str,
    /// What the standard calls the argument: `FMUstate`, `FMUState`.
    pub argument: &'a str,
}

/// The header of a serialized FMU state: what it is, and which build wrote it.
#[derive(Serialize, Deserialize)]
struct SerializedState<S> {
    magic: [u8; 8],
    guid: String,
    snapshot: S,
}

fn require_states<M: Model>(serialize: bool) -> Result<()> {
    let caps = M::info().header.capabilities;
    if !caps.can_get_and_set_fmu_state || (serialize && !caps.can_serialize_fmu_state) {
        return Err(Error::error(
            "not supported: this FMU's model description declares no FMU-state support",
        ));
    }
    Ok(())
}

/// A live FMU state of this layer and model, or an error saying what `s` is instead.
fn live_state<'a, M: Model, H: Host>(s: Handle, what: &str) -> Result<&'a mut Snapshot<M>> {
    match handles::kind_of::<Instance<M, H>>(s as usize) {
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
fn new_state<M: Model, H: Host>(owner: Handle, snapshot: Snapshot<M>) -> Handle {
    let ptr = Box::into_raw(Box::new(snapshot)).cast();
    handles::register::<Instance<M, H>>(
        ptr as usize,
        Kind::State {
            owner: owner as usize,
        },
    );
    ptr
}

/// Saves the instance into `*slot`: a new state, or one handed out before.
///
/// # Safety
/// `slot` must be NULL or point at one FMU-state pointer.
unsafe fn save<M: Model, H: Host>(
    c: Handle,
    core: &Core<M>,
    slot: *mut Handle,
    arg: &str,
) -> CallResult {
    require_states::<M>(false)?;
    if slot.is_null() {
        return Err(Error::error(format!("`{arg}` is NULL")));
    }
    // SAFETY: non-NULL, and the host passes a place for one pointer.
    let slot = unsafe { &mut *slot };
    match handles::kind_of::<Instance<M, H>>(*slot as usize) {
        // Overwrite a state handed out before, as both standards allow.
        Some(Kind::State { .. }) => {
            *live_state::<M, H>(*slot, &format!("*{arg}"))? = core.snap.clone();
        }
        Some(Kind::Instance) => {
            return Err(Error::error(format!(
                "`*{arg}` is an instance, not an FMU state or NULL (mixed-up pointers?); nothing was done"
            )));
        }
        // NULL, or an uninitialised variable: a new state either way.
        None => *slot = new_state::<M, H>(c, core.snap.clone()),
    }
    Ok(Code::Ok)
}

/// Restores a saved state, lifecycle included.
fn restore<M: Model, H: Host>(core: &mut Core<M>, state: Handle, arg: &str) -> CallResult {
    require_states::<M>(false)?;
    core.snap = live_state::<M, H>(state, arg)?.clone();
    core.snap.model.state_restored();
    Ok(Code::Ok)
}

/// Frees `*slot` and sets it to NULL; NULL is freed already.
///
/// # Safety
/// `slot` must be NULL or point at one FMU-state pointer.
unsafe fn free<M: Model, H: Host>(slot: *mut Handle, arg: &str) -> CallResult {
    if slot.is_null() {
        return Err(Error::error(format!("`{arg}` is NULL")));
    }
    // SAFETY: non-NULL pointer to one FMU-state pointer.
    let slot = unsafe { &mut *slot };
    if slot.is_null() {
        return Ok(Code::Ok);
    }
    let what = format!("*{arg}");
    // live_state says what *slot is when it is no live state.
    live_state::<M, H>(*slot, &what)?;
    let unregistered = handles::kind_of::<Instance<M, H>>(*slot as usize)
        .is_some_and(|kind| handles::unregister::<Instance<M, H>>(*slot as usize, kind));
    if !unregistered {
        return Err(Error::error(format!(
            "`{what}` is not a live state of this FMU"
        )));
    }
    // SAFETY: it was a live state from Box::into_raw, now unregistered, so it is
    // freed exactly once, here.
    drop(unsafe { Box::from_raw((*slot).cast::<Snapshot<M>>()) });
    *slot = std::ptr::null_mut();
    Ok(Code::Ok)
}

/// The bytes of a live state, behind the format's header.
fn serialize<M: Model, H: Host>(format: &StateFormat, state: Handle) -> Result<Vec<u8>> {
    require_states::<M>(true)?;
    let snapshot = live_state::<M, H>(state, format.argument)?;
    let framed = SerializedState {
        magic: format.magic,
        guid: format.token.to_owned(),
        snapshot: &*snapshot,
    };
    postcard::to_stdvec(&framed)
        .map_err(|e| Error::error(format!("cannot serialize the FMU state: {e}")))
}

/// A new state owned by `c` from bytes this build of this layer wrote.
fn deserialize<M: Model, H: Host>(c: Handle, format: &StateFormat, bytes: &[u8]) -> Result<Handle> {
    let parsed: SerializedState<Snapshot<M>> = postcard::from_bytes(bytes).map_err(|e| {
        Error::error(format!(
            "the serialized state is not one this FMU wrote ({e})"
        ))
    })?;
    if parsed.magic != format.magic {
        return Err(Error::error(
            "the serialized state is not one this FMU wrote (bad header)",
        ));
    }
    if parsed.guid != format.token {
        return Err(Error::error(format!(
            "the serialized state comes from FMU {} but this is {}",
            parsed.guid, format.token
        )));
    }
    Ok(new_state::<M, H>(c, parsed.snapshot))
}

/// Writes how many bytes the state serializes to into `*size`.
///
/// # Safety
/// `size` must be NULL or point at one size_t.
unsafe fn size_of_state<M: Model, H: Host>(
    format: &StateFormat,
    state: Handle,
    size: *mut usize,
) -> CallResult {
    let bytes = serialize::<M, H>(format, state)?;
    if size.is_null() {
        return Err(Error::error("`size` is NULL"));
    }
    // SAFETY: non-NULL pointer to one size_t.
    unsafe { *size = bytes.len() };
    Ok(Code::Ok)
}

/// Serializes the state into the host's buffer of `size` bytes.
///
/// # Safety
/// `out` must point at `size` writable bytes.
unsafe fn serialize_state<M: Model, H: Host>(
    format: &StateFormat,
    state: Handle,
    out: *mut u8,
    size: usize,
) -> CallResult {
    let bytes = serialize::<M, H>(format, state)?;
    if size < bytes.len() {
        return Err(Error::error(format!(
            "the buffer has {size} bytes but the state needs {}",
            bytes.len()
        )));
    }
    // SAFETY: the caller promises `size` >= bytes.len() writable bytes.
    let out = unsafe { array_mut(out, bytes.len(), "serializedState") }?;
    out.copy_from_slice(&bytes);
    Ok(Code::Ok)
}

/// Deserializes `size` bytes into a new state of `c` and stores it in `*state`.
///
/// # Safety
/// `bytes` must point at `size` bytes; `state` must be NULL or point at one
/// FMU-state pointer.
unsafe fn deserialize_state<M: Model, H: Host>(
    c: Handle,
    format: &StateFormat,
    bytes: *const u8,
    size: usize,
    state: *mut Handle,
) -> CallResult {
    require_states::<M>(true)?;
    // SAFETY: the caller promises `size` bytes.
    let bytes = unsafe { array(bytes, size, "serializedState") }?;
    if state.is_null() {
        return Err(Error::error(format!("`{}` is NULL", format.argument)));
    }
    let ptr = deserialize::<M, H>(c, format, bytes)?;
    // SAFETY: non-NULL pointer to one FMU-state pointer.
    unsafe { *state = ptr };
    Ok(Code::Ok)
}

/// The FMU-state functions of both standards, each inside the guard: `function`
/// is the layer's row, `format` its spelling and serialized header.
pub mod state {
    use super::*;

    /// Saves the instance into `*slot`: a new state, or one handed out before.
    ///
    /// # Safety
    /// `slot` must be NULL or point at one FMU-state pointer.
    pub unsafe fn get<M: Model, H: Host>(
        c: Handle,
        function: &Function,
        format: &StateFormat,
        slot: *mut Handle,
    ) -> Code {
        // SAFETY: as the caller promises.
        guard::<M, H>(c, function, |_, core| unsafe {
            save::<M, H>(c, core, slot, format.argument)
        })
    }

    /// Restores a saved state, lifecycle included.
    pub fn set<M: Model, H: Host>(
        c: Handle,
        function: &Function,
        format: &StateFormat,
        state: Handle,
    ) -> Code {
        guard::<M, H>(c, function, |_, core| {
            restore::<M, H>(core, state, format.argument)
        })
    }

    /// Frees `*slot` and sets it to NULL; NULL is freed already.
    ///
    /// # Safety
    /// `slot` must be NULL or point at one FMU-state pointer.
    pub unsafe fn free<M: Model, H: Host>(
        c: Handle,
        function: &Function,
        format: &StateFormat,
        slot: *mut Handle,
    ) -> Code {
        // SAFETY: as the caller promises.
        guard::<M, H>(c, function, |_, _| unsafe {
            super::free::<M, H>(slot, format.argument)
        })
    }

    /// Writes the serialized size of `state` into `*size`.
    ///
    /// # Safety
    /// `size` must be NULL or point at one size_t.
    pub unsafe fn size<M: Model, H: Host>(
        c: Handle,
        function: &Function,
        format: &StateFormat,
        state: Handle,
        size: *mut usize,
    ) -> Code {
        // SAFETY: as the caller promises.
        guard::<M, H>(c, function, |_, _| unsafe {
            size_of_state::<M, H>(format, state, size)
        })
    }

    /// Serializes `state` into the host's buffer of `size` bytes.
    ///
    /// # Safety
    /// `out` must point at `size` writable bytes.
    pub unsafe fn serialize<M: Model, H: Host>(
        c: Handle,
        function: &Function,
        format: &StateFormat,
        state: Handle,
        out: *mut u8,
        size: usize,
    ) -> Code {
        // SAFETY: as the caller promises.
        guard::<M, H>(c, function, |_, _| unsafe {
            serialize_state::<M, H>(format, state, out, size)
        })
    }

    /// Deserializes `size` bytes into a new state of `c`, stored in `*state`.
    ///
    /// # Safety
    /// `bytes` must point at `size` bytes; `state` must be NULL or point at one
    /// FMU-state pointer.
    pub unsafe fn deserialize<M: Model, H: Host>(
        c: Handle,
        function: &Function,
        format: &StateFormat,
        bytes: *const u8,
        size: usize,
        state: *mut Handle,
    ) -> Code {
        // SAFETY: as the caller promises.
        guard::<M, H>(c, function, |_, _| unsafe {
            deserialize_state::<M, H>(c, format, bytes, size, state)
        })
    }
}

/// The six FMU-state functions of one standard, written once: each standard's
/// `api` module calls this with its C types and function table, beside its own
/// `state_format::<M>()` (the magic and token that mark its states). The calls
/// themselves are [`state`]'s, shared by both standards.
macro_rules! fmu_state_api {
    (
        instance: $instance:ty,
        state: $state:ty,
        byte: $byte:ty,
        status: $status:ty,
        host: $host:ty,
        c_state: $c_state:literal,
        get: $get:expr,
        set: $set:expr,
        free: $free:expr,
        size: $size:expr,
        serialize: $serialize:expr,
        deserialize: $deserialize:expr $(,)?
    ) => {
        /// # Safety
        #[doc = concat!("`state` must be NULL or point at one ", $c_state, ".")]
        pub unsafe fn get_fmu_state<M: Model>(c: $instance, state: *mut $state) -> $status {
            // SAFETY: as the caller promises.
            unsafe { $crate::calls::state::get::<M, $host>(c, &$get, &state_format::<M>(), state) }
                .into()
        }

        pub fn set_fmu_state<M: Model>(c: $instance, state: $state) -> $status {
            $crate::calls::state::set::<M, $host>(c, &$set, &state_format::<M>(), state).into()
        }

        /// # Safety
        #[doc = concat!("`state` must be NULL or point at one ", $c_state, ".")]
        pub unsafe fn free_fmu_state<M: Model>(c: $instance, state: *mut $state) -> $status {
            // SAFETY: as the caller promises.
            unsafe {
                $crate::calls::state::free::<M, $host>(c, &$free, &state_format::<M>(), state)
            }
            .into()
        }

        /// # Safety
        /// `size` must be NULL or point at one size_t.
        pub unsafe fn serialized_fmu_state_size<M: Model>(
            c: $instance,
            state: $state,
            size: *mut usize,
        ) -> $status {
            let format = state_format::<M>();
            // SAFETY: as the caller promises.
            unsafe { $crate::calls::state::size::<M, $host>(c, &$size, &format, state, size) }
                .into()
        }

        /// # Safety
        /// `out` must point at `size` writable bytes.
        pub unsafe fn serialize_fmu_state<M: Model>(
            c: $instance,
            state: $state,
            out: *mut $byte,
            size: usize,
        ) -> $status {
            let format = state_format::<M>();
            // SAFETY: as the caller promises.
            unsafe {
                $crate::calls::state::serialize::<M, $host>(
                    c,
                    &$serialize,
                    &format,
                    state,
                    out.cast(),
                    size,
                )
            }
            .into()
        }

        /// # Safety
        #[doc = concat!("`bytes` must point at `size` bytes; `state` at one ", $c_state, ".")]
        pub unsafe fn deserialize_fmu_state<M: Model>(
            c: $instance,
            bytes: *const $byte,
            size: usize,
            state: *mut $state,
        ) -> $status {
            let format = state_format::<M>();
            // SAFETY: as the caller promises.
            unsafe {
                $crate::calls::state::deserialize::<M, $host>(
                    c,
                    &$deserialize,
                    &format,
                    bytes.cast(),
                    size,
                    state,
                )
            }
            .into()
        }
    };
}
pub(crate) use fmu_state_api;
