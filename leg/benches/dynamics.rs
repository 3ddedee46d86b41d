//! Benchmarks for one forward-dynamics evaluation and one RK4 control period,
//! scalar and in a batch of four lanes (per lane: divide by 4, and by 40 for
//! one evaluation).
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use quadleg_leg::batch::{Batch, Kernel};
use quadleg_leg::{Leg, Plant, PlantConfig, Vec3, dynamics, kinematics};

fn bench(c: &mut Criterion) {
    let leg = Leg::default();
    let q = kinematics::ik(&leg, &Vec3::new(-0.63, 0.124, -0.112)).unwrap();
    let qd = Vec3::new(0.3, -1.2, 2.1);
    let tau = Vec3::new(0.1, -0.4, 0.2);
    c.bench_function("forward_dynamics", |b| {
        b.iter(|| dynamics::forward_dynamics(black_box(&leg), black_box(&q), &qd, &tau))
    });
    let mut plant = Plant::new(&leg, &PlantConfig::default(), q).unwrap();
    c.bench_function("plant_period_10_rk4", |b| {
        b.iter(|| {
            plant.state.q = q;
            plant.state.qd = qd;
            plant.advance(black_box(&tau), 1e-3)
        })
    });
    for kernel in [Kernel::Portable, Kernel::detect()] {
        let start = plant;
        let mut batch = Batch::new(&[start; 4], kernel);
        let name = format!("batch_period_10_rk4_4_lanes_{kernel:?}").to_lowercase();
        c.bench_function(&name, |b| {
            b.iter(|| {
                batch = Batch::new(&[start; 4], kernel);
                batch.advance(black_box([Some(tau); 4]), [1e-3; 4])
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
