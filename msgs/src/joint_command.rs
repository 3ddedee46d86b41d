//! Protocol version 2, controller → plant: the torque for one period.

/// [`JointCommand::flags`] bits.
pub mod command_flags {
    /// Apply the plant's safe action instead of `tau` (a controller that stops
    /// sends this last).
    pub const SAFE: u32 = 1;
}

crate::message! {
    /// The torque for period k (`quadleg/<leg>/rt/command`).
    #[type_name("quadleg::JointCommand.v2")]
    #[direction("protocol 2, controller → real-time plant, once per period")]
    pub struct JointCommand {
        /// 2
        pub version: u32,
        /// bit 0 SAFE: apply the safe action instead of `tau`
        pub flags: u32,
        /// the period it is for: the `k` of the state it answers
        pub k: u64,
        /// joint torques to hold over period k, N·m (finite)
        pub tau: [f64; 3],
        /// the answered state's `stamp_ns` (for latency; not checked)
        pub state_stamp_ns: u64,
        /// CLOCK_MONOTONIC when sent, ns (not checked)
        pub sent_ns: u64,
    }
}

const _: () = assert!(size_of::<JointCommand>() == 56);
const _: () = assert!(align_of::<JointCommand>() == 8);
