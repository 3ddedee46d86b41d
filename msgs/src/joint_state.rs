//! Protocol version 2, plant → controller: the leg's state at the start of each
//! period, published by a plant that keeps its own time (`quadleg-plant
//! --real-time`, or a hardware driver).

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

crate::message! {
    /// The leg at t_k, once per period (`quadleg/<leg>/rt/state`).
    #[type_name("quadleg::JointState.v2")]
    #[direction("protocol 2, real-time plant → controller, once per period")]
    pub struct JointState {
        /// 2
        pub version: u32,
        /// bits: 1 WAITING, 2 MISSED, 4 WATCHDOG, 8 SATURATED, 16 SAFE, 32 DIVERGED (see below)
        pub status: u32,
        /// the period this state starts; a command for it carries the same k
        pub k: u64,
        /// t_k = k T, s
        pub t: f64,
        /// CLOCK_MONOTONIC at publication, ns
        pub stamp_ns: u64,
        /// CLOCK_MONOTONIC of period k's scheduled start, ns
        pub period_start_ns: u64,
        /// T, ns
        pub period_ns: u64,
        /// D: the command for k must arrive by period_start_ns + D, ns
        pub deadline_ns: u64,
        /// joint angles at t_k, rad
        pub q: [f64; 3],
        /// joint rates at t_k, rad/s
        pub qd: [f64; 3],
        /// the torque applied over period k − 1 (after limits, hold or safe action), N·m
        pub tau: [f64; 3],
        /// periods whose command missed its deadline, since the plant started
        pub misses: u64,
        /// periods whose torque was clipped, since the plant started
        pub saturations: u64,
    }
}

const _: () = assert!(size_of::<JointState>() == 144);
const _: () = assert!(align_of::<JointState>() == 8);
