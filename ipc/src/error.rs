//! What this crate's calls can fail with: [`SetupError`] when iceoryx2 refuses
//! a node, a service or a port; [`TelemetryError`] from the telemetry
//! publisher; [`LinkError`] from a [`PlantLink`](crate::client::PlantLink) call.
//!
//! The FMU that holds a link decides by the variant: no plant at all is a
//! set-up error for the user to fix, a timeout is a plant that stalled or died,
//! and a refusal carries the plant's status code (a protocol version it does not
//! speak, a bad request, a diverged leg).

use core::fmt::Debug;
use std::time::Duration;

use quadleg_msgs::names::LegName;
use quadleg_msgs::status;

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LinkError {
    /// Nobody created the leg's services: no plant process runs for it.
    #[error(
        "no plant serves leg `{leg}`: service {service} does not exist. Start one with `quadleg-plant --leg {leg}`"
    )]
    NoPlant { leg: LegName, service: String },
    /// iceoryx2 refused a node, a service or a port.
    #[error(transparent)]
    Setup(#[from] SetupError),
    #[error("cannot send to the plant of leg `{leg}`: {detail}")]
    Send { leg: LegName, detail: String },
    #[error("cannot receive from the plant of leg `{leg}`: {detail}")]
    Receive { leg: LegName, detail: String },
    /// The plant answered with a status other than OK ([`status`]).
    #[error(
        "the plant of leg `{leg}` refused request {seq} (kind {kind}): {}",
        status::name(*status)
    )]
    Refused {
        leg: LegName,
        seq: u64,
        kind: u32,
        status: u32,
    },
    /// No answer within the link's timeout.
    #[error(
        "no response from the plant of leg `{leg}` within {timeout:?} (request {seq}): is quadleg-plant still running?"
    )]
    Timeout {
        leg: LegName,
        timeout: Duration,
        seq: u64,
    },
}

/// iceoryx2 refused to make a node, open a service or create a port, or a name
/// is not one it takes. Shown as "`action` `name`: `detail`", for example
/// "cannot open quadleg/fl/telemetry: …".
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{action} {name}: {detail}")]
pub struct SetupError {
    /// What was tried: "cannot open", "cannot publish on", "invalid service name".
    pub action: &'static str,
    /// What it was tried on: a service name, or a leg.
    pub name: String,
    /// iceoryx2's own error.
    pub detail: String,
}

impl SetupError {
    pub fn new(action: &'static str, name: impl Into<String>, detail: impl Debug) -> Self {
        Self {
            action,
            name: name.into(),
            detail: format!("{detail:?}"),
        }
    }

    /// A closure for `map_err`.
    pub fn of<'a, E: Debug>(action: &'static str, name: &'a str) -> impl Fn(E) -> Self + 'a {
        move |e| Self::new(action, name, e)
    }
}

/// What the telemetry publisher can fail with. Telemetry never stops a
/// controller: its owner counts a failed publish and reports the first.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TelemetryError {
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// No shared-memory slot to write the sample in.
    #[error("telemetry loan failed: {0}")]
    Loan(String),
    #[error("telemetry send failed: {0}")]
    Send(String),
}
