//! The study of docs/model.md §7 on [`quadleg_core`]: scenarios, the parallel runner,
//! the claims, the report and the figures.

pub use quadleg_core::{
    AnyController, ClosedLoop, Command, Config, Controller, ControllerKind, Sample, batch, config,
    control, metrics, path, port, sim,
};

pub mod error;
pub mod map;
pub mod numbers;
pub mod output_dir;
pub mod study;

pub use error::Error;
