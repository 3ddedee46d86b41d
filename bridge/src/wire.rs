//! The zenoh payload: telemetry records in the layout of `docs/ipc.md`, little
//! endian, 264 bytes each, several back to back when batched.
//!
//! Encoded field by field rather than by casting memory, so the bytes are the
//! documented ones on any host.

use quadleg_plant::ipc::Telemetry;

/// The declared zenoh encoding's schema: name and version of the record layout.
pub const SCHEMA: &str = "quadleg.Telemetry.v1";
/// The size of one record.
pub const RECORD: usize = 264;

pub fn encode(t: &Telemetry, out: &mut Vec<u8>) {
    let start = out.len();
    out.extend_from_slice(&t.version.to_le_bytes());
    out.extend_from_slice(&t.controller.to_le_bytes());
    out.extend_from_slice(&t.seq.to_le_bytes());
    out.extend_from_slice(&t.tick.to_le_bytes());
    out.extend_from_slice(&t.t.to_le_bytes());
    for v in [t.q, t.qd, t.p, t.p_d, t.e, t.tau, t.kp, t.kd, t.rmse] {
        for x in v {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }
    out.extend_from_slice(&t.rmse_norm.to_le_bytes());
    out.extend_from_slice(&t.energy.to_le_bytes());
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
