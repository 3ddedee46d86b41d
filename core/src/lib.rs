//! quadleg's science, as docs/model.md fixes it: the three controllers, the reference
//! path, the metrics, every parameter with its range, and [`ClosedLoop`], the one
//! control tick, behind a [`port::PlantPort`]. No I/O: the study, the FMU and the
//! real-time runner all build on it. The leg itself is `quadleg-plant`.

pub mod batch;
pub mod config;
pub mod control;
mod error;
pub mod fmu;
pub mod metrics;
pub mod path;
pub mod port;
pub mod sim;
pub mod telemetry;

pub use config::Config;
pub use control::{AnyController, Command, Controller, ControllerKind};
pub use error::Error;
pub use sim::{ClosedLoop, Sample};
