//! The FMU's own cost per fmi2DoStep beyond the control tick, from a Rust host calling
//! the exported C functions, next to the bare tick it wraps.
use std::ffi::{CString, c_void};
use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use quadleg::fmi2::Model;
use quadleg::fmi2::ffi::{
    CallbackFunctions, Component, ComponentEnvironment, FmiString, Logger, Status, ValueReference,
};
use quadleg::model::LegController;
use quadleg::{ClosedLoop, Config, ControllerKind};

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
    fn fmi2SetString(
        c: Component,
        vr: *const ValueReference,
        n: usize,
        v: *const FmiString,
    ) -> Status;
}

unsafe extern "C" fn silent(
    _: ComponentEnvironment,
    _: FmiString,
    _: Status,
    _: FmiString,
    _: FmiString,
) {
}

/// Steps one run at a time: at most this many ticks before a fresh instance.
const RUN: u64 = 2900;

fn vr(name: &str) -> ValueReference {
    LegController::info()
        .variables
        .iter()
        .find(|v| v.name == name)
        .expect(name)
        .value_reference
}

/// An initialized instance; with `leg`, in plant = shm mode against that leg.
fn instance_for(leg: Option<&str>) -> Component {
    let cb = CallbackFunctions {
        // SAFETY: same leading arguments; the FMU passes no variadic ones.
        logger: Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(ComponentEnvironment, FmiString, Status, FmiString, FmiString),
                Logger,
            >(silent)
        }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut::<c_void>(),
    };
    let name = CString::new("bench").unwrap();
    let guid = CString::new(LegController::info().guid()).unwrap();
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        if let Some(leg) = leg {
            let leg = CString::new(leg).unwrap();
            assert_eq!(fmi2SetInteger(c, &vr("plant"), 1, &3), Status::Ok);
            assert_eq!(fmi2SetString(c, &vr("leg"), 1, &leg.as_ptr()), Status::Ok);
        }
        assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
        c
    }
}

fn instance() -> Component {
    instance_for(None)
}

/// Whole 3-s runs through the C ABI, embedded and against a `quadleg-plant` process:
/// 3 s divided by these times is the real-time factor.
fn full_runs(c: &mut Criterion) {
    let plant_bin = std::env::current_exe()
        .unwrap()
        .parent()
        .unwrap()
        .parent()
        .unwrap()
        .join("quadleg-plant");
    let leg = format!("bench{}", std::process::id());
    let mut plant = std::process::Command::new(&plant_bin)
        .args(["--leg", &leg])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e} (build it with cargo build --release -p quadleg-plant)",
                plant_bin.display()
            )
        });
    let mut line = String::new();
    std::io::BufRead::read_line(
        &mut std::io::BufReader::new(plant.stderr.as_mut().unwrap()),
        &mut line,
    )
    .unwrap();
    let mut g = c.benchmark_group("full_run_3s_through_fmi_atj");
    g.sample_size(20);
    for (name, leg) in [("embedded", None), ("shm", Some(leg.as_str()))] {
        g.bench_function(name, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let c = instance_for(leg);
                    let start = Instant::now();
                    for k in 0..3000 {
                        unsafe {
                            assert_eq!(fmi2DoStep(c, f64::from(k) * 1e-3, 1e-3, 1), Status::Ok)
                        };
                    }
                    total += start.elapsed();
                    unsafe { fmi2FreeInstance(c) };
                }
                total
            })
        });
    }
    g.finish();
    unsafe { libc::kill(plant.id() as i32, libc::SIGTERM) };
    let _ = plant.wait();
}

/// Times `iters` calls of `step(k)`, in runs of at most RUN ticks from a fresh start.
fn timed<S>(
    iters: u64,
    mut fresh: impl FnMut() -> S,
    mut step: impl FnMut(&mut S, u64),
    mut done: impl FnMut(S),
) -> Duration {
    let mut total = Duration::ZERO;
    let mut left = iters;
    while left > 0 {
        let n = left.min(RUN);
        let mut s = fresh();
        let start = Instant::now();
        for k in 0..n {
            step(&mut s, k);
        }
        total += start.elapsed();
        done(s);
        left -= n;
    }
    total
}

fn bench(c: &mut Criterion) {
    let config = Config::default();
    let mut g = c.benchmark_group("fmu_step_atj");
    g.bench_function("bare_control_tick", |b| {
        b.iter_custom(|iters| {
            timed(
                iters,
                || ClosedLoop::new(&config, ControllerKind::ATJ).unwrap(),
                |s, _| {
                    black_box(s.tick().unwrap());
                },
                drop,
            )
        })
    });
    // The model's own step, called directly: the same compiled tick that fmi2DoStep
    // runs, so the difference between the two is the FMI layer's overhead.
    g.bench_function("model_do_step_direct", |b| {
        b.iter_custom(|iters| {
            timed(
                iters,
                || {
                    let mut m = LegController::new();
                    m.exit_initialization().unwrap();
                    m
                },
                |m, k| m.do_step(k as f64 * 1e-3, 1e-3).unwrap(),
                drop,
            )
        })
    });
    g.bench_function("fmi2DoStep", |b| {
        b.iter_custom(|iters| {
            timed(
                iters,
                instance,
                |c, k| unsafe { assert_eq!(fmi2DoStep(*c, k as f64 * 1e-3, 1e-3, 1), Status::Ok) },
                |c| unsafe { fmi2FreeInstance(c) },
            )
        })
    });
    let outputs: Vec<ValueReference> = LegController::info()
        .variables
        .iter()
        .filter(|v| v.causality == quadleg::fmi2::description::Causality::Output)
        .map(|v| v.value_reference)
        .collect();
    g.bench_function("fmi2DoStep_and_GetReal_all_outputs", |b| {
        let mut out = vec![0.0; outputs.len()];
        b.iter_custom(|iters| {
            timed(
                iters,
                instance,
                |c, k| unsafe {
                    assert_eq!(fmi2DoStep(*c, k as f64 * 1e-3, 1e-3, 1), Status::Ok);
                    assert_eq!(
                        fmi2GetReal(*c, outputs.as_ptr(), outputs.len(), out.as_mut_ptr()),
                        Status::Ok
                    );
                },
                |c| unsafe { fmi2FreeInstance(c) },
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench, full_runs);
criterion_main!(benches);
