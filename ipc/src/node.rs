//! How every quadleg process joins iceoryx2: one explicit configuration (no config
//! file is read from the working directory or elsewhere) and nodes that install no
//! signal handlers, so a host process keeps its own.

use iceoryx2::prelude::*;

use crate::error::SetupError;

/// Who may clean up after dead nodes.
///
/// iceoryx2 tells a dead node from a live one by a file lock, and POSIX locks are
/// per process: a node that another copy of iceoryx2 created in the *same* process
/// (a Python host with the `iceoryx2` bindings, a runner that loads the FMU) looks
/// dead, and cleaning it up destroys that host's ports. So only processes of their
/// own clean up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// A process of its own (the plant, the bridge): removes dead nodes' resources
    /// when it creates a node, opens a service or drops a node.
    Owner,
    /// A library inside a host's process (the FMU): never touches any other node.
    Guest,
}

/// The iceoryx2 configuration all quadleg processes share: iceoryx2's defaults
/// (root `/tmp/iceoryx2/`, prefix `iox2_`), built without reading any file, with
/// dead-node cleanup only for an [`Role::Owner`].
pub fn config(role: Role) -> Config {
    let mut config = Config::default();
    let cleanup = role == Role::Owner;
    config.global.node.cleanup_dead_nodes_on_creation = cleanup;
    config.global.node.cleanup_dead_nodes_on_destruction = cleanup;
    config.global.service.cleanup_dead_nodes_on_open = cleanup;
    config
}

/// A node named `name`, leaving signals to the host.
///
/// An owner's node also removes the resources of dead nodes (a SIGKILLed plant, say).
pub fn node<S: Service>(name: &str, role: Role) -> Result<Node<S>, SetupError> {
    let name: NodeName = name
        .try_into()
        .map_err(|e| SetupError::new("invalid iceoryx2 node name", format!("`{name}`"), e))?;
    NodeBuilder::new()
        .name(&name)
        .config(&config(role))
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<S>()
        .map_err(|e| SetupError::new("cannot create", "an iceoryx2 node", e))
}

/// An iceoryx2 service name, or an error naming it.
pub fn service_name(name: &str) -> Result<ServiceName, SetupError> {
    name.try_into()
        .map_err(|e| SetupError::new("invalid service name", format!("`{name}`"), e))
}

/// Quiets iceoryx2's own console logger to warnings, unless `IOX2_LOG_LEVEL` says otherwise.
pub fn quiet_logs() {
    set_log_level_from_env_or(LogLevel::Warn);
}
