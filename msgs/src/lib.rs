//! The shared-memory contract between a controller (the FMU or `quadleg-run`),
//! the leg's plant (the `quadleg-plant` process or a hardware driver in its place)
//! and every reader of telemetry: the messages, their versions, the service names
//! and the services' settings, each written once.
//!
//! Every message is `#[repr(C)]`, holds only fixed-size numbers, and carries a
//! stable iceoryx2 type name, so that C, C++ and Python peers can declare the same
//! layout (see `docs/ipc.md`). One type per file, declared with [`message!`],
//! which also gives its layout rows. With the `zero-copy` feature the messages
//! implement iceoryx2's `ZeroCopySend`; without it, a crate that only reads
//! telemetry (the study, the ROS 2 encoder) uses the same structs without
//! iceoryx2.
//!
//! A change a peer cannot live with (a layout, a setting an opener must match,
//! which side creates a service) bumps the message's version constant and its
//! type name's `.vN` together.

pub mod joint_command;
pub mod joint_state;
pub mod layout;
pub mod names;
pub mod plant_params;
pub mod plant_request;
pub mod plant_response;
pub mod settings;
pub mod telemetry;

pub use joint_command::{JointCommand, command_flags};
pub use joint_state::{JointState, state_status};
pub use layout::{Layout, Message};
pub use names::{LegName, Services};
pub use plant_params::PlantParams;
pub use plant_request::{PlantRequest, flags, kind};
pub use plant_response::{PlantResponse, status};
pub use telemetry::Telemetry;

/// The version of the lock-step messages ([`PlantRequest`], [`PlantResponse`]),
/// in their `version` field; Python peers know it as `PROTOCOL_VERSION`.
pub const LOCKSTEP_VERSION: u32 = 1;

/// The version of [`Telemetry`], in its `version` field (with `.v1` in its type
/// name).
pub const TELEMETRY_VERSION: u32 = 1;

/// The version of the real-time messages ([`JointState`], [`JointCommand`]): a
/// plant that keeps its own time. Version 1's lock-step stays as it is.
pub const REALTIME_VERSION: u32 = 2;

/// Every message's layout, in the order of `docs/ipc.md`.
pub const MESSAGES: [&Message; 6] = [
    &PlantParams::LAYOUT,
    &PlantRequest::LAYOUT,
    &PlantResponse::LAYOUT,
    &Telemetry::LAYOUT,
    &JointState::LAYOUT,
    &JointCommand::LAYOUT,
];
