//! The shared-memory contract between a controller (the FMU), the leg's plant (the
//! `quadleg-plant` process or a hardware driver in its place) and the telemetry
//! bridge: service names, message layouts and the protocol version.
//!
//! Every message is `#[repr(C)]`, holds only fixed-size numbers, and carries a
//! stable iceoryx2 type name, so that C, C++ and Python peers can declare the same
//! layout (see `docs/ipc.md`). A change a peer cannot live with (a layout, a
//! setting an opener must match, which side creates a service) bumps the
//! message's version constant and its type name's `.vN` together.

pub mod client;
pub mod error;
pub mod joint_command;
pub mod joint_state;
pub mod layout;
pub mod names;
pub mod node;
pub mod realtime;
pub mod scheduling;
pub mod server;
pub mod telemetry;

use iceoryx2::prelude::ZeroCopySend;

pub use joint_command::{JointCommand, command_flags};
pub use joint_state::{JointState, state_status};
pub use names::{LegName, Services};

/// The version of the lock-step messages ([`PlantRequest`], [`PlantResponse`]),
/// in their `version` field; Python peers know it as `PROTOCOL_VERSION`.
pub const LOCKSTEP_VERSION: u32 = 1;

/// The version of [`Telemetry`], in its `version` field (with `.v1` in its type
/// name).
pub const TELEMETRY_VERSION: u32 = 1;

/// The version of the real-time messages ([`JointState`], [`JointCommand`]): a
/// plant that keeps its own time. Version 1's lock-step stays as it is.
pub const REALTIME_VERSION: u32 = 2;

/// What a [`PlantRequest`] asks for (its `kind` field).
pub mod kind {
    /// Hold `tau` for `dt` seconds and answer with the new state.
    pub const STEP: u32 = 1;
    /// Put the leg at `q`, `qd` and the clock at `t`.
    pub const RESET: u32 = 2;
    /// Take `params` as the leg's physical parameters.
    pub const CONFIGURE: u32 = 3;
}

/// Request flags (the `flags` field).
pub mod flags {
    /// The client may block waiting for this response: notify its wake-up event.
    pub const NOTIFY: u32 = 1;
}

/// Response status codes (the `status` field).
pub mod status {
    pub const OK: u32 = 0;
    /// The request's `version` is not [`super::LOCKSTEP_VERSION`].
    pub const BAD_VERSION: u32 = 1;
    /// Unknown kind, or a NaN, infinite or out-of-range value in the request.
    pub const BAD_REQUEST: u32 = 2;
    /// A step before any configure and reset.
    pub const NOT_READY: u32 = 3;
    /// The dynamics diverged (non-finite state).
    pub const DIVERGED: u32 = 4;

    /// A short name for messages.
    pub fn name(status: u32) -> &'static str {
        match status {
            OK => "ok",
            BAD_VERSION => "bad protocol version",
            BAD_REQUEST => "bad request",
            NOT_READY => "plant not configured and reset",
            DIVERGED => "dynamics diverged",
            _ => "unknown status",
        }
    }
}

/// The leg's physical parameters, as the plant needs them (nominal values; the
/// plant applies `mass_uncertainty` itself).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("quadleg::PlantParams.v1")]
pub struct PlantParams {
    /// Link masses, kg.
    pub mass: [f64; 3],
    /// Link lengths, m.
    pub length: [f64; 3],
    /// Joint-to-COM distances, m.
    pub com: [f64; 3],
    /// Transverse inertias, kg·m².
    pub inertia: [f64; 3],
    /// Gravity in the base frame, m/s².
    pub gravity: [f64; 3],
    /// Mass uncertainty u: masses and inertias × (1 + u).
    pub mass_uncertainty: f64,
    /// RK4 substeps per step.
    pub substeps: u32,
    pub reserved: u32,
}

/// Controller → plant: one request per control period, and reset/configure before a run.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("quadleg::PlantRequest.v1")]
pub struct PlantRequest {
    pub version: u32,
    /// [`kind`]::STEP, RESET or CONFIGURE.
    pub kind: u32,
    /// Increases by one per request; the response echoes it.
    pub seq: u64,
    /// [`flags`] bits.
    pub flags: u32,
    pub reserved: u32,
    /// STEP: the torque to hold, N·m.
    pub tau: [f64; 3],
    /// STEP: how long to hold it, s.
    pub dt: f64,
    /// RESET: the joint angles (rad), rates (rad/s) and clock (s) to start from.
    pub q: [f64; 3],
    pub qd: [f64; 3],
    pub t: f64,
    /// CONFIGURE: the leg.
    pub params: PlantParams,
}

/// Plant → controller: the answer to one request.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("quadleg::PlantResponse.v1")]
pub struct PlantResponse {
    pub version: u32,
    /// [`status`] code.
    pub status: u32,
    /// The request's `seq`.
    pub seq: u64,
    /// The plant's clock after the request, s.
    pub t: f64,
    /// Joint angles, rad, and rates, rad/s, after the request.
    pub q: [f64; 3],
    pub qd: [f64; 3],
}

/// Controller → anyone: one sample per control tick (`quadleg/<leg>/telemetry`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("quadleg::Telemetry.v1")]
pub struct Telemetry {
    pub version: u32,
    /// 1 = SMC, 2 = TJ, 3 = ATJ.
    pub controller: u32,
    /// Counts published samples from 0, with no gaps: a gap is a lost sample.
    pub seq: u64,
    /// The control tick k.
    pub tick: u64,
    /// t_k, s.
    pub t: f64,
    pub q: [f64; 3],
    pub qd: [f64; 3],
    /// Foot position FK(q), desired position and error p_d − p, m.
    pub p: [f64; 3],
    pub p_d: [f64; 3],
    pub e: [f64; 3],
    /// The torque computed at t_k, N·m, and the gains it used.
    pub tau: [f64; 3],
    pub kp: [f64; 3],
    pub kd: [f64; 3],
    /// Running RMSE per axis (m), its norm, and the energy so far (J).
    pub rmse: [f64; 3],
    pub rmse_norm: f64,
    pub energy: f64,
}

// The layouts peers in other languages rely on (docs/ipc.md), checked at compile time.
const _: () = assert!(size_of::<PlantParams>() == 136);
const _: () = assert!(size_of::<PlantRequest>() == 248);
const _: () = assert!(size_of::<PlantResponse>() == 72);
const _: () = assert!(size_of::<Telemetry>() == 264);
const _: () = assert!(align_of::<Telemetry>() == 8);
