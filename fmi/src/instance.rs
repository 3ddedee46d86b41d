//! One FMU instance, whichever standard created it: its phase, its model, its
//! logging, and the guard every exported function runs inside.
//!
//! What differs between the standards is the host's logger (FMI 2.0 passes the
//! instance name and a variadic printf-style callback, FMI 3.0 neither) and what
//! the messages call things; a layer supplies both as its [`Host`].

use std::ffi::{CStr, CString, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Mutex, MutexGuard, PoisonError};

use serde::{Deserialize, Serialize};

use crate::handles::{self, Kind};
use crate::info::LogCategory;
use crate::model::Model;
use crate::phase::{Function, Phase, Standard};
use crate::status::{Code, Error, Severity};

/// A pointer to an instance or an FMU state, as a C host holds both.
pub type Handle = *mut c_void;

/// How a layer reaches the host's logger, and how its standard names things.
pub trait Host: Sized + Send + Sync + 'static {
    const STANDARD: &'static Standard;
    /// The least severe status logged whatever the debug-logging settings: FMI 2.0
    /// delivers warnings always, FMI 3.0 only errors (§2.3.1: other messages only
    /// for categories the host enabled).
    const ALWAYS_LOGGED: Code;

    /// Sends one message, already filtered, to the host's logger.
    fn send(&self, instance: &CStr, status: Code, category: &str, message: &str);
}

/// Which messages reach the host's logger.
#[derive(Clone, Copy, Debug)]
pub struct Logging {
    /// The host's debug-logging switch (`loggingOn`).
    pub debug: bool,
    /// One bit per declared category, in declaration order.
    pub categories: u64,
}

/// The part of an instance that getting an FMU state saves and setting it restores.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub struct Snapshot<M: Model> {
    pub state: Phase,
    pub model: M,
    /// The current communication point.
    pub time: f64,
    pub stop_time: Option<f64>,
}

impl<M: Model> Snapshot<M> {
    pub fn fresh() -> Self {
        Self {
            state: Phase::Instantiated,
            model: M::new(),
            time: 0.0,
            stop_time: None,
        }
    }
}

pub struct Core<M: Model> {
    pub snap: Snapshot<M>,
    pub logging: Logging,
    /// Keeps the strings handed out by a string getter alive until the next call.
    pub strings: Vec<CString>,
}

pub struct Instance<M: Model, H: Host> {
    pub name: CString,
    host: H,
    core: Mutex<Core<M>>,
}

/// The category a message of `status` is filed under.
pub fn category_for(status: Code) -> LogCategory {
    match status {
        Code::Ok => LogCategory::CALLS,
        Code::Warning | Code::Discard => LogCategory::WARNING,
        Code::Error | Code::Fatal => LogCategory::ERROR,
    }
}

impl<M: Model, H: Host> Instance<M, H> {
    pub fn new(name: CString, host: H, debug: bool) -> Self {
        Self {
            name,
            host,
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

    /// Sends one message to the host. Errors always go out, and so do warnings
    /// where the standard says so; everything else only while debug logging is on
    /// for its category.
    pub fn log(&self, logging: Logging, status: Code, message: &str) {
        let category = category_for(status);
        if status < H::ALWAYS_LOGGED {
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
        self.host.send(&self.name, status, category.name, message);
    }
}

/// The instance behind a pointer the host passed, or why there is none.
pub enum Lookup<'a, M: Model, H: Host> {
    Live(&'a Instance<M, H>),
    /// The pointer is an FMU state; its owner, when still live, hears about it.
    State(Option<&'a Instance<M, H>>),
    /// NULL, freed, or never handed out by this layer of this FMU.
    Dead,
}

/// Looks `c` up in the registry of live handles of this layer and model.
pub fn lookup<'a, M: Model, H: Host>(c: Handle) -> Lookup<'a, M, H> {
    match handles::kind_of::<Instance<M, H>>(c as usize) {
        // SAFETY: live instance addresses come from Box::into_raw of an
        // Instance<M, H> at instantiation and are unregistered before that box is
        // freed.
        Some(Kind::Instance) => Lookup::Live(unsafe { &*(c as *const Instance<M, H>) }),
        Some(Kind::State { owner }) => {
            Lookup::State(match handles::kind_of::<Instance<M, H>>(owner) {
                // SAFETY: as above, for the owner's address.
                Some(Kind::Instance) => Some(unsafe { &*(owner as *const Instance<M, H>) }),
                _ => None,
            })
        }
        None => Lookup::Dead,
    }
}

/// Reports a call whose instance argument is no live instance: on the owner's
/// logger when the host passed one of its FMU states, on stderr otherwise.
pub fn report_bad_instance<M: Model, H: Host>(c: Handle, function: &str) {
    let who = M::info().header.model_identifier;
    match lookup::<M, H>(c) {
        Lookup::Live(_) => {}
        Lookup::State(owner) => {
            let message = format!(
                "{function}: the instance argument is an FMU state, not an instance (mixed-up pointers?); nothing was done"
            );
            match owner {
                Some(owner) => {
                    let logging = owner.core().logging;
                    owner.log(logging, Code::Error, &message);
                }
                None => eprintln!("{who}: {message}"),
            }
        }
        Lookup::Dead if c.is_null() => eprintln!("{who}: {function} called with a NULL instance"),
        Lookup::Dead if handles::is_live(c as usize) => eprintln!(
            "{who}: {function} called with a handle of another FMI version or model in this library, not one of its instances (mixed-up pointers?); nothing was done"
        ),
        Lookup::Dead => eprintln!(
            "{who}: {function} called with an instance pointer that is not live (freed, or never instantiated)"
        ),
    }
}

/// What a guarded call's body returns.
pub type CallResult = Result<Code, Error>;

/// Runs `body` for a live instance `c` in a phase `function` allows, and turns every
/// outcome into the returned status in one place, as Reference-FMUs' `CALL` does:
/// - Ok and Warning pass;
/// - Discard is logged and returned, the phase unchanged;
/// - Error moves the instance to the error phase, Fatal to the fatal phase;
/// - a panic is an Error too: the model is no longer trusted until a reset.
///
/// A pointer that is no live instance is an error that touches nothing.
pub fn guard<M: Model, H: Host>(
    c: Handle,
    function: &Function,
    body: impl FnOnce(&Instance<M, H>, &mut Core<M>) -> CallResult,
) -> Code {
    let Lookup::Live(instance) = lookup::<M, H>(c) else {
        report_bad_instance::<M, H>(c, function.name);
        return Code::Error;
    };
    let name = function.name;
    let standard = H::STANDARD;
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let mut core = instance.core();
        let state = core.snap.state;
        if !function.mask.allows(state) {
            return Err(Error::error(format!(
                "illegal call sequence: {name} is not allowed in the {} state",
                standard.phase(state)
            )));
        }
        let logging = core.logging;
        instance.log(logging, Code::Ok, name);
        body(instance, &mut core)
    }));
    let mut core = instance.core();
    let logging = core.logging;
    let (severity, message) = match outcome {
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
                    "internal error ({what}); the instance is in the error state until {}Reset",
                    standard.prefix
                ),
            )
        }
    };
    // Phases only escalate: an illegal call after a fatal error leaves it fatal.
    match severity {
        Severity::Discard => {}
        Severity::Error if core.snap.state != Phase::Fatal => core.snap.state = Phase::Error,
        Severity::Error => {}
        Severity::Fatal => core.snap.state = Phase::Fatal,
    }
    drop(core);
    instance.log(logging, severity.code(), &format!("{name}: {message}"));
    severity.code()
}
