//! The states of FMI 2.0 co-simulation (§4.2.4) and sets of them.

use serde::{Deserialize, Serialize};

/// Where an instance stands in the standard's state machine. A synchronous slave
/// never has a pending step, so `stepInProgress` and `stepFailed` do not occur.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    /// After fmi2Error: values may be read, and fmi2Reset starts over.
    Error,
    /// After fmi2Fatal: only fmi2FreeInstance is allowed.
    Fatal,
}

impl State {
    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

/// A set of states: those in which a function may be called.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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

    pub const fn allows(self, state: State) -> bool {
        self.0 & state.bit() != 0
    }
}
