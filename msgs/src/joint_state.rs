//! Protocol version 2, plant → controller: the leg's state at the start of each
//! period, published by a plant that keeps its own time (`quadleg-plant
//! --real-time`, or a hardware driver).

use iceoryx2::prelude::ZeroCopySend;

/// [`JointState::status`] bits.
pub mod state_status {
    /// No command has arrived yet: the clock waits at k = 0 with the leg held at
    /// its initial pose, republishing this state every period.
    pub const WAITING: u32 = 1;
    /// The command for the period that just ended came late or not at all: the
    /// last command was held over it (a miss).
    pub const MISSED: u32 = 2;
    /// The watchdog's safe action was applied over the period that just ended.
    pub const WATCHDOG: u32 = 4;
    /// The torque applied over the period that just ended was clipped to the limits.
    pub const SATURATED: u32 = 8;
    /// The command asked for the safe action (its SAFE flag), and got it.
    pub const SAFE: u32 = 16;
    /// The dynamics diverged; the plant stopped integrating and holds this state.
    pub const DIVERGED: u32 = 32;
}

/// The leg at t_k, once per period (`quadleg/<leg>/rt/state`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("quadleg::JointState.v2")]
pub struct JointState {
    /// 2.
    pub version: u32,
    /// [`state_status`] bits.
    pub status: u32,
    /// The period k this state starts; a command for it must carry the same k.
    pub k: u64,
    /// t_k = k T, s: the plant's clock.
    pub t: f64,
    /// CLOCK_MONOTONIC when this sample was published, ns.
    pub stamp_ns: u64,
    /// CLOCK_MONOTONIC of period k's scheduled start, ns (stamp_ns minus the
    /// plant's own wake-up lateness).
    pub period_start_ns: u64,
    /// T, ns.
    pub period_ns: u64,
    /// D: a command for period k counts if it arrives by period_start_ns + D, ns.
    pub deadline_ns: u64,
    /// Joint angles at t_k, rad, and rates, rad/s.
    pub q: [f64; 3],
    pub qd: [f64; 3],
    /// The torque actually applied over period k − 1 (after limits, hold or safe
    /// action), N·m.
    pub tau: [f64; 3],
    /// Periods whose command missed its deadline, since the plant started.
    pub misses: u64,
    /// Periods whose torque was clipped to the limits, since the plant started.
    pub saturations: u64,
}

const _: () = assert!(size_of::<JointState>() == 144);
const _: () = assert!(align_of::<JointState>() == 8);
