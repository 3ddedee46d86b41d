//! The FMU's own cost per fmi2DoStep beyond the control tick, from a Rust host calling
//! the exported C functions, next to the bare tick it wraps.
use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use quadleg::model::LegController;
use quadleg::{ClosedLoop, Config, ControllerKind};
use quadleg_fmi::fmi2::ffi::ValueReference;
use quadleg_fmi::{Causality, Log, Model, Value};
use quadleg_msgs::names::LegName;
use quadleg_testkit::host::Instance;
use quadleg_testkit::process::{PlantProcess, sibling_binary, unique_leg};

/// Steps one run at a time: at most this many ticks before a fresh instance.
const RUN: u64 = 2900;

/// An initialized instance; with `leg`, in plant = shm mode against that leg.
fn instance_for(leg: Option<&str>) -> Instance {
    let fmu = Instance::new("bench").unwrap();
    if let Some(leg) = leg {
        fmu.set_integer("plant", 3).unwrap();
        fmu.set_string("leg", leg).unwrap();
    }
    fmu.start().unwrap()
}

fn instance() -> Instance {
    instance_for(None)
}

/// Whole 3-s runs through the C ABI, embedded and against a `quadleg-plant` process:
/// 3 s divided by these times is the real-time factor.
fn full_runs(c: &mut Criterion) {
    let leg = LegName::new(&unique_leg("bench")).unwrap();
    let _plant = PlantProcess::start(&sibling_binary("quadleg-plant"), &[leg.as_str()])
        .unwrap_or_else(|e| panic!("{e} (build it with cargo build --release -p quadleg-plant)"));
    let mut g = c.benchmark_group("full_run_3s_through_fmi_atj");
    g.sample_size(20);
    for (name, leg) in [("embedded", None), ("shm", Some(leg.as_str()))] {
        g.bench_function(name, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let fmu = instance_for(leg);
                    let start = Instant::now();
                    for k in 0..3000 {
                        fmu.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
                    }
                    total += start.elapsed();
                }
                total
            })
        });
    }
    g.finish();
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
                    m.exit_initialization(&mut Log::default()).unwrap();
                    m
                },
                |m, k| {
                    m.do_step(k as f64 * 1e-3, 1e-3, &mut Log::default())
                        .unwrap()
                },
                drop,
            )
        })
    });
    g.bench_function("fmi2DoStep", |b| {
        b.iter_custom(|iters| {
            timed(
                iters,
                instance,
                |fmu, k| fmu.do_step(k as f64 * 1e-3, 1e-3).unwrap(),
                drop,
            )
        })
    });
    let outputs: Vec<ValueReference> = LegController::info()
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && matches!(v.value, Value::Real(..)))
        .map(|v| v.value_reference)
        .collect();
    g.bench_function("fmi2DoStep_and_GetReal_all_outputs", |b| {
        let mut out = vec![0.0; outputs.len()];
        b.iter_custom(|iters| {
            timed(
                iters,
                instance,
                |fmu, k| {
                    fmu.do_step(k as f64 * 1e-3, 1e-3).unwrap();
                    fmu.get_reals(&outputs, &mut out).unwrap();
                },
                drop,
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench, full_runs);
criterion_main!(benches);
