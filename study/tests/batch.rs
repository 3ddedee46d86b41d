//! Runs in lock-step are the scalar runs' bits: the study's every sample and
//! summary, and a map's rows with their failures, on both kernels.

use quadleg_study::batch::{self, Ended, Kernel};
use quadleg_study::map::{Engine, MapScenario, Status, row};
use quadleg_study::study::{Scenario, run_case};
use quadleg_study::{Config, ControllerKind, Sample};

/// Debug text tells apart every two doubles but NaNs, and -0.0 from 0.0.
fn text<T: std::fmt::Debug>(x: &T) -> String {
    format!("{x:?}")
}

#[test]
fn the_studys_runs_batched_are_the_scalar_runs_sample_for_sample() {
    let paper = Scenario::paper();
    let mut delayed = paper.clone();
    delayed.model.io_delay = 1;
    for kernel in [Kernel::Portable, Kernel::detect()] {
        for scenario in [&paper, &delayed] {
            let cases = scenario.cases();
            let pairs: Vec<(Config, ControllerKind)> = cases
                .iter()
                .flat_map(|c| ControllerKind::ALL.map(|k| (scenario.config_for(c), k)))
                .collect();
            let runs: Vec<(&Config, ControllerKind)> = pairs.iter().map(|(c, k)| (c, *k)).collect();
            let mut samples: Vec<Vec<Sample>> = vec![Vec::new(); runs.len()];
            let ended = batch::run_all(&runs, kernel, |i, s| samples[i].push(*s));
            for (i, ended) in ended.into_iter().enumerate() {
                let Ended::Finished(l) = ended else {
                    panic!("run {i} ended early: {ended:?}")
                };
                samples[i].push(l.sample);
                let case = &cases[i / 3];
                let want = run_case(scenario, runs[i].1, case, true).unwrap();
                assert_eq!(samples[i].len(), want.samples.len());
                for (k, (got, want)) in samples[i].iter().zip(&want.samples).enumerate() {
                    assert_eq!(text(got), text(want), "{kernel:?}, run {i}, sample {k}");
                }
                let summary = l.metrics.summary();
                assert_eq!(text(&summary.rmse.as_slice()), text(&&want.record.rmse[..]));
                assert_eq!(summary.energy.to_bits(), want.record.energy.to_bits());
            }
        }
    }
}

#[test]
fn a_maps_failures_batched_are_the_scalar_rows() {
    // Runs that cannot start, that diverge and that finish, with two control
    // periods (so two tick counts, which cannot share a batch) interleaved.
    let m = MapScenario::from_toml(
        r#"
        controllers = ["SMC", "TJ", "ATJ"]
        mass_uncertainty = [0.0, 3.0]
        deviation_mm = [15.0, 2000.0]
        directions = [[5.0, 1.0, -3.0]]
        [params]
        control_period = [0.001, 0.01]
    "#,
        "test",
    )
    .unwrap();
    let base = m.base_config().unwrap();
    let points: Vec<_> = m.points().map(|p| (m.config_for(&base, &p), p)).collect();
    let scalar = row::run_many(points.clone(), Engine::Scalar);
    for status in [Status::Ok, Status::Failed, Status::Diverged] {
        assert!(
            scalar.iter().any(|r| r.status == status),
            "no {status:?} row"
        );
    }
    for kernel in [Kernel::Portable, Kernel::detect()] {
        let batched = row::run_many(points.clone(), Engine::Batched(kernel));
        assert_eq!(text(&batched), text(&scalar), "{kernel:?}");
    }
}
