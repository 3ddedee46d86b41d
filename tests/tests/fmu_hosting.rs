//! What iceoryx2 inside the FMU must not do to its host: install signal handlers, or
//! read a config file from the working directory. One test in its own binary,
//! because it changes the process's working directory.

use std::ffi::{CStr, CString, c_void};
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

use iceoryx2::prelude::SemanticString;
use quadleg::fmi2::Model;
use quadleg::fmi2::ffi::{
    CallbackFunctions, Component, ComponentEnvironment, FmiString, Logger, Status, ValueReference,
};
use quadleg::model::LegController;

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
    fn fmi2EnterInitializationMode(c: Component) -> Status;
    fn fmi2ExitInitializationMode(c: Component) -> Status;
    fn fmi2DoStep(c: Component, t: f64, h: f64, no_prior: i32) -> Status;
    fn fmi2SetInteger(c: Component, vr: *const ValueReference, n: usize, v: *const i32) -> Status;
    fn fmi2SetString(
        c: Component,
        vr: *const ValueReference,
        n: usize,
        v: *const FmiString,
    ) -> Status;
}

unsafe extern "C" fn print(
    _: ComponentEnvironment,
    _: FmiString,
    _: Status,
    _: FmiString,
    m: FmiString,
) {
    eprintln!("FMU: {}", unsafe { CStr::from_ptr(m) }.to_string_lossy());
}

fn vr(name: &str) -> ValueReference {
    LegController::info()
        .variables
        .iter()
        .find(|v| v.name == name)
        .expect(name)
        .value_reference
}

fn handler(signal: i32) -> libc::sighandler_t {
    let mut old: libc::sigaction = unsafe { std::mem::zeroed() };
    assert_eq!(
        unsafe { libc::sigaction(signal, std::ptr::null(), &mut old) },
        0
    );
    old.sa_sigaction
}

#[test]
fn the_fmu_leaves_signals_and_the_working_directory_alone() {
    let plant_bin = std::env::current_exe()
        .unwrap()
        .parent()
        .unwrap()
        .parent()
        .unwrap()
        .join("quadleg-plant");
    let leg = format!("host{}", std::process::id());
    let mut plant = Command::new(plant_bin)
        .args(["--leg", &leg])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(plant.stderr.as_mut().unwrap())
        .read_line(&mut line)
        .unwrap();
    assert!(line.contains("serving"), "{line}");

    // A config file that, if read, would move every service under another prefix,
    // so the FMU would not find the plant.
    let dir = std::env::temp_dir().join(format!("quadleg-cwd-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("config")).unwrap();
    std::fs::write(
        dir.join("config/iceoryx2.toml"),
        "[global]\nprefix = 'bogus_'\n",
    )
    .unwrap();
    std::env::set_current_dir(&dir).unwrap();
    // The file is one iceoryx2 would accept: this test would fail if the FMU read it.
    let path = iceoryx2::prelude::FilePath::new(
        dir.join("config/iceoryx2.toml")
            .to_str()
            .unwrap()
            .as_bytes(),
    )
    .unwrap();
    let would_be = iceoryx2::config::Config::from_file(&path).unwrap();
    assert_eq!(would_be.global.prefix.as_bytes(), b"bogus_");

    let before = [handler(libc::SIGINT), handler(libc::SIGTERM)];
    let cb = CallbackFunctions {
        logger: Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(ComponentEnvironment, FmiString, Status, FmiString, FmiString),
                Logger,
            >(print)
        }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut::<c_void>(),
    };
    let name = CString::new("host").unwrap();
    let guid = CString::new(LegController::info().guid()).unwrap();
    let leg_c = CString::new(leg.as_str()).unwrap();
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        assert_eq!(fmi2SetInteger(c, &vr("plant"), 1, &3), Status::Ok);
        assert_eq!(fmi2SetString(c, &vr("leg"), 1, &leg_c.as_ptr()), Status::Ok);
        assert_eq!(
            fmi2ExitInitializationMode(c),
            Status::Ok,
            "found the plant: the cwd config was not read"
        );
        for k in 0..100 {
            assert_eq!(fmi2DoStep(c, f64::from(k) * 1e-3, 1e-3, 1), Status::Ok);
        }
        fmi2FreeInstance(c);
    }
    assert_eq!(
        [handler(libc::SIGINT), handler(libc::SIGTERM)],
        before,
        "no signal handler was installed"
    );
    assert_eq!(before, [libc::SIG_DFL, libc::SIG_DFL]);

    unsafe { libc::kill(plant.id() as i32, libc::SIGTERM) };
    assert!(plant.wait().unwrap().success());
    let _ = std::fs::remove_dir_all(&dir);
}
