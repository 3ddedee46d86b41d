//! `quadleg-fmi-host`: a small FMI 2.0 host, written once and cross-built for
//! every platform the FMUs carry, so that each platform's binary is run, not only
//! built (under qemu-user and Wine here). It loads the binary of the platform it
//! was built for from an unpacked FMU, and prints what it saw, one line a fact,
//! so that a test can compare every platform's lines with the native run's.
//!
//! ```text
//! quadleg-fmi-host run DIR CONTROLLER          nominal run of the controller FMU
//! quadleg-fmi-host shm DIR LEG CONTROLLER      the same against a plant process
//!                                              serving LEG over iceoryx2
//! quadleg-fmi-host misuse DIR                  the hostile host's catalogue
//! quadleg-fmi-host system CTRL_DIR PLANT_DIR CONTROLLER
//!                                              Gauss-Seidel loop, controller first
//! ```
//!
//! Numbers are printed with Rust's shortest round-trip form, so a reader gets the
//! exact doubles back. The host exits 1 when the FMU does something it must not.

use std::ffi::{CString, c_int, c_void};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use quadleg_fmi::Platform;
use quadleg_fmi::fmi2::ffi::{CallbackFunctions, Component, FmuState, ValueReference};
use quadleg_fmi::fmi2::host::{Functions, Library, Log};
use quadleg_fmi::fmi2::xml::{Element, ModelDescription};

type Result<T = ()> = std::result::Result<T, String>;

/// The run's length: the nominal path's 3 s at its 1 ms control period.
const STEPS: usize = 3000;

/// One unpacked FMU: its description and its binary for this platform, loaded
/// through the FMI layer's host side, as `quadleg-run` loads it.
struct Fmu {
    md: ModelDescription,
    library: Library,
}

impl Fmu {
    fn load(dir: &Path) -> Result<Self> {
        let xml = std::fs::read_to_string(dir.join("modelDescription.xml"))
            .map_err(|e| format!("{}: {e}", dir.display()))?;
        let md = quadleg_fmi::fmi2::xml::parse(&xml)?;
        let platform = Platform::current().ok_or("no FMU platform for this build")?;
        let binary = dir.join(platform.binary(2, &md.co_simulation.model_identifier));
        let library = Library::load(&binary).map_err(|e| e.to_string())?;
        Ok(Self { md, library })
    }

    /// The binary's functions, called raw: the misuse cases pass wrong arguments
    /// on purpose.
    fn f(&self) -> &Functions {
        &self.library.functions
    }

    fn vr(&self, name: &str) -> Result<ValueReference> {
        self.md
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.value_reference)
            .ok_or_else(|| format!("no variable {name}"))
    }

    /// The code of enumeration `variable`'s item `item`, from the declared types.
    fn code(&self, variable: &str, item: &str) -> Result<i32> {
        let v = self
            .md
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == variable)
            .ok_or_else(|| format!("no variable {variable}"))?;
        let Element::Enumeration { declared_type, .. } = &v.element else {
            return Err(format!("{variable} is no Enumeration"));
        };
        self.md
            .type_definitions
            .iter()
            .flat_map(|d| &d.types)
            .filter(|t| &t.name == declared_type)
            .flat_map(|t| &t.enumeration.items)
            .find(|i| i.name == item)
            .map(|i| i.value)
            .ok_or_else(|| format!("{declared_type} has no item {item}"))
    }

    /// The Real outputs, in the description's order.
    fn outputs(&self) -> Vec<(String, ValueReference)> {
        self.md
            .model_variables
            .variables
            .iter()
            .filter(|v| v.causality == "output" && matches!(v.element, Element::Real { .. }))
            .map(|v| (v.name.clone(), v.value_reference))
            .collect()
    }

    fn real_start(&self, name: &str) -> Result<f64> {
        let v = self
            .md
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == name);
        match v.map(|v| &v.element) {
            Some(Element::Real { start: Some(x), .. }) => Ok(*x),
            _ => Err(format!("no Real start value for {name}")),
        }
    }
}

thread_local! {
    /// What the FMU logged since the last [`take_log`]: every instance of this
    /// host logs here, through the layer's logger.
    static LOG: &'static Log = Box::leak(Log::new(10_000));
}

fn take_log() -> Vec<String> {
    LOG.with(|l| l.take())
}

fn callbacks() -> &'static CallbackFunctions {
    LOG.with(|l| &*Box::leak(Box::new(l.callbacks())))
}

fn check(status: c_int, what: &str) -> Result {
    if status == 0 {
        Ok(())
    } else {
        Err(format!("{what} returned {status}: {:?}", take_log()))
    }
}

/// A live instance of `fmu`, in initialization mode after setup.
fn instance(fmu: &Fmu, name: &str) -> Result<Component> {
    let name = CString::new(name).map_err(|e| e.to_string())?;
    let guid = CString::new(fmu.md.guid.as_str()).map_err(|e| e.to_string())?;
    // SAFETY: valid strings and callbacks that live for the process.
    let c = unsafe {
        (fmu.f().instantiate)(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            callbacks(),
            0,
            0,
        )
    };
    if c.is_null() {
        return Err(format!("fmi2Instantiate returned NULL: {:?}", take_log()));
    }
    // SAFETY: a live instance.
    unsafe {
        check(
            (fmu.f().setup)(c, 0, 0.0, 0.0, 0, 0.0),
            "fmi2SetupExperiment",
        )?;
        check((fmu.f().enter_init)(c), "fmi2EnterInitializationMode")?;
    }
    Ok(c)
}

fn set_int(fmu: &Fmu, c: Component, name: &str, value: i32) -> Result {
    let vr = fmu.vr(name)?;
    // SAFETY: a live instance and one-element arrays.
    check(unsafe { (fmu.f().set_integer)(c, &vr, 1, &value) }, name)
}

fn set_reals(fmu: &Fmu, c: Component, vrs: &[ValueReference], values: &[f64]) -> Result {
    check(
        // SAFETY: a live instance and arrays of the stated length.
        unsafe { (fmu.f().set_real)(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) },
        "fmi2SetReal",
    )
}

fn get_reals(fmu: &Fmu, c: Component, vrs: &[ValueReference]) -> Result<Vec<f64>> {
    let mut out = vec![f64::NAN; vrs.len()];
    check(
        // SAFETY: a live instance and arrays of the stated length.
        unsafe { (fmu.f().get_real)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) },
        "fmi2GetReal",
    )?;
    Ok(out)
}

fn step(fmu: &Fmu, c: Component, k: usize, h: f64) -> Result {
    check(
        // SAFETY: a live instance.
        unsafe { (fmu.f().do_step)(c, k as f64 * h, h, 1) },
        "fmi2DoStep",
    )
}

fn line(tag: &str, values: &[f64]) {
    let text: Vec<String> = values.iter().map(|x| format!("{x:?}")).collect();
    println!("{tag} {}", text.join(" "));
}

/// The controller FMU's nominal run of `controller`: every step's outputs, the
/// state saved, serialized and restored halfway, and the second half run again
/// from the restored state, which must give the same bits.
fn run(dir: &Path, controller: &str, shm_leg: Option<&str>) -> Result {
    let fmu = Fmu::load(dir)?;
    let h = fmu.real_start("control_period")?;
    let c = instance(&fmu, "run")?;
    set_int(&fmu, c, "controller", fmu.code("controller", controller)?)?;
    if let Some(leg) = shm_leg {
        set_int(&fmu, c, "plant", fmu.code("plant", "shm")?)?;
        let vr = fmu.vr("leg")?;
        let leg = CString::new(leg).map_err(|e| e.to_string())?;
        check(
            // SAFETY: a live instance and a one-element array of a C string.
            unsafe { (fmu.f().set_string)(c, &vr, 1, &leg.as_ptr()) },
            "fmi2SetString",
        )?;
    }
    let mass = fmu.vr("mass_uncertainty")?;
    set_reals(&fmu, c, &[mass], &[fmu.real_start("mass_uncertainty")?])?;
    let ints = [fmu.vr("controller")?];
    let mut read = [0];
    check(
        // SAFETY: a live instance and one-element arrays.
        unsafe { (fmu.f().get_integer)(c, ints.as_ptr(), 1, read.as_mut_ptr()) },
        "fmi2GetInteger",
    )?;
    println!("controller {controller} {}", read[0]);
    check(
        // SAFETY: a live instance.
        unsafe { (fmu.f().exit_init)(c) },
        "fmi2ExitInitializationMode",
    )?;
    let outputs = fmu.outputs();
    let vrs: Vec<ValueReference> = outputs.iter().map(|(_, vr)| *vr).collect();
    let names: Vec<&str> = outputs.iter().map(|(n, _)| n.as_str()).collect();
    println!("outputs {}", names.join(" "));
    let half = STEPS / 2;
    let mut saved: FmuState = std::ptr::null_mut();
    let mut second_half = Vec::new();
    for k in 0..STEPS {
        if k == half && shm_leg.is_none() {
            saved = save_through_bytes(&fmu, c)?;
        }
        step(&fmu, c, k, h)?;
        let y = get_reals(&fmu, c, &vrs)?;
        line(&format!("step {k}"), &y);
        if k >= half {
            second_half.push(y);
        }
    }
    if shm_leg.is_some() {
        // The plant process holds the state: no FMU state to restore.
        // SAFETY: a live instance, freed once.
        unsafe {
            check((fmu.f().terminate)(c), "fmi2Terminate")?;
            (fmu.f().free)(c);
        }
        println!("freed");
        return Ok(());
    }
    // SAFETY: a live instance and the state it owns.
    check(unsafe { (fmu.f().set_state)(c, saved) }, "fmi2SetFMUstate")?;
    for (i, k) in (half..STEPS).enumerate() {
        step(&fmu, c, k, h)?;
        if get_reals(&fmu, c, &vrs)? != second_half[i] {
            return Err(format!("the restored state's step {k} differs"));
        }
    }
    println!("state restored: steps {half}..{STEPS} again, bit for bit");
    // SAFETY: the state and instance are live and freed once.
    unsafe {
        check((fmu.f().free_state)(c, &mut saved), "fmi2FreeFMUstate")?;
        check((fmu.f().terminate)(c), "fmi2Terminate")?;
        (fmu.f().free)(c);
    }
    println!("freed");
    Ok(())
}

/// fmi2GetFMUstate, serialized to bytes and read back as a new state: the state
/// that is returned came through the bytes, not the FMU's memory.
fn save_through_bytes(fmu: &Fmu, c: Component) -> Result<FmuState> {
    let mut state: FmuState = std::ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: a live instance, valid out-pointers and a buffer of `size` bytes.
    unsafe {
        check((fmu.f().get_state)(c, &mut state), "fmi2GetFMUstate")?;
        check(
            (fmu.f().state_size)(c, state, &mut size),
            "fmi2SerializedFMUstateSize",
        )?;
        let mut bytes = vec![0 as std::ffi::c_char; size];
        check(
            (fmu.f().serialize)(c, state, bytes.as_mut_ptr(), size),
            "fmi2SerializeFMUstate",
        )?;
        check((fmu.f().free_state)(c, &mut state), "fmi2FreeFMUstate")?;
        let mut back: FmuState = std::ptr::null_mut();
        check(
            (fmu.f().deserialize)(c, bytes.as_ptr(), size, &mut back),
            "fmi2DeSerializeFMUstate",
        )?;
        println!("state serialized: {size} bytes");
        Ok(back)
    }
}

/// The Gauss-Seidel loop of the controller FMU (plant = external) and the plant
/// FMU: the controller steps on the plant's state, then the plant on its torque.
fn system(controller_dir: &Path, plant_dir: &Path, controller: &str) -> Result {
    let ctrl = Fmu::load(controller_dir)?;
    let plant = Fmu::load(plant_dir)?;
    let h = ctrl.real_start("control_period")?;
    let c = instance(&ctrl, "controller")?;
    set_int(&ctrl, c, "controller", ctrl.code("controller", controller)?)?;
    set_int(&ctrl, c, "plant", ctrl.code("plant", "external")?)?;
    let p = instance(&plant, "plant")?;
    let vrs = |fmu: &Fmu, names: &[&str]| -> Result<Vec<ValueReference>> {
        names.iter().map(|n| fmu.vr(n)).collect()
    };
    let meas = vrs(
        &ctrl,
        &[
            "q_meas[1]",
            "q_meas[2]",
            "q_meas[3]",
            "qd_meas[1]",
            "qd_meas[2]",
            "qd_meas[3]",
        ],
    )?;
    let ctrl_tau = vrs(&ctrl, &["tau[1]", "tau[2]", "tau[3]"])?;
    let metrics = vrs(&ctrl, &["rmse_norm", "energy"])?;
    let state = vrs(&plant, &["q[1]", "q[2]", "q[3]", "qd[1]", "qd[2]", "qd[3]"])?;
    let plant_tau = vrs(&plant, &["tau[1]", "tau[2]", "tau[3]"])?;
    // SAFETY: live instances.
    unsafe {
        check(
            (ctrl.f().exit_init)(c),
            "controller fmi2ExitInitializationMode",
        )?;
        check((plant.f().exit_init)(p), "plant fmi2ExitInitializationMode")?;
    }
    for k in 0..STEPS {
        let x = get_reals(&plant, p, &state)?;
        set_reals(&ctrl, c, &meas, &x)?;
        step(&ctrl, c, k, h)?;
        let tau = get_reals(&ctrl, c, &ctrl_tau)?;
        set_reals(&plant, p, &plant_tau, &tau)?;
        step(&plant, p, k, h)?;
        line(&format!("tau {k}"), &tau);
        line(&format!("state {}", k + 1), &get_reals(&plant, p, &state)?);
    }
    line("metrics", &get_reals(&ctrl, c, &metrics)?);
    // SAFETY: live instances, freed once.
    unsafe {
        (ctrl.f().free)(c);
        (plant.f().free)(p);
    }
    println!("freed");
    Ok(())
}

/// The hostile host's cases that need no process tricks: handles mixed up, made
/// up or NULL, absurd arguments and calls in the wrong order. Each prints the
/// statuses it got and what the FMU logged; the instance must live on after each.
fn misuse(dir: &Path) -> Result {
    let fmu = Fmu::load(dir)?;
    let f = fmu.f();
    let h = fmu.real_start("control_period")?;
    let rmse = fmu.vr("rmse_norm")?;
    let report = |case: &str, statuses: &[c_int]| {
        let s: Vec<String> = statuses.iter().map(c_int::to_string).collect();
        println!("case {case}: {}", s.join(" "));
        for message in take_log() {
            println!("  {message}");
        }
    };
    let started = |name: &str| -> Result<Component> {
        let c = instance(&fmu, name)?;
        // SAFETY: a live instance.
        check(unsafe { (f.exit_init)(c) }, "fmi2ExitInitializationMode")?;
        Ok(c)
    };
    // The instance still steps and reads: 0 and 0, and a finite RMSE.
    let lives = |c: Component| -> Result<Vec<c_int>> {
        let mut x = f64::NAN;
        // SAFETY: a live instance and one-element arrays.
        let s = unsafe { [(f.do_step)(c, 0.0, h, 1), (f.get_real)(c, &rmse, 1, &mut x)] };
        if !x.is_finite() {
            return Err("the instance no longer reads".into());
        }
        Ok(s.to_vec())
    };
    let made_up = 0x1000 as *mut c_void;
    let guid = CString::new(fmu.md.guid.as_str()).map_err(|e| e.to_string())?;

    // SAFETY: every call below passes live, freed, mixed-up, NULL or made-up
    // handles on purpose, and valid memory of the stated length for every array:
    // the layer must refuse what is wrong without touching it. Each case gets a
    // fresh instance, since a refused call may leave one in the Error state.
    unsafe {
        // An instance in step mode and a state of it.
        let with_state = |name: &str| -> Result<(Component, FmuState)> {
            let c = started(name)?;
            let mut state: FmuState = std::ptr::null_mut();
            check((f.get_state)(c, &mut state), "fmi2GetFMUstate")?;
            Ok((c, state))
        };
        let done = |c: Component, mut state: FmuState| -> Result {
            if !state.is_null() {
                check((f.free_state)(c, &mut state), "fmi2FreeFMUstate")?;
            }
            (f.free)(c);
            Ok(())
        };

        let (c, state) = with_state("mixup")?;
        let s = (f.do_step)(state, 0.0, h, 1);
        report("do_step_on_a_state", &[&[s][..], &lives(c)?].concat());
        done(c, state)?;

        let (c, state) = with_state("mixup")?;
        let s = [(f.set_state)(c, c), (f.reset)(c), (f.set_state)(c, state)];
        report("set_state_to_an_instance", &[&s[..], &lives(c)?].concat());
        done(c, state)?;

        let (c, state) = with_state("mixup")?;
        let mut slot = c;
        let s = [
            (f.free_state)(c, &mut slot),
            i32::from(slot == c),
            (f.reset)(c),
            (f.set_state)(c, state),
        ];
        report("free_an_instance_as_state", &[&s[..], &lives(c)?].concat());
        done(c, state)?;

        let (c, state) = with_state("mixup")?;
        (f.free)(state);
        report(
            "free_instance_on_a_state",
            &[&lives(c)?[..], &[(f.set_state)(c, state)]].concat(),
        );
        done(c, state)?;

        let (c, state) = with_state("made-up")?;
        let s = [
            (f.do_step)(made_up, 0.0, h, 1),
            (f.do_step)(std::ptr::null_mut(), 0.0, h, 1),
        ];
        report("made_up_and_null_instances", &[&s[..], &lives(c)?].concat());
        report("made_up_state", &[(f.set_state)(c, made_up)]);
        done(c, state)?;

        let (c, state) = with_state("garbage")?;
        let garbage = [7 as std::ffi::c_char; 64];
        let mut back: FmuState = std::ptr::null_mut();
        let s = (f.deserialize)(c, garbage.as_ptr(), garbage.len(), &mut back);
        report("garbage_state_bytes", &[s, i32::from(back.is_null())]);
        done(c, state)?;

        for (case, x) in [
            ("step_1e300", 1e300),
            ("step_max", f64::MAX),
            ("step_nan", f64::NAN),
            ("step_infinity", f64::INFINITY),
            ("step_negative", -h),
            ("step_zero", 0.0),
            ("step_much_longer_than_the_path", 1e6),
        ] {
            let c = started(case)?;
            report(case, &[(f.do_step)(c, 0.0, x, 1)]);
            done(c, std::ptr::null_mut())?;
        }

        let c = started("freed")?;
        (f.free)(c);
        report("freed_instance", &[(f.do_step)(c, 0.0, h, 1)]);

        let substeps = fmu.vr("plant_substeps")?;
        let controller = fmu.vr("controller")?;
        for (case, name, x) in [
            ("duration_1e15", "path.duration", 1e15),
            ("period_1e-300", "control_period", 1e-300),
            ("mass_nan", "mass_uncertainty", f64::NAN),
            ("mass_minus_one", "mass_uncertainty", -1.0),
        ] {
            let c = instance(&fmu, case)?;
            report(case, &[(f.set_real)(c, &fmu.vr(name)?, 1, &x)]);
            done(c, std::ptr::null_mut())?;
        }
        for (case, vr, x) in [
            ("substeps_max", substeps, i32::MAX),
            ("controller_min", controller, i32::MIN),
        ] {
            let c = instance(&fmu, case)?;
            report(case, &[(f.set_integer)(c, &vr, 1, &x)]);
            done(c, std::ptr::null_mut())?;
        }

        let c = instance(&fmu, "order")?;
        report("step_in_initialization_mode", &[(f.do_step)(c, 0.0, h, 1)]);
        done(c, std::ptr::null_mut())?;

        let c = instance(&fmu, "long")?;
        let period = fmu.vr("control_period")?;
        let duration = fmu.vr("path.duration")?;
        report(
            "run_too_long",
            &[
                (f.set_real)(c, &period, 1, &1e-5),
                (f.set_real)(c, &duration, 1, &3600.0),
                (f.exit_init)(c),
            ],
        );
        done(c, std::ptr::null_mut())?;

        let c = started("tolerance")?;
        report(
            "nan_tolerance",
            &[
                (f.reset)(c),
                (f.setup)(c, 1, f64::NAN, 0.0, 0, 0.0),
                (f.reset)(c),
                (f.setup)(c, 1, -1e-4, 0.0, 0, 0.0),
            ],
        );
        done(c, std::ptr::null_mut())?;

        let null = std::ptr::null();
        let wrong = c"{00000000-0000-0000-0000-000000000000}";
        for (case, name, kind, guid, cb) in [
            (
                "wrong_guid",
                c"wrong",
                1,
                wrong,
                callbacks() as *const CallbackFunctions,
            ),
            ("model_exchange", c"me", 0, guid.as_c_str(), callbacks()),
            ("empty_name", c"", 1, guid.as_c_str(), callbacks()),
            ("null_callbacks", c"nocb", 1, guid.as_c_str(), null),
        ] {
            let bad = (f.instantiate)(name.as_ptr(), kind, guid.as_ptr(), null.cast(), cb, 0, 0);
            report(case, &[i32::from(bad.is_null())]);
        }
    }
    println!("done");
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = |i: usize| args.get(i).map(PathBuf::from);
    let result = match args.first().map(String::as_str) {
        Some("run") if args.len() == 3 => run(&path(1).unwrap(), &args[2], None),
        Some("shm") if args.len() == 4 => run(&path(1).unwrap(), &args[3], Some(&args[2])),
        Some("misuse") if args.len() == 2 => misuse(&path(1).unwrap()),
        Some("system") if args.len() == 4 => system(&path(1).unwrap(), &path(2).unwrap(), &args[3]),
        _ => Err("usage: quadleg-fmi-host run DIR CONTROLLER | shm DIR LEG CONTROLLER | misuse DIR | system CTRL_DIR PLANT_DIR CONTROLLER".into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("quadleg-fmi-host: {e}");
            ExitCode::FAILURE
        }
    }
}
