//! One FMU instance: the state machine of FMI 2.0 co-simulation, the logger, and the
//! guard every exported function runs inside.

use std::collections::HashSet;
use std::ffi::{CStr, CString};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Mutex, MutexGuard, PoisonError};

use serde::{Deserialize, Serialize};

use super::ffi::{Component, ComponentEnvironment, Logger, Status};
use super::model::Model;

/// The states of FMI 2.0 §4.2.4 that a synchronous co-simulation slave can be in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
}

impl State {
    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

/// A set of states in which a call is allowed.
#[derive(Clone, Copy)]
pub struct Mask(u8);

impl Mask {
    pub const fn of(states: &[State]) -> Self {
        let mut bits = 0;
        let mut i = 0;
        while i < states.len() {
            bits |= states[i].bit();
            i += 1;
        }
        Self(bits)
    }
    fn allows(self, state: State) -> bool {
        self.0 & state.bit() != 0
    }
}

use State::{
    Error as Err_, InitializationMode as Init, Instantiated as Inst, StepComplete as Step,
    Terminated as Term,
};

/// The allowed states per function (FMI 2.0 Table 4.2.4, co-simulation).
pub mod masks {
    use super::*;
    pub const ANY: Mask = Mask::of(&[Inst, Init, Step, Term, Err_]);
    pub const INSTANTIATED: Mask = Mask::of(&[Inst]);
    pub const EXIT_INIT: Mask = Mask::of(&[Init]);
    pub const TERMINATE: Mask = Mask::of(&[Step]);
    pub const GET: Mask = Mask::of(&[Init, Step, Term, Err_]);
    pub const SET: Mask = Mask::of(&[Inst, Init, Step]);
    pub const DIRECTIONAL: Mask = Mask::of(&[Init, Step, Term, Err_]);
    pub const INPUT_DERIVATIVES: Mask = Mask::of(&[Inst, Init, Step]);
    pub const OUTPUT_DERIVATIVES: Mask = Mask::of(&[Step, Term, Err_]);
    pub const DO_STEP: Mask = Mask::of(&[Step]);
    /// fmi2CancelStep is allowed only while a step is pending, which never happens here.
    pub const CANCEL_STEP: Mask = Mask::of(&[]);
    pub const STATUS: Mask = Mask::of(&[Step, Term]);
}

/// Which messages reach the host's logger.
#[derive(Clone, Copy, Debug)]
pub struct Logging {
    /// fmi2SetDebugLogging's loggingOn.
    pub debug: bool,
    /// One bit per declared category, in declaration order.
    pub categories: u64,
}

/// The part of an instance that fmi2GetFMUstate saves and fmi2SetFMUstate restores.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub struct Snapshot<M: Model> {
    pub state: State,
    pub model: M,
    /// The current communication point.
    pub time: f64,
    pub stop_time: Option<f64>,
}

pub struct Core<M: Model> {
    pub snap: Snapshot<M>,
    pub logging: Logging,
    /// Keeps the strings handed out by fmi2GetString alive until the next call.
    pub strings: Vec<CString>,
}

pub struct Instance<M: Model> {
    pub name: CString,
    logger: Logger,
    environment: ComponentEnvironment,
    core: Mutex<Core<M>>,
}

// The environment pointer is the host's; FMI lets the host call an instance from any
// thread as long as calls do not overlap, and the mutex enforces even that.
unsafe impl<M: Model> Send for Instance<M> {}
unsafe impl<M: Model> Sync for Instance<M> {}

/// Addresses of live instances and FMU states, so a stale or foreign pointer is an
/// error instead of undefined behaviour.
static LIVE: Mutex<Option<HashSet<usize>>> = Mutex::new(None);

pub fn register(ptr: usize) {
    LIVE.lock()
        .unwrap_or_else(PoisonError::into_inner)
        .get_or_insert_with(HashSet::new)
        .insert(ptr);
}

/// Forgets `ptr`; true when it was live.
pub fn unregister(ptr: usize) -> bool {
    LIVE.lock()
        .unwrap_or_else(PoisonError::into_inner)
        .as_mut()
        .is_some_and(|s| s.remove(&ptr))
}

pub fn is_live(ptr: usize) -> bool {
    LIVE.lock()
        .unwrap_or_else(PoisonError::into_inner)
        .as_ref()
        .is_some_and(|s| s.contains(&ptr))
}

/// Makes a message safe for a host that hands it to printf as the format string, as
/// fmpy's logging proxy, FMI Library and libcosim all do: every '%' is doubled, and
/// no variadic arguments are passed, so such a host prints the text as written.
pub fn printf_safe(message: &str) -> CString {
    let text = message.replace('%', "%%").replace('\0', " ");
    CString::new(text).expect("NUL bytes were replaced")
}

/// Log category of a message by its status: where the layer files it.
pub fn category_for(status: Status) -> &'static str {
    match status {
        Status::Ok | Status::Pending => "logCalls",
        Status::Warning | Status::Discard => "logStatusWarning",
        Status::Error | Status::Fatal => "logStatusError",
    }
}

impl<M: Model> Instance<M> {
    pub fn new(
        name: CString,
        logger: Logger,
        environment: ComponentEnvironment,
        debug: bool,
    ) -> Self {
        Self {
            name,
            logger,
            environment,
            core: Mutex::new(Core {
                snap: Snapshot {
                    state: State::Instantiated,
                    model: M::new(),
                    time: 0.0,
                    stop_time: None,
                },
                logging: Logging {
                    debug,
                    categories: u64::MAX,
                },
                strings: Vec::new(),
            }),
        }
    }

    /// The core, even after a panic poisoned the lock (the guard then marks the error state).
    pub fn core(&self) -> MutexGuard<'_, Core<M>> {
        self.core.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Sends one message to the host. Errors and warnings always go out; `logCalls`
    /// traffic only while debug logging is on for that category.
    pub fn log(&self, logging: Logging, status: Status, message: &str) {
        let category = category_for(status);
        if status == Status::Ok {
            let index = M::info()
                .log_categories
                .iter()
                .position(|(c, _)| *c == category);
            let enabled = index.is_some_and(|i| logging.categories & (1 << i) != 0);
            if !(logging.debug && enabled) {
                return;
            }
        }
        // SAFETY: logger and environment are the host's, from fmi2Instantiate.
        unsafe {
            log_raw(
                self.logger,
                self.environment,
                &self.name,
                status,
                category,
                message,
            )
        };
    }
}

/// Calls a host logger with a printf-safe message and no variadic arguments.
///
/// # Safety
/// `logger` must be the host's logger and `env` the environment it expects.
pub unsafe fn log_raw(
    logger: Logger,
    env: ComponentEnvironment,
    name: &CStr,
    status: Status,
    category: &str,
    message: &str,
) {
    let category = printf_safe(category);
    let message = printf_safe(message);
    // SAFETY: the host gave us this logger for exactly these arguments; every string
    // is NUL-terminated and outlives the call.
    unsafe {
        logger(
            env,
            name.as_ptr(),
            status,
            category.as_ptr(),
            message.as_ptr(),
        )
    };
}

/// What a guarded call's body returns: a status, or a message that makes it fmi2Error.
pub type CallResult = Result<Status, String>;

/// Runs `body` for a live instance `c` in an allowed state, turning every failure —
/// a NULL or dead pointer, an illegal call sequence, an error, a panic — into a
/// logged status. An error moves the instance to the error state.
pub fn guard<M: Model>(
    c: Component,
    function: &'static str,
    mask: Mask,
    body: impl FnOnce(&Instance<M>, &mut Core<M>) -> CallResult,
) -> Status {
    if c.is_null() {
        eprintln!("quadleg FMU: {function} called with a NULL instance");
        return Status::Error;
    }
    if !is_live(c as usize) {
        eprintln!(
            "quadleg FMU: {function} called with an instance pointer that is not live (freed, or never instantiated)"
        );
        return Status::Error;
    }
    // SAFETY: the registry holds only pointers from Box::into_raw of an Instance<M>
    // that has not been freed.
    let instance = unsafe { &*(c as *const Instance<M>) };
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let mut core = instance.core();
        let state = core.snap.state;
        if !mask.allows(state) {
            return Err(format!(
                "illegal call sequence: {function} is not allowed in the {state:?} state"
            ));
        }
        let logging = core.logging;
        instance.log(logging, Status::Ok, function);
        body(instance, &mut core)
    }));
    let mut core = instance.core();
    let logging = core.logging;
    match outcome {
        Ok(Ok(status)) => status,
        Ok(Err(message)) => {
            core.snap.state = State::Error;
            drop(core);
            instance.log(logging, Status::Error, &format!("{function}: {message}"));
            Status::Error
        }
        Err(panic) => {
            core.snap.state = State::Error;
            drop(core);
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            instance.log(
                logging,
                Status::Error,
                &format!("{function}: internal error ({what}); the instance is in the error state until fmi2Reset"),
            );
            Status::Error
        }
    }
}
