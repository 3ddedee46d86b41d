//! `quadleg-plant`: serves one or more legs' plants over iceoryx2 shared memory until
//! SIGINT or SIGTERM, then removes its services.

use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use clap::Parser;
use iceoryx2::prelude::ipc;
use quadleg_plant::ipc::{LegName, node, server};

#[derive(Parser)]
#[command(
    name = "quadleg-plant",
    version,
    about = "Serve quadruped legs' plants over iceoryx2 shared memory"
)]
struct Cli {
    /// A leg to serve; repeat for several (e.g. --leg leg0 --leg leg1).
    #[arg(long = "leg", required = true)]
    legs: Vec<String>,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("quadleg-plant: error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: &Cli) -> Result<(), String> {
    node::quiet_logs();
    let mut legs = Vec::new();
    for name in &cli.legs {
        let leg = LegName::new(name)?;
        if legs.contains(&leg) {
            return Err(format!("leg `{leg}` is named twice"));
        }
        legs.push(leg);
    }
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(&stop))
            .map_err(|e| format!("cannot handle signal {signal}: {e}"))?;
    }
    let node = node::node::<ipc::Service>(
        &format!("quadleg-plant-{}", std::process::id()),
        node::Role::Owner,
    )?;
    let names: Vec<&str> = legs.iter().map(LegName::as_str).collect();
    server::serve(&node, &legs, &stop, || {
        // Tests and scripts wait for this line: the services exist from here on.
        eprintln!(
            "quadleg-plant: serving {} (pid {}); stop with Ctrl-C",
            names.join(", "),
            std::process::id()
        );
    })?;
    eprintln!("quadleg-plant: stopped");
    Ok(())
}
