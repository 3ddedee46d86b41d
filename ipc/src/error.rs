//! What a [`PlantLink`](super::client::PlantLink) call can fail with.
//!
//! The FMU that holds the link decides by the variant: no plant at all is a
//! set-up error for the user to fix, a timeout is a plant that stalled or died,
//! and a refusal carries the plant's status code (a protocol version it does not
//! speak, a bad request, a diverged leg).

use std::time::Duration;

use super::names::LegName;
use super::status;

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LinkError {
    /// Nobody created the leg's services: no plant process runs for it.
    #[error(
        "no plant serves leg `{leg}`: service {service} does not exist. Start one with `quadleg-plant --leg {leg}`"
    )]
    NoPlant { leg: LegName, service: String },
    /// iceoryx2 refused a node, a service or a port.
    #[error("{0}")]
    Setup(String),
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
