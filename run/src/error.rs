//! The runner's errors: one enum for loading and calling an FMU, one for the run.
//!
//! A caller (a test, a supervisor embedding the runner) tells a plant that never
//! came from one that stalled, or a refused command line from an FMU that failed
//! mid-run, by the variant; the message a user reads is the variant's `Display`.
//! An `FmuError` inside a `RunError` is boxed: the loop returns `RunError` from
//! every phase, and keeping it small keeps that path cheap.

use std::path::PathBuf;

use quadleg_msgs::REALTIME_VERSION;
use quadleg_msgs::names::{InvalidLegName, LegName};

use crate::cli::MAX_LEGS;

/// Loading a co-simulation FMU, or one of its calls failing.
#[derive(Debug, thiserror::Error)]
pub enum FmuError {
    #[error("cannot open the FMU {}: {source}", path.display())]
    Open {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{} is not an FMU (zip) archive: {detail}", path.display())]
    NotAnArchive { path: PathBuf, detail: String },
    #[error("{}: entry {entry:?} escapes the archive", path.display())]
    EntryEscapes { path: PathBuf, entry: String },
    #[error("cannot unpack the FMU {}: {detail}", path.display())]
    Unpack { path: PathBuf, detail: String },
    #[error("{}: modelDescription.xml: {detail}", path.display())]
    Description { path: PathBuf, detail: String },
    #[error("{} is not a co-simulation FMU", path.display())]
    NotCoSimulation { path: PathBuf },
    #[error("quadleg-run was built for a platform that the FMUs carry no binary for")]
    UnknownPlatform,
    #[error("{} carries no binary for {folder} ({target}): is it an FMU of another platform?", path.display())]
    NoBinary {
        path: PathBuf,
        folder: &'static str,
        target: &'static str,
    },
    #[error("cannot load {}: {detail}", path.display())]
    Library { path: PathBuf, detail: String },
    #[error("{} does not export {function}: {detail}", path.display())]
    MissingFunction {
        path: PathBuf,
        function: &'static str,
        detail: String,
    },
    #[error("the FMU has no variable `{0}`")]
    NoVariable(String),
    #[error("{0:?} holds a NUL byte, which no FMI string can carry")]
    Nul(String),
    #[error("fmi2Instantiate failed{why}")]
    Instantiate { why: String },
    /// A call returned Discard, Error, Fatal, Pending or a value outside FMI's.
    #[error("{call} returned {status}{why}")]
    Call {
        call: String,
        status: &'static str,
        /// The instance's last logged messages, `: `-prefixed, or empty.
        why: String,
    },
}

/// Why a run could not start, or stopped before its end.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("{count} legs: one runner serves up to {MAX_LEGS}")]
    TooManyLegs { count: usize },
    #[error(transparent)]
    LegName(#[from] InvalidLegName),
    #[error("leg `{0}` is named twice")]
    LegNamedTwice(LegName),
    #[error("{0} (build it with `cargo xtask fmu`, or give --fmu PATH)")]
    Load(Box<FmuError>),
    /// No `--fmu`, and no FMU in any of the places looked ([`crate::locate`]).
    #[error(
        "no FMU: none given with --fmu PATH, and no {} in {}. Build it with `cargo xtask fmu`, or install a bundle",
        crate::locate::FMU_NAME,
        looked.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
    )]
    NoFmu { looked: Vec<std::path::PathBuf> },
    #[error("--set {text}: {why}")]
    Set { text: String, why: String },
    #[error("--duration {0}: use more than 0 and at most a day")]
    Duration(f64),
    #[error("--spin-us {spin_us}: use less than the period ({period_us} µs)")]
    Spin { spin_us: u64, period_us: u64 },
    /// Instantiating or initializing a leg's instance, or reading its settings.
    #[error("leg `{leg}`: {source}")]
    Setup { leg: LegName, source: Box<FmuError> },
    /// The FMU refused a `--set` start value.
    #[error("leg `{leg}`: {name} = {value}: {source}")]
    StartValue {
        leg: LegName,
        name: String,
        value: String,
        source: Box<FmuError>,
    },
    /// The iceoryx2 side: a node, a service or a port refused.
    #[error(transparent)]
    Ipc(#[from] quadleg_ipc::SetupError),
    /// A port failed while running: receiving the states or sending a command.
    #[error("leg `{leg}`: {action}: {detail}")]
    Port {
        leg: LegName,
        action: &'static str,
        detail: String,
    },
    #[error("leg `{leg}`: another controller already sends commands on {service}")]
    SecondController { leg: LegName, service: String },
    #[error("stopped by a signal before the plant was found")]
    StoppedBeforePlant,
    #[error(
        "no real-time plant serves leg `{leg}` (waited {waited_s} s): start `quadleg-plant --real-time --leg {leg}`"
    )]
    NoPlant { leg: LegName, waited_s: u64 },
    #[error(
        "the plant of leg `{leg}` has already run (its clock is at k = {k}): a plant serves one run; restart `quadleg-plant --real-time`"
    )]
    PlantAlreadyRan { leg: LegName, k: u64 },
    #[error(
        "leg `{leg}`: the plant's period is {plant_s} s but the FMU's control_period is {fmu_s} s; give both the same (--set control_period=… or quadleg-plant --period …)"
    )]
    PeriodMismatch {
        leg: LegName,
        plant_s: f64,
        fmu_s: f64,
    },
    #[error(
        "leg `{leg}` is served on another clock than leg `{first}`: serve every leg of one runner from one `quadleg-plant --real-time`"
    )]
    TwoClocks { leg: LegName, first: LegName },
    #[error("leg `{leg}`: the plant speaks protocol {plant}, this runner {REALTIME_VERSION}")]
    Protocol { leg: LegName, plant: u32 },
    #[error("leg `{leg}`: the plant reports that its dynamics diverged at t = {t} s")]
    Diverged { leg: LegName, t: f64 },
    #[error(
        "leg `{leg}` at t = {t} s: the plant's clock went back from period {from} to {to}: was it restarted?; every leg was sent the safe command"
    )]
    ClockWentBack {
        leg: LegName,
        t: f64,
        from: u64,
        to: u64,
    },
    /// The FMU failed a step: the run stops and every leg gets the safe command.
    #[error("leg `{leg}` at t = {t} s: {source}; every leg was sent the safe command")]
    Step {
        leg: LegName,
        t: f64,
        source: Box<FmuError>,
    },
    #[error(
        "no state from the plant of leg `{leg}` for {timeout_s} s: the plant stopped or stalled; stopping"
    )]
    PlantStalled { leg: LegName, timeout_s: f64 },
    #[error("{}: {source}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
}
