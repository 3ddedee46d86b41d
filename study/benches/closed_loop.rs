//! One control tick (controller + 10 RK4 substeps), one full 3-s run, and the whole study.
use std::hint::black_box;
use std::time::Duration;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use quadleg_study::study::{Scenario, run_study};
use quadleg_study::{ClosedLoop, Config, ControllerKind};

fn tick(c: &mut Criterion) {
    let config = Config::default();
    for kind in ControllerKind::ALL {
        let start = ClosedLoop::new(&config, kind).unwrap();
        // Tick a loop mid-run, restarting it well before the path ends.
        let mut sim = start.clone();
        c.bench_function(&format!("control_tick/{kind}"), |b| {
            b.iter(|| {
                if sim.sample.k >= 2500 {
                    sim = start.clone();
                }
                black_box(sim.tick().unwrap())
            })
        });
    }
}

fn full_run(c: &mut Criterion) {
    let config = Config::default();
    let mut group = c.benchmark_group("full_run_3s");
    group.sample_size(20);
    for kind in ControllerKind::ALL {
        group.bench_function(kind.name(), |b| {
            b.iter_batched(
                || ClosedLoop::new(&config, kind).unwrap(),
                |mut sim| {
                    for _ in 0..config.ticks() {
                        sim.tick().unwrap();
                    }
                    black_box(sim.metrics.summary())
                },
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

fn study(c: &mut Criterion) {
    let scenario = Scenario::paper();
    let mut group = c.benchmark_group("study");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(8));
    group.bench_function("paper_39_runs_parallel", |b| {
        b.iter(|| black_box(run_study(&scenario, false).unwrap().claims.len()))
    });
    // The whole `quadleg study` process with its default outputs (39 CSVs, 14
    // figures, summary and report), beside the in-memory study above.
    let out = std::env::temp_dir().join(format!("quadleg-bench-study-{}", std::process::id()));
    group.bench_function("study_command_whole_process", |b| {
        b.iter(|| {
            let status = std::process::Command::new(env!("CARGO_BIN_EXE_quadleg"))
                .args(["study", "--quiet", "--out"])
                .arg(out.join("results"))
                .status()
                .unwrap();
            assert!(status.success());
        })
    });
    let _ = std::fs::remove_dir_all(&out);
    group.finish();
}

criterion_group!(benches, tick, full_run, study);
criterion_main!(benches);
