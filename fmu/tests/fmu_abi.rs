//! The leg FMU through its C ABI, from a Rust host: bit-identical to the study, and
//! independent instances on several threads at once.

use quadleg_fmi::fmi2::Describe as _;
use std::ffi::{CStr, c_char};

use quadleg::model::LegController;
use quadleg::{ClosedLoop, Config, ControllerKind};
use quadleg_fmi::Model;
use quadleg_testkit::host::{Instance, vr};

unsafe extern "C" {
    fn fmi2GetTypesPlatform() -> *const c_char;
    fn fmi2GetVersion() -> *const c_char;
}

/// Runs a whole 3-s embedded loop through the C functions and returns (rmse_norm, energy).
fn run_through_abi(name: &str, controller: i32) -> (f64, f64) {
    let fmu = Instance::new(name).unwrap();
    fmu.set_integer("controller", controller).unwrap();
    let fmu = fmu.start().unwrap();
    for k in 0..3000 {
        fmu.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
    }
    let mut out = [0.0; 2];
    fmu.get_reals(&[vr("rmse_norm"), vr("energy")], &mut out)
        .unwrap();
    (out[0], out[1])
}

fn study_numbers(kind: ControllerKind) -> (f64, f64) {
    let config = Config::default();
    let mut sim = ClosedLoop::new(&config, kind).unwrap();
    for _ in 0..config.ticks() {
        sim.tick().unwrap();
    }
    let s = sim.metrics.summary();
    (s.rmse_norm, s.energy)
}

#[test]
fn platform_and_version() {
    // SAFETY: both return pointers to static NUL-terminated strings.
    unsafe {
        assert_eq!(CStr::from_ptr(fmi2GetTypesPlatform()), c"default");
        assert_eq!(CStr::from_ptr(fmi2GetVersion()), c"2.0");
    }
}

#[test]
fn four_instances_on_four_threads_each_match_the_study() {
    let legs = [
        (1, ControllerKind::SMC),
        (2, ControllerKind::TJ),
        (3, ControllerKind::ATJ),
        (1, ControllerKind::SMC),
    ];
    let handles: Vec<_> = legs
        .iter()
        .enumerate()
        .map(|(i, &(code, kind))| {
            std::thread::spawn(move || (kind, run_through_abi(&format!("leg{i}"), code)))
        })
        .collect();
    for h in handles {
        let (kind, got) = h.join().unwrap();
        assert_eq!(got, study_numbers(kind), "{kind}: bit for bit");
    }
}

#[test]
fn the_shipped_model_description_is_generated_from_the_table() {
    let shipped = include_str!("../../modelDescription/modelDescription.xml");
    assert!(
        shipped == quadleg::model::model_description(),
        "modelDescription/modelDescription.xml is stale: run `cargo xtask fmu` and commit it"
    );
    assert!(shipped.contains(LegController::info().guid()));
}

#[test]
fn every_parameter_is_an_fmu_variable_and_its_docs_table_is_current() {
    quadleg::model::variables::parameters_are_all_variables().unwrap();
    let shipped = include_str!("../../docs/parameters.md");
    assert!(
        shipped == quadleg::config::params::markdown(),
        "docs/parameters.md is stale: run `cargo xtask fmu` and commit it"
    );
}

/// One range per parameter: just outside it, the scenario loader and the FMU both
/// refuse the value; at the default both accept it.
#[test]
fn the_scenario_and_the_fmu_share_each_range() {
    use quadleg::config::params::{Field, PARAMS};
    for p in PARAMS {
        // A whole-number parameter's nearest outside values are whole numbers.
        let below = if matches!(p.field, Field::Count(_)) {
            1.0
        } else {
            1e-3
        };
        let outside: Vec<f64> = [
            p.range.min.map(|b| {
                if b.inclusive {
                    b.value - below
                } else {
                    b.value
                }
            }),
            p.range
                .max
                .map(|b| if b.inclusive { b.value + 1.0 } else { b.value }),
        ]
        .into_iter()
        .flatten()
        .collect();
        let fmi = p.fmi_names()[0].clone();
        for x in outside {
            let mut config = Config::default();
            let mut c = config.clone();
            // A negative count cannot be in a Config (its field is unsigned); the
            // scenario loader refuses it by the same range (core's io_delay test).
            let representable = !(matches!(p.field, Field::Count(_)) && x < 0.0);
            match p.field {
                Field::Real(get) => *get(&mut c) = x,
                Field::Count(get) => *get(&mut c) = x.max(0.0) as u32,
                Field::Vec3(get) | Field::Joints(get) => get(&mut c)[0] = x,
                Field::Link(get) => *get(&mut c.leg.links[0]) = x,
            }
            config = c;
            if representable {
                let e = config.validate().unwrap_err().to_string();
                assert!(e.contains("must lie in"), "{}: {x}: {e}", p.key);
            }
            let fmu = Instance::new("range").unwrap();
            let refused = match p.field {
                Field::Count(_) => fmu.set_integer(&fmi, x as i32),
                _ => fmu.set_real(&fmi, x),
            };
            assert!(refused.is_err(), "the FMU took {fmi} = {x}");
        }
    }
    Config::default().validate().unwrap();
}

/// A host that publishes the FMU's telemetry (quadleg-run) reads these outputs by
/// name: each is a Real output of the FMU.
#[test]
fn every_telemetry_field_is_an_fmu_output() {
    let info = LegController::info();
    for name in quadleg_msgs::telemetry::fmu_outputs() {
        let v = info
            .variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no FMU variable `{name}`"));
        assert_eq!(v.causality, quadleg_fmi::Causality::Output, "{name}");
    }
}
