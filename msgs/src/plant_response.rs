//! Protocol version 1 (lock-step), plant → controller.

/// Response status codes (the `status` field).
pub mod status {
    pub const OK: u32 = 0;
    /// The request's `version` is not [`crate::LOCKSTEP_VERSION`].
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

crate::message! {
    /// Plant → controller: the answer to one request
    /// (`quadleg/<leg>/plant/response`).
    #[type_name("quadleg::PlantResponse.v1")]
    #[direction("plant → controller")]
    pub struct PlantResponse {
        /// 1
        pub version: u32,
        /// 0 OK, 1 bad version, 2 bad request, 3 not ready, 4 diverged (see below)
        pub status: u32,
        /// the request's `seq`
        pub seq: u64,
        /// the plant's clock after the request, s
        pub t: f64,
        /// joint angles after the request, rad
        pub q: [f64; 3],
        /// joint rates after the request, rad/s
        pub qd: [f64; 3],
    }
}

const _: () = assert!(size_of::<PlantResponse>() == 72);
