//! What a peer of the plant links: the lock-step client ([`client::PlantLink`]),
//! the protocol-2 services ([`realtime::RealTimeServices`]), the telemetry
//! publisher and its tolerant opener ([`telemetry`]), the one iceoryx2
//! configuration every quadleg process joins with ([`node`]), and the operating
//! system's real-time tools ([`scheduling`]). The messages themselves are
//! `quadleg-msgs`; the plant's side (the lock-step server and the real-time
//! driver) is `quadleg-plant`, which builds on this crate.

pub mod client;
pub mod error;
pub mod node;
pub mod params;
pub mod realtime;
pub mod scheduling;
pub mod telemetry;

pub use client::{PlantLink, WaitPolicy};
pub use error::{LinkError, SetupError, TelemetryError};
