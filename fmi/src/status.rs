//! Typed failures from a model, and how they escalate (Reference-FMUs' `CALL`).
//!
//! A model call returns `Ok` (perhaps having raised warnings through its
//! [`Log`](crate::Log)) or an [`Error`] that says how bad it is:
//! - **Discard**: the call did nothing; the instance stays where it was;
//! - **Error**: the instance moves to the error state, and a reset recovers it;
//! - **Fatal**: the instance moves to the fatal state; only freeing it remains.
//!
//! The layer turns the outcome into the returned status in one place, `guard`, as
//! a [`Code`] that each standard's layer spells as its own C enum.

use std::fmt;

/// What a call returns, before a layer turns it into its standard's status enum
/// (fmi2Status, fmi3Status: the same numbers).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Code {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

/// How bad a failure is; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    Discard,
    Error,
    Fatal,
}

impl Severity {
    pub fn code(self) -> Code {
        match self {
            Self::Discard => Code::Discard,
            Self::Error => Code::Error,
            Self::Fatal => Code::Fatal,
        }
    }
}

/// A failed call: its severity and a message for the host's log.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    pub severity: Severity,
    pub message: String,
}

impl Error {
    pub fn discard(message: impl Into<String>) -> Self {
        Self {
            severity: Severity::Discard,
            message: message.into(),
        }
    }

    #[allow(clippy::self_named_constructors)] // Error::error reads as the status it makes
    pub fn error(message: impl Into<String>) -> Self {
        Self {
            severity: Severity::Error,
            message: message.into(),
        }
    }

    pub fn fatal(message: impl Into<String>) -> Self {
        Self {
            severity: Severity::Fatal,
            message: message.into(),
        }
    }

    /// The same failure with `context` in front of its message.
    pub fn context(self, context: impl fmt::Display) -> Self {
        Self {
            message: format!("{context}: {}", self.message),
            ..self
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

/// A plain message is an error: the common case.
impl From<String> for Error {
    fn from(message: String) -> Self {
        Self::error(message)
    }
}

impl From<&str> for Error {
    fn from(message: &str) -> Self {
        Self::error(message)
    }
}

pub type Result<T = (), E = Error> = std::result::Result<T, E>;

/// Warnings a model raises during a call that still succeeds. Each is logged, and
/// the call returns a warning status.
#[derive(Debug, Default)]
pub struct Log {
    pub(crate) warnings: Vec<String>,
}

impl Log {
    pub fn warn(&mut self, message: impl Into<String>) {
        self.warnings.push(message.into());
    }

    /// The warnings raised so far.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
}
