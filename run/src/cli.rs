//! The runner's command line: what `quadleg-run --help` shows, as plain data
//! the rest of the crate reads.

use std::path::PathBuf;

use clap::{Parser, ValueEnum};

use crate::faults;

/// The most legs one runner serves: a quadruped's four.
pub const MAX_LEGS: usize = 4;

/// How the runner waits for each period's state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Wake {
    /// clock_nanosleep to the plant's period start (TIMER_ABSTIME), then take the
    /// state as soon as it is there.
    Deadline,
    /// Sleep on the plant's `rt/wake` event, which it notifies after publishing.
    Event,
}

#[derive(Parser)]
#[command(
    name = "quadleg-run",
    version,
    about = "Run controller FMUs in real time against quadleg-plant --real-time (or a hardware driver)"
)]
pub struct Cli {
    /// A leg to control; repeat for up to 4 (one loop, one clock: the first leg's plant).
    #[arg(long = "leg", required_unless_present = "check")]
    pub legs: Vec<String>,
    /// The controller FMU [default: the first QuadLegController.fmu found in
    /// <prefix>/share/quadleg/ beside this binary's bin/, target/fmu/ beside its
    /// target/<profile>/, then ./target/fmu/].
    #[arg(long)]
    pub fmu: Option<PathBuf>,
    /// A start value, NAME=VALUE (repeatable): any parameter, e.g. controller=TJ.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub sets: Vec<String>,
    /// How long to run, s [default: the path's duration t_f].
    #[arg(long)]
    pub duration: Option<f64>,
    /// Write the timing and per-leg results as JSON.
    #[arg(long)]
    pub stats: Option<PathBuf>,
    /// Write every tick (the plant's state, the command sent) as CSV.
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// SCHED_FIFO priority (1–99).
    #[arg(long, value_parser = clap::value_parser!(i32).range(1..=99))]
    pub rt_priority: Option<i32>,
    /// Pin the loop to this CPU.
    #[arg(long)]
    pub cpu: Option<usize>,
    /// Wake this many µs before the period starts and busy-wait for the state.
    #[arg(long, default_value_t = 0)]
    pub spin_us: u64,
    /// How to wait for each period's state.
    #[arg(long, value_enum, default_value_t = Wake::Deadline)]
    pub wake: Wake,
    /// Stop with an error when a leg's plant sends no state for this long, s.
    #[arg(long, default_value_t = 0.1)]
    pub plant_timeout: f64,
    /// No status line: by default a terminal shows one, redrawn each second
    /// (periods, misses, the worst wake-up, the plant's state).
    #[arg(long)]
    pub quiet: bool,
    /// Check this machine's real-time prerequisites for these settings (limits,
    /// CPU, isolation, timer slack, clock source, the FMU's platform), print each
    /// with what to change, and exit non-zero when one they need is missing.
    #[arg(long)]
    pub check: bool,
    /// Fault injection for the runner's tests (none in the shipped binary).
    #[command(flatten)]
    pub faults: faults::Faults,
}
