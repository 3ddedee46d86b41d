//! `quadleg-run`: the command line over [`quadleg_run`]; a first signal stops
//! the run cleanly, a second one exits at once.

use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use clap::Parser;
use quadleg_run::{Cli, runner};

fn main() -> ExitCode {
    let cli = Cli::parse();
    if cli.check {
        return if quadleg_run::check::report(&cli) {
            ExitCode::SUCCESS
        } else {
            ExitCode::FAILURE
        };
    }
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        // The first signal stops the run cleanly; a second one exits at once.
        let registered =
            signal_hook::flag::register_conditional_shutdown(signal, 130, Arc::clone(&stop))
                .and_then(|_| signal_hook::flag::register(signal, Arc::clone(&stop)));
        if let Err(e) = registered {
            eprintln!("quadleg-run: error: cannot handle signal {signal}: {e}");
            return ExitCode::FAILURE;
        }
    }
    match runner::run(&cli, &stop) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("quadleg-run: error: {e}");
            ExitCode::FAILURE
        }
    }
}
