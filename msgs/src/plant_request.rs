//! Protocol version 1 (lock-step), controller → plant.

use crate::PlantParams;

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

crate::message! {
    /// Controller → plant: one request per control period, and reset/configure
    /// before a run (`quadleg/<leg>/plant/request`).
    #[type_name("quadleg::PlantRequest.v1")]
    #[direction("controller → plant")]
    pub struct PlantRequest {
        /// 1
        pub version: u32,
        /// 1 = STEP, 2 = RESET, 3 = CONFIGURE
        pub kind: u32,
        /// increases by one per request; echoed in the response
        pub seq: u64,
        /// bit 0 NOTIFY: after responding, notify `…/controller/wake`
        pub flags: u32,
        /// 0 (not checked)
        pub reserved: u32,
        /// STEP: joint torques to hold, N·m
        pub tau: [f64; 3],
        /// STEP: how long to hold them, s (> 0)
        pub dt: f64,
        /// RESET: joint angles, rad
        pub q: [f64; 3],
        /// RESET: joint rates, rad/s
        pub qd: [f64; 3],
        /// RESET: the plant's clock, s
        pub t: f64,
        /// CONFIGURE: the leg
        pub params: PlantParams,
    }
}

const _: () = assert!(size_of::<PlantRequest>() == 248);
