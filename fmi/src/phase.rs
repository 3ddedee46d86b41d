//! Where an instance stands, in words both standards share, and the tables that
//! say which function each phase allows.
//!
//! FMI 2.0 and FMI 3.0 co-simulation walk the same path for a synchronous slave
//! without events: instantiated, initialization mode, stepping, terminated, and
//! the two failure states. Each layer names the phases as its standard does (FMI
//! 2.0's stepComplete is FMI 3.0's Step Mode) through its [`Standard`], and
//! writes its own [`Function`] table of masks.

use serde::{Deserialize, Serialize};

/// An instance's phase. The variant order is part of the serialized FMU state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    /// Initialized and advancing by steps: FMI 2.0 stepComplete, FMI 3.0 Step Mode.
    Stepping,
    Terminated,
    /// After an error: values may be read, a saved state restored, and a reset
    /// starts over.
    Error,
    /// After a fatal error: only freeing the instance is allowed.
    Fatal,
}

impl Phase {
    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

/// Every phase but Fatal: after a fatal error only the instance can be freed.
pub const ALIVE: &[Phase] = &[
    Phase::Instantiated,
    Phase::InitializationMode,
    Phase::Stepping,
    Phase::Terminated,
    Phase::Error,
];

/// What a layer's standard calls things, for its messages.
#[derive(Debug)]
pub struct Standard {
    /// The C functions' prefix: `fmi2`, `fmi3`.
    pub prefix: &'static str,
    /// The name of each [`Phase`], in declaration order.
    pub phases: [&'static str; 6],
}

impl Standard {
    pub fn phase(&self, phase: Phase) -> &'static str {
        self.phases[phase as usize]
    }
}

/// A set of phases: those in which a function may be called.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mask(u8);

impl Mask {
    pub const fn of(phases: &[Phase]) -> Self {
        let mut bits = 0;
        let mut i = 0;
        while i < phases.len() {
            bits |= phases[i].bit();
            i += 1;
        }
        Self(bits)
    }

    pub const fn allows(self, phase: Phase) -> bool {
        self.0 & phase.bit() != 0
    }
}

/// An FMI function: its C name beside the phases that allow it, as
/// Reference-FMUs' `BEGIN_FUNCTION` keeps them together.
#[derive(Clone, Copy, Debug)]
pub struct Function {
    pub name: &'static str,
    pub mask: Mask,
}

impl Function {
    pub const fn new(name: &'static str, phases: &[Phase]) -> Self {
        Self {
            name,
            mask: Mask::of(phases),
        }
    }
}
