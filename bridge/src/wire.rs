//! The zenoh payload: telemetry records in the layout of `docs/ipc.md`, little
//! endian, 264 bytes each, several back to back when batched.
//!
//! Encoded field by field from the message's one definition rather than by
//! casting memory, so the bytes are the documented ones on any host.

use quadleg_msgs::Telemetry;

/// The declared zenoh encoding's schema: name and version of the record layout.
pub const SCHEMA: &str = "quadleg.Telemetry.v1";
/// The size of one record.
pub const RECORD: usize = 264;

/// Appends `t`'s record: the layout's rows in order (`Telemetry::write_le`).
pub fn encode(t: &Telemetry, out: &mut Vec<u8>) {
    let start = out.len();
    t.write_le(out);
    debug_assert_eq!(out.len() - start, RECORD);
}

/// The status queryable's answer: the latest sample and the run's metrics so far.
pub fn status_json(
    leg: &str,
    latest: Option<&Telemetry>,
    received: u64,
    lost: u64,
    published: u64,
) -> String {
    let sample = latest.map(|t| {
        serde_json::json!({
            "seq": t.seq, "tick": t.tick, "t": t.t, "controller": t.controller,
            "q": t.q, "qd": t.qd, "p": t.p, "p_d": t.p_d, "e": t.e,
            "tau": t.tau, "kp": t.kp, "kd": t.kd,
        })
    });
    let metrics = latest.map(
        |t| serde_json::json!({ "rmse": t.rmse, "rmse_norm": t.rmse_norm, "energy": t.energy }),
    );
    serde_json::json!({
        "leg": leg,
        "schema": SCHEMA,
        "latest": sample,
        "metrics": metrics,
        "bridge": { "received": received, "lost": lost, "published": published },
    })
    .to_string()
}
