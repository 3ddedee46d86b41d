//! `quadleg-bridge`: finds every leg's iceoryx2 telemetry as it appears and
//! republishes it over zenoh, read-only, on `quadleg/<leg>/telemetry`, with a status
//! queryable and liveliness per leg. It can also record every sample into a ROS 2
//! bag (`--record`) and serve the Foxglove live view (`--foxglove`).

mod error;
mod leg;
mod live;
mod record;
mod ros2;
mod settings;
mod tap;
mod wire;

use std::collections::BTreeMap;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use clap::Parser;
use iceoryx2::port::listener::ListenerWaitError;
use iceoryx2::prelude::*;
use iceoryx2::service::static_config::messaging_pattern::MessagingPattern as Pattern;
use quadleg_ipc::{SetupError, node};
use quadleg_msgs::Telemetry;
use quadleg_msgs::names::{LegName, Services, TELEMETRY_WAKE};
use zenoh::Wait;

use error::BridgeError;
use leg::{BridgedLeg, Rate};
use quadleg_ipc::telemetry::{open_wake, wake};
use tap::Taps;

/// The longest the bridge sleeps without a wake-up.
const TICK: Duration = Duration::from_millis(10);
/// How often it looks for legs without an announcement (one that started before it).
const RESCAN: Duration = Duration::from_secs(1);

#[derive(Parser)]
#[command(
    name = "quadleg-bridge",
    version,
    about = "Republish quadleg telemetry from iceoryx2 over zenoh (read-only)"
)]
struct Cli {
    /// Listen on tcp/127.0.0.1:PORT (ignored with --config).
    #[arg(long, default_value_t = settings::DEFAULT_PORT)]
    port: u16,
    /// A zenoh JSON5 config file that replaces the loopback defaults (multi-host,
    /// router, TLS, ACL); a bare name that is no file here is looked for in the
    /// installed bundle's share/quadleg/zenoh/ (robot.json5, robot-tls.json5).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Publish every Nth sample only.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    decimate: u64,
    /// Exactly N samples per zenoh message (a partial batch waits --flush-ms). The
    /// default, 1, batches adaptively: whatever is waiting goes out as one message.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=1024))]
    batch: u64,
    /// The most samples in one adaptive message; the default, 240, fills one
    /// 64-KiB zenoh batch without fragmenting.
    #[arg(long, default_value_t = 240, value_parser = clap::value_parser!(u64).range(1..=4096))]
    max_batch: u64,
    /// Send a partial fixed-size batch after this many milliseconds.
    #[arg(long, default_value_t = 10)]
    flush_ms: u64,
    /// Also record every sample of every leg into FILE, an MCAP file that is a
    /// ROS 2 bag; finished cleanly on SIGINT or SIGTERM.
    #[arg(long, value_name = "FILE.mcap")]
    record: Option<PathBuf>,
    /// Serve the live view over the Foxglove WebSocket protocol on ADDR
    /// (127.0.0.1:8765 when given without one; port 0 picks a free port).
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = live::DEFAULT_ADDR)]
    foxglove: Option<SocketAddr>,
    /// Name each leg's TF frames `<leg>/<link>` rather than the URDF's `<link>`,
    /// in the recording and the live view (for several legs at once).
    #[arg(long)]
    tf_prefix: bool,
    /// Put every leg into the ROS 2 graph through the zenoh router at
    /// --ros2-router, on the wire --ros2-wire names (docs/ros2.md).
    #[arg(long)]
    ros2: bool,
    /// rmw-zenoh: as rmw_zenoh's nodes see it. ros2dds: for nodes on DDS,
    /// through zenoh-plugin-ros2dds in (or reached by) the router.
    #[arg(
        long,
        value_enum,
        value_name = "WIRE",
        default_value = "rmw-zenoh",
        requires = "ros2"
    )]
    ros2_wire: ros2::Wire,
    /// The zenoh router ROS 2's nodes connect to (rmw_zenoh's default).
    #[arg(
        long,
        value_name = "ENDPOINT",
        default_value = "tcp/127.0.0.1:7447",
        requires = "ros2"
    )]
    ros2_router: String,
    /// ROS_DOMAIN_ID of the ROS 2 view on rmw_zenoh's wire [default: 0]. On
    /// the DDS gateway's, its config sets the domain.
    #[arg(long, value_parser = clap::value_parser!(u32).range(0..=232), requires = "ros2")]
    domain: Option<u32>,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("quadleg-bridge: error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The legs whose telemetry service exists with the contract's payload type.
fn discover(config: &Config) -> Result<Vec<LegName>, BridgeError> {
    let mut legs = Vec::new();
    ipc::Service::list(config, |service| {
        let details = &service.static_details;
        if let (Some(leg), Pattern::PublishSubscribe(ps)) = (
            Services::leg_of_telemetry(details.name().as_str()),
            details.messaging_pattern(),
        ) {
            let ty = ps.message_type_details().payload.type_name().to_string();
            // SAFETY: type_name only reads a static string; it is unsafe because an
            // implementer could lie about layouts, which the derive does not.
            if ty == unsafe { <Telemetry as ZeroCopySend>::type_name() } {
                legs.push(leg);
            }
        }
        CallbackProgression::Continue
    })
    .map_err(SetupError::of("cannot list", "the iceoryx2 services"))?;
    Ok(legs)
}

fn run(cli: &Cli) -> Result<(), BridgeError> {
    // Before anything starts: a refused flag creates no file and no session.
    if cli.ros2_wire == ros2::Wire::Ros2dds && cli.domain.is_some() {
        return Err(BridgeError::Config(
            "--domain is rmw_zenoh's: with --ros2-wire ros2dds the gateway's config sets the DDS domain (plugins.ros2dds.domain, docs/ros2.md)".into(),
        ));
    }
    node::quiet_logs();
    let zconfig = match &cli.config {
        Some(path) => {
            let exe = std::env::current_exe().ok();
            settings::from_file(&settings::resolve(path, exe.as_deref()))?
        }
        None => settings::loopback(cli.port)?,
    };
    let session = zenoh::open(zconfig)
        .wait()
        .map_err(|e| BridgeError::Session(e.to_string()))?;
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(&stop)).map_err(|e| {
            BridgeError::Signal {
                signal,
                detail: e.to_string(),
            }
        })?;
    }
    let node = node::node::<ipc::Service>(
        &format!("quadleg-bridge-{}", std::process::id()),
        node::Role::Owner,
    )?;
    let rate = Rate {
        decimate: cli.decimate,
        batch: cli.batch as usize,
        max_batch: cli.max_batch as usize,
        flush: Duration::from_millis(cli.flush_ms),
    };
    // Publishers notify this event when they publish (SAMPLES) and when they start
    // (ANNOUNCED): the bridge sleeps on it instead of polling.
    let wake = open_wake(&node)?
        .listener_builder()
        .create()
        .map_err(SetupError::of("cannot listen on", TELEMETRY_WAKE))?;
    // The taps, started before the loop so that a bad path or a busy port fails now.
    let mut taps = Taps::default();
    let mut started = Vec::new();
    if let Some(path) = &cli.record {
        taps.push(record::start(path, cli.tf_prefix)?);
        started.push(format!("recording to {}", path.display()));
    }
    if cli.ros2 {
        let settings = ros2::Settings {
            wire: cli.ros2_wire,
            domain: cli.domain.unwrap_or(0),
            router: cli.ros2_router.clone(),
            prefix_frames: cli.tf_prefix,
        };
        taps.push(ros2::start(&settings)?);
        started.push(format!(
            "ROS 2 view ({}) through the router at {}",
            settings.wire.describe(settings.domain),
            cli.ros2_router
        ));
    }
    if let Some(addr) = cli.foxglove {
        let (tap, bound) = live::start(addr, cli.tf_prefix)?;
        taps.push(tap);
        started.push(format!("Foxglove live view on ws://{bound}"));
    }
    let mut legs: BTreeMap<LegName, BridgedLeg> = BTreeMap::new();
    let mut last_discovery = Instant::now() - Duration::from_secs(10);
    let mut last_gone_check = Instant::now();
    let where_ = cli
        .config
        .as_ref()
        .map_or(format!("tcp/127.0.0.1:{}", cli.port), |p| {
            p.display().to_string()
        });
    eprintln!(
        "quadleg-bridge: zenoh on {where_} (pid {}); stop with Ctrl-C",
        std::process::id()
    );
    for s in started {
        eprintln!("quadleg-bridge: {s}");
    }
    while !stop.load(Ordering::Relaxed) {
        let mut announced = false;
        // Sleep until a publisher wakes us; a partial fixed-size batch or the
        // stop flag is looked at within TICK.
        match wake.timed_wait(|a| announced |= a.id == wake::ANNOUNCED, TICK) {
            Ok(_) => {}
            // SIGINT or SIGTERM arrived while asleep: the stop flag is set.
            Err(ListenerWaitError::InterruptSignal) => continue,
            Err(e) => return Err(SetupError::new("cannot wait on", TELEMETRY_WAKE, e).into()),
        }
        if announced || last_discovery.elapsed() >= RESCAN {
            last_discovery = Instant::now();
            for leg in discover(node.config())? {
                if let std::collections::btree_map::Entry::Vacant(slot) = legs.entry(leg.clone()) {
                    match BridgedLeg::new(&node, &session, leg.clone()) {
                        Ok(b) => {
                            eprintln!("quadleg-bridge: leg `{leg}` appeared");
                            taps.appeared(b.name());
                            slot.insert(b);
                        }
                        Err(e) => eprintln!("quadleg-bridge: skipping leg `{leg}`: {e}"),
                    }
                }
            }
        }
        for b in legs.values_mut() {
            b.pump(&rate, &mut taps)?;
        }
        if last_gone_check.elapsed() >= Duration::from_millis(100) {
            last_gone_check = Instant::now();
            legs.retain(|leg, b| {
                let gone = b.gone(Duration::from_millis(500));
                if gone {
                    eprintln!("quadleg-bridge: leg `{leg}` is gone");
                }
                !gone
            });
        }
    }
    drop(legs);
    // Each tap finishes what it holds: the recording writes its summary and footer.
    let closed = taps.close();
    eprintln!("quadleg-bridge: stopped");
    closed
}
