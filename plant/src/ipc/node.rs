//! How every quadleg process joins iceoryx2: one explicit configuration (no config
//! file is read from the working directory or elsewhere) and nodes that install no
//! signal handlers, so a host process keeps its own.

use iceoryx2::prelude::*;

/// The iceoryx2 configuration all quadleg processes share: iceoryx2's defaults
/// (root `/tmp/iceoryx2/`, prefix `iox2_`), built without reading any file.
pub fn config() -> Config {
    Config::default()
}

/// A node named `name` on the shared configuration, leaving signals to the host.
///
/// Creating it also removes the resources of dead nodes (a SIGKILLed plant, say).
pub fn node<S: Service>(name: &str) -> Result<Node<S>, String> {
    let name: NodeName = name
        .try_into()
        .map_err(|e| format!("invalid iceoryx2 node name `{name}`: {e:?}"))?;
    NodeBuilder::new()
        .name(&name)
        .config(&config())
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<S>()
        .map_err(|e| format!("cannot create an iceoryx2 node: {e:?}"))
}

/// An iceoryx2 service name, or an error naming it.
pub fn service_name(name: &str) -> Result<ServiceName, String> {
    name.try_into()
        .map_err(|e| format!("invalid service name `{name}`: {e:?}"))
}

/// Quiets iceoryx2's own console logger to warnings, unless `IOX2_LOG_LEVEL` says otherwise.
pub fn quiet_logs() {
    set_log_level_from_env_or(LogLevel::Warn);
}
