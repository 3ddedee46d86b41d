//! The one interface between the generic FMI layer and a model.
//!
//! A model is plain Rust: it owns its parameters and state, answers for its
//! variables, and steps. It never sees a C pointer, a status code or the state
//! machine; errors are messages that the layer logs and turns into `fmi2Error`.

use serde::Serialize;
use serde::de::DeserializeOwned;

use super::description::{ModelInfo, Variable};

/// Why a model call failed, in words for the log.
pub type ModelResult<T = ()> = Result<T, String>;

pub trait Model: Clone + Serialize + DeserializeOwned + Send + 'static {
    /// The description: variables, units, types. Built once and kept.
    fn info() -> &'static ModelInfo;

    /// A fresh instance with every variable at its start value.
    fn new() -> Self;

    /// The time the experiment starts at; called from fmi2SetupExperiment.
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> ModelResult;

    /// Leaves initialization mode: check the parameters and build the run.
    fn exit_initialization(&mut self) -> ModelResult;

    /// Advances from `time` by `step`; `time` is the current communication point.
    fn do_step(&mut self, time: f64, step: f64) -> ModelResult;

    /// Called after fmi2SetFMUstate replaced the model with a saved copy: state that
    /// lives outside the process (a remote plant) must be brought back in line.
    fn state_restored(&mut self) {}

    /// Values are read only for variables of the matching type; the layer checks.
    fn get_real(&mut self, var: &Variable) -> ModelResult<f64>;
    fn get_integer(&mut self, var: &Variable) -> ModelResult<i32>;
    fn get_boolean(&mut self, var: &Variable) -> ModelResult<bool>;
    fn get_string(&mut self, var: &Variable) -> ModelResult<String>;

    /// Set calls arrive only where causality, variability and state allow them.
    fn set_real(&mut self, var: &Variable, value: f64) -> ModelResult;
    fn set_integer(&mut self, var: &Variable, value: i32) -> ModelResult;
    fn set_boolean(&mut self, var: &Variable, value: bool) -> ModelResult;
    fn set_string(&mut self, var: &Variable, value: &str) -> ModelResult;
}
