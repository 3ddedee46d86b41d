//! The leg controller as an FMI 2.0 and FMI 3.0 co-simulation FMU (one library
//! exports both): [`model::LegController`] on
//! the generic `quadleg-fmi` layer, over the science of `quadleg-core`. The
//! cdylib is what `cargo xtask fmu` ships; the rlib serves the tests.

pub use quadleg_core::{
    AnyController, ClosedLoop, Command, Config, Controller, ControllerKind, Error, Sample, config,
    control, metrics, path, port, sim,
};

pub mod model;
