//! The services' settings, as `docs/ipc.md` states them. A peer that creates a
//! service creates it with these; an opener asks only for what it needs.

use core::time::Duration;

/// The lock-step services (protocol 1).
pub mod lockstep {
    use super::Duration;

    /// Room for one plant, a few controllers and restarts whose stale ports are
    /// not yet cleaned; the real-time services have the same.
    pub const MAX_NODES: usize = 16;
    /// Requests and responses a subscriber keeps.
    pub const BUFFER: usize = 4;
    /// How long the plant keeps spinning after its last request before it sleeps
    /// on its wake-up events. Controllers that have been quiet longer notify it.
    pub const IDLE_SPIN: Duration = Duration::from_millis(20);
}

/// The real-time services (protocol 2).
pub mod realtime {
    /// Nodes, and publishers or subscribers, per service.
    pub const MAX_NODES: usize = super::lockstep::MAX_NODES;
    /// How many commands a plant keeps per leg between two latches.
    pub const COMMAND_BUFFER: usize = 8;
    /// The most states a subscriber may keep (a runner keeps 2; a recorder more).
    pub const STATE_BUFFER: usize = 256;
}

/// The telemetry service and its wake-up event.
pub mod telemetry {
    use super::Duration;

    /// Room for a reader that stalls 80 ms while an unpaced FMU publishes at
    /// 25 kHz, and a history that covers the first 80 ms of a run for a reader
    /// that joins late.
    pub const SUBSCRIBER_BUFFER: usize = 2048;
    pub const MAX_SUBSCRIBERS: usize = 8;
    pub const MAX_PUBLISHERS: usize = 4;
    pub const MAX_NODES: usize = 16;
    /// Publishers (and their nodes) the shared wake-up event has room for.
    pub const WAKE_PORTS: usize = 128;
    /// The wake-up event's id: samples were published.
    pub const WAKE_SAMPLES: usize = 1;
    /// The wake-up event's id: a publisher started, so a new leg may have appeared.
    pub const WAKE_ANNOUNCED: usize = 2;
    /// A publisher notifies [`WAKE_SAMPLES`] at most this often.
    pub const WAKE_INTERVAL: Duration = Duration::from_micros(50);
}
