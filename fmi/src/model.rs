//! The one interface between the generic layer and a model.
//!
//! A model is plain Rust: data and equations. It declares its variables once in its
//! [`ModelInfo`], steps, and reports failures as typed [`Error`]s. It never sees a C
//! pointer, a status code or the state machine.

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::info::ModelInfo;
use crate::status::{Log, Result};

pub trait Model: Clone + Serialize + DeserializeOwned + Send + 'static {
    /// The description, built once and kept.
    fn info() -> &'static ModelInfo<Self>;

    /// A fresh instance; its values are the start values of the description.
    fn new() -> Self;

    /// Called with the host's times (fmi2SetupExperiment, fmi3EnterInitializationMode).
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result;

    /// Leaves initialization mode: check the parameters and build the run.
    fn exit_initialization(&mut self, log: &mut Log) -> Result;

    /// Advances from `time` by `step`. The layer has checked that `step` is finite
    /// and positive and that `time` continues from the last communication point; the
    /// model bounds its own work.
    fn do_step(&mut self, time: f64, step: f64, log: &mut Log) -> Result;

    /// Called after the host set one or more values.
    fn values_changed(&mut self) {}

    /// Called after setting an FMU state replaced the model with a saved copy: state that
    /// lives outside the process (a remote plant) must be brought back in line.
    fn state_restored(&mut self) {}
}

pub use crate::status::Error as ModelError;
