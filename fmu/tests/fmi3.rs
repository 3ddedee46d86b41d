//! The leg controller through the FMI 3.0 layer: its tracked description is the
//! generated one, arrays carry the vectors, and a run reproduces the study and the
//! FMI 2.0 FMU bit for bit, each driven through its C symbols by the test kit's
//! hosts. (The layer's symbols are tested on a toy model in `fmi/tests/fmi3.rs`
//! and from fmpy in `tests/python/test_fmu3.py`.)

use std::ffi::CStr;

use quadleg::model::LegController;
use quadleg::{ClosedLoop, Config, ControllerKind};
use quadleg_fmi::Model;
use quadleg_fmi::fmi3::{self, api};
use quadleg_testkit::host;
use quadleg_testkit::host3::Instance3;

#[test]
fn the_tracked_fmi3_description_is_generated_from_the_table() {
    let shipped = include_str!("../../modelDescription/fmi3/modelDescription.xml");
    assert!(
        shipped == fmi3::model_description(LegController::info()),
        "modelDescription/fmi3/modelDescription.xml is stale: run `cargo xtask fmu` and commit it"
    );
    assert!(shipped.contains(fmi3::instantiation_token(LegController::info())));
    // SAFETY: the layer's static version string.
    assert_eq!(unsafe { CStr::from_ptr(api::get_version()) }, c"3.0");
    let md = fmi3::xml::parse(shipped).unwrap();
    let by_name = |name: &str| {
        md.model_variables
            .variables
            .iter()
            .map(|v| v.attributes())
            .find(|a| a.name == name)
            .unwrap_or_else(|| panic!("no `{name}`"))
    };
    for (name, len) in [
        ("q", 3),
        ("q_meas", 3),
        ("deviation", 3),
        ("leg.mass", 3),
        ("rmse_norm", 1),
    ] {
        assert_eq!(by_name(name).len, len, "{name}");
    }
    assert_eq!(by_name("time").value_reference, 0);
}

fn study(kind: ControllerKind) -> Vec<f64> {
    let config = Config::default();
    let mut sim = ClosedLoop::new(&config, kind).unwrap();
    for _ in 0..config.ticks() {
        sim.tick().unwrap();
    }
    let s = sim.metrics.summary();
    vec![s.rmse[0], s.rmse[1], s.rmse[2], s.rmse_norm, s.energy]
}

#[test]
fn each_controller_matches_the_study_and_the_fmi2_fmu_bit_for_bit() {
    let runs: Vec<_> = [
        (1, ControllerKind::SMC),
        (2, ControllerKind::TJ),
        (3, ControllerKind::ATJ),
    ]
    .into_iter()
    .map(|(code, kind)| {
        std::thread::spawn(move || {
            let three = Instance3::new(&format!("three{code}")).unwrap();
            three.set_int64("controller", code).unwrap();
            three.initialize(3.0).unwrap();
            let two = host::Instance::new(&format!("two{code}")).unwrap();
            two.set_integer("controller", code as i32).unwrap();
            let two = two.start().unwrap();
            let q2 = ["q[1]", "q[2]", "q[3]", "tau[1]", "tau[2]", "tau[3]"].map(host::vr);
            for k in 0..3000 {
                let t = f64::from(k) * 1e-3;
                three.do_step(t, 1e-3).unwrap();
                two.do_step(t, 1e-3).unwrap();
                if k % 250 == 0 {
                    let mut out = [0.0; 6];
                    two.get_reals(&q2, &mut out).unwrap();
                    assert_eq!(three.get_float64(&["q", "tau"], 6).unwrap(), out, "t = {t}");
                }
            }
            let metrics = three.get_float64(&["rmse", "rmse_norm", "energy"], 5);
            (kind, metrics.unwrap())
        })
    })
    .collect();
    for run in runs {
        let (kind, got) = run.join().unwrap();
        assert_eq!(got, study(kind), "{kind}: bit for bit");
    }
}

#[test]
fn an_fmi3_state_restores_a_run_bit_for_bit() {
    let fmu = Instance3::new("state").unwrap();
    fmu.set_int64("controller", 3).unwrap();
    fmu.initialize(3.0).unwrap();
    for k in 0..1000 {
        fmu.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
    }
    let state = fmu.get_state().unwrap();
    let run = |fmu: &Instance3| {
        for k in 1000..2000 {
            fmu.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
        }
        fmu.get_float64(&["q", "qd", "Kp", "rmse_norm", "energy"], 11)
            .unwrap()
    };
    let first = run(&fmu);
    fmu.set_state(&state).unwrap();
    assert_eq!(run(&fmu), first);
    fmu.free_state(state).unwrap();
}
