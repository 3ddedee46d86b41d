//! Protocol version 2, controller → plant: the torque for one period.

use iceoryx2::prelude::ZeroCopySend;

/// [`JointCommand::flags`] bits.
pub mod command_flags {
    /// Apply the plant's safe action instead of `tau` (a controller that stops
    /// sends this last).
    pub const SAFE: u32 = 1;
}

/// The torque for period k (`quadleg/<leg>/rt/command`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("quadleg::JointCommand.v2")]
pub struct JointCommand {
    /// 2.
    pub version: u32,
    /// [`command_flags`] bits.
    pub flags: u32,
    /// The period this command is for: the `k` of the state it answers.
    pub k: u64,
    /// Joint torques to hold over period k, N·m.
    pub tau: [f64; 3],
    /// The answered state's `stamp_ns`, ns.
    pub state_stamp_ns: u64,
    /// CLOCK_MONOTONIC when this command was sent, ns.
    pub sent_ns: u64,
}

const _: () = assert!(size_of::<JointCommand>() == 56);
const _: () = assert!(align_of::<JointCommand>() == 8);
