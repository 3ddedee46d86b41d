//! The controller library's error type: every failure names what was wrong.

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A leg-model failure: an unreachable point, a bad parameter, divergence.
    #[error(transparent)]
    Model(#[from] quadleg_leg::Error),
    /// A configuration that cannot be run.
    #[error("{0}")]
    Config(String),
    /// A parameter outside its range: `name` is its key in the model's table
    /// (`control_period`, `smc.lambda`), so a scenario reader can give the full path.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    Parameter {
        name: String,
        value: String,
        reason: String,
    },
    /// A controller could not compute a torque.
    #[error("{controller} controller failed at t = {t} s: {reason}")]
    Control {
        controller: &'static str,
        t: f64,
        reason: String,
    },
    /// The plant in another process failed or did not answer.
    #[error("{0}")]
    Plant(String),
    /// An input (measurement) that is NaN or infinite.
    #[error("non-finite measurement `{name}` = {value} at t = {t} s")]
    NonFiniteInput { name: String, value: f64, t: f64 },
}
