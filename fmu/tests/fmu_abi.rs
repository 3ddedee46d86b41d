//! The leg FMU through its C ABI, from a Rust host: bit-identical to the study, and
//! independent instances on several threads at once.

use std::ffi::{CStr, CString, c_char, c_void};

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
    fn fmi2GetTypesPlatform() -> *const c_char;
    fn fmi2GetVersion() -> *const c_char;
}

unsafe extern "C" fn quiet(
    _: ComponentEnvironment,
    _: FmiString,
    _: Status,
    _: FmiString,
    message: FmiString,
) {
    eprintln!(
        "FMU: {}",
        unsafe { CStr::from_ptr(message) }.to_string_lossy()
    );
}

fn vr(name: &str) -> ValueReference {
    LegController::info()
        .variables
        .iter()
        .find(|v| v.name == name)
        .expect(name)
        .value_reference
}

/// Runs a whole 3-s embedded loop through the C functions and returns (rmse_norm, energy).
fn run_through_abi(name: &str, controller: i32) -> (f64, f64) {
    let cb = CallbackFunctions {
        // SAFETY: same leading arguments; the FMU passes no variadic ones.
        logger: Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(ComponentEnvironment, FmiString, Status, FmiString, FmiString),
                Logger,
            >(quiet)
        }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut::<c_void>(),
    };
    let name = CString::new(name).unwrap();
    let guid = CString::new(LegController::info().guid()).unwrap();
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 3.0), Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        assert_eq!(
            fmi2SetInteger(c, &vr("controller"), 1, &controller),
            Status::Ok
        );
        assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
        for k in 0..3000 {
            assert_eq!(fmi2DoStep(c, f64::from(k) * 1e-3, 1e-3, 1), Status::Ok);
        }
        let vrs = [vr("rmse_norm"), vr("energy")];
        let mut out = [0.0; 2];
        assert_eq!(
            fmi2GetReal(c, vrs.as_ptr(), 2, out.as_mut_ptr()),
            Status::Ok
        );
        fmi2FreeInstance(c);
        (out[0], out[1])
    }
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
    assert!(shipped.contains(&LegController::info().guid()));
}
