//! One FMU instance: its state machine, its logger, and the guard every exported
//! function runs inside.

use std::ffi::{CStr, CString};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Mutex, MutexGuard, PoisonError};

use serde::{Deserialize, Serialize};

use crate::ffi::{Component, ComponentEnvironment, Logger, Status};
use crate::functions::Function;
use crate::handles::{self, Kind};
use crate::info::LogCategory;
use crate::model::Model;
use crate::state::State;
use crate::status::{Error, Severity};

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

impl<M: Model> Snapshot<M> {
    pub fn fresh() -> Self {
        Self {
            state: State::Instantiated,
            model: M::new(),
            time: 0.0,
            stop_time: None,
        }
    }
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

// SAFETY: the environment pointer is the host's, passed back to its own logger only.
// FMI lets a host call an instance from any thread as long as calls do not overlap,
// and the mutex around the core enforces even that.
unsafe impl<M: Model> Send for Instance<M> {}
// SAFETY: as for Send; all mutable state is behind the mutex.
unsafe impl<M: Model> Sync for Instance<M> {}

/// Makes a message safe for a host that hands it to printf as the format string, as
/// fmpy's logging proxy, FMI Library and libcosim all do: every '%' is doubled, and
/// no variadic arguments are passed, so such a host prints the text as written.
pub fn printf_safe(message: &str) -> CString {
    let text = message.replace('%', "%%").replace('\0', " ");
    CString::new(text).expect("NUL bytes were replaced")
}

/// The category a message of `status` is filed under.
pub fn category_for(status: Status) -> LogCategory {
    match status {
        Status::Ok | Status::Pending => LogCategory::CALLS,
        Status::Warning | Status::Discard => LogCategory::WARNING,
        Status::Error | Status::Fatal => LogCategory::ERROR,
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
                snap: Snapshot::fresh(),
                logging: Logging {
                    debug,
                    categories: u64::MAX,
                },
                strings: Vec::new(),
            }),
        }
    }

    /// The core, even after a panic poisoned the lock (the guard then marks the state).
    pub fn core(&self) -> MutexGuard<'_, Core<M>> {
        self.core.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Sends one message to the host. Errors and warnings always go out; `logCalls`
    /// traffic only while debug logging is on for that category.
    pub fn log(&self, logging: Logging, status: Status, message: &str) {
        let category = category_for(status);
        if status == Status::Ok {
            let index = M::info()
                .header
                .log_categories
                .iter()
                .position(|c| *c == category);
            let enabled = index.is_some_and(|i| i < 64 && logging.categories & (1 << i) != 0);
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
                category.name,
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

/// The instance behind a pointer the host passed, or why there is none.
pub enum Lookup<'a, M: Model> {
    Live(&'a Instance<M>),
    /// The pointer is an FMU state; its owner, when still live, hears about it.
    State(Option<&'a Instance<M>>),
    /// NULL, freed, or never handed out by this FMU.
    Dead,
}

/// Looks `c` up in the registry of live handles.
pub fn lookup<'a, M: Model>(c: Component) -> Lookup<'a, M> {
    match handles::kind_of::<M>(c as usize) {
        // SAFETY: live instance addresses come from Box::into_raw of an Instance<M>
        // in fmi2Instantiate and are unregistered before that box is freed.
        Some(Kind::Instance) => Lookup::Live(unsafe { &*(c as *const Instance<M>) }),
        Some(Kind::State { owner }) => Lookup::State(match handles::kind_of::<M>(owner) {
            // SAFETY: as above, for the owner's address.
            Some(Kind::Instance) => Some(unsafe { &*(owner as *const Instance<M>) }),
            _ => None,
        }),
        None => Lookup::Dead,
    }
}

/// Reports a call whose instance argument is no live instance: on the owner's
/// logger when the host passed one of its FMU states, on stderr otherwise.
pub fn report_bad_instance<M: Model>(c: Component, function: &str) {
    let who = M::info().header.model_identifier;
    match lookup::<M>(c) {
        Lookup::Live(_) => {}
        Lookup::State(owner) => {
            let message = format!(
                "{function}: the instance argument is an FMU state, not an instance (mixed-up pointers?); nothing was done"
            );
            match owner {
                Some(owner) => {
                    let logging = owner.core().logging;
                    owner.log(logging, Status::Error, &message);
                }
                None => eprintln!("{}: {message}", M::info().header.model_identifier),
            }
        }
        Lookup::Dead if c.is_null() => eprintln!("{who}: {function} called with a NULL instance"),
        Lookup::Dead => eprintln!(
            "{who}: {function} called with an instance pointer that is not live (freed, or never instantiated)"
        ),
    }
}

/// What a guarded call's body returns.
pub type CallResult = Result<Status, Error>;

/// Runs `body` for a live instance `c` in a state `function` allows, and turns every
/// outcome into the returned status in one place, as Reference-FMUs' `CALL` does:
/// - Ok and Warning pass;
/// - Discard is logged and returned, the state unchanged;
/// - Error moves the instance to the error state, Fatal to the fatal state;
/// - a panic is an Error too: the model is no longer trusted until fmi2Reset.
///
/// A pointer that is no live instance is an error that touches nothing.
pub fn guard<M: Model>(
    c: Component,
    function: &Function,
    body: impl FnOnce(&Instance<M>, &mut Core<M>) -> CallResult,
) -> Status {
    let Lookup::Live(instance) = lookup::<M>(c) else {
        report_bad_instance::<M>(c, function.name);
        return Status::Error;
    };
    let name = function.name;
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let mut core = instance.core();
        let state = core.snap.state;
        if !function.mask.allows(state) {
            return Err(Error::error(format!(
                "illegal call sequence: {name} is not allowed in the {state:?} state"
            )));
        }
        let logging = core.logging;
        instance.log(logging, Status::Ok, name);
        body(instance, &mut core)
    }));
    let mut core = instance.core();
    let logging = core.logging;
    let (status, message) = match outcome {
        Ok(Ok(status)) => return status,
        Ok(Err(e)) => (e.severity, e.message),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            (
                Severity::Error,
                format!(
                    "internal error ({what}); the instance is in the error state until fmi2Reset"
                ),
            )
        }
    };
    // States only escalate: an illegal call after fmi2Fatal leaves the instance fatal.
    match status {
        Severity::Discard => {}
        Severity::Error if core.snap.state != State::Fatal => core.snap.state = State::Error,
        Severity::Error => {}
        Severity::Fatal => core.snap.state = State::Fatal,
    }
    drop(core);
    instance.log(logging, status.status(), &format!("{name}: {message}"));
    status.status()
}
