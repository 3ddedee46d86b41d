//! What the plant's side can fail with: one enum for the lock-step server and
//! the real-time driver, so that the `quadleg-plant` binary, a hardware driver
//! built on them, and the tests can tell a bad setting from a leg that another
//! plant serves or a port that failed.

use quadleg_ipc::SetupError;
use quadleg_msgs::LegName;

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlantError {
    /// A real-time setting out of its range (the message names the flag).
    #[error("{0}")]
    Settings(String),
    /// The leg's parameters, or its initial state, are not a plant.
    #[error(transparent)]
    Leg(#[from] quadleg_leg::Error),
    /// iceoryx2 refused a node, a service or a port.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// Another process already serves the leg: two plants would answer it.
    #[error("leg `{leg}` is already served by another {what} ({service} has a {port})")]
    Busy {
        leg: LegName,
        /// "plant process" or "real-time plant".
        what: &'static str,
        service: String,
        port: &'static str,
    },
    /// A port failed while serving: a receive, a loan or a send.
    #[error("leg `{leg}`: {action}: {detail}")]
    Port {
        leg: LegName,
        action: &'static str,
        detail: String,
    },
    /// The dynamics diverged: the leg stops integrating and holds its state.
    #[error("the dynamics diverged in period {k}: {source}")]
    Diverged { k: u64, source: quadleg_leg::Error },
    /// `serve` was given no leg.
    #[error("no leg to serve")]
    NoLegs,
}

impl PlantError {
    /// A closure for `map_err` on a port of `leg`.
    pub fn port<E: core::fmt::Debug>(leg: &LegName, action: &'static str) -> impl Fn(E) -> Self {
        let leg = leg.clone();
        move |e| Self::Port {
            leg: leg.clone(),
            action,
            detail: format!("{e:?}"),
        }
    }
}
