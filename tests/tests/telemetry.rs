//! Telemetry from the FMU over iceoryx2, read by a subscriber in this process, with
//! the plant in its own `quadleg-plant` process.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use iceoryx2::prelude::*;
use quadleg_fmi::fmi2::ffi::Status;
use quadleg_ipc::node::{Role, node, service_name};
use quadleg_ipc::telemetry::{open_service, shortfall, subscriber_buffer};
use quadleg_msgs::Telemetry;
use quadleg_msgs::names::{LegName, Services};
use quadleg_msgs::settings::telemetry::SUBSCRIBER_BUFFER;
use quadleg_testkit::host::{Instance, vr};
use quadleg_testkit::process::{PlantProcess, sibling_binary};

fn unique_leg(tag: &str) -> LegName {
    LegName::new(&quadleg_testkit::process::unique_leg(tag)).unwrap()
}

const OUTPUTS: [&str; 10] = [
    "q[1]",
    "q[2]",
    "q[3]",
    "tau[1]",
    "tau[2]",
    "tau[3]",
    "e[3]",
    "Kd[1]",
    "rmse_norm",
    "energy",
];

/// Runs `steps` 1-ms steps of ATJ, paced at real time when `paced`; returns the
/// outputs after each. `before_free` runs while the FMU's publisher still exists.
fn run_fmu(
    leg: &LegName,
    plant: i32,
    telemetry: bool,
    steps: u32,
    paced: bool,
    before_free: &mut dyn FnMut(),
) -> Vec<[f64; 10]> {
    let fmu = Instance::new("telemetry-test").unwrap();
    fmu.set_integer("plant", plant).unwrap();
    fmu.set_string("leg", leg.as_str()).unwrap();
    fmu.set_boolean("telemetry", telemetry).unwrap();
    let fmu = fmu.start().unwrap();
    let vrs = OUTPUTS.map(vr);
    let start = Instant::now();
    let rows = (0..steps)
        .map(|k| {
            if paced {
                std::thread::sleep(
                    (start + Duration::from_millis(u64::from(k)))
                        .saturating_duration_since(Instant::now()),
                );
            }
            fmu.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
            let mut out = [0.0; 10];
            fmu.get_reals(&vrs, &mut out).unwrap();
            out
        })
        .collect();
    before_free();
    rows
}

fn as_row(t: &Telemetry) -> [f64; 10] {
    [
        t.q[0],
        t.q[1],
        t.q[2],
        t.tau[0],
        t.tau[1],
        t.tau[2],
        t.e[2],
        t.kd[0],
        t.rmse_norm,
        t.energy,
    ]
}

#[test]
fn every_tick_arrives_in_order_with_the_fmus_values() {
    let leg = unique_leg("tel");
    let _plant = PlantProcess::start(&sibling_binary("quadleg-plant"), &[leg.as_str()]).unwrap();
    let (done, ready) = (
        Arc::new(AtomicBool::new(false)),
        Arc::new(AtomicBool::new(false)),
    );
    let received = Arc::new(Mutex::new(Vec::new()));
    let reader = {
        let (leg, done, received, ready) =
            (leg.clone(), done.clone(), received.clone(), ready.clone());
        std::thread::spawn(move || {
            let node = node::<ipc::Service>("telemetry-reader", Role::Guest).unwrap();
            let service = open_service(&node, &leg).unwrap();
            let sub = service
                .subscriber_builder()
                .buffer_size(256)
                .create()
                .unwrap();
            ready.store(true, Ordering::SeqCst);
            loop {
                let finished = done.load(Ordering::SeqCst);
                while let Some(s) = sub.receive().unwrap() {
                    received.lock().unwrap().push(*s);
                }
                if finished {
                    break;
                }
                std::thread::yield_now();
            }
        })
    };
    while !ready.load(Ordering::SeqCst) {
        std::thread::yield_now();
    }
    // Paced at 1 kHz, as on a robot: the reader must keep up, and does.
    let rows = run_fmu(&leg, 3, false, 3000, true, &mut || {});
    done.store(true, Ordering::SeqCst);
    reader.join().unwrap();
    let got = received.lock().unwrap();
    assert_eq!(got.len(), 3000, "one sample per tick");
    for (i, (t, row)) in got.iter().zip(&rows).enumerate() {
        assert_eq!((t.seq, t.tick), (i as u64, i as u64 + 1), "no gaps");
        assert_eq!(
            (t.version, t.controller),
            (quadleg_msgs::TELEMETRY_VERSION, 3)
        );
        assert_eq!(
            &as_row(t),
            row,
            "sample {i} equals the FMU's outputs after step {i}"
        );
    }
}

#[test]
fn a_subscriber_that_never_reads_changes_nothing() {
    let leg = unique_leg("slow");
    let node = node::<ipc::Service>("stuck-reader", Role::Guest).unwrap();
    let service = open_service(&node, &leg).unwrap();
    let stuck = service
        .subscriber_builder()
        .buffer_size(16)
        .create()
        .unwrap();
    let mut kept = Vec::new();
    let with = run_fmu(&leg, 1, true, 1000, false, &mut || {
        while let Some(s) = stuck.receive().unwrap() {
            kept.push(s.seq);
        }
    });
    let without = run_fmu(&unique_leg("none"), 1, false, 1000, false, &mut || {});
    assert_eq!(
        with, without,
        "the loop's results do not depend on telemetry"
    );
    // The subscriber kept only the newest samples; the rest were overwritten, not waited for.
    assert_eq!(kept, (984..1000).collect::<Vec<u64>>());
}

#[test]
fn a_reader_that_joins_late_gets_the_samples_it_missed() {
    // As the bridge does: it discovers a leg up to 100 ms after its run began.
    let leg = unique_leg("late");
    let fmu = Instance::new("late").unwrap();
    fmu.set_boolean("telemetry", true).unwrap();
    fmu.set_string("leg", leg.as_str()).unwrap();
    let fmu = fmu.start().unwrap();
    for k in 0..100 {
        fmu.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
    }
    let node = node::<ipc::Service>("late-reader", Role::Guest).unwrap();
    let service = open_service(&node, &leg).unwrap();
    let late = service.subscriber_builder().create().unwrap();
    fmu.do_step(0.1, 1e-3).unwrap(); // history is delivered with the next sample
    let mut seqs = Vec::new();
    while let Some(s) = late.receive().unwrap() {
        seqs.push(s.seq);
    }
    assert_eq!(seqs, (0..=100).collect::<Vec<u64>>());
}

#[test]
fn a_service_made_with_the_earlier_settings_is_opened_and_the_shortfall_noted() {
    let node = node::<ipc::Service>("earlier-peer", Role::Guest).unwrap();
    // One this build made has everything.
    let ours = unique_leg("ours");
    let made = open_service(&node, &ours).unwrap();
    assert_eq!(shortfall(&ours, &made), None);
    assert_eq!(subscriber_buffer(&made), SUBSCRIBER_BUFFER);

    // A peer written from the earlier docs/ipc.md: buffer and history 256.
    let leg = unique_leg("earlier");
    let earlier = node
        .service_builder(&service_name(&Services::of(&leg).telemetry).unwrap())
        .publish_subscribe::<Telemetry>()
        .enable_safe_overflow(true)
        .subscriber_max_buffer_size(256)
        .history_size(256)
        .max_subscribers(8)
        .max_publishers(4)
        .max_nodes(16)
        .create()
        .unwrap();
    let sub = earlier
        .subscriber_builder()
        .buffer_size(256)
        .create()
        .unwrap();
    let opened = open_service(&node, &leg).unwrap();
    let note = shortfall(&leg, &opened).expect("the shortfall is said");
    assert!(
        note.contains("a history of 256 (this build makes 2048)")
            && note.contains("subscriber buffers of 256 (this build makes 2048)")
            && !note.contains("room for"),
        "{note}"
    );
    assert_eq!(
        subscriber_buffer(&opened),
        256,
        "a bridge asks what it can get"
    );

    // The FMU opens it, says so with a warning, and every tick's sample arrives.
    let fmu = Instance::new("earlier").unwrap();
    fmu.set_boolean("telemetry", true).unwrap();
    fmu.set_string("leg", leg.as_str()).unwrap();
    let (fmu, status) = fmu.start_status().unwrap();
    assert_eq!(status, Status::Warning, "the smaller history is noted");
    let mut seqs = Vec::new();
    for k in 0..600 {
        fmu.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
        while let Some(s) = sub.receive().unwrap() {
            seqs.push(s.seq);
        }
    }
    assert_eq!(seqs, (0..600).collect::<Vec<u64>>());
}
