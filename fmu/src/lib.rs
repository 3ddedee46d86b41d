//! quadleg's controllers, path, metrics and study, and the FMI 2.0 FMU around them.
//!
//! Everything follows `MODEL.md`. The leg itself lives in the `quadleg-plant` crate.

pub mod config;
pub mod control;
mod error;
pub mod metrics;
pub mod model;
pub mod path;
pub mod port;
pub mod sim;

pub use config::Config;
pub use control::{AnyController, Command, Controller, ControllerKind};
pub use error::Error;
pub use sim::{ClosedLoop, Sample};
pub mod study;
