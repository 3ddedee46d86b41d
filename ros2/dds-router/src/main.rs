//! `quadleg-dds-router CONFIG`: a zenoh router that is also a ROS 2 <-> DDS
//! gateway, by linking Eclipse's `zenoh-plugin-ros2dds` in statically, as the
//! plugin's own standalone bridge does. CONFIG is a zenoh JSON5 config file
//! with a `plugins.ros2dds` section (docs/ros2.md gives one); it runs until
//! SIGINT or SIGTERM.

use std::process::ExitCode;

use zenoh::internal::plugins::PluginsManager;
use zenoh::internal::runtime::RuntimeBuilder;

#[tokio::main]
async fn main() -> ExitCode {
    zenoh::init_log_from_env_or("warn");
    let mut args = std::env::args().skip(1);
    let (Some(path), None) = (args.next(), args.next()) else {
        eprintln!("usage: quadleg-dds-router CONFIG.json5");
        return ExitCode::from(2);
    };
    match run(&path).await {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("quadleg-dds-router: {e}");
            ExitCode::FAILURE
        }
    }
}

async fn run(path: &str) -> Result<(), String> {
    let config =
        zenoh::Config::from_file(path).map_err(|e| format!("cannot read config {path}: {e}"))?;
    let mut plugins = PluginsManager::static_plugins_only();
    plugins.declare_static_plugin::<zenoh_plugin_ros2dds::ROS2Plugin, &str>("ros2dds", true);
    let mut runtime = RuntimeBuilder::new(config)
        .plugins_manager(plugins)
        .build()
        .await
        .map_err(|e| format!("cannot start the router: {e}"))?;
    runtime
        .start()
        .await
        .map_err(|e| format!("cannot listen or connect: {e}"))?;
    eprintln!("quadleg-dds-router: running ({})", runtime.zid());
    let mut term = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate())
        .map_err(|e| e.to_string())?;
    tokio::select! {
        _ = tokio::signal::ctrl_c() => {}
        _ = term.recv() => {}
    }
    Ok(())
}
