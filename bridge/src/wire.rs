//! The zenoh payload: telemetry records in the layout of `docs/ipc.md`, little
//! endian, 264 bytes each, several back to back when batched.
//!
//! Encoded field by field from the message's one definition rather than by
//! casting memory, so the bytes are the documented ones on any host.

use quadleg_msgs::Telemetry;
use quadleg_msgs::layout::Value;
use serde_json::Map;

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
    // Every field of the record by its name, the metrics apart; nothing here
    // lists the fields again.
    let split = latest.map(|t| {
        let (mut sample, mut metrics) = (Map::new(), Map::new());
        t.for_each_field(|row, value| {
            let json = match value {
                Value::U32(v) => v.into(),
                Value::U64(v) => v.into(),
                Value::F64(v) if row.count == 1 => v[0].into(),
                Value::F64(v) => v.into(),
                Value::Nested => serde_json::Value::Null,
            };
            match row.name {
                "version" => {}
                "rmse" | "rmse_norm" | "energy" => {
                    metrics.insert(row.name.to_owned(), json);
                }
                _ => {
                    sample.insert(row.name.to_owned(), json);
                }
            }
        });
        (sample, metrics)
    });
    let (sample, metrics) = split.unzip();
    serde_json::json!({
        "leg": leg,
        "schema": SCHEMA,
        "latest": sample,
        "metrics": metrics,
        "bridge": { "received": received, "lost": lost, "published": published },
    })
    .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The status keeps the keys scripts read: every field but `version` under
    /// `latest`, the metrics under `metrics`, vectors as arrays.
    #[test]
    fn the_status_names_every_field_once() {
        let t = Telemetry {
            controller: 2,
            tick: 7,
            t: 0.5,
            q: [1.0, 2.0, 3.0],
            energy: 4.5,
            ..Telemetry::default()
        };
        let v: serde_json::Value =
            serde_json::from_str(&status_json("fl", Some(&t), 3, 1, 2)).unwrap();
        let keys = |k: &str| -> Vec<String> { v[k].as_object().unwrap().keys().cloned().collect() };
        assert_eq!(
            keys("latest"),
            [
                "controller",
                "e",
                "kd",
                "kp",
                "p",
                "p_d",
                "q",
                "qd",
                "seq",
                "t",
                "tau",
                "tick"
            ]
        );
        assert_eq!(keys("metrics"), ["energy", "rmse", "rmse_norm"]);
        assert_eq!(v["latest"]["q"], serde_json::json!([1.0, 2.0, 3.0]));
        assert_eq!(
            (v["latest"]["tick"].as_u64(), v["latest"]["t"].as_f64()),
            (Some(7), Some(0.5))
        );
        assert_eq!(v["metrics"]["energy"].as_f64(), Some(4.5));
        assert_eq!(v["bridge"]["lost"].as_u64(), Some(1));
        let none: serde_json::Value =
            serde_json::from_str(&status_json("fl", None, 0, 0, 0)).unwrap();
        assert!(none["latest"].is_null() && none["metrics"].is_null());
    }
}
