//! The bridge's zenoh configuration: loopback only and no scouting unless a config
//! file says otherwise.

use std::path::{Path, PathBuf};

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

/// The ROS 2 view's session: a client of the zenoh router at `router`, as
/// rmw_zenoh's nodes reach each other, listening nowhere and scouting nothing.
/// Timestamps on, as rmw_zenoh's: the transient-local cache orders by them.
pub fn ros2_client(router: &str) -> Result<Config, BridgeError> {
    let mut c = Config::default();
    let endpoints = serde_json::to_string(&[router]).expect("a string list");
    for (key, value) in [
        ("mode", r#""client""#),
        ("connect/endpoints", endpoints.as_str()),
        ("listen/endpoints", "[]"),
        ("scouting/multicast/enabled", "false"),
        ("scouting/gossip/enabled", "false"),
        ("timestamping/enabled", "true"),
    ] {
        c.insert_json5(key, value)
            .map_err(|e| BridgeError::Config(format!("zenoh config {key} = {value}: {e}")))?;
    }
    Ok(c)
}

/// A zenoh JSON5 configuration file, which replaces every default above.
/// The config file `--config` names: the path itself, or, for a bare file name
/// that is no file here, the installed bundle's copy in
/// `<prefix>/share/quadleg/zenoh/` beside the binary's `<prefix>/bin/`.
pub fn resolve(given: &Path, exe: Option<&Path>) -> PathBuf {
    let bare = given.parent().is_none_or(|p| p.as_os_str().is_empty());
    if given.exists() || !bare {
        return given.to_path_buf();
    }
    exe.and_then(Path::parent)
        .and_then(Path::parent)
        .map(|prefix| prefix.join("share/quadleg/zenoh").join(given))
        .filter(|p| p.is_file())
        .unwrap_or_else(|| given.to_path_buf())
}

pub fn from_file(path: &Path) -> Result<Config, BridgeError> {
    Config::from_file(path).map_err(|e| {
        BridgeError::Config(format!("cannot use zenoh config {}: {e}", path.display()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bare_config_name_is_found_in_the_bundle_beside_the_binary() {
        let root = std::env::temp_dir().join(format!("quadleg-bundle-{}", std::process::id()));
        let zenoh = root.join("share/quadleg/zenoh");
        std::fs::create_dir_all(&zenoh).unwrap();
        std::fs::write(zenoh.join("robot.json5"), "{}").unwrap();
        let exe = root.join("bin/quadleg-bridge");
        let name = Path::new("robot.json5");
        assert_eq!(resolve(name, Some(&exe)), zenoh.join("robot.json5"));
        // A path is taken as given, and so is a name the bundle does not have.
        assert_eq!(
            resolve(Path::new("./robot.json5"), Some(&exe)),
            Path::new("./robot.json5")
        );
        assert_eq!(
            resolve(Path::new("lab.json5"), Some(&exe)),
            Path::new("lab.json5")
        );
        std::fs::remove_dir_all(&root).unwrap();
    }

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
