//! `quadleg-plant`: serves one or more legs' plants over iceoryx2 shared memory until
//! SIGINT or SIGTERM, then removes its services.
//!
//! Lock-step (protocol 1, the default): the leg moves when a controller asks.
//! `--real-time` (protocol 2): the plant keeps its own time as a joint driver does.

use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use clap::Parser;
use iceoryx2::prelude::ipc;
use quadleg_ipc::{node, scheduling};
use quadleg_leg::leg::nominal_initial_joints;
use quadleg_leg::{Leg, PlantConfig, Vec3};
use quadleg_msgs::LegName;
use quadleg_plant::realtime::{self, Driver, Settings};
use quadleg_plant::{PlantError, server};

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
    /// Keep wall-clock time as a joint driver (protocol 2): publish the state every
    /// period, apply the command that arrived by the deadline.
    #[arg(long)]
    real_time: bool,
    /// Real time: the period T, s.
    #[arg(long, default_value_t = 1e-3, requires = "real_time")]
    period: f64,
    /// Real time: the command for period k must arrive by t_k + D, s [default: T/2].
    #[arg(long, requires = "real_time")]
    deadline: Option<f64>,
    /// Real time: periods in a row without a fresh command before the safe action
    /// [default: 10 ms' worth].
    #[arg(long, requires = "real_time")]
    watchdog: Option<u32>,
    /// Real time: per-joint torque limit, N·m (one value for all joints, or three).
    #[arg(long, value_delimiter = ',', num_args = 1..=3, requires = "real_time")]
    torque_limit: Option<Vec<f64>>,
    /// Real time: the safe action's joint damping B (τ = −B q̇), N·m·s/rad.
    #[arg(long, default_value_t = realtime::DEFAULT_DAMPING, requires = "real_time")]
    damping: f64,
    /// Real time: the initial joint angles, rad [default: the study's, IK(p_start + Δ)].
    #[arg(
        long,
        value_delimiter = ',',
        num_args = 3,
        requires = "real_time",
        allow_negative_numbers = true
    )]
    q0: Option<Vec<f64>>,
    /// Real time: SCHED_FIFO priority (1–99) for the plant's loop.
    #[arg(long, requires = "real_time", value_parser = clap::value_parser!(i32).range(1..=99))]
    rt_priority: Option<i32>,
    /// Real time: pin the plant's loop to this CPU.
    #[arg(long, requires = "real_time")]
    cpu: Option<usize>,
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

fn settings(cli: &Cli) -> Result<Settings, PlantError> {
    let mut s = Settings::with_period(cli.period);
    if let Some(d) = cli.deadline {
        s.deadline = d;
    }
    if let Some(w) = cli.watchdog {
        s.watchdog = w;
    }
    match cli.torque_limit.as_deref() {
        None => {}
        Some(&[l]) => s.torque_limit = [l; 3],
        Some(&[a, b, c]) => s.torque_limit = [a, b, c],
        Some(other) => {
            return Err(PlantError::Settings(format!(
                "--torque-limit takes one value or three, not {}",
                other.len()
            )));
        }
    }
    s.damping = cli.damping;
    s.validate()?;
    Ok(s)
}

/// What the process reports before it exits: the plant's own errors, or one of
/// its arguments.
type Failure = Box<dyn std::error::Error>;

fn run(cli: &Cli) -> Result<(), Failure> {
    node::quiet_logs();
    let mut legs = Vec::new();
    for name in &cli.legs {
        let leg = LegName::new(name)?;
        if legs.contains(&leg) {
            return Err(format!("leg `{leg}` is named twice").into());
        }
        legs.push(leg);
    }
    let realtime = cli.real_time.then(|| settings(cli)).transpose()?;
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
    let names = names.join(", ");
    match realtime {
        None => server::serve(&node, &legs, &stop, || {
            // Tests and scripts wait for this line: the services exist from here on.
            eprintln!(
                "quadleg-plant: serving {names} (pid {}); stop with Ctrl-C",
                std::process::id()
            );
        })?,
        Some(settings) => serve_realtime(cli, &node, legs, settings, &stop, &names)?,
    }
    eprintln!("quadleg-plant: stopped");
    Ok(())
}

fn serve_realtime(
    cli: &Cli,
    node: &iceoryx2::node::Node<ipc::Service>,
    legs: Vec<LegName>,
    settings: Settings,
    stop: &AtomicBool,
    names: &str,
) -> Result<(), Failure> {
    let leg = Leg::default();
    let q0 = match cli.q0.as_deref() {
        Some(&[a, b, c]) => Vec3::new(a, b, c),
        _ => nominal_initial_joints(&leg)?,
    };
    let drivers = legs
        .into_iter()
        .map(|name| Driver::new(&leg, &PlantConfig::default(), q0, settings).map(|d| (name, d)))
        .collect::<Result<Vec<_>, _>>()?;
    // Each refusal is said once; the plant runs on without it.
    scheduling::request("quadleg-plant", cli.rt_priority, cli.cpu);
    let report = realtime::serve(node, drivers, stop, || {
        eprintln!(
            "quadleg-plant: serving {names} in real time: period {} ms, deadline {} ms, watchdog {} periods (pid {}); stop with Ctrl-C",
            settings.period * 1e3,
            settings.deadline * 1e3,
            settings.watchdog,
            std::process::id()
        );
    })?;
    for (leg, c) in &report.legs {
        eprintln!(
            "quadleg-plant: leg `{leg}`: {} periods, {} misses, {} under the watchdog, {} saturated, {} commands rejected",
            c.periods, c.misses, c.watchdog_periods, c.saturations, c.rejected
        );
    }
    if report.overruns > 0 {
        eprintln!(
            "quadleg-plant: the process itself woke too late for {} periods and skipped them",
            report.overruns
        );
    }
    Ok(())
}
