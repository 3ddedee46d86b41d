//! Why the bridge could not start, or stopped: one variant per side it stands
//! between (zenoh, iceoryx2, a tap), so that its tests, and a supervisor reading
//! the exit, tell a bad zenoh config from a port in use or a lost subscription.

use quadleg_msgs::names::LegName;

#[derive(Debug, thiserror::Error)]
pub enum BridgeError {
    /// The zenoh configuration: a file it cannot use, or a default it refused.
    #[error("{0}")]
    Config(String),
    #[error("cannot open the zenoh session: {0}")]
    Session(String),
    /// A zenoh declaration or put for one leg.
    #[error("{what} for leg `{leg}`: {detail}")]
    Zenoh {
        leg: LegName,
        what: &'static str,
        detail: String,
    },
    /// iceoryx2: the node, the service list, the wake-up event, a leg's service.
    #[error(transparent)]
    Ipc(#[from] quadleg_ipc::SetupError),
    /// Receiving a leg's telemetry from iceoryx2 failed.
    #[error("telemetry of leg `{leg}`: {detail}")]
    Receive { leg: LegName, detail: String },
    #[error("signal {signal}: {detail}")]
    Signal { signal: i32, detail: String },
    /// A tap (the recording, the live view) could not start, or failed.
    #[error("{0}")]
    Tap(String),
    /// A tap's library refused to start it (a Foxglove channel).
    #[error(transparent)]
    TapSetup(#[from] crate::tap::TapError),
}
