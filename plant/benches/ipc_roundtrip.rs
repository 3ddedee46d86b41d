//! Lock-step round trips over iceoryx2, in one run: the bare publish-subscribe pair,
//! bare request-response, and the FMU's own client (`PlantLink`) against a real
//! `quadleg-plant`, all with the contract's payloads. Prints p50, p99 and max.
//!
//! `cargo bench -p quadleg-plant --bench ipc_roundtrip`

use std::process::{Child, Command};
use std::time::{Duration, Instant};

use iceoryx2::prelude::*;
use quadleg_ipc::client::{PlantLink, WaitPolicy};
use quadleg_ipc::node::{Role, node, quiet_logs};
use quadleg_ipc::params::params_of;
use quadleg_leg::{Leg, PlantConfig};
use quadleg_msgs::{LegName, PlantRequest, PlantResponse};

const WARMUP: usize = 5_000;
const SAMPLES: usize = 50_000;
const ROLE: &str = "QUADLEG_BENCH_ECHO";

fn names(tag: &str) -> (String, String) {
    (
        format!("quadleg-bench/{tag}/ping"),
        format!("quadleg-bench/{tag}/pong"),
    )
}

/// The far side of the bare patterns: answer every request until told to stop.
fn echo(role: &str) -> Result<(), String> {
    let (pattern, tag) = role.split_once(':').ok_or("bad role")?;
    let node =
        node::<ipc::Service>("quadleg-bench-echo", Role::Owner).map_err(|e| e.to_string())?;
    let (ping, pong) = names(tag);
    let deadline = Instant::now() + Duration::from_secs(120);
    match pattern {
        "pubsub" => {
            let rx = node
                .service_builder(&ping.as_str().try_into().unwrap())
                .publish_subscribe::<PlantRequest>()
                .open_or_create()
                .map_err(|e| format!("{e:?}"))?;
            let tx = node
                .service_builder(&pong.as_str().try_into().unwrap())
                .publish_subscribe::<PlantResponse>()
                .open_or_create()
                .map_err(|e| format!("{e:?}"))?;
            let sub = rx
                .subscriber_builder()
                .create()
                .map_err(|e| format!("{e:?}"))?;
            let publ = tx
                .publisher_builder()
                .create()
                .map_err(|e| format!("{e:?}"))?;
            while Instant::now() < deadline {
                if let Some(req) = sub.receive().map_err(|e| format!("{e:?}"))? {
                    if req.kind == 99 {
                        return Ok(());
                    }
                    publ.send_copy(PlantResponse {
                        seq: req.seq,
                        ..Default::default()
                    })
                    .map_err(|e| format!("{e:?}"))?;
                }
            }
        }
        "reqresp" => {
            let rr = node
                .service_builder(&ping.as_str().try_into().unwrap())
                .request_response::<PlantRequest, PlantResponse>()
                .open_or_create()
                .map_err(|e| format!("{e:?}"))?;
            let server = rr.server_builder().create().map_err(|e| format!("{e:?}"))?;
            while Instant::now() < deadline {
                if let Some(req) = server.receive().map_err(|e| format!("{e:?}"))? {
                    if req.kind == 99 {
                        return Ok(());
                    }
                    req.send_copy(PlantResponse {
                        seq: req.seq,
                        ..Default::default()
                    })
                    .map_err(|e| format!("{e:?}"))?;
                }
            }
        }
        _ => return Err("bad role".into()),
    }
    Ok(())
}

fn spawn(env: (&str, String), args: &[&str], program: &std::path::Path) -> Child {
    Command::new(program)
        .args(args)
        .env(env.0, env.1)
        .spawn()
        .expect("spawn")
}

fn report(name: &str, mut d: Vec<Duration>) -> Duration {
    d.sort();
    let pick = |p: f64| d[((d.len() - 1) as f64 * p) as usize];
    let (p50, p99, max) = (pick(0.5), pick(0.99), *d.last().unwrap());
    println!(
        "{name:<48} p50 {:>7.2} µs   p99 {:>7.2} µs   max {:>8.1} µs   ({} round trips)",
        us(p50),
        us(p99),
        us(max),
        d.len()
    );
    p50
}

fn us(d: Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

fn bench_pubsub(tag: &str) -> Vec<Duration> {
    let node = node::<ipc::Service>("quadleg-bench-client", Role::Guest).unwrap();
    let (ping, pong) = names(tag);
    let tx = node
        .service_builder(&ping.as_str().try_into().unwrap())
        .publish_subscribe::<PlantRequest>()
        .open_or_create()
        .unwrap();
    let rx = node
        .service_builder(&pong.as_str().try_into().unwrap())
        .publish_subscribe::<PlantResponse>()
        .open_or_create()
        .unwrap();
    let publ = tx.publisher_builder().create().unwrap();
    let sub = rx.subscriber_builder().create().unwrap();
    let child = spawn(
        (ROLE, format!("pubsub:{tag}")),
        &[],
        &std::env::current_exe().unwrap(),
    );
    while tx.dynamic_config().number_of_subscribers() == 0
        || rx.dynamic_config().number_of_publishers() < 1
    {
        std::thread::sleep(Duration::from_millis(5));
    }
    std::thread::sleep(Duration::from_millis(50));
    let mut out = Vec::with_capacity(SAMPLES);
    for i in 0..(WARMUP + SAMPLES) as u64 {
        let start = Instant::now();
        publ.send_copy(PlantRequest {
            seq: i,
            ..Default::default()
        })
        .unwrap();
        loop {
            if let Some(r) = sub.receive().unwrap()
                && r.seq == i
            {
                break;
            }
        }
        if i as usize >= WARMUP {
            out.push(start.elapsed());
        }
    }
    publ.send_copy(PlantRequest {
        kind: 99,
        ..Default::default()
    })
    .unwrap();
    wait(child);
    out
}

fn bench_reqresp(tag: &str) -> Vec<Duration> {
    let node = node::<ipc::Service>("quadleg-bench-client", Role::Guest).unwrap();
    let (ping, _) = names(tag);
    let rr = node
        .service_builder(&ping.as_str().try_into().unwrap())
        .request_response::<PlantRequest, PlantResponse>()
        .open_or_create()
        .unwrap();
    let client = rr.client_builder().create().unwrap();
    let child = spawn(
        (ROLE, format!("reqresp:{tag}")),
        &[],
        &std::env::current_exe().unwrap(),
    );
    while rr.dynamic_config().number_of_servers() == 0 {
        std::thread::sleep(Duration::from_millis(5));
    }
    std::thread::sleep(Duration::from_millis(50));
    let mut out = Vec::with_capacity(SAMPLES);
    for i in 0..(WARMUP + SAMPLES) as u64 {
        let start = Instant::now();
        let pending = client
            .send_copy(PlantRequest {
                seq: i,
                ..Default::default()
            })
            .unwrap();
        loop {
            if pending.receive().unwrap().is_some() {
                break;
            }
        }
        if i as usize >= WARMUP {
            out.push(start.elapsed());
        }
    }
    let _ = client
        .send_copy(PlantRequest {
            kind: 99,
            ..Default::default()
        })
        .unwrap();
    wait(child);
    out
}

fn wait(mut child: Child) {
    for _ in 0..200 {
        if child.try_wait().unwrap().is_some() {
            return;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let _ = child.kill();
    let _ = child.wait();
}

/// The FMU's client against a real plant process: RESET requests (transport and a
/// trivial answer), and STEP requests of one 1-ms control period (10 RK4 substeps).
fn bench_link(tag: &str) -> (Vec<Duration>, Vec<Duration>) {
    let leg = LegName::new(&format!("bench{tag}")).unwrap();
    let mut plant = Command::new(env!("CARGO_BIN_EXE_quadleg-plant"))
        .args(["--leg", leg.as_str()])
        .spawn()
        .expect("quadleg-plant");
    let started = Instant::now();
    let mut link = loop {
        match PlantLink::connect(
            &leg,
            WaitPolicy {
                spin: Duration::from_millis(1),
                timeout: Duration::from_secs(1),
            },
        ) {
            Ok(l) => break l,
            Err(_) if started.elapsed() < Duration::from_secs(10) => {
                std::thread::sleep(Duration::from_millis(20))
            }
            Err(e) => panic!("{e}"),
        }
    };
    link.configure(params_of(&Leg::default(), &PlantConfig::default()))
        .unwrap();
    let q0 = [0.0, -2.9, 0.8];
    let mut resets = Vec::with_capacity(SAMPLES);
    for i in 0..WARMUP + SAMPLES {
        let start = Instant::now();
        link.reset(q0, [0.0; 3], 0.0).unwrap();
        if i >= WARMUP {
            resets.push(start.elapsed());
        }
    }
    let mut steps = Vec::with_capacity(SAMPLES);
    for i in 0..WARMUP + SAMPLES {
        if i % 2000 == 0 {
            link.reset(q0, [0.0; 3], 0.0).unwrap();
        }
        let start = Instant::now();
        link.step([0.01, -0.02, 0.01], 1e-3).unwrap();
        if i >= WARMUP {
            steps.push(start.elapsed());
        }
    }
    drop(link);
    // SAFETY: kill only sends a signal, to the child this function started.
    unsafe { libc::kill(plant.id() as i32, libc::SIGTERM) };
    let _ = plant.wait();
    (resets, steps)
}

/// One telemetry sample published, with iceoryx2's loan API (what
/// `TelemetryPublisher` does) and with `send_copy`, in the same run and service.
fn bench_telemetry_sends(tag: &str) -> (Vec<Duration>, Vec<Duration>) {
    use quadleg_ipc::telemetry::open_service;
    use quadleg_msgs::Telemetry;
    let leg = LegName::new(&format!("sends{tag}")).unwrap();
    let node = node::<ipc_threadsafe::Service>("quadleg-bench-sends", Role::Guest).unwrap();
    let service = open_service(&node, &leg).unwrap();
    let publisher = service
        .publisher_builder()
        .backpressure_strategy(BackpressureStrategy::DiscardData)
        .create()
        .unwrap();
    let _reader = service.subscriber_builder().create().unwrap();
    let sample = Telemetry::default();
    let (mut loaned, mut copied) = (Vec::new(), Vec::new());
    for round in 0..20 {
        for _ in 0..5_000 {
            let start = Instant::now();
            let slot = publisher.loan_uninit().unwrap();
            slot.write_payload(sample).send().unwrap();
            let loan = start.elapsed();
            let start = Instant::now();
            publisher.send_copy(sample).unwrap();
            let copy = start.elapsed();
            if round > 0 {
                loaned.push(loan);
                copied.push(copy);
            }
        }
    }
    (loaned, copied)
}

fn main() {
    quiet_logs();
    if let Ok(role) = std::env::var(ROLE) {
        if let Err(e) = echo(&role) {
            eprintln!("echo: {e}");
            std::process::exit(1);
        }
        return;
    }
    if std::env::args().any(|a| a == "--list" || a == "--test") {
        return; // cargo test --benches / criterion-style probes: nothing to list
    }
    let tag = format!("{}", std::process::id());
    println!(
        "iceoryx2 lock-step round trips, PlantRequest ({} B) → PlantResponse ({} B), spin mode",
        size_of::<PlantRequest>(),
        size_of::<PlantResponse>()
    );
    let pubsub = report("bare publish-subscribe pair (ipc)", bench_pubsub(&tag));
    let reqresp = report(
        "bare request-response (ipc)",
        bench_reqresp(&format!("{tag}rr")),
    );
    let (resets, steps) = bench_link(&tag);
    let link = report("PlantLink → quadleg-plant, RESET (transport)", resets);
    report("PlantLink → quadleg-plant, STEP (1 ms, 10 RK4)", steps);
    let (loaned, copied) = bench_telemetry_sends(&tag);
    println!(
        "one Telemetry sample ({} B) published, alternating in one run:",
        size_of::<quadleg_msgs::Telemetry>()
    );
    report("  loan_uninit + write_payload + send (zero-copy)", loaned);
    report("  send_copy", copied);
    let best = pubsub.min(reqresp);
    println!(
        "client p50 / faster bare pattern p50 = {:.2} (target ≤ 1.3)",
        link.as_secs_f64() / best.as_secs_f64()
    );
}
