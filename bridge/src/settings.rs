//! The bridge's zenoh configuration: loopback only and no scouting unless a config
//! file says otherwise.

use std::path::Path;

use zenoh::Config;

use crate::error::BridgeError;

/// The default port on 127.0.0.1.
pub const DEFAULT_PORT: u16 = 7447;

/// A peer listening on `tcp/127.0.0.1:<port>` only, with multicast and gossip
/// scouting off and nothing to connect to: nothing leaves the machine.
pub fn loopback(port: u16) -> Result<Config, BridgeError> {
    let mut c = Config::default();
    let set = |c: &mut Config, key: &str, value: &str| {
        c.insert_json5(key, value)
            .map_err(|e| BridgeError::Config(format!("zenoh config {key} = {value}: {e}")))
    };
    set(&mut c, "mode", r#""peer""#)?;
    set(
        &mut c,
        "listen/endpoints",
        &format!(r#"["tcp/127.0.0.1:{port}"]"#),
    )?;
    set(&mut c, "connect/endpoints", "[]")?;
    set(&mut c, "scouting/multicast/enabled", "false")?;
    set(&mut c, "scouting/gossip/enabled", "false")?;
    // Room for bursts: an unpaced FMU publishes 25 000 samples a second, and a
    // subscriber on a busy machine may stall for tens of milliseconds. Sixteen
    // 64-KiB batches, and 20 ms of patience before a message is dropped; the
    // control loop never waits for any of this, only the bridge does.
    set(&mut c, "transport/link/tx/queue/size/data", "16")?;
    set(
        &mut c,
        "transport/link/tx/queue/congestion_control/drop/wait_before_drop",
        "20000",
    )?;
    Ok(c)
}

/// A zenoh JSON5 configuration file, which replaces every default above.
pub fn from_file(path: &Path) -> Result<Config, BridgeError> {
    Config::from_file(path).map_err(|e| {
        BridgeError::Config(format!("cannot use zenoh config {}: {e}", path.display()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_config_file_zenoh_cannot_use_is_a_config_error() {
        let missing =
            std::env::temp_dir().join(format!("quadleg-no-config-{}.json5", std::process::id()));
        assert!(matches!(from_file(&missing), Err(BridgeError::Config(_))));
        let bad =
            std::env::temp_dir().join(format!("quadleg-bad-config-{}.json5", std::process::id()));
        std::fs::write(&bad, "{ mode: 42 }").unwrap();
        let e = from_file(&bad);
        let _ = std::fs::remove_file(&bad);
        assert!(matches!(e, Err(BridgeError::Config(m)) if m.contains("cannot use zenoh config")));
        assert!(loopback(DEFAULT_PORT).is_ok());
    }
}
