//! The leg controller through the FMI 3.0 layer: its tracked description is the
//! generated one, arrays carry the vectors, and a run reproduces the study and the
//! FMI 2.0 FMU bit for bit. (The C symbols themselves are tested on a toy model in
//! `fmi/tests/fmi3.rs` and from fmpy in `tests/python/test_fmu3.py`.)

use std::ffi::{CStr, CString};

use quadleg::model::LegController;
use quadleg::{ClosedLoop, Config, ControllerKind};
use quadleg_fmi::Model;
use quadleg_fmi::fmi3::api::{self, Float64Kind, Int64Kind};
use quadleg_fmi::fmi3::ffi::{FALSE, FmiString, Instance, InstanceEnvironment, Status, TRUE};
use quadleg_fmi::fmi3::{self, functions as f};
use quadleg_testkit::host;

unsafe extern "C" fn to_stderr(_: InstanceEnvironment, status: Status, _: FmiString, m: FmiString) {
    // SAFETY: the layer passes a NUL-terminated message.
    let message = unsafe { CStr::from_ptr(m) };
    eprintln!("fmi3 {status:?}: {}", message.to_string_lossy());
}

/// The FMI 3.0 value reference of a variable or array.
fn vr3(name: &str) -> u32 {
    let info = LegController::info();
    let index = info
        .groups()
        .iter()
        .position(|g| g.name(info) == name)
        .unwrap_or_else(|| panic!("no FMI 3.0 variable `{name}`"));
    fmi3::value_reference(index)
}

struct Fmu3(Instance);

impl Fmu3 {
    fn new(name: &str) -> Self {
        let name = CString::new(name).unwrap();
        let token = CString::new(fmi3::instantiation_token(LegController::info())).unwrap();
        // SAFETY: valid strings and callback, no intermediate variables.
        let c = unsafe {
            api::instantiate_co_simulation::<LegController>(
                name.as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                FALSE,
                FALSE,
                FALSE,
                FALSE,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                Some(to_stderr),
                None,
            )
        };
        assert!(!c.is_null());
        Self(c)
    }

    fn start(&self, controller: i64) {
        let vr = vr3("controller");
        // SAFETY: one value reference, one value.
        let s = unsafe {
            api::set::<LegController, Int64Kind>(self.0, &f::SET_INT64, &vr, 1, &controller, 1)
        };
        assert_eq!(s, Status::Ok);
        assert_eq!(
            api::enter_initialization_mode::<LegController>(self.0, FALSE, 0.0, 0.0, TRUE, 3.0),
            Status::Ok
        );
        assert_eq!(
            api::exit_initialization_mode::<LegController>(self.0),
            Status::Ok
        );
    }

    fn step(&self, t: f64, h: f64) {
        let (mut a, mut b, mut c, mut last) = (TRUE, TRUE, TRUE, 0.0);
        // SAFETY: a place for each output.
        let s = unsafe {
            api::do_step::<LegController>(self.0, t, h, TRUE, &mut a, &mut b, &mut c, &mut last)
        };
        assert_eq!((s, a, b, c), (Status::Ok, FALSE, FALSE, FALSE));
    }

    fn get(&self, names: &[&str], n: usize) -> Vec<f64> {
        let vrs: Vec<u32> = names.iter().map(|name| vr3(name)).collect();
        let mut out = vec![f64::NAN; n];
        // SAFETY: arrays of the stated lengths.
        let s = unsafe {
            api::get::<LegController, Float64Kind>(
                self.0,
                &f::GET_FLOAT64,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                n,
            )
        };
        assert_eq!(s, Status::Ok);
        out
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        api::free_instance::<LegController>(self.0);
    }
}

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
            let three = Fmu3::new(&format!("three{code}"));
            three.start(code);
            let two = host::Instance::new(&format!("two{code}")).unwrap();
            two.set_integer("controller", code as i32).unwrap();
            let two = two.start().unwrap();
            let q2 = ["q[1]", "q[2]", "q[3]", "tau[1]", "tau[2]", "tau[3]"].map(host::vr);
            for k in 0..3000 {
                let t = f64::from(k) * 1e-3;
                three.step(t, 1e-3);
                two.do_step(t, 1e-3).unwrap();
                if k % 250 == 0 {
                    let mut out = [0.0; 6];
                    two.get_reals(&q2, &mut out).unwrap();
                    assert_eq!(three.get(&["q", "tau"], 6), out, "t = {t}");
                }
            }
            (kind, three.get(&["rmse", "rmse_norm", "energy"], 5))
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
    let fmu = Fmu3::new("state");
    fmu.start(3);
    for k in 0..1000 {
        fmu.step(f64::from(k) * 1e-3, 1e-3);
    }
    let mut state = std::ptr::null_mut();
    // SAFETY: a live instance and a place for the state.
    let saved = unsafe { api::get_fmu_state::<LegController>(fmu.0, &mut state) };
    assert_eq!(saved, Status::Ok);
    let run = |fmu: &Fmu3| {
        for k in 1000..2000 {
            fmu.step(f64::from(k) * 1e-3, 1e-3);
        }
        fmu.get(&["q", "qd", "Kp", "rmse_norm", "energy"], 11)
    };
    let first = run(&fmu);
    assert_eq!(
        api::set_fmu_state::<LegController>(fmu.0, state),
        Status::Ok
    );
    assert_eq!(run(&fmu), first);
}
