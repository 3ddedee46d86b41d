//! The runner as a library: each refusal is its own variant of `RunError`, so
//! a supervisor tells a plant that never came from a refused command line or an
//! FMU that is not one, without reading the message. The messages themselves are
//! checked against the binary in `processes.rs`.

use std::sync::atomic::AtomicBool;

use clap::Parser;
use quadleg_run::error::{FmuError, RunError};
use quadleg_run::{Cli, runner};
use quadleg_testkit::process::{PlantProcess, sibling_binary, unique_leg};

/// `target/fmu/QuadLegController.fmu` from `cargo xtask fmu`: this test runs from
/// `target/<profile>/deps/`.
fn packaged_fmu() -> String {
    let exe = std::env::current_exe().unwrap();
    let target = exe.ancestors().nth(3).unwrap();
    target
        .join("fmu/QuadLegController.fmu")
        .display()
        .to_string()
}

/// A real-time plant serving `leg`, with `args` beside `--real-time`.
fn plant(leg: &str, args: &[&str]) -> PlantProcess {
    let mut all = vec!["--real-time"];
    all.extend_from_slice(args);
    PlantProcess::start_with(&sibling_binary("quadleg-plant"), &[leg], &all).unwrap()
}

/// The runner's refusal of `args`, with the packaged FMU unless they name one.
fn run(args: &[&str]) -> RunError {
    let fmu = packaged_fmu();
    let mut all = vec!["quadleg-run"];
    if !args.contains(&"--fmu") {
        all.extend(["--fmu", &fmu]);
    }
    all.extend_from_slice(args);
    let cli = Cli::try_parse_from(all).expect("a command line clap accepts");
    runner::run(&cli, &AtomicBool::new(false)).expect_err("the run is refused")
}

#[test]
fn command_lines_the_runner_refuses_are_told_apart() {
    let five: Vec<String> = (0..5).map(|i| format!("five{i}")).collect();
    let mut args: Vec<&str> = Vec::new();
    for l in &five {
        args.extend(["--leg", l]);
    }
    assert!(matches!(run(&args), RunError::TooManyLegs { count: 5 }));
    assert!(matches!(run(&["--leg", "no/slash"]), RunError::LegName(_)));
    let twice = unique_leg("twice");
    let e = run(&["--leg", &twice, "--leg", &twice]);
    assert!(
        matches!(&e, RunError::LegNamedTwice(l) if l.as_str() == twice),
        "{e}"
    );
    let leg = unique_leg("set");
    for set in [
        "nosuch=1",
        "plant=3",
        "tau[1]=1",
        "control_period=abc",
        "noequals",
    ] {
        let e = run(&["--leg", &leg, "--set", set]);
        assert!(
            matches!(&e, RunError::Set { text, .. } if text == set),
            "{set}: {e}"
        );
    }
}

#[test]
fn an_fmu_that_is_missing_or_not_an_archive_is_a_load_error() {
    let leg = unique_leg("load");
    let e = run(&["--leg", &leg, "--fmu", "/nonexistent.fmu"]);
    assert!(
        matches!(&e, RunError::Load(l) if matches!(**l, FmuError::Open { .. })),
        "{e}"
    );
    let not_zip = std::env::temp_dir().join(format!("quadleg-not-zip-{}.fmu", std::process::id()));
    std::fs::write(&not_zip, b"not a zip archive").unwrap();
    let e = run(&["--leg", &leg, "--fmu", not_zip.to_str().unwrap()]);
    let _ = std::fs::remove_file(&not_zip);
    assert!(
        matches!(&e, RunError::Load(l) if matches!(**l, FmuError::NotAnArchive { .. })),
        "{e}"
    );
}

#[test]
fn no_plant_is_told_apart_from_a_plant_on_another_period() {
    let leg = unique_leg("absent");
    let e = run(&["--leg", &leg]);
    assert!(
        matches!(&e, RunError::NoPlant { leg: l, waited_s: 2 } if l.as_str() == leg),
        "{e}"
    );

    let leg = unique_leg("period");
    let _plant = plant(&leg, &["--period", "0.002"]);
    let e = run(&["--leg", &leg]);
    assert!(
        matches!(e, RunError::PeriodMismatch { plant_s, fmu_s, .. } if plant_s == 0.002 && fmu_s == 1e-3),
        "{e}"
    );
}

#[test]
fn a_schedule_the_loop_cannot_keep_is_refused_before_the_first_command() {
    let leg = unique_leg("schedule");
    let _plant = plant(&leg, &[]);
    let e = run(&["--leg", &leg, "--duration=-1"]);
    assert!(matches!(e, RunError::Duration(d) if d == -1.0), "{e}");
    // The plant still waits for its first command, so the same one serves again.
    let e = run(&["--leg", &leg, "--spin-us", "5000"]);
    assert!(
        matches!(
            e,
            RunError::Spin {
                spin_us: 5000,
                period_us: 1000
            }
        ),
        "{e}"
    );
}

#[test]
fn a_value_the_fmu_refuses_names_the_leg_the_variable_and_the_call() {
    let leg = unique_leg("refused");
    let _plant = plant(&leg, &[]);
    let e = run(&["--leg", &leg, "--set", "control_period=-1"]);
    let RunError::StartValue {
        leg: l,
        name,
        source,
        ..
    } = &e
    else {
        panic!("{e:?}: {e}")
    };
    assert_eq!(l.as_str(), leg);
    assert_eq!(name, "control_period");
    match &**source {
        FmuError::Call { call, status, .. } => {
            assert_eq!(call, "fmi2SetReal");
            assert_eq!(*status, "Error");
        }
        other => panic!("{other:?}: {other}"),
    }
}
