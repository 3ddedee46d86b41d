//! Telemetry from the FMU over iceoryx2, read by a subscriber in this process, with
//! the plant in its own `quadleg-plant` process.

use std::ffi::{CStr, CString, c_void};
use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use iceoryx2::prelude::*;
use quadleg::fmi2::Model;
use quadleg::fmi2::ffi::{
    CallbackFunctions, Component, ComponentEnvironment, FmiString, Logger, Status, ValueReference,
};
use quadleg::model::LegController;
use quadleg_plant::ipc::names::LegName;
use quadleg_plant::ipc::node::node;
use quadleg_plant::ipc::telemetry::open_service;

unsafe extern "C" {
    fn fmi2Instantiate(
        name: FmiString,
        kind: i32,
        guid: FmiString,
        res: FmiString,
        cb: *const CallbackFunctions,
        visible: i32,
        logging: i32,
    ) -> Component;
    fn fmi2FreeInstance(c: Component);
    fn fmi2SetupExperiment(
        c: Component,
        tol_defined: i32,
        tol: f64,
        start: f64,
        stop_defined: i32,
        stop: f64,
    ) -> Status;
    fn fmi2EnterInitializationMode(c: Component) -> Status;
    fn fmi2ExitInitializationMode(c: Component) -> Status;
    fn fmi2DoStep(c: Component, t: f64, h: f64, no_prior: i32) -> Status;
    fn fmi2GetReal(c: Component, vr: *const ValueReference, n: usize, v: *mut f64) -> Status;
    fn fmi2SetInteger(c: Component, vr: *const ValueReference, n: usize, v: *const i32) -> Status;
    fn fmi2SetBoolean(c: Component, vr: *const ValueReference, n: usize, v: *const i32) -> Status;
    fn fmi2SetString(
        c: Component,
        vr: *const ValueReference,
        n: usize,
        v: *const FmiString,
    ) -> Status;
}

unsafe extern "C" fn print(
    _: ComponentEnvironment,
    _: FmiString,
    _: Status,
    _: FmiString,
    m: FmiString,
) {
    eprintln!("FMU: {}", unsafe { CStr::from_ptr(m) }.to_string_lossy());
}

fn vr(name: &str) -> ValueReference {
    LegController::info()
        .variables
        .iter()
        .find(|v| v.name == name)
        .expect(name)
        .value_reference
}

fn unique_leg(tag: &str) -> LegName {
    static N: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
    LegName::new(&format!(
        "{tag}{}x{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ))
    .unwrap()
}

/// `quadleg-plant`, built next to this test binary by `cargo test --workspace`.
fn plant_binary() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().and_then(|d| d.parent()).unwrap();
    let bin = dir.join("quadleg-plant");
    assert!(
        bin.is_file(),
        "{} is missing: build it with `cargo build -p quadleg-plant`",
        bin.display()
    );
    bin
}

/// A plant process this test started; stopped by its PID.
struct PlantProcess(Child);

impl PlantProcess {
    fn start(leg: &LegName) -> Self {
        let mut child = Command::new(plant_binary())
            .args(["--leg", leg.as_str()])
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut line = String::new();
        BufReader::new(child.stderr.as_mut().unwrap())
            .read_line(&mut line)
            .unwrap();
        assert!(line.contains("serving"), "{line}");
        Self(child)
    }
}

impl Drop for PlantProcess {
    fn drop(&mut self) {
        unsafe { libc::kill(self.0.id() as i32, libc::SIGTERM) };
        let _ = self.0.wait();
    }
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

/// Runs `steps` 1-ms steps, paced at real time when `paced`; returns the outputs
/// after each. `before_free` runs while the FMU's publisher still exists.
fn run_fmu(
    leg: &LegName,
    plant: i32,
    telemetry: bool,
    steps: u32,
    paced: bool,
    before_free: &mut dyn FnMut(),
) -> Vec<[f64; 10]> {
    let cb = CallbackFunctions {
        logger: Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(ComponentEnvironment, FmiString, Status, FmiString, FmiString),
                Logger,
            >(print)
        }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut::<c_void>(),
    };
    let name = CString::new("telemetry-test").unwrap();
    let guid = CString::new(LegController::info().guid()).unwrap();
    let leg_c = CString::new(leg.as_str()).unwrap();
    let vrs: Vec<ValueReference> = OUTPUTS.iter().map(|n| vr(n)).collect();
    let mut rows = Vec::new();
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        assert_eq!(
            fmi2SetInteger(
                c,
                [vr("plant"), vr("controller")].as_ptr(),
                2,
                [plant, 3].as_ptr()
            ),
            Status::Ok
        );
        assert_eq!(fmi2SetString(c, &vr("leg"), 1, &leg_c.as_ptr()), Status::Ok);
        assert_eq!(
            fmi2SetBoolean(c, &vr("telemetry"), 1, &i32::from(telemetry)),
            Status::Ok
        );
        assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
        let start = std::time::Instant::now();
        for k in 0..steps {
            if paced {
                let due = start + std::time::Duration::from_millis(u64::from(k));
                std::thread::sleep(due.saturating_duration_since(std::time::Instant::now()));
            }
            assert_eq!(fmi2DoStep(c, f64::from(k) * 1e-3, 1e-3, 1), Status::Ok);
            let mut out = [0.0; 10];
            assert_eq!(
                fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()),
                Status::Ok
            );
            rows.push(out);
        }
        before_free();
        fmi2FreeInstance(c);
    }
    rows
}

fn as_row(t: &quadleg_plant::ipc::Telemetry) -> [f64; 10] {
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
    let _plant = PlantProcess::start(&leg);
    let done = Arc::new(AtomicBool::new(false));
    let received = Arc::new(Mutex::new(Vec::new()));
    let ready = Arc::new(AtomicBool::new(false));
    let reader = {
        let (leg, done, received, ready) =
            (leg.clone(), done.clone(), received.clone(), ready.clone());
        std::thread::spawn(move || {
            let node = node::<ipc::Service>("telemetry-reader").unwrap();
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
        assert_eq!(t.seq, i as u64, "no gaps");
        assert_eq!(t.tick, i as u64 + 1);
        assert_eq!(t.version, quadleg_plant::ipc::PROTOCOL_VERSION);
        assert_eq!(t.controller, 3);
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
    let node = node::<ipc::Service>("stuck-reader").unwrap();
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
