//! The plant's side of the shared-memory contract: the lock-step server
//! ([`server`]) and the real-time driver ([`realtime`]), which the
//! `quadleg-plant` process runs. Both build on `quadleg-ipc` (ports, node,
//! scheduling) and `quadleg-leg` (the science); nothing that only talks to a
//! plant links this crate.

pub mod error;
pub mod realtime;
pub mod server;

pub use error::PlantError;
