//! zenohd, the zenoh router that `tests/python/test_two_machines.py` runs in a
//! network namespace as the lab machine's router: installed from crates.io into
//! `target/zenohd/` on first use, and kept there.
//!
//! Only what the two-machine setup uses is built: the TCP and TLS transports
//! (zenohd's defaults add QUIC, UDP, WebSocket, Unix sockets, compression and
//! authentication), and, since it routes a test's 1 kHz of telemetry, without
//! optimisation or debug info. Both choices and their build times are in
//! docs/telemetry.md.

use std::path::PathBuf;

use crate::Result;

/// The bridge's own zenoh version (bridge/Cargo.toml).
const VERSION: &str = "1.10.2";

/// The installed `zenohd`, installed first when missing or of another version.
pub fn install() -> Result<PathBuf> {
    crate::cargo_install("zenohd", "zenohd", VERSION, "zenohd", |cmd| {
        cmd.args([
            "--debug",
            "--no-default-features",
            "--features",
            "zenoh/transport_tcp,zenoh/transport_tls",
        ])
        .env("CARGO_PROFILE_DEV_DEBUG", "0")
        .env("CARGO_PROFILE_DEV_INCREMENTAL", "false");
    })
}
