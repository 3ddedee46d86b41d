//! Load generator for the bridge benchmarks (`tests/python/bench_bridge.py`).
//!
//! - `source LEG RATE SECONDS`: publishes telemetry on LEG at RATE samples per
//!   second, each stamped in `t` with CLOCK_MONOTONIC at publication, so that a
//!   subscriber on this machine can measure end-to-end latency.
//! - `loop LEG TICKS`: a control loop at 1 kHz, as on a robot, against
//!   `quadleg-plant --leg LEG`, publishing telemetry every tick as the FMU does;
//!   prints its round-trip percentiles.
//! - `zenoh LEG PORT RATE SECONDS`: the anchor without iceoryx2 or the bridge: a
//!   bare zenoh peer on `tcp/127.0.0.1:PORT` puts one stamped record per message
//!   on `quadleg/LEG/telemetry`, at RATE.

use std::time::{Duration, Instant};

use quadleg_ipc::client::{PlantLink, WaitPolicy};
use quadleg_ipc::params::params_of;
use quadleg_ipc::telemetry::TelemetryPublisher;
use quadleg_leg::{Leg, PlantConfig};
use quadleg_msgs::Telemetry;
use quadleg_msgs::names::LegName;

fn monotonic() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid out-pointer to one timespec.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

fn source(leg: &LegName, rate: f64, seconds: f64) {
    let mut publisher = TelemetryPublisher::new(leg).unwrap();
    let n = (rate * seconds) as u64;
    let period = Duration::from_secs_f64(1.0 / rate);
    // Give the bridge time to discover the leg before the first sample.
    std::thread::sleep(Duration::from_millis(500));
    let start = Instant::now();
    for k in 0..n {
        let due = start + period * k as u32;
        while Instant::now() < due {
            std::hint::spin_loop();
        }
        publisher
            .publish(Telemetry {
                tick: k,
                t: monotonic(),
                ..Telemetry::default()
            })
            .unwrap();
    }
    println!(
        "published {n} samples in {:.3} s",
        start.elapsed().as_secs_f64()
    );
    std::thread::sleep(Duration::from_millis(500));
}

/// A zenoh peer on loopback only, as the bridge's defaults.
fn zenoh_anchor(leg: &LegName, port: u16, rate: f64, seconds: f64) {
    use zenoh::Wait;
    let mut c = zenoh::Config::default();
    for (key, value) in [
        ("mode", r#""peer""#.to_string()),
        ("listen/endpoints", format!(r#"["tcp/127.0.0.1:{port}"]"#)),
        ("connect/endpoints", "[]".to_string()),
        ("scouting/multicast/enabled", "false".to_string()),
        ("scouting/gossip/enabled", "false".to_string()),
    ] {
        c.insert_json5(key, &value).unwrap();
    }
    let session = zenoh::open(c).wait().unwrap();
    let publisher = session
        .declare_publisher(format!("quadleg/{leg}/telemetry"))
        .congestion_control(zenoh::qos::CongestionControl::Drop)
        .express(std::env::var_os("EXPRESS").is_some())
        .wait()
        .unwrap();
    // Ready: the benchmark connects its subscriber now.
    println!("ready");
    std::thread::sleep(Duration::from_millis(1500));
    let n = (rate * seconds) as u64;
    let period = Duration::from_secs_f64(1.0 / rate);
    let start = Instant::now();
    for k in 0..n {
        let due = start + period * k as u32;
        while Instant::now() < due {
            std::hint::spin_loop();
        }
        // One record of the bridge's layout: seq at byte 8, t at byte 24.
        let mut record = vec![0u8; 264];
        record[8..16].copy_from_slice(&k.to_le_bytes());
        record[24..32].copy_from_slice(&monotonic().to_le_bytes());
        publisher.put(record).wait().unwrap();
    }
    println!(
        "published {n} samples in {:.3} s",
        start.elapsed().as_secs_f64()
    );
    std::thread::sleep(Duration::from_millis(500));
}

fn control_loop(leg: &LegName, ticks: usize) {
    let mut link = PlantLink::connect(leg, WaitPolicy::default()).unwrap();
    let mut publisher = TelemetryPublisher::new(leg).unwrap();
    link.configure(params_of(&Leg::default(), &PlantConfig::default()))
        .unwrap();
    let q0 = [0.0, -2.9, 0.8];
    link.reset(q0, [0.0; 3], 0.0).unwrap();
    std::thread::sleep(Duration::from_millis(300));
    let mut times = Vec::with_capacity(ticks);
    let begin = Instant::now();
    for k in 0..ticks {
        // 1 kHz: sleep to just before the tick, then spin to it.
        let due = begin + Duration::from_millis(k as u64);
        if let Some(rest) = due
            .checked_duration_since(Instant::now())
            .and_then(|d| d.checked_sub(Duration::from_micros(100)))
        {
            std::thread::sleep(rest);
        }
        while Instant::now() < due {
            std::hint::spin_loop();
        }
        if k % 2000 == 0 {
            link.reset(q0, [0.0; 3], 0.0).unwrap();
        }
        let start = Instant::now();
        let r = link.step([0.01, -0.02, 0.01], 1e-3).unwrap();
        times.push(start.elapsed());
        publisher
            .publish(Telemetry {
                tick: k as u64,
                t: r.t,
                q: r.q,
                qd: r.qd,
                ..Telemetry::default()
            })
            .unwrap();
    }
    times.sort();
    let pick = |p: f64| times[((times.len() - 1) as f64 * p) as usize].as_secs_f64() * 1e6;
    println!(
        "round trip p50 {:.2} us p99 {:.2} us max {:.1} us over {ticks} ticks",
        pick(0.5),
        pick(0.99),
        pick(1.0)
    );
}

fn main() {
    quadleg_ipc::node::quiet_logs();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let leg = LegName::new(args.get(1).expect("usage: source|loop LEG ...")).unwrap();
    match args[0].as_str() {
        "source" => source(&leg, args[2].parse().unwrap(), args[3].parse().unwrap()),
        "loop" => control_loop(&leg, args[2].parse().unwrap()),
        "zenoh" => zenoh_anchor(
            &leg,
            args[2].parse().unwrap(),
            args[3].parse().unwrap(),
            args[4].parse().unwrap(),
        ),
        other => panic!("unknown mode {other}"),
    }
}
